// The counter-based generator (uq/counter_random.hpp): Philox4x64-10 against Random123's
// published known answers and against the SC'11 paper's rounds (the expected stream words
// below were computed by an independent 12-line Python implementation of the paper's round
// function, multipliers and Weyl key increments, which also reproduces the known answers), the
// draw index → (block, word) mapping, the 53-bit uniform, determinism and distinct streams,
// and uniformity (mean, variance, Kolmogorov-Smirnov) of 10^5 draws within closed-form bounds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <random>
#include <set>
#include <vector>

#include <boost/random/uniform_int_distribution.hpp>

#include "uq/counter_random.hpp"

namespace uq_counter_random_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using clutchopt::uq::PhiloxStream;

static_assert(std::uniform_random_bit_generator<PhiloxStream>);

constexpr std::uint64_t kJitter = 0x4c48554au;  // "LHUJ", as uq/doe_sampling.cpp

TEST_CASE("uq philox: the block function gives Random123's published known answers", "[counter_random]") {
  const r123::Philox4x64 philox;
  const auto zero = philox({{0, 0, 0, 0}}, {{0, 0}});
  CHECK(zero.v[0] == 0x16554d9eca36314cu);
  CHECK(zero.v[1] == 0xdb20fe9d672d0fdcu);
  CHECK(zero.v[2] == 0xd7e772cee186176bu);
  CHECK(zero.v[3] == 0x7e68b68aec7ba23bu);
  // The digits of π as counter and key.
  const auto pi = philox({{0x243f6a8885a308d3u, 0x13198a2e03707344u, 0xa4093822299f31d0u, 0x082efa98ec4e6c89u}},
                         {{0x452821e638d01377u, 0xbe5466cf34e90c6cu}});
  CHECK(pi.v[0] == 0xa528f45403e61d95u);
  CHECK(pi.v[1] == 0x38c72dbd566e9788u);
  CHECK(pi.v[2] == 0xa5a1610e72fd18b5u);
  CHECK(pi.v[3] == 0x57bd43b5e52b7fe6u);
}

TEST_CASE("uq philox: draw k of stream (seed, purpose, a, c) is word k mod 4 of block counter (a, c, k / 4, 0)", "[counter_random]") {
  // Words 0 .. 5 of the stream (seed 1, "LHUJ", a = 7, c = 3) from the Python implementation.
  const std::array<std::uint64_t, 6> expected = {0x9b4afe01b0579a43u, 0xe0204dbfaf6de623u, 0x1c0c543b486d03beu,
                                                 0x5d744b8e56bc040du, 0x5650722607ee9847u, 0x7f25546556f6f5b6u};
  PhiloxStream stream(1, kJitter, 7, 3);
  for (std::size_t k = 0; k < expected.size(); ++k) CHECK(stream() == expected[k]);
  PhiloxStream uniforms(1, kJitter, 7, 3);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const double u = uniforms.Uniform();
    CHECK(u == std::ldexp(static_cast<double>(expected[k] >> 11), -53));
    CHECK(u >= 0.0);
    CHECK(u < 1.0);
  }
}

TEST_CASE("uq philox: the same (seed, purpose, id) gives the same numbers, another id, seed or purpose another stream", "[counter_random]") {
  auto words = [](std::uint64_t seed, std::uint64_t purpose, std::uint64_t a, std::uint64_t c) {
    PhiloxStream stream(seed, purpose, a, c);
    std::vector<std::uint64_t> w(1000);
    for (auto& x : w) x = stream();
    return w;
  };
  const auto reference = words(42, kJitter, 1000, 2);
  CHECK(words(42, kJitter, 1000, 2) == reference);  // a pure function: no state outside the stream
  // Any other stream shares no word with the reference (a coincidence has probability ~1e-13).
  for (const auto& other : {words(42, kJitter, 1001, 2), words(42, kJitter, 1000, 3), words(43, kJitter, 1000, 2),
                            words(42, kJitter + 1, 1000, 2)}) {
    const std::set<std::uint64_t> seen(reference.begin(), reference.end());
    int shared = 0;
    for (std::uint64_t x : other) shared += seen.count(x) ? 1 : 0;
    CHECK(shared == 0);
  }
}

// Mean, variance and the Kolmogorov-Smirnov distance of n uniforms against U[0, 1):
//   mean: E = 1/2, sd of the sample mean sqrt(1/(12 n));
//   variance: E = 1/12, sd of the sample variance sqrt((μ4 − σ⁴)/n) = sqrt((1/80 − 1/144)/n) = sqrt(1/(180 n));
//   KS: P(sqrt(n) D_n > 1.95) ≈ 0.001 (Kolmogorov's distribution).
// Bounds at 5 sd (the draws are fixed by the seed: the check cannot flicker).
void CheckUniform(std::vector<double> u) {
  const double n = static_cast<double>(u.size());
  double sum = 0.0, sum2 = 0.0;
  for (double x : u) {
    REQUIRE(x >= 0.0);
    REQUIRE(x < 1.0);
    sum += x;
  }
  const double mean = sum / n;
  for (double x : u) sum2 += (x - mean) * (x - mean);
  const double variance = sum2 / (n - 1.0);
  CHECK(std::abs(mean - 0.5) < 5.0 * std::sqrt(1.0 / (12.0 * n)));
  CHECK(std::abs(variance - 1.0 / 12.0) < 5.0 * std::sqrt(1.0 / (180.0 * n)));
  std::sort(u.begin(), u.end());
  double distance = 0.0;
  for (std::size_t i = 0; i < u.size(); ++i)
    distance = std::max({distance, double(i + 1) / n - u[i], u[i] - double(i) / n});
  CHECK(std::sqrt(n) * distance < 1.95);
}

TEST_CASE("uq philox: 10^5 draws of one stream and the first draws of 10^5 case ids are uniform on the unit interval", "[counter_random]") {
  constexpr int n = 100000;
  std::vector<double> along(n), across(n);
  PhiloxStream stream(1, 0x4d43504cu, 0);
  for (auto& x : along) x = stream.Uniform();
  CheckUniform(along);
  for (int id = 0; id < n; ++id) across[static_cast<std::size_t>(id)] = PhiloxStream(1, kJitter, static_cast<std::uint64_t>(id), 5).Uniform();
  CheckUniform(across);
}

TEST_CASE("uq philox: Boost's uniform_int_distribution consumes the stream: 10 values equally often", "[counter_random]") {
  // 10^5 picks of 0 .. 9: each count is binomial(n, 1/10), sd sqrt(n · 0.1 · 0.9) ≈ 95.
  PhiloxStream stream(7, 0x53424f54u, 3);
  std::array<int, 10> counts{};
  boost::random::uniform_int_distribution<int> pick(0, 9);
  for (int k = 0; k < 100000; ++k) ++counts[static_cast<std::size_t>(pick(stream))];
  for (int c : counts) CHECK(std::abs(c - 10000) < 5 * 95);
}

}  // namespace uq_counter_random_test
