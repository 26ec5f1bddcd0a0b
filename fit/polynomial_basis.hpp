// A well-conditioned basis for polynomial force-travel fits (eq. 15 and its relatives).
//
// Raw monomials x^k of a travel far from zero, or of high degree, make the least-squares
// matrix nearly singular. The fit therefore works in Chebyshev polynomials of the centred,
// scaled travel u = (x − centre) / half_width ∈ [−1, 1] over the data:
//   with intercept:     f(x) = Σ_{j=0..d}   b_j T_j(u)
//   without intercept:  f(x) = (x / reference) Σ_{j=0..d−1} b_j T_j(u),  f(0) = 0 exactly
// and converts b to monomial coefficients c_k of x (the model's form, x = lp / 1 mm) by a
// linear map M (c = M b) built with exact polynomial arithmetic in double.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace clutchopt::fit {

struct PolynomialBasis {
  int degree = 5;
  bool intercept = false;
  double centre = 0.0;      ///< of the data's x range (x in mm)
  double half_width = 1.0;  ///< half the data's x range (> 0)
  double reference = 1.0;   ///< max |x| of the data (without intercept)

  /// The basis for data x values (degree 1..10).
  static PolynomialBasis ForData(const std::vector<double>& x, int degree, bool intercept);
  /// The same for data whose x values span [low, high].
  static PolynomialBasis ForRange(double low, double high, int degree, bool intercept);

  std::size_t Size() const { return static_cast<std::size_t>(intercept ? degree + 1 : degree); }
  /// φ_j(x), j < Size().
  void Row(double x, double* row) const;
  /// φ_j(x_i) for i < n, column-major into `out` (column j at out + j · leading, leading
  /// >= n): the recurrence of Row on whole columns, so the compiler vectorises it; the same
  /// numbers as Row, bit for bit.
  void Columns(const double* x, std::size_t n, double* out, std::size_t leading) const;
  /// (degree+1) × Size() map from basis coefficients b to monomial coefficients c_0..c_d.
  Eigen::MatrixXd MonomialMap() const;
};

/// Exact weighted linear least squares by column-pivoted Householder QR; the singular
/// values (JacobiSVD) give the 2-norm condition number and (AᵀA)⁻¹ = V Σ⁻² Vᵀ.
struct LinearLeastSquares {
  Eigen::VectorXd solution;
  Eigen::MatrixXd inverse_normal_matrix;  ///< (AᵀA)⁻¹
  Eigen::MatrixXd normal_factor;          ///< F = R Pᵀ (p × p) with AᵀA = FᵀF
  double condition_number = 0.0;
  int rank = 0;
};
LinearLeastSquares SolveLinearLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b);

}  // namespace clutchopt::fit
