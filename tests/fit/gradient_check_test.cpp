// fit/gradient_check.cpp: Ceres's numeric Jacobian judged by the mixed test
//   |J − N| <= atol + rtol · max(|J|, |N|),  atol = 1e-13 · max(|r|, function_scale) / h.
// The expected Jacobians are closed forms; the wrong ones are the closed forms times a
// known factor.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <ceres/cost_function.h>

#include "fit/gradient_check.hpp"

namespace fit_gradient_check_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::fit::CheckGradient;

namespace {

// r(p) = offset + amplitude · exp(p0) · p1 (a small SI residual for amplitude 1e-4), with
// the Jacobian (amplitude exp(p0) p1, amplitude exp(p0)) times `factor`.
class ScaledExp : public ceres::CostFunction {
 public:
  ScaledExp(double amplitude, double factor, double offset = 0.0) : amplitude_(amplitude), factor_(factor), offset_(offset) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(2);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* p = parameters[0];
    residuals[0] = offset_ + amplitude_ * std::exp(p[0]) * p[1];
    if (jacobians && jacobians[0]) {
      jacobians[0][0] = factor_ * amplitude_ * std::exp(p[0]) * p[1];
      jacobians[0][1] = factor_ * amplitude_ * std::exp(p[0]);
    }
    return true;
  }

 private:
  double amplitude_, factor_, offset_;
};

}  // namespace

TEST_CASE("the fit gradient check passes a correct Jacobian of a small SI residual", "[fit][gradient]") {
  std::string report;
  CHECK(CheckGradient(ScaledExp(1e-4, 1.0), {0.5, 2.0}, 1e-6, &report));
  CHECK(CheckGradient(ScaledExp(3e3, 1.0), {0.5, 2.0}, 1e-6, &report));
}

TEST_CASE("the fit gradient check rejects a 1 % and a 13 % error of a small SI residual", "[fit][gradient]") {
  for (const double factor : {1.01, 1.13, 0.99, 0.87}) {
    INFO("Jacobian factor " << factor);
    std::string report;
    CHECK_FALSE(CheckGradient(ScaledExp(1e-4, factor), {0.5, 2.0}, 1e-6, &report));
    CHECK(report.find("residual 0, parameter 0") != std::string::npos);
    CHECK(report.find("residual 0, parameter 1") != std::string::npos);
    // Even a loose tolerance of 0.5 % refuses a 1 % error.
    CHECK_FALSE(CheckGradient(ScaledExp(1e-4, factor), {0.5, 2.0}, 5e-3));
  }
}

TEST_CASE("a Jacobian lost in the rounding of a large residual is not reported as wrong", "[fit][gradient]") {
  // r = 1e4 + 1e-9 exp(p0) p1: a difference quotient at h = 1e-5 |p| rounds to a multiple of
  // ulp(1e4) / h ~ 1e-7, far above the true derivatives (~1e-9). A purely relative test
  // fails the correct Jacobian; the absolute floor 1e-13 · 1e4 / h (~2e-4) passes it, and
  // still refuses a derivative that is wrong by more than the floor.
  std::string report;
  CHECK(CheckGradient(ScaledExp(1e-9, 1.0, 1e4), {0.5, 2.0}, 1e-6, &report));
  CHECK_FALSE(CheckGradient(ScaledExp(1e-2, 1.13, 1e4), {0.5, 2.0}, 1e-6, &report));
}

TEST_CASE("function_scale sets the floor for a small difference of large values", "[fit][gradient]") {
  // r ~ 1e-9 (the residual itself small): without a scale the floor is tiny, with
  // function_scale = 1e4 it is that of a 1e4 quantity, as for r = F_model − F_measured.
  std::string report;
  CHECK_FALSE(CheckGradient(ScaledExp(1e-9, 1.5), {0.5, 2.0}, 1e-6, &report));
  CHECK(CheckGradient(ScaledExp(1e-9, 1.5), {0.5, 2.0}, 1e-6, &report, 1e4));
}

}  // namespace fit_gradient_check_test
