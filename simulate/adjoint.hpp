// The gradient of one integral metric of the closed loop with respect to N parameters by
// CVODES' adjoint sensitivity analysis: one forward simulation and one backward one,
// whatever N, instead of N sensitivity systems (simulate/sensitivity.hpp).
//   metric   J(p) = ∫_{t0}^{t1} g(t, x, p) dt
//            ITAE of a signal y:   g = (t − t0) |r − y(x, p)|     [unit of y · s²]
//            electrical energy:    g = V(x, p) i                  [J]
//   forward  x' = f(x, p, u(t)),  x(0) = x0(p)        (CVODE, the forward history recorded)
//   adjoint  λ' = −Jᵀ λ − g_xᵀ,   λ(t1) = 0           (J = ∂f/∂x; backward from t1)
//   gradient dJ/dp = ∫_{t0'}^{t1} (g_p + λᵀ f_p) dt + λ(0)ᵀ ∂x0/∂p   (t0' = 0, the start)
//            as the backward quadratures q' = −(g_p + f_pᵀ λ), q(t1) = 0: q(0) = ∫ (g_p + λᵀ f_p) dt;
//            the value J itself as one more quadrature q' = −g.
// Derivation: d(λᵀ s)/dt = λᵀ f_p − g_x s for s = dx/dp (s' = J s + f_p), so
// dJ/dp = ∫ (g_x s + g_p) dt = ∫ (g_p + λᵀ f_p) dt + λ(0)ᵀ s(0) − λ(t1)ᵀ s(t1), λ(t1) = 0.
// J, f_p, g_x and g_p at x(t) are exact: one Jet pass of the same templated Derivative
// (and of the outputs for g) with Jet<6 + N>, the 6 dynamic states in the first 6
// derivative directions and the parameters' own derivative parts (as the caller seeded
// them in the System<Jet<N>>) in the other N; the command θm*(p) of a force set point
// carries its derivatives. No difference quotients. The backward Newton matrix uses the
// exact ∂λ'/∂λ = −Jᵀ. The pass is made once per distinct (t, x(t)) and kept for the other
// calls at the same point (CVODES' Newton iterations of one step, the quadrature and the
// Jacobian at the same t all see the same interpolated x(t)).
// What is differentiated: the continuous integral, as CVODES integrates it at the
// tolerances (rtol, and absolute tolerances scaled to the metric, AdjointSettings), not
// the trapezoid over sampled outputs that simulate/metrics.hpp's Itae computes.
// Only the 6 dynamic states are integrated (the energy states are quadratures no rate
// depends on). The forward state between the recorded steps is CVODES' interpolant
// (cubic Hermite by default, or CVODE's polynomials).
// Scenario events (set-point and disturbance changes) and the window's start and end
// split the time into segments; each is one forward recording and one backward problem.
// λ is continuous at a boundary: x is continuous there and the boundary times do not
// depend on p (no jump term). The forward stops at t1 (nothing after it enters J).
// |r − y| has a kink where e = r − y changes sign: the forward steps locate the crossings
// (sign changes, refined on CVODE's interpolant) and the backward problem restarts at
// each, g = σ e with the sign σ of the piece (smooth on it and beyond its ends). Toward a
// segment's start (after an input event: the forward's fast transient, where λ can be
// smooth while f_pᵀλ is not) the backward steps are at most start_grading · (t − start).
// Exact only for the smooth laws, like the forward sensitivities: at a switch of the exact
// saturation, stick-slip or hard end stops the derivative of one side is taken.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "simulate/adaptive.hpp"
#include "simulate/backward_problem.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt {

/// The integral metric J = ∫_{t0}^{t1} g dt whose gradient the adjoint computes.
struct IntegralMetric {
  enum class Kind {
    itae,               ///< ∫ (t − t0) |r − y| dt of the named signal y [unit of y · s²]
    electrical_energy,  ///< ∫ V i dt [J]
  };
  Kind kind = Kind::itae;
  /// The signal y: a SampleOutputs column name (e.g. "normal_force_N", "motor_angle_rad",
  /// "piston_travel_m"). θm, ωm, i, θm*, Fd, θ, lp, Fc, Fn come from the kinematics alone
  /// (ForceAidedSystem::KinematicOutputs), the others from Outputs (a dearer Jet pass).
  std::string signal = "normal_force_N";
  /// The target r [unit of y]; nothing: the motor-angle command at t1 (θm*, with its
  /// derivatives), as ItaeMotorAngle — only for the signal "motor_angle_rad".
  std::optional<double> target;
  double window_start_s = 0.0;  ///< t0 [s]
  double window_end_s = 1.0;    ///< t1 [s], ≤ the scenario's duration
};

