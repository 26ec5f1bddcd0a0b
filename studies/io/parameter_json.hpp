// The resolved parameters as JSON (value, unit, symbol, where set), for summary.json and
// `clutchopt params`.
#pragma once

#include "studies/io/json.hpp"

#include "studies/io/parameter_file.hpp"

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

}  // namespace clutchopt
