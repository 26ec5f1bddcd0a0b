// Polynomial fits (eq. 15): exact recovery, agreement with an independent quad-precision
// least-squares solution on badly scaled degree-10 data, interval coverage, the robust
// loss against outliers, the Ceres gradient check, and downward-region detection.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>


#include "fit/fit.hpp"
#include "fit/forms/polynomial_form.hpp"
#include "fit/gradient_check.hpp"
#include "model/diaphragm.hpp"

namespace fit_polynomial_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::fit;

namespace {

__extension__ typedef __float128 Quad;

ForceTravelData MakeData(const std::vector<double>& travel_mm, const std::vector<double>& force_N) {
  ForceTravelData data;
  data.file = "synthetic";
  for (std::size_t i = 0; i < travel_mm.size(); ++i) {
    data.travel_m.push_back(travel_mm[i] * 1e-3);
    data.force_N.push_back(force_N[i]);
    data.weight.push_back(1.0);
    data.branch.push_back(Branch::kLoading);
    data.line.push_back(static_cast<long>(i) + 2);
  }
  return data;
}

FitOptions Poly(int degree, bool intercept, const std::string& loss = "squared") {
  FitOptions options;
  options.form.form = "poly";
  options.form.degree = degree;
  options.form.intercept = intercept;
  options.loss = ParseLoss(loss);
  return options;
}

double Evaluate(const std::vector<double>& c, double x) {
  double sum = 0;
  for (std::size_t k = c.size(); k-- > 0;) sum = sum * x + c[k];
  return sum;
}

// Independent reference: normal equations in the monomials of v = (x − c)/h, solved by
// Gaussian elimination with partial pivoting in 113-bit quad precision.
std::vector<Quad> QuadLeastSquares(const std::vector<double>& x, const std::vector<double>& y, int degree, double c, double h) {
  const int p = degree + 1;
  std::vector<std::vector<Quad>> a(static_cast<std::size_t>(p), std::vector<Quad>(static_cast<std::size_t>(p + 1), 0));
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Quad v = (Quad(x[i]) - Quad(c)) / Quad(h);
    std::vector<Quad> powers(static_cast<std::size_t>(p));
    powers[0] = 1;
    for (int k = 1; k < p; ++k) powers[static_cast<std::size_t>(k)] = powers[static_cast<std::size_t>(k - 1)] * v;
    for (int r = 0; r < p; ++r) {
      for (int s = 0; s < p; ++s) a[static_cast<std::size_t>(r)][static_cast<std::size_t>(s)] += powers[static_cast<std::size_t>(r)] * powers[static_cast<std::size_t>(s)];
      a[static_cast<std::size_t>(r)][static_cast<std::size_t>(p)] += powers[static_cast<std::size_t>(r)] * Quad(y[i]);
    }
  }
  for (int col = 0; col < p; ++col) {
    int pivot = col;
    for (int r = col + 1; r < p; ++r) {
      const Quad candidate = a[static_cast<std::size_t>(r)][static_cast<std::size_t>(col)];
      const Quad best = a[static_cast<std::size_t>(pivot)][static_cast<std::size_t>(col)];
      if ((candidate < 0 ? -candidate : candidate) > (best < 0 ? -best : best)) pivot = r;
    }
    std::swap(a[static_cast<std::size_t>(col)], a[static_cast<std::size_t>(pivot)]);
    for (int r = col + 1; r < p; ++r) {
      const Quad factor = a[static_cast<std::size_t>(r)][static_cast<std::size_t>(col)] / a[static_cast<std::size_t>(col)][static_cast<std::size_t>(col)];
      for (int s = col; s <= p; ++s) a[static_cast<std::size_t>(r)][static_cast<std::size_t>(s)] -= factor * a[static_cast<std::size_t>(col)][static_cast<std::size_t>(s)];
    }
  }
  std::vector<Quad> solution(static_cast<std::size_t>(p));
  for (int r = p - 1; r >= 0; --r) {
    Quad sum = a[static_cast<std::size_t>(r)][static_cast<std::size_t>(p)];
    for (int s = r + 1; s < p; ++s) sum -= a[static_cast<std::size_t>(r)][static_cast<std::size_t>(s)] * solution[static_cast<std::size_t>(s)];
    solution[static_cast<std::size_t>(r)] = sum / a[static_cast<std::size_t>(r)][static_cast<std::size_t>(r)];
  }
  return solution;
}

}  // namespace

