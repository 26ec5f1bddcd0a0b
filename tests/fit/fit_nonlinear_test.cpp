// Nonlinear forms: exp-tanh (eq. 16) and Almen-László. Recovery of known parameters,
// interval coverage over seeded replicates, the Ceres gradient check (and a wrong
// derivative it must catch), the robust loss, the Almen-László closed forms, model
// selection, and the Student-t / information-criterion helpers.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>
#include <random>

#include <ceres/cost_function.h>

#include "fit/fit.hpp"
#include "fit/forms/almen_laszlo_form.hpp"
#include "fit/forms/exp_tanh_form.hpp"
#include "fit/gradient_check.hpp"
#include "fit/statistics.hpp"
#include "model/diaphragm.hpp"

namespace fit_nonlinear_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::fit;

namespace {

ForceTravelData MakeData(const std::vector<double>& travel_m, const std::vector<double>& force_N) {
  ForceTravelData data;
  data.file = "synthetic";
  data.travel_m = travel_m;
  data.force_N = force_N;
  data.weight.assign(travel_m.size(), 1.0);
  data.branch.assign(travel_m.size(), Branch::kLoading);
  for (std::size_t i = 0; i < travel_m.size(); ++i) data.line.push_back(static_cast<long>(i) + 2);
  return data;
}

FitOptions Form(const std::string& name, const std::string& loss = "squared") {
  FitOptions options;
  options.form.form = name;
  options.loss = ParseLoss(loss);
  return options;
}

// Clamp-force data from the model's eq. (16) with the docs/model.md default diaphragm.
ForceTravelData NormalForceData(std::mt19937_64& random, double noise_N, int points = 81) {
  const clutchopt::DiaphragmParams<double> diaphragm;
  std::normal_distribution<double> noise(0.0, noise_N);
  std::vector<double> x, y;
  for (int i = 0; i < points; ++i) {
    x.push_back(8e-3 * i / (points - 1));
    y.push_back(clutchopt::NormalForce(diaphragm, x.back()) + noise(random));
  }
  return MakeData(x, y);
}

const AlmenLaszloGeometry kGeometry;

ForceTravelData AlmenData(std::mt19937_64& random, double t, double h, double r, double noise_N) {
  std::normal_distribution<double> noise(0.0, noise_N);
  std::vector<double> x, y;
  for (int i = 0; i <= 85; ++i) {
    x.push_back(0.1e-3 * i);
    y.push_back(AlmenLaszloReleaseForce(kGeometry, t, h, r, x.back()) + noise(random));
  }
  return MakeData(x, y);
}

// The measured force is put 1 N from the curve: numeric differences of a residual that is
// much larger than its change would lose the digits the check compares.
bool ProbeGradient(const CurveForm& form, const std::vector<double>& p, double travel_mm) {
  std::unique_ptr<ceres::CostFunction> cost(form.NewResidual(travel_mm, form.Force(p.data(), travel_mm) + 1.0, 1.3));
  std::string report;
  const bool ok = CheckGradient(*cost, p, 1e-6, &report);
  if (!ok) WARN(report);
  return ok;
}

// The residual 3 − 4 a with a deliberately wrong derivative (−8 instead of −4).
class WrongDerivative : public ceres::CostFunction {
 public:
  WrongDerivative() {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(1);
  }
  bool Evaluate(double const* const* p, double* residual, double** jacobians) const override {
    residual[0] = 3.0 - p[0][0] * 4.0;
    if (jacobians && jacobians[0]) jacobians[0][0] = -8.0;
    return true;
  }
};

}  // namespace

