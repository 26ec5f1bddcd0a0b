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
// trajectory and s its derivative up to the tolerances. Or (SensitivitySettings::augmented)
// z = (x, s_1 .. s_m) is one ODE in plain CVODE: its right-hand side is that Jet pass alone
// (values: f, derivative parts: J s_j + ∂f/∂p_j), one error test in one WRMS norm over z,
// the Newton matrix diag(M, .., M), M = I − γJ with J of the state by differences — fewer
// and longer vector operations than CVODES' per-sensitivity ones, and no separate
// sensitivity corrector; the coupling ∂(J s)/∂x left out of M makes the sensitivities'
// Newton iteration converge linearly, so at a given tolerance they are less accurate
// (docs/dynamics-performance.md). At every sample the outputs are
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
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <stdexcept>
#include <vector>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt {

/// What the caller will read from the Jets of the trajectory. What it does not read is
/// not computed and is NaN (value and derivatives), so that a use of it shows.
struct SensitivityOutputs {
  /// The energy states (and the output electrical_energy). false: CVODES integrates the 6
  /// dynamic states and their sensitivities only (the energies are quadratures no rate
  /// depends on), which cuts the vector work of the sensitivities by 60 %.
  bool energies = true;
  /// The outputs that need the controller and the force balance (V, i*, Fseq, Fm, Km i,
  /// Tmo, V i, stored energy, stuck). false: only SampleOutputs of the kinematics
  /// (ForceAidedSystem::KinematicOutputs: θm, ωm, i, θm*, Fd, θ, lp, Fc, Fn), a few Jet
  /// operations per sample instead of a Jet pass through the whole model.
  bool forces = true;
};

struct SensitivityOptions {
  AdaptiveOptions adaptive;      ///< the state's integration (tolerances, structure, skips)
  SensitivitySettings settings;  ///< corrector, error control, parameter scales
  SensitivityOutputs outputs;    ///< what is computed (default: everything)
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
  // The right-hand sides and outputs with the parameters' derived quantities computed once.
  const auto plain_prepared = plain.Prepare();
  const auto prepared = system.Prepare();
  const TimeGrid grid = MakeTimeGrid(scenario);
  Trajectory<Jet> trajectory;
  trajectory.integrator = "cvodes";
  trajectory.state_names = System::StateNames();
  const std::size_t samples = static_cast<std::size_t>(scenario.duration_s / scenario.sample_interval_s) + 2;
  trajectory.time.reserve(samples);
  trajectory.outputs.reserve(samples);
  trajectory.states.reserve(samples);

  // The states CVODES integrates: all, or the dynamic ones when the energies are not asked
  // for (those are then NaN in the trajectory).
  std::vector<bool> quadrature(n, false);
  const std::vector<std::string> names = System::StateNames();
  for (std::size_t i = 0; i < n && i < names.size(); ++i) quadrature[i] = names[i].rfind("energy.", 0) == 0;
  const bool energies = options.outputs.energies;
  std::vector<std::size_t> integrated;
  for (std::size_t i = 0; i < n; ++i)
    if (energies || !quadrature[i]) integrated.push_back(i);
  const std::size_t ni = integrated.size();

  // Full state x and sensitivities s (m columns of n) from the initial Jet state; y and sy
  // the integrated part (m columns of ni) as CVODES holds it.
  const typename System::StateVector start =
      initial_state ? *initial_state : system.InitialState(Jet(scenario.initial_motor_angle_rad));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<double, n> x{};
  std::vector<double> s(m * n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool kept = energies || !quadrature[i];
    x[i] = kept ? start[i].a : nan;
    for (std::size_t j = 0; j < m; ++j) s[j * n + i] = kept ? start[i].v[static_cast<int>(j)] : nan;
  }
  std::vector<double> y(ni), sy(m * ni);
  auto gather = [&] {
    for (std::size_t k = 0; k < ni; ++k) {
      y[k] = x[integrated[k]];
      for (std::size_t j = 0; j < m; ++j) sy[j * ni + k] = s[j * n + integrated[k]];
    }
  };
  auto scatter = [&] {
    for (std::size_t k = 0; k < ni; ++k) {
      x[integrated[k]] = y[k];
      for (std::size_t j = 0; j < m; ++j) s[j * n + integrated[k]] = sy[j * ni + k];
    }
  };
  auto as_jets = [m](const double* values, const double* columns) {
    typename System::StateVector packed;
    for (std::size_t i = 0; i < n; ++i) {
      packed[i] = Jet(values[i]);
      for (std::size_t j = 0; j < m; ++j) packed[i].v[static_cast<int>(j)] = columns[j * n + i];
    }
    return packed;
  };

