// Student-t distribution from Boost.Math (header-only, Debian libboost-math-dev); the
// information criteria are the closed forms of fit/statistics.hpp.
//
// MedianOfMagnitudes is a hand-written selection (a histogram of the values' top bits, then
// std::nth_element on the few values in the middle's bin) because std::nth_element on the
// 10 000 residuals of a fit took ~70 µs inside the fit, its partition's branches mispredicted,
// as much as a whole Newton pass of the Huber fit; the histogram passes are branch-free.
// For x >= 0 the IEEE-754 bit pattern, read as an unsigned integer, is monotone in x, so
// its top bits (exponent and the first 8 bits of the mantissa) order the bins.
#include "fit/statistics.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/students_t.hpp>

namespace clutchopt::fit {
namespace {

boost::math::students_t Distribution(double dof, const char* function) {
  if (!(dof > 0.0) || std::isnan(dof)) throw std::invalid_argument(std::string(function) + ": degrees of freedom must be > 0");
  return boost::math::students_t(dof);
}

// The median by std::nth_element on a copy.
double MedianBySelection(std::vector<double> values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  double median = *middle;
  if (values.size() % 2 == 0) median = 0.5 * (median + *std::max_element(values.begin(), middle));
  return median;
}

// The bin key of x >= 0: its bit pattern's top 20 bits (sign 0, exponent, 8 mantissa bits).
std::uint64_t Key(double x) { return std::bit_cast<std::uint64_t>(x) >> 44; }

}  // namespace

double MedianOfMagnitudes(const std::vector<double>& values) {
  const std::size_t n = values.size();
  constexpr std::size_t kBins = 4096;  // 16 binades below the largest value, 256 bins each
  if (n < 2048) return MedianBySelection(values);
  double largest = 0.0;
  bool usable = true;
  for (const double value : values) {
    usable &= !std::signbit(value) && value <= std::numeric_limits<double>::max();  // false for −0, NaN and infinity
    largest = value > largest ? value : largest;
  }
  if (!usable) return MedianBySelection(values);
  // Bin b >= 1 holds the values of key Key(largest) − (kBins − 1) + b; bin 0 all below.
  const std::uint64_t top = Key(largest), offset = top >= kBins - 1 ? top - (kBins - 1) : 0;
  auto bin = [&](double value) {
    const std::uint64_t key = Key(value);
    return static_cast<std::size_t>(key > offset ? key - offset : 0);
  };
  std::vector<std::uint32_t> counts(kBins, 0);
  for (const double value : values) ++counts[bin(value)];
  const std::size_t middle = n / 2;  // rank of the (upper) middle value
  std::size_t below = 0, target = 0;
  while (below + counts[target] <= middle) below += counts[target++];
  if (target == 0) return MedianBySelection(values);  // the middle among the smallest values
  // The target bin's values (branch-free: every value is written, the count advances for
  // the bin's own) and the largest value below the bin.
  std::vector<double> inside(counts[target] + 1);
  std::size_t count = 0;
  double largest_below = -1.0;
  for (const double value : values) {
    const std::size_t b = bin(value);
    inside[count] = value;
    count += b == target ? 1 : 0;
    largest_below = b < target && value > largest_below ? value : largest_below;
  }
  inside.resize(count);
  const auto at = inside.begin() + static_cast<std::ptrdiff_t>(middle - below);
  std::nth_element(inside.begin(), at, inside.end());
  double median = *at;
  if (n % 2 == 0) median = 0.5 * (median + (middle > below ? *std::max_element(inside.begin(), at) : largest_below));
  return median;
}

double StudentTCdf(double t, double dof) {
  const auto distribution = Distribution(dof, "StudentTCdf");
  if (std::isnan(t)) throw std::invalid_argument("StudentTCdf: t is NaN");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  return boost::math::cdf(distribution, t);
}

double StudentTQuantile(double p, double dof) {
  const auto distribution = Distribution(dof, "StudentTQuantile");
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("StudentTQuantile: p must be in (0, 1)");
  return boost::math::quantile(distribution, p);
}

InformationCriteria ComputeInformationCriteria(double rss, std::size_t points, std::size_t free_parameters,
                                               double sum_log_weight) {
  const double n = static_cast<double>(points);
  const double k = static_cast<double>(free_parameters) + 1.0;
  // An exact fit (RSS = 0) has an unbounded likelihood; keep the numbers finite.
  const double variance = std::max(rss / n, std::numeric_limits<double>::min());
  const double log_likelihood = -0.5 * n * (std::log(2.0 * std::numbers::pi * variance) + 1.0) + 0.5 * sum_log_weight;
  return {log_likelihood, 2.0 * k - 2.0 * log_likelihood, k * std::log(n) - 2.0 * log_likelihood};
}

}  // namespace clutchopt::fit
