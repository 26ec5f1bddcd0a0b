#include "optimize/co_design.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "optimize/jet_evaluation.hpp"
#include "simulate/metrics.hpp"

namespace clutchopt::optimize {
namespace {

std::string Percent(double fraction_percent) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%g%%", fraction_percent);
  return buffer;
}

std::string Where(double t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "@t=%.3fs", t);
  return buffer;
}

}  // namespace

CoDesignProblem::CoDesignProblem(const ForceAidedSystem<double>& base, CoDesignSpec spec)
    : base_(base), spec_(std::move(spec)) {
  if (spec_.variables.empty() || spec_.variables.size() > static_cast<std::size_t>(kMaxDesignVariables))
    throw std::invalid_argument("variables: between 1 and " + std::to_string(kMaxDesignVariables) +
                                " actuator parameters or controller gains");
  if (spec_.scenarios.empty()) throw std::invalid_argument("scenarios: at least one");
  if (!(spec_.response_time_max > 0.0)) throw std::invalid_argument("response_time_max: must be > 0 s");
  if (!(spec_.response_fraction > 0.0 && spec_.response_fraction < 1.0))
    throw std::invalid_argument("response_fraction: must lie in (0, 1)");
  CheckStepResponseSettings(spec_);
  const double stride = spec_.response_sample_interval / spec_.sample_interval;
  if (!(stride >= 1.0 - 1e-9) || std::abs(stride - std::round(stride)) > 1e-6 * stride)
    throw std::invalid_argument("response_sample_interval: must be a whole multiple of sample_interval");
  response_stride_ = static_cast<std::size_t>(std::round(stride));
  if (!(spec_.step_time + spec_.response_time_max < spec_.duration))
    throw std::invalid_argument("duration: must exceed step_time + response_time_max so that t90 can be reached");

  // Design variables.
  QuasiStaticDesignSpec mechanism;
  mechanism.constraints = spec_.mechanism_constraints;
  mechanism.travel_points = spec_.travel_points;
  mechanism.objective.measure = ObjectiveMeasure::at_target;  // unused: only the constraints are taken
  for (std::size_t j = 0; j < spec_.variables.size(); ++j) {
    const auto& v = spec_.variables[j];
    const auto ref = FindSystemParameter(v.parameter);
    if (!ref) throw std::invalid_argument("variable '" + v.parameter + "': no actuator or controller parameter has this name");
    if (v.parameter.starts_with("diaphragm."))
      throw std::invalid_argument("variable '" + v.parameter + "': the diaphragm is set by each scenario, not designed");
    for (const auto& other : references_)
      if (other.name == ref->name) throw std::invalid_argument("variable '" + v.parameter + "': declared twice");
    if (!(v.lower < v.upper) || v.lower < ref->info.lower || v.upper > ref->info.upper)
      throw std::invalid_argument("variable '" + v.parameter + "': bounds must satisfy lower < upper inside " + RangeText(ref->info));
    references_.push_back(*ref);
    ForceAidedSystem<double> copy = base_;
    const double base_value = SystemParameter(copy, *ref);
    variables_.push_back({v.parameter, ref->info.unit, v.lower, v.upper,
                          v.scale > 0.0 ? v.scale : std::max(std::abs(v.lower), std::abs(v.upper)),
                          std::clamp(v.has_initial ? v.initial : base_value, v.lower, v.upper)});
    if (!ref->in_controller) {
      mechanism_columns_.push_back(j);
      DesignVariableSpec m = v;
      m.initial = variables_.back().initial;
      m.has_initial = true;
      mechanism.variables.push_back(m);
    }
  }
  VariableInfo peak;
  peak.name = "peak_power_bound";
  peak.unit = "W";
  peak.auxiliary = true;
  variables_.push_back(peak);  // bounds, scale and start from the start design, below

  // Closed-loop constraints, in the order ComputeDynamic writes them.
  const std::string measure = spec_.power == MotorPowerMeasure::electrical ? "V i" : "Km i wm";
  for (const auto& s : spec_.scenarios) {
    if (s.diaphragm != "upward" && s.diaphragm != "downward")
      throw std::invalid_argument("scenario diaphragm '" + s.diaphragm + "': expected upward or downward");
    if (s.disturbance) throw std::invalid_argument("scenarios: co-design takes steps only, not the disturbance kind");
    if (!(s.target_normal_force > 0.0)) throw std::invalid_argument("scenario target_normal_force_N: must be > 0");
    if (std::find(mechanism_diaphragms_.begin(), mechanism_diaphragms_.end(), s.diaphragm) == mechanism_diaphragms_.end())
      mechanism_diaphragms_.push_back(s.diaphragm);
    const std::string label = ScenarioLabel(s);
    const double r = s.target_normal_force;
    const TimeGrid grid = MakeTimeGrid(NormalForceStepScenario(spec_.step_time, spec_.duration, spec_.sample_interval, r));
    std::size_t sample = 0;
    for (std::size_t g = 0; g < grid.times.size(); ++g) {
      if (!grid.is_sample[g]) continue;
      const double t = double(sample) * spec_.sample_interval;
      const SampleRoles roles = RolesOf(sample++, t);
      if (roles.power)
        constraints_.push_back({"peak_power_bound - " + measure + " " + label + Where(t), "peak_power epigraph", "W",
                                ConstraintSense::at_least, 0.0, 1.0});
      if (roles.overshoot)
        constraints_.push_back({"overshoot " + label + Where(t), "overshoot", "N", ConstraintSense::at_most,
                                r * (1.0 + spec_.overshoot_max), std::max(r * spec_.overshoot_max, 1e-3 * r)});
      if (roles.reached)
        constraints_.push_back({"reached " + Percent(spec_.response_fraction * 100.0) + " of " + label + Where(t),
                                "response_time", "N", ConstraintSense::at_least, spec_.response_fraction * r,
                                (1.0 - spec_.response_fraction) * r});
      if (roles.settled)
        constraints_.push_back({"settled from below " + label + Where(t), "settling", "N", ConstraintSense::at_least,
                                r * (1.0 - spec_.settle_band), r * spec_.settle_band});
    }
  }
  dynamic_constraints_ = constraints_.size();

  // Mechanism constraints, once per diaphragm of the scenario set.
  if (!spec_.mechanism_constraints.empty()) {
    if (mechanism.variables.empty())
      throw std::invalid_argument("mechanism constraints: need at least one actuator parameter among the variables "
                                  "(with controller gains only they are constants)");
    for (const auto& diaphragm : mechanism_diaphragms_) {
      ActuatorParams<double> params = base_.actuator;
      params.diaphragm = NamedDiaphragm<double>(diaphragm, spec_.user_diaphragm);
      mechanism.target_normal_force = 0.0;
      for (const auto& s : spec_.scenarios)
        if (s.diaphragm == diaphragm) mechanism.target_normal_force = std::max(mechanism.target_normal_force, s.target_normal_force);
      mechanism_.push_back(std::make_unique<QuasiStaticDesignProblem>(params, mechanism));
      for (auto c : mechanism_.back()->Constraints()) {
        c.name = diaphragm + ": " + c.name;
        constraints_.push_back(c);
      }
    }
  }

  objective_ = {std::string("peak motor power (") + (spec_.power == MotorPowerMeasure::electrical ? "electrical V i" : "mechanical Km i wm") +
                    ") over the scenarios",
                "W", ObjectiveSense::minimize, 1.0};
  std::vector<double> x0 = StartDesign();
  std::vector<double> g(dynamic_constraints_);
  double f = 0.0;
  x0.back() = 0.0;
  if (!ComputeDynamic<double>(x0, f, g))
    throw std::invalid_argument("the closed loop cannot be simulated at the start design");
  double start_peak = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (constraints_[i].group == "peak_power epigraph") start_peak = std::max(start_peak, -g[i]);
  const double scale = start_peak > 0.0 ? start_peak : 1.0;
  variables_.back().scale = scale;
  variables_.back().lower = 0.0;
  variables_.back().upper = 4.0 * scale;
  variables_.back().initial = start_peak;
  for (std::size_t i = 0; i < dynamic_constraints_; ++i)
    if (constraints_[i].group == "peak_power epigraph") constraints_[i].scale = scale;
  objective_.scale = scale;
}

