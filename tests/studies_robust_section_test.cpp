// The [[robust]] section (studies/robust_section.hpp) through `clutchopt run`: a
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

#include "studies/input_error.hpp"
#include "studies/robust_section.hpp"
#include "studies/toml_fields.hpp"
#include "tests/run_command.hpp"
#include "tests/temporary_directory.hpp"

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
  CHECK(read("failure_probability = 1e-10").k_sd == Approx(6.3613409).epsilon(1e-6));  // Phi(-6.3613409) = 1e-10
  CHECK(read("failure_probability = 1e-12").k_sd == Approx(7.0344838).epsilon(1e-6));  // Phi(-7.0344838) = 1e-12
  CHECK(message("failure_probability = 9e-13") ==
        "study.toml:5: robust[1].failure_probability: 9e-13 is out of range; allowed [1e-12, 0.5]");
  CHECK(message("failure_probability = 1e-30") ==  // 1 - p = 1: the quantile would overflow
        "study.toml:5: robust[1].failure_probability: 1e-30 is out of range; allowed [1e-12, 0.5]");
  CHECK(read("failure_probability = 0.01").k_sd == Approx(2.3263479).epsilon(1e-6));
  CHECK(message("failure_probability = \"1%\"") == "study.toml:5: robust[1].failure_probability: expected a number");
}

}  // namespace studies_robust_section_test
