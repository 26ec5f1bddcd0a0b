#include "studies/kinds/co_design_section.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "optimize/gradient_check.hpp"
#include "optimize/solver.hpp"
#include "studies/io/gnuplot_script.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;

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

namespace {

Json ScenarioFiguresToJson(const CoDesignProblem::ScenarioFigures& f) {
  return {{"t90_s", std::isnan(f.t90_s) ? Json(nullptr) : Json(f.t90_s)},
          {"peak_power_W", f.peak_power_W},
          {"peak_electrical_power_W", f.peak_electrical_power_W},
          {"peak_current_A", f.peak_current_A},
          {"overshoot_1", f.overshoot_1},
          {"settling_s", f.settling_s},
          {"electrical_energy_J", f.energy_J}};
}

/// response.csv (Fn, power, current over time, start vs optimum) and its plot: every
/// sample in the first 20 ms after the step (the power peak of the run-up), then one per
/// response_sample_interval (keeps the files ~10× smaller).
void WriteResponse(const CoDesignProblem& problem, const std::vector<double>& start, const std::vector<double>& best,
                   const OutputDirectory& out, const std::string& prefix, std::vector<std::string>& files) {
  const bool electrical = problem.spec().power == MotorPowerMeasure::electrical;
  std::ostringstream response, force_plot, power_plot;
  response << "design,scenario,time_s,normal_force_N,motor_power_W,motor_current_A\n";
  int block = 0;
  for (std::size_t k = 0; k < problem.spec().scenarios.size(); ++k) {
    const std::string label = ScenarioLabel(problem.spec().scenarios[k]);
    for (const auto* x : {&start, &best}) {
      const auto trajectory = problem.Simulate(*x, k);
      const auto& spec = problem.spec();
      const auto stride = static_cast<std::size_t>(std::llround(spec.response_sample_interval / spec.sample_interval));
      for (std::size_t i = 0; i < trajectory.time.size(); ++i) {
        const double t = trajectory.time[i];
        if (i % stride != 0 && !(t >= spec.step_time && t <= spec.step_time + 0.02)) continue;
        const auto& o = trajectory.outputs[i];
        response << (x == &start ? "start" : "optimum") << ',' << k << ',' << FormatNumber(trajectory.time[i]) << ','
                 << FormatNumber(o.normal_force) << ','
                 << FormatNumber(electrical ? o.electrical_power : o.motor_torque * o.motor_speed) << ','
                 << FormatNumber(o.current) << '\n';
      }
      response << "\n\n";
      const std::string style = std::string("with lines lw 2 ") + (x == &start ? "dt 2 " : "") + "lc " + std::to_string(k + 1) +
                                " title " + GnuplotQuote(label + (x == &start ? ", start" : ", optimum"));
      force_plot << (block ? ", \\\n     " : "plot ") << "'response.csv' index " << block << " using 3:4 " << style;
      power_plot << (block ? ", \\\n     " : "plot ") << "'response.csv' index " << block << " using 3:5 " << style;
      ++block;
    }
  }
  out.Write(prefix + "response.csv", response.str());
  std::ostringstream plot;
  plot << "set multiplot layout 2,1 title 'co-design: start (dashed) vs optimum'\n"
       << "set grid\nset key bottom right noenhanced\nset ylabel 'Fn [N]'\n" << force_plot.str() << "\n"
       << "set xlabel 'time [s]'\nset key top right\nset ylabel "
       << GnuplotQuote(std::string("motor power ") + (electrical ? "V i" : "Km i wm") + " [W]") << "\n"
       << power_plot.str() << "\nunset multiplot\n";
  out.Write(prefix + "response.gp", "# Closed-loop Fn and motor power, start vs optimum. Data: response.csv.\n"
                                    "set datafile separator ','\n" + GnuplotPngAndSvg("response", plot.str(), 900, 800));
  out.RunGnuplot(prefix + "response.gp");
  for (const char* f : {"response.csv", "response.gp", "response.png", "response.svg"}) files.push_back(prefix + f);
}

}  // namespace

