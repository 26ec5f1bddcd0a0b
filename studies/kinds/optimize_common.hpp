// Shared pieces of the [[optimize]] section runners (studies/kinds/optimize_section.cpp for
// Problems 1, 2 and 3b; studies/kinds/optimize_co_design.cpp for Problem 3a): reading the parts
// every problem has (solver options, design variables, quasi-static constraints) with
// file:line messages, the solver loop, and the result files every problem writes.
#pragma once

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/plain_text.hpp"  // JoinNames, used by every optimize kind
#include "optimize/gradient_check.hpp"
#include "optimize/solver.hpp"
#include "studies/io/input_error.hpp"

#include "optimize/quasi_static_design.hpp"
#include "optimize/result.hpp"
#include "simulate/closed_loop.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/kinds/optimize_spec.hpp"
#include "studies/kinds/section_work.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// function_noise of the CVODES-twin gradient check: an absolute floor of 2e-3 (scaled) at
/// the step 1e-5 (see RunOptimizeSection's use).
inline constexpr double kClosedLoopGradientCheckNoise = 2e-8;


/// A unit as a CSV column suffix ("N*m" → "N_m"; empty → "1").
std::string ColumnUnit(std::string unit);
/// Percentage change from before to after ("" when before = 0).
std::string Percent(double before, double after);

/// solvers, starts, seed, relative_tolerance, feasibility_tolerance, max_evaluations
/// (declared in studies/kinds/optimize_fields.hpp).
void ReadSolverOptions(const TomlContext& context, OptimizeSectionSpec& spec);
/// `keys` and the solver settings' keys that ReadSolverOptions reads (solvers, starts, seed,
/// relative_tolerance, feasibility_tolerance, max_evaluations): for CheckKeys.
std::vector<std::string> WithSolverKeys(std::vector<std::string> keys);

/// Work and memory bounds of one closed-loop simulation inside an optimisation (it runs
/// once per scenario and evaluation, with Jets): RK4 steps (duration_s / rk4_step_s) and
/// samples (duration_s / sample_interval_s). The shipped studies take 8e3 steps.
inline constexpr double kMaxClosedLoopRk4Steps = 1e6;
inline constexpr double kMaxClosedLoopSamples = 1e5;

/// Throws InputError naming rk4_step_s or sample_interval_s (at their lines in
/// `context`) when one simulation of duration_s exceeds the bounds above.
void CheckClosedLoopWork(const TomlContext& context, double duration_s, double rk4_step_s, double sample_interval_s);
/// Throws InputError naming step_time_s unless 0 <= step_time_s < duration_s, then checks as
/// CheckClosedLoopWork.
void CheckStepTimeAndWork(const TomlContext& context, double step_time_s, double duration_s, double rk4_step_s,
                          double sample_interval_s);

/// Estimated model evaluations of one evaluation of the section's problem (section_work.hpp):
/// sizing: travel_points quasi-static points; pid_gains, calibration: every scenario's
/// simulation (SimulationWork, simulate/work_estimate.hpp); co_design: every scenario's
/// simulation plus its travel_points.
double OptimizeEvaluationWork(const OptimizeSectionSpec& spec);
/// The co_design part of OptimizeEvaluationWork, for the kinds that embed Problem 3a.
double CoDesignEvaluationWork(const optimize::CoDesignSpec& co_design);
/// Estimated work of solving the section's problem when one evaluation costs
/// `per_evaluation` model evaluations: solvers x starts x max_evaluations evaluations, plus
/// the start assessed and its gradient check (2 per variable and 2 more).
SectionWork SolveWork(const OptimizeSectionSpec& spec, double per_evaluation);

enum class DesignVariableKind {
  actuator,                ///< ActuatorParams names only ("spring.preload")
  controller,              ///< ControllerParams names only ("controller.position_gain")
  actuator_or_controller,  ///< also ControllerParams ("controller.position_gain")
};
/// Every [[path.variable]] (parameter, lower, upper, scale, initial) in SI units.
std::vector<optimize::DesignVariableSpec> ReadDesignVariables(const TomlContext& context, DesignVariableKind kind);
/// Every [[path.constraint]] of the quasi-static kind (name, quantity, over, at_least |
/// at_most, scale, travel_from_mm); none is fine.
std::vector<optimize::QuasiStaticConstraintSpec> ReadQuasiStaticConstraints(const TomlContext& context);

