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
// Newton steps on the points near the border between two full passes, at most.
constexpr int kLocalSteps = 8;

// The buffers of one block of points, allocated once per fit.
struct Block {
  explicit Block(std::size_t p)
      : x(kBlockRows), basis(p * kBlockRows), residual(kBlockRows), root(kBlockRows), psi(kBlockRows), loss(kBlockRows), ones(kBlockRows, 1.0) {}
  std::vector<double> x, basis, residual, root, psi, loss, ones;  // loss: ρ(r_i²); ones: 1 (a sum as a dot product)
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
  for (std::size_t j = 0; j < p; ++j) {
    const double* column = block.basis.data() + j * m;
    const double coefficient = b[j];
    for (std::size_t i = 0; i < m; ++i) residual[i] += column[i] * coefficient;
  }
  const double* force = force_N.data() + start;
  double* root = block.root.data();
  if (unit_weights) {
    for (std::size_t i = 0; i < m; ++i) root[i] = 1.0, residual[i] = force[i] - residual[i];  // 1 · r: the same bits
  } else {
    for (std::size_t i = 0; i < m; ++i) root[i] = std::sqrt(weight[start + i]);
    for (std::size_t i = 0; i < m; ++i) residual[i] = root[i] * (force[i] - residual[i]);
  }
}

// One Newton pass at b: F(b), ∇F(b), and the sides of the points (`inside`, updated), H
// (lower triangle) updated by ± w_i φ φᵀ for every point that changed side. The points
// within `border_N` of the border (||e_i| − a / sqrt(w_i)| <= border_N, e_i = y_i − φᵀb
// in N) are listed in `near_border` (up to its size less a block; `complete` false beyond).
struct Pass {
  double objective = 0.0;
  std::size_t changed = 0, inliers = 0;
  Eigen::VectorXd gradient;
  bool complete = true;        // near_border holds every point within border_N of the border
  std::size_t near_border = 0;  // how many it holds
};