TEST_CASE("poly fit: an exactly polynomial data set is recovered exactly") {
  // The model's default "upward" piston force, eq. (15), degree 5 without intercept.
  const auto upward = clutchopt::UpwardDiaphragm<double>();
  std::vector<double> x, y;
  for (int i = 0; i <= 40; ++i) {
    x.push_back(0.25 * i);
    y.push_back(clutchopt::PistonForce(upward, x.back() * 1e-3));
  }
  const FitResult fit = FitCurve(MakeData(x, y), Poly(5, false));
  REQUIRE(fit.parameters.size() == 5);
  CHECK(fit.solver == "qr");
  CHECK(fit.converged);
  for (int k = 1; k <= 5; ++k) {
    const double truth = upward.piston_force_coefficients[static_cast<std::size_t>(k)];
    CHECK(fit.parameters[static_cast<std::size_t>(k - 1)].name == "c" + std::to_string(k));
    CHECK(fit.parameters[static_cast<std::size_t>(k - 1)].value == Approx(truth).epsilon(1e-9));
  }
  CHECK(fit.rmse < 1e-9);
  CHECK(fit.r_squared == Approx(1.0).epsilon(1e-15));
  CHECK(fit.model_diaphragm.at("piston_force_c0") == 0.0);
  CHECK(fit.model_diaphragm.at("piston_force_c3") == Approx(upward.piston_force_coefficients[3]).epsilon(1e-9));
  CHECK(fit.model_diaphragm.at("valid_travel_max") == Approx(10e-3));
  // The same data with an intercept: c0 comes out zero to rounding.
  const FitResult with_intercept = FitCurve(MakeData(x, y), Poly(5, true));
  CHECK(std::fabs(with_intercept.parameters[0].value) < 1e-8);
  CHECK(with_intercept.parameters[5].value == Approx(upward.piston_force_coefficients[5]).epsilon(1e-8));
}

TEST_CASE("poly fit: degree 10 on badly scaled data agrees with an independent quad-precision solution") {
  // Travel 400..410 mm (far from zero), force spanning more than four decades.
  std::vector<double> x, y;
  for (int i = 0; i < 60; ++i) {
    x.push_back(400.0 + 10.0 * i / 59.0);
    y.push_back(2.0 * std::exp(x.back() - 400.0) + 50.0 * std::sin(3.0 * x.back()));
  }
  const FitResult fit = FitCurve(MakeData(x, y), Poly(10, true));
  REQUIRE(fit.converged);
  // Scaling and centring keep the solved problem well conditioned; the raw monomials are not.
  CHECK(fit.condition_number < 1e4);
  CHECK(fit.raw_monomial_condition_number > 1e20);
  const std::vector<Quad> reference = QuadLeastSquares(x, y, 10, 405.0, 5.0);
  double force_scale = 0;
  for (double v : y) force_scale = std::max(force_scale, std::fabs(v));
  for (int i = 0; i <= 200; ++i) {
    const double at = 400.0 + 10.0 * i / 200.0;
    const Quad v = (Quad(at) - Quad(405.0)) / Quad(5.0);
    Quad sum = 0;
    for (std::size_t k = reference.size(); k-- > 0;) sum = sum * v + reference[k];
    const double exact = static_cast<double>(sum);
    // Eleven or more significant digits of the force scale.
    CHECK(std::fabs(fit.Predict(at * 1e-3).force_N - exact) < 1e-11 * force_scale);
  }
  // RSS against the reference's RSS, to many digits.
  Quad reference_rss = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const Quad v = (Quad(x[i]) - Quad(405.0)) / Quad(5.0);
    Quad sum = 0;
    for (std::size_t k = reference.size(); k-- > 0;) sum = sum * v + reference[k];
    reference_rss += (Quad(y[i]) - sum) * (Quad(y[i]) - sum);
  }
  CHECK(fit.rss == Approx(static_cast<double>(reference_rss)).epsilon(1e-9));
  CHECK_FALSE(fit.warnings.empty());  // the monomial-conditioning warning
}

