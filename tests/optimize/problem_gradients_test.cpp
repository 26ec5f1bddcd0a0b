// The closed-loop Problems 2, 3a and 3b (optimize/pid_tuning, co_design, calibration) on
// their default integrator, forward sensitivities (the augmented corrector): every gradient
// callback against central differences (optimize/gradient_check.hpp), against CVODES'
// staggered corrector, and against the RK4-Jet path of the same problem (another
// integrator, another way of differentiating).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "optimize/calibration.hpp"
#include "optimize/co_design.hpp"
#include "optimize/gradient_check.hpp"
#include "optimize/pid_tuning.hpp"
#include "tests/support/short_co_design.hpp"

namespace simulate_problem_gradients_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

// Scaled objective gradient and Jacobian, as the gradient check sees them.
struct Derivatives {
  std::vector<double> gradient, jacobian;
};

Derivatives Evaluate(const Problem& problem, const std::vector<double>& x) {
  Derivatives d;
  d.gradient.resize(problem.NumVariables());
  d.jacobian.resize(problem.NumVariables() * problem.NumConstraints());
  std::vector<double> g(problem.NumConstraints());
  double f = 0.0;
  REQUIRE(problem.Evaluate(x, f, g, d.gradient, d.jacobian));
  const auto& v = problem.Variables();
  for (std::size_t j = 0; j < v.size(); ++j) {
    d.gradient[j] *= v[j].scale / problem.Objective().scale;
    for (std::size_t i = 0; i < problem.NumConstraints(); ++i)
      d.jacobian[i * v.size() + j] *= v[j].scale / problem.Constraints()[i].scale;
  }
  return d;
}

// Largest difference of the scaled derivatives, relative to the largest scaled derivative.
double RelativeDifference(const Derivatives& a, const Derivatives& b) {
  double largest = 0.0, difference = 0.0;
  for (std::size_t k = 0; k < a.gradient.size(); ++k) {
    largest = std::max(largest, std::abs(b.gradient[k]));
    difference = std::max(difference, std::abs(a.gradient[k] - b.gradient[k]));
  }
  for (std::size_t k = 0; k < a.jacobian.size(); ++k) {
    largest = std::max(largest, std::abs(b.jacobian[k]));
    difference = std::max(difference, std::abs(a.jacobian[k] - b.jacobian[k]));
  }
  return difference / std::max(largest, 1e-300);
}

PidTuningSpec PidSpec() {
  PidTuningSpec spec;
  spec.variables = {{"controller.position_gain", 1.0, 40.0},
                    {"controller.position_integral_time", 0.005, 1.0},
                    {"controller.position_derivative_time", 0.0, 0.1},
                    {"controller.current_gain", 0.5, 8.0},
                    {"controller.current_integral_time", 1e-4, 0.01}};
  PidScenario push;
  push.diaphragm = "downward";
  push.disturbance = true;
  push.disturbance_time = 0.15;
  spec.scenarios = {{"downward", 1000.0}, push};
  spec.step_time = 0.01;
  spec.duration = 0.3;
  spec.settle_by = 0.25;
  spec.sample_interval = 0.01;
  return spec;
}

// The short co-design problem (tests/support/short_co_design.hpp) with the back-EMF constant
// as a fourth variable and without its mechanism constraint, sampled every 1 ms (5 ms for
// the response time).
CoDesignSpec CoDesign() {
  CoDesignSpec spec = testing::ShortCoDesignSpec();
  spec.variables.insert(spec.variables.begin() + 2, DesignVariableSpec{"motor.back_emf_constant", 0.05, 0.3});
  spec.mechanism_constraints.clear();
  spec.sample_interval = 1e-3;
  spec.response_sample_interval = 5e-3;
  return spec;
}

CalibrationSpec Calibration() {
  CalibrationSpec spec;
  spec.variables = {{"motor.back_emf_constant", 0.03, 0.3}, {"motor.coil_resistance", 0.2, 2.0}};
  spec.scenarios = {{"upward", true, 0.1}, {"downward", false, 0.1}};
  spec.motor_angle_step = 10.0;
  spec.duration = 0.35;
  return spec;
}

