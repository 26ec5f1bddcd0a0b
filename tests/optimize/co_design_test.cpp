// Problem 3a (co-design of mechanism and gains on the closed loop): the Jet Jacobian of
// the closed-loop constraints and the mapped quasi-static mechanism constraints match
// central differences; the epigraph start equals the sampled peak power; the response
// deadline constraint agrees with the measured t90; the mechanism rows equal Problem 1's
// constraints; bad specs are refused; Ipopt finds the least current limit meeting the deadline.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "optimize/co_design.hpp"
#include "optimize/gradient_check.hpp"
#include "optimize/solver.hpp"
#include "tests/support/short_co_design.hpp"

namespace optimize_co_design_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

/// The short co-design problem (tests/support/short_co_design.hpp) on the RK4-Jet path;
/// CVODES: tests/optimize/problem_gradients_test.cpp.
CoDesignSpec ShortSpec() {
  CoDesignSpec spec = clutchopt::testing::ShortCoDesignSpec();
  spec.integrator = ClosedLoopIntegrator::rk4;
  return spec;
}

std::size_t CountGroup(const Problem& problem, const std::string& group) {
  const auto& c = problem.Constraints();
  return static_cast<std::size_t>(std::count_if(c.begin(), c.end(), [&](const ConstraintInfo& i) { return i.group == group; }));
}

}  // namespace

TEST_CASE("co-design: Jet Jacobian through the simulation and the mechanism rows match central differences",
          "[optimize][gradient][co_design]") {
  const CoDesignProblem problem(ForceAidedSystem<double>{}, ShortSpec());
  const std::vector<double> x = problem.StartDesign();
  REQUIRE(CountGroup(problem, "fail_safe") > 0);
  REQUIRE(CountGroup(problem, "peak_power epigraph") > 100);
  const GradientCheckReport report = CheckGradients(problem, x, 1e-6, 1e-4);
  INFO("worst: " << report.worst[0].function << " / " << report.worst[0].variable << " analytic " << report.worst[0].analytic
                 << " numeric " << report.worst[0].numeric);
  CHECK(report.passed);
  CHECK(report.derivatives_checked == static_cast<int>((problem.NumConstraints() + 1) * problem.NumVariables()));
}

TEST_CASE("co-design: the start's peak bound is the sampled peak power - and its epigraph row binds there",
          "[optimize][co_design]") {
  for (const auto power : {MotorPowerMeasure::mechanical, MotorPowerMeasure::electrical}) {
    CoDesignSpec spec = ShortSpec();
    spec.power = power;
    const CoDesignProblem problem(ForceAidedSystem<double>{}, spec);
    const std::vector<double> x = problem.StartDesign();
    const auto figures = problem.Figures(x);
    REQUIRE(figures.size() == 1);
    CHECK(x.back() == Approx(figures[0].peak_power_W).epsilon(1e-12));
    if (power == MotorPowerMeasure::electrical) CHECK(figures[0].peak_power_W == Approx(figures[0].peak_electrical_power_W));
    // The sampled peak from the trajectory itself.
    const auto trajectory = problem.Simulate(x, 0);
    const ForceAidedSystem<double> system = problem.SystemAt(x);
    double peak = 0.0;
    for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
      if (trajectory.time[k] < spec.step_time - 1e-12) continue;
      const auto& o = trajectory.outputs[k];
      const double p = power == MotorPowerMeasure::electrical ? o.voltage * o.current
                                                              : system.actuator.motor.torque_constant * o.current * o.motor_speed;
      peak = std::max(peak, p);
    }
    CHECK(x.back() == Approx(peak).epsilon(1e-9));
    double f = 0.0;
    std::vector<double> g(problem.NumConstraints());
    REQUIRE(problem.Evaluate(x, f, g, {}, {}));
    CHECK(f == x.back());
    double smallest_epigraph = 1e300;
    for (std::size_t i = 0; i < g.size(); ++i)
      if (problem.Constraints()[i].group == "peak_power epigraph") smallest_epigraph = std::min(smallest_epigraph, g[i]);
    CHECK(smallest_epigraph == Approx(0.0).margin(1e-9 * peak));
  }
}

