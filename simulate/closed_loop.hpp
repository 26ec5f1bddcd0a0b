// The closed loop: the force-aided actuator plant (model/actuator_dynamics.hpp) under
// the cascaded controller (model/controller.hpp), plus energy quadratures, as one ODE
//   X = (plant x, controller z, energy E),  X' = F(X, θm*, Fd)
// with the motor-angle command θm* [rad] and the disturbance Fd [N] piecewise constant.
// The energy states integrate the power flows of PowerFlows (electrical input, each
// loss, the work into the diaphragm and from the disturbance), so the energy balance
// can be checked at any time from the state alone.
// A System type (this one, and ExistingSystem in simulate/existing_system.hpp) gives:
//   Scalar, kStateSize, StateNames(), InitialState(θm*), Derivative(X, θm*, Fd, dX),
//   Outputs(X, θm*, Fd), MotorAngleCommand(kind, value).
#pragma once

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "model/actuator_dynamics.hpp"
#include "model/controller.hpp"
#include "simulate/flatten.hpp"
#include "simulate/sample_outputs.hpp"

namespace clutchopt {

/// Time integrals of the power flows [J], all zero at the start.
template <class T>
struct EnergyState {
  T electrical_input{0.0};       ///< ∫ V i dt
  T resistive_loss{0.0};         ///< ∫ R i² dt
  T motor_viscous_loss{0.0};     ///< ∫ Kf ωm² dt
  T lever_damping_loss{0.0};     ///< ∫ c θ'² dt
  T screw_friction_loss{0.0};    ///< ∫ (Tmo − rm tan αb Fm) ωm dt
  T end_stop_damping_loss{0.0};  ///< ∫ ce ωm² h' dt
  T diaphragm_work{0.0};         ///< ∫ Fc a θ' dt
  T disturbance_work{0.0};       ///< ∫ Fd a θ' dt
  T conversion_mismatch{0.0};    ///< ∫ (Km − Kb) i ωm dt
};

template <class T, class Visitor>
void VisitFields(EnergyState<T>& e, Visitor&& visit) {
  visit(e.electrical_input, FieldInfo{"electrical_input", "E_in", "J", -kInfinity, kInfinity, "electrical energy in"});
  visit(e.resistive_loss, FieldInfo{"resistive_loss", "E_R", "J", -kInfinity, kInfinity, "resistive loss"});
  visit(e.motor_viscous_loss, FieldInfo{"motor_viscous_loss", "E_Kf", "J", -kInfinity, kInfinity, "motor viscous loss"});
  visit(e.lever_damping_loss, FieldInfo{"lever_damping_loss", "E_c", "J", -kInfinity, kInfinity, "lever damping loss"});
  visit(e.screw_friction_loss, FieldInfo{"screw_friction_loss", "E_mu", "J", -kInfinity, kInfinity, "ball-screw friction loss"});
  visit(e.end_stop_damping_loss, FieldInfo{"end_stop_damping_loss", "E_e", "J", -kInfinity, kInfinity, "end-stop damping loss"});
  visit(e.diaphragm_work, FieldInfo{"diaphragm_work", "W_c", "J", -kInfinity, kInfinity, "work done on the diaphragm"});
  visit(e.disturbance_work, FieldInfo{"disturbance_work", "W_d", "J", -kInfinity, kInfinity, "work done by the disturbance"});
  visit(e.conversion_mismatch, FieldInfo{"conversion_mismatch", "E_Kb", "J", -kInfinity, kInfinity, "(Km - Kb) i omega integral"});
}

/// Full closed-loop state.
template <class T>
struct ClosedLoopState {
  ActuatorState<T> plant;
  ControllerState<T> controller;
  EnergyState<T> energy;
};

template <class T, class Visitor>
void VisitFields(ClosedLoopState<T>& s, Visitor&& visit) {
  VisitFields(s.plant, [&](T& x, const FieldInfo& i) { visit("plant", x, i); });
  VisitFields(s.controller, [&](T& x, const FieldInfo& i) { visit("controller", x, i); });
  VisitFields(s.energy, [&](T& x, const FieldInfo& i) { visit("energy", x, i); });
}

inline constexpr std::size_t kClosedLoopStateSize = 15;

template <class T>
std::array<T, kClosedLoopStateSize> PackState(const ClosedLoopState<T>& s) {
  std::array<T, kClosedLoopStateSize> x{};
  auto copy = s;
  std::size_t n = 0;
  VisitFields(copy, [&](const char*, T& v, const FieldInfo&) { x[n++] = v; });
  return x;
}

template <class T>
ClosedLoopState<T> UnpackState(const std::array<T, kClosedLoopStateSize>& x) {
  ClosedLoopState<T> s;
  std::size_t n = 0;
  VisitFields(s, [&](const char*, T& v, const FieldInfo&) { v = x[n++]; });
  return s;
}

/// "group.name_unit" column names of the packed state, e.g. "plant.motor_angle_rad".
inline std::vector<std::string> ClosedLoopStateNames() {
  ClosedLoopState<double> s;
  std::vector<std::string> names;
  VisitFields(s, [&](const char* group, double&, const FieldInfo& info) {
    std::string unit = info.unit;
    for (char& c : unit)
      if (c == '*' || c == '/' || c == '^') c = '_';
    names.push_back(std::string(group) + "." + info.name + "_" + unit);
  });
  return names;
}

/// How a set point is given in a scenario.
enum class SetpointKind {
  motor_angle,    ///< θm* [rad]
  normal_force,   ///< target Fn [N], through the force lookup
  piston_travel,  ///< target lp [m]
};

/// The force-aided actuator in closed loop.
template <class T>
struct ForceAidedSystem {
  using Scalar = T;
  static constexpr std::size_t kStateSize = kClosedLoopStateSize;
  using StateVector = std::array<T, kStateSize>;

