#include "fit/levenberg_marquardt.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

#include "fit/row_block_qr.hpp"

namespace clutchopt::fit {
namespace {

constexpr std::size_t kBlock = RowBlockQr::kBlockRows;
constexpr double kFunctionTolerance = 1e-14;   // FitCurve's Ceres function_tolerance
constexpr double kParameterTolerance = 1e-12;  // parameter_tolerance
constexpr double kGradientTolerance = 1e-14;   // gradient_tolerance
constexpr double kInitialRadius = 1e4, kMaximumRadius = 1e16, kMinimumRadius = 1e-32;  // Ceres's defaults
constexpr double kMinimumRelativeDecrease = 1e-3;
constexpr double kMinimumDiagonal = 1e-6, kMaximumDiagonal = 1e32;

// F, g = Jᵀr and A = JᵀJ over the free parameters at one point p.
struct Pass {
  double cost = 0.0;  // ½ Σ r²; +inf when a residual is not finite
  Eigen::VectorXd gradient;
  Eigen::MatrixXd normal;
};

class Streamer {
 public:
  Streamer(const CurveForm& form, const StreamedPoints& points, const std::vector<std::size_t>& free)
      : form_(form), points_(points), free_(free), p_(form.ParameterCount()) {}

  Pass Evaluate(const std::vector<double>& at) {
    const std::size_t q = free_.size();
    Pass pass;
    pass.gradient = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(q));
    pass.normal = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q));
    double cost = 0.0;
    std::array<double, kMaxCurveParameters> row{};
    for (std::size_t start = 0; start < points_.count; start += kBlock) {
      const std::size_t m = std::min(kBlock, points_.count - start);
      for (std::size_t i = 0; i < m; ++i) travel_mm_[i] = points_.travel_m[start + i] * 1e3;
      form_.ForcesAndJacobian(at.data(), travel_mm_.data(), m, forces_.data(), jacobian_.data());
      for (std::size_t i = 0; i < m; ++i) {
        const double root_weight = points_.weight ? std::sqrt(points_.weight[start + i]) : 1.0;
        const double r = root_weight * (points_.force_N[start + i] - forces_[i]);
        if (!std::isfinite(r)) {
          pass.cost = std::numeric_limits<double>::infinity();
          return pass;
        }
        cost += r * r;
        for (std::size_t a = 0; a < q; ++a) row[a] = -root_weight * jacobian_[i * p_ + free_[a]];  // ∂r_i/∂p_a
        for (std::size_t a = 0; a < q; ++a) {
          pass.gradient(static_cast<Eigen::Index>(a)) += row[a] * r;
          for (std::size_t b = a; b < q; ++b) pass.normal(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) += row[a] * row[b];
        }
      }
    }
    for (std::size_t a = 0; a < q; ++a)
      for (std::size_t b = 0; b < a; ++b)
        pass.normal(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = pass.normal(static_cast<Eigen::Index>(b), static_cast<Eigen::Index>(a));
    pass.cost = std::isfinite(cost) ? 0.5 * cost : std::numeric_limits<double>::infinity();
    return pass;
  }

 private:
  const CurveForm& form_;
  const StreamedPoints& points_;
  const std::vector<std::size_t>& free_;
  std::size_t p_;
  std::array<double, kBlock> travel_mm_{}, forces_{};
  std::array<double, kBlock * kMaxCurveParameters> jacobian_{};
};

}  // namespace

