#include "optimize/epsilon_constraint.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

namespace clutchopt::optimize {

namespace {

/// Half-width of the epigraph variable's range around the primary objective at the start,
/// in objective scales: wide enough for any optimum of the shipped problems (whose scales are
/// the objective at the start design), and finite, as every solver needs.
constexpr double kEpigraphRangeInScales = 100.0;

}  // namespace

EpsilonProblem::EpsilonProblem(const MultiObjectiveProblem& problem, const EpsilonTask& task)
    : problem_(problem), task_(task) {
  const std::size_t k = problem.NumObjectives();
  if (task.primary >= k) throw std::invalid_argument("epsilon task: no objective " + std::to_string(task.primary));
  if (task.epsilon.size() != k) throw std::invalid_argument("epsilon task: one bound per objective expected");
  if (task.start.size() != problem.NumVariables()) throw std::invalid_argument("epsilon task: start has the wrong size");
  const auto& objectives = problem.Objectives();
  const auto& primary = objectives[task.primary];
  variables_ = problem.Variables();
  for (std::size_t j = 0; j < variables_.size(); ++j) variables_[j].initial = task.start[j];
  constraints_ = problem.Constraints();
  for (std::size_t j = 0; j < k; ++j) {
    if (j == task.primary || std::isnan(task.epsilon[j])) continue;
    const auto& o = objectives[j];
    const auto sense = o.sense == ObjectiveSense::minimize ? ConstraintSense::at_most : ConstraintSense::at_least;
    for (std::size_t r = 0; r < problem.PieceCounts()[j]; ++r) {
      constraints_.push_back({o.name + " bound (piece " + std::to_string(r + 1) + ")", "epsilon " + o.name, o.unit, sense,
                              task.epsilon[j], o.scale});
      bounded_pieces_.push_back(problem.FirstPiece(j) + r);
    }
  }
  objective_ = primary;
  epigraph_ = problem.PieceCounts()[task.primary] > 1;
  if (epigraph_) {
    // t ≥ p_r (minimise) or t ≤ p_r (maximise), i.e. sign·(t − p_r) ≥ 0.
    for (std::size_t r = 0; r < problem.PieceCounts()[task.primary]; ++r)
      constraints_.push_back({"epigraph of " + primary.name + " (piece " + std::to_string(r + 1) + ")", "objective epigraph",
                              primary.unit, ConstraintSense::at_least, 0.0, primary.scale});
    std::vector<double> pieces(problem.NumPieces()), g(problem.Constraints().size());
    double centre = 0.0;
    if (problem.Evaluate(task.start, pieces, g, {}, {})) centre = ObjectiveValues(problem, pieces)[task.primary];
    if (!std::isfinite(centre)) centre = 0.0;
    VariableInfo t;
    t.name = "epigraph_bound";
    t.unit = primary.unit;
    t.scale = primary.scale;
    t.lower = centre - kEpigraphRangeInScales * primary.scale;
    t.upper = centre + kEpigraphRangeInScales * primary.scale;
    t.initial = centre;
    t.auxiliary = true;
    variables_.push_back(t);
  }
}

bool EpsilonProblem::Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                              std::span<double> objective_gradient, std::span<double> jacobian) const {
  const std::size_t n = problem_.NumVariables();
  const std::size_t nx = variables_.size();  // n or n + 1
  const std::size_t m0 = problem_.Constraints().size();
  const std::size_t pieces_count = problem_.NumPieces();
  const bool gradients = !objective_gradient.empty() || !jacobian.empty();
  std::vector<double> pieces(pieces_count), pieces_jacobian(gradients ? pieces_count * n : 0);
  std::vector<double> g(m0), g_jacobian(gradients ? m0 * n : 0);
  if (!problem_.Evaluate(x.first(n), pieces, g, pieces_jacobian, g_jacobian)) return false;
  const auto& primary = problem_.Objectives()[task_.primary];
  const double sign = MinimizationSign(primary);
  const std::size_t first = problem_.FirstPiece(task_.primary);
  const std::size_t count = problem_.PieceCounts()[task_.primary];

  std::copy(g.begin(), g.end(), constraints.begin());
  for (std::size_t b = 0; b < bounded_pieces_.size(); ++b) constraints[m0 + b] = pieces[bounded_pieces_[b]];
  const std::size_t epigraph_row = m0 + bounded_pieces_.size();
  if (epigraph_) {
    objective = x[n];
    for (std::size_t r = 0; r < count; ++r) constraints[epigraph_row + r] = sign * (x[n] - pieces[first + r]);
  } else {
    objective = pieces[first];
  }
  if (!gradients) return true;
  if (!objective_gradient.empty()) {
    std::fill(objective_gradient.begin(), objective_gradient.end(), 0.0);
    if (epigraph_) objective_gradient[n] = 1.0;
    else
      for (std::size_t j = 0; j < n; ++j) objective_gradient[j] = pieces_jacobian[first * n + j];
  }
  if (!jacobian.empty()) {
    std::fill(jacobian.begin(), jacobian.end(), 0.0);
    for (std::size_t i = 0; i < m0; ++i)
      for (std::size_t j = 0; j < n; ++j) jacobian[i * nx + j] = g_jacobian[i * n + j];
    for (std::size_t b = 0; b < bounded_pieces_.size(); ++b)
      for (std::size_t j = 0; j < n; ++j) jacobian[(m0 + b) * nx + j] = pieces_jacobian[bounded_pieces_[b] * n + j];
    if (epigraph_)
      for (std::size_t r = 0; r < count; ++r) {
        const std::size_t row = epigraph_row + r;
        for (std::size_t j = 0; j < n; ++j) jacobian[row * nx + j] = -sign * pieces_jacobian[(first + r) * n + j];
        jacobian[row * nx + n] = sign;
      }
  }
  return true;
}

