#include "studies/kinds/optimize_section.hpp"

#include "studies/kinds/co_design_section.hpp"
#include "studies/kinds/optimize_common.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "studies/io/gnuplot_script.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/version.hpp"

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

OptimizeOutcome RunOptimize(const OptimizeSectionSpec& spec, const ActuatorParams<double>& params,
                            const std::string& where) {
  OptimizeOutcome outcome;
  outcome.base = params;
  if (spec.diaphragm) outcome.base.diaphragm = NamedDiaphragm<double>(*spec.diaphragm);
  std::unique_ptr<QuasiStaticDesignProblem> problem;
  try {
    problem = std::make_unique<QuasiStaticDesignProblem>(outcome.base, spec.design);
  } catch (const std::exception& error) {
    throw InputError(where + error.what());
  }
  outcome.start.clear();
  for (const auto& v : problem->Variables()) outcome.start.push_back(v.initial);
  problem->CompleteStart(outcome.start);
  outcome.start_assessment = Assess(*problem, outcome.start, spec.options);
  outcome.gradient_check = CheckGradients(*problem, outcome.start);
  outcome.before = problem->Figures(problem->ParamsAt(outcome.start));
  outcome.results = RunSolvers(*problem, spec, outcome.start);
  const auto& first = outcome.results.front();
  outcome.after = problem->Figures(problem->ParamsAt(first.x));
  for (std::size_t s = 1; s < outcome.results.size(); ++s) {
    const auto& other = outcome.results[s];
    for (std::size_t j = 0; j < first.x.size(); ++j) {
      const auto& v = problem->Variables()[j];
      if (v.auxiliary) continue;
      outcome.largest_disagreement = std::max(outcome.largest_disagreement, std::abs(other.x[j] - first.x[j]) / (v.upper - v.lower));
    }
    outcome.objective_disagreement = std::max(
        outcome.objective_disagreement, std::abs(other.objective - first.objective) / std::max(1e-300, std::abs(first.objective)));
    if (other.feasible != first.feasible) outcome.agree = false;
  }
  outcome.agree = outcome.agree && outcome.objective_disagreement <= 1e-4 && outcome.largest_disagreement <= 1e-3;
  return outcome;
}


