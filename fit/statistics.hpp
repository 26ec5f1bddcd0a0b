// Small statistics for least-squares reporting: Student-t CDF and quantiles (Boost.Math's
// students_t), the Gaussian information criteria and the median of magnitudes (the robust
// residual scale 1.4826 · median |r|).
//   log-likelihood at the ML variance σ² = RSS/n of weighted residuals:
//     ln L = −n/2 (ln(2π RSS/n) + 1) + ½ Σ ln w_i
//   AIC = 2k − 2 ln L,  BIC = k ln n − 2 ln L,  k = free parameters + 1 (the variance).
#pragma once

#include <cstddef>
#include <vector>

namespace clutchopt::fit {

/// CDF of Student's t distribution with `dof` > 0 degrees of freedom; std::invalid_argument
/// for dof <= 0 or NaN arguments.
double StudentTCdf(double t, double dof);

/// The p-quantile (0 < p < 1) of Student's t with `dof` > 0 degrees of freedom;
/// std::invalid_argument otherwise.
double StudentTQuantile(double p, double dof);

struct InformationCriteria {
  double log_likelihood;
  double aic;
  double bic;
};

/// From the weighted RSS, n points, `free_parameters` and Σ ln w.
InformationCriteria ComputeInformationCriteria(double rss, std::size_t points, std::size_t free_parameters,
                                               double sum_log_weight);

/// The median of values >= 0 (the middle one; the mean of the two middle ones for an even
/// count), NaN when there are none: the same number as std::nth_element's, without
/// reordering `values`. Other values (negative, −0, NaN, infinite) take the plain
/// std::nth_element path.
double MedianOfMagnitudes(const std::vector<double>& values);

}  // namespace clutchopt::fit
