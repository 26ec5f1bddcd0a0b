// The [[doe]] section of a study file: a design of experiments over named model
// parameters, evaluated case by case by the study engine (studies/engine/case_section.hpp).
//   [[doe]]
//   name = "quasi_static"                        # output sub-folder
//   title = "..."                                # optional plot title
//   method = "latin-hypercube"                   # "full-factorial" | "latin-hypercube" | "sobol"
//   samples = 2048                               # latin-hypercube, sobol: number of cases
//   seed = 1                                     # latin-hypercube, sobol (digital shift)
//   digital_shift = true                         # sobol: false = Boost's plain sequence
//   factors = [ { parameter = "spring.preload", from = 2000.0, to = 5000.0 },
//               { parameter = "lever.slider_arm_mm", from = 160.0, to = 200.0, levels = 5 } ]
//   outputs = [ "aiding_force_N",                # quasi-static output at `at`
//               "min_fail_safe_margin_N",        # over-travel figure (Problem 1's)
//               "step.t90_s" ]                   # closed-loop metric of scenario "step"
//   at = { motor_angle_rad = 36.0 }              # operating point of the quasi-static outputs
//   target_normal_force_N = 3000.0               # end of the travel of the over-travel figures
//   scenarios = [ { name = "step", target_normal_force_N = 3000.0 } ]
//   objective = { output = "peak_motor_current_engaging_A", sense = "minimize" }
//   constraints = [ { output = "min_fail_safe_margin_N", min = 50.0 } ]
//   main_effect_bins = 10                        # bins per factor of the main-effects plot
// Factors are any scalar parameter by full name (`clutchopt params`); a length also takes
// "NAME_mm" with bounds in mm (converted to m). Units everywhere else are SI.
// Products (WriteDoeProducts): cases.csv, summary.json, scatter_matrix.gp/.png/.svg,
// main_effects.csv and main_effects.gp/.png/.svg. docs/doe.md documents every key.
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "studies/io/case_outputs_reader.hpp"
#include "studies/engine/case_section.hpp"
#include "studies/engine/record_stream.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

enum class DoeMethod { full_factorial, latin_hypercube, sobol };

/// "full-factorial", "latin-hypercube", "sobol".
const char* DoeMethodName(DoeMethod method);

/// Most cases one [[doe]] section may have.
inline constexpr std::int64_t kMaxDoeCases = 1000000;
/// Most factors one [[doe]] section may have.
inline constexpr std::size_t kMaxDoeFactors = 32;

struct DoeFactor {
  std::string parameter;  ///< full name in SI, "lever.slider_arm" (a "_mm" key is converted)
  std::string column;     ///< CSV column with unit, "lever.slider_arm_m"
  std::string unit;       ///< SI unit of the parameter
  double from = 0.0;      ///< lower bound [SI unit]
  double to = 1.0;        ///< upper bound [SI unit], > from
  int levels = 0;         ///< full factorial: number of levels, ≥ 2 (0 otherwise)
};

// The outputs and scenarios are shared with the other many-case kinds (analysis/case_outputs.hpp).
using DoeOutputKind = CaseOutputKind;
using DoeOutput = CaseOutput;
using DoeScenario = StepScenario;

/// Closed-loop metric names (suffix after "SCENARIO.").
inline std::vector<std::string> DoeClosedLoopMetricNames() { return ClosedLoopMetricNames(); }
/// Over-travel figure names.
inline std::vector<std::string> DoeOverTravelNames() { return OverTravelFigureNames(); }

struct DoeConstraint {
  std::string output;          ///< a DoeOutput name
  std::optional<double> min;   ///< feasible when output ≥ min [unit of the output]
  std::optional<double> max;   ///< feasible when output ≤ max [unit of the output]
};

struct DoeObjective {
  std::string output;     ///< a DoeOutput name
  bool minimize = true;   ///< false: maximise
};

/// The design; the outputs, operating point, over-travel target and scenarios are the
/// CaseOutputSpec base.
struct DoeSpec : CaseOutputSpec {
  std::string name;   ///< output sub-folder
  std::string title;
  std::string where;  ///< "file:line: doe[1]" of the section, for messages
  DoeMethod method = DoeMethod::latin_hypercube;
  std::int64_t samples = 0;  ///< latin-hypercube, sobol: number of cases, [1, kMaxDoeCases]
  std::uint64_t seed = 1;    ///< latin-hypercube, sobol
  bool digital_shift = true; ///< sobol
  std::vector<DoeFactor> factors;
  std::optional<DoeObjective> objective;
  std::vector<DoeConstraint> constraints;
  int main_effect_bins = 10;  ///< latin-hypercube, sobol: bins per factor, [2, 100]

  /// Number of cases of the design.
  std::int64_t CaseCount() const;
};

/// Reads and checks one [[doe]] table; throws InputError "FILE:LINE: FIELD: what; allowed
/// RANGE" for an unknown parameter or output, a bad bound, zero samples, too many cases.
DoeSpec ReadDoeSpec(const TomlContext& section, const ResolvedParameters& params);

/// The cases of the design, at the resolved parameters. A case whose parameters the model
/// refuses (Validate) fails with the model's message.
std::unique_ptr<engine::CaseSection> MakeDoeCases(const DoeSpec& spec, const ResolvedParameters& params);

/// Statistics over the finished cases of one output.
struct DoeOutputStatistics {
  std::string name;
  std::int64_t count = 0;  ///< done cases
  double min = 0.0, max = 0.0, mean = 0.0;  ///< [unit of the output]; 0 when count = 0
};

struct DoeStatistics {
  std::int64_t cases = 0, done = 0, failed = 0;
  std::int64_t feasible = 0;  ///< done cases meeting every constraint
  std::vector<DoeOutputStatistics> outputs;
  std::optional<std::size_t> best;  ///< index into the records of the best feasible case
};

/// Statistics of records ordered by id (spec.objective and spec.constraints decide `best`).
DoeStatistics ComputeDoeStatistics(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id);

/// Means of each output over bins of each factor (main effects).
struct DoeMainEffects {
  /// Per factor: bins (full factorial: its levels), their centre [SI unit of the factor],
  /// the centre as a fraction of the factor's range [1], and per output the mean over the
  /// done cases in the bin (NaN for an empty bin) and their count.
  struct Factor {
    std::vector<double> centre;
    std::vector<double> fraction;
    std::vector<std::vector<double>> mean;  ///< mean[output][bin]
    std::vector<std::int64_t> count;        ///< done cases per bin
  };
  std::vector<Factor> factors;
};

DoeMainEffects ComputeDoeMainEffects(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id);

/// Writes the products under `folder` + "/" into `out` (not committed) and returns the
/// summary: cases.csv, summary.json, scatter_matrix.{gp,png,svg}, main_effects.{csv,gp,png,svg}.
/// From the records streamed in one pass (cases.csv row by row, the statistics and main
/// effects gathered as it goes; the records are never all in memory), or from records in
/// memory, ordered by id (the same products).
Json WriteDoeProducts(const DoeSpec& spec, const engine::RecordStream& records, const OutputDirectory& out,
                      const std::string& folder);
Json WriteDoeProducts(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id,
                      const OutputDirectory& out, const std::string& folder);

/// The estimated work of the design (section_work.hpp): its cases x CaseOutputWork (one
/// quasi-static point, the over-travel figures, each scenario's simulation).
SectionWork EstimateDoeWork(const DoeSpec& spec);

/// The [[doe]] kind for the study runner's table.
StudySectionKind DoeSectionKind();

}  // namespace clutchopt
