// The implementation FitCurve had before the fast path of fit/fit.cpp (2026-12): one Ceres
// residual block per point, ceres::Covariance (DENSE_SVD), starting values from every
// point, the raw Vandermonde condition number by an SVD of the n × p matrix, residuals
// and the design matrix by per-point Jet evaluations. Kept, unchanged apart from its name,
// so that bench/bench_fit.cpp measures the new path beside the one it replaces in one run
// and tests/fit/fit_fast_path_test.cpp checks that both give the same outputs.
#include "tests/support/reference_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <ceres/ceres.h>

#include "fit/forms/polynomial_form.hpp"
#include "fit/polynomial_basis.hpp"
#include "fit/statistics.hpp"

namespace clutchopt::fit {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Format(double value, const char* format = "%.6g") {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

double Median(std::vector<double> values) {
  if (values.empty()) return kNaN;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  double median = *middle;
  if (values.size() % 2 == 0) median = 0.5 * (median + *std::max_element(values.begin(), middle));
  return median;
}

double ConditionNumber(const Eigen::MatrixXd& matrix) {
  if (matrix.cols() == 0) return 1.0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(matrix);
  const Eigen::VectorXd sigma = svd.singularValues();
  return sigma(sigma.size() - 1) > 0 ? sigma(0) / sigma(sigma.size() - 1) : std::numeric_limits<double>::infinity();
}

}  // namespace

FitResult ReferenceFitCurve(const ForceTravelData& data, const FitOptions& options) {
  const std::size_t n = data.size();
  std::vector<double> x(n), y(data.force_N), w(data.weight);
  for (std::size_t i = 0; i < n; ++i) x[i] = data.travel_m[i] * 1e3;
  std::shared_ptr<const CurveForm> form = MakeCurveForm(options.form, x);
  const auto specs = form->Parameters();
  const std::size_t p = specs.size();
  std::size_t free = 0;
  for (const auto& spec : specs) free += spec.fixed ? 0 : 1;
  if (n <= free)
    throw DataError(data.file + ": " + std::to_string(n) + " data points for the " + std::to_string(free) +
                    " free parameters of the " + form->Description() + " fit; need more points than parameters");

  FitResult result;
  result.form = form->Name();
  result.description = form->Description();
  result.fixed = form->FixedQuantities();
  result.points = n;
  result.free_parameters = free;
  result.loss = options.loss.ToString();
  result.travel_min_m = *std::min_element(data.travel_m.begin(), data.travel_m.end());
  result.travel_max_m = *std::max_element(data.travel_m.begin(), data.travel_m.end());

  std::vector<double> params = form->InitialGuess(x, y, w);
  for (std::size_t i = 0; i < p; ++i)
    if (!specs[i].fixed) params[i] = std::clamp(params[i], specs[i].lower, specs[i].upper);

  // Jacobian of the weighted residuals' model part (internal units), for the condition number
  // and, in the linear case, the exact solution.
  auto weighted_jacobian = [&](const std::vector<double>& at) {
    Eigen::MatrixXd jacobian(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(free));
    std::vector<double> gradient(p);
    for (std::size_t i = 0; i < n; ++i) {
      form->ForceAndGradient(at.data(), x[i], gradient.data());
      Eigen::Index column = 0;
      for (std::size_t k = 0; k < p; ++k)
        if (!specs[k].fixed) jacobian(static_cast<Eigen::Index>(i), column++) = std::sqrt(w[i]) * gradient[k];
    }
    return jacobian;
  };

  const bool robust = options.loss.kind != "squared";
  Eigen::MatrixXd unit_covariance = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(p));
  if (form->IsLinear() && !robust) {
    // Exact weighted linear least squares in the scaled basis (p free parameters, none fixed).
    Eigen::MatrixXd a = weighted_jacobian(params);
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    for (std::size_t i = 0; i < n; ++i) b(static_cast<Eigen::Index>(i)) = std::sqrt(w[i]) * y[i];
    const LinearLeastSquares solution = SolveLinearLeastSquares(a, b);
    for (std::size_t k = 0; k < p; ++k) params[k] = solution.solution(static_cast<Eigen::Index>(k));
    unit_covariance = solution.inverse_normal_matrix;
    result.condition_number = solution.condition_number;
    result.solver = "qr";
    result.converged = solution.rank == static_cast<int>(p);
    result.covariance_available = result.converged && std::isfinite(solution.condition_number);
    result.status = "exact weighted least squares, column-pivoted Householder QR, rank " + std::to_string(solution.rank) +
                    " of " + std::to_string(p);
  } else {
    ceres::Problem problem;
    ceres::LossFunction* loss = nullptr;
    if (options.loss.kind == "huber") loss = new ceres::HuberLoss(options.loss.scale_N);
    if (options.loss.kind == "cauchy") loss = new ceres::CauchyLoss(options.loss.scale_N);
    for (std::size_t i = 0; i < n; ++i) problem.AddResidualBlock(form->NewResidual(x[i], y[i], std::sqrt(w[i])), loss, params.data());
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
    solver_options.logging_type = ceres::SILENT;
    solver_options.minimizer_progress_to_stdout = false;
    ceres::Solver::Summary summary;
    ceres::Solve(solver_options, &problem, &summary);
    result.solver = "ceres";
    result.converged = summary.termination_type == ceres::CONVERGENCE && summary.IsSolutionUsable();
    result.status = summary.BriefReport();
    result.iterations = static_cast<int>(summary.iterations.size()) - 1;

    // Rank check first (JᵀJ is singular to working precision when cond(J)² > 1e14), so that
    // Ceres is not asked for a covariance it would refuse with a log message.
    result.condition_number = ConditionNumber(weighted_jacobian(params));
    ceres::Covariance::Options covariance_options;
    covariance_options.algorithm_type = ceres::DENSE_SVD;
    ceres::Covariance covariance(covariance_options);
    std::vector<std::pair<const double*, const double*>> blocks = {{params.data(), params.data()}};
    if (summary.IsSolutionUsable() && result.condition_number < 1e7 && covariance.Compute(blocks, &problem)) {
      covariance.GetCovarianceBlock(params.data(), params.data(), unit_covariance.data());
      result.covariance_available = unit_covariance.allFinite();
    }
  }

