// The epsilon-constraint method on two convex quadratics whose front is known in closed form
// (tests/support/multi_objective_test_problems.hpp): the hypervolume within 1 % of the analytic one,
// every point feasible, non-dominated and on the analytic curve; with the constraint y ≥ c
// the unconstrained front (y = 0) is infeasible and the front moves by c² in both objectives.
// Polishing (PolishFront) moves random feasible designs onto that curve, never worse in an
// objective, and keeps points already on it.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "optimize/epsilon_constraint.hpp"
#include "optimize/gradient_check.hpp"
#include "tests/support/multi_objective_test_problems.hpp"

namespace optimize_epsilon_constraint_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::optimize;
using clutchopt::testing::TwoQuadratics;

namespace {

std::vector<std::vector<double>> FrontObjectives(const MultiObjectiveProblem& problem, const std::vector<EpsilonPoint>& points,
                                                 std::vector<EvaluatedDesign>* designs_out = nullptr) {
  std::vector<EvaluatedDesign> designs;
  for (const auto& p : points) designs.push_back(p.design);
  std::vector<std::vector<double>> front;
  for (std::size_t i : FrontOf(problem, designs)) {
    front.push_back(MinimizationForm(problem, designs[i].objectives));
    if (designs_out) designs_out->push_back(designs[i]);
  }
  return front;
}

}  // namespace

TEST_CASE("the epsilon problem's derivatives match central differences, epigraph included") {
  const TwoQuadratics problem(0.2);
  const EpsilonTask task{0, {std::nan(""), -0.4}, {0.3, 0.5}};
  const EpsilonProblem single(problem, task);
  REQUIRE(single.HasEpigraph());
  REQUIRE(single.NumVariables() == 3);
  REQUIRE(single.NumConstraints() == 1 + 1 + 2);  // y ≥ c, the bound on −f2, two epigraph rows
  auto x = single.Start();
  CHECK(x[2] == Approx(0.34));  // t = f1 at the start: 0.09 + 0.25
  x[2] += 0.1;
  const auto report = CheckGradients(single, x);
  CHECK(report.passed);
}

TEST_CASE("epsilon-constraint reaches the analytic front of two quadratics") {
  // SLSQP on 21 points (the 1 % hypervolume test); Ipopt on 4 (its start-up costs ~2 s a
  // solve in the sanitizer build; the points must still lie on the curve).
  const std::string algorithm = GENERATE(std::string("slsqp"), std::string("ipopt"));
  const double c = GENERATE(0.0, 0.3);
  CAPTURE(algorithm, c);
  const bool full = algorithm == "slsqp";
  if (!full && c == 0.0) return;
  const TwoQuadratics problem(c);
  SolverOptions solver;
  solver.algorithm = algorithm;
  solver.relative_tolerance = 1e-10;
  EpsilonOptions options;
  options.points = full ? 21 : 4;
  options.start = {1.7, 1.2};
  const auto points = RunEpsilonConstraint(problem, options, solver);
  CHECK(points.size() == 2 + static_cast<std::size_t>(options.points));
  // The anchors are the single-objective optima (0, c) and (1, c).
  REQUIRE(points[0].design.feasible);
  CHECK(points[0].design.x[0] == Approx(0.0).margin(1e-5));
  CHECK(points[0].design.x[1] == Approx(c).margin(1e-5));
  CHECK(points[1].design.x[0] == Approx(1.0).margin(1e-5));

  std::vector<EvaluatedDesign> designs;
  const auto front = FrontObjectives(problem, points, &designs);
  CHECK(front.size() >= static_cast<std::size_t>(options.points) - 1);
  const double c2 = c * c;
  for (std::size_t i = 0; i < front.size(); ++i) {
    CHECK(designs[i].feasible);
    if (c > 0.0) CHECK(designs[i].x[1] >= c - 1e-6);
    // On the analytic curve f2 = (1 − √(f1 − c²))² + c².
    const double f1 = front[i][0];
    CHECK(f1 >= c2 - 1e-6);
    CHECK(front[i][1] == Approx(std::pow(1.0 - std::sqrt(std::max(0.0, f1 - c2)), 2) + c2).margin(1e-4));
    bool dominated = false;
    for (std::size_t j = 0; j < front.size(); ++j) dominated = dominated || Dominates(front[j], front[i]);
    CHECK_FALSE(dominated);
  }
  if (!full) return;
  const double reference = 2.0;
  const double hv = Hypervolume(front, std::vector<double>{reference, reference});
  CHECK(hv <= problem.Hypervolume(reference) * (1 + 1e-9));
  CHECK(hv >= 0.99 * problem.Hypervolume(reference));
}

