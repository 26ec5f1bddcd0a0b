#include "studies/kinds/optimize_section.hpp"

#include "studies/kinds/optimize_co_design.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/kinds/optimize_sizing.hpp"
#include "studies/kinds/optimize_spec.hpp"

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

Json RunPidSection(const OptimizeSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                   const std::string& folder, const std::string& where) {
  const auto solve = BuildAndSolve<PidTuningProblem>(spec, where, SectionSystem(params), WithUserDiaphragm(spec.pid, params));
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
    table << CsvField(before[k].name) << ',' << FormatNumber(before[k].itae_normalised_s2) << ',' << FormatNumber(after[k].itae_normalised_s2)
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
                  {"scenarios", scenarios}};
  return WriteClosedLoopSummary(summary, ScenarioDiaphragms(spec.pid.scenarios), results, ConstraintDetail::every, params, files, out, prefix);
}

Json RunCalibrationSection(const OptimizeSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                           const std::string& folder, const std::string& where) {
  const auto solve = BuildAndSolve<CalibrationProblem>(spec, where, SectionSystem(params), WithUserDiaphragm(spec.calibration, params));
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
    table << CsvField(problem->ScenarioName(k)) << ',' << FormatNumber(published * 1e3) << ',' << FormatNumber(before[k] * 1e3) << ','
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
                  {"scenarios", scenarios}};
  return WriteClosedLoopSummary(summary, ScenarioDiaphragms(spec.calibration.scenarios), results, ConstraintDetail::every, params, files, out, prefix);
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
      {"diaphragm_parameters", spec.diaphragm ? SectionDiaphragmJson(params, *spec.diaphragm)["fields"] : Json("the study's (parameters)")},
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
  const OptimizeOutcome o = RunOptimize(spec, params.params, section.Where(nullptr) + section.path + ": ", UserDiaphragm(params));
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

// The targets within reach, then the problem built as the run builds it: what it refuses (a
// bound, a scenario, a start the closed loop cannot simulate) is refused before the first
// case of the study, not after the sections before this one ran (review of 27069c5).
void CheckOptimizeSection(const TomlContext& section, const ResolvedParameters& params) {
  const OptimizeSectionSpec spec = ReadOptimizeSpec(section);
  CheckTargetNormalForceReach(section, params, spec);
  const std::string where = section.Where(nullptr) + section.path + ": ";
  if (spec.problem == "pid_gains")
    BuildSectionProblem<PidTuningProblem>(where, SectionSystem(params), WithUserDiaphragm(spec.pid, params));
  else if (spec.problem == "calibration")
    BuildSectionProblem<CalibrationProblem>(where, SectionSystem(params), WithUserDiaphragm(spec.calibration, params));
  else if (spec.problem == "co_design")
    BuildSectionProblem<CoDesignProblem>(where, SectionSystem(params, spec.aiding_spring), WithUserDiaphragm(spec.co_design, params));
  else
    BuildSizingProblem(spec, params.params, where, UserDiaphragm(params));
}

}  // namespace

SectionWork EstimateOptimizeWork(const OptimizeSectionSpec& spec) { return SolveWork(spec, OptimizeEvaluationWork(spec)); }

StudySectionKind OptimizeSectionKind() {
  return SingleRunKind{.check = CheckOptimizeSection,
                       .run = RunOptimizeSection,
                       .keys = OptimizeKeyRows,
                       .estimate = EstimateOfSpec<ReadOptimizeSpec, EstimateOptimizeWork>};
}

}  // namespace clutchopt
