// Designs of experiments on the unit cube [0, 1)^d: full factorial, Latin hypercube and
// Sobol. Every point depends only on the design's definition (sizes, seed) and the point's
// index, so cases can be evaluated in any order, on any thread or rank.
//   full factorial  case id = mixed-radix number of the level indices, the first factor
//                   varying slowest: id = ((k_0 L_1 + k_1) L_2 + k_2) ...;
//                   position of level k of L levels: k / (L − 1).
//   Latin hypercube N points; in dimension f point i lies in stratum π_f(i) of N equal
//                   strata, at (π_f(i) + U_fi) / N, U_fi ~ U[0, 1). The permutations π_f
//                   are drawn once from the seed (Fisher-Yates); U_fi from a generator
//                   seeded with (seed, i, f).
//   Sobol           point i of boost::random::sobol (Joe-Kuo direction numbers; point 0 is
//                   (1/2, ..., 1/2), the all-zero point is not produced), optionally
//                   XOR-ed with a random digital shift per dimension drawn from the seed
//                   (a digital shift keeps the net's stratification in base 2).
// Random numbers come from Boost.Random (mt19937_64, seed_seq, uniform_int_distribution,
// uniform_real_distribution), whose algorithms are fixed, unlike std::shuffle's and the
// std distributions', so a seed gives the same design with every compiler.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace clutchopt::doe {

/// Number of cases of a full factorial with levels[f] ≥ 1 levels per factor, or −1 when
/// the product exceeds `cap`.
std::int64_t FullFactorialCount(const std::vector<int>& levels, std::int64_t cap);

/// Level index of each factor of case `id`, 0 ≤ id < FullFactorialCount.
std::vector<int> FullFactorialLevels(const std::vector<int>& levels, std::int64_t id);

/// A Latin hypercube of `samples` points in `dimensions` dimensions. The constructor draws
/// the permutations (samples × dimensions × 4 bytes); Point is const and thread-safe.
/// Hand-written: no library in Debian 12 provides Latin hypercube sampling for C++
/// (Boost, GSL and Eigen do not), and it is a permutation and a uniform draw per point.
class LatinHypercube {
 public:
  LatinHypercube(std::int64_t samples, std::size_t dimensions, std::uint64_t seed);
  std::int64_t samples() const { return samples_; }
  std::size_t dimensions() const { return dimensions_; }
  /// Stratum (0 .. samples − 1) of point `id` in dimension `f`.
  std::int64_t Stratum(std::int64_t id, std::size_t f) const;
  /// Point `id` in [0, 1)^dimensions.
  std::vector<double> Point(std::int64_t id) const;

 private:
  std::int64_t samples_;
  std::size_t dimensions_;
  std::uint64_t seed_;
  std::vector<std::uint32_t> strata_;  ///< strata_[f * samples + id]
};

/// Largest dimension boost::random::sobol supports with its default table.
std::size_t SobolMaxDimension();

/// One random 64-bit digital shift per dimension, drawn from `seed`.
std::vector<std::uint64_t> SobolDigitalShift(std::size_t dimensions, std::uint64_t seed);

/// Point `id` (0-based) of boost::random::sobol in `dimensions` dimensions, XOR-ed with
/// `shift` (one word per dimension; empty: no shift), as fractions in [0, 1) (the top 53
/// bits of each 64-bit coordinate).
std::vector<double> SobolPoint(std::size_t dimensions, std::int64_t id, const std::vector<std::uint64_t>& shift = {});

}  // namespace clutchopt::doe
