#include "optimize/robust_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "optimize/jet_evaluation.hpp"
#include "uq/montecarlo_statistics.hpp"

namespace clutchopt::optimize {
namespace {

using NarrowJet = ceres::Jet<double, 8>;

/// The field `name` ("spring.preload") of p, or nullptr.
template <class T>
T* Field(ActuatorParams<T>& p, const std::string& name) {
  T* found = nullptr;
  VisitFields(p, [&](const char* group, T& value, const FieldInfo& info) {
    if (name == std::string(group) + "." + info.name) found = &value;
  });
  return found;
}

double FieldValue(const ActuatorParams<double>& p, const std::string& name) {
  auto copy = p;
  return *Field(copy, name);
}

/// x_j of sample s at design value x (T = double or Jet).
template <class T>
T Deviated(const T& x, double sampled, double base, SampleDeviation kind) {
  return kind == SampleDeviation::relative ? T(x * T(sampled / base)) : T(x + T(sampled - base));
}

SampleDeviation DeviationOf(std::span<const SampleDeviation> deviation, std::size_t j) {
  return j < deviation.size() ? deviation[j] : SampleDeviation::additive;
}

}  // namespace

ActuatorParams<double> SampleAtDesign(const ActuatorParams<double>& base, const ActuatorParams<double>& sample,
                                      const QuasiStaticDesignSpec& design, std::span<const SampleDeviation> deviation,
                                      std::span<const double> x) {
  ActuatorParams<double> p = sample;
  for (std::size_t j = 0; j < design.variables.size(); ++j) {
    const std::string& name = design.variables[j].parameter;
    *Field(p, name) = Deviated(x[j], FieldValue(sample, name), FieldValue(base, name), DeviationOf(deviation, j));
  }
  return p;
}

RobustSizingProblem::RobustSizingProblem(const ActuatorParams<double>& base, RobustSizingSpec spec)
    : base_(base), spec_(std::move(spec)), nominal_(base_, spec_.design) {
  if (spec_.samples.size() < 2)
    throw std::invalid_argument("samples: " + std::to_string(spec_.samples.size()) + " given; at least 2 are needed for a standard deviation");
  if (!spec_.deviation.empty() && spec_.deviation.size() != spec_.design.variables.size())
    throw std::invalid_argument("deviation: one per design variable expected");
  if (!(spec_.constraint_k_sd >= 0.0) || !std::isfinite(spec_.constraint_k_sd))
    throw std::invalid_argument("k_sd: must be a finite number >= 0");
  if (!(spec_.objective_k_sd >= 0.0) || !std::isfinite(spec_.objective_k_sd))
    throw std::invalid_argument("objective_k_sd: must be a finite number >= 0");
  for (const auto& entry : spec_.constraint_k_sd_by_name) {
    // Named references, not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
    const std::string& name = entry.first;
    const double kappa = entry.second;
    const bool known = std::any_of(spec_.design.constraints.begin(), spec_.design.constraints.end(),
                                   [&](const QuasiStaticConstraintSpec& c) { return c.name == name; });
    if (!known) throw std::invalid_argument("k_sd_by_constraint." + name + ": no constraint of that name");
    if (!(kappa >= 0.0) || !std::isfinite(kappa))
      throw std::invalid_argument("k_sd_by_constraint." + name + ": must be a finite number >= 0");
  }
  for (const auto& name : spec_.nominal_constraints) {
    const bool known = std::any_of(spec_.design.constraints.begin(), spec_.design.constraints.end(),
                                   [&](const QuasiStaticConstraintSpec& c) { return c.name == name; });
    if (!known) throw std::invalid_argument("nominal_constraints: no constraint named '" + name + "'");
  }
  for (std::size_t j = 0; j < spec_.design.variables.size(); ++j) {
    const std::string& name = spec_.design.variables[j].parameter;
    base_design_.push_back(FieldValue(base_, name));
    if (DeviationOf(spec_.deviation, j) == SampleDeviation::relative && base_design_.back() == 0.0)
      throw std::invalid_argument("variable '" + name + "': a relative scatter needs a non-zero base value");
  }
  samples_.reserve(spec_.samples.size());
  for (std::size_t s = 0; s < spec_.samples.size(); ++s) {
    samples_.emplace_back(spec_.samples[s], spec_.design);
    if (samples_.back().NumConstraints() != nominal_.NumConstraints())
      throw std::invalid_argument("sample " + std::to_string(s + 1) +
                                  ": its travel grid differs from the nominal one (a travel_from that coincides with a grid point "
                                  "for one target travel and not another); change travel_points");
    std::vector<double> values;
    for (const auto& v : spec_.design.variables) values.push_back(FieldValue(spec_.samples[s], v.parameter));
    sampled_design_.push_back(std::move(values));
  }

  epigraph_rows_ = spec_.design.objective.measure == ObjectiveMeasure::peak_abs ? 2 * nominal_.travel_fractions().size() : 0;
  constraints_ = nominal_.Constraints();
  row_kappa_.assign(constraints_.size(), 0.0);
  row_nominal_.assign(constraints_.size(), false);
  for (std::size_t i = 0; i < constraints_.size(); ++i) {
    ConstraintInfo& c = constraints_[i];
    if (i < epigraph_rows_) {
      row_kappa_[i] = spec_.objective_k_sd;
      continue;
    }
    row_nominal_[i] = std::find(spec_.nominal_constraints.begin(), spec_.nominal_constraints.end(), c.group) !=
                      spec_.nominal_constraints.end();
    any_nominal_ = any_nominal_ || row_nominal_[i];
    if (row_nominal_[i]) continue;
    const auto it = spec_.constraint_k_sd_by_name.find(c.group);
    row_kappa_[i] = it != spec_.constraint_k_sd_by_name.end() ? it->second : spec_.constraint_k_sd;
  }
  objective_ = nominal_.Objective();
  const auto kappa_text = [](double k) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.4g", k);
    return std::string(buffer);
  };
  objective_.name = (spec_.objective_k_sd > 0.0 ? "mean + " + kappa_text(spec_.objective_k_sd) + " sd of " : "mean of ") +
                    objective_.name + " over " + std::to_string(spec_.samples.size()) + " samples";
}