Pass Evaluate(const PolynomialBasis& basis, const std::vector<double>& travel_m, const std::vector<double>& force_N,
              const std::vector<double>& weight, bool unit_weights, double a, const std::vector<double>& b,
              std::vector<unsigned char>& inside, Eigen::MatrixXd& hessian, Block& block, double border_N,
              std::vector<std::size_t>& near_border) {
  const std::size_t n = travel_m.size(), p = basis.Size();
  Pass pass;
  pass.gradient = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p));
  std::size_t listed = 0;
  for (std::size_t start = 0; start < n; start += kBlockRows) {
    const std::size_t m = std::min(kBlockRows, n - start);
    Residuals(basis, travel_m, force_N, weight, unit_weights, b, start, m, block);
    // ρ(r²) = t² + 2a(|r| − t) and ψ = clamp(r, −a, a) = copysign(t, r), t = min(|r|, a):
    // branch-free; F summed with Dot's four partial sums.
    const double* residual = block.residual.data();
    const double* root = block.root.data();
    double* psi = block.psi.data();
    double* loss = block.loss.data();
    for (std::size_t i = 0; i < m; ++i) {
      const double r = residual[i], magnitude = std::fabs(r), t = std::min(magnitude, a);
      loss[i] = t * t + 2.0 * a * (magnitude - t);
      psi[i] = std::copysign(t, r) * root[i];  // ψ_i sqrt(w_i)
    }
    pass.objective += Dot(loss, block.ones.data(), m);
    // Near the border: ||r_i| − a| <= sqrt(w_i) border_N (+ the rounding of r_i), listed
    // branch-free (every index is written, the count advances only for a listed one).
    if (pass.complete && listed + m <= near_border.size()) {
      std::size_t* list = near_border.data() + listed;
      std::size_t count = 0;
      for (std::size_t i = 0; i < m; ++i) {
        list[count] = start + i;
        count += std::fabs(std::fabs(residual[i]) - a) <= border_N * root[i] + 1e-12 * a ? 1 : 0;
      }
      listed += count;
    } else {
      pass.complete = false;
    }
    unsigned char* sides = inside.data() + start;
    for (std::size_t i = 0; i < m; ++i) {
      const double magnitude = std::fabs(residual[i]);
      const unsigned char in = magnitude <= a ? 1 : 0;
      pass.inliers += in;
      if (sides[i] == in) continue;
      // Changed side: H ± w_i φ φᵀ.
      ++pass.changed;
      sides[i] = in;
      const double w = (in ? 1.0 : -1.0) * root[i] * root[i];
      for (std::size_t j = 0; j < p; ++j) {
        const double wj = w * block.basis[j * m + i];
        for (std::size_t k = 0; k <= j; ++k) hessian(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(k)) += wj * block.basis[k * m + i];
      }
    }
    for (std::size_t j = 0; j < p; ++j) pass.gradient(static_cast<Eigen::Index>(j)) -= Dot(psi, block.basis.data() + j * m, m);
  }
  pass.objective *= 0.5;
  pass.near_border = listed;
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
  // The points near the border (within an eighth of the scale, in N for the heaviest
  // point): while b moves every fitted force by less than that, only they can cross it.
  const double largest_root = unit_weights ? 1.0 : std::sqrt(*std::max_element(weight.begin(), weight.end()));
  const auto [lowest_force, highest_force] = std::minmax_element(force_N.begin(), force_N.end());
  const double largest_force = std::max(std::fabs(*lowest_force), std::fabs(*highest_force));
  const double border_N = 0.125 * scale_N / largest_root;
  std::vector<std::size_t> near_border(n / 4 + kBlockRows);
  double previous_objective = std::numeric_limits<double>::infinity();
  bool newton_point = true;  // b is a full Newton step from the sets of the pass before (or the squared-loss minimiser)
  for (int iteration = 0; iteration < max_iterations; ++iteration) {
    const Pass pass = Evaluate(basis, travel_m, force_N, weight, unit_weights, scale_N, b, inside, hessian, block, border_N, near_border);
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
    // Local Newton steps. While b stays within ‖b − b_pass‖₁ < border_N of this pass's point
    // b_pass, only the listed points can have changed side (every |φ_j| <= 1: Chebyshev T_j
    // on [−1, 1] times x / max|x| <= 1, so no e_i moves by more than that, + rounding):
    // they are checked one by one instead of in a pass. b minimises the quadratic Q_S of
    // the sides S it was solved with, so ∇F(b) = ∇F(b) − ∇Q_S(b) is a sum over the points
    // that changed side only, of −(ψ_i − ψ_i^S) sqrt(w_i) φ_i (ψ^S = r_i inside S, a sign(r_i)
    // outside; no outlier can change sign within the reach). None changed: b is the minimiser.
    if (!pass.complete) continue;
    for (int local = 0; local < kLocalSteps; ++local) {
      double reach_N = 0.0;
      for (std::size_t k = 0; k < p; ++k) reach_N += std::fabs(b[k] - previous[k]);
      reach_N = reach_N * (1.0 + 1e-9) + 1e-12 * (largest_force + Eigen::Map<const Eigen::VectorXd>(b.data(), q).lpNorm<1>());
      if (!(reach_N < border_N)) break;  // a full pass
      Eigen::VectorXd gradient = Eigen::VectorXd::Zero(q);
      std::size_t changed = 0;
      // The listed points a block at a time (gathered; Columns and the sum as in a pass).
      for (std::size_t first = 0; first < pass.near_border; first += kBlockRows) {
        const std::size_t m = std::min(kBlockRows, pass.near_border - first);
        const std::size_t* listed = near_border.data() + first;
        for (std::size_t k = 0; k < m; ++k) block.x[k] = travel_m[listed[k]] * 1e3;
        basis.Columns(block.x.data(), m, block.basis.data(), m);
        for (std::size_t k = 0; k < m; ++k) block.residual[k] = 0.0;
        for (std::size_t j = 0; j < p; ++j)
          for (std::size_t k = 0; k < m; ++k) block.residual[k] += block.basis[j * m + k] * b[j];
        for (std::size_t k = 0; k < m; ++k) {
          const std::size_t i = listed[k];
          const double root = unit_weights ? 1.0 : std::sqrt(weight[i]);
          const double r = root * (force_N[i] - block.residual[k]);
          const unsigned char in = std::fabs(r) <= scale_N ? 1 : 0;
          if (in == inside[i]) continue;
          ++changed;
          const double difference = (in ? r : std::copysign(scale_N, r)) - (inside[i] ? r : std::copysign(scale_N, r));  // ψ − ψ^S
          const double w = (in ? 1.0 : -1.0) * root * root;
          for (std::size_t j = 0; j < p; ++j) {
            const double phi_j = block.basis[j * m + k];
            gradient(static_cast<Eigen::Index>(j)) -= difference * root * phi_j;
            for (std::size_t l = 0; l <= j; ++l) hessian(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(l)) += w * phi_j * block.basis[l * m + k];
          }
          inside[i] = in;
        }
      }
      if (changed == 0) {
        fit.converged = true;
        break;
      }
      const Eigen::LLT<Eigen::MatrixXd> local_cholesky(hessian);
      if (local_cholesky.info() != Eigen::Success) return fit;
      const Eigen::VectorXd local_step = local_cholesky.solve(-gradient);
      if (!local_step.allFinite()) return fit;
      for (std::size_t k = 0; k < p; ++k) b[k] += local_step(static_cast<Eigen::Index>(k));
    }
    if (fit.converged) break;
    // The next full pass at b compares F with this pass's F at `previous` and halves b
    // towards it if F rose (the local steps, like the full ones, can overshoot).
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
