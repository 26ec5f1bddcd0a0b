// The uncertain-input sampler (uq/uncertain_inputs.hpp), built in code without a study file:
// samples drawn from a covariance reproduce it (within sampling error), the covariance
// factor of a semi-definite matrix, a fit's values mapped to the diaphragm fields,
// truncated-normal and uniform tolerances against their closed-form moments and quantiles,
// the Jet path against the double path, seeded determinism and Latin hypercube and Sobol
// strata. Reading the inputs from a study file: tests/studies/io/uncertain_inputs_reader_test.cpp.
#include <catch2/catch.hpp>

#include <ceres/jet.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "uq/uncertain_inputs.hpp"

namespace uq_uncertain_inputs_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

double NormalPdf(double z) { return std::exp(-0.5 * z * z) / std::sqrt(2.0 * std::numbers::pi); }
double NormalCdf(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

ParameterTolerance Tolerance(const std::string& name, ToleranceDistribution distribution, double width, bool relative = false,
                             bool truncate = false) {
  ParameterTolerance t;
  std::string why;
  INFO(name);
  REQUIRE(ResolveParameterTarget(name, t.target, &why));
  t.distribution = distribution;
  t.width = width * (relative ? 1.0 : t.target.shown_scale);
  t.relative = relative;
  t.truncate = truncate;
  return t;
}

// A polynomial fit of c1, c2, c3 [N/m^k] with a strongly correlated covariance.
FitUncertainty PolynomialFit() {
  FitUncertainty fit;
  fit.summary_path = "(in code)";
  fit.label = "poly";
  fit.form = "poly";
  fit.parameter_names = {"c1", "c2", "c3"};
  fit.units = {"N/m", "N/m^2", "N/m^3"};
  fit.columns = {"poly.c1_N_m", "poly.c2_N_m_2", "poly.c3_N_m_3"};
  fit.mean = Eigen::Vector3d(2.0e6, -4.0e8, 3.0e10);
  const Eigen::Vector3d sd(2.0e4, 8.0e6, 9.0e8);
  Eigen::Matrix3d correlation;
  correlation << 1.0, -0.95, 0.9, -0.95, 1.0, -0.98, 0.9, -0.98, 1.0;
  fit.covariance = sd.asDiagonal() * correlation * sd.asDiagonal();
  fit.factor = CovarianceFactor(fit.covariance, &fit.rank);
  return fit;
}

}  // namespace

TEST_CASE("uq: samples drawn from a fit's covariance reproduce its mean and covariance", "[uncertain]") {
  UncertainInputs inputs;
  inputs.fits.push_back(PolynomialFit());
  inputs.seed = 7;
  const FitUncertainty& fit = inputs.fits[0];
  REQUIRE(fit.rank == 3);
  CHECK(inputs.Dimension() == 3);
  CHECK(inputs.Columns() == fit.columns);
  const std::int64_t n = 20000;
  const UncertainSampler sampler(inputs, n);
  const ActuatorParams<double> nominal;
  Eigen::MatrixXd x(n, 3);
  for (std::int64_t id = 0; id < n; ++id) {
    const auto values = SampleValues(inputs, sampler.Point(id), nominal);
    for (int j = 0; j < 3; ++j) x(id, j) = values[static_cast<std::size_t>(j)];
  }
  const Eigen::RowVectorXd mean = x.colwise().mean();
  const Eigen::MatrixXd centred = x.rowwise() - mean;
  const Eigen::MatrixXd covariance = centred.transpose() * centred / double(n - 1);
  for (int i = 0; i < 3; ++i) {
    const double sd = std::sqrt(fit.covariance(i, i));
    CHECK(std::abs(mean(i) - fit.mean(i)) < 4.0 * sd / std::sqrt(double(n)));
    for (int j = 0; j < 3; ++j) {
      // Standard error of a sample covariance of normals: sqrt((Σii Σjj + Σij²) / n).
      const double se = std::sqrt((fit.covariance(i, i) * fit.covariance(j, j) + fit.covariance(i, j) * fit.covariance(i, j)) / double(n));
      CHECK(std::abs(covariance(i, j) - fit.covariance(i, j)) < 4.0 * se);
    }
  }
}

