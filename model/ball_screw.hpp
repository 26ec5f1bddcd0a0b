// Ball screw with Coulomb friction, eqs. (3)-(8) of Liu et al. 2017, and the slider
// kinematics it implies.
//   (3)  Fa = Tmo / rm                               screw tangential force [N]
//   (4)  Fa = Fbs sin αb + FfB cos αb                 screw-side balance
//   (5)  Fm = Fbs cos αb − FfB sin αb                 slider-side balance, Fm slider force [N]
//   (6)-(8) FfB = μBk Fbs sign(ωm) when slipping (|ωm| > e0); stuck: |FfB| ≤ μsk Fbs.
// Eliminating Fbs and FfB while slipping:
//   Tmo = rm Fm tan(αb + atan(σ μ)),  σ = s · sign(Fm),                         (S1)
//   s = +1 when the slider moves forward (engaging, θm rising), −1 backward (releasing).
//   σ = +1: the motor drives the load (power motor → slider), friction adds torque;
//   σ = −1: the load drives the screw, friction subtracts. Friction always opposes the
//   sliding, so when an over-aiding spring makes Fm < 0 the two directions swap roles:
//   engaging then uses tan(αb − atan μ), releasing tan(αb + atan μ).
//   Frictionless: Tmo = rm Fm tan αb.
// Without the angles: with tb = tan αb, computed once from the parameters
// (DeriveScrewParams), the tangent addition formula gives
//   tan(αb ± atan μ) = (tb ± μ) / (1 ∓ μ tb)                                       (S2)
// (μ tb ≤ μsk tb < 1, which Validate requires: no self-locking), two operations instead
// of a tan and an atan for each ratio.
// At Fm = 0 both branches give Tmo = 0, so Tmo is continuous in Fm with a kink there:
// dTmo/dFm = rm tan(αb ± atan μ) on either side. sign(Fm) is exact (no smoothing); a Jet
// gets the derivative of the branch its value lies on (one-sided), and exactly at Fm = 0
// (sign 0) the frictionless slope rm tan αb, which lies between the two one-sided slopes.
// The dynamic model's smooth law regularises sign(Fm) instead (model/screw_friction.hpp,
// friction.force_sign_width); the two agree to 1e-9 where |Fm| > 11 Fw.
// Frictionless power balance Tmo ωm = Fm ẋ gives the slider travel per motor radian
//   k = dx/dθm = rm tan αb   [m/rad]  (used by (14)).
// The screw is back-drivable when μsk < tan αb (paper: 0.10 < 0.159).
#pragma once

#include <cmath>

#include "model/field_info.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

template <class T>
struct BallScrewParams {
  /// αb, lead (bevel) angle of the screw [rad], (0, 1.2].
  T lead_angle{0.158};
  /// rm, acting radius of the motor torque on the screw [m], (0, 0.1].
  T acting_radius{4e-3};
  /// μBk, sliding (kinetic) friction coefficient [1], [0, 1].
  T kinetic_friction{0.09};
  /// μsk, static friction coefficient [1], [0, 1]; must be ≥ μBk.
  T static_friction{0.10};
};

template <class T, class Visitor>
void VisitFields(BallScrewParams<T>& p, Visitor&& visit) {
  visit(p.lead_angle, FieldInfo{"lead_angle", "alpha_b", "rad", 1e-6, 1.2, "screw lead (bevel) angle"});
  visit(p.acting_radius, FieldInfo{"acting_radius", "r_m", "m", 1e-6, 0.1, "acting radius of the motor torque"});
  visit(p.kinetic_friction, FieldInfo{"kinetic_friction", "mu_Bk", "1", 0.0, 1.0, "sliding friction coefficient"});
  visit(p.static_friction, FieldInfo{"static_friction", "mu_sk", "1", 0.0, 1.0, "static friction coefficient"});
}

/// Direction in which the screw slides; with sign(Fm) it decides the sign of friction (S1).
enum class ScrewMotion {
  engaging,      ///< slider moving forward (θm rising): σ = +sign(Fm)
  releasing,     ///< slider moving back (θm falling): σ = −sign(Fm)
  frictionless,  ///< ideal screw, μ = 0
};

/// k = rm tan αb, slider travel per motor radian [m/rad].
template <class T>
T ScrewTravelPerRadian(const BallScrewParams<T>& p) {
  using std::tan;
  return p.acting_radius * tan(p.lead_angle);
}

/// Quantities of the screw that follow from its parameters alone, derived once by
/// DeriveScrewParams for a caller that evaluates the screw at many points (a sweep over
/// the travel, an integration's right-hand sides): the model keeps no state of its own,
/// so the caller holds them beside the parameters they came from.
template <class T>
struct DerivedScrewParams {
  T lead_tangent;        ///< tb = tan αb [1]
  T travel_per_radian;   ///< k = rm tan αb [m/rad] (ScrewTravelPerRadian, bit for bit)
};

template <class T>
DerivedScrewParams<T> DeriveScrewParams(const BallScrewParams<T>& p) {
  using std::tan;
  DerivedScrewParams<T> d;
  d.lead_tangent = tan(p.lead_angle);
  d.travel_per_radian = p.acting_radius * d.lead_tangent;
  return d;
}

/// (S2): tan(αb + atan μ) [1] from tb = tan αb [1], for any friction coefficient μ [1]
/// with μ tb < 1 (negative μ gives tan(αb − atan |μ|)).
template <class T>
T ScrewTorqueRatioFromLeadTangent(const T& lead_tangent, const T& friction_coefficient) {
  return (lead_tangent + friction_coefficient) / (T(1.0) - friction_coefficient * lead_tangent);
}

/// Tmo = rm Fm tan(αb + atan(σ μBk)) [N·m], σ = s · sign(Fm) (S1): motor torque that
/// moves the slider force Fm [N] in the given direction while slipping, from (3)-(8).
/// Friction opposes the sliding whatever the sign of Fm; Fm = 0 gives 0 (see the top for
/// the derivative there).
/// The same from tb = tan αb [1] (DerivedScrewParams), by (S2): no trigonometry.
template <class T>
T MotorTorqueForSliderForceFromLeadTangent(const BallScrewParams<T>& p, const T& lead_tangent, const T& slider_force,
                                           ScrewMotion motion) {
  const double force = ValueOf(slider_force);
  const double direction = motion == ScrewMotion::engaging ? 1.0 : (motion == ScrewMotion::releasing ? -1.0 : 0.0);
  const double sigma = direction * (force > 0.0 ? 1.0 : (force < 0.0 ? -1.0 : 0.0));
  if (sigma > 0.0) return p.acting_radius * slider_force * ScrewTorqueRatioFromLeadTangent(lead_tangent, p.kinetic_friction);
  if (sigma < 0.0) return p.acting_radius * slider_force * ScrewTorqueRatioFromLeadTangent(lead_tangent, T(-p.kinetic_friction));
  return p.acting_radius * slider_force * lead_tangent;
}

template <class T>
T MotorTorqueForSliderForce(const BallScrewParams<T>& p, const T& slider_force, ScrewMotion motion) {
  using std::tan;
  return MotorTorqueForSliderForceFromLeadTangent(p, T(tan(p.lead_angle)), slider_force, motion);
}

/// True when a positive slider load turns the unpowered motor back (μsk < tan αb).
template <class T>
bool IsBackDrivable(const BallScrewParams<T>& p) {
  using std::tan;
  return p.static_friction < tan(p.lead_angle);
}

}  // namespace clutchopt
