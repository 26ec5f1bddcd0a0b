// The subcommands of the `clutchopt` CLI. Each Register* adds one subcommand to the app;
// its callback does the work and throws InputError for bad input.
#pragma once

#include <CLI/CLI.hpp>

namespace clutchopt {

void RegisterParamsCommand(CLI::App& app);
void RegisterQuasiStaticCommand(CLI::App& app);
void RegisterSurfaceCommand(CLI::App& app);
void RegisterRunCommand(CLI::App& app);
void RegisterUpshiftCommand(CLI::App& app);
void RegisterSimulateCommand(CLI::App& app);
void RegisterOptimizeCommand(CLI::App& app);
void RegisterFitCommand(CLI::App& app);
void RegisterPageCommand(CLI::App& app);
void RegisterSectionKeysCommand(CLI::App& app);

}  // namespace clutchopt
