// Local sensitivities of the case outputs (analysis/case_outputs.hpp) at a design: the
// derivative dy/dp and the normalised sensitivity (elasticity)
//   e = d ln y / d ln p = (p / y) dy/dp
// of every output y with respect to one parameter p (a model parameter or the piston-force
// scale, uq/parameter_target.hpp).
// - Quasi-static outputs and over-travel figures: exact derivatives by forward-mode automatic
//   differentiation, the model evaluated with ceres::Jet<double, 1> seeded on p. The
//   over-travel figures are Problem 1's (optimize::EvaluateDesignFigures: 401 equally spaced
//   points over [0, lp*], Fn(lp*) = target) recomputed here in the scalar T, because that
//   function is double-only; the least fail-safe margin is its exact one (the minimiser found
//   in double by optimize::MinimumFailSafeMargin, the margin re-evaluated there in T), other
//   minima and maxima over the grid take the derivative at the grid point where they are
//   attained (the envelope of the grid values), the energy's
//   positive part max(x, 0) its one-sided derivative. OverTravelFigures<double> equals
//   EvaluateDesignFigures (tested).
// - Closed-loop metrics: the simulation is double-only here, so central differences
//   (y(p (1 + h)) − y(p (1 − h))) / (2 h p) with h = kClosedLoopRelativeStep.
#pragma once

#include <string>
#include <vector>

#include "analysis/case_outputs.hpp"
#include "model/actuator_params.hpp"
#include "model/controller.hpp"
#include "uq/parameter_target.hpp"

namespace clutchopt {

/// h of the closed-loop central differences [1].
inline constexpr double kClosedLoopRelativeStep = 1e-3;

/// Problem 1's over-travel figures in the scalar T, in the order of OverTravelFigureNames().
template <class T>
std::vector<T> OverTravelFigures(const ActuatorParams<T>& p, double target_normal_force_N);

struct LocalSensitivity {
  double parameter_value = 0.0;      ///< p at the design [SI]
  std::vector<double> values;        ///< y per output
  std::vector<double> derivatives;   ///< dy/dp [unit of y / SI unit of p]
  std::vector<double> elasticities;  ///< (p / y) dy/dp [1]; NaN where y = 0
};

/// The sensitivities of every output of `evaluator` to `target` at `design`. Throws as
/// CaseOutputEvaluator::Evaluate does.
/// A controller target moves only the closed-loop metrics (the other derivatives are 0).
LocalSensitivity ComputeLocalSensitivity(const CaseOutputEvaluator& evaluator, const ActuatorParams<double>& design,
                                         const ControllerParams<double>& controller, const ParameterTarget& target);

}  // namespace clutchopt
