// Robust sizing (optimize/robust_sizing.hpp): a one-variable problem whose robust optimum
// has a closed form (the aid at the target is linear in the preload, the noise on the
// preload is additive or relative), exact Jet gradients of the SAA objective and
// constraints against central differences on Problem 1 with sampled diaphragms and
// tolerances, determinism, the failure-probability estimator and its Clopper-Pearson
// interval, and bad specs.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "optimize/gradient_check.hpp"
#include "optimize/robust_sizing.hpp"
#include "optimize/robust_target.hpp"
#include "optimize/solver.hpp"
#include "tests/support/solver_checks.hpp"

namespace optimize_robust_sizing_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

/// n standard normal numbers from a fixed seed (the test's own sample set).
std::vector<double> Normals(int n, unsigned seed) {
  std::mt19937_64 engine(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<double> z(static_cast<std::size_t>(n));
  for (double& v : z) v = normal(engine);
  return z;
}

double Mean(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / double(v.size());
}

double SampleSd(const std::vector<double>& v) {
  const double mean = Mean(v);
  double sum = 0.0;
  for (double x : v) sum += (x - mean) * (x - mean);
  return std::sqrt(sum / double(v.size() - 1));
}

/// Largest aid at the target, one variable (Fp), the fail-safe margin at the target ≥ M.
QuasiStaticDesignSpec LargestAidSpec(double margin) {
  QuasiStaticDesignSpec spec;
  spec.variables = {{"spring.preload", 100.0, 20000.0}};
  spec.objective.measure = ObjectiveMeasure::at_target;
  spec.objective.quantity = "aiding_force_N";
  spec.objective.sense = ObjectiveSense::maximize;
  spec.constraints = {{"fail_safe_at_target", "fail_safe_margin_N", ConstraintLocation::at_target,
                       ConstraintSense::at_least, margin}};
  return spec;
}

/// Fseq(θ*) = k (Fp − C) at the target travel (35): k and C by hand.
struct LinearAid {
  double k, c, fc;
};
LinearAid AidAtTarget(const ActuatorParams<double>& p) {
  const double lp = PistonTravelForNormalForce(p.diaphragm, 3000.0);
  const double theta = std::atan(lp / p.lever.piston_arm);
  const double r0 = p.lever.spring_attachment_arm / p.lever.spring_pivot_distance;
  const double s = std::sqrt(1 + r0 * r0 - 2 * r0 * std::cos(theta));
  return {r0 * std::sin(theta) / s * p.lever.spring_pivot_distance / p.lever.piston_arm,
          p.spring.stiffness * p.lever.spring_pivot_distance * (r0 - 1 + s), PistonForce(p.diaphragm, lp)};
}

/// Problem 1 of the shipped study (optimize_sizing.toml, downward diaphragm), by hand.
QuasiStaticDesignSpec ProblemOne() {
  QuasiStaticDesignSpec spec;
  spec.variables = {{"spring.preload", 500.0, 8000.0},        {"spring.stiffness", 1e4, 3e5},
                    {"lever.spring_attachment_arm", 0.01, 0.06}, {"lever.piston_arm", 0.03, 0.1},
                    {"lever.spring_pivot_distance", 0.04, 0.12}, {"lever.slider_arm", 0.1, 0.18}};
  spec.constraints = {
      {"spring_compressed", "spring_force_N", ConstraintLocation::over_travel, ConstraintSense::at_least, 100.0},
      {"fail_safe", "fail_safe_margin_N", ConstraintLocation::over_travel, ConstraintSense::at_least, 50.0, 0.0, 1.6e-3},
      {"current_limit", "motor_current_engaging_A", ConstraintLocation::over_travel, ConstraintSense::at_most, 8.0},
      {"stroke", "motor_angle_rad", ConstraintLocation::at_target, ConstraintSense::at_most, 40.0},
      {"spring_open_length", "spring.open_length_m", ConstraintLocation::design, ConstraintSense::at_least, 0.03},
      {"preload_deflection", "spring.preload_deflection_m", ConstraintLocation::design, ConstraintSense::at_most, 0.06}};
  spec.travel_points = 21;
  return spec;
}

/// Samples of the downward diaphragm: the piston-force curve scaled by 1 ± 3 % (sd), Fp ± 60 N
/// (sd, additive), Ks ± 5 % (sd, relative), l1 ± 0.2 mm (sd, additive).
std::vector<ActuatorParams<double>> ScatteredSamples(const ActuatorParams<double>& base, int n, unsigned seed) {
  const auto z = Normals(4 * n, seed);
  std::vector<ActuatorParams<double>> samples;
  for (int s = 0; s < n; ++s) {
    ActuatorParams<double> p = base;
    for (auto& c : p.diaphragm.piston_force_coefficients) c *= 1.0 + 0.03 * z[4 * s];
    p.spring.preload += 60.0 * z[4 * s + 1];
    p.spring.stiffness *= 1.0 + 0.05 * z[4 * s + 2];
    p.lever.piston_arm += 0.2e-3 * z[4 * s + 3];
    samples.push_back(p);
  }
  return samples;
}

std::vector<SampleDeviation> ProblemOneDeviation() {
  return {SampleDeviation::additive, SampleDeviation::relative, SampleDeviation::additive,
          SampleDeviation::additive, SampleDeviation::additive, SampleDeviation::additive};
}

ActuatorParams<double> DownwardBase() {
  ActuatorParams<double> base;
  base.diaphragm = NamedDiaphragm<double>("downward");
  return base;
}

/// Robust Problem 1 over n scattered samples of `seed`.
RobustSizingSpec RobustProblemOne(const ActuatorParams<double>& base, int n, unsigned seed) {
  RobustSizingSpec spec;
  spec.design = ProblemOne();
  spec.samples = ScatteredSamples(base, n, seed);
  spec.deviation = ProblemOneDeviation();
  return spec;
}

}  // namespace

