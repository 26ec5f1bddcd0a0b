#include "studies/kinds/simulation_section.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <cmath>
#include <sstream>

#include "model/existing_actuator.hpp"
#include "model/quasi_static.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/existing_system.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "simulate/work_estimate.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/io/invalid_result_error.hpp"
#include "studies/io/key_table.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

const char* ActuatorKindName(ActuatorKind kind) { return kind == ActuatorKind::existing ? "existing" : "force-aided"; }

std::string Text(double v) { return FormatNumber(v); }

// The field list of a model struct (VisitFields: each field's name, unit and range, in the
// struct's header) as a settings field list (studies/io/setting_fields.hpp), so that the
// [[simulation]] tables controller, friction and end_stops are read, range-checked and
// worded as the section's own settings are. A dimensionless field ("1") shows no unit.
template <class Struct>
void ReadModelTable(const TomlContext& parent, const std::string& key, Struct& target) {
  const toml::table* table = parent.Table(key);
  if (!table) return;
  const auto fields = [](Struct& s, auto&& visit) {
    VisitFields(s, [&](double& value, const FieldInfo& info) {
      visit(value, ModelFieldSetting(info));
    });
  };
  ReadSettings(TomlContext{*table, parent.file, parent.Field(key)}, target, fields);
}

// The keys of one event of `steps` and `disturbances`, declared once.
constexpr auto kScheduleEventFields = [](ScheduleEvent& event, auto&& visit) {
  visit(event.time_s, SettingInfo{.key = "time_s", .unit = "s", .presence = Presence::required, .description = "when, within the duration"});
  visit(event.value, SettingInfo{.key = "value", .presence = Presence::required, .description = "the new value, in the set point's SI unit (disturbances: N)"});
};

std::vector<ScheduleEvent> ReadSchedule(const TomlContext& context, const std::string& key) {
  std::vector<ScheduleEvent> events;
  const toml::node* node = context.table.get(key);
  if (!node) return events;
  const toml::array* array = node->as_array();
  if (!array) throw InputError(context.Where(node) + context.Field(key) + ": expected an array of { time_s = ..., value = ... }");
  int index = 0;
  for (const auto& element : *array) {
    ++index;
    const toml::table* table = element.as_table();
    const std::string path = context.Field(key) + "[" + std::to_string(index) + "]";
    if (!table) throw InputError(context.Where(&element) + path + ": expected { time_s = ..., value = ... }");
    ScheduleEvent event{};
    ReadSettings(TomlContext{*table, context.file, path}, event, kScheduleEventFields);
    events.push_back(event);
  }
  return events;
}

// Fn the manoeuvre aims at [N], from the set point.
double TargetNormalForce(const ActuatorParams<double>& p, ActuatorKind kind, SetpointKind setpoint, double value,
                         double final_value) {
  switch (setpoint) {
    case SetpointKind::normal_force: return value > 0.0 ? value : 0.0;
    case SetpointKind::piston_travel: return NormalForce(p.diaphragm, value);
    case SetpointKind::motor_angle:
      if (kind == ActuatorKind::existing) return final_value;
      return NormalForce(p.diaphragm, PistonTravelFromLeverAngle(p.lever, LeverAngleFromMotorAngle(p.lever, ScrewTravelPerRadian(p.screw), value)));
  }
  return final_value;
}

// Why the variant cannot hold the set point `value` (SI) at rest, or "": its steady state
// must lie in the diaphragm's valid travel (WithinValidTravel), where the laws (15), (16)
// hold. A normal force beyond reach (OperatingReachError); a piston travel outside
// [0, valid_travel_max]; a motor angle of the force-aided actuator whose travel, by (14) and
// (17), lies outside it. The existing actuator's motor angle sets an arm ratio, not a
// travel: its trajectory is checked instead (CheckTrajectoryWithinValidTravel).
std::string SetpointSteadyStateError(const ActuatorParams<double>& p, ActuatorKind actuator, SetpointKind kind, double value) {
  const double end = p.diaphragm.valid_travel_max;
  char text[400];
  switch (kind) {
    case SetpointKind::normal_force:
      return value > 0.0 ? OperatingReachError(p, OperatingVariable::normal_force, value) : "";
    case SetpointKind::piston_travel:
      if (WithinValidTravel(p.diaphragm, value)) return "";
      std::snprintf(text, sizeof text, "its steady state lies outside the diaphragm's valid travel, where the laws (15), (16) "
                    "hold; allowed [0, %s] m (diaphragm.valid_travel_max)", FormatAtMost(end).c_str());
      return text;
    case SetpointKind::motor_angle: {
      if (actuator == ActuatorKind::existing) return "";
      const double k = ScrewTravelPerRadian(p.screw);
      const double travel = PistonTravelFromLeverTangent(p.lever, LeverTangentFromMotorAngle(p.lever, k, value));
      if (WithinValidTravel(p.diaphragm, travel)) return "";
      const double largest = MotorAngleFromLeverTangent(p.lever, k, LeverTangentFromPistonTravel(p.lever, end));
      std::snprintf(text, sizeof text, "its steady state, piston travel %.6g mm by (14), (17), lies outside the diaphragm's "
                    "valid travel [0, %.6g] mm, where the laws (15), (16) hold; allowed [0, %s] rad with this lever "
                    "(lever.piston_arm = %g m, lever.slider_arm = %g m) and screw", travel * 1e3, end * 1e3,
                    FormatAtMost(largest).c_str(), p.lever.piston_arm, p.lever.slider_arm);
      return text;
    }
  }
  return "";
}

