// The fast FitCurve (one Ceres block for all points, batch Jets, QR covariance, starting
// values from a subsample, Vandermonde condition from the p × p factor) against the path it
// replaced (ReferenceFitCurve: one block per point, ceres::Covariance, every point), an
// independent implementation: same parameters, covariance, statistics and downward regions.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "fit/fit.hpp"
#include "fit/forms/almen_laszlo_form.hpp"
#include "tests/support/reference_fit.hpp"
#include "tests/support/synthetic_force_travel.hpp"
#include "model/diaphragm.hpp"

namespace fit_fast_path_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::fit;

namespace {

// Upward (poly) or default (normal force) diaphragm over 0..8 mm, N(0, 10 N) noise, 3 outliers.
ForceTravelData Data(bool normal_force, int points) {
  const auto upward = clutchopt::UpwardDiaphragm<double>();
  const clutchopt::DiaphragmParams<double> normal;
  std::mt19937_64 random(2026);
  std::normal_distribution<double> noise(0.0, 10.0);
  return SyntheticForceTravel(
      "synthetic", points, 8e-3,
      [&](double travel) { return normal_force ? clutchopt::NormalForce(normal, travel) : clutchopt::PistonForce(upward, travel); },
      [&](int i) { return noise(random) + (i % 397 == 100 ? 300.0 : 0.0); }, [](int i) { return 1.0 + 0.5 * (i % 3); });
}

// The Almen-László law itself (t = 1.7 mm, h0 = 3.3 mm, r = 1.15) over 0..8.5 mm + N(0, 5 N).
ForceTravelData AlmenData(int points) {
  const AlmenLaszloForm form{AlmenLaszloGeometry{}};
  const double truth[] = {1.7, 3.3, 1.15};
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 5.0);
  return SyntheticForceTravel(
      "almen", points, 8.5e-3, [&](double travel) { return form.Force(truth, travel * 1e3); },
      [&](int) { return noise(random); }, [](int) { return 1.0; });
}

double Relative(double a, double b, double scale) { return std::fabs(a - b) / std::max(std::fabs(b), scale); }

void CheckSame(const FitResult& fast, const FitResult& reference, double tolerance) {
  REQUIRE(fast.converged);
  REQUIRE(reference.converged);
  REQUIRE(fast.covariance_available == reference.covariance_available);
  REQUIRE(fast.parameters.size() == reference.parameters.size());
  for (std::size_t k = 0; k < fast.parameters.size(); ++k) {
    INFO(fast.parameters[k].name);
    CHECK(Relative(fast.parameters[k].value, reference.parameters[k].value, 1e-9) < tolerance);
    CHECK(Relative(fast.parameters[k].standard_error, reference.parameters[k].standard_error, 0.0) < tolerance);
    for (std::size_t j = 0; j < fast.parameters.size(); ++j) {
      const double scale = std::sqrt(reference.covariance(Eigen::Index(k), Eigen::Index(k)) * reference.covariance(Eigen::Index(j), Eigen::Index(j)));
      CHECK(std::fabs(fast.covariance(Eigen::Index(k), Eigen::Index(j)) - reference.covariance(Eigen::Index(k), Eigen::Index(j))) < tolerance * scale);
    }
  }
  CHECK(Relative(fast.rss, reference.rss, 0.0) < tolerance);
  CHECK(Relative(fast.residual_scale_N, reference.residual_scale_N, 0.0) < tolerance);
  CHECK(Relative(fast.aic, reference.aic, 0.0) < tolerance);
  CHECK(Relative(fast.r_squared, reference.r_squared, 0.0) < tolerance);
  CHECK(Relative(fast.t_quantile_95, reference.t_quantile_95, 0.0) < 1e-14);
  CHECK(Relative(fast.condition_number, reference.condition_number, 0.0) < std::max(1e-8, tolerance));
  if (std::isfinite(reference.raw_monomial_condition_number))
    CHECK(Relative(fast.raw_monomial_condition_number, reference.raw_monomial_condition_number, 0.0) < 1e-6);
  REQUIRE(fast.downward_regions.size() == reference.downward_regions.size());
  for (std::size_t r = 0; r < fast.downward_regions.size(); ++r) {
    CHECK(std::fabs(fast.downward_regions[r].from_m - reference.downward_regions[r].from_m) < 1e-9);
    CHECK(std::fabs(fast.downward_regions[r].to_m - reference.downward_regions[r].to_m) < 1e-9);
  }
  CHECK(fast.warnings == reference.warnings);
}

