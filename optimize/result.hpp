// The one result form of every clutchopt optimisation run (any NLopt algorithm, Ipopt,
// any number of starts): optimum, objective, each constraint with value, margin and
// multiplier, the active set, counts, wall time, status in words and the history.
#pragma once

#include <string>
#include <vector>

#include "optimize/problem.hpp"

namespace clutchopt::optimize {

struct VariableResult {
  VariableInfo info;
  double start = 0.0;   ///< start of the best run [unit]
  double value = 0.0;   ///< optimum [unit]
  bool at_lower = false;
  bool at_upper = false;
  double bound_multiplier = 0.0;  ///< objective change per unit of relaxing the active bound [obj unit / unit]
};

struct ConstraintResult {
  ConstraintInfo info;
  double value = 0.0;       ///< g_i at the optimum [unit]
  double margin = 0.0;      ///< g − bound (at_least) or bound − g (at_most) [unit]; < 0 violated
  double multiplier = 0.0;  ///< objective change per unit of tightening the bound [obj unit / unit], ≥ 0 at a KKT point
  bool active = false;      ///< |margin| ≤ active tolerance × scale
  bool violated = false;    ///< margin < −feasibility tolerance × scale
};

/// One model evaluation of a run, in the order the solver asked for them.
struct HistoryEntry {
  int start = 0;              ///< which start (0 = the given start point)
  int evaluation = 0;         ///< running count of model evaluations over all starts
  double objective = 0.0;     ///< f [objective unit]
  double max_violation = 0.0; ///< largest scaled violation max(0, c_i), 0 = feasible
  double best_feasible = 0.0; ///< best feasible objective so far (NaN before the first feasible point)
};

struct StartResult {
  int start = 0;
  std::vector<double> start_point;
  double objective = 0.0;
  double max_violation = 0.0;
  bool feasible = false;
  std::string solver_status;
};

struct OptimizationResult {
  std::string algorithm;          ///< e.g. "ipopt", "slsqp"
  std::string algorithm_detail;   ///< solver's own name, e.g. NLopt's algorithm name
  std::vector<double> x;          ///< optimum [units of the variables]
  double objective = 0.0;         ///< f(x) [objective unit]
  ObjectiveInfo objective_info;
  std::vector<VariableResult> variables;
  std::vector<ConstraintResult> constraints;
  std::vector<std::string> active_set;      ///< names of active constraints and bounds
  std::vector<std::string> most_violated;   ///< when infeasible: worst first (at most 10)
  double max_violation = 0.0;               ///< largest scaled violation
  bool feasible = false;
  bool converged = false;                   ///< the solver met its convergence test
  std::string status;                       ///< "optimal", "infeasible: ...", "stopped: ..."
  std::string solver_status;                ///< the solver's own words for the best run
  std::string multiplier_source;            ///< "ipopt" or "kkt-least-squares"
  /// Summed solver iterations over the starts; −1 when any start's solver has no iteration
  /// count. Ipopt: its own iteration counter. NLopt SLSQP: the SQP major iterations, i.e. the
  /// points after the start at which SLSQP asked for derivatives (once per completed line
  /// search). Other NLopt algorithms report −1 (JSON null): NLopt exposes only evaluation
  /// counts, and for them evaluations do not map onto iterations (MMA and L-BFGS evaluate
  /// derivatives at every inner/line-search point too; COBYLA, BOBYQA and Nelder–Mead take
  /// one new point per step, so an "iteration" would just repeat the evaluation count; the
  /// global ones sample).
  int iterations = -1;
  int function_evaluations = 0;             ///< model evaluations without derivatives (plain double)
  int gradient_evaluations = 0;             ///< model evaluations with exact derivatives: one Jet evaluation gives f, ∇f, g and the Jacobian
  int model_evaluations = 0;                ///< function + gradient evaluations: each distinct call of Problem::Evaluate counts once
  double evaluation_time_s = 0.0;           ///< wall time spent inside Problem::Evaluate during the runs (rest of wall_time_s: solver + driver)
  int requests_outside_bounds = 0;          ///< points a solver asked for outside the bounds (clamped)
  double wall_time_s = 0.0;
  int best_start = 0;
  std::vector<StartResult> starts;
  std::vector<HistoryEntry> history;
};

}  // namespace clutchopt::optimize
