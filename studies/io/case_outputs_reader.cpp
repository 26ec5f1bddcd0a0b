#include "studies/io/case_outputs_reader.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/quasi_static.hpp"
#include "optimize/quasi_static_design.hpp"
#include "studies/io/json.hpp"
#include "studies/io/section_fields.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {
namespace {

using namespace section_fields;

// A scenario's numbers: keys, units, ranges (defaults: StepScenario's initialisers).
// The sections' own keys: VisitCaseOutputKeys (studies/io/case_outputs_reader.hpp).
constexpr auto kCaseOutputFields = [](CaseOutputSpec& spec, auto&& visit) { VisitCaseOutputKeys(spec, visit); };

constexpr auto kScenarioFields = [](StepScenario& scenario, auto&& visit) {
  visit(scenario.target_normal_force_N, SettingInfo{"target_normal_force_N", "N", 0.0, 1e5, true});
  visit(scenario.duration_s, SettingInfo{"duration_s", "s", 0.0, 100.0, true});
  visit(scenario.step_time_s, SettingInfo{"step_time_s", "s", 0.0, 100.0});
  visit(scenario.sample_interval_s, SettingInfo{"sample_interval_s", "s", 0.0, 100.0, true});
  visit(scenario.rk4_step_s, SettingInfo{"rk4_step_s", "s", 0.0, 1e-2, true});
  // CVODE fails below (rtol 1e-16: "too much accuracy requested"); the work estimate
  // (simulate/work_estimate.hpp) is measured down to these floors, as in [[simulation]].
  visit(scenario.relative_tolerance, SettingInfo{"relative_tolerance", "", 1e-14, 1e-2});
  visit(scenario.absolute_tolerance, SettingInfo{"absolute_tolerance", "", 1e-16, 1e-2});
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
    const std::vector<std::string> metrics = ClosedLoopMetricNames();
    if (!Contains(metrics, output.quantity))
      throw InputError(c.Where(&node) + field + ": unknown closed-loop metric '" + output.quantity + "'; expected one of: " +
                       Join(metrics));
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
                     Join(OverTravelFigureNames()) + ") or SCENARIO.METRIC with METRIC one of " + Join(ClosedLoopMetricNames()));
  }
  return output;
}

}  // namespace

