// The [[pareto]] section kind through the `clutchopt` executable: a small front of peak
// engaging torque against the least fail-safe margin, both methods; every front point
// feasible and non-dominated; the epsilon-constraint anchors bounding the front; --jobs 2
// giving the files of --jobs 1; the NSGA-II seed deciding its front; and bad specs refused
// with exit code 2, one file:line:field message and nothing written.
#include "studies/kinds/pareto_section.hpp"

#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/diaphragm.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_pareto_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CommandResult, ReadTextFile, RunClutchopt, TemporaryDirectory

namespace {

// Line 1 is the first line of the string.
const std::string kStudy = R"(name = "pareto_test"
[[pareto]]
name = "front"
diaphragm = "upward"
travel_points = 11
methods = ["epsilon_constraint", "nsga2"]
[[pareto.objective]]
quantity = "peak_motor_torque_engaging_Nm"
sense = "minimize"
[[pareto.objective]]
quantity = "min_fail_safe_margin_N"
sense = "maximize"
travel_from_mm = 1.6
[pareto.epsilon_constraint]
solver = "slsqp"
points = 5
[pareto.nsga2]
population = 12
generations = 4
seed = SEED
[[pareto.variable]]
parameter = "spring.preload"
lower = 500.0
upper = 8000.0
[[pareto.variable]]
parameter = "lever.spring_attachment_arm"
lower = 0.010
upper = 0.060
[[pareto.constraint]]
name = "spring_compressed"
quantity = "spring_force_N"
over = "travel"
at_least = 100.0
[[pareto.constraint]]
name = "stroke"
quantity = "motor_angle_rad"
over = "target"
at_most = 40.0
)";