  // CVODES' sensitivity module on the ni states, or (augmented) plain CVODE on
  // z = (y, sy), ni (1 + m) states, with the sensitivities' tolerances of
  // CVodeSensEEtolerances: abstol / |p̄_j| for s_j (rtol shared).
  const bool augmented = options.settings.augmented;
  std::vector<double> z;
  CvodeSolver solver(augmented ? ni * (1 + m) : ni, options.adaptive,
                     energies && !augmented ? quadrature : std::vector<bool>{});
  if (!augmented) solver.EnableSensitivities(m, options.settings);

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
  // The right-hand sides on the integrated states; the others (energies, when not
  // integrated) stay at NaN in the frame: no rate depends on them.
  std::array<double, n> frame = x;
  auto rhs = [&](const double* state, double* rate) {
    for (std::size_t k = 0; k < ni; ++k) frame[integrated[k]] = state[k];
    std::array<double, n> out;
    plain_prepared.Derivative(frame, command_value, disturbance_value, out, energies);
    for (std::size_t k = 0; k < ni; ++k) rate[k] = out[integrated[k]];
  };
  // One Jet pass: the derivative parts of f(Jet(x, s), p) are J s_j + ∂f/∂p_j. The Jet
  // state is kept between calls: the entries not integrated stay as they are (NaN), the
  // integrated ones are overwritten from CVODES' vectors.
  typename System::StateVector in = as_jets(x.data(), s.data());
  auto sensitivity_rhs = [&](const double* state, const double* columns, double* rates) {
    for (std::size_t k = 0; k < ni; ++k) {
      Jet& entry = in[integrated[k]];
      entry.a = state[k];
      for (std::size_t j = 0; j < m; ++j) entry.v[static_cast<int>(j)] = columns[j * ni + k];
    }
    typename System::StateVector out;
    prepared.Derivative(in, command, disturbance, out, energies);
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < ni; ++k) rates[j * ni + k] = out[integrated[k]].v[static_cast<int>(j)];
  };
  // Augmented: one Jet pass gives the state's rates (values) and the sensitivities' (the
  // derivative parts) for z = (y, sy).
  auto augmented_rhs = [&](const double* state, double* rate) {
    for (std::size_t k = 0; k < ni; ++k) {
      Jet& entry = in[integrated[k]];
      entry.a = state[k];
      for (std::size_t j = 0; j < m; ++j) entry.v[static_cast<int>(j)] = state[(1 + j) * ni + k];
    }
    typename System::StateVector out;
    prepared.Derivative(in, command, disturbance, out, energies);
    for (std::size_t k = 0; k < ni; ++k) rate[k] = out[integrated[k]].a;
    for (std::size_t j = 0; j < m; ++j)
      for (std::size_t k = 0; k < ni; ++k) rate[(1 + j) * ni + k] = out[integrated[k]].v[static_cast<int>(j)];
  };
  if (augmented) {
    std::vector<double> tolerances(ni * (1 + m), options.adaptive.absolute_tolerance);
    for (std::size_t j = 0; j < m; ++j) {
      const auto& scales = options.settings.parameter_scales;
      const double scale = j < scales.size() && std::isfinite(scales[j]) && scales[j] != 0.0 ? std::abs(scales[j]) : 1.0;
      std::fill(tolerances.begin() + static_cast<std::ptrdiff_t>((1 + j) * ni),
                tolerances.begin() + static_cast<std::ptrdiff_t>((2 + j) * ni), options.adaptive.absolute_tolerance / scale);
    }
    solver.UseBlockDiagonalNewton(ni, rhs, tolerances);
    z.assign(ni * (1 + m), 0.0);
  }
  auto restart = [&](double t0) {
    command = system.MotorAngleCommand(scenario.setpoint_kind,
                                       ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t0));
    disturbance = Jet(ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, t0));
    command_value = command.a, disturbance_value = disturbance.a;
    segment_end = next_event_after(t0);
    gather();
    if (options.adaptive.skip_equilibrium_segments) {
      // At rest when every rate of the state and of the sensitivities is exactly zero:
      // x' = 0 and s' = J s + ∂f/∂p = 0 with constant J, so both stay (unique solution).
      std::vector<double> rate(ni), sensitivity_rate(m * ni);
      rhs(y.data(), rate.data());
      sensitivity_rhs(y.data(), sy.data(), sensitivity_rate.data());
      ++equilibrium_checks;
      at_equilibrium = std::all_of(rate.begin(), rate.end(), [](double r) { return r == 0.0; }) &&
                       std::all_of(sensitivity_rate.begin(), sensitivity_rate.end(), [](double r) { return r == 0.0; });
      if (at_equilibrium) return;
    }
    if (augmented) {
      std::copy(y.begin(), y.end(), z.begin());
      std::copy(sy.begin(), sy.end(), z.begin() + static_cast<std::ptrdiff_t>(ni));
      solver.Restart(t0, z.data(), augmented_rhs);
    } else {
      solver.Restart(t0, y.data(), rhs, sy.data(), sensitivity_rhs);
    }
  };
  std::array<double, n> sampled_state{};
  std::vector<double> sampled_sensitivities;
  double sampled_command = 0.0, sampled_disturbance = 0.0;
  bool have_sample = false;
  restart(0.0);
  for (std::size_t g = 0; g < grid.times.size(); ++g) {
    const double target = grid.times[g];
    if (target > t) {
      if (at_equilibrium) {
      } else if (augmented) {
        solver.AdvanceTo(target, segment_end, z.data());
        std::copy(z.begin(), z.begin() + static_cast<std::ptrdiff_t>(ni), y.begin());
        std::copy(z.begin() + static_cast<std::ptrdiff_t>(ni), z.end(), sy.begin());
        scatter();
      } else {
        solver.AdvanceTo(target, segment_end, y.data(), sy.data());
        scatter();
      }
      t = target;
    }
    if (t >= segment_end - 1e-12 && t < scenario.duration_s) restart(t);
    if (grid.is_sample[g]) {
      trajectory.time.push_back(t);
      const typename System::StateVector state = as_jets(x.data(), s.data());
      // (NaN energies compare unequal: bitwise comparison of the integrated part only.)
      const bool equal = options.adaptive.reuse_equal_samples && have_sample &&
                         std::equal(y.begin(), y.end(), sampled_state.begin()) && sy == sampled_sensitivities &&
                         command_value == sampled_command && disturbance_value == sampled_disturbance;
      if (equal) {
        const auto previous = trajectory.outputs.back();
        trajectory.outputs.push_back(previous);
      } else if (options.outputs.forces) {
        trajectory.outputs.push_back(prepared.Outputs(state, command, disturbance));
      } else {
        trajectory.outputs.push_back(prepared.KinematicOutputs(state, command, disturbance));
      }
      trajectory.states.emplace_back(state.begin(), state.end());
      std::copy(y.begin(), y.end(), sampled_state.begin());
      sampled_sensitivities = sy, have_sample = true;
      sampled_command = command_value, sampled_disturbance = disturbance_value;
    }
  }
  trajectory.rhs_evaluations = solver.rhs_evaluations() + solver.sensitivity_rhs_evaluations() + equilibrium_checks;
  trajectory.steps = solver.steps();
  return trajectory;
}

}  // namespace clutchopt