TEST_CASE("poly fit: 95 % intervals cover the true coefficients in about 95 % of seeded replicates") {
  const std::vector<double> truth = {0.0, 300.0, -40.0, 2.5};  // N of (lp/1mm)^k
  std::mt19937_64 random(4242);
  std::normal_distribution<double> noise(0.0, 8.0);
  constexpr int kReplicates = 2000;
  int covered[3] = {0, 0, 0};
  int band_covered = 0;
  for (int r = 0; r < kReplicates; ++r) {
    std::vector<double> x, y;
    for (int i = 0; i < 30; ++i) {
      x.push_back(0.3 * i);
      y.push_back(Evaluate(truth, x.back()) + noise(random));
    }
    const FitResult fit = FitCurve(MakeData(x, y), Poly(3, false));
    for (int k = 0; k < 3; ++k) {
      const auto& p = fit.parameters[static_cast<std::size_t>(k)];
      covered[k] += (p.lower_95 <= truth[static_cast<std::size_t>(k + 1)] && truth[static_cast<std::size_t>(k + 1)] <= p.upper_95) ? 1 : 0;
    }
    const Prediction at = fit.Predict(4.5e-3);
    band_covered += std::fabs(at.force_N - Evaluate(truth, 4.5)) <= fit.t_quantile_95 * at.standard_error_N ? 1 : 0;
  }
  // What the sample size justifies. A linear model's t intervals cover exactly 95 %, so the
  // count is Binomial(R, 0.95), sigma = sqrt(0.95 * 0.05 / R); the band is 3.3 sigma
  // (two-sided p < 0.001 for a correct implementation). Standard errors too small by a
  // factor c cover about 2 Phi(1.96 c) - 1: with R = 2000 (sigma 0.49 %, band 1.6 %) that
  // refuses c < 0.94; the former R = 400 and +-3.5 % let c = 0.88 pass.
  const double sigma = std::sqrt(0.95 * 0.05 / kReplicates);
  for (int k = 0; k < 3; ++k) {
    INFO("coefficient c" << k + 1 << " covered " << covered[k] << " of " << kReplicates);
    CHECK(std::fabs(covered[k] / double(kReplicates) - 0.95) < 3.3 * sigma);
  }
  INFO("band covered " << band_covered << " of " << kReplicates);
  CHECK(std::fabs(band_covered / double(kReplicates) - 0.95) < 3.3 * sigma);
}

TEST_CASE("poly fit: the robust loss ignores planted outliers that pull the squared fit") {
  const std::vector<double> truth = {0.0, 300.0, -40.0, 2.5};
  std::mt19937_64 random(7);
  std::normal_distribution<double> noise(0.0, 5.0);
  std::vector<double> x, y;
  for (int i = 0; i < 60; ++i) {
    x.push_back(0.15 * i);
    y.push_back(Evaluate(truth, x.back()) + noise(random));
  }
  for (int index : {12, 30, 47}) y[static_cast<std::size_t>(index)] += 400.0;
  const FitResult squared = FitCurve(MakeData(x, y), Poly(3, false));
  const FitResult huber = FitCurve(MakeData(x, y), Poly(3, false, "huber:10"));
  const FitResult cauchy = FitCurve(MakeData(x, y), Poly(3, false, "cauchy:10"));
  CHECK(huber.solver == "newton-huber");  // the exact path; Ceres on request
  FitOptions by_ceres = Poly(3, false, "huber:10");
  by_ceres.ceres_only = true;
  CHECK(FitCurve(MakeData(x, y), by_ceres).solver == "ceres");
  CHECK(huber.converged);
  CHECK(cauchy.converged);
  auto worst_error = [&](const FitResult& fit) {
    double worst = 0;
    for (int i = 0; i <= 90; ++i) worst = std::max(worst, std::fabs(fit.Predict(i * 0.1e-3).force_N - Evaluate(truth, i * 0.1)));
    return worst;
  };
  CHECK(worst_error(huber) < 0.2 * worst_error(squared));
  CHECK(worst_error(cauchy) < 0.2 * worst_error(squared));
  // The robust scale estimates the clean noise (σ = 5 N), not the outliers.
  CHECK(huber.residual_scale_N == Approx(5.0).epsilon(0.3));
  for (int k = 0; k < 3; ++k) {
    const auto& p = cauchy.parameters[static_cast<std::size_t>(k)];
    CHECK(std::fabs(p.value - truth[static_cast<std::size_t>(k + 1)]) < 4.0 * p.standard_error);
  }
}

