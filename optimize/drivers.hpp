// Internal: one run of one solver from one start, on the scaled problem.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "optimize/scaled_evaluator.hpp"
#include "optimize/solver.hpp"

namespace clutchopt::optimize {

struct RunOutcome {
  std::vector<double> z;                 ///< final scaled point
  bool converged = false;                ///< the solver's own convergence test was met
  std::string solver_status;             ///< in words
  std::string algorithm_detail;          ///< e.g. "NLopt SLSQP", "Ipopt 3.11.9"
  int iterations = -1;                   ///< −1: not reported
  std::vector<double> multipliers;       ///< scaled, size m; empty when the solver has none
  std::vector<double> lower_multipliers; ///< scaled bound multipliers (Ipopt z_L), may be empty
  std::vector<double> upper_multipliers; ///< scaled (Ipopt z_U)
  bool stopped = false;                  ///< SolverOptions::stop_requested ended the run: z means nothing
};

RunOutcome RunNlopt(ScaledEvaluator& evaluator, const SolverOptions& options, std::vector<double> z0,
                    std::uint64_t seed);
RunOutcome RunIpopt(ScaledEvaluator& evaluator, const SolverOptions& options, std::vector<double> z0);

}  // namespace clutchopt::optimize
