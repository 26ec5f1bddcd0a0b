// Four-degree-of-freedom dual-clutch driveline, eqs. (18)-(25) of Liu et al. 2017 (Fig. 10).
//   (18)  Id1 θe''  = Te − be θe' − kd (θe − θd2) − cd (θe' − θd2')
//   (19)  Id2 θd2'' = kd (θe − θd2) + cd (θe' − θd2') − Tc1 − Tc2
//   (20)  (i1² ifd² Ic1 + i2² ifd² Ic2 + Ifd) θfd'' = i1 ifd Tc1 + i2 ifd Tc2 − Tg − bfd θfd'
//   (21)  Iv θv'' = Tg − Tload,                Iv = M Rtr²
//   (22)  Tg = kv (θfd − θv) + cv (θfd' − θv')   transmission output (half-shaft) torque
//   (24)  Tload = (c1 + c2 V + c3 V²) Rtr         road load at the wheel
//   (25)  V = θv' Rtr                             vehicle speed [m/s]
//   (26)-(27) Tck = μ(Δωk) N Rcp Fn,k,  Δωk = θd2' − ik ifd θfd'   (model/clutch_torque.hpp)
// θe engine + primary flywheel (Id1), θd2 secondary flywheel and clutch drums (Id2), θfd
// the gearbox reflected to the final-drive output (both gear sets, both clutch discs
// and the final drive, Ifd), θv the vehicle reflected to the wheel (Iv). Angles [rad],
// speeds [rad/s], torques [N·m]. Clutch 1 drives the odd gears (1st, ratio i1), clutch 2
// the even gears (2nd, ratio i2); the gear selector and pre-selection are neglected (as in
// the paper): both gears are engaged, the clutches choose.
// Road load (24): c1 carries the sign of V (rolling resistance opposes motion); the
// scenarios here drive forward, V > 0, and the code uses (24) as printed.
//
// Paper silent, decisions (docs/model.md: "be, bfd ... choose and document"):
//  - be = 0.01 N·m·s/rad: bearing and seal drag ahead of the clutches, 2.6 N·m at
//    2500 rpm (≈ 2 % of the engine's peak torque; the engine map is brake torque already).
//  - bfd = 1.0 N·m·s/rad at the final-drive shaft: gear mesh and churning loss, 18 N·m at
//    20 km/h in 1st, ≈ 1.3 N·m referred to the engine (≈ 2.5 % of 50 N·m transmitted).
//
// Two friction laws (DESIGN.md: smooth for gradients, exact for validation):
//  - ClutchFrictionLaw::smooth: (27) as printed; both clutches always "slip" (creep when locked).
//  - ClutchFrictionLaw::exact: lock-up. A locked clutch k joins Id2 to the gearbox through the
//    constraint θd2' = rk θfd', rk = ik ifd. Eliminating Tck between (19) and (20):
//      (Ifd,eq + rk² Id2) θfd'' = rk (Td − Tcj) + rj Tcj − Tg − bfd θfd'
//      θd2'' = rk θfd'',   Tck = Td − Tcj − Id2 θd2''
//    with Td = kd (θe − θd2) + cd (θe' − θd2') and the other clutch j slipping. The clutch
//    breaks loose when |Tck| exceeds μs N Rcp Fn,k. On locking, the impulsive clutch torque
//    conserves rk Id2 θd2' + Ifd,eq θfd' (the generalized momentum along the constraint);
//    LockClutch() projects onto the constraint and returns the kinetic energy lost.
//    Both clutches locked at once (tie-up) is statically indeterminate and not modelled:
//    with one clutch locked the other's slip is (rk − rj) θfd', zero only at standstill.
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "model/clutch_torque.hpp"
#include "model/field_info.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

