// [[sensitivity]]: the settings' ranges and a factor's spread, and through the CLI: sobol
// and local sections, --jobs 2 = --jobs 1 and bad specs (exit 2, one message, nothing
// written). The local sensitivities themselves: tests/analysis/local_sensitivity_test.cpp.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/kinds/sensitivity_section.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/range_edges.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_sensitivity_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;
using clutchopt::testing::ReadTextFile;

TEST_CASE("sensitivity through the CLI: sobol and local, --jobs 2 equals --jobs 1, bad specs refused", "[sensitivity]") {
  const clutchopt::testing::TemporaryDirectory folder("sensitivity");
  const std::string text =
      "name = \"sens\"\n[parameters]\ndiaphragm = \"downward\"\n"
      "[[sensitivity]]\nname = \"sobol\"\nmethod = \"sobol\"\nsamples = 16\nbootstrap = 20\n"
      "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 5.0 }, { parameter = \"lever.piston_arm_mm\", from = 58.0, to = 62.0 } ]\n"
      "outputs = [\"min_fail_safe_margin_N\", \"peak_motor_current_engaging_A\"]\n"
      "[[sensitivity]]\nname = \"local\"\nmethod = \"local\"\n"
      "factors = [ { parameter = \"spring.preload\" }, { parameter = \"diaphragm.piston_force_scale\" } ]\n"
      "outputs = [\"min_fail_safe_margin_N\", \"peak_motor_current_engaging_A\"]\n";
  std::ofstream(folder / "s.toml") << text;
  auto run = [&](const std::string& file, const std::string& arguments) {
    const auto result = clutchopt::testing::RunCommand("'" CLUTCHOPT_EXECUTABLE "' run " + file + " --no-progress " + arguments, folder.path());
    INFO(result.stderr_text);
    CHECK_FALSE(result.signalled);
    return result;
  };
  REQUIRE(run("s.toml", "--jobs 1 --out one").exit_code == 0);
  REQUIRE(run("s.toml", "--jobs 2 --out two").exit_code == 0);
  CHECK(ReadTextFile(folder / "one/sobol/cases.csv") == ReadTextFile(folder / "two/sobol/cases.csv"));
  CHECK(ReadTextFile(folder / "one/sobol/indices.csv") == ReadTextFile(folder / "two/sobol/indices.csv"));
  CHECK(ReadTextFile(folder / "one/local/sensitivities.csv") == ReadTextFile(folder / "two/local/sensitivities.csv"));
  const std::string cases = ReadTextFile(folder / "one/sobol/cases.csv");
  CHECK(std::count(cases.begin(), cases.end(), '\n') == 1 + 16 * 4);
  for (const char* file : {"sobol/indices.png", "local/tornado.png", "local/summary.json"}) CHECK(fs::exists(folder / "one" / file));

  for (const auto& [bad, replacement] : std::vector<std::pair<std::string, std::string>>{
           {"samples = 16", "samples = 16\ntrajectories = 4"},
           {"plus_minus_percent = 5.0", "plus_minus_percent = 5.0, from = 1.0"},
           {"{ parameter = \"diaphragm.piston_force_scale\" }", "{ parameter = \"controller.position_gain\", from = 1.0, to = 2.0 }"},
       }) {
    std::string broken = text;
    broken.replace(broken.find(bad), bad.size(), replacement);
    std::ofstream(folder / "bad.toml") << broken;
    const auto result = run("bad.toml", "--out bad");
    CHECK(result.exit_code == 2);
    CHECK(result.stderr_text.starts_with("clutchopt: error: bad.toml:"));
    CHECK(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(folder / "bad"));
  }
}

namespace {

// The message ReadSensitivitySpec gives for a [[sensitivity]] section, "" when accepted.
std::string SensitivityErrorOf(const std::string& text) {
  const clutchopt::testing::StudySection section(text);
  return clutchopt::testing::InputErrorOf([&] { ReadSensitivitySpec(section.Context("sensitivity"), ResolvedParameters{}); });
}

}  // namespace

