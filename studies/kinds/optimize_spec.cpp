// The readers of an [[optimize]] table, one per problem, and its keys
// (studies/kinds/optimize_spec.hpp).
#include "studies/kinds/optimize_spec.hpp"

#include <algorithm>
#include <cmath>
#include <string_view>
#include <utility>

#include "studies/io/key_table.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/kinds/optimize_fields.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;

namespace {

OptimizeSectionSpec ReadPidSpec(const TomlContext& context);
OptimizeSectionSpec ReadCalibrationSpec(const TomlContext& context);

// The keys of an [[optimize]] table, declared once (studies/io/setting_fields.hpp): the
// reading, the keys a table may hold and the docs' key table come from these lists. The
// defaults are the members' initialisers, the solver settings' those a problem's *Defaults()
// sets. Rules between keys (a time before the duration, one bound of two, a key only one
// scenario kind takes) stay with the readers. A value given in ms or mm in the file is
// visited as a local in that unit and written back in SI, with the arithmetic the readers
// used before the keys were declared (so the values are bit-identical).
constexpr const char* kProblemNames[] = {"sizing", "pid_gains", "calibration", "co_design"};
constexpr const char* kOptimizeDiaphragmNames[] = {"upward", "downward"};

// Every problem's table starts with these.
constexpr auto kHeadFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
  visit(spec.title, SettingInfo{.key = "title", .description = "plot title"});
  visit(spec.problem, SettingInfo{.key = "problem",
                                  .values = kProblemNames,
                                  .description = "Problem 1, 2, 3b or 3a; the keys of each are below, prefixed by its name"});
};

// Problem 1 (also [[optimum_surface]]'s problem per cell and [robust.sizing]).
constexpr auto kSizingProblemFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  visit(spec.diaphragm, SettingInfo{.key = "diaphragm", .values = kOptimizeDiaphragmNames, .description = "its laws replace the study's diaphragm's; the diaphragm.* values you set are kept"});
  visit(spec.design.target_normal_force, PositiveSetting("target_normal_force_N", "N", "Fn at the end of the engagement travel"));
  visit(spec.design.travel_points, SettingInfo{.key = "travel_points",
                                               .lower = 3,
                                               .upper = 2001,
                                               .description = "grid over [0, lp*] of the constraints over the travel"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("objective", "table", "what is minimised or maximised (`objective.` keys below)",
                                     Presence::required));
  visit(by_section, BySectionSetting("variable", "array of tables",
                                     "actuator parameters (keys: [[optimize]]'s `variable[].`)", Presence::required));
  visit(by_section, BySectionSetting("constraint", "array of tables",
                                     "quasi-static constraints, none is fine (keys: [[optimize]]'s `constraint[].`)"));
};
constexpr auto kSizingFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  kHeadFields(spec, visit);
  kSizingProblemFields(spec, visit);
  kSolverFields(spec, visit);
};

constexpr const char* kObjectiveMeasureNames[] = {"peak_abs", "at_target", "cycle_energy"};  // ObjectiveMeasure's order
constexpr const char* kObjectiveSenseNames[] = {"minimize", "maximize"};                      // ObjectiveSense's order
constexpr auto kObjectiveFields = [](QuasiStaticObjectiveSpec& o, auto&& visit) {
  visit(o.measure, SettingInfo{.key = "measure",
                               .values = kObjectiveMeasureNames,
                               .description = "peak |quantity| over the travel, quantity at the target force, or the cycle's "
                                              "motor energy"});
  visit(o.quantity, SettingInfo{.key = "quantity", .description = "a quasi-static output (`clutchopt quasi-static`); peak_abs, at_target"});
  visit(o.sense, SettingInfo{.key = "sense", .values = kObjectiveSenseNames, .description = "of the objective"});
  visit(o.scale, SettingInfo{.key = "scale", .description = "0: |objective at the start|, or 1"});
  visit(o.energy_smoothing_torque,
        PositiveSetting("energy_smoothing_torque_Nm", "N·m", "w of the smooth positive part of the power (cycle_energy)"));
};

