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

#include "studies/input_error.hpp"
#include "studies/optimize_section.hpp"
#include "studies/study_runner.hpp"
#include "studies/toml_fields.hpp"
#include "tests/temporary_directory.hpp"

namespace studies_optimize_closed_loop_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;

namespace {

std::string ErrorOf(const std::string& text) {
  const toml::table root = toml::parse(std::string_view(text), std::string_view("study.toml"));
  const toml::table& section = *root["optimize"].as_array()->get(0)->as_table();
  try {
    ReadOptimizeSpec(TomlContext{section, "study.toml", "optimize[1]"});
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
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
        "study.toml:11: optimize[1].power: 'thermal'; expected electrical (V i) or mechanical (Km i wm)");
  CHECK(ErrorOf(kCoDesign + "respons_time_max_ms = 1.0\n" + kVariable + kScenario).find("study.toml:11: optimize[1].respons_time_max_ms: unknown key") == 0);
  CHECK(ErrorOf(kCoDesign + "aiding_spring = false\n" + kVariable + kScenario +
                "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 1.0\nupper = 2.0\n")
            .find("optimize[1].variable[2].parameter: 'spring.preload' cannot vary with aiding_spring = false") != std::string::npos);
  CHECK(ErrorOf(kCoDesign + kScenario + "[[optimize.variable]]\nparameter = \"controller.position_gane\"\nlower = 1.0\nupper = 2.0\n")
            .find("optimize[1].variable[1].parameter: 'controller.position_gane' is no controller parameter; expected one of: controller.position_gain") != std::string::npos);
  CHECK(ErrorOf(kCoDesign + kVariable).find("optimize[1].scenario: missing") != std::string::npos);
  CHECK(ErrorOf(kCoDesign + kVariable + kScenario + "[[optimize.constraint]]\nname = \"x\"\nquantity = \"fail_safe_margin_N\"\nat_least = 50.0\n" +
                "[[optimize.scenario]]\ndiaphragm = \"upward\"\ntarget_normal_force_N = 6000.0\n")
            .find("optimize[1].scenario[2].target_normal_force_N: allowed (0, 5000] N") != std::string::npos);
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
            .find("optimize[1].scenario[1].hold_piston_travel_mm: allowed (0, 10] mm") != std::string::npos);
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

}  // namespace studies_optimize_closed_loop_test
