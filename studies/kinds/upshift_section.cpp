#include "studies/kinds/upshift_section.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "model/quasi_static.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/key_table.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_fields.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/decimal_number.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {
namespace {

using FieldVisitor = std::function<void(const char* group, double& value, const FieldInfo& info)>;

// Every scalar of the spec, as (group, value, info): the one list of [[upshift]] keys.
void VisitSpecFields(UpshiftSpec& spec, const FieldVisitor& visit) {
  VisitFields(spec.params, [&](const char* group, double& x, const FieldInfo& i) { visit(group, x, i); });
  VisitFields(spec.params.controller, [&](double& x, const FieldInfo& i) { visit("controller", x, i); });
  VisitFields(spec.params.dynamics.friction, [&](double& x, const FieldInfo& i) { visit("friction", x, i); });
  VisitFields(spec.params.dynamics.end_stops, [&](double& x, const FieldInfo& i) { visit("end_stops", x, i); });
}

const std::vector<std::string>& Groups() {
  static const std::vector<std::string> groups = {"driveline", "clutch", "engine", "shift", "motion",
                                                  "controller", "friction", "end_stops"};
  return groups;
}

const char* LawName(ClutchFrictionLaw law) { return law == ClutchFrictionLaw::exact ? "exact" : "smooth"; }

Json FieldsToJson(UpshiftSpec spec) {
  Json fields = Json::object();
  VisitSpecFields(spec, [&](const char* group, double& x, const FieldInfo& info) {
    const std::string name = std::string(group) + "." + info.name;
    const auto origin = spec.origin.find(name);
    fields[name] = {{"value", x},
                    {"unit", info.unit},
                    {"symbol", info.symbol},
                    {"set_by", origin == spec.origin.end() ? "default" : origin->second}};
  });
  return fields;
}

// gnuplot: one line per (column, title, style).
struct Curve {
  const char* column;
  const char* title;
  const char* style;
};

std::string PlotCurves(const std::vector<Curve>& curves, const char* file = "upshift.csv") {
  std::string line = "plot ";
  for (std::size_t k = 0; k < curves.size(); ++k) {
    if (k) line += ", \\\n     ";
    line += std::string(k ? "''" : GnuplotQuote(file)) + " using \"time_s\":\"" + curves[k].column + "\" with lines " +
            curves[k].style + " title " + GnuplotQuote(curves[k].title);
  }
  return line + "\n";
}

std::string Panel(const std::string& label, const std::string& ylabel, const std::vector<Curve>& curves,
                  bool xlabel = false) {
  return "set title " + GnuplotQuote(label) + " noenhanced\nset ylabel " + GnuplotQuote(ylabel) + " noenhanced\n" +
         (xlabel ? "set xlabel 'time [s]'\n" : "unset xlabel\n") + PlotCurves(curves);
}

}  // namespace

std::vector<std::string> UpshiftFieldNames() {
  UpshiftSpec spec;
  std::vector<std::string> names;
  VisitSpecFields(spec, [&](const char* group, double&, const FieldInfo& info) {
    names.push_back(std::string(group) + "." + info.name);
  });
  return names;
}

void SetUpshiftField(UpshiftSpec& spec, const std::string& name, double value, const std::string& where,
                     const std::string& origin, const std::string& option) {
  bool found = false;
  VisitSpecFields(spec, [&](const char* group, double& x, const FieldInfo& info) {
    if (found || name != std::string(group) + "." + info.name) return;
    found = true;
    // The model's entry as a setting: one range and one check for the study file and the flag.
    const SettingInfo setting = ModelFieldSetting(info);
    if (!std::isfinite(value) || !setting_fields::InRange(value, setting)) {
      const std::string allowed = setting_fields::AllowedRange(setting, false);
      if (!option.empty()) throw setting_fields::OptionOutOfRange(option, allowed);
      throw setting_fields::OutOfRange(where, name, FormatNumber(value), allowed);
    }
    x = value;
  });
  if (!found) throw InputError(where + name + ": unknown upshift field; see `clutchopt upshift --help` (groups: " +
                               section_fields::Join(Groups()) + ", upshift.shift_engine_speed)");
  spec.origin[name] = origin;
}