TEST_CASE("the plan asks anchors first, then two chains that meet in the middle") {
  const TwoQuadratics problem;
  EpsilonConstraintPlan plan(problem, {5, {1.7, 1.2}});
  CHECK(plan.MaxTasks() == 7);
  SolverOptions solver;
  solver.algorithm = "slsqp";
  std::vector<std::size_t> round_sizes;
  for (auto tasks = plan.Ask(); !tasks.empty(); tasks = plan.Ask()) {
    round_sizes.push_back(tasks.size());
    std::vector<EpsilonPoint> results;
    for (const auto& t : tasks) results.push_back(SolveEpsilonTask(problem, t, solver));
    plan.Tell(results);
  }
  // 2 anchors; 5 grid points as chains of 3 and 2.
  CHECK(round_sizes == std::vector<std::size_t>{2, 2, 2, 1});
  // The bound on −f2 (maximised) runs from the loosest (−1, at min f1) towards the tightest (0).
  const auto& tasks = plan.Tasks();
  CHECK(tasks[2].epsilon[1] == Approx(-1.0).margin(1e-6));
  CHECK(tasks[3].epsilon[1] == Approx(0.0).margin(1e-6));
  CHECK(tasks[4].epsilon[1] == Approx(-0.75).margin(1e-6));
  // The second solve of a chain starts where the chain's first ended.
  CHECK(tasks[4].start == plan.Results()[2].design.x);
}

TEST_CASE("polishing moves feasible designs onto the analytic front, no objective worse, and keeps front points") {
  const TwoQuadratics problem(0.3);
  const double c2 = 0.09, tolerance = 1e-6;
  SolverOptions solver;
  solver.algorithm = "slsqp";
  solver.relative_tolerance = 1e-10;
  solver.feasibility_tolerance = tolerance;
  std::mt19937 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 2.0);
  std::vector<EvaluatedDesign> points;
  while (points.size() < 20) {  // feasible (y ≥ c) and off the front (y > c + 0.05)
    const std::vector<double> x = {uniform(random), uniform(random)};
    if (x[1] > 0.35) points.push_back(EvaluateDesign(problem, x, tolerance));
  }
  const auto polished = PolishFront(problem, points, solver);
  REQUIRE(polished.size() == points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    CAPTURE(i, points[i].x[0], points[i].x[1]);
    const auto& p = polished[i];
    CHECK(p.moved);
    CHECK(p.design.feasible);
    const auto before = MinimizationForm(problem, points[i].objectives), after = MinimizationForm(problem, p.design.objectives);
    for (std::size_t o = 0; o < 2; ++o) CHECK(after[o] <= before[o] + tolerance);
    // Minimising f1 with f2 bounded at the point's own value: on the curve (y = c) where f2 is
    // at that bound, or, for a point beyond the front's end (f2 ≥ 1 + c²), at that end (0, c)
    // (f1 is flat there, so x only to about the square root of the tolerance).
    CHECK(p.design.x[1] == Approx(0.3).margin(1e-5));
    const double f1 = after[0];
    if (before[1] < 1.0 + c2) {
      CHECK(after[1] == Approx(before[1]).margin(1e-5));
      CHECK(after[1] == Approx(std::pow(1.0 - std::sqrt(std::max(0.0, f1 - c2)), 2) + c2).margin(1e-5));
    } else {
      CHECK(p.design.x[0] == Approx(0.0).margin(1e-4));
    }
  }
  // A front point is kept as it is: the solve finds nothing better than the slack.
  const auto again = PolishFront(problem, {polished[0].design}, solver);
  CHECK_FALSE(again[0].moved);
  CHECK(again[0].design.x == polished[0].design.x);
}

}  // namespace optimize_epsilon_constraint_test
