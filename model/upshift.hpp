// The 1st → 2nd clutch-to-clutch upshift of Liu et al. 2017 (Figs. 12, 21, 22): the
// driveline (18)-(27), the engine map (23), the shift controller of Fig. 12 and two
// force-aided clutch actuators, integrated together with fixed-step RK4 (templated on T,
// so ceres::Jet carries derivatives through a whole shift), plus the shift metrics.
//
// Scenario (decisions, each a parameter):
//  - Shift point: the shift is commanded when the car, accelerating in 1st at 25 %
//    throttle, has the engine at 2500 rpm (V = 20.4 km/h), a usual part-throttle 1-2 shift
//    speed; after the shift the engine runs at 2500 · i2/i1 = 1435 rpm, above idle.
//    The run starts `pre_shift_time` before the command from the quasi-steady state of
//    the locked 1st-gear driveline (LockedAcceleratingState); the throttle stays at 25 %
//    (no engine torque intervention, as in the paper).
//  - Actuators: both clutches use the same force-aided actuator (ActuatorParams). The
//    shift controller's force targets pass through the force lookup (28) (target Fn →
//    motor-angle command, model/controller.hpp); ActuatorModel chooses what moves the motor:
//      dynamic (default): the reduced actuator dynamics (D1)-(D2) of
//        model/actuator_dynamics.hpp under the cascaded PID/PI controller (29)-(31) of
//        model/controller.hpp, one plant + controller per clutch; Fn = (16) at lp(θm).
//        Each actuator starts at rest in its holding equilibrium (frictionless holding
//        current, integrators preset so the controller outputs it).
//      quasi_static: the motor follows the command along a rate-limited reference motion,
//        ωref = ωmax tanh(ωa (θm* − θm) / ωmax),  ωm' = (ωref − ωm) / τm,
//        with ωmax = 0.9 Vs / Kb (90 % of the no-load speed), ωa = 40 1/s, τm = 5 ms;
//        the motor torque from the quasi-static lever balance (33) through the screw
//        (3)-(8), Tmo = rm Fm tan(αb + atan(μBk σ)), σ = tanh(ωm / 1 rad/s) sign(Fm), plus
//        the rotor's own inertia and viscous friction: Km i = Im ωm' + Kf ωm + Tmo;
//        V = R i + Kb ωm (L di/dt neglected, L/R = 0.7 ms).
//    Fig. 22: a third actuator, identical to the oncoming one but without the aiding spring
//    (Fp = Ks = 0), receives the same motor-angle commands and runs beside it (it does not
//    act on the driveline). With the quasi-static model its motion, hence its normal-force
//    profile, is the same by construction; with the dynamic model the controller makes it
//    follow the same commands and the metrics report how far its Fn strays.
//  - Integration: RK4 with step h (2e-5 s default: the smooth clutch law is stiff, its
//    slip mode has a rate up to μs N Rcp Fn ξ Rcp (1/Id2 + r1²/Ifd,eq) ≈ 1e5 1/s at 3000 N);
//    the shift controller samples every `control_period` (1 ms, a TCU task rate) and holds.
//    With the exact clutch law the lock-up state machine of model/driveline.hpp runs after
//    every step: a locked clutch unlocks when its constraint torque exceeds μs N Rcp Fn; a
//    slipping clutch whose slip changes sign locks (LockClutch projects the speeds and
//    books the kinetic energy lost).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/actuator_dynamics.hpp"
#include "model/actuator_params.hpp"
#include "model/clutch_torque.hpp"
#include "model/controller.hpp"
#include "model/driveline.hpp"
#include "model/engine_map.hpp"
#include "model/quasi_static.hpp"
#include "model/scalar.hpp"
#include "model/shift_control.hpp"

