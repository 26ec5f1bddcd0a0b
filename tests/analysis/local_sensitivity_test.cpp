// Local sensitivities (analysis/local_sensitivity.hpp): the templated over-travel figures in
// double equal optimize::EvaluateDesignFigures, and the Jet derivatives equal central
// differences of the double model, for parameters, the piston-force scale and the kiss point.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "analysis/local_sensitivity.hpp"
#include "model/quasi_static.hpp"
#include "optimize/quasi_static_design.hpp"

namespace analysis_local_sensitivity_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

// Quasi-static outputs at motor angle 30 rad and over-travel figures to 3000 N.
CaseOutputSpec Outputs() {
  CaseOutputSpec spec;
  for (const char* name : {"aiding_force_N", "motor_current_engaging_A"})
    spec.outputs.push_back({name, CaseOutputKind::quasi_static, name, 0});
  for (const char* name : {"min_fail_safe_margin_N", "peak_motor_current_engaging_A", "cycle_energy_J", "piston_travel_at_target_m"})
    spec.outputs.push_back({name, CaseOutputKind::over_travel, name, 0});
  spec.at_variable = "motor_angle_rad";
  spec.at_value = 30.0;
  return spec;
}

std::vector<double> Direct(const ActuatorParams<double>& p) {
  const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, 30.0);
  const auto f = optimize::EvaluateDesignFigures(p, 3000.0);
  return {q.aiding_force, q.motor_current_engaging, f.min_fail_safe_margin_N, f.peak_motor_current_engaging_A, f.cycle_energy_J,
          f.piston_travel_at_target_m};
}

}  // namespace

TEST_CASE("the templated over-travel figures in double equal optimize::EvaluateDesignFigures", "[sensitivity]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    ActuatorParams<double> p;
    p.diaphragm = NamedDiaphragm<double>(diaphragm);
    const auto mine = OverTravelFigures(p, 3000.0);
    const auto f = optimize::EvaluateDesignFigures(p, 3000.0);
    const std::vector<double> theirs = {f.min_fail_safe_margin_N,   f.peak_motor_current_engaging_A, f.peak_motor_torque_engaging_Nm,
                                        f.min_spring_force_N,       f.cycle_energy_J,                f.piston_travel_at_target_m,
                                        f.motor_angle_at_target_rad, f.motor_torque_at_target_Nm,    f.motor_current_at_target_A,
                                        f.aiding_force_at_target_N, f.torque_saving_at_target_1};
    REQUIRE(mine.size() == theirs.size());
    for (std::size_t k = 0; k < mine.size(); ++k) CHECK(mine[k] == theirs[k]);
  }
}

TEST_CASE("local sensitivities from Jets equal central differences of the double model", "[sensitivity]") {
  const CaseOutputEvaluator evaluator(Outputs());
  ActuatorParams<double> design;
  design.diaphragm = DownwardDiaphragm<double>();
  for (const char* name : {"spring.preload", "lever.piston_arm", "lever.slider_arm", "diaphragm.piston_force_scale", "diaphragm.kiss_point"}) {
    INFO(name);
    ParameterTarget target;
    REQUIRE(ResolveParameterTarget(name, target));
    const LocalSensitivity s = ComputeLocalSensitivity(evaluator, design, ControllerParams<double>{}, target);
    const double p0 = TargetValue(target, design), h = 1e-6 * p0;
    ActuatorParams<double> up = design, down = design;
    SetTarget(target, p0 + h, up);
    SetTarget(target, p0 - h, down);
    const auto y_up = Direct(up), y_down = Direct(down), y0 = Direct(design);
    for (std::size_t k = 0; k < y0.size(); ++k) {
      INFO(evaluator.spec().outputs[k].name);
      const double central = (y_up[k] - y_down[k]) / (2.0 * h);
      CHECK(s.values[k] == y0[k]);
      // A grid min/max switches its point between p ± h only at a tie; the Jet differentiates the attained point.
      // The least margin comes from Brent's method, its value good to ~1e-9 N: the central
      // difference carries up to 1e-9 N / h of that noise (0.6 N/m for the kiss point).
      const double noise = evaluator.spec().outputs[k].name == "min_fail_safe_margin_N" ? 1e-9 / h : 0.0;
      CHECK(s.derivatives[k] == Approx(central).epsilon(2e-4).margin(std::max(1e-9 * std::abs(y0[k]) / p0, noise)));
      CHECK(s.elasticities[k] == Approx(p0 * s.derivatives[k] / y0[k]));
    }
  }
}

TEST_CASE("a controller factor moves only the closed-loop metrics, by central differences", "[sensitivity]") {
  CaseOutputSpec spec = Outputs();
  spec.outputs.resize(1);  // aiding_force_N: independent of the controller
  spec.scenarios.push_back(StepScenario{});
  spec.scenarios[0].integrator = "rk4";
  spec.scenarios[0].duration_s = 0.3;
  spec.outputs.push_back({"step.energy_J", CaseOutputKind::closed_loop, "energy_J", 0});
  const CaseOutputEvaluator evaluator(spec);
  ParameterTarget target;
  REQUIRE(ResolveParameterTarget("controller.position_gain", target, nullptr, true));
  ActuatorParams<double> design;
  design.diaphragm = DownwardDiaphragm<double>();
  const ControllerParams<double> controller;
  const LocalSensitivity s = ComputeLocalSensitivity(evaluator, design, controller, target);
  CHECK(s.parameter_value == controller.position_gain);
  CHECK(s.derivatives[0] == 0.0);
  // The central difference with the relative step of the header, written out here.
  const double p0 = controller.position_gain, h = kClosedLoopRelativeStep;
  ControllerParams<double> up = controller, down = controller;
  up.position_gain = p0 * (1.0 + h);
  down.position_gain = p0 * (1.0 - h);
  const double expected = (evaluator.Evaluate(design, up)[1] - evaluator.Evaluate(design, down)[1]) / (2.0 * h * p0);
  CHECK(s.derivatives[1] == Approx(expected).epsilon(1e-12));
  CHECK(s.elasticities[1] == Approx(p0 * expected / s.values[1]).epsilon(1e-12));
}

}  // namespace analysis_local_sensitivity_test
