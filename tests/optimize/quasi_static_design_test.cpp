// The quasi-static design problem (Problem 1): exact Jet gradients of every objective and
// constraint against central differences (and a corrupted one the check catches), a
// one-variable sizing problem with a closed-form optimum, the shipped Problem 1 study
// solved by Ipopt and SLSQP (agreeing, feasible, better than the paper's design, inside
// the bounds) for both diaphragms, infeasibility, seeds and study-file errors.
#include "optimize/quasi_static_design.hpp"

#include <ceres/jet.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "model/aiding_force.hpp"
#include "model/diaphragm.hpp"
#include "optimize/gradient_check.hpp"
#include "optimize/solver.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"
#include "studies/kinds/optimize_sizing.hpp"
#include "tests/support/solver_checks.hpp"
#include "tests/support/temporary_directory.hpp"

namespace optimize_quasi_static_design_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

OptimizeSectionSpec ShippedSection(const std::string& name) {
  const std::string path = std::string(CLUTCHOPT_SOURCE_DIR) + "/studies/optimize_sizing.toml";
  static const toml::table root = ParseTomlFile(path);
  const toml::array& sections = *root["optimize"].as_array();
  for (std::size_t k = 0; k < sections.size(); ++k) {
    const TomlContext context{*sections[k].as_table(), path, "optimize[" + std::to_string(k + 1) + "]"};
    if (context.RequireString("name") == name) return ReadOptimizeSpec(context);
  }
  throw std::runtime_error("no section " + name);
}

ActuatorParams<double> WithDiaphragm(const std::string& name) {
  ActuatorParams<double> p;
  p.diaphragm = NamedDiaphragm<double>(name);
  return p;
}

/// Decorates a problem with one corrupted Jacobian entry (constraint `row`, variable `column`).
class CorruptedJacobian : public Problem {
 public:
  CorruptedJacobian(const Problem& inner, std::size_t row, std::size_t column) : inner_(inner), row_(row), column_(column) {}
  const std::vector<VariableInfo>& Variables() const override { return inner_.Variables(); }
  const std::vector<ConstraintInfo>& Constraints() const override { return inner_.Constraints(); }
  const ObjectiveInfo& Objective() const override { return inner_.Objective(); }
  bool Evaluate(std::span<const double> x, double& f, std::span<double> g, std::span<double> gradient,
                std::span<double> jacobian) const override {
    const bool ok = inner_.Evaluate(x, f, g, gradient, jacobian);
    if (!jacobian.empty()) jacobian[row_ * x.size() + column_] *= 1.02;
    return ok;
  }

 private:
  const Problem& inner_;
  std::size_t row_, column_;
};

}  // namespace

TEST_CASE("Jet gradients of every objective and constraint match central differences", "[optimize][gradient]") {
  for (const std::string diaphragm : {"upward", "downward"}) {
    for (const auto measure : {ObjectiveMeasure::peak_abs, ObjectiveMeasure::at_target, ObjectiveMeasure::cycle_energy}) {
      CAPTURE(diaphragm, static_cast<int>(measure));
      OptimizeSectionSpec spec = ShippedSection("sizing_" + diaphragm);
      spec.design.objective.measure = measure;
      if (measure == ObjectiveMeasure::at_target) {
        spec.design.objective.quantity = "torque_saving_1";
        spec.design.objective.sense = ObjectiveSense::maximize;
      }
      spec.design.constraints.push_back({"stroke_design", "spring.stroke_m", ConstraintLocation::design,
                                         ConstraintSense::at_most, 0.02});
      spec.design.constraints.push_back({"ratio", "lever.l0_over_l2_1", ConstraintLocation::design,
                                         ConstraintSense::at_most, 0.9});
      const QuasiStaticDesignProblem problem(WithDiaphragm(diaphragm), spec.design);
      std::vector<double> start = problem.DesignOf(WithDiaphragm(diaphragm));
      const GradientCheckReport at_paper = CheckGradients(problem, start);
      CHECK(at_paper.passed);
      CHECK(at_paper.max_error < 1e-6);
      CHECK(at_paper.derivatives_checked == static_cast<int>(problem.NumVariables() * (problem.NumConstraints() + 1)));
      // An interior point away from the paper's design.
      std::vector<double> x = start;
      for (std::size_t j = 0; j < problem.NumVariables(); ++j) {
        const auto& v = problem.Variables()[j];
        if (!v.auxiliary) x[j] = v.lower + (0.3 + 0.05 * double(j)) * (v.upper - v.lower);
      }
      problem.CompleteStart(x);
      CHECK(CheckGradients(problem, x).max_error < 1e-6);
    }
  }
}

