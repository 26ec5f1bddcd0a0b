// Reading the uncertain inputs of a section ([[montecarlo]], [[robust]]; the mathematics:
// uq/uncertain_inputs.hpp) from its study-file keys and the fit summaries they name, and
// describing them in summary.json.
//
//   diaphragm_fit = "../results/fit_diaphragms/downward_poly5/summary.json"   # or an array
//   tolerances = [ { parameter = "spring.preload", sd = 40.0 },               # normal, N
//                  { parameter = "spring.stiffness", sd_percent = 2.0 },      # normal, 2 % of nominal
//                  { parameter = "lever.piston_arm_mm", plus_minus = 0.1 },   # uniform ± 0.1 mm
//                  { parameter = "screw.kinetic_friction", sd = 0.02, truncate = true } ]
//   sampling = "latin-hypercube"    # "plain" (default), "latin-hypercube", "sobol"
//   seed = 1
#pragma once

#include <string>

#include "studies/io/json_fwd.hpp"
#include "studies/io/setting_fields.hpp"
#include "uq/uncertain_inputs.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// The study-file keys ReadUncertainInputs reads (a kind lists them in its CheckKeys).
inline constexpr const char* kUncertainInputKeys[] = {"diaphragm_fit", "tolerances", "sampling", "seed"};

/// The same keys for a kind's field list (studies/io/setting_fields.hpp): the keys its table
/// may hold and its key table in the docs; ReadUncertainInputs reads them.
template <class Visit>
void VisitUncertainInputKeys(Visit&& visit) {
  ReadBySection by_section;
  visit(by_section, BySectionSetting("sampling", "string",
                                     "how the unit-cube points are drawn: `plain` (default), `latin-hypercube`, "
                                     "`sobol`"));
  visit(by_section, BySectionSetting("seed", "integer",
                                     "[0, 2^63 - 1], default 1: seeds the draws; sample id `k` depends only on "
                                     "(seed, sampling, dimension, N, k)"));
  visit(by_section, BySectionSetting("diaphragm_fit", "path or array of paths",
                                     "relative to the study file: `summary.json` of `clutchopt fit` / `[[fit]]`; "
                                     "its curve's coefficients are drawn from the fit's covariance"));
  visit(by_section, BySectionSetting("tolerances", "array of tables",
                                     "one per parameter ([tolerances](montecarlo.md#tolerances))"));
}

/// Reads the uncertain inputs of a section (paths relative to the study file). Throws
/// InputError "FILE:LINE: FIELD: what; allowed ..." for an unreadable or unusable fit
/// summary, an unknown parameter, a bad width, a parameter toleranced twice. An empty
/// result (no keys) is allowed; the caller decides whether it needs inputs.
UncertainInputs ReadUncertainInputs(const TomlContext& section);

/// Reads one fit summary.json (a `clutchopt fit` / [[fit]] result). `where` prefixes
/// messages ("file:line: montecarlo[1].diaphragm_fit"). Throws InputError.
FitUncertainty ReadFitUncertainty(const std::string& summary_path, const std::string& where);

/// JSON description of the inputs (for summary.json and signatures).
Json UncertainInputsJson(const UncertainInputs& inputs);

}  // namespace clutchopt
