// Solving a Problem with NLopt (C++ API) or Ipopt (TNLP with exact Jacobians), with
// multi-start from seeded random points, into one OptimizationResult.
//
// Algorithms (SolverOptions::algorithm):
//   ipopt                       interior point, exact gradients/Jacobian, L-BFGS Hessian
//   slsqp, mma, lbfgs           NLopt local gradient-based (LD_*); exact Jet gradients
//   cobyla, bobyqa, neldermead  NLopt local derivative-free (LN_*)
//   direct, crs2, isres, mlsl   NLopt global (GN_DIRECT_L, GN_CRS2_LM, GN_ISRES, G_MLSL_LDS)
// With nonlinear constraints, local algorithms without constraint support (lbfgs, bobyqa,
// neldermead) run inside NLopt's augmented Lagrangian (AUGLAG); global ones without it
// (direct, crs2, mlsl) minimise a quadratic penalty and are polished by COBYLA (SLSQP
// after mlsl), because NLopt 2.7's AUGLAG returns its start point around a global solver.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "optimize/problem.hpp"
#include "optimize/result.hpp"

namespace clutchopt::optimize {

struct SolverOptions {
  std::string algorithm = "ipopt";
  double relative_tolerance = 1e-8;     ///< on x and f (NLopt xtol_rel/ftol_rel; Ipopt tol)
  double feasibility_tolerance = 1e-6;  ///< scaled constraint violation that still counts as met
  double active_tolerance = 1e-4;       ///< scaled |margin| below which a constraint is active
  int max_evaluations = 5000;           ///< per start (NLopt maxeval; Ipopt max_iter from it)
  int starts = 1;                       ///< 1 = the given start only; k > 1 adds k−1 random starts
  std::uint64_t seed = 1;               ///< random starts and stochastic algorithms
  std::vector<double> start;            ///< empty: VariableInfo::initial
  double penalty_weight = 1e3;          ///< ρ of the quadratic penalty the global algorithms without constraint support minimise
  bool record_history = true;
  /// Local gradient-based algorithms (ipopt, slsqp, mma, lbfgs): evaluate f, g and their
  /// exact derivatives in one Jet evaluation at every point the solver asks for, so that a
  /// derivative request at a point already evaluated is served from the evaluator's cache:
  /// one model evaluation per distinct point. false: a plain evaluation where the solver
  /// asks for values only, and a second (Jet) evaluation when it then asks for derivatives
  /// at the same point (Ipopt does so at every accepted iterate, SLSQP after each line
  /// search). Derivative-free and global algorithms always evaluate plainly.
  bool derivatives_at_every_point = true;
  /// Asked before every start and, during a start, before every model evaluation (NLopt,
  /// Ipopt) and at every Ipopt iteration; once it returns true the solve ends within one
  /// model evaluation and Solve throws SolveStopped. Empty: never asked. optimize/ knows no
  /// signals or deadlines: the caller decides what a stop is (the CLI: a stop signal).
  std::function<bool()> stop_requested;
  /// Called after every start with (starts done, starts in all), e.g. for progress; empty: none.
  std::function<void(int, int)> on_start_done;
};

/// Solve ended early because SolverOptions::stop_requested returned true; no result.
class SolveStopped : public std::runtime_error {
 public:
  SolveStopped(int starts_done, int starts)
      : std::runtime_error("the solve was stopped after " + std::to_string(starts_done) + " of " + std::to_string(starts) +
                           " start(s)"),
        starts_done_(starts_done),
        starts_(starts) {}
  int starts_done() const { return starts_done_; }  ///< starts that had ended before the stop
  int starts() const { return starts_; }

 private:
  int starts_done_, starts_;
};

/// Names accepted by SolverOptions::algorithm.
std::vector<std::string> AlgorithmNames();
/// True for the algorithms that use exact gradients.
bool UsesGradients(const std::string& algorithm);

/// Runs every start and returns the best (feasible first, then objective).
/// Throws std::invalid_argument for an unknown algorithm or inconsistent problem, and
/// SolveStopped when options.stop_requested asked to stop.
OptimizationResult Solve(const Problem& problem, const SolverOptions& options);

/// Evaluates the problem at x and fills the result fields that do not depend on the
/// solver (variables, constraints, margins, active set, feasibility, violations).
/// Multipliers are estimated by least squares on the KKT stationarity condition.
OptimizationResult Assess(const Problem& problem, std::span<const double> x, const SolverOptions& options);

}  // namespace clutchopt::optimize
