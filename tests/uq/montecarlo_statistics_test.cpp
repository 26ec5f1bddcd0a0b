// Sample statistics (uq/montecarlo_statistics.hpp): the type-7 quantile, moments and their
// standard errors, Wilson and Clopper-Pearson intervals against hand values and against the
// binomial tail sums they solve (summed here in long double), histograms and the
// convergence sizes.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "uq/montecarlo_statistics.hpp"

namespace uq_montecarlo_statistics_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

// P(Binomial(n, p) ≤ k), summed term by term in long double (the pmf by its recurrence).
long double BinomialCdf(std::int64_t k, std::int64_t n, double p) {
  long double term = std::pow(1.0L - p, static_cast<long double>(n)), sum = 0.0L;  // P(X = 0)
  for (std::int64_t j = 0; j <= k; ++j) {
    sum += term;
    term *= static_cast<long double>(n - j) / static_cast<long double>(j + 1) * (static_cast<long double>(p) / (1.0L - p));
  }
  return sum;
}

// `p` moved by `steps` units in the last place (negative: down).
double Ulps(double p, int steps) {
  for (int k = 0; k < std::abs(steps); ++k) p = std::nextafter(p, steps < 0 ? 0.0 : 1.0);
  return p;
}

}  // namespace

TEST_CASE("montecarlo: probability intervals against hand values", "[montecarlo]") {
  // Clopper-Pearson with k = 0: upper = 1 − (α/2)^(1/n); with k = n: lower = (α/2)^(1/n).
  const auto none = montecarlo::EstimateProbability(0, 10, 0.95);
  CHECK(none.clopper_pearson_lower == 0.0);
  CHECK(none.clopper_pearson_upper == Approx(1.0 - std::pow(0.025, 0.1)).epsilon(1e-10));
  const auto all = montecarlo::EstimateProbability(10, 10, 0.95);
  CHECK(all.clopper_pearson_lower == Approx(std::pow(0.025, 0.1)).epsilon(1e-10));
  // Wilson, k = 5 of n = 10, z = 1.959964: centre 0.5, half-width z sqrt(0.025 + z²/400) / (1 + z²/10).
  const auto half = montecarlo::EstimateProbability(5, 10, 0.95);
  const double z = 1.959963984540054;
  CHECK(half.wilson_upper - 0.5 == Approx(z * std::sqrt(0.025 + z * z / 400.0) / (1.0 + z * z / 10.0)).epsilon(1e-12));
  CHECK(half.clopper_pearson_lower == Approx(0.187086).epsilon(1e-5));  // tables: Beta(5, 6) 2.5 % quantile
  CHECK_THROWS(montecarlo::EstimateProbability(11, 10));
  // Quantiles of 1..5 (type 7): q(0.5) = 3, q(0.25) = 2.
  const std::vector<double> v = {5, 1, 4, 2, 3};
  const auto s = montecarlo::ComputeSampleStatistics(v, std::vector<double>{0.25, 0.5});
  CHECK(s.quantiles[0].value == 2.0);
  CHECK(s.quantiles[1].value == 3.0);
  CHECK(s.standard_deviation == Approx(std::sqrt(2.5)));
}