TEST_CASE("uq: the covariance factor handles semi-definite matrices and refuses indefinite ones", "[uncertain]") {
  Eigen::MatrixXd rank_one(3, 3);
  rank_one << 4, 2, -2, 2, 1, -1, -2, -1, 1;
  int rank = -1;
  const Eigen::MatrixXd a = CovarianceFactor(rank_one, &rank);
  CHECK(rank == 1);
  CHECK((a * a.transpose() - rank_one).cwiseAbs().maxCoeff() < 1e-12);
  Eigen::MatrixXd zero_variance(2, 2);
  zero_variance << 0, 0, 0, 2;
  const Eigen::MatrixXd b = CovarianceFactor(zero_variance, &rank);
  CHECK(rank == 1);
  CHECK((b * b.transpose() - zero_variance).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(CovarianceFactor(Eigen::MatrixXd::Zero(2, 2), &rank).isZero());
  CHECK(rank == 0);
  Eigen::MatrixXd indefinite(2, 2);
  indefinite << 1, 2, 2, 1;
  CHECK_THROWS_AS(CovarianceFactor(indefinite), std::invalid_argument);
  Eigen::MatrixXd asymmetric(2, 2);
  asymmetric << 1, 0.5, 0.4, 1;
  CHECK_THROWS_AS(CovarianceFactor(asymmetric), std::invalid_argument);
  // Correlations near -0.98 over scales 1e4 .. 1e9: the factor still reproduces Σ.
  const FitUncertainty fit = PolynomialFit();
  const Eigen::MatrixXd c = fit.factor * fit.factor.transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      CHECK(std::abs(c(i, j) - fit.covariance(i, j)) < 1e-9 * std::sqrt(fit.covariance(i, i) * fit.covariance(j, j)));
}

TEST_CASE("uq: a fit's values go to the diaphragm fields its form determines", "[uncertain]") {
  FitUncertainty poly = PolynomialFit();
  poly.parameter_names = {"c1", "c3", "c10"};
  const auto fields = poly.DiaphragmFields(Eigen::Vector3d(1.0, 3.0, 10.0));
  CHECK(fields == std::map<std::string, double>{{"piston_force_c1", 1.0}, {"piston_force_c3", 3.0}, {"piston_force_c10", 10.0}});
  FitUncertainty exp_tanh;
  exp_tanh.form = "exp-tanh";
  exp_tanh.parameter_names = {"a1", "a2", "a3", "gate_gain"};
  CHECK(exp_tanh.DiaphragmFields(Eigen::Vector4d(1.0, 2.0, 3.0, 4.0)) ==
        std::map<std::string, double>{{"normal_force_stiffness", 1.0}, {"kiss_point", 2.0}, {"normal_force_curvature", 3.0}, {"gate_gain", 4.0}});
  // Applied: the drawn coefficients replace the nominal ones, the other fields stay.
  UncertainInputs inputs;
  inputs.fits.push_back(PolynomialFit());
  const ActuatorParams<double> nominal;
  const ActuatorParams<double> p = ApplySampleValues(inputs, nominal, std::vector<double>{1.0, 2.0, 3.0});
  CHECK(p.diaphragm.piston_force_coefficients[1] == 1.0);
  CHECK(p.diaphragm.piston_force_coefficients[2] == 2.0);
  CHECK(p.diaphragm.piston_force_coefficients[3] == 3.0);
  CHECK(p.diaphragm.piston_force_coefficients[0] == nominal.diaphragm.piston_force_coefficients[0]);
  CHECK(p.spring.preload == nominal.spring.preload);
}

TEST_CASE("uq: tolerance draws are the standard normal and uniform quantiles, truncation by the inverse CDF", "[uncertain]") {
  const ParameterTolerance normal = Tolerance("spring.preload", ToleranceDistribution::normal, 40.0);
  CHECK(ToleranceDraw(normal, NormalCdf(1.0), 800.0) == Approx(1.0).epsilon(1e-12));
  CHECK(ToleranceDraw(normal, 0.5, 800.0) == Approx(0.0).margin(1e-15));
  const ParameterTolerance uniform = Tolerance("spring.preload", ToleranceDistribution::uniform, 40.0);
  CHECK(ToleranceDraw(uniform, 0.75, 800.0) == Approx(0.5).epsilon(1e-15));
  // Truncated to spring.preload's range [0, 1e5] N at x0 = 20 N, width 40 N: the uniform
  // draw s lies in [max(-1, (0 - 20)/40), 1] = [-0.5, 1]; its median is 0.25.
  const ParameterTolerance clipped = Tolerance("spring.preload", ToleranceDistribution::uniform, 40.0, false, true);
  CHECK(ToleranceDraw(clipped, 0.0, 20.0) == Approx(-0.5));
  CHECK(ToleranceDraw(clipped, 0.5, 20.0) == Approx(0.25));
  // Truncated normal: the median of N(0, 1) restricted to [-0.5, inf) is Φ⁻¹((Φ(-0.5) + 1) / 2).
  const ParameterTolerance truncated = Tolerance("spring.preload", ToleranceDistribution::normal, 40.0, false, true);
  const double median = ToleranceDraw(truncated, 0.5, 20.0);
  CHECK(NormalCdf(median) == Approx((NormalCdf(-0.5) + 1.0) / 2.0).epsilon(1e-12));
}

TEST_CASE("uq: truncated normal and uniform tolerances have their closed-form moments", "[uncertain]") {
  // Nominal screw.kinetic_friction = 0.09, sd = 0.1, truncated to [0, 1]: mean
  // μ + σ (φ(α) − φ(β)) / (Φ(β) − Φ(α)), α = −0.9, β = 9.1.
  UncertainInputs inputs;
  inputs.tolerances = {Tolerance("screw.kinetic_friction", ToleranceDistribution::normal, 0.1, false, true),
                       Tolerance("lever.piston_arm_mm", ToleranceDistribution::uniform, 2.0),
                       Tolerance("spring.stiffness", ToleranceDistribution::normal, 0.05, true)};
  inputs.sampling = UncertainSampling::latin_hypercube;
  CHECK(inputs.tolerances[1].width == Approx(2e-3));
  CHECK(inputs.Columns() == std::vector<std::string>{"screw.kinetic_friction_1", "lever.piston_arm_m", "spring.stiffness_N_m"});
  const std::int64_t n = 8000;
  const UncertainSampler sampler(inputs, n);
  ActuatorParams<double> nominal;
  nominal.screw.static_friction = 1.0;  // so that every drawn mu_Bk is valid
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0}, lowest = 1.0, highest_arm = 0.0, lowest_arm = 1.0;
  for (std::int64_t id = 0; id < n; ++id) {
    const auto v = SampleValues(inputs, sampler.Point(id), nominal);
    for (int k = 0; k < 3; ++k) sum[k] += v[static_cast<std::size_t>(k)], sum2[k] += v[static_cast<std::size_t>(k)] * v[static_cast<std::size_t>(k)];
    lowest = std::min(lowest, v[0]);
    highest_arm = std::max(highest_arm, v[1]);
    lowest_arm = std::min(lowest_arm, v[1]);
  }
  const double alpha = (0.0 - 0.09) / 0.1, beta = (1.0 - 0.09) / 0.1;
  const double truncated_mean = 0.09 + 0.1 * (NormalPdf(alpha) - NormalPdf(beta)) / (NormalCdf(beta) - NormalCdf(alpha));
  CHECK(lowest >= 0.0);
  CHECK(sum[0] / n == Approx(truncated_mean).margin(4.0 * 0.1 / std::sqrt(double(n))));
  CHECK(truncated_mean > 0.09 + 0.02);  // the truncation matters: the test can fail
  const double arm = nominal.lever.piston_arm;
  CHECK(lowest_arm >= arm - 2e-3);
  CHECK(highest_arm <= arm + 2e-3);
  CHECK(sum[1] / n == Approx(arm).margin(4.0 * 2e-3 / std::sqrt(3.0 * n)));
  const double variance_arm = sum2[1] / n - (sum[1] / n) * (sum[1] / n);
  CHECK(variance_arm == Approx(4e-6 / 3.0).epsilon(0.03));  // (2w)²/12
  const double ks = nominal.spring.stiffness;
  const double sd_ks = std::sqrt(sum2[2] / n - (sum[2] / n) * (sum[2] / n));
  CHECK(sd_ks == Approx(0.05 * ks).epsilon(0.03));
}

