// The streaming bounded Levenberg-Marquardt fit (fit/levenberg_marquardt.hpp): recovery of
// known parameters from exact data, agreement with Ceres's trust region on the same noisy
// data (another implementation of the same minimisation), a bound that is active at the
// minimum, and what happens when it does not converge (FitCurve falls back to Ceres).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

#include "fit/fit.hpp"
#include "fit/forms/exp_tanh_form.hpp"
#include "fit/levenberg_marquardt.hpp"
#include "model/diaphragm.hpp"

namespace fit_levenberg_marquardt_test {  // each test file in its own namespace (unity batches)

using namespace clutchopt::fit;

namespace {

// Clamp force (16) of the default diaphragm on 0..8 mm, optionally with N(0, noise) added.
struct ClampData {
  std::vector<double> travel_m, force_N;
};

ClampData Clamp(int points, double noise_N, unsigned seed = 7) {
  const clutchopt::DiaphragmParams<double> diaphragm;
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, noise_N > 0.0 ? noise_N : 1.0);
  ClampData data;
  for (int i = 0; i < points; ++i) {
    data.travel_m.push_back(8e-3 * i / (points - 1));
    data.force_N.push_back(clutchopt::NormalForce(diaphragm, data.travel_m.back()) + (noise_N > 0.0 ? noise(random) : 0.0));
  }
  return data;
}

ForceTravelData AsFitData(const ClampData& clamp) {
  ForceTravelData data;
  data.file = "synthetic";
  data.travel_m = clamp.travel_m;
  data.force_N = clamp.force_N;
  data.weight.assign(clamp.travel_m.size(), 1.0);
  data.branch.assign(clamp.travel_m.size(), Branch::kLoading);
  for (std::size_t i = 0; i < clamp.travel_m.size(); ++i) data.line.push_back(static_cast<long>(i) + 2);
  return data;
}

// The default diaphragm's (16) in the form's internal units: a1 [N/mm], a2 [mm], a3 [1/mm], g [1/mm].
const std::vector<double> kTrue = {525.0, 1.6, 3.0, 100.0};

}  // namespace

TEST_CASE("streaming Levenberg-Marquardt recovers exact parameters from exact data", "[fit][levenberg_marquardt]") {
  const ClampData clamp = Clamp(2001, 0.0);
  const ExpTanhForm form(0.0, 8.0, false, 100.0);
  const StreamedPoints points{clamp.travel_m.data(), clamp.force_N.data(), nullptr, clamp.travel_m.size()};
  const LevenbergMarquardtFit fit = FitLevenbergMarquardt(form, form.Parameters(), points, {400.0, 1.2, 1.5, 100.0}, 500);
  INFO(fit.termination << ", " << fit.iterations << " iterations");
  REQUIRE(fit.converged);
  for (std::size_t k = 0; k < 3; ++k) CHECK(fit.parameters[k] == Approx(kTrue[k]).epsilon(1e-9));
  CHECK(fit.parameters[3] == 100.0);  // fixed: held at its start exactly
  CHECK(fit.final_cost < 1e-12 * fit.initial_cost);
  // One pass at the start and one per step tried, but for a last step below the parameter
  // tolerance, which is not evaluated.
  CHECK(fit.passes >= fit.iterations);
  CHECK(fit.passes <= fit.iterations + 1);
}

