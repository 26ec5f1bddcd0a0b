// The [[robust]] section of a study file: robust sizing (optimize/robust_sizing.hpp),
// Problem 1 with chance constraints (mean − κ sd of each limit over a fixed sample set) and
// a robust objective (mean or mean + κ_f sd of the peak), against the nominal optimum of
// the same problem, both re-assessed on fresh samples. Its keys (with defaults, ranges and
// meaning) are declared once, in robust_section.cpp (kRobustFields) and, for the
// [robust.sizing] table, in optimize_spec.cpp; docs/robust-sizing.md carries the table
// generated from them (`clutchopt section-keys`), with examples.
// A design variable that is also toleranced follows the design: additively for a tolerance
// in SI units, relatively for a _percent one (optimize/robust_sizing.hpp).
// With a target, a limit held by `failure_probability` is certified when the one-sided
// Clopper-Pearson bound of its failures on the validation samples, at `confidence`, is
// within p; when the calibration cannot reach the target or a limit is not certified the
// section still writes everything and lists why in summary.json's requirements_not_met, and
// `clutchopt run` exits 3.
// Writes summary.json, comparison.csv (nominal vs robust optimum: variables, peak at the
// nominal parameters, SAA statistics, fresh-sample failure probabilities with 95 %
// intervals), variables.csv, constraints.csv and history/convergence of the robust problem,
// samples.csv (the SAA sample set), calibration.csv (a target's κ steps), validation.csv
// (every fresh sample at both optima) and validation.{gp,png,svg} (empirical CDFs of the
// least fail-safe margin and the peak).
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "optimize/robust_sizing.hpp"
#include "optimize/robust_target.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/kinds/optimize_sizing.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/uncertain_inputs_reader.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

struct RobustSectionSpec {
  std::string name;
  std::string title;
  OptimizeSectionSpec sizing;  ///< the nominal Problem 1 ([robust.sizing])
  UncertainInputs inputs;
  int samples = 64;
  double k_sd = 2.0;
  std::optional<double> failure_probability;  ///< set: a target per limit, certified
  double confidence = 0.95;                   ///< of the certificate (one-sided)
  int calibration_samples = 2000;
  std::uint64_t calibration_seed = 3;
  std::map<std::string, double> k_sd_by_constraint;
  std::vector<std::string> nominal_constraints;
  double objective_k_sd = 0.0;
  int validation_samples = 2000;
  std::uint64_t validation_seed = 2;
};

/// Reads one [[robust]] table (and its fit summaries); throws InputError "file:line: field: ...".
RobustSectionSpec ReadRobustSpec(const TomlContext& context);

/// The target of a spec with failure_probability (optimize/robust_target.hpp).
optimize::FailureTarget TargetOf(const RobustSectionSpec& spec);

/// The sampled parameter sets of `inputs` with `seed`, `count` of them, around `base`, and
/// how each design variable of `design` follows the design.
std::vector<ActuatorParams<double>> DrawParameterSets(const UncertainInputs& inputs, std::uint64_t seed, int count,
                                                      const ActuatorParams<double>& base);
std::vector<optimize::SampleDeviation> DeviationsOf(const UncertainInputs& inputs,
                                                    const optimize::QuasiStaticDesignSpec& design);

/// Everything a [[robust]] section computes (no files).
struct RobustOutcome {
  OptimizeOutcome nominal;                          ///< Problem 1 by the section's solvers
  std::vector<double> robust_start;
  optimize::OptimizationResult robust_start_assessment;
  std::vector<optimize::OptimizationResult> robust;  ///< one per solver
  optimize::GradientCheckReport robust_gradient_check;  ///< at the robust start
  optimize::DesignFigures robust_figures;           ///< at the nominal parameters
  optimize::UncertaintyAssessment nominal_in_sample, robust_in_sample;  ///< on the SAA samples
  optimize::UncertaintyAssessment nominal_fresh, robust_fresh;          ///< on the fresh samples
  // A target's calibration and certificate (failure_probability given).
  std::vector<std::string> targeted_limits;
  optimize::TargetCalibration calibration;
  optimize::TargetCertificate certificate;
  std::vector<std::string> requirements_not_met;  ///< empty: met (or no target)
  std::vector<std::vector<double>> sample_values;   ///< the SAA samples (UncertainInputs::Columns())
  double wall_time_s = 0.0;
};

/// The sizing's named diaphragm keeps `user_diaphragm` (as RunOptimize's).
RobustOutcome RunRobust(const RobustSectionSpec& spec, const ActuatorParams<double>& params, const std::string& where,
                        const UserDiaphragmValues& user_diaphragm = {});

/// The study-runner entries.
void CheckRobustSection(const TomlContext& section, const ResolvedParameters& params);
Json RunRobustSection(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                      const std::string& folder);

/// The estimated work (section_work.hpp), with T = travel_points and SolveWork of
/// optimize_common.hpp: the nominal Problem 1, SolveWork(T); the robust solves (one, or with
/// failure_probability the calibration's FailureTarget::iterations), each SolveWork(samples x T);
/// the assessments, T x (2 samples + 2 validation_samples + iterations x calibration_samples).
SectionWork EstimateRobustWork(const RobustSectionSpec& spec);

/// The [[robust]] kind for the study runner's table.
StudySectionKind RobustSectionKind();

}  // namespace clutchopt