template <class T>
bool RobustSizingProblem::Compute(std::span<const T> x, T& objective, std::span<T> constraints) const {
  using std::sqrt;
  const std::size_t n_design = spec_.design.variables.size();
  const std::size_t m = constraints.size();
  std::vector<T> xs(x.begin(), x.end()), g(m), mean(m, T(0.0)), m2(m, T(0.0));
  if (epigraph_rows_ > 0) xs[n_design] = T(0.0);  // the sample rows are then −q_k and +q_k
  T f_mean(0.0), f_m2(0.0);
  // Welford's one-pass mean and sum of squared deviations, in T: exact derivatives of both.
  for (std::size_t s = 0; s < samples_.size(); ++s) {
    for (std::size_t j = 0; j < n_design; ++j)
      xs[j] = Deviated(x[j], sampled_design_[s][j], base_design_[j], DeviationOf(spec_.deviation, j));
    T f;
    if (!samples_[s].Compute<T>(std::span<const T>(xs), f, std::span<T>(g))) return false;
    const double count = double(s + 1);
    for (std::size_t i = 0; i < m; ++i) {
      const T delta = g[i] - mean[i];
      mean[i] += delta / count;
      m2[i] += delta * (g[i] - mean[i]);
    }
    const T delta = f - f_mean;
    f_mean += delta / count;
    f_m2 += delta * (f - f_mean);
  }
  const double dof = double(samples_.size() - 1);
  // s = sqrt(m2 / (N − 1)); a row no sample moves has m2 = 0 exactly and keeps s = 0 (the
  // square root's derivative is infinite there).
  const auto sd = [dof](const T& sum_of_squares) { return ValueOf(sum_of_squares) > 0.0 ? T(sqrt(sum_of_squares / dof)) : T(0.0); };
  // Limits on the drawing's values: the nominal problem's rows at x.
  std::vector<T> nominal_rows;
  if (any_nominal_) {
    nominal_rows.resize(m);
    T f;
    if (!nominal_.Compute<T>(x, f, std::span<T>(nominal_rows))) return false;
  }
  for (std::size_t i = 0; i < m; ++i) {
    if (row_nominal_[i]) {
      constraints[i] = nominal_rows[i];
      continue;
    }
    const T spread = T(row_kappa_[i]) * sd(m2[i]);
    if (i < epigraph_rows_) constraints[i] = x[n_design] + mean[i] - spread;
    else constraints[i] = constraints_[i].sense == ConstraintSense::at_least ? T(mean[i] - spread) : T(mean[i] + spread);
  }
  if (epigraph_rows_ > 0) {
    objective = x[n_design];
  } else {
    const T spread = T(spec_.objective_k_sd) * sd(f_m2);
    objective = objective_.sense == ObjectiveSense::minimize ? T(f_mean + spread) : T(f_mean - spread);
  }
  return true;
}