void EpsilonProblem::CompleteStart(std::span<double> x) const {
  if (!epigraph_) return;
  const std::size_t n = problem_.NumVariables();
  std::vector<double> pieces(problem_.NumPieces()), g(problem_.Constraints().size());
  if (!problem_.Evaluate(std::span<const double>(x.data(), n), pieces, g, {}, {})) return;
  const double value = ObjectiveValues(problem_, pieces)[task_.primary];
  x[n] = std::clamp(value, variables_[n].lower, variables_[n].upper);
}

std::vector<double> EpsilonProblem::Start() const {
  std::vector<double> x = task_.start;
  if (epigraph_) x.push_back(variables_.back().initial);
  CompleteStart(x);
  return x;
}

EpsilonPoint EpsilonPointOf(const MultiObjectiveProblem& problem, const OptimizationResult& result,
                            double feasibility_tolerance) {
  EpsilonPoint point;
  point.design = EvaluateDesign(problem, std::span<const double>(result.x).first(problem.NumVariables()),
                                feasibility_tolerance);
  point.solved = result.feasible && point.design.evaluated;
  point.converged = result.converged;
  point.status = result.status;
  point.model_evaluations = result.model_evaluations + 1;  // + CompleteStart's evaluation of the start
  return point;
}

EpsilonPoint SolveEpsilonTask(const MultiObjectiveProblem& problem, const EpsilonTask& task, const SolverOptions& options) {
  const auto begin = std::chrono::steady_clock::now();
  const EpsilonProblem single(problem, task);
  SolverOptions o = options;
  o.start = single.Start();
  o.record_history = false;
  const OptimizationResult result = Solve(single, o);
  EpsilonPoint point = EpsilonPointOf(problem, result, options.feasibility_tolerance);
  point.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return point;
}

