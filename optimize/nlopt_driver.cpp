// NLopt through its C++ API (nlopt.hpp, NLopt 2.7). The callbacks share one
// ScaledEvaluator, whose cache turns NLopt's separate objective and constraint calls at
// one point into one model evaluation. With SolverOptions::derivatives_at_every_point the
// local gradient-based algorithms get a Jet evaluation at every point, so that SLSQP's
// derivative request at the end of a line search (at a point it has just evaluated
// without derivatives) is served from the cache instead of evaluating the model again.
// Iterations are reported for SLSQP only: the points after the start at which it asked
// for derivatives, one per SQP major iteration (see OptimizationResult::iterations).
// MMA's time on problems with many constraints (Problem 1: 121-205) goes into NLopt's dual
// subproblem (one dual variable per constraint, solved to NLopt's dual_ftol_rel = 1e-14),
// up to seconds per solve with < 1 % in the model; loosening it to 1e-8 made MMA miss the
// optimum in all 16 Problem-1 runs of bench_optimize, so NLopt's default is kept.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <stdexcept>
#include <vector>

#include <nlopt.hpp>

#include "optimize/drivers.hpp"

namespace clutchopt::optimize {
namespace {

struct AlgorithmChoice {
  nlopt::algorithm algorithm;
  bool native_constraints;  ///< supports nonlinear inequality constraints itself
  bool gradient;            ///< uses gradients
  bool global;              ///< global (needs finite bounds, runs to maxeval)
};

const std::map<std::string, AlgorithmChoice>& NloptAlgorithms() {
  static const std::map<std::string, AlgorithmChoice> table = {
      {"slsqp", {nlopt::LD_SLSQP, true, true, false}},
      {"mma", {nlopt::LD_MMA, true, true, false}},
      {"lbfgs", {nlopt::LD_LBFGS, false, true, false}},
      {"cobyla", {nlopt::LN_COBYLA, true, false, false}},
      {"bobyqa", {nlopt::LN_BOBYQA, false, false, false}},
      {"neldermead", {nlopt::LN_NELDERMEAD, false, false, false}},
      {"direct", {nlopt::GN_DIRECT_L, false, false, true}},
      {"crs2", {nlopt::GN_CRS2_LM, false, false, true}},
      {"isres", {nlopt::GN_ISRES, true, false, true}},
      {"mlsl", {nlopt::G_MLSL_LDS, false, true, true}},
  };
  return table;
}

// SolverOptions::stop_requested, asked before each model evaluation: true ends the run
// (nlopt::forced_stop thrown from the callback, NLopt's way to stop from inside).
struct StopCheck {
  const std::function<bool()>* stop_requested = nullptr;
  bool stopped = false;
  void operator()() {
    if (stopped || (*stop_requested && (*stop_requested)())) {
      stopped = true;
      throw nlopt::forced_stop();
    }
  }
};

struct CallbackData {
  ScaledEvaluator* evaluator;
  StopCheck* stop;
  bool derivatives_at_every_point = false;
  bool failed = false;
  int derivative_requests = 0;  ///< objective calls that asked for the gradient
  /// Largest scaled constraint value at every point the constraint callback saw (≤ 0: every
  /// constraint met), so that the SLSQP restart check below reads it instead of evaluating
  /// the returned point again (NLopt returns its best point, not always the last one asked).
  std::map<std::vector<double>, double> largest_constraint = {};
};

double Objective(unsigned n, const double* z, double* gradient, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  (*d->stop)();
  if (gradient) ++d->derivative_requests;
  if (!d->evaluator->Evaluate(z, gradient != nullptr || d->derivatives_at_every_point)) {
    d->failed = true;
    throw nlopt::forced_stop();
  }
  if (gradient)
    for (unsigned j = 0; j < n; ++j) gradient[j] = d->evaluator->gradient()[j];
  return d->evaluator->f();
}

void Constraints(unsigned m, double* result, unsigned n, const double* z, double* gradient, void* data) {
  auto* d = static_cast<CallbackData*>(data);
  (*d->stop)();
  if (!d->evaluator->Evaluate(z, gradient != nullptr || d->derivatives_at_every_point)) {
    d->failed = true;
    throw nlopt::forced_stop();
  }
  double largest = -std::numeric_limits<double>::infinity();
  for (unsigned i = 0; i < m; ++i) {
    result[i] = d->evaluator->c()[i];
    largest = std::max(largest, result[i]);
  }
  d->largest_constraint[std::vector<double>(z, z + n)] = largest;
  if (gradient)
    for (unsigned k = 0; k < m * n; ++k) gradient[k] = d->evaluator->jacobian()[k];
}

struct PenaltyData {
  ScaledEvaluator* evaluator;
  StopCheck* stop;
  double weight;  ///< ρ of f + ρ Σ max(0, c_i)² (scaled units)
  bool failed = false;
};

double PenalizedObjective(unsigned n, const double* z, double* gradient, void* data) {
  auto* d = static_cast<PenaltyData*>(data);
  (*d->stop)();
  ScaledEvaluator& ev = *d->evaluator;
  if (!ev.Evaluate(z, gradient != nullptr)) {
    d->failed = true;
    throw nlopt::forced_stop();
  }
  double value = ev.f();
  if (gradient)
    for (unsigned j = 0; j < n; ++j) gradient[j] = ev.gradient()[j];
  for (std::size_t i = 0; i < ev.m(); ++i) {
    const double violation = std::max(0.0, ev.c()[i]);
    value += d->weight * violation * violation;
    if (gradient && violation > 0.0)
      for (unsigned j = 0; j < n; ++j) gradient[j] += 2.0 * d->weight * violation * ev.jacobian()[i * n + j];
  }
  return value;
}

std::string ResultText(nlopt::result result) {
  switch (result) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stop value reached";
    case nlopt::FTOL_REACHED: return "converged: relative objective change below ftol_rel";
    case nlopt::XTOL_REACHED: return "converged: relative step below xtol_rel";
    case nlopt::MAXEVAL_REACHED: return "stopped: evaluation limit reached";
    case nlopt::MAXTIME_REACHED: return "stopped: time limit reached";
    default: return "nlopt result " + std::to_string(static_cast<int>(result));
  }
}

}  // namespace

