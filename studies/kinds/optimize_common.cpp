// Shared pieces of the [[optimize]] section runners (studies/kinds/optimize_section.cpp for
// Problems 1, 2, 3b; studies/kinds/optimize_co_design.cpp for Problem 3a): TOML reading helpers,
// the solver loop, and the result files every problem writes.
#include "studies/kinds/optimize_common.hpp"

#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <chrono>
#include <limits>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "studies/io/gnuplot_script.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/stop_request.hpp"
#include "model/quasi_static.hpp"
#include "simulate/closed_loop_integration.hpp"
#include "simulate/work_estimate.hpp"
#include "studies/io/text.hpp"
#include "studies/kinds/optimize_fields.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;


ForceAidedSystem<double> SectionSystem(const ResolvedParameters& params, bool aiding_spring) {
  ForceAidedSystem<double> system;
  system.actuator = params.params;
  if (!aiding_spring) system.actuator.spring.preload = 0.0, system.actuator.spring.stiffness = 0.0;
  return system;
}

void CheckClosedLoopWork(const TomlContext& c, double duration_s, double rk4_step_s, double sample_interval_s) {
  auto where = [&](const char* key) {
    return c.Where(c.table.get(key) ? c.table.get(key) : c.table.get("duration_s")) + c.Field(key);
  };
  // duration_s / `key`'s value (a step or an interval, s) at most `limit` per simulation.
  auto check_count = [&](const char* key, double divisor_s, double limit, const char* counted, const char* remedy) {
    const double count = duration_s / divisor_s;
    if (!(count <= limit))
      throw InputError(where(key) + ": duration_s / " + key + " = " + FormatNumber(duration_s) + " / " +
                       FormatNumber(divisor_s) + " = " + FormatNumber(std::ceil(count)) + " " + counted +
                       " per simulation; allowed at most " + FormatNumber(limit) + " (" + remedy + ")");
  };
  check_count("rk4_step_s", rk4_step_s, kMaxClosedLoopRk4Steps, "RK4 steps", "raise rk4_step_s or shorten duration_s");
  check_count("sample_interval_s", sample_interval_s, kMaxClosedLoopSamples, "samples", "raise sample_interval_s");
}

void CheckStepTimeAndWork(const TomlContext& context, double step_time_s, double duration_s, double rk4_step_s,
                          double sample_interval_s) {
  if (step_time_s < 0.0 || step_time_s >= duration_s)
    throw InputError(context.Where(context.table.get("step_time_s")) + context.Field("step_time_s") + ": must lie in [0, duration_s)");
  CheckClosedLoopWork(context, duration_s, rk4_step_s, sample_interval_s);
}

namespace {

// Every scenario's simulation of a closed-loop problem (PidTuningSpec, CalibrationSpec, CoDesignSpec).
template <class ClosedLoopSpec>
double SimulationsWork(const ClosedLoopSpec& problem) {
  const bool rk4 = problem.integrator == ClosedLoopIntegrator::rk4;
  return static_cast<double>(problem.scenarios.size()) * SimulationWork(problem.duration, problem.sample_interval, rk4, problem.rk4_step,
                                                                         problem.relative_tolerance, problem.absolute_tolerance);
}

}  // namespace

double CoDesignEvaluationWork(const optimize::CoDesignSpec& co_design) {
  return SimulationsWork(co_design) + static_cast<double>(co_design.scenarios.size()) * static_cast<double>(co_design.travel_points);
}

double OptimizeEvaluationWork(const OptimizeSectionSpec& spec) {
  if (spec.problem == "pid_gains") return SimulationsWork(spec.pid);
  if (spec.problem == "calibration") return SimulationsWork(spec.calibration);
  if (spec.problem == "co_design") return CoDesignEvaluationWork(spec.co_design);
  return static_cast<double>(spec.design.travel_points);
}

SectionWork SolveWork(const OptimizeSectionSpec& spec, double per_evaluation) {
  std::size_t variables = spec.design.variables.size();
  if (spec.problem == "pid_gains") variables = spec.pid.variables.size();
  if (spec.problem == "calibration") variables = spec.calibration.variables.size();
  if (spec.problem == "co_design") variables = spec.co_design.variables.size();
  const double solves = static_cast<double>(spec.solvers.size()) * static_cast<double>(spec.options.starts);
  const double evaluations = solves * static_cast<double>(spec.options.max_evaluations) + 2.0 * static_cast<double>(variables) + 2.0;
  return {evaluations * per_evaluation, FormatWorkCount(static_cast<double>(spec.solvers.size())) + " solver(s) x " +
                                            FormatWorkCount(static_cast<double>(spec.options.starts)) + " start(s) x " +
                                            FormatWorkCount(static_cast<double>(spec.options.max_evaluations)) +
                                            " evaluations (max_evaluations) x " + FormatWorkCount(per_evaluation) + " each"};
}

