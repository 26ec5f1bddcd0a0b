// Issue 25, item 4: the work a study asks for is estimated before its first case and bounded
// (studies/kinds/section_work.hpp, docs/reliability.md#bounded-work). The simulation
// estimates against the integrators' own step counts; every kind's estimate against a count
// made by hand from its section's numbers; every shipped study below the default limit with
// a margin; and through the CLI the three examples refused (exit 2, one message
// naming the file, the section, the estimate, the limit and the flag; nothing written), a
// study whose last section is too big running nothing, and the limit raised with --max-work.
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <tuple>
#include <utility>
#include <map>
#include <string>
#include <vector>

#include "optimize/pid_tuning.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/work_estimate.hpp"
#include "studies/kinds/fit_section.hpp"
#include "studies/kinds/report_section.hpp"
#include "studies/kinds/section_work.hpp"
#include "studies/section_kinds.hpp"
#include "studies/study_runner.hpp"
#include "tests/support/cli_scratch.hpp"
#include "tests/support/small_studies.hpp"

namespace studies_bounded_work_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt;
using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WaitForText, WriteTextFile

namespace {

// The 0 -> 3000 N step of the case outputs (analysis/case_outputs.cpp), duration_s long.
Scenario Step(double duration_s, double sample_interval_s) {
  return optimize::NormalForceStepScenario(0.01, duration_s, sample_interval_s, 3000.0);
}

// Every section's estimated work of a study file, by section name.
std::map<std::string, double> Works(const fs::path& study) {
  StudyOptions options;
  options.study_file = study.string();
  std::map<std::string, double> works;
  for (const auto& w : EstimateStudyWork(options)) works[w.folder] = w.work.model_evaluations;
  return works;
}

fs::path Shipped(const std::string& name) { return fs::path(CLUTCHOPT_SOURCE_DIR) / "studies" / name; }

const std::string kLimitHint = " a section may ask for (docs/reliability.md#bounded-work); nothing was run: reduce the "
                               "section, or raise the limit explicitly, e.g. --max-work ";

}  // namespace

TEST_CASE("an RK4 simulation's estimate is its counted steps plus its samples", "[reliability][work]") {
  const ForceAidedSystem<double> system;
  for (const double step_s : {1e-4, 2.5e-4, 2e-3}) {  // the last: longer than the sample interval
    INFO("rk4 step " << step_s << " s");
    const Trajectory<double> counted = SimulateFixedStep(system, Step(0.5, 1e-3), step_s);
    CHECK(SimulationSteps(0.5, 1e-3, true, step_s, 1e-8, 1e-10) == static_cast<double>(counted.steps));
    CHECK(SimulationSamples(0.5, 1e-3) == static_cast<double>(counted.time.size()));
    CHECK(SimulationWork(0.5, 1e-3, true, step_s, 1e-8, 1e-10) == static_cast<double>(counted.steps + counted.time.size()));
  }
  CHECK(SimulationSteps(0.8, 1e-3, true, 1e-12, 1e-8, 1e-10) == 8e11);  // the scenario: 8e11 steps a case
}

TEST_CASE("a CVODE simulation's estimate is above its counted steps and not absurdly so", "[reliability][work]") {
  const ForceAidedSystem<double> system;
  for (const double rtol : {1e-6, 1e-8}) {  // the case outputs' default and the simulation sections'
    AdaptiveOptions options;
    options.relative_tolerance = rtol;
    options.absolute_tolerance = rtol * 1e-2;
    const Trajectory<double> counted = SimulateAdaptive(system, Step(0.8, 1e-3), options);
    INFO("rtol " << rtol << ": CVODE took " << counted.steps << " steps");
    const double estimate = SimulationSteps(0.8, 1e-3, false, 0.0, rtol, rtol * 1e-2);
    CHECK(estimate == 4000.0);  // 0.8 s x kCvodeStepsPerSimulatedSecond
    CHECK(estimate >= static_cast<double>(counted.steps));
    CHECK(estimate <= 20.0 * static_cast<double>(counted.steps));
    CHECK(SimulationSamples(0.8, 1e-3) == static_cast<double>(counted.time.size()));
  }
}