TEST_CASE("the gradient check catches a 2 % error in one Jacobian entry of the design problem", "[optimize][gradient]") {
  const OptimizeSectionSpec spec = ShippedSection("sizing_downward");
  const QuasiStaticDesignProblem problem(WithDiaphragm("downward"), spec.design);
  const std::vector<double> start = problem.DesignOf(WithDiaphragm("downward"));
  const std::size_t row = problem.NumConstraints() - 5;  // a travel point of the fail-safe constraint
  const CorruptedJacobian wrong(problem, row, 0);
  const GradientCheckReport report = CheckGradients(wrong, start);
  CHECK_FALSE(report.passed);
  REQUIRE_FALSE(report.worst.empty());
  CHECK(report.worst[0].function == problem.Constraints()[row].name);
  CHECK(report.worst[0].variable == "spring.preload");
}

TEST_CASE("largest aid at the target under a fail-safe margin: closed-form preload", "[optimize]") {
  // Fseq(θ*) = [Fp − Ks l2 (r0 − 1 + s)] · r0 sin θ* / s · l2 / l1 (35) is linear in Fp, so
  // the largest Fp with Fc(θ*) − Fseq(θ*) ≥ M is Fp* = (Fc − M) / k + Ks l2 (r0 − 1 + s).
  QuasiStaticDesignSpec spec;
  spec.variables = {{"spring.preload", 100.0, 20000.0}};
  spec.objective.measure = ObjectiveMeasure::at_target;
  spec.objective.quantity = "aiding_force_N";
  spec.objective.sense = ObjectiveSense::maximize;
  const double margin = 200.0;
  spec.constraints = {{"fail_safe_at_target", "fail_safe_margin_N", ConstraintLocation::at_target,
                       ConstraintSense::at_least, margin}};
  for (const std::string diaphragm : {"upward", "downward"}) {
    CAPTURE(diaphragm);
    const ActuatorParams<double> p = WithDiaphragm(diaphragm);
    const QuasiStaticDesignProblem problem(p, spec);
    const double lp = PistonTravelForNormalForce(p.diaphragm, 3000.0);
    const double theta = std::atan(lp / p.lever.piston_arm);
    const double r0 = p.lever.spring_attachment_arm / p.lever.spring_pivot_distance;
    const double s = std::sqrt(1 + r0 * r0 - 2 * r0 * std::cos(theta));
    const double k = r0 * std::sin(theta) / s * p.lever.spring_pivot_distance / p.lever.piston_arm;
    const double fc = PistonForce(p.diaphragm, lp);
    const double expected = (fc - margin) / k + p.spring.stiffness * p.lever.spring_pivot_distance * (r0 - 1 + s);
    for (const std::string algorithm : {"ipopt", "slsqp", "cobyla"}) {
      CAPTURE(algorithm);
      SolverOptions options;
      options.algorithm = algorithm;
      const OptimizationResult r = Solve(problem, options);
      testing::CheckOptimumWithFirstConstraintActive(r, expected, fc - margin);
      // d(max Fseq)/d(margin) = −1: tightening the margin by 1 N costs 1 N of aid.
      CHECK(r.constraints[0].multiplier == Approx(1.0).epsilon(1e-3));
    }
  }
}