std::string ColumnUnit(std::string unit) {
  std::replace(unit.begin(), unit.end(), '*', '_');
  std::replace(unit.begin(), unit.end(), '/', '_');
  std::replace(unit.begin(), unit.end(), '^', '_');
  return unit.empty() ? "1" : unit;
}

void ReadSolverOptions(const TomlContext& context, OptimizeSectionSpec& spec) {
  if (const toml::node* node = context.table.get("solvers")) {
    const toml::array* array = node->as_array();
    if (!array || array->empty()) throw InputError(context.Where(node) + context.Field("solvers") + ": expected a non-empty array of solver names");
    spec.solvers.clear();
    for (const auto& element : *array) {
      const auto* name = element.as_string();
      const auto names = AlgorithmNames();
      if (!name || std::find(names.begin(), names.end(), name->get()) == names.end())
        throw InputError(context.Where(&element) + context.Field("solvers") + ": unknown solver; expected one of: " + JoinNames(names));
      spec.solvers.push_back(name->get());
    }
  }
  ReadSettingValues(context, spec, kSolverFields);
}

std::vector<std::string> WithSolverKeys(std::vector<std::string> keys) {
  return SettingKeys<OptimizeSectionSpec>(kSolverFields, std::move(keys));
}

Json ResultToJson(const OptimizationResult& r, ConstraintDetail detail) {
  Json variables = Json::array();
  for (const auto& v : r.variables)
    variables.push_back({{"name", v.info.name}, {"unit", v.info.unit}, {"lower", v.info.lower}, {"upper", v.info.upper},
                         {"scale", v.info.scale}, {"auxiliary", v.info.auxiliary}, {"start", v.start}, {"value", v.value},
                         {"at_lower", v.at_lower}, {"at_upper", v.at_upper}, {"bound_multiplier", v.bound_multiplier}});
  Json constraints = Json::array();
  Json groups = Json::array();
  std::vector<std::string> group_names;
  for (const auto& c : r.constraints)
    if (std::find(group_names.begin(), group_names.end(), c.info.group) == group_names.end()) group_names.push_back(c.info.group);
  for (const auto& group : group_names) {
    int count = 0, active = 0, violated = 0;
    const ConstraintResult* tightest = nullptr;
    for (const auto& c : r.constraints) {
      if (c.info.group != group) continue;
      ++count, active += c.active, violated += c.violated;
      if (!tightest || c.margin / c.info.scale < tightest->margin / tightest->info.scale) tightest = &c;
    }
    groups.push_back({{"group", group}, {"count", count}, {"active", active}, {"violated", violated},
                      {"tightest", tightest->info.name}, {"tightest_margin", tightest->margin}, {"unit", tightest->info.unit}});
  }
  for (const auto& c : r.constraints)
    if (detail == ConstraintDetail::every || c.active || c.violated) constraints.push_back({{"name", c.info.name}, {"group", c.info.group}, {"unit", c.info.unit},
                           {"sense", c.info.sense == ConstraintSense::at_least ? ">=" : "<="}, {"bound", c.info.bound},
                           {"value", c.value}, {"margin", c.margin}, {"multiplier", c.multiplier}, {"active", c.active},
                           {"violated", c.violated}});
  Json starts = Json::array();
  for (const auto& s : r.starts)
    starts.push_back({{"start", s.start}, {"objective", s.objective}, {"max_violation", s.max_violation},
                      {"feasible", s.feasible}, {"solver_status", s.solver_status}});
  return {{"algorithm", r.algorithm},
          {"algorithm_detail", r.algorithm_detail},
          {"status", r.status},
          {"solver_status", r.solver_status},
          {"feasible", r.feasible},
          {"converged", r.converged},
          {"objective", r.objective},
          {"objective_name", r.objective_info.name},
          {"objective_unit", r.objective_info.unit},
          {"max_scaled_violation", r.max_violation},
          {"most_violated", r.most_violated},
          {"active_set", r.active_set},
          {"iterations", r.iterations >= 0 ? Json(r.iterations) : Json(nullptr)},
          {"function_evaluations", r.function_evaluations},
          {"gradient_evaluations", r.gradient_evaluations},
          {"model_evaluations", r.model_evaluations},
          {"requests_outside_bounds", r.requests_outside_bounds},
          {"wall_time_s", r.wall_time_s},
          {"multiplier_source", r.multiplier_source},
          {"best_start", r.best_start},
          {"starts", starts},
          {"variables", variables},
          {"constraint_groups", groups},
          {detail == ConstraintDetail::every ? "constraints" : "constraints_active_or_violated", constraints}};
}

