// Sobol indices (Saltelli scheme, Saltelli 2010 / Jansen estimators) against the Ishigami
// function's analytic indices and a linear model's normalised squared coefficients; bootstrap
// intervals; Morris effects of a linear model (exact: μ* = |c_i| × range, σ = 0).
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "uq/doe_sampling.hpp"
#include "uq/sobol_indices.hpp"

namespace uq_sobol_indices_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::sensitivity;

namespace {

// Evaluates f at every case of Saltelli's scheme on [lower, upper]^d, rows from a shifted
// Sobol sequence in 2d dimensions.
template <class F>
std::vector<double> SaltelliValues(const SaltelliLayout& layout, const std::vector<double>& lower, const std::vector<double>& upper, F f) {
  const auto shift = doe::SobolDigitalShift(2 * layout.factors, 5);
  std::vector<double> values;
  for (std::int64_t id = 0; id < layout.Cases(); ++id) {
    const auto row = doe::SobolPoint(2 * layout.factors, id / static_cast<std::int64_t>(layout.factors + 2), shift);
    auto x = SaltelliPoint(layout, id, row);
    for (std::size_t i = 0; i < x.size(); ++i) x[i] = lower[i] + x[i] * (upper[i] - lower[i]);
    values.push_back(f(x));
  }
  return values;
}

}  // namespace

TEST_CASE("Sobol indices of the Ishigami function within 0.02 of the analytic ones at N = 8192", "[sobol]") {
  const double a = 7.0, b = 0.1, pi = std::numbers::pi;
  const double v1 = 0.5 * std::pow(1.0 + b * std::pow(pi, 4) / 5.0, 2), v2 = a * a / 8.0, v13 = 8.0 * b * b * std::pow(pi, 8) / 225.0;
  const double v = v1 + v2 + v13;
  const SaltelliLayout layout{8192, 3};
  const auto values = SaltelliValues(layout, {-pi, -pi, -pi}, {pi, pi, pi}, [&](const std::vector<double>& x) {
    return std::sin(x[0]) + a * std::pow(std::sin(x[1]), 2) + b * std::pow(x[2], 4) * std::sin(x[0]);
  });
  const SobolIndices s = EstimateSobolIndices(layout, values, 100, 0.95, 3);
  CHECK(s.variance == Approx(v).epsilon(0.02));
  CHECK(std::abs(s.first_order[0].value - v1 / v) < 0.02);          // 0.3139
  CHECK(std::abs(s.first_order[1].value - v2 / v) < 0.02);          // 0.4424
  CHECK(std::abs(s.first_order[2].value - 0.0) < 0.02);
  CHECK(std::abs(s.total[0].value - (v1 + v13) / v) < 0.02);        // 0.5576
  CHECK(std::abs(s.total[1].value - v2 / v) < 0.02);                // 0.4424
  CHECK(std::abs(s.total[2].value - v13 / v) < 0.02);               // 0.2437
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(s.first_order[i].lower <= s.first_order[i].value);
    CHECK(s.first_order[i].upper >= s.first_order[i].value);
    CHECK(s.total[i].upper - s.total[i].lower < 0.1);
  }
}

TEST_CASE("a linear model's Sobol indices equal its normalised squared coefficients", "[sobol]") {
  // y = Σ c_i x_i, x_i ~ U(l_i, u_i): V_i = c_i² (u_i − l_i)² / 12, S_i = ST_i = V_i / Σ V_j.
  const std::vector<double> c = {2.0, -1.0, 0.5, 0.0}, lower = {0, 10, -1, 3}, upper = {1, 12, 1, 4};
  const SaltelliLayout layout{2048, 4};
  const auto values = SaltelliValues(layout, lower, upper, [&](const std::vector<double>& x) {
    double y = 1.0;
    for (std::size_t i = 0; i < 4; ++i) y += c[i] * x[i];
    return y;
  });
  double total = 0.0;
  std::vector<double> vi;
  for (std::size_t i = 0; i < 4; ++i) vi.push_back(c[i] * c[i] * (upper[i] - lower[i]) * (upper[i] - lower[i]) / 12.0), total += vi.back();
  const SobolIndices s = EstimateSobolIndices(layout, values);
  for (std::size_t i = 0; i < 4; ++i) {
    CHECK(s.first_order[i].value == Approx(vi[i] / total).margin(0.01));
    CHECK(s.total[i].value == Approx(vi[i] / total).margin(0.01));
  }
  // A row with a NaN is left out and counted.
  auto broken = values;
  broken[7] = std::nan("");
  std::int64_t left_out = 0;
  EstimateSobolIndices(layout, broken, 0, 0.95, 1, &left_out);
  CHECK(left_out == 1);
}

TEST_CASE("Morris effects of a linear model are exact, and trajectories move one factor by ±Δ", "[sobol]") {
  const MorrisDesign design{30, 3, 4, 9};
  CHECK(design.Delta() == Approx(2.0 / 3.0));
  const std::vector<double> c = {3.0, -2.0, 0.0};
  std::vector<double> values;
  for (std::int64_t id = 0; id < design.Cases(); ++id) {
    std::size_t changed = 99;
    const auto x = design.Point(id, &changed);
    if (id % 4 != 0) {
      const auto before = design.Point(id - 1);
      CHECK(std::abs(std::abs(x[changed] - before[changed]) - design.Delta()) < 1e-12);
    }
    for (double v : x) CHECK((v >= 0.0 && v <= 1.0));
    values.push_back(c[0] * x[0] + c[1] * x[1] + c[2] * x[2]);
  }
  const MorrisEffects m = EstimateMorrisEffects(design, values);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(m.mu_star[i] == Approx(std::abs(c[i])).margin(1e-12));
    CHECK(m.sigma[i] == Approx(0.0).margin(1e-12));
    CHECK(m.effects[i] == 30);
  }
  CHECK(m.mu[1] == Approx(-2.0));
  // Same seed, same design; another seed, another one.
  CHECK(MorrisDesign{30, 3, 4, 9}.Point(17) == design.Point(17));
  CHECK(MorrisDesign{30, 3, 4, 10}.Point(16) != design.Point(16));
}

}  // namespace uq_sobol_indices_test
