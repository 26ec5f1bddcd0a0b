// The [[montecarlo]] kind and its statistics: the mean and variance of a linear function of
// normal inputs (the spring force, eq. (11), at a fixed lever angle) against the analytic
// ones, a failure probability against the normal tail (the interval formulas themselves:
// tests/uq/montecarlo_statistics_test.cpp), the design taken from an optimisation's
// summary, and through the CLI: seeded
// determinism, --jobs 2 = --jobs 1, the products, bad specs (exit 2, one message, nothing written).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "studies/engine/record_stream.hpp"
#include "studies/io/csv_table.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/kinds/montecarlo_section.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_montecarlo_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;
using clutchopt::testing::ReadTextFile;

namespace {

MonteCarloSpec Read(const std::string& text) {
  const clutchopt::testing::StudySection section("[[montecarlo]]\nname = \"mc\"\n" + text, "/study/mc.toml");
  return ReadMonteCarloSpec(section.Context("montecarlo"), ResolvedParameters{});
}

std::vector<engine::CaseRecord> RunSerially(const engine::CaseSection& cases) {
  std::vector<engine::CaseRecord> records;
  for (std::int64_t id = 0; id < cases.CaseCount(); ++id) {
    engine::CaseRecord record;
    record.id = id;
    record.inputs = cases.CaseInputs(id);
    try {
      record.outputs = cases.Evaluate(id, record.inputs);
      record.done = true;
    } catch (const std::exception& error) {
      record.error = error.what();
    }
    records.push_back(record);
  }
  return records;
}

double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

const std::string kLinear =
    "samples = 4000\nseed = 11\n"
    "tolerances = [ { parameter = \"spring.preload\", sd = 50.0 }, { parameter = \"spring.stiffness\", sd = 2000.0 } ]\n"
    "outputs = [\"spring_force_N\"]\nat = { lever_angle_rad = 0.1 }\n";

// Δ = ls(θ) − (l2 − l0), eq. (12), at the default lever: Fs = Fp − Ks Δ, eq. (11).
double SpringDeflection(double angle) {
  const LeverParams<double> lever;
  const double l2 = lever.spring_pivot_distance, l0 = lever.spring_attachment_arm;
  return std::sqrt(l2 * l2 + l0 * l0 - 2.0 * l2 * l0 * std::cos(angle)) - (l2 - l0);
}

}  // namespace

TEST_CASE("montecarlo: mean and variance of a linear function of normal inputs equal the analytic ones", "[montecarlo]") {
  for (const char* sampling : {"plain", "latin-hypercube"}) {
    INFO(sampling);
    const MonteCarloSpec spec = Read(kLinear + "sampling = \"" + sampling + "\"\n");
    const auto records = RunSerially(*MakeMonteCarloCases(spec));
    const MonteCarloResults r = ComputeMonteCarloResults(spec, records);
    REQUIRE(r.done == 4000);
    const double delta = SpringDeflection(0.1);
    REQUIRE(delta > 0.0);
    const ActuatorParams<double> p;
    const double mean = p.spring.preload - p.spring.stiffness * delta;
    const double variance = 50.0 * 50.0 + delta * delta * 2000.0 * 2000.0;
    const auto& s = r.outputs[0];
    CHECK(std::abs(s.mean - mean) < 4.0 * s.mean_standard_error);
    CHECK(std::abs(s.standard_deviation - std::sqrt(variance)) < 4.0 * s.standard_deviation_standard_error);
    CHECK(s.mean_standard_error == Approx(std::sqrt(variance / 4000.0)).epsilon(0.05));
    // The median and the 95 % quantile against the normal's, within 4 standard errors.
    CHECK(std::abs(s.quantiles[2].value - mean) < 4.0 * s.quantiles[2].standard_error);
    CHECK(std::abs(s.quantiles[3].value - (mean + 1.6448536269514722 * std::sqrt(variance))) < 4.0 * s.quantiles[3].standard_error);
    // se of the median of a normal: sqrt(pi/2) sigma / sqrt(n). The estimate (the spacing of
    // the order statistics n/2 ± 1.96 sqrt(n/4), about 124 apart) scatters by 9 % of itself
    // (sd over 4000 numpy samples and over 400 Philox seeds alike), so within 30 % (3.3 sd);
    // the Philox draws of seed 11 give 0.80 of the value, the Mersenne Twister's were within 20 %.
    if (std::string(sampling) == "plain")
      CHECK(s.quantiles[2].standard_error == Approx(std::sqrt(std::acos(-1.0) / 2.0 * variance / 4000.0)).epsilon(0.3));
  }
}

