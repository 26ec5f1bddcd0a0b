// The readers of an [[optimize]] table, one per problem (studies/kinds/optimize_spec.hpp).
#include "studies/kinds/optimize_spec.hpp"

#include <algorithm>
#include <cmath>

#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/kinds/optimize_common.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;

namespace {

OptimizeSectionSpec ReadPidSpec(const TomlContext& context);
OptimizeSectionSpec ReadCalibrationSpec(const TomlContext& context);

// The sizing problem's numeric settings (studies/io/setting_fields.hpp; the default is
// QuasiStaticDesignSpec's): the travel grid of the over-travel figures.
constexpr auto kSizingFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  visit(spec.design.travel_points, SettingInfo{"travel_points", "", 3, 2001});
};

// A pid_gains disturbance scenario's ranges: the held piston travel (in mm in the file, m in
// PidScenario) and the push at the piston; disturbance_time_s is > 0 and before duration_s.
struct DisturbanceSettings {
  double hold_piston_travel_mm = 0.0;
  double disturbance_force = 0.0;
};
constexpr auto kDisturbanceFields = [](DisturbanceSettings& s, auto&& visit) {
  visit(s.hold_piston_travel_mm, SettingInfo{"hold_piston_travel_mm", "mm", 0.0, 10.0, true});
  visit(s.disturbance_force, SettingInfo{"disturbance_force_N", "N", -1000.0, 1000.0});
};

// calibration's response fraction (the others: > 0, rk4_step_s shared, cross-field rules).
constexpr auto kCalibrationFields = [](CalibrationSpec& c, auto&& visit) {
  visit(c.response_fraction, SettingInfo{"response_fraction", "", 0.0, 1.0, true, true});
};

}  // namespace

OptimizeSectionSpec ReadOptimizeSpec(const TomlContext& context) {
  const std::string problem = context.String("problem").value_or("sizing");
  if (problem == "pid_gains") return ReadPidSpec(context);
  if (problem == "calibration") return ReadCalibrationSpec(context);
  if (problem == "co_design") return ReadCoDesignSpec(context);
  if (problem != "sizing")
    throw InputError(context.Where(context.table.get("problem")) + context.Field("problem") + ": '" + problem +
                     "'; expected sizing, pid_gains, calibration or co_design");
  context.CheckKeys(WithSolverKeys({"name", "title", "problem", "diaphragm", "target_normal_force_N", "travel_points",
                                    "objective", "variable", "constraint"}));
  OptimizeSectionSpec spec;
  spec.name = context.RequireString("name");
  spec.title = context.String("title").value_or("");
  ReadSizingProblem(context, spec);
  return spec;
}

void ReadSizingProblem(const TomlContext& context, OptimizeSectionSpec& spec) {
  if (const auto d = context.String("diaphragm")) {
    if (*d != "upward" && *d != "downward")
      throw InputError(context.Where(context.table.get("diaphragm")) + context.Field("diaphragm") + ": '" + *d +
                       "' is not a diaphragm; expected upward or downward");
    spec.diaphragm = *d;
  }
  spec.design.target_normal_force = Positive(context, "target_normal_force_N", 3000.0);
  ReadSettingValues(context, spec, kSizingFields);
  ReadSolverOptions(context, spec);

  const toml::table* objective = context.Table("objective");
  if (!objective) throw InputError(context.Where(nullptr) + context.Field("objective") + ": missing; expected a table [" + context.path + ".objective]");
  {
    const TomlContext o{*objective, context.file, context.Field("objective")};
    o.CheckKeys({"measure", "quantity", "sense", "scale", "energy_smoothing_torque_Nm"});
    const std::string measure = o.String("measure").value_or("peak_abs");
    if (measure == "peak_abs") spec.design.objective.measure = ObjectiveMeasure::peak_abs;
    else if (measure == "at_target") spec.design.objective.measure = ObjectiveMeasure::at_target;
    else if (measure == "cycle_energy") spec.design.objective.measure = ObjectiveMeasure::cycle_energy;
    else throw InputError(o.Where(objective->get("measure")) + o.Field("measure") + ": '" + measure + "'; expected peak_abs, at_target or cycle_energy");
    spec.design.objective.quantity = o.String("quantity").value_or(spec.design.objective.quantity);
    const auto outputs = QuasiStaticOutputNames();
    if (spec.design.objective.measure != ObjectiveMeasure::cycle_energy &&
        std::find(outputs.begin(), outputs.end(), spec.design.objective.quantity) == outputs.end())
      throw InputError(o.Where(objective->get("quantity")) + o.Field("quantity") + ": '" + spec.design.objective.quantity +
                       "' is no quasi-static output; expected one of: " + JoinNames(outputs));
    const std::string sense = o.String("sense").value_or("minimize");
    if (sense != "minimize" && sense != "maximize")
      throw InputError(o.Where(objective->get("sense")) + o.Field("sense") + ": '" + sense + "'; expected minimize or maximize");
    spec.design.objective.sense = sense == "minimize" ? ObjectiveSense::minimize : ObjectiveSense::maximize;
    spec.design.objective.scale = o.Number("scale").value_or(0.0);
    spec.design.objective.energy_smoothing_torque = Positive(o, "energy_smoothing_torque_Nm", spec.design.objective.energy_smoothing_torque);
  }

  spec.design.variables = ReadDesignVariables(context, DesignVariableKind::actuator);
  spec.design.constraints = ReadQuasiStaticConstraints(context);
}