TEST_CASE("the CVODE estimate grows as the tolerances tighten, by its documented law", "[reliability][work]") {
  // n(τ), τ = min(rtol, 100 atol): 5000 / s down to 1e-8, x (1e-8 / τ)^(1/4) down to 1e-11,
  // then x (1e-11 / τ) (simulate/work_estimate.hpp); the values by hand.
  CHECK(CvodeStepsPerSimulatedSecond(1e-2, 1e-4) == 5000.0);
  CHECK(CvodeStepsPerSimulatedSecond(1e-8, 1e-10) == 5000.0);
  CHECK(CvodeStepsPerSimulatedSecond(1e-10, 1.0) == Approx(5000.0 * std::sqrt(10.0)).epsilon(1e-12));
  CHECK(CvodeStepsPerSimulatedSecond(1e-11, 1e-13) == Approx(5000.0 * std::pow(1000.0, 0.25)).epsilon(1e-12));
  const double at_floor = 5000.0 * std::pow(1000.0, 0.25) * 1000.0;  // τ = 1e-14, the keys' floor
  CHECK(CvodeStepsPerSimulatedSecond(1e-14, 1e-16) == Approx(at_floor).epsilon(1e-12));
  CHECK(CvodeStepsPerSimulatedSecond(1e-14, 1e-8) == Approx(at_floor).epsilon(1e-12));  // rtol the tighter
  CHECK(CvodeStepsPerSimulatedSecond(1e-6, 1e-16) == Approx(at_floor).epsilon(1e-12));  // atol the tighter
  CHECK(SimulationSteps(10.0, 1e-3, false, 0.0, 1e-14, 1e-16) == std::ceil(10.0 * at_floor));
  CHECK(SimulationSteps(10.0, 1e-3, true, 1e-4, 1e-14, 1e-16) == 100000.0);  // RK4 ignores them
  CHECK(CvodeStepsPerSimulatedSecond(0.0, 1e-8) == HUGE_VAL);
}

TEST_CASE("the CVODE estimate is above CVODE's count at every tolerance the keys allow", "[reliability][work]") {
  // The doe_sizing step with the default design, rtol 1e-2 .. 1e-14 (atol = rtol / 100, the
  // defaults' ratio), then atol alone down to its floor 1e-16. Measured (docs/reliability.md):
  // 152 .. 13396 steps; the worst of 32 designs and Fig. 20's run are in the table there.
  const ForceAidedSystem<double> system;
  std::vector<std::pair<double, double>> tolerances;
  for (int e = 2; e <= 14; ++e) tolerances.push_back({std::pow(10.0, -e), std::pow(10.0, -e - 2)});
  for (const double atol : {1e-2, 1e-12, 1e-16}) tolerances.push_back({1e-6, atol});
  for (const auto& [rtol, atol] : tolerances) {
    AdaptiveOptions options;
    options.relative_tolerance = rtol;
    options.absolute_tolerance = atol;
    options.record_states = false;
    const Trajectory<double> counted = SimulateAdaptive(system, Step(0.8, 1e-3), options);
    const double estimate = SimulationSteps(0.8, 1e-3, false, 0.0, rtol, atol);
    INFO("rtol " << rtol << ", atol " << atol << ": CVODE took " << counted.steps << " steps, estimated " << estimate);
    CHECK(estimate >= 1.5 * static_cast<double>(counted.steps));
  }
}

TEST_CASE("every built-in kind estimates its work", "[reliability][work]") {
  for (const auto& [key, kind] : BuiltInSectionKinds()) {
    INFO(key);
    CHECK(kind.estimates_work());
  }
}

