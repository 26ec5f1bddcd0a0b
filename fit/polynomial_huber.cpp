#include "fit/polynomial_huber.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "fit/row_block_qr.hpp"

namespace clutchopt::fit {
namespace {

constexpr std::size_t kBlockRows = RowBlockQr::kBlockRows;

// One pass at coefficients b: F(b), how many points changed side since `inside` (updated),
// and the QR of the inliers' [B z] with the outliers' g. With `robustified` set, also the QR
// of the robustified rows sqrt(ρ'(r²)) sqrt(w) φ.
struct Pass {
  double objective = 0.0;
  std::size_t changed = 0, inliers = 0;
  Eigen::MatrixXd inlier_r;  // (p + 1) × (p + 1)
  Eigen::VectorXd outlier_gradient;
  Eigen::MatrixXd robustified_r;  // p × p, when asked
};

Pass Evaluate(const PolynomialBasis& basis, const std::vector<double>& travel_m, const std::vector<double>& force_N,
              const std::vector<double>& weight, bool unit_weights, double a, const std::vector<double>& b,
              std::vector<unsigned char>& inside, bool robustified) {
  const std::size_t n = travel_m.size(), p = basis.Size();
  RowBlockQr inlier_qr(p + 1), robust_qr(robustified ? p : 1);
  Pass pass;
  pass.outlier_gradient = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p));
  std::vector<double> block(p * kBlockRows), x(kBlockRows), rows((p + 1) * kBlockRows), robust(robustified ? p * kBlockRows : 0);
  std::vector<double> residual(kBlockRows), root(kBlockRows);
  for (std::size_t start = 0; start < n; start += kBlockRows) {
    const std::size_t m = std::min(kBlockRows, n - start);
    for (std::size_t i = 0; i < m; ++i) x[i] = travel_m[start + i] * 1e3;
    basis.Columns(x.data(), m, block.data(), m);
    for (std::size_t i = 0; i < m; ++i) residual[i] = 0.0;
    for (std::size_t j = 0; j < p; ++j)
      for (std::size_t i = 0; i < m; ++i) residual[i] += block[j * m + i] * b[j];
    for (std::size_t i = 0; i < m; ++i) {
      root[i] = unit_weights ? 1.0 : std::sqrt(weight[start + i]);
      residual[i] = root[i] * (force_N[start + i] - residual[i]);
    }
    // Inliers into the block's first rows (compacted), outliers into g.
    std::size_t count = 0;
    std::size_t inlier_index[kBlockRows];
    for (std::size_t i = 0; i < m; ++i) {
      const double r = residual[i], magnitude = std::fabs(r);
      const bool in = magnitude <= a;
      pass.objective += in ? r * r : 2.0 * a * magnitude - a * a;
      pass.changed += (inside[start + i] != 0) != in ? 1 : 0;
      inside[start + i] = in ? 1 : 0;
      if (in) {
        inlier_index[count++] = i;
      } else {
        const double factor = a * std::copysign(1.0, r) * root[i];
        for (std::size_t j = 0; j < p; ++j) pass.outlier_gradient(static_cast<Eigen::Index>(j)) += factor * block[j * m + i];
      }
    }
    for (std::size_t j = 0; j < p; ++j)
      for (std::size_t k = 0; k < count; ++k) rows[j * count + k] = root[inlier_index[k]] * block[j * m + inlier_index[k]];
    for (std::size_t k = 0; k < count; ++k) rows[p * count + k] = root[inlier_index[k]] * force_N[start + inlier_index[k]];
    if (count > 0) inlier_qr.AddRows(rows.data(), count);
    pass.inliers += count;
    if (robustified) {
      for (std::size_t i = 0; i < m; ++i) {
        const double magnitude = std::fabs(residual[i]);
        const double scale = root[i] * (magnitude <= a ? 1.0 : std::sqrt(a / magnitude));  // sqrt(ρ'(r²)) sqrt(w)
        for (std::size_t j = 0; j < p; ++j) robust[j * m + i] = scale * block[j * m + i];
      }
      robust_qr.AddRows(robust.data(), m);
    }
  }
  pass.objective *= 0.5;
  pass.inlier_r = inlier_qr.R();
  if (robustified) pass.robustified_r = robust_qr.R();
  return pass;
}

}  // namespace

PolynomialHuberFit FitPolynomialHuber(const PolynomialBasis& basis, const std::vector<double>& travel_m,
                                      const std::vector<double>& force_N, const std::vector<double>& weight, bool unit_weights,
                                      double scale_N, const std::vector<double>& start, int max_iterations) {
  const std::size_t p = basis.Size();
  const auto q = static_cast<Eigen::Index>(p);
  PolynomialHuberFit fit;
  std::vector<double> b = start, previous = start;
  std::vector<unsigned char> inside(travel_m.size(), 2);  // 2: no side yet, every point counts as changed
  double previous_objective = std::numeric_limits<double>::infinity();
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    Pass pass = Evaluate(basis, travel_m, force_N, weight, unit_weights, scale_N, b, inside, false);
    fit.iterations = iteration + 1;
    if (pass.objective > previous_objective * (1.0 + 1e-15)) {
      // The full step raised F: halve it (F is convex along the step, so this terminates).
      for (std::size_t k = 0; k < p; ++k) b[k] = 0.5 * (previous[k] + b[k]);
      std::fill(inside.begin(), inside.end(), 2);
      continue;
    }
    if (pass.changed == 0) {  // the sets b was solved with: b is the minimiser
      fit.converged = true;
      break;
    }
    if (pass.inliers <= p) return fit;  // too few inliers for the quadratic's Hessian
    const Eigen::MatrixXd r = pass.inlier_r.topLeftCorner(q, q);
    const Eigen::VectorXd diagonal = r.diagonal().cwiseAbs();
    if (!(diagonal.minCoeff() > 1e-12 * diagonal.maxCoeff())) return fit;  // singular inlier system
    // R b = r_z + R⁻ᵀ g
    const Eigen::VectorXd shifted = r.triangularView<Eigen::Upper>().transpose().solve(pass.outlier_gradient);
    const Eigen::VectorXd next = r.triangularView<Eigen::Upper>().solve(pass.inlier_r.col(q).head(q) + shifted);
    if (!next.allFinite()) return fit;
    // A point on the inlier/outlier border can flip with the last bit of b: a step that no
    // longer moves b is the minimiser as well.
    const double step = (next - Eigen::Map<const Eigen::VectorXd>(b.data(), q)).norm();
    previous = b, previous_objective = pass.objective;
    for (std::size_t k = 0; k < p; ++k) b[k] = next(static_cast<Eigen::Index>(k));
    if (step <= 1e-14 * next.norm()) {
      fit.converged = true;
      break;
    }
  }
  if (!fit.converged) return fit;
  std::vector<unsigned char> sides(travel_m.size(), 2);
  fit.robustified_r = Evaluate(basis, travel_m, force_N, weight, unit_weights, scale_N, b, sides, true).robustified_r;
  fit.coefficients = b;
  return fit;
}

}  // namespace clutchopt::fit
