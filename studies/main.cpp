// clutchopt: the command-line interface. Subcommands live in command_*.cpp.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>

#include "studies/commands.hpp"
#include "studies/input_error.hpp"
#include "studies/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"clutchopt: design optimisation of force-aided lever clutch actuators (Liu et al. 2017)"};
  app.set_version_flag("--version", clutchopt::kVersion);
  app.require_subcommand(1);
  clutchopt::RegisterParamsCommand(app);
  clutchopt::RegisterQuasiStaticCommand(app);
  clutchopt::RegisterSurfaceCommand(app);
  clutchopt::RegisterRunCommand(app);
  clutchopt::RegisterUpshiftCommand(app);
  clutchopt::RegisterSimulateCommand(app);
  clutchopt::RegisterOptimizeCommand(app);
  clutchopt::RegisterFitCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const clutchopt::InputError& error) {
    std::fprintf(stderr, "clutchopt: error: %s\n", error.what());
    return 2;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "clutchopt: error: %s\n", error.what());
    return 1;
  }
  return 0;
}