TEST_CASE("each kind's estimate against a count by hand from the shipped studies", "[reliability][work]") {
  // [[surface]]: x.points x y.points (studies/fig13.toml).
  const auto fig13 = Works(Shipped("fig13.toml"));
  CHECK(fig13.at("fig13a_aiding_force_vs_lever_angle_and_preload") == 101.0 * 51.0);
  // [[doe]]: 4096 cases x (1 quasi-static point + 1000 for the over-travel figures); 256 cases
  // x (1000 + 0.8 s x 5000 CVODE steps + 801 samples) (studies/doe_sizing.toml).
  const auto doe = Works(Shipped("doe_sizing.toml"));
  CHECK(doe.at("quasi_static") == 4096.0 * 1001.0);
  CHECK(doe.at("closed_loop") == 256.0 * (1000.0 + 4000.0 + 801.0));
  // [[montecarlo]]: 4000 samples x (1000 over-travel + 4000 + 801 for the step).
  CHECK(Works(Shipped("montecarlo_fail_safe.toml")).at("fail_safe") == 4000.0 * (1000.0 + 4801.0));
  // [[sensitivity]]: sobol N (d + 2) cases, morris r (d + 1), local d, x 1000 (over-travel
  // only); sobol's bootstrap: 500 resamples x 6 outputs x N rows x (d + 2) values x 0.002.
  const auto sensitivity = Works(Shipped("sensitivity_quasi_static.toml"));
  CHECK(sensitivity.at("local") == 7.0 * 1000.0);
  CHECK(sensitivity.at("sobol") == Approx(4096.0 * 9.0 * 1000.0 + 500.0 * 6.0 * 4096.0 * 9.0 * 0.002).epsilon(1e-12));
  CHECK(sensitivity.at("morris") == 60.0 * 18.0 * 1000.0);
  // [[optimize]] sizing: (2 solvers x 1 start x 5000 + 2 x 6 variables + 2) x 41 travel points.
  const auto sizing = Works(Shipped("optimize_sizing.toml"));
  for (const auto& [name, work] : sizing) CHECK(work == (2.0 * 5000.0 + 14.0) * 41.0);
  // [[optimize]] pid_gains (CVODES): (2 x 1 x 150 + 2 x 5 + 2) evaluations x 6 scenarios x (0.8 s x
  // 5000 steps + 161 samples every 5 ms).
  CHECK(Works(Shipped("optimize_pid.toml")).at("pid_gains") == (2.0 * 150.0 + 12.0) * 6.0 * (4000.0 + 161.0));
  // [[optimum_surface]]: 19 x 19 cells x (1 x 1 x 5000 + 14) x 41.
  CHECK(Works(Shipped("surface_of_optima.toml")).at("torque_over_packaging") == 361.0 * 5014.0 * 41.0);
  // [[pareto]] quasi-static: (2 anchors + 15 points + 48 x 81 polishing solves) x 500 + 48 x 81
  // individuals, x 41; NSGA-II's sorting: 48² pairs x 81 generations x 2 objectives x 0.025.
  CHECK(Works(Shipped("pareto_torque_margin.toml")).at("upward") ==
        Approx(((17.0 + 3888.0) * 500.0 + 3888.0) * 41.0 + 48.0 * 48.0 * 81.0 * 0.05).epsilon(1e-12));
  // [[robust]]: nominal 10014 x 41; 12 calibration solves x 10014 x 64 samples x 41; the
  // assessments 41 x (2 x 64 + 2 x 20000 + 12 x 20000).
  CHECK(Works(Shipped("robust_sizing.toml")).at("robust_fitted_downward") ==
        10014.0 * 41.0 + 12.0 * 10014.0 * 64.0 * 41.0 + 41.0 * (128.0 + 40000.0 + 240000.0));
  // [[simulation]]: variants x (duration x 5000 CVODE steps + samples); [[upshift]]: 1.35 s at
  // 2e-5 s + 1351 rows; [[quasi_static]]: 1 + 1000 (studies/paper.toml, studies/fig14_20.toml).
  const auto fig14 = Works(Shipped("fig14_20.toml"));
  CHECK(fig14.at("fig14_step_upward") == 10000.0 + 2001.0);
  CHECK(fig14.at("fig16_spring_upward") == 2.0 * (10000.0 + 2001.0));
  const auto paper = Works(Shipped("paper.toml"));
  CHECK(paper.at("fig21_22") == 67500.0 + 1351.0);
  CHECK(paper.at("holding_upward") == 1001.0);
  // [[report]]: none of its own; the calibrated column adds the sections it runs again.
  CHECK(EstimateReportWork().model_evaluations == 0.0);
  CHECK(paper.at("report") > 0.0);
  // [[fit]]: ceil(bytes / 8) rows x 1 form x 50 passes (studies/fit_diaphragms.toml).
  const double bytes = static_cast<double>(fs::file_size(fs::path(CLUTCHOPT_SOURCE_DIR) / "data/diaphragm_upward.csv"));
  CHECK(Works(Shipped("fit_diaphragms.toml")).at("upward_poly5") == std::ceil(bytes / 8.0) * kFitPassesPerForm);
}

