#include "fit/fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <stdexcept>

#include <ceres/ceres.h>

#include "fit/curve_residuals.hpp"
#include "fit/levenberg_marquardt.hpp"
#include "fit/forms/polynomial_form.hpp"
#include "fit/polynomial_basis.hpp"
#include "fit/polynomial_huber.hpp"
#include "fit/row_block_qr.hpp"
#include "fit/statistics.hpp"

namespace clutchopt::fit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(double value, const char* format = "%.6g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

double ConditionNumber(const Eigen::MatrixXd& matrix) {
  if (matrix.cols() == 0) return 1.0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(matrix);
  const Eigen::VectorXd sigma = svd.singularValues();
  return sigma(sigma.size() - 1) > 0 ? sigma(0) / sigma(sigma.size() - 1) : std::numeric_limits<double>::infinity();
}

// The 2-norm condition number of a QR's triangular factor (only the upper triangle of
// `qr` is read), equal to that of the factored matrix.
double TriangularConditionNumber(const Eigen::MatrixXd& qr) {
  const Eigen::MatrixXd upper = qr.triangularView<Eigen::Upper>();
  return ConditionNumber(upper);
}

// Fills the rows and columns `free_index` of `unit_covariance` (p × p, zero at the fixed
// parameters) with (RᵀR)⁻¹ = R⁻¹ R⁻ᵀ of the free parameters, from the upper triangle of R
// (free × free) of a QR of their Jacobian; true when `unit_covariance` is all finite.
bool FillFreeCovariance(const Eigen::MatrixXd& r_factor, const std::vector<Eigen::Index>& free_index,
                        Eigen::MatrixXd& unit_covariance) {
  const std::size_t free = free_index.size();
  const Eigen::MatrixXd r_inverse = r_factor.triangularView<Eigen::Upper>().solve(
      Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(free), static_cast<Eigen::Index>(free)));
  const Eigen::MatrixXd free_covariance = r_inverse * r_inverse.transpose();
  for (std::size_t row = 0; row < free; ++row)
    for (std::size_t column = 0; column < free; ++column)
      unit_covariance(free_index[row], free_index[column]) =
          free_covariance(static_cast<Eigen::Index>(row), static_cast<Eigen::Index>(column));
  return unit_covariance.allFinite();
}

// Condition number of the weighted raw Vandermonde matrix V (columns x^k, k from 0, or from
// 1 without intercept) of a polynomial fit, NaN for other forms, from any F with AᵀA = FᵀF
// where A = V M is the solved Chebyshev design and M the basis's monomial map (without its
// zero x^0 row when there is no intercept; upper triangular): V = A M⁻¹ has the singular
// values of F M⁻¹ (p × p), so no n × p Vandermonde matrix is built and no power taken.
double RawMonomialConditionNumber(const CurveForm& form, const Eigen::MatrixXd& factor) {
  const auto* polynomial = dynamic_cast<const PolynomialForm*>(&form);
  if (!polynomial) return kNaN;
  const PolynomialBasis& basis = polynomial->basis();
  const Eigen::MatrixXd map = basis.MonomialMap();
  const Eigen::MatrixXd square = basis.intercept ? map : Eigen::MatrixXd(map.bottomRows(map.rows() - 1));
  // X = F M⁻¹  ⇔  Mᵀ Xᵀ = Fᵀ (Mᵀ lower triangular).
  const Eigen::MatrixXd transposed = square.transpose().triangularView<Eigen::Lower>().solve(factor.transpose());
  return ConditionNumber(transposed.transpose());
}

// Starting values of the nonlinear and robust fits use at most this many points [1].
constexpr std::size_t kGuessPoints = 256;

// Extremum of f on [a, b] by golden-section search (sign = +1 maximum, −1 minimum).
double GoldenSection(const std::function<double(double)>& f, double a, double b, double sign) {
  const double ratio = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - ratio * (b - a), d = a + ratio * (b - a);
  double fc = sign * f(c), fd = sign * f(d);
  for (int i = 0; i < 200 && b - a > 1e-13 * (1.0 + std::fabs(a) + std::fabs(b)); ++i) {
    if (fc > fd) {
      b = d, d = c, fd = fc;
      c = b - ratio * (b - a), fc = sign * f(c);
    } else {
      a = c, c = d, fc = fd;
      d = a + ratio * (b - a), fd = sign * f(d);
    }
  }
  return 0.5 * (a + b);
}