TEST_CASE("uq: the unit point applied with Jets equals the double path and carries the nominal's derivative", "[uncertain]") {
  UncertainInputs inputs;
  inputs.fits.push_back(PolynomialFit());
  inputs.tolerances = {Tolerance("spring.preload", ToleranceDistribution::normal, 0.02, true),
                       Tolerance("lever.slider_arm", ToleranceDistribution::uniform, 0.001),
                       Tolerance("diaphragm.piston_force_scale", ToleranceDistribution::normal, 0.03)};
  const UncertainSampler sampler(inputs, 4);
  const ActuatorParams<double> nominal;
  for (std::int64_t id = 0; id < 4; ++id) {
    const auto u = sampler.Point(id);
    const auto values = SampleValues(inputs, u, nominal);
    REQUIRE(values.size() == 6);
    const ActuatorParams<double> a = ApplySampleValues(inputs, nominal, values);
    const ActuatorParams<double> b = ApplyUnitPoint(inputs, nominal, std::span<const double>(u));
    const auto pa = PackValues(a), pb = PackValues(b);
    for (std::size_t k = 0; k < pa.size(); ++k) CHECK(pa[k] == Approx(pb[k]).epsilon(1e-13).margin(1e-300));
    // The scale multiplies the drawn c1: c1 = drawn c1 × (1 + 0.03 s).
    CHECK(a.diaphragm.piston_force_coefficients[1] == Approx(values[0] * values[5]).epsilon(1e-14));
    using Jet = ceres::Jet<double, 2>;
    ActuatorParams<Jet> jets = CastParams<Jet>(nominal);
    jets.spring.preload.v[0] = 1.0;
    jets.lever.slider_arm.v[1] = 1.0;
    const ActuatorParams<Jet> drawn = ApplyUnitPoint(inputs, jets, std::span<const double>(u));
    CHECK(drawn.spring.preload.v[0] == Approx(values[3] / nominal.spring.preload).epsilon(1e-13));  // d(x0 (1 + f s))/dx0
    CHECK(drawn.lever.slider_arm.v[1] == 1.0);
  }
}

