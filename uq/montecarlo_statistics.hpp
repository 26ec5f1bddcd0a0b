// Statistics of a Monte Carlo sample y_1..y_n of one output, with their Monte Carlo
// standard errors, and the probability of an event with a confidence interval.
//   mean     ȳ = Σ y_i / n,                      se(ȳ) = s / √n
//   sd       s = √(Σ (y_i − ȳ)² / (n − 1)),      se(s) ≈ √((m4 − s⁴ (n − 3)/(n − 1)) / n) / (2 s)
//            (delta method on the sample variance; m4 the fourth central moment; exact for
//            any distribution to first order, = s / √(2(n − 1)) for a normal one)
//   quantile q_p = the linear interpolation of the order statistics at (n − 1) p (Hyndman &
//            Fan type 7); its standard error from the distribution-free order-statistic
//            interval: ranks n p ∓ z √(n p (1 − p)) bracket q_p with probability ≈ 1 − α, so
//            se(q_p) ≈ (y_(hi) − y_(lo)) / (2 z), z = Φ⁻¹(0.975) (no density estimate needed)
//   P(event) p̂ = k / n with the Wilson score interval
//            (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n)
//            and the exact Clopper-Pearson interval [B⁻¹(α/2; k, n − k + 1), B⁻¹(1 − α/2; k + 1, n − k)]
//            (0 and 1 at k = 0 and k = n): the p with P(Binomial(n, p) ≥ k) = α/2, and the p
//            with P(Binomial(n, p) ≤ k) = α/2. B⁻¹ is Boost.Math's inverse regularised
//            incomplete beta function, the upper bound taken from the tail probability
//            itself (ibetac_inv(α/2), not ibeta_inv(1 − α/2), which loses the bits of α/2
//            that 1 − α/2 rounds away: up to 1.5e-14 relative at 99.9 %).
// These are the only copies of the type-7 quantile and of Clopper-Pearson in clutchopt
// (optimize/robust_sizing.cpp uses them for its failure estimates).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace clutchopt::montecarlo {

struct QuantileEstimate {
  double probability = 0.0;       ///< p [1]
  double value = 0.0;             ///< q_p [unit of the output]
  double standard_error = 0.0;    ///< Monte Carlo standard error of q_p
};

struct SampleStatistics {
  std::int64_t count = 0;
  double mean = 0.0, mean_standard_error = 0.0;
  double standard_deviation = 0.0, standard_deviation_standard_error = 0.0;
  double min = 0.0, max = 0.0;
  std::vector<QuantileEstimate> quantiles;
};

/// The quantile probabilities reported: 1, 5, 50, 95, 99 %.
inline constexpr double kReportedQuantiles[] = {0.01, 0.05, 0.50, 0.95, 0.99};

/// Statistics of `values` (any order; needs n ≥ 2 for the spread). Quantiles at `probabilities`.
SampleStatistics ComputeSampleStatistics(std::span<const double> values,
                                         std::span<const double> probabilities = kReportedQuantiles);

/// Type-7 quantile of sorted values at p ∈ [0, 1].
double SortedQuantile(std::span<const double> sorted, double p);

struct ProbabilityEstimate {
  std::int64_t events = 0, trials = 0;
  double probability = 0.0;         ///< k / n
  double standard_error = 0.0;      ///< √(p̂ (1 − p̂) / n)
  double wilson_lower = 0.0, wilson_upper = 0.0;
  double clopper_pearson_lower = 0.0, clopper_pearson_upper = 0.0;
};

/// Clopper-Pearson lower bound of a binomial proportion from `events` of `trials`: the p at
/// which P(Binomial(trials, p) ≥ events) = `tail_probability` (0 at events = 0), i.e.
/// B⁻¹(tail_probability; events, trials − events + 1). tail_probability in (0, 1); throws
/// std::invalid_argument unless 0 <= events <= trials, trials > 0.
double ClopperPearsonLower(std::int64_t events, std::int64_t trials, double tail_probability);

/// Clopper-Pearson upper bound: the p at which P(Binomial(trials, p) ≤ events) =
/// `tail_probability` (1 at events = trials), i.e. the (1 − tail_probability) quantile of
/// Beta(events + 1, trials − events), computed from the tail. Throws as ClopperPearsonLower.
double ClopperPearsonUpper(std::int64_t events, std::int64_t trials, double tail_probability);

/// P(event) from k events in n trials, intervals at `confidence` (e.g. 0.95).
ProbabilityEstimate EstimateProbability(std::int64_t events, std::int64_t trials, double confidence = 0.95);

struct Histogram {
  double from = 0.0, width = 0.0;     ///< left edge and bin width [unit of the output]
  std::vector<std::int64_t> counts;   ///< per bin; the maximum falls into the last bin
};

/// Equal-width bins over [min, max] (a constant sample: one bin of width 1e-12 |y| + 1e-300).
Histogram MakeHistogram(std::span<const double> values, int bins);

/// Sample sizes of the convergence plot: 16, 32, 64, ... (doubling) below n, then n.
std::vector<std::int64_t> ConvergenceSizes(std::int64_t n);

}  // namespace clutchopt::montecarlo
