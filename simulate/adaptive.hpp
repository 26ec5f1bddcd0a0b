// Adaptive, error-controlled integration for double with SUNDIALS CVODES 6.4 (variable-
// order BDF with Newton iteration: the loop is stiff — current loop ~7e3 1/s, friction
// regularisation ~1e4 1/s — while the hold phases allow long steps). CVODE is restarted
// at every input event (set-point or disturbance change) so that no step straddles a
// discontinuity; samples come from CVODE's interpolant (CV_NORMAL steps past a sample
// time and interpolates, it does not shorten steps; the stop time is the next event).
// Structure used in the Newton iteration (options.use_quadrature_structure): the
// states named "energy.*" are quadratures — integrals of power flows that no rate
// depends on (both Systems; tested) — so their Jacobian columns are exactly zero and
// M = I − γJ = [[I − γJ_dd, 0], [−γJ_qd, I]]. The Jacobian is formed by forward
// differences over the other states only (CVODE's increments) and only M_dd is
// LU-factored; the quadrature part of a Newton correction follows by substitution.
// Same iteration, same error control over all states; cheaper linear algebra.
// Why not hand-written: CVODE is the reference implementation of exactly this method,
// it is in Debian, and its local-error control is what the agreement test relies on.
// The solver is CVODES (CVODE plus forward sensitivities, the same integrator): with
// EnableSensitivities it also integrates s_j = dx/dp_j, s_j' = J s_j + df/dp_j, used by
// simulate/sensitivity.hpp.
#pragma once

#include <algorithm>
#include <array>
#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "simulate/prepared_system.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt {

struct AdaptiveOptions {
  double relative_tolerance = 1e-8;   ///< CVODE reltol [1]
  double absolute_tolerance = 1e-10;  ///< CVODE abstol, every state [state unit]
  double max_step_s = 0.0;            ///< largest step [s]; 0 = unlimited
  long max_steps = 2000000;           ///< per output interval
  /// CVODE's safety factor in the Newton convergence test (CVodeSetNonlinConvCoef; its
  /// default 0.1) [1]. Smaller: more Newton iterations per step, the corrector closer to
  /// the BDF solution. With SensitivitySettings::augmented (whose block-diagonal Newton
  /// matrix converges linearly on the sensitivities) 0.01 did not make the gradients more
  /// accurate over 30 gain points (docs/dynamics-performance.md), so 0.1 stays.
  double nonlinear_convergence_coefficient = 0.1;
  bool stiff = true;                  ///< BDF + Newton (true) or Adams + fixed point (false)
  /// BDF: Jacobian and LU over the non-quadrature states only (see the top); false =
  /// CVODE's dense difference-quotient Jacobian and dense LU over every state.
  bool use_quadrature_structure = true;
  /// A sample whose state and inputs equal the previous sample's bit for bit (at rest)
  /// copies its outputs instead of recomputing them (Outputs is a pure function).
  bool reuse_equal_samples = true;
  /// A segment (constant inputs) that starts where every rate is exactly zero is an
  /// equilibrium: the solution stays there until the next event (it is unique), so the
  /// segment is not integrated (one right-hand side to check). Typical: at rest before
  /// the first set-point step.
  bool skip_equilibrium_segments = true;
  /// The "energy.*" states as CVODES quadratures (CVodeQuadInit): CVODE integrates the
  /// dynamic states only (Newton, Jacobian, interpolation and vector work over 6 states
  /// instead of 15) and the energies beside them with the same BDF formulas, in the local
  /// error test (CVodeSetQuadErrCon) at the same tolerances. Off by default: measured
  /// slower (bench_simulate method 2: more steps, since CVODES tests the quadratures'
  /// error separately instead of in one norm over all states, and one more right-hand
  /// side per step). false: all states in the ODE (with use_quadrature_structure).
  bool energy_as_quadratures = false;
  /// CVODES' vector operations by compiled kernels (simulate/fast_serial_vector.hpp):
  /// the same numbers bit for bit, faster than the Debian library's unoptimised ones.
  bool compiled_vector_operations = true;
  /// false: at the samples only the outputs of the kinematics (System::KinematicOutputs:
  /// θm, ωm, i, θm*, Fd, θ, lp, Fc, Fn), the others NaN — for a caller that reads no
  /// more (no controller and force balance per sample). Only Systems with KinematicOutputs.
  bool force_outputs = true;
  /// false: the "energy.*" states are not integrated (no rate depends on them): CVODE
  /// integrates the dynamic states only (6 instead of 15 for ForceAidedSystem: Newton,
  /// interpolation and vector work over 6), the energy states and the output
  /// electrical_energy are NaN in the trajectory — for a caller that reads no energy.
  /// The error test then runs over the dynamic states alone (as in a plain 6-state
  /// program): a different step sequence, no looser. Default true (everything).
  /// SimulateSensitivities reads SensitivityOutputs::energies instead.
  bool energies = true;
  /// false: the trajectory's `states` stay empty (time and outputs as with true, bit for
  /// bit) — for a caller that reads the outputs only, such as a many-case section's
  /// metrics (analysis/case_outputs.hpp): no vector allocated and freed per sample.
  bool record_states = true;
};