LevenbergMarquardtFit FitLevenbergMarquardt(const CurveForm& form, const std::vector<ParameterSpec>& specs,
                                            const StreamedPoints& points, std::vector<double> start, int max_iterations) {
  std::vector<std::size_t> free;
  for (std::size_t k = 0; k < specs.size(); ++k)
    if (!specs[k].fixed) free.push_back(k);
  const std::size_t q = free.size();
  const auto project = [&](std::size_t a, double value) { return std::clamp(value, specs[free[a]].lower, specs[free[a]].upper); };
  Streamer streamer(form, points, free);
  LevenbergMarquardtFit fit;
  fit.parameters = std::move(start);
  Pass at = streamer.Evaluate(fit.parameters);
  fit.passes = 1;
  fit.initial_cost = fit.final_cost = at.cost;
  if (!std::isfinite(at.cost)) {
    fit.termination = "a residual is not finite at the starting values";
    return fit;
  }
  auto projected_gradient_norm = [&](const Pass& pass) {
    double largest = 0.0;
    for (std::size_t a = 0; a < q; ++a) {
      const double value = fit.parameters[free[a]];
      largest = std::max(largest, std::fabs(value - project(a, value - pass.gradient(static_cast<Eigen::Index>(a)))));
    }
    return largest;
  };
  double radius = kInitialRadius, decrease_factor = 2.0;
  const auto finish = [&](bool converged, const std::string& why) {
    fit.converged = converged;
    fit.final_cost = at.cost;
    fit.termination = why;
    return fit;
  };
  if (projected_gradient_norm(at) <= kGradientTolerance) return finish(true, "gradient tolerance reached at the start");
  while (fit.iterations < max_iterations) {
    ++fit.iterations;
    // (A + D / radius) δ = −g, D = diag(A) clamped, over the parameters not held by a bound:
    // one at a bound that the descent direction −g pushes outwards keeps δ = 0 (the
    // projection would undo its step, and the others' step must not count on it).
    std::vector<Eigen::Index> moving;
    for (std::size_t a = 0; a < q; ++a) {
      const double value = fit.parameters[free[a]], descent = -at.gradient(static_cast<Eigen::Index>(a));
      const bool held = (value >= specs[free[a]].upper && descent > 0.0) || (value <= specs[free[a]].lower && descent < 0.0);
      if (!held) moving.push_back(static_cast<Eigen::Index>(a));
    }
    const auto count = static_cast<Eigen::Index>(moving.size());
    Eigen::MatrixXd system(count, count);
    Eigen::VectorXd descent(count);
    for (Eigen::Index i = 0; i < count; ++i) {
      descent(i) = -at.gradient(moving[static_cast<std::size_t>(i)]);
      for (Eigen::Index j = 0; j < count; ++j)
        system(i, j) = at.normal(moving[static_cast<std::size_t>(i)], moving[static_cast<std::size_t>(j)]);
      system(i, i) += std::clamp(system(i, i), kMinimumDiagonal, kMaximumDiagonal) / radius;
    }
    Eigen::VectorXd step = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(q));
    bool valid = true;
    if (count > 0) {
      const Eigen::LLT<Eigen::MatrixXd> cholesky(system);
      valid = cholesky.info() == Eigen::Success;
      if (valid) {
        const Eigen::VectorXd reduced = cholesky.solve(descent);
        valid = reduced.allFinite();
        for (Eigen::Index i = 0; valid && i < count; ++i) step(moving[static_cast<std::size_t>(i)]) = reduced(i);
      }
    }
    if (!valid) {  // as Ceres's invalid step: shrink the region
      radius /= decrease_factor, decrease_factor *= 2.0;
      if (radius < kMinimumRadius) return finish(true, "trust region radius below 1e-32");
      continue;
    }
    std::vector<double> trial = fit.parameters;
    Eigen::VectorXd taken(static_cast<Eigen::Index>(q));
    double step_norm = 0.0, parameter_norm = 0.0;
    for (std::size_t a = 0; a < q; ++a) {
      const auto k = static_cast<Eigen::Index>(a);
      const double value = fit.parameters[free[a]];
      trial[free[a]] = project(a, value + step(k));
      taken(k) = trial[free[a]] - value;
      step_norm += taken(k) * taken(k), parameter_norm += value * value;
    }
    if (std::sqrt(step_norm) <= (std::sqrt(parameter_norm) + kParameterTolerance) * kParameterTolerance)
      return finish(true, "parameter tolerance reached");
    const double predicted = -(at.gradient.dot(taken) + 0.5 * taken.dot(at.normal * taken));
    Pass there = streamer.Evaluate(trial);
    ++fit.passes;
    const double change = at.cost - there.cost;
    if (std::isfinite(there.cost) && std::fabs(change) <= kFunctionTolerance * at.cost) {
      if (change > 0.0) fit.parameters = trial, at = std::move(there);
      return finish(true, "function tolerance reached");
    }
    const double ratio = predicted > 0.0 ? change / predicted : -1.0;
    if (std::isfinite(there.cost) && ratio > kMinimumRelativeDecrease) {
      fit.parameters = trial, at = std::move(there);
      radius = std::min(kMaximumRadius, radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3)));
      decrease_factor = 2.0;
      if (projected_gradient_norm(at) <= kGradientTolerance) return finish(true, "gradient tolerance reached");
    } else {
      radius /= decrease_factor, decrease_factor *= 2.0;
      if (radius < kMinimumRadius) return finish(true, "trust region radius below 1e-32");
    }
  }
  return finish(false, "maximum number of iterations reached");
}

}  // namespace clutchopt::fit
