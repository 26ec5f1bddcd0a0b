// studies/io/setting_fields.hpp: a field list read from a study table with the messages its
// header documents (out of range with the allowed range and unit, open bounds, a choice not
// among the values, a required key missing, an unknown key), the defaults kept for absent
// keys, CheckOptionSetting's "--flag VALUE: allowed RANGE", and ParameterRange in mm.
#include <catch2/catch.hpp>

#include <array>
#include <optional>
#include <stdexcept>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/toml_fields.hpp"

namespace studies_setting_fields_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

enum class Shape { square, round };
inline constexpr std::array<const char*, 2> kShapeNames = {"square", "round"};
inline constexpr std::array<const char*, 3> kMethodNames = {"full-factorial", "latin-hypercube", "sobol"};

struct TestSettings {
  int population = 100;
  double duration_s = 0.8;
  std::optional<double> limit_N;
  bool verbose = false;
  std::string method = "sobol";
  Shape shape = Shape::square;
  std::string name;
};

constexpr auto kTestFields = [](TestSettings& s, auto&& visit) {
  visit(s.population, SettingInfo{"population", "", 8, 10000});
  visit(s.duration_s, SettingInfo{"duration_s", "s", 0.0, 100.0, true});
  visit(s.limit_N, SettingInfo{"limit_N", "N", 0.0, 1e5, false, true});
  visit(s.verbose, SettingInfo{.key = "verbose"});
  visit(s.method, SettingInfo{.key = "method", .values = kMethodNames});
  visit(s.shape, SettingInfo{.key = "shape", .values = kShapeNames});
  visit(s.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
};

std::string SettingErrorOf(const std::string& text) {
  const toml::table root = toml::parse(text, std::string_view("study.toml"));
  const TomlContext c{root, "study.toml", "pareto[1]"};
  TestSettings settings;
  try {
    ReadSettings(c, settings, kTestFields, {"extra"});
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST_CASE("ReadSettings reads present keys and keeps the defaults of absent ones", "[setting_fields]") {
  const toml::table root = toml::parse("name = \"a\"\npopulation = 40\nlimit_N = 99999\nshape = \"round\"\nextra = 1\n", std::string_view("study.toml"));
  TestSettings settings;
  ReadSettings(TomlContext{root, "study.toml", ""}, settings, kTestFields, {"extra"});
  CHECK(settings.name == "a");
  CHECK(settings.population == 40);
  CHECK(settings.limit_N == std::optional<double>(99999.0));
  CHECK(settings.shape == Shape::round);
  CHECK(settings.duration_s == 0.8);  // absent: the member's initialiser
  CHECK(settings.method == "sobol");
  CHECK_FALSE(settings.verbose);
}

TEST_CASE("ReadSettings messages name file line field and the allowed range", "[setting_fields]") {
  CHECK(SettingErrorOf("name = \"a\"\npopulation = 2\n") == "study.toml:2: pareto[1].population: 2 is out of range; allowed [8, 10000]");
  CHECK(SettingErrorOf("name = \"a\"\n\nduration_s = 0\n") == "study.toml:3: pareto[1].duration_s: 0 is out of range; allowed (0, 100] s");
  CHECK(SettingErrorOf("name = \"a\"\nduration_s = 100\n").empty());  // the closed upper end
  CHECK(SettingErrorOf("name = \"a\"\nlimit_N = 1e5\n") == "study.toml:2: pareto[1].limit_N: 100000 is out of range; allowed [0, 100000) N");
  CHECK(SettingErrorOf("name = \"a\"\nmethod = \"grid\"\n") ==
        "study.toml:2: pareto[1].method: 'grid'; expected full-factorial, latin-hypercube or sobol");
  CHECK(SettingErrorOf("name = \"a\"\nshape = \"oval\"\n") == "study.toml:2: pareto[1].shape: 'oval'; expected square or round");
  CHECK(SettingErrorOf("population = 40\n") == "study.toml:1: pareto[1].name: missing; a string is required");
  CHECK(SettingErrorOf("name = \"a\"\npopulaton = 40\n") ==
        "study.toml:2: pareto[1].populaton: unknown key; expected one of: extra, population, duration_s, limit_N, verbose, "
        "method, shape, name");
  CHECK(SettingErrorOf("name = \"a\"\npopulation = 40.5\n") ==
        "study.toml:2: pareto[1].population: expected an integer (without a decimal point or exponent)");
}

TEST_CASE("CheckOptionSetting checks a command-line value against the same entry", "[setting_fields]") {
  CHECK_NOTHROW(CheckOptionSetting<TestSettings>(kTestFields, "population", 8, "--population"));
  CHECK_THROWS_WITH(CheckOptionSetting<TestSettings>(kTestFields, "population", 10001, "--population"),
                    "--population 10001: allowed [8, 10000]");
  CHECK_THROWS_WITH(CheckOptionSetting<TestSettings>(kTestFields, "population", 9.5, "--population"),
                    "--population 9.5: allowed [8, 10000]");  // not an integer
  CHECK_THROWS_WITH(CheckOptionSetting<TestSettings>(kTestFields, "duration_s", 0, "--duration"), "--duration 0: allowed (0, 100] s");
  CHECK_THROWS_AS(CheckOptionSetting<TestSettings>(kTestFields, "nothing", 1, "--x"), std::logic_error);
}

TEST_CASE("SettingKeys and FieldInfoOf list the entries", "[setting_fields]") {
  CHECK(SettingKeys<TestSettings>(kTestFields, {"a"}) ==
        std::vector<std::string>{"a", "population", "duration_s", "limit_N", "verbose", "method", "shape", "name"});
  CHECK(FieldInfoOf<TestSettings>(kTestFields, "duration_s").upper == 100.0);
  CHECK(setting_fields::AllowedRange(FieldInfoOf<TestSettings>(kTestFields, "limit_N"), false) == "[0, 100000) N");
  CHECK_THROWS_AS(FieldInfoOf<TestSettings>(kTestFields, "nothing"), std::logic_error);
  CHECK(setting_fields::ChoiceList(kShapeNames) == "square or round");
}

TEST_CASE("ParameterRange shows and checks a value in millimetres", "[setting_fields]") {
  const ParameterRange range{1e-4, 1.0, "mm", 1e-3};  // [0.1 mm, 1000 mm] in SI metres
  CHECK(range.Allowed() == "[0.1, 1000] mm");
  CHECK(range.Contains(1000.0));
  CHECK_FALSE(range.Contains(1200.0));
  CHECK(range.ToSI(1000.0) == 1.0);  // an end as shown maps to the end itself
  CHECK(range.ToSI(0.1) == 1e-4);
  CHECK(range.ToSI(30.0) == Approx(0.03).epsilon(1e-15));
  const toml::table root = toml::parse("[doe]\nto = 1200\n", std::string_view("study.toml"));
  const TomlContext c{*root["doe"].as_table(), "study.toml", "doe[1].factors[1]"};
  CHECK_THROWS_WITH(CheckParameterValue(c, "to", 1200.0, range),
                    "study.toml:2: doe[1].factors[1].to: 1200 mm is out of range; allowed [0.1, 1000] mm");
  CHECK_THROWS_WITH(CheckParameterOption("--shift-set lever.l1_mm=0", 0.0, range), "--shift-set lever.l1_mm=0: allowed [0.1, 1000] mm");
  CHECK(ParameterRange{0.0, 2.0, "1", 1.0}.Allowed() == "[0, 2]");  // dimensionless: no unit shown
}

}  // namespace studies_setting_fields_test
