// Exact Huber-loss fit of a polynomial in its basis (fit/polynomial_basis.hpp), by Newton's
// method on the piecewise-quadratic objective, instead of Ceres's trust region:
//   F(b) = ½ Σ ρ(r_i²),  r_i = sqrt(w_i) (y_i − φ(x_i)ᵀ b),
//   ρ(s) = s for s <= a², 2 a sqrt(s) − a² above (Ceres's HuberLoss with scale a).
// Gradient and Hessian (ρ' = 1 on the inliers I, |r_i| <= a, and a / |r_i| outside):
//   ∇F(b) = −Σ_i ψ_i sqrt(w_i) φ(x_i),  ψ_i = r_i on I, a sign(r_i) outside,
//   H     =  Σ_{i ∈ I} w_i φ(x_i) φ(x_i)ᵀ      (p × p, the outliers' terms are linear in b).
// With I and the outliers' signs fixed, F is quadratic with this H, so the Newton step
// b ← b − H⁻¹ ∇F(b) lands on the minimiser of that quadratic. Each iteration is ONE pass
// over the points: residuals at b, the sets, F and ∇F (~4p flops a point); H is not summed
// again but updated by the points that changed sides (± w_i φ φᵀ; at the start AᵀA of the
// squared-loss fit minus its outliers), then one p × p Cholesky solve. When a pass finds
// the same sets as the Newton step before it was solved with, b is the minimiser of the
// quadratic that equals F around it (F is convex): the exact minimiser. That pass's own
// Newton step is then an iterative refinement (∇F summed in double at that b), so b is as
// accurate as a QR solve of the inlier system made it, although H is a normal matrix (of
// the scaled, well-conditioned basis; the updates' rounding only slows the refinement by a
// factor ~1e-14 cond(H)). A step that raises F is halved (backtracking), so F never
// increases. The start is the squared-loss fit. Between full passes, Newton steps only
// revisit the points a pass listed as near the border while b stays close enough that no
// other point can cross it (FitPolynomialHuber's comments): usually one full pass in all.
// The covariance needs Ceres's robustified Jacobian sqrt(ρ'(r_i²)) sqrt(w_i) φ(x_i)ᵀ (ρ' = 1
// inside, a / |r_i| outside) at the minimiser: its R factor comes from one row-block
// Householder QR (fit/row_block_qr.hpp), fed by AddRobustifiedRows in the caller's pass
// over the residuals at the minimiser (FitCurve's statistics pass).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

#include "fit/polynomial_basis.hpp"
#include "fit/row_block_qr.hpp"

namespace clutchopt::fit {

struct PolynomialHuberFit {
  std::vector<double> coefficients;  ///< b, the minimiser (when converged)
  int iterations = 0;                ///< full passes over the points
  bool converged = false;            ///< false: too many passes or a singular inlier system (use Ceres)
};

/// travel in m (the basis works in mm: x = 1e3 travel), forces in N, weights (all 1 when
/// unit_weights); start = the squared-loss coefficients, normal_matrix = AᵀA = Σ w_i φ φᵀ
/// over all points (p × p, e.g. RᵀR of the squared-loss fit's factor); scale_N = a > 0.
PolynomialHuberFit FitPolynomialHuber(const PolynomialBasis& basis, const std::vector<double>& travel_m,
                                      const std::vector<double>& force_N, const std::vector<double>& weight, bool unit_weights,
                                      double scale_N, const std::vector<double>& start, const Eigen::MatrixXd& normal_matrix,
                                      int max_iterations);

/// Adds the robustified Jacobian's rows sqrt(ρ'(r_i²)) sqrt(w_i) φ(x_i)ᵀ of m <= kBlockRows
/// points to `qr` (p columns): `basis` φ_j(x_i) column-major (column j at basis + j · m),
/// scaled_abs_residual |r_i| = sqrt(w_i) |y_i − φ(x_i)ᵀ b|, root sqrt(w_i); `rows` a buffer
/// of p · m.
void AddRobustifiedRows(const double* basis, std::size_t p, std::size_t m, const double* scaled_abs_residual, const double* root,
                        double scale_N, double* rows, RowBlockQr& qr);

}  // namespace clutchopt::fit