TEST_CASE("every shipped study, and each of its sections, is at least 10 times below the default limit", "[reliability][work]") {
  double largest = 0.0, largest_study = 0.0;
  std::string largest_name, largest_study_name;
  for (const auto& entry : fs::directory_iterator(fs::path(CLUTCHOPT_SOURCE_DIR) / "studies")) {
    if (entry.path().extension() != ".toml" || entry.path().filename() == "fit_downward_params.toml") continue;
    double total = 0.0;
    for (const auto& [name, work] : Works(entry.path())) {
      INFO(entry.path().filename().string() << ": " << name << ": " << work);
      CHECK(work * 10.0 <= kDefaultMaxWork);
      total += work;
      if (work > largest) largest = work, largest_name = entry.path().filename().string() + ": " + name;
    }
    INFO(entry.path().filename().string() << ": " << total << " in all");
    CHECK(total * 10.0 <= kDefaultMaxWork);
    if (total > largest_study) largest_study = total, largest_study_name = entry.path().filename().string();
  }
  INFO("largest section: " << largest_name << " " << largest << "; largest study: " << largest_study_name << " " << largest_study);
  CHECK(largest > 0.0);
}

TEST_CASE("the issue's three examples are refused with exit 2 before anything is written", "[reliability][work]") {
  CliScratch s("work");
  const std::string doe_head = "name = \"big\"\n[[doe]]\nname = \"closed_loop\"\nmethod = \"latin-hypercube\"\n";
  const std::string factors = "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 5000.0 } ]\n";
  SECTION("[[doe]] with an RK4 step of 1e-12 s: 8e11 steps a case") {
    WriteTextFile(s.work / "study.toml", doe_head + "samples = 16\n" + factors +
                                             "scenarios = [ { name = \"s\", integrator = \"rk4\", rk4_step_s = 1e-12 } ]\n"
                                             "outputs = [\"s.t90_s\"]\n");
    s.CheckRefused("run study.toml", "clutchopt: error: study.toml:2: doe[1] ('closed_loop'): the estimated work is 1.28e+13 model "
                                     "evaluations (16 cases x 8e+11 each), above the limit of 1e+10" + kLimitHint + "1e+14\n");
  }
  SECTION("1e6 cases of a 100 s closed loop in [[doe]] and [[montecarlo]], 4e5 in [[sensitivity]]") {
    const std::string scenario = "scenarios = [ { name = \"s\", duration_s = 100.0 } ]\noutputs = [\"s.t90_s\"]\n";
    const std::map<std::string, std::string> studies = {
        {"doe", doe_head + "samples = 1000000\n" + factors + scenario},
        {"montecarlo", "name = \"big\"\n[[montecarlo]]\nname = \"closed_loop\"\nsamples = 1000000\n"
                       "tolerances = [ { parameter = \"spring.preload\", sd_percent = 1.0 } ]\n" + scenario},
        {"sensitivity", "name = \"big\"\n[[sensitivity]]\nname = \"closed_loop\"\nmethod = \"sobol\"\nsamples = 100000\n"
                        "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 5.0 },\n"
                        "            { parameter = \"spring.stiffness\", plus_minus_percent = 5.0 } ]\n" + scenario}};
    for (const auto& [kind, text] : studies) {
      INFO(kind);
      WriteTextFile(s.work / "study.toml", text);
      // 1e6 cases (sensitivity: 1e5 x (2 factors + 2)) x (100 s x 5000 CVODE steps + 100001 samples).
      const bool sobol = kind == "sensitivity";
      s.CheckRefused("run study.toml",
                     "clutchopt: error: study.toml:2: " + kind + "[1] ('closed_loop'): the estimated work is " +
                         (sobol ? "2.4e+11" : "6e+11") + " model evaluations (" + (sobol ? "400000" : "1e+06") +
                         " cases x 600001 each" +
                         (sobol ? " + 2e+08 bootstrap values (500 resamples x 1 outputs x 100000 rows x 4), x "
                                  "0.002 each"
                                : "") +
                         "), above the limit of 1e+10" + kLimitHint + "1e+12\n");
    }
  }
  SECTION("[[robust]] with 2000 samples x 1000 starts x 2001 travel points") {
    WriteTextFile(s.work / "study.toml",
                  "name = \"big\"\n[[robust]]\nname = \"aid\"\nsamples = 2000\n"
                  "tolerances = [ { parameter = \"spring.preload\", sd = 80.0 } ]\n"
                  "[robust.sizing]\nname = \"nominal\"\nsolvers = [\"ipopt\", \"slsqp\"]\nstarts = 1000\ntravel_points = 2001\n"
                  "[robust.sizing.objective]\nmeasure = \"at_target\"\nquantity = \"aiding_force_N\"\nsense = \"maximize\"\n"
                  "[[robust.sizing.variable]]\nparameter = \"spring.preload\"\nlower = 100.0\nupper = 20000.0\n");
    // Per solve (2 x 1000 x 5000 + 2 x 1 + 2) evaluations; the nominal one at 2001 points, the
    // robust one at 2000 x 2001; the assessments 2001 x (2 x 2000 + 2 x 2000).
    const double evaluations = 2.0 * 1000.0 * 5000.0 + 4.0;
    const double work = evaluations * 2001.0 + evaluations * 2000.0 * 2001.0 + 2001.0 * 8000.0;
    CHECK(work == Approx(4.004e13).epsilon(0.001));
    s.CheckRefused("run study.toml",
                   "clutchopt: error: study.toml:2: robust[1] ('aid'): the estimated work is 4e+13 model evaluations "
                   "(nominal 2e+10 + 1 robust solve(s) x 2 solver(s) x 1000 start(s) x 5000 evaluations (max_evaluations) "
                   "x 4e+06 each (2000 samples x 2001 travel points) + 1.6e+07 for the assessments), above the limit of "
                   "1e+10" + kLimitHint + "1e+14\n");
  }
}