TEST_CASE("streaming Levenberg-Marquardt and Ceres reach the same minimum on noisy data", "[fit][levenberg_marquardt]") {
  ForceTravelData data = AsFitData(Clamp(10000, 10.0));
  SECTION("unit weights") {}
  SECTION("weights 1, 2, 3") {
    for (std::size_t i = 0; i < data.weight.size(); ++i) data.weight[i] = 1.0 + static_cast<double>(i % 3);
  }
  FitOptions options;
  options.form.form = "exp-tanh";
  const FitResult streamed = FitCurve(data, options);
  options.ceres_only = true;
  const FitResult ceres = FitCurve(data, options);
  REQUIRE(streamed.solver == "levenberg-marquardt");
  REQUIRE(ceres.solver == "ceres");
  REQUIRE(streamed.converged);
  REQUIRE(ceres.converged);
  // Both stop at a relative change of ½ Σ r² of 1e-14: along the flattest direction the
  // parameters are then determined to ~1e-7 of their value, the cost to its last digits.
  REQUIRE(streamed.parameters.size() == ceres.parameters.size());
  for (std::size_t k = 0; k < streamed.parameters.size(); ++k) {
    CHECK(streamed.parameters[k].value == Approx(ceres.parameters[k].value).epsilon(1e-7));
    CHECK(streamed.parameters[k].standard_error == Approx(ceres.parameters[k].standard_error).epsilon(1e-6));
  }
  CHECK(streamed.rss <= ceres.rss * (1.0 + 1e-13));
  CHECK(streamed.condition_number == Approx(ceres.condition_number).epsilon(1e-6));
  CHECK(streamed.covariance_available);
}

TEST_CASE("streaming Levenberg-Marquardt stops on a bound that holds the minimum back", "[fit][levenberg_marquardt]") {
  // a3 may not exceed 2 /mm while the data have 3 /mm: the bounded minimum is at a3 = 2
  // exactly (the trial points are projected), and no other point of the box is lower.
  const ClampData clamp = Clamp(801, 5.0);
  const ExpTanhForm form(0.0, 8.0, false, 100.0);
  std::vector<ParameterSpec> specs = form.Parameters();
  specs[2].upper = 2.0;
  const StreamedPoints points{clamp.travel_m.data(), clamp.force_N.data(), nullptr, clamp.travel_m.size()};
  const LevenbergMarquardtFit fit = FitLevenbergMarquardt(form, specs, points, {400.0, 1.2, 1.0, 100.0}, 500);
  INFO(fit.termination);
  REQUIRE(fit.converged);
  CHECK(fit.parameters[2] == 2.0);
  auto cost = [&](std::vector<double> p) {
    double sum = 0.0;
    for (std::size_t i = 0; i < clamp.travel_m.size(); ++i) {
      const double r = clamp.force_N[i] - form.Force(p.data(), clamp.travel_m[i] * 1e3);
      sum += r * r;
    }
    return 0.5 * sum;
  };
  CHECK(cost(fit.parameters) == Approx(fit.final_cost).epsilon(1e-12));
  for (std::size_t k : {0u, 1u})
    for (double factor : {1.0 - 1e-4, 1.0 + 1e-4}) {
      std::vector<double> moved = fit.parameters;
      moved[k] *= factor;
      CHECK(cost(moved) > fit.final_cost);
    }
  std::vector<double> inside = fit.parameters;
  inside[2] = 2.0 * (1.0 - 1e-4);
  CHECK(cost(inside) > fit.final_cost);
}

TEST_CASE("streaming Levenberg-Marquardt that does not converge leaves the fit to Ceres", "[fit][levenberg_marquardt]") {
  const ClampData clamp = Clamp(2001, 10.0);
  const ExpTanhForm form(0.0, 8.0, false, 100.0);
  const StreamedPoints points{clamp.travel_m.data(), clamp.force_N.data(), nullptr, clamp.travel_m.size()};
  const LevenbergMarquardtFit one_step = FitLevenbergMarquardt(form, form.Parameters(), points, {100.0, 0.5, 0.2, 100.0}, 1);
  CHECK_FALSE(one_step.converged);
  CHECK(one_step.termination == "maximum number of iterations reached");
  const LevenbergMarquardtFit from_nan = FitLevenbergMarquardt(form, form.Parameters(), points, {std::nan(""), 1.6, 3.0, 100.0}, 500);
  CHECK_FALSE(from_nan.converged);
  CHECK(from_nan.termination == "a residual is not finite at the starting values");

  FitOptions options;
  options.form.form = "exp-tanh";
  options.max_iterations = 1;  // the streaming fit cannot converge in one step from the guess
  const FitResult fit = FitCurve(AsFitData(clamp), options);
  CHECK(fit.solver == "ceres");
}

}  // namespace fit_levenberg_marquardt_test
