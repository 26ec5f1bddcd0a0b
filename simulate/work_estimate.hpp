// The work of one simulation, estimated before it runs, in model evaluations (the unit of
// a study's work bound, docs/reliability.md#bounded-work): one integrator step = 1 and one
// sample of the trajectory (its outputs computed) = 1.
//   RK4 (simulate/fixed_step.hpp):  steps = max(ceil(T / h), samples), samples = floor(T / Δs) + 1
//     (exact when h divides the sample interval Δs and the events lie on samples: then
//     SimulateFixedStep takes T / h steps; otherwise it cuts each grid interval into
//     ceil(interval / h) steps, at least one per sample interval)
//   CVODE (simulate/adaptive.hpp):  steps = ceil(T · kCvodeStepsPerSimulatedSecond)
// CVODE picks its own steps; kCvodeStepsPerSimulatedSecond is a documented estimate, several
// times the counts measured on the shipped scenarios (tests/studies/bounded_work_test.cpp
// checks it against CVODE's own step counts), not a bound.
#pragma once

#include <algorithm>
#include <cmath>

namespace clutchopt {

/// Estimated CVODE steps per simulated second [1/s]. Measured (docs/reliability.md): the
/// 0.8 s step of 0 -> 3000 N takes 470 to 1100 steps at rtol 1e-6 to 1e-8 (600 to 1400 per
/// simulated second); the 2 s to 10 s scenarios of Figs. 14-20 fewer per second.
inline constexpr double kCvodeStepsPerSimulatedSecond = 5000.0;

/// Samples of a trajectory over [0, duration_s] every sample_interval_s (both > 0).
inline double SimulationSamples(double duration_s, double sample_interval_s) {
  return std::floor(duration_s / sample_interval_s * (1.0 + 1e-12)) + 1.0;
}

/// Estimated integrator steps of one simulation of duration_s [s]: RK4 at rk4_step_s [s]
/// when `rk4`, else CVODE.
inline double SimulationSteps(double duration_s, double sample_interval_s, bool rk4, double rk4_step_s) {
  if (rk4) return std::max(std::ceil(duration_s / rk4_step_s * (1.0 - 1e-12)), SimulationSamples(duration_s, sample_interval_s) - 1.0);
  return std::ceil(duration_s * kCvodeStepsPerSimulatedSecond);
}

/// Estimated work of one simulation [model evaluations]: its steps plus its samples.
inline double SimulationWork(double duration_s, double sample_interval_s, bool rk4, double rk4_step_s) {
  return SimulationSteps(duration_s, sample_interval_s, rk4, rk4_step_s) + SimulationSamples(duration_s, sample_interval_s);
}

}  // namespace clutchopt