TEST_CASE("robust largest aid: mean - k sd of a constraint linear in a noisy preload has a closed-form optimum", "[optimize][robust]") {
  // g_s = Fc − k (x + δ_s − C) (additive) or Fc − k (x (1 + r_s) − C) (relative): the robust
  // limit ḡ − κ s_g ≥ M gives x* = (Fc − M)/k + C − δ̄ − κ s_δ, or ((Fc − M)/k + C) / (1 + r̄ + κ s_r);
  // the objective mean − κ_f sd of Fseq = k (x + δ_s − C) is then Fc − M − (κ + κ_f) k s_δ.
  const ActuatorParams<double> base;
  const LinearAid aid = AidAtTarget(base);
  const double margin = 200.0, kappa = 2.0, kappa_f = 0.5;
  const auto z = Normals(64, 7);
  for (const auto deviation : {SampleDeviation::additive, SampleDeviation::relative}) {
    CAPTURE(static_cast<int>(deviation));
    RobustSizingSpec spec;
    spec.design = LargestAidSpec(margin);
    spec.deviation = {deviation};
    spec.constraint_k_sd = kappa;
    spec.objective_k_sd = kappa_f;
    std::vector<double> offsets;
    for (double v : z) {
      ActuatorParams<double> p = base;
      const double offset = deviation == SampleDeviation::additive ? 80.0 * v : 0.02 * v;
      p.spring.preload = deviation == SampleDeviation::additive ? base.spring.preload + offset : base.spring.preload * (1 + offset);
      offsets.push_back(offset);
      spec.samples.push_back(p);
    }
    const double mean = Mean(offsets), sd = SampleSd(offsets);
    const double nominal = (aid.fc - margin) / aid.k + aid.c;
    const double expected = deviation == SampleDeviation::additive ? nominal - mean - kappa * sd : nominal / (1 + mean + kappa * sd);
    const double spread = deviation == SampleDeviation::additive ? aid.k * sd : aid.k * expected * sd;
    const double expected_objective = aid.fc - margin - kappa * spread - kappa_f * spread;
    const RobustSizingProblem problem(base, spec);
    for (const std::string algorithm : {"ipopt", "slsqp"}) {
      CAPTURE(algorithm);
      SolverOptions options;
      options.algorithm = algorithm;
      const OptimizationResult r = Solve(problem, options);
      testing::CheckOptimumWithFirstConstraintActive(r, expected, expected_objective);
    }
    // The nominal optimum lies beyond the robust one by κ s (additive): the price of robustness.
    CHECK(nominal - expected > 1.5 * 80.0);
  }
}