/// How the backward problem is integrated and recorded.
struct AdjointSettings {
  /// rtol of λ and of the quadratures [1]; 0 = the forward's.
  double relative_tolerance = 0.0;
  /// Absolute tolerances relative to the metric's scale: λ_i to factor·rtol·Ĵ/x̂_i and the
  /// gradient entry j to factor·rtol·Ĵ/p̄_j, with Ĵ the metric estimated from the forward
  /// steps (the trapezoid over them), x̂_i the largest |x_i| of the forward steps (at least
  /// the forward atol/rtol) and p̄_j the parameter scales: λ_i x̂_i and p̄_j dJ/dp_j are
  /// held to factor·rtol of the metric, the way the sensitivities hold p̄_j s_j [1].
  double absolute_tolerance_factor = 1e-3;
  /// Backward steps toward a segment's start (an input event, where the forward has its
  /// fast transient) at most grading·(t − start) long (and ≥ 1e-9 of the segment): the
  /// quadrature f_pᵀλ varies on the forward's short time scale there while λ may not, and
  /// an error test on the step's nodes alone can step over it (measured: one 15 ms
  /// backward step over the first millisecond of the bench step lost the current-loop
  /// gains' derivatives). 0 = no limit [1].
  double start_grading = 0.5;
  /// The gradient quadratures in the backward local error test.
  bool quadrature_error_control = true;
  /// The forward state between steps by cubic Hermite interpolation (true) or CVODE's
  /// polynomials (false).
  bool hermite = true;
  /// Forward steps between CVODES check points (each stores its steps' data; a second
  /// forward pass regenerates an interval's data when they are not stored).
  long steps_between_checkpoints = 1000;
  /// |p_j| per derivative direction [unit of p_j]; empty = 1 for every j.
  std::vector<double> parameter_scales;
};

struct AdjointOptions {
  AdaptiveOptions adaptive;  ///< the forward integration (tolerances, structure, kernels)
  AdjointSettings settings;
};

/// The metric with its gradient, and what the computation did.
template <class Jet>
struct AdjointGradient {
  /// J (the continuous integral, the backward quadrature) and dJ/dp_j in its derivative
  /// parts (the first `directions`; the others zero) [unit of the metric (/ unit of p_j)].
  Jet metric;
  /// Ĵ: the trapezoid of g over the forward steps (the scale of the tolerances).
  /// crossings: of e = r − y located in the forward steps (ITAE), each a backward restart.
  double forward_estimate = 0.0;
  /// λ(0) over the dynamic states [unit of J / unit of x_i] and the term λ(0)ᵀ ∂x0/∂p_j
  /// (included in the gradient; zero when the start does not depend on p).
  std::vector<double> initial_adjoint, initial_state_term;
  long segments = 0, crossings = 0, forward_steps = 0, backward_steps = 0;
  long forward_rhs_evaluations = 0, backward_rhs_evaluations = 0, jet_evaluations = 0;
};

