// Fitting a curve form to force-travel data: Ceres (automatic differentiation, bounds,
// optional Huber/Cauchy loss) or, for a polynomial under squared loss, the exact QR
// solution (streamed, fit/row_block_qr.hpp) and under Huber loss the exact minimiser by
// Newton's method (fit/polynomial_huber.hpp); then standard errors and 95 % intervals (ceres::Covariance, or (AᵀA)⁻¹ for
// the linear case), RSS, RMSE, R², AIC, BIC, residuals, a confidence band, the travel
// ranges where the fitted force falls ("downward" regions) and warnings.
//
// Uncertainty: C = s² (JᵀJ)⁻¹ with s² = RSS/(n − p) under squared loss; under a robust
// loss Ceres's robustified Jacobian is used and s = 1.4826 · median |r| (robust scale).
// Interval = value ± t(0.975, n − p) · standard error; band the same on f(lp) with the
// delta method, var f = ∇f C ∇fᵀ.
#pragma once

#include <cstddef>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "fit/curve_form.hpp"
#include "fit/force_travel_data.hpp"

namespace clutchopt::fit {

struct LossOptions {
  std::string kind = "squared";  ///< squared, huber, cauchy
  double scale_N = 0.0;          ///< residual scale a [N] of the robust loss (> 0)
  std::string ToString() const;
};
/// "squared", "huber:SCALE_N", "cauchy:SCALE_N"; throws std::invalid_argument "'TEXT': why" (the caller names its key).
LossOptions ParseLoss(const std::string& text);

struct FitOptions {
  CurveFormOptions form;
  LossOptions loss;
  int max_iterations = 500;
  /// Solve with Ceres where a faster path is the default: polynomial Huber fits (the exact
  /// Newton path of fit/polynomial_huber.hpp) and nonlinear squared-loss fits (the
  /// streaming Levenberg-Marquardt method of fit/levenberg_marquardt.hpp); for validation
  /// and benchmarks.
  bool ceres_only = false;
};

struct FittedParameter {
  std::string name, unit, description;
  double value = 0.0;           ///< SI
  double standard_error = 0.0;  ///< SI; NaN when the covariance is unavailable
  double lower_95 = 0.0, upper_95 = 0.0;
  bool at_bound = false;
};

struct TravelRange {
  double from_m, to_m;
  double force_from_N, force_to_N;  ///< fitted force at the ends (from > to on a falling range)
};

struct Prediction {
  double force_N;
  double standard_error_N;  ///< of the fitted mean curve
  double slope_N_per_m;
};

struct FitResult {
  std::string form, description;
  std::vector<FittedParameter> parameters;   ///< reported, SI
  std::vector<FixedQuantity> fixed;          ///< not fitted, SI
  Eigen::MatrixXd covariance;                ///< of the reported parameters, SI
  std::size_t points = 0, free_parameters = 0;
  double rss = 0, rmse = 0, r_squared = 0, residual_scale_N = 0;
  double log_likelihood = 0, aic = 0, bic = 0;
  double t_quantile_95 = 0;
  std::string loss = "squared";
  std::string solver;            ///< "qr", "newton-huber" (poly, Huber loss), "levenberg-marquardt" (other forms, squared loss) or "ceres"
  bool converged = false;        ///< false also when the curve fits worse than the mean force (worse_than_mean)
  bool worse_than_mean = false;  ///< R^2 < 0: the curve misses the data by more than their mean does; no valid fit
  std::string status;            ///< solver report
  int iterations = 0;
  bool covariance_available = false;
  double condition_number = 0;           ///< of the scaled design matrix (poly) or of J (nonlinear)
  double raw_monomial_condition_number = std::numeric_limits<double>::quiet_NaN();  ///< poly: of the unscaled Vandermonde matrix in lp/1mm
  double travel_min_m = 0, travel_max_m = 0;
  std::vector<TravelRange> downward_regions;  ///< over the data range
  std::map<std::string, double> model_diaphragm;  ///< DiaphragmParams fields this fit sets (SI)
  std::vector<std::string> warnings;

  // For predictions (internal units of the form).
  std::shared_ptr<const CurveForm> curve;
  Eigen::VectorXd internal_values;
  Eigen::MatrixXd internal_covariance;

  /// Fitted force, its standard error and slope at travel [m].
  Prediction Predict(double at_travel_m) const;
  /// Fitted force [N] at travel [m] only (no gradient, no band): for many points.
  double Force(double at_travel_m) const { return curve->Force(internal_values.data(), at_travel_m * 1e3); }
  /// A warning text when travel is outside the data range, else empty.
  std::string RangeWarning(double at_travel_m) const;
};

/// Smallest span max − min of the forces a fit accepts [N]: below it the data carry no
/// curve (and forces near 1e-310 N would give NaN statistics).
inline constexpr double kMinimumForceSpan_N = 1e-6;

/// Fits one form to the data. Throws DataError (via data.file) when there are not more
/// points than free parameters, when a point is outside the physical ranges of
/// force_travel_data.hpp or the forces span less than kMinimumForceSpan_N, and when the
/// fit's parameters, covariance (if available) or statistics are not all finite (a fit
/// is then a failure, never "converged"); std::invalid_argument for bad options.
FitResult FitCurve(const ForceTravelData& data, const FitOptions& options);

/// What FitCurve refuses of the data and options before it fits, without fitting: points out
/// of range and forces that do not vary (DataError), an unusable form (std::invalid_argument)
/// and, unless `compare` (CompareForms skips a form it cannot fit), no more points than free
/// parameters (DataError). A study checks its [[fit]] sections so before its first case.
void CheckFitInputs(const ForceTravelData& data, const FitOptions& options, bool compare = false);

/// Ranges of [from, to] where a smooth force(travel) falls (dF/dlp < 0), merged, with
/// ends refined by bisection; ranges whose drop is below `minimum_drop_N` are ignored
/// (FitCurve uses 1e-4 of the fitted force range).
std::vector<TravelRange> FindDownwardRegions(const std::function<double(double)>& force, double from_m, double to_m,
                                             double minimum_drop_N, int grid_points = 2001);
/// The same with the grid's forces from one batch call forces(travel_m, n, force_N) (the
/// same numbers as `force` at those travels), which is much cheaper for a fitted form.
std::vector<TravelRange> FindDownwardRegions(const std::function<double(double)>& force,
                                             const std::function<void(const double*, std::size_t, double*)>& forces, double from_m,
                                             double to_m, double minimum_drop_N, int grid_points = 2001);

/// Model selection: every poly degree 1..10 (with and without intercept), exp-tanh and
/// almen-laszlo that has more points than parameters; fits that fail are skipped with a
/// note. Sorted by AIC.
struct ComparisonRow {
  std::string form, description;
  std::size_t free_parameters;
  double rss, rmse, r_squared, aic, bic, delta_aic, akaike_weight;
  bool converged;
  std::size_t downward_regions;
};
struct Comparison {
  std::vector<ComparisonRow> rows;
  std::vector<FitResult> fits;  ///< same order as rows
  std::vector<std::string> notes;
  std::size_t best_aic = 0, best_bic = 0;  ///< indices into rows
};
Comparison CompareForms(const ForceTravelData& data, const FitOptions& base);

}  // namespace clutchopt::fit
