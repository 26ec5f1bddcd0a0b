// The [[robust]] section (studies/kinds/robust_section.hpp) through `clutchopt run`: a
// one-variable robust sizing whose optimum has a closed form in the written sample set,
// seeded determinism (the same seed twice gives the same files' numbers; another seed
// other samples), and bad specs: exit 2, one file:line: field message, nothing written.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/io/input_error.hpp"
#include "studies/kinds/robust_section.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_robust_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

const char* kHead = R"(name = "robust_test"
[[robust]]
name = "aid"
samples = 24
k_sd = 2.0
objective_k_sd = 0.0
validation_samples = 200
validation_seed = 9
tolerances = [ { parameter = "spring.preload", sd = 80.0 } ]
sampling = "latin-hypercube"
seed = 4
)";

// Largest aid at the target with the fail-safe margin there ≥ 200 N, the preload the only
// variable: the margin is linear in Fp (eq. 35), so the robust optimum is the nominal one
// moved by −(mean + κ sd) of the preload offsets.
const char* kSizing = R"([robust.sizing]
name = "nominal"
solvers = ["ipopt", "slsqp"]
[robust.sizing.objective]
measure = "at_target"
quantity = "aiding_force_N"
sense = "maximize"
[[robust.sizing.variable]]
parameter = "spring.preload"
lower = 100.0
upper = 20000.0
[[robust.sizing.constraint]]
name = "fail_safe_at_target"
quantity = "fail_safe_margin_N"
over = "target"
at_least = 200.0
)";

testing::CommandResult Run(const std::filesystem::path& folder, const std::string& study, const std::string& out) {
  std::ofstream(folder / "study.toml") << study;
  return testing::RunCommand(testing::ShellQuote(CLUTCHOPT_EXECUTABLE) + " run study.toml --out " + out, folder);
}

nlohmann::json Summary(const std::filesystem::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::vector<double> Column(const std::filesystem::path& csv, const std::string& name) {
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  std::stringstream h(line);
  for (std::string cell; std::getline(h, cell, ',');) header.push_back(cell);
  const auto index = static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  REQUIRE(index < header.size());
  std::vector<double> values;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::stringstream row(line);
    std::string cell;
    for (std::size_t k = 0; k <= index; ++k) std::getline(row, cell, ',');
    values.push_back(std::stod(cell));
  }
  return values;
}

}  // namespace

TEST_CASE("[[robust]]: the robust optimum of a one-variable sizing in closed form, and determinism", "[studies][robust]") {
  const testing::TemporaryDirectory folder("robust_section");
  const auto first = Run(folder.path(), std::string(kHead) + kSizing, "one");
  REQUIRE_FALSE(first.signalled);
  REQUIRE(first.exit_code == 0);
  const auto summary = Summary(folder / "one/aid/summary.json");
  const double nominal = summary["nominal_results"][0]["variables"][0]["value"].get<double>();
  const double robust = summary["robust_results"][0]["variables"][0]["value"].get<double>();
  // Closed form in the written samples: x* = x_nominal − mean(δ) − κ sd(δ), δ = Fp_s − Fp0.
  const auto preload = Column(folder / "one/aid/samples.csv", "spring.preload_N");
  REQUIRE(preload.size() == 24);
  double mean = 0.0, squares = 0.0;
  for (double v : preload) mean += (v - 3500.0) / 24.0;
  for (double v : preload) squares += (v - 3500.0 - mean) * (v - 3500.0 - mean);
  const double sd = std::sqrt(squares / 23.0);
  CHECK(sd == Approx(80.0).epsilon(0.25));
  CHECK(robust == Approx(nominal - mean - 2.0 * sd).epsilon(1e-6));
  CHECK(summary["robust_results"][1]["variables"][0]["value"].get<double>() == Approx(robust).epsilon(1e-6));  // SLSQP agrees
  // Fresh samples: the nominal optimum sits on the limit (about half fail), the robust one
  // two sd inside (about 2 % fail).
  const double p_nominal = summary["nominal_fresh"]["probability_of_failure_any_limit"]["probability"].get<double>();
  const double p_robust = summary["robust_fresh"]["probability_of_failure_any_limit"]["probability"].get<double>();
  CHECK(p_nominal == Approx(0.5).margin(0.1));
  CHECK(p_robust < 0.06);
  CHECK(summary["price_in_peak"].is_number());

  // The same seed again: the same numbers.
  const auto again = Run(folder.path(), std::string(kHead) + kSizing, "two");
  REQUIRE(again.exit_code == 0);
  const auto repeat = Summary(folder / "two/aid/summary.json");
  CHECK(repeat["robust_results"][0]["variables"] == summary["robust_results"][0]["variables"]);
  CHECK(repeat["robust_fresh"] == summary["robust_fresh"]);
  CHECK(repeat["nominal_fresh"] == summary["nominal_fresh"]);
  std::ifstream a(folder / "one/aid/samples.csv"), b(folder / "two/aid/samples.csv");
  CHECK(std::string(std::istreambuf_iterator<char>(a), {}) == std::string(std::istreambuf_iterator<char>(b), {}));
  // Another seed: other samples, another robust optimum.
  std::string other = std::string(kHead) + kSizing;
  other.replace(other.find("seed = 4"), 8, "seed = 5");
  REQUIRE(Run(folder.path(), other, "three").exit_code == 0);
  CHECK(Summary(folder / "three/aid/summary.json")["robust_results"][0]["variables"][0]["value"].get<double>() != robust);
}