TEST_CASE("robust sizing: the fresh-sample failure count of the closed-form problem", "[optimize][robust]") {
  const ActuatorParams<double> base;
  const LinearAid aid = AidAtTarget(base);
  const double margin = 200.0;
  const auto z = Normals(500, 11);
  std::vector<ActuatorParams<double>> fresh;
  for (double v : z) {
    ActuatorParams<double> p = base;
    p.spring.preload += 80.0 * v;
    fresh.push_back(p);
  }
  const QuasiStaticDesignSpec spec = LargestAidSpec(margin);
  const double x = (aid.fc - margin) / aid.k + aid.c - 1.0 * 80.0;  // one σ inside the limit
  const std::vector<SampleDeviation> deviation = {SampleDeviation::additive};
  const UncertaintyAssessment a = AssessUnderUncertainty(base, spec, deviation, std::vector<double>{x}, fresh);
  int expected = 0;
  for (double v : z) expected += aid.fc - aid.k * (x + 80.0 * v - aid.c) < margin ? 1 : 0;
  REQUIRE(a.by_constraint.size() == 1);
  CHECK(a.by_constraint[0].failures == expected);
  CHECK(a.any.failures == expected);
  CHECK(a.by_constraint[0].samples == 500);
  // About P(z > 1) = 15.9 % of 500.
  CHECK(a.by_constraint[0].probability == Approx(0.1587).margin(0.05));
  CHECK(a.by_constraint[0].lower95 < a.by_constraint[0].probability);
  CHECK(a.by_constraint[0].upper95 > a.by_constraint[0].probability);
  // The objective column is the aid at the target: k (x + δ_s − C).
  CHECK(a.peak[3] == Approx(aid.k * (x + 80.0 * z[3] - aid.c)).epsilon(1e-9));
}

TEST_CASE("Clopper-Pearson interval of a failure probability", "[optimize][robust]") {
  // 0 of n: [0, 1 − 0.025^(1/n)]; n of n: [0.025^(1/n), 1].
  const FailureEstimate none = EstimateFailure("x", 0, 100);
  CHECK(none.probability == 0.0);
  CHECK(none.lower95 == 0.0);
  CHECK(none.upper95 == Approx(1.0 - std::pow(0.025, 0.01)).epsilon(1e-9));
  const FailureEstimate all = EstimateFailure("x", 50, 50);
  CHECK(all.lower95 == Approx(std::pow(0.025, 1.0 / 50.0)).epsilon(1e-9));
  CHECK(all.upper95 == 1.0);
  // 10 of 100: the exact interval [0.0490, 0.1762] (tables of the binomial).
  const FailureEstimate ten = EstimateFailure("x", 10, 100);
  CHECK(ten.lower95 == Approx(0.0490).margin(5e-4));
  CHECK(ten.upper95 == Approx(0.1762).margin(5e-4));
  CHECK_THROWS_AS(EstimateFailure("x", 3, 2), std::invalid_argument);
  // One-sided bounds: 0 of n at c is 1 − (1 − c)^(1/n); 12 of 1000 at 0.95 is the Beta(13, 988)
  // 0.95 quantile, 0.0193702 (scipy.stats.beta.ppf(0.95, 13, 988)); at c = 0.975 the bound is
  // the two-sided 95 % interval's upper end.
  CHECK(EstimateFailure("x", 0, 1000, 0.95).upper_bound == Approx(1.0 - std::pow(0.05, 1e-3)).epsilon(1e-9));
  CHECK(EstimateFailure("x", 12, 1000, 0.95).upper_bound == Approx(0.019370199285059248).epsilon(1e-9));
  CHECK(EstimateFailure("x", 10, 100, 0.975).upper_bound == Approx(ten.upper95).epsilon(1e-12));
  CHECK(EstimateFailure("x", 7, 7, 0.95).upper_bound == 1.0);
  CHECK_THROWS_AS(EstimateFailure("x", 1, 2, 1.0), std::invalid_argument);
}

