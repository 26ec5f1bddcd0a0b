// Designs of experiments on the unit cube: Latin hypercube strata, Sobol points against a
// sequence written here from Joe and Kuo's published table and against Boost's, the nets'
// stratification (1-D strata and elementary intervals of 2-D and 3-D projections, expected
// counts from Sobol's t), full-factorial combinations, seeded determinism.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <vector>

#include <boost/random/sobol.hpp>

#include "uq/doe_sampling.hpp"

namespace uq_doe_sampling_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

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

namespace {

// Sobol's sequence written here from the published parameters, independently of Boost and
// of doe_sampling.cpp: the first eight lines of Joe and Kuo's new-joe-kuo-6.21201 (dimension,
// degree s, coefficients a, initial m_1 .. m_s; dimension 1 is m_k = 1 for every k), the
// recurrence m_k = 2 a_1 m_{k-1} ^ 4 a_2 m_{k-2} ^ ... ^ 2^(s-1) a_{s-1} m_{k-s+1} ^ 2^s m_{k-s}
// ^ m_{k-s} (Bratley and Fox 1988), direction words v_k = m_k 2^(64-k), and x_n = XOR of v_k
// over the bits k of the Gray code n ^ (n >> 1) (Antonov and Saleev 1979), x_0 = 0.
struct JoeKuoLine {
  unsigned degree;
  unsigned coefficients;
  std::vector<std::uint64_t> initial;
};
const JoeKuoLine kJoeKuo[] = {
    {0, 0, {}},  // dimension 1: the van der Corput sequence
    {1, 0, {1}},
    {2, 1, {1, 3}},
    {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},
    {4, 1, {1, 1, 3, 3}},
    {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}},
};
constexpr std::size_t kJoeKuoDimensions = sizeof kJoeKuo / sizeof kJoeKuo[0];

std::vector<std::uint64_t> DirectionWords(const JoeKuoLine& line) {
  std::vector<std::uint64_t> m(65, 1);  // m[k], k = 1 .. 64
  const unsigned s = line.degree;
  for (unsigned k = 1; k <= s; ++k) m[k] = line.initial[k - 1];
  if (s > 0)
    for (unsigned k = s + 1; k <= 64; ++k) {
      std::uint64_t value = (m[k - s] << s) ^ m[k - s];
      for (unsigned j = 1; j < s; ++j)
        if ((line.coefficients >> (s - 1 - j)) & 1u) value ^= m[k - j] << j;
      m[k] = value;
    }
  std::vector<std::uint64_t> v(64);
  for (unsigned k = 1; k <= 64; ++k) v[k - 1] = m[k] << (64 - k);
  return v;
}

double IndependentSobolCoordinate(const std::vector<std::uint64_t>& directions, std::uint64_t n) {
  const std::uint64_t gray = n ^ (n >> 1);
  std::uint64_t word = 0;
  for (unsigned bit = 0; bit < 64; ++bit)
    if ((gray >> bit) & 1u) word ^= directions[bit];
  return std::ldexp(static_cast<double>(word >> 11), -53);
}

// floor(x 2^bits) for a dyadic x in [0, 1): exact, the points are multiples of 2^-53.
std::uint64_t DyadicCell(double x, int bits) { return static_cast<std::uint64_t>(std::ldexp(x, bits)); }