Json GradientCheckJson(const optimize::GradientCheckReport& check) {
  Json worst = Json::array();
  for (const auto& e : check.worst)
    worst.push_back({{"function", e.function}, {"variable", e.variable}, {"analytic", e.analytic}, {"numeric", e.numeric},
                     {"error", e.error}, {"absolute_floor", e.absolute_floor}});
  return {{"derivatives_checked", check.derivatives_checked}, {"max_error", check.max_error}, {"passed", check.passed},
          {"worst", worst}};
}

std::string Percent(double before, double after) {
  if (before == 0.0) return "";
  return FormatNumber(100.0 * (after - before) / std::abs(before));
}

void WriteVariablesCsv(const OutputDirectory& out, const std::string& prefix, const OptimizationResult& best,
                       const std::vector<double>& start) {
  // variables.csv
  std::ostringstream variables;
  variables << "variable,unit,lower,upper,start,optimum,change_percent,at_bound\n";
  for (const auto& v : best.variables)
    variables << v.info.name << ',' << v.info.unit << ',' << FormatNumber(v.info.lower) << ',' << FormatNumber(v.info.upper)
              << ',' << FormatNumber(start[static_cast<std::size_t>(&v - best.variables.data())]) << ','
              << FormatNumber(v.value) << ',' << Percent(start[static_cast<std::size_t>(&v - best.variables.data())], v.value)
              << ',' << (v.at_lower ? "lower" : (v.at_upper ? "upper" : "")) << '\n';
  out.Write(prefix + "variables.csv", variables.str());

}

void WriteConstraintsCsv(const OutputDirectory& out, const std::string& prefix, const OptimizationResult& best,
                         const OptimizationResult& start_assessment) {
  // constraints.csv: every constraint of the result, start value beside it.
  std::ostringstream constraints;
  constraints << "constraint,group,unit,sense,bound,start_value,value,margin,multiplier,active,violated\n";
  for (std::size_t i = 0; i < best.constraints.size(); ++i) {
    const auto& c = best.constraints[i];
    constraints << '"' << c.info.name << "\"," << c.info.group << ',' << c.info.unit << ','
                << (c.info.sense == ConstraintSense::at_least ? ">=" : "<=") << ',' << FormatNumber(c.info.bound) << ','
                << FormatNumber(start_assessment.constraints[i].value) << ',' << FormatNumber(c.value) << ','
                << FormatNumber(c.margin) << ',' << FormatNumber(c.multiplier) << ',' << (c.active ? 1 : 0) << ','
                << (c.violated ? 1 : 0) << '\n';
  }
  out.Write(prefix + "constraints.csv", constraints.str());

}