  // Residuals and goodness of fit (weighted).
  std::vector<double> fitted_N(n), residual_N(n);
  double rss = 0, sum_w = 0, sum_wy = 0, sum_log_w = 0;
  std::vector<double> scaled_abs(n);
  for (std::size_t i = 0; i < n; ++i) {
    fitted_N[i] = form->Force(params.data(), x[i]);
    residual_N[i] = y[i] - fitted_N[i];
    rss += w[i] * residual_N[i] * residual_N[i];
    sum_w += w[i], sum_wy += w[i] * y[i], sum_log_w += std::log(w[i]);
    scaled_abs[i] = std::sqrt(w[i]) * std::fabs(residual_N[i]);
  }
  const double mean = sum_wy / sum_w;
  double tss = 0;
  for (std::size_t i = 0; i < n; ++i) tss += w[i] * (y[i] - mean) * (y[i] - mean);
  const double dof = static_cast<double>(n - free);
  result.rss = rss;
  result.rmse = std::sqrt(rss / sum_w);
  result.r_squared = tss > 0 ? 1.0 - rss / tss : kNaN;
  result.residual_scale_N = robust ? 1.482602218505602 * Median(scaled_abs) : std::sqrt(rss / dof);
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

  double force_min = *std::min_element(fitted_N.begin(), fitted_N.end());
  double force_max = *std::max_element(fitted_N.begin(), fitted_N.end());
  result.downward_regions = FindDownwardRegions([&](double travel) { return form->Force(params.data(), travel * 1e3); },
                                                result.travel_min_m, result.travel_max_m, 1e-4 * (force_max - force_min + 1.0));

  if (const auto* polynomial = dynamic_cast<const PolynomialForm*>(form.get())) {
    const PolynomialBasis& basis = polynomial->basis();
    Eigen::MatrixXd vandermonde(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(basis.Size()));
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < basis.Size(); ++k)
        vandermonde(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) =
            std::sqrt(w[i]) * std::pow(x[i], static_cast<double>(basis.intercept ? k : k + 1));
    result.raw_monomial_condition_number = ConditionNumber(vandermonde);
    if (result.raw_monomial_condition_number > 1e12)
      result.warnings.push_back("the monomial coefficients c_k (the model's form of eq. 15) are badly conditioned here "
                                "(condition number " + Format(result.raw_monomial_condition_number, "%.3g") +
                                " of the raw Vandermonde matrix): the fit itself is solved in a scaled Chebyshev basis, "
                                "but c_k reproduce the curve only with all their digits and their intervals are strongly correlated");
  }

  // Warnings.
  if (!result.converged) result.warnings.push_back("the solver did not converge: " + result.status);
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
  std::size_t outliers = 0;
  for (double r : scaled_abs) outliers += r > 4.0 * result.residual_scale_N ? 1 : 0;
  if (outliers > 0)
    result.warnings.push_back(std::to_string(outliers) + " point(s) have |residual| > 4 residual scales (" +
                              Format(4.0 * result.residual_scale_N) + " N): outliers?" +
                              (robust ? "" : " consider --loss huber:SCALE_N"));
  return result;
}

}  // namespace clutchopt::fit
