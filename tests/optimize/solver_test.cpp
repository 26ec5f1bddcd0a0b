// The optimisation machinery on problems with known optima: every algorithm, multipliers
// against the analytic KKT values, bounds never violated, infeasibility reported as such,
// seeds reproducible, and every gradient callback against central differences (with a
// deliberately wrong gradient that the check must catch).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "optimize/gradient_check.hpp"
#include "optimize/jet_evaluation.hpp"
#include "optimize/scaled_evaluator.hpp"
#include "optimize/solver.hpp"

namespace optimize_solver_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::optimize;

namespace {

/// min (x−1)² + (y−2)²  s.t.  x + y ≤ 2: optimum (0.5, 1.5), f* = 0.5, multiplier 1
/// (df*/d bound = −1: tightening the bound by δ raises f* by δ). Scales ≠ 1 on purpose.
class DiscProblem : public Problem {
 public:
  explicit DiscProblem(double wrong_gradient_factor = 1.0) : wrong_(wrong_gradient_factor) {
    variables_ = {{"x", "m", -5.0, 5.0, 2.0, 4.0}, {"y", "m", -5.0, 5.0, 0.5, -4.0}};
    constraints_ = {{"sum", "sum", "m", ConstraintSense::at_most, 2.0, 3.0}};
    objective_ = {"distance squared", "m^2", ObjectiveSense::minimize, 0.5};
  }
  const std::vector<VariableInfo>& Variables() const override { return variables_; }
  const std::vector<ConstraintInfo>& Constraints() const override { return constraints_; }
  const ObjectiveInfo& Objective() const override { return objective_; }
  bool Evaluate(std::span<const double> x, double& f, std::span<double> g, std::span<double> gradient,
                std::span<double> jacobian) const override {
    const bool ok = JetEvaluate(
        [](auto xs, auto& fs, auto gs) {
          using T = std::decay_t<decltype(fs)>;
          fs = (xs[0] - T(1.0)) * (xs[0] - T(1.0)) + (xs[1] - T(2.0)) * (xs[1] - T(2.0));
          gs[0] = xs[0] + xs[1];
          return true;
        },
        x, f, g, gradient, jacobian);
    if (!gradient.empty()) gradient[1] *= wrong_;
    return ok;
  }

 protected:
  double wrong_;
  std::vector<VariableInfo> variables_;
  std::vector<ConstraintInfo> constraints_;
  ObjectiveInfo objective_;
};

/// max −(x−3)² − y² on x ∈ [−1, 2]: optimum at the upper bound x = 2, bound multiplier 2.
class BoundProblem : public DiscProblem {
 public:
  BoundProblem() {
    variables_ = {{"x", "m", -1.0, 2.0, 1.0, 0.0}, {"y", "m", -1.0, 1.0, 1.0, 0.5}};
    constraints_.clear();
    objective_ = {"negative distance", "m^2", ObjectiveSense::maximize, 1.0};
  }
  bool Evaluate(std::span<const double> x, double& f, std::span<double> g, std::span<double> gradient,
                std::span<double> jacobian) const override {
    return JetEvaluate(
        [](auto xs, auto& fs, auto) {
          using T = std::decay_t<decltype(fs)>;
          fs = -(xs[0] - T(3.0)) * (xs[0] - T(3.0)) - xs[1] * xs[1];
          return true;
        },
        x, f, g, gradient, jacobian);
  }
};

/// x² + y² ≤ 1 and x + y ≥ 3 cannot both hold.
class InfeasibleProblem : public DiscProblem {
 public:
  InfeasibleProblem() {
    variables_ = {{"x", "m", -3.0, 3.0, 1.0, 0.2}, {"y", "m", -3.0, 3.0, 1.0, 0.1}};
    constraints_ = {{"inside unit circle", "circle", "m^2", ConstraintSense::at_most, 1.0, 1.0},
                    {"sum at least 3", "sum", "m", ConstraintSense::at_least, 3.0, 1.0}};
    objective_ = {"x", "m", ObjectiveSense::minimize, 1.0};
  }
  bool Evaluate(std::span<const double> x, double& f, std::span<double> g, std::span<double> gradient,
                std::span<double> jacobian) const override {
    return JetEvaluate(
        [](auto xs, auto& fs, auto gs) {
          fs = xs[0];
          gs[0] = xs[0] * xs[0] + xs[1] * xs[1];
          gs[1] = xs[0] + xs[1];
          return true;
        },
        x, f, g, gradient, jacobian);
  }
};

/// Forwards to a problem and records every point it is asked to evaluate.
class RecordingProblem : public Problem {
 public:
  explicit RecordingProblem(const Problem& inner) : inner_(inner) {}
  const std::vector<VariableInfo>& Variables() const override { return inner_.Variables(); }
  const std::vector<ConstraintInfo>& Constraints() const override { return inner_.Constraints(); }
  const ObjectiveInfo& Objective() const override { return inner_.Objective(); }
  bool Evaluate(std::span<const double> x, double& f, std::span<double> g, std::span<double> gradient,
                std::span<double> jacobian) const override {
    points.emplace_back(x.begin(), x.end());
    with_derivatives.push_back(!gradient.empty());
    return inner_.Evaluate(x, f, g, gradient, jacobian);
  }
  std::size_t DistinctPoints() const {
    std::vector<std::vector<double>> sorted = points;
    std::sort(sorted.begin(), sorted.end());
    return static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
  }
  mutable std::vector<std::vector<double>> points;
  mutable std::vector<bool> with_derivatives;