namespace {

Json RunPidSection(const OptimizeSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                   const std::string& folder, const std::string& where) {
  ForceAidedSystem<double> base;
  base.actuator = params.params;
  const auto solve = BuildAndSolve<PidTuningProblem>(spec, where, base, spec.pid);
  const auto& [problem, start, start_assessment, check, results] = solve;
  const OptimizationResult& best = solve.best();
  const std::string prefix = folder + "/";
  std::vector<std::string> files = WriteResultFiles(out, prefix, spec, results, start, start_assessment, true, {"scenarios.csv"});

  const auto before = problem->Figures(start), after = problem->Figures(best.x);
  std::ostringstream table;
  table << "scenario,itae_over_target_start_s2,itae_over_target_optimum_s2,overshoot_start_1,overshoot_optimum_1,"
           "t90_start_s,t90_optimum_s,settling_start_s,settling_optimum_s,max_deviation_start_m,max_deviation_optimum_m\n";
  Json scenarios = Json::array();
  for (std::size_t k = 0; k < before.size(); ++k) {
    table << before[k].name << ',' << FormatNumber(before[k].itae_normalised_s2) << ',' << FormatNumber(after[k].itae_normalised_s2)
          << ',' << FormatNumber(before[k].overshoot_1) << ',' << FormatNumber(after[k].overshoot_1) << ','
          << FormatNumber(before[k].t90_s) << ',' << FormatNumber(after[k].t90_s) << ',' << FormatNumber(before[k].settling_s)
          << ',' << FormatNumber(after[k].settling_s) << ',' << FormatNumber(before[k].max_deviation_m) << ','
          << FormatNumber(after[k].max_deviation_m) << '\n';
    auto figures = [](const PidTuningProblem::ScenarioFigures& f) {
      const auto number = [](double v) { return std::isnan(v) ? Json(nullptr) : Json(v); };
      return Json{{"itae_over_target_s2", f.itae_normalised_s2}, {"overshoot_1", number(f.overshoot_1)},
                  {"t90_s", number(f.t90_s)}, {"settling_s", number(f.settling_s)},
                  {"max_deviation_m", number(f.max_deviation_m)}};
    };
    scenarios.push_back({{"scenario", before[k].name}, {"start", figures(before[k])}, {"optimum", figures(after[k])}});
  }
  out.Write(prefix + "scenarios.csv", table.str());

  // response.csv: every scenario, start and optimum gains; steps plot Fn, disturbances the
  // piston travel's deviation from its hold value.
  std::ostringstream response, steps, pushes;
  response << "design,scenario,time_s,normal_force_N,piston_travel_mm,motor_current_A\n";
  int block = 0, step_curves = 0, push_curves = 0;
  for (std::size_t k = 0; k < before.size(); ++k) {
    const PidScenario& scenario = spec.pid.scenarios[k];
    for (const auto* x : {&start, &best.x}) {
      const auto trajectory = problem->Simulate(*x, k);
      for (std::size_t i = 0; i < trajectory.time.size(); ++i)
        response << (x == &start ? "start" : "optimum") << ',' << k << ',' << FormatNumber(trajectory.time[i]) << ','
                 << FormatNumber(trajectory.outputs[i].normal_force) << ','
                 << FormatNumber(trajectory.outputs[i].piston_travel * 1e3) << ',' << FormatNumber(trajectory.outputs[i].current)
                 << '\n';
      response << "\n\n";
      const std::string curve = "'response.csv' index " + std::to_string(block) +
                                (scenario.disturbance ? " using 3:(($5 - " + FormatNumber(scenario.hold_piston_travel * 1e3) +
                                                            ") * 1000)"
                                                      : " using 3:4") +
                                " with lines lw 2 " + (x == &start ? "dt 2 " : "") + "lc " + std::to_string(k + 1) + " title " +
                                GnuplotQuote(before[k].name + (x == &start ? ", start gains" : ", optimum gains"));
      auto& plot = scenario.disturbance ? pushes : steps;
      int& count = scenario.disturbance ? push_curves : step_curves;
      plot << (count++ ? ", \\\n     " : "plot ") << curve;
      ++block;
    }
  }
  out.Write(prefix + "response.csv", response.str());
  std::ostringstream plot;
  plot << "set grid\nset key noenhanced\nset xlabel 'time [s]'\n";
  if (push_curves) plot << "set multiplot layout 2,1\n";
  if (step_curves) plot << "set key bottom right\nset ylabel 'Fn [N]'\n" << steps.str() << "\n";
  if (push_curves) plot << "set key top right\nset ylabel 'lp - lp* [um]'\n" << pushes.str() << "\nunset multiplot\n";
  out.Write(prefix + "response.gp", "# Closed-loop responses, start vs optimum gains. Data: response.csv.\n"
                                    "set datafile separator ','\n" +
                                        GnuplotPngAndSvg("response", plot.str(), 900, push_curves ? 900 : 650));
  out.RunGnuplot(prefix + "response.gp");
  for (const char* f : {"response.csv", "response.gp", "response.png", "response.svg"}) files.push_back(prefix + f);

  Json result_list = Json::array();
  for (const auto& r : results) result_list.push_back(ResultToJson(r));
  Json summary = {{"kind", "optimize"},
                  {"problem", "pid_gains"},
                  {"name", spec.name},
                  {"title", spec.title},
                  {"clutchopt_version", kVersion},
                  {"status", best.status},
                  {"feasible", best.feasible},
                  {"objective", best.objective},
                  {"objective_at_start", start_assessment.objective},
                  {"start_feasible", start_assessment.feasible},
                  {"beats_start", best.feasible && best.objective < start_assessment.objective},
                  {"gradient_check_at_start", GradientCheckJson(check)},
                  {"scenarios", scenarios},
                  {"results", result_list},
                  {"parameters", ParametersToJson(params)},
                  {"files", files}};
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

Json RunCalibrationSection(const OptimizeSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                           const std::string& folder, const std::string& where) {
  ForceAidedSystem<double> base;
  base.actuator = params.params;
  const auto solve = BuildAndSolve<CalibrationProblem>(spec, where, base, spec.calibration);
  const auto& [problem, start, start_assessment, check, results] = solve;
  const OptimizationResult& best = solve.best();
  const std::string prefix = folder + "/";
  std::vector<std::string> files = WriteResultFiles(out, prefix, spec, results, start, start_assessment, false, {"scenarios.csv"});
  const auto before = problem->ResponseTimes(start), after = problem->ResponseTimes(best.x);
  std::ostringstream table;
  table << "scenario,published_response_time_ms,start_response_time_ms,calibrated_response_time_ms,calibrated_error_percent\n";
  Json scenarios = Json::array();
  for (std::size_t k = 0; k < before.size(); ++k) {
    const double published = spec.calibration.scenarios[k].response_time;
    table << problem->ScenarioName(k) << ',' << FormatNumber(published * 1e3) << ',' << FormatNumber(before[k] * 1e3) << ','
          << FormatNumber(after[k] * 1e3) << ',' << FormatNumber(100.0 * (after[k] - published) / published) << '\n';
    scenarios.push_back({{"scenario", problem->ScenarioName(k)}, {"published_s", published}, {"start_s", before[k]},
                         {"calibrated_s", after[k]}});
  }
  out.Write(prefix + "scenarios.csv", table.str());
  Json table3 = Json::array();
  for (const auto& v : best.variables) {
    const double start_value = start[static_cast<std::size_t>(&v - best.variables.data())];
    table3.push_back({{"parameter", v.info.name}, {"unit", v.info.unit}, {"default", start_value}, {"calibrated", v.value},
                      {"ratio_to_default", start_value != 0.0 ? Json(v.value / start_value) : Json(nullptr)},
                      {"at_bound", v.at_lower || v.at_upper}});
  }
  Json result_list = Json::array();
  for (const auto& r : results) result_list.push_back(ResultToJson(r));
  Json summary = {{"kind", "optimize"},
                  {"problem", "calibration"},
                  {"name", spec.name},
                  {"title", spec.title},
                  {"clutchopt_version", kVersion},
                  {"status", best.status},
                  {"feasible", best.feasible},
                  {"objective", best.objective},
                  {"objective_at_start", start_assessment.objective},
                  {"rms_relative_error", std::sqrt(best.objective / double(before.size()))},
                  {"gradient_check_at_start", GradientCheckJson(check)},
                  {"calibrated_vs_defaults", table3},
                  {"scenarios", scenarios},
                  {"results", result_list},
                  {"parameters", ParametersToJson(params)},
                  {"files", files}};
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace

Json OptimizeSummary(const OptimizeSectionSpec& spec, const OptimizeOutcome& o, const ResolvedParameters& params) {
  const OptimizationResult& best = o.results.front();
  const Json before = FiguresToJson(o.before), after = FiguresToJson(o.after);
  Json results = Json::array();
  for (const auto& r : o.results) results.push_back(ResultToJson(r));
  Json summary = {
      {"kind", "optimize"},
      {"name", spec.name},
      {"title", spec.title},
      {"clutchopt_version", kVersion},
      {"diaphragm", spec.diaphragm.value_or(params.diaphragm)},
      {"target_normal_force_N", spec.design.target_normal_force},
      {"travel_points", spec.design.travel_points},
      {"status", best.status},
      {"feasible", best.feasible},
      {"objective", best.objective},
      {"objective_at_start", o.start_assessment.objective},
      {"start_feasible", o.start_assessment.feasible},
      {"beats_start", best.feasible && (best.objective_info.sense == ObjectiveSense::minimize
                                            ? best.objective < o.start_assessment.objective
                                            : best.objective > o.start_assessment.objective)},
      {"solvers_agree", o.agree},
      {"largest_variable_disagreement_of_range", o.largest_disagreement},
      {"largest_relative_objective_disagreement", o.objective_disagreement},
      {"gradient_check_at_start", GradientCheckJson(o.gradient_check)},
      {"figures_start", before},
      {"figures_optimum", after},
      {"figures_note", "figures are computed on a 401-point check grid over [0, lp*], finer than the constraint grid"},
      {"results", results},
      {"start_assessment", ResultToJson(o.start_assessment)},
      {"parameters", ParametersToJson(params)}};
  return summary;
}

Json RunOptimizeSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                        const std::string& folder) {
  const OptimizeSectionSpec spec = ReadOptimizeSpec(section);
  if (spec.problem == "pid_gains")
    return RunPidSection(spec, params, out, folder, section.Where(nullptr) + section.path + ": ");
  if (spec.problem == "calibration")
    return RunCalibrationSection(spec, params, out, folder, section.Where(nullptr) + section.path + ": ");
  if (spec.problem == "co_design")
    return RunCoDesignSection(spec, params, out, folder, section.Where(nullptr) + section.path + ": ");
  const OptimizeOutcome o = RunOptimize(spec, params.params, section.Where(nullptr) + section.path + ": ");
  const std::string prefix = folder + "/";
  const OptimizationResult& best = o.results.front();

  WriteVariablesCsv(out, prefix, best, o.start);
  // before_after.csv: the start design (the paper's unless `initial` was given) against the optimum.
  std::ostringstream table;
  table << "quantity,unit,start_design,optimum,change_percent\n";
  table << "objective: " << best.objective_info.name << ',' << best.objective_info.unit << ','
        << FormatNumber(o.start_assessment.objective) << ',' << FormatNumber(best.objective) << ','
        << Percent(o.start_assessment.objective, best.objective) << '\n';
  const Json before = FiguresToJson(o.before), after = FiguresToJson(o.after);
  for (auto it = before.begin(); it != before.end(); ++it) {
    const std::string key = it.key();
    const auto underscore = key.rfind('_');
    table << key << ',' << key.substr(underscore + 1) << ',' << FormatNumber(it.value().get<double>()) << ','
          << FormatNumber(after[key].get<double>()) << ',' << Percent(it.value().get<double>(), after[key].get<double>()) << '\n';
  }
  table << "constraints met (discretised)," << "1," << (o.start_assessment.feasible ? 1 : 0) << ',' << (best.feasible ? 1 : 0) << ",\n";
  out.Write(prefix + "before_after.csv", table.str());

  WriteConstraintsCsv(out, prefix, best, o.start_assessment);
  std::vector<std::string> files = {prefix + "summary.json", prefix + "variables.csv", prefix + "before_after.csv",
                                    prefix + "constraints.csv"};
  WriteConvergence(out, prefix, spec.title.empty() ? spec.name : spec.title, o.results, o.start_assessment.objective, files);
  // travel.csv: start and optimum over the engagement travel.
  std::ostringstream travel;
  travel << "design,piston_travel_mm,motor_angle_rad,motor_torque_engaging_Nm,fail_safe_margin_N,aiding_force_N,"
            "piston_force_N,spring_force_N\n";
  auto design_params = [&](const std::vector<double>& x) {
    auto p = o.base;
    std::size_t j = 0;
    for (const auto& v : spec.design.variables) *FindField(p, v.parameter) = x[j++];
    return p;
  };
  const auto start_params = design_params(o.start), best_params = design_params(best.x);
  for (const auto* design : {&start_params, &best_params}) {
    const double target = PistonTravelForNormalForce(design->diaphragm, spec.design.target_normal_force);
    for (int k = 0; k <= 200; ++k) {
      const double lp = target * k / 200.0;
      const auto q = EvaluateQuasiStatic(*design, LeverAngleFromPistonTravel(design->lever, lp));
      travel << (design == &start_params ? "start" : "optimum") << ',' << FormatNumber(lp * 1e3) << ','
             << FormatNumber(q.motor_angle) << ',' << FormatNumber(q.motor_torque_engaging) << ','
             << FormatNumber(q.fail_safe_margin) << ',' << FormatNumber(q.aiding_force) << ','
             << FormatNumber(q.piston_force) << ',' << FormatNumber(q.spring_force) << '\n';
    }
    travel << "\n\n";
  }
  out.Write(prefix + "travel.csv", travel.str());
  std::ostringstream tplot;
  tplot << "set multiplot layout 2,1 title " << GnuplotQuote("start design (index 0) vs optimum (index 1)") << "\n"
        << "set grid\nset key top left\nset ylabel 'motor torque engaging [N m]'\n"
        << "plot 'travel.csv' index 0 using 2:4 with lines lw 2 title 'start', 'travel.csv' index 1 using 2:4 with lines lw 2 title 'optimum'\n"
        << "set xlabel 'piston travel [mm]'\nset ylabel 'force [N]'\n"
        << "plot 'travel.csv' index 0 using 2:5 with lines lw 2 title 'Fc - Fseq, start', "
           "'travel.csv' index 1 using 2:5 with lines lw 2 title 'Fc - Fseq, optimum', "
           "'travel.csv' index 0 using 2:6 with lines dt 2 title 'Fseq, start', "
           "'travel.csv' index 1 using 2:6 with lines dt 2 title 'Fseq, optimum'\nunset multiplot\n";
  out.Write(prefix + "travel.gp",
            "# Motor torque and fail-safe margin over the engagement travel. Data: travel.csv.\n"
            "set datafile separator ','\nset key noenhanced\n" + GnuplotPngAndSvg("travel", tplot.str(), 900, 800));
  out.RunGnuplot(prefix + "travel.gp");
  for (const char* f : {"travel.csv", "travel.gp", "travel.png", "travel.svg"}) files.push_back(prefix + f);

  Json summary = OptimizeSummary(spec, o, params);
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

namespace {

void CheckOptimizeSection(const TomlContext& section, const ResolvedParameters&) { ReadOptimizeSpec(section); }

}  // namespace

StudySectionKind OptimizeSectionKind() { return {CheckOptimizeSection, RunOptimizeSection, {}, {}}; }

}  // namespace clutchopt