/// history_<solver>.csv per solver and convergence.{gp,png,svg}; appends the file names.
void WriteConvergence(const OutputDirectory& out, const std::string& prefix, const std::string& title,
                      const std::vector<OptimizationResult>& results, double start_objective,
                      std::vector<std::string>& files) {
  const OptimizationResult& best = results.front();
  const std::string objective_unit = ColumnUnit(best.objective_info.unit);
  // history_<solver>.csv and the convergence plot.
  std::ostringstream objective_plot, violation_plot;
  for (std::size_t s = 0; s < results.size(); ++s) {
    const auto& r = results[s];
    std::ostringstream history;
    history << "start,evaluation,objective_" << objective_unit << ",max_scaled_violation_1,best_feasible_objective_"
            << objective_unit << '\n';
    for (const auto& h : r.history)
      history << h.start << ',' << h.evaluation << ',' << FormatNumber(h.objective) << ',' << FormatNumber(h.max_violation)
              << ',' << (std::isnan(h.best_feasible) ? "NaN" : FormatNumber(h.best_feasible)) << '\n';
    const std::string name = "history_" + r.algorithm + ".csv";
    out.Write(prefix + name, history.str());
    files.push_back(prefix + name);
    objective_plot << (s ? ", \\\n     " : "plot ") << GnuplotQuote(name) << " using 2:5 with steps lw 2 title "
                   << GnuplotQuote(r.algorithm + " best feasible") << ", " << GnuplotQuote(name)
                   << " using 2:3 with points pt 7 ps 0.3 title " << GnuplotQuote(r.algorithm + " evaluations");
    violation_plot << (s ? ", \\\n     " : "plot ") << GnuplotQuote(name) << " using 2:($4 > 0 ? $4 : 1e-12) with steps lw 1.5 title "
                   << GnuplotQuote(r.algorithm);
  }
  std::ostringstream plot;
  plot << "set multiplot layout 2,1 title " << GnuplotQuote(title) << " noenhanced\n"
       << "set logscale x\nset grid\nset key top right noenhanced\n"
       << "set ylabel " << GnuplotQuote("objective [" + best.objective_info.unit + "]") << " noenhanced\n"
       << "set yrange [" << FormatNumber(std::min(best.objective, start_objective) * 0.9) << ":"
       << FormatNumber(std::max(best.objective, start_objective) * 1.3) << "]\n"
       << objective_plot.str() << "\n"
       << "set yrange [*:*]\nset logscale y\nset xlabel 'model evaluations'\nset ylabel 'largest scaled violation'\n"
       << violation_plot.str() << "\nunset multiplot\n";
  out.Write(prefix + "convergence.gp",
            "# Convergence of every solver: objective and largest scaled violation per model evaluation.\n"
            "# Data: history_<solver>.csv. Rerun: gnuplot convergence.gp\nset datafile separator ','\nset datafile missing 'NaN'\n" +
                GnuplotPngAndSvg("convergence", plot.str(), 900, 800));
  out.RunGnuplot(prefix + "convergence.gp");
  for (const char* f : {"convergence.gp", "convergence.png", "convergence.svg"}) files.push_back(prefix + f);

}

void CheckTargetNormalForceReach(const TomlContext& context, const ResolvedParameters& params, const OptimizeSectionSpec& spec) {
  // The closed-loop problems simulate each scenario with its own diaphragm: a step's target
  // beyond its reach, or a disturbance's hold travel outside its valid travel, ran the force
  // lookup past the data and ended in the integrator's raw failure (exit 1). Each named
  // diaphragm keeps the user's diaphragm values (studies/io/section_diaphragm.hpp).
  const std::vector<optimize::PidScenario>* scenarios = spec.problem == "pid_gains"   ? &spec.pid.scenarios
                                                        : spec.problem == "co_design" ? &spec.co_design.scenarios
                                                                                      : nullptr;
  if (spec.problem == "calibration") {
    const toml::array* tables = ArrayOfTables(context, "scenario");
    for (std::size_t k = 0; k < spec.calibration.scenarios.size(); ++k) {
      const toml::table* table = tables && k < tables->size() ? (*tables)[k].as_table() : nullptr;
      const toml::node* key = table ? table->get("diaphragm") : nullptr;
      CheckSectionDiaphragm(params, spec.calibration.scenarios[k].diaphragm,
                            context.Where(key ? key : table) + context.Field("scenario") + "[" + std::to_string(k + 1) + "].diaphragm", key != nullptr);
    }
    return;
  }
  if (scenarios) {
    const toml::array* tables = ArrayOfTables(context, "scenario");
    for (std::size_t k = 0; k < scenarios->size(); ++k) {
      const optimize::PidScenario& s = (*scenarios)[k];
      const toml::table* table = tables && k < tables->size() ? (*tables)[k].as_table() : nullptr;
      const std::string field = context.Field("scenario") + "[" + std::to_string(k + 1) + "].";
      const toml::node* key = table ? table->get("diaphragm") : nullptr;
      CheckSectionDiaphragm(params, s.diaphragm, context.Where(key ? key : table) + field + "diaphragm", key != nullptr);
      ActuatorParams<double> p = params.params;
      p.diaphragm = SectionDiaphragm(params, s.diaphragm);
      if (s.disturbance) {
        if (WithinValidTravel(p.diaphragm, s.hold_piston_travel)) continue;
        char held[40];
        std::snprintf(held, sizeof held, "%.6g", s.hold_piston_travel * 1e3);  // mm in the file, m in the scenario
        throw InputError(context.Where(table ? table->get("hold_piston_travel_mm") : nullptr) + field + "hold_piston_travel_mm: " +
                         held + " mm is outside the " + s.diaphragm +
                         " diaphragm's valid travel, where the laws (15), (16) hold; allowed (0, " +
                         FormatNumber(p.diaphragm.valid_travel_max * 1e3) + "] mm");
      }
      if (const std::string error = OperatingReachError(p, OperatingVariable::normal_force, s.target_normal_force); !error.empty())
        throw InputError(context.Where(table ? table->get("target_normal_force_N") : nullptr) + field + "target_normal_force_N: " +
                         FormatNumber(s.target_normal_force) + " N with the " + s.diaphragm + " diaphragm: " + error);
    }
    return;
  }
  if (spec.problem != "sizing") return;
  CheckDesignTargetReach(context, params, spec.diaphragm, spec.design.target_normal_force, " at the start design");
}

