// Reduced one-degree-of-freedom dynamics of the force-aided lever actuator (Liu et al.
// 2017, eqs. (1)-(17)), with end stops and an external disturbance force at the piston.
//
// State x = (θm, ωm, i): motor angle [rad], motor speed [rad/s], armature current [A].
// Input u = (V, Fd): motor voltage [V], disturbance force at the piston [N] (positive in
// the engaging direction, +lp: it helps the actuator close the clutch).
//
// Derivation. The lever is tied to the motor by (14), tan θ = k θm / l, k = rm tan αb,
// so θ is not a state:
//   θ = atan(k θm / l),  J = dθ/dθm = (k/l) cos²θ,  J' = dJ/dθm = −2 (k/l) cos θ sin θ J,
//   θ' = J ωm,  θ'' = J ωm' + J' ωm².
// Lever (9)-(10) with the slider moment Fm l / cos²θ (= Fq l / cos θ, Fq = Fm / cos θ), the
// spring moment Ms = Fs l2 sin α (11)-(13), the piston load (Fc − Fd) times its arm a
// (l1 as printed, or l1/cos²θ; PistonArmModel) and the damping c θ':
//   I θ'' = Fm l / cos²θ + Ms − (Fc − Fd) a − c θ'
// solved for the slider force, which is affine in the motor acceleration:
//   Fm = A ωm' + B,   A = (cos²θ / l) I J,
//                     B = (cos²θ / l) [ I J' ωm² − Ms + (Fc − Fd) a + c J ωm ].
// Ball screw (3)-(8), see model/screw_friction.hpp: Tmo = rm G Fm, G = tan(αb + atan μeff).
// Motor (2) with the end-stop torque Tstop:  Im ωm' = Km i − Kf ωm − Tmo − Tstop, hence
//   ωm' = (Km i − Kf ωm − Tstop − rm G B) / (Im + rm G A)                              (D1)
// and (1):  i' = (V − R i − Kb ωm) / L.                                               (D2)
// Im + rm G A is the motor inertia plus the reflected lever inertia (I J² G / tan αb).
// μeff depends on sign(Fm) (smooth: tanh(Fm/Fw)) and Fm on ωm'; G is found by two
// fixed-point passes starting from Fm ≈ B (the reflected inertia is ~0.1 % of Im), and
// (D1) and Fm = A ωm' + B are then evaluated with that G, so the equations stay
// consistent (to rounding): the energy balance below holds for any G. Fm is computed as
// (A Td + Im B) / (Im + rm G A), Td = Km i − Kf ωm − Tstop, the same expression multiplied
// out, which does not cancel when rm G A ≫ Im (a screw near self-locking).
// Stick-slip (Karnopp) law, inside |ωm| < e0: the motor torque for ωm' = 0 is
// Treq = Km i − Kf ωm − Tstop; with Fm = B the screw can hold Treq when it lies between
// rm B tan(αb − atan μsk) and rm B tan(αb + atan μsk); then ωm' = 0 and Tmo = Treq.
// Otherwise it slides with μBk in the direction of Treq − rm tan αb B.
//
// End stops at θm = θlow and θm = θhigh (open and fully worn/over-travel): a penalty
// Tstop = Ke (h(θm − θhigh) − h(θlow − θm)) + ce ωm (h'(θm − θhigh) + h'(θlow − θm)),
// h the exact hinge max(0, x) or the C¹ hinge of width we (EndStopModel); its stored
// energy Ke (H(θm − θhigh) + H(θlow − θm)), H = ∫h.
//
// Energy balance (Kb = Km): with E = ½ L i² + ½ Im ωm² + ½ I θ'² + Uspring(θ) + Ustop,
//   dE/dt = V i − R i² − Kf ωm² − c θ'² − Pfriction − Pstop,damping − (Fc − Fd) a θ'
// where Pfriction = (Tmo − rm tan αb Fm) ωm ≥ 0. Proof: multiply (2) by ωm, (10) by θ',
// use Fm l/cos²θ · θ' = Fm k ωm and Ms θ' = −dUspring/dt; (1) times i gives V i = R i² +
// L i i' + Kb i ωm, and Kb i ωm cancels Km i ωm. With Kb ≠ Km the residual (Km − Kb) i ωm
// appears; it is reported as its own term. See PowerFlows below.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "model/actuator_params.hpp"
#include "model/aiding_force.hpp"
#include "model/ball_screw.hpp"
#include "model/controller.hpp"
#include "model/diaphragm.hpp"
#include "model/field_info.hpp"
#include "model/lever.hpp"
#include "model/motor.hpp"
#include "model/scalar.hpp"
#include "model/screw_friction.hpp"
#include "model/spring.hpp"

