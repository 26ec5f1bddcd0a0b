// Clutch-to-clutch upshift control, Fig. 12 of Liu et al. 2017 (1st → 2nd: clutch 1 is
// the offgoing clutch, clutch 2 the oncoming one). Four phases after the shift command:
//  - fill (tf = 0.1 s): the oncoming actuator moves to the kiss point (position command
//    at lp = a2, Fn = 0); the offgoing clamp force drops from the clamp level to the force
//    that holds the engine torque with the margin m: Fn1* = m Te^ / (μs N Rcp).
//  - torque (tt = 0.2 s): the oncoming clutch takes the engine torque over along a ramp,
//    Tc2* = (τ/tt) Te^, Fn2* = Tc2* / (μk N Rcp); the offgoing clutch keeps just enough
//    capacity for the rest, Fn1* = m max(0, Te^ − Tc2*) / (μs N Rcp), zero at the end.
//    Te^ is the engine torque the engine controller reports (here: the map (23) at the
//    measured speed, an idealisation).
//  - inertia (ti = 0.6 s): the offgoing clutch is open; the oncoming torque pulls the
//    engine down to the 2nd-gear speed along the slip reference
//      s*(τ) = s0 (1 − 3σ² + 2σ³),  σ = τ/ti,   (zero slip rate at both ends: no lock jerk)
//    with feedforward and proportional slip feedback (the engine side is Jin = Id1 + Id2;
//    Jin ωe' ≈ Te − Tc2):
//      Tc2* = Te^ − Jin ds*/dτ + Ks (s − s*),   Fn2* = Tc2* / (μ(s) N Rcp),
//    μ(s) the slipping friction magnitude of (27) at the measured slip s = Δω2.
//    The phase ends when s ≤ s_lock (or at τ = ti when end_on_slip is false, which keeps
//    the phase timing independent of the state: needed for smooth gradients).
//  - end (te = 0.1 s): the oncoming clamp force ramps to the clamp level Fmax and stays.
// The targets are normal forces; each actuator's force lookup turns them into motor-angle
// commands. The controller samples the state once per integration step (zero-order hold).
// Decisions (docs/model.md: phase targets given, the rest to choose): m = 1.2, Ks = 5 N·m·s/rad
// (slip error time constant Jin/Ks ≈ 0.03 s), s_lock = 0.5 rad/s, Fmax = 3000 N (the
// actuator's 36 rad operating point; capacity μs N Rcp Fmax = 222 N·m > 165 N·m).
#pragma once

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "model/clutch_torque.hpp"
#include "model/driveline.hpp"
#include "model/field_info.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

template <class T>
struct ShiftParams {
  /// tf, fill phase duration [s], (0, 2]. Paper: 0.1 s.
  T fill_duration{0.1};
  /// tt, torque phase duration [s], (0, 2]. Paper: 0.2 s.
  T torque_phase_duration{0.2};
  /// ti, inertia phase duration (slip reference length) [s], (0, 5]. Paper: 0.6 s.
  T inertia_phase_duration{0.6};
  /// te, end phase: ramp of the oncoming clamp force to Fmax [s], (0, 2].
  T end_phase_duration{0.1};
  /// Fmax, clamp force of a closed clutch [N], (0, 1e5].
  T clamp_force{3000.0};
  /// m, capacity margin of the offgoing clutch in the fill and torque phases [1], [1, 5].
  T offgoing_margin{1.2};
  /// Ks, slip feedback gain in the inertia phase [N·m·s/rad], [0, 1e3].
  T slip_gain{5.0};
  /// s_lock, slip speed that ends the inertia phase [rad/s], (0, 50].
  T lock_slip{0.5};
  /// Release position of an open clutch as a fraction of the kiss-point motor angle [1],
  /// [0, 1]: 0.5 leaves half the clearance (0.8 mm of piston travel) and keeps the motor
  /// off its open end stop (commanding the stop itself winds the position integrator up
  /// against it and wastes stall current).
  T release_fraction{0.5};
};

