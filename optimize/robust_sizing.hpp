// Robust sizing: Problem 1 (optimize/quasi_static_design.hpp) over a fixed set of N
// sampled parameter sets (sample-average approximation with common random numbers: the
// same N samples at every design the solver visits, so the robust problem is an ordinary
// smooth NLP and its optimum is reproducible).
//
// Samples. Sample s is a full parameter set P_s drawn around the base parameters P0 (the
// diaphragm curve from a fit's covariance, tolerances on springs and levers). A design
// variable x_j that is also uncertain follows the design: at design x the sample's value is
//   additive  x_j + (P_s,j − P0,j)        (a tolerance in SI units)
//   relative  x_j · P_s,j / P0,j          (a tolerance in per cent of the nominal)
// and every other parameter is P_s's. g_i,s(x) is then constraint row i of Problem 1
// (every grid point of an over-travel limit, the target point, the design quantities) and
// q_k,s(x) the objective quantity at grid point k, for sample s.
//
// Chance constraints by mean − κ sd (the formulation used, and why). Each row must hold
// with a margin of κ sample standard deviations:
//   g ≥ b:  ḡ_i − κ s_i ≥ b        g ≤ b:  ḡ_i + κ s_i ≤ b
//   ḡ_i = (1/N) Σ_s g_i,s,   s_i² = (1/(N−1)) Σ_s (g_i,s − ḡ_i)²
// For a normal g_i this is exactly the quantile condition P(g_i < b) ≤ α with
// κ = Φ⁻¹(1 − α) (κ = 2.326 for α = 1 %). The sample quantile itself is not used: it is
// piecewise linear in x (the order statistic that defines it switches from one sample to
// another as x moves), so its gradient jumps and SQP / interior-point methods lose their
// convergence. A CVaR (superquantile) formulation, Rockafellar-Uryasev's
// t + (1/(αN)) Σ_s [g_s − t]+, is smooth only with N auxiliary variables per limit (or a
// smoothed [·]+ of arbitrary width); with the Jet's 16 dual parts and N in the hundreds it
// does not fit. mean − κ sd is C∞ wherever s_i > 0 (a row with s_i = 0, a limit no sample
// moves, keeps its nominal form), costs no variables, and its Jet gradient is exact. What it
// assumes is the normal shape of g_i: the fresh-sample re-estimate (AssessUnderUncertainty)
// measures the failure probability the robust optimum actually has, and a failure target
// (optimize/robust_target.hpp) corrects κ per limit on calibration samples until it holds.
//
// Robust objective by the epigraph over the travel, as in Problem 1: minimise t with
//   t − (q̄_k + κ_f s_k) ≥ 0  and  t + (q̄_k − κ_f s_k) ≥ 0  at every grid point k
// (κ_f = 0: the mean). t is then max_k (q̄_k + κ_f s_k), the peak over the travel of the
// mean (+ κ_f sd) curve |q|. That is not the mean of each sample's own peak
// max_k |q_k,s| (a max of means ≤ the mean of maxima); the two are equal when every sample
// peaks at the same grid point, as in studies/robust_sizing.toml (all at the target travel:
// the objective and the mean of the 64 per-sample peaks agree to 1e-11).
// AssessUnderUncertainty reports the mean of the per-sample peaks. For objectives without
// an epigraph (at_target, cycle_energy): f = f̄ ± κ_f s_f (+ when minimising).
//
// Gradients: the problem is Compute<T>-generic; JetEvaluate seeds one Jet per design
// variable and every sample's model evaluation carries it, so ∇ of means and sds is exact.
// Cost: N Problem 1 evaluations per robust evaluation.
#pragma once

#include <map>
#include <span>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "optimize/problem.hpp"
#include "optimize/quasi_static_design.hpp"

namespace clutchopt::optimize {

/// How a design variable's sampled scatter follows the design (see the header comment).
enum class SampleDeviation { additive, relative };

struct RobustSizingSpec {
  QuasiStaticDesignSpec design;                ///< the nominal Problem 1
  std::vector<ActuatorParams<double>> samples; ///< N ≥ 2 sampled parameter sets around the base
  /// One per design variable (empty: additive for all).
  std::vector<SampleDeviation> deviation;
  double constraint_k_sd = 2.0;                ///< κ of every limit, ≥ 0
  std::map<std::string, double> constraint_k_sd_by_name;  ///< κ of a named constraint (overrides)
  double objective_k_sd = 0.0;                 ///< κ_f: mean (0) or mean + κ_f sd of the objective, ≥ 0
  /// Constraints on the drawing's values (packaging, manufacturing): held at the base
  /// parameters, as in Problem 1; a built part's scatter does not violate its drawing.
  std::vector<std::string> nominal_constraints;
};

/// P_s at design x: the sample's parameters with the design variables moved to x as the
/// header comment says. `variables` are the nominal problem's parameter names.
ActuatorParams<double> SampleAtDesign(const ActuatorParams<double>& base, const ActuatorParams<double>& sample,
                                      const QuasiStaticDesignSpec& design, std::span<const SampleDeviation> deviation,
                                      std::span<const double> x);

class RobustSizingProblem : public Problem {
 public:
  /// Throws std::invalid_argument for a bad spec (fewer than 2 samples, a negative κ, an
  /// unknown constraint name, a relative deviation of a variable whose base value is 0, a
  /// sample whose grid differs from the nominal's) and what QuasiStaticDesignProblem throws.
  RobustSizingProblem(const ActuatorParams<double>& base, RobustSizingSpec spec);

