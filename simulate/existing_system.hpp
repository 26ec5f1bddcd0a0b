// The existing production actuator (model/existing_actuator.hpp) under the same cascaded
// controller as the force-aided one, as a System for the integrators:
//   X = (θm, ωm, i, a, a', z, xf, w, E_in, E_R).
// The position loop controls the roller (motor angle); the lever angle is left to its own
// equilibrium, which is the point of the comparison of Figs. 19-20.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "model/controller.hpp"
#include "model/existing_actuator.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/sample_outputs.hpp"

namespace clutchopt {

template <class T>
struct ExistingSystem {
  using Scalar = T;
  static constexpr std::size_t kStateSize = 10;
  using StateVector = std::array<T, kStateSize>;

  ExistingActuatorParams<T> actuator;
  ControllerParams<T> controller;
  SaturationModel saturation{SaturationModel::smooth};

  static std::vector<std::string> StateNames() {
    return {"plant.motor_angle_rad", "plant.motor_speed_rad_per_s", "plant.current_A", "plant.lever_angle_rad",
            "plant.lever_rate_rad_per_s", "controller.position_error_integral_rad_s",
            "controller.filtered_motor_angle_rad", "controller.current_error_integral_A_s",
            "energy.electrical_input_J", "energy.resistive_loss_J"};
  }

  StateVector InitialState(const T& motor_angle) const {
    StateVector x{};
    x[0] = motor_angle;
    x[6] = motor_angle;
    return x;
  }

  T MotorAngleCommand(SetpointKind kind, double value) const {
    ExistingActuatorParams<double> p = ValueParams();
    switch (kind) {
      case SetpointKind::motor_angle: return T(value);
      case SetpointKind::normal_force:
        if (!(value > 0.0)) return controller.release_motor_angle;
        return T(ExistingMotorAngleForPistonTravel(p, PistonTravelForNormalForce(p.diaphragm, value)));
      case SetpointKind::piston_travel:
        if (!(value > 0.0)) return controller.release_motor_angle;
        return T(ExistingMotorAngleForPistonTravel(p, value));
    }
    return T(value);
  }

  void Derivative(const StateVector& x, const T& command, const T& disturbance, StateVector& rate) const {
    const ExistingActuatorState<T> s{x[0], x[1], x[2], x[3], x[4]};
    const ControllerState<T> cs{x[5], x[6], x[7]};
    const ControllerOutput<T> c = EvaluateController(controller, actuator.limits, saturation, cs, command, s.motor_angle, s.current);
    const ExistingActuatorForces<T> f = EvaluateExistingActuator(actuator, s, c.voltage, disturbance);
    rate[0] = s.motor_speed;
    rate[1] = f.motor_acceleration;
    rate[2] = f.current_rate;
    rate[3] = s.lever_rate;
    rate[4] = f.lever_acceleration;
    rate[5] = c.rate.position_error_integral;
    rate[6] = c.rate.filtered_motor_angle;
    rate[7] = c.rate.current_error_integral;
    rate[8] = c.voltage * s.current;
    rate[9] = actuator.motor.coil_resistance * s.current * s.current;
  }

  SampleOutputs<T> Outputs(const StateVector& x, const T& command, const T& disturbance) const {
    const ExistingActuatorState<T> s{x[0], x[1], x[2], x[3], x[4]};
    const ControllerState<T> cs{x[5], x[6], x[7]};
    const ControllerOutput<T> c = EvaluateController(controller, actuator.limits, saturation, cs, command, s.motor_angle, s.current);
    const ExistingActuatorForces<T> f = EvaluateExistingActuator(actuator, s, c.voltage, disturbance);
    SampleOutputs<T> o;
    o.motor_angle = s.motor_angle;
    o.motor_speed = s.motor_speed;
    o.current = s.current;
    o.motor_angle_command = command;
    o.current_command = c.current_command;
    o.voltage = c.voltage;
    o.disturbance_force = disturbance;
    o.lever_angle = s.lever_angle;
    o.piston_travel = f.piston_travel;
    o.normal_force = f.normal_force;
    o.piston_force = f.piston_force;
    o.aiding_force = f.spring_force_at_piston;
    o.slider_force = f.screw_load;
    o.motor_torque = f.motor_torque;
    o.motor_load_torque = f.motor_load_torque;
    o.electrical_power = c.voltage * s.current;
    o.electrical_energy = x[8];
    o.stored_energy = T(0.5) * actuator.motor.coil_inductance * s.current * s.current +
                      T(0.5) * actuator.motor.rotor_inertia * s.motor_speed * s.motor_speed +
                      T(0.5) * actuator.lever.lever_inertia * s.lever_rate * s.lever_rate;
    return o;
  }

 private:
  ExistingActuatorParams<double> ValueParams() const {
    ExistingActuatorParams<double> p;
    p.screw = CastFields<double>(actuator.screw);
    p.lever = CastFields<double>(actuator.lever);
    p.end_stops = CastFields<double>(actuator.end_stops);
    p.diaphragm = CastDiaphragm(actuator.diaphragm);
    return p;
  }
  static DiaphragmParams<double> CastDiaphragm(const DiaphragmParams<T>& d) {
    auto copy = d;
    DiaphragmParams<double> out;
    std::vector<double> values;
    VisitFields(copy, [&](T& v, const FieldInfo&) { values.push_back(ValueOf(v)); });
    std::size_t n = 0;
    VisitFields(out, [&](double& v, const FieldInfo&) { v = values[n++]; });
    return out;
  }
};

}  // namespace clutchopt
