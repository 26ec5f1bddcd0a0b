#include "optimize/multi_objective.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <pagmo/utils/hypervolume.hpp>

namespace clutchopt::optimize {

std::size_t MultiObjectiveProblem::NumPieces() const {
  const auto& counts = PieceCounts();
  return std::accumulate(counts.begin(), counts.end(), std::size_t{0});
}

std::size_t MultiObjectiveProblem::FirstPiece(std::size_t objective) const {
  const auto& counts = PieceCounts();
  return std::accumulate(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(objective), std::size_t{0});
}

double MinimizationSign(const ObjectiveInfo& objective) {
  return objective.sense == ObjectiveSense::minimize ? 1.0 : -1.0;
}

std::vector<double> ObjectiveValues(const MultiObjectiveProblem& problem, std::span<const double> pieces) {
  const auto& objectives = problem.Objectives();
  const auto& counts = problem.PieceCounts();
  std::vector<double> values(objectives.size());
  std::size_t first = 0;
  for (std::size_t i = 0; i < objectives.size(); ++i) {
    const auto begin = pieces.begin() + static_cast<std::ptrdiff_t>(first);
    const auto end = begin + static_cast<std::ptrdiff_t>(counts[i]);
    values[i] = objectives[i].sense == ObjectiveSense::minimize ? *std::max_element(begin, end) : *std::min_element(begin, end);
    first += counts[i];
  }
  return values;
}

EvaluatedDesign EvaluateDesign(const MultiObjectiveProblem& problem, std::span<const double> x, double feasibility_tolerance) {
  EvaluatedDesign design;
  design.x.assign(x.begin(), x.end());
  std::vector<double> pieces(problem.NumPieces());
  design.constraints.assign(problem.Constraints().size(), 0.0);
  bool ok = false;
  try {
    ok = problem.Evaluate(x, pieces, design.constraints, {}, {});
  } catch (const std::exception&) {
    ok = false;
  }
  for (double p : pieces) ok = ok && std::isfinite(p);
  for (double g : design.constraints) ok = ok && std::isfinite(g);
  if (!ok) {
    design.violation = std::numeric_limits<double>::infinity();
    return design;
  }
  design.evaluated = true;
  design.objectives = ObjectiveValues(problem, pieces);
  design.feasible = true;
  for (std::size_t i = 0; i < design.constraints.size(); ++i) {
    const double c = ScaledViolationForm(problem.Constraints()[i], design.constraints[i]);
    if (c > 0.0) design.violation += c;
    if (c > feasibility_tolerance) design.feasible = false;
  }
  return design;
}

std::vector<double> MinimizationForm(const MultiObjectiveProblem& problem, std::span<const double> objectives) {
  std::vector<double> m(objectives.size());
  for (std::size_t i = 0; i < objectives.size(); ++i) m[i] = MinimizationSign(problem.Objectives()[i]) * objectives[i];
  return m;
}

bool Dominates(std::span<const double> a, std::span<const double> b) {
  bool better = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] > b[i]) return false;
    if (a[i] < b[i]) better = true;
  }
  return better;
}

std::vector<std::size_t> NonDominated(const std::vector<std::vector<double>>& points) {
  // O(N²) pairwise: fronts here hold at most a few hundred points.
  std::vector<std::size_t> kept;
  for (std::size_t a = 0; a < points.size(); ++a) {
    bool dominated = false;
    for (std::size_t b = 0; b < points.size() && !dominated; ++b) {
      if (b == a) continue;
      if (Dominates(points[b], points[a])) dominated = true;
      else if (b < a && points[b] == points[a]) dominated = true;  // a duplicate of an earlier point
    }
    if (!dominated) kept.push_back(a);
  }
  return kept;
}

double Hypervolume(const std::vector<std::vector<double>>& points, std::span<const double> reference) {
  std::vector<pagmo::vector_double> inside;
  for (const auto& p : points) {
    if (p.size() != reference.size()) throw std::invalid_argument("Hypervolume: a point has the wrong dimension");
    bool strictly = true;
    for (std::size_t i = 0; i < p.size(); ++i) strictly = strictly && p[i] < reference[i];
    if (strictly) inside.push_back(p);
  }
  if (inside.empty()) return 0.0;
  const pagmo::hypervolume hv(inside, true);
  return hv.compute(pagmo::vector_double(reference.begin(), reference.end()));
}

namespace {

// Component by component, the value `pick` prefers over every point (min or max).
template <class Pick>
std::vector<double> ComponentwiseExtreme(const std::vector<std::vector<double>>& points, Pick pick) {
  if (points.empty()) return {};
  std::vector<double> extreme = points.front();
  for (const auto& p : points)
    for (std::size_t i = 0; i < p.size(); ++i) extreme[i] = pick(extreme[i], p[i]);
  return extreme;
}

}  // namespace

std::vector<double> IdealPoint(const std::vector<std::vector<double>>& points) {
  return ComponentwiseExtreme(points, [](double a, double b) { return std::min(a, b); });
}

std::vector<double> NadirPoint(const std::vector<std::vector<double>>& points) {
  return ComponentwiseExtreme(points, [](double a, double b) { return std::max(a, b); });
}

std::optional<std::size_t> KneePoint(const std::vector<std::vector<double>>& front) {
  if (front.empty()) return std::nullopt;
  const auto ideal = IdealPoint(front);
  const auto nadir = NadirPoint(front);
  std::optional<std::size_t> best;
  double best_sum = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < front.size(); ++k) {
    double sum = 0.0;
    for (std::size_t i = 0; i < ideal.size(); ++i) {
      const double range = nadir[i] > ideal[i] ? nadir[i] - ideal[i] : 1.0;
      sum += (front[k][i] - ideal[i]) / range;
    }
    if (sum < best_sum) {
      best_sum = sum;
      best = k;
    }
  }
  return best;
}

}  // namespace clutchopt::optimize