constexpr const char* kClutchLawNames[] = {"smooth", "exact"};             // ClutchFrictionLaw's order
constexpr const char* kActuatorModelNames[] = {"dynamic", "quasi-static"};  // ActuatorModel's order
constexpr const char* kUpshiftSaturationNames[] = {"smooth", "exact"};             // SaturationModel's order

// The run settings of an [[upshift]] section (studies/io/setting_fields.hpp); the defaults are
// UpshiftSettings' member initialisers. CheckUpshiftSpec checks the same list for
// `clutchopt upshift`'s options, then the cross-field rules (both periods at least
// time_step_s; the step and row counts).
constexpr auto kUpshiftSettingFields = [](UpshiftSettings& s, auto&& visit) {
  visit(s.friction_law, SettingInfo{.key = "friction_law", .values = kClutchLawNames,
                                    .description = "the clutch law: (27) as printed, or exact lock-up"});
  visit(s.actuator_model, SettingInfo{.key = "actuator_model", .values = kActuatorModelNames,
                                      .description = "the actuators: dynamic plant under the controller, or quasi-static motion"});
  visit(s.saturation, SettingInfo{.key = "saturation", .values = kUpshiftSaturationNames, .description = "the controller saturations (dynamic model)"});
  visit(s.time_step, SettingInfo{.key = "time_step_s", .unit = "s", .lower = 1e-7, .upper = 1e-4, .description = "the RK4 step"});
  visit(s.control_period, SettingInfo{.key = "control_period_s", .unit = "s", .lower = 0.0, .upper = 0.1, .open_lower = true,
                                      .description = "shift-controller (TCU) sample period, at least time_step_s"});
  visit(s.sample_period, SettingInfo{.key = "sample_period_s", .unit = "s", .lower = 0.0, .upper = 0.1, .open_lower = true,
                                     .description = "rows of upshift.csv, at least time_step_s"});
  visit(s.pre_shift_time, SettingInfo{.key = "pre_shift_time_s", .unit = "s", .lower = 0.0, .upper = 10.0,
                                      .description = "simulated before the shift command"});
  visit(s.post_shift_time, SettingInfo{.key = "post_shift_time_s", .unit = "s", .lower = 0.0, .upper = 10.0,
                                       .description = "simulated after the end phase"});
  visit(s.end_on_slip, SettingInfo{.key = "end_on_slip", .description = "the inertia phase ends at slip <= shift.lock_slip (false: at its duration)"});
};

// The model's entry for the shift point, upshift.shift_engine_speed (model/upshift.hpp).
FieldInfo ShiftEngineSpeedInfo() {
  UpshiftParams<double> params;
  FieldInfo found{};
  VisitFields(params, [&](const char* group, double&, const FieldInfo& info) {
    if (std::string(group) == "upshift" && std::string(info.name) == "shift_engine_speed") found = info;
  });
  return found;
}

// The keys of an [[upshift]] section, declared once: its name and title, the run settings,
// the shift point in rad/s or in rpm (not both: both entries with the model's range of
// upshift.shift_engine_speed, the rpm one converted, [1, 700] rad/s = [9.549..., 6684.5...]
// rpm) and the tables of model fields (groups; read by SetUpshiftField, each field with its
// model entry). Rules between keys after the reading: one of the two shift-point keys; the
// 2nd gear holds the engine above idle; the periods and counts (CheckUpshiftSpec).
struct UpshiftSectionSettings {
  std::string name;
  std::string title = "1st -> 2nd clutch-to-clutch upshift";
  UpshiftSettings settings;
  std::optional<double> shift_rad_per_s;
  std::optional<double> shift_rpm;
};

constexpr const char* kGroupMeanings[][2] = {
    {"driveline", "DrivelineParams fields (Table 4, be, bfd)"}, {"clutch", "ClutchParams fields, (26)-(27)"},
    {"engine", "EngineParams fields, (23)"},                    {"shift", "ShiftParams fields (Fig. 12)"},
    {"motion", "the quasi-static actuator motion's fields"},    {"controller", "ControllerParams fields (dynamic actuator)"},
    {"friction", "FrictionParams fields (dynamic actuator)"},   {"end_stops", "EndStopParams fields (dynamic actuator)"}};

