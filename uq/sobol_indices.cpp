#include "uq/sobol_indices.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <boost/random/uniform_int_distribution.hpp>

#include "uq/counter_random.hpp"

namespace clutchopt::sensitivity {
namespace {

// The stream of (seed, purpose, index): Philox keyed by (seed, purpose), counter (index, 0, draw).
uq::PhiloxStream Generator(std::uint64_t seed, std::uint64_t index, std::uint32_t purpose) {
  return uq::PhiloxStream(seed, purpose, index);
}

constexpr std::uint32_t kBootstrap = 0x53424f54u;  // "SBOT"
constexpr std::uint32_t kMorris = 0x4d4f5252u;     // "MORR"

// S_i, ST_i and V of the rows `rows` (indices into the complete rows).
void Indices(const SaltelliLayout& layout, std::span<const double> values, const std::vector<std::int64_t>& rows, double& variance,
             double& mean, std::vector<double>& first, std::vector<double>& total) {
  const std::size_t d = layout.factors;
  const auto stride = static_cast<std::int64_t>(d + 2);
  const double n = double(rows.size());
  double sum = 0.0, sum2 = 0.0;
  for (std::int64_t j : rows) {
    const double a = values[static_cast<std::size_t>(j * stride)], b = values[static_cast<std::size_t>(j * stride + 1)];
    sum += a + b;
    sum2 += a * a + b * b;
  }
  mean = sum / (2.0 * n);
  variance = std::max(sum2 / (2.0 * n) - mean * mean, 0.0) * (2.0 * n) / (2.0 * n - 1.0);
  first.assign(d, 0.0);
  total.assign(d, 0.0);
  for (std::size_t i = 0; i < d; ++i) {
    double s = 0.0, t = 0.0;
    for (std::int64_t j : rows) {
      const double a = values[static_cast<std::size_t>(j * stride)], b = values[static_cast<std::size_t>(j * stride + 1)];
      const double ab = values[static_cast<std::size_t>(j * stride + 2 + static_cast<std::int64_t>(i))];
      s += (b - mean) * (ab - a);  // centred: see the header
      t += (a - ab) * (a - ab);
    }
    first[i] = variance > 0.0 ? s / n / variance : 0.0;
    total[i] = variance > 0.0 ? t / (2.0 * n) / variance : 0.0;
  }
}

double Percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const double position = std::clamp(p, 0.0, 1.0) * double(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - double(below)) * (values[above] - values[below]);
}

}  // namespace

std::vector<double> SaltelliPoint(const SaltelliLayout& layout, std::int64_t id, std::span<const double> row_point) {
  const std::size_t d = layout.factors;
  if (row_point.size() != 2 * d) throw std::invalid_argument("SaltelliPoint: the row point has 2d coordinates");
  const auto k = static_cast<std::size_t>(id % static_cast<std::int64_t>(d + 2));
  std::vector<double> x(row_point.begin(), row_point.begin() + static_cast<std::ptrdiff_t>(d));  // a_j
  if (k == 1) x.assign(row_point.begin() + static_cast<std::ptrdiff_t>(d), row_point.end());   // b_j
  if (k >= 2) x[k - 2] = row_point[d + k - 2];                                                 // a_j with x_i = b_ji
  return x;
}