TEST_CASE("exp-tanh fit: recovers the default diaphragm's a1 a2 a3 from noisy eq. (16) data") {
  std::mt19937_64 random(20170803);
  const FitResult fit = FitCurve(NormalForceData(random, 12.0), Form("exp-tanh"));
  REQUIRE(fit.converged);
  REQUIRE(fit.covariance_available);
  REQUIRE(fit.parameters.size() == 3);  // gate gain fixed
  const clutchopt::DiaphragmParams<double> truth;
  const double expected[] = {truth.normal_force_stiffness, truth.kiss_point, truth.normal_force_curvature};
  for (std::size_t k = 0; k < 3; ++k) {
    INFO(fit.parameters[k].name << " = " << fit.parameters[k].value << " ± " << fit.parameters[k].standard_error);
    CHECK(std::fabs(fit.parameters[k].value - expected[k]) < 4.0 * fit.parameters[k].standard_error);
    CHECK(fit.parameters[k].standard_error > 0.0);
  }
  CHECK(fit.parameters[0].unit == "N/m");
  CHECK(fit.parameters[1].unit == "m");
  CHECK(fit.residual_scale_N == Approx(12.0).epsilon(0.25));
  // The model plug-in carries the SI values.
  CHECK(fit.model_diaphragm.at("kiss_point") == Approx(fit.parameters[1].value));
  CHECK(fit.model_diaphragm.at("gate_gain") == 1e5);
  // The fitted curve through the model's own NormalForce equals the form's prediction.
  clutchopt::DiaphragmParams<double> fitted;
  fitted.normal_force_stiffness = fit.model_diaphragm.at("normal_force_stiffness");
  fitted.kiss_point = fit.model_diaphragm.at("kiss_point");
  fitted.normal_force_curvature = fit.model_diaphragm.at("normal_force_curvature");
  fitted.gate_gain = fit.model_diaphragm.at("gate_gain");
  for (double lp : {0.5e-3, 1.7e-3, 4e-3, 7.9e-3})
    CHECK(clutchopt::NormalForce(fitted, lp) == Approx(fit.Predict(lp).force_N).margin(1e-9));
  // A monotone clamp force has no falling range above the noise level.
  CHECK(fit.downward_regions.empty());
}

namespace {

// Coverage experiment for the exp-tanh form: R fits of eq. (16) data (61 points, Gaussian
// noise of `noise_N`) with the true a1, a2, a3; per parameter, how often the reported 95 %
// interval holds the truth and the mean of z^2 (z = error / standard error); for a3 also
// the Wald interval of log a3 (log a3 ± t se(a3) / a3, the same covariance entry by the
// delta method).
struct Coverage {
  int replicates = 0;
  int covered[3] = {0, 0, 0};
  double mean_squared_z[3] = {0.0, 0.0, 0.0};
  int covered_log_a3 = 0;
};

Coverage ExpTanhCoverage(unsigned seed, double noise_N, int replicates) {
  std::mt19937_64 random(seed);
  const clutchopt::DiaphragmParams<double> truth;
  const double expected[] = {truth.normal_force_stiffness, truth.kiss_point, truth.normal_force_curvature};
  Coverage c;
  c.replicates = replicates;
  for (int r = 0; r < replicates; ++r) {
    const FitResult fit = FitCurve(NormalForceData(random, noise_N, 61), Form("exp-tanh"));
    REQUIRE(fit.converged);
    for (std::size_t k = 0; k < 3; ++k) {
      const FittedParameter& p = fit.parameters[k];
      c.covered[k] += p.lower_95 <= expected[k] && expected[k] <= p.upper_95 ? 1 : 0;
      const double z = (p.value - expected[k]) / p.standard_error;
      c.mean_squared_z[k] += z * z / replicates;
    }
    const FittedParameter& a3 = fit.parameters[2];
    const double t = (a3.upper_95 - a3.value) / a3.standard_error;  // the interval's own Student-t quantile
    c.covered_log_a3 += std::fabs(std::log(a3.value / expected[2])) <= t * a3.standard_error / a3.value ? 1 : 0;
  }
  return c;
}

}  // namespace

