// Dominance, the non-domination filter, the hypervolume (pagmo) and the knee point on
// point sets whose answers are worked out by hand in the comments.
#include <catch2/catch.hpp>

#include <vector>

#include "optimize/multi_objective.hpp"
#include "tests/support/multi_objective_test_problems.hpp"

namespace optimize_multi_objective_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::optimize;

TEST_CASE("dominance is strict in one objective and weak in the others") {
  CHECK(Dominates(std::vector<double>{1, 2}, std::vector<double>{1, 3}));
  CHECK_FALSE(Dominates(std::vector<double>{1, 3}, std::vector<double>{1, 3}));
  CHECK_FALSE(Dominates(std::vector<double>{1, 4}, std::vector<double>{2, 3}));
  CHECK(Dominates(std::vector<double>{0, 0, 0}, std::vector<double>{0, 0, 1}));
}

TEST_CASE("the non-domination filter keeps the first of duplicates and drops dominated points") {
  // (2,3) is dominated by (2,2); the second (2,2) duplicates the first.
  const std::vector<std::vector<double>> points = {{1, 3}, {2, 2}, {2, 3}, {3, 1}, {2, 2}, {0.5, 5}};
  CHECK(NonDominated(points) == std::vector<std::size_t>{0, 1, 3, 5});
}

TEST_CASE("hypervolume of staircases by hand") {
  // {(1,3),(2,2),(3,1)} against (4,4): columns of heights 1, 2, 3 over unit widths = 6.
  CHECK(Hypervolume({{1, 3}, {2, 2}, {3, 1}}, std::vector<double>{4, 4}) == Approx(6.0).epsilon(1e-12));
  // A point outside the reference box adds nothing.
  CHECK(Hypervolume({{1, 3}, {2, 2}, {3, 1}, {5, 0}}, std::vector<double>{4, 4}) == Approx(6.0).epsilon(1e-12));
  CHECK(Hypervolume({}, std::vector<double>{4, 4}) == 0.0);
  // Three objectives: boxes 2·1·1 = 2 and 1·2·2 = 4 overlapping in [2,3]³ (volume 1): 5.
  CHECK(Hypervolume({{1, 2, 2}, {2, 1, 1}}, std::vector<double>{3, 3, 3}) == Approx(5.0).epsilon(1e-12));
}

TEST_CASE("the knee is the point of least normalised objective sum") {
  // Front f2 = (1 − √f1)², sampled; normalised ranges are [0, 1] on both axes, so the knee
  // minimises x² + (1 − x)²: x = 1/2, (1/4, 1/4).
  std::vector<std::vector<double>> front;
  for (int i = 0; i <= 10; ++i) {
    const double x = i / 10.0;
    front.push_back({x * x, (1 - x) * (1 - x)});
  }
  const auto knee = KneePoint(front);
  REQUIRE(knee);
  CHECK(*knee == 5);
  CHECK_FALSE(KneePoint({}));
}

TEST_CASE("objective values take the peak of the pieces of a minimised objective and the least of a maximised one") {
  const clutchopt::testing::TwoQuadratics problem;
  CHECK(problem.NumPieces() == 3);
  CHECK(problem.FirstPiece(1) == 2);
  const std::vector<double> pieces = {1.0, 0.5, -2.0};
  CHECK(ObjectiveValues(problem, pieces) == std::vector<double>{1.0, -2.0});
  const auto design = EvaluateDesign(problem, std::vector<double>{0.5, 0.0}, 1e-6);
  REQUIRE(design.evaluated);
  CHECK(design.objectives[0] == Approx(0.25));
  CHECK(design.objectives[1] == Approx(-0.25));
  CHECK(MinimizationForm(problem, design.objectives)[1] == Approx(0.25));
  // The constrained twin: y = 0 violates y ≥ 0.2 by 0.2 (scale 1).
  const clutchopt::testing::TwoQuadratics constrained(0.2);
  const auto outside = EvaluateDesign(constrained, std::vector<double>{0.5, 0.0}, 1e-6);
  CHECK_FALSE(outside.feasible);
  CHECK(outside.violation == Approx(0.2));
}

}  // namespace optimize_multi_objective_test