TEST_CASE("failure target thresholds: the certificate's and the calibration's counts from the binomial", "[optimize][robust][target]") {
  // Expected values from scipy (beta.ppf for the bounds, brentq on binom.cdf for p_aim):
  // k_max = the most k with beta.ppf(c, k + 1, M − k) ≤ α; binom.cdf(k_max, M, p_aim) = c;
  // k_aim = the most k with beta.ppf(c, k + 1, C − k) ≤ p_aim.
  struct Row {
    int calibration, certification;
    double alpha, confidence;
    int k_max;
    double p_aim;
    int k_aim;
  };
  for (const Row& row : {Row{1000, 1000, 0.05, 0.95, 38, 0.02945585195742848, 20},
                         Row{20000, 20000, 0.01, 0.95, 176, 0.0077889477330418564, 135},
                         Row{4000, 4000, 0.01, 0.95, 29, 0.005403505485559322, 13}}) {
    CAPTURE(row.certification, row.alpha);
    FailureTarget target;
    target.failure_probability = row.alpha;
    target.confidence = row.confidence;
    const TargetThresholds t = ThresholdsOf(target, row.calibration, row.certification);
    CHECK(t.most_certified_failures == row.k_max);
    CHECK(t.aimed_probability == Approx(row.p_aim).epsilon(1e-8));
    CHECK(t.most_calibration_failures == row.k_aim);
  }
  // 2000 certification samples at c = 0.99 show 1 % with up to 9 failures (p_aim 0.00206762),
  // but 2000 calibration samples cannot show 0.2 % at 0.99 (that needs 2225: ln 0.01 / ln(1 − p_aim) = 2224.98).
  FailureTarget strict;
  strict.confidence = 0.99;
  const TargetThresholds t = ThresholdsOf(strict, 2000, 2000);
  CHECK(t.most_certified_failures == 9);
  CHECK(t.aimed_probability == Approx(0.002067619009298965).epsilon(1e-8));
  CHECK(t.most_calibration_failures == -1);
  CHECK(LeastSamplesToShow(t.aimed_probability, 0.99) == 2225);
  // 0 failures of n show 1 % at 95 % from n = 299 on (ln 0.05 / ln 0.99 = 298.07), 5 % at 99 % from 90.
  CHECK(LeastSamplesToShow(0.01, 0.95) == 299);
  CHECK(LeastSamplesToShow(0.05, 0.99) == 90);
  strict.confidence = 0.95;
  CHECK(ThresholdsOf(strict, 1000, 298).most_certified_failures == -1);
  CHECK(ThresholdsOf(strict, 1000, 299).most_certified_failures == 0);
}

namespace {

// A skewed margin: the preload scatters by δ = a (e^{σ Z} − e^{σ²/2}), Z standard normal (a
// shifted lognormal of mean 0 and a long upper tail). The fail-safe margin at the target is
// Fc − k (x + δ − C) (eq. 35), so the limit fails exactly when δ > t = x_nominal − x, and
//   P(fail | x) = 1 − Φ(ln(t / a + e^{σ²/2}) / σ)         (closed form)
// mean − κ sd with κ = Φ⁻¹(1 − α) puts t at κ sd(δ) = κ a √((e^{σ²} − 1) e^{σ²}): for σ = 0.5 and
// α = 5 % that is P = 6.57 % (scipy: 1 − norm.cdf(log(1.6449·0.60395 + 1.13315) / 0.5)).
constexpr double kSkewScale = 100.0, kSkewSigma = 0.5;

std::vector<ActuatorParams<double>> SkewedSamples(const ActuatorParams<double>& base, int n, unsigned seed) {
  std::vector<ActuatorParams<double>> samples;
  for (double z : Normals(n, seed)) {
    ActuatorParams<double> p = base;
    p.spring.preload += kSkewScale * (std::exp(kSkewSigma * z) - std::exp(0.5 * kSkewSigma * kSkewSigma));
    samples.push_back(p);
  }
  return samples;
}

double SkewedFailureProbability(double nominal, double x) {
  const double argument = (nominal - x) / kSkewScale + std::exp(0.5 * kSkewSigma * kSkewSigma);
  return argument <= 0.0 ? 1.0 : 0.5 * std::erfc(std::log(argument) / kSkewSigma / std::sqrt(2.0));
}

std::vector<OptimizationResult> SolveByIpopt(const RobustSizingProblem& problem) {
  SolverOptions options;
  options.algorithm = "ipopt";
  return {Solve(problem, options)};
}

}  // namespace

