// `clutchopt params`: the resolved parameters with units, as a table or JSON.
#include <cstdio>
#include <iostream>

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void RegisterParamsCommand(CLI::App& app) {
  auto* command = app.add_subcommand("params", "print the resolved actuator parameters with units");
  auto options = std::make_shared<ParameterOptions>();
  auto json = std::make_shared<bool>(false);
  options->AddTo(*command);
  command->add_flag("--json", *json, "print JSON instead of a table");
  command->callback([options, json] {
    const ResolvedParameters resolved = options->Resolve();
    if (*json) {
      std::cout << ParametersToJson(resolved).dump(2) << '\n';
      return;
    }
    std::printf("# parameter_set = %s, diaphragm = %s, piston_arm_model = %s\n", resolved.parameter_set.c_str(),
                resolved.diaphragm.c_str(), PistonArmModelName(resolved.params.piston_arm_model));
    std::printf("%-36s %16s  %-10s %-9s %-22s %s\n", "name", "value", "unit", "symbol", "allowed", "set by");
    auto params = resolved.params;
    VisitFields(params, [&](const char* group, double& x, const FieldInfo& info) {
      const std::string name = std::string(group) + "." + info.name;
      const auto origin = resolved.origin.find(name);
      std::string range = RangeText(info);
      range = range.substr(0, range.rfind(' '));
      std::printf("%-36s %16s  %-10s %-9s %-22s %s\n", name.c_str(), FormatNumber(x).c_str(), info.unit, info.symbol,
                  range.c_str(), origin == resolved.origin.end() ? "default" : origin->second.c_str());
    });
  });
}

}  // namespace clutchopt
