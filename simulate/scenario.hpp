// A simulation scenario: piecewise-constant set point (motor angle, target normal force
// or piston travel) and disturbance force at the piston over [0, duration], the initial
// rest position and the sampling interval. Plus the time grid both integrators share:
// every sample time and every event time is a grid boundary, so no integration step
// straddles a discontinuity of the input.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "simulate/closed_loop.hpp"

namespace clutchopt {

struct ScheduleEvent {
  double time_s = 0.0;  ///< when the new value applies [s]
  double value = 0.0;   ///< new value [SI unit of the schedule]
};

struct Scenario {
  std::string name = "step";
  double duration_s = 2.0;                              ///< end time [s], > 0
  double sample_interval_s = 1e-3;                      ///< trajectory sampling [s], > 0
  SetpointKind setpoint_kind = SetpointKind::motor_angle;
  double initial_setpoint = 0.0;                        ///< set point before the first event [SI]
  std::vector<ScheduleEvent> setpoints;                 ///< set-point changes
  double initial_disturbance_N = 0.0;                   ///< Fd before the first event [N]
  std::vector<ScheduleEvent> disturbances;              ///< Fd changes [N]
  double initial_motor_angle_rad = 0.0;                 ///< start at rest here [rad]
};

inline const char* SetpointKindName(SetpointKind kind) {
  switch (kind) {
    case SetpointKind::motor_angle: return "motor_angle_rad";
    case SetpointKind::normal_force: return "normal_force_N";
    case SetpointKind::piston_travel: return "piston_travel_m";
  }
  return "motor_angle_rad";
}

inline SetpointKind ParseSetpointKind(const std::string& name) {
  if (name == "motor_angle_rad") return SetpointKind::motor_angle;
  if (name == "normal_force_N") return SetpointKind::normal_force;
  if (name == "piston_travel_m") return SetpointKind::piston_travel;
  throw std::invalid_argument("unknown set-point kind '" + name +
                              "'; expected motor_angle_rad, normal_force_N or piston_travel_m");
}

/// Longest scenario [s]: CheckScenario's bound, which the [[simulation]] study section's
/// field list (studies/kinds/simulation_section.cpp) states to the user.
inline constexpr double kMaxScenarioDuration_s = 1e4;

/// Most samples of one scenario (duration_s / sample_interval_s), CheckScenario's bound for
/// any caller of the integrators (~4 GB of trajectory at ~0.4 kB a sample). A [[simulation]]
/// section meets its own, stricter limit first (kMaxSimulationSamples,
/// studies/kinds/simulation_section.hpp).
inline constexpr double kMaxScenarioSamples = 1e7;

/// Throws std::invalid_argument naming the offending field.
inline void CheckScenario(const Scenario& s) {
  if (!(s.duration_s > 0.0) || !std::isfinite(s.duration_s) || s.duration_s > kMaxScenarioDuration_s)
    throw std::invalid_argument("duration_s: must be in (0, 1e4] s");
  if (!(s.sample_interval_s > 0.0) || s.sample_interval_s > s.duration_s)
    throw std::invalid_argument("sample_interval_s: must be in (0, duration_s]");
  if (s.duration_s / s.sample_interval_s > kMaxScenarioSamples) {
    char text[200];
    std::snprintf(text, sizeof text, "sample_interval_s: duration_s / sample_interval_s = %.6g samples; allowed at most %.6g",
                  std::ceil(s.duration_s / s.sample_interval_s), kMaxScenarioSamples);
    throw std::invalid_argument(text);
  }
  auto check = [&](const std::vector<ScheduleEvent>& events, const char* name) {
    double last = -1.0;
    for (const auto& e : events) {
      if (!std::isfinite(e.time_s) || e.time_s < 0.0 || e.time_s > s.duration_s)
        throw std::invalid_argument(std::string(name) + ": event time " + std::to_string(e.time_s) +
                                    " s is outside [0, duration_s]");
      if (e.time_s < last) throw std::invalid_argument(std::string(name) + ": event times must not decrease");
      if (!std::isfinite(e.value)) throw std::invalid_argument(std::string(name) + ": value is not finite");
      last = e.time_s;
    }
  };
  check(s.setpoints, "setpoints");
  check(s.disturbances, "disturbances");
}

/// Value of a piecewise-constant schedule on [t, next boundary).
inline double ScheduleValue(double initial, const std::vector<ScheduleEvent>& events, double t) {
  double value = initial;
  for (const auto& e : events)
    if (e.time_s <= t) value = e.value;
  return value;
}

/// Sorted grid boundaries: sample times k·Δ, event times and the end time. Flags which
/// boundaries are sample times (and their sample index order).
struct TimeGrid {
  std::vector<double> times;
  std::vector<bool> is_sample;
};

inline TimeGrid MakeTimeGrid(const Scenario& s) {
  TimeGrid grid;
  const auto samples = static_cast<long>(std::floor(s.duration_s / s.sample_interval_s + 1e-9));
  std::vector<std::pair<double, bool>> points;
  for (long k = 0; k <= samples; ++k) points.emplace_back(static_cast<double>(k) * s.sample_interval_s, true);
  for (const auto& e : s.setpoints) points.emplace_back(e.time_s, false);
  for (const auto& e : s.disturbances) points.emplace_back(e.time_s, false);
  points.emplace_back(s.duration_s, false);
  // The samples are in order already: sort the events and merge (the order std::sort of
  // all points gives, without sorting the ~1000 samples again).
  const auto first_event = points.begin() + (samples + 1);
  std::sort(first_event, points.end());
  std::inplace_merge(points.begin(), first_event, points.end());
  const double tolerance = 1e-9 * s.sample_interval_s;
  for (const auto& [t, sample] : points) {
    if (!grid.times.empty() && std::abs(t - grid.times.back()) <= tolerance) {
      if (sample) grid.is_sample.back() = true;
      continue;
    }
    grid.times.push_back(t);
    grid.is_sample.push_back(sample);
  }
  return grid;
}

/// A sampled trajectory. states[k] is the packed System state at time[k].
template <class T>
struct Trajectory {
  std::string integrator;
  std::vector<double> time;                 ///< [s]
  std::vector<SampleOutputs<T>> outputs;
  std::vector<std::vector<T>> states;
  std::vector<std::string> state_names;     ///< column names with units
  long rhs_evaluations = 0;                 ///< right-hand-side calls (including Jacobian ones)
  long steps = 0;                           ///< integrator steps
};

}  // namespace clutchopt