 private:
  const Problem& inner_;
};

SolverOptions Options(const std::string& algorithm) {
  SolverOptions o;
  o.algorithm = algorithm;
  o.max_evaluations = 3000;
  o.relative_tolerance = 1e-10;
  return o;
}

}  // namespace

TEST_CASE("local solvers find the analytic optimum and multiplier of the disc problem", "[optimize]") {
  DiscProblem disc;
  for (const std::string algorithm : {"ipopt", "slsqp", "mma", "cobyla", "lbfgs", "bobyqa", "neldermead"}) {
    CAPTURE(algorithm);
    const RecordingProblem problem(disc);
    const OptimizationResult r = Solve(problem, Options(algorithm));
    CHECK(r.feasible);
    CHECK(r.status == "optimal");
    CHECK(r.x[0] == Approx(0.5).margin(2e-4));
    CHECK(r.x[1] == Approx(1.5).margin(2e-4));
    CHECK(r.objective == Approx(0.5).margin(2e-4));
    REQUIRE(r.constraints.size() == 1);
    CHECK(r.constraints[0].active);
    CHECK(r.constraints[0].value == Approx(2.0).margin(2e-4));
    CHECK(r.constraints[0].multiplier == Approx(1.0).margin(2e-3));
    CHECK(r.requests_outside_bounds == 0);
    // The counts against the calls the problem itself saw (one start; Assess adds one
    // evaluation with derivatives at the final point).
    const auto with_derivatives =
        static_cast<int>(std::count(problem.with_derivatives.begin(), problem.with_derivatives.end(), true));
    const auto without_derivatives = static_cast<int>(problem.with_derivatives.size()) - with_derivatives;
    CHECK(r.function_evaluations == without_derivatives);
    CHECK(r.gradient_evaluations + 1 == with_derivatives);
    CHECK(r.model_evaluations + 1 == static_cast<int>(problem.points.size()));
    CHECK(r.model_evaluations > 0);
    CHECK_FALSE(r.history.empty());
    if (UsesGradients(algorithm)) CHECK(r.gradient_evaluations > 0);
    else CHECK(r.gradient_evaluations == 0);
  }
}

TEST_CASE("global solvers come close to the disc optimum within their evaluation budget", "[optimize]") {
  DiscProblem problem;
  for (const std::string algorithm : {"direct", "crs2", "isres", "mlsl"}) {
    CAPTURE(algorithm);
    SolverOptions o = Options(algorithm);
    o.max_evaluations = 4000;
    o.relative_tolerance = 1e-6;
    o.feasibility_tolerance = 1e-4;
    const OptimizationResult r = Solve(problem, o);
    CHECK(r.feasible);
    CHECK(r.x[0] == Approx(0.5).margin(0.05));
    CHECK(r.x[1] == Approx(1.5).margin(0.05));
    CHECK(r.requests_outside_bounds == 0);
  }
}

