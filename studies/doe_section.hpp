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

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/json.hpp"
#include "studies/output_directory.hpp"
#include "studies/parameter_file.hpp"
#include "studies/toml_fields.hpp"

namespace clutchopt {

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

enum class DoeOutputKind {
  quasi_static,  ///< a QuasiStaticOutputNames() entry at the section's operating point
  over_travel,   ///< a DesignFigures field over the engagement travel to the target Fn
  closed_loop,   ///< a metric of the step response of a named scenario
};

struct DoeOutput {
  std::string name;  ///< CSV column with unit: "aiding_force_N", "step.t90_s"
  DoeOutputKind kind = DoeOutputKind::quasi_static;
  std::string quantity;      ///< the quantity without the scenario prefix
  std::size_t scenario = 0;  ///< closed_loop: index into DoeSpec::scenarios
};

/// A step of the target normal force 0 → target at step_time_s from rest, clutch open
/// (the step of Problems 2 and 3a), simulated in closed loop with double precision.
struct DoeScenario {
  std::string name = "step";
  double target_normal_force_N = 3000.0;  ///< r [N], (0, 1e5]
  double step_time_s = 0.01;              ///< t0 [s], [0, duration_s)
  double duration_s = 0.8;                ///< end [s], (step_time_s, 100]
  double sample_interval_s = 1e-3;        ///< samples of the metrics [s], (0, duration_s]
  std::string integrator = "cvode";       ///< "cvode" or "rk4"
  double rk4_step_s = 1e-4;               ///< rk4 step [s], (0, 1e-2]
  double relative_tolerance = 1e-6;       ///< cvode [1], (0, 1e-2]
  double absolute_tolerance = 1e-8;       ///< cvode [state units], (0, 1e-2]
};

/// Closed-loop metric names (suffix after "SCENARIO.").
std::vector<std::string> DoeClosedLoopMetricNames();
/// Over-travel figure names.
std::vector<std::string> DoeOverTravelNames();

struct DoeConstraint {
  std::string output;          ///< a DoeOutput name
  std::optional<double> min;   ///< feasible when output ≥ min [unit of the output]
  std::optional<double> max;   ///< feasible when output ≤ max [unit of the output]
};

struct DoeObjective {
  std::string output;     ///< a DoeOutput name
  bool minimize = true;   ///< false: maximise
};

struct DoeSpec {
  std::string name;   ///< output sub-folder
  std::string title;
  std::string where;  ///< "file:line: doe[1]" of the section, for messages
  DoeMethod method = DoeMethod::latin_hypercube;
  std::int64_t samples = 0;  ///< latin-hypercube, sobol: number of cases, [1, kMaxDoeCases]
  std::uint64_t seed = 1;    ///< latin-hypercube, sobol
  bool digital_shift = true; ///< sobol
  std::vector<DoeFactor> factors;
  std::vector<DoeOutput> outputs;
  std::string at_variable = "motor_angle_rad";  ///< operating variable of quasi-static outputs
  double at_value = 36.0;                       ///< [SI unit of at_variable]
  double target_normal_force_N = 3000.0;        ///< over-travel figures: Fn at the end of the travel [N]
  std::vector<DoeScenario> scenarios;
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
Json WriteDoeProducts(const DoeSpec& spec, const std::vector<engine::CaseRecord>& records_by_id,
                      const OutputDirectory& out, const std::string& folder);

}  // namespace clutchopt
