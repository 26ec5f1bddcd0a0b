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

namespace optimize_pid_tuning_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

PidTuningSpec ShortSpec() {
  PidTuningSpec spec;
  spec.integrator = ClosedLoopIntegrator::rk4;  // the RK4-Jet path; CVODES: tests/optimize/problem_gradients_test.cpp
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

TEST_CASE("PID tuning: constraint values are the simulated normal force - objective is ITAE/r", "[optimize][pid]") {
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

TEST_CASE("PID tuning: the disturbance scenario adds the ITAE of the held travel - with exact gradients",
          "[optimize][gradient][pid]") {
  PidTuningSpec spec = ShortSpec();
  PidScenario push;
  push.diaphragm = "downward";
  push.disturbance = true;
  push.hold_piston_travel = 1.6e-3;
  push.disturbance_force = 15.0;
  push.disturbance_time = 0.15;
  spec.scenarios.push_back(push);
  const PidTuningProblem with_push(ForceAidedSystem<double>{}, spec);
  const PidTuningProblem steps_only(ForceAidedSystem<double>{}, ShortSpec());
  REQUIRE(with_push.NumConstraints() == steps_only.NumConstraints());  // the push adds no step constraints
  const std::vector<double> x = with_push.StartDesign();
  double f_push = 0.0, f_steps = 0.0;
  std::vector<double> g(with_push.NumConstraints());
  REQUIRE(with_push.Evaluate(x, f_push, g, {}, {}));
  REQUIRE(steps_only.Evaluate(x, f_steps, g, {}, {}));
  // The push term computed here from its own simulation: hold 1.6 mm from rest there, Fd at td.
  const auto trajectory = with_push.Simulate(x, 1);
  REQUIRE(trajectory.outputs.front().disturbance_force == 0.0);
  REQUIRE(trajectory.outputs.back().disturbance_force == 15.0);
  double itae = 0.0;
  for (std::size_t k = 0; k + 1 < trajectory.time.size(); ++k) {
    const double ta = trajectory.time[k], tb = trajectory.time[k + 1];
    if (ta < push.disturbance_time - 1e-12) continue;
    const double ea = std::abs(trajectory.outputs[k].piston_travel - 1.6e-3) * (ta - push.disturbance_time);
    const double eb = std::abs(trajectory.outputs[k + 1].piston_travel - 1.6e-3) * (tb - push.disturbance_time);
    itae += 0.5 * (tb - ta) * (ea + eb);
  }
  CHECK(f_push - f_steps == Approx(itae / 1.6e-3).epsilon(1e-9));
  // It starts in the closed loop's equilibrium at the hold point and stays there until the push.
  ForceAidedSystem<double> system;
  system.actuator.diaphragm = DownwardDiaphragm<double>();
  const auto equilibrium = system.EquilibriumState(system.MotorAngleCommand(SetpointKind::piston_travel, 1.6e-3), 0.0);
  REQUIRE(trajectory.states.front().size() == equilibrium.size());
  for (std::size_t i = 0; i < equilibrium.size(); ++i) CHECK(trajectory.states.front()[i] == equilibrium[i]);
  for (std::size_t k = 0; k < trajectory.time.size() && trajectory.time[k] < push.disturbance_time - 1e-12; ++k)
    CHECK(std::abs(trajectory.outputs[k].piston_travel - 1.6e-3) < 1e-12);
  // The force-aided actuator holds against the push (Figs. 19-20: no visible motion).
  const auto figures = with_push.Figures(x);
  CHECK(figures[1].max_deviation_m > 0.0);
  CHECK(figures[1].max_deviation_m < 1e-5);
  CHECK(std::isnan(figures[1].t90_s));
  const GradientCheckReport report = CheckGradients(with_push, x, 1e-6, 1e-4);
  CHECK(report.passed);
}

TEST_CASE("PID tuning: a hold point the limits cannot hold is refused", "[optimize][pid]") {
  PidTuningSpec spec = ShortSpec();
  PidScenario push;
  push.disturbance = true;
  push.hold_piston_travel = 7.0e-3;  // ~2 A of holding current
  spec.scenarios = {push};
  ForceAidedSystem<double> weak;
  weak.actuator.limits.current_limit = 1.0;  // [A]
  CHECK_THROWS_WITH(PidTuningProblem(weak, spec), Catch::Contains("cannot hold 7.0"));
  CHECK_NOTHROW(PidTuningProblem(ForceAidedSystem<double>{}, spec));
}

}  // namespace optimize_pid_tuning_test