// What the sample size justifies. Coverage is Binomial(R, 0.95) with standard deviation
// sigma = sqrt(0.95 * 0.05 / R); the band is 3.3 sigma (two-sided p < 0.001 for a correct
// implementation). A standard error too small by a factor c covers 2 Phi(1.96 c) - 1:
// R = 600 (sigma 0.89 %, band 2.9 %) refuses c < 0.90 (the former 200 replicates and +-5 %
// let c = 0.84 pass). With n = 61 points and p = 3 parameters z follows Student's t with
// nu = 58 degrees of freedom when the model is linear near the truth, so the mean of z^2
// is nu / (nu - 2) = 1.036 with standard deviation sqrt((E t^4 - (E t^2)^2) / R),
// E t^4 = 3 nu^2 / ((nu - 2)(nu - 4)): 0.061 for R = 600, so the band 1.036 +- 0.20 refuses
// c < 0.91 as well. Measured (docs/fit.md, 4000 replicates): at 5 N noise the empirical
// standard deviation of every parameter is within 1.2 % of the mean reported standard
// error and the mean z^2 are 1.006, 1.057, 1.059.
TEST_CASE("exp-tanh fit: 95 % intervals and standard errors are calibrated where the model is linear near the truth") {
  const Coverage c = ExpTanhCoverage(99, 5.0, 600);
  constexpr double nu = 58.0;
  const double expected_z2 = nu / (nu - 2.0);
  const double t4 = 3.0 * nu * nu / ((nu - 2.0) * (nu - 4.0));
  const double z2_band = 3.3 * std::sqrt((t4 - expected_z2 * expected_z2) / c.replicates);
  const double sigma = std::sqrt(0.95 * 0.05 / c.replicates);
  for (int k = 0; k < 3; ++k) {
    INFO("parameter " << k << " covered " << c.covered[k] << " of " << c.replicates << ", mean z^2 " << c.mean_squared_z[k]);
    CHECK(std::fabs(c.covered[k] / double(c.replicates) - 0.95) < 3.3 * sigma);
    CHECK(std::fabs(c.mean_squared_z[k] - expected_z2) < z2_band);
  }
}

// At 20 N noise a3's standard error is ~25 % of a3 and the estimator of a3 is skewed with a
// heavy upper tail (for large a3 the curve changes little with a3): its symmetric interval
// a3 ± t se covers the truth ~93 % of the time (93.3 % over 4000 replicates), below the
// binomial band, and the mean z^2 is inflated (1.26 for a3 with seed 99). This is curvature
// of the parameterisation (parameter-effects curvature), not a wrong covariance: the same
// standard error carried to log a3 by the delta method gives an interval that covers at
// the nominal rate (95.0 % over 4000 replicates), and as the noise shrinks a3's empirical
// standard deviation approaches the reported one (ratio 1.144 at 20 N with seed 99, 1.024
// at 10 N, 1.011 at 5 N, 1.007 at 1.25 N; a covariance bug would not shrink with the noise).
// Checked here: a1 and a2 are covered at the nominal rate at 20 N, and log a3's interval.
TEST_CASE("exp-tanh fit: at 20 N noise a3's covariance is right on the log scale where its curvature is small") {
  const Coverage c = ExpTanhCoverage(99, 20.0, 400);
  const double sigma = std::sqrt(0.95 * 0.05 / c.replicates);
  INFO("covered a1 " << c.covered[0] << ", a2 " << c.covered[1] << ", a3 " << c.covered[2] << ", log a3 " << c.covered_log_a3
                     << " of " << c.replicates << "; mean z^2 " << c.mean_squared_z[0] << ", " << c.mean_squared_z[1] << ", "
                     << c.mean_squared_z[2]);
  CHECK(std::fabs(c.covered[0] / double(c.replicates) - 0.95) < 3.3 * sigma);
  CHECK(std::fabs(c.covered[1] / double(c.replicates) - 0.95) < 3.3 * sigma);
  CHECK(std::fabs(c.covered_log_a3 / double(c.replicates) - 0.95) < 3.3 * sigma);
}