template <class T>
struct DrivelineParams {
  /// Id1, engine + primary flywheel inertia [kg·m²], (0, 10]. Table 4: 0.058.
  T primary_inertia{0.058};
  /// Id2, secondary flywheel inertia [kg·m²], (0, 10]. Table 4: 0.1.
  T secondary_inertia{0.1};
  /// Ic1, first-gear (clutch 1) shaft inertia [kg·m²], [0, 10]. Table 4: 0.02.
  T first_shaft_inertia{0.02};
  /// Ic2, second-gear (clutch 2) shaft inertia [kg·m²], [0, 10]. Table 4: 0.02.
  T second_shaft_inertia{0.02};
  /// Ifd, final-drive inertia [kg·m²], (0, 100]. Table 4: 0.04.
  T final_drive_inertia{0.04};
  /// cd, dual-mass flywheel damping [N·m·s/rad], [0, 1e3]. Table 4: 3.
  T flywheel_damping{3.0};
  /// kd, dual-mass flywheel stiffness [N·m/rad], (0, 1e6]. Table 4: 600.
  T flywheel_stiffness{600.0};
  /// cv, output (half-) shaft damping [N·m·s/rad], [0, 1e4]. Table 4: 100.
  T shaft_damping{100.0};
  /// kv, output (half-) shaft stiffness [N·m/rad], (0, 1e7]. Table 4: 33000.
  T shaft_stiffness{33000.0};
  /// i1, first gear ratio [1], (0, 20]. Table 4: 3.917.
  T first_gear_ratio{3.917};
  /// i2, second gear ratio [1], (0, 20]. Table 4: 2.249.
  T second_gear_ratio{2.249};
  /// ifd, final drive ratio [1], (0, 20]. Table 4: 3.7.
  T final_drive_ratio{3.7};
  /// be, damping ahead of the clutches [N·m·s/rad], [0, 10]. Not in the paper: 0.01.
  T engine_damping{0.01};
  /// bfd, damping after the clutches, at the final drive [N·m·s/rad], [0, 100]. Not in the paper: 1.0.
  T final_drive_damping{1.0};
  /// Rtr, tyre rolling radius [m], (0, 2]. Table 4: 0.314.
  T wheel_radius{0.314};
  /// M, vehicle mass [kg], (0, 1e5]. Table 4: 1400.
  T vehicle_mass{1400.0};
  /// c1, constant road-load force (rolling resistance) [N], [0, 1e5]. Table 4: 189.
  T road_load_constant{189.0};
  /// c2, linear road-load coefficient [N/(m/s)], [0, 1e4]. Table 4: 1.36.
  T road_load_linear{1.36};
  /// c3, quadratic (aerodynamic) road-load coefficient [N/(m/s)²], [0, 1e3]. Table 4: 0.45.
  T road_load_quadratic{0.45};
  /// The friction law (26)-(27) of both clutches (the paper uses one law for both).
  ClutchParams<T> clutch;
};

