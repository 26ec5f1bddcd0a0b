// A parameter file's `diaphragm_fit = "PATH"`: the summary.json a fit wrote (`clutchopt fit`,
// a [[fit]] section) loaded into the model's diaphragm.
#pragma once

#include <map>
#include <string>

#include "model/diaphragm.hpp"
#include "studies/io/json_fwd.hpp"

namespace clutchopt {

/// Refuses (InputError "PREFIX...", with `use`, e.g. "using it in the model") a fit summary
/// that is not a converged fit: its "status" says what it is ("worse than the mean: R² = -0.2
/// < 0 ..." or "did not converge"), and a "converged" one must hold "r_squared" as a number in
/// [0, 1] (a fit sets "worse than the mean" below 0; a missing, null or out-of-range value is a
/// hand-edited or damaged file), named with its value and range.
void CheckFitSummaryStatus(const Json& summary, const std::string& prefix, const std::string& use);

/// Sets the DiaphragmParams fields a fit's summary.json determines ("model_diaphragm");
/// valid_travel_max becomes the smallest data range of the fits applied so far.
/// `where` ("file:line") prefixes messages; `origin` records "where (diaphragm_fit PATH)".
void ApplyDiaphragmFit(const std::string& summary_path, const std::string& where, DiaphragmParams<double>& diaphragm,
                       std::map<std::string, std::string>& origin);

/// Whether `origin` (an entry of ResolvedParameters::origin) is a diaphragm_fit's, as
/// ApplyDiaphragmFit records it.
bool SetByDiaphragmFit(const std::string& origin);

/// The diaphragm fields a diaphragm_fit set (SetByDiaphragmFit): their names, comma-separated
/// in key order ("diaphragm.kiss_point, diaphragm.piston_force_c1"), and the origin of the
/// last; both empty when no fit set one.
struct FittedDiaphragmFields {
  std::string fields;
  std::string origin;
};
FittedDiaphragmFields FittedDiaphragm(const std::map<std::string, std::string>& origin);

}  // namespace clutchopt
