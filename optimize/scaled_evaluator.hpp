// The solvers' view of a Problem: scaled variables z = x / scale, scaled objective
// (minimised: f/scale, or −f/scale when maximising) and constraints c ≤ 0, with counting,
// a one-point cache for each of values and derivatives, bound checks and history.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <vector>

#include "optimize/problem.hpp"
#include "optimize/result.hpp"

namespace clutchopt::optimize {

class ScaledEvaluator {
 public:
  ScaledEvaluator(const Problem& problem, std::vector<HistoryEntry>* history, int start, int evaluation_offset,
                  double feasibility_tolerance)
      : problem_(problem), history_(history), start_(start), evaluation_offset_(evaluation_offset),
        feasibility_tolerance_(feasibility_tolerance),
        n_(problem.NumVariables()), m_(problem.NumConstraints()) {
    for (const auto& v : problem.Variables()) {
      scale_.push_back(v.scale);
      lower_.push_back(v.lower / v.scale);
      upper_.push_back(v.upper / v.scale);
    }
    x_.resize(n_);
    g_.resize(m_);
    gradient_.resize(n_);
    jacobian_.resize(m_ * n_);
  }

  std::size_t n() const { return n_; }
  std::size_t m() const { return m_; }
  const std::vector<double>& lower() const { return lower_; }
  const std::vector<double>& upper() const { return upper_; }
  double scale(std::size_t j) const { return scale_[j]; }

  /// Scaled objective and constraints at z; the derivatives when `with_gradient`.
  /// Returns false when the model fails at z.
  bool Evaluate(const double* z, bool with_gradient) {
    // A repeated point returns the values (and derivatives) stored for that point.
    if (have_gradient_ && std::equal(z, z + n_, gradient_point_.begin())) {
      f_scaled_ = gradient_f_;
      c_scaled_ = gradient_c_;
      return gradient_ok_;
    }
    if (!with_gradient && have_value_ && std::equal(z, z + n_, value_point_.begin())) {
      f_scaled_ = value_f_;
      c_scaled_ = value_c_;
      return value_ok_;
    }
    bool outside = false;
    for (std::size_t j = 0; j < n_; ++j) {
      double zj = z[j];
      if (zj < lower_[j] || zj > upper_[j]) outside = true;
      zj = std::clamp(zj, lower_[j], upper_[j]);
      x_[j] = zj * scale_[j];
    }
    if (outside) ++requests_outside_bounds_;
    double f = 0.0;
    bool ok = false;
    try {
      ok = problem_.Evaluate(x_, f, g_, with_gradient ? std::span<double>(gradient_) : std::span<double>(),
                             with_gradient ? std::span<double>(jacobian_) : std::span<double>());
    } catch (const std::exception&) {
      ok = false;
    }
    ok = ok && std::isfinite(f);
    for (double v : g_) ok = ok && std::isfinite(v);
    (with_gradient ? gradient_evaluations_ : function_evaluations_)++;
    const auto& objective = problem_.Objective();
    const double sign = objective.sense == ObjectiveSense::minimize ? 1.0 : -1.0;
    f_scaled_ = sign * f / objective.scale;
    c_scaled_.resize(m_);
    double violation = 0.0;
    for (std::size_t i = 0; i < m_; ++i) {
      c_scaled_[i] = ScaledViolationForm(problem_.Constraints()[i], g_[i]);
      violation = std::max(violation, c_scaled_[i]);
    }
    if (with_gradient) {
      grad_scaled_.resize(n_);
      jac_scaled_.resize(m_ * n_);
      for (std::size_t j = 0; j < n_; ++j) grad_scaled_[j] = sign * gradient_[j] * scale_[j] / objective.scale;
      for (std::size_t i = 0; i < m_; ++i) {
        const double slope = ScaledViolationSlope(problem_.Constraints()[i]);
        for (std::size_t j = 0; j < n_; ++j) jac_scaled_[i * n_ + j] = slope * jacobian_[i * n_ + j] * scale_[j];
      }
      for (double v : grad_scaled_) ok = ok && std::isfinite(v);
      for (double v : jac_scaled_) ok = ok && std::isfinite(v);
      gradient_point_.assign(z, z + n_);
      have_gradient_ = true;
      gradient_ok_ = ok;
      gradient_f_ = f_scaled_;
      gradient_c_ = c_scaled_;
    }
    value_point_.assign(z, z + n_);
    have_value_ = true;
    value_ok_ = ok;
    value_f_ = f_scaled_;
    value_c_ = c_scaled_;
    if (history_ && ok) {
      if (violation <= feasibility_tolerance_ && (std::isnan(best_feasible_) || f * sign < best_feasible_ * sign)) best_feasible_ = f;
      history_->push_back({start_, evaluation_offset_ + function_evaluations_ + gradient_evaluations_, f, violation,
                           best_feasible_});
    }
    return ok;
  }

  double f() const { return f_scaled_; }
  const std::vector<double>& c() const { return c_scaled_; }
  const std::vector<double>& gradient() const { return grad_scaled_; }
  const std::vector<double>& jacobian() const { return jac_scaled_; }
  int function_evaluations() const { return function_evaluations_; }
  int gradient_evaluations() const { return gradient_evaluations_; }
  int requests_outside_bounds() const { return requests_outside_bounds_; }

 private:
  const Problem& problem_;
  std::vector<HistoryEntry>* history_;
  int start_;
  int evaluation_offset_;
  double feasibility_tolerance_;
  std::size_t n_, m_;
  std::vector<double> scale_, lower_, upper_;
  std::vector<double> x_, g_, gradient_, jacobian_;
  double f_scaled_ = 0.0;
  std::vector<double> c_scaled_, grad_scaled_, jac_scaled_;
  std::vector<double> value_point_, gradient_point_;
  double value_f_ = 0.0, gradient_f_ = 0.0;
  std::vector<double> value_c_, gradient_c_;
  bool have_value_ = false, have_gradient_ = false, value_ok_ = false, gradient_ok_ = false;
  int function_evaluations_ = 0, gradient_evaluations_ = 0, requests_outside_bounds_ = 0;
  double best_feasible_ = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace clutchopt::optimize
