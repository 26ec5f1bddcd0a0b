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
//
// The batched forms (PistonForcesAt, FailSafeMarginsAtPistonTravels, EngagementAtPistonTravels)
// evaluate the same expressions at many travels in passes over arrays: (15)'s Horner scheme one
// coefficient at a time over every travel, the lever and spring in one branch-free loop. A
// compiler can then use vector instructions (optimize/design_sweeps.cpp compiles them so); the
// doubles are those of the one-travel forms, element by element (IEEE operations give the same
// result in a vector lane as alone).
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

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
  // σ = direction · sign(Fm): +1 friction adds, −1 it subtracts, 0 (at rest, Fm = 0 or NaN)
  // none. The ratio is selected, not branched on, so that a sweep runs in vector lanes.
  const double force = ValueOf(slider_force);
  const bool positive = force > 0.0, negative = force < 0.0;
  const bool engaging = motion == ScrewMotion::engaging, releasing = motion == ScrewMotion::releasing;
  const bool adds = engaging ? positive : (releasing ? negative : false);
  const bool subtracts = engaging ? negative : (releasing ? positive : false);
  const T adding = s.friction_adding, subtracting = s.friction_subtracting, none = s.derived.lead_tangent;  // loaded
  const T ratio = adds ? adding : (subtracts ? subtracting : none);  // whatever is selected: a select, not a branch
  return p.acting_radius * slider_force * ratio;
}

/// The engagement quantities at the piston travel lp [m] whose piston force Fc (15) is
/// `piston_force` [N], with the screw's quantities (DeriveEngagementSweepScrew(p.screw), once
/// per design) given.
template <class T>
EngagementPoint<T> EngagementAtPistonTravel(const ActuatorParams<T>& p, const EngagementSweepScrew<T>& screw,
                                            const T& piston_travel, const T& piston_force) {
  EngagementPoint<T> e;
  const T tangent = LeverTangentFromPistonTravel(p.lever, piston_travel);
  const SpringAidAtTangent<T> aid = SpringAidAt(p, tangent);
  e.motor_angle = MotorAngleFromLeverTangent(p.lever, screw.derived.travel_per_radian, tangent);
  e.spring_force = aid.spring_force;
  e.aiding_force = aid.aiding_force;
  e.piston_force = piston_force;
  e.slider_force = (e.piston_force - e.aiding_force) * SliderForcePerNetPistonForce(p, aid.trig.cosine_squared);
  e.motor_torque_engaging = MotorTorqueForSliderForceFromRatios(p.screw, screw, e.slider_force, ScrewMotion::engaging);
  e.motor_torque_releasing = MotorTorqueForSliderForceFromRatios(p.screw, screw, e.slider_force, ScrewMotion::releasing);
  e.motor_current_engaging = MotorCurrentForTorque(p.motor, e.motor_torque_engaging);
  return e;
}

/// The engagement quantities at the piston travel lp [m] (Fc by (15) there).
template <class T>
EngagementPoint<T> EngagementAtPistonTravel(const ActuatorParams<T>& p, const EngagementSweepScrew<T>& screw,
                                            const T& piston_travel) {
  return EngagementAtPistonTravel(p, screw, piston_travel, PistonForce(p.diaphragm, piston_travel));
}

/// force[k] = PistonForce(p, travel[k]) [N] (15) for travels [m], the same doubles: the
/// coefficients PistonForce skips (the zero ones above the highest nonzero one) are skipped for
/// every travel at once, and a travel that is not finite, for which PistonForce keeps them, is
/// evaluated by PistonForce itself.
inline void PistonForcesAt(const DiaphragmParams<double>& p, std::span<const double> travel, std::span<double> force) {
  const auto& c = p.piston_force_coefficients;
  std::size_t top = kPistonForceMaxDegree;
  while (top > 0 && c[top] == 0.0) --top;
  if (c[top] == 0.0) top = kPistonForceMaxDegree;  // all zero: every step, as PistonForce
  const std::size_t n = travel.size();
  std::vector<double> x(n);
  for (std::size_t k = 0; k < n; ++k) x[k] = travel[k] / kPistonForceTravelUnit;
  const bool all_finite = std::all_of(x.begin(), x.end(), [](double v) { return std::isfinite(v); });
  for (std::size_t k = 0; k < n; ++k) force[k] = c[top];
  for (std::size_t j = top; j-- > 0;) {
    const double coefficient = c[j];
    for (std::size_t k = 0; k < n; ++k) force[k] = force[k] * x[k] + coefficient;
  }
  if (!all_finite)
    for (std::size_t k = 0; k < n; ++k)
      if (!std::isfinite(x[k])) force[k] = PistonForce(p, travel[k]);
}

