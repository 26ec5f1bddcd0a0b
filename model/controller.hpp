// Cascaded actuator controller, eqs. (28)-(31) of Liu et al. 2017.
//   Force lookup (28): target Fn → lp = Fn⁻¹(target) by inverting (16), θ = atan(lp/l1)
//     (17), θm* = l tan θ / k (14). A target Fn ≤ 0 means "release":
//     θm* = θrel (release_motor_angle, just above the open stop at 0 rad).
//   Position PID (29)-(30), output the current command [A], saturated at ±i_max:
//     u = Kpp (e + z/Tpi) − Kpp τp ŵ,   e = θm* − θm,   i* = sat(u, ±i_max)
//     The derivative acts on the measured angle, not on e, so a set-point step gives no
//     derivative kick: ŵ = (θm − xf)/τf is the first-order filtered derivative of θm,
//     xf' = (θm − xf)/τf (xf starts at θm).
//     Anti-windup by back-calculation: z' = e + (Tpi/Kpp)(i* − u)/Ttp.
//   Current PI (31), output the voltage [V], saturated at ±Vs:
//     v = Kip (ei + w/Tii),   ei = i* − i,   V = sat(v, ±Vs),   w' = ei + (Tii/Kip)(V − v)/Tti.
// Defaults (docs/model.md baseline): Kpp = 8 A/rad, Tpi = 0.05 s, τp = 0.01 s, Kip = 3 V/A,
// Tii = L/R = 4.13e-4/0.567 s; tracking times Ttp = sqrt(Tpi τp) (Åström's rule), Tti = Tii.
// Limits i_max and Vs are ActuatorParams::limits (ElectricalLimits).
//
// Saturation, explicitly chosen by SaturationModel:
//  * exact: clamp(u, −U, U);
//  * smooth: u − h(u − U + w/2) + h(−u − U + w/2) with h the C¹ hinge of width w (0 for
//    x ≤ 0, x²/(2w) for 0 < x < w, x − w/2 beyond): identical to the clamp for
//    |u| ≤ U − w/2, equal to ±U for |u| ≥ U + w/2, never beyond ±U (h(x) ≥ x − w/2), and
//    continuously differentiable for Jets.
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "model/actuator_params.hpp"
#include "model/diaphragm.hpp"
#include "model/field_info.hpp"
#include "model/lever.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

enum class SaturationModel {
  smooth,  ///< C¹ hinge of width saturation_width (default; exact inside the limits)
  exact,   ///< hard clamp
};

template <class T>
struct ControllerParams {
  /// Kpp, position-loop proportional gain [A/rad], (0, 1e4].
  T position_gain{8.0};
  /// Tpi, position-loop integral time [s], (0, 1e3].
  T position_integral_time{0.05};
  /// τp, position-loop derivative time [s], [0, 10].
  T position_derivative_time{0.01};
  /// τf, time constant of the derivative filter [s], (0, 1].
  T derivative_filter_time{1e-3};
  /// Ttp, back-calculation tracking time of the position integrator [s], (0, 1e3].
  T position_tracking_time{0.022360679774997897};
  /// Kip, current-loop proportional gain [V/A], (0, 1e4].
  T current_gain{3.0};
  /// Tii, current-loop integral time [s], (0, 1e3]; default L/R.
  T current_integral_time{4.13e-4 / 0.567};
  /// Tti, back-calculation tracking time of the current integrator [s], (0, 1e3].
  T current_tracking_time{4.13e-4 / 0.567};
  /// Width of the smooth current-command saturation [A], (0, 100].
  T current_saturation_width{0.05};
  /// Width of the smooth voltage saturation [V], (0, 100].
  T voltage_saturation_width{0.05};
  /// θrel, motor-angle command for a release (target Fn ≤ 0) [rad], [0, 100]. Slightly
  /// above the open end stop (0 rad) so that the loop does not push into the stop and
  /// hold current against it; 0.1 rad is lp = 0.02 mm, far below the 1.6 mm kiss point.
  T release_motor_angle{0.1};
};