/// How CVODES integrates forward sensitivities (simulate/sensitivity.hpp).
struct SensitivitySettings {
  /// true: the state and its sensitivities as one ODE z = (x, s_1 .. s_m) in plain CVODE
  /// (one right-hand side, a Jet pass, gives f and every J s_j + ∂f/∂p_j; one local error
  /// test in one WRMS norm over all of z; the Newton matrix block-diagonal, M = I − γJ for
  /// each block, as in CVODES' simultaneous corrector). false: CVODES' sensitivity module
  /// (`staggered`, `error_control` below).
  bool augmented = false;
  /// CV_STAGGERED (true: the state's Newton iteration converges first, then the
  /// sensitivities') or CV_SIMULTANEOUS (false: one Newton iteration over both).
  bool staggered = true;
  /// Sensitivities in the local error test (true), or only the state (false: same steps
  /// as the plain simulation, sensitivities less accurate).
  bool error_control = true;
  /// |p_j| per sensitivity [unit of p_j]: the sensitivity tolerances are the state's
  /// applied to p_j s_j (CVodeSensEEtolerances with pbar); empty = 1 for every j.
  std::vector<double> parameter_scales;
};

/// Thin RAII wrapper around one CVODES instance for x' = f(x) with n states.
class CvodeSolver {
 public:
  using Rhs = std::function<void(const double* x, double* dx)>;
  /// Sensitivity right-hand side: s holds the count sensitivity vectors, column j at
  /// s[j n ... j n + n); writes ds_j = J(x) s_j + df/dp_j in the same layout.
  using SensitivityRhs = std::function<void(const double* x, const double* s, double* ds)>;
  /// Rates of the pure quadratures q' = g(x) (nothing depends on q).
  using QuadratureRhs = std::function<void(const double* x, double* dq)>;
  /// `quadrature[i]`: no rate depends on state i (used with use_quadrature_structure);
  /// empty = none.
  CvodeSolver(std::size_t n, const AdaptiveOptions& options, const std::vector<bool>& quadrature = {});
  ~CvodeSolver();
  CvodeSolver(const CvodeSolver&) = delete;
  CvodeSolver& operator=(const CvodeSolver&) = delete;

