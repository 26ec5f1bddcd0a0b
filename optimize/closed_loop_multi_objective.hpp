// The co-design problem on the closed loop (Problem 3a, optimize/co_design.hpp) with two
// objectives, as a MultiObjectiveProblem (optimize/multi_objective.hpp):
//   peak_motor_power_W  P̂ = max_s max_k p_s(t_k) over every power sample t_k ≥ t0 of every
//                       scenario s (minimise); its pieces are the sampled powers p_s(t_k)
//   t90_s               max_s t90_s: the time after t0 at which Fn_s first reaches
//                       response_fraction · r_s, linearly interpolated (minimise); ONE piece,
//                       a value only: t90 jumps where the crossing moves from one sample to
//                       the next and is undefined for a design that misses the target, so it
//                       has no useful gradient. A design that never reaches the fraction gets
//                       t90 = duration − t0 (the whole window) and fails the settling
//                       constraint below, so it is never on a front.
// Variables: the co-design's design variables (no auxiliary P̂). Constraints: the co-design's
// overshoot and settling rows and its mechanism constraints, i.e. every constraint of
// Problem 3a except the power epigraph (now an objective) and the response time (t90 is
// now an objective).
// Gradients: none (Evaluate refuses derivative requests); NSGA-II needs values only.
// The epsilon-constraint method instead solves Problem 3a itself at each ε:
//   minimise P̂  s.t.  t90 ≤ ε  (response_time_max = ε), the other constraints as above,
// with exact CVODES-sensitivity gradients (SolveClosedLoopEpsilon); the ε grid spans a range
// given by the user, [least, greatest] (t90 cannot be minimised with gradients, so there
// is no anchor at the fast end).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "optimize/co_design.hpp"
#include "optimize/epsilon_constraint.hpp"
#include "optimize/multi_objective.hpp"
#include "optimize/solver.hpp"

namespace clutchopt::optimize {

/// The closed-loop objective quantities: "peak_motor_power_W", "t90_s".
std::vector<std::string> ClosedLoopObjectiveQuantities();

class ClosedLoopMultiObjectiveProblem : public DescribedMultiObjectiveProblem {
 public:
  /// `objectives`: both closed-loop quantities, each once, in the order wanted (both are
  /// minimised). Throws std::invalid_argument naming the bad field.
  ClosedLoopMultiObjectiveProblem(const ForceAidedSystem<double>& base, CoDesignSpec spec,
                                  std::vector<std::string> objectives);
  /// Values only: returns false when a jacobian is asked for.
  bool Evaluate(std::span<const double> x, std::span<double> pieces, std::span<double> constraints,
                std::span<double> pieces_jacobian, std::span<double> constraints_jacobian) const override;
  /// The start design (the base system, or each variable's `initial`), clamped to the bounds.
  std::vector<double> StartDesign() const;
  /// Index of the t90 objective and of the peak power objective.
  std::size_t T90Objective() const { return t90_objective_; }
  std::size_t PowerObjective() const { return 1 - t90_objective_; }
  const CoDesignProblem& co_design() const { return *co_design_; }
  const ForceAidedSystem<double>& base() const { return base_; }
  const CoDesignSpec& spec() const { return spec_; }

 private:
  ForceAidedSystem<double> base_;
  CoDesignSpec spec_;
  std::unique_ptr<CoDesignProblem> co_design_;
  std::size_t t90_objective_ = 1;
  std::vector<std::size_t> power_rows_;  ///< co-design rows of the power epigraph
  std::vector<std::size_t> kept_rows_;   ///< co-design rows that are constraints here
};

/// One epsilon-constraint point: Problem 3a with response_time_max = t90_max [s], solved
/// from `start` (design variables) with `options` (a gradient algorithm; options.start is
/// ignored), assessed on the multi-objective problem. solved = the solver met every
/// constraint of Problem 3a (t90 ≤ t90_max included). Never throws for a model failure.
EpsilonPoint SolveClosedLoopEpsilon(const ClosedLoopMultiObjectiveProblem& problem, double t90_max,
                                    const std::vector<double>& start, const SolverOptions& options);

}  // namespace clutchopt::optimize