TEST_CASE("an active bound is reported with its multiplier - maximisation included", "[optimize]") {
  BoundProblem problem;
  for (const std::string algorithm : {"ipopt", "slsqp", "lbfgs", "bobyqa"}) {
    CAPTURE(algorithm);
    const OptimizationResult r = Solve(problem, Options(algorithm));
    CHECK(r.status == "optimal");
    CHECK(r.x[0] == Approx(2.0).margin(1e-6));
    CHECK(r.x[1] == Approx(0.0).margin(1e-4));
    CHECK(r.objective == Approx(-1.0).margin(1e-6));
    CHECK(r.variables[0].at_upper);
    CHECK(r.variables[0].bound_multiplier == Approx(2.0).margin(1e-3));
    CHECK(std::find(r.active_set.begin(), r.active_set.end(), "x at upper bound") != r.active_set.end());
    CHECK(r.requests_outside_bounds == 0);
  }
}

TEST_CASE("an infeasible problem is reported as infeasible with the violated constraints", "[optimize]") {
  InfeasibleProblem problem;
  for (const std::string algorithm : {"ipopt", "slsqp", "cobyla"}) {
    CAPTURE(algorithm);
    SolverOptions o = Options(algorithm);
    o.starts = 3;
    const OptimizationResult r = Solve(problem, o);
    CHECK_FALSE(r.feasible);
    CHECK(r.status.rfind("infeasible", 0) == 0);
    CHECK(r.max_violation > 0.1);
    REQUIRE_FALSE(r.most_violated.empty());
    for (const auto& name : r.most_violated) CHECK((name == "inside unit circle" || name == "sum at least 3"));
    int violated = 0;
    for (const auto& c : r.constraints) violated += c.violated ? 1 : 0;
    CHECK(violated >= 1);
  }
}

TEST_CASE("the same seed gives the same answer - starts are counted", "[optimize]") {
  DiscProblem problem;
  for (const std::string algorithm : {"slsqp", "isres", "crs2"}) {
    CAPTURE(algorithm);
    SolverOptions o = Options(algorithm);
    o.starts = 3;
    o.seed = 42;
    o.max_evaluations = 1500;
    const OptimizationResult a = Solve(problem, o);
    const OptimizationResult b = Solve(problem, o);
    CHECK(a.x == b.x);
    CHECK(a.model_evaluations == b.model_evaluations);
    CHECK(a.starts.size() == 3);
    CHECK(a.starts[1].start_point == b.starts[1].start_point);
    o.seed = 43;
    const OptimizationResult c = Solve(problem, o);
    CHECK(c.starts[1].start_point != a.starts[1].start_point);
  }
}

TEST_CASE("the gradient check passes exact Jet gradients and catches a wrong one", "[optimize][gradient]") {
  const std::vector<double> x = {0.3, -1.2};
  const GradientCheckReport good = CheckGradients(DiscProblem(), x);
  CHECK(good.passed);
  CHECK(good.derivatives_checked == 4);
  CHECK(good.max_error < 1e-8);
  const GradientCheckReport bad = CheckGradients(DiscProblem(1.01), x);
  CHECK_FALSE(bad.passed);
  REQUIRE_FALSE(bad.worst.empty());
  CHECK(bad.worst[0].function == "objective");
  CHECK(bad.worst[0].variable == "y");
}

TEST_CASE("the scaled gradient callbacks the solvers receive match central differences", "[optimize][gradient]") {
  InfeasibleProblem problem;
  ScaledEvaluator ev(problem, nullptr, 0, 0, 1e-6);
  const std::vector<double> z = {0.4, -0.7};
  REQUIRE(ev.Evaluate(z.data(), true));
  const std::vector<double> gradient = ev.gradient(), jacobian = ev.jacobian();
  const double h = 1e-6;
  for (std::size_t j = 0; j < 2; ++j) {
    std::vector<double> zp = z, zm = z;
    zp[j] += h;
    zm[j] -= h;
    REQUIRE(ev.Evaluate(zp.data(), false));
    const double fp = ev.f();
    const std::vector<double> cp = ev.c();
    REQUIRE(ev.Evaluate(zm.data(), false));
    CHECK(gradient[j] == Approx((fp - ev.f()) / (2 * h)).margin(1e-7));
    for (std::size_t i = 0; i < 2; ++i) CHECK(jacobian[i * 2 + j] == Approx((cp[i] - ev.c()[i]) / (2 * h)).margin(1e-7));
  }
}

