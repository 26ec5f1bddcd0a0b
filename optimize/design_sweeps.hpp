// The two sweeps over the piston travel of every design's over-travel figures
// (EvaluateDesignFigures, optimize/quasi_static_design.hpp): the fail-safe margin at each
// travel of [kiss point, lp*] and the engagement quantities at each travel of [0, lp*], by the
// batched forms of model/quasi_static_sweep.hpp, compiled for vector instructions
// (design_sweeps.cpp says how). Each value is the double the one-travel form gives.
#pragma once

#include <span>

#include "model/actuator_params.hpp"
#include "model/quasi_static_sweep.hpp"

namespace clutchopt::optimize {

/// Which build of a sweep runs: the widest vector instructions the processor has (AVX2 on an
/// x86-64 that has them), or the build for the x86-64 baseline (SSE2) everywhere. The results
/// are the same; `baseline` exists so that tests compare both builds on any machine.
enum class SweepInstructions { best, baseline };

/// margin[k] = FailSafeMarginAtPistonTravel(p, travel[k]) [N] for travels [m]. Throws
/// std::invalid_argument unless margin.size() == travel.size(); the two must not overlap.
void SweepFailSafeMargins(const ActuatorParams<double>& p, std::span<const double> travel, std::span<double> margin,
                          SweepInstructions instructions = SweepInstructions::best);

/// sweep.At(k) = EngagementAtPistonTravel(p, screw, travel[k]) for travels [m].
void SweepEngagement(const ActuatorParams<double>& p, const EngagementSweepScrew<double>& screw,
                     std::span<const double> travel, EngagementSweep& sweep,
                     SweepInstructions instructions = SweepInstructions::best);

}  // namespace clutchopt::optimize
