#include "studies/case_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "model/quasi_static.hpp"
#include "optimize/pid_tuning.hpp"
#include "optimize/quasi_static_design.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "studies/io/json.hpp"
#include "studies/io/section_fields.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {
namespace {

using optimize::DesignFigures;
using namespace section_fields;

// The over-travel figures: Problem 1's figures of a design (optimize/quasi_static_design.hpp).
struct OverTravelFigure {
  const char* name;
  double DesignFigures::*member;
};
constexpr OverTravelFigure kOverTravel[] = {
    {"min_fail_safe_margin_N", &DesignFigures::min_fail_safe_margin_N},
    {"peak_motor_current_engaging_A", &DesignFigures::peak_motor_current_engaging_A},
    {"peak_motor_torque_engaging_Nm", &DesignFigures::peak_motor_torque_engaging_Nm},
    {"min_spring_force_N", &DesignFigures::min_spring_force_N},
    {"cycle_energy_J", &DesignFigures::cycle_energy_J},
    {"piston_travel_at_target_m", &DesignFigures::piston_travel_at_target_m},
    {"motor_angle_at_target_rad", &DesignFigures::motor_angle_at_target_rad},
    {"motor_torque_at_target_Nm", &DesignFigures::motor_torque_at_target_Nm},
    {"motor_current_at_target_A", &DesignFigures::motor_current_at_target_A},
    {"aiding_force_at_target_N", &DesignFigures::aiding_force_at_target_N},
    {"torque_saving_at_target_1", &DesignFigures::torque_saving_at_target_1},
};

const std::vector<std::string>& ClosedLoopMetrics() {
  static const std::vector<std::string> names = {
      "t10_s", "t50_s", "t90_s", "settling_2_percent_s", "settling_5_percent_s", "overshoot_1",
      "itae_normal_force_N_s2", "itae_motor_angle_rad_s2", "peak_current_A", "peak_electrical_power_W",
      "peak_mechanical_power_W", "energy_J", "final_normal_force_N", "holding_current_A", "peak_motor_torque_Nm"};
  return names;
}

// A scenario's numbers: keys, units, ranges (defaults: StepScenario's initialisers).
// The sections' own target of the over-travel figures (the default: CaseOutputSpec's).
constexpr auto kCaseOutputFields = [](CaseOutputSpec& spec, auto&& visit) {
  visit(spec.target_normal_force_N, SettingInfo{"target_normal_force_N", "N", 0.0, 1e5, true});
};

constexpr auto kScenarioFields = [](StepScenario& scenario, auto&& visit) {
  visit(scenario.target_normal_force_N, SettingInfo{"target_normal_force_N", "N", 0.0, 1e5, true});
  visit(scenario.duration_s, SettingInfo{"duration_s", "s", 0.0, 100.0, true});
  visit(scenario.step_time_s, SettingInfo{"step_time_s", "s", 0.0, 100.0});
  visit(scenario.sample_interval_s, SettingInfo{"sample_interval_s", "s", 0.0, 100.0, true});
  visit(scenario.rk4_step_s, SettingInfo{"rk4_step_s", "s", 0.0, 1e-2, true});
  visit(scenario.relative_tolerance, SettingInfo{"relative_tolerance", "", 0.0, 1e-2, true});
  visit(scenario.absolute_tolerance, SettingInfo{"absolute_tolerance", "", 0.0, 1e-2, true});
};

StepScenario ReadScenario(const TomlContext& s, const std::vector<StepScenario>& earlier) {
  StepScenario scenario;
  ReadSettings(s, scenario, kScenarioFields, {"name", "integrator"});
  scenario.name = s.RequireString("name");
  if (!IsPlainName(scenario.name))
    throw InputError(s.Where(s.table.get("name")) + s.Field("name") + ": '" + scenario.name +
                     "' is not a plain name; allowed: 1-40 characters a-z, 0-9, _");
  for (const auto& other : earlier)
    if (other.name == scenario.name)
      throw InputError(s.Where(s.table.get("name")) + s.Field("name") + ": '" + scenario.name + "' is used twice");
  if (!(scenario.step_time_s < scenario.duration_s))
    throw InputError(s.Where(s.table.get("step_time_s")) + s.Field("step_time_s") + ": " + FormatNumber(scenario.step_time_s) +
                     " s must be less than duration_s = " + FormatNumber(scenario.duration_s) + " s");
  if (scenario.sample_interval_s > scenario.duration_s)
    throw InputError(s.Where(s.table.get("sample_interval_s")) + s.Field("sample_interval_s") + ": " +
                     FormatNumber(scenario.sample_interval_s) + " s is out of range; allowed (0, duration_s = " +
                     FormatNumber(scenario.duration_s) + "] s");
  if (scenario.duration_s / scenario.sample_interval_s > 1e6)
    throw InputError(s.Where(s.table.get("sample_interval_s")) + s.Field("sample_interval_s") +
                     ": more than 1e6 samples; allowed duration_s / sample_interval_s <= 1e6");
  scenario.integrator = s.String("integrator").value_or(scenario.integrator);
  if (scenario.integrator != "cvode" && scenario.integrator != "rk4")
    throw InputError(s.Where(s.table.get("integrator")) + s.Field("integrator") + ": '" + scenario.integrator +
                     "' is unknown; expected cvode or rk4");
  return scenario;
}

CaseOutput ParseOutput(const TomlContext& c, const toml::node& node, const std::string& field, const std::vector<StepScenario>& scenarios) {
  const auto* text = node.as_string();
  if (!text) throw InputError(c.Where(&node) + field + ": expected a string (an output name)");
  CaseOutput output;
  output.name = text->get();
  const auto dot = output.name.find('.');
  if (dot != std::string::npos) {
    const std::string scenario = output.name.substr(0, dot);
    output.quantity = output.name.substr(dot + 1);
    output.kind = CaseOutputKind::closed_loop;
    std::vector<std::string> names;
    for (const auto& s : scenarios) names.push_back(s.name);
    const auto found = std::find(names.begin(), names.end(), scenario);
    if (found == names.end())
      throw InputError(c.Where(&node) + field + ": '" + output.name + "' names scenario '" + scenario +
                       "', which is not declared; scenarios: " + (names.empty() ? "(none; declare scenarios = [{ name = ... }])" : Join(names)));
    if (!Contains(ClosedLoopMetrics(), output.quantity))
      throw InputError(c.Where(&node) + field + ": unknown closed-loop metric '" + output.quantity + "'; expected one of: " +
                       Join(ClosedLoopMetrics()));
    output.scenario = static_cast<std::size_t>(found - names.begin());
    return output;
  }
  output.quantity = output.name;
  if (Contains(QuasiStaticOutputNames(), output.name)) {
    output.kind = CaseOutputKind::quasi_static;
  } else if (Contains(OverTravelFigureNames(), output.name)) {
    output.kind = CaseOutputKind::over_travel;
  } else {
    throw InputError(c.Where(&node) + field + ": unknown output '" + output.name +
                     "'; expected a quasi-static output (" + Join(QuasiStaticOutputNames()) + "), an over-travel figure (" +
                     Join(OverTravelFigureNames()) + ") or SCENARIO.METRIC with METRIC one of " + Join(ClosedLoopMetrics()));
  }
  return output;
}

}  // namespace

