#include "fit/gradient_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <ceres/gradient_checker.h>

namespace clutchopt::fit {

namespace {
constexpr double kRelativeStep = 1e-5;  // Ridders' starting step, relative to the parameter
}

bool CheckGradient(const ceres::CostFunction& cost, const std::vector<double>& parameters, double relative_precision,
                   std::string* report, double function_scale) {
  // GradientChecker differentiates by Ridders' extrapolation, which starts from a relative
  // step of 1e-2 by default: 0.016 mm on a 1.6 mm kiss point, wider than the 0.01 mm tanh
  // gate of eq. (16), so it would misjudge a correct derivative. Start much smaller.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = kRelativeStep;
  const ceres::GradientChecker checker(&cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
  ceres::GradientChecker::ProbeResults results;
  const double* blocks[] = {parameters.data()};
  // Ceres's verdict is its own relative test; only whether the residual could be evaluated
  // is taken from it, and the entries are judged by the mixed test here.
  checker.Probe(blocks, std::numeric_limits<double>::infinity(), &results);
  std::ostringstream failures;
  bool ok = results.return_value && !results.jacobians.empty() && !results.numeric_jacobians.empty();
  if (ok) {
    const ceres::Matrix& analytic = results.jacobians[0];
    const ceres::Matrix& numeric_jacobian = results.numeric_jacobians[0];
    for (Eigen::Index i = 0; i < analytic.rows(); ++i)
      for (Eigen::Index j = 0; j < analytic.cols(); ++j) {
        const double a = analytic(i, j), n = numeric_jacobian(i, j);
        const double p = std::abs(parameters[static_cast<std::size_t>(j)]);
        const double h = kRelativeStep * (p > 0.0 ? p : 1.0);
        const double atol = kGradientCheckNoise * std::max(std::abs(results.residuals(i)), function_scale) / h;
        const double allowed = atol + relative_precision * std::max(std::abs(a), std::abs(n));
        if (!(std::abs(a - n) <= allowed)) {  // NaN fails too
          ok = false;
          failures << "residual " << i << ", parameter " << j << ": analytic " << a << ", numeric " << n << ", |difference| "
                   << std::abs(a - n) << " > allowed " << allowed << " (atol " << atol << " + rtol " << relative_precision
                   << " x max)\n";
        }
      }
  } else {
    failures << "the residual or its Jacobian could not be evaluated\n";
  }
  if (report) *report = failures.str() + results.error_log;
  return ok;
}

}  // namespace clutchopt::fit
