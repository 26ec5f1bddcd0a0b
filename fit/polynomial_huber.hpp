// Exact Huber-loss fit of a polynomial in its basis (fit/polynomial_basis.hpp), by Newton's
// method on the piecewise-quadratic objective, instead of Ceres's trust region:
//   F(b) = ½ Σ ρ(r_i²),  r_i = sqrt(w_i) (y_i − φ(x_i)ᵀ b),
//   ρ(s) = s for s <= a², 2 a sqrt(s) − a² above (Ceres's HuberLoss with scale a).
// With the inliers I (|r_i| <= a) and the outliers' signs s_i fixed, F is quadratic:
//   ∇F = 0  ⇔  BᵀB b = Bᵀz + g,  B = rows sqrt(w_i) φ(x_i)ᵀ and z = sqrt(w_i) y_i over I,
//                                 g = Σ_{outliers} a s_i sqrt(w_i) φ(x_i),
// solved from the row-block QR of [B z] (RᵀR = BᵀB, Bᵀz = Rᵀ r_z):  R b = r_z + R⁻ᵀ g.
// Each iteration is one pass over the points (residuals at b, the sets, the QR of the
// inliers); when a pass finds the same sets as the one before, b is the exact minimiser
// (F is convex, and b minimises the quadratic that equals F around it). A step that raises
// F is halved (backtracking), so F never increases. The start is the squared-loss fit.
// The covariance needs Ceres's robustified Jacobian sqrt(ρ'(r_i²)) sqrt(w_i) φ(x_i)ᵀ
// (ρ' = 1 inside, a / |r_i| outside): its R factor comes from one more pass at the end.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "fit/polynomial_basis.hpp"

namespace clutchopt::fit {

struct PolynomialHuberFit {
  std::vector<double> coefficients;  ///< b, the minimiser (when converged)
  Eigen::MatrixXd robustified_r;     ///< p × p factor of the robustified Jacobian at b
  int iterations = 0;                ///< Newton passes
  bool converged = false;            ///< false: too many passes or a singular inlier system (use Ceres)
};

/// travel in m (the basis works in mm: x = 1e3 travel), forces in N, weights (all 1 when
/// unit_weights); start = the squared-loss coefficients; scale_N = a > 0.
PolynomialHuberFit FitPolynomialHuber(const PolynomialBasis& basis, const std::vector<double>& travel_m,
                                      const std::vector<double>& force_N, const std::vector<double>& weight, bool unit_weights,
                                      double scale_N, const std::vector<double>& start, int max_iterations);

}  // namespace clutchopt::fit