TEST_CASE("montecarlo: the failure probability estimator against a normal tail probability", "[montecarlo]") {
  const double delta = SpringDeflection(0.1);
  const ActuatorParams<double> p;
  const double mean = p.spring.preload - p.spring.stiffness * delta, sd = std::sqrt(50.0 * 50.0 + delta * delta * 4e6);
  const double bound = mean - 1.5 * sd;  // P(Fs < bound) = Φ(−1.5) = 0.0668
  const MonteCarloSpec spec = Read(kLinear + "limits = [ { output = \"spring_force_N\", min = " + std::to_string(bound) + " } ]\n");
  const MonteCarloResults r = ComputeMonteCarloResults(spec, RunSerially(*MakeMonteCarloCases(spec)));
  REQUIRE(r.limits.size() == 1);
  const auto& e = r.limits[0];
  const double exact = NormalCdf(-1.5);
  CHECK(std::abs(e.probability - exact) < 4.0 * std::sqrt(exact * (1 - exact) / 4000.0));
  CHECK(e.clopper_pearson_lower < exact);
  CHECK(e.clopper_pearson_upper > exact);
  CHECK(e.wilson_lower < e.probability);
  CHECK(e.wilson_upper > e.probability);
}

TEST_CASE("montecarlo: above the cases.csv limit the products are the same and cases.csv is an export note", "[montecarlo]") {
  const MonteCarloSpec spec = Read(kLinear + "limits = [ { output = \"spring_force_N\", min = 7900.0 } ]\n");
  std::vector<engine::CaseRecord> records = RunSerially(*MakeMonteCarloCases(spec));
  std::reverse(records.begin(), records.end());  // the stream hands them by id whatever the order
  const clutchopt::testing::TemporaryDirectory folder("montecarlo_csv_limit");
  Json in_memory, streamed;
  {
    OutputDirectory out(folder / "result");
    in_memory = WriteMonteCarloProducts(spec, records, out, "all");                          // 4000 <= 100000: cases.csv
    streamed = WriteMonteCarloProducts(spec, engine::RecordsInMemory(records), out, "few", 3999);  // one case too many
    out.Commit();
  }
  const fs::path all = folder / "result/all", few = folder / "result/few";
  for (const char* file : {"statistics.csv", "limits.csv", "histograms.csv", "cdf.csv", "convergence.csv", "histograms.gp", "cdf.gp"}) {
    INFO(file);
    CHECK(ReadTextFile(all / file) == ReadTextFile(few / file));
  }
  CHECK(in_memory["statistics"] == streamed["statistics"]);
  CHECK(in_memory["limits"] == streamed["limits"]);
  const std::string cases_csv = ReadTextFile(all / "cases.csv");
  CHECK(std::count(cases_csv.begin(), cases_csv.end(), '\n') == 4001);
  CHECK_FALSE(fs::exists(all / kCasesCsvExportFile));
  CHECK_FALSE(in_memory.contains("cases_csv"));
  CHECK_FALSE(fs::exists(few / "cases.csv"));
  const std::string note = ReadTextFile(few / kCasesCsvExportFile);
  CHECK(note.find("not written for more than 3999 cases (this section has 4000)") != std::string::npos);
  CHECK(note.find("sqlite3 -header -csv ../cases.sqlite 'SELECT case_id, \"spring.preload_N\", \"spring.stiffness_N_m\", "
                  "\"spring_force_N\", status, error FROM cases WHERE section = '\\''few'\\'' ORDER BY case_id' > cases.csv") !=
        std::string::npos);
  CHECK(streamed["cases_csv"]["written"] == false);
  CHECK(streamed["files"][0] == "few/" + std::string(kCasesCsvExportFile));
  CHECK(in_memory["files"][0] == "all/cases.csv");
}

TEST_CASE("montecarlo: the design comes from an optimisation's summary", "[montecarlo]") {
  const std::string summary = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/optimize_sizing/summary.json";
  const MonteCarloSpec spec = Read(kLinear + "design_from = { summary = \"" + summary + "\", section = \"sizing_downward\" }\n");
  // Ipopt's optimum in the committed results (SLSQP's differs by 8e-9 relative, so 1e-12 tells
  // them apart; a regeneration of results/ moves it at rounding level only).
  CHECK(spec.design.params.spring.preload == Approx(1606.4687570535443).epsilon(1e-12));
  REQUIRE(spec.design.values.size() == 6);
  // Several optimize sections and none named: refused.
  CHECK_THROWS_WITH(Read(kLinear + "design_from = { summary = \"" + summary + "\" }\n"), Catch::Contains("several optimize sections"));
}

