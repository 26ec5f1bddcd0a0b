// The closed-loop multi-objective problem (peak motor power and t90 over Problem 3a): its
// objectives equal a plain simulation of the co-design's closed loop, computed here by hand
// (the largest sampled Km i ωm after the step; the first crossing of 90 % of the step,
// linearly interpolated); its constraints are Problem 3a's without the power epigraph and
// the response time; it refuses derivative requests and bad objective lists.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimize/closed_loop_multi_objective.hpp"
#include "tests/support/short_co_design.hpp"

namespace optimize_closed_loop_multi_objective_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

/// The short co-design problem (tests/support/short_co_design.hpp), CVODE values.
CoDesignSpec ShortSpec() { return clutchopt::testing::ShortCoDesignSpec(); }

struct ByHand {
  double peak_power_W = 0.0, t90_s = std::nan("");
};

/// Peak mechanical power and t90 of a sampled step response, written out independently.
ByHand FromTrajectory(const Trajectory<double>& trajectory, double step_time, double target) {
  ByHand result;
  const double level = 0.9 * target;
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    const double t = trajectory.time[k];
    if (t < step_time - 1e-12) continue;
    const auto& o = trajectory.outputs[k];
    result.peak_power_W = std::max(result.peak_power_W, o.motor_torque * o.motor_speed);
    if (std::isnan(result.t90_s) && k > 0 && o.normal_force >= level) {
      const double f0 = trajectory.outputs[k - 1].normal_force, t0 = trajectory.time[k - 1];
      result.t90_s = (f0 >= level ? t0 : t0 + (level - f0) / (o.normal_force - f0) * (t - t0)) - step_time;
    }
  }
  return result;
}

}  // namespace

TEST_CASE("closed-loop objectives equal a plain simulation of the co-design's loop", "[optimize][pareto][closed_loop]") {
  const ClosedLoopMultiObjectiveProblem problem(ForceAidedSystem<double>{}, ShortSpec(), {"peak_motor_power_W", "t90_s"});
  REQUIRE(problem.NumObjectives() == 2);
  REQUIRE(problem.NumVariables() == 3);
  CHECK(problem.PowerObjective() == 0);
  CHECK(problem.T90Objective() == 1);

  // Constraints: Problem 3a's rows but the epigraph and the response-time rows.
  const auto& rows = problem.co_design().Constraints();
  const auto count = [&](const std::string& group) {
    return static_cast<std::size_t>(std::count_if(rows.begin(), rows.end(), [&](const ConstraintInfo& c) { return c.group == group; }));
  };
  CHECK(problem.Constraints().size() == rows.size() - count("peak_power epigraph") - count("response_time"));
  CHECK(problem.PieceCounts()[0] == count("peak_power epigraph"));
  CHECK(problem.PieceCounts()[1] == 1);

  const std::vector<std::vector<double>> designs = {problem.StartDesign(), {3000.0, 4.0, 12.0}};
  for (const auto& x : designs) {
    CAPTURE(x[0], x[1], x[2]);
    const EvaluatedDesign design = EvaluateDesign(problem, x, 1e-6);
    REQUIRE(design.evaluated);
    const ByHand expected = FromTrajectory(problem.co_design().Simulate(x, 0), 0.01, 1000.0);
    REQUIRE(std::isfinite(expected.t90_s));
    CHECK(design.objectives[0] == Approx(expected.peak_power_W).epsilon(1e-9));
    CHECK(design.objectives[1] == Approx(expected.t90_s).epsilon(1e-9));
    CHECK(expected.peak_power_W > 1.0);          // a real step, not an empty run
    CHECK(expected.t90_s > 0.05);
  }

  // The other order gives the same values, swapped.
  const ClosedLoopMultiObjectiveProblem swapped(ForceAidedSystem<double>{}, ShortSpec(), {"t90_s", "peak_motor_power_W"});
  const auto a = EvaluateDesign(problem, designs[1], 1e-6), b = EvaluateDesign(swapped, designs[1], 1e-6);
  REQUIRE(b.evaluated);
  CHECK(b.objectives[0] == a.objectives[1]);
  CHECK(b.objectives[1] == a.objectives[0]);

  // Values only: a derivative request is refused.
  std::vector<double> pieces(problem.NumPieces()), g(problem.Constraints().size()), jacobian(pieces.size() * 3);
  CHECK_FALSE(problem.Evaluate(designs[0], pieces, g, jacobian, {}));
}

TEST_CASE("closed-loop objectives: bad objective lists are refused", "[optimize][pareto][closed_loop]") {
  using Names = std::vector<std::string>;
  CHECK_THROWS_AS(ClosedLoopMultiObjectiveProblem(ForceAidedSystem<double>{}, ShortSpec(), Names{"t90_s"}), std::invalid_argument);
  CHECK_THROWS_AS(ClosedLoopMultiObjectiveProblem(ForceAidedSystem<double>{}, ShortSpec(), Names{"t90_s", "t90_s"}),
                  std::invalid_argument);
  CHECK_THROWS_AS(ClosedLoopMultiObjectiveProblem(ForceAidedSystem<double>{}, ShortSpec(), Names{"t90_s", "cycle_energy_J"}),
                  std::invalid_argument);
}

}  // namespace optimize_closed_loop_multi_objective_test