namespace adjoint_detail {

/// Jet<S, N> → Jet<S, M>, without naming ceres here (the model does not depend on it).
template <class J>
struct JetFamily;
template <template <class, int> class JetTemplate, class S, int N>
struct JetFamily<JetTemplate<S, N>> {
  template <int M>
  using With = JetTemplate<S, M>;
  static constexpr int kDimension = N;
};

/// A Jet<N> as a Jet<M>: the value, and the N derivative parts at directions offset...
template <class Big, class Small>
Big Lift(const Small& x, int offset) {
  Big y(x.a);
  for (int j = 0; j < Small::DIMENSION; ++j) y.v[offset + j] = x.v[j];
  return y;
}

template <class Big, class Small, template <class> class Struct>
Struct<Big> LiftFields(const Struct<Small>& from, int offset) {
  auto source = from;
  std::vector<Small> values;
  VisitFields(source, [&](Small& x, const FieldInfo&) { values.push_back(x); });
  Struct<Big> to;
  std::size_t n = 0;
  VisitFields(to, [&](Big& x, const FieldInfo&) { x = Lift<Big>(values[n++], offset); });
  return to;
}

/// The System with every parameter's derivative parts moved to directions offset...
template <class Big, class Small>
ForceAidedSystem<Big> LiftSystem(const ForceAidedSystem<Small>& system, int offset) {
  ForceAidedSystem<Big> result;
  {
    auto source = system.actuator;
    std::vector<Small> values;
    VisitFields(source, [&](const char*, Small& x, const FieldInfo&) { values.push_back(x); });
    std::size_t n = 0;
    VisitFields(result.actuator, [&](const char*, Big& x, const FieldInfo&) { x = Lift<Big>(values[n++], offset); });
    result.actuator.piston_arm_model = system.actuator.piston_arm_model;
  }
  result.dynamics.friction = LiftFields<Big>(system.dynamics.friction, offset);
  result.dynamics.end_stops = LiftFields<Big>(system.dynamics.end_stops, offset);
  result.dynamics.friction_law = system.dynamics.friction_law;
  result.dynamics.end_stop_model = system.dynamics.end_stop_model;
  result.controller = LiftFields<Big>(system.controller, offset);
  result.saturation = system.saturation;
  return result;
}

/// Position of a column in VisitOutputs' order, and whether KinematicOutputs has it.
struct SignalChoice {
  std::size_t index = 0;
  bool kinematic = false;
  int state = -1;  ///< the packed state's index when the signal is a state (θm, ωm, i), else −1
};

inline SignalChoice ChooseSignal(const std::string& name) {
  const std::vector<std::string> names = SampleOutputNames();
  const auto found = std::find(names.begin(), names.end(), name);
  if (found == names.end()) throw std::invalid_argument("adjoint metric: unknown signal '" + name + "'");
  static const std::vector<std::string> kinematic = {
      "motor_angle_rad", "motor_speed_rad_per_s", "current_A",      "motor_angle_command_rad", "disturbance_force_N",
      "lever_angle_rad", "piston_travel_m",       "normal_force_N", "piston_force_N"};
  // The outputs that are states (read directly: KinematicOutputs copies them).
  const std::vector<std::pair<std::string, std::string>> state_of = {
      {"motor_angle_rad", "plant.motor_angle_rad"},
      {"motor_speed_rad_per_s", "plant.motor_speed_rad_s"},
      {"current_A", "plant.current_A"}};
  const std::vector<std::string> states = ClosedLoopStateNames();
  auto state = states.end();
  for (const auto& [output, state_name] : state_of)
    if (output == name) state = std::find(states.begin(), states.end(), state_name);
  return {static_cast<std::size_t>(found - names.begin()),
          std::find(kinematic.begin(), kinematic.end(), name) != kinematic.end(),
          state == states.end() ? -1 : static_cast<int>(state - states.begin())};
}

template <class T>
T SelectOutput(SampleOutputs<T>& outputs, std::size_t index) {
  T value{};
  std::size_t k = 0;
  VisitOutputs(outputs, [&](const char*, T& x) {
    if (k++ == index) value = x;
  });
  return value;
}

}  // namespace adjoint_detail

