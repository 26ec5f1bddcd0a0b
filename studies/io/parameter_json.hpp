// The resolved parameters as JSON (value, unit, symbol, where set), for summary.json and
// `clutchopt params`.
#pragma once

#include "studies/io/json.hpp"

#include <string>
#include <vector>

#include "studies/io/parameter_file.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

inline Json ParametersToJson(const ResolvedParameters& resolved) {
  Json fields = Json::object();
  auto params = resolved.params;
  VisitFields(params, [&](const char* group, double& x, const FieldInfo& info) {
    const std::string name = std::string(group) + "." + info.name;
    const auto origin = resolved.origin.find(name);
    fields[name] = {{"value", x},
                    {"unit", info.unit},
                    {"symbol", info.symbol},
                    {"set_by", origin == resolved.origin.end() ? "default" : origin->second}};
  });
  return {{"parameter_set", resolved.parameter_set},
          {"diaphragm", resolved.diaphragm},
          {"piston_arm_model", PistonArmModelName(resolved.params.piston_arm_model)},
          {"fields", fields}};
}

/// Adds the parameters a section's cases run at to its case signature (what the engine
/// compares before it resumes a case database): "parameters", every packed value
/// (PackValues) as FormatNumber text, then "piston_arm_model".
inline void AddParametersToSignature(Json& signature, const ActuatorParams<double>& params) {
  std::vector<std::string> values;
  for (double v : PackValues(params)) values.push_back(FormatNumber(v));
  signature["parameters"] = values;
  signature["piston_arm_model"] = PistonArmModelName(params.piston_arm_model);
}

}  // namespace clutchopt