template <class T, class Visitor>
void VisitDrivelineOwnFields(DrivelineParams<T>& p, Visitor&& visit) {
  visit(p.primary_inertia, FieldInfo{"primary_inertia", "Id1", "kg*m^2", 1e-9, 10.0, "engine + primary flywheel inertia"});
  visit(p.secondary_inertia, FieldInfo{"secondary_inertia", "Id2", "kg*m^2", 1e-9, 10.0, "secondary flywheel inertia"});
  visit(p.first_shaft_inertia, FieldInfo{"first_shaft_inertia", "Ic1", "kg*m^2", 0.0, 10.0, "first-gear shaft inertia"});
  visit(p.second_shaft_inertia, FieldInfo{"second_shaft_inertia", "Ic2", "kg*m^2", 0.0, 10.0, "second-gear shaft inertia"});
  visit(p.final_drive_inertia, FieldInfo{"final_drive_inertia", "Ifd", "kg*m^2", 1e-9, 100.0, "final drive inertia"});
  visit(p.flywheel_damping, FieldInfo{"flywheel_damping", "cd", "N*m*s/rad", 0.0, 1e3, "dual-mass flywheel damping"});
  visit(p.flywheel_stiffness, FieldInfo{"flywheel_stiffness", "kd", "N*m/rad", 1e-6, 1e6, "dual-mass flywheel stiffness"});
  visit(p.shaft_damping, FieldInfo{"shaft_damping", "cv", "N*m*s/rad", 0.0, 1e4, "output shaft damping"});
  visit(p.shaft_stiffness, FieldInfo{"shaft_stiffness", "kv", "N*m/rad", 1e-6, 1e7, "output shaft stiffness"});
  visit(p.first_gear_ratio, FieldInfo{"first_gear_ratio", "i1", "1", 1e-3, 20.0, "first gear ratio"});
  visit(p.second_gear_ratio, FieldInfo{"second_gear_ratio", "i2", "1", 1e-3, 20.0, "second gear ratio"});
  visit(p.final_drive_ratio, FieldInfo{"final_drive_ratio", "ifd", "1", 1e-3, 20.0, "final drive ratio"});
  visit(p.engine_damping, FieldInfo{"engine_damping", "be", "N*m*s/rad", 0.0, 10.0, "damping ahead of the clutches (not in the paper)"});
  visit(p.final_drive_damping, FieldInfo{"final_drive_damping", "bfd", "N*m*s/rad", 0.0, 100.0, "damping after the clutches (not in the paper)"});
  visit(p.wheel_radius, FieldInfo{"wheel_radius", "Rtr", "m", 1e-3, 2.0, "tyre rolling radius"});
  visit(p.vehicle_mass, FieldInfo{"vehicle_mass", "M", "kg", 1e-3, 1e5, "vehicle mass"});
  visit(p.road_load_constant, FieldInfo{"road_load_constant", "c1", "N", 0.0, 1e5, "constant road-load force, eq. (24)"});
  visit(p.road_load_linear, FieldInfo{"road_load_linear", "c2", "N*s/m", 0.0, 1e4, "linear road-load coefficient, eq. (24)"});
  visit(p.road_load_quadratic, FieldInfo{"road_load_quadratic", "c3", "N*s^2/m^2", 0.0, 1e3, "quadratic road-load coefficient, eq. (24)"});
}

/// Visits every scalar field as visit(group, value, info): groups "driveline" and
/// "clutch" (full names "driveline.shaft_stiffness", "clutch.static_friction").
template <class T, class Visitor>
void VisitFields(DrivelineParams<T>& p, Visitor&& visit) {
  VisitDrivelineOwnFields(p, [&](T& x, const FieldInfo& i) { visit("driveline", x, i); });
  VisitFields(p.clutch, [&](T& x, const FieldInfo& i) { visit("clutch", x, i); });
}

/// Throws std::invalid_argument naming "group.field", the allowed range and the value;
/// also μk ≤ μs.
inline void ValidateDriveline(const DrivelineParams<double>& params) {
  auto p = params;
  VisitFields(p, [](const char* group, double& x, const FieldInfo& info) {
    const std::string name = std::string(group) + "." + info.name;
    if (!std::isfinite(x) || x < info.lower || x > info.upper) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%g", x);
      throw std::invalid_argument(name + ": value " + buffer + " is out of range; allowed " + RangeText(info));
    }
  });
  if (p.clutch.kinetic_friction > p.clutch.static_friction)
    throw std::invalid_argument("clutch.kinetic_friction: mu_k must not exceed mu_s = clutch.static_friction");
}

/// State: the four angles [rad] and speeds [rad/s] of (18)-(21).
template <class T>
struct DrivelineState {
  T engine_angle{0.0};       ///< θe [rad]
  T engine_speed{0.0};       ///< θe' [rad/s]
  T secondary_angle{0.0};    ///< θd2 [rad]
  T secondary_speed{0.0};    ///< θd2' [rad/s]
  T final_drive_angle{0.0};  ///< θfd [rad]
  T final_drive_speed{0.0};  ///< θfd' [rad/s]
  T vehicle_angle{0.0};      ///< θv [rad]
  T vehicle_speed{0.0};      ///< θv' [rad/s] (wheel speed; V = θv' Rtr)
};

