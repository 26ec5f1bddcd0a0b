// The few quasi-static quantities a sweep over the piston travel needs, without the rest of
// QuasiStaticPoint (model/quasi_static.hpp, eqs. (11)-(17), (33) of Liu et al. 2017):
//   t = lp / l1 (17),  θm = l t / k (14),  cos²θ, cos θ, sin θ from t (T1),
//   ls (12), sin α (13), Fs (11), Ms = Fs l2 sin α,  Fseq = Ms / arm,
//   fail-safe margin  m = Fc − Fseq  (Fc by (15)),
//   Fm = (Fc − Fseq) arm cos²θ / l (33),  Tmo = rm Fm (tb ± μ) / (1 ∓ μ tb) (S1)-(S2),  i = Tmo / Km.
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

/// The engagement quantities at the piston travel lp [m], with the screw's derived
/// parameters (DeriveScrewParams(p.screw), once per design) given.
template <class T>
EngagementPoint<T> EngagementAtPistonTravel(const ActuatorParams<T>& p, const DerivedScrewParams<T>& screw,
                                            const T& piston_travel) {
  EngagementPoint<T> e;
  const T tangent = LeverTangentFromPistonTravel(p.lever, piston_travel);
  const SpringAidAtTangent<T> aid = SpringAidAt(p, tangent);
  e.motor_angle = MotorAngleFromLeverTangent(p.lever, screw.travel_per_radian, tangent);
  e.spring_force = aid.spring_force;
  e.aiding_force = aid.aiding_force;
  e.piston_force = PistonForce(p.diaphragm, piston_travel);
  e.slider_force = (e.piston_force - e.aiding_force) * SliderForcePerNetPistonForce(p, aid.trig.cosine_squared);
  const T& tb = screw.lead_tangent;
  e.motor_torque_engaging = MotorTorqueForSliderForceFromLeadTangent(p.screw, tb, e.slider_force, ScrewMotion::engaging);
  e.motor_torque_releasing = MotorTorqueForSliderForceFromLeadTangent(p.screw, tb, e.slider_force, ScrewMotion::releasing);
  e.motor_current_engaging = MotorCurrentForTorque(p.motor, e.motor_torque_engaging);
  return e;
}

}  // namespace clutchopt