// Counts the points of `points` (coordinates `coordinates`) in every elementary interval
// prod_f [a_f 2^-d_f, (a_f + 1) 2^-d_f) with sum d_f = m - t, for every such (d_f): a
// (t, m, s)-net has exactly 2^t points in each of the 2^(m-t) intervals of each shape.
// Returns the number of shapes checked; a shape with a wrong count fails a CHECK.
int CheckElementaryIntervals(const std::vector<std::vector<double>>& points, const std::vector<std::size_t>& coordinates, int m, int t) {
  const int total = m - t;
  std::vector<int> exponents(coordinates.size(), 0);
  int shapes = 0;
  // Every composition of `total` into coordinates.size() non-negative parts, in odometer order.
  for (;;) {
    int used = 0;
    for (int e : exponents) used += e;
    if (used == total) {
      std::map<std::uint64_t, int> counts;
      for (const auto& point : points) {
        std::uint64_t key = 0;
        for (std::size_t c = 0; c < coordinates.size(); ++c)
          key = (key << exponents[c]) | DyadicCell(point[coordinates[c]], exponents[c]);
        ++counts[key];
      }
      std::size_t wrong = 0;
      for (const auto& [key, count] : counts) wrong += count == (1 << t) ? 0 : 1;
      INFO("m = " << m << ", t = " << t << ", exponents " << exponents[0] << ", " << (exponents.size() > 1 ? exponents[1] : 0)
                  << ", " << (exponents.size() > 2 ? exponents[2] : 0));
      CHECK(counts.size() == (std::size_t{1} << total));
      CHECK(wrong == 0);
      ++shapes;
    }
    std::size_t c = 0;
    while (c < exponents.size() && ++exponents[c] > total) exponents[c++] = 0;
    if (c == exponents.size()) return shapes;
  }
}

std::vector<std::vector<double>> SobolPoints(std::size_t dimensions, std::int64_t count, const std::vector<std::uint64_t>& shift = {}) {
  std::vector<std::vector<double>> points;
  for (std::int64_t id = 0; id < count; ++id) points.push_back(SobolPoint(dimensions, id, shift));
  return points;
}

}  // namespace

TEST_CASE("sobol: point id is x_id of the sequence written from Joe and Kuo's published table, x_0 = 0", "[doe][sampling]") {
  std::vector<std::vector<std::uint64_t>> directions;
  for (const auto& line : kJoeKuo) directions.push_back(DirectionWords(line));
  for (std::int64_t id = 0; id < 1100; ++id) {
    const auto point = SobolPoint(kJoeKuoDimensions, id);
    REQUIRE(point.size() == kJoeKuoDimensions);
    for (std::size_t f = 0; f < kJoeKuoDimensions; ++f) {
      INFO("id " << id << ", dimension " << f + 1);
      CHECK(point[f] == IndependentSobolCoordinate(directions[f], static_cast<std::uint64_t>(id)));
      CHECK(point[f] >= 0.0);
      CHECK(point[f] < 1.0);
    }
  }
}

TEST_CASE("sobol: the first points are the published ones of the 2-dimensional sequence", "[doe][sampling]") {
  // Sobol's sequence in two dimensions from x_0: (0, 0), (1/2, 1/2), (3/4, 1/4), (1/4, 3/4),
  // (3/8, 3/8), (7/8, 7/8) (Boost's documentation lists the same from (1/2, 1/2) on).
  const double expected[6][2] = {{0.0, 0.0}, {0.5, 0.5}, {0.75, 0.25}, {0.25, 0.75}, {0.375, 0.375}, {0.875, 0.875}};
  for (int id = 0; id < 6; ++id) {
    const auto point = SobolPoint(2, id);
    CHECK(point[0] == expected[id][0]);
    CHECK(point[1] == expected[id][1]);
  }
}

TEST_CASE("sobol: points 1 .. of the design are Boost's sequence drawn in order, XOR-ed with the shift", "[doe][sampling]") {
  const std::size_t d = 6;
  const auto shift = SobolDigitalShift(d, 5);
  CHECK(shift == SobolDigitalShift(d, 5));
  CHECK(shift != SobolDigitalShift(d, 6));
  const auto origin = SobolPoint(d, 0, shift);
  for (std::size_t f = 0; f < d; ++f) CHECK(origin[f] == std::ldexp(static_cast<double>(shift[f] >> 11), -53));
  boost::random::sobol sequence(d);
  for (std::int64_t id = 1; id < 300; ++id) {
    const auto plain = SobolPoint(d, id);
    const auto shifted = SobolPoint(d, id, shift);
    for (std::size_t f = 0; f < d; ++f) {
      const std::uint64_t word = sequence();
      CHECK(plain[f] == std::ldexp(static_cast<double>(word >> 11), -53));
      CHECK(shifted[f] == std::ldexp(static_cast<double>((word ^ shift[f]) >> 11), -53));
    }
  }
}