  ActuatorParams<T> actuator;
  DynamicsParams<T> dynamics;
  ControllerParams<T> controller;
  SaturationModel saturation{SaturationModel::smooth};

  static std::vector<std::string> StateNames() { return ClosedLoopStateNames(); }

  /// At rest at motor angle θm0 [rad], zero current, integrators zero.
  StateVector InitialState(const T& motor_angle) const {
    ClosedLoopState<T> s;
    s.plant = ActuatorStateAtRest(motor_angle);
    s.controller = ControllerStateAtRest(motor_angle);
    return PackState(s);
  }

  /// In equilibrium at motor angle θm0 [rad] with the command θm* = θm0 and the constant
  /// disturbance Fd [N]: ωm = 0; i = the current whose torque holds the lever (the plant's
  /// acceleration at rest is affine in i: i = −a(0)/(a(1 A) − a(0)) A); the position
  /// integrator z = Tpi i / Kpp and the current integrator w = Tii R i / Kip, so that the
  /// PID commands exactly i (e = 0, ŵ = 0) and the PI applies V = R i (ei = 0, ωm = 0).
  /// Every rate of the plant and the controller is then zero (energy states start at 0).
  /// The current is computed without screw friction: the frictionless holding point of
  /// the quasi-static model (33), an equilibrium of every friction law (smooth friction
  /// vanishes at rest; stick-slip holds it). It is an equilibrium only while both
  /// saturations are the identity: |i| ≤ i_max − w_i/2 and |R i| ≤ Vs − w_V/2 with the
  /// smooth law (|i| ≤ i_max, |R i| ≤ Vs exact); callers check it with Derivative.
  StateVector EquilibriumState(const T& motor_angle, const T& disturbance_force) const {
    ClosedLoopState<T> s;
    s.plant = ActuatorStateAtRest(motor_angle);
    s.controller = ControllerStateAtRest(motor_angle);
    DynamicsParams<T> frictionless = dynamics;
    frictionless.friction_law = FrictionLaw::frictionless;
    auto acceleration_at = [&](const T& current) {
      ActuatorState<T> x = s.plant;
      x.current = current;
      return EvaluateActuatorForces(actuator, frictionless, x, ActuatorInput<T>{T(0.0), disturbance_force}).motor_acceleration;
    };
    const T a0 = acceleration_at(T(0.0));
    const T current = -a0 / (acceleration_at(T(1.0)) - a0);
    s.plant.current = current;
    s.controller.position_error_integral = controller.position_integral_time * current / controller.position_gain;
    s.controller.current_error_integral =
        controller.current_integral_time * actuator.motor.coil_resistance * current / controller.current_gain;
    return PackState(s);
  }

  /// θm* [rad] for a set point of the given kind (SI value).
  T MotorAngleCommand(SetpointKind kind, double value) const {
    switch (kind) {
      case SetpointKind::motor_angle: return T(value);
      case SetpointKind::normal_force:
        return MotorAngleForNormalForce(actuator, T(value), controller.release_motor_angle);
      case SetpointKind::piston_travel:
        if (!(value > 0.0)) return controller.release_motor_angle;
        return MotorAngleFromLeverAngle(actuator.lever, ScrewTravelPerRadian(actuator.screw),
                                        LeverAngleFromPistonTravel(actuator.lever, T(value)));
    }
    return T(value);
  }