/// dJ/dp of the integral metric by CVODES' adjoint method, with respect to the first
/// `directions` derivative directions of the System's Jets (≤ Jet::DIMENSION). Starts at
/// rest at scenario.initial_motor_angle_rad, or from *initial_state (e.g. EquilibriumState:
/// its derivative parts are ∂x0/∂p).
template <class Jet>
AdjointGradient<Jet> AdjointGradientOfIntegral(
    const ForceAidedSystem<Jet>& system, const Scenario& scenario, const IntegralMetric& metric, std::size_t directions,
    const AdjointOptions& options = {}, const typename ForceAidedSystem<Jet>::StateVector* initial_state = nullptr) {
  using System = ForceAidedSystem<Jet>;
  constexpr std::size_t n = System::kStateSize;
  constexpr int kDynamic = 6;  // plant θm, ωm, i; controller z, θf, w (checked below)
  constexpr int kParameters = adjoint_detail::JetFamily<Jet>::kDimension;
  using Big = typename adjoint_detail::JetFamily<Jet>::template With<kDynamic + kParameters>;
  CheckScenario(scenario);
  if (directions == 0 || directions > static_cast<std::size_t>(kParameters))
    throw std::invalid_argument("AdjointGradientOfIntegral: directions must lie in [1, Jet dimension]");
  const double t0 = metric.window_start_s, t1 = metric.window_end_s;
  if (!(t0 >= 0.0 && t1 > t0 && t1 <= scenario.duration_s + 1e-12))
    throw std::invalid_argument(
        "AdjointGradientOfIntegral: the window needs 0 <= window_start_s < window_end_s <= duration_s");
  const adjoint_detail::SignalChoice signal = adjoint_detail::ChooseSignal(metric.signal);
  if (metric.kind == IntegralMetric::Kind::itae && !metric.target && metric.signal != "motor_angle_rad")
    throw std::invalid_argument("AdjointGradientOfIntegral: a target is needed unless the signal is motor_angle_rad");
  const std::size_t m = directions;

  // The dynamic states (the energies are not integrated).
  std::vector<std::size_t> dynamic;
  const std::vector<std::string> names = System::StateNames();
  for (std::size_t i = 0; i < n; ++i)
    if (names[i].rfind("energy.", 0) != 0) dynamic.push_back(i);
  if (dynamic.size() != static_cast<std::size_t>(kDynamic))
    throw std::logic_error("AdjointGradientOfIntegral: expected 6 dynamic states");

  const ForceAidedSystem<double> plain = CastSystem<double>(system);
  const ForceAidedSystem<Big> lifted = adjoint_detail::LiftSystem<Big>(system, kDynamic);
  // Their right-hand sides with the parameters' derived quantities computed once.
  const auto plain_prepared = plain.Prepare();
  const auto lifted_prepared = lifted.Prepare();
  const typename System::StateVector start =
      initial_state ? *initial_state : system.InitialState(Jet(scenario.initial_motor_angle_rad));

  // Segment boundaries: 0, the events and the window's start inside (0, t1), t1.
  std::vector<double> boundaries = {0.0, t1};
  for (const auto& e : scenario.setpoints) boundaries.push_back(e.time_s);
  for (const auto& e : scenario.disturbances) boundaries.push_back(e.time_s);
  boundaries.push_back(t0);
  std::sort(boundaries.begin(), boundaries.end());
  std::vector<double> cuts;
  for (double b : boundaries) {
    if (b < -1e-12 || b > t1 + 1e-12) continue;
    if (!cuts.empty() && b - cuts.back() <= 1e-12) continue;
    cuts.push_back(b);
  }
  if (cuts.back() < t1 - 1e-12) cuts.push_back(t1);
  cuts.back() = t1;
  const std::size_t segment_count = cuts.size() - 1;

  // The target r (Big: with its derivatives when it is the command).
  const Big target = metric.target
                         ? Big(*metric.target)
                         : lifted.MotorAngleCommand(scenario.setpoint_kind,
                                                    ScheduleValue(scenario.initial_setpoint, scenario.setpoints, t1));
  const double target_value = target.a;
  // The weight of g in time: (t − t0) for the ITAE, 1 for the energy, 0 outside [t0, t1].
  auto weight = [&](double t) {
    if (t < t0 - 1e-12 || t > t1 + 1e-12) return 0.0;
    return metric.kind == IntegralMetric::Kind::itae ? t - t0 : 1.0;
  };
  // The error e = r − y of the ITAE (any scalar).
  auto error_of = [&](const auto& sys, const auto& state, const auto& command, const auto& disturbance) {
    using T = std::decay_t<decltype(command)>;
    T r;
    if constexpr (std::is_same_v<T, double>)
      r = target_value;
    else
      r = target;
    if (signal.state >= 0) return T(r - state[static_cast<std::size_t>(signal.state)]);
    SampleOutputs<T> outputs =
        signal.kinematic ? sys.KinematicOutputs(state, command, disturbance) : sys.Outputs(state, command, disturbance);
    return T(r - adjoint_detail::SelectOutput(outputs, signal.index));
  };
  // g at t; for the ITAE |e| = sign·e with the sign given (the sign of e on the piece
  // between two crossings, continued beyond its ends: smooth there).
  auto integrand_of = [&](const auto& sys, const auto& state, const auto& command, const auto& disturbance, double t,
                          double sign) {
    using T = std::decay_t<decltype(command)>;
    if (metric.kind == IntegralMetric::Kind::electrical_energy) {
      const ClosedLoopState<T> s = UnpackState(state);
      const ControllerOutput<T> c = EvaluateController(sys.controller, sys.actuator.limits, sys.saturation,
                                                       s.controller, command, s.plant.motor_angle, s.plant.current);
      return T(c.voltage * s.plant.current * weight(t));
    }
    return T(error_of(sys, state, command, disturbance) * (sign * weight(t)));
  };

  AdjointGradient<Jet> result;
  result.segments = static_cast<long>(segment_count);

  // Forward: one recording per segment. For the ITAE the forward steps also locate the
  // crossings of e = r − y (sign changes between steps, refined on CVODE's interpolant):
  // |e| has a kink there, so the backward problem restarts at each crossing with the sign
  // of the next piece (a jump of g_x that the backward steps need not resolve).
  struct Segment {
    double begin = 0.0, end = 0.0;
    double command = 0.0, disturbance = 0.0;  // inputs (values)
    Big lifted_command, lifted_disturbance;   // with their derivatives
    std::unique_ptr<CvodeSolver> solver;
    std::vector<double> crossings;  // increasing, inside (begin, end)
    std::vector<double> signs;      // sign of e on each piece (crossings.size() + 1)
  };
  std::vector<Segment> segments(segment_count);
  std::array<double, kDynamic> x{};
  for (int k = 0; k < kDynamic; ++k) x[k] = start[dynamic[k]].a;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::array<double, n> frame;
  frame.fill(nan);
  std::array<double, kDynamic> state_scale{};
  double estimate = 0.0;
  const bool itae = metric.kind == IntegralMetric::Kind::itae;
  for (std::size_t k = 0; k < segment_count; ++k) {
    Segment& segment = segments[k];
    segment.begin = cuts[k], segment.end = cuts[k + 1];
    const double setpoint = ScheduleValue(scenario.initial_setpoint, scenario.setpoints, segment.begin);
    const double force = ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, segment.begin);
    segment.lifted_command = lifted.MotorAngleCommand(scenario.setpoint_kind, setpoint);
    segment.lifted_disturbance = Big(force);
    segment.command = plain.MotorAngleCommand(scenario.setpoint_kind, setpoint);
    segment.disturbance = force;
    segment.solver = std::make_unique<CvodeSolver>(kDynamic, options.adaptive);
    CvodeSolver& solver = *segment.solver;
    solver.EnableAdjoint(options.settings.steps_between_checkpoints, options.settings.hermite);
    const double command = segment.command, disturbance = segment.disturbance;
    solver.Restart(segment.begin, x.data(), [&, command, disturbance](const double* state, double* rate) {
      for (int i = 0; i < kDynamic; ++i) frame[dynamic[i]] = state[i];
      std::array<double, n> out;
      plain_prepared.Derivative(frame, command, disturbance, out, false);
      for (int i = 0; i < kDynamic; ++i) rate[i] = out[dynamic[i]];
    });
    auto full_state = [&](const double* state) {
      std::array<double, n> full;
      full.fill(nan);
      for (int i = 0; i < kDynamic; ++i) full[dynamic[i]] = state[i];
      return full;
    };
    auto error_at = [&](const double* state) {
      return itae ? error_of(plain, full_state(state), command, disturbance) : 1.0;
    };
    auto g_at = [&](double t, const double* state, double error) {
      if (weight(t) == 0.0) return 0.0;
      return integrand_of(plain, full_state(state), command, disturbance, t, error < 0.0 ? -1.0 : 1.0);
    };
    const bool in_window = segment.begin >= t0 - 1e-12;
    double previous_t = segment.begin, previous_error = error_at(x.data());
    double previous_g = in_window ? g_at(segment.begin, x.data(), previous_error) : 0.0;
    for (int i = 0; i < kDynamic; ++i) state_scale[i] = std::max(state_scale[i], std::abs(x[i]));
    std::array<double, kDynamic> probe{};
    solver.AdvanceStepwiseTo(
        segment.end,
        [&](double t, const double* state) {
          for (int i = 0; i < kDynamic; ++i) state_scale[i] = std::max(state_scale[i], std::abs(state[i]));
          const double error = error_at(state);
          if (itae && in_window && (error < 0.0) != (previous_error < 0.0) && error != 0.0 && previous_error != 0.0) {
            // The crossing in (previous_t, t) by the Illinois method on CVODE's interpolant.
            double ta = previous_t, ea = previous_error, tb = t, eb = error;
            int side = 0;
            for (int iteration = 0; iteration < 60 && tb - ta > 1e-13 * std::max(1.0, std::abs(tb)); ++iteration) {
              const double tc = tb - eb * (tb - ta) / (eb - ea);
              solver.Interpolate(tc, probe.data());
              const double ec = error_at(probe.data());
              if (ec == 0.0) {
                ta = tb = tc;
                break;
              }
              if ((ec < 0.0) == (eb < 0.0)) {
                tb = tc, eb = ec;
                if (side == -1) ea *= 0.5;
                side = -1;
              } else {
                ta = tc, ea = ec;
                if (side == 1) eb *= 0.5;
                side = 1;
              }
            }
            const double crossing = 0.5 * (ta + tb);
            if (crossing > segment.begin + 1e-12 && crossing < segment.end - 1e-12) {
              segment.crossings.push_back(crossing);
              segment.signs.push_back(previous_error < 0.0 ? -1.0 : 1.0);
            }
          }
          if (error != 0.0) previous_error = error;
          if (!in_window) return;
          const double g = g_at(t, state, error);
          estimate += 0.5 * (t - previous_t) * (g + previous_g);
          previous_t = t, previous_g = g;
        },
        x.data());
    segment.signs.push_back(previous_error < 0.0 ? -1.0 : 1.0);  // the last piece
    result.forward_steps += solver.steps();
    result.forward_rhs_evaluations += solver.rhs_evaluations();
    result.crossings += static_cast<long>(segment.crossings.size());
  }
  result.forward_estimate = estimate;

  // Tolerances of the backward problem, scaled to the metric.
  const double rtol = options.settings.relative_tolerance > 0.0 ? options.settings.relative_tolerance
                                                                : options.adaptive.relative_tolerance;
  const double scale = std::abs(estimate) > 0.0 ? std::abs(estimate) : 1.0;
  const double floor = options.adaptive.absolute_tolerance / options.adaptive.relative_tolerance;
  BackwardTolerances tolerances;
  tolerances.relative = rtol;
  tolerances.quadrature_error_control = options.settings.quadrature_error_control;
  const double factor = options.settings.absolute_tolerance_factor;
  for (int i = 0; i < kDynamic; ++i)
    tolerances.absolute.push_back(factor * rtol * scale / std::max(state_scale[i], floor));
  for (std::size_t j = 0; j < m; ++j) {
    double p = j < options.settings.parameter_scales.size() ? std::abs(options.settings.parameter_scales[j]) : 1.0;
    if (!(p > 0.0) || !std::isfinite(p)) p = 1.0;
    tolerances.quadrature_absolute.push_back(factor * rtol * scale / p);
  }
  tolerances.quadrature_absolute.push_back(factor * rtol * scale);  // J itself

  // The exact linearisation at one point (t, x(t)) of a segment, kept for the next calls.
  struct Linearisation {
    double t = std::numeric_limits<double>::quiet_NaN();
    std::array<double, kDynamic> x{};
    std::array<double, kDynamic * kDynamic> jacobian{};       // ∂f_r/∂x_c at [r * 6 + c]
    std::array<double, kDynamic * kParameters> parameters{};  // ∂f_r/∂p_j at [r * N + j]
    std::array<double, kDynamic> g_x{};
    std::array<double, kParameters> g_p{};
    double g = 0.0;
  } point;
  typename ForceAidedSystem<Big>::StateVector in;
  for (auto& entry : in) {
    entry = Big(nan);
    entry.v.setConstant(nan);
  }
  const Segment* current = nullptr;
  double sign = 1.0;  // of e on the current piece
  auto linearise = [&](double t, const double* state) {
    if (t == point.t && std::equal(state, state + kDynamic, point.x.begin())) return;
    ++result.jet_evaluations;
    point.t = t;
    std::copy(state, state + kDynamic, point.x.begin());
    for (int i = 0; i < kDynamic; ++i) {
      Big& entry = in[dynamic[i]];
      entry = Big(state[i]);
      entry.v[i] = 1.0;
    }
    typename ForceAidedSystem<Big>::StateVector out;
    lifted_prepared.Derivative(in, current->lifted_command, current->lifted_disturbance, out, false);
    for (int r = 0; r < kDynamic; ++r) {
      const Big& rate = out[dynamic[r]];
      for (int c = 0; c < kDynamic; ++c) point.jacobian[r * kDynamic + c] = rate.v[c];
      for (int j = 0; j < kParameters; ++j) point.parameters[r * kParameters + j] = rate.v[kDynamic + j];
    }
    if (weight(t) == 0.0) {
      point.g = 0.0, point.g_x.fill(0.0), point.g_p.fill(0.0);
      return;
    }
    const Big g = integrand_of(lifted, in, current->lifted_command, current->lifted_disturbance, t, sign);
    point.g = g.a;
    for (int c = 0; c < kDynamic; ++c) point.g_x[c] = g.v[c];
    for (int j = 0; j < kParameters; ++j) point.g_p[j] = g.v[kDynamic + j];
  };
  auto rhs = [&](double t, const double* state, const double* lambda, double* rate) {
    linearise(t, state);
    for (int c = 0; c < kDynamic; ++c) {
      double sum = point.g_x[c];
      for (int r = 0; r < kDynamic; ++r) sum += point.jacobian[r * kDynamic + c] * lambda[r];
      rate[c] = -sum;
    }
  };
  auto quadrature_rhs = [&](double t, const double* state, const double* lambda, double* rate) {
    linearise(t, state);
    for (std::size_t j = 0; j < m; ++j) {
      double sum = point.g_p[j];
      for (int r = 0; r < kDynamic; ++r) sum += point.parameters[r * kParameters + j] * lambda[r];
      rate[j] = -sum;
    }
    rate[m] = -point.g;
  };
  auto jacobian = [&](double t, const double* state, double* matrix) {
    linearise(t, state);
    // ∂λ'_i/∂λ_c = −J_ci, column c contiguous.
    for (int c = 0; c < kDynamic; ++c)
      for (int i = 0; i < kDynamic; ++i) matrix[c * kDynamic + i] = -point.jacobian[c * kDynamic + i];
  };

  // Backward, segment by segment from t1 and piece by piece between the crossings (a
  // restart at each); λ continuous at the boundaries. Between two crossings CVODES may
  // step past the earlier one (the stop is its check point's start): the piece's g with
  // its sign is smooth there, and λ, q at the crossing are CVODES' interpolants.
  std::array<double, kDynamic> lambda{};
  std::vector<double> q(m + 1), total(m + 1, 0.0);
  const double grading = options.settings.start_grading;
  for (std::size_t k = segment_count; k-- > 0;) {
    const Segment& segment = segments[k];
    current = &segment;
    point.t = std::numeric_limits<double>::quiet_NaN();
    const std::size_t pieces = segment.crossings.size() + 1;
    sign = segment.signs[pieces - 1];
    BackwardProblem backward(*segment.solver, kDynamic, m + 1, segment.end, lambda.data(), rhs, quadrature_rhs,
                             jacobian, tolerances, options.adaptive.compiled_vector_operations);
    for (std::size_t piece = pieces; piece-- > 0;) {
      const double begin = piece == 0 ? segment.begin : segment.crossings[piece - 1];
      if (piece == 0 && grading > 0.0) {
        const double length = segment.end - segment.begin;
        backward.BackwardTo(begin, lambda.data(), q.data(),
                            [&](double t) { return std::max(grading * (t - begin), 1e-9 * length); });
      } else {
        backward.BackwardTo(begin, lambda.data(), q.data());
      }
      for (std::size_t j = 0; j <= m; ++j) total[j] += q[j];
      if (piece == 0) break;
      sign = segment.signs[piece - 1];
      point.t = std::numeric_limits<double>::quiet_NaN();
      backward.Restart(begin, lambda.data());
    }
    result.backward_steps += backward.steps();
    result.backward_rhs_evaluations += backward.rhs_evaluations() + backward.quadrature_rhs_evaluations();
  }

  // The start's dependence on p: λ(0)ᵀ ∂x0/∂p.
  result.initial_adjoint.assign(lambda.begin(), lambda.end());
  result.initial_state_term.assign(m, 0.0);
  for (std::size_t j = 0; j < m; ++j)
    for (int i = 0; i < kDynamic; ++i)
      result.initial_state_term[j] += lambda[i] * start[dynamic[i]].v[static_cast<int>(j)];
  result.metric = Jet(total[m]);
  for (std::size_t j = 0; j < m; ++j) result.metric.v[static_cast<int>(j)] = total[j] + result.initial_state_term[j];
  return result;
}

}  // namespace clutchopt
