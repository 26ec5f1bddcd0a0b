// Counter-based random numbers: Random123's Philox4x64-10 (Salmon, Moraes, Dror, Shaw,
// "Parallel random numbers: as easy as 1, 2, 3", SC 2011), a bijection of a 256-bit counter
// under a 128-bit key:
//   block(b)  = Philox4x64-10(counter = (a, c, b, 0), key = (seed, purpose))  (four 64-bit words)
//   word k    = block(⌊k / 4⌋)[k mod 4]      (k = 0, 1, 2, ...: the draw index)
//   uniform k = ⌊word k / 2^11⌋ · 2^-53 ∈ [0, 1 − 2^-53]   (the top 53 bits, exact in a double)
// so draw k of stream (seed, purpose, a, c) is a pure function of those five numbers: no
// state to seed per case (a 64-bit Mersenne Twister seeded through seed_seq cost 27 % of a
// quasi-static Monte Carlo case), and any order of cases, threads, ranks or --resume gives
// the same numbers. `a` is the case (or point, bootstrap replicate) id and `c` a second index
// (a dimension), `purpose` a tag that keeps a design's uses of one seed apart.
// The uniform is mapped here, not by boost::random::uniform_real_distribution: Boost's maps
// the 64-bit word through a double division (rounding to 1.0 happens and is rejected by a
// redraw), so the draw index would no longer be the number's position, and it keeps 64 bits
// of which a double holds 53. Integers (Fisher-Yates, bootstrap picks) go through
// boost::random::uniform_int_distribution, which consumes any 64-bit URBG by a fixed
// algorithm (PhiloxStream satisfies std::uniform_random_bit_generator).
#pragma once

#include <cstdint>
#include <limits>

#include <Random123/philox.h>

namespace clutchopt::uq {

class PhiloxStream {
 public:
  using result_type = std::uint64_t;

  PhiloxStream(std::uint64_t seed, std::uint64_t purpose, std::uint64_t a, std::uint64_t c = 0) {
    key_ = {{seed, purpose}};
    counter_ = {{a, c, 0, 0}};
  }

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  /// The next 64-bit word (draw index k = the number of words drawn before).
  result_type operator()() {
    if (used_ == 4) {
      block_ = r123::Philox4x64()(counter_, key_);
      ++counter_.v[2];
      used_ = 0;
    }
    return block_.v[used_++];
  }

  /// The next uniform double in [0, 1): the word's top 53 bits times 2^-53.
  double Uniform() { return static_cast<double>((*this)() >> 11) * 0x1p-53; }

 private:
  r123::Philox4x64::key_type key_{};
  r123::Philox4x64::ctr_type counter_{};
  r123::Philox4x64::ctr_type block_{};
  int used_ = 4;
};

}  // namespace clutchopt::uq