/// Number of scalars in DrivelineState.
inline constexpr int kDrivelineStateSize = 8;

template <class T, class F>
void ForEachDrivelineValue(DrivelineState<T>& x, F&& f) {
  f(x.engine_angle), f(x.engine_speed), f(x.secondary_angle), f(x.secondary_speed);
  f(x.final_drive_angle), f(x.final_drive_speed), f(x.vehicle_angle), f(x.vehicle_speed);
}

/// Input: engine brake torque and the two clutch normal forces.
template <class T>
struct DrivelineInput {
  T engine_torque{0.0};   ///< Te [N·m]
  T normal_force_1{0.0};  ///< Fn,1 of the odd-gear clutch [N], ≥ 0
  T normal_force_2{0.0};  ///< Fn,2 of the even-gear clutch [N], ≥ 0
};

enum class ClutchFrictionLaw {
  smooth,  ///< (27) as printed
  exact,   ///< lock-up with static capacity, slipping Stribeck law without the tanh
};

/// Which clutch is locked in the exact law.
enum class ClutchLock { none, first, second };

inline const char* ClutchLockName(ClutchLock lock) {
  return lock == ClutchLock::first ? "first" : lock == ClutchLock::second ? "second" : "none";
}

/// rk = ik ifd [1], overall ratio through clutch k (1 or 2).
template <class T>
T OverallRatio(const DrivelineParams<T>& p, int clutch) {
  return (clutch == 1 ? p.first_gear_ratio : p.second_gear_ratio) * p.final_drive_ratio;
}

/// i1² ifd² Ic1 + i2² ifd² Ic2 + Ifd [kg·m²], the left side of (20).
template <class T>
T ReflectedGearboxInertia(const DrivelineParams<T>& p) {
  const T r1 = OverallRatio(p, 1);
  const T r2 = OverallRatio(p, 2);
  return r1 * r1 * p.first_shaft_inertia + r2 * r2 * p.second_shaft_inertia + p.final_drive_inertia;
}

/// Iv = M Rtr² [kg·m²].
template <class T>
T VehicleInertia(const DrivelineParams<T>& p) {
  return p.vehicle_mass * p.wheel_radius * p.wheel_radius;
}

/// (24): road-load torque at the wheel [N·m] for wheel speed θv' [rad/s].
template <class T>
T RoadLoadTorque(const DrivelineParams<T>& p, const T& wheel_speed) {
  const T v = wheel_speed * p.wheel_radius;
  return (p.road_load_constant + p.road_load_linear * v + p.road_load_quadratic * v * v) * p.wheel_radius;
}

/// Every internal torque and speed at one state; units in the names.
template <class T>
struct DrivelineForces {
  T flywheel_torque{0.0};   ///< Td = kd (θe − θd2) + cd (θe' − θd2') [N·m]
  T slip_1{0.0};            ///< Δω1 = θd2' − r1 θfd' [rad/s]
  T slip_2{0.0};            ///< Δω2 = θd2' − r2 θfd' [rad/s]
  T clutch_torque_1{0.0};   ///< Tc1 [N·m]
  T clutch_torque_2{0.0};   ///< Tc2 [N·m]
  T output_torque{0.0};     ///< Tg (22) [N·m]
  T load_torque{0.0};       ///< Tload (24) [N·m]
  T vehicle_velocity{0.0};  ///< V (25) [m/s]
  T secondary_acceleration{0.0};    ///< θd2'' [rad/s²]
  T final_drive_acceleration{0.0};  ///< θfd'' [rad/s²]
};