constexpr auto kUpshiftFields = [](UpshiftSectionSettings& u, auto&& visit) {
  visit(u.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(u.title, SettingInfo{.key = "title", .description = "plot title"});
  kUpshiftSettingFields(u.settings, visit);
  const FieldInfo speed = ShiftEngineSpeedInfo();
  visit(u.shift_rad_per_s, SettingInfo{.key = "shift_engine_speed", .unit = speed.unit, .lower = speed.lower, .upper = speed.upper,
                                       .description = "the shift point; default the model's upshift.shift_engine_speed"});
  visit(u.shift_rpm, SettingInfo{.key = "shift_engine_speed_rpm",
                                 .unit = "rpm",
                                 .lower = speed.lower / kRadPerSecondPerRpm,
                                 .upper = speed.upper / kRadPerSecondPerRpm,
                                 .description = "the shift point in rpm, instead of shift_engine_speed"});
  ReadBySection group;
  for (const auto& [key, meaning] : kGroupMeanings) visit(group, SettingInfo{.key = key, .type = "table", .description = meaning});
};

UpshiftSpec ReadUpshiftSpec(const TomlContext& context) {
  UpshiftSectionSettings read;
  ReadSettings(context, read, kUpshiftFields);
  UpshiftSpec spec;
  spec.name = read.name;
  spec.title = read.title;
  spec.settings = read.settings;
  const std::string where = context.Where(nullptr) + context.path + ".";
  auto line_of = [&](const toml::node* node) { return context.Where(node); };
  auto origin_of = [&](const toml::node* node) {
    std::string text = context.Where(node);
    return text.substr(0, text.size() - 2);  // "file:line"
  };
  if (read.shift_rad_per_s && read.shift_rpm)
    throw InputError(line_of(context.table.get("shift_engine_speed_rpm")) + context.Field("shift_engine_speed_rpm") +
                     ": give shift_engine_speed or shift_engine_speed_rpm, not both");
  if (read.shift_rad_per_s || read.shift_rpm) {
    spec.params.shift_engine_speed = read.shift_rad_per_s ? *read.shift_rad_per_s : *read.shift_rpm * kRadPerSecondPerRpm;
    spec.origin["upshift.shift_engine_speed"] =
        origin_of(context.table.get(read.shift_rad_per_s ? "shift_engine_speed" : "shift_engine_speed_rpm"));
  }
  for (const auto& group : Groups()) {
    const toml::table* table = context.Table(group);
    if (!table) continue;
    const TomlContext sub{*table, context.file, context.Field(group)};
    for (const auto& [key, node] : *table) {
      const std::string field = group + "." + std::string(key.str());
      const auto value = sub.Number(std::string(key.str()));
      // SetUpshiftField names the field after the location; give it the section path.
      const std::string at = sub.Where(&node) + context.path + ".";
      SetUpshiftField(spec, field, *value, at, origin_of(&node));
    }
  }
  // A rule between keys is reported at the line of the key it names (not the section's).
  const UpshiftKeyPlace place_of = [&](const std::string& key) {
    const toml::node* node = context.table.get(key);
    if (!node && key == "shift_engine_speed") node = context.table.get("shift_engine_speed_rpm");
    if (const auto dot = key.find('.'); !node && dot != std::string::npos)
      if (const toml::table* table = context.Table(key.substr(0, dot))) node = table->get(key.substr(dot + 1));
    return node ? context.Where(node) + context.path + "." : where;
  };
  CheckUpshiftSpec(spec, where, place_of);
  return spec;
}

void ApplyUpshiftAssignment(UpshiftSpec& spec, const std::string& assignment) {
  const auto equals = assignment.find('=');
  const auto value = equals == std::string::npos ? std::nullopt : ParseDecimalNumber(assignment.substr(equals + 1));
  if (!value)
    throw InputError("--shift-set " + assignment + ": expected GROUP.FIELD=NUMBER with NUMBER " + std::string(kDecimalNumberForm) +
                     ", e.g. engine.throttle=0.3");
  SetUpshiftField(spec, Trim(assignment.substr(0, equals)), *value, "--shift-set ", "--shift-set", "--shift-set " + assignment);
}

void CheckUpshiftSetting(const char* key, double value, const std::string& option) {
  CheckOptionSetting<UpshiftSettings>(kUpshiftSettingFields, key, value, option);
}

void CheckUpshiftSpec(const UpshiftSpec& spec, const std::string& where, const UpshiftKeyPlace& place_of) {
  const UpshiftSettings& s = spec.settings;
  auto at = [&](const std::string& key) { return place_of ? place_of(key) : where; };
  auto require = [&](bool ok, const std::string& field, double value, const std::string& range) {
    if (!ok) throw setting_fields::OutOfRange(at(field), field, FormatNumber(value), range);
  };
  // The ranges of the field list (a study's values were checked as they were read; this
  // checks `clutchopt upshift`'s options), then the cross-field rules.
  UpshiftSettings values = s;
  kUpshiftSettingFields(values, [&](auto& value, const SettingInfo& info) {
    if constexpr (std::is_same_v<std::decay_t<decltype(value)>, double>)
      require(setting_fields::InRange(value, info), info.key, value, setting_fields::AllowedRange(info, false));
  });
  require(s.control_period >= s.time_step, "control_period_s", s.control_period, "[time_step_s, 0.1] s");
  require(s.sample_period >= s.time_step, "sample_period_s", s.sample_period, "[time_step_s, 0.1] s");
  // Work and memory bounds: RK4 steps and rows of upshift.csv over the whole run.
  const double duration = UpshiftRunTime_s(spec);
  if (!(duration / s.time_step <= kMaxUpshiftSteps))
    throw InputError(at("time_step_s") + "time_step_s: run time / time_step_s = " + FormatNumber(duration) + " s / " +
                     FormatNumber(s.time_step) + " s = " + FormatNumber(std::ceil(duration / s.time_step)) +
                     " RK4 steps; allowed at most " + FormatNumber(kMaxUpshiftSteps) +
                     " (raise time_step_s or shorten pre_shift_time_s, post_shift_time_s or the shift phases)");
  if (!(duration / s.sample_period <= kMaxUpshiftSamples))
    throw InputError(at("sample_period_s") + "sample_period_s: run time / sample_period_s = " + FormatNumber(duration) + " s / " +
                     FormatNumber(s.sample_period) + " s = " + FormatNumber(std::ceil(duration / s.sample_period)) +
                     " rows; allowed at most " + FormatNumber(kMaxUpshiftSamples) + " (raise sample_period_s)");
  try {
    ValidateDriveline(spec.params.driveline);
    ValidateEngine(spec.params.engine);
    ValidateShift(spec.params.shift);
    Validate(spec.params.controller);
    ValidateDynamics(spec.params.actuator, spec.params.dynamics);
  } catch (const std::invalid_argument& error) {
    // The model's checks name the field first ("fill_duration: ..." or "shift.fill_duration: ..."):
    // at its key's line when the section sets it.
    const std::string what = error.what();
    std::string place = where;
    if (const auto colon = what.find(':'); colon != std::string::npos && place_of)
      for (const auto& group : Groups())
        if (const std::string key = what.substr(0, colon); place == where)
          place = place_of(key.find('.') == std::string::npos ? group + "." + key : key);
    throw InputError(place + what);
  }
  // A shift point the 2nd gear cannot hold above idle is no upshift.
  const double after = spec.params.shift_engine_speed * spec.params.driveline.second_gear_ratio /
                       spec.params.driveline.first_gear_ratio;
  if (after < spec.params.engine.idle_speed)
    throw InputError(at("shift_engine_speed") + "shift_engine_speed: " + FormatNumber(spec.params.shift_engine_speed) +
                     " rad/s drops the engine to " + FormatNumber(after) + " rad/s in 2nd, below engine.idle_speed = " +
                     FormatNumber(spec.params.engine.idle_speed) + " rad/s");
}

void CheckUpshiftReach(const UpshiftSpec& spec, const ActuatorParams<double>& actuator, const std::string& where) {
  const double clamp = spec.params.shift.clamp_force;
  if (const std::string error = OperatingReachError(actuator, OperatingVariable::normal_force, clamp); !error.empty()) {
    const auto origin = spec.origin.find("shift.clamp_force");
    throw InputError(where + "shift.clamp_force = " + FormatNumber(clamp) + " N" +
                     (origin == spec.origin.end() ? " (the default)" : "") + ": " + error +
                     " (both clutches use the actuator of the parameter set)");
  }
}

UpshiftRun ComputeUpshift(const UpshiftSpec& spec, const ResolvedParameters& params) {
  CheckUpshiftReach(spec, params.params, spec.name + ": ");
  UpshiftParams<double> p = spec.params;
  p.actuator = params.params;
  const auto start = std::chrono::steady_clock::now();
  UpshiftResult<double> result;
  if (StopSignal() != 0) ThrowIfStopRequested("in upshift '" + spec.name + "' before its simulation");
  try {
    result = SimulateUpshift(p, spec.settings);
  } catch (const std::exception& error) {
    throw InputError(spec.name + ": the upshift simulation failed: " + error.what());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const UpshiftMetrics<double>& m = result.metrics;
  for (double value : {m.engine_work_J, m.clutch_energy_2_J, m.motor_energy_2_J, m.peak_jerk_m_per_s3})
    if (!std::isfinite(value))
      throw InputError(spec.name + ": the simulation diverged (non-finite result); reduce time_step_s");

  // upshift.csv; a non-finite signal anywhere is a failure, not a row of NaN.
  const auto names = UpshiftSampleNames();
  for (const auto& sample : result.samples) {
    const auto values = UpshiftSampleValues(sample);
    for (std::size_t k = 0; k < values.size(); ++k)
      if (!std::isfinite(values[k]))
        throw InputError(spec.name + ": the simulation diverged: " + names[k] + " is not finite at " + names[0] + " = " +
                         FormatNumber(values[0]) + "; reduce time_step_s (" + FormatNumber(spec.settings.time_step) +
                         " s); nothing was written");
  }
  return {std::move(result), seconds};
}

Json WriteUpshift(const UpshiftSpec& spec, const ResolvedParameters& params, const UpshiftRun& run,
                  const OutputDirectory& out, const std::string& prefix) {
  const UpshiftResult<double>& result = run.result;
  const UpshiftMetrics<double>& m = result.metrics;
  const double seconds = run.wall_time_s;
  const auto names = UpshiftSampleNames();
  std::ostringstream csv;
  for (std::size_t k = 0; k < names.size(); ++k) csv << (k ? "," : "") << names[k];
  csv << '\n';
  for (const auto& sample : result.samples) {
    const auto values = UpshiftSampleValues(sample);
    for (std::size_t k = 0; k < values.size(); ++k) csv << (k ? "," : "") << FormatNumber(values[k]);
    csv << '\n';
  }
  out.Write(prefix + "upshift.csv", csv.str());

  // Fig. 21: seven panels.
  const double command = result.shift_command_time_s;
  std::ostringstream fig21;
  fig21 << "set multiplot layout 4,2 title " << GnuplotQuote(spec.title + " (Fig. 21)") << " noenhanced\n"
        << Panel("(a) motor position", "motor angle [rad]",
                 {{"motor_angle_command_1_rad", "command 1 (offgoing)", "dt 2 lc rgb '#d62728'"},
                  {"motor_angle_1_rad", "motor 1", "lw 2 lc rgb '#d62728'"},
                  {"motor_angle_command_2_rad", "command 2 (oncoming)", "dt 2 lc rgb '#1f77b4'"},
                  {"motor_angle_2_rad", "motor 2", "lw 2 lc rgb '#1f77b4'"}})
        << Panel("(b) motor current", "current [A]",
                 {{"motor_current_1_A", "motor 1", "lw 2 lc rgb '#d62728'"},
                  {"motor_current_2_A", "motor 2", "lw 2 lc rgb '#1f77b4'"}})
        << Panel("(c) motor speed", "motor speed [rad/s]",
                 {{"motor_speed_1_rad_per_s", "motor 1", "lw 2 lc rgb '#d62728'"},
                  {"motor_speed_2_rad_per_s", "motor 2", "lw 2 lc rgb '#1f77b4'"}})
        << Panel("(d) clutch normal force", "normal force [N]",
                 {{"normal_force_target_1_N", "target 1", "dt 2 lc rgb '#d62728'"},
                  {"normal_force_1_N", "clutch 1", "lw 2 lc rgb '#d62728'"},
                  {"normal_force_target_2_N", "target 2", "dt 2 lc rgb '#1f77b4'"},
                  {"normal_force_2_N", "clutch 2", "lw 2 lc rgb '#1f77b4'"}})
        << Panel("(e) engine speed", "speed [rad/s]",
                 {{"engine_speed_rad_per_s", "engine", "lw 2 lc rgb 'black'"},
                  {"first_gear_input_speed_rad_per_s", "1st-gear input (r1 x final drive)", "dt 2 lc rgb '#d62728'"},
                  {"second_gear_input_speed_rad_per_s", "2nd-gear input (r2 x final drive)", "dt 2 lc rgb '#1f77b4'"}})
        << Panel("(f) engine and clutch torque", "torque [N m]",
                 {{"engine_torque_Nm", "engine Te", "lw 2 lc rgb 'black'"},
                  {"clutch_torque_1_Nm", "clutch 1", "lc rgb '#d62728'"},
                  {"clutch_torque_2_Nm", "clutch 2", "lc rgb '#1f77b4'"}},
                 true)
        << Panel("(g) transmission output torque", "Tg [N m]", {{"output_torque_Nm", "Tg", "lw 2 lc rgb 'black'"}}, true)
        << "unset multiplot\n";
  const std::string preamble21 =
      "# Fig. 21 panels from upshift.csv. Rerun: gnuplot fig21.gp\n"
      "set datafile separator ','\nset grid\nset key top right font ',8'\n"
      "set arrow from " + FormatNumber(command) + ", graph 0 to " + FormatNumber(command) +
      ", graph 1 nohead dt 3 lc rgb 'gray'\n";
  out.Write(prefix + "fig21.gp", preamble21 + GnuplotPngAndSvg("fig21", fig21.str(), 1200, 1400));
  out.RunGnuplot(prefix + "fig21.gp");

  // Fig. 22: oncoming motor power with and without the spring.
  std::ostringstream fig22;
  fig22 << "set multiplot layout 2,1 title " << GnuplotQuote("Oncoming motor power with and without the aiding spring (Fig. 22)")
        << " noenhanced\n"
        << Panel("electrical power V i of the oncoming motor", "power [W]",
                 {{"motor_power_2_W", "with spring", "lw 2 lc rgb '#1f77b4'"},
                  {"motor_power_2_no_spring_W", "without spring", "lw 2 dt 2 lc rgb '#ff7f0e'"}})
        << Panel("oncoming clamp force (same commands)", "normal force [N]",
                 {{"normal_force_2_N", "with spring", "lw 2 lc rgb '#1f77b4'"},
                  {"normal_force_2_no_spring_N", "without spring", "lw 2 dt 2 lc rgb '#ff7f0e'"}},
                 true)
        << "unset multiplot\n";
  const std::string preamble22 =
      "# Fig. 22 from upshift.csv. Rerun: gnuplot fig22.gp\nset datafile separator ','\nset grid\nset key top left\n";
  out.Write(prefix + "fig22.gp", preamble22 + GnuplotPngAndSvg("fig22", fig22.str(), 1000, 800));
  out.RunGnuplot(prefix + "fig22.gp");

  auto saving = [](double with, double without) { return without != 0.0 ? 1.0 - with / without : 0.0; };
  Json metrics = {
      {"shift_time_s", m.shift_time_s},
      {"fill_phase_s", m.fill_phase_s},
      {"torque_phase_s", m.torque_phase_s},
      {"inertia_phase_s", m.inertia_phase_s},
      {"end_phase_s", m.end_phase_s},
      {"oncoming_lock_time_s", m.lock_time_s < 0 ? Json(nullptr) : Json(m.lock_time_s)},
      {"peak_jerk_m_per_s3", m.peak_jerk_m_per_s3},
      {"output_torque_before_Nm", m.output_torque_before_Nm},
      {"output_torque_after_Nm", m.output_torque_after_Nm},
      {"output_torque_min_Nm", m.output_torque_min_Nm},
      {"output_torque_max_Nm", m.output_torque_max_Nm},
      {"output_torque_dip_Nm", m.output_torque_dip_Nm},
      {"output_torque_rise_Nm", m.output_torque_rise_Nm},
      {"output_torque_lockup_spike_Nm", m.output_torque_spike_Nm},
      {"clutch_energy_1_J", m.clutch_energy_1_J},
      {"clutch_energy_2_J", m.clutch_energy_2_J},
      {"motor_energy_1_J", m.motor_energy_1_J},
      {"motor_energy_2_J", m.motor_energy_2_J},
      {"motor_energy_2_no_spring_J", m.motor_energy_2_no_spring_J},
      {"oncoming_motor_energy_saving_1", saving(m.motor_energy_2_J, m.motor_energy_2_no_spring_J)},
      {"peak_power_1_W", m.peak_power_1_W},
      {"peak_power_2_W", m.peak_power_2_W},
      {"peak_power_2_no_spring_W", m.peak_power_2_no_spring_W},
      {"peak_power_2_engaged_W", m.peak_power_2_engaged_W},
      {"peak_power_2_engaged_no_spring_W", m.peak_power_2_engaged_no_spring_W},
      {"oncoming_engaged_peak_power_saving_1", saving(m.peak_power_2_engaged_W, m.peak_power_2_engaged_no_spring_W)},
      {"peak_current_2_A", m.peak_current_2_A},
      {"peak_current_2_no_spring_A", m.peak_current_2_no_spring_A},
      {"normal_force_2_no_spring_rms_difference_N", m.normal_force_2_no_spring_rms_difference_N},
      {"engine_speed_before_rad_per_s", m.engine_speed_before_rad_per_s},
      {"engine_speed_after_rad_per_s", m.engine_speed_after_rad_per_s},
      {"energy_balance",
       {{"engine_work_J", m.engine_work_J},
        {"driveline_energy_change_J", m.driveline_energy_change_J},
        {"driveline_losses_J", m.driveline_losses_J},
        {"lock_impact_loss_J", m.lock_impact_loss_J},
        {"residual_J", m.energy_balance_residual_J}}},
      {"lock_events", m.lock_events},
      {"unlock_events", m.unlock_events}};
  Json summary = {
      {"kind", "upshift"},
      {"name", spec.name},
      {"title", spec.title},
      {"clutchopt_version", kVersion},
      {"settings",
       {{"friction_law", LawName(spec.settings.friction_law)},
        {"actuator_model", ActuatorModelName(spec.settings.actuator_model)},
        {"saturation", spec.settings.saturation == SaturationModel::exact ? "exact" : "smooth"},
        {"time_step_s", spec.settings.time_step},
        {"control_period_s", spec.settings.control_period},
        {"sample_period_s", spec.settings.sample_period},
        {"pre_shift_time_s", spec.settings.pre_shift_time},
        {"post_shift_time_s", spec.settings.post_shift_time},
        {"end_on_slip", spec.settings.end_on_slip},
        {"shift_command_time_s", result.shift_command_time_s}}},
      {"upshift_fields", FieldsToJson(spec)},
      {"metrics", metrics},
      {"paper",
       {{"source", "Liu et al. 2017, Figs. 21-22 and text"},
        {"shift_time_s", 0.9},
        {"fill_phase_s", 0.1},
        {"torque_phase_s", 0.2},
        {"inertia_phase_s", 0.6},
        {"output_torque", "no spike"},
        {"oncoming_motor_power_saving_1", 0.30}}},
      {"simulation_wall_time_s", seconds},
      {"samples", result.samples.size()},
      {"parameters", ParametersToJson(params)},
      {"files", {prefix + "upshift.csv", prefix + "fig21.gp", prefix + "fig21.png", prefix + "fig21.svg",
                 prefix + "fig22.gp", prefix + "fig22.png", prefix + "fig22.svg"}}};
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

Json RunUpshift(const UpshiftSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                const std::string& prefix) {
  return WriteUpshift(spec, params, ComputeUpshift(spec, params), out, prefix);
}

void RunUpshiftIntoFolder(const UpshiftSpec& spec, const ResolvedParameters& params, const std::string& out_folder,
                          const std::string& written_by, const std::vector<std::filesystem::path>& inputs) {
  OutputDirectory out(out_folder, written_by, inputs);
  const Json summary = RunUpshift(spec, params, out);
  out.Commit();
  const Json& m = summary["metrics"];
  std::fprintf(stderr,
               "clutchopt: shift %.3f s (fill %.3f, torque %.3f, inertia %.3f), peak jerk %.1f m/s^3, torque dip %.0f N*m, "
               "clutch-2 heat %.0f J, oncoming motor %.2f J (%.2f J without spring)\n",
               m["shift_time_s"].get<double>(), m["fill_phase_s"].get<double>(), m["torque_phase_s"].get<double>(),
               m["inertia_phase_s"].get<double>(), m["peak_jerk_m_per_s3"].get<double>(),
               m["output_torque_dip_Nm"].get<double>(), m["clutch_energy_2_J"].get<double>(),
               m["motor_energy_2_J"].get<double>(), m["motor_energy_2_no_spring_J"].get<double>());
  std::fprintf(stderr, "clutchopt: wrote %s/{upshift.csv,summary.json,fig21.gp,fig21.png,fig21.svg,fig22.*}\n",
               out.target().c_str());
}

namespace {

void CheckUpshiftSection(const TomlContext& section, const ResolvedParameters& params) {
  const UpshiftSpec spec = ReadUpshiftSpec(section);
  const toml::table* shift = section.Table("shift");
  const toml::node* clamp = shift ? shift->get("clamp_force") : nullptr;
  CheckUpshiftReach(spec, params.params, section.Where(clamp) + section.path + ".");
  // The dynamics' condition on the actuator the shift runs with, the study's (CheckUpshiftSpec
  // checked the spec's own): refused before the first case of the study, not when it simulates.
  try {
    ValidateDynamics(params.params, spec.params.dynamics);
  } catch (const std::invalid_argument& error) {
    throw InputError(section.Where(nullptr) + section.path + ": " + error.what());
  }
}

Json RunUpshiftSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                       const std::string& folder) {
  return RunUpshift(ReadUpshiftSpec(section), params, out, folder + "/");
}

}  // namespace

double UpshiftRunTime_s(const UpshiftSpec& spec) {
  const ShiftParams<double>& shift = spec.params.shift;
  return spec.settings.pre_shift_time + shift.fill_duration + shift.torque_phase_duration + shift.inertia_phase_duration +
         shift.end_phase_duration + spec.settings.post_shift_time;
}

SectionWork EstimateUpshiftWork(const UpshiftSpec& spec) {
  const double run_time = UpshiftRunTime_s(spec);
  const double steps = std::ceil(run_time / spec.settings.time_step * (1.0 - 1e-12));
  const double rows = std::floor(run_time / spec.settings.sample_period * (1.0 + 1e-12)) + 1.0;
  return {steps + rows, FormatWorkCount(steps) + " RK4 steps + " + FormatWorkCount(rows) + " samples"};
}

namespace {

// The key table: the section's keys, then each group's model fields.
std::vector<KeyRow> UpshiftKeyRows() {
  std::vector<KeyRow> rows = KeyRows<UpshiftSectionSettings>(kUpshiftFields);
  for (const auto& group : Groups()) {
    const auto fields = [&group](UpshiftSpec& spec, auto&& visit) {
      VisitSpecFields(spec, [&](const char* name, double& value, const FieldInfo& info) {
        if (group == name) visit(value, ModelFieldSetting(info));
      });
    };
    const std::vector<KeyRow> more = KeyRows<UpshiftSpec>(fields, group + ".");
    rows.insert(rows.end(), more.begin(), more.end());
  }
  return rows;
}

}  // namespace

StudySectionKind UpshiftSectionKind() {
  return SingleRunKind{.check = CheckUpshiftSection,
                       .run = RunUpshiftSection,
                       .keys = UpshiftKeyRows,
                       .estimate = EstimateOfSpec<ReadUpshiftSpec, EstimateUpshiftWork>};
}

}  // namespace clutchopt
