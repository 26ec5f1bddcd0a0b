// The few quasi-static quantities a sweep over the piston travel needs, without the rest of
// QuasiStaticPoint (model/quasi_static.hpp, eqs. (11)-(17), (33) of Liu et al. 2017):
//   t = lp / l1 (17),  θm = l t / k (14),  cos²θ, cos θ, sin θ from t (T1),
//   ls (12), sin α (13), Fs (11), Ms = Fs l2 sin α,  Fseq = Ms / arm,
//   fail-safe margin  m = Fc − Fseq  (Fc by (15)),
//   Fm = (Fc − Fseq) arm cos²θ / l (33),  Tmo = rm Fm (tb ± μ) / (1 ∓ μ tb) (S1)-(S2),  i = Tmo / Km,
// with tb = tan αb and both ratios (tb ± μ) / (1 ∓ μ tb) formed once per design.
// Over-travel figures (optimize/quasi_static_design.hpp) evaluate hundreds of travels per
// design and read five of the 27 outputs; the outputs they skip here are the ones that cost
// most: θ = atan t, α = asin(sin α), Fn (16) (an exp and a tanh), dFc/dlp, the spring energy
// and the frictionless, holding and no-spring torques. The kept quantities are formed by
// the same expressions as EvaluateQuasiStaticAtPosition (SpringAidAt,
// SliderForcePerNetPistonForce), so both give the same doubles (tests/model/
// quasi_static_sweep_test.cpp compares them over random designs).
#pragma once

#include "model/actuator_params.hpp"
#include "model/ball_screw.hpp"
#include "model/diaphragm.hpp"
#include "model/lever.hpp"
#include "model/motor.hpp"
#include "model/quasi_static.hpp"

namespace clutchopt {

/// m = Fc − Fseq [N] at the piston travel lp [m]: QuasiStaticPoint::fail_safe_margin of
/// EvaluateQuasiStaticAt(p, piston_travel, lp), from (15), (17), (T1), (11)-(13) alone.
template <class T>
T FailSafeMarginAtPistonTravel(const ActuatorParams<T>& p, const T& piston_travel) {
  const T aiding_force = SpringAidAt(p, LeverTangentFromPistonTravel(p.lever, piston_travel)).aiding_force;
  return PistonForce(p.diaphragm, piston_travel) - aiding_force;
}

/// What an engagement sweep reads at one travel; each field equals the QuasiStaticPoint
/// field of the same name.
template <class T>
struct EngagementPoint {
  T motor_angle;             ///< θm [rad]
  T spring_force;            ///< Fs [N]
  T aiding_force;            ///< Fseq [N]
  T piston_force;            ///< Fc [N]
  T slider_force;            ///< Fm [N]
  T motor_torque_engaging;   ///< Tmo [N·m], moving forward
  T motor_torque_releasing;  ///< Tmo [N·m], moving back
  T motor_current_engaging;  ///< i [A], moving forward
};

/// The screw's quantities of one design that every point of a sweep shares: tb = tan αb,
/// k = rm tb (DeriveScrewParams) and the two torque ratios tan(αb ± atan μBk) of (S2),
/// (tb ± μ) / (1 ∓ μ tb) [1], formed once instead of at every point (the same doubles).
template <class T>
struct EngagementSweepScrew {
  DerivedScrewParams<T> derived;
  T friction_adding;       ///< tan(αb + atan μBk) [1]: σ = +1 in (S1)
  T friction_subtracting;  ///< tan(αb − atan μBk) [1]: σ = −1
};

template <class T>
EngagementSweepScrew<T> DeriveEngagementSweepScrew(const BallScrewParams<T>& screw) {
  EngagementSweepScrew<T> s;
  s.derived = DeriveScrewParams(screw);
  s.friction_adding = ScrewTorqueRatioFromLeadTangent(s.derived.lead_tangent, screw.kinetic_friction);
  s.friction_subtracting = ScrewTorqueRatioFromLeadTangent(s.derived.lead_tangent, T(-screw.kinetic_friction));
  return s;
}

/// Tmo = rm Fm tan(αb + atan(σ μBk)) [N·m] (S1) with the ratios formed once:
/// MotorTorqueForSliderForceFromLeadTangent, the same double.
template <class T>
T MotorTorqueForSliderForceFromRatios(const BallScrewParams<T>& p, const EngagementSweepScrew<T>& s, const T& slider_force,
                                      ScrewMotion motion) {
  const double force = ValueOf(slider_force);
  const double direction = motion == ScrewMotion::engaging ? 1.0 : (motion == ScrewMotion::releasing ? -1.0 : 0.0);
  const double sigma = direction * (force > 0.0 ? 1.0 : (force < 0.0 ? -1.0 : 0.0));
  if (sigma > 0.0) return p.acting_radius * slider_force * s.friction_adding;
  if (sigma < 0.0) return p.acting_radius * slider_force * s.friction_subtracting;
  return p.acting_radius * slider_force * s.derived.lead_tangent;
}

/// The engagement quantities at the piston travel lp [m], with the screw's quantities
/// (DeriveEngagementSweepScrew(p.screw), once per design) given.
template <class T>
EngagementPoint<T> EngagementAtPistonTravel(const ActuatorParams<T>& p, const EngagementSweepScrew<T>& screw,
                                            const T& piston_travel) {
  EngagementPoint<T> e;
  const T tangent = LeverTangentFromPistonTravel(p.lever, piston_travel);
  const SpringAidAtTangent<T> aid = SpringAidAt(p, tangent);
  e.motor_angle = MotorAngleFromLeverTangent(p.lever, screw.derived.travel_per_radian, tangent);
  e.spring_force = aid.spring_force;
  e.aiding_force = aid.aiding_force;
  e.piston_force = PistonForce(p.diaphragm, piston_travel);
  e.slider_force = (e.piston_force - e.aiding_force) * SliderForcePerNetPistonForce(p, aid.trig.cosine_squared);
  e.motor_torque_engaging = MotorTorqueForSliderForceFromRatios(p.screw, screw, e.slider_force, ScrewMotion::engaging);
  e.motor_torque_releasing = MotorTorqueForSliderForceFromRatios(p.screw, screw, e.slider_force, ScrewMotion::releasing);
  e.motor_current_engaging = MotorCurrentForTorque(p.motor, e.motor_torque_engaging);
  return e;
}

}  // namespace clutchopt