CoDesignProblem::SampleRoles CoDesignProblem::RolesOf(std::size_t k, double t) const {
  SampleRoles roles;
  if (t < spec_.step_time - 1e-12) return roles;
  roles.power = true;
  if (k % response_stride_ != 0) return roles;
  roles.overshoot = true;
  roles.reached = t >= ResponseDeadline() - 1e-12;
  roles.settled = t >= spec_.step_time + spec_.settle_by - 1e-12;
  return roles;
}

double CoDesignProblem::ResponseDeadline() const {
  // The last sample at or before t0 + t90_max (conservative by less than one sample).
  const double deadline = spec_.step_time + spec_.response_time_max;
  const double interval = spec_.sample_interval * double(response_stride_);
  return std::floor(deadline / interval + 1e-9) * interval;
}

std::vector<double> CoDesignProblem::StartDesign() const {
  std::vector<double> x;
  for (const auto& v : variables_) x.push_back(v.initial);
  return x;
}

template <class T>
ForceAidedSystem<T> CoDesignProblem::SystemFor(std::span<const T> x, const std::string& diaphragm) const {
  ForceAidedSystem<double> plain = base_;
  plain.actuator.diaphragm = NamedDiaphragm<double>(diaphragm, spec_.user_diaphragm);
  ForceAidedSystem<T> system = CastSystem<T>(plain);
  for (std::size_t j = 0; j < references_.size(); ++j) SystemParameter(system, references_[j]) = x[j];
  return system;
}