TEST_CASE("exp-tanh fit: a free gate gain is fitted too") {
  // A soft gate (5 /mm, 0.2 mm wide) that the default 100 /mm could not represent.
  // (With g < a3/2 eq. (16) grows again below the kiss point: a free gate suits g ≫ a3.)
  clutchopt::DiaphragmParams<double> truth;
  truth.gate_gain = 5e3;
  std::mt19937_64 random(5);
  std::normal_distribution<double> noise(0.0, 3.0);
  std::vector<double> x, y;
  for (int i = 0; i <= 120; ++i) {
    x.push_back(6e-3 * i / 120.0);
    y.push_back(clutchopt::NormalForce(truth, x.back()) + noise(random));
  }
  FitOptions options = Form("exp-tanh");
  options.form.gate_gain_free = true;
  const FitResult fit = FitCurve(MakeData(x, y), options);
  REQUIRE(fit.converged);
  REQUIRE(fit.parameters.size() == 4);
  CHECK(fit.parameters[3].name == "gate_gain");
  CHECK(std::fabs(fit.parameters[3].value - truth.gate_gain) < 4.0 * fit.parameters[3].standard_error);
  CHECK(std::fabs(fit.parameters[1].value - truth.kiss_point) < 4.0 * fit.parameters[1].standard_error);
}

TEST_CASE("exp-tanh fit: the robust loss ignores planted outliers") {
  // "Ignores" = gives nearly the fit of the same data without the outliers.
  std::mt19937_64 random(11);
  const ForceTravelData clean = NormalForceData(random, 10.0);
  ForceTravelData data = clean;
  for (std::size_t index : {30u, 45u, 60u, 70u}) data.force_N[index] -= 600.0;
  const FitResult reference = FitCurve(clean, Form("exp-tanh"));
  const FitResult squared = FitCurve(data, Form("exp-tanh"));
  const FitResult huber = FitCurve(data, Form("exp-tanh", "huber:20"));
  REQUIRE(huber.converged);
  for (std::size_t k = 0; k < 3; ++k) {
    const double se = reference.parameters[k].standard_error;
    INFO(reference.parameters[k].name << ": clean " << reference.parameters[k].value << " ± " << se << ", huber "
                                      << huber.parameters[k].value << ", squared " << squared.parameters[k].value);
    CHECK(std::fabs(huber.parameters[k].value - reference.parameters[k].value) < 1.0 * se);
  }
  CHECK(std::fabs(squared.parameters[0].value - reference.parameters[0].value) > 3.0 * reference.parameters[0].standard_error);
  // The robust scale estimates the clean noise.
  CHECK(huber.residual_scale_N == Approx(10.0).epsilon(0.3));
}

TEST_CASE("nonlinear forms: the Ceres gradient check passes on each residual and catches a wrong one") {
  const ExpTanhForm exp_tanh(0.0, 8.0, true, 100.0);
  // Where every derivative is resolvable in double (with a 100 /mm gate, Fn and its
  // derivatives are below 1e-12 N more than 0.1 mm before the kiss point).
  for (double at : {1.55, 1.65, 1.8, 3.0, 7.5}) CHECK(ProbeGradient(exp_tanh, {525.0, 1.6, 3.0, 100.0}, at));
  for (double at : {0.1, 1.0, 1.9, 4.0}) CHECK(ProbeGradient(exp_tanh, {300.0, 2.0, 0.7, 2.0}, at));  // soft gate
  const AlmenLaszloForm almen(kGeometry);
  for (double at : {0.3, 2.0, 5.0, 8.5}) CHECK(ProbeGradient(almen, {1.7, 3.3, 1.15}, at));
  // The check is not vacuous: a residual with a wrong derivative fails it.
  const WrongDerivative wrong;
  std::string report;
  CHECK_FALSE(CheckGradient(wrong, {0.7}, 1e-6, &report));
  CHECK_FALSE(report.empty());
}

