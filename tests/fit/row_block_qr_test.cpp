// RowBlockQr against Eigen's HouseholderQR of the whole matrix (an independent
// implementation): the same RᵀR = MᵀM and the same |R_kk|, whatever the block sizes; a
// least-squares solution from the small factor equals the full problem's.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "fit/row_block_qr.hpp"

namespace fit_row_block_qr_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::fit::RowBlockQr;

namespace {

// Feeds the rows of `matrix` in blocks of 1, 2, ..., kBlockRows, cycling.
Eigen::MatrixXd BlockR(const Eigen::MatrixXd& matrix) {
  RowBlockQr qr(static_cast<std::size_t>(matrix.cols()));
  std::vector<double> block;
  Eigen::Index start = 0;
  std::size_t size = 1;
  while (start < matrix.rows()) {
    const auto m = std::min<Eigen::Index>(static_cast<Eigen::Index>(size), matrix.rows() - start);
    block.resize(static_cast<std::size_t>(m * matrix.cols()));
    Eigen::Map<Eigen::MatrixXd>(block.data(), m, matrix.cols()) = matrix.middleRows(start, m);
    qr.AddRows(block.data(), static_cast<std::size_t>(m));
    start += m;
    size = size % RowBlockQr::kBlockRows + 1;
  }
  return qr.R();
}

}  // namespace

TEST_CASE("row-block QR: the factor of the whole matrix, in any blocks") {
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const Eigen::Index columns : {1, 3, 7, 12}) {
    Eigen::MatrixXd matrix(3000, columns);
    for (Eigen::Index i = 0; i < matrix.size(); ++i) matrix.data()[i] = normal(random) * (1.0 + static_cast<double>(i % columns));
    const Eigen::MatrixXd r = BlockR(matrix);
    const Eigen::HouseholderQR<Eigen::MatrixXd> full(matrix);
    const Eigen::MatrixXd reference = full.matrixQR().topRows(columns).triangularView<Eigen::Upper>();
    INFO("columns " << columns);
    CHECK(r.triangularView<Eigen::StrictlyLower>().toDenseMatrix().isZero(0.0));
    const Eigen::MatrixXd gram = matrix.transpose() * matrix;
    CHECK(((r.transpose() * r) - gram).norm() < 1e-12 * gram.norm());
    for (Eigen::Index k = 0; k < columns; ++k) CHECK(std::fabs(std::fabs(r(k, k)) - std::fabs(reference(k, k))) < 1e-12 * std::fabs(reference(k, k)));
  }
}

TEST_CASE("row-block QR: least squares from the small factor equals the full problem's") {
  std::mt19937_64 random(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  Eigen::MatrixXd augmented(1000, 5);  // [A b]
  for (Eigen::Index i = 0; i < augmented.rows(); ++i) {
    const double t = uniform(random);
    augmented.row(i) << 1.0, t, t * t, t * t * t, std::sin(3.0 * t) + 0.01 * uniform(random);
  }
  const Eigen::MatrixXd r = BlockR(augmented);
  const Eigen::VectorXd small = r.topLeftCorner(4, 4).triangularView<Eigen::Upper>().solve(r.col(4).head(4));
  const Eigen::VectorXd full = augmented.leftCols(4).colPivHouseholderQr().solve(augmented.col(4));
  CHECK((small - full).norm() < 1e-12 * full.norm());
  // |R_44| is the residual norm ‖A x − b‖.
  CHECK(std::fabs(std::fabs(r(4, 4)) - (augmented.leftCols(4) * full - augmented.col(4)).norm()) < 1e-12);
}

TEST_CASE("row-block QR: zero rows and too many rows") {
  RowBlockQr qr(2);
  std::vector<double> zeros(8, 0.0);
  qr.AddRows(zeros.data(), 4);
  CHECK(qr.R().isZero(0.0));
  std::vector<double> too_many(2 * (RowBlockQr::kBlockRows + 1), 1.0);
  CHECK_THROWS_AS(qr.AddRows(too_many.data(), RowBlockQr::kBlockRows + 1), std::invalid_argument);
  CHECK_THROWS_AS(RowBlockQr(0), std::invalid_argument);
}

}  // namespace fit_row_block_qr_test