// DataError when a point is outside the physical ranges of fit/force_travel_data.hpp (data
// built in code bypass the CSV reader's checks) or the forces do not vary.
void CheckData(const ForceTravelData& data) {
  // One branch-free pass first (every point is checked; NaN fails every comparison); the
  // loop that names the offending line only runs when some point is out of range.
  bool inside = true;
  for (std::size_t i = 0; inside && i < data.size();) {
    const std::size_t end = std::min(data.size(), i + 1024);
    bool block = true;
    for (; i < end; ++i)
      block &= (data.travel_m[i] >= 0.0) & (data.travel_m[i] <= kMaximumTravel_m) & (std::fabs(data.force_N[i]) <= kMaximumForce_N) &
               (data.weight[i] > 0.0) & (data.weight[i] <= kMaximumWeight);
    inside = block;
  }
  auto where = [&](std::size_t i) { return data.file + ":" + std::to_string(i < data.line.size() ? data.line[i] : 0) + ": "; };
  for (std::size_t i = 0; !inside && i < data.size(); ++i) {
    if (!(data.travel_m[i] >= 0.0 && data.travel_m[i] <= kMaximumTravel_m))
      throw DataError(where(i) + "travel " + Format(data.travel_m[i]) + " m is outside the allowed range 0..1 m");
    if (!(std::fabs(data.force_N[i]) <= kMaximumForce_N))
      throw DataError(where(i) + "force " + Format(data.force_N[i]) + " N is outside the allowed range -1e+08..1e+08 N");
    if (!(data.weight[i] > 0.0 && data.weight[i] <= kMaximumWeight))
      throw DataError(where(i) + "weight " + Format(data.weight[i]) + " is outside the allowed range (0, 1e+12]");
  }
  const auto [low, high] = std::minmax_element(data.force_N.begin(), data.force_N.end());
  if (!(*high - *low >= kMinimumForceSpan_N))
    throw DataError(where(0) + (data.force_column.empty() ? std::string("force") : data.force_column) + ": the forces span only " + Format(*high - *low) + " N (" + Format(*low) + " to " +
                    Format(*high) + " N); allowed: a force span of at least " + Format(kMinimumForceSpan_N) +
                    " N (a curve needs forces that vary; check the column's unit)");
}

// DataError unless every reported number of the fit is finite: a fit with a NaN or an
// infinity in its parameters, covariance or statistics is a failure, never "converged".
void CheckFinite(const FitResult& fit, const ForceTravelData& data) {
  auto fail = [&](const std::string& what, double value) {
    throw DataError(data.file + ":" + std::to_string(data.line.empty() ? 0 : data.line.front()) + ": " +
                    (data.force_column.empty() ? std::string("force") : data.force_column) +
                    ": the " + fit.description + " fit gives " + what + " = " + Format(value) +
                    ", not finite; allowed: finite parameters, covariance and statistics (check the scale of the data)");
  };
  for (const auto& parameter : fit.parameters) {
    if (!std::isfinite(parameter.value)) fail(parameter.name, parameter.value);
    if (fit.covariance_available && !std::isfinite(parameter.standard_error)) fail("the standard error of " + parameter.name, parameter.standard_error);
  }
  if (fit.covariance_available)
    for (Eigen::Index i = 0; i < fit.covariance.size(); ++i)
      if (!std::isfinite(fit.covariance.data()[i])) fail("a covariance entry", fit.covariance.data()[i]);
  const std::pair<const char*, double> statistics[] = {{"rss_N2", fit.rss},
                                                       {"rmse_N", fit.rmse},
                                                       {"r_squared", fit.r_squared},
                                                       {"residual_scale_N", fit.residual_scale_N},
                                                       {"log_likelihood", fit.log_likelihood},
                                                       {"aic", fit.aic},
                                                       {"bic", fit.bic},
                                                       {"t_quantile_95", fit.t_quantile_95}};
  for (const auto& [name, value] : statistics)
    if (!std::isfinite(value)) fail(name, value);
  for (const auto& [name, value] : fit.model_diaphragm)
    if (!std::isfinite(value)) fail("model_diaphragm." + name, value);
  for (const auto& region : fit.downward_regions)
    for (double value : {region.from_m, region.to_m, region.force_from_N, region.force_to_N})
      if (!std::isfinite(value)) fail("a downward region", value);
}

// DataError unless the data have more points than the form has free parameters.
void CheckPointCount(const ForceTravelData& data, const CurveForm& form) {
  std::size_t free = 0;
  for (const auto& parameter : form.Parameters()) free += parameter.fixed ? 0 : 1;
  if (data.size() <= free)
    throw DataError(data.file + ": " + std::to_string(data.size()) + " data points for the " + std::to_string(free) +
                    " free parameters of the " + form.Description() + " fit; need more points than parameters");
}

}  // namespace

void CheckFitInputs(const ForceTravelData& data, const FitOptions& options, bool compare) {
  CheckData(data);
  if (compare) return;  // each form is tried; one that cannot be fitted is skipped
  const auto [travel_low, travel_high] = std::minmax_element(data.travel_m.begin(), data.travel_m.end());
  CheckPointCount(data, *MakeCurveForm(options.form, *travel_low * 1e3, *travel_high * 1e3));
}

std::string LossOptions::ToString() const { return kind == "squared" ? kind : kind + ":" + Format(scale_N, "%.17g"); }

LossOptions ParseLoss(const std::string& text) {
  LossOptions loss;
  if (text.empty() || text == "squared" || text == "none") return loss;
  const auto colon = text.find(':');
  loss.kind = text.substr(0, colon);
  if (loss.kind != "huber" && loss.kind != "cauchy")
    throw std::invalid_argument("'" + text + "': expected squared, huber:SCALE_N or cauchy:SCALE_N");
  if (colon == std::string::npos)
    throw std::invalid_argument("'" + text + "': give the residual scale in N, e.g. " + loss.kind + ":20");
  const std::string number = text.substr(colon + 1);
  // A plain decimal only: strtod alone would also read hex ("0x10") and "infinity".
  if (number.find_first_not_of("0123456789.eE+-") != std::string::npos)
    throw std::invalid_argument("'" + text + "': scale '" + number + "' must be a plain decimal number > 0 (N)");
  char* end = nullptr;
  loss.scale_N = std::strtod(number.c_str(), &end);
  if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(loss.scale_N) || !(loss.scale_N > 0))
    throw std::invalid_argument("'" + text + "': scale '" + number + "' must be a finite number > 0 (N)");
  return loss;
}

