#include "optimize/solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include <Eigen/Dense>

#include "optimize/drivers.hpp"

namespace clutchopt::optimize {

bool IsNloptAlgorithm(const std::string& name);
bool NloptUsesGradients(const std::string& name);
std::vector<std::string> NloptAlgorithmNames();

std::vector<std::string> AlgorithmNames() {
  std::vector<std::string> names = {"ipopt"};
  for (const auto& name : NloptAlgorithmNames()) names.push_back(name);
  return names;
}

bool UsesGradients(const std::string& algorithm) {
  if (algorithm == "ipopt") return true;
  if (!IsNloptAlgorithm(algorithm)) throw std::invalid_argument("unknown algorithm '" + algorithm + "'");
  return NloptUsesGradients(algorithm);
}

namespace {

void CheckProblem(const Problem& problem) {
  const auto& variables = problem.Variables();
  if (variables.empty()) throw std::invalid_argument("the problem has no design variables");
  for (const auto& v : variables) {
    if (!std::isfinite(v.lower) || !std::isfinite(v.upper) || !(v.lower < v.upper))
      throw std::invalid_argument("variable " + v.name + ": bounds must be finite with lower < upper");
    if (!(v.scale > 0.0) || !std::isfinite(v.scale)) throw std::invalid_argument("variable " + v.name + ": scale must be > 0");
  }
  for (const auto& c : problem.Constraints())
    if (!(c.scale > 0.0) || !std::isfinite(c.scale)) throw std::invalid_argument("constraint " + c.name + ": scale must be > 0");
  if (!(problem.Objective().scale > 0.0)) throw std::invalid_argument("objective scale must be > 0");
}

/// Least-squares KKT multipliers at scaled point: ∇f + Σ_A λ_i ∇c_i − Σ_L μ_j e_j + Σ_U μ_j e_j = 0.
void EstimateMultipliers(const ScaledEvaluator& ev, const std::vector<bool>& active, const std::vector<int>& bound_side,
                         std::vector<double>& lambda, std::vector<double>& bound_mu) {
  const std::size_t n = ev.n(), m = ev.m();
  std::vector<std::pair<int, int>> columns;  // (kind 0 = constraint i / 1 = bound j, index)
  for (std::size_t i = 0; i < m; ++i)
    if (active[i]) columns.push_back({0, static_cast<int>(i)});
  for (std::size_t j = 0; j < n; ++j)
    if (bound_side[j] != 0) columns.push_back({1, static_cast<int>(j)});
  lambda.assign(m, 0.0);
  bound_mu.assign(n, 0.0);
  if (columns.empty()) return;
  Eigen::MatrixXd a(n, columns.size());
  a.setZero();
  Eigen::VectorXd b(n);
  for (std::size_t j = 0; j < n; ++j) b[static_cast<Eigen::Index>(j)] = -ev.gradient()[j];
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const auto [kind, index] = columns[k];
    const auto col = static_cast<Eigen::Index>(k);
    if (kind == 0) {
      for (std::size_t j = 0; j < n; ++j)
        a(static_cast<Eigen::Index>(j), col) = ev.jacobian()[static_cast<std::size_t>(index) * n + j];
    } else {
      a(index, col) = bound_side[static_cast<std::size_t>(index)] < 0 ? -1.0 : 1.0;
    }
  }
  const Eigen::VectorXd solution = a.completeOrthogonalDecomposition().solve(b);
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const auto [kind, index] = columns[k];
    (kind == 0 ? lambda : bound_mu)[static_cast<std::size_t>(index)] = solution[static_cast<Eigen::Index>(k)];
  }
}

/// Forwards to a Problem and adds up the wall time spent in its Evaluate, so that a
/// result can tell model time from solver time.
class TimedProblem : public Problem {
 public:
  explicit TimedProblem(const Problem& inner) : inner_(inner) {}
  const std::vector<VariableInfo>& Variables() const override { return inner_.Variables(); }
  const std::vector<ConstraintInfo>& Constraints() const override { return inner_.Constraints(); }
  const ObjectiveInfo& Objective() const override { return inner_.Objective(); }
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override {
    const auto begin = std::chrono::steady_clock::now();
    struct AddTime {  // also when Evaluate throws
      const TimedProblem& self;
      std::chrono::steady_clock::time_point begin;
      ~AddTime() { self.seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count(); }
    } add_time{*this, begin};
    return inner_.Evaluate(x, objective, constraints, objective_gradient, jacobian);
  }
  void CompleteStart(std::span<double> x) const override { inner_.CompleteStart(x); }
  double seconds() const { return seconds_; }

