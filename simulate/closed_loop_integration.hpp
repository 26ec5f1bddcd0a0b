// Which integrator simulates the closed loop for an optimisation problem, for the scalar
// the problem evaluates with: one choice for the value (T = double) and the gradient
// (T = ceres::Jet) so that both come from the same trajectory.
//   cvodes  values: CVODE (simulate/adaptive.hpp); gradients: forward sensitivities
//           (simulate/sensitivity.hpp) — the default: a gradient costs a few simulations.
//           The sensitivities' corrector (GradientCorrector): augmented (the default: the
//           state and sensitivities as one ODE in CVODE) or CVODES' staggered corrector.
//   rk4     values and gradients: fixed-step RK4 with the Jets through every step
//           (simulate/fixed_step.hpp) — kept for validation; exact derivatives of the
//           discrete RK4 map, at the cost of a Jet pass per stage and step.
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/scenario.hpp"
#include "simulate/sensitivity.hpp"

namespace clutchopt {

enum class ClosedLoopIntegrator { cvodes, rk4 };

inline const char* ClosedLoopIntegratorName(ClosedLoopIntegrator integrator) {
  return integrator == ClosedLoopIntegrator::cvodes ? "cvodes" : "rk4";
}

/// How the cvodes integrator's gradients are corrected in each BDF step
/// (docs/dynamics-performance.md has the measured cost and error of both: bench_simulate's
/// BM_GradientErrorOverGainPoints, the ITAE and sampled-Fn gradients w.r.t. 7 gains at 30
/// gain points).
///   augmented  z = (x, s_1 .. s_m) as one ODE in CVODE (SensitivitySettings::augmented):
///              0.41-0.55 × the staggered corrector's time at the same tolerance, its
///              errors 1.4-2.6 × larger (medians over the points);
///   staggered  CVODES' sensitivity module, CV_STAGGERED.
enum class GradientCorrector { augmented, staggered };

struct ClosedLoopIntegration {
  ClosedLoopIntegrator integrator = ClosedLoopIntegrator::cvodes;
  double rk4_step_s = 1e-4;           ///< rk4: fixed step [s], > 0
  double relative_tolerance = 1e-7;   ///< cvodes: CVODE reltol [1] (sensitivities alike)
  double absolute_tolerance = 1e-10;  ///< cvodes: abstol of every state [state unit]
  /// cvodes with a Jet: what the caller reads from the Jets (the rest is NaN and not
  /// computed: no energy states in CVODES, no force balance at the samples).
  SensitivityOutputs jet_outputs;
  /// cvodes with a Jet: the sensitivities' corrector.
  GradientCorrector corrector = GradientCorrector::augmented;
};

/// A Problem's integration from its spec's fields of the same names (integrator, rk4_step,
/// relative_tolerance, absolute_tolerance, corrector) and what its Jets are read for.
template <class Spec>
ClosedLoopIntegration IntegrationOf(const Spec& spec, SensitivityOutputs jet_outputs) {
  return {spec.integrator,         spec.rk4_step, spec.relative_tolerance,
          spec.absolute_tolerance, jet_outputs,   spec.corrector};
}

/// The closed-loop trajectory for T = double or a Jet. With cvodes and a Jet, the first
/// `directions` derivative directions are integrated as sensitivities, the tolerances of
/// direction j applied to |parameter_scales[j]| s_j (empty: 1).
template <class T>
Trajectory<T> SimulateClosedLoop(const ForceAidedSystem<T>& system, const Scenario& scenario,
                                 const ClosedLoopIntegration& integration, std::size_t directions,
                                 const std::vector<double>& parameter_scales = {},
                                 const typename ForceAidedSystem<T>::StateVector* initial_state = nullptr) {
  if (integration.integrator == ClosedLoopIntegrator::rk4)
    return SimulateFixedStep(system, scenario, integration.rk4_step_s, initial_state);
  SensitivityOptions options;
  options.adaptive.relative_tolerance = integration.relative_tolerance;
  options.adaptive.absolute_tolerance = integration.absolute_tolerance;
  if constexpr (std::is_same_v<T, double>) {
    return SimulateAdaptive(system, scenario, options.adaptive, initial_state);
  } else {
    options.settings.parameter_scales = parameter_scales;
    options.outputs = integration.jet_outputs;
    options.settings.augmented = integration.corrector == GradientCorrector::augmented;
    return SimulateSensitivities(system, scenario, directions, options, initial_state);
  }
}

}  // namespace clutchopt