Prediction FitResult::Predict(double at_travel_m) const {
  const double x = at_travel_m * 1e3;
  const auto p = static_cast<std::size_t>(internal_values.size());
  std::vector<double> gradient(p);
  const double force = curve->ForceAndGradient(internal_values.data(), x, gradient.data());
  const Eigen::Map<const Eigen::VectorXd> g(gradient.data(), static_cast<Eigen::Index>(p));
  const double variance = covariance_available ? g.dot(internal_covariance * g) : kNaN;
  const double h = 1e-6 * std::max(travel_max_m - travel_min_m, 1e-9) * 1e3;  // mm
  const double slope = (curve->Force(internal_values.data(), x + h) - curve->Force(internal_values.data(), x - h)) / (2.0 * h) * 1e3;
  return {force, std::sqrt(std::max(variance, 0.0)), slope};
}

std::string FitResult::RangeWarning(double at_travel_m) const {
  const double tolerance = 1e-9 * (travel_max_m - travel_min_m);
  if (at_travel_m >= travel_min_m - tolerance && at_travel_m <= travel_max_m + tolerance) return "";
  return "travel " + Format(at_travel_m * 1e3) + " mm is outside the fitted data range [" + Format(travel_min_m * 1e3) + ", " +
         Format(travel_max_m * 1e3) + "] mm of the " + description + " fit: the curve is extrapolated there";
}

std::vector<TravelRange> FindDownwardRegions(const std::function<double(double)>& force, double from_m, double to_m,
                                             double minimum_drop_N, int grid_points) {
  return FindDownwardRegions(
      force, [&](const double* travel_m, std::size_t n, double* force_N) {
        for (std::size_t i = 0; i < n; ++i) force_N[i] = force(travel_m[i]);
      },
      from_m, to_m, minimum_drop_N, grid_points);
}