/// Forces and the two gearbox-side accelerations. For the exact law, `lock` names the
/// locked clutch (its torque is the constraint torque); ignored by the smooth law.
template <class T>
DrivelineForces<T> CalcDrivelineForces(const DrivelineParams<T>& p, const DrivelineState<T>& x,
                                       const DrivelineInput<T>& u, ClutchFrictionLaw law = ClutchFrictionLaw::smooth,
                                       ClutchLock lock = ClutchLock::none) {
  DrivelineForces<T> f;
  const T r1 = OverallRatio(p, 1);
  const T r2 = OverallRatio(p, 2);
  const T gearbox_inertia = ReflectedGearboxInertia(p);
  f.flywheel_torque = p.flywheel_stiffness * (x.engine_angle - x.secondary_angle) +
                      p.flywheel_damping * (x.engine_speed - x.secondary_speed);
  f.slip_1 = x.secondary_speed - r1 * x.final_drive_speed;
  f.slip_2 = x.secondary_speed - r2 * x.final_drive_speed;
  f.output_torque = p.shaft_stiffness * (x.final_drive_angle - x.vehicle_angle) +
                    p.shaft_damping * (x.final_drive_speed - x.vehicle_speed);
  f.load_torque = RoadLoadTorque(p, x.vehicle_speed);
  f.vehicle_velocity = x.vehicle_speed * p.wheel_radius;
  const T output_side = f.output_torque + p.final_drive_damping * x.final_drive_speed;  // Tg + bfd θfd'
  if (law == ClutchFrictionLaw::smooth || lock == ClutchLock::none) {
    if (law == ClutchFrictionLaw::smooth) {
      f.clutch_torque_1 = SmoothClutchTorque(p.clutch, u.normal_force_1, f.slip_1);
      f.clutch_torque_2 = SmoothClutchTorque(p.clutch, u.normal_force_2, f.slip_2);
    } else {
      f.clutch_torque_1 = SlippingClutchTorqueExact(p.clutch, u.normal_force_1, f.slip_1);
      f.clutch_torque_2 = SlippingClutchTorqueExact(p.clutch, u.normal_force_2, f.slip_2);
    }
    f.secondary_acceleration = (f.flywheel_torque - f.clutch_torque_1 - f.clutch_torque_2) / p.secondary_inertia;
    f.final_drive_acceleration = (r1 * f.clutch_torque_1 + r2 * f.clutch_torque_2 - output_side) / gearbox_inertia;
    return f;
  }
  const bool first = lock == ClutchLock::first;
  const T rk = first ? r1 : r2;
  const T rj = first ? r2 : r1;
  const T other = first ? SlippingClutchTorqueExact(p.clutch, u.normal_force_2, f.slip_2)
                        : SlippingClutchTorqueExact(p.clutch, u.normal_force_1, f.slip_1);
  f.final_drive_acceleration = (rk * (f.flywheel_torque - other) + rj * other - output_side) /
                               (gearbox_inertia + rk * rk * p.secondary_inertia);
  f.secondary_acceleration = rk * f.final_drive_acceleration;
  const T locked = f.flywheel_torque - other - p.secondary_inertia * f.secondary_acceleration;
  (first ? f.clutch_torque_1 : f.clutch_torque_2) = locked;
  (first ? f.clutch_torque_2 : f.clutch_torque_1) = other;
  return f;
}

/// (18)-(22): the state derivative (same layout as the state: angle rates are speeds).
template <class T>
DrivelineState<T> CalcDrivelineDerivative(const DrivelineParams<T>& p, const DrivelineState<T>& x,
                                          const DrivelineInput<T>& u, ClutchFrictionLaw law = ClutchFrictionLaw::smooth,
                                          ClutchLock lock = ClutchLock::none) {
  const DrivelineForces<T> f = CalcDrivelineForces(p, x, u, law, lock);
  DrivelineState<T> d;
  d.engine_angle = x.engine_speed;
  d.engine_speed = (u.engine_torque - p.engine_damping * x.engine_speed - f.flywheel_torque) / p.primary_inertia;
  d.secondary_angle = x.secondary_speed;
  d.secondary_speed = f.secondary_acceleration;
  d.final_drive_angle = x.final_drive_speed;
  d.final_drive_speed = f.final_drive_acceleration;
  d.vehicle_angle = x.vehicle_speed;
  d.vehicle_speed = (f.output_torque - f.load_torque) / VehicleInertia(p);
  return d;
}

