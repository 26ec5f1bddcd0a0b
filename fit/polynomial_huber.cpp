#include "fit/polynomial_huber.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "fit/dot_product.hpp"
#include "fit/row_block_qr.hpp"

namespace clutchopt::fit {
namespace {

constexpr std::size_t kBlockRows = RowBlockQr::kBlockRows;

// The buffers of one block of points, allocated once per fit.
struct Block {
  explicit Block(std::size_t p)
      : x(kBlockRows), basis(p * kBlockRows), residual(kBlockRows), root(kBlockRows), psi(kBlockRows), side(kBlockRows) {}
  std::vector<double> x, basis, residual, root, psi;
  std::vector<unsigned char> side;  // 1 inlier, 0 outlier
};

// Points [start, start + m): φ_j(x_i) column-major into block.basis, sqrt(w_i) into
// block.root and r_i = sqrt(w_i) (y_i − φ(x_i)ᵀ b) into block.residual.
void Residuals(const PolynomialBasis& basis, const std::vector<double>& travel_m, const std::vector<double>& force_N,
               const std::vector<double>& weight, bool unit_weights, const std::vector<double>& b, std::size_t start, std::size_t m,
               Block& block) {
  const std::size_t p = basis.Size();
  for (std::size_t i = 0; i < m; ++i) block.x[i] = travel_m[start + i] * 1e3;
  basis.Columns(block.x.data(), m, block.basis.data(), m);
  double* residual = block.residual.data();
  for (std::size_t i = 0; i < m; ++i) residual[i] = 0.0;
  for (std::size_t j = 0; j < p; ++j)
    for (std::size_t i = 0; i < m; ++i) residual[i] += block.basis[j * m + i] * b[j];
  for (std::size_t i = 0; i < m; ++i) {
    block.root[i] = unit_weights ? 1.0 : std::sqrt(weight[start + i]);
    residual[i] = block.root[i] * (force_N[start + i] - residual[i]);
  }
}

// One Newton pass at b: F(b), ∇F(b), and the sides of the points (`inside`, updated), H
// (lower triangle) updated by ± w_i φ φᵀ for every point that changed side.
struct Pass {
  double objective = 0.0;
  std::size_t changed = 0, inliers = 0;
  Eigen::VectorXd gradient;
};

Pass Evaluate(const PolynomialBasis& basis, const std::vector<double>& travel_m, const std::vector<double>& force_N,
              const std::vector<double>& weight, bool unit_weights, double a, const std::vector<double>& b,
              std::vector<unsigned char>& inside, Eigen::MatrixXd& hessian, Block& block) {
  const std::size_t n = travel_m.size(), p = basis.Size();
  Pass pass;
  pass.gradient = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p));
  for (std::size_t start = 0; start < n; start += kBlockRows) {
    const std::size_t m = std::min(kBlockRows, n - start);
    Residuals(basis, travel_m, force_N, weight, unit_weights, b, start, m, block);
    // Branch-free over the block (the sides are data, not predictable branches):
    // ρ(r²) = t² + 2a(|r| − t) and ψ = clamp(r, −a, a) = copysign(t, r), t = min(|r|, a).
    double objective = 0.0;
    std::size_t inliers = 0;
    for (std::size_t i = 0; i < m; ++i) {
      const double r = block.residual[i], magnitude = std::fabs(r), t = std::min(magnitude, a);
      objective += t * t + 2.0 * a * (magnitude - t);
      block.psi[i] = std::copysign(t, r) * block.root[i];  // ψ_i sqrt(w_i)
      block.side[i] = magnitude <= a ? 1 : 0;
      inliers += block.side[i];
    }
    pass.objective += objective;
    pass.inliers += inliers;
    unsigned char* sides = inside.data() + start;
    for (std::size_t i = 0; i < m; ++i) {
      if (sides[i] == block.side[i]) continue;
      // Changed side: H ± w_i φ φᵀ.
      ++pass.changed;
      sides[i] = block.side[i];
      const double w = (block.side[i] ? 1.0 : -1.0) * block.root[i] * block.root[i];
      for (std::size_t j = 0; j < p; ++j) {
        const double wj = w * block.basis[j * m + i];
        for (std::size_t k = 0; k <= j; ++k) hessian(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) += wj * block.basis[k * m + i];
      }
    }
    for (std::size_t j = 0; j < p; ++j) pass.gradient(static_cast<Eigen::Index>(j)) -= Dot(block.psi.data(), block.basis.data() + j * m, m);
  }
  pass.objective *= 0.5;
  return pass;
}

}  // namespace