void CheckDesignTargetReach(const TomlContext& context, const ResolvedParameters& params, const std::optional<std::string>& diaphragm,
                            double target_normal_force_N, const std::string& qualifier) {
  ActuatorParams<double> p = params.params;
  if (diaphragm) {
    CheckSectionDiaphragm(params, *diaphragm, context.Where(context.table.get("diaphragm")) + context.Field("diaphragm"));
    p.diaphragm = SectionDiaphragm(params, *diaphragm);
  }
  if (const std::string error = OperatingReachError(p, OperatingVariable::normal_force, target_normal_force_N); !error.empty())
    throw InputError(context.Where(context.table.get("target_normal_force_N")) + context.Field("target_normal_force_N") + ": " +
                     FormatNumber(target_normal_force_N) + " N" + qualifier + ": " + error);
}

namespace {

// Progress of one solver's starts on stderr, as the case engine reports its cases
// (studies/engine/progress.hpp): on a terminal one line rewritten at most 10 times a second,
// otherwise a line at most every 5 s; nothing for a solve that ends before the first.
class StartsProgress {
 public:
  StartsProgress(std::string label) : label_(std::move(label)), terminal_(::isatty(2) == 1), start_(Clock::now()), last_(start_) {}
  void Update(int done, int total) {
    const auto now = Clock::now();
    if (Seconds(now - last_) < (terminal_ ? 0.1 : 5.0)) return;
    last_ = now;
    const double rate = done / std::max(Seconds(now - start_), 1e-9);
    // The first line ends "[k/n] optimize NAME ... SOLVER"; on a terminal the later ones rewrite it.
    StatusLine("%s  %s: %d/%d starts, %.3g starts/s, ETA %.0f s", printed_ && terminal_ ? "\r" : "\n", label_.c_str(), done, total,
               rate, (total - done) / std::max(rate, 1e-9));
    printed_ = true;
  }
  void Finish(int total) {
    if (printed_) StatusLine("%s  %s: %d/%d starts, %.1f s elapsed\n", terminal_ ? "\r" : "\n", label_.c_str(), total, total,
                             Seconds(Clock::now() - start_));
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
  std::string label_;
  bool terminal_;
  Clock::time_point start_, last_;
  bool printed_ = false;
};

}  // namespace

std::vector<OptimizationResult> RunSolvers(const Problem& problem, const OptimizeSectionSpec& spec,
                                           const std::vector<double>& start) {
  std::vector<OptimizationResult> results;
  for (const auto& solver : spec.solvers) {
    // Between solvers, and so between the rounds of a [[robust]] calibration (each round runs
    // the solvers): a stop waited for every solver of every round.
    const std::string solvers_done = std::to_string(results.size()) + " of " + std::to_string(spec.solvers.size()) + " solvers done";
    if (StopSignal() != 0) ThrowIfStopRequested("in section '" + spec.name + "' before solver " + solver + " (" + solvers_done + ")");
    SolverOptions options = spec.options;
    options.algorithm = solver;
    options.start = start;
    // Also between the starts and inside each solve (at every model evaluation): a stop during
    // `--starts 1000` waited for all of them (issue 25, review of 2026-12-25).
    options = StoppedBySignals(std::move(options));
    StartsProgress progress(spec.name + " " + solver);
    if (options.starts > 1) options.on_start_done = [&progress](int done, int total) { progress.Update(done, total); };
    StatusLine(" %s", solver.c_str());
    try {
      results.push_back(Solve(problem, options));
    } catch (const SolveStopped& stopped) {
      ThrowIfStopRequested("in section '" + spec.name + "' during solver " + solver + " (" + std::to_string(stopped.starts_done()) +
                           " of " + std::to_string(stopped.starts()) + " starts done, " + solvers_done + ")");
      throw;  // not stopped by a signal: cannot happen, the predicate above is the only one
    }
    if (options.starts > 1) progress.Finish(options.starts);
  }
  return results;
}

SolverOptions StoppedBySignals(SolverOptions options) {
  options.stop_requested = [] { return StopSignal() != 0; };
  return options;
}

void ThrowCaseStopped(const SolveStopped& stopped) {
  const int signal = StopSignal();
  throw StopRequested(signal != 0 ? signal : SIGTERM, "stopped by " + SignalName(signal != 0 ? signal : SIGTERM) + ": " + stopped.what());
}

Json FiguresToJson(const DesignFigures& d) {
  return {{"piston_travel_at_target_m", d.piston_travel_at_target_m},
          {"motor_angle_at_target_rad", d.motor_angle_at_target_rad},
          {"peak_motor_torque_engaging_Nm", d.peak_motor_torque_engaging_Nm},
          {"peak_motor_current_engaging_A", d.peak_motor_current_engaging_A},
          {"motor_torque_at_target_Nm", d.motor_torque_at_target_Nm},
          {"motor_current_at_target_A", d.motor_current_at_target_A},
          {"cycle_energy_J", d.cycle_energy_J},
          {"aiding_force_at_target_N", d.aiding_force_at_target_N},
          {"torque_saving_at_target_1", d.torque_saving_at_target_1},
          {"min_fail_safe_margin_N", d.min_fail_safe_margin_N},
          {"min_spring_force_N", d.min_spring_force_N}};
}

std::vector<DesignVariableSpec> ReadDesignVariables(const TomlContext& context, DesignVariableKind kind) {
  std::vector<DesignVariableSpec> result;
  const toml::array* variables = ArrayOfTables(context, "variable");
  if (!variables || variables->empty())
    throw InputError(context.Where(nullptr) + context.Field("variable") + ": missing; at least one [[" + context.path + ".variable]] is required");
  for (std::size_t k = 0; k < variables->size(); ++k) {
    const TomlContext v = Element(context, *variables, k, "variable");
    DesignVariableSpec d;
    ReadSettings(v, d, kDesignVariableFields);
    const auto ref = optimize::FindSystemParameter(d.parameter);
    const bool wrong_kind = ref && ((ref->in_controller && kind == DesignVariableKind::actuator) ||
                                    (!ref->in_controller && kind == DesignVariableKind::controller));
    if (!ref || wrong_kind) {
      const toml::node* where = v.table.get("parameter");
      if (wrong_kind)
        throw InputError(v.Where(where) + v.Field("parameter") + ": '" + d.parameter + "' is " +
                         (ref->in_controller ? "a controller gain; this problem has actuator parameters only"
                                             : "an actuator parameter; this problem has controller gains only"));
      if (kind == DesignVariableKind::actuator || (kind == DesignVariableKind::actuator_or_controller && !d.parameter.starts_with("controller.")))
        throw InputError(v.Where(where) + v.Field("parameter") + ": " + UnknownParameterMessage(d.parameter));
      std::vector<std::string> controller_names;
      for (const auto& name : optimize::SystemParameterNames())
        if (name.starts_with("controller.")) controller_names.push_back(name);
      throw InputError(v.Where(where) + v.Field("parameter") + ": '" + d.parameter +
                       "' is no controller parameter; expected one of: " + JoinNames(controller_names));
    }
    // Checked here, when the study is read, not first when the problem is built to run.
    for (std::size_t other = 0; other < result.size(); ++other) {
      const auto other_ref = optimize::FindSystemParameter(result[other].parameter);
      if (other_ref && other_ref->name == ref->name)
        throw InputError(v.Where(v.table.get("parameter")) + v.Field("parameter") + ": '" + d.parameter +
                         "' is already variable[" + std::to_string(other + 1) + "] (line " +
                         std::to_string(variables->get(other)->as_table()->get("parameter")->source().begin.line) +
                         "); allowed: each parameter once per problem");
    }
    // Each bound in the parameter's own range (its field list); then lower < upper.
    const ParameterRange range = ParameterRange::Of(ref->info);
    d.lower = CheckParameterValue(v, "lower", v.RequireNumber("lower"), range);
    d.upper = CheckParameterValue(v, "upper", v.RequireNumber("upper"), range);
    if (!(d.lower < d.upper))
      throw InputError(v.Where(v.table.get("upper")) + v.Field("lower") + "/" + v.Field("upper") + ": need lower < upper inside " +
                       d.parameter + "'s allowed range " + range.Allowed());
    if (const auto initial = v.Number("initial")) {
      if (*initial < d.lower || *initial > d.upper)
        throw InputError(v.Where(v.table.get("initial")) + v.Field("initial") + ": must lie in [lower, upper]");
      d.initial = *initial;
      d.has_initial = true;
    }
    result.push_back(d);
  }

  return result;
}

std::vector<QuasiStaticConstraintSpec> ReadQuasiStaticConstraints(const TomlContext& context) {
  std::vector<QuasiStaticConstraintSpec> result;
  if (const toml::array* constraints = ArrayOfTables(context, "constraint")) {
    const auto outputs = QuasiStaticOutputNames();
    const auto derived = DerivedDesignQuantityNames();
    for (std::size_t k = 0; k < constraints->size(); ++k) {
      const TomlContext c = Element(context, *constraints, k, "constraint");
      QuasiStaticConstraintSpec s;
      ReadSettings(c, s, kQuasiStaticConstraintFields);
      if (s.location == ConstraintLocation::design) {
        ActuatorParams<double> probe;
        if (!FindField(probe, s.quantity) && std::find(derived.begin(), derived.end(), s.quantity) == derived.end())
          throw InputError(c.Where(c.table.get("quantity")) + c.Field("quantity") + ": '" + s.quantity +
                           "' is no design quantity; expected a parameter name or one of: " + JoinNames(derived));
      } else if (std::find(outputs.begin(), outputs.end(), s.quantity) == outputs.end()) {
        throw InputError(c.Where(c.table.get("quantity")) + c.Field("quantity") + ": '" + s.quantity +
                         "' is no quasi-static output; expected one of: " + JoinNames(outputs));
      }
      if ((c.table.get("at_least") != nullptr) == (c.table.get("at_most") != nullptr))
        throw InputError(c.Where(nullptr) + c.path + ": give exactly one of at_least or at_most");
      if (const toml::node* node = c.table.get("travel_from_mm"); node && s.location != ConstraintLocation::over_travel)
        throw InputError(c.Where(node) + c.Field("travel_from_mm") + ": only for over = \"travel\"");
      result.push_back(s);
    }
  }
  return result;
}

std::vector<std::string> WriteResultFiles(const OutputDirectory& out, const std::string& prefix, const OptimizeSectionSpec& spec,
                                          const std::vector<OptimizationResult>& results, const std::vector<double>& start,
                                          const OptimizationResult& start_assessment, bool constraints_file,
                                          const std::vector<std::string>& more) {
  const OptimizationResult& best = results.front();
  std::vector<std::string> files = {prefix + "summary.json", prefix + "variables.csv"};
  WriteVariablesCsv(out, prefix, best, start);
  if (constraints_file) {
    WriteConstraintsCsv(out, prefix, best, start_assessment);
    files.push_back(prefix + "constraints.csv");
  }
  for (const auto& file : more) files.push_back(prefix + file);
  WriteConvergence(out, prefix, spec.title.empty() ? spec.name : spec.title, results, start_assessment.objective, files);
  return files;
}


Json WriteClosedLoopSummary(Json summary, const std::vector<std::string>& scenario_diaphragms,
                            const std::vector<optimize::OptimizationResult>& results, ConstraintDetail detail,
                            const ResolvedParameters& params, const std::vector<std::string>& files,
                            const OutputDirectory& out, const std::string& prefix) {
  Json result_list = Json::array();
  for (const auto& r : results) result_list.push_back(ResultToJson(r, detail));
  summary["results"] = result_list;
  summary["parameters"] = ParametersToJson(params);
  Json diaphragms = Json::object();
  for (const std::string& name : scenario_diaphragms) diaphragms[name] = SectionDiaphragmJson(params, name)["fields"];
  summary["scenario_diaphragms"] = diaphragms;
  summary["files"] = files;
  out.Write(prefix + "summary.json", summary.dump(2) + "\n");
  return summary;
}

}  // namespace clutchopt