// Work after the cases: a Sobol section's bootstrap and NSGA-II's sorting of every generation.
// The afternoon review of 2026-12-25 (D5) measured 68 s for a Sobol section estimated at 200 000
// evaluations (bootstrap = 10 000) and 4 s a generation of an NSGA-II population of 10 000
// estimated at 30 000 evaluations a generation. Each estimate below is counted by hand.
TEST_CASE("a sobol bootstrap and NSGA-II sorting count in the estimated work", "[reliability][work]") {
  CliScratch s("work");
  WriteTextFile(
      s.work / "sobol.toml",
      "name = \"big\"\n[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\nsamples = 20000\nbootstrap = 10000\n"
      "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 5.0 },\n"
      "            { parameter = \"spring.stiffness\", plus_minus_percent = 5.0 } ]\n"
      "at = { normal_force_N = 3000.0 }\noutputs = [\"aiding_force_N\", \"spring_force_N\"]\n");
  // 20000 x 4 cases x 1 point + 10000 x 2 outputs x 20000 rows x 4 values x 0.002.
  CHECK(20000.0 * 4.0 + 10000.0 * 2.0 * 20000.0 * 4.0 * 0.002 == 3280000.0);
  s.CheckRefused(
      "run sobol.toml --max-work 1e6",
      "clutchopt: error: sobol.toml:2: sensitivity[1] ('s'): the estimated work is 3.28e+06 model evaluations "
      "(80000 cases x 1 each + 1.6e+09 bootstrap values (10000 resamples x 2 outputs x 20000 rows x 4), x 0.002 "
      "each), above the limit of 1e+06" +
          kLimitHint + "1e+07\n");
  std::string pareto = SlurpFile(Shipped("pareto_torque_margin.toml"));
  pareto = pareto.substr(0, pareto.find("\n[[pareto]]", pareto.find("[[pareto]]") + 1));  // the upward front alone
  pareto.replace(pareto.find("methods = [\"epsilon_constraint\", \"nsga2\"]"), 41, "methods = [\"nsga2\"]");
  pareto.replace(pareto.find("population = 48"), 15, "population = 10000\npolish = false");
  pareto.replace(pareto.find("generations = 80"), 16, "generations = 10");
  pareto.replace(pareto.find("travel_points = 41"), 18, "travel_points = 3");
  WriteTextFile(s.work / "pareto.toml", pareto);
  // 10000 x 11 individuals x 3 travel points + 10000² x 11 pairs x 2 objectives x 0.025.
  CHECK(110000.0 * 3.0 + 1e8 * 11.0 * 0.05 == 55330000.0);
  s.CheckRefused(
      "run pareto.toml --max-work 1e7",
      "clutchopt: error: pareto.toml:12: pareto[1] ('upward'): the estimated work is 5.53e+07 model evaluations "
      "(0 solve(s) x 500 evaluations (max_evaluations) + 110000 NSGA-II individuals, x 3 each + 1.1e+09 pairs sorted "
      "(population² x 11 generations), x 0.05 each), above the limit of 1e+07" +
          kLimitHint + "1e+08\n");
}

