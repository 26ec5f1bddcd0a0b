// Quasi-static equilibrium of the force-aided lever actuator, eqs. (32)-(33) of Liu et
// al. 2017, and every derived quantity at one operating point.
//   (32)  θ' = 0, θ'' = 0
//   (33)  Fc = Fm l / (l1 cos²θ) + Fs (l2 / l1) sin α = Fm l / (l1 cos²θ) + Fseq
// so the slider force that holds a piston force Fc is
//   Fm = (Fc − Fseq) · arm · cos²θ / l,   arm = l1 (printed) or l1 / cos²θ (virtual work),
// the motor torque through the screw (3)-(8) is Tmo = rm Fm tan(αb + atan(σ μ)), σ = ±sign(Fm)
// for engaging / releasing (model/ball_screw.hpp (S1): with an over-aiding spring, Fm < 0,
// the load drives the screw forward and friction's sign turns with Fm), and the
// current i = Tmo / Km from (2) at rest. The no-spring actuator needs Fm0 = Fc · arm ·
// cos²θ / l, so the torque saving at equal Fc is 1 − Tmo/Tmo0 = Fseq / Fc.
// Fail-safe margin: with the motor unpowered the net force Fc − Fseq must push the lever
// open (and the screw must be back-drivable), so Fc − Fseq > 0 over the whole travel.
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/aiding_force.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// What fixes the operating point.
enum class OperatingVariable {
  motor_angle,   ///< θm [rad]
  lever_angle,   ///< θ [rad]
  piston_travel, ///< lp [m]
  normal_force,  ///< target Fn [N] (engaged side of the kiss point)
  piston_force,  ///< target Fc [N] (first travel from the open position that reaches it)
};

/// Every quasi-static quantity at one operating point. Units are in the output names.
template <class T>
struct QuasiStaticPoint {
  T motor_angle;                      ///< θm [rad]
  T lever_angle;                      ///< θ [rad]
  T piston_travel;                    ///< lp [m]
  T slider_travel;                    ///< k θm [m]
  T spring_length;                    ///< ls [m]
  T spring_angle;                     ///< α [rad]
  T spring_force;                     ///< Fs [N], compression
  T spring_moment;                    ///< Fs l2 sin α [N·m]
  T spring_energy;                    ///< U relative to θ = 0 [J]
  T aiding_force;                     ///< Fseq [N]
  T piston_force;                     ///< Fc [N]
  T piston_stiffness;                 ///< dFc/dlp [N/m]
  T normal_force;                     ///< Fn [N]
  T slider_force;                     ///< Fm [N] that holds Fc (33)
  T motor_torque_engaging;            ///< Tmo [N·m], moving forward, friction opposing the sliding
  T motor_torque_releasing;           ///< Tmo [N·m], moving back, friction opposing the sliding
  T motor_torque_frictionless;        ///< Tmo [N·m], ideal screw
  T motor_torque_holding;             ///< Tmo [N·m] at the edge of slipping the way the load pushes (μsk)
  T motor_current_engaging;           ///< i [A]
  T motor_current_releasing;          ///< i [A]
  T motor_current_frictionless;       ///< i [A]
  T motor_current_holding;            ///< i [A]
  T motor_torque_engaging_no_spring;  ///< Tmo [N·m] of the same actuator without spring
  T motor_current_engaging_no_spring; ///< i [A] without spring
  T torque_saving;                    ///< 1 − Tmo/Tmo0 = Fseq / Fc [1] (0 where Fc = 0)
  T fail_safe_margin;                 ///< Fc − Fseq [N]; must stay > 0
  T current_margin;                   ///< i_max − i_engaging [A]
};

/// Visits the outputs as visit(name_with_unit, value).
template <class T, class Visitor>
void VisitOutputs(QuasiStaticPoint<T>& q, Visitor&& visit) {
  visit("motor_angle_rad", q.motor_angle);
  visit("lever_angle_rad", q.lever_angle);
  visit("piston_travel_m", q.piston_travel);
  visit("slider_travel_m", q.slider_travel);
  visit("spring_length_m", q.spring_length);
  visit("spring_angle_rad", q.spring_angle);
  visit("spring_force_N", q.spring_force);
  visit("spring_moment_Nm", q.spring_moment);
  visit("spring_energy_J", q.spring_energy);
  visit("aiding_force_N", q.aiding_force);
  visit("piston_force_N", q.piston_force);
  visit("piston_stiffness_N_per_m", q.piston_stiffness);
  visit("normal_force_N", q.normal_force);
  visit("slider_force_N", q.slider_force);
  visit("motor_torque_engaging_Nm", q.motor_torque_engaging);
  visit("motor_torque_releasing_Nm", q.motor_torque_releasing);
  visit("motor_torque_frictionless_Nm", q.motor_torque_frictionless);
  visit("motor_torque_holding_Nm", q.motor_torque_holding);
  visit("motor_current_engaging_A", q.motor_current_engaging);
  visit("motor_current_releasing_A", q.motor_current_releasing);
  visit("motor_current_frictionless_A", q.motor_current_frictionless);
  visit("motor_current_holding_A", q.motor_current_holding);
  visit("motor_torque_engaging_no_spring_Nm", q.motor_torque_engaging_no_spring);
  visit("motor_current_engaging_no_spring_A", q.motor_current_engaging_no_spring);
  visit("torque_saving_1", q.torque_saving);
  visit("fail_safe_margin_N", q.fail_safe_margin);
  visit("current_margin_A", q.current_margin);
}

