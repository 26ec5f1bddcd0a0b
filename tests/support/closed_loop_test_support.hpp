// What the closed-loop gradient tests (forward sensitivities, adjoint) share: the
// parameters they differentiate by index and the two steps they run.
#pragma once

#include <cstddef>

#include "simulate/closed_loop.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt::testing {

/// Parameter k of the gain tests: the five controller gains.
template <class T>
T& Gain(ForceAidedSystem<T>& system, std::size_t k) {
  switch (k) {
    case 0: return system.controller.position_gain;
    case 1: return system.controller.position_integral_time;
    case 2: return system.controller.position_derivative_time;
    case 3: return system.controller.current_gain;
    default: return system.controller.current_integral_time;
  }
}

/// Parameter k of the actuator tests, on a normal-force step: the command θm*(p) of the
/// force lookup and the plant carry derivatives.
template <class T>
T& ActuatorParameter(ForceAidedSystem<T>& system, std::size_t k) {
  switch (k) {
    case 0: return system.actuator.motor.back_emf_constant;
    case 1: return system.actuator.motor.coil_resistance;
    case 2: return system.actuator.spring.preload;
    case 3: return system.actuator.lever.slider_arm;
    default: return system.actuator.motor.rotor_inertia;
  }
}

/// A motor-angle step from rest at 0 to `target_rad` at `step_time_s`, `duration_s` long,
/// sampled every 1 ms.
inline Scenario MotorAngleStep(double duration_s, double step_time_s, double target_rad) {
  Scenario s;
  s.duration_s = duration_s;
  s.sample_interval_s = 1e-3;
  s.setpoints = {{step_time_s, target_rad}};
  return s;
}

/// A 4 rad motor-angle step at 10 ms, 0.3 s sampled every 1 ms.
inline Scenario AngleStep() { return MotorAngleStep(0.3, 0.01, 4.0); }

/// A 3000 N normal-force step at 10 ms, 0.3 s sampled every 1 ms.
inline Scenario ForceStep() {
  Scenario s;
  s.duration_s = 0.3;
  s.sample_interval_s = 1e-3;
  s.setpoint_kind = SetpointKind::normal_force;
  s.setpoints = {{0.01, 3000.0}};
  return s;
}

}  // namespace clutchopt::testing