TEST_CASE("co-design: the response constraint holds exactly when t90 is within the deadline", "[optimize][co_design]") {
  CoDesignSpec spec = ShortSpec();
  spec.mechanism_constraints.clear();
  const double t90 = CoDesignProblem(ForceAidedSystem<double>{}, spec).Figures(CoDesignProblem(ForceAidedSystem<double>{}, spec).StartDesign())[0].t90_s;
  REQUIRE(std::isfinite(t90));
  REQUIRE(t90 < 0.26);
  for (const double deadline : {t90 - 0.006, t90 + 0.006}) {
    spec.response_time_max = deadline;
    const CoDesignProblem problem(ForceAidedSystem<double>{}, spec);
    const std::vector<double> x = problem.StartDesign();
    double f = 0.0;
    std::vector<double> g(problem.NumConstraints());
    REQUIRE(problem.Evaluate(x, f, g, {}, {}));
    bool all_met = true;
    std::size_t count = 0;
    for (std::size_t i = 0; i < g.size(); ++i) {
      const auto& info = problem.Constraints()[i];
      if (info.group != "response_time") continue;
      ++count;
      CHECK(info.bound == Approx(0.9 * 1000.0));
      all_met = all_met && g[i] >= info.bound;
    }
    REQUIRE(count > 0);
    INFO("deadline " << deadline << " s, t90 " << t90 << " s");
    CHECK(all_met == (deadline > t90));
  }
}

TEST_CASE("co-design: mechanism rows are Problem 1's constraints for each scenario diaphragm", "[optimize][co_design]") {
  CoDesignSpec spec = ShortSpec();
  spec.scenarios = {{"downward", 1000.0}, {"upward", 1000.0}};
  const CoDesignProblem problem(ForceAidedSystem<double>{}, spec);
  REQUIRE(problem.MechanismDiaphragms() == std::vector<std::string>{"downward", "upward"});
  std::vector<double> x = problem.StartDesign();
  x[0] = 6000.0;  // a preload other than the paper's
  const std::size_t n = x.size(), m = problem.NumConstraints();
  double f = 0.0;
  std::vector<double> g(m), jacobian(m * n);
  REQUIRE(problem.Evaluate(x, f, g, {}, jacobian));
  std::size_t row = 0;
  while (problem.Constraints()[row].group != "fail_safe") ++row;
  for (const std::string diaphragm : {"downward", "upward"}) {
    ActuatorParams<double> params;
    params.diaphragm = NamedDiaphragm<double>(diaphragm);
    QuasiStaticDesignSpec qs;
    qs.variables = {{"spring.preload", 500.0, 8000.0}, {"limits.current_limit", 1.0, 8.0}};
    qs.constraints = spec.mechanism_constraints;
    qs.objective.measure = ObjectiveMeasure::at_target;
    qs.target_normal_force = 1000.0;
    qs.travel_points = spec.travel_points;
    const QuasiStaticDesignProblem reference(params, qs);
    const std::vector<double> xm = {x[0], x[1]};
    std::vector<double> gm(reference.NumConstraints()), jm(reference.NumConstraints() * 2);
    double fm = 0.0;
    REQUIRE(reference.Evaluate(xm, fm, gm, {}, jm));
    for (std::size_t i = 0; i < gm.size(); ++i, ++row) {
      CHECK(problem.Constraints()[row].name.starts_with(diaphragm + ": "));
      CHECK(g[row] == Approx(gm[i]).epsilon(1e-14));
      CHECK(jacobian[row * n + 0] == Approx(jm[i * 2 + 0]).epsilon(1e-14));
      CHECK(jacobian[row * n + 1] == Approx(jm[i * 2 + 1]).epsilon(1e-14));
      CHECK(jacobian[row * n + 2] == 0.0);  // the gain does not enter the quasi-static model
      CHECK(jacobian[row * n + 3] == 0.0);  // nor the peak bound
    }
  }
  CHECK(row == m);
}