TEST_CASE("uq: Clopper-Pearson bounds solve the binomial tail equations they are defined by", "[montecarlo]") {
  struct Case {
    std::int64_t k, n;
    double tail;
  };
  for (const Case c : {Case{1, 10, 0.025}, Case{3, 40, 0.05}, Case{17, 200, 0.025}, Case{0, 30, 0.05}, Case{29, 30, 0.005},
                       Case{3, 100, 0.0005}}) {
    INFO(c.k << " of " << c.n << ", tail " << c.tail);
    const double lower = montecarlo::ClopperPearsonLower(c.k, c.n, c.tail);
    const double upper = montecarlo::ClopperPearsonUpper(c.k, c.n, c.tail);
    CHECK(lower < double(c.k) / double(c.n) + 1e-300);
    CHECK(upper > double(c.k) / double(c.n));
    // upper solves P(X ≤ k; p) = tail, decreasing in p: the root lies within 4 ulps of it.
    // (ibeta_inv(1 − tail) instead of the tail itself was 9 ulps off at k = 3 of 100, tail
    // 0.0005: 1 − tail drops bits of the tail.)
    CHECK(static_cast<double>(BinomialCdf(c.k, c.n, Ulps(upper, -4))) >= c.tail);
    CHECK(static_cast<double>(BinomialCdf(c.k, c.n, Ulps(upper, 4))) <= c.tail);
    // lower solves P(X ≥ k; p) = 1 − P(X ≤ k − 1; p) = tail, increasing in p (0 at k = 0).
    if (c.k == 0) {
      CHECK(lower == 0.0);
    } else {
      CHECK(static_cast<double>(1.0L - BinomialCdf(c.k - 1, c.n, Ulps(lower, -4))) <= c.tail);
      CHECK(static_cast<double>(1.0L - BinomialCdf(c.k - 1, c.n, Ulps(lower, 4))) >= c.tail);
    }
  }
  // The closed forms at the ends: k = 0: p_U = 1 − tail^(1/n); k = n: p_L = tail^(1/n).
  CHECK(montecarlo::ClopperPearsonUpper(0, 25, 0.05) == Approx(1.0 - std::pow(0.05, 1.0 / 25.0)).epsilon(1e-13));
  CHECK(montecarlo::ClopperPearsonLower(25, 25, 0.05) == Approx(std::pow(0.05, 1.0 / 25.0)).epsilon(1e-13));
  CHECK(montecarlo::ClopperPearsonUpper(25, 25, 0.05) == 1.0);
  CHECK_THROWS_AS(montecarlo::ClopperPearsonLower(3, 2, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(montecarlo::ClopperPearsonUpper(1, 0, 0.05), std::invalid_argument);
  CHECK_THROWS_AS(montecarlo::ClopperPearsonUpper(1, 10, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(montecarlo::ClopperPearsonLower(1, 10, 1.0), std::invalid_argument);
}

TEST_CASE("uq: Clopper-Pearson bounds at the median of a symmetric beta, where Boost 1.74's inverse throws", "[montecarlo]") {
  // P(X >= 5; 9, 1/2) = P(X <= 4; 9, 1/2) = 1/2 by symmetry, so both bounds at tail 1/2 are
  // exactly 1/2: lower(5 of 9) needs B^-1(1/2; 5, 5), upper(4 of 9) the same on the other tail
  // (a [[robust]] `confidence` of 0.5 asks for these). Their neighbours bracket it.
  CHECK(montecarlo::ClopperPearsonLower(5, 9, 0.5) == Approx(0.5).epsilon(1e-15));
  CHECK(montecarlo::ClopperPearsonUpper(4, 9, 0.5) == Approx(0.5).epsilon(1e-15));
  CHECK(montecarlo::ClopperPearsonLower(4, 9, 0.5) < 0.5);
  CHECK(montecarlo::ClopperPearsonUpper(5, 9, 0.5) > 0.5);
  CHECK(static_cast<double>(BinomialCdf(4, 9, 0.5)) == 0.5);  // the tail equation itself
}

TEST_CASE("uq: the type-7 quantile interpolates the order statistics at (n - 1) p", "[montecarlo]") {
  const std::vector<double> four = {1.0, 2.0, 4.0, 8.0};
  CHECK(montecarlo::SortedQuantile(four, 0.0) == 1.0);
  CHECK(montecarlo::SortedQuantile(four, 1.0) == 8.0);
  CHECK(montecarlo::SortedQuantile(four, 0.5) == 3.0);              // position 1.5: between 2 and 4
  CHECK(montecarlo::SortedQuantile(four, 0.9) == Approx(6.8));      // position 2.7: 4 + 0.7 × 4
  CHECK(montecarlo::SortedQuantile(four, 1.5) == 8.0);              // p clamped to [0, 1]
  CHECK(montecarlo::SortedQuantile(std::vector<double>{5.0}, 0.3) == 5.0);
  CHECK_THROWS_AS(montecarlo::SortedQuantile(std::vector<double>{}, 0.5), std::invalid_argument);
  // 0, 1, ..., 20: the 95 % quantile is 19 exactly.
  std::vector<double> ramp;
  for (int k = 0; k <= 20; ++k) ramp.push_back(k);
  CHECK(montecarlo::SortedQuantile(ramp, 0.95) == 19.0);
}

TEST_CASE("uq: sample statistics - mean, standard deviation and their standard errors", "[montecarlo]") {
  const std::vector<double> v = {2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0};  // mean 5, Σ(y - 5)² = 32
  const auto s = montecarlo::ComputeSampleStatistics(v);
  CHECK(s.count == 8);
  CHECK(s.mean == 5.0);
  CHECK(s.standard_deviation == Approx(std::sqrt(32.0 / 7.0)));
  CHECK(s.mean_standard_error == Approx(std::sqrt(32.0 / 7.0) / std::sqrt(8.0)));
  CHECK(s.min == 2.0);
  CHECK(s.max == 9.0);
  REQUIRE(s.quantiles.size() == std::size(montecarlo::kReportedQuantiles));
  CHECK(s.quantiles[2].probability == 0.5);
  CHECK(s.quantiles[2].value == 4.5);
  // Delta method: se(s) = sqrt((m4 - s⁴ (n - 3)/(n - 1)) / n) / (2 s), m4 = Σ(y - ȳ)⁴ / n = 356 / 8.
  const double variance = 32.0 / 7.0, m4 = 356.0 / 8.0;
  CHECK(s.standard_deviation_standard_error == Approx(std::sqrt((m4 - variance * variance * 5.0 / 7.0) / 8.0) / (2.0 * std::sqrt(variance))));
  const auto one = montecarlo::ComputeSampleStatistics(std::vector<double>{3.0});
  CHECK(one.mean == 3.0);
  CHECK(one.standard_deviation == 0.0);
  CHECK(montecarlo::ComputeSampleStatistics(std::vector<double>{}).count == 0);
}

TEST_CASE("uq: histogram bins and convergence sizes", "[montecarlo]") {
  const auto h = montecarlo::MakeHistogram(std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0}, 2);
  CHECK(h.from == 0.0);
  CHECK(h.width == 1.0);
  CHECK(h.counts == std::vector<std::int64_t>{2, 3});  // the maximum falls into the last bin
  const auto constant = montecarlo::MakeHistogram(std::vector<double>{4.0, 4.0}, 3);
  CHECK(constant.width == Approx(4e-12));
  CHECK(constant.counts == std::vector<std::int64_t>{2, 0, 0});
  CHECK_THROWS_AS(montecarlo::MakeHistogram(std::vector<double>{1.0}, 0), std::invalid_argument);
  CHECK(montecarlo::ConvergenceSizes(100) == std::vector<std::int64_t>{16, 32, 64, 100});
  CHECK(montecarlo::ConvergenceSizes(16) == std::vector<std::int64_t>{16});
  CHECK(montecarlo::ConvergenceSizes(0).empty());
}

}  // namespace uq_montecarlo_statistics_test