TEST_CASE("[[robust]]: bad specs exit 2 with one file:line: field message and write nothing", "[studies][robust]") {
  const testing::TemporaryDirectory folder("robust_bad");
  struct Case {
    std::string from, to, expected;
  };
  const std::vector<Case> cases = {
      {"samples = 24", "samples = 1", "study.toml:4: robust[1].samples: 1 is out of range; allowed [2, 2000]"},
      {"k_sd = 2.0", "k_sd = -1.0", "study.toml:5: robust[1].k_sd: -1 is out of range; allowed [0, 10]"},
      {"k_sd = 2.0", "k_sd = 2.0\nfailure_probability = 0.01", "study.toml:6: robust[1].failure_probability: give k_sd or failure_probability, not both"},
      {"validation_seed = 9", "validation_seed = 4", "study.toml:8: robust[1].validation_seed: equals seed"},
      {"samples = 24", "samples = 24\nsample = 3", "study.toml:5: robust[1].sample: unknown key"},
      {"k_sd = 2.0", "k_sd = 2.0\nk_sd_by_constraint = { fail_safe = 1.0 }", "study.toml:6: robust[1].k_sd_by_constraint.fail_safe: no constraint of that name"},
      {"tolerances = [ { parameter = \"spring.preload\", sd = 80.0 } ]", "tolerances = [ { parameter = \"spring.prelod\", sd = 80.0 } ]",
       "study.toml:9: robust[1].tolerances"},
      {"at_least = 200.0", "at_least = 200.0\nat_most = 300.0", "robust[1].sizing.constraint[1]: give exactly one of at_least or at_most"},
      {kSizing, "", "study.toml:2: robust[1].sizing: missing"},
      {"k_sd = 2.0", "k_sd = 2.0\nconfidence = 0.9", "study.toml:6: robust[1].confidence: belongs to a failure target; give failure_probability"},
      {"k_sd = 2.0", "failure_probability = 0.05\nconfidence = 1.0", "study.toml:6: robust[1].confidence: 1 is out of range; allowed [0.5, 0.9999]"},
      {"k_sd = 2.0", "failure_probability = 0.05\ncalibration_seed = 9",
       "study.toml:6: robust[1].calibration_seed: 9 equals seed or validation_seed; the calibration samples need a seed of their own"},
      {"k_sd = 2.0", "failure_probability = 0.001",
       "study.toml:7: robust[1].validation_samples: 200 fresh samples cannot certify failure_probability 0.001 at confidence 0.95 even "
       "with no failure; at least 2995 are needed"},
      {"k_sd = 2.0", "failure_probability = 0.05\ncalibration_samples = 100",
       "study.toml:6: robust[1].calibration_samples: 100 calibration samples cannot show the aimed failure probability"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.to);
    std::string study = std::string(kHead) + kSizing;
    const auto at = study.find(c.from);
    REQUIRE(at != std::string::npos);
    study.replace(at, c.from.size(), c.to);
    const auto result = Run(folder.path(), study, "out");
    CHECK_FALSE(result.signalled);
    CHECK(result.exit_code == 2);
    CHECK(result.stderr_text.find(c.expected) != std::string::npos);
    CHECK(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n') == 1);
    CHECK_FALSE(std::filesystem::exists(folder / "out"));
  }
}

TEST_CASE("[[robust]] failure_probability from a field list: 1e-12 <= p <= 0.5, each end, just outside refused", "[studies][robust]") {
  // The range as docs/robust-sizing.md gives it, written here independently; k_sd = Phi^-1(1 - p).
  const auto read = [](const std::string& setting) {
    std::string study = std::string(kHead) + kSizing;
    study.replace(study.find("k_sd = 2.0"), 10, setting);
    if (setting.find("validation_samples") != std::string::npos) study.replace(study.find("validation_samples = 200\n"), 25, "");
    const toml::table root = toml::parse(std::string_view(study), std::string_view("study.toml"));
    return ReadRobustSpec(TomlContext{*root["robust"][0].as_table(), "study.toml", "robust[1]"});
  };
  const auto message = [&](const std::string& setting) {
    try {
      read(setting);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  CHECK(message("failure_probability = 0") == "study.toml:5: robust[1].failure_probability: 0 is out of range; allowed [1e-12, 0.5]");
  CHECK(message("failure_probability = 0.5000001") ==
        "study.toml:5: robust[1].failure_probability: 0.5000001 is out of range; allowed [1e-12, 0.5]");
  CHECK(message("failure_probability = -0.01") == "study.toml:5: robust[1].failure_probability: -0.01 is out of range; allowed [1e-12, 0.5]");
  CHECK(read("failure_probability = 0.5").k_sd == Approx(0.0).margin(1e-12));
  // In range, but a target of 1e-10 or 1e-12 cannot be certified by Monte Carlo samples:
  // 0 failures of n show p at 95 % only from n = ln 0.05 / ln(1 - p) on (about 3 / p).
  CHECK(message("failure_probability = 1e-10") ==
        "study.toml:7: robust[1].validation_samples: 200 fresh samples cannot certify failure_probability 1e-10 at "
        "confidence 0.95 even with no failure; at least 29957322735 are needed");
  CHECK(message("failure_probability = 1e-12").find("robust[1].validation_samples: 200 fresh samples cannot certify") != std::string::npos);
  CHECK(message("failure_probability = 0.01").find("at least 299 are needed") != std::string::npos);
  CHECK(message("failure_probability = 9e-13") ==
        "study.toml:5: robust[1].failure_probability: 9e-13 is out of range; allowed [1e-12, 0.5]");
  CHECK(message("failure_probability = 1e-30") ==  // 1 - p = 1: the quantile would overflow
        "study.toml:5: robust[1].failure_probability: 1e-30 is out of range; allowed [1e-12, 0.5]");
  CHECK(read("failure_probability = 0.01\nvalidation_samples = 4000\n").k_sd == Approx(2.3263479).epsilon(1e-6));
  CHECK(message("failure_probability = \"1%\"") == "study.toml:5: robust[1].failure_probability: expected a number");
}

namespace {

// A failure target on the one-variable sizing: the preload uniform within ±200 N, so the
// margin at the target fails exactly when the offset δ exceeds t = x_nominal − x and, in
// closed form, P(fail) = (200 − t) / 400 for |t| ≤ 200 N.
void Replace(std::string& text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  text.replace(at, from.size(), to);
}

std::string TargetStudy() {
  std::string study = std::string(kHead) + kSizing;
  Replace(study, "k_sd = 2.0", "failure_probability = 0.05\nconfidence = 0.95\ncalibration_samples = 1000\ncalibration_seed = 5");
  Replace(study, "validation_samples = 200", "validation_samples = 2000");
  Replace(study, "{ parameter = \"spring.preload\", sd = 80.0 }", "{ parameter = \"spring.preload\", plus_minus = 200.0 }");
  return study;
}

}  // namespace

TEST_CASE("[[robust]] failure target: k_sd corrected on calibration samples, certified on fresh ones (closed form)", "[studies][robust][target]") {
  const testing::TemporaryDirectory folder("robust_target");
  const auto run = Run(folder.path(), TargetStudy(), "out");
  REQUIRE_FALSE(run.signalled);
  INFO(run.stderr_text);
  REQUIRE(run.exit_code == 0);
  const auto summary = Summary(folder / "out/aid/summary.json");
  const double nominal = summary["nominal_results"][0]["variables"][0]["value"].get<double>();
  const double robust = summary["robust_results"][0]["variables"][0]["value"].get<double>();
  const double probability = (200.0 - (nominal - robust)) / 400.0;
  CHECK(probability <= 0.05);
  CHECK(probability > 0.005);  // the calibration aims at 25 of 1000 (2.5 %), not at 0
  const auto& target = summary["target"];
  CHECK(target["met"].get<bool>());
  // scipy, as in tests/optimize/robust_sizing_test.cpp: k_max for M = 2000, α = 5 %, c = 95 %; k_aim for
  // C = 1000 and p_aim = 0.0348759.
  CHECK(target["most_certified_failures"].get<int>() == 83);
  CHECK(target["most_calibration_failures"].get<int>() == 25);
  CHECK(target["certification_sampling"] == "plain");
  CHECK(summary["requirements_not_met"].empty());
  // The certificate's count is the fresh samples' own: validation.csv's robust block.
  const auto margins = Column(folder / "out/aid/validation.csv", "worst_fail_safe_at_target_fail_safe_margin_N");
  REQUIRE(margins.size() == 4000);
  int failures = 0;
  for (std::size_t s = 2000; s < 4000; ++s) failures += margins[s] < 200.0 ? 1 : 0;
  REQUIRE(target["certificate"].size() == 1);
  const auto& limit = target["certificate"][0];
  CHECK(limit["failures"].get<int>() == failures);
  CHECK(limit["samples"].get<int>() == 2000);
  CHECK(limit["upper_bound"].get<double>() <= 0.05);
  CHECK(limit["met"].get<bool>());
  CHECK(std::filesystem::exists(folder / "out/aid/calibration.csv"));
  CHECK(run.stderr_text.find("fail_safe_at_target: " + std::to_string(failures) + " of 2000 fresh samples fail") != std::string::npos);
}

TEST_CASE("[[robust]] failure target that the design space cannot hold: everything written, exit 3", "[studies][robust][target]") {
  const testing::TemporaryDirectory folder("robust_target_unmet");
  // The preload may not go below x_nominal − 100 N, where P(fail) = 25 % in closed form, so no
  // feasible design holds the limit at 5 % (the nominal problem stays feasible).
  const auto first = Run(folder.path(), TargetStudy(), "met");
  REQUIRE(first.exit_code == 0);
  const double nominal = Summary(folder / "met/aid/summary.json")["nominal_results"][0]["variables"][0]["value"].get<double>();
  std::string study = TargetStudy();
  Replace(study, "lower = 100.0", "lower = " + std::to_string(nominal - 100.0));
  const auto run = Run(folder.path(), study, "unmet");
  REQUIRE_FALSE(run.signalled);
  CHECK(run.exit_code == 3);
  CHECK(run.stderr_text.find("clutchopt: not met: aid: calibration: the robust problem with the corrected k_sd has no feasible design") !=
        std::string::npos);
  CHECK(run.stderr_text.find("exit code 3") != std::string::npos);
  const auto summary = Summary(folder / "unmet/aid/summary.json");
  CHECK_FALSE(summary["target"]["met"].get<bool>());
  CHECK_FALSE(summary["requirements_not_met"].empty());
  CHECK(Summary(folder / "unmet/summary.json")["requirements_not_met"].size() == summary["requirements_not_met"].size());
}

}  // namespace studies_robust_section_test