TEST_CASE("a diaphragm design variable makes reaching the target within the valid travel a constraint",
          "[optimize][reach]") {
  // Fn (16) is a1 times a function of lp alone, so the least a1 whose Fn reaches the target
  // F within the valid travel lp_max is a1* = F a1_0 / Fn_0(lp_max). Maximising lp* (the
  // travel where Fn = F, which grows as a1 falls) has its optimum there: lp* = lp_max, with
  // the reach row (the first) active.
  const ActuatorParams<double> p;
  const double target = 4500.0;
  const double least_stiffness =
      target * p.diaphragm.normal_force_stiffness / NormalForce(p.diaphragm, p.diaphragm.valid_travel_max);
  REQUIRE(least_stiffness > 5.5e5);  // beyond the default a1 = 5.25e5 N/m's reach
  QuasiStaticDesignSpec spec;
  spec.target_normal_force = target;
  spec.variables = {{"diaphragm.normal_force_stiffness", 4.0e5, 6.0e5}};
  spec.objective.measure = ObjectiveMeasure::at_target;
  spec.objective.quantity = "piston_travel_m";
  spec.objective.sense = ObjectiveSense::maximize;
  const QuasiStaticDesignProblem problem(p, spec);
  REQUIRE(problem.NumConstraints() == 1);
  CHECK(problem.Constraints()[0].group == kTargetWithinValidTravel);
  CHECK(problem.Constraints()[0].unit == "m");
  const auto reach_row = [&](double stiffness) {
    double f = 0.0;
    std::vector<double> g(1);
    REQUIRE(problem.Evaluate(std::vector<double>{stiffness}, f, g, {}, {}));
    return g[0];
  };
  CHECK(std::abs(reach_row(least_stiffness)) < 1e-12);
  CHECK(reach_row(least_stiffness * (1.0 - 1e-3)) < 0.0);
  CHECK(reach_row(least_stiffness * (1.0 + 1e-3)) > 0.0);
  CHECK(CheckGradients(problem, std::vector<double>{4.5e5}).max_error < 1e-6);
  for (const std::string algorithm : {"ipopt", "slsqp", "cobyla"}) {
    CAPTURE(algorithm);
    SolverOptions options;
    options.algorithm = algorithm;
    const OptimizationResult r = Solve(problem, options);
    testing::CheckOptimumWithFirstConstraintActive(r, least_stiffness, p.diaphragm.valid_travel_max);
  }
  // Without the diaphragm variable the same target is refused as input (it used to be checked
  // for no design when one was a variable).
  spec.variables = {{"spring.preload", 100.0, 20000.0}};
  CHECK_THROWS_WITH(
      QuasiStaticDesignProblem(p, spec),
      Catch::StartsWith("target_normal_force_N: 4500 N: beyond what this diaphragm's normal force reaches"));
  // Problem 1 with a1 among its variables: the reach row's Jet gradient with the rest.
  OptimizeSectionSpec sizing = ShippedSection("sizing_upward");
  sizing.design.target_normal_force = target;
  sizing.design.variables.push_back({"diaphragm.normal_force_stiffness", 4.0e5, 6.0e5});
  const QuasiStaticDesignProblem problem1(p, sizing.design);
  std::vector<double> x = problem1.DesignOf(p);
  x[problem1.NumVariables() - 2] = 5.8e5;  // the last design variable, before the peak bound
  problem1.CompleteStart(x);
  const GradientCheckReport report = CheckGradients(problem1, x);
  CHECK(report.passed);
  CHECK(report.max_error < 1e-6);
}

TEST_CASE("Problem 1: Ipopt and SLSQP agree and beat the paper's design with every constraint met", "[optimize][problem1]") {
  for (const std::string diaphragm : {"upward", "downward"}) {
    CAPTURE(diaphragm);
    const OptimizeSectionSpec spec = ShippedSection("sizing_" + diaphragm);
    REQUIRE(spec.solvers == std::vector<std::string>{"ipopt", "slsqp"});
    const OptimizeOutcome o = RunOptimize(spec, ActuatorParams<double>{}, "test: ");
    CHECK(o.gradient_check.passed);
    CHECK(o.start_assessment.feasible);  // the paper's design meets the study's limits
    REQUIRE(o.results.size() == 2);
    for (const auto& r : o.results) {
      CAPTURE(r.algorithm);
      CHECK(r.status == "optimal");
      CHECK(r.feasible);
      CHECK(r.requests_outside_bounds == 0);
      for (const auto& v : r.variables) {
        CHECK(v.value >= v.info.lower);
        CHECK(v.value <= v.info.upper);
      }
      for (const auto& c : r.constraints) CHECK(c.margin >= -1e-6 * c.info.scale);
      CHECK(r.objective < 0.9 * o.start_assessment.objective);  // at least 10 % less peak torque
    }
    CHECK(o.agree);
    CHECK(o.objective_disagreement < 1e-6);
    CHECK(o.largest_disagreement < 1e-4);
    // The peak torque of the figures (401-point grid) is the objective up to the grid.
    CHECK(o.after.peak_motor_torque_engaging_Nm == Approx(o.results[0].objective).epsilon(5e-3));
    CHECK(o.after.motor_angle_at_target_rad <= 40.0 + 1e-6);
  }
}