template <class T, class Visitor>
void VisitFields(ShiftParams<T>& p, Visitor&& visit) {
  visit(p.fill_duration, FieldInfo{"fill_duration", "t_f", "s", 1e-4, 2.0, "fill phase duration (Fig. 12)"});
  visit(p.torque_phase_duration, FieldInfo{"torque_phase_duration", "t_t", "s", 1e-4, 2.0, "torque phase duration (Fig. 12)"});
  visit(p.inertia_phase_duration, FieldInfo{"inertia_phase_duration", "t_i", "s", 1e-3, 5.0, "inertia phase duration: length of the slip reference"});
  visit(p.end_phase_duration, FieldInfo{"end_phase_duration", "t_e", "s", 1e-4, 2.0, "end phase: ramp of the oncoming force to the clamp force"});
  visit(p.clamp_force, FieldInfo{"clamp_force", "F_max", "N", 1e-3, 1e5, "normal force of a closed clutch"});
  visit(p.offgoing_margin, FieldInfo{"offgoing_margin", "m", "1", 1.0, 5.0, "capacity margin of the offgoing clutch"});
  visit(p.slip_gain, FieldInfo{"slip_gain", "K_s", "N*m*s/rad", 0.0, 1e3, "slip feedback gain in the inertia phase"});
  visit(p.lock_slip, FieldInfo{"lock_slip", "s_lock", "rad/s", 1e-6, 50.0, "slip speed that ends the inertia phase"});
  visit(p.release_fraction, FieldInfo{"release_fraction", "f_r", "1", 0.0, 1.0, "release position of an open clutch, fraction of the kiss-point angle"});
}

enum class ShiftPhase { before = 0, fill = 1, torque = 2, inertia = 3, end = 4 };

inline const char* ShiftPhaseName(ShiftPhase phase) {
  switch (phase) {
    case ShiftPhase::before: return "before";
    case ShiftPhase::fill: return "fill";
    case ShiftPhase::torque: return "torque";
    case ShiftPhase::inertia: return "inertia";
    case ShiftPhase::end: return "end";
  }
  return "?";
}

/// Discrete state of the shift controller.
template <class T>
struct ShiftControllerState {
  ShiftPhase phase{ShiftPhase::before};
  double phase_start{0.0};          ///< time the phase began [s] (a double: phase timing is discrete)
  T inertia_start_slip{0.0};        ///< s0 [rad/s]
  T end_start_force{0.0};           ///< oncoming target at the start of the end phase [N]
};

/// What the shift controller asks of the two actuators.
template <class T>
struct ShiftCommand {
  ShiftPhase phase{ShiftPhase::before};
  T normal_force_1{0.0};      ///< target Fn1* [N]
  T normal_force_2{0.0};      ///< target Fn2* [N]
  bool kiss_point_2{false};   ///< fill: position the oncoming actuator at the kiss point
  T slip_reference{0.0};      ///< s* [rad/s] (inertia phase)
};

/// s*(τ) and ds*/dτ of the inertia phase.
template <class T>
void SlipReference(const ShiftParams<T>& p, const T& start_slip, const T& time_in_phase, T* slip, T* slip_rate) {
  T sigma = time_in_phase / p.inertia_phase_duration;
  if (ValueOf(sigma) > 1.0) sigma = T(1.0);
  *slip = start_slip * (T(1.0) - T(3.0) * sigma * sigma + T(2.0) * sigma * sigma * sigma);
  *slip_rate = ValueOf(time_in_phase) >= ValueOf(p.inertia_phase_duration)
                   ? T(0.0)
                   : start_slip * (T(-6.0) * sigma + T(6.0) * sigma * sigma) / p.inertia_phase_duration;
}

