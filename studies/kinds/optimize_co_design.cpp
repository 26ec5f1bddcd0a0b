// Problem 3a run and written as an [[optimize]] section (studies/kinds/optimize_co_design.hpp).
#include "studies/kinds/optimize_co_design.hpp"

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
  const ForceAidedSystem<double> base = SectionSystem(params, spec.aiding_spring);
  const auto solve = BuildAndSolve<CoDesignProblem>(spec, where, base, WithUserDiaphragm(spec.co_design, params));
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
      table << CsvField(f->name) << ',' << (f == &before[k] ? "start" : "optimum") << ',' << FormatNumber(f->t90_s) << ','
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
                  {"mechanism", mechanism_json}};
  return WriteClosedLoopSummary(summary, ScenarioDiaphragms(spec.co_design.scenarios), results, ConstraintDetail::active_or_violated, params, files, out, prefix);
}

}  // namespace clutchopt