// Problem 2.
constexpr auto kPidFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  kHeadFields(spec, visit);
  PidTuningSpec& pid = spec.pid;
  ReadBySection by_section;
  visit(by_section, BySectionSetting("variable", "array of tables",
                                     "controller gains `controller.NAME` (keys: [[optimize]]'s `variable[].`)",
                                     Presence::required));
  visit(by_section, BySectionSetting("scenario", "array of tables", "`pid_gains: scenario[].` below",
                                     Presence::required));
  visit(pid.step_time, SettingInfo{.key = "step_time_s", .unit = "s", .description = "time of the step t0, in [0, duration_s)"});
  visit(pid.duration, PositiveSetting("duration_s", "s", "end of each simulation"));
  visit(pid.rk4_step, kRk4StepSetting);
  visit(pid.sample_interval, PositiveSetting("sample_interval_s", "s", "samples of the ITAE and of the constraints"));
  visit(pid.overshoot_max, SettingInfo{.key = "overshoot_max", .description = "of the step, 0 <= overshoot_max <= settle_band"});
  visit(pid.settle_band, PositiveSetting("settle_band", "", "settling band, fraction of the step"));
  visit(pid.settle_by, PositiveSetting("settle_by_s", "s", "within the band from this time after t0 on"));
  kSolverFields(spec, visit);
};
enum class PidScenarioKind { step, disturbance };
constexpr const char* kPidScenarioKindNames[] = {"step", "disturbance"};  // PidScenarioKind's order
constexpr SettingInfo kStepTargetSetting{.key = "target_normal_force_N",
                                         .unit = "N",
                                         .lower = 0.0,
                                         .upper = 5000.0,
                                         .open_lower = true,
                                         .presence = Presence::by_rule,
                                         .description = "the target normal force of the step; required for step, refused "
                                                        "for disturbance"};
constexpr auto kPidScenarioFields = [](PidScenario& s, auto&& visit) {
  PidScenarioKind kind = s.disturbance ? PidScenarioKind::disturbance : PidScenarioKind::step;
  visit(kind, SettingInfo{.key = "kind",
                          .values = kPidScenarioKindNames,
                          .description = "a step of the target force, or a push at the piston holding a travel"});
  s.disturbance = kind == PidScenarioKind::disturbance;
  visit(s.diaphragm, SettingInfo{.key = "diaphragm", .values = kOptimizeDiaphragmNames, .description = "the scenario's diaphragm's laws; the diaphragm.* values you set are kept"});
  visit(s.target_normal_force, kStepTargetSetting);
  double hold_mm = s.hold_piston_travel * 1e3;  // mm in the file, m in PidScenario
  visit(hold_mm, SettingInfo{.key = "hold_piston_travel_mm",
                             .unit = "mm",
                             .lower = 0.0,
                             .upper = 10.0,
                             .open_lower = true,
                             .description = "disturbance only: the piston travel held"});
  if (s.disturbance) s.hold_piston_travel = hold_mm * 1e-3;
  visit(s.disturbance_force, SettingInfo{.key = "disturbance_force_N",
                                         .unit = "N",
                                         .lower = -1000.0,
                                         .upper = 1000.0,
                                         .description = "disturbance only: the push at the piston"});
  visit(s.disturbance_time, PositiveSetting("disturbance_time_s", "s", "disturbance only: time of the push, < duration_s"));
};

// Problem 3b.
constexpr auto kCalibrationFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  kHeadFields(spec, visit);
  CalibrationSpec& c = spec.calibration;
  ReadBySection by_section;
  visit(by_section, BySectionSetting("variable", "array of tables",
                                     "actuator parameters (keys: [[optimize]]'s `variable[].`)", Presence::required));
  visit(by_section, BySectionSetting("scenario", "array of tables", "`calibration: scenario[].` below",
                                     Presence::required));
  visit(c.motor_angle_step, PositiveSetting("motor_angle_step_rad", "rad", "the motor angle step"));
  visit(c.step_time, SettingInfo{.key = "step_time_s", .unit = "s", .description = "time of the step, in [0, duration_s)"});
  visit(c.duration, PositiveSetting("duration_s", "s", "end of each simulation; the response must come before it"));
  visit(c.rk4_step, kRk4StepSetting);
  visit(c.sample_interval, PositiveSetting("sample_interval_s", "s", "samples of the response"));
  visit(c.response_fraction, SettingInfo{.key = "response_fraction",
                                         .lower = 0.0,
                                         .upper = 1.0,
                                         .open_lower = true,
                                         .open_upper = true,
                                         .description = "the response time is the time at this fraction of the step"});
  kSolverFields(spec, visit);
};
constexpr auto kCalibrationScenarioFields = [](CalibrationScenario& s, auto&& visit) {
  visit(s.diaphragm, SettingInfo{.key = "diaphragm", .values = kOptimizeDiaphragmNames, .description = "the scenario's diaphragm's laws; the diaphragm.* values you set are kept"});
  visit(s.with_spring, SettingInfo{.key = "with_spring", .description = "false: Fp = Ks = 0"});
  double response_time_ms = s.response_time * 1e3;  // ms in the file, s in the scenario
  SettingInfo info = PositiveSetting("response_time_ms", "ms", "the published response time");
  info.presence = Presence::required;
  visit(response_time_ms, info);
  s.response_time = response_time_ms * 1e-3;
};