TEST_CASE("failure target: a skewed limit that mean - k sd misses, corrected and certified (closed form)", "[optimize][robust][target]") {
  const ActuatorParams<double> base;
  const LinearAid aid = AidAtTarget(base);
  const double margin = 200.0, alpha = 0.05;
  const double nominal = (aid.fc - margin) / aid.k + aid.c;
  RobustSizingSpec spec;
  spec.design = LargestAidSpec(margin);
  spec.deviation = {SampleDeviation::additive};
  spec.samples = SkewedSamples(base, 200, 21);
  spec.constraint_k_sd = 1.6448536269514722;  // Φ⁻¹(0.95)
  FailureTarget target;
  target.failure_probability = alpha;
  target.confidence = 0.95;
  // The uncorrected rule misses α: about the population's 6.57 % (its sd from 200 samples).
  const OptimizationResult uncorrected = SolveByIpopt(RobustSizingProblem(base, spec)).front();
  REQUIRE(uncorrected.feasible);
  CHECK(SkewedFailureProbability(nominal, uncorrected.x[0]) > 0.055);
  // Three independent sets: SAA (seed 21), calibration (22), certification (23).
  const auto calibration = SkewedSamples(base, 1000, 22);
  const TargetCalibration c = CalibrateToTarget(base, spec, target, calibration, 1000, SolveByIpopt);
  REQUIRE(c.met);
  CHECK(c.reason.empty());
  CHECK(c.thresholds.most_calibration_failures == 20);
  REQUIRE(c.steps.size() >= 2);
  CHECK(c.steps.front().limits[0].kappa == spec.constraint_k_sd);
  CHECK(c.steps.front().limits[0].failures > 20);  // the uncorrected design fails the calibration too
  CHECK_FALSE(c.steps.front().met);
  const double x = c.results.front().x[0];
  const double corrected = c.kappa_by_name.at("fail_safe_at_target");
  CHECK(corrected > spec.constraint_k_sd);
  // The calibrated design's true failure probability (closed form) is within α, and near the
  // 20 of 1000 the calibration aims at (not far more conservative).
  const double p = SkewedFailureProbability(nominal, x);
  CHECK(p <= alpha);
  CHECK(p > 0.012);
  CHECK(p < 0.03);
  // Its limit is tight: the 21st worst calibration margin sits on the bound within the tolerance.
  const LimitCalibration& chosen = c.steps[static_cast<std::size_t>(c.chosen)].limits[0];
  CHECK(chosen.binding);
  CHECK(chosen.shortfall <= 0.0);
  CHECK(chosen.shortfall >= -target.tolerance_sd * chosen.spread);
  CHECK(chosen.failures <= 20);
  // Certified on 1000 fresh draws (seed 23): failures counted by hand from the closed form of
  // the margin, and the bound within α.
  const auto fresh = SkewedSamples(base, 1000, 23);
  const std::vector<SampleDeviation> deviation = {SampleDeviation::additive};
  const UncertaintyAssessment a = AssessUnderUncertainty(base, spec.design, deviation, std::vector<double>{x}, fresh);
  const TargetCertificate certificate = Certify(a, {"fail_safe_at_target"}, target);
  int failures = 0;
  for (const auto& sample : fresh) failures += sample.spring.preload - base.spring.preload > nominal - x ? 1 : 0;
  REQUIRE(certificate.limits.size() == 1);
  CHECK(certificate.limits[0].estimate.failures == failures);
  CHECK(certificate.limits[0].estimate.upper_bound == Approx(EstimateFailure("", failures, 1000, 0.95).upper_bound));
  CHECK(certificate.limits[0].met);
  CHECK(certificate.met);
  // The uncorrected design on the same fresh draws: more failures than the certificate allows.
  const UncertaintyAssessment before = AssessUnderUncertainty(base, spec.design, deviation, uncorrected.x, fresh);
  CHECK_FALSE(Certify(before, {"fail_safe_at_target"}, target).met);
}

