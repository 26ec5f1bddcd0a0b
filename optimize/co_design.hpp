// Problem 3a: co-design of the mechanism and the controller on the closed loop.
//   minimise    P̂                                                     [W]
//   over        x = (actuator parameters, controller gains), P̂ (auxiliary, the epigraph
//               variable of the peak power: min max_k p(t_k) = min P̂ s.t. P̂ ≥ p(t_k))
//   subject to  P̂ − p_s(t_k) ≥ 0                    every sample t_k ≥ t0 of every scenario s
//               Fn_s(t_k) ≥ 0.9 r_s                     every sample t_k ≥ t0 + t90_max
//                  (response time: Fn has reached 90 % of the step by t90_max and stays
//                  there; this implies t90_s ≤ t90_max and, unlike t90 itself, stays
//                  defined and smooth when a design misses the target)
//               Fn_s(t_k) ≤ (1 + overshoot_max) r_s     every sample t_k ≥ t0
//               Fn_s(t_k) ≥ (1 − settle_band) r_s       every sample t_k ≥ t0 + settle_by
//               the quasi-static mechanism constraints of Problem 1
//               (optimize/quasi_static_design.hpp: fail-safe margin over the travel, spring
//               force, packaging), imposed for every diaphragm of the scenario set.
// A scenario s is a step of the target normal force from 0 (clutch open, at rest) to r_s
// at t0 on one diaphragm (as in Problem 2, optimize/pid_tuning.hpp). The motor power p is
//   electrical  p = V i          [W]  (what the supply delivers; Fig. 22 of the paper), or
//   mechanical  p = Km i ωm      [W]  (the motor's shaft output; what a rating states).
// t90 (reported) is the time after t0 at which Fn first reaches 90 % of r_s, linearly
// interpolated between samples. Every function of time is imposed at samples: the power
// at every sample_interval (0.1 ms; a peak between two samples is not seen), the Fn
// constraints every response_sample_interval (1 ms); the response deadline t0 + t90_max
// is rounded down to a response sample (stricter by less than one sample).
// The simulation is CVODE, with gradients from CVODES forward sensitivities with respect to
// every design variable (the default; simulate/sensitivity.hpp), or fixed-step RK4 with
// ceres::Jet through the whole run (for validation; simulate/closed_loop_integration.hpp);
// the mechanism constraints get theirs from QuasiStaticDesignProblem.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include <ceres/jet_fwd.h>

#include "model/diaphragm.hpp"
#include "optimize/pid_tuning.hpp"
#include "optimize/problem.hpp"
#include "optimize/quasi_static_design.hpp"
#include "optimize/system_parameters.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/closed_loop_integration.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt::optimize {

enum class MotorPowerMeasure {
  electrical,  ///< V i [W]
  mechanical,  ///< Km i ωm [W]
};

struct CoDesignSpec {
  /// Actuator parameters ("spring.preload", "limits.current_limit", ...) or controller
  /// gains ("controller.position_gain", ...); at most kMaxDesignVariables.
  std::vector<DesignVariableSpec> variables;
  std::vector<PidScenario> scenarios;                       ///< diaphragm × target Fn [N]
  /// The diaphragm values the user set, kept over each scenario's named diaphragm
  /// (model/diaphragm.hpp, docs/reliability.md); empty: the named diaphragms as they are.
  UserDiaphragmValues user_diaphragm;
  std::vector<QuasiStaticConstraintSpec> mechanism_constraints;  ///< Problem 1 constraints
  MotorPowerMeasure power = MotorPowerMeasure::mechanical;
  double response_time_max = 0.45;  ///< bound on t90 of every scenario [s], > 0
  double response_fraction = 0.9;   ///< t90: the fraction of the step [1], (0, 1)
  double overshoot_max = 0.02;      ///< [1]
  double settle_band = 0.02;        ///< [1], ≥ overshoot_max
  double settle_by = 0.6;           ///< settling time bound after t0 [s]
  double step_time = 0.01;          ///< t0 [s]
  double duration = 0.8;            ///< end of each simulation [s]
  double rk4_step = 1e-4;           ///< fixed RK4 step [s] (integrator rk4)
  /// cvodes (default: CVODE values, CVODES sensitivity gradients) or rk4 (RK4-Jet).
  ClosedLoopIntegrator integrator = ClosedLoopIntegrator::cvodes;
  GradientCorrector corrector = GradientCorrector::augmented;  ///< cvodes: the gradients' corrector
  double relative_tolerance = 1e-7;   ///< cvodes: reltol [1]
  double absolute_tolerance = 1e-10;  ///< cvodes: abstol of every state [state unit]
  /// Samples of the trajectory and of the power epigraph [s]: fine, because the peak of
  /// the paper's design comes in the voltage-limited run-up of the rotor, ~1.6 ms after
  /// the step.
  double sample_interval = 1e-4;
  /// Samples of the Fn constraints (overshoot, response, settling) [s], a whole multiple
  /// of sample_interval (Fn changes on a scale of tens of ms).
  double response_sample_interval = 1e-3;
  int travel_points = 41;           ///< grid of the mechanism constraints over the travel
};