FitOptions Options(const std::string& form, const std::string& loss) {
  FitOptions options;
  options.form.form = form;
  options.loss = ParseLoss(loss);
  return options;
}

}  // namespace

TEST_CASE("fast path: poly by QR gives the reference's outputs") {
  const ForceTravelData data = Data(false, 3000);
  CheckSame(FitCurve(data, Options("poly", "squared")), ReferenceFitCurve(data, Options("poly", "squared")), 1e-10);
  FitOptions high = Options("poly", "squared");
  high.form.degree = 9;
  high.form.intercept = true;
  CheckSame(FitCurve(data, high), ReferenceFitCurve(data, high), 1e-9);
}

// Both Ceres paths stop at the same tolerances (function 1e-14, parameter 1e-12) from
// different iterates (one block per point with Ceres's robustified steps and a projected line
// search, against one block, robust residuals and no line search): squared-loss fits agree
// to 1e-8, robust ones to ~1e-7 of the parameters, the precision at which the reference's
// own stopping rule leaves them.
TEST_CASE("fast path: robust and nonlinear fits by Ceres give the reference's outputs") {
  const ForceTravelData poly = Data(false, 2000);
  const ForceTravelData normal = Data(true, 2000);
  SECTION("poly Huber") { CheckSame(FitCurve(poly, Options("poly", "huber:20")), ReferenceFitCurve(poly, Options("poly", "huber:20")), 1e-6); }
  SECTION("poly Huber: the exact Newton path and Ceres on the same objective") {
    FitOptions by_ceres = Options("poly", "huber:20");
    by_ceres.ceres_only = true;
    const FitResult exact = FitCurve(poly, Options("poly", "huber:20"));
    CHECK(exact.solver == "newton-huber");
    CheckSame(exact, FitCurve(poly, by_ceres), 1e-6);
    FitOptions high = Options("poly", "huber:5");
    high.form.degree = 8;
    high.form.intercept = true;
    FitOptions high_by_ceres = high;
    high_by_ceres.ceres_only = true;
    // Degree 8: Ceres stops (function tolerance 1e-14) a few 1e-8 from the minimiser in the
    // Chebyshev coefficients, which the ill-conditioned monomial map makes ~3e-6 in c_k.
    // The exact path's objective ½ Σ ρ(w r²) is no higher, its coefficients as close.
    const FitResult exact_high = FitCurve(poly, high), ceres_high = FitCurve(poly, high_by_ceres);
    auto objective = [&](const FitResult& fit) {
      double sum = 0;
      for (std::size_t i = 0; i < poly.size(); ++i) {
        const double residual = poly.force_N[i] - fit.Force(poly.travel_m[i]);
        const double squared = poly.weight[i] * residual * residual;
        sum += squared <= 25.0 ? squared : 2.0 * 5.0 * std::sqrt(squared) - 25.0;
      }
      return 0.5 * sum;
    };
    CHECK(objective(exact_high) <= objective(ceres_high) * (1.0 + 1e-14));
    CHECK((exact_high.internal_values - ceres_high.internal_values).norm() < 1e-6 * ceres_high.internal_values.norm());
  }
  SECTION("exp-tanh") { CheckSame(FitCurve(normal, Options("exp-tanh", "squared")), ReferenceFitCurve(normal, Options("exp-tanh", "squared")), 1e-8); }
  SECTION("exp-tanh Huber") {
    CheckSame(FitCurve(normal, Options("exp-tanh", "huber:20")), ReferenceFitCurve(normal, Options("exp-tanh", "huber:20")), 1e-6);
  }
  SECTION("exp-tanh Cauchy") {
    CheckSame(FitCurve(normal, Options("exp-tanh", "cauchy:20")), ReferenceFitCurve(normal, Options("exp-tanh", "cauchy:20")), 1e-6);
  }
  SECTION("almen-laszlo") {
    const ForceTravelData almen = AlmenData(1500);
    CheckSame(FitCurve(almen, Options("almen-laszlo", "squared")), ReferenceFitCurve(almen, Options("almen-laszlo", "squared")), 1e-8);
  }
}

}  // namespace fit_fast_path_test
