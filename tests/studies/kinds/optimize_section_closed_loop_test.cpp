// The closed-loop [[optimize]] sections through the study reader and runner: problem =
// "co_design" (Problem 3a) and the disturbance scenarios of problem = "pid_gains"
// (Problem 2). Every bad input gives one InputError naming file, line and field; a small
// co-design study runs and writes its tables, plots and summary.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "studies/io/input_error.hpp"
#include "studies/kinds/optimize_spec.hpp"
#include "studies/study_runner.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_optimize_closed_loop_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;

namespace {

std::string ErrorOf(const std::string& text) {
  const clutchopt::testing::StudySection section(text);
  return clutchopt::testing::InputErrorOf([&] { ReadOptimizeSpec(section.Context("optimize")); });
}

const std::string kCoDesign = R"([[optimize]]
name = "small"
problem = "co_design"
solvers = ["slsqp"]
max_evaluations = 12
duration_s = 0.35
response_time_max_ms = 260.0
settle_by_s = 0.3
sample_interval_s = 2e-4
response_sample_interval_s = 2e-3
)";
const std::string kVariable = "[[optimize.variable]]\nparameter = \"limits.current_limit\"\nlower = 1.0\nupper = 8.0\n";
const std::string kScenario = "[[optimize.scenario]]\ndiaphragm = \"downward\"\ntarget_normal_force_N = 1000.0\n";

}  // namespace

TEST_CASE("co-design sections: bad input names file and line and field", "[study][co_design]") {
  CHECK(ErrorOf(kCoDesign + kVariable + kScenario) == "");
  CHECK(ErrorOf(kCoDesign + "power = \"thermal\"\n" + kVariable + kScenario) ==
        "study.toml:11: optimize[1].power: 'thermal'; expected electrical or mechanical");
  CHECK(ErrorOf(kCoDesign + "respons_time_max_ms = 1.0\n" + kVariable + kScenario).find("study.toml:11: optimize[1].respons_time_max_ms: unknown key") == 0);
  CHECK(ErrorOf(kCoDesign + "aiding_spring = false\n" + kVariable + kScenario +
                "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 1.0\nupper = 2.0\n")
            .find("optimize[1].variable[2].parameter: 'spring.preload' cannot vary with aiding_spring = false") != std::string::npos);
  CHECK(ErrorOf(kCoDesign + kScenario + "[[optimize.variable]]\nparameter = \"controller.position_gane\"\nlower = 1.0\nupper = 2.0\n")
            .find("optimize[1].variable[1].parameter: 'controller.position_gane' is no controller parameter; expected one of: controller.position_gain") != std::string::npos);
  CHECK(ErrorOf(kCoDesign + kVariable).find("optimize[1].scenario: missing") != std::string::npos);
  CHECK(ErrorOf(kCoDesign + kVariable + kScenario + "[[optimize.constraint]]\nname = \"x\"\nquantity = \"fail_safe_margin_N\"\nat_least = 50.0\n" +
                "[[optimize.scenario]]\ndiaphragm = \"upward\"\ntarget_normal_force_N = 6000.0\n")
            .find("study.toml:24: optimize[1].scenario[2].target_normal_force_N: 6000 is out of range; allowed (0, 5000] N") != std::string::npos);
  const std::string gains_only = "[[optimize.variable]]\nparameter = \"controller.position_gain\"\nlower = 1.0\nupper = 40.0\n";
  CHECK(ErrorOf(kCoDesign + gains_only + kScenario + "[[optimize.constraint]]\nname = \"x\"\nquantity = \"fail_safe_margin_N\"\nat_least = 50.0\n")
            .find("quasi-static constraints need at least one actuator parameter") != std::string::npos);
  std::string odd = kCoDesign;
  odd.replace(odd.find("response_sample_interval_s = 2e-3"), 33, "response_sample_interval_s = 3e-4");
  CHECK(ErrorOf(odd + kVariable + kScenario).find("optimize[1].response_sample_interval_s: must be a whole multiple of sample_interval_s") !=
        std::string::npos);
}

