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
  int iterations = -1;                      ///< summed solver iterations; −1: not reported (NLopt)
  int function_evaluations = 0;             ///< model evaluations without derivatives
  int gradient_evaluations = 0;             ///< model evaluations with exact (Jet) derivatives
  int model_evaluations = 0;                ///< function + gradient evaluations
  int requests_outside_bounds = 0;          ///< points a solver asked for outside the bounds (clamped)
  double wall_time_s = 0.0;
  int best_start = 0;
  std::vector<StartResult> starts;
  std::vector<HistoryEntry> history;
};

}  // namespace clutchopt::optimize
