// Fitting diaphragm force-travel data from the CLI (`clutchopt fit`) and from study files
// ([[fit]] sections) and writing the results (a parameter file loads a fit into the model's
// diaphragm with studies/io/diaphragm_fit.hpp).
//   [[fit]]
//   name = "upward_poly5"            # output sub-folder
//   title = "..."                    # optional plot title
//   data = "../data/diaphragm_upward.csv"   # relative to the study file
//   travel_column = "travel_mm"      # suffix _m or _mm
//   force_column = "force_N"         # suffix _N or _kN
//   direction_column = "direction"   # optional; otherwise split at the largest travel
//   weight_column = "weight"         # optional, > 0
//   branch = "loading"               # loading, unloading, all
//   model = "poly"                   # poly, exp-tanh, almen-laszlo
//   degree = 5                       # poly: [1, 10]
//   intercept = false                # poly
//   loss = "huber:20"                # squared, huber:SCALE_N, cauchy:SCALE_N
//   gate_gain_free = false           # exp-tanh
//   gate_gain_per_m = 1e5            # exp-tanh, (0, 1e8) 1/m
//   outer_diameter_m = 0.2           # almen-laszlo geometry, (0, 2) m; inner_diameter_m
//                                    #   (0, 2) m and < outer; youngs_modulus_Pa (0, 1e13);
//                                    #   poissons_ratio (0, 0.5)
//   compare = false                  # model selection across forms and degrees
// Output: summary.json, curve.csv (fit and 95 % band), points.csv (data, fitted, residual),
// compare.csv (with compare), fit.gp → fit.png + fit.svg.
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "fit/fit.hpp"
#include "model/diaphragm.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"

namespace clutchopt {

/// Largest force-travel CSV accepted [bytes]: 64 MiB, about a million rows of a test
/// rig's log (the shipped samples are below 10 kB). A larger file is refused before it is
/// read, as is anything that is not a regular file (CheckInputFile).
inline constexpr std::uintmax_t kMaxDataFileBytes = std::uintmax_t{64} << 20;

struct TomlContext;  // studies/io/toml_fields.hpp

struct FitSpec {
  std::string name;   ///< for titles
  std::string title;
  std::string data_file;
  /// The CSV text itself, when the caller has it in memory (the Python package's arrays);
  /// data_file then only names it in messages. Empty: read data_file.
  std::optional<std::string> data_text;
  fit::CsvColumns columns;
  fit::BranchSelection branch = fit::BranchSelection::kLoading;
  fit::FitOptions options;
  bool compare = false;
};

/// Reads one [[fit]] table (data path relative to the study file); InputError on bad input.
FitSpec ReadFitSpec(const TomlContext& context);

/// Checks a `clutchopt fit` flag against the [[fit]] section's range of setting `key`
/// ("degree", "gate_gain_per_m", "outer_diameter_m", "inner_diameter_m",
/// "youngs_modulus_Pa", "poissons_ratio"): InputError "OPTION VALUE: allowed RANGE".
void CheckFitSetting(const char* key, double value, const std::string& option);
/// The [[fit]] section's entry of setting `key` (its range, for a flag that sets it).
SettingInfo FitSetting(const char* key);

/// The cross-field rule of the Almen-Laszlo geometry: inner diameter < outer diameter;
/// InputError `message` + the outer diameter + " m" otherwise.
void CheckFitDiameters(const fit::CurveFormOptions& form, const std::string& message);

/// Reads the data file and selects the branch as RunFit does, without fitting: InputError
/// when the file cannot be read, a column is missing, a row is bad or the branch is empty.
void CheckFitData(const FitSpec& spec);

/// What a fit computes before writing: every row of the data, the fitted branch and the fit
/// (the best by AIC with `compare`).
struct FitComputation {
  fit::ForceTravelData all, data;
  fit::FitResult result;
  fit::Comparison comparison;  ///< with spec.compare only
};

/// Reads the data and fits (or compares); writes nothing. Bad data or options → InputError.
FitComputation ComputeFit(const FitSpec& spec);

/// The summary.json RunFit writes for `computed`, but its "files" and "plot".
Json FitSummary(const FitSpec& spec, const FitComputation& computed);

/// ComputeFit, then writes the files under `prefix` and returns the summary.
/// Bad data or options → InputError, nothing written.
Json RunFit(const FitSpec& spec, const OutputDirectory& out, const std::string& prefix = "");

/// Passes over the data counted per fitted form by EstimateFitWork: the shipped fits take 3
/// to 11 iterations.
inline constexpr double kFitPassesPerForm = 50.0;
/// Forms fitted with `compare` (fit::CompareForms: poly degrees 1-10 with and without
/// intercept, exp-tanh, almen-laszlo).
inline constexpr double kComparedForms = 22.0;

/// The estimated work (section_work.hpp): rows x forms x kFitPassesPerForm, the rows taken as
/// the data's bytes / 8 (the shortest two-column row with decimals, "1.5,2.5\n") and the
/// forms 1 or, with compare, kComparedForms. At the kMaxDataFileBytes cap this is 9.2e9.
SectionWork EstimateFitWork(const FitSpec& spec);

/// The [[fit]] kind for the study runner's table.
StudySectionKind FitSectionKind();

}  // namespace clutchopt