SobolIndices EstimateSobolIndices(const SaltelliLayout& layout, std::span<const double> values, int bootstrap, double confidence,
                                  std::uint64_t seed, std::int64_t* rows_left_out) {
  if (static_cast<std::int64_t>(values.size()) != layout.Cases()) throw std::invalid_argument("EstimateSobolIndices: one value per case");
  const auto stride = static_cast<std::int64_t>(layout.factors + 2);
  std::vector<std::int64_t> rows;
  for (std::int64_t j = 0; j < layout.rows; ++j) {
    bool finite = true;
    for (std::int64_t k = 0; k < stride; ++k) finite = finite && std::isfinite(values[static_cast<std::size_t>(j * stride + k)]);
    if (finite) rows.push_back(j);
  }
  if (rows_left_out) *rows_left_out = layout.rows - static_cast<std::int64_t>(rows.size());
  SobolIndices result;
  // Reached from a study whose cases failed: the message is the user's, without this
  // function's name.
  if (rows.size() < 2)
    throw std::invalid_argument("only " + std::to_string(rows.size()) + " of " + std::to_string(layout.rows) +
                                " rows have all their " + std::to_string(stride) +
                                " cases done with a finite value; the indices need at least two such rows");
  std::vector<double> first, total;
  Indices(layout, values, rows, result.variance, result.mean, first, total);
  const std::size_t d = layout.factors;
  for (std::size_t i = 0; i < d; ++i) {
    result.first_order.push_back({first[i], first[i], first[i]});
    result.total.push_back({total[i], total[i], total[i]});
  }
  if (bootstrap <= 0) return result;
  std::vector<std::vector<double>> first_draws(d), total_draws(d);
  std::vector<std::int64_t> resampled(rows.size());
  for (int b = 0; b < bootstrap; ++b) {
    auto generator = Generator(seed, static_cast<std::uint64_t>(b), kBootstrap);
    boost::random::uniform_int_distribution<std::size_t> pick(0, rows.size() - 1);
    for (auto& r : resampled) r = rows[pick(generator)];
    double variance = 0.0, mean = 0.0;
    Indices(layout, values, resampled, variance, mean, first, total);
    for (std::size_t i = 0; i < d; ++i) {
      first_draws[i].push_back(first[i]);
      total_draws[i].push_back(total[i]);
    }
  }
  const double alpha = 1.0 - confidence;
  for (std::size_t i = 0; i < d; ++i) {
    result.first_order[i].lower = Percentile(first_draws[i], alpha / 2.0);
    result.first_order[i].upper = Percentile(first_draws[i], 1.0 - alpha / 2.0);
    result.total[i].lower = Percentile(total_draws[i], alpha / 2.0);
    result.total[i].upper = Percentile(total_draws[i], 1.0 - alpha / 2.0);
  }
  return result;
}

std::vector<double> MorrisDesign::Point(std::int64_t id, std::size_t* changed_factor) const {
  if (levels < 2 || levels % 2 != 0) throw std::invalid_argument("MorrisDesign: levels must be even and >= 2");
  const auto stride = static_cast<std::int64_t>(factors + 1);
  const std::int64_t t = id / stride;
  const auto k = static_cast<std::size_t>(id % stride);
  auto generator = Generator(seed, static_cast<std::uint64_t>(t), kMorris);
  std::vector<double> x(factors);
  boost::random::uniform_int_distribution<int> level(0, levels - 1);
  for (auto& v : x) v = double(level(generator)) / double(levels - 1);
  std::vector<std::size_t> order(factors);
  std::iota(order.begin(), order.end(), std::size_t{0});
  for (std::size_t i = factors; i-- > 1;) {  // Fisher-Yates
    boost::random::uniform_int_distribution<std::size_t> pick(0, i);
    std::swap(order[i], order[pick(generator)]);
  }
  const double delta = Delta();
  for (std::size_t step = 0; step < k; ++step) {
    double& v = x[order[step]];
    v = v + delta <= 1.0 + 1e-12 ? std::min(v + delta, 1.0) : std::max(v - delta, 0.0);
  }
  if (changed_factor) *changed_factor = k > 0 ? order[k - 1] : factors;
  return x;
}

MorrisEffects EstimateMorrisEffects(const MorrisDesign& design, std::span<const double> values) {
  if (static_cast<std::int64_t>(values.size()) != design.Cases()) throw std::invalid_argument("EstimateMorrisEffects: one value per case");
  const std::size_t d = design.factors;
  std::vector<std::vector<double>> effects(d);
  const auto stride = static_cast<std::int64_t>(d + 1);
  for (std::int64_t t = 0; t < design.trajectories; ++t)
    for (std::int64_t k = 1; k < stride; ++k) {
      std::size_t changed = 0;
      const std::vector<double> before = design.Point(t * stride + k - 1), after = design.Point(t * stride + k, &changed);
      const double y0 = values[static_cast<std::size_t>(t * stride + k - 1)], y1 = values[static_cast<std::size_t>(t * stride + k)];
      if (!std::isfinite(y0) || !std::isfinite(y1)) continue;
      effects[changed].push_back((y1 - y0) / (after[changed] - before[changed]));
    }
  MorrisEffects m;
  for (std::size_t i = 0; i < d; ++i) {
    const auto& e = effects[i];
    const double n = double(e.size());
    double sum = 0.0, sum_abs = 0.0;
    for (double v : e) sum += v, sum_abs += std::abs(v);
    const double mean = e.empty() ? 0.0 : sum / n;
    double squares = 0.0;
    for (double v : e) squares += (v - mean) * (v - mean);
    m.mu.push_back(mean);
    m.mu_star.push_back(e.empty() ? 0.0 : sum_abs / n);
    m.sigma.push_back(e.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0);
    m.effects.push_back(static_cast<std::int64_t>(e.size()));
  }
  return m;
}

}  // namespace clutchopt::sensitivity
