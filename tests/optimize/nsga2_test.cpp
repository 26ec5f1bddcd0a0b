// NSGA-II with constrained domination on two quadratics with an analytic front
// (tests/support/multi_objective_test_problems.hpp): the hypervolume of the non-dominated archive
// within 1 % of the analytic one, every point feasible and non-dominated, the constraint's
// shift of the front by c², and the same seed giving the same designs.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "optimize/epsilon_constraint.hpp"
#include "optimize/nsga2.hpp"
#include "tests/support/multi_objective_test_problems.hpp"

namespace optimize_nsga2_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::optimize;
using clutchopt::testing::TwoQuadratics;

TEST_CASE("NSGA-II reaches the analytic front, feasible only") {
  const double c = GENERATE(0.0, 0.3);
  CAPTURE(c);
  const TwoQuadratics problem(c);
  Nsga2Options options;
  options.population = 40;
  options.generations = 60;
  options.seed = 7;
  const auto all = RunNsga2(problem, options, 1e-9);
  CHECK(all.size() == 40u * 61u);
  const auto front_index = FrontOf(problem, all);
  std::vector<std::vector<double>> front;
  for (std::size_t i : front_index) front.push_back(MinimizationForm(problem, all[i].objectives));
  CHECK(front.size() >= 20);
  const double c2 = c * c;
  for (std::size_t i = 0; i < front.size(); ++i) {
    const auto& d = all[front_index[i]];
    CHECK(d.feasible);
    if (c > 0.0) CHECK(d.x[1] >= c - 1e-9);
    CHECK(front[i][0] >= c2 - 1e-9);
    CHECK(front[i][1] >= c2 - 1e-9);
    bool dominated = false;
    for (std::size_t j = 0; j < front.size(); ++j) dominated = dominated || Dominates(front[j], front[i]);
    CHECK_FALSE(dominated);
  }
  const double hv = Hypervolume(front, std::vector<double>{2.0, 2.0});
  CHECK(hv <= problem.Hypervolume(2.0) * (1 + 1e-9));
  CHECK(hv >= 0.99 * problem.Hypervolume(2.0));
  // The constraint's effect by hand: the front moves by c² in both objectives, so its ideal
  // point is (c², c²) and it loses HV(0) − HV(c) = 2Rc² − c⁴ of hypervolume (R = 2).
  const auto ideal = IdealPoint(front);
  CHECK(ideal[0] == Approx(c2).margin(2e-3));
  CHECK(ideal[1] == Approx(c2).margin(2e-3));
  const TwoQuadratics free;
  CHECK(free.Hypervolume(2.0) - hv >= 2 * 2.0 * c2 - c2 * c2 - 1e-12);
}

TEST_CASE("the same seed gives the same designs, another seed others") {
  const TwoQuadratics problem(0.3);
  Nsga2Options options;
  options.population = 12;
  options.generations = 5;
  options.seed = 3;
  const auto a = RunNsga2(problem, options, 1e-9);
  const auto b = RunNsga2(problem, options, 1e-9);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) CHECK(a[i].x == b[i].x);
  options.seed = 4;
  const auto other = RunNsga2(problem, options, 1e-9);
  CHECK(other[0].x != a[0].x);
}

TEST_CASE("a feasible design outranks every infeasible one, and less violation outranks more") {
  // Population of 8 told by hand: 2 feasible, 6 infeasible; after the first Tell the
  // survivors are all 8 (N of N); the tournament order shows in the next generation's parents.
  Nsga2 loop({0.0}, {1.0}, {8, 1, 0.9, 10, 0.1, 20, 1});
  const auto first = loop.Ask();
  REQUIRE(first.size() == 8);
  std::vector<Nsga2Fitness> fitness(8);
  for (std::size_t i = 0; i < 8; ++i) {
    fitness[i].feasible = i < 2;
    fitness[i].violation = i < 2 ? 0.0 : static_cast<double>(i);
    fitness[i].objectives = {static_cast<double>(i), static_cast<double>(8 - i)};
  }
  loop.Tell(fitness);
  const auto second = loop.Ask();
  REQUIRE(second.size() == 8);
  // Offspring with fitness: feasible and dominating everything (0,0) for child 0; the rest
  // infeasible with violation 100 (worse than every parent).
  std::vector<Nsga2Fitness> children(8);
  for (std::size_t i = 0; i < 8; ++i) {
    children[i].feasible = i == 0;
    children[i].violation = i == 0 ? 0.0 : 100.0;
    children[i].objectives = {-1.0, -1.0};
  }
  loop.Tell(children);
  // Survivors, best first: the dominating child, the two feasible parents, then the
  // infeasible parents by violation 2 < 3 < ... ; the infeasible children are out.
  const auto& survivors = loop.population_fitness();
  REQUIRE(survivors.size() == 8);
  CHECK(survivors[0].objectives == std::vector<double>{-1.0, -1.0});
  CHECK(survivors[1].feasible);
  CHECK(survivors[2].feasible);
  for (std::size_t i = 3; i < 8; ++i) CHECK(survivors[i].violation == Approx(static_cast<double>(i - 1)));
}

}  // namespace optimize_nsga2_test