TEST_CASE("sobol: Boost's own first 2^m points leave the first stratum of each factor empty (why x_0 is added)", "[doe][sampling]") {
  // Boost's points 0 .. 2^m - 1 are x_1 .. x_{2^m}: x_1 .. x_{2^m - 1} fill every stratum but
  // x_0's [0, 2^-m), and x_{2^m} falls into it only by chance (in the first factor never; in
  // the first three factors not once from m = 4 on, while for m <= 3 it does in some).
  for (int m = 4; m <= 10; ++m) {
    boost::random::sobol sequence(3);
    std::vector<std::vector<int>> counts(3, std::vector<int>(std::size_t{1} << m, 0));
    for (int i = 0; i < (1 << m); ++i)
      for (std::size_t f = 0; f < 3; ++f) ++counts[f][DyadicCell(std::ldexp(static_cast<double>(sequence() >> 11), -53), m)];
    for (std::size_t f = 0; f < 3; ++f) {
      INFO("m = " << m << ", factor " << f);
      CHECK(counts[f][0] == 0);
      CHECK(std::count(counts[f].begin(), counts[f].end(), 0) == 1);
    }
    // SobolPoint's first 2^m points fill every stratum once.
    const auto points = SobolPoints(3, std::int64_t{1} << m);
    for (std::size_t f = 0; f < 3; ++f) {
      std::vector<int> ours(std::size_t{1} << m, 0);
      for (const auto& point : points) ++ours[DyadicCell(point[f], m)];
      CHECK(std::count(ours.begin(), ours.end(), 1) == (1 << m));
    }
  }
}

TEST_CASE("sobol: 2^m points put exactly one point into each of the 2^m strata of every factor, with and without a shift", "[doe][sampling]") {
  // Every coordinate of Sobol's sequence is a (0, 1)-sequence in base 2 (its generator matrix
  // is upper triangular with a unit diagonal), so the expected count is 1 in every stratum,
  // for every dimension and every m.
  for (const std::size_t d : {std::size_t{1}, std::size_t{2}, std::size_t{5}, std::size_t{13}, std::size_t{40}}) {
    for (const bool shifted : {false, true}) {
      const auto shift = shifted ? SobolDigitalShift(d, 17 + d) : std::vector<std::uint64_t>{};
      const int largest_m = d <= 5 ? 13 : 10;
      const auto points = SobolPoints(d, std::int64_t{1} << largest_m, shift);
      for (int m = 0; m <= largest_m; ++m) {
        for (std::size_t f = 0; f < d; ++f) {
          std::vector<int> counts(std::size_t{1} << m, 0);
          for (std::int64_t id = 0; id < (std::int64_t{1} << m); ++id) ++counts[DyadicCell(points[static_cast<std::size_t>(id)][f], m)];
          INFO("d = " << d << ", shifted " << shifted << ", m = " << m << ", factor " << f);
          CHECK(std::count(counts.begin(), counts.end(), 1) == (1 << m));
        }
      }
    }
  }
}