Json RunCoDesignSection(const OptimizeSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                        const std::string& folder, const std::string& where) {
  ForceAidedSystem<double> base;
  base.actuator = params.params;
  if (!spec.aiding_spring) base.actuator.spring.preload = 0.0, base.actuator.spring.stiffness = 0.0;
  const auto solve = BuildAndSolve<CoDesignProblem>(spec, where, base, spec.co_design);
  const auto& [problem, start, start_assessment, check, results] = solve;
  const OptimizationResult& best = solve.best();
  const std::string prefix = folder + "/";
  std::vector<std::string> files = WriteResultFiles(out, prefix, spec, results, start, start_assessment, true, {"scenarios.csv", "mechanism.csv"});

  const auto before = problem->Figures(start), after = problem->Figures(best.x);
  std::ostringstream table;
  table << "scenario,design,t90_s,peak_power_W,peak_electrical_power_W,peak_current_A,overshoot_1,settling_s,"
           "electrical_energy_J\n";
  Json scenarios = Json::array();
  for (std::size_t k = 0; k < before.size(); ++k) {
    for (const auto* f : {&before[k], &after[k]})
      table << f->name << ',' << (f == &before[k] ? "start" : "optimum") << ',' << FormatNumber(f->t90_s) << ','
            << FormatNumber(f->peak_power_W) << ',' << FormatNumber(f->peak_electrical_power_W) << ','
            << FormatNumber(f->peak_current_A) << ',' << FormatNumber(f->overshoot_1) << ',' << FormatNumber(f->settling_s)
            << ',' << FormatNumber(f->energy_J) << '\n';
    scenarios.push_back({{"scenario", before[k].name}, {"start", ScenarioFiguresToJson(before[k])},
                         {"optimum", ScenarioFiguresToJson(after[k])}});
  }
  out.Write(prefix + "scenarios.csv", table.str());

  std::ostringstream mechanism;
  mechanism << "diaphragm,quantity,start,optimum\n";
  Json mechanism_json = Json::array();
  for (const auto& diaphragm : problem->MechanismDiaphragms()) {
    const Json a = FiguresToJson(problem->MechanismFigures(start, diaphragm));
    const Json b = FiguresToJson(problem->MechanismFigures(best.x, diaphragm));
    for (auto it = a.begin(); it != a.end(); ++it)
      mechanism << diaphragm << ',' << it.key() << ',' << FormatNumber(it.value().get<double>()) << ','
                << FormatNumber(b[it.key()].get<double>()) << '\n';
    mechanism_json.push_back({{"diaphragm", diaphragm}, {"start", a}, {"optimum", b}});
  }
  out.Write(prefix + "mechanism.csv", mechanism.str());
  WriteResponse(*problem, start, best.x, out, prefix, files);

  Json result_list = Json::array();
  for (const auto& r : results) result_list.push_back(ResultToJson(r, ConstraintDetail::active_or_violated));
  // The other solvers against the first: this problem is not convex (README, Problem 3a).
  Json others = Json::array();
  for (std::size_t k = 1; k < results.size(); ++k)
    others.push_back({{"algorithm", results[k].algorithm}, {"feasible", results[k].feasible},
                      {"objective_W", results[k].objective},
                      {"relative_difference_to_first", (results[k].objective - best.objective) / best.objective}});
  Json summary = {{"kind", "optimize"},
                  {"problem", "co_design"},
                  {"name", spec.name},
                  {"title", spec.title},
                  {"clutchopt_version", kVersion},
                  {"aiding_spring", spec.aiding_spring},
                  {"power", spec.co_design.power == MotorPowerMeasure::electrical ? "electrical V i" : "mechanical Km i wm"},
                  {"response_time_max_s", spec.co_design.response_time_max},
                  {"status", best.status},
                  {"feasible", best.feasible},
                  {"objective", best.objective},
                  {"objective_unit", "W"},
                  {"objective_at_start", start_assessment.objective},
                  {"start_feasible", start_assessment.feasible},
                  {"beats_start", best.feasible && best.objective < start_assessment.objective},
                  {"other_solvers", others},
                  {"gradient_check_at_start", GradientCheckJson(check)},
                  {"scenarios", scenarios},
                  {"mechanism", mechanism_json},
                  {"results", result_list},
                  {"parameters", ParametersToJson(params)},
                  {"files", files}};
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace clutchopt