template bool RobustSizingProblem::Compute<double>(std::span<const double>, double&, std::span<double>) const;
template bool RobustSizingProblem::Compute<NarrowJet>(std::span<const NarrowJet>, NarrowJet&, std::span<NarrowJet>) const;
template bool RobustSizingProblem::Compute<GradientJet>(std::span<const GradientJet>, GradientJet&, std::span<GradientJet>) const;

bool RobustSizingProblem::Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                                   std::span<double> objective_gradient, std::span<double> jacobian) const {
  const auto function = [this](auto xs, auto& f, auto gs) { return Compute(xs, f, gs); };
  if (x.size() <= static_cast<std::size_t>(NarrowJet::DIMENSION))
    return JetEvaluate<decltype(function), NarrowJet>(function, x, objective, constraints, objective_gradient, jacobian);
  return JetEvaluate<decltype(function), GradientJet>(function, x, objective, constraints, objective_gradient, jacobian);
}

void RobustSizingProblem::CompleteStart(std::span<double> x) const {
  if (epigraph_rows_ == 0) return;
  const std::size_t bound = spec_.design.variables.size();
  x[bound] = 0.0;
  std::vector<double> g(constraints_.size());
  double f = 0.0;
  if (!Compute<double>(std::span<const double>(x.data(), x.size()), f, g)) return;
  // Rows are t + (mean ∓ ...) with t = 0: the least t that meets all is max_k (−row_k).
  double peak = 0.0;
  for (std::size_t i = 0; i < epigraph_rows_; ++i) peak = std::max(peak, -g[i]);
  const VariableInfo& info = Variables()[bound];
  x[bound] = std::clamp(peak, info.lower, info.upper);
}

FailureEstimate EstimateFailure(const std::string& name, int failures, int samples, double confidence) {
  if (samples <= 0 || failures < 0 || failures > samples) throw std::invalid_argument("EstimateFailure: need 0 <= failures <= samples, samples > 0");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("EstimateFailure: confidence in (0, 1)");
  FailureEstimate e{name, failures, samples, double(failures) / double(samples), 0.0, 1.0, confidence, 1.0};
  // Clopper-Pearson (uq/montecarlo_statistics.hpp): the exact two-sided 95 % interval of a
  // binomial proportion, and its one-sided bound at `confidence` (the p that solves
  // P(Binomial(n, p) ≤ k) = 1 − confidence; 1 at k = n).
  e.lower95 = montecarlo::ClopperPearsonLower(failures, samples, 0.025);
  e.upper95 = montecarlo::ClopperPearsonUpper(failures, samples, 0.025);
  e.upper_bound = montecarlo::ClopperPearsonUpper(failures, samples, 1.0 - confidence);
  return e;
}