TEST_CASE("co-design: bad specifications are refused with the field named", "[optimize][co_design]") {
  const ForceAidedSystem<double> base;
  CoDesignSpec gains_only = ShortSpec();
  gains_only.variables = {{"controller.position_gain", 1.0, 40.0}};
  CHECK_THROWS_WITH(CoDesignProblem(base, gains_only), Catch::Contains("mechanism constraints"));
  CoDesignSpec diaphragm = ShortSpec();
  diaphragm.variables.push_back({"diaphragm.kiss_point", 1e-3, 2e-3});
  CHECK_THROWS_WITH(CoDesignProblem(base, diaphragm), Catch::Contains("diaphragm"));
  CoDesignSpec unknown = ShortSpec();
  unknown.variables.push_back({"controller.position_gane", 1.0, 2.0});
  CHECK_THROWS_WITH(CoDesignProblem(base, unknown), Catch::Contains("controller.position_gane"));
  CoDesignSpec stride = ShortSpec();
  stride.response_sample_interval = 3e-4;
  CHECK_THROWS_WITH(CoDesignProblem(base, stride), Catch::Contains("multiple"));
  CoDesignSpec late = ShortSpec();
  late.response_time_max = 0.4;
  CHECK_THROWS_WITH(CoDesignProblem(base, late), Catch::Contains("duration"));
  CoDesignSpec bounds = ShortSpec();
  bounds.variables[1] = {"limits.current_limit", 8.0, 1.0};
  CHECK_THROWS_WITH(CoDesignProblem(base, bounds), Catch::Contains("limits.current_limit"));
}

TEST_CASE("co-design: Ipopt finds the least current limit that meets the deadline - and the least peak power with it",
          "[optimize][co_design]") {
  CoDesignSpec spec = ShortSpec();
  spec.variables = {{"spring.preload", 500.0, 8000.0}, {"limits.current_limit", 1.0, 8.0}};
  const CoDesignProblem problem(ForceAidedSystem<double>{}, spec);
  SolverOptions options;
  options.algorithm = "ipopt";
  options.start = problem.StartDesign();
  options.relative_tolerance = 1e-6;
  options.feasibility_tolerance = 1e-4;  // scaled: 6 mW of power, 6 mN of force
  options.max_evaluations = 150;
  const OptimizationResult result = Solve(problem, options);
  const double start_peak = problem.StartDesign().back();
  INFO(result.status << "; objective " << result.objective << " W from " << start_peak << " W, current limit "
                     << result.x[1] << " A");
  REQUIRE(result.feasible);
  CHECK(result.objective < 0.7 * start_peak);
  for (std::size_t j = 0; j < result.x.size(); ++j) {
    CHECK(result.x[j] >= problem.Variables()[j].lower);
    CHECK(result.x[j] <= problem.Variables()[j].upper);
  }
  // The bound is the peak of the optimum's own response, and the response meets its limits.
  const auto figures = problem.Figures(result.x);
  CHECK(figures[0].peak_power_W == Approx(result.objective).epsilon(1e-4));
  CHECK(figures[0].t90_s <= spec.response_time_max + 1e-9);
  CHECK(figures[0].overshoot_1 <= spec.overshoot_max + 1e-6);
  // Optimal: a 3 % lower current limit misses the response deadline (the binding limit).
  std::vector<double> lower = result.x;
  lower[1] *= 0.97;
  problem.CompleteStart(lower);
  double f = 0.0;
  std::vector<double> g(problem.NumConstraints());
  REQUIRE(problem.Evaluate(lower, f, g, {}, {}));
  bool response_missed = false;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const auto& info = problem.Constraints()[i];
    if (info.group == "response_time" || info.group == "settling") response_missed = response_missed || g[i] < info.bound;
  }
  CHECK(response_missed);
}

}  // namespace optimize_co_design_test