/// Names of all quasi-static outputs, in visiting order.
inline std::vector<std::string> QuasiStaticOutputNames() {
  QuasiStaticPoint<double> q{};
  std::vector<std::string> names;
  VisitOutputs(q, [&](const char* name, double&) { names.push_back(name); });
  return names;
}

/// Parses "motor_angle_rad", "lever_angle_rad", "piston_travel_m", "normal_force_N".
inline OperatingVariable ParseOperatingVariable(const std::string& name) {
  if (name == "motor_angle_rad") return OperatingVariable::motor_angle;
  if (name == "lever_angle_rad") return OperatingVariable::lever_angle;
  if (name == "piston_travel_m") return OperatingVariable::piston_travel;
  if (name == "normal_force_N") return OperatingVariable::normal_force;
  if (name == "piston_force_N") return OperatingVariable::piston_force;
  throw std::invalid_argument("unknown operating variable '" + name +
                              "'; expected motor_angle_rad, lever_angle_rad, piston_travel_m, normal_force_N or "
                              "piston_force_N");
}

/// Why `value` [SI] cannot be an operating point of `variable`, or "" when it can: a target
/// normal force Fn or piston force Fc is a compressive force, ≥ 0 N (the inverses below
/// would otherwise answer at the kiss point or the open position, as if it were 0 N).
/// Angles and travels may be any finite value (outside the diaphragm's valid travel the
/// callers warn).
inline std::string OperatingValueError(OperatingVariable variable, double value) {
  if ((variable == OperatingVariable::normal_force || variable == OperatingVariable::piston_force) && !(value >= 0.0)) {
    char text[160];
    std::snprintf(text, sizeof text, "%g N is below 0; allowed [0, inf) N (a compressive force)", value);
    return text;
  }
  return "";
}

/// θ [rad] at the operating point given by `variable` = value (SI).
template <class T>
T LeverAngleAt(const ActuatorParams<T>& p, OperatingVariable variable, const T& value) {
  switch (variable) {
    case OperatingVariable::motor_angle:
      return LeverAngleFromMotorAngle(p.lever, ScrewTravelPerRadian(p.screw), value);
    case OperatingVariable::lever_angle:
      return value;
    case OperatingVariable::piston_travel:
      return LeverAngleFromPistonTravel(p.lever, value);
    case OperatingVariable::normal_force:
      return LeverAngleFromPistonTravel(p.lever, PistonTravelForNormalForce(p.diaphragm, value));
    case OperatingVariable::piston_force:
      return LeverAngleFromPistonTravel(p.lever, PistonTravelForPistonForce(p.diaphragm, value));
  }
  throw std::invalid_argument("LeverAngleAt: bad operating variable");
}

/// Fm [N] that holds the lever at θ [rad] against Fc, from (33).
template <class T>
T SliderForceToHold(const ActuatorParams<T>& p, const T& lever_angle) {
  using std::cos;
  const T piston_force = PistonForce(p.diaphragm, PistonTravelFromLeverAngle(p.lever, lever_angle));
  const T aiding = AidingForce(p.spring, p.lever, p.piston_arm_model, lever_angle);
  const T c = cos(lever_angle);
  return (piston_force - aiding) * PistonMomentArm(p.lever, p.piston_arm_model, lever_angle) * c * c /
         p.lever.slider_arm;
}