namespace {

/// min (1−x)² + 100 (y − x²)² on the unit disc x² + y² ≤ 1: optimum (0.7864, 0.6177)
/// (the constrained Rosenbrock example; the constraint is active). Values and Jet parts
/// come from the same double operations, so a solver sees the same numbers either way.
class RosenbrockDiscProblem : public DiscProblem {
 public:
  RosenbrockDiscProblem() {
    variables_ = {{"x", "m", -1.5, 1.5, 1.0, -0.5}, {"y", "m", -1.5, 1.5, 1.0, 0.2}};
    constraints_ = {{"inside unit disc", "disc", "m^2", ConstraintSense::at_most, 1.0, 1.0}};
    objective_ = {"rosenbrock", "1", ObjectiveSense::minimize, 1.0};
  }
  bool Evaluate(std::span<const double> x, double& f, std::span<double> g, std::span<double> gradient,
                std::span<double> jacobian) const override {
    return JetEvaluate(
        [](auto xs, auto& fs, auto gs) {
          using T = std::decay_t<decltype(fs)>;
          const T a = T(1.0) - xs[0], b = xs[1] - xs[0] * xs[0];
          fs = a * a + T(100.0) * b * b;
          gs[0] = xs[0] * xs[0] + xs[1] * xs[1];
          return true;
        },
        x, f, g, gradient, jacobian);
  }
};


}  // namespace

TEST_CASE("one Jet evaluation per point: the same iterates and answer - each point evaluated once", "[optimize]") {
  const RosenbrockDiscProblem rosenbrock;
  for (const std::string algorithm : {"ipopt", "slsqp"}) {
    CAPTURE(algorithm);
    const RecordingProblem once(rosenbrock), separate(rosenbrock);
    SolverOptions o = Options(algorithm);
    o.derivatives_at_every_point = true;
    const OptimizationResult a = Solve(once, o);
    o.derivatives_at_every_point = false;
    const OptimizationResult b = Solve(separate, o);
    CHECK(a.status == "optimal");
    CHECK(a.x[0] == Approx(0.7864).margin(1e-3));
    CHECK(a.x[1] == Approx(0.6177).margin(1e-3));
    // Same numbers reach the solver either way, so the runs are identical ...
    CHECK(a.x == b.x);
    CHECK(a.iterations == b.iterations);
    // ... visiting the same points, but the default evaluates each of them once, with
    // derivatives. (The last recorded point is Assess's evaluation of the final point.)
    auto run_points = [](const RecordingProblem& p) {
      std::vector<std::vector<double>> points(p.points.begin(), p.points.end() - 1);
      std::sort(points.begin(), points.end());
      points.erase(std::unique(points.begin(), points.end()), points.end());
      return points;
    };
    const auto distinct_a = run_points(once), distinct_b = run_points(separate);
    CHECK(distinct_a == distinct_b);
    CHECK(a.model_evaluations == static_cast<int>(once.points.size()) - 1);
    CHECK(b.model_evaluations == static_cast<int>(separate.points.size()) - 1);
    CHECK(a.model_evaluations == static_cast<int>(distinct_a.size()));
    CHECK(a.gradient_evaluations == a.model_evaluations);
    CHECK(a.function_evaluations == 0);
    CHECK(std::all_of(once.with_derivatives.begin(), once.with_derivatives.end() - 1, [](bool d) { return d; }));
    // Ipopt and SLSQP ask for derivatives at accepted points they have evaluated already:
    // the separate mode evaluates those twice.
    CHECK(b.model_evaluations > static_cast<int>(distinct_b.size()));
    CHECK(a.model_evaluations < b.model_evaluations);
  }
}