 private:
  const Problem& inner_;
  mutable double seconds_ = 0.0;
};

}  // namespace

OptimizationResult Assess(const Problem& problem, std::span<const double> x, const SolverOptions& options) {
  CheckProblem(problem);
  ScaledEvaluator ev(problem, nullptr, 0, 0, options.feasibility_tolerance);
  const auto& variables = problem.Variables();
  const std::size_t n = variables.size(), m = problem.NumConstraints();
  if (x.size() != n) throw std::invalid_argument("Assess: the point has the wrong number of variables");
  std::vector<double> z(n);
  for (std::size_t j = 0; j < n; ++j) z[j] = x[j] / variables[j].scale;
  OptimizationResult r;
  r.objective_info = problem.Objective();
  if (!ev.Evaluate(z.data(), true)) {
    r.status = "failed: the model cannot be evaluated at the final point";
    r.x.assign(x.begin(), x.end());
    return r;
  }
  r.x.resize(n);
  for (std::size_t j = 0; j < n; ++j) r.x[j] = std::clamp(z[j], ev.lower()[j], ev.upper()[j]) * variables[j].scale;
  const double sign = problem.Objective().sense == ObjectiveSense::minimize ? 1.0 : -1.0;
  r.objective = sign * ev.f() * problem.Objective().scale;

  std::vector<bool> active(m);
  std::vector<int> bound_side(n, 0);
  r.max_violation = 0.0;
  for (std::size_t i = 0; i < m; ++i) {
    const ConstraintInfo& info = problem.Constraints()[i];
    ConstraintResult c;
    c.info = info;
    const double scaled = ev.c()[i];  // ≤ 0 met
    c.margin = -scaled * info.scale;
    c.value = info.sense == ConstraintSense::at_least ? info.bound + c.margin : info.bound - c.margin;
    c.active = std::abs(scaled) <= options.active_tolerance;
    c.violated = scaled > options.feasibility_tolerance;
    active[i] = c.active || c.violated;
    r.max_violation = std::max(r.max_violation, scaled);
    if (c.active) r.active_set.push_back(info.name);
    r.constraints.push_back(c);
  }
  for (std::size_t j = 0; j < n; ++j) {
    VariableResult v;
    v.info = variables[j];
    v.value = r.x[j];
    const double width = ev.upper()[j] - ev.lower()[j];
    v.at_lower = z[j] - ev.lower()[j] <= options.active_tolerance * width;
    v.at_upper = ev.upper()[j] - z[j] <= options.active_tolerance * width;
    bound_side[j] = v.at_lower ? -1 : (v.at_upper ? 1 : 0);
    if (v.at_lower) r.active_set.push_back(variables[j].name + " at lower bound");
    if (v.at_upper) r.active_set.push_back(variables[j].name + " at upper bound");
    r.variables.push_back(v);
  }
  std::vector<double> lambda, mu;
  EstimateMultipliers(ev, active, bound_side, lambda, mu);
  for (std::size_t i = 0; i < m; ++i)
    r.constraints[i].multiplier = lambda[i] * problem.Objective().scale / problem.Constraints()[i].scale;
  for (std::size_t j = 0; j < n; ++j) r.variables[j].bound_multiplier = mu[j] * problem.Objective().scale / variables[j].scale;
  r.multiplier_source = "kkt-least-squares";
  r.feasible = r.max_violation <= options.feasibility_tolerance;
  if (!r.feasible) {
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < m; ++i)
      if (r.constraints[i].violated) order.push_back(i);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return ev.c()[a] > ev.c()[b]; });
    for (std::size_t k = 0; k < order.size() && k < 10; ++k) r.most_violated.push_back(problem.Constraints()[order[k]].name);
  }
  return r;
}

