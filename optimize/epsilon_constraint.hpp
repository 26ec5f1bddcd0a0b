// The epsilon-constraint method for a MultiObjectiveProblem (optimize/multi_objective.hpp):
// every front point is one single-objective solve
//   minimise (or maximise) f_1(x)
//   subject to  f_j(x) ≤ ε_j  (f_j minimised)   or   f_j(x) ≥ ε_j  (f_j maximised),  j = 2..k,
//               the problem's own constraints and bounds,
// with a gradient solver (SLSQP or Ipopt, optimize/solver.hpp) on exact derivatives. A
// bound on f_j is the smooth constraints p_j,r ≤ ε_j on each of its pieces; a primary
// objective of several pieces becomes an epigraph variable t, min t s.t. t ≥ p_1,r
// (max t s.t. t ≤ p_1,r).
//
// The plan (EpsilonConstraintPlan) asks for its solves in rounds:
//   round 0 (anchors): f_i alone for every i, from the given start (the single-objective
//     optima; they set the range of each ε_j: from the loosest value of f_j over the anchors
//     to the tightest, its own optimum);
//   then the grid of ε (`points` values per bounded objective, both ends included; for three
//   objectives the grid is walked in snake order) as two chains that meet in the middle: one
//   from the loose end, warm-started from the anchor of f_1, one from the tight end, from the
//   anchor of f_k; each solve starts from its chain's previous feasible optimum. A round holds
//   the next solve of each chain, so two solves run side by side.
// A solve depends only on its task (objective, ε, start): the study engine can evaluate it
// anywhere (studies/engine/case_section.hpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "optimize/multi_objective.hpp"
#include "optimize/problem.hpp"
#include "optimize/solver.hpp"

namespace clutchopt::optimize {

/// One single-objective solve of the method.
struct EpsilonTask {
  std::size_t primary = 0;       ///< the objective optimised
  /// Per objective: the bound ε_j [unit of objective j]; NaN = not bounded (always for primary).
  std::vector<double> epsilon;
  std::vector<double> start;     ///< design vector the solver starts from [units of the variables]
};

/// The single-objective problem of a task, as an optimize::Problem.
class EpsilonProblem : public DescribedProblem {
 public:
  /// Throws std::invalid_argument for a task that does not fit the problem.
  EpsilonProblem(const MultiObjectiveProblem& problem, const EpsilonTask& task);
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override;
  void CompleteStart(std::span<double> x) const override;
  /// The solver's start: task.start, plus the epigraph variable when there is one.
  std::vector<double> Start() const;
  bool HasEpigraph() const { return epigraph_; }

 private:
  const MultiObjectiveProblem& problem_;
  EpsilonTask task_;
  bool epigraph_ = false;
  std::vector<std::size_t> bounded_pieces_;  ///< piece index of each ε constraint row
};

/// The result of one solve.
struct EpsilonPoint {
  EvaluatedDesign design;        ///< the optimum, assessed on the multi-objective problem
  bool solved = false;           ///< the solver met every constraint of the task (ε bounds too)
  bool converged = false;        ///< the solver's own convergence test was met
  std::string status;            ///< the solver's status in words
  int model_evaluations = 0;     ///< calls of the model (with and without derivatives)
  double wall_time_s = 0.0;
};

/// The point of an ε-constraint solution `result` (its x begins with the variables of
/// `problem`): the design assessed on `problem` with `feasibility_tolerance`, solved when the
/// solver met every constraint and the design evaluated, the solver's convergence, status
/// and model evaluations (+ 1: the CompleteStart of the start); wall_time_s is the caller's.
EpsilonPoint EpsilonPointOf(const MultiObjectiveProblem& problem, const OptimizationResult& result,
                            double feasibility_tolerance);

/// Solves a task with options.algorithm (a gradient algorithm: "slsqp" or "ipopt");
/// options.start is ignored (the task's start is used). Never throws for a model failure:
/// the point is then reported not solved.
EpsilonPoint SolveEpsilonTask(const MultiObjectiveProblem& problem, const EpsilonTask& task, const SolverOptions& options);

struct EpsilonOptions {
  int points = 11;               ///< ε values per bounded objective, both ends included, ≥ 2
  std::vector<double> start;     ///< start of the anchors [units of the variables]
};

class EpsilonConstraintPlan {
 public:
  EpsilonConstraintPlan(const MultiObjectiveProblem& problem, EpsilonOptions options);
  /// The solves of the next round; empty when the plan is done.
  std::vector<EpsilonTask> Ask();
  /// Their results, in the order Ask returned them.
  void Tell(const std::vector<EpsilonPoint>& results);
  bool Done() const { return done_; }
  /// Every task asked and every result told, in order (anchors first).
  const std::vector<EpsilonTask>& Tasks() const { return tasks_; }
  const std::vector<EpsilonPoint>& Results() const { return results_; }
  /// Number of anchors (the first results).
  std::size_t AnchorCount() const { return problem_.NumObjectives(); }
  /// Most tasks the plan can ask: k anchors + points^(k−1) grid points.
  std::size_t MaxTasks() const;