UncertaintyAssessment AssessUnderUncertainty(const ActuatorParams<double>& base, const QuasiStaticDesignSpec& design,
                                             std::span<const SampleDeviation> deviation, std::span<const double> x,
                                             const std::vector<ActuatorParams<double>>& samples,
                                             std::span<const std::string> nominal_constraints) {
  if (samples.empty()) throw std::invalid_argument("AssessUnderUncertainty: no samples");
  // Sweep points that find the brackets Brent refines (0.08 mm apart over a 7.6 mm travel);
  // two minima of one curve closer together than that would be taken for one.
  constexpr int kSweep = 101;
  UncertaintyAssessment a;
  for (const auto& c : design.constraints) a.constraint_names.push_back(c.name);
  // Design quantities and the target point from a 3-point Problem 1 of the same spec (its
  // rows: 2 per grid point when peak_abs, then each constraint's rows in order).
  QuasiStaticDesignSpec coarse = design;
  coarse.travel_points = 3;
  const auto names = QuasiStaticOutputNames();
  std::vector<int> failures(design.constraints.size(), 0);
  int any = 0, negative = 0;
  const auto is_nominal = [&](const std::string& name) {
    return std::find(nominal_constraints.begin(), nominal_constraints.end(), name) != nominal_constraints.end();
  };
  for (std::size_t sample = 0; sample <= samples.size(); ++sample) {
    // Sample N: the base parameters, for the limits on the drawing's values.
    const bool at_base = sample == samples.size();
    if (at_base && nominal_constraints.empty()) break;
    const ActuatorParams<double> p = SampleAtDesign(base, at_base ? base : samples[sample], design, deviation, x);
    const QuasiStaticDesignProblem rows(p, coarse);
    std::vector<double> xs = rows.DesignOf(p), g(rows.NumConstraints());
    double f = 0.0;
    if (!rows.Compute<double>(xs, f, g)) throw std::runtime_error("AssessUnderUncertainty: the model cannot be evaluated at a sample");
    const double target = PistonTravelForNormalForce(p.diaphragm, design.target_normal_force);
    const auto output = [&](const std::string& quantity) {
      const auto index = static_cast<std::size_t>(std::find(names.begin(), names.end(), quantity) - names.begin());
      return [index](const QuasiStaticPoint<double>& q) {
        auto copy = q;
        double value = 0.0;
        std::size_t k = 0;
        VisitOutputs(copy, [&](const char*, double& v) {
          if (k++ == index) value = v;
        });
        return value;
      };
    };
    std::size_t row = design.objective.measure == ObjectiveMeasure::peak_abs ? 2 * rows.travel_fractions().size() : 0;
    std::vector<double> worst;
    bool failed = false;
    for (std::size_t c = 0; c < design.constraints.size(); ++c) {
      const auto& cs = design.constraints[c];
      const bool at_least = cs.sense == ConstraintSense::at_least;
      double value = 0.0;
      if (cs.location == ConstraintLocation::over_travel) {
        const auto q = output(cs.quantity);
        const double from = std::min(cs.travel_from, target);
        value = at_least ? MinimumOverTravel(p, q, from, target, kSweep).value
                         : -MinimumOverTravel(p, [&](const QuasiStaticPoint<double>& point) { return -q(point); }, from, target, kSweep).value;
        // Skip this constraint's grid rows of the coarse problem.
        while (row < g.size() && rows.Constraints()[row].group == cs.name) ++row;
      } else {
        value = g[row++];
      }
      worst.push_back(value);
      if (is_nominal(cs.name) != at_base) continue;
      const bool violated = at_least ? value < cs.bound : value > cs.bound;
      if (violated) failures[c] += at_base ? static_cast<int>(samples.size()) : 1;
      failed = failed || violated;
    }
    if (at_base) {
      if (failed) any = static_cast<int>(samples.size());
      break;
    }
    if (failed) ++any;
    a.worst.push_back(std::move(worst));
    if (design.objective.measure == ObjectiveMeasure::peak_abs) {
      const auto q = output(design.objective.quantity);
      a.peak.push_back(-MinimumOverTravel(p, [&](const QuasiStaticPoint<double>& point) { return -std::abs(q(point)); }, 0.0, target, kSweep).value);
    } else {
      a.peak.push_back(f);
    }
    const double kiss = p.diaphragm.kiss_point;
    a.min_fail_safe_margin_N.push_back(MinimumFailSafeMargin(p, kiss, std::max(kiss, target), kSweep).value);
    if (a.min_fail_safe_margin_N.back() < 0.0) ++negative;
  }
  const int n = static_cast<int>(samples.size());
  for (std::size_t c = 0; c < design.constraints.size(); ++c) a.by_constraint.push_back(EstimateFailure(a.constraint_names[c], failures[c], n));
  a.any = EstimateFailure("any limit", any, n);
  a.fail_safe_negative = EstimateFailure("fail-safe margin < 0", negative, n);
  double sum = 0.0, squares = 0.0;
  for (double v : a.peak) sum += v;
  a.peak_mean = sum / n;
  for (double v : a.peak) squares += (v - a.peak_mean) * (v - a.peak_mean);
  a.peak_sd = n > 1 ? std::sqrt(squares / (n - 1)) : 0.0;
  std::vector<double> sorted = a.peak;
  std::sort(sorted.begin(), sorted.end());
  a.peak_quantile95 = montecarlo::SortedQuantile(sorted, 0.95);  // type 7 (linear interpolation)
  return a;
}

}  // namespace clutchopt::optimize