namespace clutchopt {

enum class ActuatorModel {
  dynamic,       ///< (D1)-(D2) plant under the cascaded controller (28)-(31)
  quasi_static,  ///< rate-limited reference motion + quasi-static torque balance (see above)
};

inline const char* ActuatorModelName(ActuatorModel model) {
  return model == ActuatorModel::dynamic ? "dynamic" : "quasi-static";
}

inline ActuatorModel ParseActuatorModel(const std::string& name) {
  if (name == "dynamic") return ActuatorModel::dynamic;
  if (name == "quasi-static") return ActuatorModel::quasi_static;
  throw std::invalid_argument("unknown actuator model '" + name + "'; expected dynamic or quasi-static");
}

/// Parameters of the quasi-static actuator motion (ActuatorModel::quasi_static).
template <class T>
struct ReferenceMotionParams {
  /// ωa, position gain of the reference motion [1/s], (0, 1e4].
  T position_gain{40.0};
  /// Fraction of the no-load speed Vs/Kb the motion may reach [1], (0, 1].
  T speed_fraction{0.9};
  /// τm, speed lag [s], (0, 1].
  T speed_lag{5e-3};
  /// ω_w, speed width of the smooth screw-friction direction σ [rad/s], (0, 100].
  T friction_speed_width{1.0};
};

template <class T, class Visitor>
void VisitFields(ReferenceMotionParams<T>& p, Visitor&& visit) {
  visit(p.position_gain, FieldInfo{"position_gain", "omega_a", "1/s", 1e-6, 1e4, "quasi-static actuator: position gain of the reference motion"});
  visit(p.speed_fraction, FieldInfo{"speed_fraction", "f_w", "1", 1e-6, 1.0, "quasi-static actuator: fraction of the no-load speed"});
  visit(p.speed_lag, FieldInfo{"speed_lag", "tau_m", "s", 1e-6, 1.0, "quasi-static actuator: speed lag"});
  visit(p.friction_speed_width, FieldInfo{"friction_speed_width", "omega_w", "rad/s", 1e-6, 100.0, "quasi-static actuator: width of the screw-friction direction"});
}

/// Everything that defines one upshift run.
template <class T>
struct UpshiftParams {
  DrivelineParams<T> driveline;
  EngineParams<T> engine;
  ShiftParams<T> shift;
  ReferenceMotionParams<T> motion;
  /// Engine speed at the shift command [rad/s], (0, 700]; 2500 rpm.
  T shift_engine_speed{2500.0 * kRadPerSecondPerRpm};
  /// The force-aided actuator of both clutches (Table 3, docs/model.md decisions).
  ActuatorParams<T> actuator;
  /// Friction widths and end stops of the dynamic actuator model.
  DynamicsParams<T> dynamics;
  /// The cascaded actuator controller (docs/model.md baseline gains).
  ControllerParams<T> controller;
};

/// Non-scalar settings of a run.
struct UpshiftSettings {
  double time_step = 2e-5;          ///< h [s]
  double control_period = 1e-3;     ///< shift-controller sample period [s]
  double sample_period = 1e-3;      ///< period of the recorded samples [s]
  double pre_shift_time = 0.1;      ///< simulated time before the shift command [s]
  double post_shift_time = 0.25;    ///< simulated time after the end phase ends [s]
  ClutchFrictionLaw friction_law = ClutchFrictionLaw::smooth;
  ActuatorModel actuator_model = ActuatorModel::dynamic;
  SaturationModel saturation = SaturationModel::smooth;  ///< controller saturations (dynamic model)
  bool end_on_slip = true;          ///< inertia phase ends at s ≤ s_lock (false: at t_i)
  bool record = true;               ///< keep the samples (false: metrics only)
};

/// Visits every scalar as visit(group, value, info): groups driveline, clutch, engine,
/// shift, motion, upshift (shift_engine_speed); the actuator's own fields are not visited
/// here (they come from the actuator parameter set, model/actuator_params.hpp), nor
/// are the actuator dynamics and controller (their own VisitFields).
template <class T, class Visitor>
void VisitFields(UpshiftParams<T>& p, Visitor&& visit) {
  VisitFields(p.driveline, visit);
  VisitFields(p.engine, [&](T& x, const FieldInfo& i) { visit("engine", x, i); });
  VisitFields(p.shift, [&](T& x, const FieldInfo& i) { visit("shift", x, i); });
  VisitFields(p.motion, [&](T& x, const FieldInfo& i) { visit("motion", x, i); });
  visit("upshift", p.shift_engine_speed,
        FieldInfo{"shift_engine_speed", "w_shift", "rad/s", 1.0, 700.0, "engine speed at the shift command (shift point)"});
}

/// The same parameters with scalar type U.
template <class U, class T>
UpshiftParams<U> CastUpshiftParams(const UpshiftParams<T>& source) {
  auto copy = source;
  std::vector<double> values;
  VisitFields(copy, [&](const char*, T& x, const FieldInfo&) { values.push_back(ValueOf(x)); });
  UpshiftParams<U> result;
  std::size_t index = 0;
  VisitFields(result, [&](const char*, U& x, const FieldInfo&) { x = U(values[index++]); });
  result.actuator = CastParams<U>(source.actuator);
  auto copy_fields = [](auto from, auto& to) {
    std::vector<double> v;
    VisitFields(from, [&](auto& x, const FieldInfo&) { v.push_back(ValueOf(x)); });
    std::size_t n = 0;
    VisitFields(to, [&](U& x, const FieldInfo&) { x = U(v[n++]); });
  };
  copy_fields(source.dynamics.friction, result.dynamics.friction);
  copy_fields(source.dynamics.end_stops, result.dynamics.end_stops);
  result.dynamics.friction_law = source.dynamics.friction_law;
  result.dynamics.end_stop_model = source.dynamics.end_stop_model;
  copy_fields(source.controller, result.controller);
  return result;
}

/// One recorded sample (doubles; units in the names).
struct UpshiftSample {
  double time_s, phase;
  double motor_angle_command_1_rad, motor_angle_command_2_rad, motor_angle_1_rad, motor_angle_2_rad;
  double motor_speed_1_rad_per_s, motor_speed_2_rad_per_s, motor_current_1_A, motor_current_2_A;
  double motor_voltage_1_V, motor_voltage_2_V, motor_power_1_W, motor_power_2_W;
  double motor_power_2_no_spring_W, motor_current_2_no_spring_A, motor_torque_2_Nm, motor_torque_2_no_spring_Nm;
  double normal_force_target_1_N, normal_force_target_2_N, normal_force_1_N, normal_force_2_N, normal_force_2_no_spring_N;
  double engine_speed_rad_per_s, secondary_speed_rad_per_s, first_gear_input_speed_rad_per_s, second_gear_input_speed_rad_per_s;
  double slip_1_rad_per_s, slip_2_rad_per_s, slip_reference_rad_per_s;
  double engine_torque_Nm, clutch_torque_1_Nm, clutch_torque_2_Nm, output_torque_Nm;
  double vehicle_speed_m_per_s, vehicle_acceleration_m_per_s2, vehicle_jerk_m_per_s3;
  double clutch_lock;  ///< 0 none, 1 first, 2 second (exact law)
};

/// Column names of UpshiftSample in declaration order (units in the names; "_1" marks a
/// dimensionless code: shift_phase_1 = ShiftPhase 0..4, locked_clutch_1 = 0 none, 1, 2),
/// and the values of a sample.
inline std::vector<std::string> UpshiftSampleNames() {
  return {"time_s", "shift_phase_1", "motor_angle_command_1_rad", "motor_angle_command_2_rad", "motor_angle_1_rad",
          "motor_angle_2_rad", "motor_speed_1_rad_per_s", "motor_speed_2_rad_per_s", "motor_current_1_A",
          "motor_current_2_A", "motor_voltage_1_V", "motor_voltage_2_V", "motor_power_1_W", "motor_power_2_W",
          "motor_power_2_no_spring_W", "motor_current_2_no_spring_A", "motor_torque_2_Nm", "motor_torque_2_no_spring_Nm",
          "normal_force_target_1_N", "normal_force_target_2_N", "normal_force_1_N", "normal_force_2_N",
          "normal_force_2_no_spring_N", "engine_speed_rad_per_s", "secondary_speed_rad_per_s", "first_gear_input_speed_rad_per_s",
          "second_gear_input_speed_rad_per_s", "slip_1_rad_per_s", "slip_2_rad_per_s", "slip_reference_rad_per_s",
          "engine_torque_Nm", "clutch_torque_1_Nm", "clutch_torque_2_Nm", "output_torque_Nm", "vehicle_speed_m_per_s",
          "vehicle_acceleration_m_per_s2", "vehicle_jerk_m_per_s3", "locked_clutch_1"};
}
inline std::vector<double> UpshiftSampleValues(const UpshiftSample& s) {
  return {s.time_s, s.phase, s.motor_angle_command_1_rad, s.motor_angle_command_2_rad, s.motor_angle_1_rad,
          s.motor_angle_2_rad, s.motor_speed_1_rad_per_s, s.motor_speed_2_rad_per_s, s.motor_current_1_A,
          s.motor_current_2_A, s.motor_voltage_1_V, s.motor_voltage_2_V, s.motor_power_1_W, s.motor_power_2_W,
          s.motor_power_2_no_spring_W, s.motor_current_2_no_spring_A, s.motor_torque_2_Nm, s.motor_torque_2_no_spring_Nm,
          s.normal_force_target_1_N, s.normal_force_target_2_N, s.normal_force_1_N, s.normal_force_2_N,
          s.normal_force_2_no_spring_N, s.engine_speed_rad_per_s, s.secondary_speed_rad_per_s, s.first_gear_input_speed_rad_per_s,
          s.second_gear_input_speed_rad_per_s, s.slip_1_rad_per_s, s.slip_2_rad_per_s, s.slip_reference_rad_per_s,
          s.engine_torque_Nm, s.clutch_torque_1_Nm, s.clutch_torque_2_Nm, s.output_torque_Nm, s.vehicle_speed_m_per_s,
          s.vehicle_acceleration_m_per_s2, s.vehicle_jerk_m_per_s3, s.clutch_lock};
}

/// Metrics of one shift (times from the shift command). T-valued where they are smooth
/// functions of the parameters (for gradients); peaks are values at the worst sample step.
template <class T>
struct UpshiftMetrics {
  double shift_time_s = 0;           ///< command → end of the inertia phase (oncoming slip ≤ s_lock)
  double fill_phase_s = 0, torque_phase_s = 0, inertia_phase_s = 0, end_phase_s = 0;
  double lock_time_s = -1;           ///< command → oncoming clutch locked (exact law), −1 if never
  T peak_jerk_m_per_s3{0.0};         ///< max |jerk| of the vehicle from the command to the end of the run
  T output_torque_before_Nm{0.0};    ///< Tg at the command
  T output_torque_after_Nm{0.0};     ///< mean Tg over the last 0.1 s of the run (post-shift level)
  T output_torque_min_Nm{0.0};       ///< min Tg from the command to the end of the inertia phase
  T output_torque_max_Nm{0.0};       ///< max Tg from the command to the end of the inertia phase
  T output_torque_lockup_max_Nm{0.0}; ///< max Tg from the end of the inertia phase on
  T output_torque_dip_Nm{0.0};       ///< torque hole: Tg(before) − min Tg (fill, torque, inertia phases)
  T output_torque_rise_Nm{0.0};      ///< inertia torque: max Tg (fill..inertia) − Tg(before)
  T output_torque_spike_Nm{0.0};     ///< lock-up spike: max Tg after the inertia phase − Tg(after)
  T clutch_energy_1_J{0.0};          ///< ∫ Tc1 Δω1 dt from the command on
  T clutch_energy_2_J{0.0};          ///< ∫ Tc2 Δω2 dt from the command on
  T motor_energy_1_J{0.0};           ///< ∫ V1 i1 dt from the command on (net electrical)
  T motor_energy_2_J{0.0};           ///< ∫ V2 i2 dt
  T motor_energy_2_no_spring_J{0.0}; ///< oncoming actuator without the aiding spring, same motion
  T peak_power_1_W{0.0};             ///< max |V1 i1|
  T peak_power_2_W{0.0};             ///< max |V2 i2|
  T peak_power_2_no_spring_W{0.0};   ///< max |V2 i2| without the spring
  T peak_power_2_engaged_W{0.0};     ///< max |V2 i2| from the torque phase on (clamp force acting)
  T peak_power_2_engaged_no_spring_W{0.0};  ///< the same without the spring
  T peak_current_2_A{0.0};           ///< max |i2|
  T peak_current_2_no_spring_A{0.0}; ///< max |i2| without the spring
  T normal_force_2_no_spring_rms_difference_N{0.0};  ///< RMS of Fn2(no spring) − Fn2 from the command on
  T engine_speed_before_rad_per_s{0.0};
  T engine_speed_after_rad_per_s{0.0};
  T engine_work_J{0.0};              ///< ∫ Te ωe dt over the whole run
  T driveline_energy_change_J{0.0};  ///< E(end) − E(start)
  T driveline_losses_J{0.0};         ///< ∫ of every loss over the whole run (clutches included)
  T lock_impact_loss_J{0.0};         ///< kinetic energy lost at lock-up projections (exact law)
  T energy_balance_residual_J{0.0};  ///< work − ΔE − losses − impact losses
  int lock_events = 0, unlock_events = 0;
};

/// Result of a run.
template <class T>
struct UpshiftResult {
  UpshiftMetrics<T> metrics;
  std::vector<UpshiftSample> samples;
  double shift_command_time_s = 0;
};

namespace upshift_detail {

/// Motor quantities of one actuator at one instant.
template <class T>
struct MotorPoint {
  T normal_force{0.0}, load_torque{0.0}, current{0.0}, voltage{0.0}, power{0.0};
};

template <class T>
T NormalForceAtMotorAngle(const ActuatorParams<T>& a, const T& motor_angle) {
  const T lever = LeverAngleFromMotorAngle(a.lever, ScrewTravelPerRadian(a.screw), motor_angle);
  return NormalForce(a.diaphragm, PistonTravelFromLeverAngle(a.lever, lever));
}

template <class T>
MotorPoint<T> QuasiStaticMotor(const ActuatorParams<T>& a, const ReferenceMotionParams<T>& m, const T& motor_angle,
                               const T& motor_speed, const T& motor_acceleration) {
  using std::atan;
  using std::tan;
  using std::tanh;
  MotorPoint<T> q;
  const T lever = LeverAngleFromMotorAngle(a.lever, ScrewTravelPerRadian(a.screw), motor_angle);
  q.normal_force = NormalForce(a.diaphragm, PistonTravelFromLeverAngle(a.lever, lever));
  const T slider = SliderForceToHold(a, lever);
  const T sigma = tanh(motor_speed / m.friction_speed_width) * (ValueOf(slider) >= 0.0 ? 1.0 : -1.0);
  q.load_torque = a.screw.acting_radius * slider * tan(a.screw.lead_angle + atan(a.screw.kinetic_friction * sigma));
  const T shaft = a.motor.rotor_inertia * motor_acceleration + a.motor.viscous_friction * motor_speed + q.load_torque;
  q.current = shaft / a.motor.torque_constant;
  q.voltage = a.motor.coil_resistance * q.current + a.motor.back_emf_constant * motor_speed;
  q.power = q.voltage * q.current;
  return q;
}

/// Motor angle of the kiss point [rad] (lp = a2).
template <class T>
T KissPointMotorAngle(const ActuatorParams<T>& a) {
  return MotorAngleFromLeverAngle(a.lever, ScrewTravelPerRadian(a.screw),
                                  LeverAngleFromPistonTravel(a.lever, a.diaphragm.kiss_point));
}

/// Motor-angle command [rad] for a force target: the lookup (28) for a positive target;
/// otherwise the kiss point when `at_least_kiss` (fill and later phases of the oncoming
/// clutch), else the release position (release_fraction × kiss-point angle).
template <class T>
T MotorAngleCommand(const ActuatorParams<T>& a, const ShiftParams<T>& shift, const T& target, bool at_least_kiss) {
  if (!(ValueOf(target) > 0.0)) return (at_least_kiss ? T(1.0) : shift.release_fraction) * KissPointMotorAngle(a);
  return MotorAngleForNormalForce(a, target);
}

// Flat state: driveline (8); three actuator slots of 7 (θm, ωm, i, z, xf, w, ∫V i dt):
// offgoing, oncoming, oncoming without spring; then the driveline quadratures.
inline constexpr std::size_t kSlotSize = 7;
inline constexpr std::size_t kActuatorSlot[3] = {8, 15, 22};
inline constexpr std::size_t kEngineWork = 29, kClutchHeat1 = 30, kClutchHeat2 = 31, kOtherLosses = 32;
inline constexpr std::size_t kStateSize = 33;

template <class T>
using FlatState = std::array<T, kStateSize>;

template <class T>
DrivelineState<T> Driveline(const FlatState<T>& y) {
  return {y[0], y[1], y[2], y[3], y[4], y[5], y[6], y[7]};
}
template <class T>
void SetDriveline(FlatState<T>& y, const DrivelineState<T>& x) {
  y[0] = x.engine_angle, y[1] = x.engine_speed, y[2] = x.secondary_angle, y[3] = x.secondary_speed;
  y[4] = x.final_drive_angle, y[5] = x.final_drive_speed, y[6] = x.vehicle_angle, y[7] = x.vehicle_speed;
}

/// Rates of one actuator slot and its motor quantities, for either actuator model;
/// `screw` = DeriveScrewParams(a.screw), derived once for the whole simulation.
template <class T>
MotorPoint<T> ActuatorSlotRates(const UpshiftParams<T>& p, const UpshiftSettings& settings, const ActuatorParams<T>& a,
                                const DerivedScrewParams<T>& screw, const T& top_speed, const T& command,
                                const FlatState<T>& y, std::size_t slot, FlatState<T>& d) {
  using std::tanh;
  const T& angle = y[slot];
  const T& speed = y[slot + 1];
  MotorPoint<T> q;
  if (settings.actuator_model == ActuatorModel::quasi_static) {
    const T speed_ref = top_speed * tanh(p.motion.position_gain * (command - angle) / top_speed);
    d[slot] = speed;
    d[slot + 1] = (speed_ref - speed) / p.motion.speed_lag;
    for (std::size_t k = 2; k < 6; ++k) d[slot + k] = T(0.0);
    q = QuasiStaticMotor(a, p.motion, angle, speed, d[slot + 1]);
  } else {
    ActuatorState<T> plant;
    plant.motor_angle = angle;
    plant.motor_speed = speed;
    plant.current = y[slot + 2];
    ControllerState<T> cs;
    cs.position_error_integral = y[slot + 3];
    cs.filtered_motor_angle = y[slot + 4];
    cs.current_error_integral = y[slot + 5];
    const ControllerOutput<T> c =
        EvaluateController(p.controller, a.limits, settings.saturation, cs, command, plant.motor_angle, plant.current);
    const ActuatorInput<T> u{c.voltage, T(0.0)};
    const ActuatorForces<T> f = EvaluateActuatorForces(a, screw, p.dynamics, plant, u);
    d[slot] = speed;
    d[slot + 1] = f.motor_acceleration;
    d[slot + 2] = f.current_rate;
    d[slot + 3] = c.rate.position_error_integral;
    d[slot + 4] = c.rate.filtered_motor_angle;
    d[slot + 5] = c.rate.current_error_integral;
    q.normal_force = f.normal_force;
    q.load_torque = f.motor_load_torque;
    q.current = plant.current;
    q.voltage = c.voltage;
    q.power = c.voltage * plant.current;
  }
  d[slot + 6] = q.power;
  return q;
}

/// Puts an actuator slot at rest at motor angle θm0 [rad]; for the dynamic model in its
/// holding equilibrium: i0 = rm tan(αb) Fm / Km (the smooth screw friction vanishes at
/// rest), z0 = i0 Tpi / Kpp and w0 = R i0 Tii / Kip so that the PID/PI output it.
template <class T>
void InitialiseSlot(const UpshiftParams<T>& p, const ActuatorParams<T>& a, const T& motor_angle, FlatState<T>& y,
                    std::size_t slot, ActuatorModel model) {
  using std::tan;
  for (std::size_t k = 0; k < kSlotSize; ++k) y[slot + k] = T(0.0);
  y[slot] = motor_angle;
  if (model != ActuatorModel::dynamic) return;
  const T lever = LeverAngleFromMotorAngle(a.lever, ScrewTravelPerRadian(a.screw), motor_angle);
  const T current = a.screw.acting_radius * tan(a.screw.lead_angle) * SliderForceToHold(a, lever) / a.motor.torque_constant;
  y[slot + 2] = current;
  y[slot + 3] = current * p.controller.position_integral_time / p.controller.position_gain;
  y[slot + 4] = motor_angle;
  y[slot + 5] = a.motor.coil_resistance * current * p.controller.current_integral_time / p.controller.current_gain;
}

}  // namespace upshift_detail

/// Runs the shift. Throws std::invalid_argument for unusable settings.
template <class T>
UpshiftResult<T> SimulateUpshift(const UpshiftParams<T>& p, const UpshiftSettings& settings) {
  using namespace upshift_detail;
  using std::abs;
  if (!(settings.time_step > 0.0) || !(settings.control_period >= settings.time_step) ||
      !(settings.sample_period > 0.0) || !(settings.pre_shift_time >= 0.0) || !(settings.post_shift_time >= 0.0))
    throw std::invalid_argument("SimulateUpshift: need time_step > 0, control_period >= time_step, sample_period > 0, "
                                "pre_shift_time >= 0, post_shift_time >= 0");
  const double h = settings.time_step;
  const auto steps_per_control = std::max(1L, static_cast<long>(std::llround(settings.control_period / h)));
  const auto steps_per_sample = std::max(1L, static_cast<long>(std::llround(settings.sample_period / h)));
  const double shift_time = settings.pre_shift_time;
  const double duration = shift_time + ValueOf(p.shift.fill_duration) + ValueOf(p.shift.torque_phase_duration) +
                          ValueOf(p.shift.inertia_phase_duration) + ValueOf(p.shift.end_phase_duration) +
                          settings.post_shift_time;
  const auto total_steps = static_cast<long>(std::ceil(duration / h - 1e-9));
  const bool exact = settings.friction_law == ClutchFrictionLaw::exact;

  ActuatorParams<T> no_spring = p.actuator;
  no_spring.spring.preload = T(0.0);
  no_spring.spring.stiffness = T(0.0);
  const ActuatorParams<T>* actuators[3] = {&p.actuator, &p.actuator, &no_spring};
  const DerivedScrewParams<T> screw = DeriveScrewParams(p.actuator.screw);  // the three share the screw
  const T top_speed = p.motion.speed_fraction * p.actuator.limits.supply_voltage / p.actuator.motor.back_emf_constant;

  // Initial state: locked in 1st, accelerating at the shift throttle; it starts earlier
  // than the shift point by the speed gained over pre_shift_time (first order).
  UpshiftResult<T> result;
  result.shift_command_time_s = shift_time;
  const T r1 = OverallRatio(p.driveline, 1);
  const T r2 = OverallRatio(p.driveline, 2);
  T acceleration;
  LockedAcceleratingState(p.driveline, 1, T(p.shift_engine_speed / r1), EngineTorque(p.engine, p.shift_engine_speed),
                          &acceleration);
  const T start_wheel_speed = p.shift_engine_speed / r1 - acceleration * shift_time;
  FlatState<T> y{};
  for (auto& v : y) v = T(0.0);
  SetDriveline(y, LockedAcceleratingState(p.driveline, 1, start_wheel_speed,
                                          EngineTorque(p.engine, T(r1 * start_wheel_speed)), static_cast<T*>(nullptr)));
  InitialiseSlot(p, p.actuator, MotorAngleCommand(p.actuator, p.shift, p.shift.clamp_force, false), y, kActuatorSlot[0],
                 settings.actuator_model);
  const T release = p.shift.release_fraction * KissPointMotorAngle(p.actuator);
  InitialiseSlot(p, p.actuator, release, y, kActuatorSlot[1], settings.actuator_model);
  InitialiseSlot(p, no_spring, release, y, kActuatorSlot[2], settings.actuator_model);
  ClutchLock lock = exact ? ClutchLock::first : ClutchLock::none;
  const T start_energy = DrivelineEnergy(p.driveline, Driveline(y));

  ShiftControllerState<T> controller;
  ShiftCommand<T> command;
  command.normal_force_1 = p.shift.clamp_force;
  T commands[3] = {y[kActuatorSlot[0]], y[kActuatorSlot[1]], y[kActuatorSlot[1]]};
  auto& m = result.metrics;
  double phase_start[5] = {0, -1, -1, -1, -1};
  bool metrics_started = false;
  const long tail_steps = std::min(total_steps, static_cast<long>(std::llround(0.1 / h)));
  T tail_sum{0.0};
  long tail_count = 0;
  T force_difference_sum{0.0};
  long force_difference_count = 0;
  T heat1_at_command{0.0}, heat2_at_command{0.0}, motor_energy_at_command[3] = {T(0.0), T(0.0), T(0.0)};

  auto derivative = [&](const FlatState<T>& s, ClutchLock mode, DrivelineForces<T>* forces_out,
                        DrivelineState<T>* rates_out, MotorPoint<T>* motors_out) {
    FlatState<T> d{};
    MotorPoint<T> motors[3];
    for (int k = 0; k < 3; ++k)
      motors[k] = ActuatorSlotRates(p, settings, *actuators[k], screw, top_speed, commands[k], s, kActuatorSlot[k], d);
    const DrivelineState<T> x = Driveline(s);
    DrivelineInput<T> u;
    u.engine_torque = EngineTorque(p.engine, x.engine_speed);
    u.normal_force_1 = motors[0].normal_force;
    u.normal_force_2 = motors[1].normal_force;
    const DrivelineForces<T> f = CalcDrivelineForces(p.driveline, x, u, settings.friction_law, mode);
    const DrivelineState<T> rates = CalcDrivelineDerivative(p.driveline, x, u, settings.friction_law, mode);
    SetDriveline(d, rates);
    const DrivelinePowers<T> w = CalcDrivelinePowers(p.driveline, x, u, f);
    d[kEngineWork] = w.engine;
    d[kClutchHeat1] = w.clutch_1;
    d[kClutchHeat2] = w.clutch_2;
    d[kOtherLosses] = w.Losses() - w.clutch_1 - w.clutch_2;
    if (forces_out) *forces_out = f;
    if (rates_out) *rates_out = rates;
    if (motors_out)
      for (int k = 0; k < 3; ++k) motors_out[k] = motors[k];
    return d;
  };

  for (long step = 0; step <= total_steps; ++step) {
    const double t = static_cast<double>(step) * h;
    const DrivelineState<T> x = Driveline(y);
    // Controller sample (zero-order hold over the control period).
    if (step % steps_per_control == 0) {
      const T estimate = EngineTorque(p.engine, x.engine_speed);
      const T slip_2 = x.secondary_speed - r2 * x.final_drive_speed;
      const ShiftPhase before = controller.phase;
      command = UpdateShiftController(p.shift, p.driveline.clutch, p.driveline, t + 1e-9, shift_time, estimate, slip_2,
                                      settings.end_on_slip, controller);
      if (controller.phase != before) {
        for (int k = static_cast<int>(before) + 1; k <= static_cast<int>(controller.phase); ++k)
          phase_start[k] = controller.phase_start;
      }
      commands[0] = MotorAngleCommand(p.actuator, p.shift, command.normal_force_1, false);
      commands[1] = MotorAngleCommand(p.actuator, p.shift, command.normal_force_2, controller.phase != ShiftPhase::before);
      commands[2] = commands[1];
    }
    // Outputs at this instant.
    DrivelineForces<T> f;
    DrivelineState<T> rates;
    MotorPoint<T> motors[3];
    const FlatState<T> d = derivative(y, lock, &f, &rates, motors);
    const T wheel_jerk_torque = p.driveline.shaft_stiffness * (x.final_drive_speed - x.vehicle_speed) +
                                p.driveline.shaft_damping * (rates.final_drive_speed - rates.vehicle_speed);
    const T load_slope = (p.driveline.road_load_linear + T(2.0) * p.driveline.road_load_quadratic * x.vehicle_speed *
                                                             p.driveline.wheel_radius) *
                         p.driveline.wheel_radius * p.driveline.wheel_radius;
    const T jerk = (wheel_jerk_torque - load_slope * rates.vehicle_speed) / VehicleInertia(p.driveline) *
                   p.driveline.wheel_radius;
    if (!metrics_started && t >= shift_time - 1e-12) {
      metrics_started = true;
      heat1_at_command = y[kClutchHeat1];
      heat2_at_command = y[kClutchHeat2];
      for (int k = 0; k < 3; ++k) motor_energy_at_command[k] = y[kActuatorSlot[k] + 6];
      m.output_torque_before_Nm = f.output_torque;
      m.output_torque_min_Nm = f.output_torque;
      m.output_torque_max_Nm = f.output_torque;
      m.engine_speed_before_rad_per_s = x.engine_speed;
    }
    if (metrics_started) {
      if (ValueOf(abs(jerk)) > ValueOf(m.peak_jerk_m_per_s3)) m.peak_jerk_m_per_s3 = abs(jerk);
      if (controller.phase != ShiftPhase::end) {
        if (ValueOf(f.output_torque) < ValueOf(m.output_torque_min_Nm)) m.output_torque_min_Nm = f.output_torque;
        if (ValueOf(f.output_torque) > ValueOf(m.output_torque_max_Nm)) m.output_torque_max_Nm = f.output_torque;
      } else if (ValueOf(f.output_torque) > ValueOf(m.output_torque_lockup_max_Nm)) {
        m.output_torque_lockup_max_Nm = f.output_torque;
      }
      if (ValueOf(abs(motors[0].power)) > ValueOf(m.peak_power_1_W)) m.peak_power_1_W = abs(motors[0].power);
      if (ValueOf(abs(motors[1].power)) > ValueOf(m.peak_power_2_W)) m.peak_power_2_W = abs(motors[1].power);
      if (ValueOf(abs(motors[2].power)) > ValueOf(m.peak_power_2_no_spring_W)) m.peak_power_2_no_spring_W = abs(motors[2].power);
      if (ValueOf(abs(motors[1].current)) > ValueOf(m.peak_current_2_A)) m.peak_current_2_A = abs(motors[1].current);
      if (ValueOf(abs(motors[2].current)) > ValueOf(m.peak_current_2_no_spring_A)) m.peak_current_2_no_spring_A = abs(motors[2].current);
      if (controller.phase >= ShiftPhase::torque) {
        if (ValueOf(abs(motors[1].power)) > ValueOf(m.peak_power_2_engaged_W)) m.peak_power_2_engaged_W = abs(motors[1].power);
        if (ValueOf(abs(motors[2].power)) > ValueOf(m.peak_power_2_engaged_no_spring_W))
          m.peak_power_2_engaged_no_spring_W = abs(motors[2].power);
      }
      const T difference = motors[2].normal_force - motors[1].normal_force;
      force_difference_sum += difference * difference;
      ++force_difference_count;
    }
    if (step >= total_steps - tail_steps) {
      tail_sum += f.output_torque;
      ++tail_count;
    }
    if (settings.record && step % steps_per_sample == 0) {
      UpshiftSample s{};
      const std::size_t a1 = kActuatorSlot[0], a2 = kActuatorSlot[1];
      s.time_s = t;
      s.phase = static_cast<double>(controller.phase);
      s.motor_angle_command_1_rad = ValueOf(commands[0]);
      s.motor_angle_command_2_rad = ValueOf(commands[1]);
      s.motor_angle_1_rad = ValueOf(y[a1]);
      s.motor_angle_2_rad = ValueOf(y[a2]);
      s.motor_speed_1_rad_per_s = ValueOf(y[a1 + 1]);
      s.motor_speed_2_rad_per_s = ValueOf(y[a2 + 1]);
      s.motor_current_1_A = ValueOf(motors[0].current);
      s.motor_current_2_A = ValueOf(motors[1].current);
      s.motor_voltage_1_V = ValueOf(motors[0].voltage);
      s.motor_voltage_2_V = ValueOf(motors[1].voltage);
      s.motor_power_1_W = ValueOf(motors[0].power);
      s.motor_power_2_W = ValueOf(motors[1].power);
      s.motor_power_2_no_spring_W = ValueOf(motors[2].power);
      s.motor_current_2_no_spring_A = ValueOf(motors[2].current);
      s.motor_torque_2_Nm = ValueOf(motors[1].load_torque);
      s.motor_torque_2_no_spring_Nm = ValueOf(motors[2].load_torque);
      s.normal_force_target_1_N = ValueOf(command.normal_force_1);
      s.normal_force_target_2_N = ValueOf(command.normal_force_2);
      s.normal_force_1_N = ValueOf(motors[0].normal_force);
      s.normal_force_2_N = ValueOf(motors[1].normal_force);
      s.normal_force_2_no_spring_N = ValueOf(motors[2].normal_force);
      s.engine_speed_rad_per_s = ValueOf(x.engine_speed);
      s.secondary_speed_rad_per_s = ValueOf(x.secondary_speed);
      s.first_gear_input_speed_rad_per_s = ValueOf(r1 * x.final_drive_speed);
      s.second_gear_input_speed_rad_per_s = ValueOf(r2 * x.final_drive_speed);
      s.slip_1_rad_per_s = ValueOf(f.slip_1);
      s.slip_2_rad_per_s = ValueOf(f.slip_2);
      s.slip_reference_rad_per_s = ValueOf(command.slip_reference);
      s.engine_torque_Nm = ValueOf(EngineTorque(p.engine, x.engine_speed));
      s.clutch_torque_1_Nm = ValueOf(f.clutch_torque_1);
      s.clutch_torque_2_Nm = ValueOf(f.clutch_torque_2);
      s.output_torque_Nm = ValueOf(f.output_torque);
      s.vehicle_speed_m_per_s = ValueOf(f.vehicle_velocity);
      s.vehicle_acceleration_m_per_s2 = ValueOf(rates.vehicle_speed * p.driveline.wheel_radius);
      s.vehicle_jerk_m_per_s3 = ValueOf(jerk);
      s.clutch_lock = lock == ClutchLock::first ? 1.0 : lock == ClutchLock::second ? 2.0 : 0.0;
      result.samples.push_back(s);
    }
    if (step == total_steps) {
      m.output_torque_after_Nm = tail_sum / T(static_cast<double>(tail_count));
      m.engine_speed_after_rad_per_s = x.engine_speed;
      break;
    }
    // RK4 step with the lock state and commands held.
    const FlatState<T>& k1 = d;
    FlatState<T> stage;
    for (std::size_t i = 0; i < kStateSize; ++i) stage[i] = y[i] + T(0.5 * h) * k1[i];
    const FlatState<T> k2 = derivative(stage, lock, nullptr, nullptr, nullptr);
    for (std::size_t i = 0; i < kStateSize; ++i) stage[i] = y[i] + T(0.5 * h) * k2[i];
    const FlatState<T> k3 = derivative(stage, lock, nullptr, nullptr, nullptr);
    for (std::size_t i = 0; i < kStateSize; ++i) stage[i] = y[i] + T(h) * k3[i];
    const FlatState<T> k4 = derivative(stage, lock, nullptr, nullptr, nullptr);
    for (std::size_t i = 0; i < kStateSize; ++i) y[i] += T(h / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
    if (exact) {
      DrivelineState<T> next = Driveline(y);
      DrivelineInput<T> u;
      u.engine_torque = EngineTorque(p.engine, next.engine_speed);
      u.normal_force_1 = NormalForceAtMotorAngle(p.actuator, y[kActuatorSlot[0]]);
      u.normal_force_2 = NormalForceAtMotorAngle(p.actuator, y[kActuatorSlot[1]]);
      const LockTransition<T> change = UpdateClutchLock(p.driveline, next, u, f.slip_1, f.slip_2, lock);
      if (change.unlocked_clutch) ++m.unlock_events;
      if (change.locked_clutch) {
        ++m.lock_events;
        m.lock_impact_loss_J += change.impact_loss;
        if (change.locked_clutch == 2 && m.lock_time_s < 0) m.lock_time_s = t + h - shift_time;
        SetDriveline(y, next);
      }
    }
  }
  const double end_of_end_phase = phase_start[4] < 0 ? -1 : phase_start[4] + ValueOf(p.shift.end_phase_duration);
  m.fill_phase_s = phase_start[1] < 0 || phase_start[2] < 0 ? 0.0 : phase_start[2] - phase_start[1];
  m.torque_phase_s = phase_start[2] < 0 || phase_start[3] < 0 ? 0.0 : phase_start[3] - phase_start[2];
  m.inertia_phase_s = phase_start[3] < 0 || phase_start[4] < 0 ? -1 : phase_start[4] - phase_start[3];
  m.end_phase_s = phase_start[4] < 0 ? 0 : end_of_end_phase - phase_start[4];
  m.shift_time_s = phase_start[4] < 0 ? -1 : phase_start[4] - shift_time;
  m.output_torque_dip_Nm = m.output_torque_before_Nm - m.output_torque_min_Nm;
  m.output_torque_rise_Nm = m.output_torque_max_Nm - m.output_torque_before_Nm;
  m.output_torque_spike_Nm = m.output_torque_lockup_max_Nm - m.output_torque_after_Nm;
  m.clutch_energy_1_J = y[kClutchHeat1] - heat1_at_command;
  m.clutch_energy_2_J = y[kClutchHeat2] - heat2_at_command;
  m.motor_energy_1_J = y[kActuatorSlot[0] + 6] - motor_energy_at_command[0];
  m.motor_energy_2_J = y[kActuatorSlot[1] + 6] - motor_energy_at_command[1];
  m.motor_energy_2_no_spring_J = y[kActuatorSlot[2] + 6] - motor_energy_at_command[2];
  using std::sqrt;
  if (force_difference_count > 0 && ValueOf(force_difference_sum) > 0.0)
    m.normal_force_2_no_spring_rms_difference_N = sqrt(force_difference_sum / T(static_cast<double>(force_difference_count)));
  m.engine_work_J = y[kEngineWork];
  m.driveline_energy_change_J = DrivelineEnergy(p.driveline, Driveline(y)) - start_energy;
  m.driveline_losses_J = y[kClutchHeat1] + y[kClutchHeat2] + y[kOtherLosses];
  m.energy_balance_residual_J = m.engine_work_J - m.driveline_energy_change_J - m.driveline_losses_J - m.lock_impact_loss_J;
  return result;
}

}  // namespace clutchopt
