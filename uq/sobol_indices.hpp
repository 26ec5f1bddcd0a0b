// Global sensitivity indices: Sobol first-order and total indices from Saltelli's sampling
// scheme, and Morris elementary-effect screening.
//
// Sobol (Saltelli et al. 2010, "Variance based sensitivity analysis of model output",
// Comput. Phys. Commun. 181, 259-270). Two independent N × d sample matrices A and B (rows
// a_j, b_j in the factors' ranges) and, per factor i, A_B^(i) = A with column i from B. With
// f_A = f(a_j), f_B = f(b_j), f_ABi = f(a_j with x_i = b_ji):
//   V    = Var of the 2N values f_A, f_B (pooled)
//   S_i  = (1/N) Σ_j (f_B − f0) (f_ABi − f_A) / V          first order (Saltelli 2010, table 2 (b))
//   ST_i = (1/2N) Σ_j (f_A − f_ABi)² / V                   total (Jansen 1999; Saltelli 2010 table 2 (f))
// f0 is the pooled mean of f_A and f_B: Saltelli's form has f_B, and Σ f0 (f_ABi − f_A) has
// expectation 0, but its noise grows with the mean: an output like Fs ≈ 7950 ± 80 N gave
// first-order intervals wider than [0, 1] without the shift (the total index is shift-free).
// N (d + 2) model evaluations. Confidence intervals: percentile bootstrap over the rows j
// (the same resampled rows for S_i, ST_i and V), B resamples from a seeded generator.
//
// Morris (Morris 1991; Campolongo et al. 2007 for μ*). r trajectories of d + 1 points on a
// p-level grid of the unit cube, step Δ = p / (2 (p − 1)); consecutive points differ in one
// factor by ±Δ. Elementary effect EE_i = (f(x') − f(x)) / (±Δ) (per unit of the factor's
// range fraction); μ*_i = mean |EE_i|, σ_i = standard deviation of EE_i over the trajectories.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

namespace clutchopt::sensitivity {

/// Case layout of Saltelli's scheme: row j's d + 2 evaluations are consecutive cases
/// j (d + 2) + k, k = 0: A, k = 1: B, k = 2 + i: A_B^(i).
struct SaltelliLayout {
  std::int64_t rows = 0;    ///< N
  std::size_t factors = 0;  ///< d
  std::int64_t Cases() const { return rows * static_cast<std::int64_t>(factors + 2); }
};

/// The unit-cube point of case `id` from row j's 2d-dimensional point u (first d: a_j, last d: b_j).
std::vector<double> SaltelliPoint(const SaltelliLayout& layout, std::int64_t id, std::span<const double> row_point);

struct IndexEstimate {
  double value = 0.0;
  double lower = 0.0, upper = 0.0;  ///< bootstrap percentile interval
};

struct SobolIndices {
  double variance = 0.0;  ///< V [unit²]
  double mean = 0.0;
  std::vector<IndexEstimate> first_order;  ///< S_i
  std::vector<IndexEstimate> total;        ///< ST_i
};

/// Indices from the evaluations in Saltelli's case order (values[j (d + 2) + k]); rows with
/// a non-finite value are left out (their count returned in `rows_left_out`). `bootstrap`
/// resamples (0: no intervals, lower = upper = value) at `confidence`, seeded by `seed`.
SobolIndices EstimateSobolIndices(const SaltelliLayout& layout, std::span<const double> values, int bootstrap = 0,
                                  double confidence = 0.95, std::uint64_t seed = 1, std::int64_t* rows_left_out = nullptr);

/// Morris trajectories: case id = t (d + 1) + k.
struct MorrisDesign {
  std::int64_t trajectories = 0;  ///< r
  std::size_t factors = 0;        ///< d
  int levels = 4;                 ///< p, even, ≥ 2
  std::uint64_t seed = 1;
  std::int64_t Cases() const { return trajectories * static_cast<std::int64_t>(factors + 1); }
  double Delta() const { return double(levels) / (2.0 * double(levels - 1)); }
  /// Point k of trajectory t in [0, 1]^d, and which factor changed from point k − 1 (k ≥ 1).
  std::vector<double> Point(std::int64_t id, std::size_t* changed_factor = nullptr) const;
};

struct MorrisEffects {
  std::vector<double> mu;       ///< mean EE_i
  std::vector<double> mu_star;  ///< mean |EE_i|
  std::vector<double> sigma;    ///< sd of EE_i
  std::vector<std::int64_t> effects;  ///< elementary effects used per factor
};

/// Effects from values in case order (non-finite pairs left out).
MorrisEffects EstimateMorrisEffects(const MorrisDesign& design, std::span<const double> values);

}  // namespace clutchopt::sensitivity