// The problem on CVODES at rtol 1e-10 against central differences (scaled step 1e-5:
// the adaptive solution's noise, ~rtol/step, stays below the differences' own error, which
// is ~1e-3 near the C¹ kinks of the smooth saturations), against the problem on RK4-Jet
// at 0.1 ms, and against itself at the default tolerance.
template <class ProblemType, class Spec>
void CheckProblem(Spec spec, double rk4_agreement) {
  REQUIRE(spec.integrator == ClosedLoopIntegrator::cvodes);  // the default
  spec.relative_tolerance = 1e-10;
  spec.absolute_tolerance = 1e-12;
  const ProblemType tight(ForceAidedSystem<double>{}, spec);
  std::vector<double> x = tight.StartDesign();
  x.resize(tight.NumVariables(), 0.0);
  tight.CompleteStart(x);
  // function_noise 2e-8: an absolute floor of 2e-3 (scaled) at h = 1e-5 for the differences'
  // own error near the kinks (as the studies' twin check, studies/kinds/optimize_common.hpp).
  const GradientCheckReport report = CheckGradients(tight, x, 1e-5, 2e-3, 2e-8);
  INFO("worst: " << report.worst[0].function << " / " << report.worst[0].variable << " analytic "
                 << report.worst[0].analytic << " numeric " << report.worst[0].numeric);
  CHECK(report.passed);
  const Derivatives exact = Evaluate(tight, x);
  Spec rk4_spec = spec;
  rk4_spec.integrator = ClosedLoopIntegrator::rk4;
  const Derivatives rk4 = Evaluate(ProblemType(ForceAidedSystem<double>{}, rk4_spec), x);
  CHECK(RelativeDifference(rk4, exact) < rk4_agreement);
  // The default tolerance gives the same derivatives to its accuracy.
  Spec default_spec = spec;
  default_spec.relative_tolerance = Spec{}.relative_tolerance;
  default_spec.absolute_tolerance = Spec{}.absolute_tolerance;
  const Derivatives by_default = Evaluate(ProblemType(ForceAidedSystem<double>{}, default_spec), x);
  CHECK(RelativeDifference(by_default, exact) < 1e-5);
  // CVODES' staggered corrector, the other choice: the same derivatives at rtol 1e-10 (two
  // different corrector iterations converging to one BDF solution) and at the default.
  REQUIRE(spec.corrector == GradientCorrector::augmented);  // the default
  Spec staggered_spec = spec;
  staggered_spec.corrector = GradientCorrector::staggered;
  const Derivatives staggered = Evaluate(ProblemType(ForceAidedSystem<double>{}, staggered_spec), x);
  CHECK(RelativeDifference(staggered, exact) < 1e-7);
  staggered_spec.relative_tolerance = default_spec.relative_tolerance;
  staggered_spec.absolute_tolerance = default_spec.absolute_tolerance;
  const Derivatives staggered_by_default = Evaluate(ProblemType(ForceAidedSystem<double>{}, staggered_spec), x);
  CHECK(RelativeDifference(staggered_by_default, exact) < 1e-5);
}

}  // namespace

TEST_CASE("Problem 2 on CVODES sensitivities: gradients match central differences and RK4-Jet",
          "[optimize][gradient][pid][sensitivity]") {
  CheckProblem<PidTuningProblem>(PidSpec(), 2e-3);
}

TEST_CASE("Problem 3a on CVODES sensitivities: Jacobian matches central differences and RK4-Jet",
          "[optimize][gradient][co_design][sensitivity]") {
  CheckProblem<CoDesignProblem>(CoDesign(), 2e-3);
}

TEST_CASE("Problem 3b on CVODES sensitivities: gradient matches central differences and RK4-Jet",
          "[optimize][gradient][calibration][sensitivity]") {
  CheckProblem<CalibrationProblem>(Calibration(), 2e-3);
}

}  // namespace simulate_problem_gradients_test
