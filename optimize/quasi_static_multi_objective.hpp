// The quasi-static design problem (Problem 1, optimize/quasi_static_design.hpp) with two or
// three objectives, as a MultiObjectiveProblem (optimize/multi_objective.hpp). Same design
// variables, bounds and constraints as the single-objective problem; each objective is one
// of the quantities that problem knows, with its pieces:
//   peak_motor_torque_engaging_Nm   max_k |Tmo_eng(lp_k)| over the travel grid [0, lp*]   (minimise)
//                                   pieces +Tmo_eng(lp_k) and −Tmo_eng(lp_k)
//   peak_motor_current_engaging_A   max_k |i_eng(lp_k)|, likewise                         (minimise)
//   min_fail_safe_margin_N          min_k (Fc − Fseq)(lp_k), lp_k ≥ travel_from           (maximise)
//   cycle_energy_J                  motor energy of one engage-release cycle (one piece)
//   aiding_force_at_target_N        Fa at lp* (one piece)
//   spring_preload_N                Fp, the spring's size (one piece)
//   lever_length_m                  l = |OA|, the lever's packaging length (one piece)
// The pieces are rows of one QuasiStaticDesignProblem built with the study's constraints
// plus one helper constraint per objective (its bound is never used), so values and exact
// Jet derivatives come from the same code as the single-objective problem; cycle energy is
// that problem's objective.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "optimize/multi_objective.hpp"
#include "optimize/quasi_static_design.hpp"

namespace clutchopt::optimize {

struct QuasiStaticObjectiveChoice {
  std::string quantity;           ///< one of QuasiStaticObjectiveQuantities()
  ObjectiveSense sense = ObjectiveSense::minimize;
  double travel_from = 0.0;       ///< min_fail_safe_margin_N: smallest piston travel checked [m]
};

/// The objective quantities above, in that order.
std::vector<std::string> QuasiStaticObjectiveQuantities();
/// The senses a quantity allows: "minimize", "maximize" or "either" (peaks only minimise,
/// least margins only maximise: the others would not be a max of smooth pieces).
std::string AllowedSense(const std::string& quantity);
/// The model quantity an objective is made of ("fail_safe_margin_N", "spring.preload", ...):
/// a constraint on it would bound the objective itself.
std::string UnderlyingQuantity(const std::string& quantity);
/// Unit of an objective quantity ("N*m", "N", "J", "m", "A").
std::string ObjectiveUnit(const std::string& quantity);

struct QuasiStaticMultiObjectiveSpec {
  std::vector<DesignVariableSpec> variables;
  std::vector<QuasiStaticConstraintSpec> constraints;
  std::vector<QuasiStaticObjectiveChoice> objectives;  ///< 2 or 3
  double target_normal_force = 3000.0;                 ///< [N]
  int travel_points = 41;
};

class QuasiStaticMultiObjectiveProblem : public DescribedMultiObjectiveProblem {
 public:
  /// Throws std::invalid_argument naming the bad field.
  QuasiStaticMultiObjectiveProblem(const ActuatorParams<double>& base, QuasiStaticMultiObjectiveSpec spec);
  bool Evaluate(std::span<const double> x, std::span<double> pieces, std::span<double> constraints,
                std::span<double> pieces_jacobian, std::span<double> constraints_jacobian) const override;
  /// The start design (the base parameters, or each variable's `initial`), clamped to the bounds.
  std::vector<double> StartDesign() const;
  /// The model parameters at x.
  ActuatorParams<double> ParamsAt(std::span<const double> x) const { return inner_->ParamsAt(x); }
  const QuasiStaticMultiObjectiveSpec& spec() const { return spec_; }

 private:
  /// Where objective i's pieces come from: rows [first, first + count) of the inner
  /// constraints, doubled with opposite sign for a peak, or the inner objective.
  struct Source {
    bool inner_objective = false;
    bool absolute = false;  ///< pieces +row and −row
    std::size_t first = 0, count = 0;
  };
  QuasiStaticMultiObjectiveSpec spec_;
  std::unique_ptr<QuasiStaticDesignProblem> inner_;
  std::size_t own_rows_ = 0;  ///< inner rows of the study's constraints (the first rows)
  std::vector<Source> sources_;
};

}  // namespace clutchopt::optimize
