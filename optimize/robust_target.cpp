#include "optimize/robust_target.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace clutchopt::optimize {
namespace {

/// The most failures k of `samples` whose one-sided upper bound at `confidence` is ≤ p;
/// −1 when even 0 is not. The bound grows with k, so bisection finds the last k.
int MostFailuresShowing(double probability, int samples, double confidence) {
  const auto bound = [&](int k) { return EstimateFailure("", k, samples, confidence).upper_bound; };
  if (bound(0) > probability) return -1;
  int good = 0, bad = samples;  // bound(samples) = 1 > p for every p < 1
  while (bad - good > 1) {
    const int middle = good + (bad - good) / 2;
    (bound(middle) <= probability ? good : bad) = middle;
  }
  return good;
}

double SampleSd(const std::vector<double>& values) {
  if (values.size() < 2) return 0.0;
  double mean = 0.0;
  for (double v : values) mean += v;
  mean /= double(values.size());
  double squares = 0.0;
  for (double v : values) squares += (v - mean) * (v - mean);
  return std::sqrt(squares / double(values.size() - 1));
}

std::string Number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.4g", value);
  return buffer;
}

}  // namespace

std::int64_t LeastSamplesToShow(double probability, double confidence) {
  if (!(probability > 0.0 && probability < 1.0) || !(confidence > 0.0 && confidence < 1.0))
    throw std::invalid_argument("LeastSamplesToShow: probability and confidence in (0, 1)");
  // 0 failures of n give the bound 1 − (1 − c)^(1/n); ≤ p from n = ln(1 − c) / ln(1 − p) on
  // (about 3 / p at c = 0.95, which for p = 1e-12 still fits an int64).
  const double n = std::ceil(std::log1p(-confidence) / std::log1p(-probability));
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::min(n, 9e18)));
}

TargetThresholds ThresholdsOf(const FailureTarget& target, int calibration_samples, int certification_samples) {
  if (!(target.failure_probability > 0.0 && target.failure_probability <= 0.5))
    throw std::invalid_argument("failure target: failure_probability in (0, 0.5]");
  if (!(target.confidence >= 0.5 && target.confidence < 1.0)) throw std::invalid_argument("failure target: confidence in [0.5, 1)");
  if (calibration_samples < 1 || certification_samples < 1) throw std::invalid_argument("failure target: no samples");
  TargetThresholds t;
  t.certification_samples = certification_samples;
  t.calibration_samples = calibration_samples;
  t.most_certified_failures = MostFailuresShowing(target.failure_probability, certification_samples, target.confidence);
  if (t.most_certified_failures < 0) return t;
  // P(Binomial(M, p) ≤ k_max) = c: EstimateFailure's one-sided bound at confidence 1 − c.
  t.aimed_probability =
      EstimateFailure("", t.most_certified_failures, certification_samples, 1.0 - target.confidence).upper_bound;
  t.most_calibration_failures = MostFailuresShowing(t.aimed_probability, calibration_samples, target.confidence);
  return t;
}

std::vector<std::string> TargetedLimits(const RobustSizingSpec& spec, const FailureTarget& target) {
  const auto nominal = [&](const std::string& name) {
    return std::find(spec.nominal_constraints.begin(), spec.nominal_constraints.end(), name) != spec.nominal_constraints.end();
  };
  std::vector<std::string> limits;
  if (target.limits.empty()) {
    for (const auto& c : spec.design.constraints)
      if (!nominal(c.name) && !spec.constraint_k_sd_by_name.count(c.name)) limits.push_back(c.name);
    return limits;
  }
  for (const auto& name : target.limits) {
    const bool known = std::any_of(spec.design.constraints.begin(), spec.design.constraints.end(),
                                   [&](const QuasiStaticConstraintSpec& c) { return c.name == name; });
    if (!known) throw std::invalid_argument("failure target: no constraint named '" + name + "'");
    if (nominal(name)) throw std::invalid_argument("failure target: '" + name + "' is a nominal constraint; no sample fails it");
    limits.push_back(name);
  }
  return limits;
}

