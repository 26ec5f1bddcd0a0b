// Fixed-step classical Runge-Kutta (RK4, global error O(h⁴)), templated on the scalar T
// so that ceres::Jet passes through a whole simulation and any metric of the trajectory
// has exact derivatives with respect to every parameter seeded in the Jets.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include "simulate/prepared_system.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt {

/// One RK4 step of size h [s] for x' = f(x) (autonomous within a grid interval);
/// `rhs(x, dx)` writes f(x). Returns the number of rhs calls (4).
template <class T, std::size_t N, class Rhs>
int Rk4Step(Rhs&& rhs, const double h, std::array<T, N>& x) {
  std::array<T, N> k1, k2, k3, k4, y;
  rhs(x, k1);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + T(0.5 * h) * k1[i];
  rhs(y, k2);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + T(0.5 * h) * k2[i];
  rhs(y, k3);
  for (std::size_t i = 0; i < N; ++i) y[i] = x[i] + T(h) * k3[i];
  rhs(y, k4);
  for (std::size_t i = 0; i < N; ++i) x[i] = x[i] + T(h / 6.0) * (k1[i] + T(2.0) * k2[i] + T(2.0) * k3[i] + k4[i]);
  return 4;
}

/// Simulates the scenario with RK4 and step ≤ max_step_s [s] (each grid interval is cut
/// into equal steps). Returns the trajectory sampled at scenario.sample_interval_s.
/// Starts at rest at scenario.initial_motor_angle_rad (System::InitialState), or from
/// *initial_state when given (e.g. System::EquilibriumState).
template <class System>
Trajectory<typename System::Scalar> SimulateFixedStep(const System& system, const Scenario& scenario,
                                                      double max_step_s,
                                                      const typename System::StateVector* initial_state = nullptr) {
  using T = typename System::Scalar;
  CheckScenario(scenario);
  if (!(max_step_s > 0.0)) throw std::invalid_argument("max_step_s: must be > 0");
  const auto prepared = PrepareSystem(system);  // the parameters' derived quantities once
  const TimeGrid grid = MakeTimeGrid(scenario);
  Trajectory<T> trajectory;
  trajectory.integrator = "rk4";
  trajectory.state_names = System::StateNames();
  const std::size_t samples = static_cast<std::size_t>(scenario.duration_s / scenario.sample_interval_s) + 2;
  trajectory.time.reserve(samples);
  trajectory.outputs.reserve(samples);
  trajectory.states.reserve(samples);
  std::array<T, System::kStateSize> x =
      initial_state ? *initial_state : system.InitialState(T(scenario.initial_motor_angle_rad));

  auto command_at = [&](double t) {
    return system.MotorAngleCommand(scenario.setpoint_kind,
                                    ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t));
  };
  auto record = [&](double t, const T& command, const T& disturbance) {
    trajectory.time.push_back(t);
    trajectory.outputs.push_back(prepared.Outputs(x, command, disturbance));
    trajectory.states.emplace_back(x.begin(), x.end());
  };
  // Commands are piecewise constant; cache the last one (the force lookup is a root find).
  double cached_value = std::nan("");
  T command{};
  for (std::size_t g = 0; g + 1 < grid.times.size(); ++g) {
    const double t0 = grid.times[g], t1 = grid.times[g + 1];
    const double value = ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t0);
    if (!(value == cached_value)) command = command_at(t0), cached_value = value;
    const T disturbance(ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, t0));
    if (grid.is_sample[g]) record(t0, command, disturbance);
    const long n = std::max(1L, static_cast<long>(std::ceil((t1 - t0) / max_step_s - 1e-9)));
    const double h = (t1 - t0) / static_cast<double>(n);
    auto rhs = [&](const std::array<T, System::kStateSize>& state, std::array<T, System::kStateSize>& rate) {
      prepared.Derivative(state, command, disturbance, rate);
    };
    for (long step = 0; step < n; ++step) trajectory.rhs_evaluations += Rk4Step(rhs, h, x);
    trajectory.steps += n;
  }
  if (grid.is_sample.back()) {
    const double t = grid.times.back();
    const double value = ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t);
    if (!(value == cached_value)) command = command_at(t);
    record(t, command, T(ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, t)));
  }
  return trajectory;
}

}  // namespace clutchopt