PolynomialHuberFit FitPolynomialHuber(const PolynomialBasis& basis, const std::vector<double>& travel_m,
                                      const std::vector<double>& force_N, const std::vector<double>& weight, bool unit_weights,
                                      double scale_N, const std::vector<double>& start, const Eigen::MatrixXd& normal_matrix,
                                      int max_iterations) {
  const std::size_t n = travel_m.size(), p = basis.Size();
  const auto q = static_cast<Eigen::Index>(p);
  if (normal_matrix.rows() != q || normal_matrix.cols() != q || start.size() != p)
    throw std::invalid_argument("FitPolynomialHuber: start or normal matrix of the wrong size");
  PolynomialHuberFit fit;
  Block block(p);
  std::vector<double> b = start, previous = start;
  // Every point counts as an inlier of H = AᵀA at first; the first pass removes the outliers.
  std::vector<unsigned char> inside(n, 1);
  Eigen::MatrixXd hessian = normal_matrix;
  double previous_objective = std::numeric_limits<double>::infinity();
  bool newton_point = true;  // b is a full Newton step from the sets of the pass before (or the squared-loss minimiser)
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Pass pass = Evaluate(basis, travel_m, force_N, weight, unit_weights, scale_N, b, inside, hessian, block);
    fit.iterations = iteration + 1;
    if (pass.objective > previous_objective * (1.0 + 1e-15)) {
      // The full step raised F: halve it (F is convex along the step, so this terminates).
      for (std::size_t k = 0; k < p; ++k) b[k] = 0.5 * (previous[k] + b[k]);
      newton_point = false;
      continue;
    }
    if (pass.inliers <= p) return fit;  // too few inliers for the quadratic's Hessian
    const Eigen::LLT<Eigen::MatrixXd> cholesky(hessian);  // reads the lower triangle
    if (cholesky.info() != Eigen::Success) return fit;
    const Eigen::VectorXd diagonal = cholesky.matrixLLT().diagonal().cwiseAbs();
    if (!(diagonal.minCoeff() > 1e-12 * diagonal.maxCoeff())) return fit;  // singular inlier system
    const Eigen::VectorXd step = cholesky.solve(-pass.gradient);
    if (!step.allFinite()) return fit;
    // Converged: the sets b was solved with (b minimises their quadratic; this last step
    // only refines its rounding), or a step that no longer moves b (a point on the
    // inlier/outlier border can flip with the last bit of b).
    const bool same_sets = pass.changed == 0 && newton_point;
    previous = b, previous_objective = pass.objective;
    for (std::size_t k = 0; k < p; ++k) b[k] += step(static_cast<Eigen::Index>(k));
    newton_point = true;
    if (same_sets || step.norm() <= 1e-14 * Eigen::Map<const Eigen::VectorXd>(b.data(), q).norm()) {
      fit.converged = true;
      break;
    }
  }
  if (fit.converged) fit.coefficients = b;
  return fit;
}

void AddRobustifiedRows(const double* basis, std::size_t p, std::size_t m, const double* scaled_abs_residual, const double* root,
                        double scale_N, double* rows, RowBlockQr& qr) {
  for (std::size_t i = 0; i < m; ++i) {
    const double magnitude = scaled_abs_residual[i];
    const double scale = root[i] * (magnitude <= scale_N ? 1.0 : std::sqrt(scale_N / magnitude));  // sqrt(ρ'(r²)) sqrt(w)
    for (std::size_t j = 0; j < p; ++j) rows[j * m + i] = scale * basis[j * m + i];
  }
  qr.AddRows(rows, m);
}

}  // namespace clutchopt::fit
