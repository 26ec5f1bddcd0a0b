// The existing production actuator of Liu et al. 2017 (Fig. 2, Table 1, Appendix),
// rebuilt from its principle. The Appendix equations (36)-(41) are lost in the paper's
// text; only (42), lp = yc0 − (L − l2) tan a, survives. This is clutchopt's model.
//
// Principle: a lever of length L rests on a fulcrum roller O. A preloaded spring presses
// its end S, the diaphragm piston presses its other end C. The motor moves the roller
// along the lever through a power screw, x = |SO| = x0 + k θm (k = rm tan αb of the
// screw), changing the arm ratio; it does not drive the lever's rotation a.
//
// Assumptions (each is a parameter or a stated simplification):
//  A1 The ends S and C move on fixed verticals at horizontal distances x and L − x from
//     the roller (rollers at both ends), so with a = lever angle (0 = lever level, clutch
//     open): lp = (L − x) tan a (eq. (42) with yc0 = 0 and our sign: lp grows with a),
//     spring end ys = −x tan a (it moves down as C moves up).
//  A2 Spring: Fsp = Fsp0 − Ksp x tan a (compression spring above S, preload Fsp0 at a = 0).
//  A3 Generalised forces by virtual work (δys = −tan a δx − x sec²a δa,
//     δlp = −tan a δx + (L − x) sec²a δa, the spring pushes S down with Fsp, the diaphragm
//     pushes C down with Fc − Fd):
//       Qa = sec²a [Fsp x − (Fc − Fd + Fstop)(L − x)]        (lever moment) [N·m]
//       Qx = (Fsp + Fc − Fd + Fstop) tan a                   (push on the roller carriage) [N]
//     Fstop = piston-side end stops at lp = 0 and lp = lp_max (penalty with the C¹ hinge).
//  A4 Kinetic energy ½ Il a'² + ½ mc x'² + ½ Im ωm² (the lever's inertia about the roller is
//     constant; the coupling of a' and x' in the kinetic energy is neglected).
//  A5 Lever: Il a'' = Qa − cl a'. Carriage through the screw, reduced to the motor as in
//     model/actuator_dynamics.hpp: screw load Fload = mc k ωm' − Qx,
//       ωm' = (Km i − Kf ωm − Tstop − rm G (−Qx)) / (Im + rm G mc k),  Tmo = rm G Fload,
//     G = tan(αb + atan μeff) with the smooth friction law of model/screw_friction.hpp.
//  A6 Motor, electrical limits and controller structure are the force-aided actuator's
//     (the paper's 170 W motor is not specified; the same 50 W motor is used by default).
//  A7 Defaults: L = 80 mm (Table 1), roller travel x ∈ [0, 50] mm, Fsp0 = 1800 N,
//     Ksp = 8e4 N/m. The paper gives no spring data; these make the design able to hold
//     3000 N with the upward diaphragm within its roller travel and to hold the kiss point
//     1.6 mm with the downward one with a stability margin of a few newtons (the piston-
//     referred spring rate Ksp x²/(L − x)² ≈ 48 N/mm against the downward diaphragm's
//     Fc'' ≈ −546 N/mm² at its 1.6 mm crest gives a margin of about Keff²/(2|Fc''|) ≈ 2 N).
// Equilibrium at fixed x: Fsp x = (Fc − Fd)(L − x). Its stiffness in lp is
//   Fc' + Ksp x²/(L − x)²  (per unit lp), so a falling diaphragm (Fc' < 0) makes it unstable
// once Fc' < −Ksp x²/(L − x)²: the motor cannot hold the lever, only the roller.
#pragma once

#include <cmath>
#include <stdexcept>

#include "model/actuator_dynamics.hpp"
#include "model/ball_screw.hpp"
#include "model/diaphragm.hpp"
#include "model/electrical_limits.hpp"
#include "model/field_info.hpp"
#include "model/motor.hpp"
#include "model/scalar.hpp"
#include "model/screw_friction.hpp"

