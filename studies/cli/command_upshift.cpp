// `clutchopt upshift`: the 1st -> 2nd clutch-to-clutch upshift of Figs. 21-22 with two
// force-aided actuators, written like an [[upshift]] study section: upshift.csv,
// summary.json, fig21.gp/.png/.svg, fig22.gp/.png/.svg.
#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/text.hpp"
#include "studies/kinds/upshift_section.hpp"

namespace clutchopt {

void RegisterUpshiftCommand(CLI::App& app) {
  auto* command = app.add_subcommand("upshift", "1st->2nd clutch-to-clutch upshift with two force-aided actuators (Figs. 21-22)");
  struct Options {
    ParameterOptions parameters;
    std::vector<std::string> shift_set;
    std::string friction_law = "smooth", actuator_model = "dynamic", out = "results/upshift";
    double step = 2e-5;
  };
  auto o = std::make_shared<Options>();
  o->parameters.AddTo(*command);
  command->add_option("--shift-set", o->shift_set,
                      "override a driveline/shift field GROUP.FIELD=VALUE (groups driveline, clutch, engine, shift, "
                      "motion, controller, friction, end_stops; upshift.shift_engine_speed [rad/s]), e.g. engine.throttle=0.3")
      ->take_all();
  command->add_option("--friction-law", o->friction_law, "clutch law: smooth (27) or exact (lock-up)")->capture_default_str();
  command->add_option("--actuator-model", o->actuator_model, "dynamic or quasi-static")->capture_default_str();
  command->add_option("--step", o->step, "RK4 step [s]")->capture_default_str();
  command->add_option("--out", o->out, "output folder")->capture_default_str()->check(kNonEmptyPath);
  command->callback([o] {
    const ResolvedParameters resolved = o->parameters.Resolve();
    UpshiftSpec spec;
    spec.name = std::filesystem::path(o->out).filename().string();
    if (o->friction_law == "exact") spec.settings.friction_law = ClutchFrictionLaw::exact;
    else if (o->friction_law != "smooth") throw InputError("--friction-law " + o->friction_law + ": expected smooth or exact");
    if (o->actuator_model == "quasi-static") spec.settings.actuator_model = ActuatorModel::quasi_static;
    else if (o->actuator_model != "dynamic")
      throw InputError("--actuator-model " + o->actuator_model + ": expected dynamic or quasi-static");
    CheckUpshiftSetting("time_step_s", o->step, "--step");
    spec.settings.time_step = o->step;
    for (const auto& assignment : o->shift_set) ApplyUpshiftAssignment(spec, assignment);
    CheckUpshiftSpec(spec, "");
    const auto clamp_origin = spec.origin.find("shift.clamp_force");
    CheckUpshiftReach(spec, resolved.params, clamp_origin == spec.origin.end() ? "clutchopt upshift: " : "--shift-set ");
    RunUpshiftIntoFolder(spec, resolved, o->out, "clutchopt upshift", o->parameters.Inputs());
  });
}

}  // namespace clutchopt
