// FitPolynomialHuber (Newton on the Hessian updated by the points that change sides, local
// steps on the points near the border) against properties derived here, independently:
// the gradient of F(b) = ½ Σ ρ(w_i e_i²) by central differences is zero at its b (F is
// piecewise quadratic, so a central difference that crosses no border is exact but for
// rounding), F rises in every coordinate direction, the minimiser is the squared-loss
// solution (Eigen's QR of the design built here) when no point is an outlier, and the
// robustified rows' factor has RᵀR = J_robᵀ J_rob of J_rob built here.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "fit/polynomial_basis.hpp"
#include "fit/polynomial_huber.hpp"
#include "fit/row_block_qr.hpp"

namespace fit_polynomial_huber_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::fit;

namespace {

struct Points {
  std::vector<double> travel_m, force_N, weight;
};

// A cubic-ish force over 0..8 mm, N(0, 10 N) noise, every 97th point +-250 N.
Points Data(std::size_t n, bool weighted, unsigned seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> noise(0.0, 10.0);
  Points points;
  for (std::size_t i = 0; i < n; ++i) {
    const double travel = 8e-3 * static_cast<double>(i) / static_cast<double>(n - 1), x = travel * 1e3;
    points.travel_m.push_back(travel);
    points.force_N.push_back(900.0 * x - 160.0 * x * x + 9.0 * x * x * x + noise(random) + (i % 97 == 13 ? (i % 2 ? 250.0 : -250.0) : 0.0));
    points.weight.push_back(weighted ? 0.5 + static_cast<double>(i % 4) : 1.0);
  }
  return points;
}

// The design matrix with rows sqrt(w_i) φ(x_i) (built here from PolynomialBasis::Row).
Eigen::MatrixXd Design(const PolynomialBasis& basis, const Points& points) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(points.travel_m.size()), static_cast<Eigen::Index>(basis.Size()));
  std::vector<double> row(basis.Size());
  for (Eigen::Index i = 0; i < a.rows(); ++i) {
    basis.Row(points.travel_m[static_cast<std::size_t>(i)] * 1e3, row.data());
    for (Eigen::Index j = 0; j < a.cols(); ++j) a(i, j) = std::sqrt(points.weight[static_cast<std::size_t>(i)]) * row[static_cast<std::size_t>(j)];
  }
  return a;
}

// F(b) = ½ Σ ρ(r_i²), r_i = sqrt(w_i) (y_i − φᵀb), ρ(s) = s or 2a sqrt(s) − a² (a plain loop).
double Objective(const Eigen::MatrixXd& design, const Points& points, double a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd fitted = design * b;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < design.rows(); ++i) {
    const double root = std::sqrt(points.weight[static_cast<std::size_t>(i)]);
    const double r = std::fabs(root * points.force_N[static_cast<std::size_t>(i)] - fitted(i));
    sum += r <= a ? r * r : 2.0 * a * r - a * a;
  }
  return 0.5 * sum;
}

struct Solved {
  PolynomialBasis basis;
  Eigen::MatrixXd design;
  PolynomialHuberFit fit;
};

Solved Solve(const Points& points, int degree, bool intercept, double a) {
  Solved solved;
  solved.basis = PolynomialBasis::ForData(std::vector<double>{0.0, 8.0}, degree, intercept);
  solved.design = Design(solved.basis, points);
  Eigen::VectorXd z(solved.design.rows());
  for (Eigen::Index i = 0; i < z.size(); ++i)
    z(i) = std::sqrt(points.weight[static_cast<std::size_t>(i)]) * points.force_N[static_cast<std::size_t>(i)];
  const Eigen::VectorXd squared = solved.design.householderQr().solve(z);
  const bool unit = std::all_of(points.weight.begin(), points.weight.end(), [](double w) { return w == 1.0; });
  solved.fit = FitPolynomialHuber(solved.basis, points.travel_m, points.force_N, points.weight, unit, a,
                                  std::vector<double>(squared.data(), squared.data() + squared.size()),
                                  solved.design.transpose() * solved.design, 500);
  return solved;
}

// max_k |∂F/∂b_k| by central differences, relative to Σ_i |∂ρ_i/∂b_k| (the scale of the
// gradient's terms: a gradient is "zero" when it is a rounding error of that sum).
double RelativeGradient(const Solved& solved, const Points& points, double a, const Eigen::VectorXd& b) {
  double worst = 0.0;
  const Eigen::VectorXd fitted = solved.design * b;
  for (Eigen::Index k = 0; k < b.size(); ++k) {
    const double h = 1e-7 * (1.0 + std::fabs(b(k)));
    Eigen::VectorXd up = b, down = b;
    up(k) += h, down(k) -= h;
    const double derivative = (Objective(solved.design, points, a, up) - Objective(solved.design, points, a, down)) / (2.0 * h);
    double scale = 0.0;
    for (Eigen::Index i = 0; i < fitted.size(); ++i) {
      const double r = std::sqrt(points.weight[static_cast<std::size_t>(i)]) * points.force_N[static_cast<std::size_t>(i)] - fitted(i);
      scale += std::min(std::fabs(r), a) * std::fabs(solved.design(i, k));
    }
    worst = std::max(worst, std::fabs(derivative) / scale);
  }
  return worst;
}

Eigen::VectorXd Coefficients(const PolynomialHuberFit& fit) { return Eigen::Map<const Eigen::VectorXd>(fit.coefficients.data(), static_cast<Eigen::Index>(fit.coefficients.size())); }

}  // namespace

