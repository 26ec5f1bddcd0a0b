#include "uq/doe_sampling.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>
#include <utility>

#include <boost/random/sobol.hpp>
#include <boost/random/uniform_int_distribution.hpp>

#include "uq/counter_random.hpp"

namespace clutchopt::doe {
namespace {

// The stream of (seed, purpose, a, b): Philox keyed by (seed, purpose), counter (a, b, draw).
uq::PhiloxStream Generator(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint32_t purpose) {
  return uq::PhiloxStream(seed, purpose, a, b);
}

constexpr std::uint32_t kPermutation = 0x4c485031u;  // "LHP1"
constexpr std::uint32_t kJitter = 0x4c48554au;       // "LHUJ"
constexpr std::uint32_t kSobolShift = 0x534f4253u;   // "SOBS"

}  // namespace

std::int64_t FullFactorialCount(const std::vector<int>& levels, std::int64_t cap) {
  std::int64_t count = 1;
  for (int l : levels) {
    if (l < 1) throw std::invalid_argument("FullFactorialCount: every factor needs at least one level");
    if (count > cap / l) return -1;
    count *= l;
  }
  return count <= cap ? count : -1;
}

std::vector<int> FullFactorialLevels(const std::vector<int>& levels, std::int64_t id) {
  std::vector<int> index(levels.size());
  for (std::size_t f = levels.size(); f-- > 0;) {
    index[f] = static_cast<int>(id % levels[f]);
    id /= levels[f];
  }
  if (id != 0) throw std::out_of_range("FullFactorialLevels: case id beyond the design");
  return index;
}

LatinHypercube::LatinHypercube(std::int64_t samples, std::size_t dimensions, std::uint64_t seed)
    : samples_(samples), dimensions_(dimensions), seed_(seed) {
  if (samples < 1 || samples > std::int64_t{0xffffffff})
    throw std::invalid_argument("LatinHypercube: samples out of range [1, 2^32 - 1]");
  const auto n = static_cast<std::size_t>(samples);
  strata_.resize(n * dimensions);
  for (std::size_t f = 0; f < dimensions; ++f) {
    auto begin = strata_.begin() + static_cast<std::ptrdiff_t>(f * n);
    std::iota(begin, begin + static_cast<std::ptrdiff_t>(n), std::uint32_t{0});
    auto generator = Generator(seed, f, 0, kPermutation);
    // Fisher-Yates: position i takes a uniformly chosen element of positions [0, i].
    for (std::size_t i = n; i-- > 1;) {
      boost::random::uniform_int_distribution<std::size_t> pick(0, i);
      std::swap(begin[static_cast<std::ptrdiff_t>(i)], begin[static_cast<std::ptrdiff_t>(pick(generator))]);
    }
  }
}

std::int64_t LatinHypercube::Stratum(std::int64_t id, std::size_t f) const {
  if (id < 0 || id >= samples_ || f >= dimensions_) throw std::out_of_range("LatinHypercube::Stratum");
  return strata_[f * static_cast<std::size_t>(samples_) + static_cast<std::size_t>(id)];
}

std::vector<double> LatinHypercube::Point(std::int64_t id) const {
  std::vector<double> point(dimensions_);
  for (std::size_t f = 0; f < dimensions_; ++f) {
    auto generator = Generator(seed_, static_cast<std::uint64_t>(id), f, kJitter);
    const double u = (static_cast<double>(Stratum(id, f)) + generator.Uniform()) / static_cast<double>(samples_);
    // (stratum + U) / N rounds to 1 only for U → 1 in the last stratum; keep it inside.
    point[f] = u < 1.0 ? u : std::nextafter(1.0, 0.0);
  }
  return point;
}

std::size_t SobolMaxDimension() { return boost::random::default_sobol_table::max_dimension; }

std::vector<std::uint64_t> SobolDigitalShift(std::size_t dimensions, std::uint64_t seed) {
  auto generator = Generator(seed, dimensions, 0, kSobolShift);
  std::vector<std::uint64_t> shift(dimensions);
  for (auto& word : shift) word = generator();
  return shift;
}

std::vector<double> SobolPoint(std::size_t dimensions, std::int64_t id, const std::vector<std::uint64_t>& shift) {
  return SobolSequence(dimensions, shift).Point(id);
}

struct SobolSequence::Engine {
  boost::random::sobol prototype;
};

SobolSequence::SobolSequence(std::size_t dimensions, std::vector<std::uint64_t> shift)
    : dimensions_(dimensions), shift_(std::move(shift)) {
  if (!shift_.empty() && shift_.size() != dimensions_) throw std::invalid_argument("SobolPoint: one shift word per dimension");
  if (dimensions_ > 0) engine_ = std::make_unique<const Engine>(Engine{boost::random::sobol(dimensions_)});
}

SobolSequence::~SobolSequence() = default;
SobolSequence::SobolSequence(SobolSequence&&) noexcept = default;
SobolSequence& SobolSequence::operator=(SobolSequence&&) noexcept = default;

std::vector<double> SobolSequence::Point(std::int64_t id) const {
  if (id < 0) throw std::out_of_range("SobolPoint: negative id");
  // Point id is x_id of Sobol's sequence in Gray-code order (Antonov-Saleev), x_0 = 0: only
  // then are points 0 .. 2^m - 1 a (t, m, s)-net. Boost's engine starts after x_0 (its first
  // point is x_1 = (1/2, ..., 1/2); seed(n) positions it at x_{n+1}), so x_0 is the zero
  // word here and x_id, id >= 1, is Boost's point id - 1. Boost's points 0 .. 2^m - 1 are
  // x_1 .. x_{2^m}: x_0's stratum [0, 2^-m) of every factor stays empty and x_{2^m} doubles
  // up in [2^-m, 2^(1-m)).
  std::vector<std::uint64_t> words(dimensions_, 0);
  if (id > 0) {
    if (dimensions_ == 0) throw std::invalid_argument("SobolPoint: zero dimensions");
    if (!engine_) throw std::logic_error("SobolSequence: used after it was moved from");
    boost::random::sobol sequence = engine_->prototype;  // the copy moves; the prototype stays at its start
    sequence.seed(static_cast<std::uint64_t>(id - 1));
    for (auto& word : words) word = sequence();
  }
  std::vector<double> point(dimensions_);
  for (std::size_t f = 0; f < dimensions_; ++f) {
    std::uint64_t word = words[f];
    if (!shift_.empty()) word ^= shift_[f];
    point[f] = std::ldexp(static_cast<double>(word >> 11), -53);
  }
  return point;
}

}  // namespace clutchopt::doe