// A trajectory that runs past the end of the diaphragm's valid travel (an overshoot, a push)
// is not a result: its forces there are extrapolations of the laws, which turn over.
// Samples within kValidTravelSlack of the end count as inside (WithinValidTravel, as
// everywhere): a steady state at exactly the end is reached from below to rounding. Below
// 0, the open position, the response is bounded by the end stop at lower_motor_angle (its
// smooth penalty lets a release to 0 N undershoot by 0.1 um); set points there are refused.
void CheckTrajectoryWithinValidTravel(const Trajectory<double>& trajectory, const ActuatorParams<double>& p,
                                      const std::string& where) {
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    const double travel = trajectory.outputs[k].piston_travel;
    if (WithinValidTravel(p.diaphragm, std::max(travel, 0.0))) continue;
    double extreme = travel;
    for (std::size_t j = k; j < trajectory.time.size(); ++j) extreme = std::max(extreme, trajectory.outputs[j].piston_travel);
    char when[120];
    std::snprintf(when, sizeof when, "at t = %.6g s: ", trajectory.time[k]);
    char farthest[80];
    std::snprintf(farthest, sizeof farthest, " (the farthest sample: %.6g mm)", extreme * 1e3);
    throw InvalidResultError(where + ": the trajectory leaves the diaphragm's valid travel " + when +
                             OutsideValidTravelText(p.diaphragm, travel) + farthest +
                             "; its forces there are extrapolations, so nothing was written (lower the set point, "
                             "the disturbance or the overshoot)");
  }
}

Json OptionalJson(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

Json ManoeuvreJson(const ManoeuvreMetrics& m) {
  return {{"start_s", m.start_s},
          {"end_s", m.end_s},
          {"initial_normal_force_N", m.initial_normal_force_N},
          {"target_normal_force_N", m.target_normal_force_N},
          {"final_normal_force_N", m.final_normal_force_N},
          {"kiss_point_time_s", OptionalJson(m.kiss_point_time_s)},
          {"t10_s", OptionalJson(m.t10_s)},
          {"t50_s", OptionalJson(m.t50_s)},
          {"t90_s", OptionalJson(m.t90_s)},
          {"settling_2_percent_s", m.settling_2_percent_s},
          {"settling_5_percent_s", m.settling_5_percent_s},
          {"overshoot_1", m.overshoot_1},
          {"itae_normal_force_N_s2", m.itae_normal_force_N_s2},
          {"itae_motor_angle_rad_s2", m.itae_motor_angle_rad_s2},
          {"peak_current_A", m.peak_current_A},
          {"peak_electrical_power_W", m.peak_electrical_power_W},
          {"energy_J", m.energy_J},
          {"holding_current_A", m.holding_current_A},
          {"holding_motor_torque_Nm", m.holding_motor_torque_Nm},
          {"peak_motor_torque_Nm", m.peak_motor_torque_Nm},
          {"mean_abs_motor_torque_Nm", m.mean_abs_motor_torque_Nm}};
}

// Time of the first sample whose state or outputs are not all finite, if any.
std::optional<double> FirstNonFiniteTime(const Trajectory<double>& trajectory) {
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    bool finite = std::isfinite(trajectory.time[k]);
    for (double v : trajectory.states[k]) finite = finite && std::isfinite(v);
    auto o = trajectory.outputs[k];
    VisitOutputs(o, [&](const char*, double& v) { finite = finite && std::isfinite(v); });
    if (!finite) return trajectory.time[k];
  }
  return std::nullopt;
}

std::string SafeLabel(const std::string& label) {
  std::string out;
  for (char c : label) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_') ? c : '_';
  return out.empty() ? "run" : out;
}

// trajectory_<label>.csv of a variant (summary.json names it).
std::string TrajectoryFileName(const SimulationVariant& variant) { return "trajectory_" + SafeLabel(variant.label) + ".csv"; }


constexpr const char* kSimulationSetpointNames[] = {"motor_angle_rad", "normal_force_N", "piston_travel_m"};  // SetpointKind's order
constexpr const char* kSimulationIntegratorNames[] = {"cvode", "rk4"};
constexpr const char* kSimulationFrictionLawNames[] = {"smooth", "stick-slip", "frictionless"};  // FrictionLaw's order
constexpr const char* kSimulationSaturationNames[] = {"smooth", "exact"};                         // SaturationModel's order
constexpr const char* kSimulationActuatorNames[] = {"force-aided", "existing"};                    // ActuatorKind's order
constexpr const char* kSimulationDiaphragmNames[] = {"upward", "downward"};