void ReadCaseOutputs(const TomlContext& c, CaseOutputSpec& spec) {
  if (const toml::table* at = c.Table("at")) {
    const TomlContext at_context{*at, c.file, c.Field("at")};
    if (at->size() != 1)
      throw InputError(c.Where(at) + c.Field("at") + ": expected exactly one operating variable, e.g. { motor_angle_rad = 36 }");
    // A key of the one table (kOperatingKeys), computed in SI: piston_travel_mm as piston_travel_m.
    const std::string written(at->begin()->first.str());
    const OperatingKey* key = FindOperatingKey(written);
    if (!key)
      throw InputError(c.Where(at) + at_context.Field(written) + ": unknown operating variable '" + written + "'; expected " +
                       OperatingKeyList());
    spec.at_variable = key->si_name;
    spec.at_value = at_context.RequireNumber(written) * key->to_si + 0.0;  // -0 as 0
    if (written != key->si_name) spec.at_written = {written, key->to_si};
    if (const std::string error = OperatingValueError(key->variable, spec.at_value); !error.empty())
      throw InputError(c.Where(at) + at_context.Field(written) + ": " + error);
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

void CheckCaseOutputsAt(const TomlContext& c, const CaseOutputSpec& spec, const ActuatorParams<double>& params,
                        const std::vector<std::string>& varied) {
  bool quasi_static = false, over_travel = false;
  for (const auto& o : spec.outputs) {
    quasi_static = quasi_static || o.kind == CaseOutputKind::quasi_static;
    over_travel = over_travel || o.kind == CaseOutputKind::over_travel;
  }
  const auto varies = [&](std::initializer_list<const char*> groups) {
    for (const auto& name : varied)
      for (const char* group : groups)
        if (name.starts_with(group)) return true;
    return false;
  };
  const bool diaphragm_fixed = !varies({"diaphragm."});
  if (quasi_static) {
    const OperatingVariable variable = ParseOperatingVariable(spec.at_variable);
    const bool force = variable == OperatingVariable::normal_force || variable == OperatingVariable::piston_force;
    // Checked here when its range is the same for every case: a force's reach is the
    // diaphragm's; the lever angle's range |θ| <= 1.5 rad is every design's; the motor angle's
    // l tan θmax / k (14) and the piston travel's l1 tan θmax (17) are their lever's and screw's.
    // Otherwise a case whose design cannot stand there fails alone.
    bool same_for_every_case = !varies({"lever.", "screw."});
    if (force) same_for_every_case = diaphragm_fixed;
    if (variable == OperatingVariable::lever_angle) same_for_every_case = true;
    if (variable == OperatingVariable::motor_angle) same_for_every_case = !varies({"lever.slider_arm", "screw."});
    if (variable == OperatingVariable::piston_travel) same_for_every_case = !varies({"lever.piston_arm"});
    if (same_for_every_case) {
      if (const toml::table* at = c.Table("at"); at && at->size() == 1) {
        // Named and ranged as written (the key's unit, e.g. piston_travel_mm in mm).
        const std::string written(at->begin()->first.str());
        const OperatingKey* key = FindOperatingKey(written);
        const char* unit = key ? key->unit : "m";
        if (const std::string error = OperatingReachError(params, variable, spec.at_value, unit); !error.empty())
          throw InputError(c.Where(at) + c.Field("at") + "." + written + " = " +
                           FormatNumber(at->begin()->second.value<double>().value_or(spec.at_value)) + ": " + error);
      } else if (const std::string error = OperatingReachError(params, variable, spec.at_value); !error.empty()) {
        throw InputError(c.Where(nullptr) + c.Field("at") + "." + spec.at_variable + " = " + FormatNumber(spec.at_value) + ": " + error);
      }
    }
    // An angle or a travel whose piston travel lp lies past the diaphragm's valid travel, for
    // an output that needs the diaphragm's laws there: every case failed on it, exit 3. Known
    // up front when neither the diaphragm nor what turns the point into lp varies (lp = l1 tan θ,
    // tan θ = k θm / l by (14), (17)).
    bool travel_same_for_every_case = diaphragm_fixed && !force;
    if (variable == OperatingVariable::lever_angle) travel_same_for_every_case &= !varies({"lever.piston_arm"});
    if (variable == OperatingVariable::motor_angle) travel_same_for_every_case &= !varies({"lever.", "screw."});
    if (travel_same_for_every_case) {
      const double travel =
          LeverPositionAt(params, ScrewTravelPerRadian(params.screw), variable, spec.at_value).piston_travel;
      const CaseOutput* needs_laws = nullptr;
      for (const auto& o : spec.outputs)
        if (!needs_laws && o.kind == CaseOutputKind::quasi_static && DependsOnDiaphragmLaws(o.quantity))
          needs_laws = &o;
      if (needs_laws && !WithinValidTravel(params.diaphragm, travel)) {
        const toml::table* at = c.Table("at");
        const std::string written = at && at->size() == 1 ? std::string(at->begin()->first.str()) : spec.at_variable;
        const double shown =
            at && at->size() == 1 ? at->begin()->second.value<double>().value_or(spec.at_value) : spec.at_value;
        throw InputError(
            c.Where(at) + c.Field("at") + "." + written + " = " + FormatNumber(shown) + ": the " +
            OutsideValidTravelText(params.diaphragm, travel) + ", and " + needs_laws->name +
            " needs them, in every case; allowed: a point whose piston travel lies within it (or outputs of "
            "the lever and the spring alone)");
      }
    }
  }
  // The over-travel figures' target: the same rule as a scenario's (it used to fail every case).
  if (over_travel && diaphragm_fixed)
    if (const std::string error = OperatingReachError(params, OperatingVariable::normal_force, spec.target_normal_force_N);
        !error.empty())
      throw InputError(c.Where(c.table.get("target_normal_force_N")) + c.Field("target_normal_force_N") + " = " +
                       FormatNumber(spec.target_normal_force_N) + " N: " + error);
  if (diaphragm_fixed)
    for (std::size_t s = 0; s < spec.scenarios.size(); ++s) {
      bool used = false;
      for (const auto& o : spec.outputs) used = used || (o.kind == CaseOutputKind::closed_loop && o.scenario == s);
      const double target = spec.scenarios[s].target_normal_force_N;
      const std::string error = used ? OperatingReachError(params, OperatingVariable::normal_force, target) : "";
      if (error.empty()) continue;
      const toml::array* scenarios = ArrayOf(c, "scenarios");
      const toml::node* node = scenarios && s < scenarios->size() && (*scenarios)[s].as_table()
                                   ? (*scenarios)[s].as_table()->get("target_normal_force_N")
                                   : nullptr;
      throw InputError(c.Where(node) + c.Field("scenarios") + "[" + std::to_string(s + 1) + "].target_normal_force_N = " +
                       FormatNumber(target) + " N: " + error);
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
  j["operating_point"] = {{spec.at_written.Shown(spec.at_variable), spec.at_written.Shown(spec.at_value)}};  // as written
  j["over_travel_target_normal_force_N"] = spec.target_normal_force_N;
  j["scenarios"] = scenarios;
}

}  // namespace clutchopt