std::vector<std::string> ClosedLoopMetricNames() { return ClosedLoopMetrics(); }

std::vector<std::string> OverTravelFigureNames() {
  std::vector<std::string> names;
  for (const auto& f : kOverTravel) names.push_back(f.name);
  return names;
}

const CaseOutput* CaseOutputSpec::Find(const std::string& name) const {
  for (const auto& o : outputs)
    if (o.name == name) return &o;
  return nullptr;
}

std::string CaseOutputSpec::NameList() const {
  std::vector<std::string> names;
  for (const auto& o : outputs) names.push_back(o.name);
  return Join(names);
}

void ReadCaseOutputs(const TomlContext& c, CaseOutputSpec& spec) {
  if (const toml::table* at = c.Table("at")) {
    const TomlContext at_context{*at, c.file, c.Field("at")};
    if (at->size() != 1)
      throw InputError(c.Where(at) + c.Field("at") + ": expected exactly one operating variable, e.g. { motor_angle_rad = 36 }");
    spec.at_variable = std::string(at->begin()->first.str());
    try {
      ParseOperatingVariable(spec.at_variable);
    } catch (const std::invalid_argument& error) {
      throw InputError(c.Where(at) + at_context.Field(spec.at_variable) + ": " + error.what());
    }
    spec.at_value = at_context.RequireNumber(spec.at_variable);
    if (const std::string error = OperatingValueError(ParseOperatingVariable(spec.at_variable), spec.at_value); !error.empty())
      throw InputError(c.Where(at) + at_context.Field(spec.at_variable) + ": " + error);
  }
  ReadSettingValues(c, spec, kCaseOutputFields);

  if (const toml::array* scenarios = ArrayOf(c, "scenarios"))
    for (std::size_t k = 0; k < scenarios->size(); ++k)
      spec.scenarios.push_back(ReadScenario(ElementTable(c, "scenarios", *scenarios, k), spec.scenarios));

  const toml::array* outputs = ArrayOf(c, "outputs");
  if (!outputs || outputs->empty() || outputs->size() > 64)
    throw InputError(c.Where(outputs) + c.Field("outputs") + ": expected 1 to 64 output names");
  for (std::size_t k = 0; k < outputs->size(); ++k) {
    const std::string field = c.Field("outputs") + "[" + std::to_string(k + 1) + "]";
    CaseOutput output = ParseOutput(c, (*outputs)[k], field, spec.scenarios);
    if (spec.Find(output.name)) throw InputError(c.Where(&(*outputs)[k]) + field + ": '" + output.name + "' is listed twice");
    spec.outputs.push_back(output);
  }
  if (const toml::array* scenarios = ArrayOf(c, "scenarios"))
    for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
      bool used = false;
      for (const auto& o : spec.outputs) used = used || (o.kind == CaseOutputKind::closed_loop && o.scenario == s);
      if (!used)
        throw InputError(c.Where(&(*scenarios)[s]) + c.Field("scenarios") + "[" + std::to_string(s + 1) + "]: scenario '" +
                         spec.scenarios[s].name + "' is used by no output; add e.g. \"" + spec.scenarios[s].name + ".t90_s\" to outputs");
    }
}

