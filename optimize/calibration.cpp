#include "optimize/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "optimize/jet_evaluation.hpp"
#include "simulate/metrics.hpp"

namespace clutchopt::optimize {
namespace {

Scenario StepScenario(const CalibrationSpec& spec) {
  Scenario s;
  s.name = "calibration step";
  s.duration_s = spec.duration;
  s.sample_interval_s = spec.sample_interval;
  s.setpoint_kind = SetpointKind::motor_angle;
  s.setpoints = {{spec.step_time, spec.motor_angle_step}};
  return s;
}

}  // namespace

CalibrationProblem::CalibrationProblem(const ForceAidedSystem<double>& base, CalibrationSpec spec)
    : base_(base), spec_(std::move(spec)) {
  if (spec_.variables.empty() || spec_.variables.size() > static_cast<std::size_t>(Jet::DIMENSION))
    throw std::invalid_argument("variables: between 1 and 8 actuator parameters");
  if (spec_.scenarios.empty()) throw std::invalid_argument("scenarios: at least one");
  if (!(spec_.response_fraction > 0.0 && spec_.response_fraction < 1.0))
    throw std::invalid_argument("response_fraction: must lie in (0, 1)");
  if (!(spec_.relative_tolerance > 0.0 && spec_.relative_tolerance <= 1e-3 && spec_.absolute_tolerance > 0.0))
    throw std::invalid_argument("tolerances: need 0 < relative_tolerance <= 1e-3 and absolute_tolerance > 0");
  for (const auto& v : spec_.variables) {
    const auto ref = FindSystemParameter(v.parameter);
    if (!ref) throw std::invalid_argument("variable '" + v.parameter + "': unknown model parameter");
    if (ref->in_controller)
      throw std::invalid_argument("variable '" + v.parameter + "': a controller gain; calibration takes actuator parameters");
    const FieldInfo info = ref->info;
    if (!(v.lower < v.upper) || v.lower < info.lower || v.upper > info.upper)
      throw std::invalid_argument("variable '" + v.parameter + "': bounds must satisfy lower < upper inside " + RangeText(info));
    references_.push_back(*ref);
    auto copy = base_;
    variables_.push_back({v.parameter, info.unit, v.lower, v.upper,
                          v.scale > 0.0 ? v.scale : std::max(std::abs(v.lower), std::abs(v.upper)),
                          std::clamp(v.has_initial ? v.initial : SystemParameter(copy, *ref), v.lower, v.upper)});
  }
  for (const auto& s : spec_.scenarios) {
    if (s.diaphragm != "upward" && s.diaphragm != "downward")
      throw std::invalid_argument("scenario diaphragm '" + s.diaphragm + "': expected upward or downward");
    if (!(s.response_time > 0.0)) throw std::invalid_argument("scenario response_time_s: must be > 0");
  }
  objective_ = {"sum of squared relative response-time errors", "1", ObjectiveSense::minimize, 1.0};
  std::vector<double> x0 = StartDesign();
  double f = 0.0;
  std::vector<double> none;
  if (!Compute<double>(x0, f, none)) throw std::invalid_argument("the start parameters do not reach the response fraction within duration_s");
  objective_.scale = f > 0.0 ? f : 1.0;
}

std::vector<double> CalibrationProblem::StartDesign() const {
  std::vector<double> x;
  for (const auto& v : variables_) x.push_back(v.initial);
  return x;
}

std::string CalibrationProblem::ScenarioName(std::size_t index) const {
  const auto& s = spec_.scenarios.at(index);
  return s.diaphragm + (s.with_spring ? ", with spring" : ", without spring");
}

template <class T>
ForceAidedSystem<T> CalibrationProblem::SystemFor(std::span<const T> x, std::size_t scenario) const {
  ForceAidedSystem<double> plain = base_;
  const auto& s = spec_.scenarios[scenario];
  plain.actuator.diaphragm = NamedDiaphragm<double>(s.diaphragm, spec_.user_diaphragm);
  if (!s.with_spring) plain.actuator.spring.preload = 0.0, plain.actuator.spring.stiffness = 0.0;
  ForceAidedSystem<T> system = CastSystem<T>(plain);
  for (std::size_t j = 0; j < references_.size(); ++j) {
    // The spring of a no-spring scenario stays absent even if it is a design variable.
    const std::string& name = spec_.variables[j].parameter;
    if (!s.with_spring && (name == "spring.preload" || name == "spring.stiffness")) continue;
    SystemParameter(system, references_[j]) = x[j];
  }
  return system;
}

template <class T>
bool CalibrationProblem::Compute(std::span<const T> x, T& objective, std::span<T>) const {
  objective = T(0.0);
  for (std::size_t k = 0; k < spec_.scenarios.size(); ++k) {
    const auto trajectory =
        SimulateClosedLoop(SystemFor(x, k), StepScenario(spec_), Integration(), references_.size(), ParameterScales());
    const auto t = FractionTime<T>(trajectory, spec_.step_time, spec_.duration, MotorAngleSignal<T>,
                                   T(spec_.motor_angle_step), spec_.response_fraction);
    if (!t) return false;
    const T error = (*t - T(spec_.scenarios[k].response_time)) / T(spec_.scenarios[k].response_time);
    objective += error * error;
  }
  return true;
}

template bool CalibrationProblem::Compute<double>(std::span<const double>, double&, std::span<double>) const;
template bool CalibrationProblem::Compute<CalibrationProblem::Jet>(std::span<const CalibrationProblem::Jet>,
                                                                   CalibrationProblem::Jet&,
                                                                   std::span<CalibrationProblem::Jet>) const;

std::vector<double> CalibrationProblem::ResponseTimes(std::span<const double> x) const {
  std::vector<double> times;
  for (std::size_t k = 0; k < spec_.scenarios.size(); ++k) {
    const auto trajectory = SimulateClosedLoop(SystemFor(x, k), StepScenario(spec_), Integration(), 0);
    const auto t = FractionTime<double>(trajectory, spec_.step_time, spec_.duration, MotorAngleSignal<double>,
                                        spec_.motor_angle_step, spec_.response_fraction);
    times.push_back(t ? *t : std::nan(""));
  }
  return times;
}

ClosedLoopIntegration CalibrationProblem::Integration() const {
  // Jets: the gradients read θm only (the response time), so no energies and no force balance at the samples.
  return IntegrationOf(spec_, SensitivityOutputs{false, false});
}

std::vector<double> CalibrationProblem::ParameterScales() const {
  std::vector<double> scales;
  for (const auto& v : variables_) scales.push_back(v.scale);
  return scales;
}

bool CalibrationProblem::Evaluate(std::span<const double> x, double& objective, std::span<double> constraints,
                                  std::span<double> objective_gradient, std::span<double> jacobian) const {
  const auto function = [this](auto xs, auto& f, auto gs) { return Compute(xs, f, gs); };
  return SimulatingJetEvaluate<decltype(function), Jet>(function, x, objective, constraints, objective_gradient, jacobian);
}

}  // namespace clutchopt::optimize