namespace {

OptimizeSectionSpec ReadPidSpec(const TomlContext& context) {
  context.CheckKeys(WithSolverKeys({"name", "title", "problem", "variable", "scenario", "step_time_s", "duration_s",
                                    "rk4_step_s", "sample_interval_s", "overshoot_max", "settle_band", "settle_by_s"}));
  OptimizeSectionSpec spec;
  spec.problem = "pid_gains";
  spec.name = context.RequireString("name");
  spec.title = context.String("title").value_or("");
  spec.solvers = {"slsqp", "cobyla"};
  spec.options.relative_tolerance = 1e-4;
  spec.options.max_evaluations = 200;
  ReadSolverOptions(context, spec);
  PidTuningSpec& pid = spec.pid;
  pid.step_time = context.Number("step_time_s").value_or(pid.step_time);
  pid.duration = Positive(context, "duration_s", pid.duration);
  pid.rk4_step = ReadRk4Step(context, pid.rk4_step);
  pid.sample_interval = Positive(context, "sample_interval_s", pid.sample_interval);
  pid.overshoot_max = context.Number("overshoot_max").value_or(pid.overshoot_max);
  pid.settle_band = Positive(context, "settle_band", pid.settle_band);
  pid.settle_by = Positive(context, "settle_by_s", pid.settle_by);
  if (pid.step_time < 0.0 || pid.step_time >= pid.duration)
    throw InputError(context.Where(context.table.get("step_time_s")) + context.Field("step_time_s") + ": must lie in [0, duration_s)");
  CheckClosedLoopWork(context, pid.duration, pid.rk4_step, pid.sample_interval);
  if (pid.overshoot_max < 0.0 || pid.settle_band < pid.overshoot_max)
    throw InputError(context.Where(nullptr) + context.path + ": need 0 <= overshoot_max <= settle_band");
  pid.variables = ReadDesignVariables(context, DesignVariableKind::controller);
  const toml::array* scenarios = ArrayOfTables(context, "scenario");
  if (!scenarios || scenarios->empty())
    throw InputError(context.Where(nullptr) + context.Field("scenario") + ": missing; at least one [[" + context.path + ".scenario]]");
  for (std::size_t k = 0; k < scenarios->size(); ++k) {
    const TomlContext c = Element(context, *scenarios, k, "scenario");
    c.CheckKeys({"kind", "diaphragm", "target_normal_force_N", "hold_piston_travel_mm", "disturbance_force_N",
                 "disturbance_time_s"});
    PidScenario scenario;
    scenario.diaphragm = c.String("diaphragm").value_or("upward");
    if (scenario.diaphragm != "upward" && scenario.diaphragm != "downward")
      throw InputError(c.Where(c.table.get("diaphragm")) + c.Field("diaphragm") + ": expected upward or downward");
    const std::string kind = c.String("kind").value_or("step");
    if (kind != "step" && kind != "disturbance")
      throw InputError(c.Where(c.table.get("kind")) + c.Field("kind") + ": '" + kind + "'; expected step or disturbance");
    scenario.disturbance = kind == "disturbance";
    const char* other_kind[] = {"hold_piston_travel_mm", "disturbance_force_N", "disturbance_time_s"};
    if (scenario.disturbance) {
      if (c.table.get("target_normal_force_N"))
        throw InputError(c.Where(c.table.get("target_normal_force_N")) + c.Field("target_normal_force_N") +
                         ": not for kind = \"disturbance\" (it holds hold_piston_travel_mm)");
      DisturbanceSettings settings{scenario.hold_piston_travel * 1e3, scenario.disturbance_force};
      ReadSettingValues(c, settings, kDisturbanceFields);
      scenario.hold_piston_travel = settings.hold_piston_travel_mm * 1e-3;
      scenario.disturbance_force = settings.disturbance_force;
      scenario.disturbance_time = Positive(c, "disturbance_time_s", scenario.disturbance_time);
      if (scenario.disturbance_time >= pid.duration)
        throw InputError(c.Where(c.table.get("disturbance_time_s")) + c.Field("disturbance_time_s") + ": must be < duration_s");
    } else {
      for (const char* key : other_kind)
        if (c.table.get(key))
          throw InputError(c.Where(c.table.get(key)) + c.Field(key) + ": only for kind = \"disturbance\"");
      scenario.target_normal_force = ReadScenarioTargetForce(c);
    }
    pid.scenarios.push_back(scenario);
  }
  return spec;
}

OptimizeSectionSpec ReadCalibrationSpec(const TomlContext& context) {
  context.CheckKeys(WithSolverKeys({"name", "title", "problem", "variable", "scenario", "motor_angle_step_rad", "step_time_s",
                                    "duration_s", "rk4_step_s", "sample_interval_s", "response_fraction"}));
  OptimizeSectionSpec spec;
  spec.problem = "calibration";
  spec.name = context.RequireString("name");
  spec.title = context.String("title").value_or("");
  spec.solvers = {"ipopt", "slsqp"};
  spec.options.relative_tolerance = 1e-6;
  spec.options.max_evaluations = 200;
  ReadSolverOptions(context, spec);
  CalibrationSpec& c = spec.calibration;
  c.motor_angle_step = Positive(context, "motor_angle_step_rad", c.motor_angle_step);
  c.step_time = context.Number("step_time_s").value_or(c.step_time);
  c.duration = Positive(context, "duration_s", c.duration);
  c.rk4_step = ReadRk4Step(context, c.rk4_step);
  c.sample_interval = Positive(context, "sample_interval_s", c.sample_interval);
  ReadSettingValues(context, c, kCalibrationFields);
  if (c.step_time < 0.0 || c.step_time >= c.duration)
    throw InputError(context.Where(context.table.get("step_time_s")) + context.Field("step_time_s") + ": must lie in [0, duration_s)");
  CheckClosedLoopWork(context, c.duration, c.rk4_step, c.sample_interval);
  c.variables = ReadDesignVariables(context, DesignVariableKind::actuator);
  const toml::array* scenarios = ArrayOfTables(context, "scenario");
  if (!scenarios || scenarios->empty())
    throw InputError(context.Where(nullptr) + context.Field("scenario") + ": missing; at least one [[" + context.path + ".scenario]]");
  for (std::size_t k = 0; k < scenarios->size(); ++k) {
    const TomlContext e = Element(context, *scenarios, k, "scenario");
    e.CheckKeys({"diaphragm", "with_spring", "response_time_ms"});
    CalibrationScenario scenario;
    scenario.diaphragm = e.String("diaphragm").value_or("upward");
    if (scenario.diaphragm != "upward" && scenario.diaphragm != "downward")
      throw InputError(e.Where(e.table.get("diaphragm")) + e.Field("diaphragm") + ": expected upward or downward");
    scenario.with_spring = e.Boolean("with_spring").value_or(true);
    scenario.response_time = Positive(e, "response_time_ms", 0.0) * 1e-3;
    if (!(scenario.response_time > 0.0))
      throw InputError(e.Where(nullptr) + e.Field("response_time_ms") + ": missing; the published response time in ms is required");
    c.scenarios.push_back(scenario);
  }
  return spec;
}

}  // namespace

