// Problem 1 and its kin: design of the force-aided actuator on the quasi-static model
// (model/quasi_static.hpp, eqs. (11)-(17), (33)-(35)), as an optimize::Problem.
//
// Design variables: any scalar model parameter by its full name ("spring.preload"),
// with bounds, scale and start. The engagement travel is the piston travel
// lp ∈ [0, lp*], lp* = the travel where Fn = target (inverse of (16)), discretised at
// `travel_points` equally spaced points lp_k = u_k lp*; θ_k = atan(lp_k / l1) (17).
// Constraints, each g ≥ bound or g ≤ bound:
//   over_travel  a quasi-static output at every grid point with lp_k ≥ travel_from
//                (the point set is fixed from the start design's lp*);
//   at_target    a quasi-static output at lp*;
//   design       a design quantity: a parameter, or
//                spring.preload_deflection_m = Fp / Ks,  spring.open_length_m = l2 − l0,
//                spring.stroke_m = ls(θ*) − ls(0),  lever.slider_minus_piston_arm_m = l − l1,
//                lever.l0_over_l2_1 = l0 / l2.
// Objectives:
//   peak_abs      min max_k |q_k| over the travel, exactly, by the epigraph form: an
//                 auxiliary variable t ("peak_bound") with t − q_k ≥ 0 and t + q_k ≥ 0;
//   at_target     min or max of q at lp*;
//   cycle_energy  mechanical energy the motor supplies in one engage-release cycle,
//                 W = ∫ [Tmo_eng]+ dθm + ∫ [−Tmo_rel]+ dθm over [0, θm*] (trapezoid on the grid;
//                 released work is not recovered). [x]+ is smoothed for gradients as
//                 ½(x + sqrt(x² + w²)) with the named width w = energy_smoothing_torque [N·m];
//                 Figures() reports the exact max(x, 0) form.
#pragma once

#include <functional>
#include <span>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/quasi_static.hpp"
#include "optimize/problem.hpp"

namespace clutchopt::optimize {

enum class ConstraintLocation { over_travel, at_target, design };

struct QuasiStaticConstraintSpec {
  std::string name;      ///< e.g. "fail_safe"
  std::string quantity;  ///< quasi-static output (e.g. "fail_safe_margin_N") or design quantity
  ConstraintLocation location = ConstraintLocation::over_travel;
  ConstraintSense sense = ConstraintSense::at_least;
  double bound = 0.0;        ///< [unit of the quantity]
  double scale = 0.0;        ///< 0: max(|bound|, largest |value| at the start design), or 1
  double travel_from = 0.0;  ///< over_travel only: smallest piston travel checked [m]
};

enum class ObjectiveMeasure { peak_abs, at_target, cycle_energy };

struct QuasiStaticObjectiveSpec {
  std::string quantity = "motor_torque_engaging_Nm";  ///< peak_abs / at_target: the output
  ObjectiveMeasure measure = ObjectiveMeasure::peak_abs;
  ObjectiveSense sense = ObjectiveSense::minimize;
  double scale = 0.0;                     ///< 0: |objective at the start design|, or 1
  double energy_smoothing_torque = 1e-3;  ///< w [N·m] of the smooth positive part (cycle_energy)
};

struct QuasiStaticDesignSpec {
  std::vector<DesignVariableSpec> variables;
  std::vector<QuasiStaticConstraintSpec> constraints;
  QuasiStaticObjectiveSpec objective;
  double target_normal_force = 3000.0;  ///< Fn at the end of the engagement travel [N], > 0
  int travel_points = 41;               ///< grid points over [0, lp*], ≥ 3
};

/// Whether a diaphragm.* parameter is among the design `variables`: then the normal force the
/// diaphragm reaches within its valid travel varies by design, and QuasiStaticDesignProblem
/// adds the constraint kTargetWithinValidTravel to every design; otherwise the reach is the
/// base design's for every design, and QuasiStaticDesignProblem refuses a target beyond it.
bool VariesDiaphragm(const std::vector<DesignVariableSpec>& variables);

/// The group of the constraint lp* <= diaphragm.valid_travel_max [m] (written
/// valid_travel_max - lp* >= 0, scale: the base design's valid_travel_max), lp* the piston
/// travel where Fn (16) = target_normal_force: the target is reached where the laws (15),
/// (16) hold, not on their extrapolation. Present only when VariesDiaphragm.
inline constexpr const char* kTargetWithinValidTravel = "target_within_valid_travel";

/// Key quasi-static figures of one design, for before/after tables.
struct DesignFigures {
  double piston_travel_at_target_m = 0.0;
  double motor_angle_at_target_rad = 0.0;
  double peak_motor_torque_engaging_Nm = 0.0;   ///< max_k |Tmo_eng|
  double peak_motor_current_engaging_A = 0.0;   ///< max_k |i_eng|
  double motor_torque_at_target_Nm = 0.0;
  double motor_current_at_target_A = 0.0;
  double cycle_energy_J = 0.0;                  ///< exact positive parts
  double aiding_force_at_target_N = 0.0;
  double torque_saving_at_target_1 = 0.0;
  double min_fail_safe_margin_N = 0.0;          ///< min (Fc − Fseq) over lp ∈ [kiss point, lp*], exact (MinimumFailSafeMargin)
  double min_fail_safe_margin_travel_m = 0.0;   ///< the piston travel lp where it occurs [m]
  double min_spring_force_N = 0.0;              ///< min Fs over the travel
};

/// The least value of a quasi-static quantity over a piston-travel interval and where it
/// occurs.
struct TravelMinimum {
  double value = 0.0;            ///< [unit of the quantity]
  double piston_travel_m = 0.0;  ///< lp where it occurs [m]
};

/// The exact minimum of q(lp) = quantity(EvaluateQuasiStaticAt the piston travel lp) over
/// [travel_begin, travel_end] [m], both ends included: a sweep of `sweep_points` equally
/// spaced travels (ends exact) finds the candidate brackets (every interior local minimum
/// of the sweep, and the first and last interval), Brent's method
/// (boost::math::tools::brent_find_minima) refines each, and the least of the refined
/// minima and the end values is returned. Exact unless q has two minima closer together
/// than the sweep's spacing. A maximum is the minimum of −q.
TravelMinimum MinimumOverTravel(const ActuatorParams<double>& params,
                                const std::function<double(const QuasiStaticPoint<double>&)>& quantity,
                                double travel_begin, double travel_end, int sweep_points = 401);

/// MinimumOverTravel of the fail-safe margin m = Fc − Fseq [N].
TravelMinimum MinimumFailSafeMargin(const ActuatorParams<double>& params, double travel_begin, double travel_end,
                                    int sweep_points = 401);

/// The figures of `params` on a 401-point grid over the engagement travel [0, lp*], lp*
/// the travel where Fn = target_normal_force [N]; min_fail_safe_margin_N is the exact
/// minimum over [kiss point, lp*] (MinimumFailSafeMargin), not the grid's.
DesignFigures EvaluateDesignFigures(const ActuatorParams<double>& params, double target_normal_force);

/// Names accepted as `design` constraint quantities besides the parameter names.
std::vector<std::string> DerivedDesignQuantityNames();

class QuasiStaticDesignProblem : public DescribedProblem {
 public:
  /// Throws std::invalid_argument naming the bad field (unknown names, empty ranges, a
  /// target_normal_force beyond the base design's reach (OperatingReachError) when no
  /// diaphragm parameter varies: VariesDiaphragm). When one varies, the constraint after the
  /// objective's epigraph rows (the first, without them) is kTargetWithinValidTravel.
  QuasiStaticDesignProblem(const ActuatorParams<double>& base, QuasiStaticDesignSpec spec);

