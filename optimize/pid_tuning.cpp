#include "optimize/pid_tuning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "optimize/jet_evaluation.hpp"
#include "simulate/metrics.hpp"

namespace clutchopt::optimize {
namespace {

Scenario StepScenario(const PidTuningSpec& spec, double target) {
  return NormalForceStepScenario(spec.step_time, spec.duration, spec.sample_interval, target);
}

std::string Label(const PidScenario& s) { return ScenarioLabel(s); }

}  // namespace

Scenario NormalForceStepScenario(double step_time, double duration, double sample_interval, double target) {
  Scenario s;
  s.name = "step";
  s.duration_s = duration;
  s.sample_interval_s = sample_interval;
  s.setpoint_kind = SetpointKind::normal_force;
  s.initial_setpoint = 0.0;
  s.setpoints = {{step_time, target}};
  return s;
}

Scenario DisturbanceScenario(const ForceAidedSystem<double>& system, const PidScenario& scenario, double duration,
                             double sample_interval) {
  Scenario s;
  s.name = "disturbance";
  s.duration_s = duration;
  s.sample_interval_s = sample_interval;
  s.setpoint_kind = SetpointKind::piston_travel;
  s.initial_setpoint = scenario.hold_piston_travel;
  s.initial_motor_angle_rad = system.MotorAngleCommand(SetpointKind::piston_travel, scenario.hold_piston_travel);
  s.disturbances = {{scenario.disturbance_time, scenario.disturbance_force}};
  return s;
}

std::string ScenarioLabel(const PidScenario& s) {
  char buffer[96];
  if (s.disturbance)
    std::snprintf(buffer, sizeof buffer, "%s %g N push at %g mm", s.diaphragm.c_str(), s.disturbance_force,
                  s.hold_piston_travel * 1e3);
  else
    std::snprintf(buffer, sizeof buffer, "%s %g N", s.diaphragm.c_str(), s.target_normal_force);
  return buffer;
}

template <class T>
T PistonTravelSignal(const SampleOutputs<T>& o) {
  return o.piston_travel;
}

/// Steps start at rest with the clutch open; a disturbance scenario starts in equilibrium
/// at its hold point, so that the push is the only excitation.
template <class T>
Trajectory<T> SimulateScenario(const ForceAidedSystem<T>& system, const Scenario& scenario, const PidScenario& s,
                               const ClosedLoopIntegration& integration, std::size_t directions,
                               const std::vector<double>& scales) {
  if (!s.disturbance) return SimulateClosedLoop(system, scenario, integration, directions, scales);
  const auto start = system.EquilibriumState(T(scenario.initial_motor_angle_rad), T(scenario.initial_disturbance_N));
  return SimulateClosedLoop(system, scenario, integration, directions, scales, &start);
}

PidTuningProblem::PidTuningProblem(const ForceAidedSystem<double>& base, PidTuningSpec spec)
    : base_(base), spec_(std::move(spec)) {
  if (spec_.variables.empty() || spec_.variables.size() > static_cast<std::size_t>(Jet::DIMENSION))
    throw std::invalid_argument("variables: between 1 and 8 controller gains");
  if (spec_.scenarios.empty()) throw std::invalid_argument("scenarios: at least one");
  CheckStepResponseSettings(spec_);
  for (const auto& v : spec_.variables) {
    const auto ref = FindSystemParameter(v.parameter);
    if (!ref) throw std::invalid_argument("variable '" + v.parameter + "': unknown controller parameter");
    if (!ref->in_controller)
      throw std::invalid_argument("variable '" + v.parameter + "': an actuator parameter; PID tuning takes controller gains");
    const FieldInfo info = ref->info;
    if (!(v.lower < v.upper) || v.lower < info.lower || v.upper > info.upper)
      throw std::invalid_argument("variable '" + v.parameter + "': bounds must satisfy lower < upper inside " + RangeText(info));
    references_.push_back(*ref);
    auto copy = base_;
    VariableInfo variable{v.parameter, info.unit, v.lower, v.upper,
                          v.scale > 0.0 ? v.scale : std::max(std::abs(v.lower), std::abs(v.upper)),
                          std::clamp(v.has_initial ? v.initial : SystemParameter(copy, *ref), v.lower, v.upper)};
    variables_.push_back(variable);
  }
  for (const auto& s : spec_.scenarios) {
    if (s.diaphragm != "upward" && s.diaphragm != "downward")
      throw std::invalid_argument("scenario diaphragm '" + s.diaphragm + "': expected upward or downward");
    if (s.disturbance) {
      if (!(s.hold_piston_travel > 0.0)) throw std::invalid_argument("scenario hold_piston_travel_mm: must be > 0");
      if (!(s.disturbance_time > 0.0 && s.disturbance_time < spec_.duration))
        throw std::invalid_argument("scenario disturbance_time_s: must lie in (0, duration_s)");
      if (!std::isfinite(s.disturbance_force)) throw std::invalid_argument("scenario disturbance_force_N: must be finite");
      CheckHoldable(s);
      continue;  // no step constraints: the objective measures the push
    }
    if (!(s.target_normal_force > 0.0)) throw std::invalid_argument("scenario target_normal_force_N: must be > 0");
    const Scenario scenario = StepScenario(spec_, s.target_normal_force);
    const TimeGrid grid = MakeTimeGrid(scenario);
    std::size_t samples = 0;
    for (std::size_t g = 0; g < grid.times.size(); ++g)
      if (grid.is_sample[g]) ++samples;
    for (std::size_t k = 0; k < samples; ++k) {
      const double t = double(k) * spec_.sample_interval;
      if (t < spec_.step_time - 1e-12) continue;
      char where[48];
      std::snprintf(where, sizeof where, "@t=%.3fs", t);
      constraints_.push_back({"overshoot " + Label(s) + where, "overshoot", "N", ConstraintSense::at_most,
                              s.target_normal_force * (1.0 + spec_.overshoot_max),
                              s.target_normal_force * std::max(spec_.overshoot_max, 1e-3)});
      if (t >= spec_.step_time + spec_.settle_by - 1e-12)
        constraints_.push_back({"settled from below " + Label(s) + where, "settling", "N", ConstraintSense::at_least,
                                s.target_normal_force * (1.0 - spec_.settle_band), s.target_normal_force * spec_.settle_band});
    }
  }
  objective_ = {"sum over scenarios of ITAE(Fn) / target", "s^2", ObjectiveSense::minimize, 1.0};
  std::vector<double> x0 = StartDesign();
  std::vector<double> g(constraints_.size());
  double f = 0.0;
  if (!Compute<double>(x0, f, g)) throw std::invalid_argument("the closed loop cannot be simulated at the start gains");
  objective_.scale = f > 0.0 ? f : 1.0;
}

std::vector<double> PidTuningProblem::StartDesign() const {
  std::vector<double> x;
  for (const auto& v : variables_) x.push_back(v.initial);
  return x;
}

template <class T>
bool PidTuningProblem::Compute(std::span<const T> x, T& objective, std::span<T> constraints) const {
  ForceAidedSystem<T> system = CastSystem<T>(base_);
  for (std::size_t j = 0; j < references_.size(); ++j) SystemParameter(system, references_[j]) = x[j];
  objective = T(0.0);
  std::size_t c = 0;
  for (std::size_t index = 0; index < spec_.scenarios.size(); ++index) {
    const PidScenario& s = spec_.scenarios[index];
    system.actuator.diaphragm = CastParams<T>([&] {
      ActuatorParams<double> p = base_.actuator;
      p.diaphragm = NamedDiaphragm<double>(s.diaphragm, spec_.user_diaphragm);
      return p;
    }()).diaphragm;
    const Trajectory<T> trajectory =
        SimulateScenario(system, ScenarioOf(index), s, Integration(), references_.size(), ParameterScales());
    if (s.disturbance) {
      const T hold(s.hold_piston_travel);
      objective += Itae<T>(trajectory, s.disturbance_time, spec_.duration, PistonTravelSignal<T>, hold) / hold;
      continue;
    }
    const T target(s.target_normal_force);
    objective += Itae<T>(trajectory, spec_.step_time, spec_.duration, NormalForceSignal<T>, target) / target;
    for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
      const double t = trajectory.time[k];
      if (t < spec_.step_time - 1e-12) continue;
      if (c >= constraints.size()) return false;
      constraints[c++] = trajectory.outputs[k].normal_force;
      if (t >= spec_.step_time + spec_.settle_by - 1e-12) {
        if (c >= constraints.size()) return false;
        constraints[c++] = trajectory.outputs[k].normal_force;
      }
    }
  }
  using std::isfinite;
  return c == constraints.size() && isfinite(ValueOf(objective));
}