TEST_CASE("a study whose last section is too big runs none of its sections", "[reliability][work]") {
  CliScratch s("work");
  WriteTextFile(s.work / "study.toml",
                std::string(clutchopt::testing::kSixteenCaseDoeStudy) +
                    "[[surface]]\nname = \"map\"\noutput = \"aiding_force_N\"\nat = { motor_angle_rad = 36.0 }\n"
                    "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = 3 }\n"
                    "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 3 }\n"
                    "[[simulation]]\nname = \"long\"\nduration_s = 100.0\nintegrator = \"rk4\"\nstep_s = 2e-6\n"
                    "sample_interval_s = 1e-3\n");
  // 100 s / 2e-6 s = 5e7 RK4 steps (the simulation kind's own cap) + 100001 samples: below 1e10,
  // so the limit is lowered to show the refusal of a section after two that would run (none started).
  s.CheckRefused("run study.toml --max-work 1e7",
                 "clutchopt: error: study.toml:19: simulation[1] ('long'): the estimated work is 5.01e+07 model "
                 "evaluations (1 variant(s) x 5.01e+07 each), above the limit of 1e+07" + kLimitHint + "1e+08\n");
}

TEST_CASE("the --max-work limit: below a study refuses it, at its estimate it runs", "[reliability][work]") {
  CliScratch s("work");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  // 16 cases x 1000 for the over-travel figures (its two outputs are over-travel ones) = 16000.
  s.CheckRefused("run study.toml --jobs 1 --max-work 15999",
                 "clutchopt: error: study.toml:2: doe[1] ('quasi_static'): the estimated work is 16000 model "
                 "evaluations (16 cases x 1000 each), above the limit of 15999" + kLimitHint + "1e+05\n");
  const auto before = s.Snapshot();
  for (const std::string bad : {"0", "-5", "0x10", "1e400", "nan"}) {
    INFO("--max-work " << bad);
    const CliRun refused = s.Cli("run study.toml --max-work " + bad);
    CHECK(refused.exit_code == 2);
    CHECK_THAT(refused.err, Catch::Contains("--max-work"));
    CHECK(s.Snapshot() == before);
  }
  const CliRun at = s.Cli("run study.toml --jobs 1 --max-work 16000");
  CHECK(at.exit_code == 0);
  CHECK_THAT(at.err, Catch::StartsWith("clutchopt: estimated work: doe quasi_static: 16000 model evaluations (16 cases x "
                                       "1000 each)\n[1/1] doe quasi_static: 16 cases on 1 thread(s)"));
  CHECK(fs::is_regular_file(s.work / "results/sizing/summary.json"));
}