template <class T, class Visitor>
void VisitFields(ControllerParams<T>& p, Visitor&& visit) {
  visit(p.position_gain, FieldInfo{"position_gain", "Kpp", "A/rad", 1e-9, 1e4, "position PID proportional gain"});
  visit(p.position_integral_time, FieldInfo{"position_integral_time", "Tpi", "s", 1e-9, 1e3, "position PID integral time"});
  visit(p.position_derivative_time, FieldInfo{"position_derivative_time", "tau_p", "s", 0.0, 10.0, "position PID derivative time (on the measurement)"});
  visit(p.derivative_filter_time, FieldInfo{"derivative_filter_time", "tau_f", "s", 1e-9, 1.0, "first-order filter of the derivative"});
  visit(p.position_tracking_time, FieldInfo{"position_tracking_time", "Tt_p", "s", 1e-9, 1e3, "anti-windup back-calculation time, position loop"});
  visit(p.current_gain, FieldInfo{"current_gain", "Kip", "V/A", 1e-9, 1e4, "current PI proportional gain"});
  visit(p.current_integral_time, FieldInfo{"current_integral_time", "Tii", "s", 1e-9, 1e3, "current PI integral time"});
  visit(p.current_tracking_time, FieldInfo{"current_tracking_time", "Tt_i", "s", 1e-9, 1e3, "anti-windup back-calculation time, current loop"});
  visit(p.current_saturation_width, FieldInfo{"current_saturation_width", "w_i", "A", 1e-9, 100.0, "width of the smooth current-command saturation"});
  visit(p.voltage_saturation_width, FieldInfo{"voltage_saturation_width", "w_V", "V", 1e-9, 100.0, "width of the smooth voltage saturation"});
  visit(p.release_motor_angle, FieldInfo{"release_motor_angle", "theta_rel", "rad", 0.0, 100.0, "motor-angle command for a release (target Fn <= 0)"});
}

/// Integrator and filter states of the controller.
template <class T>
struct ControllerState {
  T position_error_integral{0.0};  ///< z = ∫ e dt (with back-calculation) [rad·s]
  T filtered_motor_angle{0.0};     ///< xf, derivative-filter state [rad]
  T current_error_integral{0.0};   ///< w = ∫ ei dt (with back-calculation) [A·s]
};

template <class T, class Visitor>
void VisitFields(ControllerState<T>& s, Visitor&& visit) {
  visit(s.position_error_integral, FieldInfo{"position_error_integral", "z", "rad*s", -kInfinity, kInfinity, "integral of the position error"});
  visit(s.filtered_motor_angle, FieldInfo{"filtered_motor_angle", "x_f", "rad", -kInfinity, kInfinity, "derivative filter state"});
  visit(s.current_error_integral, FieldInfo{"current_error_integral", "w", "A*s", -kInfinity, kInfinity, "integral of the current error"});
}

/// What the controller outputs at one instant, and its state derivative.
template <class T>
struct ControllerOutput {
  T current_command_unsaturated;  ///< u [A]
  T current_command;              ///< i* [A], |i*| ≤ i_max
  T voltage_unsaturated;          ///< v [V]
  T voltage;                      ///< V [V], |V| ≤ Vs
  ControllerState<T> rate;        ///< d/dt of the controller state
};

/// C¹ hinge of width w: 0 (x ≤ 0), x²/(2w) (0 < x < w), x − w/2 (x ≥ w).
template <class T>
T SmoothHinge(const T& x, const T& width) {
  const double v = ValueOf(x), w = ValueOf(width);
  if (v <= 0.0) return T(0.0);
  if (v < w) return x * x / (T(2.0) * width);
  return x - T(0.5) * width;
}