template bool PidTuningProblem::Compute<double>(std::span<const double>, double&, std::span<double>) const;
template bool PidTuningProblem::Compute<PidTuningProblem::Jet>(std::span<const PidTuningProblem::Jet>, PidTuningProblem::Jet&,
                                                               std::span<PidTuningProblem::Jet>) const;

ClosedLoopIntegration PidTuningProblem::Integration() const {
  // Jets: the gradients read Fn and lp only (ITAE, epigraph rows), so no energies and no force balance at the samples.
  return IntegrationOf(spec_, SensitivityOutputs{false, false});
}

std::vector<double> PidTuningProblem::ParameterScales() const {
  std::vector<double> scales;
  for (const auto& v : variables_) scales.push_back(v.scale);
  return scales;
}

void PidTuningProblem::CheckHoldable(const PidScenario& s) const {
  // The start must be an equilibrium (EquilibriumState holds only inside the saturations).
  ForceAidedSystem<double> system = base_;
  system.actuator.diaphragm = NamedDiaphragm<double>(s.diaphragm, spec_.user_diaphragm);
  const double angle = system.MotorAngleCommand(SetpointKind::piston_travel, s.hold_piston_travel);
  const auto x = system.EquilibriumState(angle, 0.0);
  std::array<double, ForceAidedSystem<double>::kStateSize> rate{};
  system.Derivative(x, angle, 0.0, rate);
  const ClosedLoopState<double> r = UnpackState(rate);
  const double current = UnpackState(x).plant.current;
  if (!(std::abs(r.plant.current) <= 1e-6 * std::max(1.0, std::abs(current)) / system.actuator.motor.coil_inductance &&
        std::abs(r.plant.motor_speed) <= 1e-6 && std::abs(r.controller.position_error_integral) <= 1e-9 &&
        std::abs(r.controller.current_error_integral) <= 1e-9))
    throw std::invalid_argument("scenario hold_piston_travel_mm: the loop cannot hold " + std::to_string(s.hold_piston_travel * 1e3) +
                                " mm at rest within the current and voltage limits (holding current " + std::to_string(current) + " A)");
}

