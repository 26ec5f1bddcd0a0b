// Lever geometry and kinematics, eqs. (9)-(10), (14), (17) of Liu et al. 2017 (Fig. 6).
// Pivot O; slider contact A (|OA| = l); piston C (|OC| = l1); spring attachment B
// (|OB| = l0); fixed spring pivot D (|OD| = l2). θ lever angle, 0 = clutch fully open.
//   (14)  tan θ = k θm / l,    k = rm tan αb         (slider travel k θm along a line at l)
//   (17)  lp = l1 tan θ                               piston travel [m]
// so lp = (l1 k / l) θm is exactly linear in θm (0.2124 mm/rad with Table 3).
//   (9)   Fq = Fm / cos θ                             slider-lever contact force [N]
//   (10)  I θ'' = Fq l / cos θ + Fs l2 sin α − Fc l1 − c θ'
// Virtual work: the slider force Fm moves through k dθm = l dθ / cos²θ, so its moment
// is Fm l / cos²θ = Fq l / cos θ, as (9)-(10) state. The piston moves dlp = l1 dθ / cos²θ,
// so the virtual-work moment of Fc is Fc l1 / cos²θ, not the printed Fc l1 (1.6 % apart
// at 7.6 mm). PistonArmModel selects the arm; the paper's l1 is the default.
// Without θ: (14) and (17) give t = tan θ directly (t = k θm / l = lp / l1), and for
// |θ| < π/2 every function of θ the model needs follows from t algebraically:
//   cos²θ = 1 / (1 + t²),  cos θ = 1 / √(1 + t²),  sin θ = t cos θ                   (T1)
// so a caller that starts from θm or lp needs neither atan nor tan, cos or sin (only an
// output that is θ itself needs atan t).
#pragma once

#include <cmath>

#include "model/field_info.hpp"