  /// Derivative, Outputs and KinematicOutputs with the quantities derived from the
  /// parameters (DeriveScrewParams: tan αb) computed once, by Prepare, for an integrator
  /// that evaluates them many times at the same parameters; the same values bit for bit.
  /// Refers to the system it came from: valid while that lives, unchanged.
  struct Prepared {
    const ForceAidedSystem* system;
    DerivedScrewParams<T> screw;
    CLUTCHOPT_FLATTEN void Derivative(const StateVector& packed, const T& motor_angle_command,
                                      const T& disturbance_force, StateVector& rate_packed,
                                      bool energy_rates = true) const {
      system->DerivativeWith(screw, packed, motor_angle_command, disturbance_force, rate_packed, energy_rates);
    }
    CLUTCHOPT_FLATTEN SampleOutputs<T> Outputs(const StateVector& packed, const T& motor_angle_command,
                                               const T& disturbance_force) const {
      return system->OutputsWith(screw, packed, motor_angle_command, disturbance_force);
    }
    CLUTCHOPT_FLATTEN SampleOutputs<T> KinematicOutputs(const StateVector& packed, const T& motor_angle_command,
                                                        const T& disturbance_force) const {
      return system->KinematicOutputsWith(screw, packed, motor_angle_command, disturbance_force);
    }
  };

  Prepared Prepare() const { return Prepared{this, DeriveScrewParams(actuator.screw)}; }

  /// dX/dt. With energy_rates = false the energy rates are left zero and not computed
  /// (no other rate depends on them: for a caller that does not integrate the energies).
  /// Derives the screw's parameters at every call; an integrator uses Prepare().
  void Derivative(const StateVector& packed, const T& motor_angle_command, const T& disturbance_force,
                  StateVector& rate_packed, bool energy_rates = true) const {
    DerivativeWith(DeriveScrewParams(actuator.screw), packed, motor_angle_command, disturbance_force, rate_packed,
                   energy_rates);
  }

  /// Derivative with the screw's derived parameters given (Prepared::Derivative).
  CLUTCHOPT_FLATTEN void DerivativeWith(const DerivedScrewParams<T>& screw, const StateVector& packed,
                                        const T& motor_angle_command, const T& disturbance_force,
                                        StateVector& rate_packed, bool energy_rates = true) const {
    const ClosedLoopState<T> s = UnpackState(packed);
    const ControllerOutput<T> c = EvaluateController(controller, actuator.limits, saturation, s.controller,
                                                     motor_angle_command, s.plant.motor_angle, s.plant.current);
    const ActuatorInput<T> u{c.voltage, disturbance_force};
    const ActuatorForces<T> f = EvaluateActuatorForces(actuator, screw, dynamics, s.plant, u, ForceDetail::rates);
    ClosedLoopState<T> r;
    r.plant.motor_angle = s.plant.motor_speed;
    r.plant.motor_speed = f.motor_acceleration;
    r.plant.current = f.current_rate;
    r.controller = c.rate;
    if (!energy_rates) {
      rate_packed = PackState(r);
      return;
    }
    const PowerFlows<T> w = EvaluatePowerFlows(actuator, dynamics, s.plant, u, f);
    r.energy.electrical_input = w.electrical_input;
    r.energy.resistive_loss = w.resistive_loss;
    r.energy.motor_viscous_loss = w.motor_viscous_loss;
    r.energy.lever_damping_loss = w.lever_damping_loss;
    r.energy.screw_friction_loss = w.screw_friction_loss;
    r.energy.end_stop_damping_loss = w.end_stop_damping_loss;
    r.energy.diaphragm_work = w.diaphragm_power;
    r.energy.disturbance_work = w.disturbance_power;
    r.energy.conversion_mismatch = w.conversion_mismatch;
    rate_packed = PackState(r);
  }

  SampleOutputs<T> Outputs(const StateVector& packed, const T& motor_angle_command, const T& disturbance_force) const {
    return OutputsWith(DeriveScrewParams(actuator.screw), packed, motor_angle_command, disturbance_force);
  }

  /// Outputs with the screw's derived parameters given (Prepared::Outputs).
  CLUTCHOPT_FLATTEN SampleOutputs<T> OutputsWith(const DerivedScrewParams<T>& screw, const StateVector& packed,
                                                 const T& motor_angle_command, const T& disturbance_force) const {
    const ClosedLoopState<T> s = UnpackState(packed);
    const ControllerOutput<T> c = EvaluateController(controller, actuator.limits, saturation, s.controller,
                                                     motor_angle_command, s.plant.motor_angle, s.plant.current);
    const ActuatorInput<T> u{c.voltage, disturbance_force};
    const ActuatorForces<T> f = EvaluateActuatorForces(actuator, screw, dynamics, s.plant, u);
    SampleOutputs<T> o;
    o.motor_angle = s.plant.motor_angle;
    o.motor_speed = s.plant.motor_speed;
    o.current = s.plant.current;
    o.motor_angle_command = motor_angle_command;
    o.current_command = c.current_command;
    o.voltage = c.voltage;
    o.disturbance_force = disturbance_force;
    o.lever_angle = f.lever_angle;
    o.piston_travel = f.piston_travel;
    o.normal_force = f.normal_force;
    o.piston_force = f.piston_force;
    o.aiding_force = f.aiding_force;
    o.slider_force = f.slider_force;
    o.motor_torque = f.motor_torque;
    o.motor_load_torque = f.motor_load_torque;
    o.electrical_power = c.voltage * s.plant.current;
    o.electrical_energy = s.energy.electrical_input;
    o.stored_energy = StoredEnergy(actuator, s.plant, f);
    o.stuck = f.stuck;
    return o;
  }

