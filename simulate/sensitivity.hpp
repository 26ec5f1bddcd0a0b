// Forward sensitivities of the closed loop with CVODES: exact-to-tolerance derivatives of a
// whole simulated trajectory with respect to up to N parameters, at the cost of a few
// simulations instead of a Jet<N> pass through every fixed step.
//   x' = f(x, p, u(t)),  x(0) = x0(p)                       (the System, u piecewise constant)
//   s_j = dx/dp_j:  s_j' = J(x, p) s_j + ∂f/∂p_j,  s_j(0) = ∂x0/∂p_j   (j < directions)
// The parameters p are whatever the caller seeded as the derivative parts of the Jets in
// the System<Jet<N>> (e.g. controller gains, Kb); the command θm*(p) of a set point (the
// force lookup) carries its derivatives too. One Jet pass of the templated right-hand side
// at x = Jet(x, s_1..s_k) gives J s_j + ∂f/∂p_j for every j at once (forward-mode AD of
// the same code as the simulation: exact, no difference quotients). The state is
// integrated with the plain double right-hand side, the sensitivities by CVODES in the same
// BDF steps (staggered or simultaneous corrector, SensitivitySettings), so x is the CVODE
// trajectory and s its derivative up to the tolerances. At every sample the outputs are
// the System's Outputs evaluated with x = Jet(x, s): y(x(p), p) and dy/dp = ∂y/∂x s + ∂y/∂p,
// exactly (chain rule by the Jets). The result is a Trajectory<Jet<N>>, so every metric of
// simulate/metrics.hpp (ITAE, energies, sampled constraints, crossing times) gets its
// gradient by the same code as with the RK4-Jet path:
//   integrals (ITAE) and energy windows: the trapezoid over the samples, differentiated;
//   energies: the energy states are integrated states whose sensitivities CVODES carries
//     (no rate depends on them; the quadrature structure of simulate/adaptive.hpp applies
//     to the sensitivity corrector's Newton matrix too);
//   crossing times (t90): t* = ta + (level − ya)/(yb − ya)·(tb − ta) between the samples
//     around the crossing, whose Jet derivative is dt*/dp = −(dy/dp)/(dy/dt) at t* with
//     y the interpolant between the samples (the implicit function theorem).
// Input events restart CVODES (state and sensitivities continuous: the event times do not
// depend on p). Exact only for the smooth laws: with the exact saturation, stick-slip or
// hard end stops the derivative of one side is taken at a switch (as with RK4-Jet).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <stdexcept>
#include <vector>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt {

struct SensitivityOptions {
  AdaptiveOptions adaptive;      ///< the state's integration (tolerances, structure, skips)
  SensitivitySettings settings;  ///< corrector, error control, parameter scales
};

