// The one form of a nonlinear program that every clutchopt solver driver accepts.
//   minimise (or maximise) f(x)   over x in [lower, upper]   (physical units, SI)
//   subject to g_i(x) >= bound_i  or  g_i(x) <= bound_i,  i = 1..m
// A Problem evaluates f and the g_i in physical units, with exact first derivatives when
// asked (JetEvaluate in optimize/jet_evaluation.hpp gets them from ceres::Jet). The
// drivers scale internally: z_j = x_j / scale_j, f / objective scale, and each constraint
// becomes c_i = (bound_i − g_i) / scale_i ≤ 0 (for ≥) or (g_i − bound_i) / scale_i ≤ 0.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace clutchopt::optimize {

/// One design variable x_j [unit] in [lower, upper]; the solvers see x_j / scale.
struct VariableInfo {
  std::string name;       ///< e.g. "spring.preload" (a model parameter) or "peak_bound"
  std::string unit;       ///< SI unit, e.g. "N"
  double lower = 0.0;     ///< [unit], finite
  double upper = 1.0;     ///< [unit], finite, > lower
  double scale = 1.0;     ///< typical magnitude [unit], > 0
  double initial = 0.0;   ///< start [unit] for the first start
  bool auxiliary = false; ///< an epigraph variable of the formulation, not a design quantity
};

/// A design variable as a study declares it: a parameter by its full name, bounds, scale
/// and an optional start (the problems turn it into a VariableInfo).
struct DesignVariableSpec {
  std::string parameter;  ///< full parameter name, e.g. "lever.slider_arm", "controller.position_gain"
  double lower = 0.0;     ///< [SI unit of the parameter]
  double upper = 0.0;
  double scale = 0.0;     ///< 0: max(|lower|, |upper|)
  double initial = 0.0;   ///< used when has_initial; otherwise the base parameter value
  bool has_initial = false;
};

enum class ConstraintSense { at_least, at_most };

/// One inequality g_i(x) ≥ bound (at_least) or g_i(x) ≤ bound (at_most).
struct ConstraintInfo {
  std::string name;      ///< e.g. "fail_safe_margin_N >= 50 at lp = 3.2 mm"
  std::string group;     ///< the study-file constraint it belongs to, e.g. "fail_safe"
  std::string unit;      ///< unit of g_i
  ConstraintSense sense = ConstraintSense::at_least;
  double bound = 0.0;    ///< [unit]
  double scale = 1.0;    ///< [unit], > 0: a violation of `scale` counts as 1
};

enum class ObjectiveSense { minimize, maximize };

struct ObjectiveInfo {
  std::string name;   ///< e.g. "peak |motor_torque_engaging_Nm| over the travel"
  std::string unit;
  ObjectiveSense sense = ObjectiveSense::minimize;
  double scale = 1.0; ///< typical magnitude [unit], > 0
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual const std::vector<VariableInfo>& Variables() const = 0;
  virtual const std::vector<ConstraintInfo>& Constraints() const = 0;
  virtual const ObjectiveInfo& Objective() const = 0;

  /// f(x) and g(x) in physical units. When `objective_gradient` is not empty (size n) it
  /// receives df/dx; when `jacobian` is not empty (size m·n, row-major) dg_i/dx_j.
  /// Returns false when the model cannot be evaluated at x (the drivers then report it).
  virtual bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                        std::span<double> objective_gradient, std::span<double> jacobian) const = 0;

  /// Called on every start point before a run: fills auxiliary variables consistently
  /// (e.g. an epigraph bound from the design part). Default: nothing.
  virtual void CompleteStart(std::span<double> /*x*/) const {}

  std::size_t NumVariables() const { return Variables().size(); }
  std::size_t NumConstraints() const { return Constraints().size(); }
};

/// A Problem whose variables, constraints and objective are fixed when it is built: the
/// derived constructor fills variables_, constraints_ and objective_, which the accessors return.
class DescribedProblem : public Problem {
 public:
  const std::vector<VariableInfo>& Variables() const override { return variables_; }
  const std::vector<ConstraintInfo>& Constraints() const override { return constraints_; }
  const ObjectiveInfo& Objective() const override { return objective_; }

 protected:
  std::vector<VariableInfo> variables_;
  std::vector<ConstraintInfo> constraints_;
  ObjectiveInfo objective_;
};

/// Solver form of constraint i: c = (bound − g)/scale (at_least) or (g − bound)/scale; ≤ 0 is met.
inline double ScaledViolationForm(const ConstraintInfo& info, double value) {
  return info.sense == ConstraintSense::at_least ? (info.bound - value) / info.scale
                                                 : (value - info.bound) / info.scale;
}

/// d c / d g of ScaledViolationForm.
inline double ScaledViolationSlope(const ConstraintInfo& info) {
  return info.sense == ConstraintSense::at_least ? -1.0 / info.scale : 1.0 / info.scale;
}

}  // namespace clutchopt::optimize