bool IsNloptAlgorithm(const std::string& name) { return NloptAlgorithms().count(name) > 0; }
bool NloptUsesGradients(const std::string& name) { return NloptAlgorithms().at(name).gradient; }
std::vector<std::string> NloptAlgorithmNames() {
  std::vector<std::string> names;
  for (const auto& [name, choice] : NloptAlgorithms()) names.push_back(name);
  return names;
}

RunOutcome RunNlopt(ScaledEvaluator& evaluator, const SolverOptions& options, std::vector<double> z0,
                    std::uint64_t seed) {
  const AlgorithmChoice choice = NloptAlgorithms().at(options.algorithm);
  const auto n = static_cast<unsigned>(evaluator.n());
  const auto m = static_cast<unsigned>(evaluator.m());
  nlopt::srand(static_cast<unsigned long>(seed));
  StopCheck stop{&options.stop_requested};
  CallbackData data{&evaluator, &stop};
  data.derivatives_at_every_point = options.derivatives_at_every_point && choice.gradient && !choice.global;

  // Local algorithms without constraint support run inside AUGLAG. Global ones do not
  // work there (NLopt 2.7's AUGLAG returns its start after a global subproblem), so they
  // minimise the quadratic penalty f + ρ Σ max(0, c)² and a local constrained solver
  // (COBYLA, or SLSQP after MLSL) polishes the point they find.
  const bool wrap = m > 0 && !choice.native_constraints && !choice.global;
  const bool penalty = m > 0 && !choice.native_constraints && choice.global;
  nlopt::opt inner(choice.algorithm, n);
  auto configure = [&](nlopt::opt& o) {
    o.set_lower_bounds(evaluator.lower());
    o.set_upper_bounds(evaluator.upper());
    o.set_xtol_rel(options.relative_tolerance);
    o.set_ftol_rel(options.relative_tolerance);
    o.set_maxeval(options.max_evaluations);
  };
  if (options.algorithm == "mlsl") {
    nlopt::opt local(nlopt::LD_LBFGS, n);
    local.set_xtol_rel(options.relative_tolerance);
    local.set_ftol_rel(options.relative_tolerance);
    local.set_maxeval(std::max(20, options.max_evaluations / 20));
    inner.set_local_optimizer(local);
  }
  configure(inner);
  nlopt::opt outer;
  nlopt::opt* run = &inner;
  if (wrap) {
    outer = nlopt::opt(nlopt::AUGLAG, n);
    configure(outer);
    outer.set_local_optimizer(inner);
    run = &outer;
  }
  PenaltyData penalty_data{&evaluator, &stop, options.penalty_weight};
  if (penalty) {
    run->set_min_objective(PenalizedObjective, &penalty_data);
  } else {
    run->set_min_objective(Objective, &data);
  }
  const std::vector<double> tolerances(m, options.feasibility_tolerance * 0.1);
  if (m > 0 && !penalty) run->add_inequality_mconstraint(Constraints, &data, tolerances);

  RunOutcome outcome;
  outcome.algorithm_detail = std::string("NLopt ") + inner.get_algorithm_name();
  if (wrap) outcome.algorithm_detail = std::string("NLopt AUGLAG around ") + inner.get_algorithm_name();
  if (penalty)
    outcome.algorithm_detail = std::string("NLopt ") + inner.get_algorithm_name() +
                               " on the quadratic penalty, then NLopt " +
                               (choice.gradient ? "SLSQP" : "COBYLA") + " from its best point";
  for (std::size_t j = 0; j < z0.size(); ++j) z0[j] = std::clamp(z0[j], evaluator.lower()[j], evaluator.upper()[j]);
  std::vector<double> z = z0;
  double value = 0.0;
  // Largest scaled constraint value at z (≤ 0: every constraint met): as the constraint
  // callback saw it, or evaluated when NLopt returns a point it never asked about.
  auto largest_violation = [&](const std::vector<double>& at) {
    if (m == 0) return 0.0;
    if (const auto seen = data.largest_constraint.find(at); seen != data.largest_constraint.end()) return seen->second;
    if (!evaluator.Evaluate(at.data(), false)) return 0.0;
    double largest = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < m; ++i) largest = std::max(largest, evaluator.c()[i]);
    return largest;
  };
  try {
    nlopt::result result = run->optimize(z, value);
    // SLSQP can stop on its relative objective change at a point that still violates a
    // constraint (its last line searches trade feasibility for the merit function's
    // decrease); from there one more run, whose first QP starts at that point with fresh
    // quasi-Newton curvature, usually ends feasible. At most two such restarts.
    for (int restart = 0; restart < 2 && choice.algorithm == nlopt::LD_SLSQP && !wrap && !penalty &&
                          (result == nlopt::FTOL_REACHED || result == nlopt::XTOL_REACHED) &&
                          largest_violation(z) > options.feasibility_tolerance;
         ++restart)
      result = run->optimize(z, value);
    outcome.solver_status = ResultText(result);
    outcome.converged = result == nlopt::SUCCESS || result == nlopt::FTOL_REACHED || result == nlopt::XTOL_REACHED ||
                        (choice.global && result == nlopt::MAXEVAL_REACHED);
  } catch (const nlopt::roundoff_limited&) {
    outcome.solver_status = "stopped: roundoff-limited (no further progress possible)";
    outcome.converged = true;  // NLopt: the result is usually still useful; feasibility is checked after
  } catch (const nlopt::forced_stop&) {
    outcome.solver_status = data.failed || penalty_data.failed ? "stopped: the model could not be evaluated at a requested point"
                                        : "stopped: forced stop";
  } catch (const std::invalid_argument& error) {
    outcome.solver_status = std::string("failed: invalid argument: ") + error.what();
  } catch (const std::runtime_error& error) {
    outcome.solver_status = std::string("failed: ") + error.what();
  }
  if (stop.stopped) {
    outcome.stopped = true;
    outcome.z = z0;
    return outcome;
  }
  for (std::size_t j = 0; j < z.size(); ++j) z[j] = std::clamp(z[j], evaluator.lower()[j], evaluator.upper()[j]);
  if (penalty && std::all_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); })) {
    nlopt::opt polish(choice.gradient ? nlopt::LD_SLSQP : nlopt::LN_COBYLA, n);
    configure(polish);
    polish.set_min_objective(Objective, &data);
    polish.add_inequality_mconstraint(Constraints, &data, tolerances);
    const std::string global_status = outcome.solver_status;
    try {
      const nlopt::result result = polish.optimize(z, value);
      outcome.solver_status = global_status + "; polish: " + ResultText(result);
      outcome.converged = result == nlopt::SUCCESS || result == nlopt::FTOL_REACHED || result == nlopt::XTOL_REACHED;
    } catch (const std::exception& error) {
      outcome.solver_status = global_status + "; polish stopped: " + error.what();
      outcome.converged = false;
    }
    if (stop.stopped) {
      outcome.stopped = true;
      outcome.z = z0;
      return outcome;
    }
    for (std::size_t j = 0; j < z.size(); ++j) z[j] = std::clamp(z[j], evaluator.lower()[j], evaluator.upper()[j]);
  }
  if (!std::all_of(z.begin(), z.end(), [](double v) { return std::isfinite(v); })) z = z0;
  outcome.z = z;
  if (options.algorithm == "slsqp") outcome.iterations = std::max(0, data.derivative_requests - 1);
  return outcome;
}

}  // namespace clutchopt::optimize
