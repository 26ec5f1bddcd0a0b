// A failure-probability target per limit for robust sizing (optimize/robust_sizing.hpp),
// met on samples of the uncertainty and certified on independent ones.
//
// Why: mean − κ sd with κ = Φ⁻¹(1 − α) holds a limit to α only when its values are
// normal. They are not (the fail-safe margin's lower tail is heavier), so the robust
// optimum of studies/robust_sizing.toml failed 1.27 % of fresh builds at α = 1 %.
//
// Three independent sample sets, three seeds:
//   SAA          N samples: the smooth robust problem (mean − κ_c sd of every row of limit c)
//   calibration  C samples: tune κ_c per limit (below); used only to choose the design
//   certification M samples, independent plain draws: count each limit's failures k_c at the
//                chosen design once; the limit is certified when the one-sided
//                Clopper-Pearson upper bound U(k_c; M, c) ≤ α.
// The design is a function of the SAA and calibration samples only, so given the design the
// M certification failures of a limit are Binomial(M, p_c) with p_c its true failure
// probability; U ≤ α is then a test that passes with probability at most 1 − c when p_c > α.
// That is the guarantee: per limit, at confidence c (by Bonferroni, at least 1 − L (1 − c)
// for all L limits together). Nothing is claimed about a limit of another sampling of the
// model inputs than the study's, nor about "any limit".
//
// Thresholds (all from the binomial distribution, no normal approximation):
//   k_max   the most certification failures with U(k; M, c) ≤ α (−1: M is too small: even
//           0 failures do not show α, M < ln(1 − c) / ln(1 − α))
//   p_aim   the failure probability at which a design passes the certificate with
//           probability c: P(Binomial(M, p_aim) ≤ k_max) = c
//   k_aim   the most calibration failures with U(k; C, c) ≤ p_aim: the calibration asks
//           its own c-confidence bound to be within p_aim, so that a calibrated design
//           fails its certificate rarely (about 1 − c of the time or less, not a guarantee)
// Calibration: start at the given κ_c (Φ⁻¹(1 − α): the uncorrected rule), solve, and on
// the C calibration samples sort limit c's worst values w (exact over the travel). At most
// k_aim of them violate the bound b exactly when the order statistic w_(k_aim+1) (the
// (k_aim+1)-th worst) satisfies it; its shortfall d_c = b − w_(k_aim+1) (a lower limit;
// w_(C−k_aim) − b an upper one) is continuous in the design. Each limit's κ_c moves by a
// secant step on d_c(κ_c) (first step: d_c / sd(w), since one unit of κ_c moves the limit by
// about one sd): up where d_c > 0, down where the limit binds (a row of it active) and is
// more than `tolerance_sd` sd inside. Done when every limit has d_c ≤ 0 and every binding one
// is within tolerance_sd sd of 0; after `iterations` solves, the cheapest iterate with all
// d_c ≤ 0 is taken, and when none has it, the target is not met.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "optimize/result.hpp"
#include "optimize/robust_sizing.hpp"

namespace clutchopt::optimize {

struct FailureTarget {
  double failure_probability = 0.01;  ///< α: the most each targeted limit may fail, (0, 0.5]
  double confidence = 0.95;           ///< c: one-sided confidence of the certificate, [0.5, 1)
  /// The limits held to α. Empty: every constraint of the design that is neither nominal
  /// nor has its own fixed κ (RobustSizingSpec::constraint_k_sd_by_name).
  std::vector<std::string> limits;
  int iterations = 12;                ///< most robust solves of the calibration
  double tolerance_sd = 0.02;         ///< how far inside a binding limit may stay [sd of its worst values]
};

/// The certificate's and the calibration's thresholds (header comment).
struct TargetThresholds {
  int certification_samples = 0;
  int most_certified_failures = -1;  ///< k_max; −1: no count of M samples can show α
  double aimed_probability = 0.0;    ///< p_aim
  int calibration_samples = 0;
  int most_calibration_failures = -1;  ///< k_aim; −1: C is too small for p_aim
};
TargetThresholds ThresholdsOf(const FailureTarget& target, int calibration_samples, int certification_samples);

/// The least sample count n for which 0 failures of n show `probability` at `confidence`:
/// the smallest n with 1 − (1 − c)^(1/n) ≤ p.
std::int64_t LeastSamplesToShow(double probability, double confidence);

/// The limits a target holds (FailureTarget::limits resolved against `spec`).
std::vector<std::string> TargetedLimits(const RobustSizingSpec& spec, const FailureTarget& target);

/// One limit after one calibration solve.
struct LimitCalibration {
  std::string name;
  double kappa = 0.0;      ///< κ of that solve
  int failures = 0;        ///< calibration samples violating the bound
  double shortfall = 0.0;  ///< d_c [unit of the quantity]; ≤ 0: met on the calibration samples
  double spread = 0.0;     ///< sd of the worst values over the calibration samples [unit]
  bool binding = false;    ///< a row of the limit active at the solve's optimum
};

struct CalibrationStep {
  std::vector<LimitCalibration> limits;
  double objective = 0.0;
  std::string status;  ///< of the solve
  bool feasible = false;
  bool met = false;    ///< every d_c ≤ 0
};

struct TargetCalibration {
  TargetThresholds thresholds;
  std::vector<CalibrationStep> steps;  ///< one per solve, the first with the uncorrected κ
  int chosen = -1;                     ///< the step whose design is taken; −1: none met
  bool met = false;                    ///< the calibration samples meet k_aim at the chosen design
  bool converged = false;              ///< ... and every binding limit is tight
  std::string reason;                  ///< why not met
  std::map<std::string, double> kappa_by_name;  ///< κ of every limit at the chosen step (as RobustSizingSpec wants it)
  std::vector<OptimizationResult> results;       ///< the chosen step's solves (front: the design)
  UncertaintyAssessment assessment;              ///< the chosen (or last) design on the calibration samples
};

/// Solves a robust problem; front() is the design. Called once per calibration step.
using RobustSolve = std::function<std::vector<OptimizationResult>(const RobustSizingProblem& problem)>;

/// Tunes κ per targeted limit as the header comment says. `spec`'s κ values are the start.
/// Throws std::invalid_argument when the thresholds do not exist (too few samples) or a
/// targeted limit is unknown.
TargetCalibration CalibrateToTarget(const ActuatorParams<double>& base, const RobustSizingSpec& spec,
                                    const FailureTarget& target,
                                    const std::vector<ActuatorParams<double>>& calibration_samples,
                                    int certification_samples, const RobustSolve& solve);

/// One limit's certificate: its failures on the certification samples.
struct LimitCertificate {
  FailureEstimate estimate;  ///< with the one-sided bound at the target's confidence
  bool met = false;          ///< estimate.upper_bound ≤ α
};
struct TargetCertificate {
  std::vector<LimitCertificate> limits;
  bool met = false;  ///< every targeted limit certified
};

/// The certificate of `assessment` (certification samples, plain independent draws).
TargetCertificate Certify(const UncertaintyAssessment& assessment, const std::vector<std::string>& limits,
                          const FailureTarget& target);

}  // namespace clutchopt::optimize
