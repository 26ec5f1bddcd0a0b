// Ball-screw Coulomb friction for the dynamic model, eqs. (3)-(8) of Liu et al. 2017.
//   (3)  Fa = Tmo / rm,  (4) Fa = Fbs sin αb + FfB cos αb,  (5) Fm = Fbs cos αb − FfB sin αb
//   (6)-(8) sliding: FfB = μ |Fbs| s, s = sign(ωm); stuck: |FfB| ≤ μsk |Fbs|.
// Eliminating Fbs and FfB (μ tan αb < 1, so sign(Fbs) = sign(Fm)):
//   Tmo = rm Fm tan(αb + atan(μeff)),   μeff = μ · s · sign(Fm)                    (F1)
// (Fm > 0: Fbs = Fm / (cos αb − μ s sin αb); Fm < 0 the same with s → −s.) The power
// the screw dissipates is Tmo ωm − Fm k ωm = rm (tan(αb + atan μeff) − tan αb) Fm ωm ≥ 0,
// k = rm tan αb.
//
// Two laws, chosen explicitly by FrictionLaw (neither replaces the other silently):
//  * smooth (for gradients and the default simulation): the friction coefficient is
//      μeff(ωm, Fm) = [μBk + (μsk − μBk) exp(−(ωm/ωs)²)] · tanh(ωm/ωt) · tanh(Fm/Fw)   (F2)
//    ωt = sliding_velocity_width (tanh regularisation of sign ωm), ωs = static_bump_width
//    (Stribeck-like static-friction bump: |μeff| peaks near μsk at low speed and decays
//    to μBk), Fw = force_sign_width (sign of Fm). It is C∞; as ωt, ωs, Fw → 0 it tends to
//    the exact kinetic law at every state with ωm ≠ 0 and Fm ≠ 0. At ωm = 0 it gives no
//    friction, so the smooth model holds with the frictionless torque at rest.
//  * stick_slip (exact, for validation): Karnopp's model. Outside the stick band
//    |ωm| ≥ e0 (stick_velocity_window): μeff = μBk sign(ωm) sign(Fm). Inside it the screw
//    is stuck when the motor torque needed for zero acceleration lies within the static
//    range rm Fm tan(αb ± atan μsk); then ωm' = 0. Otherwise it slips in the direction of
//    the excess torque with μBk. (Karnopp lets ωm drift inside the band; keep e0 small.)
// The choice between the static range and sliding belongs to the dynamics (it needs the
// torque balance): see model/actuator_dynamics.hpp. This header gives the coefficients.
#pragma once

#include <cmath>
#include <type_traits>

#include "model/ball_screw.hpp"
#include "model/field_info.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// Which friction law the dynamic model uses.
enum class FrictionLaw {
  smooth,      ///< (F2), differentiable; the default
  stick_slip,  ///< Karnopp stick-slip with μsk / μBk, exact (non-smooth), for validation
  frictionless ///< μ = 0 (ideal screw), for checks
};

inline const char* FrictionLawName(FrictionLaw law) {
  switch (law) {
    case FrictionLaw::smooth: return "smooth";
    case FrictionLaw::stick_slip: return "stick-slip";
    case FrictionLaw::frictionless: return "frictionless";
  }
  return "smooth";
}

template <class T>
struct FrictionParams {
  /// ωt, velocity width of the tanh that regularises sign(ωm) [rad/s], (0, 100].
  /// Friction torque slope ~ rm Fm μ / ωt over Im sets the stiffness: 1 rad/s keeps the
  /// fixed-step RK4 stable at 50 µs (about 1 % of the 92 rad/s no-load speed).
  T sliding_velocity_width{1.0};
  /// ωs, decay width of the static-friction bump [rad/s], (0, 1000].
  T static_bump_width{2.0};
  /// Fw, force width of the tanh that regularises sign(Fm) [N], (0, 1e4].
  T force_sign_width{1.0};
  /// e0, stick band of the exact stick-slip law [rad/s], (0, 100].
  T stick_velocity_window{1e-3};
};