template <class T>
T CoDesignProblem::Power(const SampleOutputs<T>& o) const {
  return spec_.power == MotorPowerMeasure::electrical ? o.electrical_power : T(o.motor_torque * o.motor_speed);
}

template <class T>
bool CoDesignProblem::ComputeDynamic(std::span<const T> x, T& objective, std::span<T> constraints) const {
  const T& peak = x[references_.size()];
  objective = peak;
  std::size_t c = 0;
  for (const auto& s : spec_.scenarios) {
    const ForceAidedSystem<T> system = SystemFor(x, s.diaphragm);
    const Scenario scenario = NormalForceStepScenario(spec_.step_time, spec_.duration, spec_.sample_interval, s.target_normal_force);
    const Trajectory<T> trajectory =
        SimulateClosedLoop(system, scenario, Integration(), references_.size(), ParameterScales());
    for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
      const SampleRoles roles = RolesOf(k, trajectory.time[k]);
      const T& normal_force = trajectory.outputs[k].normal_force;
      if (!std::isfinite(ValueOf(normal_force)) || !std::isfinite(ValueOf(Power(trajectory.outputs[k])))) return false;
      if (c + roles.Count() > constraints.size()) return false;
      if (roles.power) constraints[c++] = peak - Power(trajectory.outputs[k]);
      if (roles.overshoot) constraints[c++] = normal_force;
      if (roles.reached) constraints[c++] = normal_force;
      if (roles.settled) constraints[c++] = normal_force;
    }
  }
  return c == constraints.size();
}

template bool CoDesignProblem::ComputeDynamic<double>(std::span<const double>, double&, std::span<double>) const;
template bool CoDesignProblem::ComputeDynamic<CoDesignProblem::Jet>(std::span<const CoDesignProblem::Jet>, CoDesignProblem::Jet&,
                                                                    std::span<CoDesignProblem::Jet>) const;

std::vector<double> CoDesignProblem::MechanismPart(std::span<const double> x) const {
  std::vector<double> part;
  for (std::size_t j : mechanism_columns_) part.push_back(x[j]);
  return part;
}

bool CoDesignProblem::Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                               std::span<double> objective_gradient, std::span<double> jacobian) const {
  const std::size_t n = x.size();
  const bool derivatives = !objective_gradient.empty() || !jacobian.empty();
  const auto function = [this](auto xs, auto& f, auto gs) { return ComputeDynamic(xs, f, gs); };
  if (!SimulatingJetEvaluate<decltype(function), Jet>(function, x, objective, constraints.first(dynamic_constraints_),
                                                     objective_gradient,
                                                     jacobian.empty() ? jacobian : jacobian.first(dynamic_constraints_ * n)))
    return false;
  if (mechanism_.empty()) return true;
  const std::vector<double> part = MechanismPart(x);
  const std::size_t columns = part.size();
  std::size_t row = dynamic_constraints_;
  for (const auto& problem : mechanism_) {
    const std::size_t m = problem->NumConstraints();
    std::vector<double> values(m), partial(derivatives && !jacobian.empty() ? m * columns : 0);
    double unused = 0.0;
    if (!problem->Evaluate(part, unused, values, {}, partial)) return false;
    for (std::size_t i = 0; i < m; ++i) {
      constraints[row + i] = values[i];
      if (partial.empty()) continue;
      std::fill_n(jacobian.begin() + static_cast<std::ptrdiff_t>((row + i) * n), n, 0.0);
      for (std::size_t jj = 0; jj < columns; ++jj) jacobian[(row + i) * n + mechanism_columns_[jj]] = partial[i * columns + jj];
    }
    row += m;
  }
  return true;
}