TEST_CASE("exp-tanh form: the overflow-safe branch is the same function below the kiss point") {
  const ExpTanhForm form(0.0, 8.0, true, 100.0);
  const double p[] = {525.0, 1.6, 3.0, 0.8};  // soft gate: exp(−a3 x) grows below the kiss point
  clutchopt::DiaphragmParams<double> model;
  model.normal_force_stiffness = 525e3, model.kiss_point = 1.6e-3, model.normal_force_curvature = 3e3, model.gate_gain = 800.0;
  for (double at : {0.0, 0.8, 1.59, 1.6, 1.61, 5.0})
    CHECK(form.Force(p, at) == Approx(clutchopt::NormalForce(model, at * 1e-3)).epsilon(1e-12).margin(1e-9));
}

TEST_CASE("almen-laszlo: the law equals its cubic expansion and falls iff h0/t > sqrt 2") {
  const double t = 1.7e-3, r = 1.15;
  for (double ratio : {1.2, 1.3, 1.6, 1.94}) {
    const double h = ratio * t;
    const AlmenLaszloForm form(kGeometry);
    Eigen::VectorXd internal(3);
    internal << t * 1e3, h * 1e3, r;
    const auto poly = form.ModelDiaphragm(internal);
    clutchopt::DiaphragmParams<double> model;
    for (int k = 0; k <= 10; ++k) model.piston_force_coefficients[static_cast<std::size_t>(k)] = poly.at("piston_force_c" + std::to_string(k));
    for (double lp : {0.5e-3, 3e-3, 8e-3})
      CHECK(clutchopt::PistonForce(model, lp) == Approx(AlmenLaszloReleaseForce(kGeometry, t, h, r, lp)).epsilon(1e-12));
    // dF/ds = 0 at s = h0 ± sqrt((h0² − 2t²)/3): real roots only when h0/t > √2.
    const auto regions = FindDownwardRegions([&](double lp) { return AlmenLaszloReleaseForce(kGeometry, t, h, r, lp); }, 0.0, 20e-3, 1e-6);
    if (ratio > std::numbers::sqrt2) {
      REQUIRE(regions.size() == 1);
      const double half = std::sqrt((h * h - 2.0 * t * t) / 3.0);
      CHECK(regions[0].from_m == Approx(r * (h - half)).epsilon(1e-7));
      CHECK(regions[0].to_m == Approx(r * (h + half)).epsilon(1e-7));
    } else {
      CHECK(regions.empty());
    }
  }
  // DIN shape factor for De/Di = 2: K1 = (1/π) · 0.25 / (3 − 2/ln 2) = 0.69433 (DIN 2093 tables: 0.694).
  AlmenLaszloGeometry two{0.1, 0.05};
  CHECK(two.ShapeFactor() == Approx(0.25 / (3.0 - 2.0 / std::log(2.0)) / std::numbers::pi).epsilon(1e-14));
  CHECK(two.ShapeFactor() == Approx(0.694).epsilon(1e-3));
}

TEST_CASE("almen-laszlo fit: recovers thickness - cone height and lever ratio") {
  std::mt19937_64 random(31);
  const double t = 1.7e-3, h = 3.3e-3, r = 1.15;
  const FitResult fit = FitCurve(AlmenData(random, t, h, r, 6.0), Form("almen-laszlo"));
  REQUIRE(fit.converged);
  REQUIRE(fit.covariance_available);
  const double expected[] = {t, h, r};
  for (std::size_t k = 0; k < 3; ++k) {
    INFO(fit.parameters[k].name << " = " << fit.parameters[k].value << " ± " << fit.parameters[k].standard_error);
    CHECK(std::fabs(fit.parameters[k].value - expected[k]) < 4.0 * fit.parameters[k].standard_error);
  }
  REQUIRE(fit.downward_regions.size() == 1);
  CHECK(fit.fixed.size() == 4);
  // Same RSS as the cubic without intercept: the law is that cubic, reparameterised.
  FitOptions cubic;
  cubic.form.degree = 3;
  std::mt19937_64 again(31);
  const FitResult poly = FitCurve(AlmenData(again, t, h, r, 6.0), cubic);
  CHECK(fit.rss == Approx(poly.rss).epsilon(1e-6));
}

