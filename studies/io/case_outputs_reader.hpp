// Reading the outputs of a many-case section ([[doe]], [[montecarlo]], [[sensitivity]]; the
// evaluator: analysis/case_outputs.hpp) from its study-file keys `outputs`, `at`,
// `target_normal_force_N` and `scenarios`, checking them at the study's parameters, and
// describing them in summary.json. docs/doe.md documents every key and output.
#pragma once

#include "analysis/case_outputs.hpp"
#include "model/actuator_params.hpp"
#include "studies/io/json_fwd.hpp"
#include "studies/io/setting_fields.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// The keys ReadCaseOutputs reads, for a kind's field list (studies/io/setting_fields.hpp):
/// the keys its table may hold and its key table in the docs. target_normal_force_N is read
/// from this entry (the default: CaseOutputSpec's); the others by ReadCaseOutputs itself.
template <class Visit>
void VisitCaseOutputKeys(CaseOutputSpec& spec, Visit&& visit) {
  ReadBySection by_section;
  visit(by_section, BySectionSetting("outputs", "array of strings",
                                     "1 to 64 output names, each once, in column order ([outputs](doe.md#outputs))",
                                     Presence::required));
  visit(by_section, BySectionSetting("at", "table with one operating variable",
                                     "where quasi-static outputs are evaluated: one of `motor_angle_rad`, "
                                     "`lever_angle_rad`, `piston_travel_m`, `piston_travel_mm` (in mm), `normal_force_N`, "
                                     "`piston_force_N`; default `{ motor_angle_rad = 36.0 }`"));
  visit(spec.target_normal_force_N, SettingInfo{.key = "target_normal_force_N",
                                                .unit = "N",
                                                .lower = 0.0,
                                                .upper = 1e5,
                                                .open_lower = true,
                                                .description = "Fn at the end of the engagement travel of the over-travel "
                                                               "figures"});
  visit(by_section, BySectionSetting("scenarios", "array of tables",
                                     "closed-loop step scenarios, each used by at least one output "
                                     "([outputs](doe.md#outputs))"));
}

/// Reads `at`, `target_normal_force_N`, `scenarios` and `outputs` (1 to 64) of a section
/// into `spec`; every scenario must be used by an output. Throws InputError.
void ReadCaseOutputs(const TomlContext& section, CaseOutputSpec& spec);

/// Cheap checks at `params`: the operating point and the over-travel target exist for the
/// study's diaphragm (InputError naming `at` or `target_normal_force_N`). `varied` lists the
/// parameters the study's cases change (full SI names): where none changes what decides it
/// (diaphragm.* for a force, nothing for a lever angle, lever.slider_arm and screw.* for a
/// motor angle, lever.piston_arm for a piston travel), the operating
/// point and every scenario's target_normal_force_N are checked by OperatingReachError here,
/// before any case (exit 2); otherwise each case checks its own and fails.
void CheckCaseOutputsAt(const TomlContext& section, const CaseOutputSpec& spec, const ActuatorParams<double>& params,
                        const std::vector<std::string>& varied);

/// JSON of the outputs, operating point, over-travel target and scenarios (fields
/// "outputs", "operating_point", "over_travel_target_normal_force_N", "scenarios").
void AddCaseOutputsJson(const CaseOutputSpec& spec, Json& j);

}  // namespace clutchopt