TEST_CASE("each numeric [[sensitivity]] setting is refused just outside each end of its range and accepted just inside", "[sensitivity]") {
  // The ranges as the section's header documents them, written here independently of the code.
  const clutchopt::testing::RangeEdges ranges[] = {
      {"sobol", "samples", "1", "2", "100000", "100001", "[2, 100000]"},
      {"sobol", "bootstrap", "-1", "0", "10000", "10001", "[0, 10000]"},
      {"morris", "trajectories", "1", "2", "100000", "100001", "[2, 100000]"},
      {"morris", "levels", "1", "2", "100", "101", "[2, 100]"},
      {"sobol", "confidence", "0.4999999", "0.5", "0.9999", "0.99990001", "[0.5, 0.9999]"},
  };
  for (const clutchopt::testing::RangeEdges& range : ranges) {
    CAPTURE(range.key);
    const std::string sobol = std::string(range.table) == "sobol" ? "samples = 4\n" : "trajectories = 4\n";
    // The setting on line 4 (after the method's required count, unless it is that count).
    const auto section = [&](const std::string& value) {
      const bool is_count = std::string(range.key) == "samples" || std::string(range.key) == "trajectories";
      return std::string("[[sensitivity]]\nname = \"s\"\nmethod = \"") + range.table + "\"\n" + range.key + " = " + value + "\n" +
             (is_count ? "" : sobol) +
             "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 5.0 } ]\noutputs = [\"min_fail_safe_margin_N\"]\n";
    };
    for (const char* outside : {range.below, range.above})
      CHECK(SensitivityErrorOf(section(outside)) == std::string("study.toml:4: sensitivity[1].") + range.key + ": " + outside +
                                                        " is out of range; allowed " + range.allowed);
    CHECK(SensitivityErrorOf(section(range.lower)) == "");
    CHECK(SensitivityErrorOf(section(range.upper)) == "");
  }
  const std::string factors = "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 5.0 } ]\noutputs = [\"min_fail_safe_margin_N\"]\n";
  // A method's count is required; another method's settings are refused.
  CHECK(SensitivityErrorOf("[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\n" + factors) ==
        "study.toml:1: sensitivity[1].samples: missing; sobol needs N, the rows of Saltelli's scheme, allowed [2, 100000]");
  CHECK(SensitivityErrorOf("[[sensitivity]]\nname = \"s\"\nmethod = \"morris\"\n" + factors) ==
        "study.toml:1: sensitivity[1].trajectories: missing; morris needs r, the trajectories, allowed [2, 100000]");
  CHECK(SensitivityErrorOf("[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\nsamples = 4\nlevels = 4\n" + factors) ==
        "study.toml:5: sensitivity[1].levels: only method = \"morris\" takes levels");
  CHECK(SensitivityErrorOf("[[sensitivity]]\nname = \"s\"\nmethod = \"local\"\nbootstrap = 4\nfactors = [ { parameter = \"spring.preload\" } ]\n"
                           "outputs = [\"min_fail_safe_margin_N\"]\n") ==
        "study.toml:4: sensitivity[1].bootstrap: only method = \"sobol\" takes bootstrap");
  CHECK(SensitivityErrorOf("[[sensitivity]]\nname = \"s\"\nmethod = \"morris\"\ntrajectories = 4\nlevels = 3\n" + factors)
            .find("sensitivity[1].levels: 3 is odd") != std::string::npos);
}