/// Exact law: true when the locked clutch's constraint torque exceeds its static capacity.
template <class T>
bool LockedClutchBreaksLoose(const DrivelineParams<T>& p, const DrivelineState<T>& x, const DrivelineInput<T>& u,
                             ClutchLock lock) {
  using std::abs;
  if (lock == ClutchLock::none) return false;
  const DrivelineForces<T> f = CalcDrivelineForces(p, x, u, ClutchFrictionLaw::exact, lock);
  const bool first = lock == ClutchLock::first;
  const T torque = first ? f.clutch_torque_1 : f.clutch_torque_2;
  const T capacity = StaticClutchCapacity(p.clutch, first ? u.normal_force_1 : u.normal_force_2);
  return abs(ValueOf(torque)) > ValueOf(capacity);
}

/// Exact law: projects the state onto the constraint of clutch `clutch` (1 or 2),
/// conserving rk Id2 θd2' + Ifd,eq θfd'. Returns the kinetic energy dissipated [J] (≥ 0).
template <class T>
T LockClutch(const DrivelineParams<T>& p, DrivelineState<T>& x, int clutch) {
  const T rk = OverallRatio(p, clutch);
  const T gearbox_inertia = ReflectedGearboxInertia(p);
  const T before = T(0.5) * p.secondary_inertia * x.secondary_speed * x.secondary_speed +
                   T(0.5) * gearbox_inertia * x.final_drive_speed * x.final_drive_speed;
  const T momentum = rk * p.secondary_inertia * x.secondary_speed + gearbox_inertia * x.final_drive_speed;
  x.final_drive_speed = momentum / (gearbox_inertia + rk * rk * p.secondary_inertia);
  x.secondary_speed = rk * x.final_drive_speed;
  const T after = T(0.5) * p.secondary_inertia * x.secondary_speed * x.secondary_speed +
                  T(0.5) * gearbox_inertia * x.final_drive_speed * x.final_drive_speed;
  return before - after;
}

/// What UpdateClutchLock did.
template <class T>
struct LockTransition {
  int locked_clutch = 0;    ///< 1 or 2 when a clutch locked in this update, else 0
  int unlocked_clutch = 0;  ///< 1 or 2 when a clutch broke loose, else 0
  T impact_loss{0.0};       ///< kinetic energy lost by the lock projection [J]
};

/// Exact law, after one integration step: the lock-up state machine. A locked clutch
/// breaks loose when its constraint torque exceeds the static capacity; a slipping clutch
/// whose slip changed sign during the step (slip_before_k at the step start, x at its
/// end) locks when the constraint torque it would carry is within the capacity: the state
/// is projected onto the constraint (LockClutch) and the kinetic energy lost is returned.
template <class T>
LockTransition<T> UpdateClutchLock(const DrivelineParams<T>& p, DrivelineState<T>& x, const DrivelineInput<T>& u,
                                   const T& slip_before_1, const T& slip_before_2, ClutchLock& lock) {
  LockTransition<T> result;
  if (lock != ClutchLock::none) {
    if (LockedClutchBreaksLoose(p, x, u, lock)) {
      result.unlocked_clutch = lock == ClutchLock::first ? 1 : 2;
      lock = ClutchLock::none;
    }
    return result;
  }
  for (int clutch : {2, 1}) {
    const double before = ValueOf(clutch == 1 ? slip_before_1 : slip_before_2);
    const double after = ValueOf(x.secondary_speed - OverallRatio(p, clutch) * x.final_drive_speed);
    if (before * after > 0.0) continue;
    DrivelineState<T> trial = x;
    const T loss = LockClutch(p, trial, clutch);
    const ClutchLock mode = clutch == 1 ? ClutchLock::first : ClutchLock::second;
    if (LockedClutchBreaksLoose(p, trial, u, mode)) continue;
    x = trial;
    lock = mode;
    result.locked_clutch = clutch;
    result.impact_loss = loss;
    return result;
  }
  return result;
}

