// The quasi-static multi-objective problem against Problem 1 itself (optimize_sizing.toml's
// upward section): the objectives at the paper's design equal the single-objective problem's
// peak torque and least fail-safe margin on the same grid; the epsilon problem's Jet derivatives
// match central differences; the epsilon-constraint point "least peak torque with a margin of
// at least 50 N" is Problem 1's optimum (found independently by the same solver on the
// single-objective formulation); bad objectives are refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "optimize/epsilon_constraint.hpp"
#include "optimize/gradient_check.hpp"
#include "optimize/quasi_static_multi_objective.hpp"
#include "optimize/solver.hpp"
#include "studies/kinds/optimize_spec.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

namespace optimize_quasi_static_multi_objective_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

OptimizeSectionSpec SizingUpward() {
  const std::string path = std::string(CLUTCHOPT_SOURCE_DIR) + "/studies/optimize_sizing.toml";
  static const toml::table root = ParseTomlFile(path);
  const toml::array& sections = *root["optimize"].as_array();
  for (std::size_t k = 0; k < sections.size(); ++k) {
    const TomlContext context{*sections[k].as_table(), path, "optimize[" + std::to_string(k + 1) + "]"};
    if (context.RequireString("name") == "sizing_upward") return ReadOptimizeSpec(context);
  }
  throw std::runtime_error("no section sizing_upward");
}

/// Problem 1's spec without its fail-safe constraint, the margin being the second objective.
QuasiStaticMultiObjectiveSpec TorqueAndMargin(const OptimizeSectionSpec& sizing, double* travel_from) {
  QuasiStaticMultiObjectiveSpec spec;
  spec.variables = sizing.design.variables;
  spec.target_normal_force = sizing.design.target_normal_force;
  spec.travel_points = sizing.design.travel_points;
  for (const auto& c : sizing.design.constraints) {
    if (c.name == "fail_safe") *travel_from = c.travel_from;
    else spec.constraints.push_back(c);
  }
  spec.objectives = {{"peak_motor_torque_engaging_Nm", ObjectiveSense::minimize, 0.0},
                     {"min_fail_safe_margin_N", ObjectiveSense::maximize, *travel_from}};
  return spec;
}

}  // namespace

TEST_CASE("the objectives at the paper's design are Problem 1's peak torque and least margin", "[optimize][pareto]") {
  const auto sizing = SizingUpward();
  double travel_from = 0.0;
  const QuasiStaticMultiObjectiveProblem problem(ActuatorParams<double>{}, TorqueAndMargin(sizing, &travel_from));
  REQUIRE(travel_from == Approx(1.6e-3));
  const QuasiStaticDesignProblem single(ActuatorParams<double>{}, sizing.design);
  auto start = single.DesignOf(ActuatorParams<double>{});
  std::vector<double> g(single.NumConstraints());
  double f = 0.0;
  REQUIRE(single.Evaluate(start, f, g, {}, {}));
  // Problem 1's objective at a completed start is the epigraph bound = the peak; its least
  // fail-safe row is the least margin + 50 N.
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < g.size(); ++i)
    if (single.Constraints()[i].group == "fail_safe") least = std::min(least, g[i]);
  const auto design = EvaluateDesign(problem, problem.StartDesign(), 1e-6);
  REQUIRE(design.evaluated);
  CHECK(design.objectives[0] == Approx(start.back()).epsilon(1e-12));
  CHECK(design.objectives[1] == Approx(least).epsilon(1e-12));
  CHECK(design.feasible);
  CHECK(problem.Constraints().size() + 0 < single.NumConstraints());  // no fail-safe rows, no epigraph rows
}

TEST_CASE("the epsilon problem on Problem 1 has exact Jet derivatives", "[optimize][pareto][gradient]") {
  double travel_from = 0.0;
  const QuasiStaticMultiObjectiveProblem problem(ActuatorParams<double>{}, TorqueAndMargin(SizingUpward(), &travel_from));
  const EpsilonTask task{0, {std::nan(""), 50.0}, problem.StartDesign()};
  const EpsilonProblem single(problem, task);
  auto x = single.Start();
  x.back() *= 1.1;  // the epigraph bound off its completed value
  const auto report = CheckGradients(single, x);
  CHECK(report.passed);
  CHECK(report.derivatives_checked > 1000);
}

TEST_CASE("least peak torque with a margin of at least 50 N is Problem 1's optimum", "[optimize][pareto]") {
  const auto sizing = SizingUpward();
  double travel_from = 0.0;
  const QuasiStaticMultiObjectiveProblem problem(ActuatorParams<double>{}, TorqueAndMargin(sizing, &travel_from));
  SolverOptions options = sizing.options;
  options.algorithm = "slsqp";
  const EpsilonPoint point = SolveEpsilonTask(problem, {0, {std::nan(""), 50.0}, problem.StartDesign()}, options);
  REQUIRE(point.solved);
  const QuasiStaticDesignProblem single(ActuatorParams<double>{}, sizing.design);
  options.start = single.DesignOf(ActuatorParams<double>{});
  const OptimizationResult direct = Solve(single, options);
  REQUIRE(direct.feasible);
  CHECK(point.design.objectives[0] == Approx(direct.objective).epsilon(1e-4));
  CHECK(point.design.objectives[1] >= 50.0 - 1e-3);
  for (std::size_t j = 0; j < problem.NumVariables(); ++j) {
    const auto& v = problem.Variables()[j];
    CHECK(std::abs(point.design.x[j] - direct.x[j]) <= 1e-3 * (v.upper - v.lower));
  }
}

TEST_CASE("objectives that are constrained, repeated or of the wrong sense are refused", "[optimize][pareto]") {
  const auto sizing = SizingUpward();
  double travel_from = 0.0;
  auto spec = TorqueAndMargin(sizing, &travel_from);
  auto constrained = spec;
  constrained.constraints.push_back({"fail_safe", "fail_safe_margin_N", ConstraintLocation::over_travel, ConstraintSense::at_least, 50.0});
  CHECK_THROWS_WITH(QuasiStaticMultiObjectiveProblem(ActuatorParams<double>{}, constrained),
                    Catch::Contains("is also constraint 'fail_safe'"));
  auto maximised_peak = spec;
  maximised_peak.objectives[0].sense = ObjectiveSense::maximize;
  CHECK_THROWS_WITH(QuasiStaticMultiObjectiveProblem(ActuatorParams<double>{}, maximised_peak), Catch::Contains("can only be minimized"));
  auto one = spec;
  one.objectives.pop_back();
  CHECK_THROWS_WITH(QuasiStaticMultiObjectiveProblem(ActuatorParams<double>{}, one), Catch::Contains("allowed 2 or 3"));
  auto unknown = spec;
  unknown.objectives[1].quantity = "margin";
  CHECK_THROWS_WITH(QuasiStaticMultiObjectiveProblem(ActuatorParams<double>{}, unknown), Catch::Contains("unknown quantity 'margin'"));
}

}  // namespace optimize_quasi_static_multi_objective_test
