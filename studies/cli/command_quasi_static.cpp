// `clutchopt quasi-static --at VARIABLE=VALUE`: every quasi-static quantity as JSON
// (studies/kinds/quasi_static_section.hpp computes it).
#include <iostream>

#include "studies/io/json.hpp"

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/kinds/quasi_static_section.hpp"
#include "studies/io/decimal_number.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void RegisterQuasiStaticCommand(CLI::App& app) {
  auto* command = app.add_subcommand("quasi-static", "every quasi-static quantity at one operating point, as JSON");
  auto options = std::make_shared<ParameterOptions>();
  auto at = std::make_shared<std::string>("motor_angle_rad=36");
  auto with_parameters = std::make_shared<bool>(false);
  options->AddTo(*command);
  command->add_option("--at", *at,
                      "operating point: motor_angle_rad=, lever_angle_rad=, piston_travel_m=, piston_travel_mm=, "
                      "normal_force_N= or piston_force_N=")
      ->capture_default_str();
  command->add_flag("--with-parameters", *with_parameters, "include the resolved parameters in the JSON");
  command->callback([options, at, with_parameters] {
    const ResolvedParameters resolved = options->Resolve();
    const auto equals = at->find('=');
    if (equals == std::string::npos) throw InputError("--at " + *at + ": expected VARIABLE=VALUE, e.g. motor_angle_rad=36");
    const std::string variable = Trim(at->substr(0, equals));
    const auto number = ParseDecimalNumber(at->substr(equals + 1));
    if (!number)
      throw InputError("--at " + variable + ": '" + at->substr(equals + 1) + "' is not a finite number; allowed: " + kDecimalNumberForm);
    Json result = QuasiStaticJson(resolved.params, variable, *number, "--at ");
    for (const auto& warning : result.value("warnings", Json::array()))
      Warning("%s", MessageText(warning.get<std::string>()).c_str());
    if (*with_parameters) result["parameters"] = ParametersToJson(resolved);
    std::cout << result.dump(2) << '\n';
  });
}

}  // namespace clutchopt