/// Every quasi-static quantity at lever angle θ [rad].
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStatic(const ActuatorParams<T>& p, const T& lever_angle) {
  using std::asin;
  using std::atan;
  using std::cos;
  using std::tan;
  QuasiStaticPoint<T> q;
  const T travel_per_radian = ScrewTravelPerRadian(p.screw);
  q.lever_angle = lever_angle;
  q.motor_angle = MotorAngleFromLeverAngle(p.lever, travel_per_radian, lever_angle);
  q.piston_travel = PistonTravelFromLeverAngle(p.lever, lever_angle);
  q.slider_travel = travel_per_radian * q.motor_angle;
  q.spring_length = SpringLength(p.lever, lever_angle);
  q.spring_angle = asin(SpringAngleSine(p.lever, lever_angle));
  q.spring_force = SpringForce(p.spring, p.lever, lever_angle);
  q.spring_moment = SpringMoment(p.spring, p.lever, lever_angle);
  q.spring_energy = SpringEnergy(p.spring, p.lever, lever_angle);
  q.aiding_force = AidingForce(p.spring, p.lever, p.piston_arm_model, lever_angle);
  q.piston_force = PistonForce(p.diaphragm, q.piston_travel);
  q.piston_stiffness = PistonForceSlope(p.diaphragm, q.piston_travel);
  q.normal_force = NormalForce(p.diaphragm, q.piston_travel);

  const T c = cos(lever_angle);
  const T lever_ratio = PistonMomentArm(p.lever, p.piston_arm_model, lever_angle) * c * c / p.lever.slider_arm;
  q.slider_force = (q.piston_force - q.aiding_force) * lever_ratio;
  q.motor_torque_engaging = MotorTorqueForSliderForce(p.screw, q.slider_force, ScrewMotion::engaging);
  q.motor_torque_releasing = MotorTorqueForSliderForce(p.screw, q.slider_force, ScrewMotion::releasing);
  q.motor_torque_frictionless = MotorTorqueForSliderForce(p.screw, q.slider_force, ScrewMotion::frictionless);
  q.motor_torque_holding =
      p.screw.acting_radius * q.slider_force * tan(p.screw.lead_angle - atan(p.screw.static_friction));
  q.motor_current_engaging = MotorCurrentForTorque(p.motor, q.motor_torque_engaging);
  q.motor_current_releasing = MotorCurrentForTorque(p.motor, q.motor_torque_releasing);
  q.motor_current_frictionless = MotorCurrentForTorque(p.motor, q.motor_torque_frictionless);
  q.motor_current_holding = MotorCurrentForTorque(p.motor, q.motor_torque_holding);
  const T slider_force_no_spring = q.piston_force * lever_ratio;
  q.motor_torque_engaging_no_spring = MotorTorqueForSliderForce(p.screw, slider_force_no_spring, ScrewMotion::engaging);
  q.motor_current_engaging_no_spring = MotorCurrentForTorque(p.motor, q.motor_torque_engaging_no_spring);
  q.torque_saving = ValueOf(q.piston_force) != 0.0 ? q.aiding_force / q.piston_force : T(0.0);
  q.fail_safe_margin = q.piston_force - q.aiding_force;
  q.current_margin = p.limits.current_limit - q.motor_current_engaging;
  return q;
}

/// Extremes of the quasi-static quantities over the travel, for fail-safe and
/// current-limit checks: the motor angle is swept uniformly from 0 to the angle where the
/// piston reaches `travel_end` [m] (default: the diaphragm's valid_travel_max).
template <class T>
struct TravelExtremes {
  T minimum_fail_safe_margin;           ///< min over the travel of Fc − Fseq [N]
  T motor_angle_at_minimum_margin;      ///< where it occurs [rad]
  T maximum_engaging_current;           ///< max of i_engaging [A]
  T motor_angle_at_maximum_current;     ///< where it occurs [rad]
  T minimum_spring_force;               ///< min of Fs [N] (the spring must stay in compression)
  T maximum_engaging_torque;            ///< max of Tmo_engaging [N·m]
};

template <class T>
TravelExtremes<T> EvaluateOverTravel(const ActuatorParams<T>& p, int points = 201, const T* travel_end = nullptr) {
  const T end = travel_end ? *travel_end : p.diaphragm.valid_travel_max;
  const T end_angle = MotorAngleFromLeverAngle(p.lever, ScrewTravelPerRadian(p.screw), LeverAngleFromPistonTravel(p.lever, end));
  TravelExtremes<T> e;
  for (int k = 0; k < points; ++k) {
    const T motor_angle = end_angle * T(double(k) / double(points - 1));
    const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, motor_angle);
    // The open position (k = 0) has Fc = Fseq = 0: the margin there is 0 by definition, so
    // the minimum is taken over the points that press the diaphragm.
    if (k == 1 || (k > 1 && ValueOf(q.fail_safe_margin) < ValueOf(e.minimum_fail_safe_margin))) {
      e.minimum_fail_safe_margin = q.fail_safe_margin;
      e.motor_angle_at_minimum_margin = motor_angle;
    }
    if (k == 0 || ValueOf(q.motor_current_engaging) > ValueOf(e.maximum_engaging_current)) {
      e.maximum_engaging_current = q.motor_current_engaging;
      e.motor_angle_at_maximum_current = motor_angle;
    }
    if (k == 0 || ValueOf(q.spring_force) < ValueOf(e.minimum_spring_force)) e.minimum_spring_force = q.spring_force;
    if (k == 0 || ValueOf(q.motor_torque_engaging) > ValueOf(e.maximum_engaging_torque))
      e.maximum_engaging_torque = q.motor_torque_engaging;
  }
  return e;
}

/// Every quasi-static quantity where `variable` = value [SI unit of the variable].
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStaticAt(const ActuatorParams<T>& p, OperatingVariable variable, const T& value) {
  return EvaluateQuasiStatic(p, LeverAngleAt(p, variable, value));
}

}  // namespace clutchopt
