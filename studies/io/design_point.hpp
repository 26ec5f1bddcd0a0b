// The design a robustness or sensitivity section is evaluated at: the study's parameters,
// then the variables of an optimisation's optimum, then values given in the section.
//   design_from = { summary = "../results/optimize_sizing_fitted/summary.json",
//                   section = "sizing_fitted_downward" }   # section: needed when the study has several
//   design = { "spring.preload" = 8000.0, "lever.piston_arm_mm" = 30.0 }   # SI, lengths also _mm
// The optimum is the feasible result (results[]) of the optimize section whose objective is
// the section's reported `objective`; its non-auxiliary variables (name, value) are set.
// Only the variables are taken: the diaphragm and every other parameter are the study's, so
// the section's parameters should be those the optimisation used (the summary records the
// largest relative difference of the optimisation's parameters from the study's).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "model/actuator_params.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/setting_fields.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

struct DesignPoint {
  ActuatorParams<double> params;                         ///< the study's parameters at the design
  std::vector<std::pair<std::string, double>> values;    ///< what was set, full SI names, in order
  std::string source;                                    ///< "study parameters", "SUMMARY (section S, ipopt)", ...
  double largest_parameter_difference = 0.0;             ///< design_from: max |study − optimisation| / max(|optimisation|, 1e-300) over the other parameters
  std::string largest_difference_parameter;              ///< where it is
};

/// The keys ReadDesignPoint reads.
inline constexpr const char* kDesignPointKeys[] = {"design", "design_from"};

/// The same keys for a kind's field list (studies/io/setting_fields.hpp): the keys its table
/// may hold and its key table in the docs; ReadDesignPoint reads them.
template <class Visit>
void VisitDesignPointKeys(Visit&& visit) {
  ReadBySection by_section;
  visit(by_section, BySectionSetting("design", "table `{ \"group.field\" = value }`",
                                     "values set after `design_from`, SI (lengths also `_mm`), each inside its "
                                     "parameter's range; default: the study's parameters"));
  visit(by_section, BySectionSetting("design_from", "`{ summary, section }`",
                                     "an optimisation's `summary.json` (of a study or of `clutchopt optimize`); "
                                     "`section` names the optimize section when there are several. The feasible "
                                     "result whose objective is the section's is taken; its non-auxiliary "
                                     "variables are set"));
}

/// Reads `design_from` and `design` of a section (paths relative to the study file) and
/// validates the result (Validate). Throws InputError "file:line: field: ...".
DesignPoint ReadDesignPoint(const TomlContext& section, const ResolvedParameters& params);

/// JSON: source, the values set, the parameter difference.
Json DesignPointJson(const DesignPoint& design);

}  // namespace clutchopt