// The keys of a [[simulation]] section, declared once (studies/io/setting_fields.hpp); the
// defaults are the member initialisers of Scenario, SimulationSpec and AdaptiveOptions. The
// tables controller, friction and end_stops hold model fields (their entries: the model's
// VisitFields). Rules between keys stay after the reading: sample_interval_s <= duration_s
// and event times within the duration (CheckScenario), lower_motor_angle <
// upper_motor_angle, labels used once, what the existing actuator cannot take, the sample
// and RK4 step counts (CheckSimulationBounds).
constexpr auto kSimulationFields = [](SimulationSpec& spec, auto&& visit) {
  Scenario& s = spec.scenario;
  ReadBySection by_section;
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(s.duration_s, SettingInfo{.key = "duration_s", .unit = "s", .lower = 0.0, .upper = kMaxScenarioDuration_s, .open_lower = true,
                                  .description = "simulated time"});
  visit(s.sample_interval_s, SettingInfo{.key = "sample_interval_s", .unit = "s", .lower = 0.0, .upper = kMaxScenarioDuration_s,
                                         .open_lower = true, .description = "trajectory sampling, at most duration_s"});
  visit(s.setpoint_kind, SettingInfo{.key = "setpoint", .values = kSimulationSetpointNames, .description = "what the set point gives"});
  // In the set point's SI unit (rad, N or m, from `setpoint`); wide: any value the
  // schedule could hold.
  visit(s.initial_setpoint, SettingInfo{.key = "initial_setpoint", .lower = -1e5, .upper = 1e5,
                                        .description = "set point before the first step, in its SI unit"});
  visit(by_section, BySectionSetting("steps", "array of tables", "set-point changes (`steps[].` below)"));
  visit(s.initial_disturbance_N, SettingInfo{.key = "initial_disturbance_N", .unit = "N", .lower = -1e5, .upper = 1e5,
                                             .description = "disturbance force at the piston before the first change, + engaging"});
  visit(by_section, BySectionSetting("disturbances", "array of tables",
                                     "disturbance changes, N at the piston, + engaging (`steps[].`'s keys)"));
  visit(s.initial_motor_angle_rad, SettingInfo{.key = "initial_motor_angle_rad", .unit = "rad", .lower = -1e3, .upper = 1e3,
                                               .description = "start at rest at this motor angle"});
  visit(spec.integrator, SettingInfo{.key = "integrator", .values = kSimulationIntegratorNames, .description = "adaptive CVODE or fixed-step RK4"});
  visit(spec.step_s, SettingInfo{.key = "step_s", .unit = "s", .lower = 1e-8, .upper = 1e-3, .description = "the RK4 step"});
  visit(spec.adaptive.relative_tolerance, SettingInfo{.key = "relative_tolerance", .lower = 1e-14, .upper = 1e-2,
                                                      .description = "CVODE's relative tolerance"});
  visit(spec.adaptive.absolute_tolerance, SettingInfo{.key = "absolute_tolerance", .lower = 1e-16, .upper = 1.0,
                                                      .description = "CVODE's absolute tolerance"});
  visit(spec.friction_law, SettingInfo{.key = "friction_law", .values = kSimulationFrictionLawNames, .description = "the screw's friction law"});
  visit(spec.saturation, SettingInfo{.key = "saturation", .values = kSimulationSaturationNames, .description = "the controller's saturations: C1 hinge or hard clamp"});
  visit(by_section, BySectionSetting("controller", "table", "controller fields (`controller.` below)"));
  visit(by_section, BySectionSetting("friction", "table", "friction fields (`friction.` below)"));
  visit(by_section, BySectionSetting("end_stops", "table",
                                     "end-stop fields (`end_stops.` below), lower_motor_angle < upper_motor_angle"));
  visit(by_section, BySectionSetting("variants", "array of tables",
                                     "non-empty; one run each on the same scenario (`variants[].` below); default one run"));
};

// The keys of one variant; its label defaults to "runN" (N its position), its friction
// law to the section's.
struct VariantSettings {
  std::optional<std::string> label;
  ActuatorKind actuator = ActuatorKind::force_aided;
  std::optional<std::string> diaphragm;
  bool without_spring = false;
  std::optional<std::string> friction_law;
};

constexpr auto kVariantFields = [](VariantSettings& v, auto&& visit) {
  visit(v.label, SettingInfo{.key = "label", .description = "legend and file name; default run1, run2, ..., used once"});
  visit(v.actuator, SettingInfo{.key = "actuator", .values = kSimulationActuatorNames, .description = "the force-aided actuator or the existing one"});
  visit(v.diaphragm, SettingInfo{.key = "diaphragm", .values = kSimulationDiaphragmNames, .description = "its laws replace the study's diaphragm's; the diaphragm.* values you set are kept"});
  visit(v.without_spring, SettingInfo{.key = "without_spring", .description = "force-aided only: Fp = Ks = 0"});
  visit(v.friction_law, SettingInfo{.key = "friction_law", .values = kSimulationFrictionLawNames,
                                    .description = "replaces the section's; stick-slip not for the existing actuator"});
};

// The rows of a model struct's table for the key table.
template <class Struct>
std::vector<KeyRow> ModelTableKeyRows(const std::string& prefix) {
  const auto fields = [](Struct& s, auto&& visit) {
    VisitFields(s, [&](double& value, const FieldInfo& info) { visit(value, ModelFieldSetting(info)); });
  };
  return KeyRows<Struct>(fields, prefix);
}

}  // namespace

