// Compiled apart from the rest of clutchopt::optimize (optimize/CMakeLists.txt: no unity batch)
// with -fno-math-errno: otherwise every sqrt may set errno, a side effect that keeps the
// compiler from putting the lever's and spring's sqrt and divisions into vector lanes. No
// caller reads errno after a sweep. The loops go into vector lanes at -O3 (the Release build);
// at -O2 GCC 12 leaves them scalar, with the same results.
//
// Why the results are the doubles of the scalar one-travel forms: sqrt, division,
// multiplication and addition round the same in a vector lane as alone, and the operations are
// those of the one-travel forms in the same order. GCC contracts a*b+c into one FMA (its
// default -ffp-contract=fast) only for an instruction set that has FMA; neither the x86-64
// baseline nor the AVX2 build below has it, and the scalar forms elsewhere are built for the
// baseline too. (Built for a target with FMA, both sides contract the same expressions;
// tests/optimize/design_sweeps_test.cpp allows 4 ulp off x86-64.)
//
// On x86-64 each sweep is built twice, for AVX2 and for the baseline (SSE2), and the AVX2 build
// runs where the processor has it (checked once, __builtin_cpu_supports): a quasi-static DOE
// case spends most of its time in these two sweeps (docs/benchmarks.md has the measurement).
// `flatten` inlines the model's functions into each build, so that each is compiled for its
// instructions.
#include "optimize/design_sweeps.hpp"

#include <stdexcept>

#if defined(__x86_64__) && defined(__GNUC__) && defined(__ELF__)
#define CLUTCHOPT_SWEEP_AVX2 1
#else
#define CLUTCHOPT_SWEEP_AVX2 0
#endif

namespace clutchopt::optimize {
namespace {

__attribute__((flatten)) void FailSafeBaseline(const ActuatorParams<double>& p, std::span<const double> travel,
                                               std::span<double> margin) {
  FailSafeMarginsAtPistonTravels(p, travel, margin);
}

__attribute__((flatten)) void EngagementBaseline(const ActuatorParams<double>& p, const EngagementSweepScrew<double>& screw,
                                                 std::span<const double> travel, EngagementSweep& sweep) {
  EngagementAtPistonTravels(p, screw, travel, sweep);
}

#if CLUTCHOPT_SWEEP_AVX2
__attribute__((target("avx2"), flatten)) void FailSafeAvx2(const ActuatorParams<double>& p, std::span<const double> travel,
                                                           std::span<double> margin) {
  FailSafeMarginsAtPistonTravels(p, travel, margin);
}

__attribute__((target("avx2"), flatten)) void EngagementAvx2(const ActuatorParams<double>& p,
                                                             const EngagementSweepScrew<double>& screw,
                                                             std::span<const double> travel, EngagementSweep& sweep) {
  EngagementAtPistonTravels(p, screw, travel, sweep);
}

bool Avx2(SweepInstructions instructions) {
  static const bool has_avx2 = __builtin_cpu_supports("avx2");
  return instructions == SweepInstructions::best && has_avx2;
}
#endif

}  // namespace

void SweepFailSafeMargins(const ActuatorParams<double>& p, std::span<const double> travel, std::span<double> margin,
                          SweepInstructions instructions) {
  if (margin.size() != travel.size()) throw std::invalid_argument("SweepFailSafeMargins: one margin per travel");
#if CLUTCHOPT_SWEEP_AVX2
  if (Avx2(instructions)) return FailSafeAvx2(p, travel, margin);
#else
  (void)instructions;
#endif
  FailSafeBaseline(p, travel, margin);
}

void SweepEngagement(const ActuatorParams<double>& p, const EngagementSweepScrew<double>& screw,
                     std::span<const double> travel, EngagementSweep& sweep, SweepInstructions instructions) {
#if CLUTCHOPT_SWEEP_AVX2
  if (Avx2(instructions)) return EngagementAvx2(p, screw, travel, sweep);
#else
  (void)instructions;
#endif
  EngagementBaseline(p, screw, travel, sweep);
}

}  // namespace clutchopt::optimize
