// Ball screw with Coulomb friction, eqs. (3)-(8) of Liu et al. 2017, and the slider
// kinematics it implies.
//   (3)  Fa = Tmo / rm                               screw tangential force [N]
//   (4)  Fa = Fbs sin αb + FfB cos αb                 screw-side balance
//   (5)  Fm = Fbs cos αb − FfB sin αb                 slider-side balance, Fm slider force [N]
//   (6)-(8) FfB = μBk Fbs sign(ωm) when slipping (|ωm| > e0); stuck: |FfB| ≤ μsk Fbs.
// Eliminating Fbs and FfB while slipping:
//   Tmo = rm Fm tan(αb + atan(σ μ)),  σ = +1 when the motor drives the load (engaging,
//   power flows motor → slider), σ = −1 when the load back-drives the screw (releasing
//   under a positive Fm); frictionless: Tmo = rm Fm tan αb.
// Frictionless power balance Tmo ωm = Fm ẋ gives the slider travel per motor radian
//   k = dx/dθm = rm tan αb   [m/rad]  (used by (14)).
// The screw is back-drivable when μsk < tan αb (paper: 0.10 < 0.159).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "model/field_info.hpp"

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

/// Direction of power flow through the screw, which decides the sign of friction.
enum class ScrewMotion {
  engaging,      ///< motor drives the load forward: friction adds to the torque, σ = +1
  releasing,     ///< load back-drives the screw: friction subtracts, σ = −1
  frictionless,  ///< ideal screw, μ = 0
};

/// k = rm tan αb, slider travel per motor radian [m/rad].
template <class T>
T ScrewTravelPerRadian(const BallScrewParams<T>& p) {
  using std::tan;
  return p.acting_radius * tan(p.lead_angle);
}

/// tan αb [1]. For T = double the last lead angle and its tangent are remembered per
/// thread (compared bit for bit, so the value is exactly tan αb): the dynamics ask for it
/// at every right-hand side with the same αb (a double right-hand side 92 → 79 ns with
/// it). A Jet's αb may carry derivatives: computed every time.
template <class T>
T LeadTangent(const BallScrewParams<T>& p) {
  using std::tan;
  if constexpr (std::is_same_v<T, double>) {
    thread_local std::uint64_t remembered_angle =
        std::bit_cast<std::uint64_t>(std::numeric_limits<double>::quiet_NaN());
    thread_local double remembered_tangent = std::numeric_limits<double>::quiet_NaN();
    const std::uint64_t angle = std::bit_cast<std::uint64_t>(p.lead_angle);
    if (angle != remembered_angle) remembered_tangent = tan(p.lead_angle), remembered_angle = angle;
    return remembered_tangent;
  } else {
    return tan(p.lead_angle);
  }
}

/// Tmo = rm Fm tan(αb + atan(σ μBk)) [N·m]: motor torque that moves the slider force
/// Fm [N] in the given direction of power flow, from (3)-(8) while slipping.
template <class T>
T MotorTorqueForSliderForce(const BallScrewParams<T>& p, const T& slider_force, ScrewMotion motion) {
  using std::atan;
  using std::tan;
  switch (motion) {
    case ScrewMotion::engaging:
      return p.acting_radius * slider_force * tan(p.lead_angle + atan(p.kinetic_friction));
    case ScrewMotion::releasing:
      return p.acting_radius * slider_force * tan(p.lead_angle - atan(p.kinetic_friction));
    case ScrewMotion::frictionless:
      break;
  }
  return p.acting_radius * slider_force * tan(p.lead_angle);
}

/// True when a positive slider load turns the unpowered motor back (μsk < tan αb).
template <class T>
bool IsBackDrivable(const BallScrewParams<T>& p) {
  using std::tan;
  return p.static_friction < tan(p.lead_angle);
}

}  // namespace clutchopt