  /// Restarts at time t0 with state x0 and a new right-hand side (constant input).
  void Restart(double t0, const double* x0, Rhs rhs);
  /// Advances to t (≤ stop time) and writes the state there; throws on failure.
  void AdvanceTo(double t, double stop_time, double* x);
  /// Before the first Restart: integrate `count` forward sensitivities.
  void EnableSensitivities(std::size_t count, const SensitivitySettings& settings);
  /// Restart with sensitivities s0 (count × n, column-major as in SensitivityRhs).
  void Restart(double t0, const double* x0, Rhs rhs, const double* s0, SensitivityRhs sensitivity_rhs);
  /// AdvanceTo that also writes the sensitivities at t (count × n).
  void AdvanceTo(double t, double stop_time, double* x, double* s);
  /// Before the first Restart, for an ODE whose n states are blocks of `block_size`: the
  /// first block x' = f(x) on its own, each further block s' = J(x) s + b(x) (forward
  /// sensitivities integrated as states, SensitivitySettings::augmented). The Newton matrix
  /// is taken block-diagonal, diag(M, .., M) with M = I − γJ (the coupling ∂(J s)/∂x left
  /// out: CVODES' simultaneous-corrector approximation); J by forward differences of
  /// `block_rhs` (the first block's rates from the first block alone), M LU-factored once
  /// for every block. `absolute_tolerances`: CVODE's abstol per state (n values).
  void UseBlockDiagonalNewton(std::size_t block_size, Rhs block_rhs, const std::vector<double>& absolute_tolerances);
  /// Before the first Restart: integrate `count` pure quadratures beside the ODE
  /// (CVodeQuadInit; in the local error test with the same tolerances, never in Newton).
  void EnableQuadratures(std::size_t count);
  /// Restart with quadratures q0 (count values).
  void Restart(double t0, const double* x0, Rhs rhs, const double* q0, QuadratureRhs quadrature_rhs);
  /// AdvanceTo that also writes the quadratures at t.
  void AdvanceWithQuadraturesTo(double t, double stop_time, double* x, double* q);
  long quadrature_rhs_evaluations() const;
  /// Before the first Restart: record the forward solution for a backward (adjoint)
  /// problem (simulate/backward_problem.hpp): CVodeAdjInit with a check point every
  /// `steps_between_checkpoints` steps, the forward state between steps interpolated by
  /// cubic Hermite polynomials (hermite) or CVODE's own variable-order ones (CVODES'
  /// CV_HERMITE / CV_POLYNOMIAL). The steps are then taken by CVodeF: the same steps as
  /// CVode. One segment only (the check points belong to one forward history): a second
  /// Restart throws.
  void EnableAdjoint(long steps_between_checkpoints, bool hermite);
  /// With EnableAdjoint: advances step by step (CVodeF, CV_ONE_STEP) to t = stop time,
  /// calling each_step(t_n, x_n) after every step (x_n: the state CVODE holds there), and
  /// writes the state at t.
  void AdvanceStepwiseTo(double t, const std::function<void(double, const double*)>& each_step, double* x);
  /// The state at t inside the last step taken (CVodeGetDky: CVODE's interpolant), e.g.
  /// from each_step of AdvanceStepwiseTo.
  void Interpolate(double t, double* x);
  /// The CVODES memory and the SUNDIALS context of this solver (opaque), for the backward
  /// problem; valid while the solver lives.
  void* cvodes_memory() const;
  void* sundials_context() const;
  /// Calls of the sensitivity right-hand side (each for all sensitivities at once).
  long sensitivity_rhs_evaluations() const;
  /// Statistics since construction (summed over restarts); rhs_evaluations counts every
  /// call of the right-hand side (steps, Newton iterations, Jacobians).
  long rhs_evaluations() const;
  long steps() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Simulates the scenario with CVODE; the trajectory is sampled like SimulateFixedStep's.
/// Starts at rest at scenario.initial_motor_angle_rad, or from *initial_state when given.
template <class System>
Trajectory<double> SimulateAdaptive(const System& system, const Scenario& scenario,
                                    const AdaptiveOptions& options = {},
                                    const typename System::StateVector* initial_state = nullptr) {
  CheckScenario(scenario);
  constexpr std::size_t n = System::kStateSize;
  const auto prepared = PrepareSystem(system);  // the parameters' derived quantities once
  const TimeGrid grid = MakeTimeGrid(scenario);
  Trajectory<double> trajectory;
  trajectory.integrator = "cvode";
  trajectory.state_names = System::StateNames();
  const std::size_t samples = static_cast<std::size_t>(scenario.duration_s / scenario.sample_interval_s) + 2;
  trajectory.time.reserve(samples);
  trajectory.outputs.reserve(samples);
  if (options.record_states) trajectory.states.reserve(samples);
  std::array<double, n> x = initial_state ? *initial_state : system.InitialState(scenario.initial_motor_angle_rad);
  std::vector<bool> quadrature(n, false);
  const std::vector<std::string> names = System::StateNames();
  for (std::size_t i = 0; i < n && i < names.size(); ++i) quadrature[i] = names[i].rfind("energy.", 0) == 0;
  // With energy_as_quadratures CVODE sees the dynamic states d only; the quadratures q
  // are integrated beside them. No rate depends on q, so the right-hand side is evaluated
  // on a full state whose q entries are left at their last sampled values.
  std::vector<std::size_t> dynamic, quadratures;
  for (std::size_t i = 0; i < n; ++i) (quadrature[i] ? quadratures : dynamic).push_back(i);
  // Without the energies CVODE sees the dynamic states alone as well, with no quadratures.
  const bool without_energies = !options.energies && !quadratures.empty();
  const bool split = options.energy_as_quadratures && !quadratures.empty() && !without_energies;
  const bool dynamic_only = split || without_energies;
  CvodeSolver solver(dynamic_only ? dynamic.size() : n, options, dynamic_only ? std::vector<bool>{} : quadrature);
  if (split) solver.EnableQuadratures(quadratures.size());
  std::vector<double> dynamic_state(dynamic.size()), quadrature_state(quadratures.size());
  std::array<double, n> frame{};  // the full state the split right-hand sides fill in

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
  bool at_equilibrium = false;  // this segment stays at x
  long equilibrium_checks = 0;  // right-hand sides evaluated for skip_equilibrium_segments
  auto restart = [&](double t0) {
    command = system.MotorAngleCommand(scenario.setpoint_kind,
                                       ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t0));
    disturbance = ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, t0);
    segment_end = next_event_after(t0);
    if (options.skip_equilibrium_segments) {
      std::array<double, System::kStateSize> rate;
      prepared.Derivative(x, command, disturbance, rate);
      ++equilibrium_checks;
      // (Without the energies only the integrated rates count: a held current dissipates.)
      at_equilibrium = without_energies
                           ? std::all_of(dynamic.begin(), dynamic.end(), [&](std::size_t i) { return rate[i] == 0.0; })
                           : std::all_of(rate.begin(), rate.end(), [](double r) { return r == 0.0; });
      if (at_equilibrium) return;
    }
    if (without_energies) {
      frame = x;
      for (std::size_t k = 0; k < dynamic.size(); ++k) dynamic_state[k] = x[dynamic[k]];
      solver.Restart(t0, dynamic_state.data(),
                     [&prepared, &command, &disturbance, &dynamic, &frame](const double* state, double* rate) {
                       std::array<double, System::kStateSize> in = frame, out;
                       for (std::size_t k = 0; k < dynamic.size(); ++k) in[dynamic[k]] = state[k];
                       if constexpr (requires { prepared.Derivative(in, command, disturbance, out, false); })
                         prepared.Derivative(in, command, disturbance, out, false);  // no power flows
                       else
                         prepared.Derivative(in, command, disturbance, out);
                       for (std::size_t k = 0; k < dynamic.size(); ++k) rate[k] = out[dynamic[k]];
                     });
      return;
    }
    if (!split) {
      solver.Restart(t0, x.data(), [&prepared, &command, &disturbance](const double* state, double* rate) {
        std::array<double, System::kStateSize> in, out;
        std::copy(state, state + n, in.begin());
        prepared.Derivative(in, command, disturbance, out);
        std::copy(out.begin(), out.end(), rate);
      });
      return;
    }
    frame = x;
    for (std::size_t k = 0; k < dynamic.size(); ++k) dynamic_state[k] = x[dynamic[k]];
    for (std::size_t k = 0; k < quadratures.size(); ++k) quadrature_state[k] = x[quadratures[k]];
    solver.Restart(
        t0, dynamic_state.data(),
        [&prepared, &command, &disturbance, &dynamic, &frame](const double* state, double* rate) {
          std::array<double, System::kStateSize> in = frame, out;
          for (std::size_t k = 0; k < dynamic.size(); ++k) in[dynamic[k]] = state[k];
          prepared.Derivative(in, command, disturbance, out);
          for (std::size_t k = 0; k < dynamic.size(); ++k) rate[k] = out[dynamic[k]];
        },
        quadrature_state.data(),
        [&prepared, &command, &disturbance, &dynamic, &quadratures, &frame](const double* state, double* rate) {
          std::array<double, System::kStateSize> in = frame, out;
          for (std::size_t k = 0; k < dynamic.size(); ++k) in[dynamic[k]] = state[k];
          prepared.Derivative(in, command, disturbance, out);
          for (std::size_t k = 0; k < quadratures.size(); ++k) rate[k] = out[quadratures[k]];
        });
  };
  // The previous sample, for reuse_equal_samples.
  std::array<double, n> sampled_state{};
  double sampled_command = 0.0, sampled_disturbance = 0.0;
  bool have_sample = false;
  restart(0.0);
  for (std::size_t g = 0; g < grid.times.size(); ++g) {
    const double target = grid.times[g];
    if (target > t) {
      if (at_equilibrium) {
      } else if (without_energies) {
        solver.AdvanceTo(target, segment_end, dynamic_state.data());
        for (std::size_t k = 0; k < dynamic.size(); ++k) x[dynamic[k]] = dynamic_state[k];
      } else if (!split) {
        solver.AdvanceTo(target, segment_end, x.data());
      } else {
        solver.AdvanceWithQuadraturesTo(target, segment_end, dynamic_state.data(), quadrature_state.data());
        for (std::size_t k = 0; k < dynamic.size(); ++k) x[dynamic[k]] = dynamic_state[k];
        for (std::size_t k = 0; k < quadratures.size(); ++k) x[quadratures[k]] = quadrature_state[k];
      }
      t = target;
    }
    if (t >= segment_end - 1e-12 && t < scenario.duration_s) restart(t);
    if (grid.is_sample[g]) {
      trajectory.time.push_back(t);
      const bool equal = options.reuse_equal_samples && have_sample && x == sampled_state &&
                         command == sampled_command && disturbance == sampled_disturbance;
      if (equal) {
        const auto previous = trajectory.outputs.back();
        trajectory.outputs.push_back(previous);
      } else if (options.force_outputs) {
        trajectory.outputs.push_back(prepared.Outputs(x, command, disturbance));
      } else if constexpr (requires { prepared.KinematicOutputs(x, command, disturbance); }) {
        trajectory.outputs.push_back(prepared.KinematicOutputs(x, command, disturbance));
      } else {
        throw std::invalid_argument("SimulateAdaptive: force_outputs = false needs a System with KinematicOutputs");
      }
      if (options.record_states) trajectory.states.emplace_back(x.begin(), x.end());
      if (without_energies) {  // not integrated: NaN, so that a use shows
        trajectory.outputs.back().electrical_energy = std::numeric_limits<double>::quiet_NaN();
        if (options.record_states)
          for (std::size_t i : quadratures) trajectory.states.back()[i] = std::numeric_limits<double>::quiet_NaN();
      }
      sampled_state = x, sampled_command = command, sampled_disturbance = disturbance, have_sample = true;
    }
  }
  trajectory.rhs_evaluations = solver.rhs_evaluations() + solver.quadrature_rhs_evaluations() + equilibrium_checks;
  trajectory.steps = solver.steps();
  return trajectory;
}

}  // namespace clutchopt