/// margin[k] = FailSafeMarginAtPistonTravel(p, travel[k]) [N], the same doubles.
inline void FailSafeMarginsAtPistonTravels(const ActuatorParams<double>& design, std::span<const double> travel,
                                           std::span<double> margin) {
  const ActuatorParams<double> p = design;  // a copy no store below can alias: its fields stay in registers
  const std::size_t n = travel.size();
  std::vector<double> aiding(n);
  for (std::size_t k = 0; k < n; ++k)
    aiding[k] = SpringAidAt(p, LeverTangentFromPistonTravel(p.lever, travel[k])).aiding_force;
  PistonForcesAt(p.diaphragm, travel, margin);
  for (std::size_t k = 0; k < n; ++k) margin[k] = margin[k] - aiding[k];
}

/// The engagement quantities at many travels, one array per field of EngagementPoint
/// (EngagementAtPistonTravels fills them; At(k) is the point at travel k).
struct EngagementSweep {
  std::vector<double> motor_angle, spring_force, aiding_force, piston_force, slider_force, motor_torque_engaging,
      motor_torque_releasing, motor_current_engaging;
  EngagementPoint<double> At(std::size_t k) const {
    return {motor_angle[k],  spring_force[k],          aiding_force[k],           piston_force[k],
            slider_force[k], motor_torque_engaging[k], motor_torque_releasing[k], motor_current_engaging[k]};
  }
};

/// sweep.At(k) = EngagementAtPistonTravel(p, screw, travel[k]), the same doubles:
/// EngagementAtPistonTravel's steps, each a pass over every travel.
inline void EngagementAtPistonTravels(const ActuatorParams<double>& design, const EngagementSweepScrew<double>& design_screw,
                                      std::span<const double> travel, EngagementSweep& sweep) {
  // Copies no store below can alias: their fields stay in registers, and the branch on the
  // piston-arm model is taken once, outside the loops.
  const ActuatorParams<double> p = design;
  const EngagementSweepScrew<double> screw = design_screw;
  const std::size_t n = travel.size();
  for (auto* field : {&sweep.motor_angle, &sweep.spring_force, &sweep.aiding_force, &sweep.piston_force,
                      &sweep.slider_force, &sweep.motor_torque_engaging, &sweep.motor_torque_releasing,
                      &sweep.motor_current_engaging})
    field->resize(n);
  std::vector<double> per_net(n);  // arm cos²θ / l
  PistonForcesAt(p.diaphragm, travel, sweep.piston_force);
  double* angle = sweep.motor_angle.data();
  double* spring = sweep.spring_force.data();
  double* aiding = sweep.aiding_force.data();
  for (std::size_t k = 0; k < n; ++k) {
    const double tangent = LeverTangentFromPistonTravel(p.lever, travel[k]);
    const SpringAidAtTangent<double> aid = SpringAidAt(p, tangent);
    angle[k] = MotorAngleFromLeverTangent(p.lever, screw.derived.travel_per_radian, tangent);
    spring[k] = aid.spring_force;
    aiding[k] = aid.aiding_force;
    per_net[k] = SliderForcePerNetPistonForce(p, aid.trig.cosine_squared);
  }
  const double* force = sweep.piston_force.data();
  double* slider = sweep.slider_force.data();
  for (std::size_t k = 0; k < n; ++k) slider[k] = (force[k] - aiding[k]) * per_net[k];
  double* engaging = sweep.motor_torque_engaging.data();
  double* releasing = sweep.motor_torque_releasing.data();
  for (std::size_t k = 0; k < n; ++k) {
    engaging[k] = MotorTorqueForSliderForceFromRatios(p.screw, screw, slider[k], ScrewMotion::engaging);
    releasing[k] = MotorTorqueForSliderForceFromRatios(p.screw, screw, slider[k], ScrewMotion::releasing);
  }
  double* current = sweep.motor_current_engaging.data();
  for (std::size_t k = 0; k < n; ++k) current[k] = MotorCurrentForTorque(p.motor, engaging[k]);
}

}  // namespace clutchopt
