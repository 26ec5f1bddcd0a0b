// studies/io/toml_fields.hpp: TomlContext's typed reads and their messages, each naming
// file, line and dotted field exactly as the header documents ("fig13.toml:12:
// surface[1].x.points: expected an integer"), an integer out of range with its allowed range,
// unknown keys, arrays of tables and their elements.
#include <catch2/catch.hpp>

#include <optional>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/input_error_of.hpp"

namespace studies_toml_fields_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::InputError;
using clutchopt::TomlContext;
using clutchopt::testing::InputErrorOf;

const char* const kStudy =
    "[surface]\n"        // line 1
    "points = 41\n"      // 2
    "from = 0.5\n"       // 3
    "log = true\n"       // 4
    "title = \"map\"\n"  // 5
    "big = 5000\n"       // 6
    "ratio = 2.0\n"      // 7
    "bad = nan\n"        // 8
    "[surface.x]\n"      // 9
    "to = 3\n";          // 10

TEST_CASE("TomlContext reads typed fields", "[toml_fields]") {
  const toml::table root = toml::parse(kStudy, std::string_view("fig13.toml"));
  const TomlContext surface{*root["surface"].as_table(), "fig13.toml", "surface[1]"};
  CHECK(surface.Integer("points") == std::optional<long long>(41));
  CHECK(surface.Number("points") == std::optional<double>(41.0));  // an integer is a number too
  CHECK(surface.Number("from") == std::optional<double>(0.5));
  CHECK(surface.RequireNumber("from") == 0.5);
  CHECK(surface.Boolean("log") == std::optional<bool>(true));
  CHECK(surface.String("title") == std::optional<std::string>("map"));
  CHECK(surface.RequireString("title") == "map");
  CHECK_FALSE(surface.Number("absent").has_value());
  CHECK_FALSE(surface.Integer("absent", 1, 2).has_value());
  CHECK(surface.Table("absent") == nullptr);
  REQUIRE(surface.Table("x") != nullptr);
  CHECK(surface.Field("points") == "surface[1].points");
  CHECK(TomlContext{root, "fig13.toml", ""}.Field("name") == "name");
}

TEST_CASE("TomlContext messages name file line and field", "[toml_fields]") {
  const toml::table root = toml::parse(kStudy, std::string_view("fig13.toml"));
  const TomlContext surface{*root["surface"].as_table(), "fig13.toml", "surface[1]"};
  const toml::table& x_table = *surface.Table("x");
  const TomlContext x{x_table, "fig13.toml", surface.Field("x")};
  CHECK(InputErrorOf([&] { x.Integer("to", 4, 10); }) == "fig13.toml:10: surface[1].x.to: 3 is out of range; allowed [4, 10]");
  CHECK(InputErrorOf([&] { surface.Integer("big", 2, 1000); }) ==
        "fig13.toml:6: surface[1].big: 5000 is out of range; allowed [2, 1000]");
  CHECK(surface.Integer("big", 2, 5000) == std::optional<long long>(5000));  // the bounds are inclusive
  CHECK(InputErrorOf([&] { surface.Integer("ratio"); }) ==
        "fig13.toml:7: surface[1].ratio: expected an integer (without a decimal point or exponent)");
  CHECK(InputErrorOf([&] { surface.Integer("title"); }) == "fig13.toml:5: surface[1].title: expected an integer");
  CHECK(InputErrorOf([&] { surface.Number("title"); }) == "fig13.toml:5: surface[1].title: expected a number");
  CHECK(InputErrorOf([&] { surface.Number("bad"); }) ==
        "fig13.toml:8: surface[1].bad: value is not finite; expected a finite number");
  CHECK(InputErrorOf([&] { surface.Boolean("points"); }) == "fig13.toml:2: surface[1].points: expected true or false");
  CHECK(InputErrorOf([&] { surface.String("points"); }) == "fig13.toml:2: surface[1].points: expected a string");
  CHECK(InputErrorOf([&] { surface.Table("points"); }) == "fig13.toml:2: surface[1].points: expected a table");
  // A missing key names the table's own line.
  CHECK(InputErrorOf([&] { surface.RequireNumber("to"); }) == "fig13.toml:1: surface[1].to: missing; a number is required");
  CHECK(InputErrorOf([&] { surface.RequireString("name"); }) == "fig13.toml:1: surface[1].name: missing; a string is required");
}

TEST_CASE("TomlContext CheckKeys refuses an unknown key with the allowed list", "[toml_fields]") {
  const toml::table root = toml::parse("[doe]\nname = \"a\"\nmethdo = \"sobol\"\n", std::string_view("study.toml"));
  const TomlContext doe{*root["doe"].as_table(), "study.toml", "doe[1]"};
  CHECK(InputErrorOf([&] { doe.CheckKeys({"name", "method"}); }) ==
        "study.toml:3: doe[1].methdo: unknown key; expected one of: name, method");
  CHECK(InputErrorOf([&] { doe.CheckKeys({"name", "methdo"}); }).empty());
}

TEST_CASE("ArrayOfTables and Element name the element by its position", "[toml_fields]") {
  const toml::table root = toml::parse("[[surface]]\nname = \"a\"\n[[surface]]\nname = \"b\"\n"
                                       "scalar = 3\nmixed = [{ a = 1 }, 2]\n", std::string_view("study.toml"));
  const TomlContext top{root, "study.toml", ""};
  const toml::array* surfaces = clutchopt::ArrayOfTables(top, "surface");
  REQUIRE(surfaces != nullptr);
  REQUIRE(surfaces->size() == 2);
  const TomlContext second = clutchopt::Element(top, *surfaces, 1, "surface");
  CHECK(second.path == "surface[2]");
  CHECK(second.RequireString("name") == "b");
  CHECK(clutchopt::ArrayOfTables(top, "absent") == nullptr);
  const TomlContext last = clutchopt::Element(top, *surfaces, 1, "surface");
  CHECK(InputErrorOf([&] { clutchopt::ArrayOfTables(TomlContext{second.table, "study.toml", "surface[2]"}, "scalar"); }) ==
        "study.toml:5: surface[2].scalar: expected [[surface[2].scalar]] tables");
  const toml::array& mixed = *second.table["mixed"].as_array();
  CHECK(InputErrorOf([&] { clutchopt::Element(last, mixed, 1, "mixed"); }) == "study.toml:6: surface[2].mixed[2]: expected a table");
}

TEST_CASE("TomlContext says command line for a node without a source line", "[toml_fields]") {
  toml::table root = toml::parse("[pareto]\nname = \"front\"\n", std::string_view("study.toml"));
  root["pareto"].as_table()->insert_or_assign("population", 3);  // as the runner sets --section values
  const TomlContext pareto{*root["pareto"].as_table(), "study.toml", "pareto[1]"};
  CHECK(InputErrorOf([&] { pareto.Integer("population", 8, 10000); }) ==
        "command line: pareto[1].population: 3 is out of range; allowed [8, 10000]");
}

}  // namespace studies_toml_fields_test
