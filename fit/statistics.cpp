#include "fit/statistics.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace clutchopt::fit {
namespace {

// Continued fraction of the incomplete beta (modified Lentz).
double BetaContinuedFraction(double a, double b, double x) {
  constexpr double kTiny = 1e-300;
  const double qab = a + b, qap = a + 1.0, qam = a - 1.0;
  double c = 1.0;
  double d = 1.0 - qab * x / qap;
  if (std::fabs(d) < kTiny) d = kTiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1.0 + aa * d;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = 1.0 + aa / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1.0) < 1e-16) break;
  }
  return h;
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  if (!(a > 0.0) || !(b > 0.0) || !(x >= 0.0) || !(x <= 1.0))
    throw std::invalid_argument("RegularizedIncompleteBeta: need a, b > 0 and x in [0, 1]");
  if (x == 0.0 || x == 1.0) return x;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * BetaContinuedFraction(a, b, x) / a;
  return 1.0 - front * BetaContinuedFraction(b, a, 1.0 - x) / b;
}

double StudentTCdf(double t, double dof) {
  if (!(dof > 0.0)) throw std::invalid_argument("StudentTCdf: degrees of freedom must be > 0");
  const double x = dof / (dof + t * t);
  const double tail = 0.5 * RegularizedIncompleteBeta(0.5 * dof, 0.5, x);
  return t >= 0.0 ? 1.0 - tail : tail;
}

double StudentTQuantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("StudentTQuantile: p must be in (0, 1)");
  if (p < 0.5) return -StudentTQuantile(1.0 - p, dof);
  if (p == 0.5) return 0.0;
  double low = 0.0, high = 1.0;
  while (StudentTCdf(high, dof) < p) {
    low = high;
    high *= 2.0;
    if (high > 1e12) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200 && high - low > 1e-14 * high; ++i) {
    const double mid = 0.5 * (low + high);
    (StudentTCdf(mid, dof) < p ? low : high) = mid;
  }
  return 0.5 * (low + high);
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
