// Response metrics of a sampled trajectory over one manoeuvre window [t0, t1] (t0 = the
// set-point step). Templated on T: with Jets from SimulateFixedStep they carry exact
// derivatives (times are linearly interpolated between samples, so crossing times are
// differentiable; integrals use the trapezoidal rule on the samples).
//   ITAE = ∫_{t0}^{t1} (t − t0) |r − y(t)| dt     (r the target of y)
//   t_f  = first time after t0 when y has covered the fraction f of the way y(t0) → r,
//          reported relative to t0 (t10, t50, t90)
//   settling_b = last time y is outside r ± b |r − y(t0)|, relative to t0 (0 when never)
//   overshoot  = max(0, max (y − r)/(r − y(t0))) [1]
//   kiss-point time = first time lp reaches the kiss point a2, relative to t0
//   peak |i|, peak V i, energy = E_in(t1) − E_in(t0), holding current/torque = i, Km i at t1.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <optional>

#include "model/scalar.hpp"
#include "simulate/scenario.hpp"

namespace clutchopt {

/// Index range [first, last] of samples inside [t0, t1].
template <class T>
std::pair<std::size_t, std::size_t> WindowIndices(const Trajectory<T>& trajectory, double t0, double t1) {
  std::size_t first = 0;
  while (first < trajectory.time.size() && trajectory.time[first] < t0 - 1e-12) ++first;
  std::size_t last = first;
  while (last + 1 < trajectory.time.size() && trajectory.time[last + 1] <= t1 + 1e-12) ++last;
  if (first >= trajectory.time.size()) throw std::invalid_argument("metric window starts after the trajectory ends");
  return {first, last};
}

/// A signal of the samples, e.g. [](const SampleOutputs<T>& o) { return o.normal_force; }.
template <class T>
using SignalOf = std::function<T(const SampleOutputs<T>&)>;

template <class T>
T NormalForceSignal(const SampleOutputs<T>& o) { return o.normal_force; }
template <class T>
T MotorAngleSignal(const SampleOutputs<T>& o) { return o.motor_angle; }

/// ITAE = ∫ (t − t0)|r − y| dt over [t0, t1] [unit of y · s²].
template <class T>
T Itae(const Trajectory<T>& trajectory, double t0, double t1, const SignalOf<T>& signal, const T& target) {
  using std::abs;
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  T sum(0.0);
  for (std::size_t k = first; k < last; ++k) {
    const double ta = trajectory.time[k], tb = trajectory.time[k + 1];
    const T ea = abs(T(target - signal(trajectory.outputs[k]))) * T(ta - t0);
    const T eb = abs(T(target - signal(trajectory.outputs[k + 1]))) * T(tb - t0);
    sum = sum + T(0.5 * (tb - ta)) * (ea + eb);
  }
  return sum;
}

/// ITAE of the motor angle against its command sampled at t1 [rad·s²].
template <class T>
T ItaeMotorAngle(const Trajectory<T>& trajectory, double t0, double t1) {
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  (void)first;
  return Itae<T>(trajectory, t0, t1, MotorAngleSignal<T>, trajectory.outputs[last].motor_angle_command);
}

/// First time after t0 (relative to t0) when y reaches `level` coming from y(t0) [s];
/// nothing when it never does.
template <class T>
std::optional<T> CrossingTime(const Trajectory<T>& trajectory, double t0, double t1, const SignalOf<T>& signal,
                              const T& level) {
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  const double start = ValueOf(signal(trajectory.outputs[first]));
  const bool rising = ValueOf(level) >= start;
  for (std::size_t k = first; k < last; ++k) {
    const T ya = signal(trajectory.outputs[k]), yb = signal(trajectory.outputs[k + 1]);
    const bool crossed = rising ? ValueOf(yb) >= ValueOf(level) : ValueOf(yb) <= ValueOf(level);
    if (crossed) {
      const double ta = trajectory.time[k], tb = trajectory.time[k + 1];
      const T span = yb - ya;
      if (ValueOf(span) == 0.0) return T(tb - t0);
      return T(ta - t0) + (level - ya) / span * T(tb - ta);
    }
  }
  return std::nullopt;
}

/// t_f: time to cover the fraction f of y(t0) → target, relative to t0 [s].
template <class T>
std::optional<T> FractionTime(const Trajectory<T>& trajectory, double t0, double t1, const SignalOf<T>& signal,
                              const T& target, double fraction) {
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  (void)last;
  const T start = signal(trajectory.outputs[first]);
  return CrossingTime(trajectory, t0, t1, signal, T(start + T(fraction) * (target - start)));
}

/// Settling time into the band ±b·|target − y(t0)| around target, relative to t0 [s]:
/// the interpolated time of the last exit from the band (0 when never outside).
template <class T>
T SettlingTime(const Trajectory<T>& trajectory, double t0, double t1, const SignalOf<T>& signal, const T& target,
               double band) {
  using std::abs;
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  const T start = signal(trajectory.outputs[first]);
  const T width = T(band) * abs(T(target - start));
  for (std::size_t k = last + 1; k-- > first;) {
    const T deviation = abs(T(signal(trajectory.outputs[k]) - target));
    if (ValueOf(deviation) > ValueOf(width)) {
      if (k == last) return T(trajectory.time[last] - t0);
      const T next = abs(T(signal(trajectory.outputs[k + 1]) - target));
      const double ta = trajectory.time[k], tb = trajectory.time[k + 1];
      return T(ta - t0) + (deviation - width) / (deviation - next) * T(tb - ta);
    }
  }
  return T(0.0);
}

/// Overshoot past the target as a fraction of the step [1].
template <class T>
T Overshoot(const Trajectory<T>& trajectory, double t0, double t1, const SignalOf<T>& signal, const T& target) {
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  const T start = signal(trajectory.outputs[first]);
  const T step = target - start;
  if (ValueOf(step) == 0.0) return T(0.0);
  T worst(0.0);
  for (std::size_t k = first; k <= last; ++k) {
    const T excess = (signal(trajectory.outputs[k]) - target) / step;
    if (ValueOf(excess) > ValueOf(worst)) worst = excess;
  }
  return worst;
}

/// max over the window of f(sample) (e.g. |i|, V i).
template <class T>
T PeakOf(const Trajectory<T>& trajectory, double t0, double t1, const SignalOf<T>& signal) {
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  T best = signal(trajectory.outputs[first]);
  for (std::size_t k = first + 1; k <= last; ++k) {
    const T v = signal(trajectory.outputs[k]);
    if (ValueOf(v) > ValueOf(best)) best = v;
  }
  return best;
}

template <class T>
T PeakCurrent(const Trajectory<T>& trajectory, double t0, double t1) {
  using std::abs;
  return PeakOf<T>(trajectory, t0, t1, [](const SampleOutputs<T>& o) { return T(abs(o.current)); });
}

template <class T>
T PeakElectricalPower(const Trajectory<T>& trajectory, double t0, double t1) {
  return PeakOf<T>(trajectory, t0, t1, [](const SampleOutputs<T>& o) { return o.electrical_power; });
}

/// Electrical energy drawn over the window [J].
template <class T>
T EnergyInWindow(const Trajectory<T>& trajectory, double t0, double t1) {
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  return trajectory.outputs[last].electrical_energy - trajectory.outputs[first].electrical_energy;
}

/// All metrics of one manoeuvre of Fn, as doubles (for summary.json).
struct ManoeuvreMetrics {
  double start_s = 0.0, end_s = 0.0;
  double initial_normal_force_N = 0.0, target_normal_force_N = 0.0, final_normal_force_N = 0.0;
  std::optional<double> kiss_point_time_s, t10_s, t50_s, t90_s;
  double settling_2_percent_s = 0.0, settling_5_percent_s = 0.0;
  double overshoot_1 = 0.0;
  double itae_normal_force_N_s2 = 0.0, itae_motor_angle_rad_s2 = 0.0;
  double peak_current_A = 0.0, peak_electrical_power_W = 0.0, energy_J = 0.0;
  double holding_current_A = 0.0, holding_motor_torque_Nm = 0.0;
  double peak_motor_torque_Nm = 0.0, mean_abs_motor_torque_Nm = 0.0;
};

/// Computes ManoeuvreMetrics for Fn over [t0, t1] with target Fn `target` [N] and kiss
/// point `kiss_point_m` [m].
inline ManoeuvreMetrics EvaluateManoeuvre(const Trajectory<double>& trajectory, double t0, double t1, double target,
                                          double kiss_point_m) {
  ManoeuvreMetrics m;
  const auto [first, last] = WindowIndices(trajectory, t0, t1);
  const SignalOf<double> fn = NormalForceSignal<double>;
  m.start_s = trajectory.time[first];
  m.end_s = trajectory.time[last];
  m.initial_normal_force_N = trajectory.outputs[first].normal_force;
  m.target_normal_force_N = target;
  m.final_normal_force_N = trajectory.outputs[last].normal_force;
  const double travel0 = trajectory.outputs[first].piston_travel;
  if (travel0 < kiss_point_m)
    m.kiss_point_time_s = CrossingTime<double>(trajectory, t0, t1, [](const SampleOutputs<double>& o) { return o.piston_travel; }, kiss_point_m);
  if (target != m.initial_normal_force_N) {
    m.t10_s = FractionTime(trajectory, t0, t1, fn, target, 0.1);
    m.t50_s = FractionTime(trajectory, t0, t1, fn, target, 0.5);
    m.t90_s = FractionTime(trajectory, t0, t1, fn, target, 0.9);
    m.settling_2_percent_s = SettlingTime(trajectory, t0, t1, fn, target, 0.02);
    m.settling_5_percent_s = SettlingTime(trajectory, t0, t1, fn, target, 0.05);
    m.overshoot_1 = Overshoot(trajectory, t0, t1, fn, target);
  }
  m.itae_normal_force_N_s2 = Itae(trajectory, t0, t1, fn, target);
  m.itae_motor_angle_rad_s2 = ItaeMotorAngle(trajectory, t0, t1);
  m.peak_current_A = PeakCurrent(trajectory, t0, t1);
  m.peak_electrical_power_W = PeakElectricalPower(trajectory, t0, t1);
  m.energy_J = EnergyInWindow(trajectory, t0, t1);
  m.holding_current_A = trajectory.outputs[last].current;
  m.holding_motor_torque_Nm = trajectory.outputs[last].motor_torque;
  m.peak_motor_torque_Nm = PeakOf<double>(trajectory, t0, t1, [](const SampleOutputs<double>& o) { return std::abs(o.motor_torque); });
  double integral = 0.0;
  for (std::size_t k = first; k < last; ++k)
    integral += 0.5 * (trajectory.time[k + 1] - trajectory.time[k]) *
                (std::abs(trajectory.outputs[k].motor_torque) + std::abs(trajectory.outputs[k + 1].motor_torque));
  m.mean_abs_motor_torque_Nm = m.end_s > m.start_s ? integral / (m.end_s - m.start_s) : 0.0;
  return m;
}

}  // namespace clutchopt