class CoDesignProblem : public DescribedProblem {
 public:
  static constexpr int kMaxDesignVariables = 9;  ///< + the auxiliary P̂ = the Jet size
  using Jet = ceres::Jet<double, kMaxDesignVariables + 1>;

  /// Throws std::invalid_argument naming the bad field.
  CoDesignProblem(const ForceAidedSystem<double>& base, CoDesignSpec spec);
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override;
  void CompleteStart(std::span<double> x) const override;

  /// The closed-loop part (objective, power, response-time, overshoot and settling
  /// constraints, in Constraints() order) for T = double or Jet.
  template <class T>
  bool ComputeDynamic(std::span<const T> x, T& objective, std::span<T> constraints) const;

  /// Per scenario at x: the figures of its step response.
  struct ScenarioFigures {
    std::string name;
    double t90_s = 0.0;             ///< NaN when not reached
    double peak_power_W = 0.0;      ///< max over the samples of the chosen power measure
    double peak_electrical_power_W = 0.0, peak_current_A = 0.0;
    double overshoot_1 = 0.0, settling_s = 0.0;
    double energy_J = 0.0;          ///< electrical energy over the run
  };
  std::vector<ScenarioFigures> Figures(std::span<const double> x) const;
  /// The sampled closed-loop response of scenario `index` at x.
  Trajectory<double> Simulate(std::span<const double> x, std::size_t index) const;
  /// The closed loop at x (auxiliary variable ignored), with the base diaphragm.
  ForceAidedSystem<double> SystemAt(std::span<const double> x) const;
  std::vector<double> StartDesign() const;
  const CoDesignSpec& spec() const { return spec_; }
  std::size_t NumDesignVariables() const { return references_.size(); }
  /// Quasi-static figures of the mechanism at x for `diaphragm` (upward | downward).
  DesignFigures MechanismFigures(std::span<const double> x, const std::string& diaphragm) const;
  /// The diaphragms whose mechanism constraints are imposed.
  const std::vector<std::string>& MechanismDiaphragms() const { return mechanism_diaphragms_; }

 private:
  /// Which constraints sample k at time t [s] carries, in this order.
  struct SampleRoles {
    bool power = false, overshoot = false, reached = false, settled = false;
    std::size_t Count() const { return std::size_t(power) + overshoot + reached + settled; }
  };
  SampleRoles RolesOf(std::size_t k, double t) const;
  double ResponseDeadline() const;  ///< [s], a response sample time
  template <class T>
  ForceAidedSystem<T> SystemFor(std::span<const T> x, const std::string& diaphragm) const;
  template <class T>
  T Power(const SampleOutputs<T>& o) const;
  std::vector<double> MechanismPart(std::span<const double> x) const;
  ClosedLoopIntegration Integration() const;
  std::vector<double> ParameterScales() const;  ///< |p_j| of the design variables

  ForceAidedSystem<double> base_;
  CoDesignSpec spec_;
  std::vector<SystemParameterRef> references_;   ///< per design variable
  std::vector<std::size_t> mechanism_columns_;   ///< design variables that are actuator parameters
  std::vector<std::string> mechanism_diaphragms_;
  std::vector<std::unique_ptr<QuasiStaticDesignProblem>> mechanism_;  ///< one per diaphragm
  std::size_t response_stride_ = 10;  ///< response_sample_interval / sample_interval
  std::size_t dynamic_constraints_ = 0;
};

}  // namespace clutchopt::optimize
