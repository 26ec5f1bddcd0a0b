#include "fit/row_block_qr.hpp"

#include <cmath>
#include <stdexcept>

namespace clutchopt::fit {
namespace {

// Σ a_i b_i with four partial sums (independent chains the compiler can vectorise; a single
// running sum is bound by the latency of one addition per element).
double Dot(const double* a, const double* b, std::size_t n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace

RowBlockQr::RowBlockQr(std::size_t columns) : columns_(columns), r_(Eigen::MatrixXd::Zero(Eigen::Index(columns), Eigen::Index(columns))) {
  if (columns == 0) throw std::invalid_argument("RowBlockQr: no columns");
}

void RowBlockQr::AddRows(double* block, std::size_t rows) {
  if (rows > kBlockRows) throw std::invalid_argument("RowBlockQr: more than kBlockRows rows at once");
  const std::size_t q = columns_;
  double* r = r_.data();  // column-major, leading dimension q
  for (std::size_t k = 0; k < q; ++k) {
    double* v = block + k * rows;
    const double squares = Dot(v, v, rows);
    if (squares == 0.0) continue;  // the block's column k is already zero: H = I
    const double alpha = r[k + k * q];
    const double norm = std::sqrt(alpha * alpha + squares);  // no overflow: |entries| <= ~1e20 for fit data
    const double beta = alpha >= 0.0 ? -norm : norm;
    const double tau = (beta - alpha) / beta;
    const double scale = 1.0 / (alpha - beta);
    for (std::size_t i = 0; i < rows; ++i) v[i] *= scale;
    r[k + k * q] = beta;
    for (std::size_t j = k + 1; j < q; ++j) {
      double* c = block + j * rows;
      const double w = tau * (r[k + j * q] + Dot(v, c, rows));
      r[k + j * q] -= w;
      for (std::size_t i = 0; i < rows; ++i) c[i] -= w * v[i];
    }
  }
}

}  // namespace clutchopt::fit
