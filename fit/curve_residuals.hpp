// All n residuals of a curve fit as ONE Ceres cost function, evaluated by one batch call of
// the form (CurveForm::ForcesAndJacobian) instead of n residual blocks of one residual each:
// Ceres's per-block bookkeeping, not the curve, dominated the fit before (10 000 blocks).
//   r_i = sqrt(w_i) (y_i − f(x_i; p)),   ∂r_i/∂p = −sqrt(w_i) ∇f(x_i; p)
// A robust loss ρ (Ceres's HuberLoss, CauchyLoss; cost ½ Σ ρ(r_i²)) acts per point, while
// Ceres applies a loss per residual block; so each residual is replaced by
//   g_i = sign(r_i) sqrt(ρ(r_i²)),   ∂g_i/∂p = ρ'(r_i²) |r_i| / sqrt(ρ(r_i²)) · ∂r_i/∂p
// (→ sqrt(ρ'(0)) ∂r_i/∂p at r_i = 0), whose plain sum of squares ½ Σ g_i² is the same
// objective, so the minimiser is the same. (The iterates differ from Ceres's own
// robustified steps; the covariance is computed apart, from Ceres's robustified Jacobian
// sqrt(ρ') ∂r/∂p, see fit/fit.cpp.) Included only by fit/fit.cpp: it pulls in glog.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "fit/curve_form.hpp"

namespace clutchopt::fit {

class CurveResiduals : public ceres::CostFunction {
 public:
  /// x in mm, y in N, sqrt_weight [1]; `loss` null for squared loss. Not owned; all must outlive this.
  CurveResiduals(const CurveForm& form, const std::vector<double>& travel_mm, const std::vector<double>& force_N,
                 const std::vector<double>& sqrt_weight, const ceres::LossFunction* loss)
      : form_(form), travel_mm_(travel_mm), force_N_(force_N), sqrt_weight_(sqrt_weight), loss_(loss),
        parameters_(form.ParameterCount()) {
    set_num_residuals(static_cast<int>(travel_mm.size()));
    mutable_parameter_block_sizes()->push_back(static_cast<int>(parameters_));
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const std::size_t n = travel_mm_.size();
    double* jacobian = jacobians ? jacobians[0] : nullptr;
    form_.ForcesAndJacobian(parameters[0], travel_mm_.data(), n, residuals, jacobian);
    for (std::size_t i = 0; i < n; ++i) {
      const double r = sqrt_weight_[i] * (force_N_[i] - residuals[i]);
      if (!std::isfinite(r)) return false;  // Ceres rejects the step
      double scale = -sqrt_weight_[i];      // ∂r_i/∂p = scale · ∇f
      if (loss_) {
        double rho[3];
        loss_->Evaluate(r * r, rho);
        const double root = std::sqrt(rho[0]);
        residuals[i] = std::copysign(root, r);
        scale *= root > 0.0 ? rho[1] * std::fabs(r) / root : std::sqrt(rho[1]);
      } else {
        residuals[i] = r;
      }
      if (jacobian)
        for (std::size_t k = 0; k < parameters_; ++k) jacobian[i * parameters_ + k] *= scale;
    }
    return true;
  }

 private:
  const CurveForm& form_;
  const std::vector<double>& travel_mm_;
  const std::vector<double>& force_N_;
  const std::vector<double>& sqrt_weight_;
  const ceres::LossFunction* loss_;
  std::size_t parameters_;
};

}  // namespace clutchopt::fit
