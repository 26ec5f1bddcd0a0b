#include "optimize/closed_loop_multi_objective.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace clutchopt::optimize {

namespace {
constexpr const char* kPower = "peak_motor_power_W";
constexpr const char* kT90 = "t90_s";
}  // namespace

std::vector<std::string> ClosedLoopObjectiveQuantities() { return {kPower, kT90}; }

ClosedLoopMultiObjectiveProblem::ClosedLoopMultiObjectiveProblem(const ForceAidedSystem<double>& base, CoDesignSpec spec,
                                                                 std::vector<std::string> objectives)
    : base_(base), spec_(std::move(spec)) {
  if (objectives.size() != 2)
    throw std::invalid_argument("objective: " + std::to_string(objectives.size()) + " given; the closed-loop front takes 2: " +
                                kPower + " and " + kT90);
  if (!((objectives[0] == kPower && objectives[1] == kT90) || (objectives[0] == kT90 && objectives[1] == kPower)))
    throw std::invalid_argument(std::string("objective: the closed-loop front takes ") + kPower + " and " + kT90 + ", each once");
  t90_objective_ = objectives[0] == kT90 ? 0 : 1;
  co_design_ = std::make_unique<CoDesignProblem>(base_, spec_);

  const auto& all = co_design_->Variables();
  variables_.assign(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(co_design_->NumDesignVariables()));
  const auto& rows = co_design_->Constraints();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].group == "peak_power epigraph") power_rows_.push_back(i);
    else if (rows[i].group != "response_time") {
      kept_rows_.push_back(i);
      constraints_.push_back(rows[i]);
    }
  }
  // Typical magnitudes: the start's peak power (the co-design's own scale) and its step window.
  ObjectiveInfo power{kPower, "W", ObjectiveSense::minimize, co_design_->Objective().scale};
  ObjectiveInfo t90{kT90, "s", ObjectiveSense::minimize, spec_.duration - spec_.step_time};
  objectives_ = t90_objective_ == 0 ? std::vector<ObjectiveInfo>{t90, power} : std::vector<ObjectiveInfo>{power, t90};
  piece_counts_ = t90_objective_ == 0 ? std::vector<std::size_t>{1, power_rows_.size()}
                                      : std::vector<std::size_t>{power_rows_.size(), 1};
}

std::vector<double> ClosedLoopMultiObjectiveProblem::StartDesign() const {
  std::vector<double> x;
  for (const auto& v : variables_) x.push_back(v.initial);
  return x;
}

bool ClosedLoopMultiObjectiveProblem::Evaluate(std::span<const double> x, std::span<double> pieces,
                                               std::span<double> constraints, std::span<double> pieces_jacobian,
                                               std::span<double> constraints_jacobian) const {
  if (!pieces_jacobian.empty() || !constraints_jacobian.empty()) return false;  // values only (t90 has no gradient)
  std::vector<double> full(x.begin(), x.end());
  full.push_back(0.0);  // P̂ = 0: the epigraph rows are then −p_s(t_k)
  std::vector<double> g(co_design_->Constraints().size());
  double unused = 0.0;
  if (!co_design_->Evaluate(full, unused, g, {}, {})) return false;
  for (std::size_t i = 0; i < kept_rows_.size(); ++i) constraints[i] = g[kept_rows_[i]];
  double t90 = 0.0;
  for (const auto& figures : co_design_->Figures(x))
    t90 = std::max(t90, std::isfinite(figures.t90_s) ? figures.t90_s : spec_.duration - spec_.step_time);
  const std::size_t power_first = t90_objective_ == 0 ? 1 : 0;
  pieces[t90_objective_ == 0 ? 0 : power_rows_.size()] = t90;
  for (std::size_t r = 0; r < power_rows_.size(); ++r) pieces[power_first + r] = -g[power_rows_[r]];
  return true;
}

EpsilonPoint SolveClosedLoopEpsilon(const ClosedLoopMultiObjectiveProblem& problem, double t90_max,
                                    const std::vector<double>& start, const SolverOptions& options) {
  const auto begin = std::chrono::steady_clock::now();
  EpsilonPoint point;
  try {
    CoDesignSpec spec = problem.spec();
    spec.response_time_max = t90_max;
    const CoDesignProblem single(problem.base(), spec);
    SolverOptions o = options;
    o.start = start;
    o.start.push_back(0.0);
    single.CompleteStart(o.start);  // P̂ at the start: its peak power
    o.record_history = false;
    point = EpsilonPointOf(problem, Solve(single, o), options.feasibility_tolerance);
  } catch (const SolveStopped&) {  // the caller's stop, not a failed point
    throw;
  } catch (const std::exception& error) {
    point.design = EvaluateDesign(problem, start, options.feasibility_tolerance);
    point.status = std::string("failed: ") + error.what();
  }
  point.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return point;
}

}  // namespace clutchopt::optimize