TEST_CASE("polynomial Huber fit: zero gradient and a minimum, unit and varied weights") {
  struct Case {
    int degree;
    bool intercept, weighted;
    double scale_N;
  };
  for (const Case& c : {Case{5, false, false, 20.0}, Case{3, true, true, 8.0}, Case{8, true, false, 12.0}}) {
    INFO("degree " << c.degree << ", intercept " << c.intercept << ", weighted " << c.weighted << ", a = " << c.scale_N);
    const Points points = Data(3000, c.weighted, 7);
    const Solved solved = Solve(points, c.degree, c.intercept, c.scale_N);
    REQUIRE(solved.fit.converged);
    const Eigen::VectorXd b = Coefficients(solved.fit);
    // Rounding of the difference quotient: ~1e-16 |F| / h against a gradient scale ~|F| / |b|.
    CHECK(RelativeGradient(solved, points, c.scale_N, b) < 1e-6);
    // The check can fail: 1e-4 of the largest coefficient away the gradient is far from zero.
    Eigen::VectorXd moved = b;
    moved(0) += 1e-4 * b.cwiseAbs().maxCoeff();
    CHECK(RelativeGradient(solved, points, c.scale_N, moved) > 1e-4);
    const double minimum = Objective(solved.design, points, c.scale_N, b);
    for (Eigen::Index k = 0; k < b.size(); ++k)
      for (const double sign : {-1.0, 1.0}) {
        Eigen::VectorXd other = b;
        other(k) += sign * 1e-3 * (1.0 + std::fabs(b(k)));
        CHECK(Objective(solved.design, points, c.scale_N, other) > minimum);
      }
  }
}

TEST_CASE("polynomial Huber fit: every point near the border (the list overflows: full passes only)") {
  // y = cubic ± (a + 0.02 u), u in [−1, 1], signs alternating: every residual near ±a.
  const double a = 5.0;
  Points points = Data(2000, false, 11);
  std::mt19937_64 random(13);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (std::size_t i = 0; i < points.force_N.size(); ++i) {
    const double x = points.travel_m[i] * 1e3;
    points.force_N[i] = 900.0 * x - 160.0 * x * x + 9.0 * x * x * x + (i % 2 ? 1.0 : -1.0) * (a + 0.02 * uniform(random));
  }
  const Solved solved = Solve(points, 5, false, a);
  REQUIRE(solved.fit.converged);
  const Eigen::VectorXd b = Coefficients(solved.fit);
  CHECK(RelativeGradient(solved, points, a, b) < 1e-6);
  const double minimum = Objective(solved.design, points, a, b);
  for (Eigen::Index k = 0; k < b.size(); ++k) {
    Eigen::VectorXd other = b;
    other(k) += 1e-3 * (1.0 + std::fabs(b(k)));
    CHECK(Objective(solved.design, points, a, other) > minimum);
  }
}

TEST_CASE("polynomial Huber fit: no outlier at the squared-loss solution leaves it unchanged") {
  const Points points = Data(1000, true, 3);
  const Solved solved = Solve(points, 4, false, 1e6);  // a far above every residual
  REQUIRE(solved.fit.converged);
  CHECK(solved.fit.iterations == 1);
  Eigen::VectorXd z(solved.design.rows());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = std::sqrt(points.weight[static_cast<std::size_t>(i)]) * points.force_N[static_cast<std::size_t>(i)];
  const Eigen::VectorXd squared = solved.design.colPivHouseholderQr().solve(z);
  CHECK((Coefficients(solved.fit) - squared).norm() < 1e-11 * squared.norm());
}

TEST_CASE("polynomial Huber fit: too few inliers is not converged (the caller falls back to Ceres)") {
  const Points points = Data(500, false, 5);
  const Solved solved = Solve(points, 5, false, 1e-9);  // every point an outlier
  CHECK_FALSE(solved.fit.converged);
  CHECK(solved.fit.coefficients.empty());
}

TEST_CASE("polynomial Huber fit: the robustified rows' factor") {
  const Points points = Data(700, true, 9);
  const PolynomialBasis basis = PolynomialBasis::ForData(std::vector<double>{0.0, 8.0}, 5, false);
  const std::size_t p = basis.Size();
  const Eigen::MatrixXd design = Design(basis, points);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(static_cast<Eigen::Index>(p), 300.0, -50.0);
  const double a = 15.0;
  // J_rob rows: sqrt(ρ'(r²)) sqrt(w) φ with ρ' = 1 inside, a / |r| outside, built here.
  Eigen::MatrixXd robust = design;
  std::vector<double> magnitude(points.force_N.size()), root(points.force_N.size());
  const Eigen::VectorXd fitted = design * b;
  for (Eigen::Index i = 0; i < design.rows(); ++i) {
    const auto k = static_cast<std::size_t>(i);
    root[k] = std::sqrt(points.weight[k]);
    magnitude[k] = std::fabs(root[k] * points.force_N[k] - fitted(i));
    if (magnitude[k] > a) robust.row(i) *= std::sqrt(a / magnitude[k]);
  }
  RowBlockQr qr(p);
  std::vector<double> columns(p * RowBlockQr::kBlockRows), rows(p * RowBlockQr::kBlockRows), x(RowBlockQr::kBlockRows);
  for (std::size_t start = 0; start < points.travel_m.size(); start += RowBlockQr::kBlockRows) {
    const std::size_t m = std::min(RowBlockQr::kBlockRows, points.travel_m.size() - start);
    for (std::size_t i = 0; i < m; ++i) x[i] = points.travel_m[start + i] * 1e3;
    basis.Columns(x.data(), m, columns.data(), m);
    AddRobustifiedRows(columns.data(), p, m, magnitude.data() + start, root.data() + start, a, rows.data(), qr);
  }
  const Eigen::MatrixXd gram = robust.transpose() * robust;
  CHECK((qr.R().transpose() * qr.R() - gram).norm() < 1e-12 * gram.norm());
}

}  // namespace fit_polynomial_huber_test