EpsilonConstraintPlan::EpsilonConstraintPlan(const MultiObjectiveProblem& problem, EpsilonOptions options)
    : problem_(problem), options_(std::move(options)) {
  if (problem.NumObjectives() < 2 || problem.NumObjectives() > kMaxObjectives)
    throw std::invalid_argument("epsilon-constraint: 2 or 3 objectives expected");
  if (options_.points < 2) throw std::invalid_argument("epsilon-constraint: at least 2 points per objective");
  if (options_.start.size() != problem.NumVariables()) throw std::invalid_argument("epsilon-constraint: start has the wrong size");
}

std::size_t EpsilonConstraintPlan::MaxTasks() const {
  std::size_t grid = 1;
  for (std::size_t j = 1; j < problem_.NumObjectives(); ++j) grid *= static_cast<std::size_t>(options_.points);
  return problem_.NumObjectives() + grid;
}

std::vector<EpsilonTask> EpsilonConstraintPlan::Ask() {
  if (done_ || pending_ > 0) return {};
  const std::size_t k = problem_.NumObjectives();
  std::vector<EpsilonTask> round;
  if (!anchors_asked_) {
    anchors_asked_ = true;
    for (std::size_t i = 0; i < k; ++i)
      round.push_back({i, std::vector<double>(k, std::numeric_limits<double>::quiet_NaN()), options_.start});
    pending_chain_.assign(k, -1);
  } else {
    if (!grid_built_) BuildGrid();
    pending_chain_.clear();
    for (int c = 0; c < 2; ++c) {
      if (round_ >= chain_epsilon_[c].size()) continue;
      round.push_back({0, chain_epsilon_[c][round_], chain_start_[c]});
      pending_chain_.push_back(c);
    }
    ++round_;
    if (round.empty()) {
      done_ = true;
      return {};
    }
  }
  pending_ = round.size();
  tasks_.insert(tasks_.end(), round.begin(), round.end());
  return round;
}

void EpsilonConstraintPlan::Tell(const std::vector<EpsilonPoint>& results) {
  if (results.size() != pending_) throw std::invalid_argument("epsilon-constraint: results do not match the round asked");
  for (std::size_t r = 0; r < results.size(); ++r) {
    const int c = pending_chain_[r];
    if (c >= 0 && results[r].design.feasible) chain_start_[c] = results[r].design.x;
  }
  results_.insert(results_.end(), results.begin(), results.end());
  pending_ = 0;
}

void EpsilonConstraintPlan::BuildGrid() {
  grid_built_ = true;
  const std::size_t k = problem_.NumObjectives();
  const auto& objectives = problem_.Objectives();
  // Range of each bounded objective over the feasible anchors (minimisation form).
  std::vector<double> tight(k), loose(k);
  for (std::size_t j = 1; j < k; ++j) {
    const double sign = MinimizationSign(objectives[j]);
    bool any = false;
    for (std::size_t a = 0; a < k; ++a) {
      const auto& d = results_[a].design;
      if (!d.feasible) continue;
      const double m = sign * d.objectives[j];
      if (!any) tight[j] = loose[j] = m;
      tight[j] = std::min(tight[j], m);
      loose[j] = std::max(loose[j], m);
      any = true;
    }
    if (!any) return;  // no feasible anchor: no grid
  }
  // The grid, walked in snake order (for k = 2 simply loose → tight).
  const auto points = static_cast<std::size_t>(options_.points);
  const auto epsilon_at = [&](std::size_t j, std::size_t level) {
    const double m = loose[j] + (tight[j] - loose[j]) * static_cast<double>(level) / static_cast<double>(points - 1);
    return MinimizationSign(objectives[j]) * m;
  };
  std::vector<std::vector<double>> order;
  const std::size_t outer = k == 3 ? points : 1;
  for (std::size_t a = 0; a < outer; ++a)
    for (std::size_t b = 0; b < points; ++b) {
      std::vector<double> epsilon(k, std::numeric_limits<double>::quiet_NaN());
      const std::size_t level = a % 2 == 0 ? b : points - 1 - b;
      if (k == 3) {
        epsilon[1] = epsilon_at(1, a);
        epsilon[2] = epsilon_at(2, level);
      } else {
        epsilon[1] = epsilon_at(1, level);
      }
      order.push_back(std::move(epsilon));
    }
  const std::size_t half = (order.size() + 1) / 2;
  chain_epsilon_[0].assign(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(half));
  chain_epsilon_[1].assign(order.rbegin(), order.rbegin() + static_cast<std::ptrdiff_t>(order.size() - half));
  const auto anchor_start = [&](std::size_t a) {
    return results_[a].design.feasible ? results_[a].design.x : options_.start;
  };
  chain_start_[0] = anchor_start(0);
  chain_start_[1] = anchor_start(k - 1);
}