namespace clutchopt {

/// Mechanical and electrical state of the actuator.
template <class T>
struct ActuatorState {
  T motor_angle{0.0};  ///< θm [rad]
  T motor_speed{0.0};  ///< ωm [rad/s]
  T current{0.0};      ///< i [A]
};

template <class T, class Visitor>
void VisitFields(ActuatorState<T>& s, Visitor&& visit) {
  visit(s.motor_angle, FieldInfo{"motor_angle", "theta_m", "rad", -kInfinity, kInfinity, "motor angle"});
  visit(s.motor_speed, FieldInfo{"motor_speed", "omega_m", "rad/s", -kInfinity, kInfinity, "motor speed"});
  visit(s.current, FieldInfo{"current", "i", "A", -kInfinity, kInfinity, "armature current"});
}

/// Inputs of the actuator plant.
template <class T>
struct ActuatorInput {
  T voltage{0.0};            ///< V [V]
  T disturbance_force{0.0};  ///< Fd at the piston, + in the engaging direction [N]
};

enum class EndStopModel {
  smooth,  ///< C¹ hinge of width contact_width
  exact,   ///< max(0, penetration)
};

template <class T>
struct EndStopParams {
  /// θlow, motor angle of the open end stop [rad], [-1e3, 1e3]; default 0 (θ = 0).
  T lower_motor_angle{0.0};
  /// θhigh, motor angle of the over-travel end stop [rad], [-1e3, 1e3]; default 47 rad
  /// (lp ≈ 10 mm, the upward diaphragm's valid range).
  T upper_motor_angle{47.0};
  /// Ke, contact stiffness at the motor shaft [N·m/rad], [0, 1e6].
  T stiffness{100.0};
  /// ce, contact damping at the motor shaft [N·m·s/rad], [0, 1e3].
  T damping{0.05};
  /// we, width of the smooth contact hinge [rad], (0, 10].
  T contact_width{1e-3};
};

template <class T, class Visitor>
void VisitFields(EndStopParams<T>& p, Visitor&& visit) {
  visit(p.lower_motor_angle, FieldInfo{"lower_motor_angle", "theta_low", "rad", -1e3, 1e3, "open end stop (motor angle)"});
  visit(p.upper_motor_angle, FieldInfo{"upper_motor_angle", "theta_high", "rad", -1e3, 1e3, "over-travel end stop (motor angle)"});
  visit(p.stiffness, FieldInfo{"stiffness", "K_e", "N*m/rad", 0.0, 1e6, "end-stop contact stiffness at the motor"});
  visit(p.damping, FieldInfo{"damping", "c_e", "N*m*s/rad", 0.0, 1e3, "end-stop contact damping at the motor"});
  visit(p.contact_width, FieldInfo{"contact_width", "w_e", "rad", 1e-9, 10.0, "width of the smooth end-stop hinge"});
}

/// Everything the dynamic model needs beyond ActuatorParams (friction widths, end stops)
/// and the explicit choice of each non-smooth law.
template <class T>
struct DynamicsParams {
  FrictionParams<T> friction;
  EndStopParams<T> end_stops;
  FrictionLaw friction_law{FrictionLaw::smooth};
  EndStopModel end_stop_model{EndStopModel::smooth};
};

template <class T, class Visitor>
void VisitFields(DynamicsParams<T>& p, Visitor&& visit) {
  VisitFields(p.friction, [&](T& x, const FieldInfo& i) { visit("friction", x, i); });
  VisitFields(p.end_stops, [&](T& x, const FieldInfo& i) { visit("end_stops", x, i); });
}

/// Hinge h(x) (exact max(0,x) or C¹ of width w) and its slope h'(x) and integral H(x).
template <class T>
struct HingeValue {
  T value;  ///< h [same unit as x]
  T slope;  ///< h' [1]
  T energy; ///< H = ∫0^x h [unit of x squared]
};

template <class T>
HingeValue<T> Hinge(const T& x, const T& width, EndStopModel model) {
  const double v = ValueOf(x), w = ValueOf(width);
  if (v <= 0.0) return {T(0.0), T(0.0), T(0.0)};
  if (model == EndStopModel::exact) return {x, T(1.0), T(0.5) * x * x};
  if (v < w) return {x * x / (T(2.0) * width), x / width, x * x * x / (T(6.0) * width)};
  return {x - T(0.5) * width, T(1.0),
          width * width / T(6.0) + T(0.5) * (x * x - width * width) - T(0.5) * width * (x - width)};
}

/// End-stop torque on the motor shaft [N·m] (+ opposes positive motion) and the stored
/// contact energy [J].
template <class T>
struct EndStopTorque {
  T torque;          ///< Tstop [N·m]
  T elastic_torque;  ///< spring part of Tstop [N·m]
  T energy;          ///< Ustop [J]
};

template <class T>
EndStopTorque<T> EvaluateEndStops(const EndStopParams<T>& e, EndStopModel model, const T& motor_angle,
                                  const T& motor_speed) {
  const HingeValue<T> upper = Hinge(T(motor_angle - e.upper_motor_angle), e.contact_width, model);
  const HingeValue<T> lower = Hinge(T(e.lower_motor_angle - motor_angle), e.contact_width, model);
  EndStopTorque<T> out;
  out.elastic_torque = e.stiffness * (upper.value - lower.value);
  out.torque = out.elastic_torque + e.damping * motor_speed * (upper.slope + lower.slope);
  out.energy = e.stiffness * (upper.energy + lower.energy);
  return out;
}

/// Every force, torque and power of the plant at one state (what the right-hand side
/// computes on the way), for outputs, metrics and the energy balance.
template <class T>
struct ActuatorForces {
  T lever_angle;         ///< θ [rad]
  T lever_rate;          ///< θ' [rad/s]
  T transmission;        ///< J = dθ/dθm [1]
  T piston_travel;       ///< lp [m]
  T piston_force;        ///< Fc [N]
  T normal_force;        ///< Fn [N]
  T aiding_force;        ///< Fseq [N]
  T spring_moment;       ///< Ms [N·m]
  T piston_moment_arm;   ///< a [m]
  T slider_force;        ///< Fm [N]
  T screw_torque_ratio;  ///< G = Tmo / (rm Fm) [1]
  T lead_tangent;        ///< tan αb [1]
  T motor_load_torque;   ///< Tmo [N·m]
  T motor_torque;        ///< Km i [N·m]
  T end_stop_torque;     ///< Tstop [N·m]
  T end_stop_energy;     ///< Ustop [J]
  T spring_energy;       ///< Uspring [J]
  T stuck;               ///< 1 when the stick-slip law holds the screw, else 0 [1]
  T motor_acceleration;  ///< ωm' [rad/s²]
  T current_rate;        ///< i' [A/s]
};

/// Power flows [W] at one state, for the energy balance (see the header comment).
template <class T>
struct PowerFlows {
  T electrical_input;      ///< V i
  T resistive_loss;        ///< R i²
  T motor_viscous_loss;    ///< Kf ωm²
  T lever_damping_loss;    ///< c θ'²
  T screw_friction_loss;   ///< (Tmo − rm tan αb Fm) ωm
  T end_stop_damping_loss; ///< ce ωm² (h'upper + h'lower)
  T diaphragm_power;       ///< Fc a θ', power into the diaphragm
  T disturbance_power;     ///< Fd a θ', power the disturbance delivers
  T conversion_mismatch;   ///< (Km − Kb) i ωm (0 with Kb = Km)
};

/// What EvaluateActuatorForces computes besides the rates.
enum class ForceDetail {
  everything,  ///< every field of ActuatorForces
  /// only what (D1)-(D2) and PowerFlows need: normal_force, aiding_force and
  /// spring_energy are NaN (not computed; the closed loop's right-hand side reads none)
  rates,
};

/// (D1)-(D2) and everything computed on the way, with the screw's derived parameters
/// `screw` = DeriveScrewParams(p.screw) given (computed once by a caller that evaluates the
/// right-hand side many times at the same parameters: tan αb, from which every
/// tan(αb + atan μ) follows). The lever's cos θ and sin θ, the spring length and the speed
/// part of the smooth friction law are computed once and shared (the spring length and
/// friction the same values as the single-purpose functions bit for bit; lp, cos θ and
/// sin θ from tan θ, to rounding).
template <class T>
ActuatorForces<T> EvaluateActuatorForces(const ActuatorParams<T>& p, const DerivedScrewParams<T>& screw,
                                         const DynamicsParams<T>& d, const ActuatorState<T>& x,
                                         const ActuatorInput<T>& u, ForceDetail detail = ForceDetail::everything) {
  using std::atan;
  using std::sqrt;
  using std::tan;
  ActuatorForces<T> f;
  f.lead_tangent = screw.lead_tangent;
  const T& k = screw.travel_per_radian;  // ScrewTravelPerRadian [m/rad]
  // (14), (17) through t = tan θ = k θm / l: θ = atan t (LeverAngleFromMotorAngle, bit for
  // bit), lp = l1 t, cos θ = 1/√(1 + t²), sin θ = t cos θ — the values of lp, cos θ and
  // sin θ from θ by the single-purpose functions up to rounding (a few ulp), for one sqrt
  // instead of a tan and a sincos per call (a double right-hand side 79 → 48 ns).
  const T lever_tangent = LeverTangentFromMotorAngle(p.lever, k, x.motor_angle);
  f.lever_angle = atan(lever_tangent);
  const T cosine = T(1.0) / sqrt(T(1.0) + lever_tangent * lever_tangent);
  const T sine = lever_tangent * cosine;
  f.transmission = k / p.lever.slider_arm * cosine * cosine;  // LeverAnglePerMotorAngle
  const T transmission_slope = T(-2.0) * (k / p.lever.slider_arm) * cosine * sine * f.transmission;  // J' [1/rad]
  f.lever_rate = f.transmission * x.motor_speed;
  f.piston_travel = p.lever.piston_arm * lever_tangent;  // (17)
  f.piston_force = PistonForce(p.diaphragm, f.piston_travel);
  const T spring_length = SpringLengthFromCosine(p.lever, cosine);
  f.spring_moment = SpringMomentFromLength(p.spring, p.lever, spring_length, sine);
  if (detail == ForceDetail::everything) {
    f.normal_force = NormalForce(p.diaphragm, f.piston_travel);
    f.aiding_force = p.piston_arm_model == PistonArmModel::as_printed  // AidingForce with cos θ, sin θ shared
                         ? AidingForceClosedFormFromTrig(p.spring, p.lever, cosine, sine)
                         : AidingForce(p.spring, p.lever, p.piston_arm_model, f.lever_angle);
    f.spring_energy = SpringEnergyFromLength(p.spring, p.lever, spring_length);
  } else {
    f.normal_force = f.aiding_force = f.spring_energy = NotANumber<T>();
  }
  f.piston_moment_arm = PistonMomentArm(p.lever, p.piston_arm_model, f.lever_angle);
  const EndStopTorque<T> stop = EvaluateEndStops(d.end_stops, d.end_stop_model, x.motor_angle, x.motor_speed);
  f.end_stop_torque = stop.torque;
  f.end_stop_energy = stop.energy;
  f.motor_torque = MotorElectromagneticTorque(p.motor, x.current);

  const T reduction = cosine * cosine / p.lever.slider_arm;                      // cos²θ / l [1/m]
  const T inertia_coefficient = reduction * p.lever.inertia * f.transmission;   // A [N·s²/rad]
  const T load = reduction * (p.lever.inertia * transmission_slope * x.motor_speed * x.motor_speed -
                              f.spring_moment +
                              (f.piston_force - u.disturbance_force) * f.piston_moment_arm +
                              p.lever.damping * f.lever_rate);                   // B [N]
  const T drive = f.motor_torque - p.motor.viscous_friction * x.motor_speed - f.end_stop_torque;  // [N·m]
  auto acceleration_for = [&](const T& ratio) {
    return (drive - p.screw.acting_radius * ratio * load) /
           (p.motor.rotor_inertia + p.screw.acting_radius * ratio * inertia_coefficient);
  };
  // Fm = A ωm' + B with ωm' from (D1), multiplied out: (A drive + Im B) / (Im + rm G A). The
  // same value without A ωm' cancelling B, which near a self-locking screw (rm G A ≫ Im)
  // left only B's rounding (the property tests: G = 1.9e12 gave Fm = −1e-10 N and a
  // friction that delivered power). Its sign is that of A drive + Im B whatever G is (the
  // denominator is positive: ValidateDynamics), so the friction passes below agree on it.
  auto slider_force_for = [&](const T& ratio) {
    return (inertia_coefficient * drive + p.motor.rotor_inertia * load) /
           (p.motor.rotor_inertia + p.screw.acting_radius * ratio * inertia_coefficient);
  };
  f.stuck = T(0.0);
  T ratio = f.lead_tangent;
  switch (d.friction_law) {
    case FrictionLaw::frictionless:
      break;
    case FrictionLaw::smooth: {
      const T speed_factor = SmoothFrictionSpeedFactor(p.screw, d.friction, x.motor_speed);
      T slider_force = load;
      for (int pass = 0; pass < 2; ++pass) {
        ratio = ScrewTorqueRatioFromLeadTangent(
            f.lead_tangent, SmoothFrictionCoefficientFromSpeedFactor(speed_factor, d.friction, slider_force));
        slider_force = slider_force_for(ratio);
      }
      ratio = ScrewTorqueRatioFromLeadTangent(
          f.lead_tangent, SmoothFrictionCoefficientFromSpeedFactor(speed_factor, d.friction, slider_force));
      break;
    }
    case FrictionLaw::stick_slip: {
      using std::abs;
      using std::atan;
      T direction = x.motor_speed;
      if (ValueOf(abs(x.motor_speed)) < ValueOf(d.friction.stick_velocity_window)) {
        const T frictionless = p.screw.acting_radius * f.lead_tangent * load;
        const T bound_a = p.screw.acting_radius * load * tan(p.screw.lead_angle + atan(p.screw.static_friction));
        const T bound_b = p.screw.acting_radius * load * tan(p.screw.lead_angle - atan(p.screw.static_friction));
        const double low = std::min(ValueOf(bound_a), ValueOf(bound_b));
        const double high = std::max(ValueOf(bound_a), ValueOf(bound_b));
        if (ValueOf(drive) >= low && ValueOf(drive) <= high) {
          f.stuck = T(1.0);
          f.slider_force = load;
          f.motor_load_torque = drive;
          f.screw_torque_ratio = ValueOf(load) != 0.0 ? drive / (p.screw.acting_radius * load) : ratio;
          f.motor_acceleration = T(0.0);
          f.current_rate = MotorCurrentRate(p.motor, u.voltage, x.current, x.motor_speed);
          return f;
        }
        direction = drive - frictionless;
      }
      T slider_force = load;
      for (int pass = 0; pass < 2; ++pass) {
        ratio = ScrewTorqueRatioFromLeadTangent(f.lead_tangent, KineticFrictionCoefficient(p.screw, direction, slider_force));
        slider_force = slider_force_for(ratio);
      }
      ratio = ScrewTorqueRatioFromLeadTangent(f.lead_tangent, KineticFrictionCoefficient(p.screw, direction, slider_force));
      break;
    }
  }
  f.screw_torque_ratio = ratio;
  f.motor_acceleration = acceleration_for(ratio);
  f.slider_force = slider_force_for(ratio);
  f.motor_load_torque = p.screw.acting_radius * ratio * f.slider_force;
  f.current_rate = MotorCurrentRate(p.motor, u.voltage, x.current, x.motor_speed);
  return f;
}

/// The same, deriving the screw's parameters (one tan αb) at every call.
template <class T>
ActuatorForces<T> EvaluateActuatorForces(const ActuatorParams<T>& p, const DynamicsParams<T>& d,
                                         const ActuatorState<T>& x, const ActuatorInput<T>& u,
                                         ForceDetail detail = ForceDetail::everything) {
  return EvaluateActuatorForces(p, DeriveScrewParams(p.screw), d, x, u, detail);
}

/// The right-hand side dx/dt of the actuator plant, (D1)-(D2).
template <class T>
ActuatorState<T> ActuatorStateDerivative(const ActuatorParams<T>& p, const DynamicsParams<T>& d,
                                         const ActuatorState<T>& x, const ActuatorInput<T>& u) {
  const ActuatorForces<T> f = EvaluateActuatorForces(p, d, x, u);
  ActuatorState<T> rate;
  rate.motor_angle = x.motor_speed;
  rate.motor_speed = f.motor_acceleration;
  rate.current = f.current_rate;
  return rate;
}

/// Power flows [W] at a state, from the forces computed there.
template <class T>
PowerFlows<T> EvaluatePowerFlows(const ActuatorParams<T>& p, const DynamicsParams<T>& d, const ActuatorState<T>& x,
                                 const ActuatorInput<T>& u, const ActuatorForces<T>& f) {
  using std::tan;
  PowerFlows<T> w;
  w.electrical_input = u.voltage * x.current;
  w.resistive_loss = p.motor.coil_resistance * x.current * x.current;
  w.motor_viscous_loss = p.motor.viscous_friction * x.motor_speed * x.motor_speed;
  w.lever_damping_loss = p.lever.damping * f.lever_rate * f.lever_rate;
  w.screw_friction_loss =
      (f.motor_load_torque - p.screw.acting_radius * f.lead_tangent * f.slider_force) * x.motor_speed;
  const EndStopTorque<T> elastic = EvaluateEndStops(d.end_stops, d.end_stop_model, x.motor_angle, T(0.0));
  w.end_stop_damping_loss = (f.end_stop_torque - elastic.torque) * x.motor_speed;
  w.diaphragm_power = f.piston_force * f.piston_moment_arm * f.lever_rate;
  w.disturbance_power = u.disturbance_force * f.piston_moment_arm * f.lever_rate;
  w.conversion_mismatch = (p.motor.torque_constant - p.motor.back_emf_constant) * x.current * x.motor_speed;
  return w;
}

/// Stored energy [J]: magnetic ½ L i², kinetic ½ Im ωm² + ½ I θ'², spring, end stops.
/// (The diaphragm's energy enters through PowerFlows::diaphragm_power.)
template <class T>
T StoredEnergy(const ActuatorParams<T>& p, const ActuatorState<T>& x, const ActuatorForces<T>& f) {
  return T(0.5) * p.motor.coil_inductance * x.current * x.current +
         T(0.5) * p.motor.rotor_inertia * x.motor_speed * x.motor_speed +
         T(0.5) * p.lever.inertia * f.lever_rate * f.lever_rate + f.spring_energy + f.end_stop_energy;
}

/// The state at rest at motor angle θm [rad] with zero current.
template <class T>
ActuatorState<T> ActuatorStateAtRest(const T& motor_angle) {
  ActuatorState<T> s;
  s.motor_angle = motor_angle;
  s.motor_speed = T(0.0);
  s.current = T(0.0);
  return s;
}

/// Throws std::invalid_argument naming the field ("friction.sliding_velocity_width").
inline void Validate(const DynamicsParams<double>& params) {
  auto p = params;
  VisitFields(p, [](const char* group, double& x, const FieldInfo& info) {
    if (!std::isfinite(x) || x < info.lower || x > info.upper) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%g", x);
      throw std::invalid_argument(std::string(group) + "." + info.name + ": value " + buffer +
                                  " is out of range; allowed " + RangeText(info));
    }
  });
  if (p.end_stops.lower_motor_angle >= p.end_stops.upper_motor_angle)
    throw std::invalid_argument("end_stops.lower_motor_angle: must be below end_stops.upper_motor_angle");
}

