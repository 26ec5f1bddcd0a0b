// studies/io/json.hpp: the complete Json type, its dump and parse round trip of what a
// summary holds (nested objects in the order written, doubles exactly).
#include <catch2/catch.hpp>

#include <string>

#include "studies/io/json.hpp"

namespace studies_json_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

TEST_CASE("Json dumps in the order written and parses back unchanged", "[json]") {
  const clutchopt::Json summary = {{"kind", "study"},
                                   {"sections", clutchopt::Json::array({{{"name", "b"}, {"wall_time_s", 0.1}}})},
                                   {"a_last", 1e-300}};
  const std::string text = summary.dump();
  CHECK(text.starts_with("{\"kind\":\"study\",\"sections\":[{\"name\":\"b\",\"wall_time_s\":0.1}],\"a_last\":"));
  const clutchopt::Json back = clutchopt::Json::parse(text);
  CHECK(back == summary);
  CHECK(back["a_last"].get<double>() == 1e-300);
  CHECK(back["sections"][0]["wall_time_s"].get<double>() == 0.1);
}

}  // namespace studies_json_test
