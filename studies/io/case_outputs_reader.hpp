// Reading the outputs of a many-case section ([[doe]], [[montecarlo]], [[sensitivity]]; the
// evaluator: analysis/case_outputs.hpp) from its study-file keys `outputs`, `at`,
// `target_normal_force_N` and `scenarios`, checking them at the study's parameters, and
// describing them in summary.json. docs/doe.md documents every key and output.
#pragma once

#include "analysis/case_outputs.hpp"
#include "model/actuator_params.hpp"
#include "studies/io/json_fwd.hpp"

namespace clutchopt {

struct TomlContext;  // studies/io/toml_fields.hpp

/// Reads `at`, `target_normal_force_N`, `scenarios` and `outputs` (1 to 64) of a section
/// into `spec`; every scenario must be used by an output. Throws InputError.
void ReadCaseOutputs(const TomlContext& section, CaseOutputSpec& spec);

/// Cheap checks at `params`: the operating point and the over-travel target exist for the
/// study's diaphragm (InputError naming `at` or `target_normal_force_N`).
void CheckCaseOutputsAt(const TomlContext& section, const CaseOutputSpec& spec, const ActuatorParams<double>& params);

/// JSON of the outputs, operating point, over-travel target and scenarios (fields
/// "outputs", "operating_point", "over_travel_target_normal_force_N", "scenarios").
void AddCaseOutputsJson(const CaseOutputSpec& spec, Json& j);

}  // namespace clutchopt