// Problem 3a.
constexpr const char* kMotorPowerNames[] = {"electrical", "mechanical"};  // MotorPowerMeasure's order
constexpr auto kCoDesignFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  kHeadFields(spec, visit);
  CoDesignSpec& c = spec.co_design;
  visit(spec.aiding_spring, SettingInfo{.key = "aiding_spring", .description = "false removes the spring (Fp = Ks = 0)"});
  visit(c.power, SettingInfo{.key = "power", .values = kMotorPowerNames, .description = "the peak power minimised: V i or Km i wm"});
  double response_time_max_ms = c.response_time_max * 1e3;  // ms in the file, s in the spec
  visit(response_time_max_ms, PositiveSetting("response_time_max_ms", "ms", "bound on t90 of every scenario"));
  c.response_time_max = response_time_max_ms * 1e-3;
  visit(c.response_fraction, SettingInfo{.key = "response_fraction",
                                         .lower = 0.0,
                                         .upper = 1.0,
                                         .open_lower = true,
                                         .open_upper = true,
                                         .description = "t90: the fraction of the step"});
  visit(c.overshoot_max, SettingInfo{.key = "overshoot_max", .description = "of the step, 0 <= overshoot_max <= settle_band"});
  visit(c.settle_band, PositiveSetting("settle_band", "", "settling band, fraction of the step"));
  visit(c.settle_by, PositiveSetting("settle_by_s", "s", "within the band from this time after t0 on"));
  visit(c.step_time, SettingInfo{.key = "step_time_s", .unit = "s", .description = "time of the step t0, in [0, duration_s)"});
  visit(c.duration, PositiveSetting("duration_s", "s", "end of each simulation, > step_time_s + response_time_max_ms"));
  visit(c.rk4_step, kRk4StepSetting);
  visit(c.sample_interval, PositiveSetting("sample_interval_s", "s", "samples of the trajectory and of the power, >= rk4_step_s"));
  visit(c.response_sample_interval,
        PositiveSetting("response_sample_interval_s", "s", "samples of the Fn constraints, a whole multiple of sample_interval_s"));
  visit(c.travel_points, SettingInfo{.key = "travel_points",
                                     .lower = 3,
                                     .upper = 2001,
                                     .description = "grid of the mechanism constraints over the travel"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("variable", "array of tables",
                                     "actuator parameters and controller gains, at most 9 (keys: [[optimize]]'s `variable[].`)",
                                     Presence::required));
  visit(by_section, BySectionSetting("scenario", "array of tables",
                                     "steps, one per diaphragm and target force (`scenario[].` below)",
                                     Presence::required));
  visit(by_section, BySectionSetting("constraint", "array of tables",
                                     "Problem 1's mechanism constraints for both diaphragms (keys: [[optimize]]'s `constraint[].`)"));
  kSolverFields(spec, visit);
};
constexpr auto kCoDesignScenarioFields = [](PidScenario& s, auto&& visit) {
  visit(s.diaphragm, SettingInfo{.key = "diaphragm", .values = kOptimizeDiaphragmNames, .description = "the scenario's diaphragm's laws; the diaphragm.* values you set are kept"});
  visit(s.target_normal_force, kScenarioTargetSetting);
};

// Each problem's solver defaults, set before its table is read; every closed-loop problem
// allows 200 evaluations per start.
OptimizeSectionSpec ClosedLoopDefaults(const char* problem, std::vector<std::string> solvers, double relative_tolerance) {
  OptimizeSectionSpec spec;
  spec.problem = problem;
  spec.solvers = std::move(solvers);
  spec.options.relative_tolerance = relative_tolerance;
  spec.options.max_evaluations = 200;
  return spec;
}
OptimizeSectionSpec PidDefaults() { return ClosedLoopDefaults("pid_gains", {"slsqp", "cobyla"}, 1e-4); }
OptimizeSectionSpec CalibrationDefaults() { return ClosedLoopDefaults("calibration", {"ipopt", "slsqp"}, 1e-6); }
OptimizeSectionSpec CoDesignDefaults() {
  OptimizeSectionSpec spec = ClosedLoopDefaults("co_design", {"slsqp"}, 1e-5);
  // Scaled: 1e-4 of the start's peak power (~6 mW) and of r·overshoot_max (~6 mN). SLSQP
  // approaches the many nearly active epigraph rows from outside by ~1e-6 of the scale.
  spec.options.feasibility_tolerance = 1e-4;
  return spec;
}