TEST_CASE("sobol: 2-D and 3-D projections of the first dimensions are (t, m, s)-nets with Sobol's guaranteed t", "[doe][sampling]") {
  // Sobol (1967): the sequence of coordinates with primitive polynomials of degrees s_j is a
  // (t, s)-sequence in base 2 with t = sum (s_j - 1), dimension 1 counting as degree 1; a
  // projection onto some coordinates is the sequence of those coordinates, so its t is the sum
  // over them, and points 0 .. 2^m - 1 of a (t, s)-sequence are a (t, m, s)-net. Degrees of
  // dimensions 1 .. 8 from Joe and Kuo's table: 1, 1, 2, 3, 3, 4, 4, 5. This t is what the
  // construction guarantees; Joe and Kuo chose the m_k for smaller t of 2-D projections, which
  // a test of the bound does not assume.
  const int guaranteed_t[kJoeKuoDimensions] = {0, 0, 1, 2, 2, 3, 3, 4};
  const int largest_m = 11;
  for (const bool shifted : {false, true}) {
    const auto shift = shifted ? SobolDigitalShift(kJoeKuoDimensions, 3) : std::vector<std::uint64_t>{};
    const auto all = SobolPoints(kJoeKuoDimensions, std::int64_t{1} << largest_m, shift);
    for (int m = 1; m <= largest_m; ++m) {
      const std::vector<std::vector<double>> points(all.begin(), all.begin() + (std::int64_t{1} << m));
      for (std::size_t f = 0; f < kJoeKuoDimensions; ++f)
        for (std::size_t g = f + 1; g < kJoeKuoDimensions; ++g) {
          const int t = std::min(m, guaranteed_t[f] + guaranteed_t[g]);
          INFO("shifted " << shifted << ", dimensions " << f + 1 << " and " << g + 1);
          CHECK(CheckElementaryIntervals(points, {f, g}, m, t) == m - t + 1);
        }
      // The first three dimensions together: t = 0 + 0 + 1.
      const int t = std::min(m, 1);
      INFO("shifted " << shifted << ", dimensions 1-3");
      CHECK(CheckElementaryIntervals(points, {0, 1, 2}, m, t) == (m - t + 1) * (m - t + 2) / 2);
    }
  }
  // The first two dimensions are a (0, m, 2)-net: a 2^-m box of every shape holds one point,
  // for example the 2^3 x 2^2 boxes of 32 points.
  const auto points = SobolPoints(2, 32);
  std::set<std::pair<std::uint64_t, std::uint64_t>> boxes;
  for (const auto& point : points) boxes.insert({DyadicCell(point[0], 3), DyadicCell(point[1], 2)});
  CHECK(boxes.size() == 32);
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

TEST_CASE("sobol: a sequence's points in any order are those of the sequence drawn in order", "[doe][sampling]") {
  // SobolSequence copies its engine for each point: a point that moved the prototype would
  // shift every later one. Expected: Boost's engine drawn in order, point id - 1 for id >= 1.
  const std::size_t d = 5;
  const auto shift = SobolDigitalShift(d, 9);
  const SobolSequence sequence(d, shift);
  std::vector<std::vector<std::uint64_t>> words(600, std::vector<std::uint64_t>(d, 0));
  boost::random::sobol in_order(d);
  for (std::size_t id = 1; id < words.size(); ++id)
    for (auto& word : words[id]) word = in_order();
  std::vector<std::int64_t> ids(words.size());
  for (std::size_t k = 0; k < ids.size(); ++k) ids[k] = static_cast<std::int64_t>((k * 337) % ids.size());  // 337 prime to 600
  for (const std::int64_t id : ids) {
    const auto point = sequence.Point(id);
    for (std::size_t f = 0; f < d; ++f) {
      INFO("id " << id << ", dimension " << f);
      CHECK(point[f] == std::ldexp(static_cast<double>((words[static_cast<std::size_t>(id)][f] ^ shift[f]) >> 11), -53));
    }
  }
  CHECK(SobolSequence(0).Point(0).empty());  // the origin of no dimensions
  CHECK_THROWS_AS(SobolSequence(0).Point(1), std::invalid_argument);
  CHECK_THROWS_AS(SobolSequence(2, {1, 2, 3}), std::invalid_argument);
  CHECK_THROWS_AS(sequence.Point(-1), std::out_of_range);
}

}  // namespace uq_doe_sampling_test
