// The [[optimize]] section of a study file: a quasi-static design problem (Problem 1,
// spring and lever sizing), the solvers to run on it, and its outputs.
//   [[optimize]]
//   name = "sizing_upward"                 # output sub-folder
//   title = "..."
//   diaphragm = "upward"                   # optional: upward | downward (default: the study's)
//   target_normal_force_N = 3000.0         # end of the engagement travel
//   travel_points = 41                     # grid over [0, lp*] for constraints over the travel
//   solvers = ["ipopt", "slsqp"]           # the first is the result; the others must agree
//   starts = 1                             # k > 1 adds k−1 seeded random starts
//   seed = 1
//   relative_tolerance = 1e-8
//   feasibility_tolerance = 1e-6           # scaled violation that still counts as met
//   max_evaluations = 5000                 # per start
//   [optimize.objective]
//   measure = "peak_abs"                   # peak_abs | at_target | cycle_energy
//   quantity = "motor_torque_engaging_Nm"  # a quasi-static output (`clutchopt quasi-static`)
//   sense = "minimize"                     # minimize | maximize
//   [[optimize.variable]]                  # one per design variable
//   parameter = "spring.preload"           # any model parameter (`clutchopt params`), SI units
//   lower = 500.0
//   upper = 8000.0
//   scale = 0.0                            # optional; 0 = max(|lower|, |upper|)
//   initial = 3500.0                       # optional; default the study's parameter value
//   [[optimize.constraint]]
//   name = "fail_safe"
//   quantity = "fail_safe_margin_N"
//   over = "travel"                        # travel | target | design
//   at_least = 50.0                        # or at_most = ...
//   travel_from_mm = 1.6                   # optional (over = "travel"): first checked travel
//
// Problem 2, PID gains on the closed loop (optimize/pid_tuning.hpp):
//   [[optimize]]
//   name = "pid"
//   problem = "pid_gains"
//   solvers = ["slsqp", "cobyla"]            # gradient-based (Jets through RK4) vs derivative-free
//   step_time_s = 0.01, duration_s = 0.8, rk4_step_s = 1e-4, sample_interval_s = 5e-3
//   overshoot_max = 0.02, settle_band = 0.02, settle_by_s = 0.6
//   [[optimize.variable]]  parameter = "controller.position_gain", lower = 1.0, upper = 40.0
//   [[optimize.scenario]]  diaphragm = "upward", target_normal_force_N = 3000.0
// It writes scenarios.csv (ITAE, overshoot, t90, settling per scenario, start vs optimum)
// and response.png/svg instead of before_after.csv and travel.png/svg.
//
// Problem 3b, calibration against published response times (optimize/calibration.hpp):
//   problem = "calibration", solvers = ["ipopt", "slsqp"]
//   motor_angle_step_rad = 36.0, step_time_s = 0.01, duration_s = 0.8, rk4_step_s = 1e-4,
//   sample_interval_s = 1e-3, response_fraction = 0.9
//   [[optimize.variable]]  parameter = "motor.back_emf_constant", lower = 0.02, upper = 0.3
//   [[optimize.scenario]]  diaphragm = "upward", with_spring = true, response_time_ms = 160.0
// It writes scenarios.csv (published, start and calibrated response time per scenario).
//
// Problem 3a, co-design of mechanism and gains (optimize/co_design.hpp): see
// studies/kinds/optimize_co_design.hpp.
// Writes summary.json, variables.csv, before_after.csv, constraints.csv, history_<solver>.csv,
// travel.csv and convergence/travel plots (PNG + SVG with their .gp).
#pragma once

#include <string>

#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/kinds/optimize_sizing.hpp"
#include "studies/kinds/section_kind.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

// The spec and its readers: studies/kinds/optimize_spec.hpp; Problem 1 solved without files:
// studies/kinds/optimize_sizing.hpp; Problem 3a run and written: optimize_co_design.hpp.

/// The summary.json of a sizing section (problem = "sizing") that ran as `outcome`, but its
/// "files": status, objective, every solver's result, figures, the gradient check, the parameters.
Json OptimizeSummary(const OptimizeSectionSpec& spec, const OptimizeOutcome& outcome, const ResolvedParameters& params);

/// The study-runner entry: reads, runs, writes into out under folder + "/".
Json RunOptimizeSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                        const std::string& folder);

/// The estimated work of the section (section_work.hpp): SolveWork at OptimizeEvaluationWork
/// (studies/kinds/optimize_common.hpp).
SectionWork EstimateOptimizeWork(const OptimizeSectionSpec& spec);

/// The [[optimize]] kind for the study runner's table.
StudySectionKind OptimizeSectionKind();

}  // namespace clutchopt