TEST_CASE("montecarlo through the CLI: seeded, --jobs 2 equals --jobs 1, bad specs refused", "[montecarlo]") {
  const clutchopt::testing::TemporaryDirectory folder("montecarlo");
  const std::string fit = std::string(CLUTCHOPT_SOURCE_DIR) + "/results/fit_diaphragms/downward_poly5/summary.json";
  const std::string study = "name = \"mc\"\ndiaphragm = \"downward\"\n[[montecarlo]]\nname = \"fail_safe\"\nsamples = 40\nsampling = \"sobol\"\n"
                            "diaphragm_fit = \"" + fit + "\"\n"
                            "tolerances = [ { parameter = \"spring.preload\", sd_percent = 2.0 } ]\n"
                            "outputs = [\"min_fail_safe_margin_N\", \"peak_motor_current_engaging_A\"]\n"
                            "limits = [ { output = \"min_fail_safe_margin_N\", min = 0.0 } ]\n";
  // "diaphragm" is a parameter-file key, not a study key: put it under [parameters].
  std::string text = study;
  text.replace(text.find("diaphragm = \"downward\"\n"), 23, "[parameters]\ndiaphragm = \"downward\"\n");
  // [parameters] must precede the array of tables; it does.
  std::ofstream(folder / "mc.toml") << text;
  auto run = [&](const std::string& arguments) {
    const auto result = clutchopt::testing::RunCommand("'" CLUTCHOPT_EXECUTABLE "' run mc.toml --no-progress " + arguments, folder.path());
    INFO(result.stderr_text);
    CHECK_FALSE(result.signalled);
    return result;
  };
  REQUIRE(run("--jobs 1 --out one").exit_code == 0);
  REQUIRE(run("--jobs 2 --out two").exit_code == 0);
  const std::string one = ReadTextFile(folder / "one/fail_safe/cases.csv"), two = ReadTextFile(folder / "two/fail_safe/cases.csv");
  CHECK(one == two);
  CHECK(ReadTextFile(folder / "one/fail_safe/statistics.csv") == ReadTextFile(folder / "two/fail_safe/statistics.csv"));
  CHECK(one.find("downward_poly5.c1_N") != std::string::npos);
  for (const char* file : {"limits.csv", "histograms.png", "cdf.png", "convergence.png", "summary.json"}) CHECK(fs::exists(folder / "one/fail_safe" / file));
  const Json summary = Json::parse(ReadTextFile(folder / "one/fail_safe/summary.json"));
  CHECK(summary["counts"]["done"].get<int>() + summary["counts"]["failed"].get<int>() == 40);

  // The export command of a section above the cases.csv limit, run on this study's database,
  // gives cases.csv's rows and columns (numbers to sqlite3's 15 significant digits).
  if (clutchopt::testing::RunCommand("command -v sqlite3").exit_code != 0) {
    WARN("sqlite3 is not installed: the export command of cases.csv.export.txt is not run");
  } else {
    const CsvTable written = ParseCsvTable(one);
    REQUIRE(written.columns.size() > 3);
    const std::vector<std::string> value_columns(written.columns.begin() + 1, written.columns.end() - 2);
    const std::string note = CasesCsvExportNote("fail_safe", 40, 10, value_columns, {});
    const std::size_t start = note.find("  sqlite3 "), end = note.find(" > cases.csv");
    REQUIRE(start != std::string::npos);
    REQUIRE(end != std::string::npos);
    const std::string command = note.substr(start + 2, end - start - 2) + " > exported.csv";
    std::ofstream(folder / "one/fail_safe/export.sh") << command << "\n";
    REQUIRE(clutchopt::testing::RunCommand("sh export.sh", folder / "one/fail_safe").exit_code == 0);
    const CsvTable exported = ParseCsvTable(ReadTextFile(folder / "one/fail_safe/exported.csv"));
    CHECK(exported.columns == written.columns);
    REQUIRE(exported.rows.size() == 40);
    REQUIRE(written.rows.size() == 40);
    for (std::size_t r = 0; r < 40; ++r) {
      CHECK(exported.rows[r][0] == written.rows[r][0]);
      for (std::size_t c = 1; c + 2 < written.columns.size(); ++c)
        CHECK(std::stod(exported.rows[r][c]) == Approx(std::stod(written.rows[r][c])).epsilon(1e-14));
      CHECK(exported.rows[r][written.columns.size() - 2] == "done");
    }
  }

  // Bad specs: exit 2, one line file:line: field, nothing written.
  for (const auto& [bad, expected] : std::vector<std::pair<std::string, std::string>>{
           {"samples = 40", "samples = 1"},
           {"{ parameter = \"spring.preload\", sd_percent = 2.0 }", "{ parameter = \"spring.prelaod\", sd_percent = 2.0 }"},
           {"min = 0.0", "min = 0.0, max = -1.0"},
       }) {
    std::string broken = text;
    broken.replace(broken.find(bad), bad.size(), expected);
    std::ofstream(folder / "bad.toml") << broken;
    const auto result = clutchopt::testing::RunCommand("'" CLUTCHOPT_EXECUTABLE "' run bad.toml --no-progress --out bad", folder.path());
    INFO(result.stderr_text);
    CHECK(result.exit_code == 2);
    CHECK(result.stderr_text.starts_with("clutchopt: error: bad.toml:"));
    CHECK(std::count(result.stderr_text.begin(), result.stderr_text.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(folder / "bad"));
  }
}

TEST_CASE("montecarlo samples from the field list: required, [2, 1000000], each end accepted, just outside refused", "[montecarlo]") {
  // The range as docs/montecarlo.md gives it, written here independently.
  const std::string rest = kLinear.substr(kLinear.find('\n') + 1);  // kLinear without its samples line
  auto message = [&](const std::string& samples) {
    try {
      Read(samples + rest);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  CHECK(Read("samples = 2\n" + rest).samples == 2);
  CHECK(Read("samples = 1000000\n" + rest).samples == 1000000);
  CHECK(message("samples = 1\n") == "/study/mc.toml:3: montecarlo[1].samples: 1 is out of range; allowed [2, 1000000]");
  CHECK(message("samples = 1000001\n") == "/study/mc.toml:3: montecarlo[1].samples: 1000001 is out of range; allowed [2, 1000000]");
  CHECK(message("samples = 2.0\n") == "/study/mc.toml:3: montecarlo[1].samples: expected an integer (without a decimal point or exponent)");
  CHECK(message("") == "/study/mc.toml:1: montecarlo[1].samples: missing; the number of samples is required, allowed [2, 1000000]");
}

TEST_CASE("a section's design values: the parameter's own range, in the key's unit, each end accepted", "[montecarlo]") {
  // spring.preload [0, 1e5] N, lever.piston_arm [1e-4, 1] m = [0.1, 1000] mm (model/spring.hpp,
  // model/lever.hpp), written here independently; the design table on line 3.
  auto message = [&](const std::string& design) {
    try {
      Read("design = { " + design + " }\n" + kLinear);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  CHECK(message("\"spring.preload\" = -0.5") == "/study/mc.toml:3: montecarlo[1].design.spring.preload: -0.5 N is out of range; allowed [0, 100000] N");
  CHECK(message("\"spring.preload\" = 100000.5") ==
        "/study/mc.toml:3: montecarlo[1].design.spring.preload: 100000.5 N is out of range; allowed [0, 100000] N");
  CHECK(message("\"lever.piston_arm_mm\" = 1000.5") ==
        "/study/mc.toml:3: montecarlo[1].design.lever.piston_arm_mm: 1000.5 mm is out of range; allowed [0.1, 1000] mm");
  CHECK(message("\"lever.piston_arm_mm\" = 0.05") ==
        "/study/mc.toml:3: montecarlo[1].design.lever.piston_arm_mm: 0.05 mm is out of range; allowed [0.1, 1000] mm");
  CHECK(Read("design = { \"spring.preload\" = 0.0 }\n" + kLinear).design.params.spring.preload == 0.0);
  CHECK(Read("design = { \"spring.preload\" = 100000.0 }\n" + kLinear).design.params.spring.preload == 100000.0);
  CHECK(Read("design = { \"lever.piston_arm_mm\" = 61.5 }\n" + kLinear).design.params.lever.piston_arm == 0.0615);
}

}  // namespace studies_montecarlo_section_test
