// Multi-objective problems and what is computed on their fronts.
//
// A MultiObjectiveProblem has design variables x ∈ [lower, upper] (physical units), the
// inequality constraints of optimize/problem.hpp, and k = 2 or 3 objectives f_1..f_k, each
// minimised or maximised. Every objective is given as a set of smooth pieces p_i,r(x):
//   f_i(x) = max_r p_i,r(x)   (minimise: a peak over the travel, or one piece)
//   f_i(x) = min_r p_i,r(x)   (maximise: a least margin over the travel, or one piece)
// so that each objective is exactly representable for gradient solvers: bounded by ε it is
// the smooth constraints p_i,r ≤ ε (≥ ε), minimised it is an epigraph variable t with
// t ≥ p_i,r (t ≤ p_i,r) (optimize/epsilon_constraint.hpp).
//
// Minimisation form: m_i = f_i (minimise) or −f_i (maximise); everything below that compares
// points (dominance, hypervolume, knee) works on m.
//   a dominates b  ⇔  m_i(a) ≤ m_i(b) for all i and m_i(a) < m_i(b) for some i
//   hypervolume    = Lebesgue measure of ∪_points [m, reference] (pagmo::hypervolume)
//   knee           = argmin Σ_i (m_i − ideal_i)/(nadir_i − ideal_i) over the front, i.e. the
//                    point farthest below the hyperplane through the normalised extremes
//                    (e_i = 1 on every axis but one; Das 1999's "normal boundary" knee for k = 2).
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "optimize/problem.hpp"

namespace clutchopt::optimize {

/// Most objectives a front may have.
inline constexpr std::size_t kMaxObjectives = 3;

class MultiObjectiveProblem {
 public:
  virtual ~MultiObjectiveProblem() = default;
  /// Design variables only (no auxiliary ones).
  virtual const std::vector<VariableInfo>& Variables() const = 0;
  virtual const std::vector<ConstraintInfo>& Constraints() const = 0;
  /// One per objective; `scale` is its typical magnitude [unit], > 0.
  virtual const std::vector<ObjectiveInfo>& Objectives() const = 0;
  /// Number of pieces of each objective (≥ 1 each), in Objectives() order.
  virtual const std::vector<std::size_t>& PieceCounts() const = 0;

  /// Pieces (all objectives' pieces, concatenated in objective order, physical units) and
  /// constraints g at x. Non-empty jacobians (row-major, n columns) receive d pieces/dx and
  /// dg/dx. Returns false when the model cannot be evaluated at x.
  virtual bool Evaluate(std::span<const double> x, std::span<double> pieces, std::span<double> constraints,
                        std::span<double> pieces_jacobian, std::span<double> constraints_jacobian) const = 0;

  std::size_t NumVariables() const { return Variables().size(); }
  std::size_t NumObjectives() const { return Objectives().size(); }
  std::size_t NumPieces() const;
  /// Index of the first piece of objective i.
  std::size_t FirstPiece(std::size_t objective) const;
};

/// A MultiObjectiveProblem whose variables, constraints, objectives and piece counts are
/// fixed when it is built: the derived constructor fills the four members, which the
/// accessors return (as DescribedProblem does for one objective).
class DescribedMultiObjectiveProblem : public MultiObjectiveProblem {
 public:
  const std::vector<VariableInfo>& Variables() const override { return variables_; }
  const std::vector<ConstraintInfo>& Constraints() const override { return constraints_; }
  const std::vector<ObjectiveInfo>& Objectives() const override { return objectives_; }
  const std::vector<std::size_t>& PieceCounts() const override { return piece_counts_; }

 protected:
  std::vector<VariableInfo> variables_;
  std::vector<ConstraintInfo> constraints_;
  std::vector<ObjectiveInfo> objectives_;
  std::vector<std::size_t> piece_counts_;
};

/// 1 for a minimised objective, −1 for a maximised one (m = sign · f).
double MinimizationSign(const ObjectiveInfo& objective);

/// f_i from the pieces (max or min per objective).
std::vector<double> ObjectiveValues(const MultiObjectiveProblem& problem, std::span<const double> pieces);

/// One design, evaluated without derivatives.
struct EvaluatedDesign {
  std::vector<double> x;           ///< design vector [units of the variables]
  bool evaluated = false;          ///< false: the model failed at x
  std::vector<double> objectives;  ///< f_i [units of the objectives]
  std::vector<double> constraints; ///< g_i [units of the constraints]
  double violation = 0.0;          ///< Σ_i max(0, c_i), c_i the scaled violation form (problem.hpp); ∞ when not evaluated
  bool feasible = false;           ///< every c_i ≤ feasibility tolerance
};

EvaluatedDesign EvaluateDesign(const MultiObjectiveProblem& problem, std::span<const double> x,
                               double feasibility_tolerance);

/// The objectives of a design in minimisation form.
std::vector<double> MinimizationForm(const MultiObjectiveProblem& problem, std::span<const double> objectives);

/// True when a dominates b (minimisation form).
bool Dominates(std::span<const double> a, std::span<const double> b);

/// Indices of the points that no other point dominates, in input order; of identical points
/// the first only. Points in minimisation form.
std::vector<std::size_t> NonDominated(const std::vector<std::vector<double>>& points);

/// Hypervolume of the points (minimisation form) against `reference`, by pagmo::hypervolume;
/// points not strictly better than the reference in every objective contribute nothing.
double Hypervolume(const std::vector<std::vector<double>>& points, std::span<const double> reference);

/// The knee of a front (minimisation form, non-dominated points) as defined above; nullopt
/// for an empty front. A front whose extremes coincide in an objective uses 1 for its range.
std::optional<std::size_t> KneePoint(const std::vector<std::vector<double>>& front);

/// Componentwise least and greatest values.
std::vector<double> IdealPoint(const std::vector<std::vector<double>>& points);
std::vector<double> NadirPoint(const std::vector<std::vector<double>>& points);

}  // namespace clutchopt::optimize
