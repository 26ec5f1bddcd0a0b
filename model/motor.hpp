// DC motor, eqs. (1)-(2) of Liu et al. 2017:
//   (1)  L di/dt = V − R i − Kb ωm                       [V]
//   (2)  Im dωm/dt = Km i − Kf ωm − Tmo                  [N·m]
// i armature current [A], V applied voltage [V], ωm = dθm/dt motor speed [rad/s],
// Tmo load (output) torque of the motor shaft [N·m].
// Kb is not given by the paper; docs/model.md decision: Kb = Km (SI, power-consistent).
#pragma once

#include "model/field_info.hpp"

namespace clutchopt {

template <class T>
struct MotorParams {
  /// Pmr, rated power [W], (0, 1e4]; informational (not used by the equations).
  T rated_power{50.0};
  /// Km, torque constant [N·m/A], (0, 10].
  T torque_constant{0.131};
  /// Kb, back-EMF constant [V·s/rad], (0, 10]. Not in the paper; default Kb = Km.
  T back_emf_constant{0.131};
  /// R, armature resistance [ohm], (0, 100].
  T coil_resistance{0.567};
  /// L, armature inductance [H], (0, 1].
  T coil_inductance{4.13e-4};
  /// Kf, viscous friction coefficient [N·m·s/rad], [0, 1].
  T viscous_friction{9.632e-4};
  /// Im, rotor inertia [kg·m²], (0, 1].
  T rotor_inertia{1.81e-5};
};

template <class T, class Visitor>
void VisitFields(MotorParams<T>& p, Visitor&& visit) {
  visit(p.rated_power, FieldInfo{"rated_power", "Pmr", "W", 1e-9, 1e4, "rated motor power (informational)"});
  visit(p.torque_constant, FieldInfo{"torque_constant", "Km", "N*m/A", 1e-9, 10.0, "motor torque constant"});
  visit(p.back_emf_constant, FieldInfo{"back_emf_constant", "Kb", "V*s/rad", 1e-9, 10.0, "back-EMF constant (paper: not given; default Km)"});
  visit(p.coil_resistance, FieldInfo{"coil_resistance", "R", "ohm", 1e-9, 100.0, "armature resistance"});
  visit(p.coil_inductance, FieldInfo{"coil_inductance", "L", "H", 1e-12, 1.0, "armature inductance"});
  visit(p.viscous_friction, FieldInfo{"viscous_friction", "Kf", "N*m*s/rad", 0.0, 1.0, "motor viscous friction"});
  visit(p.rotor_inertia, FieldInfo{"rotor_inertia", "Im", "kg*m^2", 1e-12, 1.0, "rotor inertia"});
}

/// (1): dI/dt [A/s] for applied voltage [V], current [A] and motor speed [rad/s].
template <class T>
T MotorCurrentRate(const MotorParams<T>& p, const T& voltage, const T& current, const T& motor_speed) {
  return (voltage - p.coil_resistance * current - p.back_emf_constant * motor_speed) / p.coil_inductance;
}

/// Electromagnetic torque Km i [N·m] for current [A].
template <class T>
T MotorElectromagneticTorque(const MotorParams<T>& p, const T& current) {
  return p.torque_constant * current;
}

/// Current [A] that produces a shaft torque [N·m] at standstill (quasi-static, from (2)).
template <class T>
T MotorCurrentForTorque(const MotorParams<T>& p, const T& torque) {
  return torque / p.torque_constant;
}

}  // namespace clutchopt