OptimizationResult Solve(const Problem& problem, const SolverOptions& options) {
  CheckProblem(problem);
  const bool ipopt = options.algorithm == "ipopt";
  if (!ipopt && !IsNloptAlgorithm(options.algorithm))
    throw std::invalid_argument("unknown algorithm '" + options.algorithm + "'");
  if (options.starts < 1) throw std::invalid_argument("starts must be at least 1");
  const auto& variables = problem.Variables();
  const std::size_t n = variables.size();
  if (!options.start.empty() && options.start.size() != n)
    throw std::invalid_argument("start has " + std::to_string(options.start.size()) + " values for " + std::to_string(n) +
                                " variables");
  std::vector<double> first(n);
  for (std::size_t j = 0; j < n; ++j) first[j] = options.start.empty() ? variables[j].initial : options.start[j];

  std::mt19937_64 random(options.seed);
  const auto begin = std::chrono::steady_clock::now();
  std::vector<HistoryEntry> history;
  OptimizationResult best;
  bool have_best = false;
  int function_evaluations = 0, gradient_evaluations = 0, iterations = 0, outside = 0;
  bool iterations_reported = true;
  std::vector<StartResult> starts;
  const TimedProblem timed(problem);
  for (int s = 0; s < options.starts; ++s) {
    if (options.stop_requested && options.stop_requested()) throw SolveStopped(s, options.starts);
    std::vector<double> x0 = first;
    if (s > 0)
      for (std::size_t j = 0; j < n; ++j) {
        std::uniform_real_distribution<double> uniform(variables[j].lower, variables[j].upper);
        x0[j] = uniform(random);
      }
    for (std::size_t j = 0; j < n; ++j) x0[j] = std::clamp(x0[j], variables[j].lower, variables[j].upper);
    problem.CompleteStart(x0);
    std::vector<double> z0(n);
    for (std::size_t j = 0; j < n; ++j) z0[j] = x0[j] / variables[j].scale;
    ScaledEvaluator ev(timed, options.record_history ? &history : nullptr, s,
                       function_evaluations + gradient_evaluations, options.feasibility_tolerance);
    RunOutcome outcome = ipopt ? RunIpopt(ev, options, z0) : RunNlopt(ev, options, z0, options.seed + static_cast<std::uint64_t>(s));
    if (outcome.stopped) throw SolveStopped(s, options.starts);
    function_evaluations += ev.function_evaluations();
    gradient_evaluations += ev.gradient_evaluations();
    outside += ev.requests_outside_bounds();
    if (outcome.iterations >= 0) iterations += outcome.iterations;
    else iterations_reported = false;

    std::vector<double> x(n);
    for (std::size_t j = 0; j < n; ++j) x[j] = outcome.z[j] * variables[j].scale;
    OptimizationResult r = Assess(problem, x, options);
    for (std::size_t j = 0; j < n; ++j) r.variables[j].start = x0[j];
    if (!outcome.multipliers.empty()) {
      for (std::size_t i = 0; i < r.constraints.size(); ++i)
        r.constraints[i].multiplier = outcome.multipliers[i] * problem.Objective().scale / problem.Constraints()[i].scale;
      for (std::size_t j = 0; j < n; ++j) {
        const double mu = outcome.upper_multipliers[j] - outcome.lower_multipliers[j];
        r.variables[j].bound_multiplier = std::abs(mu) * problem.Objective().scale / variables[j].scale;
      }
      r.multiplier_source = "ipopt";
    }
    r.algorithm = options.algorithm;
    r.algorithm_detail = outcome.algorithm_detail;
    r.converged = outcome.converged;
    r.solver_status = outcome.solver_status;
    starts.push_back({s, x0, r.objective, r.max_violation, r.feasible, outcome.solver_status});
    const double sign = problem.Objective().sense == ObjectiveSense::minimize ? 1.0 : -1.0;
    const bool better = !have_best || (r.feasible && !best.feasible) ||
                        (r.feasible == best.feasible &&
                         (r.feasible ? sign * r.objective < sign * best.objective : r.max_violation < best.max_violation));
    if (better) {
      best = r;
      best.best_start = s;
      have_best = true;
    }
    if (options.on_start_done) options.on_start_done(s + 1, options.starts);
  }
  best.function_evaluations = function_evaluations;
  best.gradient_evaluations = gradient_evaluations;
  best.model_evaluations = function_evaluations + gradient_evaluations;
  best.requests_outside_bounds = outside;
  best.iterations = iterations_reported ? iterations : -1;
  best.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  best.evaluation_time_s = timed.seconds();
  best.starts = starts;
  best.history = std::move(history);
  if (!best.feasible) {
    std::string worst;
    for (std::size_t k = 0; k < best.most_violated.size() && k < 3; ++k) worst += (k ? "; " : "") + best.most_violated[k];
    best.status = "infeasible: no start reached a point that meets every constraint (most violated: " + worst + ")";
  } else if (best.converged) {
    best.status = "optimal";
  } else {
    best.status = "feasible, not converged (" + best.solver_status + ")";
  }
  return best;
}

}  // namespace clutchopt::optimize