TargetCalibration CalibrateToTarget(const ActuatorParams<double>& base, const RobustSizingSpec& spec,
                                    const FailureTarget& target,
                                    const std::vector<ActuatorParams<double>>& calibration_samples,
                                    int certification_samples, const RobustSolve& solve) {
  TargetCalibration out;
  const int n = static_cast<int>(calibration_samples.size());
  out.thresholds = ThresholdsOf(target, n, certification_samples);
  if (out.thresholds.most_certified_failures < 0)
    throw std::invalid_argument("failure target: " + std::to_string(certification_samples) + " certification samples cannot show " +
                                Number(target.failure_probability) + " at confidence " + Number(target.confidence) + "; at least " +
                                std::to_string(LeastSamplesToShow(target.failure_probability, target.confidence)) + " are needed");
  if (out.thresholds.most_calibration_failures < 0)
    throw std::invalid_argument("failure target: " + std::to_string(n) + " calibration samples cannot show the aimed " +
                                Number(out.thresholds.aimed_probability) + " at confidence " + Number(target.confidence) +
                                "; at least " + std::to_string(LeastSamplesToShow(out.thresholds.aimed_probability, target.confidence)) +
                                " are needed");
  if (target.iterations < 1) throw std::invalid_argument("failure target: at least one iteration");
  const std::vector<std::string> limits = TargetedLimits(spec, target);
  const std::size_t count = limits.size();
  std::vector<std::size_t> index(count);
  for (std::size_t l = 0; l < count; ++l)
    index[l] = static_cast<std::size_t>(std::find_if(spec.design.constraints.begin(), spec.design.constraints.end(),
                                                     [&](const QuasiStaticConstraintSpec& c) { return c.name == limits[l]; }) -
                                        spec.design.constraints.begin());
  std::vector<double> kappa(count), previous_kappa(count, std::numeric_limits<double>::quiet_NaN()),
      previous_shortfall(count, std::numeric_limits<double>::quiet_NaN());
  for (std::size_t l = 0; l < count; ++l) {
    const auto it = spec.constraint_k_sd_by_name.find(limits[l]);
    kappa[l] = it != spec.constraint_k_sd_by_name.end() ? it->second : spec.constraint_k_sd;
  }
  const int k_aim = out.thresholds.most_calibration_failures;
  RobustSizingSpec working = spec;
  double best_objective = 0.0;
  for (int iteration = 0; iteration < target.iterations; ++iteration) {
    for (std::size_t l = 0; l < count; ++l) working.constraint_k_sd_by_name[limits[l]] = kappa[l];
    const RobustSizingProblem problem(base, working);
    std::vector<OptimizationResult> results = solve(problem);
    if (results.empty()) throw std::invalid_argument("failure target: the solve returned no result");
    const OptimizationResult& r = results.front();
    CalibrationStep step;
    step.objective = r.objective;
    step.status = r.status;
    step.feasible = r.feasible;
    for (std::size_t l = 0; l < count; ++l) step.limits.push_back({limits[l], kappa[l], 0, 0.0, 0.0, false});
    if (!r.feasible) {
      // A κ no feasible design meets: the target cannot be met within the design space.
      out.steps.push_back(step);
      if (out.chosen < 0) {
        out.reason = "the robust problem with the corrected k_sd has no feasible design (" + r.status + ")";
        out.kappa_by_name = working.constraint_k_sd_by_name;
        out.results = std::move(results);
      }
      break;
    }
    UncertaintyAssessment a = AssessUnderUncertainty(base, spec.design, spec.deviation, r.x, calibration_samples, spec.nominal_constraints);
    bool tight = true;
    step.met = true;
    for (std::size_t l = 0; l < count; ++l) {
      LimitCalibration& limit = step.limits[l];
      const QuasiStaticConstraintSpec& c = spec.design.constraints[index[l]];
      std::vector<double> worst;
      worst.reserve(a.worst.size());
      for (const auto& sample : a.worst) worst.push_back(sample[index[l]]);
      std::vector<double> sorted = worst;
      std::sort(sorted.begin(), sorted.end());
      const auto k = static_cast<std::size_t>(k_aim);
      // At most k_aim violations exactly when the (k_aim + 1)-th worst value holds.
      limit.shortfall = c.sense == ConstraintSense::at_least ? c.bound - sorted[k] : sorted[sorted.size() - 1 - k] - c.bound;
      limit.failures = a.by_constraint[index[l]].failures;
      limit.spread = SampleSd(worst);
      limit.binding = std::any_of(r.constraints.begin(), r.constraints.end(),
                                  [&](const ConstraintResult& row) { return row.info.group == limit.name && row.active; });
      step.met = step.met && limit.shortfall <= 0.0;
      tight = tight && limit.shortfall <= 0.0 && (!limit.binding || limit.shortfall >= -target.tolerance_sd * limit.spread);
    }
    out.steps.push_back(step);
    const bool better = out.chosen < 0 || (r.objective_info.sense == ObjectiveSense::minimize ? r.objective < best_objective
                                                                                               : r.objective > best_objective);
    if (step.met && better) {
      out.chosen = iteration;
      best_objective = r.objective;
      out.results = std::move(results);
      out.assessment = std::move(a);
      out.kappa_by_name = working.constraint_k_sd_by_name;
    } else if (out.chosen < 0) {
      out.results = std::move(results);
      out.assessment = std::move(a);
      out.kappa_by_name = working.constraint_k_sd_by_name;
    }
    if (tight) {
      out.converged = true;
      break;
    }
    // The next κ: a secant step on d(κ) per limit, aimed half the tolerance inside.
    bool moved = false;
    for (std::size_t l = 0; l < count; ++l) {
      const LimitCalibration& limit = step.limits[l];
      const double spread = limit.spread;
      const bool move = limit.shortfall > 0.0 || (limit.binding && limit.shortfall < -target.tolerance_sd * spread);
      if (!move) continue;
      if (!(spread > 0.0)) {
        // No sample moves this limit: κ s = 0 whatever κ, the samples' shape is all there is.
        if (out.chosen < 0)
          out.reason = "limit '" + limit.name + "' has the same worst value on every calibration sample; no k_sd moves it";
        previous_kappa[l] = kappa[l];
        continue;
      }
      double slope = spread;  // one unit of κ moves the limit by about one sd of its values
      if (std::isfinite(previous_kappa[l]) && kappa[l] != previous_kappa[l]) {
        const double secant = (previous_shortfall[l] - limit.shortfall) / (kappa[l] - previous_kappa[l]);
        if (secant > 0.0) slope = std::clamp(secant, 0.1 * spread, 10.0 * spread);
      }
      const double aim = -0.5 * target.tolerance_sd * spread;
      previous_kappa[l] = kappa[l];
      previous_shortfall[l] = limit.shortfall;
      kappa[l] = std::max(0.0, kappa[l] + (limit.shortfall - aim) / slope);
      moved = moved || kappa[l] != previous_kappa[l];
    }
    if (!moved) break;  // nothing left to change
  }
  out.met = out.chosen >= 0;
  if (out.met) {
    out.reason.clear();
  } else if (out.reason.empty()) {
    const CalibrationStep& last = out.steps.back();
    std::string worst;
    for (const auto& limit : last.limits)
      if (limit.shortfall > 0.0)
        worst += (worst.empty() ? "" : ", ") + limit.name + " " + std::to_string(limit.failures) + " of " + std::to_string(n);
    out.reason = "after " + std::to_string(out.steps.size()) + " solves the calibration samples still fail more than " +
                 std::to_string(k_aim) + " times (" + worst + ")";
  }
  return out;
}

TargetCertificate Certify(const UncertaintyAssessment& assessment, const std::vector<std::string>& limits,
                          const FailureTarget& target) {
  TargetCertificate certificate;
  certificate.met = true;
  for (const auto& name : limits) {
    const auto it = std::find(assessment.constraint_names.begin(), assessment.constraint_names.end(), name);
    if (it == assessment.constraint_names.end()) throw std::invalid_argument("Certify: no constraint named '" + name + "'");
    const FailureEstimate& e = assessment.by_constraint[static_cast<std::size_t>(it - assessment.constraint_names.begin())];
    LimitCertificate limit{EstimateFailure(name, e.failures, e.samples, target.confidence), false};
    limit.met = limit.estimate.upper_bound <= target.failure_probability;
    certificate.met = certificate.met && limit.met;
    certificate.limits.push_back(limit);
  }
  return certificate;
}

}  // namespace clutchopt::optimize
