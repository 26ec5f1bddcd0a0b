// The quasi-static evaluation as it was before it went through t = tan θ (model/quasi_static.hpp
// before the rewrite, kept verbatim apart from the names): every operating variable is turned
// into θ (atan), and each quantity is composed from the single-purpose functions of θ (tan,
// cos, sin in each) and the screw torque tan(αb ± atan μ). The reference the property test
// compares the tangent form with (tests/model/property_test.cpp), and the "before" of
// bench/bench_quasi_static.cpp. Not part of any library. The sweep over the travel keeps its
// extremes with the model's IncludeInTravelExtremes, and each point its currents and margins
// with CompleteFromMotorTorques: the angles, forces and torques are computed the old way.
#pragma once

#include <cmath>
#include <stdexcept>

#include "model/quasi_static.hpp"

namespace clutchopt::reference {

/// (S1) through the angles: Tmo = rm Fm tan(αb ± atan μBk) [N·m], as before (S2).
template <class T>
T MotorTorqueForSliderForceThroughAngles(const BallScrewParams<T>& p, const T& slider_force, ScrewMotion motion) {
  using std::atan;
  using std::tan;
  const double force = ValueOf(slider_force);
  const double direction = motion == ScrewMotion::engaging ? 1.0 : (motion == ScrewMotion::releasing ? -1.0 : 0.0);
  const double sigma = direction * (force > 0.0 ? 1.0 : (force < 0.0 ? -1.0 : 0.0));
  if (sigma > 0.0) return p.acting_radius * slider_force * tan(p.lead_angle + atan(p.kinetic_friction));
  if (sigma < 0.0) return p.acting_radius * slider_force * tan(p.lead_angle - atan(p.kinetic_friction));
  return p.acting_radius * slider_force * tan(p.lead_angle);
}

/// θ [rad] at the operating point given by `variable` = value (SI).
template <class T>
T LeverAngleAtThroughAngle(const ActuatorParams<T>& p, OperatingVariable variable, const T& value) {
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

/// Every quasi-static quantity at lever angle θ [rad].
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStaticThroughAngle(const ActuatorParams<T>& p, const T& lever_angle) {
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
  q.motor_torque_engaging = MotorTorqueForSliderForceThroughAngles(p.screw, q.slider_force, ScrewMotion::engaging);
  q.motor_torque_releasing = MotorTorqueForSliderForceThroughAngles(p.screw, q.slider_force, ScrewMotion::releasing);
  q.motor_torque_frictionless = MotorTorqueForSliderForceThroughAngles(p.screw, q.slider_force, ScrewMotion::frictionless);
  q.motor_torque_holding =
      p.screw.acting_radius * q.slider_force * tan(p.screw.lead_angle - atan(p.screw.static_friction));
  const T slider_force_no_spring = q.piston_force * lever_ratio;
  q.motor_torque_engaging_no_spring = MotorTorqueForSliderForceThroughAngles(p.screw, slider_force_no_spring, ScrewMotion::engaging);
  CompleteFromMotorTorques(p, q);  // currents and margins from the torques, as in the model
  return q;
}

/// Every quasi-static quantity where `variable` = value [SI unit of the variable].
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStaticAtThroughAngle(const ActuatorParams<T>& p, OperatingVariable variable, const T& value) {
  return EvaluateQuasiStaticThroughAngle(p, LeverAngleAtThroughAngle(p, variable, value));
}


/// Extremes over the travel, each point through θ (EvaluateOverTravel as it was).
template <class T>
TravelExtremes<T> EvaluateOverTravelThroughAngle(const ActuatorParams<T>& p, int points = 201, const T* travel_end = nullptr) {
  const T end = travel_end ? *travel_end : p.diaphragm.valid_travel_max;
  const T end_angle = MotorAngleFromLeverAngle(p.lever, ScrewTravelPerRadian(p.screw), LeverAngleFromPistonTravel(p.lever, end));
  TravelExtremes<T> e;
  for (int k = 0; k < points; ++k) {
    const T motor_angle = end_angle * T(double(k) / double(points - 1));
    const auto q = EvaluateQuasiStaticAtThroughAngle(p, OperatingVariable::motor_angle, motor_angle);
    IncludeInTravelExtremes(e, k, motor_angle, q);  // the bookkeeping of the model's sweep
  }
  return e;
}


}  // namespace clutchopt::reference