template <class T, class Visitor>
void VisitFields(FrictionParams<T>& p, Visitor&& visit) {
  visit(p.sliding_velocity_width, FieldInfo{"sliding_velocity_width", "omega_t", "rad/s", 1e-9, 100.0, "tanh width of sign(omega_m) in the smooth friction law"});
  visit(p.static_bump_width, FieldInfo{"static_bump_width", "omega_s", "rad/s", 1e-9, 1000.0, "decay width of the static-friction bump (smooth law)"});
  visit(p.force_sign_width, FieldInfo{"force_sign_width", "F_w", "N", 1e-9, 1e4, "tanh width of sign(Fm) in the smooth friction law"});
  visit(p.stick_velocity_window, FieldInfo{"stick_velocity_window", "e0", "rad/s", 1e-12, 100.0, "stick band of the exact Karnopp law"});
}

/// Exact sign: −1, 0, +1 (value only; derivative zero).
template <class T>
T SignOf(const T& x) {
  const double v = ValueOf(x);
  return T(v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0));
}

/// exp(−r²) [1] of the static-friction bump, without calling exp when r² ≥ 746: exp(−746)
/// is below half the least subnormal, so exp returns exactly 0 there too, but glibc
/// reaches it through its underflow path (errno), at every right-hand side of a motion
/// with ωm ≫ ωs (ωs = 2 rad/s): 5 % of a simulation (bench_simulate). A Jet gets what its
/// exp gives there, bit for bit: value +0, derivative parts (+0)·(−r²)' = (−r²)' · 0.
template <class T>
T BumpOf(const T& r_squared) {
  using std::exp;
  if (ValueOf(r_squared) >= 746.0) {
    if constexpr (std::is_arithmetic_v<T>) {
      return T(0.0);
    } else {
      T zero = -r_squared * 0.0;
      zero.a = 0.0;
      return zero;
    }
  }
  return exp(-r_squared);
}

/// The speed part of (F2), μ(ωm) tanh(ωm/ωt) [1]: what the smooth law needs of ωm, for a
/// caller that evaluates the law at several slider forces and one speed (the friction
/// fixed point of the dynamics: one exp and one tanh instead of three each).
template <class T>
T SmoothFrictionSpeedFactor(const BallScrewParams<T>& screw, const FrictionParams<T>& f, const T& motor_speed) {
  using std::exp;
  using std::tanh;
  const T r = motor_speed / f.static_bump_width;
  const T magnitude = screw.kinetic_friction + (screw.static_friction - screw.kinetic_friction) * BumpOf(r * r);
  return magnitude * tanh(motor_speed / f.sliding_velocity_width);
}

/// (F2) from its speed part (SmoothFrictionSpeedFactor) at the slider force Fm [N]; the
/// same value as SmoothFrictionCoefficient bit for bit.
template <class T>
T SmoothFrictionCoefficientFromSpeedFactor(const T& speed_factor, const FrictionParams<T>& f, const T& slider_force) {
  using std::tanh;
  return speed_factor * tanh(slider_force / f.force_sign_width);
}

/// (F2): smooth effective friction coefficient μeff [1] at motor speed [rad/s] and
/// slider force [N].
template <class T>
T SmoothFrictionCoefficient(const BallScrewParams<T>& screw, const FrictionParams<T>& f, const T& motor_speed,
                            const T& slider_force) {
  return SmoothFrictionCoefficientFromSpeedFactor(SmoothFrictionSpeedFactor(screw, f, motor_speed), f, slider_force);
}

/// Exact kinetic coefficient μBk sign(ωm) sign(Fm) [1] (sliding branch of (6)-(8)).
template <class T>
T KineticFrictionCoefficient(const BallScrewParams<T>& screw, const T& sliding_direction, const T& slider_force) {
  return screw.kinetic_friction * SignOf(sliding_direction) * SignOf(slider_force);
}

/// (F1): tan(αb + atan μeff) [1], the screw's torque ratio Tmo / (rm Fm). From tan αb,
/// computed once by the caller, the same by (S2): ScrewTorqueRatioFromLeadTangent
/// (model/ball_screw.hpp), two operations instead of a tan and an atan for each μeff.
template <class T>
T ScrewTorqueRatio(const BallScrewParams<T>& screw, const T& friction_coefficient) {
  using std::atan;
  using std::tan;
  return tan(screw.lead_angle + atan(friction_coefficient));
}

}  // namespace clutchopt
