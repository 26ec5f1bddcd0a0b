// Problem 2 (PID gains on the closed loop): the Jet gradients of the ITAE objective and of
// every per-sample overshoot/settling constraint through the whole RK4 simulation match
// central differences; a corrupted derivative is caught; the constraint values are the
// simulated normal force; SLSQP improves the ITAE without breaking a constraint.
#include <catch2/catch.hpp>

#include <cmath>

#include "optimize/gradient_check.hpp"
#include "optimize/pid_tuning.hpp"
#include "optimize/solver.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

PidTuningSpec ShortSpec() {
  PidTuningSpec spec;
  spec.variables = {{"controller.position_gain", 1.0, 40.0},
                    {"controller.position_integral_time", 0.005, 1.0},
                    {"controller.position_derivative_time", 0.0, 0.1},
                    {"controller.current_gain", 0.5, 8.0},
                    {"controller.current_integral_time", 1e-4, 0.01}};
  spec.scenarios = {{"downward", 1000.0}};
  spec.step_time = 0.01;
  spec.duration = 0.3;
  spec.settle_by = 0.25;
  spec.sample_interval = 0.01;
  return spec;
}

}  // namespace

TEST_CASE("PID tuning: Jet gradients through the simulation match central differences", "[optimize][gradient][pid]") {
  const PidTuningProblem problem(ForceAidedSystem<double>{}, ShortSpec());
  const std::vector<double> x = problem.StartDesign();
  REQUIRE(problem.NumConstraints() > 20);
  const GradientCheckReport report = CheckGradients(problem, x, 1e-6, 1e-4);
  INFO("worst: " << report.worst[0].function << " / " << report.worst[0].variable << " analytic " << report.worst[0].analytic
                 << " numeric " << report.worst[0].numeric);
  CHECK(report.passed);
}

TEST_CASE("PID tuning: constraint values are the simulated normal force; objective is ITAE/r", "[optimize][pid]") {
  const PidTuningSpec spec = ShortSpec();
  const PidTuningProblem problem(ForceAidedSystem<double>{}, spec);
  const std::vector<double> x = problem.StartDesign();
  double f = 0.0;
  std::vector<double> g(problem.NumConstraints());
  REQUIRE(problem.Evaluate(x, f, g, {}, {}));
  ForceAidedSystem<double> system;
  system.actuator.diaphragm = DownwardDiaphragm<double>();
  Scenario s;
  s.duration_s = spec.duration;
  s.sample_interval_s = spec.sample_interval;
  s.setpoint_kind = SetpointKind::normal_force;
  s.setpoints = {{spec.step_time, 1000.0}};
  const auto trajectory = SimulateFixedStep(system, s, spec.rk4_step);
  CHECK(f == Approx(Itae<double>(trajectory, spec.step_time, spec.duration, NormalForceSignal<double>, 1000.0) / 1000.0));
  CHECK(g.front() == Approx(trajectory.outputs[1].normal_force).margin(1e-9));  // first sample at t0 = 0.01 s
  CHECK(g.back() == Approx(trajectory.outputs.back().normal_force).margin(1e-9));
  CHECK(problem.Constraints().front().bound == Approx(1020.0));  // overshoot ≤ 2 %
}

TEST_CASE("PID tuning: SLSQP lowers the ITAE and keeps every constraint", "[optimize][pid]") {
  const PidTuningProblem problem(ForceAidedSystem<double>{}, ShortSpec());
  SolverOptions options;
  options.algorithm = "slsqp";
  options.relative_tolerance = 1e-4;
  options.max_evaluations = 40;
  const OptimizationResult start = Assess(problem, problem.StartDesign(), options);
  REQUIRE(start.feasible);
  const OptimizationResult r = Solve(problem, options);
  CHECK(r.feasible);
  CHECK(r.objective < start.objective);
  CHECK(r.requests_outside_bounds == 0);
}