TEST_CASE("a [[sensitivity]] factor's spread, from and to, and the seed: each end accepted, just outside refused", "[sensitivity]") {
  // Ranges as docs/sensitivity.md and the model's field lists give them, written here
  // independently: plus_minus (0, 1e12] in the factor's unit, plus_minus_percent (0, 100] %,
  // from and to the parameter's own range (spring.preload [0, 1e5] N; lever.piston_arm
  // [1e-4, 1] m = [0.1, 1000] mm), seed [0, 2^63 - 1]. The factor is on line 5.
  const auto section = [](const std::string& factor, const std::string& extra = "") {
    return "[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\nsamples = 4\nfactors = [ { " + factor + " } ]\n" + extra +
           "outputs = [\"min_fail_safe_margin_N\"]\n";
  };
  const std::string at = "study.toml:5: sensitivity[1].factors[1].";
  // plus_minus, in the unit of the factor (N; mm for a _mm name; none for the scale [1]).
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 0")) ==
        at + "plus_minus: 0 is out of range; allowed (0, 1000000000000] N");
  CHECK(SensitivityErrorOf(section("parameter = \"lever.piston_arm_mm\", plus_minus = 0")) ==
        at + "plus_minus: 0 is out of range; allowed (0, 1000000000000] mm");
  CHECK(SensitivityErrorOf(section("parameter = \"diaphragm.piston_force_scale\", plus_minus = -0.5")) ==
        at + "plus_minus: -0.5 is out of range; allowed (0, 1000000000000]");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1000000000001.0")) ==
        at + "plus_minus: 1000000000001 is out of range; allowed (0, 1000000000000] N");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1e-6")) == "");
  // The upper end passes the spread's range; the design value 3500 N -/+ 1e12 N then leaves the preload's.
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1e12")) ==
        at + "plus_minus: from = -999999996500 N is out of range; allowed [0, 100000] N");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 3500")) == "");  // from = 0 N, the lower end
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 3600")) ==
        at + "plus_minus: from = -100 N is out of range; allowed [0, 100000] N");
  // plus_minus_percent.
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus_percent = 0")) ==
        at + "plus_minus_percent: 0 is out of range; allowed (0, 100] %");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus_percent = 100.000001")) ==
        at + "plus_minus_percent: 100.000001 is out of range; allowed (0, 100] %");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus_percent = 100")) == "");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus_percent = 1e-9")) == "");
  CHECK(SensitivityErrorOf("[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\nsamples = 4\ndesign = { \"spring.preload\" = 60000.0 }\n"
                           "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 100 } ]\noutputs = [\"min_fail_safe_margin_N\"]\n") ==
        "study.toml:6: sensitivity[1].factors[1].plus_minus_percent: to = 120000 N is out of range; allowed [0, 100000] N");
  // from and to: the parameter's range, in the key's unit.
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", from = -0.001, to = 4000")) ==
        at + "from: -0.001 N is out of range; allowed [0, 100000] N");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", from = 3000, to = 100000.001")) ==
        at + "to: 100000.001 N is out of range; allowed [0, 100000] N");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", from = 0, to = 100000")) == "");
  CHECK(SensitivityErrorOf(section("parameter = \"lever.piston_arm_mm\", from = 0.099, to = 70")) ==
        at + "from: 0.099 mm is out of range; allowed [0.1, 1000] mm");
  CHECK(SensitivityErrorOf(section("parameter = \"lever.piston_arm_mm\", from = 50, to = 1000.001")) ==
        at + "to: 1000.001 mm is out of range; allowed [0.1, 1000] mm");
  CHECK(SensitivityErrorOf(section("parameter = \"lever.piston_arm_mm\", from = 0.1, to = 1000")) == "");
  CHECK(SensitivityErrorOf(section("parameter = \"diaphragm.piston_force_scale\", from = 0.5, to = 10.5")) ==
        at + "to: 10.5 is out of range; allowed [0, 10]");
  // seed: [0, 2^63 - 1] (a larger integer is no TOML integer).
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1", "seed = -1\n")) ==
        "study.toml:6: sensitivity[1].seed: -1 is out of range; allowed [0, 9223372036854775807]");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1", "seed = 0\n")) == "");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1", "seed = 9223372036854775807\n")) == "");
  CHECK(SensitivityErrorOf(section("parameter = \"spring.preload\", plus_minus = 1", "seed = 1.5\n")) ==
        "study.toml:6: sensitivity[1].seed: expected an integer (without a decimal point or exponent)");
}

}  // namespace studies_sensitivity_section_test
