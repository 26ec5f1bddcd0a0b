// `clutchopt quasi-static --at VARIABLE=VALUE`: every quasi-static quantity as JSON.
#include <cstdio>
#include <iostream>

#include "studies/json.hpp"

#include "model/quasi_static.hpp"
#include "studies/cli_options.hpp"
#include "studies/commands.hpp"
#include "studies/input_error.hpp"
#include "studies/parameter_json.hpp"
#include "studies/decimal_number.hpp"
#include "studies/text.hpp"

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
    std::string variable = Trim(at->substr(0, equals));
    const auto number = ParseDecimalNumber(at->substr(equals + 1));
    if (!number) throw InputError("--at " + variable + ": '" + at->substr(equals + 1) + "' is not a finite number");
    double value = *number;
    if (variable == "piston_travel_mm") variable = "piston_travel_m", value *= 1e-3;
    OperatingVariable kind;
    try {
      kind = ParseOperatingVariable(variable);
    } catch (const std::invalid_argument& error) {
      throw InputError(std::string("--at: ") + error.what());
    }
    QuasiStaticPoint<double> q;
    try {
      q = EvaluateQuasiStaticAt(resolved.params, kind, value);
    } catch (const std::exception& error) {
      throw InputError("--at " + *at + ": " + error.what());
    }
    Json outputs = Json::object();
    VisitOutputs(q, [&](const char* name, double& x) { outputs[name] = x; });
    const auto travel = EvaluateOverTravel(resolved.params);
    Json over_travel = {
        {"travel_end_m", resolved.params.diaphragm.valid_travel_max},
        {"minimum_fail_safe_margin_N", travel.minimum_fail_safe_margin},
        {"motor_angle_at_minimum_margin_rad", travel.motor_angle_at_minimum_margin},
        {"fail_safe", travel.minimum_fail_safe_margin > 0.0 && IsBackDrivable(resolved.params.screw)},
        {"screw_back_drivable", IsBackDrivable(resolved.params.screw)},
        {"maximum_engaging_current_A", travel.maximum_engaging_current},
        {"motor_angle_at_maximum_current_rad", travel.motor_angle_at_maximum_current},
        {"within_current_limit", travel.maximum_engaging_current <= resolved.params.limits.current_limit},
        {"minimum_spring_force_N", travel.minimum_spring_force},
        {"maximum_engaging_torque_Nm", travel.maximum_engaging_torque}};
    Json result = {{"operating_point", {{variable, value}}}, {"outputs", outputs}, {"over_travel", over_travel}};
    if (q.piston_travel > resolved.params.diaphragm.valid_travel_max || q.piston_travel < 0.0) {
      const std::string warning = "piston travel " + FormatNumber(q.piston_travel * 1e3) +
                                  " mm is outside the diaphragm's valid range [0, " +
                                  FormatNumber(resolved.params.diaphragm.valid_travel_max * 1e3) + "] mm";
      result["warnings"].push_back(warning);
      std::fprintf(stderr, "clutchopt: warning: %s\n", warning.c_str());
    }
    if (*with_parameters) result["parameters"] = ParametersToJson(resolved);
    std::cout << result.dump(2) << '\n';
  });
}

}  // namespace clutchopt
