// Bi-objective test problems with fronts known in closed form, for the Pareto tests.
//
// Two convex quadratics on (x, y) ∈ [−1, 2]²:
//   f1 = x² + y²,   f2 = (x − 1)² + y²,   optionally s.t. y ≥ c  (c > 0).
// Both grow with |y|, so every Pareto-optimal design has y = max(0, c) and x ∈ [0, 1]:
//   f1 = x² + c²,  f2 = (1 − x)² + c²,  i.e.  f2 = (1 − √(f1 − c²))² + c²,  f1 ∈ [c², 1 + c²].
// Without the constraint (c = 0) that front (y = 0) is infeasible for every c > 0.
// Hypervolume against (R, R), R ≥ 1 + c² (∫ (1 − √u)² du over [0, 1] = 1/6):
//   HV = (R − c²) − 1/6 + (R − 1 − c²)(R − c²).
// To exercise every path of the methods, f1 is given as the peak of two pieces
// {x² + y², x² + y² − 1/2} (the second never the larger: an epigraph for the gradient method)
// and f2 as "maximise −f2" (a maximised objective; its minimisation form is f2 again).
#pragma once

#include <cmath>
#include <span>
#include <vector>

#include "optimize/multi_objective.hpp"

namespace clutchopt::testing {

class TwoQuadratics : public optimize::MultiObjectiveProblem {
 public:
  /// c ≤ 0: no constraint.
  explicit TwoQuadratics(double c = 0.0) : c_(c) {
    using namespace optimize;
    variables_ = {{"x", "m", -1.0, 2.0, 1.0, 1.7}, {"y", "m", -1.0, 2.0, 1.0, 1.2}};
    if (c > 0.0) constraints_ = {{"y_min", "y_min", "m", ConstraintSense::at_least, c, 1.0}};
    objectives_ = {{"f1", "m^2", ObjectiveSense::minimize, 1.0}, {"minus_f2", "m^2", ObjectiveSense::maximize, 1.0}};
  }
  const std::vector<optimize::VariableInfo>& Variables() const override { return variables_; }
  const std::vector<optimize::ConstraintInfo>& Constraints() const override { return constraints_; }
  const std::vector<optimize::ObjectiveInfo>& Objectives() const override { return objectives_; }
  const std::vector<std::size_t>& PieceCounts() const override { return counts_; }
  bool Evaluate(std::span<const double> v, std::span<double> pieces, std::span<double> g, std::span<double> pj,
                std::span<double> gj) const override {
    const double x = v[0], y = v[1];
    pieces[0] = x * x + y * y;
    pieces[1] = x * x + y * y - 0.5;
    pieces[2] = -((x - 1.0) * (x - 1.0) + y * y);
    if (!g.empty()) g[0] = y;
    if (!pj.empty()) {
      pj[0] = 2 * x, pj[1] = 2 * y;
      pj[2] = 2 * x, pj[3] = 2 * y;
      pj[4] = -2 * (x - 1.0), pj[5] = -2 * y;
    }
    if (!gj.empty()) gj[0] = 0.0, gj[1] = 1.0;
    return true;
  }
  double c() const { return c_ > 0.0 ? c_ : 0.0; }
  /// The closed-form hypervolume above against (R, R).
  double Hypervolume(double reference) const {
    const double c2 = c() * c();
    return (reference - c2) - 1.0 / 6.0 + (reference - 1.0 - c2) * (reference - c2);
  }

 private:
  double c_;
  std::vector<optimize::VariableInfo> variables_;
  std::vector<optimize::ConstraintInfo> constraints_;
  std::vector<optimize::ObjectiveInfo> objectives_;
  std::vector<std::size_t> counts_{2, 1};
};

}  // namespace clutchopt::testing