SimulationSpec ReadSimulationSpec(const TomlContext& c) {
  SimulationSpec spec;
  ReadSettings(c, spec, kSimulationFields);
  // The section's bounds first, at the key's line (the duration's when the key is not written):
  // they are the ones a study meets, stricter than CheckScenario's.
  CheckSimulationBounds(spec, [&](const char* key) {
    const toml::node* node = c.table.get(key) ? c.table.get(key) : c.table.get("duration_s");
    return c.Where(node) + c.path + ".";
  });
  Scenario& s = spec.scenario;
  s.name = spec.name;
  s.setpoints = ReadSchedule(c, "steps");
  s.disturbances = ReadSchedule(c, "disturbances");
  try {
    CheckScenario(s);
  } catch (const std::invalid_argument& error) {
    throw InputError(c.Where(nullptr) + c.path + "." + error.what());
  }
  ReadModelTable(c, "controller", spec.controller);
  ReadModelTable(c, "friction", spec.dynamics.friction);
  ReadModelTable(c, "end_stops", spec.dynamics.end_stops);
  if (spec.dynamics.end_stops.lower_motor_angle >= spec.dynamics.end_stops.upper_motor_angle)
    throw InputError(c.Where(c.table.get("end_stops")) + c.Field("end_stops") + ".lower_motor_angle: must be below upper_motor_angle");
  if (const toml::node* node = c.table.get("variants")) {
    const toml::array* array = node->as_array();
    if (!array || array->empty()) throw InputError(c.Where(node) + c.Field("variants") + ": expected a non-empty array of tables");
    spec.variants.clear();
    int index = 0;
    for (const auto& element : *array) {
      ++index;
      const std::string path = c.Field("variants") + "[" + std::to_string(index) + "]";
      const toml::table* table = element.as_table();
      if (!table) throw InputError(c.Where(&element) + path + ": expected a table");
      const TomlContext v{*table, c.file, path};
      VariantSettings settings;
      ReadSettings(v, settings, kVariantFields);
      SimulationVariant variant;
      variant.label = settings.label.value_or("run" + std::to_string(index));
      CheckNameInFileName(variant.label, v.Where(table->get("label")) + path + ".label", "trajectory_LABEL.csv");
      for (const auto& other : spec.variants)
        if (SafeLabel(other.label) == SafeLabel(variant.label))
          throw InputError(v.Where(table->get("label")) + path + ".label: '" + variant.label + "' is used twice");
      variant.actuator = settings.actuator;
      variant.diaphragm = settings.diaphragm;
      variant.without_spring = settings.without_spring;
      if (variant.without_spring && variant.actuator == ActuatorKind::existing)
        throw InputError(v.Where(table->get("without_spring")) + path + ".without_spring: only for the force-aided actuator");
      if (settings.friction_law) {
        const auto* law = std::find(std::begin(kSimulationFrictionLawNames), std::end(kSimulationFrictionLawNames), *settings.friction_law);
        variant.friction_law = static_cast<FrictionLaw>(law - std::begin(kSimulationFrictionLawNames));
        if (variant.actuator == ActuatorKind::existing && *variant.friction_law == FrictionLaw::stick_slip)
          throw InputError(v.Where(table->get("friction_law")) + path + ".friction_law: stick-slip is not available for the existing actuator");
      }
      spec.variants.push_back(variant);
    }
  }
  return spec;
}

void CheckSimulationBounds(const SimulationSpec& spec, const std::function<std::string(const char* key)>& where) {
  const Scenario& s = spec.scenario;
  const double samples = s.duration_s / s.sample_interval_s;
  if (!(samples <= kMaxSimulationSamples))
    throw InputError(where("sample_interval_s") + "sample_interval_s: duration_s / sample_interval_s = " + Text(s.duration_s) + " / " +
                     Text(s.sample_interval_s) + " = " + Text(std::ceil(samples)) + " samples; allowed at most " +
                     Text(kMaxSimulationSamples) + " (raise sample_interval_s or shorten duration_s)");
  const double steps = s.duration_s / spec.step_s;
  if (spec.integrator == "rk4" && !(steps <= kMaxRk4Steps))
    throw InputError(where("step_s") + "step_s: duration_s / step_s = " + Text(s.duration_s) + " / " + Text(spec.step_s) + " = " +
                     Text(std::ceil(steps)) + " RK4 steps; allowed at most " + Text(kMaxRk4Steps) +
                     " (raise step_s, shorten duration_s or use integrator = \"cvode\")");
}

void CheckSimulationSetting(const char* key, double value, const std::string& option) {
  CheckOptionSetting<SimulationSpec>(kSimulationFields, key, value, option);
}

std::vector<std::string> BuiltinScenarioNames() { return {"step", "engagement", "disturbance"}; }