void CheckCaseOutputsAt(const TomlContext& c, const CaseOutputSpec& spec, const ActuatorParams<double>& params) {
  bool quasi_static = false, over_travel = false;
  for (const auto& o : spec.outputs) {
    quasi_static = quasi_static || o.kind == CaseOutputKind::quasi_static;
    over_travel = over_travel || o.kind == CaseOutputKind::over_travel;
  }
  try {
    if (quasi_static) EvaluateQuasiStaticAt(params, ParseOperatingVariable(spec.at_variable), spec.at_value);
  } catch (const std::exception& error) {
    throw InputError(c.Where(c.table.get("at")) + c.Field("at") + ": the operating point cannot be evaluated at the study's parameters: " + error.what());
  }
  try {
    if (over_travel) optimize::EvaluateDesignFigures(params, spec.target_normal_force_N);
  } catch (const std::exception& error) {
    throw InputError(c.Where(c.table.get("target_normal_force_N")) + c.Field("target_normal_force_N") +
                     ": the over-travel figures cannot be evaluated at the study's parameters: " + error.what());
  }
}

const char* CaseOutputKindName(CaseOutputKind kind) {
  switch (kind) {
    case CaseOutputKind::quasi_static: return "quasi-static";
    case CaseOutputKind::over_travel: return "over-travel";
    case CaseOutputKind::closed_loop: return "closed-loop";
  }
  return "quasi-static";
}

void AddCaseOutputsJson(const CaseOutputSpec& spec, Json& j) {
  Json outputs = Json::array();
  for (const auto& o : spec.outputs) {
    Json entry = {{"name", o.name}, {"kind", CaseOutputKindName(o.kind)}};
    if (o.kind == CaseOutputKind::closed_loop) entry["scenario"] = spec.scenarios[o.scenario].name;
    outputs.push_back(entry);
  }
  Json scenarios = Json::array();
  for (const auto& s : spec.scenarios)
    scenarios.push_back({{"name", s.name},
                         {"kind", "normal-force step from rest, clutch open"},
                         {"target_normal_force_N", s.target_normal_force_N},
                         {"step_time_s", s.step_time_s},
                         {"duration_s", s.duration_s},
                         {"sample_interval_s", s.sample_interval_s},
                         {"integrator", s.integrator},
                         {"rk4_step_s", s.rk4_step_s},
                         {"relative_tolerance", s.relative_tolerance},
                         {"absolute_tolerance", s.absolute_tolerance}});
  j["outputs"] = outputs;
  j["operating_point"] = {{spec.at_variable, spec.at_value}};
  j["over_travel_target_normal_force_N"] = spec.target_normal_force_N;
  j["scenarios"] = scenarios;
}

CaseOutputEvaluator::CaseOutputEvaluator(CaseOutputSpec spec) : spec_(std::move(spec)) {
  const auto qs = QuasiStaticOutputNames();
  for (const auto& o : spec_.outputs) {
    if (o.kind == CaseOutputKind::quasi_static) {
      need_quasi_static_ = true;
      quasi_static_index_.push_back(static_cast<std::size_t>(std::find(qs.begin(), qs.end(), o.quantity) - qs.begin()));
    } else {
      quasi_static_index_.push_back(0);
    }
    need_over_travel_ = need_over_travel_ || o.kind == CaseOutputKind::over_travel;
  }
}

