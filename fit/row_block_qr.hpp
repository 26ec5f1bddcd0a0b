// Householder QR of a tall matrix fed a block of rows at a time (the structured update of
// LAPACK's dtpqrt): after all rows, R is the q × q upper-triangular factor of the whole
// n × q matrix M = Q R (RᵀR = MᵀM), while only R and one block of rows are ever held.
//
// For each column k the reflection H = I − τ v vᵀ, v = (1 at row k of R; c_k / (R_kk − β)
// on the block's rows), β = −sign(R_kk) ‖(R_kk, c_k)‖, τ = (β − R_kk) / β, maps the
// stacked column (R_kk; c_k) to (β; 0); it is applied to the columns j > k of R and of the
// block. The other rows of R are untouched by column k's reflection (they are zero in
// column k below the diagonal), so a block of m rows costs ~ 2 m q² flops, as a full
// Householder QR of those rows.
//
// Why hand-written: Eigen has no row-updating QR, and its QR of the whole n × q matrix
// needs that matrix built in memory — for a least-squares fit of 10 000 points with
// p ≤ 11 columns, allocating, first-touching and passing over the 0.5–1 MB matrix cost
// several times the arithmetic (page faults dominated the profile). A least-squares
// problem min ‖A x − b‖ with M = [A b] reduces to the small one min ‖R_A x − r_b‖ (R_A
// the top-left p × p block, r_b the first p entries of the last column): the same
// solution, the same AᵀA = R_AᵀR_A, the same singular values.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Dense>

namespace clutchopt::fit {

class RowBlockQr {
 public:
  /// The largest number of rows AddRows takes at once.
  static constexpr std::size_t kBlockRows = 256;

  explicit RowBlockQr(std::size_t columns);
  std::size_t Columns() const { return columns_; }
  /// Adds `rows` <= kBlockRows rows given column-major in `block` (column j at
  /// block + j · rows); `block` is overwritten.
  void AddRows(double* block, std::size_t rows);
  /// The upper-triangular factor of every row added so far (q × q, zero below the diagonal).
  const Eigen::MatrixXd& R() const { return r_; }

 private:
  std::size_t columns_;
  Eigen::MatrixXd r_;
};

}  // namespace clutchopt::fit