TEST_CASE("clutchopt optimize: --starts beyond the limit is refused, --max-work raises it", "[reliability][work]") {
  CliScratch s("work");
  fs::copy_file(Shipped("optimize_sizing.toml"), s.work / "sizing.toml");
  const auto before = s.Snapshot();
  // Each section: (2 solvers x 1000 starts x 5000 + 14) x 41 = 4.1e+08.
  const CliRun run = s.Cli("optimize sizing.toml --starts 1000 --max-work 1e8");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("optimize[1] ('sizing_upward'): the estimated work is 4.1e+08 model evaluations (2 "
                                      "solver(s) x 1000 start(s) x 5000 evaluations (max_evaluations) x 41 each)") &&
                          Catch::Contains("above the limit of 1e+08") && Catch::EndsWith("e.g. --max-work 1e+09\n"));
  CHECK(s.Snapshot() == before);
}

TEST_CASE("a study at rtol 1e-14 is refused at the default limit and runs with a larger --max-work", "[reliability][work]") {
  CliScratch s("work");
  const std::string head = "name = \"tight\"\n[[doe]]\nname = \"closed_loop\"\nmethod = \"latin-hypercube\"\nsamples = 1000\n"
                           "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 5000.0 } ]\n";
  const auto scenario = [](const std::string& rtol, const std::string& atol) {
    return "scenarios = [ { name = \"s\", relative_tolerance = " + rtol + ", absolute_tolerance = " + atol +
           " } ]\noutputs = [\"s.t90_s\"]\n";
  };
  WriteTextFile(s.work / "study.toml", head + scenario("1e-14", "1e-16"));
  // Per case: ceil(0.8 s x 5000 x 1000^(1/4) x 1000) CVODE steps + 801 samples (was 4000 + 801
  // at any tolerance: the rtol 1e-14 ran past 120 s on such an estimate).
  const double per_case = std::ceil(0.8 * 5000.0 * std::pow(1000.0, 0.25) * 1000.0) + 801.0;
  CHECK(FormatWorkCount(per_case) == "2.25e+07");
  s.CheckRefused("run study.toml", "clutchopt: error: study.toml:2: doe[1] ('closed_loop'): the estimated work is " +
                                       FormatWorkCount(1000.0 * per_case) + " model evaluations (1000 cases x 2.25e+07 each), "
                                       "above the limit of 1e+10" + kLimitHint + "1e+11\n");
  // Tighter than CVODE can work with doubles is refused by the keys' ranges.
  for (const auto& [rtol, atol, key] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"1e-15", "1e-16", "relative_tolerance: 1e-15 is out of range; allowed [1e-14, 0.01]"},
           {"1e-14", "1e-17", "absolute_tolerance: 1e-17 is out of range; allowed [1e-16, 0.01]"}}) {
    WriteTextFile(s.work / "study.toml", head + scenario(rtol, atol));
    const CliRun run =
        s.CheckRefused("run study.toml", "clutchopt: error: study.toml:7: doe[1].scenarios[1]." + key + "\n");
  }
  // With the limit raised explicitly it starts (stopped once its cases run: not run to the end).
  WriteTextFile(s.work / "study.toml", head + scenario("1e-14", "1e-16"));
  const pid_t run = s.Start("run study.toml --jobs 1 --max-work 1e11", "tight");
  REQUIRE(WaitForText(s.root / "tight.err", "[1/1] doe closed_loop: 1000 cases on 1 thread(s)", run));
  REQUIRE(::kill(run, SIGTERM) == 0);
  CHECK(CliScratch::Wait(run) == 128 + SIGTERM);
  CHECK_THAT(SlurpFile(s.root / "tight.err"),
             Catch::StartsWith("clutchopt: estimated work: doe closed_loop: 2.25e+10 model evaluations (1000 cases x 2.25e+07 each)\n"));
}

