// Compiled apart from the rest of clutchopt::optimize (optimize/CMakeLists.txt: no unity batch)
// with -fno-math-errno: otherwise every sqrt may set errno, a side effect that keeps the
// compiler from putting the lever's and spring's sqrt and divisions into vector lanes.
// No caller reads errno after a sweep, and the option changes no result: sqrt and division
// round the same in a lane as alone, and no FMA contraction is enabled (the x86-64 baseline
// and the AVX2 clone below have no FMA).
//
// On x86-64 with GCC each sweep is built twice, for AVX2 and for the baseline (SSE2), and the
// loader picks the one the processor runs (target_clones, an ifunc). A quasi-static DOE case
// spends most of its time in these two sweeps (docs/benchmarks.md has the measurement).
#include "optimize/design_sweeps.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define CLUTCHOPT_VECTOR_CLONES __attribute__((target_clones("avx2", "default"), flatten))
#else
#define CLUTCHOPT_VECTOR_CLONES
#endif

namespace clutchopt::optimize {

CLUTCHOPT_VECTOR_CLONES void SweepFailSafeMargins(const ActuatorParams<double>& p, std::span<const double> travel,
                                                  std::span<double> margin) {
  FailSafeMarginsAtPistonTravels(p, travel, margin);
}

CLUTCHOPT_VECTOR_CLONES void SweepEngagement(const ActuatorParams<double>& p, const EngagementSweepScrew<double>& screw,
                                             std::span<const double> travel, EngagementSweep& sweep) {
  EngagementAtPistonTravels(p, screw, travel, sweep);
}

}  // namespace clutchopt::optimize
