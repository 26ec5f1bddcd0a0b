#include "optimize/gradient_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clutchopt::optimize {

GradientCheckReport CheckGradients(const Problem& problem, std::span<const double> x, double step, double tolerance,
                                   double function_noise) {
  const auto& variables = problem.Variables();
  const std::size_t n = variables.size(), m = problem.NumConstraints();
  const double fscale = problem.Objective().scale;
  std::vector<double> gradient(n), jacobian(m * n), g(m), gp(m), gm(m);
  double f = 0.0, fp = 0.0, fm = 0.0;
  if (!problem.Evaluate(x, f, g, gradient, jacobian))
    throw std::invalid_argument("CheckGradients: the model cannot be evaluated at the point");
  std::vector<GradientCheckEntry> entries;
  std::vector<double> xs(x.begin(), x.end());
  for (std::size_t j = 0; j < n; ++j) {
    const double s = variables[j].scale;
    const double h = step * std::max(1.0, std::abs(x[j] / s));
    xs[j] = x[j] + h * s;
    const bool ok_plus = problem.Evaluate(xs, fp, gp, {}, {});
    xs[j] = x[j] - h * s;
    const bool ok_minus = problem.Evaluate(xs, fm, gm, {}, {});
    xs[j] = x[j];
    if (!ok_plus || !ok_minus) throw std::invalid_argument("CheckGradients: the model fails near the point");
    // values: F at z, z + h e_j and z − h e_j (scaled), for the rounding floor atol.
    auto add = [&](const std::string& name, double analytic, double numeric, double at, double plus, double minus) {
      // 1: the declared scale of F in scaled units; a value near 0 by cancellation (an
      // overshoot of ~1e-14) still carries the rounding of its scale.
      const double atol = function_noise * std::max({1.0, std::abs(at), std::abs(plus), std::abs(minus)}) / h;
      const double floor = tolerance > 0.0 ? atol / tolerance : 0.0;
      const double difference = std::abs(analytic - numeric);
      const double magnitude = std::max(std::abs(analytic), std::abs(numeric)) + floor;
      const double error = !std::isfinite(difference) || !std::isfinite(magnitude) ? std::numeric_limits<double>::infinity()
                           : difference == 0.0                                      ? 0.0
                                                                                    : difference / magnitude;
      entries.push_back({name, variables[j].name, analytic, numeric, error, atol});
    };
    add("objective", gradient[j] * s / fscale, (fp - fm) / (2.0 * h) / fscale, f / fscale, fp / fscale, fm / fscale);
    for (std::size_t i = 0; i < m; ++i) {
      const double cs = problem.Constraints()[i].scale;
      add(problem.Constraints()[i].name, jacobian[i * n + j] * s / cs, (gp[i] - gm[i]) / (2.0 * h) / cs, g[i] / cs, gp[i] / cs,
          gm[i] / cs);
    }
  }
  std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.error > b.error; });
  GradientCheckReport report;
  report.derivatives_checked = static_cast<int>(entries.size());
  report.max_error = entries.empty() ? 0.0 : entries.front().error;
  report.passed = std::isfinite(report.max_error) && report.max_error <= tolerance;
  for (std::size_t k = 0; k < entries.size() && k < 5; ++k) report.worst.push_back(entries[k]);
  return report;
}

}  // namespace clutchopt::optimize
