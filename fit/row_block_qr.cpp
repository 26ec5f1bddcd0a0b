#include "fit/row_block_qr.hpp"

#include <cmath>
#include <stdexcept>

#include "fit/dot_product.hpp"

namespace clutchopt::fit {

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
