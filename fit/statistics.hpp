// Small statistics for least-squares reporting: Student-t CDF and quantiles (Boost.Math's
// students_t) and the Gaussian information criteria.
//   log-likelihood at the ML variance σ² = RSS/n of weighted residuals:
//     ln L = −n/2 (ln(2π RSS/n) + 1) + ½ Σ ln w_i
//   AIC = 2k − 2 ln L,  BIC = k ln n − 2 ln L,  k = free parameters + 1 (the variance).
#pragma once

#include <cstddef>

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

}  // namespace clutchopt::fit