/// One controller sample at time t [s] (shift commanded at shift_time [s]): advances the
/// phase machine and returns the targets. engine_torque_estimate Te^ [N·m]; slip_2 the
/// measured oncoming slip [rad/s]. end_on_slip: see the header comment.
template <class T>
ShiftCommand<T> UpdateShiftController(const ShiftParams<T>& p, const ClutchParams<T>& clutch,
                                      const DrivelineParams<T>& driveline, double t, double shift_time,
                                      const T& engine_torque_estimate, const T& slip_2, bool end_on_slip,
                                      ShiftControllerState<T>& s) {
  const T torque_per_force_static = clutch.static_friction * clutch.friction_interfaces * clutch.effective_radius;
  const T torque_per_force_kinetic = clutch.kinetic_friction * clutch.friction_interfaces * clutch.effective_radius;
  auto enter = [&](ShiftPhase phase, double start) {
    s.phase = phase;
    s.phase_start = start;
  };
  // Phase transitions (time-based ones at their exact nominal instants).
  if (s.phase == ShiftPhase::before && t >= shift_time) enter(ShiftPhase::fill, shift_time);
  if (s.phase == ShiftPhase::fill && t - s.phase_start >= ValueOf(p.fill_duration))
    enter(ShiftPhase::torque, s.phase_start + ValueOf(p.fill_duration));
  if (s.phase == ShiftPhase::torque && t - s.phase_start >= ValueOf(p.torque_phase_duration)) {
    enter(ShiftPhase::inertia, s.phase_start + ValueOf(p.torque_phase_duration));
    s.inertia_start_slip = slip_2;
  }
  ShiftCommand<T> c;
  const T positive_torque = ValueOf(engine_torque_estimate) > 0.0 ? engine_torque_estimate : T(0.0);
  if (s.phase == ShiftPhase::inertia) {
    const T tau = T(t - s.phase_start);
    T reference, reference_rate;
    SlipReference(p, s.inertia_start_slip, tau, &reference, &reference_rate);
    const bool done = end_on_slip ? ValueOf(slip_2) <= ValueOf(p.lock_slip)
                                  : t - s.phase_start >= ValueOf(p.inertia_phase_duration);
    const T engine_side_inertia = driveline.primary_inertia + driveline.secondary_inertia;
    const T torque = engine_torque_estimate - engine_side_inertia * reference_rate + p.slip_gain * (slip_2 - reference);
    const T mu = ClutchSlippingFrictionMagnitude(clutch, slip_2) * clutch.friction_interfaces * clutch.effective_radius;
    T force = torque / mu;
    if (ValueOf(force) < 0.0) force = T(0.0);
    c.slip_reference = reference;
    c.normal_force_2 = force;
    if (done) {
      enter(ShiftPhase::end, t);
      s.end_start_force = force;
    }
  }
  c.phase = s.phase;
  switch (s.phase) {
    case ShiftPhase::before:
      c.normal_force_1 = p.clamp_force;
      c.normal_force_2 = T(0.0);
      break;
    case ShiftPhase::fill:
      c.normal_force_1 = p.offgoing_margin * positive_torque / torque_per_force_static;
      c.normal_force_2 = T(0.0);
      c.kiss_point_2 = true;
      break;
    case ShiftPhase::torque: {
      const T fraction = T(t - s.phase_start) / p.torque_phase_duration;
      const T oncoming = fraction * positive_torque;
      const T rest = positive_torque - oncoming;
      c.normal_force_1 = p.offgoing_margin * (ValueOf(rest) > 0.0 ? rest : T(0.0)) / torque_per_force_static;
      c.normal_force_2 = oncoming / torque_per_force_kinetic;
      c.kiss_point_2 = true;  // the lookup of a positive force lies beyond the kiss point anyway
      break;
    }
    case ShiftPhase::inertia:
      c.normal_force_1 = T(0.0);
      break;
    case ShiftPhase::end: {
      T fraction = T(t - s.phase_start) / p.end_phase_duration;
      if (ValueOf(fraction) > 1.0) fraction = T(1.0);
      c.normal_force_1 = T(0.0);
      c.normal_force_2 = s.end_start_force + fraction * (p.clamp_force - s.end_start_force);
      break;
    }
  }
  return c;
}

/// Throws std::invalid_argument naming "shift.field", the range and the value.
inline void ValidateShift(const ShiftParams<double>& params) {
  auto p = params;
  VisitFields(p, [](double& x, const FieldInfo& info) {
    if (!std::isfinite(x) || x < info.lower || x > info.upper) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%g", x);
      throw std::invalid_argument(std::string("shift.") + info.name + ": value " + buffer +
                                  " is out of range; allowed " + RangeText(info));
    }
  });
}

}  // namespace clutchopt
