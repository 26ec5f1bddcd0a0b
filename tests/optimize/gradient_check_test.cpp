// optimize/gradient_check.cpp: the mixed relative/absolute test
//   |analytic − numeric| <= atol + rtol · max(|analytic|, |numeric|),  atol = noise · |F| / h.
// Expected derivatives are the closed forms of the test functions; the wrong gradients are
// the closed forms times a known factor.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "optimize/gradient_check.hpp"
#include "optimize/problem.hpp"

namespace optimize_gradient_check_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::optimize;

namespace {

// One SI variable x (scale 1) and small SI outputs, as a model in SI units gives them:
//   f(x) = a · exp(x),  g(x) = 2a · x²   (a = 1e-4: f ≈ 1.6e-4 at x = 0.5),
// objective and constraint scale 1 (unscaled). The reported gradients are the closed forms
// a exp(x) and 4a x times `gradient_factor` (1: correct; 1.01: 1 % wrong; 1.13: 13 % wrong).
class SmallOutputProblem : public Problem {
 public:
  SmallOutputProblem(double amplitude, double gradient_factor, double offset = 0.0)
      : a_(amplitude), factor_(gradient_factor), offset_(offset) {
    variables_ = {{"x", "m", -2.0, 2.0, 1.0, 0.5, false}};
    constraints_ = {{"g", "g", "N", ConstraintSense::at_most, 1.0, 1.0}};
    objective_ = {"f", "J", ObjectiveSense::minimize, 1.0};
  }
  const std::vector<VariableInfo>& Variables() const override { return variables_; }
  const std::vector<ConstraintInfo>& Constraints() const override { return constraints_; }
  const ObjectiveInfo& Objective() const override { return objective_; }
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints, std::span<double> gradient,
                std::span<double> jacobian) const override {
    objective = offset_ + a_ * std::exp(x[0]);
    constraints[0] = offset_ + 2.0 * a_ * x[0] * x[0];
    if (!gradient.empty()) gradient[0] = factor_ * a_ * std::exp(x[0]);
    if (!jacobian.empty()) jacobian[0] = factor_ * 4.0 * a_ * x[0];
    return true;
  }

 private:
  double a_, factor_, offset_;
  std::vector<VariableInfo> variables_;
  std::vector<ConstraintInfo> constraints_;
  ObjectiveInfo objective_;
};

// The former test, |analytic − numeric| / max(1, |numeric|) <= tolerance, for comparison.
// (atol with the defaults: 1e-13 · max(1, |F|) / 1e-6 = 1e-7 for these functions.)
bool FormerCheckPasses(const GradientCheckReport& report, double tolerance) {
  for (const auto& e : report.worst)
    if (std::abs(e.analytic - e.numeric) / std::max(1.0, std::abs(e.numeric)) > tolerance) return false;
  return true;
}

}  // namespace

TEST_CASE("the gradient check passes a correct gradient of a small SI output", "[optimize][gradient]") {
  const std::vector<double> x = {0.5};
  const GradientCheckReport report = CheckGradients(SmallOutputProblem(1e-4, 1.0), x);
  CHECK(report.passed);
  CHECK(report.derivatives_checked == 2);
  CHECK(report.max_error < 1e-8);
  REQUIRE(report.worst.size() == 2);
  for (const auto& e : report.worst) {
    const double exact = e.function == "objective" ? 1e-4 * std::exp(0.5) : 4e-4 * 0.5;
    CHECK(e.analytic == Approx(exact).epsilon(1e-15));
    CHECK(e.numeric == Approx(exact).epsilon(1e-8));
  }
}

TEST_CASE("the gradient check rejects a 1 % and a 13 % error in a small SI output", "[optimize][gradient]") {
  const std::vector<double> x = {0.5};
  for (const double factor : {1.01, 1.13, 0.99, 0.87}) {
    INFO("gradient factor " << factor);
    const GradientCheckReport report = CheckGradients(SmallOutputProblem(1e-4, factor), x);
    CHECK_FALSE(report.passed);
    // The worst entry is the constraint's: |g'| (factor − 1) over max(|analytic|, |numeric|) =
    // max(factor, 1) |g'| plus the floor atol / rtol = 1e-13 · max(1, |g|) / 1e-6 / 1e-5 = 1e-2
    // with g' = 2e-4 at x = 0.5, i.e. |factor − 1| / (max(factor, 1) + 50).
    CHECK(report.max_error == Approx(std::abs(factor - 1.0) / (std::max(factor, 1.0) + 50.0)).epsilon(1e-4));
    CHECK(report.worst[0].function == "g");
    REQUIRE(report.worst.size() == 2);
    // With the tolerance the closed-loop optimisation studies use (1e-4) the former
    // absolute-below-1 test let both errors through (the derivatives are ~1e-4); the
    // mixed test refuses them at that tolerance too.
    const GradientCheckReport loose = CheckGradients(SmallOutputProblem(1e-4, factor), x, 1e-6, 1e-4);
    CHECK_FALSE(loose.passed);
    CHECK(FormerCheckPasses(loose, 1e-4));
  }
}

TEST_CASE("the gradient check scales with the function for large SI outputs too", "[optimize][gradient]") {
  const std::vector<double> x = {0.5};
  CHECK(CheckGradients(SmallOutputProblem(3e3, 1.0), x).passed);
  CHECK_FALSE(CheckGradients(SmallOutputProblem(3e3, 1.01), x).passed);
}

TEST_CASE("a derivative lost in the rounding of a large value is not reported as wrong", "[optimize][gradient]") {
  // f = 1e4 + 1e-9 exp(x): the difference quotient's rounding, eps · 1e4 / h ≈ 2e-6, swamps
  // the true derivative 1.6e-9. A pure relative test would fail it; atol = 1e-13 · 1e4 / 1e-6
  // = 1e-3 covers it. The same function with atol switched off (noise 0) does fail.
  const std::vector<double> x = {0.5};
  const SmallOutputProblem problem(1e-9, 1.0, 1e4);
  const GradientCheckReport report = CheckGradients(problem, x);
  CHECK(report.passed);
  REQUIRE_FALSE(report.worst.empty());
  CHECK(report.worst[0].absolute_floor == Approx(1e-13 * 1e4 / 1e-6).epsilon(1e-6));
  const GradientCheckReport no_floor = CheckGradients(problem, x, 1e-6, 1e-5, 0.0);
  CHECK_FALSE(no_floor.passed);
}

TEST_CASE("a non-finite gradient fails the check", "[optimize][gradient]") {
  const std::vector<double> x = {0.5};
  const GradientCheckReport report = CheckGradients(SmallOutputProblem(1e-4, std::nan("")), x);
  CHECK_FALSE(report.passed);
  CHECK(std::isinf(report.max_error));
}

}  // namespace optimize_gradient_check_test
