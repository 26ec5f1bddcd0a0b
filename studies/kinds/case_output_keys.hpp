// The keys of a many-case section ([[doe]], [[montecarlo]], [[sensitivity]]) that a reader
// shared by the kinds reads, declared once for the kinds' field lists (the keys a table may
// hold) and their key tables in the docs (studies/io/setting_fields.hpp, key_table.hpp):
//   outputs, at, target_normal_force_N, scenarios   ReadCaseOutputs (studies/case_outputs.hpp)
//   design, design_from                             ReadDesignPoint (studies/io/design_point.hpp)
//   sampling, seed, diaphragm_fit, tolerances       ReadUncertainInputs (studies/uncertain_inputs.hpp)
// Those readers check their values themselves; here they are ReadBySection entries.
#pragma once

#include "studies/io/setting_fields.hpp"

namespace clutchopt {

/// outputs, at, target_normal_force_N, scenarios.
template <class Visit>
void VisitCaseOutputKeys(Visit&& visit) {
  ReadBySection by_section;
  visit(by_section, SettingInfo{.key = "outputs",
                                .type = "array of strings",
                                .presence = Presence::required,
                                .description = "1 to 64 output names, each once, in column order ([outputs](doe.md#outputs))"});
  visit(by_section, SettingInfo{.key = "at",
                                .type = "table with one operating variable",
                                .description = "where quasi-static outputs are evaluated: one of `motor_angle_rad`, "
                                               "`lever_angle_rad`, `piston_travel_m`, `normal_force_N`, `piston_force_N` "
                                               "(SI); default `{ motor_angle_rad = 36.0 }`"});
  visit(by_section, SettingInfo{.key = "target_normal_force_N",
                                .type = "number, N",
                                .description = "Fn at the end of the engagement travel of the over-travel figures; "
                                               "(0, 1e5], default 3000"});
  visit(by_section, SettingInfo{.key = "scenarios",
                                .type = "array of tables",
                                .description = "closed-loop step scenarios, each used by at least one output "
                                               "([outputs](doe.md#outputs))"});
}

/// design, design_from.
template <class Visit>
void VisitDesignPointKeys(Visit&& visit) {
  ReadBySection by_section;
  visit(by_section, SettingInfo{.key = "design",
                                .type = "table `{ \"group.field\" = value }`",
                                .description = "values set after `design_from`, SI (lengths also `_mm`), each inside its "
                                               "parameter's range; default: the study's parameters"});
  visit(by_section, SettingInfo{.key = "design_from",
                                .type = "`{ summary, section }`",
                                .description = "an optimisation's `summary.json` (of a study or of `clutchopt optimize`); "
                                               "`section` names the optimize section when there are several. The feasible "
                                               "result whose objective is the section's is taken; its non-auxiliary "
                                               "variables are set"});
}

/// sampling, seed, diaphragm_fit, tolerances.
template <class Visit>
void VisitUncertainInputKeys(Visit&& visit) {
  ReadBySection by_section;
  visit(by_section, SettingInfo{.key = "sampling",
                                .type = "string",
                                .description = "how the unit-cube points are drawn: `plain` (default), `latin-hypercube`, "
                                               "`sobol`"});
  visit(by_section, SettingInfo{.key = "seed",
                                .type = "integer",
                                .description = "[0, 2^63 - 1], default 1: seeds the draws; sample id `k` depends only on "
                                               "(seed, sampling, dimension, N, k)"});
  visit(by_section, SettingInfo{.key = "diaphragm_fit",
                                .type = "path or array of paths",
                                .description = "relative to the study file: `summary.json` of `clutchopt fit` / `[[fit]]`; "
                                               "its curve's coefficients are drawn from the fit's covariance"});
  visit(by_section, SettingInfo{.key = "tolerances",
                                .type = "array of tables",
                                .description = "one per parameter ([tolerances](montecarlo.md#tolerances))"});
}

}  // namespace clutchopt