/// Runs every solver of the section from `start`, in order.
/// Refuses (InputError at FILE:LINE of `context`'s target_normal_force_N) a sizing problem whose
/// target normal force the start design's diaphragm cannot reach (OperatingReachError): the
/// inverse of (16) threw while the results were written, after the solvers had run. The same
/// for each closed-loop scenario's target or hold travel; and every named diaphragm (the
/// section's, each scenario's) the rule of studies/io/section_diaphragm.hpp cannot give.
void CheckTargetNormalForceReach(const TomlContext& context, const ResolvedParameters& params, const OptimizeSectionSpec& spec);
/// Refuses (InputError at FILE:LINE of `context`'s target_normal_force_N, or of the section
/// when the key is absent: "FIELD: VALUE N" + `qualifier` + ": " + OperatingReachError) a
/// Problem 1 target normal force beyond what the section's diaphragm (`diaphragm`, checked by
/// CheckSectionDiaphragm; else the parameters') reaches within its valid travel. [[pareto]]'s
/// quasi-static front and [[optimum_surface]] call it while the study is read, before any
/// case, when no diaphragm parameter is a design variable (optimize::VariesDiaphragm): the
/// reach is then every design's.
void CheckDesignTargetReach(const TomlContext& context, const ResolvedParameters& params, const std::optional<std::string>& diaphragm,
                            double target_normal_force_N, const std::string& qualifier = "");

/// The distinct diaphragm names of `scenarios` (PidScenario or CalibrationScenario), in order.
template <class Scenarios>
std::vector<std::string> ScenarioDiaphragms(const Scenarios& scenarios) {
  std::vector<std::string> names;
  for (const auto& s : scenarios)
    if (std::find(names.begin(), names.end(), s.diaphragm) == names.end()) names.push_back(s.diaphragm);
  return names;
}

/// `problem_spec` (a PidTuningSpec, CoDesignSpec or CalibrationSpec) with the user's diaphragm
/// values kept over its scenarios' named diaphragms (studies/io/section_diaphragm.hpp).
template <class ProblemSpec>
ProblemSpec WithUserDiaphragm(ProblemSpec problem_spec, const ResolvedParameters& params) {
  problem_spec.user_diaphragm = UserDiaphragm(params);
  return problem_spec;
}

std::vector<optimize::OptimizationResult> RunSolvers(const optimize::Problem& problem, const OptimizeSectionSpec& spec,
                                                     const std::vector<double>& start);

/// `options` whose solves end at a stop signal (SolverOptions::stop_requested), for the solves
/// inside one case of the engine ([[optimum_surface]] cells, [[pareto]] epsilon-constraint and
/// polishing solves); wrap the case's work in StopCaseOnSolveStopped.
optimize::SolverOptions StoppedBySignals(optimize::SolverOptions options);
/// Throws StopRequested for `stopped` (the signal asked for).
[[noreturn]] void ThrowCaseStopped(const optimize::SolveStopped& stopped);
/// Runs `work()`; a SolveStopped it throws becomes StopRequested, which the case engine takes
/// for a case cut short (not recorded; --resume evaluates it again).
template <class Work>
auto StopCaseOnSolveStopped(Work&& work) -> decltype(work()) {
  try {
    return work();
  } catch (const optimize::SolveStopped& stopped) {
    ThrowCaseStopped(stopped);
  }
}

/// How many constraints ResultToJson lists one by one (all are in constraints.csv).
enum class ConstraintDetail {
  every,                ///< every constraint
  active_or_violated,   ///< only those (for problems with thousands of sampled constraints)
};
/// One result; also a per-group summary (count, active, violated, tightest margin).
/// The closed-loop system a section starts from: the study's actuator (`params`), without
/// the aiding spring (Fp = Ks = 0) when `aiding_spring` is false.
ForceAidedSystem<double> SectionSystem(const ResolvedParameters& params, bool aiding_spring = true);

/// What a closed-loop section computes before writing: the problem, its start, the start
/// assessed, the gradient check there and one result per solver.
template <class ProblemType>
struct SectionSolve {
  std::unique_ptr<ProblemType> problem;
  std::vector<double> start;
  optimize::OptimizationResult start_assessment;
  optimize::GradientCheckReport check;
  std::vector<optimize::OptimizationResult> results;
  const optimize::OptimizationResult& best() const { return results.front(); }
};

/// ProblemType(base, problem_spec), its std::exception an InputError prefixed by `where`: what
/// the problem refuses (a bound, a scenario, a start the model cannot simulate) depends on the
/// inputs alone, so the section's check builds it too (CheckOptimizeSection), before the first
/// case of the study and before its output folder exists.
template <class ProblemType, class Base, class ProblemSpec>
std::unique_ptr<ProblemType> BuildSectionProblem(const std::string& where, const Base& base, const ProblemSpec& problem_spec) {
  try {
    return std::make_unique<ProblemType>(base, problem_spec);
  } catch (const std::exception& error) {
    throw InputError(where + error.what());
  }
}

