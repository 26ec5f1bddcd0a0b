// Problem 2: gains of the cascaded PID/PI controller (model/controller.hpp, eqs. (28)-(31))
// on the closed-loop response, as an optimize::Problem.
//   minimise  Σ_s ITAE_s / |r_s|                                                 [s²]
// over a scenario set s, simulated by CVODE with gradients from CVODES forward
// sensitivities (the default, simulate/sensitivity.hpp), or by the fixed-step RK4 of
// simulate/fixed_step.hpp with ceres::Jet through the whole run (for validation); see
// simulate/closed_loop_integration.hpp.
// Two kinds of scenario, each on one diaphragm:
//   step         target Fn 0 → r_s at t0 from rest with the clutch open;
//                ITAE_s = ∫_{t0}^{t1} (t − t0) |r_s − Fn(t)| dt  [N·s²]
//   disturbance  hold the piston travel r_s = lp* (1.6 mm, the kiss point, as in the
//                paper's Figs. 19-20), starting in equilibrium there
//                (ForceAidedSystem::EquilibriumState); a force Fd (15 N) pushes
//                the piston at td; ITAE_s = ∫_{td}^{t1} (t − td) |lp* − lp(t)| dt  [m·s²]
//                (the loop's stiffness against the push; Fn is 0 at the kiss point, so
//                the travel is the measured quantity).
// Constraints, imposed at every sample (discretised in time, like the travel in Problem 1):
//   overshoot:   Fn(t_k) − r ≤ overshoot_max · r                    for all t_k ≥ t0
//   settling:    Fn(t_k) ≥ (1 − settle_band) r                      for all t_k ≥ t0 + settle_by
//                (with the overshoot constraint and settle_band ≥ overshoot_max this is
//                |Fn − r| ≤ settle_band · r; it also rules out a limit cycle inside the
//                window); only one-sided smooth constraints, no max or |·| enters them.
// Design variables: any field of ControllerParams by "controller.<field>".
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <ceres/jet_fwd.h>

#include "model/diaphragm.hpp"
#include "optimize/problem.hpp"
#include "optimize/system_parameters.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/closed_loop_integration.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt::optimize {

struct PidScenario {
  std::string diaphragm = "upward";  ///< upward | downward
  double target_normal_force = 3000.0;  ///< step: r [N], > 0
  bool disturbance = false;             ///< true: the disturbance kind (Problem 2 only)
  double hold_piston_travel = 1.6e-3;   ///< disturbance: lp* [m], > 0
  double disturbance_force = 15.0;      ///< disturbance: Fd at the piston [N]
  double disturbance_time = 0.2;        ///< disturbance: td [s], in (0, duration)
};

/// The step of Problems 2 and 3a: target Fn 0 → r [N] at step_time [s], from rest with
/// the clutch open, until duration [s], sampled every sample_interval [s].
Scenario NormalForceStepScenario(double step_time, double duration, double sample_interval, double target);
/// The disturbance kind: hold lp* from rest there, Fd at td, until duration [s].
Scenario DisturbanceScenario(const ForceAidedSystem<double>& system, const PidScenario& scenario, double duration,
                             double sample_interval);
/// "upward 3000 N" or "downward 15 N push at 1.6 mm".
std::string ScenarioLabel(const PidScenario& scenario);

/// The step-response settings PidTuningSpec and CoDesignSpec share; throws
/// std::invalid_argument naming the field unless settle_band >= overshoot_max >= 0,
/// 0 <= step_time < duration [s], rk4_step > 0 [s], sample_interval > 0 [s],
/// 0 < relative_tolerance <= 1e-3 [1] and absolute_tolerance > 0.
template <class StepResponseSpec>
void CheckStepResponseSettings(const StepResponseSpec& spec) {
  if (!(spec.overshoot_max >= 0.0) || !(spec.settle_band >= spec.overshoot_max))
    throw std::invalid_argument("settle_band: must be at least overshoot_max (the band's upper side is the overshoot constraint)");
  if (!(spec.step_time >= 0.0 && spec.duration > spec.step_time && spec.rk4_step > 0.0 && spec.sample_interval > 0.0))
    throw std::invalid_argument("times: need 0 <= step_time < duration, rk4_step > 0, sample_interval > 0");
  if (!(spec.relative_tolerance > 0.0 && spec.relative_tolerance <= 1e-3 && spec.absolute_tolerance > 0.0))
    throw std::invalid_argument("tolerances: need 0 < relative_tolerance <= 1e-3 and absolute_tolerance > 0");
}

struct PidTuningSpec {
  std::vector<DesignVariableSpec> variables;  ///< controller gains: "controller.position_gain", ...
  std::vector<PidScenario> scenarios;
  /// The diaphragm values the user set, kept over each scenario's named diaphragm
  /// (model/diaphragm.hpp, docs/reliability.md); empty: the named diaphragms as they are.
  UserDiaphragmValues user_diaphragm;
  double step_time = 0.01;        ///< t0 [s]
  double duration = 0.8;          ///< t1 [s]
  double rk4_step = 1e-4;         ///< fixed RK4 step [s] (integrator rk4)
  /// cvodes (default: CVODE values, CVODES sensitivity gradients) or rk4 (RK4-Jet).
  ClosedLoopIntegrator integrator = ClosedLoopIntegrator::cvodes;
  GradientCorrector corrector = GradientCorrector::augmented;  ///< cvodes: the gradients' corrector
  double relative_tolerance = 1e-7;   ///< cvodes: reltol [1]
  double absolute_tolerance = 1e-10;  ///< cvodes: abstol of every state [state unit]
  double sample_interval = 5e-3;  ///< samples for ITAE and the constraints [s]
  double overshoot_max = 0.02;    ///< [1]
  double settle_band = 0.02;      ///< [1]
  double settle_by = 0.6;         ///< settling time bound after t0 [s]
};

class PidTuningProblem : public DescribedProblem {
 public:
  using Jet = ceres::Jet<double, 8>;
  /// Throws std::invalid_argument naming the bad field.
  PidTuningProblem(const ForceAidedSystem<double>& base, PidTuningSpec spec);
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override;
  template <class T>
  bool Compute(std::span<const T> x, T& objective, std::span<T> constraints) const;

  /// Per scenario at x: ITAE/r [s²]; steps: overshoot [1], t90 [s] (NaN if not reached),
  /// settling [s]; disturbances: the largest travel deviation after td [m] (NaN for steps).
  struct ScenarioFigures {
    std::string name;
    double itae_normalised_s2 = 0.0, overshoot_1 = 0.0, t90_s = 0.0, settling_s = 0.0;
    double max_deviation_m = 0.0;
  };
  std::vector<ScenarioFigures> Figures(std::span<const double> x) const;
  /// The simulation scenario of scenarios()[index].
  Scenario ScenarioOf(std::size_t index) const;
  /// The sampled closed-loop response of scenario `index` at gains x.
  Trajectory<double> Simulate(std::span<const double> x, std::size_t index) const;
  const PidTuningSpec& spec() const { return spec_; }
  std::vector<double> StartDesign() const;

 private:
  /// Throws std::invalid_argument when the hold point of a disturbance scenario is no
  /// equilibrium of the closed loop (outside the current or voltage limits).
  void CheckHoldable(const PidScenario& scenario) const;
  ClosedLoopIntegration Integration() const;
  std::vector<double> ParameterScales() const;  ///< |p_j| for the sensitivity tolerances
  ForceAidedSystem<double> base_;
  PidTuningSpec spec_;
  std::vector<SystemParameterRef> references_;  ///< per variable: a controller gain
};

}  // namespace clutchopt::optimize
