// Case outputs (analysis/case_outputs.hpp): a quasi-static output equals the model's closed
// form, the over-travel figures come in OverTravelFigureNames() order from Problem 1's
// figures, a closed-loop metric agrees between the two integrators and follows the
// controller, and refused parameters, undefined response times and lookups behave as the
// header says.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/case_outputs.hpp"
#include "analysis/local_sensitivity.hpp"
#include "model/aiding_force.hpp"

namespace analysis_case_outputs_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

CaseOutput Output(const std::string& name, CaseOutputKind kind, std::size_t scenario = 0) {
  const auto dot = name.find('.');
  return CaseOutput{name, kind, dot == std::string::npos ? name : name.substr(dot + 1), scenario};
}

// One step scenario "step" to 3000 N at 10 ms (StepScenario's defaults, 0.8 s), integrated
// by `integrator`.
CaseOutputSpec StepSpec(const std::string& integrator, const std::vector<std::string>& metrics) {
  CaseOutputSpec spec;
  StepScenario scenario;
  scenario.integrator = integrator;
  spec.scenarios.push_back(scenario);
  for (const auto& metric : metrics) spec.outputs.push_back(Output("step." + metric, CaseOutputKind::closed_loop));
  return spec;
}

}  // namespace

TEST_CASE("analysis: a quasi-static case output equals the closed-form aiding force at the operating point", "[case_outputs]") {
  CaseOutputSpec spec;
  spec.outputs.push_back(Output("aiding_force_N", CaseOutputKind::quasi_static));
  spec.at_variable = "lever_angle_rad";
  for (double angle : {0.05, 0.1, 0.2}) {
    spec.at_value = angle;
    const CaseOutputEvaluator evaluator(spec);
    ActuatorParams<double> p;
    p.spring.preload = 900.0;
    const auto values = evaluator.Evaluate(p);
    REQUIRE(values.size() == 1);
    CHECK(values[0] == Approx(AidingForceClosedForm(p.spring, p.lever, angle)).epsilon(1e-12));
  }
}

TEST_CASE("analysis: the over-travel outputs are Problem 1's figures in their names' order", "[case_outputs]") {
  CaseOutputSpec spec;
  const auto names = OverTravelFigureNames();
  REQUIRE(names.size() == 11);
  CHECK(names.front() == "min_fail_safe_margin_N");
  CHECK(names.back() == "torque_saving_at_target_1");
  // Listed backwards, so that a value taken by position instead of by name shows.
  for (auto it = names.rbegin(); it != names.rend(); ++it) spec.outputs.push_back(Output(*it, CaseOutputKind::over_travel));
  spec.target_normal_force_N = 2500.0;
  ActuatorParams<double> p;
  p.diaphragm = DownwardDiaphragm<double>();
  const auto values = CaseOutputEvaluator(spec).Evaluate(p);
  // OverTravelFigures equals optimize::EvaluateDesignFigures field by field
  // (tests/analysis/local_sensitivity_test.cpp).
  const auto figures = OverTravelFigures(p, 2500.0);
  REQUIRE(values.size() == figures.size());
  for (std::size_t k = 0; k < values.size(); ++k) {
    INFO(spec.outputs[k].name);
    CHECK(values[k] == figures[figures.size() - 1 - k]);
  }
}

TEST_CASE("analysis: closed-loop step metrics agree between RK4 and CVODE and follow the controller", "[case_outputs]") {
  const std::vector<std::string> metrics = {"t90_s", "final_normal_force_N", "energy_J", "peak_current_A"};
  const ActuatorParams<double> p;  // the default (upward) diaphragm
  const auto rk4 = CaseOutputEvaluator(StepSpec("rk4", metrics)).Evaluate(p);
  const auto cvode = CaseOutputEvaluator(StepSpec("cvode", metrics)).Evaluate(p);
  REQUIRE(rk4.size() == 4);
  INFO("rk4 " << rk4[0] << " " << rk4[1] << " " << rk4[2] << " " << rk4[3] << ", cvode " << cvode[0] << " " << cvode[1] << " "
              << cvode[2] << " " << cvode[3]);
  CHECK(rk4[0] > 0.01);  // after the step at 10 ms
  CHECK(std::abs(rk4[0] - cvode[0]) <= 2e-3);  // two samples of 1 ms
  CHECK(rk4[1] == Approx(3000.0).epsilon(0.02));
  CHECK(rk4[1] == Approx(cvode[1]).epsilon(1e-3));
  CHECK(rk4[2] > 0.0);
  CHECK(rk4[2] == Approx(cvode[2]).epsilon(1e-2));
  CHECK(rk4[3] == Approx(cvode[3]).epsilon(1e-2));
  // A slower position loop: the controller handed to Evaluate is the one simulated.
  ControllerParams<double> slow;
  slow.position_gain *= 0.25;
  const auto slower = CaseOutputEvaluator(StepSpec("rk4", metrics)).Evaluate(p, slow);
  CHECK(slower[0] != rk4[0]);
}

TEST_CASE("analysis: refused parameters, an undefined response time and a lookup by name", "[case_outputs]") {
  CaseOutputSpec spec;
  spec.outputs.push_back(Output("aiding_force_N", CaseOutputKind::quasi_static));
  ActuatorParams<double> bad;
  bad.lever.spring_attachment_arm = 2.0 * bad.lever.spring_pivot_distance;  // l0 > l2: no geometry
  try {
    CaseOutputEvaluator(spec).Evaluate(bad);
    FAIL("no error");
  } catch (const std::invalid_argument& error) {
    CHECK(std::string(error.what()).starts_with("invalid parameters: "));
  }
  // A 2 ms run after a step at 10 ms: the normal force cannot reach 90 %.
  CaseOutputSpec step = StepSpec("rk4", {"t90_s"});
  step.scenarios[0].duration_s = 0.012;
  ActuatorParams<double> p;
  p.diaphragm = DownwardDiaphragm<double>();
  CHECK_THROWS_WITH(CaseOutputEvaluator(step).Evaluate(p),
                    "scenario step: Fn did not reach 90 % of 3000 N by 0.012 s (t90_s undefined)");
  CaseOutputSpec named = StepSpec("rk4", {"t90_s", "energy_J"});
  named.outputs.push_back(Output("aiding_force_N", CaseOutputKind::quasi_static));
  REQUIRE(named.Find("step.energy_J") != nullptr);
  CHECK(named.Find("step.energy_J")->quantity == "energy_J");
  CHECK(named.Find("energy_J") == nullptr);
  CHECK(named.NameList() == "step.t90_s, step.energy_J, aiding_force_N");
  CHECK(named.Names() == std::vector<std::string>{"step.t90_s", "step.energy_J", "aiding_force_N"});
  CHECK(std::string(CaseOutputKindName(CaseOutputKind::over_travel)) == "over-travel");
  CHECK(std::string(CaseOutputKindName(CaseOutputKind::closed_loop)) == "closed-loop");
  const auto metrics = ClosedLoopMetricNames();
  CHECK(metrics.size() == 15);
  CHECK(metrics.front() == "t10_s");
}

}  // namespace analysis_case_outputs_test