  /// Derivatives by the narrowest Jet that holds every variable: 8 dual parts for up to
  /// 8 variables (Problem 1 has 7), else kMaxJetVariables = 16 (a Jet's cost grows with
  /// its width, not with the number of variables seeded).
  bool Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                std::span<double> objective_gradient, std::span<double> jacobian) const override;
  /// Evaluate with a Jet of exactly `jet_width` dual parts (8 or 16; for benchmarks).
  bool EvaluateWithJetWidth(int jet_width, std::span<const double> x, double& objective, std::span<double> constraints,
                            std::span<double> objective_gradient, std::span<double> jacobian) const;
  void CompleteStart(std::span<double> x) const override;

  /// The model parameters at design vector x (auxiliary variables ignored).
  ActuatorParams<double> ParamsAt(std::span<const double> x) const;
  /// The design vector of a parameter set (auxiliary variables completed).
  std::vector<double> DesignOf(const ActuatorParams<double>& params) const;
  DesignFigures Figures(const ActuatorParams<double>& params) const;
  const QuasiStaticDesignSpec& spec() const { return spec_; }
  /// Piston travel of each grid point as a fraction of lp* [1].
  const std::vector<double>& travel_fractions() const { return fractions_; }

  /// Scalar-generic evaluation (T = double, ceres::Jet<double, 8> or GradientJet).
  template <class T>
  bool Compute(std::span<const T> x, T& objective, std::span<T> constraints) const;

 private:
  struct ConstraintPlan {
    std::size_t spec_index;
    int output_index;      ///< quasi-static output index (−1: design quantity)
    int parameter_index;   ///< parameter visiting index for a parameter design quantity (−1 otherwise)
    std::string derived;   ///< derived design quantity name
    std::vector<std::size_t> points;  ///< grid points (over_travel) or {last} (at_target)
  };
  ActuatorParams<double> base_;
  QuasiStaticDesignSpec spec_;
  std::vector<int> parameter_index_;  ///< per design variable: index in VisitFields order
  int objective_output_ = -1;
  bool epigraph_ = false;
  bool varies_diaphragm_ = false;  ///< VariesDiaphragm(spec_.variables): the reach row is added
  std::vector<double> fractions_;
  std::vector<ConstraintPlan> plans_;
};

}  // namespace clutchopt::optimize
