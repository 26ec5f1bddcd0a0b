// Adaptive, error-controlled integration for double with SUNDIALS CVODE 6.4 (variable-
// order BDF with Newton iteration and a dense difference-quotient Jacobian: the loop is
// stiff — current loop ~7e3 1/s, friction regularisation ~1e4 1/s — while the hold phases
// allow long steps). CVODE is restarted at every input event (set-point or disturbance
// change) so that no step straddles a discontinuity; samples come from CVODE's
// interpolant (CV_NORMAL with a stop time at the next event).
// Why not hand-written: CVODE is the reference implementation of exactly this method,
// it is in Debian, and its local-error control is what the agreement test relies on.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "simulate/scenario.hpp"

namespace clutchopt {

struct AdaptiveOptions {
  double relative_tolerance = 1e-8;   ///< CVODE reltol [1]
  double absolute_tolerance = 1e-10;  ///< CVODE abstol, every state [state unit]
  double max_step_s = 0.0;            ///< largest step [s]; 0 = unlimited
  long max_steps = 2000000;           ///< per output interval
  bool stiff = true;                  ///< BDF + Newton (true) or Adams + fixed point (false)
};

/// Thin RAII wrapper around one CVODE instance for x' = f(x) with n states.
class CvodeSolver {
 public:
  using Rhs = std::function<void(const double* x, double* dx)>;
  CvodeSolver(std::size_t n, const AdaptiveOptions& options);
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  /// Restarts at time t0 with state x0 and a new right-hand side (constant input).
  void Restart(double t0, const double* x0, Rhs rhs);
  /// Advances to t (≤ stop time) and writes the state there; throws on failure.
  void AdvanceTo(double t, double stop_time, double* x);
  /// Statistics since construction (summed over restarts).
  long rhs_evaluations() const;
  long steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Simulates the scenario with CVODE; the trajectory is sampled like SimulateFixedStep's.
template <class System>
Trajectory<double> SimulateAdaptive(const System& system, const Scenario& scenario,
                                    const AdaptiveOptions& options = {}) {
  CheckScenario(scenario);
  constexpr std::size_t n = System::kStateSize;
  const TimeGrid grid = MakeTimeGrid(scenario);
  Trajectory<double> trajectory;
  trajectory.integrator = "cvode";
  trajectory.state_names = System::StateNames();
  const std::size_t samples = static_cast<std::size_t>(scenario.duration_s / scenario.sample_interval_s) + 2;
  trajectory.time.reserve(samples);
  trajectory.outputs.reserve(samples);
  trajectory.states.reserve(samples);
  std::array<double, n> x = system.InitialState(scenario.initial_motor_angle_rad);
  CvodeSolver solver(n, options);

  // Event times (and the end) are the restart points; samples are outputs in between.
  std::vector<double> events;
  for (const auto& e : scenario.setpoints) events.push_back(e.time_s);
  for (const auto& e : scenario.disturbances) events.push_back(e.time_s);
  auto next_event_after = [&](double t) {
    double next = scenario.duration_s;
    for (double e : events)
      if (e > t + 1e-12 && e < next) next = e;
    return next;
  };
  double command = 0.0, disturbance = 0.0, segment_end = -1.0, t = 0.0;
  auto restart = [&](double t0) {
    command = system.MotorAngleCommand(scenario.setpoint_kind,
                                       ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t0));
    disturbance = ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, t0);
    segment_end = next_event_after(t0);
    solver.Restart(t0, x.data(), [&system, &command, &disturbance](const double* state, double* rate) {
      std::array<double, n> in, out;
      std::copy(state, state + n, in.begin());
      system.Derivative(in, command, disturbance, out);
      std::copy(out.begin(), out.end(), rate);
    });
  };
  restart(0.0);
  for (std::size_t g = 0; g < grid.times.size(); ++g) {
    const double target = grid.times[g];
    if (target > t) {
      solver.AdvanceTo(target, segment_end, x.data());
      t = target;
    }
    if (t >= segment_end - 1e-12 && t < scenario.duration_s) restart(t);
    if (grid.is_sample[g]) {
      trajectory.time.push_back(t);
      trajectory.outputs.push_back(system.Outputs(x, command, disturbance));
      trajectory.states.emplace_back(x.begin(), x.end());
    }
  }
  trajectory.rhs_evaluations = solver.rhs_evaluations();
  trajectory.steps = solver.steps();
  return trajectory;
}

}  // namespace clutchopt
