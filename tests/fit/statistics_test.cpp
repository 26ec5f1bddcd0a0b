// MedianOfMagnitudes (a histogram of the top bits, then std::nth_element on one bin) against
// the median of a fully sorted copy (std::sort), exactly, for every path: short inputs, the
// histogram, the middle in the lowest bin, ties, zeros, -0 and negative values.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "fit/statistics.hpp"

namespace fit_statistics_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::fit::MedianOfMagnitudes;

namespace {

double SortedMedian(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

TEST_CASE("median of magnitudes: the sorted copy's middle, for every path") {
  std::mt19937_64 random(42);
  std::normal_distribution<double> normal(0.0, 10.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  std::uniform_int_distribution<int> small(0, 2);
  for (const std::size_t n : {1, 2, 3, 2047, 2048, 2049, 10000, 10001, 40000}) {
    std::vector<std::vector<double>> cases(6, std::vector<double>(n));
    for (std::size_t i = 0; i < n; ++i) {
      cases[0][i] = std::fabs(normal(random));                  // residual-like
      cases[1][i] = std::pow(10.0, -30.0 + 33.0 * uniform(random));  // 1e-30..1e3: the middle far below the top bins
      cases[2][i] = static_cast<double>(small(random));          // ties, a third zeros
      cases[3][i] = i % 4 == 0 ? std::fabs(normal(random)) : 0.0;  // mostly zeros: the middle in bin 0
      cases[4][i] = i % 5 == 0 ? -0.0 : std::fabs(normal(random));  // -0 takes the plain path
      cases[5][i] = std::fabs(normal(random)) * (i == n / 3 ? -1.0 : 1.0);  // one negative value
    }
    for (std::size_t c = 0; c < cases.size(); ++c) {
      INFO("n " << n << ", case " << c);
      const std::vector<double> before = cases[c];
      CHECK(MedianOfMagnitudes(cases[c]) == SortedMedian(cases[c]));
      CHECK(cases[c] == before);  // not reordered
    }
  }
  CHECK(std::isnan(MedianOfMagnitudes({})));
}

}  // namespace fit_statistics_test
