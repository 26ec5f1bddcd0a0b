// Ipopt 3.11 through Ipopt::TNLP: dense exact Jacobian from the Jet evaluation, Hessian
// of the Lagrangian by Ipopt's limited-memory quasi-Newton update. Constraints are the
// scaled c(z) ≤ 0 (g_l = −inf, g_u = 0); bound_relax_factor = 0 keeps every evaluated
// point inside the bounds.
//
// Evaluations: Ipopt asks for f and g at each trial point (eval_f, eval_g) and, once the
// point is accepted, for ∇f and the Jacobian at the same point (eval_grad_f, eval_jac_g,
// new_x = false). With SolverOptions::derivatives_at_every_point (default) the first
// request at a new point does one Jet evaluation that gives all four, and the others are
// served from the ScaledEvaluator's cache: one model evaluation per point. Without it the
// values come from a plain evaluation and the derivatives from a second, Jet evaluation.
//
// Where Ipopt's time goes (Problem 1, 7 variables, 205 inequality constraints; Ipopt's
// print_timing_statistics and bench/bench_optimize): 3-8 % in the model, the rest in
// Ipopt itself, ≈ 2-3 ms per iteration: the KKT system has ~420 rows (variables, slacks,
// multipliers) and MUMPS factorises and solves it several times per iteration (the L-BFGS
// low-rank correction and the adaptive-mu predictor/corrector each add solves; about 2/3
// of Ipopt's time is inside UpdateBarrierParameter's solves), with getrusage-based timing
// of every task on top. Problem 1 takes 20-170 iterations because the interior point
// approaches a vertex optimum along the barrier path. No option tried (mu_strategy
// monotone, mu_oracle probing/loqo, mehrotra_algorithm, limited_memory_max_history 20,
// SR1, bound_push) was faster on all eight Problem-1 runs, so the defaults stay.
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include <IpIpoptApplication.hpp>
#include <IpoptConfig.h>
#include <IpTNLP.hpp>

#include "optimize/drivers.hpp"

namespace clutchopt::optimize {
namespace {

using Ipopt::Index;
using Ipopt::Number;

class ScaledTnlp : public Ipopt::TNLP {
 public:
  ScaledTnlp(ScaledEvaluator& evaluator, std::vector<double> start, bool derivatives_at_every_point,
             const std::function<bool()>& stop_requested)
      : evaluator_(evaluator),
        start_(std::move(start)),
        derivatives_at_every_point_(derivatives_at_every_point),
        stop_requested_(stop_requested) {}

  /// SolverOptions::stop_requested, asked before each evaluation and at each iteration: once
  /// true, evaluations fail without the model and the next iteration ends the run
  /// (User_Requested_Stop).
  bool Stopped() {
    if (!stopped_ && stop_requested_ && stop_requested_()) stopped_ = true;
    return stopped_;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag, IndexStyleEnum& index_style) override {
    n = static_cast<Index>(evaluator_.n());
    m = static_cast<Index>(evaluator_.m());
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = evaluator_.lower()[static_cast<std::size_t>(j)];
      x_u[j] = evaluator_.upper()[static_cast<std::size_t>(j)];
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = -2e19;  // below nlp_lower_bound_inf: no lower bound
      g_u[i] = 0.0;
    }
    return true;
  }
  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index, bool init_lambda,
                          Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index j = 0; j < n; ++j) x[j] = start_[static_cast<std::size_t>(j)];
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& value) override {
    if (Stopped()) return false;
    if (!evaluator_.Evaluate(x, derivatives_at_every_point_)) return false;
    value = evaluator_.f();
    return true;
  }
  bool eval_grad_f(Index n, const Number* x, bool, Number* gradient) override {
    if (Stopped()) return false;
    if (!evaluator_.Evaluate(x, true)) return false;
    for (Index j = 0; j < n; ++j) gradient[j] = evaluator_.gradient()[static_cast<std::size_t>(j)];
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    if (Stopped()) return false;
    if (!evaluator_.Evaluate(x, derivatives_at_every_point_)) return false;
    for (Index i = 0; i < m; ++i) g[i] = evaluator_.c()[static_cast<std::size_t>(i)];
    return true;
  }
  bool eval_jac_g(Index n, const Number* x, bool, Index m, Index, Index* rows, Index* columns,
                  Number* values) override {
    if (!values) {
      for (Index i = 0; i < m; ++i)
        for (Index j = 0; j < n; ++j) {
          rows[i * n + j] = i;
          columns[i * n + j] = j;
        }
      return true;
    }
    if (Stopped()) return false;
    if (!evaluator_.Evaluate(x, true)) return false;
    for (Index k = 0; k < n * m; ++k) values[k] = evaluator_.jacobian()[static_cast<std::size_t>(k)];
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x, const Number* z_l, const Number* z_u,
                         Index m, const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    status_ = status;
    final_.assign(x, x + n);
    lower_multipliers_.assign(z_l, z_l + n);
    upper_multipliers_.assign(z_u, z_u + n);
    multipliers_.assign(lambda, lambda + m);
  }
  bool intermediate_callback(Ipopt::AlgorithmMode, Index iteration, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = static_cast<int>(iteration);
    return !Stopped();
  }

  ScaledEvaluator& evaluator_;
  std::vector<double> start_;
  bool derivatives_at_every_point_;
  const std::function<bool()>& stop_requested_;
  bool stopped_ = false;
  Ipopt::SolverReturn status_ = Ipopt::UNASSIGNED;
  std::vector<double> final_, lower_multipliers_, upper_multipliers_, multipliers_;
  int iterations_ = 0;
};

