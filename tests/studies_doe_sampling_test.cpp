// Designs of experiments on the unit cube: Latin hypercube strata, Sobol points against
// Boost's own sequence and published values, full-factorial combinations, seeded
// determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include <boost/random/sobol.hpp>

#include "studies/doe_sampling.hpp"

namespace studies_doe_sampling_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::doe;

TEST_CASE("latin hypercube: one point per stratum per factor", "[doe][sampling]") {
  const std::int64_t n = 57;
  const std::size_t d = 5;
  const LatinHypercube design(n, d, 7);
  for (std::size_t f = 0; f < d; ++f) {
    std::set<std::int64_t> strata;
    for (std::int64_t id = 0; id < n; ++id) {
      const auto point = design.Point(id);
      REQUIRE(point.size() == d);
      REQUIRE(point[f] >= 0.0);
      REQUIRE(point[f] < 1.0);
      // The point lies in its stratum [k/n, (k+1)/n).
      const auto k = static_cast<std::int64_t>(std::floor(point[f] * double(n)));
      CHECK(k == design.Stratum(id, f));
      strata.insert(k);
    }
    CHECK(strata.size() == static_cast<std::size_t>(n));  // every stratum exactly once
  }
}

TEST_CASE("latin hypercube: the same seed gives the same design in any order and another seed another", "[doe][sampling]") {
  const LatinHypercube a(40, 3, 11), b(40, 3, 11), c(40, 3, 12);
  std::vector<std::vector<double>> forward;
  for (std::int64_t id = 0; id < 40; ++id) forward.push_back(a.Point(id));
  for (std::int64_t id = 40; id-- > 0;) CHECK(b.Point(id) == forward[static_cast<std::size_t>(id)]);
  int differing = 0;
  for (std::int64_t id = 0; id < 40; ++id) differing += c.Point(id) != forward[static_cast<std::size_t>(id)] ? 1 : 0;
  CHECK(differing > 30);
  // The factors are not all permuted alike.
  int same_strata = 0;
  for (std::int64_t id = 0; id < 40; ++id) same_strata += a.Stratum(id, 0) == a.Stratum(id, 1) ? 1 : 0;
  CHECK(same_strata < 10);
}

TEST_CASE("sobol points equal Boost's sequence drawn in order and lie in the cube", "[doe][sampling]") {
  const std::size_t d = 6;
  boost::random::sobol sequence(d);
  for (std::int64_t id = 0; id < 300; ++id) {
    const auto point = SobolPoint(d, id);
    for (std::size_t f = 0; f < d; ++f) {
      const std::uint64_t word = sequence();
      CHECK(point[f] == std::ldexp(static_cast<double>(word >> 11), -53));
      CHECK(point[f] >= 0.0);
      CHECK(point[f] < 1.0);
    }
  }
}

TEST_CASE("sobol: the first points are the published ones of the 2-dimensional sequence", "[doe][sampling]") {
  // Sobol's sequence in two dimensions without the zero point: (1/2, 1/2), (3/4, 1/4),
  // (1/4, 3/4), (3/8, 3/8), (7/8, 7/8).
  const double expected[5][2] = {{0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}, {0.875, 0.875}};
  for (int id = 0; id < 5; ++id) {
    const auto point = SobolPoint(2, id);
    CHECK(point[0] == expected[id][0]);
    CHECK(point[1] == expected[id][1]);
  }
}

TEST_CASE("sobol digital shift: XOR of Boost's words from the seed keeps one point per dyadic interval", "[doe][sampling]") {
  const auto shift = SobolDigitalShift(3, 5);
  CHECK(shift == SobolDigitalShift(3, 5));
  CHECK(shift != SobolDigitalShift(3, 6));
  boost::random::sobol sequence(3);
  std::set<long> cells;
  for (std::int64_t id = 0; id < 63; ++id) {
    const auto point = SobolPoint(3, id, shift);
    for (std::size_t f = 0; f < 3; ++f) CHECK(point[f] == std::ldexp(static_cast<double>((sequence() ^ shift[f]) >> 11), -53));
    // Sobol points 0 .. 63 (Boost skips point 0, the origin; its ids 0 .. 62 are points
    // 1 .. 63) put one point into each of the 64 intervals of width 1/64 of every single
    // dimension; a digital shift (XOR) permutes the intervals, so the 63 shifted points
    // still lie in 63 different intervals.
    cells.insert(static_cast<long>(std::floor(point[0] * 64.0)));
  }
  CHECK(cells.size() == 63);
}

TEST_CASE("full factorial: every level combination once, first factor slowest", "[doe][sampling]") {
  const std::vector<int> levels = {2, 3, 4};
  const auto count = FullFactorialCount(levels, 1000);
  REQUIRE(count == 24);
  std::set<std::vector<int>> seen;
  for (std::int64_t id = 0; id < count; ++id) {
    const auto index = FullFactorialLevels(levels, id);
    for (std::size_t f = 0; f < levels.size(); ++f) {
      CHECK(index[f] >= 0);
      CHECK(index[f] < levels[f]);
    }
    CHECK(id == (index[0] * 3 + index[1]) * 4 + index[2]);
    seen.insert(index);
  }
  CHECK(seen.size() == 24);
  CHECK(FullFactorialCount(levels, 23) == -1);
  CHECK(FullFactorialCount({1000, 1000, 1000}, 1000000) == -1);
  CHECK_THROWS(FullFactorialLevels(levels, 24));
}

}  // namespace studies_doe_sampling_test