/// Simulates the scenario with CVODES, the state and its sensitivities with respect to the
/// first `directions` derivative directions of the System's Jets (≤ Jet::DIMENSION; the
/// others are left zero in the result). Samples as SimulateAdaptive's. Starts at rest at
/// scenario.initial_motor_angle_rad, or from *initial_state (e.g. EquilibriumState, whose
/// derivative parts become the initial sensitivities).
template <class Jet>
Trajectory<Jet> SimulateSensitivities(const ForceAidedSystem<Jet>& system, const Scenario& scenario,
                                      std::size_t directions, const SensitivityOptions& options = {},
                                      const typename ForceAidedSystem<Jet>::StateVector* initial_state = nullptr) {
  using System = ForceAidedSystem<Jet>;
  constexpr std::size_t n = System::kStateSize;
  CheckScenario(scenario);
  if (directions == 0 || directions > static_cast<std::size_t>(Jet::DIMENSION))
    throw std::invalid_argument("SimulateSensitivities: directions must lie in [1, Jet dimension]");
  const std::size_t m = directions;
  const ForceAidedSystem<double> plain = CastSystem<double>(system);
  const TimeGrid grid = MakeTimeGrid(scenario);
  Trajectory<Jet> trajectory;
  trajectory.integrator = "cvodes";
  trajectory.state_names = System::StateNames();
  const std::size_t samples = static_cast<std::size_t>(scenario.duration_s / scenario.sample_interval_s) + 2;
  trajectory.time.reserve(samples);
  trajectory.outputs.reserve(samples);
  trajectory.states.reserve(samples);

  // State x and sensitivities s (m columns of n) from the initial Jet state.
  const typename System::StateVector start =
      initial_state ? *initial_state : system.InitialState(Jet(scenario.initial_motor_angle_rad));
  std::array<double, n> x{};
  std::vector<double> s(m * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = start[i].a;
    for (std::size_t j = 0; j < m; ++j) s[j * n + i] = start[i].v[static_cast<int>(j)];
  }
  auto as_jets = [m](const double* values, const double* columns) {
    typename System::StateVector packed;
    for (std::size_t i = 0; i < n; ++i) {
      packed[i] = Jet(values[i]);
      for (std::size_t j = 0; j < m; ++j) packed[i].v[static_cast<int>(j)] = columns[j * n + i];
    }
    return packed;
  };

  std::vector<bool> quadrature(n, false);
  const std::vector<std::string> names = System::StateNames();
  for (std::size_t i = 0; i < n && i < names.size(); ++i) quadrature[i] = names[i].rfind("energy.", 0) == 0;
  CvodeSolver solver(n, options.adaptive, quadrature);
  solver.EnableSensitivities(m, options.settings);

  std::vector<double> events;
  for (const auto& e : scenario.setpoints) events.push_back(e.time_s);
  for (const auto& e : scenario.disturbances) events.push_back(e.time_s);
  auto next_event_after = [&](double t) {
    double next = scenario.duration_s;
    for (double e : events)
      if (e > t + 1e-12 && e < next) next = e;
    return next;
  };
  Jet command, disturbance;
  double command_value = 0.0, disturbance_value = 0.0, segment_end = -1.0, t = 0.0;
  bool at_equilibrium = false;
  long equilibrium_checks = 0;
  auto rhs = [&plain, &command_value, &disturbance_value](const double* state, double* rate) {
    std::array<double, n> in, out;
    std::copy(state, state + n, in.begin());
    plain.Derivative(in, command_value, disturbance_value, out);
    std::copy(out.begin(), out.end(), rate);
  };
  // One Jet pass: the derivative parts of f(Jet(x, s), p) are J s_j + ∂f/∂p_j.
  auto sensitivity_rhs = [&system, &command, &disturbance, &as_jets, m](const double* state, const double* columns,
                                                                         double* rates) {
    const typename System::StateVector in = as_jets(state, columns);
    typename System::StateVector out;
    system.Derivative(in, command, disturbance, out);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t i = 0; i < n; ++i) rates[j * n + i] = out[i].v[static_cast<int>(j)];
  };
  auto restart = [&](double t0) {
    command = system.MotorAngleCommand(scenario.setpoint_kind,
                                       ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t0));
    disturbance = Jet(ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, t0));
    command_value = command.a, disturbance_value = disturbance.a;
    segment_end = next_event_after(t0);
    if (options.adaptive.skip_equilibrium_segments) {
      // At rest when every rate of the state and of the sensitivities is exactly zero:
      // x' = 0 and s' = J s + ∂f/∂p = 0 with constant J, so both stay (unique solution).
      std::array<double, n> rate;
      rhs(x.data(), rate.data());
      std::vector<double> sensitivity_rate(m * n);
      sensitivity_rhs(x.data(), s.data(), sensitivity_rate.data());
      ++equilibrium_checks;
      at_equilibrium = std::all_of(rate.begin(), rate.end(), [](double r) { return r == 0.0; }) &&
                       std::all_of(sensitivity_rate.begin(), sensitivity_rate.end(), [](double r) { return r == 0.0; });
      if (at_equilibrium) return;
    }
    solver.Restart(t0, x.data(), rhs, s.data(), sensitivity_rhs);
  };
  std::array<double, n> sampled_state{};
  std::vector<double> sampled_sensitivities;
  double sampled_command = 0.0, sampled_disturbance = 0.0;
  bool have_sample = false;
  restart(0.0);
  for (std::size_t g = 0; g < grid.times.size(); ++g) {
    const double target = grid.times[g];
    if (target > t) {
      if (!at_equilibrium) solver.AdvanceTo(target, segment_end, x.data(), s.data());
      t = target;
    }
    if (t >= segment_end - 1e-12 && t < scenario.duration_s) restart(t);
    if (grid.is_sample[g]) {
      trajectory.time.push_back(t);
      const typename System::StateVector state = as_jets(x.data(), s.data());
      const bool equal = options.adaptive.reuse_equal_samples && have_sample && x == sampled_state &&
                         s == sampled_sensitivities && command_value == sampled_command &&
                         disturbance_value == sampled_disturbance;
      if (equal) {
        const auto previous = trajectory.outputs.back();
        trajectory.outputs.push_back(previous);
      } else {
        trajectory.outputs.push_back(system.Outputs(state, command, disturbance));
      }
      trajectory.states.emplace_back(state.begin(), state.end());
      sampled_state = x, sampled_sensitivities = s, have_sample = true;
      sampled_command = command_value, sampled_disturbance = disturbance_value;
    }
  }
  trajectory.rhs_evaluations = solver.rhs_evaluations() + solver.sensitivity_rhs_evaluations() + equilibrium_checks;
  trajectory.steps = solver.steps();
  return trajectory;
}

}  // namespace clutchopt