/// Validate(dynamics) and the one condition the dynamics put on the actuator: no
/// Painlevé paradox. (D1) divides by the effective inertia Im + rm G A, A = I k cos⁴θ / l²
/// (largest at θ = 0). The friction laws use G anywhere in [tan(αb − atan μsk),
/// tan(αb + atan μsk)] (|μeff| ≤ μsk); when μsk > tan αb the lower end is negative, and if
/// rm |G| I k / l² reaches Im the effective inertia vanishes or turns negative: Coulomb
/// friction then has no consistent sliding solution for one sign of Fm (the property tests
/// found a design whose friction delivered power there). Such a design is refused for
/// the dynamic model; the quasi-static model does not need the condition.
/// Throws std::invalid_argument naming the fields.
inline void ValidateDynamics(const ActuatorParams<double>& actuator, const DynamicsParams<double>& dynamics) {
  Validate(dynamics);
  const auto& s = actuator.screw;
  const double lowest_ratio = std::tan(s.lead_angle - std::atan(s.static_friction));  // G_min [1]
  if (lowest_ratio >= 0.0) return;
  const double l = actuator.lever.slider_arm;
  const double reflected = s.acting_radius * -lowest_ratio * actuator.lever.inertia * ScrewTravelPerRadian(s) / (l * l);
  if (actuator.motor.rotor_inertia > reflected) return;
  char text[640];
  std::snprintf(text, sizeof text,
                "lever.inertia: Painleve's paradox of Coulomb friction: with mu_sk = %g > tan(alpha_b) = %g the "
                "reflected lever inertia rm |G| I k / l^2 = %g kg*m^2 reaches the rotor inertia motor.rotor_inertia = "
                "%g kg*m^2, so the screw has no consistent sliding motion; allowed: a smaller lever.inertia or "
                "screw.static_friction, or a longer lever.slider_arm (the quasi-static model has no such limit)",
                s.static_friction, std::tan(s.lead_angle), reflected, actuator.motor.rotor_inertia);
  throw std::invalid_argument(text);
}

}  // namespace clutchopt