TEST_CASE("PID sections: the disturbance scenario kind and its keys", "[study][pid]") {
  const std::string head = "[[optimize]]\nname = \"pid\"\nproblem = \"pid_gains\"\n"
                           "[[optimize.variable]]\nparameter = \"controller.position_gain\"\nlower = 1.0\nupper = 40.0\n";
  CHECK(ErrorOf(head + "[[optimize.scenario]]\nkind = \"disturbance\"\ndiaphragm = \"upward\"\ndisturbance_force_N = 15.0\n") == "");
  CHECK(ErrorOf(head + "[[optimize.scenario]]\nkind = \"push\"\n") ==
        "study.toml:9: optimize[1].scenario[1].kind: 'push'; expected step or disturbance");
  CHECK(ErrorOf(head + "[[optimize.scenario]]\ntarget_normal_force_N = 3000.0\ndisturbance_force_N = 15.0\n") ==
        "study.toml:10: optimize[1].scenario[1].disturbance_force_N: only for kind = \"disturbance\"");
  CHECK(ErrorOf(head + "[[optimize.scenario]]\nkind = \"disturbance\"\ntarget_normal_force_N = 3000.0\n")
            .find("optimize[1].scenario[1].target_normal_force_N: not for kind = \"disturbance\"") != std::string::npos);
  CHECK(ErrorOf(head + "[[optimize.scenario]]\nkind = \"disturbance\"\ndisturbance_time_s = 5.0\n")
            .find("optimize[1].scenario[1].disturbance_time_s: must be < duration_s") != std::string::npos);
  CHECK(ErrorOf(head + "[[optimize.scenario]]\nkind = \"disturbance\"\nhold_piston_travel_mm = 20.0\n")
            .find("study.toml:10: optimize[1].scenario[1].hold_piston_travel_mm: 20 is out of range; allowed (0, 10] mm") != std::string::npos);
}

TEST_CASE("a small co-design study writes its tables and plots and summary", "[study][co_design]") {
  const clutchopt::testing::TemporaryDirectory scratch("co_design_study");
  const fs::path& folder = scratch.path();
  {
    std::ofstream study(folder / "study.toml");
    study << "name = \"small_co_design\"\n" << kCoDesign << kVariable << kScenario;
  }
  StudyOptions options;
  options.study_file = (folder / "study.toml").string();
  options.out = (folder / "out").string();
  RunStudy(options);
  const fs::path section = folder / "out" / "small";
  for (const char* file : {"summary.json", "variables.csv", "constraints.csv", "scenarios.csv", "mechanism.csv",
                           "response.csv", "response.gp", "convergence.gp", "history_slsqp.csv"})
    CHECK(fs::exists(section / file));
  std::ifstream in(section / "summary.json");
  const auto summary = nlohmann::json::parse(in);
  CHECK(summary["problem"] == "co_design");
  CHECK(summary["objective_unit"] == "W");
  CHECK(summary["gradient_check_at_start"]["passed"] == true);
  CHECK(summary["feasible"] == true);
  CHECK(summary["objective"].get<double>() < summary["objective_at_start"].get<double>());
  std::ifstream scenarios(section / "scenarios.csv");
  std::string header;
  std::getline(scenarios, header);
  CHECK(header == "scenario,design,t90_s,peak_power_W,peak_electrical_power_W,peak_current_A,overshoot_1,settling_s,"
                  "electrical_energy_J");
}

TEST_CASE("sizing sections: an unknown objective quantity is refused when the file is read", "[study][sizing]") {
  const std::string text = "[[optimize]]\nname = \"s\"\n[optimize.objective]\nquantity = \"motor_torque_Nm\"\n"
                           "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 1.0\nupper = 2.0\n";
  CHECK(ErrorOf(text).find("study.toml:4: optimize[1].objective.quantity: 'motor_torque_Nm' is no quasi-static output; "
                           "expected one of: ") == 0);
}

