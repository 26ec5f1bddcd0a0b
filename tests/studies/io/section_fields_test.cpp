// studies/io/section_fields.hpp: the helpers of the many-case sections' arrays: the plain
// name rule (1-40 of a-z, 0-9, _), Join and Contains, and ArrayOf / ElementTable's messages
// naming file, line and the element by its 1-based position.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "studies/io/input_error.hpp"
#include "studies/io/section_fields.hpp"

namespace studies_section_fields_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::section_fields;

TEST_CASE("IsPlainName accepts 1 to 40 of a-z 0-9 and underscore", "[section_fields]") {
  CHECK(IsPlainName("step_3000"));
  CHECK(IsPlainName("a"));
  CHECK(IsPlainName(std::string(40, 'x')));
  CHECK_FALSE(IsPlainName(std::string(41, 'x')));
  CHECK_FALSE(IsPlainName(""));
  CHECK_FALSE(IsPlainName("Step"));
  CHECK_FALSE(IsPlainName("step-1"));
  CHECK_FALSE(IsPlainName("step.t90"));
  CHECK_FALSE(IsPlainName("caf\xC3\xA9"));
}

TEST_CASE("Join and Contains", "[section_fields]") {
  CHECK(Join({}) == "");
  CHECK(Join({"a"}) == "a");
  CHECK(Join({"a", "b", "c"}) == "a, b, c");
  CHECK(Contains({"t90_s", "overshoot_N"}, "overshoot_N"));
  CHECK_FALSE(Contains({"t90_s"}, "t90"));
}

TEST_CASE("ArrayOf and ElementTable name the field and the element", "[section_fields]") {
  const toml::table root = toml::parse("[doe]\nname = \"a\"\nfactors = [{ name = \"x\" }, 3]\nlevels = 4\n", std::string_view("study.toml"));
  const TomlContext doe{*root["doe"].as_table(), "study.toml", "doe[1]"};
  const toml::array* factors = ArrayOf(doe, "factors");
  REQUIRE(factors != nullptr);
  CHECK(ArrayOf(doe, "absent") == nullptr);
  CHECK_THROWS_WITH(ArrayOf(doe, "levels"), "study.toml:4: doe[1].levels: expected an array");
  const TomlContext first = ElementTable(doe, "factors", *factors, 0);
  CHECK(first.path == "doe[1].factors[1]");
  CHECK(first.RequireString("name") == "x");
  CHECK_THROWS_WITH(ElementTable(doe, "factors", *factors, 1), "study.toml:3: doe[1].factors[2]: expected a table { ... }");
}

}  // namespace studies_section_fields_test