namespace {

// Co-design's single-field ranges (studies/io/setting_fields.hpp; defaults: CoDesignSpec's); the
// other numbers are > 0 (Positive), then the cross-field rules.
constexpr auto kCoDesignFields = [](CoDesignSpec& c, auto&& visit) {
  visit(c.response_fraction, SettingInfo{"response_fraction", "", 0.0, 1.0, true, true});
  visit(c.travel_points, SettingInfo{"travel_points", "", 3, 2001});
};

}  // namespace

OptimizeSectionSpec ReadCoDesignSpec(const TomlContext& context, bool nested) {
  context.CheckKeys(WithSolverKeys({"name", "title", "problem", "aiding_spring", "power", "response_time_max_ms",
                                    "response_fraction", "overshoot_max", "settle_band", "settle_by_s", "step_time_s",
                                    "duration_s", "rk4_step_s", "sample_interval_s", "response_sample_interval_s",
                                    "travel_points", "variable", "scenario", "constraint"}));
  OptimizeSectionSpec spec;
  spec.problem = "co_design";
  spec.name = nested ? context.String("name").value_or("") : context.RequireString("name");
  spec.title = context.String("title").value_or("");
  spec.solvers = {"slsqp"};
  spec.options.relative_tolerance = 1e-5;
  // Scaled: 1e-4 of the start's peak power (~6 mW) and of r·overshoot_max (~6 mN). SLSQP
  // approaches the many nearly active epigraph rows from outside by ~1e-6 of the scale.
  spec.options.feasibility_tolerance = 1e-4;
  spec.options.max_evaluations = 200;
  ReadSolverOptions(context, spec);
  spec.aiding_spring = context.Boolean("aiding_spring").value_or(true);
  CoDesignSpec& c = spec.co_design;
  const auto field = [&](const std::string& key) { return context.Where(context.table.get(key)) + context.Field(key); };
  if (const auto power = context.String("power")) {
    if (*power == "electrical") c.power = MotorPowerMeasure::electrical;
    else if (*power == "mechanical") c.power = MotorPowerMeasure::mechanical;
    else throw InputError(field("power") + ": '" + *power + "'; expected electrical (V i) or mechanical (Km i wm)");
  }
  c.response_time_max = Positive(context, "response_time_max_ms", c.response_time_max * 1e3) * 1e-3;
  ReadSettingValues(context, c, kCoDesignFields);
  c.overshoot_max = context.Number("overshoot_max").value_or(c.overshoot_max);
  c.settle_band = Positive(context, "settle_band", c.settle_band);
  c.settle_by = Positive(context, "settle_by_s", c.settle_by);
  if (c.overshoot_max < 0.0 || c.settle_band < c.overshoot_max)
    throw InputError(context.Where(nullptr) + context.path + ": need 0 <= overshoot_max <= settle_band");
  c.step_time = context.Number("step_time_s").value_or(c.step_time);
  c.duration = Positive(context, "duration_s", c.duration);
  c.rk4_step = ReadRk4Step(context, c.rk4_step);
  c.sample_interval = Positive(context, "sample_interval_s", c.sample_interval);
  if (c.step_time < 0.0 || c.step_time >= c.duration) throw InputError(field("step_time_s") + ": must lie in [0, duration_s)");
  if (c.sample_interval < c.rk4_step) throw InputError(field("sample_interval_s") + ": must be at least rk4_step_s");
  CheckClosedLoopWork(context, c.duration, c.rk4_step, c.sample_interval);
  c.response_sample_interval = Positive(context, "response_sample_interval_s", c.response_sample_interval);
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
  const toml::array* scenarios = ArrayOfTables(context, "scenario");
  if (!scenarios || scenarios->empty())
    throw InputError(context.Where(nullptr) + context.Field("scenario") + ": missing; at least one [[" + context.path + ".scenario]]");
  for (std::size_t k = 0; k < scenarios->size(); ++k) {
    const TomlContext e = Element(context, *scenarios, k, "scenario");
    e.CheckKeys({"diaphragm", "target_normal_force_N"});
    PidScenario scenario;
    scenario.diaphragm = e.String("diaphragm").value_or("upward");
    if (scenario.diaphragm != "upward" && scenario.diaphragm != "downward")
      throw InputError(e.Where(e.table.get("diaphragm")) + e.Field("diaphragm") + ": expected upward or downward");
    scenario.target_normal_force = ReadScenarioTargetForce(e);
    c.scenarios.push_back(scenario);
  }
  c.mechanism_constraints = ReadQuasiStaticConstraints(context);
  bool mechanism_variable = false;
  for (const auto& v : c.variables) mechanism_variable = mechanism_variable || !v.parameter.starts_with("controller.");
  if (!c.mechanism_constraints.empty() && !mechanism_variable)
    throw InputError(context.Where(nullptr) + context.Field("constraint") +
                     ": quasi-static constraints need at least one actuator parameter among the variables "
                     "(with controller gains only they are constants)");
  return spec;
}

}  // namespace clutchopt
