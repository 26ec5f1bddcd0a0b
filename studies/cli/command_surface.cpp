// `clutchopt surface`: a two-variable trade-off surface of a quasi-static output.
#include <cstdio>

#include "studies/cli/cli_options.hpp"
#include "studies/cli/commands.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/surface_output.hpp"
#include "studies/kinds/surface_section.hpp"
#include "studies/io/decimal_number.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void RegisterSurfaceCommand(CLI::App& app) {
  auto* command = app.add_subcommand("surface", "2-variable trade-off surface of a quasi-static output (Fig. 13)");
  struct Options {
    ParameterOptions parameters;
    std::string x, y, output = "aiding_force_N", at = "motor_angle_rad=36", out, title;
  };
  auto o = std::make_shared<Options>();
  o->parameters.AddTo(*command);
  command->add_option("--x", o->x, "x axis: NAME=FROM:TO:POINTS[:log] (operating variable, parameter, "
                      "lever.l1_over_l2 or lever.l0_over_l2)")->required();
  command->add_option("--y", o->y, "y axis: NAME=FROM:TO:POINTS[:log]")->required();
  command->add_option("--output", o->output, "quasi-static output to map (see `clutchopt quasi-static`)")->capture_default_str();
  command->add_option("--at", o->at, "operating point when no axis is one")->capture_default_str();
  command->add_option("--title", o->title, "plot title")->check(kUtf8Text);
  command->add_option("--out", o->out, "output folder")->required()->check(kNonEmptyPath);
  command->callback([o] {
    const ResolvedParameters resolved = o->parameters.Resolve();
    SurfaceSpec spec;
    spec.name = std::filesystem::path(o->out).filename().string();
    spec.title = o->title;
    spec.output = o->output;
    spec.x = ParseAxisArgument("--x", o->x, &spec.x_written);
    spec.y = ParseAxisArgument("--y", o->y, &spec.y_written);
    const auto equals = o->at.find('=');
    const auto value = equals == std::string::npos ? std::nullopt : ParseDecimalNumber(o->at.substr(equals + 1));
    if (!value)
      throw InputError("--at " + o->at + ": expected VARIABLE=VALUE with VALUE " + kDecimalNumberForm + ", e.g. motor_angle_rad=36");
    SetSurfaceAt(spec, Trim(o->at.substr(0, equals)), *value);
    try {
      CheckSurfaceSpec(spec);
    } catch (const std::invalid_argument& error) {
      throw InputError(std::string("surface: ") + error.what());
    }
    // A point the design cannot reach, a cell's invalid parameters or piston travel outside the
    // valid travel is bad input, named by its option, before any folder exists.
    if (const auto unreachable = FindSurfaceInputProblem(resolved.params, spec)) {
      const std::string option = unreachable->axis == "x" ? "--x " + o->x : unreachable->axis == "y" ? "--y " + o->y : "--at " + o->at;
      throw InputError(option + ": " + unreachable->message);
    }
    OutputDirectory out(o->out, "clutchopt surface", o->parameters.Inputs());  // refused before the work
    SurfaceResult surface;
    try {
      surface = ComputeSurface(resolved.params, spec, [&](std::size_t rows_done) {
        if (StopSignal() != 0)
          ThrowIfStopRequested("in the surface after " + std::to_string(rows_done) + " of " + std::to_string(spec.x.points) +
                               " rows");
      });
    } catch (const std::invalid_argument& error) {
      throw InputError(std::string("surface: ") + error.what());
    }
    WriteSurface(surface, resolved, out);
    out.Commit();
    std::fprintf(stderr, "clutchopt: wrote %s/{surface.csv,summary.json,surface.gp,surface.png,surface.svg}\n",
                 out.target().c_str());
  });
}

}  // namespace clutchopt
