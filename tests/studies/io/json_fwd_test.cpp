// studies/io/json_fwd.hpp: the alias declared for headers is the complete type of
// studies/io/json.hpp (nlohmann::ordered_json), which keeps keys in the order written.
#include <catch2/catch.hpp>

#include <type_traits>

#include "studies/io/json_fwd.hpp"
#include "studies/io/json.hpp"

namespace studies_json_fwd_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

static_assert(std::is_same_v<clutchopt::Json, nlohmann::ordered_json>, "json_fwd.hpp's Json is nlohmann::ordered_json");
static_assert(!std::is_same_v<clutchopt::Json, nlohmann::json>, "not the key-sorted nlohmann::json");

TEST_CASE("the forward-declared Json keeps keys in insertion order", "[json_fwd]") {
  clutchopt::Json j;
  j["zeta"] = 1;
  j["alpha"] = 2;
  CHECK(j.dump() == "{\"zeta\":1,\"alpha\":2}");
}

}  // namespace studies_json_fwd_test