  /// The outputs that follow from the state, the command and the disturbance through the
  /// kinematics alone — θm, ωm, i, θm*, Fd, θ, lp, Fc, Fn (the same functions as Outputs,
  /// so the same values) — without the controller and the force balance; every other
  /// output is NaN, so that a use of one shows.
  SampleOutputs<T> KinematicOutputs(const StateVector& packed, const T& motor_angle_command,
                                    const T& disturbance_force) const {
    return KinematicOutputsWith(DeriveScrewParams(actuator.screw), packed, motor_angle_command, disturbance_force);
  }

  /// KinematicOutputs with the screw's derived parameters given (Prepared::KinematicOutputs).
  CLUTCHOPT_FLATTEN SampleOutputs<T> KinematicOutputsWith(const DerivedScrewParams<T>& screw, const StateVector& packed,
                                                          const T& motor_angle_command,
                                                          const T& disturbance_force) const {
    const ActuatorState<T> plant = UnpackState(packed).plant;
    SampleOutputs<T> o;
    VisitOutputs(o, [](const char*, T& value) { value = NotANumber<T>(); });
    o.motor_angle = plant.motor_angle;
    o.motor_speed = plant.motor_speed;
    o.current = plant.current;
    o.motor_angle_command = motor_angle_command;
    o.disturbance_force = disturbance_force;
    // θ and lp from tan θ, as EvaluateActuatorForces computes them (the same bits).
    const T lever_tangent = LeverTangentFromMotorAngle(actuator.lever, screw.travel_per_radian, plant.motor_angle);
    using std::atan;
    o.lever_angle = atan(lever_tangent);
    o.piston_travel = actuator.lever.piston_arm * lever_tangent;
    o.piston_force = PistonForce(actuator.diaphragm, o.piston_travel);
    o.normal_force = NormalForce(actuator.diaphragm, o.piston_travel);
    return o;
  }
};

/// Energy-balance residual [J]: E_in + W_d − losses − W_c − (E_stored(t) − E_stored(0)).
/// Zero up to the integration error when Kb = Km (else it equals −E_Kb).
template <class T>
T EnergyBalanceResidual(const ForceAidedSystem<T>& system, const std::array<T, kClosedLoopStateSize>& initial,
                        const std::array<T, kClosedLoopStateSize>& final_state) {
  auto stored = [&](const std::array<T, kClosedLoopStateSize>& packed) {
    const ClosedLoopState<T> s = UnpackState(packed);
    const ActuatorForces<T> f = EvaluateActuatorForces(system.actuator, system.dynamics, s.plant, ActuatorInput<T>{});
    return StoredEnergy(system.actuator, s.plant, f);
  };
  const EnergyState<T> e = UnpackState(final_state).energy;
  return e.electrical_input + e.disturbance_work + e.conversion_mismatch - e.resistive_loss - e.motor_viscous_loss -
         e.lever_damping_loss - e.screw_friction_loss - e.end_stop_damping_loss - e.diaphragm_work -
         (stored(final_state) - stored(initial));
}

/// Copies every visited scalar of `from` (scalar T) into `to` (scalar U), e.g. double →
/// ceres::Jet; structs without a VisitFields of this shape are not accepted.
template <class U, class T, template <class> class Struct>
Struct<U> CastFields(const Struct<T>& from) {
  auto source = from;
  std::vector<double> values;
  VisitFields(source, [&](T& x, const FieldInfo&) { values.push_back(ValueOf(x)); });
  Struct<U> to;
  std::size_t n = 0;
  VisitFields(to, [&](U& x, const FieldInfo&) { x = U(values[n++]); });
  return to;
}

/// The same closed loop with scalar U (e.g. to seed Jets in chosen parameters).
template <class U, class T>
ForceAidedSystem<U> CastSystem(const ForceAidedSystem<T>& system) {
  ForceAidedSystem<U> result;
  result.actuator = CastParams<U>(system.actuator);
  result.dynamics.friction = CastFields<U>(system.dynamics.friction);
  result.dynamics.end_stops = CastFields<U>(system.dynamics.end_stops);
  result.dynamics.friction_law = system.dynamics.friction_law;
  result.dynamics.end_stop_model = system.dynamics.end_stop_model;
  result.controller = CastFields<U>(system.controller);
  result.saturation = system.saturation;
  return result;
}

}  // namespace clutchopt
