// Every quasi-static quantity at one operating point (model/quasi_static.hpp, eqs. (11)-(17),
// (33)-(35)) and the over-travel figures, as JSON: the body of `clutchopt quasi-static` and
// of the [[quasi_static]] section of a study file.
//   [[quasi_static]]
//   name = "holding_with_spring"        # output sub-folder (summary.json)
//   at = { normal_force_N = 3000.0 }    # exactly one of motor_angle_rad, lever_angle_rad,
//                                       # piston_travel_m, piston_travel_mm, normal_force_N, piston_force_N
//   without_spring = true               # optional: Fp = Ks = 0 (the same actuator, no aid)
//   set = { "spring.stiffness" = 1e6 }  # optional: parameters by full name, SI, in their ranges
//   diaphragm = "downward"              # optional: its laws, the diaphragm.* values you set kept
// summary.json: {"operating_point", "outputs" (every quantity with its unit in the name),
// "over_travel", "warnings" (a point outside the diaphragm's valid travel), "parameters"}.
#pragma once

#include "studies/kinds/section_kind.hpp"

#include <string>
#include <utility>
#include <vector>

#include "model/actuator_params.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// The JSON of `clutchopt quasi-static` at `variable` = value: a key of kOperatingKeys
/// (model/quasi_static.hpp) and its value in the key's unit ("piston_travel_mm" in mm); the
/// messages and "operating_point" name them as written.
/// Throws InputError "`where`...: ..." for an unknown variable or a point the model refuses.
Json QuasiStaticJson(const ActuatorParams<double>& params, const std::string& variable, double value, const std::string& where);

struct QuasiStaticSectionSpec {
  std::string name;
  std::string title;
  std::string variable;                  ///< operating variable, e.g. "normal_force_N"
  double value = 0.0;                    ///< [unit of the variable; mm for piston_travel_mm]
  std::string diaphragm;                 ///< empty: the study's
  bool without_spring = false;
  std::vector<std::pair<std::string, double>> set;  ///< parameter full name, value [SI]
  std::string where;                     ///< "file:line: quasi_static[1].at: " for messages
};

/// Reads one [[quasi_static]] table; throws InputError with file, line and field.
QuasiStaticSectionSpec ReadQuasiStaticSpec(const TomlContext& context);

/// The section's JSON (QuasiStaticJson of its point with its diaphragm and spring).
Json ComputeQuasiStaticSection(const QuasiStaticSectionSpec& spec, const ResolvedParameters& params);

/// Computes the section and writes folder/summary.json; returns the summary.
Json RunQuasiStaticSection(const QuasiStaticSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                           const std::string& folder);

/// The [[quasi_static]] kind for the study runner's table.
/// The estimated work of a section (section_work.hpp): one quasi-static point and the
/// over-travel figures (kOverTravelFiguresWork, analysis/case_outputs.hpp).
SectionWork EstimateQuasiStaticWork();

StudySectionKind QuasiStaticSectionKind();

}  // namespace clutchopt