/// Every scenario of [[path.scenario]] (at least one), each read by `read`.
template <class Read>
void ReadScenarios(const TomlContext& context, Read&& read) {
  const toml::array* scenarios = ArrayOfTables(context, "scenario");
  if (!scenarios || scenarios->empty())
    throw InputError(context.Where(nullptr) + context.Field("scenario") + ": missing; at least one [[" + context.path + ".scenario]]");
  for (std::size_t k = 0; k < scenarios->size(); ++k) read(Element(context, *scenarios, k, "scenario"));
}

}  // namespace

OptimizeSectionSpec ReadOptimizeSpec(const TomlContext& context) {
  OptimizeSectionSpec probe;
  setting_fields::Read(context, probe.problem, FieldInfoOf<OptimizeSectionSpec>(kHeadFields, "problem"));
  if (probe.problem == "pid_gains") return ReadPidSpec(context);
  if (probe.problem == "calibration") return ReadCalibrationSpec(context);
  if (probe.problem == "co_design") return ReadCoDesignSpec(context);
  context.CheckKeys(SettingKeys<OptimizeSectionSpec>(kSizingFields));
  OptimizeSectionSpec spec;
  ReadSettingValues(context, spec, kHeadFields);
  ReadSizingProblem(context, spec);
  return spec;
}

std::vector<std::string> SizingProblemKeys(std::vector<std::string> keys) {
  return SettingKeys<OptimizeSectionSpec>(kSolverFields, SettingKeys<OptimizeSectionSpec>(kSizingProblemFields, std::move(keys)));
}

void ReadSizingProblem(const TomlContext& context, OptimizeSectionSpec& spec) {
  ReadSettingValues(context, spec, kSizingProblemFields);
  ReadSolverOptions(context, spec);

  const toml::table* objective = context.Table("objective");
  if (!objective) throw InputError(context.Where(nullptr) + context.Field("objective") + ": missing; expected a table [" + context.path + ".objective]");
  {
    const TomlContext o{*objective, context.file, context.Field("objective")};
    ReadSettings(o, spec.design.objective, kObjectiveFields);
    const auto outputs = QuasiStaticOutputNames();
    if (spec.design.objective.measure != ObjectiveMeasure::cycle_energy &&
        std::find(outputs.begin(), outputs.end(), spec.design.objective.quantity) == outputs.end())
      throw InputError(o.Where(objective->get("quantity")) + o.Field("quantity") + ": '" + spec.design.objective.quantity +
                       "' is no quasi-static output; expected one of: " + JoinNames(outputs));
  }

  spec.design.variables = ReadDesignVariables(context, DesignVariableKind::actuator);
  spec.design.constraints = ReadQuasiStaticConstraints(context);
}