TEST_CASE("failure target: not met when the design space cannot hold the corrected limit", "[optimize][robust][target]") {
  // The preload's lower bound lies between the uncorrected robust optimum and the design the
  // skewed tail needs (closed form: t = a (e^{σ z} − e^{σ²/2}), z = Φ⁻¹(1 − p)), so the
  // uncorrected problem is feasible and the corrected one is not.
  const ActuatorParams<double> base;
  const LinearAid aid = AidAtTarget(base);
  const double margin = 200.0;
  const double nominal = (aid.fc - margin) / aid.k + aid.c;
  RobustSizingSpec spec;
  spec.design = LargestAidSpec(margin);
  spec.deviation = {SampleDeviation::additive};
  spec.samples = SkewedSamples(base, 200, 21);
  spec.constraint_k_sd = 1.6448536269514722;
  const double uncorrected = SolveByIpopt(RobustSizingProblem(base, spec)).front().x[0];
  const double needed = nominal - kSkewScale * (std::exp(kSkewSigma * 2.0537489) - std::exp(0.5 * kSkewSigma * kSkewSigma));  // z = Φ⁻¹(0.98)
  REQUIRE(needed < uncorrected - 10.0);
  spec.design.variables[0].lower = 0.5 * (needed + uncorrected);
  FailureTarget target;
  target.failure_probability = 0.05;
  const TargetCalibration c = CalibrateToTarget(base, spec, target, SkewedSamples(base, 1000, 22), 1000, SolveByIpopt);
  CHECK_FALSE(c.met);
  CHECK(c.chosen == -1);
  CHECK_FALSE(c.reason.empty());
  CHECK_FALSE(c.steps.back().met);
  // Too few samples to show the target at all: refused before any solve.
  CHECK_THROWS_WITH(CalibrateToTarget(base, spec, target, SkewedSamples(base, 1000, 22), 50, SolveByIpopt),
                    Catch::Contains("at least 59 are needed"));
}

TEST_CASE("robust Problem 1: exact Jet gradients of the SAA objective and constraints against central differences", "[optimize][robust][gradient]") {
  const ActuatorParams<double> base = DownwardBase();
  RobustSizingSpec spec = RobustProblemOne(base, 12, 3);
  spec.constraint_k_sd = 2.0;
  spec.objective_k_sd = 1.0;
  const RobustSizingProblem problem(base, spec);
  std::vector<double> x;
  for (const auto& v : problem.Variables()) x.push_back(v.initial);
  problem.CompleteStart(x);
  const GradientCheckReport at_start = CheckGradients(problem, x);
  CHECK(at_start.passed);
  CHECK(at_start.max_error < 1e-6);
  CHECK(at_start.derivatives_checked == static_cast<int>(problem.NumVariables() * (problem.NumConstraints() + 1)));
  for (std::size_t j = 0; j + 1 < x.size(); ++j) {
    const auto& v = problem.Variables()[j];
    x[j] = v.lower + (0.3 + 0.05 * double(j)) * (v.upper - v.lower);
  }
  problem.CompleteStart(x);
  CHECK(CheckGradients(problem, x).max_error < 1e-6);
  // At κ = 0 and one sample repeated, the robust rows are the nominal ones.
  RobustSizingSpec same = spec;
  same.samples = {base, base};
  same.constraint_k_sd = 0.0;
  same.objective_k_sd = 0.0;
  const RobustSizingProblem repeated(base, same);
  std::vector<double> g1(repeated.NumConstraints()), g0(repeated.NumConstraints());
  double f1 = 0.0, f0 = 0.0;
  REQUIRE(repeated.Evaluate(x, f1, g1, {}, {}));
  REQUIRE(repeated.nominal().Evaluate(x, f0, g0, {}, {}));
  CHECK(f1 == f0);
  for (std::size_t i = 0; i < g0.size(); ++i) CHECK(g1[i] == Approx(g0[i]).epsilon(1e-14).margin(1e-14));
}