TEST_CASE("uq: uncertain samples are seeded - same seed same points in any order, and LHS and Sobol strata", "[uncertain]") {
  for (const auto sampling : {UncertainSampling::plain, UncertainSampling::latin_hypercube, UncertainSampling::sobol}) {
    INFO(UncertainSamplingName(sampling));
    UncertainInputs one;
    one.tolerances = {Tolerance("spring.preload", ToleranceDistribution::normal, 10.0),
                      Tolerance("spring.stiffness", ToleranceDistribution::normal, 100.0)};
    one.sampling = sampling;
    one.seed = 3;
    UncertainInputs other = one;
    other.seed = 4;
    const auto forward = UnitPoints(one, 64);
    const UncertainSampler sampler(one, 64);
    for (std::int64_t id = 63; id >= 0; --id) CHECK(sampler.Point(id) == forward[static_cast<std::size_t>(id)]);
    CHECK(UnitPoints(other, 64) != forward);
    CHECK_THROWS_AS(sampler.Point(64), std::out_of_range);
    // A Latin hypercube of 64 points, and 64 = 2^6 Sobol points from x_0 (docs/doe.md): one
    // point in each of the 64 strata of every dimension.
    if (sampling != UncertainSampling::plain)
      for (std::size_t f = 0; f < 2; ++f) {
        std::vector<int> strata(64, 0);
        for (const auto& p : forward) ++strata[static_cast<std::size_t>(p[f] * 64)];
        for (int count : strata) CHECK(count == 1);
      }
  }
  CHECK(std::string(UncertainSamplingName(UncertainSampling::latin_hypercube)) == "latin-hypercube");
}

}  // namespace uq_uncertain_inputs_test
