// Problem 3b: calibration. Which actuator parameters (e.g. the back-EMF constant Kb and
// the supply voltage, neither of which Table 3 pins down) reproduce the paper's published
// response times? As an optimize::Problem:
//   minimise Σ_s ((t90_s(p) − t_s) / t_s)²                                      [1]
// t90_s: time from the set-point step until the motor angle first covers 90 % of a
// θm* step (36 rad ↔ 3000 N in the paper), linearly interpolated between samples so it is
// differentiable; simulated by CVODE with gradients from CVODES forward sensitivities
// (default; simulate/sensitivity.hpp) or by fixed-step RK4 with Jets through the run (for
// validation; simulate/closed_loop_integration.hpp). The Jet derivative of the interpolated
// crossing is dt/dp = −(dθ/dp)/(dθ/dt) of the interpolant at the crossing. Scenarios: diaphragm × with/without the aiding spring,
// each with its published response time t_s. The paper's "response time" is read as t90
// of the motor angle (a clutchopt choice; the paper does not define it).
// Design variables: any actuator parameter by its full name ("motor.back_emf_constant").
#pragma once

#include <span>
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

struct CalibrationScenario {
  std::string diaphragm = "upward";   ///< upward | downward
  bool with_spring = true;            ///< false: Fp = Ks = 0
  double response_time = 0.16;        ///< published t90 [s], > 0
};

struct CalibrationSpec {
  std::vector<DesignVariableSpec> variables;  ///< actuator parameters: "motor.back_emf_constant", ...
  std::vector<CalibrationScenario> scenarios;
  /// The diaphragm values the user set, kept over each scenario's named diaphragm
  /// (model/diaphragm.hpp, docs/reliability.md); empty: the named diaphragms as they are.
  UserDiaphragmValues user_diaphragm;
  double motor_angle_step = 36.0;  ///< θm* [rad]
  double step_time = 0.01;         ///< [s]
  double duration = 0.6;           ///< [s]; t90 must occur before it
  double rk4_step = 1e-4;          ///< [s] (integrator rk4)
  /// cvodes (default: CVODE values, CVODES sensitivity gradients) or rk4 (RK4-Jet).
  ClosedLoopIntegrator integrator = ClosedLoopIntegrator::cvodes;
  GradientCorrector corrector = GradientCorrector::augmented;  ///< cvodes: the gradients' corrector
  double relative_tolerance = 1e-7;   ///< cvodes: reltol [1]
  double absolute_tolerance = 1e-10;  ///< cvodes: abstol of every state [state unit]
  double sample_interval = 1e-3;   ///< [s]
  double response_fraction = 0.9;  ///< the "response time" is t at this fraction of the step
};

class CalibrationProblem : public DescribedProblem {
 public:
  using Jet = ceres::Jet<double, 8>;
  CalibrationProblem(const ForceAidedSystem<double>& base, CalibrationSpec spec);
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override;
  template <class T>
  bool Compute(std::span<const T> x, T& objective, std::span<T> constraints) const;
  /// Simulated response time of each scenario at x [s] (NaN when not reached).
  std::vector<double> ResponseTimes(std::span<const double> x) const;
  std::vector<double> StartDesign() const;
  const CalibrationSpec& spec() const { return spec_; }
  std::string ScenarioName(std::size_t index) const;

 private:
  template <class T>
  ForceAidedSystem<T> SystemFor(std::span<const T> x, std::size_t scenario) const;
  ClosedLoopIntegration Integration() const;
  std::vector<double> ParameterScales() const;  ///< |p_j| of the variables
  ForceAidedSystem<double> base_;
  CalibrationSpec spec_;
  std::vector<SystemParameterRef> references_;  ///< per variable: an actuator parameter
};

}  // namespace clutchopt::optimize