TEST_CASE("poly fit: the Ceres gradient check passes on the polynomial residual") {
  for (bool intercept : {false, true}) {
    std::vector<double> x = {0.0, 2.0, 5.0, 9.0, 12.0};
    const PolynomialForm form(PolynomialBasis::ForData(x, 7, intercept));
    std::vector<double> p(form.Parameters().size());
    for (std::size_t j = 0; j < p.size(); ++j) p[j] = 10.0 / (1.0 + static_cast<double>(j)) - 3.0;
    for (double at : {0.5, 4.0, 11.0}) {
      std::unique_ptr<ceres::CostFunction> cost(form.NewResidual(at, 100.0, 1.3));
      std::string report;
      CHECK(CheckGradient(*cost, p, 1e-7, &report));
      INFO(report);
    }
  }
}

TEST_CASE("poly fit: the Chebyshev-to-monomial map reproduces the basis exactly") {
  const std::vector<double> x = {3.0, 4.0, 7.5, 11.0};
  for (bool intercept : {false, true}) {
    const PolynomialBasis basis = PolynomialBasis::ForData(x, 6, intercept);
    const Eigen::MatrixXd map = basis.MonomialMap();
    for (double at : {3.0, 5.25, 11.0, 0.0}) {
      double row[11];
      basis.Row(at, row);
      for (std::size_t j = 0; j < basis.Size(); ++j) {
        double monomial = 0;
        for (Eigen::Index k = map.rows(); k-- > 0;) monomial = monomial * at + map(k, static_cast<Eigen::Index>(j));
        CHECK(monomial == Approx(row[j]).margin(1e-12));
      }
    }
  }
}

TEST_CASE("poly fit: the basis by columns is the basis by rows, bit for bit") {
  const std::vector<double> x = {0.0, 0.37, 2.5, 3.0, 7.99, 8.0, 1.25};
  for (int degree : {1, 2, 3, 10})
    for (bool intercept : {false, true}) {
      const PolynomialBasis basis = PolynomialBasis::ForData(x, degree, intercept);
      const std::size_t leading = x.size() + 2;
      std::vector<double> columns(leading * basis.Size(), -1.0);
      basis.Columns(x.data(), x.size(), columns.data(), leading);
      for (std::size_t i = 0; i < x.size(); ++i) {
        double row[11];
        basis.Row(x[i], row);
        for (std::size_t j = 0; j < basis.Size(); ++j) CHECK(columns[j * leading + i] == row[j]);
      }
      CHECK(columns[leading - 1] == -1.0);  // the padding rows are not written
    }
}

TEST_CASE("poly fit: downward regions of the model's default downward diaphragm") {
  const auto downward = clutchopt::DownwardDiaphragm<double>();
  const auto regions = FindDownwardRegions([&](double lp) { return clutchopt::PistonForce(downward, lp); }, 0.0, 8.5e-3, 1e-3);
  REQUIRE(regions.size() == 1);
  // Independent: the roots of dFc/dlp by bisection on the model's slope.
  auto root = [&](double low, double high) {
    for (int i = 0; i < 200; ++i) {
      const double mid = 0.5 * (low + high);
      ((clutchopt::PistonForceSlope(downward, low) > 0) == (clutchopt::PistonForceSlope(downward, mid) > 0) ? low : high) = mid;
    }
    return 0.5 * (low + high);
  };
  CHECK(regions[0].from_m == Approx(root(1.0e-3, 3.0e-3)).epsilon(1e-7));
  CHECK(regions[0].to_m == Approx(root(4.0e-3, 7.0e-3)).epsilon(1e-7));
  CHECK(regions[0].force_from_N > regions[0].force_to_N);
  // The upward diaphragm has none.
  const auto upward = clutchopt::UpwardDiaphragm<double>();
  CHECK(FindDownwardRegions([&](double lp) { return clutchopt::PistonForce(upward, lp); }, 0.0, 10e-3, 1e-3).empty());
}

}  // namespace fit_polynomial_test