TEST_CASE("an impossible fail-safe margin is reported infeasible with that constraint first", "[optimize]") {
  OptimizeSectionSpec spec = ShippedSection("sizing_upward");
  for (auto& c : spec.design.constraints)
    if (c.name == "fail_safe") c.bound = 1e5;  // far above any piston force
  const QuasiStaticDesignProblem problem(ActuatorParams<double>{}, spec.design);
  for (const std::string algorithm : {"ipopt", "slsqp"}) {
    CAPTURE(algorithm);
    SolverOptions options;
    options.algorithm = algorithm;
    const OptimizationResult r = Solve(problem, options);
    CHECK_FALSE(r.feasible);
    CHECK(r.status.rfind("infeasible", 0) == 0);
    REQUIRE_FALSE(r.most_violated.empty());
    CHECK(r.most_violated[0].rfind("fail_safe@", 0) == 0);
  }
}

TEST_CASE("multi-start on Problem 1: the same seed gives the same answer", "[optimize]") {
  const OptimizeSectionSpec spec = ShippedSection("sizing_downward");
  const QuasiStaticDesignProblem problem(WithDiaphragm("downward"), spec.design);
  SolverOptions options;
  options.algorithm = "slsqp";
  options.starts = 4;
  options.seed = 11;
  options.start = problem.DesignOf(WithDiaphragm("downward"));
  const OptimizationResult a = Solve(problem, options);
  const OptimizationResult b = Solve(problem, options);
  CHECK(a.x == b.x);
  CHECK(a.objective == b.objective);
  CHECK(a.model_evaluations == b.model_evaluations);
  REQUIRE(a.starts.size() == 4);
  for (std::size_t s = 0; s < 4; ++s) CHECK(a.starts[s].start_point == b.starts[s].start_point);
  CHECK(a.requests_outside_bounds == 0);
}

TEST_CASE("study-file errors name file and line and field", "[optimize][input]") {
  const clutchopt::testing::TemporaryDirectory scratch("optimize_bad");
  const std::filesystem::path path = scratch / "bad.toml";
  auto read = [&](const std::string& text) {
    std::ofstream(path) << text;
    const toml::table root = ParseTomlFile(path.string());
    const TomlContext context{*root["optimize"].as_array()->front().as_table(), path.string(), "optimize[1]"};
    return ReadOptimizeSpec(context);
  };
  const std::string head = "[[optimize]]\nname = \"x\"\n[optimize.objective]\nmeasure = \"peak_abs\"\n";
  try {
    read(head + "[[optimize.variable]]\nparameter = \"spring.prelaod\"\nlower = 1.0\nupper = 2.0\n");
    FAIL("no error");
  } catch (const InputError& error) {
    const std::string message = error.what();
    CHECK(message.find(path.string() + ":6: optimize[1].variable[1].parameter") != std::string::npos);
    CHECK(message.find("spring.preload") != std::string::npos);  // the closest known name
  }
  try {
    read(head + "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 1.0\nupper = 2.0\n"
                "[[optimize.constraint]]\nname = \"c\"\nquantity = \"fail_safe_margin_N\"\nat_least = 1.0\nat_most = 2.0\n");
    FAIL("no error");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find("optimize[1].constraint[1]: give exactly one of at_least or at_most") != std::string::npos);
  }
  try {
    read("[[optimize]]\nname = \"x\"\nsolvers = [\"ipopt\", \"snopt\"]\n");
    FAIL("no error");
  } catch (const InputError& error) {
    CHECK(std::string(error.what()).find(":3: optimize[1].solvers: unknown solver") != std::string::npos);
  }
}