/// One classical RK4 step of (18)-(22) of length h [s] with the input held; the exact
/// law's lock state is held during the step (call UpdateClutchLock afterwards).
template <class T>
DrivelineState<T> StepDrivelineRk4(const DrivelineParams<T>& p, const DrivelineState<T>& x, const DrivelineInput<T>& u,
                                   const T& h, ClutchFrictionLaw law, ClutchLock lock) {
  auto axpy = [](const DrivelineState<T>& a, const T& scale, const DrivelineState<T>& b) {
    DrivelineState<T> r = a;
    r.engine_angle += scale * b.engine_angle, r.engine_speed += scale * b.engine_speed;
    r.secondary_angle += scale * b.secondary_angle, r.secondary_speed += scale * b.secondary_speed;
    r.final_drive_angle += scale * b.final_drive_angle, r.final_drive_speed += scale * b.final_drive_speed;
    r.vehicle_angle += scale * b.vehicle_angle, r.vehicle_speed += scale * b.vehicle_speed;
    return r;
  };
  const DrivelineState<T> k1 = CalcDrivelineDerivative(p, x, u, law, lock);
  const DrivelineState<T> k2 = CalcDrivelineDerivative(p, axpy(x, T(0.5) * h, k1), u, law, lock);
  const DrivelineState<T> k3 = CalcDrivelineDerivative(p, axpy(x, T(0.5) * h, k2), u, law, lock);
  const DrivelineState<T> k4 = CalcDrivelineDerivative(p, axpy(x, h, k3), u, law, lock);
  DrivelineState<T> r = axpy(x, h / T(6.0), k1);
  r = axpy(r, h / T(3.0), k2);
  r = axpy(r, h / T(3.0), k3);
  return axpy(r, h / T(6.0), k4);
}

/// Kinetic plus elastic energy [J] of the driveline.
template <class T>
T DrivelineEnergy(const DrivelineParams<T>& p, const DrivelineState<T>& x) {
  const T twist_d = x.engine_angle - x.secondary_angle;
  const T twist_v = x.final_drive_angle - x.vehicle_angle;
  return T(0.5) * (p.primary_inertia * x.engine_speed * x.engine_speed +
                   p.secondary_inertia * x.secondary_speed * x.secondary_speed +
                   ReflectedGearboxInertia(p) * x.final_drive_speed * x.final_drive_speed +
                   VehicleInertia(p) * x.vehicle_speed * x.vehicle_speed + p.flywheel_stiffness * twist_d * twist_d +
                   p.shaft_stiffness * twist_v * twist_v);
}

/// Power flows [W] at one state: d(DrivelineEnergy)/dt = engine − Σ losses.
template <class T>
struct DrivelinePowers {
  T engine{0.0};            ///< Te θe'
  T engine_damping{0.0};    ///< be θe'²
  T flywheel_damping{0.0};  ///< cd (θe' − θd2')²
  T clutch_1{0.0};          ///< Tc1 Δω1 (friction heat, ≥ 0)
  T clutch_2{0.0};          ///< Tc2 Δω2
  T final_drive_damping{0.0};  ///< bfd θfd'²
  T shaft_damping{0.0};     ///< cv (θfd' − θv')²
  T road_load{0.0};         ///< Tload θv'
  T Losses() const {
    return engine_damping + flywheel_damping + clutch_1 + clutch_2 + final_drive_damping + shaft_damping + road_load;
  }
};