  const std::vector<VariableInfo>& Variables() const override { return nominal_.Variables(); }
  const std::vector<ConstraintInfo>& Constraints() const override { return constraints_; }
  const ObjectiveInfo& Objective() const override { return objective_; }
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override;
  void CompleteStart(std::span<double> x) const override;

  /// T = double, ceres::Jet<double, 8>, GradientJet.
  template <class T>
  bool Compute(std::span<const T> x, T& objective, std::span<T> constraints) const;

  const QuasiStaticDesignProblem& nominal() const { return nominal_; }
  const RobustSizingSpec& spec() const { return spec_; }
  std::size_t NumSamples() const { return samples_.size(); }
  /// κ of constraint row i (as applied: ḡ − κ s for ≥, ḡ + κ s for ≤).
  double RowKappa(std::size_t row) const { return row_kappa_[row]; }

 private:
  ActuatorParams<double> base_;
  RobustSizingSpec spec_;
  QuasiStaticDesignProblem nominal_;
  std::vector<QuasiStaticDesignProblem> samples_;
  std::vector<std::vector<double>> sampled_design_;  ///< [s][j]: P_s's value of design variable j
  std::vector<double> base_design_;                  ///< P0's value of design variable j
  std::size_t epigraph_rows_ = 0;
  std::vector<double> row_kappa_;
  std::vector<bool> row_nominal_;  ///< row of a nominal constraint
  bool any_nominal_ = false;
  std::vector<ConstraintInfo> constraints_;
  ObjectiveInfo objective_;
};

/// A failure probability estimated from `failures` of `samples` independent trials, with
/// the exact (Clopper-Pearson) two-sided 95 % interval and the exact one-sided upper bound at
/// `confidence`: the p at which P(Binomial(samples, p) ≤ failures) = 1 − confidence (1 at
/// failures = samples). The one-sided bound is what a target is certified with
/// (optimize/robust_target.hpp); at confidence 0.975 it equals upper95.
struct FailureEstimate {
  std::string name;      ///< the constraint's name, "any limit", ...
  int failures = 0;
  int samples = 0;
  double probability = 0.0;
  double lower95 = 0.0;
  double upper95 = 0.0;
  double confidence = 0.95;  ///< of upper_bound, in (0, 1)
  double upper_bound = 1.0;  ///< one-sided Clopper-Pearson upper bound at `confidence`
};
FailureEstimate EstimateFailure(const std::string& name, int failures, int samples, double confidence = 0.95);

/// One design under a sample set: per sample the worst value of every constraint of the
/// spec (exact over the travel: MinimumOverTravel from travel_from to lp*; at_target at lp*;
/// design quantities) and the exact peak |objective quantity| over [0, lp*] (peak_abs only).
struct UncertaintyAssessment {
  std::vector<std::string> constraint_names;  ///< the spec's constraints, in order
  std::vector<std::vector<double>> worst;     ///< [sample][constraint] [unit of the quantity]
  std::vector<double> peak;                   ///< [sample]: peak |q| (peak_abs), else the objective
  std::vector<double> min_fail_safe_margin_N; ///< [sample]: exact min Fc − Fseq over [kiss point, lp*]
  std::vector<FailureEstimate> by_constraint; ///< P(worst violates the bound) per constraint
  FailureEstimate any;                        ///< P(any constraint violated)
  FailureEstimate fail_safe_negative;         ///< P(min Fc − Fseq < 0): the clutch does not open unpowered
  double peak_mean = 0.0, peak_sd = 0.0, peak_quantile95 = 0.0;
};

/// Evaluates design x (the nominal problem's variables) of `design` under every sample
/// (SampleAtDesign). Independent of the SAA: uses the samples as given. A constraint named
/// in `nominal_constraints` is evaluated once at the base parameters: met, it fails no
/// sample; violated, every sample.
UncertaintyAssessment AssessUnderUncertainty(const ActuatorParams<double>& base, const QuasiStaticDesignSpec& design,
                                             std::span<const SampleDeviation> deviation, std::span<const double> x,
                                             const std::vector<ActuatorParams<double>>& samples,
                                             std::span<const std::string> nominal_constraints = {});

}  // namespace clutchopt::optimize