std::vector<double> CaseOutputEvaluator::Evaluate(const ActuatorParams<double>& p, const ControllerParams<double>& controller) const {
  try {
    Validate(p);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument(std::string("invalid parameters: ") + error.what());
  }
  std::vector<double> outputs(spec_.outputs.size(), std::nan(""));
  if (need_quasi_static_) {
    auto q = EvaluateQuasiStaticAt(p, ParseOperatingVariable(spec_.at_variable), spec_.at_value);
    std::vector<double> values;
    VisitOutputs(q, [&](const char*, double& v) { values.push_back(v); });
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k)
      if (spec_.outputs[k].kind == CaseOutputKind::quasi_static) outputs[k] = values[quasi_static_index_[k]];
  }
  if (need_over_travel_) {
    const DesignFigures figures = optimize::EvaluateDesignFigures(p, spec_.target_normal_force_N);
    for (std::size_t k = 0; k < spec_.outputs.size(); ++k)
      for (const auto& figure : kOverTravel)
        if (spec_.outputs[k].kind == CaseOutputKind::over_travel && spec_.outputs[k].quantity == figure.name)
          outputs[k] = figures.*figure.member;
  }
  for (std::size_t s = 0; s < spec_.scenarios.size(); ++s) {
    bool needed = false;
    for (const auto& o : spec_.outputs) needed = needed || (o.kind == CaseOutputKind::closed_loop && o.scenario == s);
    if (needed) ClosedLoop(p, controller, s, outputs);
  }
  for (std::size_t k = 0; k < outputs.size(); ++k)
    if (!std::isfinite(outputs[k]))
      throw std::domain_error("output " + spec_.outputs[k].name + " is not finite (" + FormatNumber(outputs[k]) + ")");
  return outputs;
}

// Simulates scenario s at p and fills its metrics into `outputs`.
void CaseOutputEvaluator::ClosedLoop(const ActuatorParams<double>& p, const ControllerParams<double>& controller, std::size_t s,
                                     std::vector<double>& outputs) const {
  const StepScenario& scenario = spec_.scenarios[s];
  ForceAidedSystem<double> system;
  system.actuator = p;
  system.controller = controller;
  ValidateDynamics(system.actuator, system.dynamics);  // a case in Painleve's paradox fails, naming it
  const Scenario run = optimize::NormalForceStepScenario(scenario.step_time_s, scenario.duration_s, scenario.sample_interval_s,
                                                         scenario.target_normal_force_N);
  Trajectory<double> trajectory;
  if (scenario.integrator == "rk4") {
    trajectory = SimulateFixedStep(system, run, scenario.rk4_step_s);
  } else {
    AdaptiveOptions options;
    options.relative_tolerance = scenario.relative_tolerance;
    options.absolute_tolerance = scenario.absolute_tolerance;
    trajectory = SimulateAdaptive(system, run, options);
  }
  const double t0 = scenario.step_time_s, t1 = scenario.duration_s;
  const ManoeuvreMetrics m = EvaluateManoeuvre(trajectory, t0, t1, scenario.target_normal_force_N, p.diaphragm.kiss_point);
  for (std::size_t k = 0; k < spec_.outputs.size(); ++k) {
    const CaseOutput& o = spec_.outputs[k];
    if (o.kind != CaseOutputKind::closed_loop || o.scenario != s) continue;
    auto time = [&](const std::optional<double>& t, const char* percent) {
      if (!t)
        throw std::domain_error("scenario " + scenario.name + ": Fn did not reach " + percent + " % of " +
                                FormatNumber(scenario.target_normal_force_N) + " N by " + FormatNumber(t1) + " s (" + o.quantity +
                                " undefined)");
      return *t;
    };
    const std::string& q = o.quantity;
    double v = std::nan("");
    if (q == "t10_s") v = time(m.t10_s, "10");
    else if (q == "t50_s") v = time(m.t50_s, "50");
    else if (q == "t90_s") v = time(m.t90_s, "90");
    else if (q == "settling_2_percent_s") v = m.settling_2_percent_s;
    else if (q == "settling_5_percent_s") v = m.settling_5_percent_s;
    else if (q == "overshoot_1") v = m.overshoot_1;
    else if (q == "itae_normal_force_N_s2") v = m.itae_normal_force_N_s2;
    else if (q == "itae_motor_angle_rad_s2") v = m.itae_motor_angle_rad_s2;
    else if (q == "peak_current_A") v = m.peak_current_A;
    else if (q == "peak_electrical_power_W") v = m.peak_electrical_power_W;
    else if (q == "peak_mechanical_power_W")
      v = PeakOf<double>(trajectory, t0, t1, [](const SampleOutputs<double>& x) { return x.motor_torque * x.motor_speed; });
    else if (q == "energy_J") v = m.energy_J;
    else if (q == "final_normal_force_N") v = m.final_normal_force_N;
    else if (q == "holding_current_A") v = m.holding_current_A;
    else if (q == "peak_motor_torque_Nm") v = m.peak_motor_torque_Nm;
    outputs[k] = v;
  }
}

}  // namespace clutchopt