/// Saturation of u to ±limit, exact or smooth (see the header comment).
template <class T>
T Saturate(const T& u, const T& limit, const T& width, SaturationModel model) {
  if (model == SaturationModel::exact) {
    const double v = ValueOf(u), l = ValueOf(limit);
    if (v > l) return limit;
    if (v < -l) return -limit;
    return u;
  }
  // Piecewise form of u − h(u − U + w/2) + h(−u − U + w/2); the outer pieces return the
  // limit itself so that rounding can never step beyond it.
  const double v = ValueOf(u), l = ValueOf(limit), w = ValueOf(width);
  if (v >= l + 0.5 * w) return limit;
  if (v <= -l - 0.5 * w) return -limit;
  const T shift = limit - T(0.5) * width;
  return u - SmoothHinge(T(u - shift), width) + SmoothHinge(T(-u - shift), width);
}

/// Force lookup (28): motor-angle command θm* [rad] for a target normal force [N];
/// `release_motor_angle` [rad] (the open position) for a target ≤ 0.
template <class T>
T MotorAngleForNormalForce(const ActuatorParams<T>& p, const T& target_normal_force,
                           const T& release_motor_angle = T(0.0)) {
  if (!(ValueOf(target_normal_force) > 0.0)) return release_motor_angle;
  const T travel = PistonTravelForNormalForce(p.diaphragm, target_normal_force);
  const T lever_angle = LeverAngleFromPistonTravel(p.lever, travel);
  return MotorAngleFromLeverAngle(p.lever, ScrewTravelPerRadian(p.screw), lever_angle);
}

/// Default controller state at rest at motor angle θm [rad]: integrators zero, filter at θm.
template <class T>
ControllerState<T> ControllerStateAtRest(const T& motor_angle) {
  ControllerState<T> s;
  s.filtered_motor_angle = motor_angle;
  return s;
}

/// The cascaded controller (29)-(31): outputs and state rates for the set point θm*
/// [rad], the measured motor angle θm [rad] and the measured current i [A].
template <class T>
ControllerOutput<T> EvaluateController(const ControllerParams<T>& c, const ElectricalLimits<T>& limits,
                                       SaturationModel saturation, const ControllerState<T>& s,
                                       const T& motor_angle_command, const T& motor_angle, const T& current) {
  ControllerOutput<T> out;
  const T error = motor_angle_command - motor_angle;
  const T filtered_rate = (motor_angle - s.filtered_motor_angle) / c.derivative_filter_time;  // ŵ [rad/s]
  out.current_command_unsaturated =
      c.position_gain * (error + s.position_error_integral / c.position_integral_time) -
      c.position_gain * c.position_derivative_time * filtered_rate;
  out.current_command =
      Saturate(out.current_command_unsaturated, limits.current_limit, c.current_saturation_width, saturation);
  const T current_error = out.current_command - current;
  out.voltage_unsaturated = c.current_gain * (current_error + s.current_error_integral / c.current_integral_time);
  out.voltage = Saturate(out.voltage_unsaturated, limits.supply_voltage, c.voltage_saturation_width, saturation);
  out.rate.position_error_integral =
      error + (c.position_integral_time / c.position_gain) *
                  (out.current_command - out.current_command_unsaturated) / c.position_tracking_time;
  out.rate.filtered_motor_angle = filtered_rate;
  out.rate.current_error_integral =
      current_error + (c.current_integral_time / c.current_gain) * (out.voltage - out.voltage_unsaturated) /
                          c.current_tracking_time;
  return out;
}

/// Throws std::invalid_argument naming ControllerParams::field, range and value.
inline void Validate(const ControllerParams<double>& params) {
  auto p = params;
  VisitFields(p, [](double& x, const FieldInfo& info) {
    if (!std::isfinite(x) || x < info.lower || x > info.upper) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%g", x);
      throw std::invalid_argument(std::string("ControllerParams::") + info.name + ": value " + buffer +
                                  " is out of range; allowed " + RangeText(info));
    }
  });
}

}  // namespace clutchopt