Scenario PidTuningProblem::ScenarioOf(std::size_t index) const {
  const PidScenario& s = spec_.scenarios.at(index);
  if (!s.disturbance) return StepScenario(spec_, s.target_normal_force);
  ForceAidedSystem<double> system = base_;
  system.actuator.diaphragm = NamedDiaphragm<double>(s.diaphragm, spec_.user_diaphragm);
  return DisturbanceScenario(system, s, spec_.duration, spec_.sample_interval);
}

std::vector<PidTuningProblem::ScenarioFigures> PidTuningProblem::Figures(std::span<const double> x) const {
  std::vector<ScenarioFigures> figures;
  for (std::size_t index = 0; index < spec_.scenarios.size(); ++index) {
    const PidScenario& s = spec_.scenarios[index];
    const auto trajectory = Simulate(x, index);
    ScenarioFigures f;
    f.name = Label(s);
    if (s.disturbance) {
      const double hold = s.hold_piston_travel;
      f.itae_normalised_s2 = Itae<double>(trajectory, s.disturbance_time, spec_.duration, PistonTravelSignal<double>, hold) / hold;
      f.max_deviation_m = PeakOf<double>(trajectory, s.disturbance_time, spec_.duration,
                                         [hold](const SampleOutputs<double>& o) { return std::abs(o.piston_travel - hold); });
      f.overshoot_1 = f.t90_s = f.settling_s = std::nan("");
      figures.push_back(f);
      continue;
    }
    const double r = s.target_normal_force;
    f.itae_normalised_s2 = Itae<double>(trajectory, spec_.step_time, spec_.duration, NormalForceSignal<double>, r) / r;
    f.overshoot_1 = Overshoot<double>(trajectory, spec_.step_time, spec_.duration, NormalForceSignal<double>, r);
    const auto t90 = FractionTime<double>(trajectory, spec_.step_time, spec_.duration, NormalForceSignal<double>, r, 0.9);
    f.t90_s = t90 ? *t90 : std::nan("");
    f.settling_s = SettlingTime<double>(trajectory, spec_.step_time, spec_.duration, NormalForceSignal<double>, r, spec_.settle_band);
    f.max_deviation_m = std::nan("");
    figures.push_back(f);
  }
  return figures;
}

Trajectory<double> PidTuningProblem::Simulate(std::span<const double> x, std::size_t index) const {
  ForceAidedSystem<double> system = base_;
  for (std::size_t j = 0; j < references_.size(); ++j) SystemParameter(system, references_[j]) = x[j];
  system.actuator.diaphragm = NamedDiaphragm<double>(spec_.scenarios.at(index).diaphragm, spec_.user_diaphragm);
  return SimulateScenario(system, ScenarioOf(index), spec_.scenarios.at(index), Integration(), 0, {});
}

bool PidTuningProblem::Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                                std::span<double> objective_gradient, std::span<double> jacobian) const {
  const auto function = [this](auto xs, auto& f, auto gs) { return Compute(xs, f, gs); };
  return SimulatingJetEvaluate<decltype(function), Jet>(function, x, objective, constraints, objective_gradient, jacobian);
}

}  // namespace clutchopt::optimize