TEST_CASE("model selection: the generating form wins on AIC") {
  std::mt19937_64 random(2024);
  const Comparison comparison = CompareForms(NormalForceData(random, 12.0), FitOptions{});
  REQUIRE_FALSE(comparison.rows.empty());
  CHECK(comparison.rows[comparison.best_aic].form == "exp-tanh");
  CHECK(comparison.rows[comparison.best_aic].delta_aic == 0.0);
  double weights = 0;
  for (const auto& row : comparison.rows) weights += row.akaike_weight;
  CHECK(weights == Approx(1.0));
  for (std::size_t i = 1; i < comparison.rows.size(); ++i) CHECK(comparison.rows[i].aic >= comparison.rows[i - 1].aic);
}

TEST_CASE("statistics: Student-t quantiles and information criteria") {
  CHECK(StudentTQuantile(0.975, 1) == Approx(12.706204736174698).epsilon(1e-10));
  CHECK(StudentTQuantile(0.975, 10) == Approx(2.2281388519649385).epsilon(1e-10));
  CHECK(StudentTQuantile(0.975, 1e7) == Approx(1.959963984540054).epsilon(1e-6));
  CHECK(StudentTQuantile(0.025, 10) == Approx(-2.2281388519649385).epsilon(1e-10));
  CHECK(StudentTCdf(0.0, 3) == Approx(0.5));
  // t with 2 degrees of freedom has the closed-form CDF ½ + t / (2 sqrt(2 + t²)).
  for (double t : {-3.0, -0.4, 0.9, 5.0}) CHECK(StudentTCdf(t, 2) == Approx(0.5 + t / (2.0 * std::sqrt(2.0 + t * t))).epsilon(1e-12));
  const InformationCriteria ic = ComputeInformationCriteria(50.0, 20, 3, 0.0);
  const double log_likelihood = -10.0 * (std::log(2.0 * std::numbers::pi * 2.5) + 1.0);
  CHECK(ic.log_likelihood == Approx(log_likelihood));
  CHECK(ic.aic == Approx(8.0 - 2.0 * log_likelihood));
  CHECK(ic.bic == Approx(4.0 * std::log(20.0) - 2.0 * log_likelihood));
}

// The closed-form gradient of ForcesAndJacobian against central differences of Force (an
// independent check) above and below the kiss point, and where the exponent is capped.
TEST_CASE("exp-tanh form: the closed-form Jacobian equals central differences of the force") {
  const ExpTanhForm form(0.0, 8.0, true, 0.1);
  const double smooth[] = {300.0, 1.5, 0.8, 2.0};
  const double capped[] = {300.0, 5.0, 900.0, 0.5};  // a3 > 2g: (2g − a3) x > 80 for x < −0.09 mm
  for (const double* p : {smooth, capped})
    for (double travel : {0.0, 0.5, 1.4, 1.6, 3.0, 4.9, 7.0}) {
      double force = 0.0, gradient[4];
      form.ForcesAndJacobian(p, &travel, 1, &force, gradient);
      CHECK(force == Approx(form.Force(p, travel)).epsilon(1e-14).margin(1e-300));
      for (int k = 0; k < 4; ++k) {
        const double h = 1e-6 * std::max(1.0, std::fabs(p[k]));
        double plus[4] = {p[0], p[1], p[2], p[3]}, minus[4] = {p[0], p[1], p[2], p[3]};
        plus[k] += h, minus[k] -= h;
        const double difference = (form.Force(plus, travel) - form.Force(minus, travel)) / (2.0 * h);
        INFO("travel " << travel << " mm, parameter " << k << ", a3 " << p[2]);
        CHECK(gradient[k] == Approx(difference).epsilon(1e-5).margin(1e-6 * (1.0 + std::fabs(force))));
      }
    }
}

}  // namespace fit_nonlinear_test