std::string Study(const std::string& seed = "1") {
  std::string text = kStudy;
  text.replace(text.find("SEED"), 4, seed);
  return text;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::vector<std::vector<std::string>> Csv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    std::string cell;
    while (std::getline(s, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t Column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  FAIL("no column " << name);
  return 0;
}

}  // namespace

TEST_CASE("a pareto section writes feasible, non-dominated fronts of both methods", "[pareto]") {
  const TemporaryDirectory folder("pareto_run");
  std::ofstream(folder.path() / "study.toml") << Study();
  const CommandResult run = RunClutchopt("run study.toml --out out --jobs 1 --no-progress", folder.path());
  REQUIRE(run.exit_code == 0);
  const fs::path out = folder.path() / "out" / "front";
  for (const char* file : {"front.csv", "front_epsilon_constraint.csv", "front_nsga2.csv", "markers.csv", "front.gp",
                           "front.png", "front.svg", "summary.json"})
    CHECK(fs::exists(out / file));
  const auto summary = nlohmann::json::parse(ReadTextFile(out / "summary.json"));
  const auto& methods = summary["methods"];
  CHECK(methods["epsilon_constraint"]["cases"].get<int>() == 2 + 5);
  CHECK(methods["nsga2"]["cases"].get<int>() == 12 * 5);
  CHECK(methods["nsga2"]["model_evaluations"].get<int>() == 12 * 5);
  const double best = summary["best_known_front"]["hypervolume"].get<double>();
  CHECK(best > 0.0);
  for (const char* m : {"epsilon_constraint", "nsga2"}) {
    CHECK(methods[m]["hypervolume"].get<double>() <= best * (1 + 1e-12));
    CHECK(methods[m]["hypervolume_ratio_to_best_known"].get<double>() > 0.5);
  }
  const auto anchors = methods["epsilon_constraint"]["single_objective_optima"];
  REQUIRE(anchors.size() == 2);
  const double least_torque = anchors[0]["objectives"]["peak_motor_torque_engaging_Nm"].get<double>();
  const double most_margin = anchors[1]["objectives"]["min_fail_safe_margin_N"].get<double>();

  const auto rows = Csv(out / "front.csv");
  REQUIRE(rows.size() >= 3);
  const auto& header = rows[0];
  const std::size_t torque = Column(header, "peak_motor_torque_engaging_Nm"), margin = Column(header, "min_fail_safe_margin_N");
  const std::size_t spring = Column(header, "margin.spring_compressed_N"), stroke = Column(header, "margin.stroke_rad");
  // NSGA-II's front polished: one solve per point found, each reported point moved or kept.
  const auto& polish = methods["nsga2"]["polish"];
  CHECK(polish["enabled"].get<bool>());
  CHECK(polish["cases"].get<int>() == polish["front_points_found"].get<int>());
  CHECK(polish["front_points_moved"].get<int>() + polish["front_points_kept"].get<int>() == methods["nsga2"]["front_points"].get<int>());
  CHECK(polish["front_points_moved"].get<int>() > 0);
  const std::size_t polished = Column(header, "polish"), moved_torque = Column(header, "moved.peak_motor_torque_engaging_Nm");
  const std::size_t moved_margin = Column(header, "moved.min_fail_safe_margin_N");
  for (std::size_t r = 1; r < rows.size(); ++r) {
    const double t = std::stod(rows[r][torque]), m = std::stod(rows[r][margin]);
    // A polished point is no worse than the point found in either objective, up to the
    // feasibility tolerance × scale (1e-6 × ~0.3 N*m, 1e-6 × ~100 N) PolishAccepted allows.
    if (rows[r][0] == "nsga2") CHECK((rows[r][polished] == "moved" || rows[r][polished] == "kept"));
    else CHECK(rows[r][polished] == "none");
    CHECK(std::stod(rows[r][moved_torque]) <= 1e-6);
    CHECK(std::stod(rows[r][moved_margin]) >= -1e-3);
    // Feasible: every group's least margin ≥ 0 (within the feasibility tolerance × scale).
    CHECK(std::stod(rows[r][spring]) >= -1e-3);
    CHECK(std::stod(rows[r][stroke]) >= -1e-3);
    // Inside the anchors' box: no point has less torque than the least-torque optimum or more
    // margin than the most-margin optimum (up to solver tolerance).
    CHECK(t >= least_torque * (1 - 1e-4));
    CHECK(m <= most_margin + 1e-3 * std::abs(most_margin));
    for (std::size_t q = 1; q < rows.size(); ++q) {
      if (q == r) continue;
      const double tq = std::stod(rows[q][torque]), mq = std::stod(rows[q][margin]);
      CHECK_FALSE((tq <= t && mq >= m && (tq < t || mq > m)));
    }
  }
}

// The review of 5085f33: with a diaphragm parameter among the variables the reach of the
// target varied by design and was checked for none, so the front held designs whose target
// lay past the valid travel, on the laws' extrapolation (a1 = 4.79e5 N/m, reaching about
// 3870 N, for a 4500 N target). Every front design now reaches it within the travel: Fn (16)
// is a1 times a function of the travel, so a1 >= 4500 N a1_0 / Fn_0(lp_max).
TEST_CASE("a pareto front with a diaphragm variable holds only designs that reach the target within the valid travel",
          "[pareto][reach]") {
  const TemporaryDirectory folder("pareto_reach");
  std::string study =
      Replace(Study(), "diaphragm = \"upward\"\n", "diaphragm = \"upward\"\ntarget_normal_force_N = 4500.0\n");
  study =
      Replace(study, "[[pareto.constraint]]\n",
              "[[pareto.variable]]\nparameter = \"diaphragm.normal_force_stiffness\"\nlower = 4.0e5\nupper = 6.0e5\n"
              "[[pareto.constraint]]\n");
  // 4500 N lies near the end of the 10 mm travel, about 50 rad of this lever's motor angle.
  study = Replace(study, "at_most = 40.0", "at_most = 60.0");
  std::ofstream(folder.path() / "study.toml") << study;
  const CommandResult run = RunClutchopt("run study.toml --out out --jobs 1 --no-progress", folder.path());
  INFO(run.stderr_text);
  REQUIRE(run.exit_code == 0);
  const clutchopt::ActuatorParams<double> p;  // the upward diaphragm's laws
  const double lp_max = p.diaphragm.valid_travel_max;
  const double least_stiffness =
      4500.0 * p.diaphragm.normal_force_stiffness / clutchopt::NormalForce(p.diaphragm, lp_max);
  const auto rows = Csv(folder.path() / "out" / "front" / "front.csv");
  REQUIRE(rows.size() > 2);
  const auto& header = rows[0];
  const std::size_t stiffness = Column(header, "diaphragm.normal_force_stiffness_N_m");
  const std::size_t reach = Column(header, "margin.target_within_valid_travel_m");
  for (std::size_t r = 1; r < rows.size(); ++r) {
    CAPTURE(r);
    auto diaphragm = p.diaphragm;
    diaphragm.normal_force_stiffness = std::stod(rows[r][stiffness]);
    CHECK(diaphragm.normal_force_stiffness >= least_stiffness * (1.0 - 1e-5));
    CHECK(clutchopt::NormalForce(diaphragm, lp_max) >= 4500.0 * (1.0 - 1e-5));
    CHECK(std::stod(rows[r][reach]) >= -2e-8);  // the feasibility tolerance 1e-6 of lp_max
  }
}

TEST_CASE("two jobs write the fronts of one job, and the seed decides the NSGA-II front", "[pareto]") {
  const TemporaryDirectory folder("pareto_jobs");
  std::ofstream(folder.path() / "study.toml") << Study();
  std::ofstream(folder.path() / "other_seed.toml") << Study("2");
  REQUIRE(RunClutchopt("run study.toml --out one --jobs 1 --no-progress", folder.path()).exit_code == 0);
  REQUIRE(RunClutchopt("run study.toml --out two --jobs 2 --no-progress", folder.path()).exit_code == 0);
  REQUIRE(RunClutchopt("run other_seed.toml --out seed2 --jobs 2 --no-progress", folder.path()).exit_code == 0);
  for (const char* file : {"front.csv", "front_epsilon_constraint.csv", "front_nsga2.csv", "markers.csv"}) {
    CAPTURE(file);
    const std::string one = ReadTextFile(folder.path() / "one" / "front" / file);
    CHECK(!one.empty());
    CHECK(one == ReadTextFile(folder.path() / "two" / "front" / file));
  }
  CHECK(ReadTextFile(folder.path() / "one" / "front" / "front_epsilon_constraint.csv") ==
        ReadTextFile(folder.path() / "seed2" / "front" / "front_epsilon_constraint.csv"));
  CHECK(ReadTextFile(folder.path() / "one" / "front" / "front_nsga2.csv") !=
        ReadTextFile(folder.path() / "seed2" / "front" / "front_nsga2.csv"));
}

namespace {

struct Bad {
  std::string what, text, expected;
};

/// Each study is refused: exit code 2, one line on stderr holding `expected`, nothing written.
void CheckRefused(const std::vector<Bad>& cases) {
  for (const auto& bad : cases) {
    CAPTURE(bad.what);
    const TemporaryDirectory folder("pareto_bad");
    std::ofstream(folder.path() / "study.toml") << bad.text;
    const CommandResult run = RunClutchopt("run study.toml --out out --no-progress", folder.path());
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.stderr_text, Catch::Contains(bad.expected));
    // One message: a single line on stderr.
    CHECK(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n') == 1);
    CHECK_FALSE(fs::exists(folder.path() / "out"));
  }
}

}  // namespace

TEST_CASE("bad pareto specs: exit code 2, one file:line:field message, nothing written", "[pareto]") {
  const std::string one_objective = Replace(Study(), "[[pareto.objective]]\nquantity = \"min_fail_safe_margin_N\"\nsense = \"maximize\"\ntravel_from_mm = 1.6\n", "");
  const std::vector<Bad> cases = {
      {"one objective", one_objective, "study.toml:7: pareto[1].objective: 1 given; allowed: 2 or 3"},
      {"unknown quantity", Replace(Study(), "\"min_fail_safe_margin_N\"", "\"fail_safety\""),
       "study.toml:11: pareto[1].objective[2].quantity: 'fail_safety' is no objective quantity"},
      {"objective also a constraint",
       Replace(Study(), "[[pareto.constraint]]\nname = \"stroke\"",
               "[[pareto.constraint]]\nname = \"fail_safe\"\nquantity = \"fail_safe_margin_N\"\nover = \"travel\"\nat_least = 50.0\n"
               "[[pareto.constraint]]\nname = \"stroke\""),
       "study.toml:11: pareto[1].objective[2].quantity: 'min_fail_safe_margin_N' is made of fail_safe_margin_N, which constraint "
       "'fail_safe' bounds"},
      {"empty bounds", Replace(Study(), "lower = 500.0\nupper = 8000.0", "lower = 500.0\nupper = 500.0"),
       "study.toml:24: pareto[1].variable[1].lower/pareto[1].variable[1].upper: need lower < upper"},
      {"peak maximised", Replace(Study(), "sense = \"minimize\"", "sense = \"maximize\""),
       "study.toml:9: pareto[1].objective[1].sense: peak_motor_torque_engaging_Nm can only be minimized"},
      {"population not a multiple of 4", Replace(Study(), "population = 12", "population = 10"),
       "study.toml:18: pareto[1].nsga2.population: 10 is no multiple of 4"},
      {"travel below 0 mm", Replace(Study(), "travel_from_mm = 1.6", "travel_from_mm = -0.1"),
       "study.toml:13: pareto[1].objective[2].travel_from_mm: -0.1 is out of range; allowed [0, 100] mm\n"},
      {"travel beyond 100 mm", Replace(Study(), "travel_from_mm = 1.6", "travel_from_mm = 100.1"),
       "study.toml:13: pareto[1].objective[2].travel_from_mm: 100.1 is out of range; allowed [0, 100] mm\n"},
  };
  CheckRefused(cases);
}

TEST_CASE("a pareto objective's travel_from_mm: each end of [0, 100] mm passes the range", "[pareto]") {
  // The range as docs/pareto.md gives it, written here independently; refused just outside above.
  const auto read = [](const std::string& text) {
    const std::string study = Replace(Study(), "travel_from_mm = 1.6", "travel_from_mm = " + text);
    const toml::table root = toml::parse(std::string_view(study), std::string_view("study.toml"));
    return clutchopt::ReadParetoSpec(clutchopt::TomlContext{*root["pareto"][0].as_table(), "study.toml", "pareto[1]"},
                                     clutchopt::ResolvedParameters{});
  };
  CHECK(read("0.0").design.objectives.at(1).travel_from == 0.0);
  // 100 mm is in the range; the problem then refuses it as beyond the target travel (a
  // cross-field rule of the built problem), not as out of range.
  CHECK_THROWS_WITH(read("100.0"), Catch::Contains("travel_from is beyond the target travel") && !Catch::Contains("out of range"));
}

TEST_CASE("the closed-loop front refuses a t90 objective without its range, before any work", "[pareto][closed_loop]") {
  // Line 1 is the first line of the string; the [[pareto]] table is on line 2.
  const std::string without_range = R"(name = "pareto_closed_loop_test"
[[pareto]]
name = "front"
[[pareto.objective]]
quantity = "peak_motor_power_W"
[[pareto.objective]]
quantity = "t90_s"
[pareto.co_design]
duration_s = 0.8
[[pareto.co_design.variable]]
parameter = "limits.current_limit"
lower = 1.0
upper = 8.0
[[pareto.co_design.scenario]]
diaphragm = "downward"
target_normal_force_N = 3000.0
)";
  const std::vector<Bad> cases = {
      {"no t90 range", without_range, "study.toml:2: pareto[1].t90_range_ms: missing; the t90_s objective needs the range"},
      {"t90 range beyond the window", Replace(without_range, "name = \"front\"\n", "name = \"front\"\nt90_range_ms = [400.0, 900.0]\n"),
       "study.toml:4: pareto[1].t90_range_ms: expected two numbers; allowed: [least, greatest] in ms with 0 < least < greatest < "
       "duration_s - step_time_s = 790 ms"},
      {"mixed with a quasi-static objective", Replace(without_range, "\"t90_s\"", "\"cycle_energy_J\""),
       "study.toml:7: pareto[1].objective[2].quantity: 'cycle_energy_J' mixes closed-loop and quasi-static objectives"},
      {"polishing asked for", Replace(without_range, "name = \"front\"\n", "name = \"front\"\nt90_range_ms = [400.0, 500.0]\n") +
                                  "[pareto.nsga2]\npolish = true\n",
       "study.toml:19: pareto[1].nsga2.polish: not for the closed-loop front (t90 has no gradient to polish with); allowed: false"},
  };
  CheckRefused(cases);
}

}  // namespace studies_pareto_section_test