std::vector<std::size_t> FrontOf(const MultiObjectiveProblem& problem, const std::vector<EvaluatedDesign>& points) {
  std::vector<std::size_t> candidates;
  std::vector<std::vector<double>> m;
  for (std::size_t p = 0; p < points.size(); ++p) {
    if (!points[p].evaluated || !points[p].feasible) continue;
    candidates.push_back(p);
    m.push_back(MinimizationForm(problem, points[p].objectives));
  }
  std::vector<std::size_t> front;
  for (std::size_t i : NonDominated(m)) front.push_back(candidates[i]);
  std::stable_sort(front.begin(), front.end(),
                   [&](std::size_t a, std::size_t b) { return points[a].objectives[0] < points[b].objectives[0]; });
  return front;
}

EpsilonTask PolishTask(const MultiObjectiveProblem& problem, const EvaluatedDesign& point, std::size_t primary) {
  const std::size_t k = problem.NumObjectives();
  if (!point.evaluated || point.objectives.size() != k) throw std::invalid_argument("polish: the point has not been evaluated");
  EpsilonTask task;
  task.primary = primary;
  task.epsilon = point.objectives;
  task.epsilon[primary] = std::numeric_limits<double>::quiet_NaN();
  task.start = point.x;
  return task;
}

bool PolishAccepted(const MultiObjectiveProblem& problem, const EvaluatedDesign& point, const EvaluatedDesign& polished,
                    double feasibility_tolerance) {
  if (!polished.evaluated || !polished.feasible) return false;
  const auto before = MinimizationForm(problem, point.objectives);
  const auto after = MinimizationForm(problem, polished.objectives);
  bool better = false;
  for (std::size_t i = 0; i < before.size(); ++i) {
    const double slack = feasibility_tolerance * problem.Objectives()[i].scale;
    if (after[i] > before[i] + slack) return false;
    if (after[i] < before[i] - slack) better = true;
  }
  // Moving within the slack of every objective is no improvement: the point stays as found.
  return better;
}

std::vector<PolishedPoint> PolishFront(const MultiObjectiveProblem& problem, const std::vector<EvaluatedDesign>& points,
                                       const SolverOptions& solver) {
  std::vector<PolishedPoint> polished;
  for (const auto& point : points) {
    PolishedPoint p;
    p.solve = SolveEpsilonTask(problem, PolishTask(problem, point), solver);
    p.moved = PolishAccepted(problem, point, p.solve.design, solver.feasibility_tolerance);
    p.design = p.moved ? p.solve.design : point;
    polished.push_back(std::move(p));
  }
  return polished;
}

std::vector<EpsilonPoint> RunEpsilonConstraint(const MultiObjectiveProblem& problem, const EpsilonOptions& options,
                                               const SolverOptions& solver) {
  EpsilonConstraintPlan plan(problem, options);
  for (auto tasks = plan.Ask(); !tasks.empty(); tasks = plan.Ask()) {
    std::vector<EpsilonPoint> results;
    for (const auto& task : tasks) results.push_back(SolveEpsilonTask(problem, task, solver));
    plan.Tell(results);
  }
  return plan.Results();
}

}  // namespace clutchopt::optimize