TEST_CASE("counts are consistent: iterations where defined - evaluations - history - model time", "[optimize]") {
  const RosenbrockDiscProblem rosenbrock;
  for (const std::string algorithm : {"ipopt", "slsqp", "mma", "cobyla", "bobyqa"}) {
    CAPTURE(algorithm);
    const RecordingProblem recording(rosenbrock);
    SolverOptions o = Options(algorithm);
    o.starts = 2;
    const OptimizationResult r = Solve(recording, o);
    CHECK(r.feasible);
    // Every call of Problem::Evaluate by the runs counts once (Assess adds one per start,
    // with derivatives), split by whether derivatives were asked for.
    const auto with_derivatives =
        static_cast<int>(std::count(recording.with_derivatives.begin(), recording.with_derivatives.end(), true));
    CHECK(r.gradient_evaluations + o.starts == with_derivatives);
    CHECK(r.function_evaluations == static_cast<int>(recording.with_derivatives.size()) - with_derivatives);
    CHECK(r.model_evaluations + o.starts == static_cast<int>(recording.points.size()));
    CHECK(r.history.size() == static_cast<std::size_t>(r.model_evaluations));
    CHECK(r.history.back().evaluation == r.model_evaluations);
    CHECK(r.evaluation_time_s > 0.0);
    CHECK(r.evaluation_time_s <= r.wall_time_s);
    if (algorithm == "ipopt" || algorithm == "slsqp") {
      // Ipopt: its iteration counter; SLSQP: one derivative request per major iteration after the start.
      CHECK(r.iterations > 0);
      CHECK(r.iterations < r.gradient_evaluations);
    } else {
      CHECK(r.iterations == -1);
    }
  }
}

}  // namespace optimize_solver_test

namespace optimize_solver_test {

namespace {

// Solve's SolveStopped as "WHAT" after checking that its counts say the same; "" when none came.
std::string StopOf(const Problem& problem, const SolverOptions& options) {
  try {
    Solve(problem, options);
  } catch (const SolveStopped& stopped) {
    CHECK(std::string(stopped.what()) == "the solve was stopped after " + std::to_string(stopped.starts_done()) + " of " +
                                             std::to_string(stopped.starts()) + " start(s)");
    return stopped.what();
  }
  return "";
}

}  // namespace

// SolverOptions::stop_requested: asked before every model evaluation, so that a predicate that
// turns true after the k-th evaluation lets none more happen, whichever driver runs (Ipopt, a
// native NLopt algorithm, one inside AUGLAG, a global one on the penalty with its polish,
// MLSL with its local optimiser); Solve then throws SolveStopped, with no result.
TEST_CASE("a stop request ends a solve before its next model evaluation", "[optimize][stop]") {
  DiscProblem disc;
  for (const std::string algorithm : {"ipopt", "slsqp", "cobyla", "lbfgs", "direct", "isres", "mlsl"}) {
    for (const std::size_t after : {std::size_t{1}, std::size_t{5}}) {
      CAPTURE(algorithm, after);
      const RecordingProblem recording(disc);
      SolverOptions o = Options(algorithm);
      o.starts = 3;
      int starts_reported = 0;
      o.on_start_done = [&](int, int) { ++starts_reported; };
      o.stop_requested = [&] { return recording.points.size() >= after; };
      CHECK(StopOf(recording, o) == "the solve was stopped after 0 of 3 start(s)");
      CHECK(recording.points.size() == after);  // not one evaluation after the stop
      CHECK(starts_reported == 0);
    }
  }
}

TEST_CASE("a stop request between starts ends the multi-start there - progress counts the starts", "[optimize][stop]") {
  DiscProblem disc;
  for (const std::string algorithm : {"ipopt", "slsqp"}) {
    CAPTURE(algorithm);
    SolverOptions o = Options(algorithm);
    o.starts = 5;
    std::vector<std::pair<int, int>> reported;
    o.on_start_done = [&](int done, int total) { reported.emplace_back(done, total); };
    // Never true: the same result as without a predicate, every start reported in order.
    o.stop_requested = [] { return false; };
    const OptimizationResult all = Solve(disc, o);
    SolverOptions plain = Options(algorithm);
    plain.starts = 5;
    const OptimizationResult reference = Solve(disc, plain);
    CHECK(all.x == reference.x);
    CHECK(all.model_evaluations == reference.model_evaluations);
    CHECK(reported == std::vector<std::pair<int, int>>{{1, 5}, {2, 5}, {3, 5}, {4, 5}, {5, 5}});
    // True once two starts are done: the third is not begun.
    reported.clear();
    const RecordingProblem recording(disc);
    o.stop_requested = [&] { return reported.size() >= 2; };
    CHECK(StopOf(recording, o) == "the solve was stopped after 2 of 5 start(s)");
    CHECK(reported == std::vector<std::pair<int, int>>{{1, 5}, {2, 5}});
    // The evaluations of exactly the first two starts: those of a run of two (seeded alike).
    const RecordingProblem two(disc);
    plain.starts = 2;
    Solve(two, plain);
    CHECK(recording.points == two.points);
  }
}

}  // namespace optimize_solver_test