TEST_CASE("sizing sections: travel_points and each variable bound from field lists, each end accepted, just outside refused", "[study][sizing]") {
  // travel_points [3, 2001] (docs/optimize.md) and spring.preload [0, 1e5] N (model/spring.hpp),
  // written here independently.
  const auto sizing = [](const std::string& points, const std::string& lower, const std::string& upper) {
    return "[[optimize]]\nname = \"s\"\ntravel_points = " + points +
           "\n[optimize.objective]\nquantity = \"motor_torque_engaging_Nm\"\n"
           "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = " + lower + "\nupper = " + upper + "\n";
  };
  CHECK(ErrorOf(sizing("3", "0.0", "100000.0")) == "");
  CHECK(ErrorOf(sizing("2001", "500.0", "8000.0")) == "");
  CHECK(ErrorOf(sizing("2", "500.0", "8000.0")) == "study.toml:3: optimize[1].travel_points: 2 is out of range; allowed [3, 2001]");
  CHECK(ErrorOf(sizing("2002", "500.0", "8000.0")) == "study.toml:3: optimize[1].travel_points: 2002 is out of range; allowed [3, 2001]");
  CHECK(ErrorOf(sizing("11", "-0.5", "8000.0")) == "study.toml:8: optimize[1].variable[1].lower: -0.5 N is out of range; allowed [0, 100000] N");
  CHECK(ErrorOf(sizing("11", "500.0", "100000.5")) ==
        "study.toml:9: optimize[1].variable[1].upper: 100000.5 N is out of range; allowed [0, 100000] N");
  // The cross-field rule stays: lower < upper.
  CHECK(ErrorOf(sizing("11", "500.0", "500.0")) == "study.toml:9: optimize[1].variable[1].lower/optimize[1].variable[1].upper: "
                                                    "need lower < upper inside spring.preload's allowed range [0, 100000] N");
}