TEST_CASE("robust Problem 1 is deterministic and takes each constraint's own k_sd", "[optimize][robust]") {
  const ActuatorParams<double> base = DownwardBase();
  RobustSizingSpec spec = RobustProblemOne(base, 8, 5);
  spec.constraint_k_sd_by_name = {{"spring_open_length", 0.0}};
  const RobustSizingProblem a(base, spec), b(base, spec);
  std::vector<double> x;
  for (const auto& v : a.Variables()) x.push_back(v.initial);
  a.CompleteStart(x);
  std::vector<double> ga(a.NumConstraints()), gb(a.NumConstraints()), ja(a.NumConstraints() * x.size()),
      jb(a.NumConstraints() * x.size()), fa_grad(x.size()), fb_grad(x.size());
  double fa = 0.0, fb = 0.0;
  REQUIRE(a.Evaluate(x, fa, ga, fa_grad, ja));
  REQUIRE(b.Evaluate(x, fb, gb, fb_grad, jb));
  CHECK(fa == fb);
  CHECK(ga == gb);
  CHECK(ja == jb);
  // A nominal constraint's rows are the nominal problem's.
  RobustSizingSpec with_nominal = spec;
  with_nominal.nominal_constraints = {"preload_deflection"};
  const RobustSizingProblem held(base, with_nominal);
  std::vector<double> gc(held.NumConstraints()), g0(held.NumConstraints());
  double fc = 0.0, f0 = 0.0;
  REQUIRE(held.Evaluate(x, fc, gc, {}, {}));
  REQUIRE(held.nominal().Evaluate(x, f0, g0, {}, {}));
  for (std::size_t i = 0; i < gc.size(); ++i) {
    if (held.Constraints()[i].group == "preload_deflection") CHECK(gc[i] == g0[i]);
    if (held.Constraints()[i].group == "fail_safe") CHECK(gc[i] == Approx(ga[i]).epsilon(1e-12));
  }
  CHECK(CheckGradients(held, x).max_error < 1e-6);
  // Row κ: the override for spring_open_length, 2 elsewhere.
  for (std::size_t i = 0; i < a.NumConstraints(); ++i) {
    const auto& c = a.Constraints()[i];
    if (c.group == "spring_open_length") CHECK(a.RowKappa(i) == 0.0);
    if (c.group == "fail_safe") CHECK(a.RowKappa(i) == 2.0);
  }
}

TEST_CASE("robust sizing refuses bad specs", "[optimize][robust]") {
  const ActuatorParams<double> base;
  RobustSizingSpec spec;
  spec.design = LargestAidSpec(200.0);
  spec.samples = {base};
  CHECK_THROWS_WITH(RobustSizingProblem(base, spec), Catch::Contains("at least 2"));
  spec.samples = {base, base};
  spec.constraint_k_sd = -1.0;
  CHECK_THROWS_WITH(RobustSizingProblem(base, spec), Catch::Contains("k_sd"));
  spec.constraint_k_sd = 1.0;
  spec.constraint_k_sd_by_name = {{"no_such", 1.0}};
  CHECK_THROWS_WITH(RobustSizingProblem(base, spec), Catch::Contains("no_such"));
  spec.constraint_k_sd_by_name.clear();
  spec.deviation = {SampleDeviation::additive, SampleDeviation::additive};
  CHECK_THROWS_WITH(RobustSizingProblem(base, spec), Catch::Contains("one per design variable"));
}

}  // namespace optimize_robust_sizing_test