namespace {

/// The shipped Problem 1 optima (results/optimize_sizing/*/variables.csv, Ipopt).
ActuatorParams<double> ShippedOptimum(const std::string& diaphragm) {
  ActuatorParams<double> p = WithDiaphragm(diaphragm);
  if (diaphragm == "upward") {
    p.spring.preload = 6108.626868249894;
    p.spring.stiffness = 101810.44814385737;
    p.lever.spring_attachment_arm = 0.010000000020400591;
    p.lever.piston_arm = 0.030000000005940327;
    p.lever.spring_pivot_distance = 0.11999999943733998;
    p.lever.slider_arm = 0.10000165494708498;
  } else {
    p.spring.preload = 1606.4687570535241;
    p.spring.stiffness = 293192.66282708553;
    p.lever.spring_attachment_arm = 0.059999999966231725;
    p.lever.piston_arm = 0.030000000008454528;
    p.lever.spring_pivot_distance = 0.089999999977275674;
    p.lever.slider_arm = 0.10000165495556503;
  }
  return p;
}

/// m(lp) = Fc(lp) − Fseq(θ), θ = atan(lp / l1), composed from (15), (17) and the composed
/// aiding force (34) (not EvaluateQuasiStatic's closed form), with dm/dlp by a one-part Jet.
ceres::Jet<double, 1> ComposedMargin(const ActuatorParams<double>& p, double lp) {
  using J = ceres::Jet<double, 1>;
  const ActuatorParams<J> pj = CastParams<J>(p);
  const J travel(lp, 0);
  const J angle = atan(travel / pj.lever.piston_arm);
  return PistonForce(pj.diaphragm, travel) - AidingForceComposed(pj.spring, pj.lever, angle);
}

/// Least m over [a, b]: the ends, and every sign change − → + of dm/dlp on a 20 001-point
/// sweep refined by 200 bisections of dm/dlp.
std::pair<double, double> BisectedMinimum(const ActuatorParams<double>& p, double a, double b) {
  std::pair<double, double> best{ComposedMargin(p, a).a, a};
  if (ComposedMargin(p, b).a < best.first) best = {ComposedMargin(p, b).a, b};
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    double low = a + (b - a) * k / n, high = a + (b - a) * (k + 1) / n;
    if (!(ComposedMargin(p, low).v[0] < 0.0 && ComposedMargin(p, high).v[0] >= 0.0)) continue;
    for (int i = 0; i < 200; ++i) {
      const double middle = 0.5 * (low + high);
      (ComposedMargin(p, middle).v[0] < 0.0 ? low : high) = middle;
    }
    const double value = ComposedMargin(p, 0.5 * (low + high)).a;
    if (value < best.first) best = {value, 0.5 * (low + high)};
  }
  return best;
}

}  // namespace

TEST_CASE("The least fail-safe margin is exact: the kiss point and interior minima, against bisection", "[optimize][figures]") {
  for (const std::string diaphragm : {"upward", "downward"}) {
    CAPTURE(diaphragm);
    const ActuatorParams<double> p = ShippedOptimum(diaphragm);
    const double kiss = p.diaphragm.kiss_point;
    const double target = PistonTravelForNormalForce(p.diaphragm, 3000.0);
    const auto [expected, where] = BisectedMinimum(p, kiss, target);
    const DesignFigures figures = EvaluateDesignFigures(p, 3000.0);
    CHECK(figures.min_fail_safe_margin_N == Approx(expected).margin(1e-7));
    CHECK(figures.min_fail_safe_margin_travel_m == Approx(where).margin(1e-8));
    // A coarse sweep finds the same minimum: only the brackets come from the sweep.
    const TravelMinimum coarse = MinimumFailSafeMargin(p, kiss, target, 7);
    CHECK(coarse.value == Approx(expected).margin(1e-7));
    // What the figures reported before: the 401-point grid over [0, lp*] from the kiss point on.
    double grid = 1e300;
    for (int k = 0; k <= 400; ++k)
      if (target * k / 400.0 >= kiss) grid = std::min(grid, ComposedMargin(p, target * k / 400.0).a);
    if (diaphragm == "upward") {
      // The upward optimum's least margin is at the kiss point itself, on the 50 N bound
      // (the constraint grid holds the kiss point); the 401-point grid's first point past it
      // (1.606 mm) read about 0.36 N more.
      CHECK(where == kiss);
      CHECK(expected == Approx(50.0).margin(1e-6));
      CHECK(grid - expected == Approx(0.3635).margin(1e-3));
    } else {
      // The downward optimum's least margin is interior (Fc falls from 1.6 to 5.5 mm),
      // between the constraint grid's points: below the 50 N bound the grid enforces.
      CHECK(where > kiss + 1e-4);
      CHECK(where < target - 1e-4);
      CHECK(expected < 50.0 - 0.01);
    }
  }
  // A single point (target at the kiss point): the margin there.
  const ActuatorParams<double> p = ShippedOptimum("upward");
  const TravelMinimum point = MinimumFailSafeMargin(p, p.diaphragm.kiss_point, p.diaphragm.kiss_point);
  CHECK(point.value == Approx(ComposedMargin(p, p.diaphragm.kiss_point).a).margin(1e-9));
}

}  // namespace optimize_quasi_static_design_test