namespace clutchopt {

template <class T>
struct LeverParams {
  /// l = |OA|, slider-contact arm [m], (0, 1].
  T slider_arm{0.18};
  /// l1 = |OC|, piston arm [m], (0, 1].
  T piston_arm{0.060};
  /// l2 = |OD|, distance from the lever pivot to the fixed spring pivot [m], (0, 1].
  T spring_pivot_distance{0.070};
  /// l0 = |OB|, spring attachment arm on the lever [m], (0, 1); must be < l2.
  T spring_attachment_arm{0.030};
  /// I, lever inertia about O [kg·m²], (0, 1].
  T inertia{0.002};
  /// c, lever rotary damping [N·m·s/rad], [0, 100].
  T damping{0.1};
};

template <class T, class Visitor>
void VisitFields(LeverParams<T>& p, Visitor&& visit) {
  visit(p.slider_arm, FieldInfo{"slider_arm", "l", "m", 1e-4, 1.0, "|OA|, slider contact arm"});
  visit(p.piston_arm, FieldInfo{"piston_arm", "l1", "m", 1e-4, 1.0, "|OC|, piston arm"});
  visit(p.spring_pivot_distance, FieldInfo{"spring_pivot_distance", "l2", "m", 1e-4, 1.0, "|OD|, lever pivot to spring pivot"});
  visit(p.spring_attachment_arm, FieldInfo{"spring_attachment_arm", "l0", "m", 1e-4, 1.0, "|OB|, spring attachment arm (< l2)"});
  visit(p.inertia, FieldInfo{"inertia", "I", "kg*m^2", 1e-9, 1.0, "lever inertia about the pivot O"});
  visit(p.damping, FieldInfo{"damping", "c", "N*m*s/rad", 0.0, 100.0, "lever rotary damping"});
}

/// Which moment arm the piston force Fc has about O (see the header comment).
enum class PistonArmModel {
  as_printed,    ///< Fc l1, eq. (10) as printed (default)
  virtual_work,  ///< Fc l1 / cos²θ, consistent with lp = l1 tan θ
};

/// (14): tan θ = k θm / l [1] from the motor angle θm [rad]; k = screw travel per radian
/// [m/rad]. With (17), lp = l1 tan θ: the piston travel without θ itself.
template <class T>
T LeverTangentFromMotorAngle(const LeverParams<T>& p, const T& travel_per_radian, const T& motor_angle) {
  return travel_per_radian * motor_angle / p.slider_arm;
}

/// Inverse of (14): θm = l t / k [rad] from t = tan θ [1]; k = screw travel per radian [m/rad].
template <class T>
T MotorAngleFromLeverTangent(const LeverParams<T>& p, const T& travel_per_radian, const T& lever_tangent) {
  return p.slider_arm * lever_tangent / travel_per_radian;
}

/// Inverse of (17): t = tan θ = lp / l1 [1] from the piston travel lp [m].
template <class T>
T LeverTangentFromPistonTravel(const LeverParams<T>& p, const T& piston_travel) {
  return piston_travel / p.piston_arm;
}

/// (17): lp = l1 t [m] from t = tan θ [1].
template <class T>
T PistonTravelFromLeverTangent(const LeverParams<T>& p, const T& lever_tangent) {
  return p.piston_arm * lever_tangent;
}

/// cos θ, sin θ and cos²θ of a lever angle |θ| < π/2 [1], from its tangent by (T1).
template <class T>
struct LeverAngleFunctions {
  T tangent;         ///< t = tan θ [1]
  T cosine;          ///< cos θ = 1 / √(1 + t²) [1]
  T sine;            ///< sin θ = t cos θ [1]
  T cosine_squared;  ///< cos²θ = 1 / (1 + t²) [1]
};

/// (T1): one division and one square root instead of a sincos (and a tan to reach t).
template <class T>
LeverAngleFunctions<T> LeverAngleFunctionsFromTangent(const T& lever_tangent) {
  using std::sqrt;
  LeverAngleFunctions<T> f;
  f.tangent = lever_tangent;
  const T secant_squared = T(1.0) + lever_tangent * lever_tangent;  // 1 / cos²θ
  f.cosine_squared = T(1.0) / secant_squared;
  f.cosine = T(1.0) / sqrt(secant_squared);
  f.sine = lever_tangent * f.cosine;
  return f;
}

/// (14): θ [rad] from the motor angle θm [rad]; k = screw travel per radian [m/rad].
template <class T>
T LeverAngleFromMotorAngle(const LeverParams<T>& p, const T& travel_per_radian, const T& motor_angle) {
  using std::atan;
  return atan(LeverTangentFromMotorAngle(p, travel_per_radian, motor_angle));
}

/// Inverse of (14): θm [rad] from θ [rad].
template <class T>
T MotorAngleFromLeverAngle(const LeverParams<T>& p, const T& travel_per_radian, const T& lever_angle) {
  using std::tan;
  return p.slider_arm * tan(lever_angle) / travel_per_radian;
}

/// (17): piston travel lp [m] from θ [rad].
template <class T>
T PistonTravelFromLeverAngle(const LeverParams<T>& p, const T& lever_angle) {
  using std::tan;
  return p.piston_arm * tan(lever_angle);
}

/// Inverse of (17): θ [rad] from lp [m].
template <class T>
T LeverAngleFromPistonTravel(const LeverParams<T>& p, const T& piston_travel) {
  using std::atan;
  return atan(piston_travel / p.piston_arm);
}

/// J = dθ/dθm = (k / l) cos²θ [1], the transmission ratio of (14).
template <class T>
T LeverAnglePerMotorAngle(const LeverParams<T>& p, const T& travel_per_radian, const T& lever_angle) {
  using std::cos;
  const T c = cos(lever_angle);
  return travel_per_radian / p.slider_arm * c * c;
}

/// Moment arm of the piston force about O [m] for the chosen PistonArmModel.
template <class T>
T PistonMomentArm(const LeverParams<T>& p, PistonArmModel model, const T& lever_angle) {
  using std::cos;
  if (model == PistonArmModel::virtual_work) {
    const T c = cos(lever_angle);
    return p.piston_arm / (c * c);
  }
  return p.piston_arm;
}

/// Moment arm of the piston force about O [m] from cos²θ [1] (PistonMomentArm without θ).
template <class T>
T PistonMomentArmFromCosineSquared(const LeverParams<T>& p, PistonArmModel model, const T& lever_cosine_squared) {
  if (model == PistonArmModel::virtual_work) return p.piston_arm / lever_cosine_squared;
  return p.piston_arm;
}

/// Moment of the slider force Fm [N] about O [N·m]: Fm l / cos²θ, from (9)-(10).
template <class T>
T SliderMoment(const LeverParams<T>& p, const T& slider_force, const T& lever_angle) {
  using std::cos;
  const T c = cos(lever_angle);
  return slider_force * p.slider_arm / (c * c);
}

}  // namespace clutchopt