SimulationSpec BuiltinScenario(const std::string& name) {
  SimulationSpec spec;
  spec.name = name;
  if (name == "step") {
    spec.title = "36 rad motor-angle step at 1 s";
    spec.scenario.duration_s = 2.0;
    spec.scenario.setpoints = {{1.0, 36.0}};
    spec.variants = {{"with spring", ActuatorKind::force_aided, std::nullopt, false, std::nullopt},
                     {"without spring", ActuatorKind::force_aided, std::nullopt, true, std::nullopt}};
  } else if (name == "engagement") {
    spec.title = "Engagement 0 -> 1000 -> 3000 N and disengagement";
    spec.scenario.duration_s = 4.0;
    spec.scenario.setpoint_kind = SetpointKind::normal_force;
    spec.scenario.setpoints = {{0.5, 1000.0}, {1.5, 3000.0}, {2.5, 0.0}};
    spec.variants = {{"with spring", ActuatorKind::force_aided, std::nullopt, false, std::nullopt},
                     {"without spring", ActuatorKind::force_aided, std::nullopt, true, std::nullopt}};
  } else if (name == "disturbance") {
    spec.title = "Hold the kiss point 1.6 mm, 15 N disturbance at the piston at 6 s";
    spec.scenario.duration_s = 10.0;
    spec.scenario.setpoint_kind = SetpointKind::piston_travel;
    // Approach in two steps: the existing actuator's margin at the crest is ~2 N, which
    // the position overshoot of one 41 rad step already exceeds (see the README).
    spec.scenario.setpoints = {{1.0, 1.4e-3}, {3.0, 1.6e-3}};
    spec.scenario.disturbances = {{6.0, 15.0}};
    spec.variants = {{"force-aided", ActuatorKind::force_aided, std::nullopt, false, std::nullopt},
                     {"existing", ActuatorKind::existing, std::nullopt, false, std::nullopt}};
  } else {
    std::string list;
    for (const auto& n : BuiltinScenarioNames()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("simulate: unknown scenario '" + name + "'; expected one of: " + list +
                     " (or use a study file with [[simulation]] sections: clutchopt run STUDY.toml)");
  }
  return spec;
}

namespace {

// The variant's actuator parameters: the study's, with its diaphragm (keeping the user's
// diaphragm values, studies/io/section_diaphragm.hpp) and spring choices.
ActuatorParams<double> VariantParams(const ResolvedParameters& study, const SimulationVariant& variant) {
  ActuatorParams<double> p = study.params;
  if (variant.diaphragm) p.diaphragm = SectionDiaphragm(study, *variant.diaphragm);
  if (variant.without_spring) p.spring.preload = 0.0, p.spring.stiffness = 0.0;
  return p;
}

void CheckSimulationSetpoints(const SimulationSpec& spec, const ResolvedParameters& study,
                              const std::function<std::string(std::size_t event)>& where) {
  const Scenario& s = spec.scenario;
  const std::string name = SetpointKindName(s.setpoint_kind);
  for (std::size_t e = 0; e <= s.setpoints.size(); ++e) {  // e = 0: initial_setpoint; e = k: steps[k].value
    const double value = e == 0 ? s.initial_setpoint : s.setpoints[e - 1].value;
    for (const auto& variant : spec.variants) {
      const std::string error = SetpointSteadyStateError(VariantParams(study, variant), variant.actuator, s.setpoint_kind, value);
      if (!error.empty())
        throw InputError(where(e) + ": " + name + " = " + FormatNumber(value) + " (variant '" + variant.label + "'): " + error);
    }
  }
}

}  // namespace

std::vector<VariantRun> ComputeSimulation(const SimulationSpec& spec, const ResolvedParameters& params) {
  // Before any work: every set point's steady state within the valid travel (a [[simulation]]
  // section has been checked at its TOML lines already; this names the built-in scenario's).
  for (const auto& variant : spec.variants)
    if (variant.diaphragm)
      CheckSectionDiaphragm(params, *variant.diaphragm, "simulation " + spec.name + ", variant '" + variant.label + "': diaphragm");
  CheckSimulationSetpoints(spec, params, [&](std::size_t e) {
    return "simulation " + spec.name + ": " + (e == 0 ? std::string("initial_setpoint") : "steps[" + std::to_string(e) + "].value");
  });
  std::vector<VariantRun> runs;
  for (const auto& variant : spec.variants) {
    // Between variants: 2000 long variants ran to the end after a SIGTERM (issue 25, item 5).
    if (StopSignal() != 0)
      ThrowIfStopRequested("in simulation '" + spec.name + "' before variant '" + variant.label + "' (" +
                           std::to_string(runs.size()) + " of " + std::to_string(spec.variants.size()) + " done)");
    const ActuatorParams<double> p = VariantParams(params, variant);
    const std::string diaphragm_name = variant.diaphragm.value_or(params.diaphragm);
    const FrictionLaw law = variant.friction_law.value_or(spec.friction_law);
    const auto start = std::chrono::steady_clock::now();
    Trajectory<double> trajectory;
    double residual = std::nan("");
    try {
      if (variant.actuator == ActuatorKind::force_aided) {
        ForceAidedSystem<double> system;
        system.actuator = p;
        system.dynamics = spec.dynamics;
        system.dynamics.friction_law = law;
        system.controller = spec.controller;
        system.saturation = spec.saturation;
        Validate(system.controller);
        ValidateDynamics(system.actuator, system.dynamics);
        trajectory = spec.integrator == "rk4" ? SimulateFixedStep(system, spec.scenario, spec.step_s)
                                              : SimulateAdaptive(system, spec.scenario, spec.adaptive);
        std::array<double, kClosedLoopStateSize> first{}, last{};
        std::copy(trajectory.states.front().begin(), trajectory.states.front().end(), first.begin());
        std::copy(trajectory.states.back().begin(), trajectory.states.back().end(), last.begin());
        residual = EnergyBalanceResidual(system, first, last);
      } else {
        ExistingSystem<double> system;
        system.actuator.motor = p.motor;
        system.actuator.limits = p.limits;
        system.actuator.diaphragm = p.diaphragm;
        system.actuator.friction = spec.dynamics.friction;
        system.actuator.friction_law = law;
        system.controller = spec.controller;
        system.saturation = spec.saturation;
        Validate(system.controller);
        trajectory = spec.integrator == "rk4" ? SimulateFixedStep(system, spec.scenario, spec.step_s)
                                              : SimulateAdaptive(system, spec.scenario, spec.adaptive);
      }
    } catch (const std::invalid_argument& error) {
      throw InputError("simulation " + spec.name + ", variant '" + variant.label + "': " + error.what());
    } catch (const std::domain_error& error) {
      throw InputError("simulation " + spec.name + ", variant '" + variant.label + "': " + error.what());
    } catch (const std::runtime_error& error) {  // e.g. CVODE gave up
      throw std::runtime_error("simulation " + spec.name + ", variant '" + variant.label + "': " + error.what() +
                               "; nothing was written");
    }
    // A diverged solution is a failure, never rows of NaN reported as success.
    if (const auto t = FirstNonFiniteTime(trajectory))
      throw InputError("simulation " + spec.name + ", variant '" + variant.label + "': the " + spec.integrator +
                       " solution is not finite from t = " + Text(*t) + " s on (it diverged); " +
                       (spec.integrator == "rk4" ? "reduce the RK4 step (step_s = " + Text(spec.step_s) +
                                                       " s) or use the cvode integrator"
                                                 : std::string("tighten the tolerances or check the parameters")) +
                       "; nothing was written");
    CheckTrajectoryWithinValidTravel(trajectory, p, "simulation " + spec.name + ", variant '" + variant.label + "'");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    runs.push_back({variant, p, diaphragm_name, law, std::move(trajectory), residual, seconds});
  }
  return runs;
}

Json SimulationSummary(const SimulationSpec& spec, const ResolvedParameters& params, const std::vector<VariantRun>& runs,
                       const std::string& prefix) {
  Json variants = Json::array();
  for (const VariantRun& run : runs) {
    const SimulationVariant& variant = run.variant;
    const ActuatorParams<double>& p = run.params;
    const Trajectory<double>& trajectory = run.trajectory;
    const FrictionLaw law = run.friction_law;
    const std::string& diaphragm_name = run.diaphragm;
    const double residual = run.energy_balance_residual_J;
    const double seconds = run.wall_time_s;
    const std::string csv_name = TrajectoryFileName(variant);

    // Metrics per set-point manoeuvre and per disturbance.
    Json manoeuvres = Json::array();
    const auto& events = spec.scenario.setpoints;
    for (std::size_t e = 0; e < events.size(); ++e) {
      const double t0 = events[e].time_s;
      const double t1 = e + 1 < events.size() ? events[e + 1].time_s : spec.scenario.duration_s;
      if (t1 <= t0) continue;
      const auto [first, last] = WindowIndices(trajectory, t0, t1);
      (void)first;
      const double target = TargetNormalForce(p, variant.actuator, spec.scenario.setpoint_kind, events[e].value,
                                              trajectory.outputs[last].normal_force);
      Json m = ManoeuvreJson(EvaluateManoeuvre(trajectory, t0, t1, target, p.diaphragm.kiss_point));
      m["setpoint"] = {{SetpointKindName(spec.scenario.setpoint_kind), events[e].value}};
      manoeuvres.push_back(m);
    }
    Json disturbances = Json::array();
    const auto& pushes = spec.scenario.disturbances;
    for (std::size_t e = 0; e < pushes.size(); ++e) {
      const double t0 = pushes[e].time_s;
      const double t1 = e + 1 < pushes.size() ? pushes[e + 1].time_s : spec.scenario.duration_s;
      const auto [first, last] = WindowIndices(trajectory, t0, t1);
      double travel_max = trajectory.outputs[first].piston_travel;
      for (std::size_t k = first; k <= last; ++k) travel_max = std::max(travel_max, trajectory.outputs[k].piston_travel);
      disturbances.push_back({{"time_s", t0},
                              {"force_N", pushes[e].value},
                              {"piston_travel_before_mm", trajectory.outputs[first].piston_travel * 1e3},
                              {"piston_travel_after_mm", trajectory.outputs[last].piston_travel * 1e3},
                              {"piston_travel_max_mm", travel_max * 1e3},
                              {"normal_force_before_N", trajectory.outputs[first].normal_force},
                              {"normal_force_after_N", trajectory.outputs[last].normal_force}});
    }
    const auto& final_output = trajectory.outputs.back();
    variants.push_back({{"label", variant.label},
                        {"actuator", ActuatorKindName(variant.actuator)},
                        {"diaphragm", diaphragm_name},
                        {"without_spring", variant.without_spring},
                        {"friction_law", FrictionLawName(law)},
                        {"trajectory", prefix + csv_name},
                        {"integrator", trajectory.integrator},
                        {"rhs_evaluations", trajectory.rhs_evaluations},
                        {"integrator_steps", trajectory.steps},
                        {"wall_time_s", seconds},
                        {"energy_balance_residual_J", std::isnan(residual) ? Json(nullptr) : Json(residual)},
                        {"electrical_energy_J", final_output.electrical_energy},
                        {"final", {{"time_s", trajectory.time.back()},
                                   {"motor_angle_rad", final_output.motor_angle},
                                   {"piston_travel_mm", final_output.piston_travel * 1e3},
                                   {"normal_force_N", final_output.normal_force},
                                   {"current_A", final_output.current}}},
                        {"manoeuvres", manoeuvres},
                        {"disturbances", disturbances}});
    // The diaphragm the variant ran with: its named laws and the user's values kept.
    if (variant.diaphragm) variants.back()["diaphragm_parameters"] = SectionDiaphragmJson(params, *variant.diaphragm);
  }

  Json scenario = {{"duration_s", spec.scenario.duration_s},
                   {"sample_interval_s", spec.scenario.sample_interval_s},
                   {"setpoint", SetpointKindName(spec.scenario.setpoint_kind)},
                   {"initial_setpoint", spec.scenario.initial_setpoint},
                   {"steps", Json::array()},
                   {"initial_disturbance_N", spec.scenario.initial_disturbance_N},
                   {"disturbances", Json::array()},
                   {"initial_motor_angle_rad", spec.scenario.initial_motor_angle_rad}};
  for (const auto& e : spec.scenario.setpoints) scenario["steps"].push_back({{"time_s", e.time_s}, {"value", e.value}});
  for (const auto& e : spec.scenario.disturbances) scenario["disturbances"].push_back({{"time_s", e.time_s}, {"value", e.value}});
  Json controller = Json::object();
  auto c = spec.controller;
  VisitFields(c, [&](double& v, const FieldInfo& info) { controller[std::string(info.name) + "_" + info.unit] = v; });
  Json dynamics = Json::object();
  auto d = spec.dynamics;
  VisitFields(d, [&](const char* group, double& v, const FieldInfo& info) {
    dynamics[std::string(group) + "." + info.name + "_" + info.unit] = v;
  });
  Json summary = {{"kind", "simulation"},
                  {"name", spec.name},
                  {"title", spec.title},
                  {"clutchopt_version", kVersion},
                  {"scenario", scenario},
                  {"integrator", {{"name", spec.integrator},
                                  {"step_s", spec.step_s},
                                  {"relative_tolerance", spec.adaptive.relative_tolerance},
                                  {"absolute_tolerance", spec.adaptive.absolute_tolerance}}},
                  {"saturation", spec.saturation == SaturationModel::exact ? "exact" : "smooth"},
                  {"controller", controller},
                  {"dynamics", dynamics},
                  {"variants", variants},
                  {"parameters", ParametersToJson(params)}};
  return summary;
}

Json WriteSimulation(const SimulationSpec& spec, const ResolvedParameters& params, const std::vector<VariantRun>& runs,
                     const OutputDirectory& out, const std::string& prefix) {
  std::vector<std::string> files;
  std::vector<std::string> csv_names;
  const std::vector<std::string> output_names = SampleOutputNames();
  for (const VariantRun& run : runs) {
    const SimulationVariant& variant = run.variant;
    const Trajectory<double>& trajectory = run.trajectory;

    // Trajectory CSV.
    const std::string csv_name = TrajectoryFileName(variant);
    std::ostringstream csv;
    csv << "time_s";
    for (const auto& n : output_names) csv << ',' << n;
    for (const auto& n : trajectory.state_names) csv << ",state." << n;
    csv << '\n';
    for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
      csv << FormatNumber(trajectory.time[k]);
      auto o = trajectory.outputs[k];
      VisitOutputs(o, [&](const char*, double& v) { csv << ',' << FormatNumber(v); });
      for (double v : trajectory.states[k]) csv << ',' << FormatNumber(v);
      csv << '\n';
    }
    out.Write(prefix + csv_name, csv.str());
    files.push_back(prefix + csv_name);
    csv_names.push_back(csv_name);
  }

  // One 2×2 panel figure of all variants.
  auto column = [&](const std::string& name) {
    for (std::size_t k = 0; k < output_names.size(); ++k)
      if (output_names[k] == name) return std::to_string(k + 2);
    return std::string("2");
  };
  std::ostringstream plot;
  auto panel = [&](const std::string& title, const std::string& ylabel, const std::string& expression) {
    plot << "set title " << GnuplotQuote(title) << " noenhanced\nset ylabel " << GnuplotQuote(ylabel) << " noenhanced\nplot ";
    for (std::size_t v = 0; v < csv_names.size(); ++v)
      plot << (v ? ", \\\n     " : "") << GnuplotQuote(csv_names[v]) << " using 1:" << expression << " with lines lw 2 title "
           << GnuplotQuote(spec.variants[v].label);
    plot << "\n";
  };
  plot << "set multiplot layout 2,2 title " << GnuplotQuote(spec.title.empty() ? spec.name : spec.title) << " noenhanced\n";
  panel("Normal force", "normal_force_N", column("normal_force_N"));
  panel("Piston travel", "piston_travel_mm", "($" + column("piston_travel_m") + "*1000)");
  panel("Motor current", "current_A", column("current_A"));
  panel("Motor torque", "motor_torque_Nm", column("motor_torque_Nm"));
  plot << "unset multiplot\n";
  const std::string preamble =
      "# Closed-loop responses; data: trajectory_*.csv (column names carry units). Rerun: gnuplot response.gp\n"
      "set datafile separator ','\nset key autotitle columnhead\nset key bottom right\nset grid\nset xlabel 'time_s' noenhanced\n";
  out.Write(prefix + "response.gp", preamble + GnuplotPngAndSvg("response", plot.str(), 1200, 850));
  out.RunGnuplot(prefix + "response.gp");
  files.push_back(prefix + "response.gp");
  files.push_back(prefix + "response.png");
  files.push_back(prefix + "response.svg");

  Json summary = SimulationSummary(spec, params, runs, prefix);
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

Json RunSimulation(const SimulationSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                   const std::string& prefix) {
  return WriteSimulation(spec, params, ComputeSimulation(spec, params), out, prefix);
}

namespace {

// A set point whose steady state lies outside the valid travel of a variant
// (SetpointSteadyStateError) is refused at its initial_setpoint or steps[k].value, before
// the study runs: it threw in the middle of the run, or ran past the data with exit 0.
void CheckSimulationReach(const TomlContext& section, const ResolvedParameters& params, const SimulationSpec& spec) {
  // A variant's named diaphragm keeps the user's diaphragm values: refused at its key when it cannot.
  const toml::array* variants = section.table.get("variants") ? section.table.get("variants")->as_array() : nullptr;
  for (std::size_t k = 0; k < spec.variants.size(); ++k) {
    if (!spec.variants[k].diaphragm) continue;
    const toml::table* variant = variants && k < variants->size() ? variants->get(k)->as_table() : nullptr;
    CheckSectionDiaphragm(params, *spec.variants[k].diaphragm,
                          section.Where(variant ? variant->get("diaphragm") : nullptr) + section.Field("variants") + "[" +
                              std::to_string(k + 1) + "].diaphragm");
  }
  const toml::array* steps = section.table.get("steps") ? section.table.get("steps")->as_array() : nullptr;
  CheckSimulationSetpoints(spec, params, [&](std::size_t e) {
    if (e == 0) return section.Where(section.table.get("initial_setpoint")) + section.Field("initial_setpoint");
    const toml::table* step = steps && e - 1 < steps->size() ? steps->get(e - 1)->as_table() : nullptr;
    return section.Where(step && step->get("value") ? step->get("value") : nullptr) + section.Field("steps") + "[" +
           std::to_string(e) + "].value";
  });
}

// The set points within reach, then what the simulation refuses before it integrates and
// depends on the inputs alone: the controller's ranges and, for the force-aided actuator,
// the dynamics' condition on the study's parameters (ValidateDynamics: no Painleve paradox),
// before the first case of the study (review of 27069c5).
void CheckSimulationSection(const TomlContext& section, const ResolvedParameters& params) {
  const SimulationSpec spec = ReadSimulationSpec(section);
  CheckSimulationReach(section, params, spec);
  for (const auto& variant : spec.variants) {
    try {
      Validate(spec.controller);
      if (variant.actuator == ActuatorKind::force_aided) ValidateDynamics(VariantParams(params, variant), spec.dynamics);
    } catch (const std::invalid_argument& error) {
      throw InputError(section.Where(nullptr) + section.path + ": variant '" + variant.label + "': " + error.what());
    }
  }
}

Json RunSimulationSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                          const std::string& folder) {
  return RunSimulation(ReadSimulationSpec(section), params, out, folder + "/");
}

std::vector<KeyRow> SimulationKeyRows() {
  std::vector<KeyRow> rows = KeyRows<SimulationSpec>(kSimulationFields);
  for (auto&& more : {KeyRows<ScheduleEvent>(kScheduleEventFields, "steps[]."), KeyRows<VariantSettings>(kVariantFields, "variants[]."),
                      ModelTableKeyRows<ControllerParams<double>>("controller."),
                      ModelTableKeyRows<FrictionParams<double>>("friction."), ModelTableKeyRows<EndStopParams<double>>("end_stops.")})
    rows.insert(rows.end(), more.begin(), more.end());
  return rows;
}

}  // namespace

SectionWork EstimateSimulationWork(const SimulationSpec& spec) {
  const Scenario& s = spec.scenario;
  const double each = SimulationWork(s.duration_s, s.sample_interval_s, spec.integrator == "rk4", spec.step_s,
                                     spec.adaptive.relative_tolerance, spec.adaptive.absolute_tolerance);
  return {static_cast<double>(spec.variants.size()) * each,
          FormatWorkCount(static_cast<double>(spec.variants.size())) + " variant(s) x " + FormatWorkCount(each) + " each"};
}

StudySectionKind SimulationSectionKind() {
  return SingleRunKind{.check = CheckSimulationSection,
                       .run = RunSimulationSection,
                       .keys = SimulationKeyRows,
                       .estimate = EstimateOfSpec<ReadSimulationSpec, EstimateSimulationWork>};
}

}  // namespace clutchopt
