#include "uq/montecarlo_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <boost/math/distributions/normal.hpp>
#include <boost/math/special_functions/beta.hpp>

namespace clutchopt::montecarlo {

double SortedQuantile(std::span<const double> sorted, double p) {
  if (sorted.empty()) throw std::invalid_argument("SortedQuantile: no values");
  const double position = std::clamp(p, 0.0, 1.0) * double(sorted.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - double(below);
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
}

SampleStatistics ComputeSampleStatistics(std::span<const double> values, std::span<const double> probabilities) {
  SampleStatistics s;
  s.count = static_cast<std::int64_t>(values.size());
  if (values.empty()) return s;
  const double n = double(values.size());
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / n;
  double m2 = 0.0, m4 = 0.0;
  for (double v : values) {
    const double d = v - s.mean;
    m2 += d * d;
    m4 += d * d * d * d;
  }
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  s.min = sorted.front();
  s.max = sorted.back();
  if (values.size() >= 2) {
    const double variance = m2 / (n - 1.0);
    s.standard_deviation = std::sqrt(variance);
    s.mean_standard_error = s.standard_deviation / std::sqrt(n);
    m4 /= n;
    const double variance_of_variance = std::max((m4 - variance * variance * (n - 3.0) / (n - 1.0)) / n, 0.0);
    s.standard_deviation_standard_error = s.standard_deviation > 0.0 ? std::sqrt(variance_of_variance) / (2.0 * s.standard_deviation) : 0.0;
  }
  const double z = boost::math::quantile(boost::math::normal_distribution<double>(), 0.975);
  for (double p : probabilities) {
    QuantileEstimate q;
    q.probability = p;
    q.value = SortedQuantile(sorted, p);
    const double half = z * std::sqrt(n * p * (1.0 - p));
    const double low = std::clamp((n * p - half) / n, 0.0, 1.0), high = std::clamp((n * p + half) / n, 0.0, 1.0);
    q.standard_error = (SortedQuantile(sorted, high) - SortedQuantile(sorted, low)) / (2.0 * z);
    s.quantiles.push_back(q);
  }
  return s;
}

namespace {

void CheckBinomialCounts(std::int64_t events, std::int64_t trials, double tail_probability, const char* function) {
  if (trials <= 0 || events < 0 || events > trials)
    throw std::invalid_argument(std::string(function) + ": need 0 <= events <= trials, trials > 0");
  if (!(tail_probability > 0.0 && tail_probability < 1.0))
    throw std::invalid_argument(std::string(function) + ": tail probability in (0, 1)");
}

// x with I_x(a, b) = tail (lower tail) or 1 − I_x(a, b) = tail (upper tail): Boost.Math's
// ibeta_inv / ibetac_inv. Boost 1.74's Newton iteration finds no root at a = b = 5, tail 0.5
// (the answer is 0.5; it throws evaluation_error there, and at no other a, b < 3000 with
// |a − b| <= 2 and the usual tails). Then the root is bracketed and bisected on ibeta itself,
// which is monotone in x, to the last bit.
double InverseBeta(double a, double b, double tail, bool upper_tail) {
  try {
    return upper_tail ? boost::math::ibetac_inv(a, b, tail) : boost::math::ibeta_inv(a, b, tail);
  } catch (const boost::math::evaluation_error&) {
    double low = 0.0, high = 1.0;
    while (true) {
      const double middle = 0.5 * (low + high);
      if (middle <= low || middle >= high) return middle;
      const double lower_tail = boost::math::ibeta(a, b, middle);
      if ((upper_tail ? 1.0 - lower_tail > tail : lower_tail < tail))
        low = middle;
      else
        high = middle;
    }
  }
}

}  // namespace

double ClopperPearsonLower(std::int64_t events, std::int64_t trials, double tail_probability) {
  CheckBinomialCounts(events, trials, tail_probability, "ClopperPearsonLower");
  if (events == 0) return 0.0;
  const double n = double(trials), k = double(events);
  return InverseBeta(k, n - k + 1.0, tail_probability, false);
}

double ClopperPearsonUpper(std::int64_t events, std::int64_t trials, double tail_probability) {
  CheckBinomialCounts(events, trials, tail_probability, "ClopperPearsonUpper");
  if (events == trials) return 1.0;
  const double n = double(trials), k = double(events);
  return InverseBeta(k + 1.0, n - k, tail_probability, true);
}

ProbabilityEstimate EstimateProbability(std::int64_t events, std::int64_t trials, double confidence) {
  if (trials <= 0 || events < 0 || events > trials) throw std::invalid_argument("EstimateProbability: need 0 <= events <= trials, trials > 0");
  if (!(confidence > 0.0 && confidence < 1.0)) throw std::invalid_argument("EstimateProbability: confidence in (0, 1)");
  ProbabilityEstimate e;
  e.events = events;
  e.trials = trials;
  const double n = double(trials), k = double(events), p = k / n;
  e.probability = p;
  e.standard_error = std::sqrt(p * (1.0 - p) / n);
  const double alpha = 1.0 - confidence;
  const double z = boost::math::quantile(boost::math::normal_distribution<double>(), 1.0 - alpha / 2.0);
  const double centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / (1.0 + z * z / n);
  e.wilson_lower = events == 0 ? 0.0 : std::max(centre - half, 0.0);  // exact 0 and 1 at the ends (no rounding residue)
  e.wilson_upper = events == trials ? 1.0 : std::min(centre + half, 1.0);
  e.clopper_pearson_lower = ClopperPearsonLower(events, trials, alpha / 2.0);
  e.clopper_pearson_upper = ClopperPearsonUpper(events, trials, alpha / 2.0);
  return e;
}

Histogram MakeHistogram(std::span<const double> values, int bins) {
  if (bins < 1) throw std::invalid_argument("MakeHistogram: at least one bin");
  Histogram h;
  h.counts.assign(static_cast<std::size_t>(bins), 0);
  if (values.empty()) return h;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  h.from = *low;
  const double range = *high - *low;
  h.width = range > 0.0 ? range / bins : 1e-12 * std::abs(*low) + 1e-300;
  for (double v : values) {
    const auto b = std::clamp(static_cast<int>(std::floor((v - h.from) / h.width)), 0, bins - 1);
    ++h.counts[static_cast<std::size_t>(b)];
  }
  return h;
}

std::vector<std::int64_t> ConvergenceSizes(std::int64_t n) {
  std::vector<std::int64_t> sizes;
  for (std::int64_t m = 16; m < n; m *= 2) sizes.push_back(m);
  if (n > 0) sizes.push_back(n);
  return sizes;
}

}  // namespace clutchopt::montecarlo