TEST_CASE("closed-loop sections: the ranges of their field lists, each end accepted, just outside refused", "[study][co_design][pid]") {
  // Written here independently (docs/optimize.md): rk4_step_s (0, 1e-3] s, response_fraction
  // (0, 1), co-design travel_points [3, 2001], a scenario's target_normal_force_N (0, 5000] N,
  // a disturbance's hold_piston_travel_mm (0, 10] mm and disturbance_force_N [-1000, 1000] N.
  // co_design: the setting on line 11, after kCoDesign.
  const std::string tail = kVariable + kScenario;
  const auto co = [&](const std::string& line) { return ErrorOf(kCoDesign + line + "\n" + tail); };
  CHECK(co("rk4_step_s = 0.0") == "study.toml:11: optimize[1].rk4_step_s: 0 is out of range; allowed (0, 0.001] s");
  CHECK(co("rk4_step_s = 0.0010001") == "study.toml:11: optimize[1].rk4_step_s: 0.0010001 is out of range; allowed (0, 0.001] s");
  CHECK(co("response_fraction = 0.0") == "study.toml:11: optimize[1].response_fraction: 0 is out of range; allowed (0, 1)");
  CHECK(co("response_fraction = 1.0") == "study.toml:11: optimize[1].response_fraction: 1 is out of range; allowed (0, 1)");
  CHECK(co("response_fraction = 0.999999") == "");
  CHECK(co("response_fraction = 1e-6") == "");
  CHECK(co("travel_points = 2") == "study.toml:11: optimize[1].travel_points: 2 is out of range; allowed [3, 2001]");
  CHECK(co("travel_points = 2002") == "study.toml:11: optimize[1].travel_points: 2002 is out of range; allowed [3, 2001]");
  CHECK(co("travel_points = 3") == "");
  CHECK(co("travel_points = 2001") == "");
  // rk4_step_s at 1e-3: the range accepts it; then sample_interval_s (2e-4) must be at least rk4_step_s.
  CHECK(co("rk4_step_s = 0.001") == "study.toml:9: optimize[1].sample_interval_s: must be at least rk4_step_s");
  const auto co_scenario = [&](const std::string& force) {
    return ErrorOf(kCoDesign + kVariable + "[[optimize.scenario]]\ndiaphragm = \"downward\"\ntarget_normal_force_N = " + force + "\n");
  };
  CHECK(co_scenario("0.0") == "study.toml:17: optimize[1].scenario[1].target_normal_force_N: 0 is out of range; allowed (0, 5000] N");
  CHECK(co_scenario("5000.001") == "study.toml:17: optimize[1].scenario[1].target_normal_force_N: 5000.001 is out of range; allowed (0, 5000] N");
  CHECK(co_scenario("5000.0") == "");
  // pid_gains: the head's settings, its scenarios.
  const std::string head = "[[optimize]]\nname = \"pid\"\nproblem = \"pid_gains\"\n";
  const std::string gain = "[[optimize.variable]]\nparameter = \"controller.position_gain\"\nlower = 1.0\nupper = 40.0\n";
  const auto pid = [&](const std::string& setting, const std::string& scenario) {
    return ErrorOf(head + setting + gain + "[[optimize.scenario]]\n" + scenario + "\n");
  };
  CHECK(pid("rk4_step_s = 0.0011\n", "target_normal_force_N = 3000.0") ==
        "study.toml:4: optimize[1].rk4_step_s: 0.0011 is out of range; allowed (0, 0.001] s");
  CHECK(pid("rk4_step_s = 1e-5\n", "target_normal_force_N = 3000.0") == "");
  CHECK(pid("", "target_normal_force_N = -1.0") == "study.toml:9: optimize[1].scenario[1].target_normal_force_N: -1 is out of range; allowed (0, 5000] N");
  CHECK(pid("", "target_normal_force_N = 5000.0") == "");
  CHECK(pid("", "target_normal_force_N = 5000.5") ==
        "study.toml:9: optimize[1].scenario[1].target_normal_force_N: 5000.5 is out of range; allowed (0, 5000] N");
  CHECK(pid("", "") ==
        "study.toml:8: optimize[1].scenario[1].target_normal_force_N: missing; the target normal force of the step is required, "
        "allowed (0, 5000] N");
  // Numbers > 0 and >= 0, declared without an upper bound.
  CHECK(pid("duration_s = 0.0\n", "target_normal_force_N = 3000.0") ==
        "study.toml:4: optimize[1].duration_s: 0 is out of range; allowed > 0 s");
  CHECK(pid("settle_band = -0.5\n", "target_normal_force_N = 3000.0") ==
        "study.toml:4: optimize[1].settle_band: -0.5 is out of range; allowed > 0");
  CHECK(ErrorOf(head + "[[optimize.variable]]\nparameter = \"controller.position_gain\"\nlower = 1.0\nupper = 40.0\nscale = -1.0\n"
                       "[[optimize.scenario]]\ntarget_normal_force_N = 3000.0\n") ==
        "study.toml:8: optimize[1].variable[1].scale: -1 is out of range; allowed >= 0");
  CHECK(pid("", "kind = \"push\"") == "study.toml:9: optimize[1].scenario[1].kind: 'push'; expected step or disturbance");
  CHECK(pid("", "diaphragm = \"flat\"\ntarget_normal_force_N = 3000.0") ==
        "study.toml:9: optimize[1].scenario[1].diaphragm: 'flat'; expected upward or downward");
  const std::string push = "kind = \"disturbance\"\n";
  CHECK(pid("", push + "hold_piston_travel_mm = 0.0") ==
        "study.toml:10: optimize[1].scenario[1].hold_piston_travel_mm: 0 is out of range; allowed (0, 10] mm");
  CHECK(pid("", push + "hold_piston_travel_mm = 10.001") ==
        "study.toml:10: optimize[1].scenario[1].hold_piston_travel_mm: 10.001 is out of range; allowed (0, 10] mm");
  CHECK(pid("", push + "hold_piston_travel_mm = 10.0") == "");
  CHECK(pid("", push + "disturbance_force_N = -1000.5") ==
        "study.toml:10: optimize[1].scenario[1].disturbance_force_N: -1000.5 is out of range; allowed [-1000, 1000] N");
  CHECK(pid("", push + "disturbance_force_N = 1000.5") ==
        "study.toml:10: optimize[1].scenario[1].disturbance_force_N: 1000.5 is out of range; allowed [-1000, 1000] N");
  CHECK(pid("", push + "disturbance_force_N = -1000.0") == "");
  CHECK(pid("", push + "disturbance_force_N = 1000.0") == "");
  // calibration.
  const std::string calibration = "[[optimize]]\nname = \"cal\"\nproblem = \"calibration\"\n";
  const std::string rest = "[[optimize.variable]]\nparameter = \"motor.back_emf_constant\"\nlower = 0.05\nupper = 0.2\n"
                           "[[optimize.scenario]]\nresponse_time_ms = 300.0\n";
  CHECK(ErrorOf(calibration + "response_fraction = 1.0\n" + rest) ==
        "study.toml:4: optimize[1].response_fraction: 1 is out of range; allowed (0, 1)");
  CHECK(ErrorOf(calibration + "response_fraction = -0.1\n" + rest) ==
        "study.toml:4: optimize[1].response_fraction: -0.1 is out of range; allowed (0, 1)");
  CHECK(ErrorOf(calibration + "response_fraction = 0.5\n" + rest) == "");
  CHECK(ErrorOf(calibration + "rk4_step_s = 0.002\n" + rest) ==
        "study.toml:4: optimize[1].rk4_step_s: 0.002 is out of range; allowed (0, 0.001] s");
  CHECK(ErrorOf(calibration + "rk4_step_s = 0.001\n" + rest) == "");
}

}  // namespace studies_optimize_closed_loop_test
