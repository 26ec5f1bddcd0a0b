#include "fit/polynomial_basis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace clutchopt::fit {
namespace {

// Polynomials as coefficient vectors, lowest power first.
using Poly = std::vector<double>;

// (alpha x + beta) · p
Poly TimesLinear(const Poly& p, double alpha, double beta) {
  Poly out(p.size() + 1, 0.0);
  for (std::size_t k = 0; k < p.size(); ++k) {
    out[k] += beta * p[k];
    out[k + 1] += alpha * p[k];
  }
  return out;
}

Poly Combine(const Poly& a, double scale_a, const Poly& b, double scale_b) {
  Poly out(std::max(a.size(), b.size()), 0.0);
  for (std::size_t k = 0; k < a.size(); ++k) out[k] += scale_a * a[k];
  for (std::size_t k = 0; k < b.size(); ++k) out[k] += scale_b * b[k];
  return out;
}

}  // namespace

PolynomialBasis PolynomialBasis::ForData(const std::vector<double>& x, int degree, bool intercept) {
  if (x.empty()) throw std::invalid_argument("PolynomialBasis: no data");
  const auto [low, high] = std::minmax_element(x.begin(), x.end());
  return ForRange(*low, *high, degree, intercept);
}

PolynomialBasis PolynomialBasis::ForRange(double low, double high, int degree, bool intercept) {
  if (degree < 1 || degree > 10) throw std::invalid_argument("polynomial degree " + std::to_string(degree) + " is outside 1..10");
  PolynomialBasis basis;
  basis.degree = degree;
  basis.intercept = intercept;
  basis.centre = 0.5 * (low + high);
  basis.half_width = 0.5 * (high - low);
  if (!(basis.half_width > 0.0)) throw std::invalid_argument("PolynomialBasis: zero travel range");
  basis.reference = std::max(std::fabs(low), std::fabs(high));
  return basis;
}

void PolynomialBasis::Row(double x, double* row) const {
  const double u = (x - centre) / half_width;
  const double front = intercept ? 1.0 : x / reference;
  const std::size_t size = Size();
  double previous = 1.0, current = u;
  for (std::size_t j = 0; j < size; ++j) {
    if (j == 0) {
      row[j] = front;
    } else if (j == 1) {
      row[j] = front * u;
    } else {
      const double next = 2.0 * u * current - previous;
      previous = current;
      current = next;
      row[j] = front * current;
    }
  }
}

void PolynomialBasis::Columns(const double* x, std::size_t n, double* out, std::size_t leading) const {
  const std::size_t size = Size();
  double* front = out;  // column 0: 1 or x / reference
  for (std::size_t i = 0; i < n; ++i) front[i] = intercept ? 1.0 : x[i] / reference;
  if (size == 1) return;
  double* u = out + leading;  // column 1 holds u until it is multiplied by the front
  for (std::size_t i = 0; i < n; ++i) u[i] = (x[i] - centre) / half_width;
  // T_j in columns 2.. first (they need u), front · u last.
  for (std::size_t j = 2; j < size; ++j) {
    double* next = out + j * leading;
    const double* current = out + (j - 1) * leading;
    if (j == 2) {
      for (std::size_t i = 0; i < n; ++i) next[i] = 2.0 * u[i] * u[i] - 1.0;
    } else {
      const double* previous = out + (j - 2) * leading;
      // columns j−1 and j−2 still hold T_{j−1} and T_{j−2} (j−2 >= 1 is u itself for j = 3)
      for (std::size_t i = 0; i < n; ++i) next[i] = 2.0 * u[i] * current[i] - previous[i];
    }
  }
  // Multiply by the front, highest column first (column 1 is u until the very end).
  for (std::size_t j = size; j-- > 1;) {
    double* column = out + j * leading;
    for (std::size_t i = 0; i < n; ++i) column[i] = front[i] * column[i];
  }
}

Eigen::MatrixXd PolynomialBasis::MonomialMap() const {
  // T_0 = 1, T_1 = u(x) = x / h − c / h, T_{j+1} = 2 u T_j − T_{j−1}, all as polynomials in x.
  const double alpha = 1.0 / half_width, beta = -centre / half_width;
  std::vector<Poly> chebyshev{Poly{1.0}, Poly{beta, alpha}};
  while (chebyshev.size() < Size()) {
    const std::size_t j = chebyshev.size() - 1;
    chebyshev.push_back(Combine(TimesLinear(chebyshev[j], 2.0 * alpha, 2.0 * beta), 1.0, chebyshev[j - 1], -1.0));
  }
  Eigen::MatrixXd map = Eigen::MatrixXd::Zero(degree + 1, static_cast<Eigen::Index>(Size()));
  for (std::size_t j = 0; j < Size(); ++j) {
    const Poly column = intercept ? chebyshev[j] : TimesLinear(chebyshev[j], 1.0 / reference, 0.0);
    for (std::size_t k = 0; k < column.size(); ++k) map(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(j)) = column[k];
  }
  return map;
}

LinearLeastSquares SolveLinearLeastSquares(const Eigen::MatrixXd& a, const Eigen::VectorXd& b) {
  LinearLeastSquares result;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
  result.rank = static_cast<int>(qr.rank());
  result.solution = qr.solve(b);
  // Small (n × p, p ≤ 11): the SVD of R gives the singular values of A (A P = Q R).
  const Eigen::MatrixXd r = qr.matrixR().topLeftCorner(a.cols(), a.cols()).triangularView<Eigen::Upper>();
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(r, Eigen::ComputeFullV);
  const Eigen::VectorXd sigma = svd.singularValues();
  result.condition_number = sigma(sigma.size() - 1) > 0.0 ? sigma(0) / sigma(sigma.size() - 1)
                                                          : std::numeric_limits<double>::infinity();
  // (AᵀA)⁻¹ = P (RᵀR)⁻¹ Pᵀ, (RᵀR)⁻¹ = V Σ⁻² Vᵀ.
  Eigen::VectorXd inverse_square = sigma.array().square().inverse();
  const Eigen::MatrixXd inner = svd.matrixV() * inverse_square.asDiagonal() * svd.matrixV().transpose();
  const auto& permutation = qr.colsPermutation();
  result.inverse_normal_matrix = permutation * inner * permutation.transpose();
  result.normal_factor = r * permutation.transpose();
  return result;
}

}  // namespace clutchopt::fit
