// Student-t distribution from Boost.Math (header-only, Debian libboost-math-dev); the
// information criteria are the closed forms of fit/statistics.hpp.
#include "fit/statistics.hpp"

#include <algorithm>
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

}  // namespace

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