/// Builds ProblemType(base, problem_spec) (BuildSectionProblem), assesses and gradient-checks
/// the start and runs every solver.
///
/// The check's central differences run through whole simulations, so they need values that
/// are smooth on the scale of the step. RK4 values are (1e-6 scaled steps, tolerance 1e-4).
/// CVODE's at the Problems' rtol 1e-7 are not: its error control picks other step sequences
/// at x ± h, and the differences stop measuring the derivative (max errors 0.05-2.6 seen).
/// With CVODES the check therefore runs on a twin of the problem integrated at rtol 1e-10,
/// atol 1e-12, with 1e-5 scaled steps and tolerance 2e-3: the same settings as
/// tests/optimize/problem_gradients_test.cpp, where the measured worst error is 6e-4, while a
/// wrong derivative (sign, missing term) gives errors of order 1.
template <class ProblemType, class Base, class ProblemSpec>
SectionSolve<ProblemType> BuildAndSolve(const OptimizeSectionSpec& spec, const std::string& where, const Base& base,
                                        const ProblemSpec& problem_spec) {
  SectionSolve<ProblemType> s;
  s.problem = BuildSectionProblem<ProblemType>(where, base, problem_spec);
  s.start = s.problem->StartDesign();
  s.start_assessment = optimize::Assess(*s.problem, s.start, spec.options);
  if (problem_spec.integrator == decltype(problem_spec.integrator)::cvodes) {  // ClosedLoopIntegrator
    ProblemSpec tight = problem_spec;
    tight.relative_tolerance = 1e-10;
    tight.absolute_tolerance = 1e-12;
    const ProblemType twin(base, tight);
    // The central difference of the closed-loop outputs has its own error of ~1e-3 (scaled)
    // near the C¹ kinks of the smooth saturations (tests/optimize/problem_gradients_test.cpp),
    // far above CVODES's noise: the floor atol = noise · max(1, |F|) / h is set to 2e-3 for
    // h = 1e-5, the absolute level the former check used, so errors below it are not seen.
    s.check = optimize::CheckGradients(twin, s.start, 1e-5, 2e-3, kClosedLoopGradientCheckNoise);
  } else {
    s.check = optimize::CheckGradients(*s.problem, s.start, 1e-6, 1e-4);
  }
  s.results = RunSolvers(*s.problem, spec, s.start);
  return s;
}

Json ResultToJson(const optimize::OptimizationResult& result, ConstraintDetail detail = ConstraintDetail::every);

/// The gradient check at the start for a summary: counts, verdict and the worst entries
/// (function, variable, scaled analytic and numeric derivatives, error, absolute floor).
Json GradientCheckJson(const optimize::GradientCheckReport& check);
Json FiguresToJson(const optimize::DesignFigures& figures);

/// variables.csv: bounds, start and optimum of every variable.
void WriteVariablesCsv(const OutputDirectory& out, const std::string& prefix, const optimize::OptimizationResult& best,
                       const std::vector<double>& start);
/// constraints.csv: every constraint at the start and at the optimum, with multipliers.
void WriteConstraintsCsv(const OutputDirectory& out, const std::string& prefix, const optimize::OptimizationResult& best,
                         const optimize::OptimizationResult& start_assessment);
/// history_<solver>.csv per solver and convergence.{gp,png,svg}; appends the file names.
void WriteConvergence(const OutputDirectory& out, const std::string& prefix, const std::string& title,
                      const std::vector<optimize::OptimizationResult>& results, double start_objective,
                      std::vector<std::string>& files);

/// The files every closed-loop section writes first: variables.csv, constraints.csv (when
/// `constraints_file`), history_<solver>.csv and convergence.{gp,png,svg}. Returns
/// summary.json, those files and `more` (files the caller writes), prefixed, for the summary.
std::vector<std::string> WriteResultFiles(const OutputDirectory& out, const std::string& prefix, const OptimizeSectionSpec& spec,
                                          const std::vector<optimize::OptimizationResult>& results,
                                          const std::vector<double>& start,
                                          const optimize::OptimizationResult& start_assessment, bool constraints_file,
                                          const std::vector<std::string>& more);

/// The end of a closed-loop section's summary: appends "results" (each result by
/// ResultToJson with `detail`), "parameters", "scenario_diaphragms" (each of
/// `scenario_diaphragms`, the scenarios' diaphragm names, as it was simulated:
/// SectionDiaphragmJson) and "files" to `summary`, writes it as summary.json under prefix
/// and returns it.
Json WriteClosedLoopSummary(Json summary, const std::vector<std::string>& scenario_diaphragms,
                            const std::vector<optimize::OptimizationResult>& results, ConstraintDetail detail,
                            const ResolvedParameters& params, const std::vector<std::string>& files,
                            const OutputDirectory& out, const std::string& prefix);

}  // namespace clutchopt
