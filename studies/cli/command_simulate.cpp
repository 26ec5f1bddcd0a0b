// `clutchopt simulate SCENARIO`: a closed-loop simulation of a built-in scenario (step,
// engagement, disturbance; see studies/kinds/simulation_section.hpp), written like a study
// section: trajectory CSVs, summary.json, response.gp/.png/.svg.
#include <cstdio>
#include <iostream>

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/kinds/simulation_section.hpp"
#include "studies/io/text.hpp"
#include "studies/kinds/upshift_section.hpp"

namespace clutchopt {

void RegisterSimulateCommand(CLI::App& app) {
  auto* command = app.add_subcommand("simulate", "closed-loop actuator simulation of a built-in scenario (Figs. 14-20)");
  struct Options {
    ParameterOptions parameters;
    std::string scenario, out, integrator = "cvode";
    double step = 5e-5, relative_tolerance = 1e-8;
  };
  auto o = std::make_shared<Options>();
  command->add_option("scenario", o->scenario, "step (36 rad at 1 s), engagement (0->1000->3000->0 N), "
                      "disturbance (hold 1.6 mm, 15 N at 6 s), upshift (Figs. 21-22; options: clutchopt upshift)")->required();
  o->parameters.AddTo(*command);
  command->add_option("--integrator", o->integrator, "cvode (adaptive BDF) or rk4 (fixed step)")->capture_default_str();
  command->add_option("--step", o->step, "rk4 step [s]")->capture_default_str();
  command->add_option("--rtol", o->relative_tolerance, "cvode relative tolerance")->capture_default_str();
  command->add_option("--out", o->out, "output folder (default results/simulate-SCENARIO)")->check(kNonEmptyPath);
  command->callback([o] {
    const ResolvedParameters resolved = o->parameters.Resolve();
    if (o->scenario == "upshift")  // Figs. 21-22: studies/kinds/upshift_section.hpp (options: clutchopt upshift)
      return RunUpshiftIntoFolder(UpshiftSpec{}, resolved, o->out.empty() ? "results/simulate-upshift" : o->out,
                                  "clutchopt simulate upshift", o->parameters.Inputs());
    SimulationSpec spec = BuiltinScenario(o->scenario);
    if (o->integrator != "cvode" && o->integrator != "rk4")
      throw InputError("--integrator " + o->integrator + ": expected cvode or rk4");
    CheckSimulationSetting("step_s", o->step, "--step");
    CheckSimulationSetting("relative_tolerance", o->relative_tolerance, "--rtol");
    spec.integrator = o->integrator;
    spec.step_s = o->step;
    spec.adaptive.relative_tolerance = o->relative_tolerance;
    CheckSimulationBounds(spec, [&](const char*) { return "--step: scenario " + o->scenario + ": "; });
    OutputDirectory out(o->out.empty() ? "results/simulate-" + o->scenario : o->out, "clutchopt simulate " + o->scenario,
                        o->parameters.Inputs());
    const Json summary = RunSimulation(spec, resolved, out);
    out.Commit();
    for (const auto& variant : summary["variants"]) {
      std::fprintf(stderr, "clutchopt: %s: final Fn %.1f N at %.3f mm", MessageText(variant["label"].get<std::string>()).c_str(),
                   variant["final"]["normal_force_N"].get<double>(), variant["final"]["piston_travel_mm"].get<double>());
      for (const auto& m : variant["manoeuvres"])
        if (!m["t90_s"].is_null()) std::fprintf(stderr, "; t90 %.1f ms", 1e3 * m["t90_s"].get<double>());
      std::fprintf(stderr, "\n");
    }
    std::fprintf(stderr, "clutchopt: wrote %s/{trajectory_*.csv,summary.json,response.gp,response.png,response.svg}\n",
                 out.target().c_str());
  });
}

}  // namespace clutchopt