std::vector<TravelRange> FindDownwardRegions(const std::function<double(double)>& force,
                                             const std::function<void(const double*, std::size_t, double*)>& forces, double from_m,
                                             double to_m, double minimum_drop_N, int grid_points) {
  std::vector<double> x(static_cast<std::size_t>(grid_points)), f(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = from_m + (to_m - from_m) * static_cast<double>(i) / static_cast<double>(grid_points - 1);
  forces(x.data(), x.size(), f.data());
  std::vector<TravelRange> regions;
  std::size_t i = 0;
  while (i + 1 < x.size()) {
    if (!(f[i + 1] < f[i])) {
      ++i;
      continue;
    }
    std::size_t j = i + 1;
    while (j + 1 < x.size() && f[j + 1] < f[j]) ++j;
    // The local maximum lies within one grid step of x[i], the minimum of x[j].
    const double start = i == 0 ? x[0] : GoldenSection(force, x[i - 1], x[i + 1], +1.0);
    const double end = j + 1 == x.size() ? x[j] : GoldenSection(force, x[j - 1], x[j + 1], -1.0);
    const TravelRange region{start, end, force(start), force(end)};
    if (region.force_from_N - region.force_to_N > minimum_drop_N) regions.push_back(region);
    i = j;
  }
  return regions;
}

FitResult FitCurve(const ForceTravelData& data, const FitOptions& options) {
  CheckData(data);
  const std::size_t n = data.size();
  const std::vector<double>& y = data.force_N;
  const std::vector<double>& w = data.weight;
  const bool unit_weights = std::all_of(w.begin(), w.end(), [](double weight) { return weight == 1.0; });
  auto root_weight = [&](std::size_t i) { return unit_weights ? 1.0 : std::sqrt(w[i]); };  // sqrt(1) = 1 exactly
  // Travel in mm: x_i = 1e3 travel_i (monotone rounding: the extremes of x are 1e3 × those of the travel).
  const auto [travel_low, travel_high] = std::minmax_element(data.travel_m.begin(), data.travel_m.end());
  std::shared_ptr<const CurveForm> form = MakeCurveForm(options.form, *travel_low * 1e3, *travel_high * 1e3);
  const bool robust = options.loss.kind != "squared";
  // A polynomial under squared loss is solved exactly, a block of rows at a time (below);
  // its basis evaluates φ_j(x_i) by whole columns, which the fitted forces and the downward
  // regions' grid use too (the same numbers as Force, bit for bit). Every other fit goes to
  // Ceres and needs the travels in mm and sqrt(w) of all points.
  const auto* polynomial = dynamic_cast<const PolynomialForm*>(form.get());
  // A polynomial under Huber loss is solved exactly too, by Newton's method from the
  // squared-loss fit (fit/polynomial_huber.hpp); Ceres when that fails or is asked for.
  const bool exact_huber = polynomial && options.loss.kind == "huber" && !options.ceres_only;
  const bool exact_linear = polynomial && (!robust || exact_huber);
  // Any other form under squared loss: the streaming Levenberg-Marquardt method
  // (fit/levenberg_marquardt.hpp), which holds no array of n points; Ceres when it does
  // not converge, or when asked for.
  const bool streaming_nonlinear = !polynomial && !robust && !options.ceres_only;
  std::vector<double> x, sqrt_w;
  auto point_vectors = [&] {
    if (!x.empty()) return;
    x.resize(n), sqrt_w.resize(n);
    for (std::size_t i = 0; i < n; ++i) x[i] = data.travel_m[i] * 1e3, sqrt_w[i] = root_weight(i);
  };
  if (!exact_linear && !streaming_nonlinear) point_vectors();
  constexpr std::size_t kBlockRows = RowBlockQr::kBlockRows;
  auto travel_block_mm = [&](std::size_t start, std::size_t m, double* block_mm) {
    for (std::size_t i = 0; i < m; ++i) block_mm[i] = data.travel_m[start + i] * 1e3;
  };
  const auto specs = form->Parameters();
  const std::size_t p = specs.size();
  std::vector<Eigen::Index> free_index;  // internal index of each free parameter
  for (std::size_t k = 0; k < p; ++k)
    if (!specs[k].fixed) free_index.push_back(static_cast<Eigen::Index>(k));
  const std::size_t free = free_index.size();
  CheckPointCount(data, *form);

  FitResult result;
  result.form = form->Name();
  result.description = form->Description();
  result.fixed = form->FixedQuantities();
  result.points = n;
  result.free_parameters = free;
  result.loss = options.loss.ToString();
  result.travel_min_m = *travel_low;
  result.travel_max_m = *travel_high;

  // Forces and the weighted Jacobian of the free parameters, n × free, at `at` (one batch
  // call of the form); `forces` receives f(x_i).
  std::vector<double> forces, gradients;
  auto weighted_jacobian = [&](const std::vector<double>& at) {
    forces.resize(n), gradients.resize(n * p);
    form->ForcesAndJacobian(at.data(), x.data(), n, forces.data(), gradients.data());
    Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(free));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t column = 0; column < free; ++column)
        jacobian(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(column)) =
            sqrt_w[i] * gradients[i * p + static_cast<std::size_t>(free_index[column])];
    return jacobian;
  };

  std::vector<double> params(p, 0.0);
  Eigen::MatrixXd unit_covariance = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  bool solved = false;
  bool huber_covariance = false;  // the exact Huber fit's covariance, from the statistics pass
  bool streamed_covariance = false;  // the streaming fit's covariance, from the statistics pass
  if (exact_linear) {
    // Exact weighted linear least squares (p free parameters, none fixed; no starting
    // values): the rows [sqrt(w_i) φ(x_i), sqrt(w_i) y_i] stream through a row-block
    // Householder QR (fit/row_block_qr.hpp) — no n × p matrix is built — and the small
    // p × p problem R_A b = r_b is solved by SolveLinearLeastSquares (column-pivoted QR of
    // R_A, its rank, and the condition number and (AᵀA)⁻¹ from the SVD of the p × p factor:
    // R_A has the singular values of the weighted design matrix A, as RᵀR = AᵀA).
    RowBlockQr qr(p + 1);
    std::vector<double> block((p + 1) * kBlockRows), block_mm(kBlockRows);
    for (std::size_t start = 0; start < n; start += kBlockRows) {
      const std::size_t m = std::min(kBlockRows, n - start);
      travel_block_mm(start, m, block_mm.data());
      polynomial->basis().Columns(block_mm.data(), m, block.data(), m);
      if (!unit_weights)
        for (std::size_t j = 0; j < p; ++j)
          for (std::size_t i = 0; i < m; ++i) block[j * m + i] *= root_weight(start + i);
      for (std::size_t i = 0; i < m; ++i) block[p * m + i] = root_weight(start + i) * y[start + i];
      qr.AddRows(block.data(), m);
    }
    const auto q = static_cast<Eigen::Index>(p);
    const LinearLeastSquares solution = SolveLinearLeastSquares(qr.R().topLeftCorner(q, q), qr.R().col(q).head(q));
    for (std::size_t k = 0; k < p; ++k) params[k] = solution.solution(static_cast<Eigen::Index>(k));
    result.condition_number = solution.condition_number;
    result.raw_monomial_condition_number = RawMonomialConditionNumber(*form, solution.normal_factor);
    if (!robust) {
      unit_covariance = solution.inverse_normal_matrix;
      result.solver = "qr";
      result.converged = solution.rank == static_cast<int>(p);
      result.covariance_available = result.converged && std::isfinite(solution.condition_number);
      result.status = "exact weighted least squares, Householder QR by row blocks then column-pivoted QR of R, rank " +
                      std::to_string(solution.rank) + " of " + std::to_string(p);
      solved = true;
    } else if (solution.rank == static_cast<int>(p)) {
      // AᵀA of every point = R_AᵀR_A of the squared-loss factor: the Newton iterations'
      // first Hessian before their outliers are taken out.
      const Eigen::MatrixXd factor = qr.R().topLeftCorner(q, q).triangularView<Eigen::Upper>();
      const PolynomialHuberFit huber = FitPolynomialHuber(polynomial->basis(), data.travel_m, y, w, unit_weights, options.loss.scale_N,
                                                          params, factor.transpose() * factor, options.max_iterations);
      if (huber.converged) {
        params = huber.coefficients;
        result.solver = "newton-huber";
        result.converged = true;
        result.iterations = huber.iterations;
        result.status = "exact Huber minimiser: Newton's method on the inlier/outlier sets from the squared-loss fit, " +
                        std::to_string(huber.iterations) + " passes";
        // Covariance as for Ceres's fits below, (JᵀJ)⁻¹ of the robustified Jacobian when
        // the plain one is well conditioned: its factor from the statistics pass below.
        huber_covariance = result.condition_number < 1e7;
        solved = true;
      }
    }
  }
  if (!solved) {
    // Starting values from at most kGuessPoints points (a stride through the rows): a
    // starting value needs the curve's shape, not every point.
    const std::size_t stride = (n + kGuessPoints - 1) / kGuessPoints;
    std::vector<double> guess_x, guess_y, guess_w;
    for (std::size_t i = 0; i < n; i += stride)
      guess_x.push_back(data.travel_m[i] * 1e3), guess_y.push_back(y[i]), guess_w.push_back(w[i]);
    params = form->InitialGuess(guess_x, guess_y, guess_w);
    for (std::size_t i = 0; i < p; ++i)
      if (!specs[i].fixed) params[i] = std::clamp(params[i], specs[i].lower, specs[i].upper);
    if (streaming_nonlinear) {
      const StreamedPoints points{data.travel_m.data(), y.data(), unit_weights ? nullptr : w.data(), n};
      const LevenbergMarquardtFit streamed = FitLevenbergMarquardt(*form, specs, points, params, options.max_iterations);
      if (streamed.converged) {
        params = streamed.parameters;
        result.solver = "levenberg-marquardt";
        result.converged = true;
        result.iterations = streamed.iterations;
        char report[200];
        std::snprintf(report, sizeof report,
                      "bounded Levenberg-Marquardt, streaming: %d iterations, %d passes, initial cost %.6e, final cost %.6e, %s",
                      streamed.iterations, streamed.passes, streamed.initial_cost, streamed.final_cost,
                      streamed.termination.c_str());
        result.status = report;
        streamed_covariance = true;  // condition number and covariance from the statistics pass
        solved = true;
      }
    }
  }
  if (!solved) {
    point_vectors();

    std::unique_ptr<ceres::LossFunction> loss;
    if (options.loss.kind == "huber") loss = std::make_unique<ceres::HuberLoss>(options.loss.scale_N);
    if (options.loss.kind == "cauchy") loss = std::make_unique<ceres::CauchyLoss>(options.loss.scale_N);
    ceres::Problem problem;
    problem.AddResidualBlock(new CurveResiduals(*form, x, y, sqrt_w, loss.get()), nullptr, params.data());
    std::vector<int> fixed_indices;
    for (std::size_t k = 0; k < p; ++k) {
      if (specs[k].fixed) {
        fixed_indices.push_back(static_cast<int>(k));
        continue;
      }
      if (std::isfinite(specs[k].lower)) problem.SetParameterLowerBound(params.data(), static_cast<int>(k), specs[k].lower);
      if (std::isfinite(specs[k].upper)) problem.SetParameterUpperBound(params.data(), static_cast<int>(k), specs[k].upper);
    }
    if (!fixed_indices.empty()) problem.SetManifold(params.data(), new ceres::SubsetManifold(static_cast<int>(p), fixed_indices));
    ceres::Solver::Options solver_options;
    solver_options.linear_solver_type = ceres::DENSE_QR;
    solver_options.max_num_iterations = options.max_iterations;
    solver_options.function_tolerance = 1e-14;
    solver_options.parameter_tolerance = 1e-12;
    solver_options.gradient_tolerance = 1e-14;
    solver_options.num_threads = 1;
    // No projected line search after each trust-region step (Ceres's default for bounded
    // problems): it costs two more Jacobian evaluations per iteration, and the bounds are
    // enforced by the projection of every step anyway; only the iterates change.
    solver_options.max_num_line_search_step_size_iterations = 0;
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    result.solver = "ceres";
    result.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
    result.status = summary.BriefReport();
    result.iterations = static_cast<int>(summary.iterations.size()) - 1;

    // Covariance (JᵀJ)⁻¹ of the free parameters from the QR of the Jacobian, J robustified
    // as Ceres does (rows × sqrt ρ'(r²), its Corrector where ρ'' <= 0, true of Huber and
    // Cauchy) — what ceres::Covariance computed from one block per point. Rank check first:
    // JᵀJ is singular to working precision when cond(J)² > 1e14.
    Eigen::MatrixXd jacobian = weighted_jacobian(params);
    const Eigen::HouseholderQR<Eigen::MatrixXd> plain(jacobian);
    result.condition_number = TriangularConditionNumber(plain.matrixQR().topRows(static_cast<Eigen::Index>(free)));
    if (free == p)  // a polynomial under a robust loss: A = J, AᵀA = RᵀR
      result.raw_monomial_condition_number = RawMonomialConditionNumber(
          *form, plain.matrixQR().topRows(static_cast<Eigen::Index>(free)).triangularView<Eigen::Upper>().toDenseMatrix());
    if (summary.IsSolutionUsable() && result.condition_number < 1e7) {
      Eigen::MatrixXd r_factor = plain.matrixQR().topRows(static_cast<Eigen::Index>(free)).triangularView<Eigen::Upper>();
      if (robust) {
        for (std::size_t i = 0; i < n; ++i) {
          const double residual = sqrt_w[i] * (y[i] - forces[i]);
          double rho[3];
          loss->Evaluate(residual * residual, rho);
          jacobian.row(static_cast<Eigen::Index>(i)) *= std::sqrt(rho[1]);
        }
        const Eigen::HouseholderQR<Eigen::MatrixXd> robustified(jacobian);
        r_factor = robustified.matrixQR().topRows(static_cast<Eigen::Index>(free)).triangularView<Eigen::Upper>();
      }
      result.covariance_available = FillFreeCovariance(r_factor, free_index, unit_covariance);
    }
  }

  // Residuals and goodness of fit (weighted), a block of points at a time: the fitted
  // forces and residuals are not kept (the per-point arrays of the result were ~0.5 MB per
  // 10 000-point fit, which glibc returned to the kernel and page-faulted again on every
  // call; studies/kinds/fit_section.cpp computes what points.csv needs from the curve).
  std::vector<double> fitted_block(kBlockRows), scaled;  // scaled: sqrt(w) |residual| of every point, robust fits only
  std::vector<double> basis_block, block_mm;
  // The exact Huber fit's robustified Jacobian goes through a row-block QR in the same pass.
  RowBlockQr robustified_qr(p);
  std::vector<double> robustified_rows(huber_covariance ? p * kBlockRows : 0), root_block(huber_covariance ? kBlockRows : 0);
  if (robust) scaled.resize(n);
  if (polynomial) basis_block.resize(p * kBlockRows), block_mm.resize(kBlockRows);
  if (!polynomial) block_mm.resize(kBlockRows);
  // The streaming fit's weighted Jacobian of the free parameters at the minimiser goes
  // through a row-block QR in the same pass (its R: condition number and covariance).
  RowBlockQr streamed_qr(free);
  std::vector<double> jacobian_block(streamed_covariance ? p * kBlockRows : 0),
      streamed_rows(streamed_covariance ? free * kBlockRows : 0);
  // f(x_i) for i in [start, start + m), m <= kBlockRows; polynomials as Σ_j b_j φ_j(x_i) in
  // the order of PolynomialForm::Force (same bits); other forms by one call of the form per
  // block (the values of one call for all points, bit for bit), with the Jacobian for the
  // streaming fit's QR when `with_qr`.
  auto fitted_forces = [&](std::size_t start, std::size_t m, bool with_qr = false) -> const double* {
    if (!polynomial) {
      travel_block_mm(start, m, block_mm.data());
      form->ForcesAndJacobian(params.data(), block_mm.data(), m, fitted_block.data(), with_qr ? jacobian_block.data() : nullptr);
      if (with_qr) {
        for (std::size_t column = 0; column < free; ++column)
          for (std::size_t i = 0; i < m; ++i)
            streamed_rows[column * m + i] = root_weight(start + i) * jacobian_block[i * p + static_cast<std::size_t>(free_index[column])];
        streamed_qr.AddRows(streamed_rows.data(), m);
      }
      return fitted_block.data();
    }
    travel_block_mm(start, m, block_mm.data());
    polynomial->basis().Columns(block_mm.data(), m, basis_block.data(), m);
    double* fitted = fitted_block.data();
    for (std::size_t i = 0; i < m; ++i) fitted[i] = 0.0;
    for (std::size_t j = 0; j < p; ++j)
      for (std::size_t i = 0; i < m; ++i) fitted[i] += basis_block[j * m + i] * params[j];
    return fitted;
  };
  // |residual| × sqrt(w): the robust scale's median and the outlier count.
  auto scaled_abs = [&](std::size_t i, double residual) { return root_weight(i) * std::fabs(residual); };
  double rss = 0, sum_w = 0, sum_wy = 0, sum_log_w = 0, largest_scaled = 0;
  double force_min = std::numeric_limits<double>::infinity(), force_max = -std::numeric_limits<double>::infinity();
  for (std::size_t start = 0; start < n; start += kBlockRows) {
    const std::size_t m = std::min(kBlockRows, n - start);
    const double* fitted = fitted_forces(start, m, streamed_covariance);
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t i = start + k;
      const double residual = y[i] - fitted[k];
      rss += w[i] * residual * residual;
      sum_w += w[i], sum_wy += w[i] * y[i];
      force_min = std::min(force_min, fitted[k]), force_max = std::max(force_max, fitted[k]);
      const double magnitude = scaled_abs(i, residual);
      largest_scaled = std::max(largest_scaled, magnitude);
      if (robust) scaled[i] = magnitude;
    }
    if (huber_covariance) {
      for (std::size_t k = 0; k < m; ++k) root_block[k] = root_weight(start + k);
      AddRobustifiedRows(basis_block.data(), p, m, scaled.data() + start, root_block.data(), options.loss.scale_N, robustified_rows.data(),
                         robustified_qr);
    }
  }
  if (streamed_covariance) {
    // As for Ceres's fits above: the condition number of J from its R, and (RᵀR)⁻¹ of the
    // free parameters when J is well conditioned.
    result.condition_number = TriangularConditionNumber(streamed_qr.R());
    if (result.condition_number < 1e7) {
      result.covariance_available = FillFreeCovariance(streamed_qr.R(), free_index, unit_covariance);
    }
  }
  if (huber_covariance) {
    const Eigen::MatrixXd r_inverse = robustified_qr.R().triangularView<Eigen::Upper>().solve(
        Eigen::MatrixXd::Identity(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p)));
    unit_covariance = r_inverse * r_inverse.transpose();
    result.covariance_available = unit_covariance.allFinite();
  }
  if (!unit_weights)
    for (std::size_t i = 0; i < n; ++i) sum_log_w += std::log(w[i]);
  const double mean = sum_wy / sum_w;
  double tss = 0;
  for (std::size_t i = 0; i < n; ++i) tss += w[i] * (y[i] - mean) * (y[i] - mean);
  const double dof = static_cast<double>(n - free);
  result.rss = rss;
  result.rmse = std::sqrt(rss / sum_w);
  result.r_squared = tss > 0 ? 1.0 - rss / tss : kNaN;
  // Points with |residual| > 4 residual scales.
  std::size_t outliers = 0;
  if (robust) {
    result.residual_scale_N = 1.482602218505602 * MedianOfMagnitudes(scaled);
    for (const double magnitude : scaled) outliers += magnitude > 4.0 * result.residual_scale_N ? 1 : 0;
  } else {
    result.residual_scale_N = std::sqrt(rss / dof);
    // A second pass only when some point can be one (the largest is above the bound).
    if (largest_scaled > 4.0 * result.residual_scale_N)
      for (std::size_t start = 0; start < n; start += kBlockRows) {
        const std::size_t m = std::min(kBlockRows, n - start);
        const double* fitted = fitted_forces(start, m);
        for (std::size_t k = 0; k < m; ++k) outliers += scaled_abs(start + k, y[start + k] - fitted[k]) > 4.0 * result.residual_scale_N ? 1 : 0;
      }
  }
  const InformationCriteria criteria = ComputeInformationCriteria(rss, n, free, sum_log_w);
  result.log_likelihood = criteria.log_likelihood;
  result.aic = criteria.aic;
  result.bic = criteria.bic;
  result.t_quantile_95 = StudentTQuantile(0.975, dof);

  // Parameters with standard errors and intervals.
  result.curve = form;
  result.internal_values = Eigen::Map<const Eigen::VectorXd>(params.data(), static_cast<Eigen::Index>(p));
  result.internal_covariance = result.residual_scale_N * result.residual_scale_N * unit_covariance;
  if (!result.covariance_available) result.internal_covariance.setConstant(kNaN);
  const Eigen::VectorXd reported = form->Report(result.internal_values);
  const Eigen::MatrixXd report_jacobian = form->ReportJacobian(result.internal_values);
  result.covariance = report_jacobian * result.internal_covariance * report_jacobian.transpose();
  const auto reported_specs = form->ReportedParameters();
  for (std::size_t k = 0; k < reported_specs.size(); ++k) {
    FittedParameter parameter;
    parameter.name = reported_specs[k].name;
    parameter.unit = reported_specs[k].unit;
    parameter.description = reported_specs[k].description;
    parameter.value = reported(static_cast<Eigen::Index>(k));
    parameter.standard_error = std::sqrt(result.covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)));
    parameter.lower_95 = parameter.value - result.t_quantile_95 * parameter.standard_error;
    parameter.upper_95 = parameter.value + result.t_quantile_95 * parameter.standard_error;
    result.parameters.push_back(parameter);
  }
  if (!form->IsLinear()) {
    std::size_t reported_index = 0;
    for (std::size_t k = 0; k < p; ++k) {
      if (specs[k].fixed) continue;
      const double tolerance = 1e-7 * (1.0 + std::fabs(params[k]));
      if (std::fabs(params[k] - specs[k].lower) < tolerance || std::fabs(params[k] - specs[k].upper) < tolerance) {
        result.parameters[reported_index].at_bound = true;
        result.warnings.push_back(specs[k].name + " ended at its bound [" + Format(specs[k].lower * specs[k].internal_to_si) +
                                  ", " + Format(specs[k].upper * specs[k].internal_to_si) + "] " + specs[k].unit +
                                  ": the form may not suit these data; its interval is not meaningful");
      }
      ++reported_index;
    }
  }

  // The model's view of the fit, and its range of validity.
  result.model_diaphragm = form->ModelDiaphragm(result.internal_values);
  result.model_diaphragm["valid_travel_max"] = result.travel_max_m;

  std::vector<double> grid_mm;
  result.downward_regions = FindDownwardRegions(
      [&](double travel) { return form->Force(params.data(), travel * 1e3); },
      [&](const double* travel_m, std::size_t count, double* force_N) {
        grid_mm.resize(count);
        for (std::size_t i = 0; i < count; ++i) grid_mm[i] = travel_m[i] * 1e3;
        if (!polynomial) return form->ForcesAndJacobian(params.data(), grid_mm.data(), count, force_N, nullptr);
        // A block of grid points at a time (the basis of all 2001 would be 80 KB more per fit).
        for (std::size_t start = 0; start < count; start += kBlockRows) {
          const std::size_t m = std::min(kBlockRows, count - start);
          polynomial->basis().Columns(grid_mm.data() + start, m, basis_block.data(), m);
          double* force = force_N + start;
          for (std::size_t i = 0; i < m; ++i) force[i] = 0.0;
          for (std::size_t j = 0; j < p; ++j)
            for (std::size_t i = 0; i < m; ++i) force[i] += basis_block[j * m + i] * params[j];
        }
      },
      result.travel_min_m, result.travel_max_m, 1e-4 * (force_max - force_min + 1.0));

  if (result.raw_monomial_condition_number > 1e12)
    result.warnings.push_back("the monomial coefficients c_k (the model's form of eq. 15) are badly conditioned here "
                              "(condition number " + Format(result.raw_monomial_condition_number, "%.3g") +
                              " of the raw Vandermonde matrix): the fit itself is solved in a scaled Chebyshev basis, "
                              "but c_k reproduce the curve only with all their digits and their intervals are strongly correlated");

  // A curve that misses the data by more than their weighted mean force does (R^2 < 0, e.g.
  // eq. 15 without intercept on forces far from 0 N) is no fit, whatever the solver reports:
  // never "converged", so that no study takes it as a diaphragm (a finite R^2 is checked below).
  if (result.converged && result.r_squared < 0.0) {
    result.converged = false;
    result.worse_than_mean = true;
  }

  // Warnings.
  if (result.worse_than_mean)
    result.warnings.push_back("the curve fits worse than the data's mean force (R^2 = " + Format(result.r_squared, "%.6g") +
                              " < 0): not a valid fit; try another curve form, --intercept or another degree");
  else if (!result.converged)
    result.warnings.push_back("the solver did not converge: " + result.status);
  if (!result.covariance_available)
    result.warnings.push_back("the covariance is unavailable (Jacobian condition number " + Format(result.condition_number, "%.3g") +
                              ": some parameter is not determined by these data, e.g. a gate gain at its bound): "
                              "standard errors are null");
  if (result.travel_min_m > 0.02 * result.travel_max_m)
    result.warnings.push_back("the data start at " + Format(result.travel_min_m * 1e3) +
                              " mm: the model evaluates the curve from lp = 0, which is extrapolation below that");
  result.warnings.push_back("valid only on the data range [" + Format(result.travel_min_m * 1e3) + ", " +
                            Format(result.travel_max_m * 1e3) + "] mm; the model gets valid_travel_max = " +
                            Format(result.travel_max_m * 1e3) + " mm");
  if (outliers > 0)
    result.warnings.push_back(std::to_string(outliers) + " point(s) have |residual| > 4 residual scales (" +
                              Format(4.0 * result.residual_scale_N) + " N): outliers?" +
                              (robust ? "" : " consider --loss huber:SCALE_N"));
  CheckFinite(result, data);
  return result;
}