namespace {

OptimizeSectionSpec ReadPidSpec(const TomlContext& context) {
  OptimizeSectionSpec spec = PidDefaults();
  ReadSettings(context, spec, kPidFields);
  ReadSolverOptions(context, spec);
  PidTuningSpec& pid = spec.pid;
  CheckStepTimeAndWork(context, pid.step_time, pid.duration, pid.rk4_step, pid.sample_interval);
  if (pid.overshoot_max < 0.0 || pid.settle_band < pid.overshoot_max)
    throw InputError(context.Where(nullptr) + context.path + ": need 0 <= overshoot_max <= settle_band");
  pid.variables = ReadDesignVariables(context, DesignVariableKind::controller);
  ReadScenarios(context, [&](const TomlContext& c) {
    PidScenario scenario;
    ReadSettings(c, scenario, kPidScenarioFields);
    if (scenario.disturbance) {
      if (c.table.get("target_normal_force_N"))
        throw InputError(c.Where(c.table.get("target_normal_force_N")) + c.Field("target_normal_force_N") +
                         ": not for kind = \"disturbance\" (it holds hold_piston_travel_mm)");
      if (scenario.disturbance_time >= pid.duration)
        throw InputError(c.Where(c.table.get("disturbance_time_s")) + c.Field("disturbance_time_s") + ": must be < duration_s");
    } else {
      for (const char* key : {"hold_piston_travel_mm", "disturbance_force_N", "disturbance_time_s"})
        if (c.table.get(key))
          throw InputError(c.Where(c.table.get(key)) + c.Field(key) + ": only for kind = \"disturbance\"");
      if (!c.table.get(kStepTargetSetting.key)) {
        SettingInfo required = kStepTargetSetting;
        required.description = kScenarioTargetSetting.description;
        throw setting_fields::Missing(c, required, true, false);
      }
    }
    pid.scenarios.push_back(scenario);
  });
  return spec;
}

OptimizeSectionSpec ReadCalibrationSpec(const TomlContext& context) {
  OptimizeSectionSpec spec = CalibrationDefaults();
  ReadSettings(context, spec, kCalibrationFields);
  ReadSolverOptions(context, spec);
  CalibrationSpec& c = spec.calibration;
  CheckStepTimeAndWork(context, c.step_time, c.duration, c.rk4_step, c.sample_interval);
  c.variables = ReadDesignVariables(context, DesignVariableKind::actuator);
  ReadScenarios(context, [&](const TomlContext& e) {
    CalibrationScenario scenario;
    ReadSettings(e, scenario, kCalibrationScenarioFields);
    c.scenarios.push_back(scenario);
  });
  return spec;
}

}  // namespace

OptimizeSectionSpec ReadCoDesignSpec(const TomlContext& context, bool nested) {
  OptimizeSectionSpec spec = CoDesignDefaults();
  if (nested) {  // part of another section: no name (that section refuses one)
    ReadSettings(context, spec, [](OptimizeSectionSpec& s, auto&& visit) {
      kCoDesignFields(s, [&](auto& value, SettingInfo info) {
        if (std::string_view(info.key) == "name") info.presence = Presence::optional;
        visit(value, info);
      });
    });
  } else {
    ReadSettings(context, spec, kCoDesignFields);
  }
  ReadSolverOptions(context, spec);
  CoDesignSpec& c = spec.co_design;
  const auto field = [&](const std::string& key) { return context.Where(context.table.get(key)) + context.Field(key); };
  if (c.overshoot_max < 0.0 || c.settle_band < c.overshoot_max)
    throw InputError(context.Where(nullptr) + context.path + ": need 0 <= overshoot_max <= settle_band");
  if (c.step_time < 0.0 || c.step_time >= c.duration) throw InputError(field("step_time_s") + ": must lie in [0, duration_s)");
  if (c.sample_interval < c.rk4_step) throw InputError(field("sample_interval_s") + ": must be at least rk4_step_s");
  CheckClosedLoopWork(context, c.duration, c.rk4_step, c.sample_interval);
  const double stride = c.response_sample_interval / c.sample_interval;
  if (stride < 1.0 - 1e-9 || std::abs(stride - std::round(stride)) > 1e-6 * stride)
    throw InputError(field("response_sample_interval_s") + ": must be a whole multiple of sample_interval_s (" +
                     FormatNumber(c.sample_interval) + " s)");
  if (c.step_time + c.response_time_max >= c.duration)
    throw InputError(field("duration_s") + ": must exceed step_time_s + response_time_max_ms so that t90 can be reached");
  c.variables = ReadDesignVariables(context, DesignVariableKind::actuator_or_controller);
  if (c.variables.size() > static_cast<std::size_t>(CoDesignProblem::kMaxDesignVariables))
    throw InputError(context.Where(nullptr) + context.Field("variable") + ": at most " +
                     std::to_string(CoDesignProblem::kMaxDesignVariables) + " design variables");
  const toml::array* variables = ArrayOfTables(context, "variable");
  for (std::size_t k = 0; k < c.variables.size(); ++k) {
    const std::string& name = c.variables[k].parameter;
    const TomlContext v = Element(context, *variables, k, "variable");
    if (name.starts_with("diaphragm."))
      throw InputError(v.Where(v.table.get("parameter")) + v.Field("parameter") + ": '" + name +
                       "': the diaphragm is set by each scenario, not designed");
    if (!spec.aiding_spring && name.starts_with("spring."))
      throw InputError(v.Where(v.table.get("parameter")) + v.Field("parameter") + ": '" + name +
                       "' cannot vary with aiding_spring = false (the spring is removed)");
  }
  ReadScenarios(context, [&](const TomlContext& e) {
    PidScenario scenario;
    ReadSettings(e, scenario, kCoDesignScenarioFields);
    c.scenarios.push_back(scenario);
  });
  c.mechanism_constraints = ReadQuasiStaticConstraints(context);
  bool mechanism_variable = false;
  for (const auto& v : c.variables) mechanism_variable = mechanism_variable || !v.parameter.starts_with("controller.");
  if (!c.mechanism_constraints.empty() && !mechanism_variable)
    throw InputError(context.Where(nullptr) + context.Field("constraint") +
                     ": quasi-static constraints need at least one actuator parameter among the variables "
                     "(with controller gains only they are constants)");
  return spec;
}

