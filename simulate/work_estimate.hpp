// The work of one simulation, estimated before it runs, in model evaluations (the unit of
// a study's work bound, docs/reliability.md#bounded-work): one integrator step = 1 and one
// sample of the trajectory (its outputs computed) = 1.
//   RK4 (simulate/fixed_step.hpp):  steps = max(ceil(T / h), samples), samples = floor(T / Δs) + 1
//     (exact when h divides the sample interval Δs and the events lie on samples: then
//     SimulateFixedStep takes T / h steps; otherwise it cuts each grid interval into
//     ceil(interval / h) steps, at least one per sample interval)
//   CVODE (simulate/adaptive.hpp):  steps = ceil(T · n(τ)),  τ = min(rtol, 100 · atol),
//     n(τ) = n0                                  τ >= τ0 = 1e-8
//          = n0 · (τ0 / τ)^(1/4)                 τ1 = 1e-11 <= τ < τ0
//          = n0 · (τ0 / τ1)^(1/4) · (τ1 / τ)     τ < τ1
//     n0 = kCvodeStepsPerSimulatedSecond [1/s]. Why this shape: a method of order q that holds
//     the local error per step to τ takes steps h ∝ τ^(1/(q+1)), so n ∝ τ^(-1/(q+1)); CVODE's
//     BDF runs at orders 1 to 5 (at 5: τ^(-1/6)) and restarts at order 1 after every event;
//     the exponent 1/4 (as if of order 3 throughout) is above the slopes measured on the
//     doe_sizing step's median design (1/6.3 from 1e-6 to 1e-14, 1/4.9 from 1e-11 to 1e-14).
//     Below 1e-11 the rounding error of double (2.2e-16) enters CVODE's error estimate and the
//     worst designs take about ten times the steps per decade (8 to 13 measured on doe_sizing
//     designs, 5.6 and 8.5 on Fig. 20's existing actuator), hence exponent 1.
//     τ = min(rtol, 100 atol): the defaults pair atol = rtol / 100, and a tighter atol costs
//     like a tighter rtol (Fig. 20's existing actuator: 40 x the steps at rtol 1e-8 with atol
//     1e-16 instead of 1e-10). The keys stop rtol at 1e-14 and atol at 1e-16: CVODE fails at
//     rtol 1e-16 ("too much accuracy requested").
// CVODE picks its own steps: n(τ) is a documented estimate above the counts measured at every
// tolerance the keys allow (the table in docs/reliability.md#bounded-work, made with
// bench/cvode_steps_by_tolerance.cpp and the shipped [[simulation]] sections; checked against
// CVODE's own counts in tests/studies/bounded_work_test.cpp), not a proven bound.
#pragma once

#include <algorithm>
#include <cmath>

namespace clutchopt {

/// Estimated CVODE steps per simulated second at tolerances τ >= kCvodeReferenceTolerance
/// [1/s]. Measured at rtol 1e-8, atol 1e-10 (docs/reliability.md#bounded-work): at most 1261
/// per simulated second over the shipped [[simulation]] sections, 2939 (2351 steps in 0.8 s)
/// over 32 designs of the doe_sizing step.
inline constexpr double kCvodeStepsPerSimulatedSecond = 5000.0;
/// τ0: at and above it the estimate is kCvodeStepsPerSimulatedSecond [1].
inline constexpr double kCvodeReferenceTolerance = 1e-8;
/// τ1: below it the steps are counted as growing tenfold per decade of τ (rounding) [1].
inline constexpr double kCvodeRoundingTolerance = 1e-11;

/// Estimated CVODE steps per simulated second at relative_tolerance [1] and
/// absolute_tolerance [state units] (both > 0) [1/s]: n(τ) above.
inline double CvodeStepsPerSimulatedSecond(double relative_tolerance, double absolute_tolerance) {
  const double tau = std::min(relative_tolerance, 100.0 * absolute_tolerance);
  if (!(tau > 0.0)) return HUGE_VAL;  // no tolerance: no estimate admits it
  if (tau >= kCvodeReferenceTolerance) return kCvodeStepsPerSimulatedSecond;
  const double power = std::pow(kCvodeReferenceTolerance / std::max(tau, kCvodeRoundingTolerance), 0.25);
  return kCvodeStepsPerSimulatedSecond * power * std::max(1.0, kCvodeRoundingTolerance / tau);
}

/// Samples of a trajectory over [0, duration_s] every sample_interval_s (both > 0).
inline double SimulationSamples(double duration_s, double sample_interval_s) {
  return std::floor(duration_s / sample_interval_s * (1.0 + 1e-12)) + 1.0;
}

/// Estimated integrator steps of one simulation of duration_s [s]: RK4 at rk4_step_s [s]
/// when `rk4`, else CVODE at relative_tolerance [1] and absolute_tolerance [state units].
inline double SimulationSteps(double duration_s, double sample_interval_s, bool rk4, double rk4_step_s, double relative_tolerance,
                              double absolute_tolerance) {
  if (rk4) return std::max(std::ceil(duration_s / rk4_step_s * (1.0 - 1e-12)), SimulationSamples(duration_s, sample_interval_s) - 1.0);
  return std::ceil(duration_s * CvodeStepsPerSimulatedSecond(relative_tolerance, absolute_tolerance));
}

/// Estimated work of one simulation [model evaluations]: its steps plus its samples (the
/// tolerances as for SimulationSteps; unused with RK4).
inline double SimulationWork(double duration_s, double sample_interval_s, bool rk4, double rk4_step_s, double relative_tolerance,
                             double absolute_tolerance) {
  return SimulationSteps(duration_s, sample_interval_s, rk4, rk4_step_s, relative_tolerance, absolute_tolerance) +
         SimulationSamples(duration_s, sample_interval_s);
}

}  // namespace clutchopt
