// The [[montecarlo]] section of a study file: a design under uncertain inputs (a fit's
// parameter covariance, tolerances; studies/io/uncertain_inputs_reader.hpp), N samples evaluated case
// by case on the study engine, and the statistics of the outputs.
//   [[montecarlo]]
//   name = "fail_safe"                             # output sub-folder
//   title = "..."                                  # optional plot title
//   samples = 4000                                 # N, [2, 1e6]
//   sampling = "latin-hypercube"                   # plain | latin-hypercube | sobol
//   seed = 1
//   design_from = { summary = "../results/optimize_sizing_fitted/summary.json" }   # and/or
//   design = { "spring.preload" = 8000.0 }         # studies/io/design_point.hpp
//   diaphragm_fit = "../results/fit_diaphragms/downward_poly5/summary.json"
//   tolerances = [ { parameter = "spring.preload", sd_percent = 1.0 } ]
//   outputs = [ "min_fail_safe_margin_N", "step.t90_s" ]      # analysis/case_outputs.hpp
//   scenarios = [ { name = "step" } ]
//   limits = [ { output = "min_fail_safe_margin_N", min = 50.0, name = "fail_safe_bound" },
//              { output = "step.t90_s", max = 0.25 } ]        # violated when output < min or > max
//   confidence = 0.95                              # of the probability intervals
//   histogram_bins = 40
// Products (WriteMonteCarloProducts): cases.csv (up to 10^5 cases, else
// cases.csv.export.txt with the export command from cases.sqlite), statistics.csv, limits.csv,
// histograms.csv/.gp/.png/.svg, cdf.csv/.gp/.png/.svg, convergence.csv/.gp/.png/.svg,
// summary.json. docs/montecarlo.md documents every key.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "studies/io/case_outputs_reader.hpp"
#include "studies/io/design_point.hpp"
#include "studies/engine/case_records.hpp"
#include "studies/engine/case_section.hpp"
#include "studies/engine/record_stream.hpp"
#include "studies/io/json_fwd.hpp"
#include "uq/montecarlo_statistics.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/kinds/section_kind.hpp"
#include "studies/io/uncertain_inputs_reader.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// Most samples of one [[montecarlo]] section.
inline constexpr std::int64_t kMaxMonteCarloSamples = 1000000;

/// A design limit: violated by a done case when its output < min or > max.
struct MonteCarloLimit {
  std::string name;           ///< "min_fail_safe_margin_N >= 50" unless given
  std::string output;         ///< an output name
  std::optional<double> min;  ///< [unit of the output]
  std::optional<double> max;
};

struct MonteCarloSpec : CaseOutputSpec {
  std::string name;
  std::string title;
  std::string where;  ///< "file:line: montecarlo[1]"
  std::int64_t samples = 0;
  UncertainInputs inputs;
  DesignPoint design;
  std::vector<MonteCarloLimit> limits;
  double confidence = 0.95;
  int histogram_bins = 40;
};

/// Reads and checks one [[montecarlo]] table; InputError "FILE:LINE: FIELD: ..." for a bad key.
MonteCarloSpec ReadMonteCarloSpec(const TomlContext& section, const ResolvedParameters& params);

/// The cases: sample id → the uncertain inputs' values at the design → the outputs.
std::unique_ptr<engine::CaseSection> MakeMonteCarloCases(const MonteCarloSpec& spec);

/// Per output: the statistics over the done cases; per limit: P(violation).
struct MonteCarloResults {
  std::int64_t cases = 0, done = 0, failed = 0;
  std::vector<montecarlo::SampleStatistics> outputs;
  std::vector<montecarlo::ProbabilityEstimate> limits;          ///< over the done cases
  std::vector<montecarlo::ProbabilityEstimate> limits_if_failed_violate;  ///< failed cases counted as violations
};

/// Statistics of records (any order; failed cases are left out and counted).
MonteCarloResults ComputeMonteCarloResults(const MonteCarloSpec& spec, const std::vector<engine::CaseRecord>& records);

/// Whether a done case's outputs violate limit `limit`.
bool ViolatesLimit(const MonteCarloSpec& spec, std::size_t limit, const std::vector<double>& outputs);

/// Writes the products under `folder` + "/" and returns the summary: from the records
/// streamed pass by pass (the statistics, quantiles and plots from the done cases' outputs
/// read as numbers, 8 bytes a case an output; cases.csv streamed row by row up to
/// kMaxCasesCsvRows cases, above which kCasesCsvExportFile says how to export it from
/// cases.sqlite), or from records in memory, ordered by id (the same products).
/// `max_cases_csv_rows`: the limit of cases.csv (a test sets a small one).
Json WriteMonteCarloProducts(const MonteCarloSpec& spec, const engine::RecordStream& records, const OutputDirectory& out,
                             const std::string& folder, std::int64_t max_cases_csv_rows = kMaxCasesCsvRows);
Json WriteMonteCarloProducts(const MonteCarloSpec& spec, const std::vector<engine::CaseRecord>& records_by_id,
                             const OutputDirectory& out, const std::string& folder);

/// The note a section of more than kMaxCasesCsvRows cases writes instead of cases.csv.
inline constexpr const char* kCasesCsvExportFile = "cases.csv.export.txt";

/// The [[montecarlo]] entry of the study runner's section table.
/// The estimated work (section_work.hpp): samples x CaseOutputWork.
SectionWork EstimateMonteCarloWork(const MonteCarloSpec& spec);

StudySectionKind MonteCarloSectionKind();

}  // namespace clutchopt