TEST_CASE("a study whose sections are each within the limit but whose sum is not is refused", "[reliability][work]") {
  CliScratch s("work");
  // The example: 2000 sections of 10^6 quasi-static cases, 1000 evaluations each (the
  // over-travel figures): 1e9 a section, 2e12 in all.
  std::string many = "name = \"many\"\n";
  for (int k = 0; k < 2000; ++k)
    many += "[[doe]]\nname = \"s" + std::to_string(k) + "\"\nmethod = \"latin-hypercube\"\nsamples = 1000000\n"
            "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 5000.0 } ]\noutputs = [\"min_fail_safe_margin_N\"]\n";
  WriteTextFile(s.work / "study.toml", many);
  s.CheckRefused("run study.toml",
                 "clutchopt: error: study.toml: the estimated work of the study is 2e+12 model evaluations, the sum over its "
                 "2000 sections, each within the limit; above the limit of 1e+10 a study may ask for "
                 "(docs/reliability.md#bounded-work); the largest: study.toml:2: doe[1] ('s0') 1e+09, study.toml:8: doe[2] "
                 "('s1') 1e+09, study.toml:14: doe[3] ('s2') 1e+09, ...; nothing was run: reduce the sections, or raise the "
                 "limit explicitly, e.g. --max-work 1e+13\n");
  // Two sections, the larger named first; each below a lowered limit, their sum above it.
  WriteTextFile(s.work / "study.toml",
                std::string(clutchopt::testing::kSixteenCaseDoeStudy) +
                    "[[surface]]\nname = \"map\"\noutput = \"aiding_force_N\"\nat = { motor_angle_rad = 36.0 }\n"
                    "x = { variable = \"lever_angle_rad\", from = 0.0, to = 0.2, points = 100 }\n"
                    "y = { variable = \"spring.preload\", from = 1000.0, to = 3000.0, points = 200 }\n");
  // 16 cases x 1000 = 16000 and 100 x 200 = 20000 cells: 36000 in all.
  s.CheckRefused("run study.toml --max-work 30000",
                 "clutchopt: error: study.toml: the estimated work of the study is 36000 model evaluations, the sum over its 2 "
                 "sections, each within the limit; above the limit of 30000 a study may ask for "
                 "(docs/reliability.md#bounded-work); the largest: study.toml:13: surface[1] ('map') 20000, study.toml:2: "
                 "doe[1] ('quasi_static') 16000; nothing was run: reduce the sections, or raise the limit explicitly, e.g. "
                 "--max-work 1e+05\n");
  // At the sum it runs, and says the total before the first case.
  const CliRun at = s.Cli("run study.toml --jobs 1 --max-work 36000");
  CHECK(at.exit_code == 0);
  CHECK_THAT(at.err, Catch::Contains("clutchopt: estimated work: surface map: 20000 model evaluations (100 x 200 quasi-static points)\n"
                                     "clutchopt: estimated work: study sizing: 36000 model evaluations in 2 sections (limit "
                                     "36000, --max-work)\n[1/2] doe quasi_static"));
}

}  // namespace studies_bounded_work_test
