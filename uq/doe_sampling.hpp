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
//   Sobol           point i = x_i of Sobol's sequence in Gray-code order with Boost's
//                   Joe-Kuo direction numbers, starting at x_0 = (0, ..., 0) (Boost's
//                   engine starts at x_1; x_0 is added here), so points 0 .. 2^m - 1 are a
//                   (t, m, s)-net in base 2; optionally XOR-ed with a random digital shift
//                   per dimension drawn from the seed (a digital shift maps elementary
//                   intervals onto elementary intervals, so it keeps the net).
// Random numbers come from Philox4x64-10 streams keyed by (seed, purpose) with the counter
// (index, index, draw) (uq/counter_random.hpp), uniforms from their top 53 bits, integers
// through Boost.Random's uniform_int_distribution, whose algorithm is fixed, unlike
// std::shuffle's and the std distributions', so a seed gives the same design with every compiler.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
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

/// Point x_id (0-based; x_0 = 0, x_id = boost::random::sobol's point id - 1 for id >= 1) of
/// Sobol's sequence in `dimensions` dimensions, XOR-ed with `shift` (one word per
/// dimension; empty: no shift), as fractions in [0, 1) (the top 53 bits of each 64-bit
/// coordinate). Points 0 .. 2^m - 1 put exactly one point into each interval
/// [k/2^m, (k+1)/2^m) of every coordinate.
std::vector<double> SobolPoint(std::size_t dimensions, std::int64_t id, const std::vector<std::uint64_t>& shift = {});

/// The points SobolPoint gives, of one design: Boost's engine with its direction numbers is
/// built once, and each Point copies it and positions the copy at the point. Building the
/// engine (its direction numbers from the primitive polynomials) cost about 2.4 us a point
/// against 0.16 us for the copy (docs/benchmarks.md), 6 % of a quasi-static DOE case.
/// Point is const and may be called from many threads at once.
class SobolSequence {
 public:
  /// Throws std::invalid_argument when `shift` is neither empty nor one word per dimension, and
  /// Boost's error for more dimensions than SobolMaxDimension() (here, where SobolPoint before
  /// SobolSequence threw it only for an id > 0).
  explicit SobolSequence(std::size_t dimensions, std::vector<std::uint64_t> shift = {});
  ~SobolSequence();
  SobolSequence(SobolSequence&&) noexcept;
  SobolSequence& operator=(SobolSequence&&) noexcept;

  /// SobolPoint(dimensions, id, shift); std::out_of_range for id < 0, std::invalid_argument
  /// for an id > 0 in zero dimensions (the origin, id 0, has none).
  std::vector<double> Point(std::int64_t id) const;
  std::size_t dimensions() const { return dimensions_; }

 private:
  struct Engine;  // boost::random::sobol, kept out of this header
  std::size_t dimensions_ = 0;
  std::vector<std::uint64_t> shift_;
  std::unique_ptr<const Engine> engine_;
};

}  // namespace clutchopt::doe