std::string StatusText(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "solve succeeded: optimal to the requested tolerance";
    case Ipopt::Solved_To_Acceptable_Level: return "solved to acceptable level";
    case Ipopt::Infeasible_Problem_Detected: return "infeasible problem detected (converged to a point of local infeasibility)";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "search direction became too small";
    case Ipopt::Diverging_Iterates: return "diverging iterates";
    case Ipopt::User_Requested_Stop: return "user requested stop";
    case Ipopt::Feasible_Point_Found: return "feasible point found";
    case Ipopt::Maximum_Iterations_Exceeded: return "stopped: maximum iterations exceeded";
    case Ipopt::Restoration_Failed: return "restoration phase failed";
    case Ipopt::Error_In_Step_Computation: return "error in step computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "stopped: maximum CPU time exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "not enough degrees of freedom";
    case Ipopt::Invalid_Problem_Definition: return "invalid problem definition";
    case Ipopt::Invalid_Option: return "invalid option";
    case Ipopt::Invalid_Number_Detected: return "invalid number detected (the model returned NaN or inf)";
    default: return "ipopt status " + std::to_string(static_cast<int>(status));
  }
}

}  // namespace

RunOutcome RunIpopt(ScaledEvaluator& evaluator, const SolverOptions& options, std::vector<double> z0) {
  for (std::size_t j = 0; j < z0.size(); ++j) z0[j] = std::clamp(z0[j], evaluator.lower()[j], evaluator.upper()[j]);
  Ipopt::SmartPtr<ScaledTnlp> tnlp = new ScaledTnlp(evaluator, z0, options.derivatives_at_every_point, options.stop_requested);
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", options.relative_tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.feasibility_tolerance * 0.1);
  app->Options()->SetNumericValue("bound_relax_factor", 0.0);
  app->Options()->SetIntegerValue("max_iter", std::max(1, options.max_evaluations / 2));
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  RunOutcome outcome;
  outcome.algorithm_detail = "Ipopt " IPOPT_VERSION " (TNLP, exact Jacobian, L-BFGS Hessian)";
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    outcome.solver_status = "failed: Ipopt could not be initialised";
    outcome.z = z0;
    return outcome;
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(tnlp)));
  if (tnlp->stopped_) {
    outcome.stopped = true;
    outcome.z = z0;
    return outcome;
  }
  outcome.solver_status = StatusText(status);
  outcome.converged = status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level;
  outcome.iterations = tnlp->iterations_;
  if (tnlp->final_.size() == evaluator.n()) {
    outcome.z = tnlp->final_;
    outcome.multipliers = tnlp->multipliers_;
    outcome.lower_multipliers = tnlp->lower_multipliers_;
    outcome.upper_multipliers = tnlp->upper_multipliers_;
  } else {
    outcome.z = z0;
  }
  for (std::size_t j = 0; j < outcome.z.size(); ++j)
    outcome.z[j] = std::clamp(outcome.z[j], evaluator.lower()[j], evaluator.upper()[j]);
  return outcome;
}

}  // namespace clutchopt::optimize