void CoDesignProblem::CompleteStart(std::span<double> x) const {
  std::vector<double> g(dynamic_constraints_);
  double f = 0.0;
  x[references_.size()] = 0.0;
  if (!ComputeDynamic<double>(std::span<const double>(x.data(), x.size()), f, g)) return;
  double peak = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i)
    if (constraints_[i].group == "peak_power epigraph") peak = std::max(peak, -g[i]);
  x[references_.size()] = std::clamp(peak, variables_.back().lower, variables_.back().upper);
}

ForceAidedSystem<double> CoDesignProblem::SystemAt(std::span<const double> x) const {
  ForceAidedSystem<double> system = base_;
  for (std::size_t j = 0; j < references_.size(); ++j) SystemParameter(system, references_[j]) = x[j];
  return system;
}

Trajectory<double> CoDesignProblem::Simulate(std::span<const double> x, std::size_t index) const {
  const PidScenario& s = spec_.scenarios.at(index);
  return SimulateClosedLoop(SystemFor(x, s.diaphragm),
                            NormalForceStepScenario(spec_.step_time, spec_.duration, spec_.sample_interval, s.target_normal_force),
                            Integration(), 0);
}

ClosedLoopIntegration CoDesignProblem::Integration() const {
  // Jets: the gradients read Fn and the motor power (a force output), never the energies.
  return IntegrationOf(spec_, SensitivityOutputs{false, true});
}

std::vector<double> CoDesignProblem::ParameterScales() const {
  std::vector<double> scales;
  for (std::size_t j = 0; j < references_.size(); ++j) scales.push_back(variables_[j].scale);
  return scales;
}

std::vector<CoDesignProblem::ScenarioFigures> CoDesignProblem::Figures(std::span<const double> x) const {
  std::vector<ScenarioFigures> figures;
  for (std::size_t k = 0; k < spec_.scenarios.size(); ++k) {
    const auto trajectory = Simulate(x, k);
    const double r = spec_.scenarios[k].target_normal_force, t0 = spec_.step_time, t1 = spec_.duration;
    ScenarioFigures f;
    f.name = ScenarioLabel(spec_.scenarios[k]);
    const auto t90 = FractionTime<double>(trajectory, t0, t1, NormalForceSignal<double>, r, spec_.response_fraction);
    f.t90_s = t90 ? *t90 : std::nan("");
    f.peak_power_W = PeakOf<double>(trajectory, t0, t1, [this](const SampleOutputs<double>& o) { return Power(o); });
    f.peak_electrical_power_W = PeakElectricalPower(trajectory, t0, t1);
    f.peak_current_A = PeakCurrent(trajectory, t0, t1);
    f.overshoot_1 = Overshoot<double>(trajectory, t0, t1, NormalForceSignal<double>, r);
    f.settling_s = SettlingTime<double>(trajectory, t0, t1, NormalForceSignal<double>, r, spec_.settle_band);
    f.energy_J = EnergyInWindow(trajectory, 0.0, t1);
    figures.push_back(f);
  }
  return figures;
}

DesignFigures CoDesignProblem::MechanismFigures(std::span<const double> x, const std::string& diaphragm) const {
  ActuatorParams<double> params = SystemAt(x).actuator;
  params.diaphragm = NamedDiaphragm<double>(diaphragm, spec_.user_diaphragm);
  double target = 0.0;
  for (const auto& s : spec_.scenarios)
    if (s.diaphragm == diaphragm) target = std::max(target, s.target_normal_force);
  return EvaluateDesignFigures(params, target > 0.0 ? target : 3000.0);
}

}  // namespace clutchopt::optimize
