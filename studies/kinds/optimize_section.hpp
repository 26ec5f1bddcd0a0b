// The [[optimize]] section of a study file: one of the optimisation problems of
// optimize/ with the solvers to run on it, and its outputs.
//   - problem = "sizing" (default; Problem 1, spring and lever sizing,
//     optimize/quasi_static_design.hpp): an objective over the travel, design variables and
//     constraints over the travel, at the target or on the design. Writes variables.csv,
//     before_after.csv, constraints.csv, history_<solver>.csv, travel.csv and the
//     convergence and travel plots.
//   - problem = "pid_gains" (Problem 2, optimize/pid_tuning.hpp): controller gains on the
//     closed loop over step and disturbance scenarios. Writes scenarios.csv (ITAE,
//     overshoot, t90, settling per scenario, start and optimum) and the response plot.
//   - problem = "calibration" (Problem 3b, optimize/calibration.hpp): actuator parameters
//     against published response times. Writes scenarios.csv (published, start and
//     calibrated response time per scenario).
//   - problem = "co_design" (Problem 3a): studies/kinds/optimize_co_design.hpp.
// Every problem writes summary.json; plots are PNG + SVG with their .gp.
// The keys, their defaults, ranges and meaning are declared once, in
// studies/kinds/optimize_spec.cpp and optimize_fields.hpp; docs/optimize.md carries the table
// generated from them (`clutchopt section-keys`), with examples.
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