namespace {

/// `rows` with `prefix` before each key.
std::vector<KeyRow> Prefixed(std::vector<KeyRow> rows, const std::string& prefix) {
  for (auto& row : rows) row.key = prefix + row.key;
  return rows;
}

/// `solvers`' default, `["ipopt", "slsqp"]`, as the docs show a default.
std::string SolversDefault(const OptimizeSectionSpec& defaults) {
  std::string names;
  for (const auto& solver : defaults.solvers) names += (names.empty() ? "\"" : ", \"") + solver + "\"";
  return "default `[" + names + "]`";
}

/// The rows of a problem's own keys (its list without the head), prefixed by "PROBLEM: ",
/// its solvers' default filled in.
template <class FieldList>
std::vector<KeyRow> ProblemRows(const OptimizeSectionSpec& defaults, FieldList&& fields, const std::vector<KeyRow>& extra) {
  std::vector<KeyRow> rows;
  for (auto& row : KeyRowsOf(defaults, fields)) {
    if (row.key == "name" || row.key == "title" || row.key == "problem") continue;
    if (row.key == "solvers") row.range_default = SolversDefault(defaults);
    rows.push_back(row);
  }
  rows.insert(rows.end(), extra.begin(), extra.end());
  return Prefixed(rows, defaults.problem + ": ");
}

}  // namespace

std::vector<KeyRow> SizingKeyRows(const std::string& prefix) {
  std::vector<KeyRow> rows = KeyRows<OptimizeSectionSpec>(kSizingFields, prefix);
  for (auto& row : rows)
    if (row.key == prefix + "solvers") row.range_default = SolversDefault(OptimizeSectionSpec{});
  for (auto&& more : {KeyRows<QuasiStaticObjectiveSpec>(kObjectiveFields, prefix + "objective."),
                      KeyRows<DesignVariableSpec>(kDesignVariableFields, prefix + "variable[]."),
                      KeyRows<QuasiStaticConstraintSpec>(kQuasiStaticConstraintFields, prefix + "constraint[].")})
    rows.insert(rows.end(), more.begin(), more.end());
  return rows;
}

std::vector<KeyRow> CoDesignKeyRows(const std::string& prefix, const std::vector<std::string>& without) {
  std::vector<KeyRow> rows;
  for (const auto& row : KeyRowsOf(CoDesignDefaults(), kCoDesignFields))
    if (std::find(without.begin(), without.end(), row.key) == without.end()) rows.push_back(row);
  for (const auto& row : KeyRows<PidScenario>(kCoDesignScenarioFields, "scenario[].")) rows.push_back(row);
  return Prefixed(rows, prefix);
}

std::vector<KeyRow> OptimizeKeyRows() {
  std::vector<KeyRow> rows = KeyRows<OptimizeSectionSpec>(kHeadFields);
  for (auto&& more :
       {KeyRows<DesignVariableSpec>(kDesignVariableFields, "variable[]."),
        KeyRows<QuasiStaticConstraintSpec>(kQuasiStaticConstraintFields, "constraint[]."),
        ProblemRows(OptimizeSectionSpec{}, kSizingFields, KeyRows<QuasiStaticObjectiveSpec>(kObjectiveFields, "objective.")),
        ProblemRows(PidDefaults(), kPidFields, KeyRows<PidScenario>(kPidScenarioFields, "scenario[].")),
        ProblemRows(CalibrationDefaults(), kCalibrationFields, KeyRows<CalibrationScenario>(kCalibrationScenarioFields, "scenario[].")),
        ProblemRows(CoDesignDefaults(), kCoDesignFields, KeyRows<PidScenario>(kCoDesignScenarioFields, "scenario[]."))})
    rows.insert(rows.end(), more.begin(), more.end());
  return rows;
}

}  // namespace clutchopt