 private:
  void BuildGrid();
  const MultiObjectiveProblem& problem_;
  EpsilonOptions options_;
  std::vector<EpsilonTask> tasks_;
  std::vector<EpsilonPoint> results_;
  std::vector<std::vector<double>> chain_epsilon_[2];  ///< per chain: its ε vectors in walking order
  std::vector<double> chain_start_[2];                 ///< per chain: the start of its next solve
  std::size_t round_ = 0;        ///< grid rounds asked so far
  bool anchors_asked_ = false, grid_built_ = false, done_ = false;
  std::size_t pending_ = 0;      ///< tasks of the last Ask not yet told
  std::vector<int> pending_chain_;
};

/// Indices into `points` of the feasible, non-dominated designs, ordered by the first objective.
std::vector<std::size_t> FrontOf(const MultiObjectiveProblem& problem, const std::vector<EvaluatedDesign>& points);

// --- polishing another method's front ------------------------------------------------
// A front found without gradients (NSGA-II) is a set of good designs, not of optima: a design
// next to a point can be better in every objective. Polishing solves, from each such point p,
//   minimise (or maximise) f_primary(x)  subject to  f_j(x) ≤ f_j(p) (≥ for a maximised f_j), j ≠ primary,
// with the problem's own constraints and bounds: the same EpsilonProblem and solver as the
// method's grid points, with ε at the point's own values and the point as start. The start is
// feasible, so a local solver ends at a design at least as good as p in every objective (up to
// the feasibility tolerance allowed on the ε bounds) and locally optimal there.

/// The polishing task of a front point (evaluated and feasible).
EpsilonTask PolishTask(const MultiObjectiveProblem& problem, const EvaluatedDesign& point, std::size_t primary = 0);

/// Whether a polished design replaces the point: evaluated, feasible at `feasibility_tolerance`
/// (the same test as every other point: EvaluateDesign), and, in minimisation form, no objective
/// worse than the point's by more than feasibility_tolerance × the objective's scale (the slack
/// a solve is allowed on its ε bounds).
bool PolishAccepted(const MultiObjectiveProblem& problem, const EvaluatedDesign& point, const EvaluatedDesign& polished,
                    double feasibility_tolerance);

/// A front point after polishing.
struct PolishedPoint {
  EvaluatedDesign design;  ///< the polished design when accepted, else the point itself
  bool moved = false;      ///< true: the polished design was accepted
  EpsilonPoint solve;      ///< the polishing solve
};

/// Polishes every point serially (tests, benchmarks; the study runs the solves as cases):
/// one SolveEpsilonTask(PolishTask(point)) each, accepted by PolishAccepted.
std::vector<PolishedPoint> PolishFront(const MultiObjectiveProblem& problem, const std::vector<EvaluatedDesign>& points,
                                       const SolverOptions& solver);

/// The whole method serially (tests, benchmarks); the study runs the plan on the engine.
std::vector<EpsilonPoint> RunEpsilonConstraint(const MultiObjectiveProblem& problem, const EpsilonOptions& options,
                                               const SolverOptions& solver);

}  // namespace clutchopt::optimize
