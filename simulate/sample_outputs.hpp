// What a simulation records at each sample, common to every actuator System: the
// quantities of the paper's Figs. 14-20 with their units in the CSV column names.
#pragma once

#include <string>
#include <vector>

namespace clutchopt {

template <class T>
struct SampleOutputs {
  T motor_angle{0.0};          ///< θm [rad]
  T motor_speed{0.0};          ///< ωm [rad/s]
  T current{0.0};              ///< i [A]
  T motor_angle_command{0.0};  ///< θm* [rad]
  T current_command{0.0};      ///< i* [A]
  T voltage{0.0};              ///< V [V]
  T disturbance_force{0.0};    ///< Fd [N]
  T lever_angle{0.0};          ///< θ (force-aided) or a (existing) [rad]
  T piston_travel{0.0};        ///< lp [m]
  T normal_force{0.0};         ///< Fn [N]
  T piston_force{0.0};         ///< Fc [N]
  T aiding_force{0.0};         ///< Fseq (force-aided) or spring force at the piston (existing) [N]
  T slider_force{0.0};         ///< Fm (force-aided) or screw axial load (existing) [N]
  T motor_torque{0.0};         ///< Km i [N·m]
  T motor_load_torque{0.0};    ///< Tmo [N·m]
  T electrical_power{0.0};     ///< V i [W]
  T electrical_energy{0.0};    ///< ∫ V i dt [J]
  T stored_energy{0.0};        ///< magnetic + kinetic + spring + contact energy [J]
  T stuck{0.0};                ///< 1 while the stick-slip law holds the screw [1]
};

/// visit(column name with unit, value) in CSV order.
template <class T, class Visitor>
void VisitOutputs(SampleOutputs<T>& o, Visitor&& visit) {
  visit("motor_angle_rad", o.motor_angle);
  visit("motor_speed_rad_per_s", o.motor_speed);
  visit("current_A", o.current);
  visit("motor_angle_command_rad", o.motor_angle_command);
  visit("current_command_A", o.current_command);
  visit("voltage_V", o.voltage);
  visit("disturbance_force_N", o.disturbance_force);
  visit("lever_angle_rad", o.lever_angle);
  visit("piston_travel_m", o.piston_travel);
  visit("normal_force_N", o.normal_force);
  visit("piston_force_N", o.piston_force);
  visit("aiding_force_N", o.aiding_force);
  visit("slider_force_N", o.slider_force);
  visit("motor_torque_Nm", o.motor_torque);
  visit("motor_load_torque_Nm", o.motor_load_torque);
  visit("electrical_power_W", o.electrical_power);
  visit("electrical_energy_J", o.electrical_energy);
  visit("stored_energy_J", o.stored_energy);
  visit("stuck_1", o.stuck);
}

inline std::vector<std::string> SampleOutputNames() {
  SampleOutputs<double> o;
  std::vector<std::string> names;
  VisitOutputs(o, [&](const char* name, double&) { names.push_back(name); });
  return names;
}

}  // namespace clutchopt