template <class T>
DrivelinePowers<T> CalcDrivelinePowers(const DrivelineParams<T>& p, const DrivelineState<T>& x,
                                       const DrivelineInput<T>& u, const DrivelineForces<T>& f) {
  DrivelinePowers<T> w;
  const T dd = x.engine_speed - x.secondary_speed;
  const T dv = x.final_drive_speed - x.vehicle_speed;
  w.engine = u.engine_torque * x.engine_speed;
  w.engine_damping = p.engine_damping * x.engine_speed * x.engine_speed;
  w.flywheel_damping = p.flywheel_damping * dd * dd;
  w.clutch_1 = f.clutch_torque_1 * f.slip_1;
  w.clutch_2 = f.clutch_torque_2 * f.slip_2;
  w.final_drive_damping = p.final_drive_damping * x.final_drive_speed * x.final_drive_speed;
  w.shaft_damping = p.shaft_damping * dv * dv;
  w.road_load = f.load_torque * x.vehicle_speed;
  return w;
}

/// Steady state of the driveline locked in gear `gear` (1 or 2) with the other clutch
/// open, at wheel speed θv' [rad/s], all accelerations zero (exact law: no slip):
///   θfd' = θv', θd2' = θe' = rk θv', Tg = Tload(θv'), Tck = (Tg + bfd θv') / rk,
///   Td = Tck, Te = Td + be θe', θfd − θv = Tg / kv, θe − θd2 = Td / kd.
/// Returns the state (θv = 0, θd2 = 0) and the engine torque that holds it.
template <class T>
DrivelineState<T> LockedSteadyState(const DrivelineParams<T>& p, int gear, const T& wheel_speed,
                                    T* engine_torque = nullptr) {
  const T rk = OverallRatio(p, gear);
  DrivelineState<T> x;
  x.vehicle_speed = wheel_speed;
  x.final_drive_speed = wheel_speed;
  x.secondary_speed = rk * wheel_speed;
  x.engine_speed = x.secondary_speed;
  const T output = RoadLoadTorque(p, wheel_speed);
  const T clutch = (output + p.final_drive_damping * wheel_speed) / rk;
  x.final_drive_angle = output / p.shaft_stiffness;
  x.engine_angle = clutch / p.flywheel_stiffness;
  if (engine_torque) *engine_torque = clutch + p.engine_damping * x.engine_speed;
  return x;
}

/// State of the driveline locked in gear `gear` (other clutch open) accelerating as one
/// rigid body under engine torque Te [N·m] at wheel speed θv' [rad/s], with the flywheel
/// and half-shaft twists that transmit the rigid-body torques (the quasi-steady state a
/// long constant-throttle run settles to). Returns the wheel acceleration [rad/s²] in
/// *acceleration when given.
template <class T>
DrivelineState<T> LockedAcceleratingState(const DrivelineParams<T>& p, int gear, const T& wheel_speed,
                                          const T& engine_torque, T* acceleration = nullptr) {
  const T rk = OverallRatio(p, gear);
  const T inertia = (p.primary_inertia + p.secondary_inertia) * rk * rk + ReflectedGearboxInertia(p) + VehicleInertia(p);
  const T engine_speed = rk * wheel_speed;
  const T drive = rk * (engine_torque - p.engine_damping * engine_speed) - p.final_drive_damping * wheel_speed -
                  RoadLoadTorque(p, wheel_speed);
  const T a = drive / inertia;  // θv'' = θfd'' [rad/s²]
  DrivelineState<T> x;
  x.vehicle_speed = wheel_speed;
  x.final_drive_speed = wheel_speed;
  x.secondary_speed = engine_speed;
  x.engine_speed = engine_speed;
  const T output = RoadLoadTorque(p, wheel_speed) + VehicleInertia(p) * a;  // Tg
  const T flywheel = engine_torque - p.engine_damping * engine_speed - p.primary_inertia * rk * a;  // Td
  x.final_drive_angle = output / p.shaft_stiffness;
  x.engine_angle = flywheel / p.flywheel_stiffness;
  if (acceleration) *acceleration = a;
  return x;
}

}  // namespace clutchopt