namespace clutchopt {

template <class T>
struct ExistingLeverParams {
  /// L, lever length [m], (0, 1]; Table 1: 80 mm.
  T lever_length{0.08};
  /// x0, roller position at θm = 0, measured from the spring end S [m], [0, 1].
  T roller_position_min{0.0};
  /// Fsp0, spring preload at a = 0 [N], [0, 1e5].
  T spring_preload{1800.0};
  /// Ksp, spring stiffness [N/m], [0, 1e9].
  T spring_stiffness{8e4};
  /// Il, lever inertia about the roller [kg·m²], (0, 1].
  T lever_inertia{5e-4};
  /// cl, lever rotary damping [N·m·s/rad], [0, 100].
  T lever_damping{0.5};
  /// mc, mass of the roller carriage [kg], [0, 100].
  T carriage_mass{0.1};
  /// lp_max, piston over-travel stop [m], (0, 0.1].
  T piston_travel_max{10.5e-3};
  /// Kp, stiffness of the piston end stops [N/m], [0, 1e9].
  T piston_stop_stiffness{1e6};
  /// cp, damping of the piston end stops [N·s/m], [0, 1e6].
  T piston_stop_damping{200.0};
  /// wp, width of the smooth stop hinge [m], (0, 0.01].
  T piston_stop_width{1e-5};
};

template <class T, class Visitor>
void VisitFields(ExistingLeverParams<T>& p, Visitor&& visit) {
  visit(p.lever_length, FieldInfo{"lever_length", "L", "m", 1e-4, 1.0, "lever length"});
  visit(p.roller_position_min, FieldInfo{"roller_position_min", "x0", "m", 0.0, 1.0, "roller position at theta_m = 0 (from the spring end)"});
  visit(p.spring_preload, FieldInfo{"spring_preload", "Fsp0", "N", 0.0, 1e5, "lever spring preload"});
  visit(p.spring_stiffness, FieldInfo{"spring_stiffness", "Ksp", "N/m", 0.0, 1e9, "lever spring stiffness"});
  visit(p.lever_inertia, FieldInfo{"lever_inertia", "I_l", "kg*m^2", 1e-9, 1.0, "lever inertia about the roller"});
  visit(p.lever_damping, FieldInfo{"lever_damping", "c_l", "N*m*s/rad", 0.0, 100.0, "lever rotary damping"});
  visit(p.carriage_mass, FieldInfo{"carriage_mass", "m_c", "kg", 0.0, 100.0, "roller carriage mass"});
  visit(p.piston_travel_max, FieldInfo{"piston_travel_max", "lp_max", "m", 1e-6, 0.1, "piston over-travel stop"});
  visit(p.piston_stop_stiffness, FieldInfo{"piston_stop_stiffness", "K_p", "N/m", 0.0, 1e9, "piston end-stop stiffness"});
  visit(p.piston_stop_damping, FieldInfo{"piston_stop_damping", "c_p", "N*s/m", 0.0, 1e6, "piston end-stop damping"});
  visit(p.piston_stop_width, FieldInfo{"piston_stop_width", "w_p", "m", 1e-12, 0.01, "width of the smooth piston stop hinge"});
}

template <class T>
struct ExistingActuatorParams {
  MotorParams<T> motor;
  /// The power screw that moves the roller: lead angle 0.215 rad at rm = 4 mm gives
  /// k = 0.875 mm/rad, so the 50 mm roller travel is 57 rad of motor angle.
  BallScrewParams<T> screw{T(0.215), T(4e-3), T(0.09), T(0.10)};
  ExistingLeverParams<T> lever;
  DiaphragmParams<T> diaphragm;
  ElectricalLimits<T> limits;
  FrictionParams<T> friction;
  /// Roller end stops in motor angle: 0 and 57.1 rad (x = 0 and 50 mm).
  EndStopParams<T> end_stops{T(0.0), T(57.14), T(100.0), T(0.05), T(1e-3)};
  FrictionLaw friction_law{FrictionLaw::smooth};
};

template <class T>
struct ExistingActuatorState {
  T motor_angle{0.0};  ///< θm [rad]
  T motor_speed{0.0};  ///< ωm [rad/s]
  T current{0.0};      ///< i [A]
  T lever_angle{0.0};  ///< a [rad]
  T lever_rate{0.0};   ///< a' [rad/s]
};

template <class T, class Visitor>
void VisitFields(ExistingActuatorState<T>& s, Visitor&& visit) {
  visit(s.motor_angle, FieldInfo{"motor_angle", "theta_m", "rad", -kInfinity, kInfinity, "motor angle"});
  visit(s.motor_speed, FieldInfo{"motor_speed", "omega_m", "rad/s", -kInfinity, kInfinity, "motor speed"});
  visit(s.current, FieldInfo{"current", "i", "A", -kInfinity, kInfinity, "armature current"});
  visit(s.lever_angle, FieldInfo{"lever_angle", "a", "rad", -kInfinity, kInfinity, "lever angle"});
  visit(s.lever_rate, FieldInfo{"lever_rate", "a_dot", "rad/s", -kInfinity, kInfinity, "lever angular rate"});
}

template <class T>
struct ExistingActuatorForces {
  T roller_position;     ///< x [m]
  T piston_travel;       ///< lp [m]
  T piston_force;        ///< Fc [N]
  T normal_force;        ///< Fn [N]
  T spring_force;        ///< Fsp [N]
  T spring_force_at_piston;  ///< Fsp x / (L − x) [N]
  T piston_stop_force;   ///< Fstop [N]
  T lever_moment;        ///< Qa [N·m]
  T carriage_force;      ///< Qx [N]
  T screw_load;          ///< Fload [N]
  T motor_torque;        ///< Km i [N·m]
  T motor_load_torque;   ///< Tmo [N·m]
  T motor_acceleration;  ///< ωm' [rad/s²]
  T lever_acceleration;  ///< a'' [rad/s²]
  T current_rate;        ///< i' [A/s]
};

/// A1-A5 at one state, for voltage [V] and disturbance Fd [N] (+ in the engaging direction).
template <class T>
ExistingActuatorForces<T> EvaluateExistingActuator(const ExistingActuatorParams<T>& p, const ExistingActuatorState<T>& x,
                                                   const T& voltage, const T& disturbance_force) {
  using std::cos;
  using std::tan;
  ExistingActuatorForces<T> f;
  const T k = ScrewTravelPerRadian(p.screw);
  const T& L = p.lever.lever_length;
  f.roller_position = p.lever.roller_position_min + k * x.motor_angle;
  const T tangent = tan(x.lever_angle);
  const T secant2 = T(1.0) / (cos(x.lever_angle) * cos(x.lever_angle));
  const T piston_arm = L - f.roller_position;
  f.piston_travel = piston_arm * tangent;
  const T piston_rate = -k * x.motor_speed * tangent + piston_arm * secant2 * x.lever_rate;
  f.piston_force = PistonForce(p.diaphragm, f.piston_travel);
  f.normal_force = NormalForce(p.diaphragm, f.piston_travel);
  f.spring_force = p.lever.spring_preload - p.lever.spring_stiffness * f.roller_position * tangent;
  f.spring_force_at_piston = f.spring_force * f.roller_position / piston_arm;
  const HingeValue<T> over = Hinge(T(f.piston_travel - p.lever.piston_travel_max), p.lever.piston_stop_width, EndStopModel::smooth);
  const HingeValue<T> under = Hinge(T(-f.piston_travel), p.lever.piston_stop_width, EndStopModel::smooth);
  f.piston_stop_force = p.lever.piston_stop_stiffness * (over.value - under.value) +
                        p.lever.piston_stop_damping * piston_rate * (over.slope + under.slope);
  const T piston_load = f.piston_force - disturbance_force + f.piston_stop_force;
  f.lever_moment = secant2 * (f.spring_force * f.roller_position - piston_load * piston_arm);
  f.carriage_force = (f.spring_force + piston_load) * tangent;
  f.lever_acceleration = (f.lever_moment - p.lever.lever_damping * x.lever_rate) / p.lever.lever_inertia;

  const EndStopTorque<T> stop = EvaluateEndStops(p.end_stops, EndStopModel::smooth, x.motor_angle, x.motor_speed);
  f.motor_torque = MotorElectromagneticTorque(p.motor, x.current);
  const T drive = f.motor_torque - p.motor.viscous_friction * x.motor_speed - stop.torque;
  const T inertia_coefficient = p.lever.carriage_mass * k;  // [kg·m/rad]
  const T load = -f.carriage_force;
  auto acceleration_for = [&](const T& ratio) {
    return (drive - p.screw.acting_radius * ratio * load) /
           (p.motor.rotor_inertia + p.screw.acting_radius * ratio * inertia_coefficient);
  };
  T ratio = tan(p.screw.lead_angle);
  if (p.friction_law != FrictionLaw::frictionless) {
    if (p.friction_law == FrictionLaw::stick_slip)
      throw std::invalid_argument("ExistingActuatorParams::friction_law: stick-slip is not implemented for the existing actuator");
    T screw_load = load;
    for (int pass = 0; pass < 2; ++pass) {
      ratio = ScrewTorqueRatio(p.screw, SmoothFrictionCoefficient(p.screw, p.friction, x.motor_speed, screw_load));
      screw_load = inertia_coefficient * acceleration_for(ratio) + load;
    }
    ratio = ScrewTorqueRatio(p.screw, SmoothFrictionCoefficient(p.screw, p.friction, x.motor_speed, screw_load));
  }
  f.motor_acceleration = acceleration_for(ratio);
  f.screw_load = inertia_coefficient * f.motor_acceleration + load;
  f.motor_load_torque = p.screw.acting_radius * ratio * f.screw_load;
  f.current_rate = MotorCurrentRate(p.motor, voltage, x.current, x.motor_speed);
  return f;
}

/// Equilibrium residual g(x) = Fsp x − Fc (L − x) [N·m] at roller position x [m] for the
/// piston travel lp [m] (no disturbance); the force lookup finds its root.
inline double ExistingEquilibriumResidual(const ExistingActuatorParams<double>& p, double roller_position,
                                          double piston_travel) {
  const double arm = p.lever.lever_length - roller_position;
  const double tangent = piston_travel / arm;
  const double spring = p.lever.spring_preload - p.lever.spring_stiffness * roller_position * tangent;
  return spring * roller_position - PistonForce(p.diaphragm, piston_travel) * arm;
}

/// Force lookup of the existing actuator: motor angle [rad] whose roller position puts
/// the lever's equilibrium at piston travel lp [m] (0 for lp ≤ 0). Bisection over the
/// roller travel; throws std::domain_error when lp cannot be held within it.
inline double ExistingMotorAngleForPistonTravel(const ExistingActuatorParams<double>& p, double piston_travel) {
  if (!(piston_travel > 0.0)) return 0.0;
  const double k = ScrewTravelPerRadian(p.screw);
  double low = p.lever.roller_position_min + k * p.end_stops.lower_motor_angle;
  double high = p.lever.roller_position_min + k * p.end_stops.upper_motor_angle;
  if (ExistingEquilibriumResidual(p, low, piston_travel) > 0.0 || ExistingEquilibriumResidual(p, high, piston_travel) < 0.0)
    throw std::domain_error("existing actuator: piston travel " + std::to_string(piston_travel * 1e3) +
                            " mm cannot be held within the roller travel");
  for (int iteration = 0; iteration < 200 && high - low > 1e-15; ++iteration) {
    const double middle = 0.5 * (low + high);
    (ExistingEquilibriumResidual(p, middle, piston_travel) < 0.0 ? low : high) = middle;
  }
  return (0.5 * (low + high) - p.lever.roller_position_min) / k;
}

/// Stiffness of the lever equilibrium at fixed roller position, per unit piston travel:
/// dFc/dlp + Ksp x²/(L − x)² [N/m] (small-angle form of A3); negative = unstable.
inline double ExistingLeverStiffness(const ExistingActuatorParams<double>& p, double roller_position,
                                     double piston_travel) {
  const double ratio = roller_position / (p.lever.lever_length - roller_position);
  return PistonForceSlope(p.diaphragm, piston_travel) + p.lever.spring_stiffness * ratio * ratio;
}

}  // namespace clutchopt
