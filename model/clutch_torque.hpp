// Dry-clutch friction torque, eqs. (26)-(27) of Liu et al. 2017.
//   (26)  Tc = μ N Rcp Fn                                   clutch torque [N·m]
//   (27)  μ  = μk [1 + (μs/μk − 1) exp(−ζ |Δω|)] tanh(ξ Δω Rcp)
// Fn clamp (normal) force [N], N number of friction interfaces, Rcp effective friction
// radius [m], Δω slip speed [rad/s] (input side minus output side), μs, μk static and
// kinetic friction coefficients; Table 4: ζ = 4 [s/rad] (Stribeck decay of the static
// excess) and ξ = 100 [s/m], so ξ Δω Rcp is dimensionless (the slip speed of the plate
// rim [m/s] times ξ).
//
// Two variants, as DESIGN.md asks for non-smooth physics:
//  - smooth (27): the tanh replaces sign(Δω); its slip-speed width is 1/(ξ Rcp)
//    [rad/s] (0.1 rad/s with Table 4). A "locked" smooth clutch creeps: it carries a
//    torque T < μs N Rcp Fn at the slip atanh(T / (μs N Rcp Fn)) / (ξ Rcp) (near lock).
//  - exact (lock-up): the limit ξ → ∞ of (27). A slipping clutch carries
//    Tc = μk [1 + (μs/μk − 1) exp(−ζ |Δω|)] N Rcp Fn sign(Δω); a locked clutch (Δω = 0)
//    carries whatever torque the constraint requires, up to the static capacity
//    μs N Rcp Fn, and breaks loose when the required torque exceeds it (as the Simscape
//    Driveline and Modelica Standard Library clutches do). The constraint torque is
//    computed by the driveline (model/driveline.hpp), the state machine by its stepper.
#pragma once

#include <cmath>

#include "model/field_info.hpp"

namespace clutchopt {

template <class T>
struct ClutchParams {
  /// μk, slipping (kinetic) friction coefficient [1], (0, 2]. Table 4: 0.35.
  T kinetic_friction{0.35};
  /// μs, static friction coefficient [1], (0, 2], ≥ μk. Table 4: 0.37.
  T static_friction{0.37};
  /// N, number of friction interfaces [1], (0, 20]. Table 4: 2.
  T friction_interfaces{2.0};
  /// Rcp, effective friction radius [m], (0, 1]. Table 4: 0.1.
  T effective_radius{0.1};
  /// ζ, decay of the static excess with slip speed [s/rad], [0, 1e3]. Table 4: 4.
  T stribeck_decay{4.0};
  /// ξ, sharpness of the tanh in (27) [s/m], (0, 1e7]. Table 4: 100. The smooth
  /// law's slip-speed width is 1/(ξ Rcp) [rad/s]; the exact variant is ξ → ∞.
  T slip_sharpness{100.0};
};

template <class T, class Visitor>
void VisitFields(ClutchParams<T>& p, Visitor&& visit) {
  visit(p.kinetic_friction, FieldInfo{"kinetic_friction", "mu_k", "1", 1e-6, 2.0, "slipping friction coefficient, eq. (27)"});
  visit(p.static_friction, FieldInfo{"static_friction", "mu_s", "1", 1e-6, 2.0, "static friction coefficient (>= mu_k), eq. (27)"});
  visit(p.friction_interfaces, FieldInfo{"friction_interfaces", "N", "1", 1e-6, 20.0, "number of friction interfaces, eq. (26)"});
  visit(p.effective_radius, FieldInfo{"effective_radius", "Rcp", "m", 1e-6, 1.0, "effective friction radius, eq. (26)"});
  visit(p.stribeck_decay, FieldInfo{"stribeck_decay", "zeta", "s/rad", 0.0, 1e3, "decay of the static excess with slip speed, eq. (27)"});
  visit(p.slip_sharpness, FieldInfo{"slip_sharpness", "xi", "s/m", 1e-6, 1e7, "tanh sharpness of eq. (27); slip width 1/(xi Rcp)"});
}

/// Slip-speed width 1/(ξ Rcp) [rad/s] of the smooth law (27).
template <class T>
T SmoothSlipWidth(const ClutchParams<T>& p) {
  return T(1.0) / (p.slip_sharpness * p.effective_radius);
}

/// Magnitude of the friction coefficient while slipping at |Δω| [rad/s], the Stribeck
/// factor of (27): μk [1 + (μs/μk − 1) exp(−ζ |Δω|)]; μs at Δω = 0, μk at large slip.
template <class T>
T ClutchSlippingFrictionMagnitude(const ClutchParams<T>& p, const T& slip_speed) {
  using std::abs;
  using std::exp;
  return p.kinetic_friction *
         (T(1.0) + (p.static_friction / p.kinetic_friction - T(1.0)) * exp(-p.stribeck_decay * abs(slip_speed)));
}

/// (27): smooth signed friction coefficient μ [1] at slip speed Δω [rad/s].
template <class T>
T SmoothClutchFrictionCoefficient(const ClutchParams<T>& p, const T& slip_speed) {
  using std::tanh;
  return ClutchSlippingFrictionMagnitude(p, slip_speed) * tanh(p.slip_sharpness * slip_speed * p.effective_radius);
}

/// (26) with (27): smooth clutch torque [N·m] at normal force Fn [N] and slip Δω [rad/s].
/// A negative Fn (actuator short of the kiss point) clamps nothing: Fn is used as given,
/// the caller supplies Fn ≥ 0 (NormalForce of (16) is ≥ 0 by construction).
template <class T>
T SmoothClutchTorque(const ClutchParams<T>& p, const T& normal_force, const T& slip_speed) {
  return SmoothClutchFrictionCoefficient(p, slip_speed) * p.friction_interfaces * p.effective_radius * normal_force;
}

/// Static torque capacity μs N Rcp Fn [N·m] of a locked clutch (exact variant).
template <class T>
T StaticClutchCapacity(const ClutchParams<T>& p, const T& normal_force) {
  return p.static_friction * p.friction_interfaces * p.effective_radius * normal_force;
}

/// Exact variant, slipping: μk [1 + (μs/μk − 1) exp(−ζ|Δω|)] N Rcp Fn sign(Δω) [N·m];
/// zero at Δω = 0 exactly (a clutch with zero slip is handled as locked by the caller).
template <class T>
T SlippingClutchTorqueExact(const ClutchParams<T>& p, const T& normal_force, const T& slip_speed) {
  const T magnitude = ClutchSlippingFrictionMagnitude(p, slip_speed) * p.friction_interfaces * p.effective_radius * normal_force;
  if (slip_speed > T(0.0)) return magnitude;
  if (slip_speed < T(0.0)) return -magnitude;
  return T(0.0);
}

}  // namespace clutchopt