Comparison CompareForms(const ForceTravelData& data, const FitOptions& base) {
  Comparison comparison;
  std::vector<FitOptions> candidates;
  for (int intercept = 0; intercept <= 1; ++intercept)
    for (int degree = 1; degree <= 10; ++degree) {
      FitOptions o = base;
      o.form.form = "poly", o.form.degree = degree, o.form.intercept = intercept == 1;
      candidates.push_back(o);
    }
  for (const char* name : {"exp-tanh", "almen-laszlo"}) {
    FitOptions o = base;
    o.form.form = name;
    candidates.push_back(o);
  }
  for (const auto& candidate : candidates) {
    try {
      comparison.fits.push_back(FitCurve(data, candidate));
    } catch (const std::exception& error) {
      comparison.notes.push_back(candidate.form.form + (candidate.form.form == "poly" ? " degree " + std::to_string(candidate.form.degree) : "") +
                                 ": skipped: " + error.what());
    }
  }
  if (comparison.fits.empty()) throw DataError(data.file + ": no form could be fitted to these data");
  std::sort(comparison.fits.begin(), comparison.fits.end(), [](const FitResult& a, const FitResult& b) { return a.aic < b.aic; });
  const double best_aic = comparison.fits.front().aic;
  double weight_sum = 0;
  for (const auto& fit : comparison.fits) weight_sum += std::exp(-0.5 * (fit.aic - best_aic));
  for (std::size_t i = 0; i < comparison.fits.size(); ++i) {
    const FitResult& fit = comparison.fits[i];
    comparison.rows.push_back({fit.form, fit.description, fit.free_parameters, fit.rss, fit.rmse, fit.r_squared, fit.aic, fit.bic,
                               fit.aic - best_aic, std::exp(-0.5 * (fit.aic - best_aic)) / weight_sum, fit.converged,
                               fit.downward_regions.size()});
    if (fit.bic < comparison.fits[comparison.best_bic].bic) comparison.best_bic = i;
  }
  comparison.best_aic = 0;
  return comparison;
}

}  // namespace clutchopt::fit
