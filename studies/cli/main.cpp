// clutchopt: the command-line interface. Subcommands live in command_*.cpp.
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>

#include "studies/cli/commands.hpp"
#include "studies/cli/decimal_options.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/invalid_result_error.hpp"
#include "studies/io/decimal_number.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/output_directory.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/text.hpp"
#include "studies/io/version.hpp"
#include "studies/study_runner.hpp"

namespace {

// CLUTCHOPT_PLOT_TIMEOUT_S: seconds one gnuplot call may take (studies/io/output_directory.hpp);
// unset: the default. Throws InputError for anything but a decimal number in range.
void ReadPlotTimeout() {
  const char* text = std::getenv(clutchopt::kPlotTimeoutVariable);
  if (!text) return;
  constexpr double kMin_s = 0.01, kMax_s = 86400.0;
  const auto seconds = clutchopt::ParseDecimalNumber(text);
  if (!seconds || *seconds < kMin_s || *seconds > kMax_s)
    throw clutchopt::InputError(std::string("environment variable ") + clutchopt::kPlotTimeoutVariable + ": '" +
                                clutchopt::EscapedForMessage(text) + "' is not a number of seconds in range; allowed: a plain decimal number (no spaces) from " +
                                clutchopt::FormatNumber(kMin_s) + " to " + clutchopt::FormatNumber(kMax_s) +
                                " s (unset: " + clutchopt::FormatNumber(clutchopt::kDefaultPlotTimeout_s) + " s)");
  clutchopt::SetPlotTimeout(*seconds);
}

}  // namespace

int main(int argc, char** argv) {
  // A closed progress or output stream (`clutchopt run ... 2>&1 | head -1`) must not stop
  // the work: SIGPIPE killed the run mid-study (exit 141), leaving its staging folder and
  // case database behind. Ignored, a write to the closed pipe fails with EPIPE instead and
  // the run goes on; its results and exit code are those of a run with a reader.
  std::signal(SIGPIPE, SIG_IGN);
  // SIGTERM, SIGINT, SIGHUP: a clean stop at the next case or file (studies/io/stop_request.hpp).
  clutchopt::InstallStopHandlers();
  CLI::App app{"clutchopt: design optimisation of force-aided lever clutch actuators (Liu et al. 2017)"};
  app.set_version_flag("--version", clutchopt::kVersion);
  app.footer(std::string("Environment: ") + clutchopt::kPlotTimeoutVariable +
             "=SECONDS bounds each gnuplot call (default 600 s; docs/reliability.md).");
  app.require_subcommand(1);
  clutchopt::RegisterParamsCommand(app);
  clutchopt::RegisterQuasiStaticCommand(app);
  clutchopt::RegisterSurfaceCommand(app);
  clutchopt::RegisterRunCommand(app);
  clutchopt::RegisterUpshiftCommand(app);
  clutchopt::RegisterSimulateCommand(app);
  clutchopt::RegisterOptimizeCommand(app);
  clutchopt::RegisterFitCommand(app);
  clutchopt::RegisterPageCommand(app);
  clutchopt::RegisterSectionKeysCommand(app);
  clutchopt::RequireDecimalNumbers(app);  // after every option exists: no hex or octal anywhere
  // --jobs' range on the command line, in the one-line style of the other numeric options
  // (the study runner checks it again for callers of the library); put in front of the decimal
  // check (a transform goes first), so that `--jobs 99999999999999999999` is named with this
  // range, not int's.
  if (CLI::Option* jobs = app.get_subcommand("run")->get_option_no_throw("--jobs"))
    jobs->transform(clutchopt::IntegerRange(0, clutchopt::kMaxJobs, " (0: all cores)"));
  // Exit codes: 0 success (and --help, --version), 2 bad input (the command line, a file,
  // a value), 3 an infeasible optimum (clutchopt optimize) or a result outside the model's
  // validity (InvalidResultError: a trajectory past the diaphragm's valid travel), 1 any other failure.
  // Every file the command reads, directly or named in another file, is recorded so that no
  // output folder holding one is replaced (studies/io/input_files.hpp).
  const clutchopt::InputFileLog input_files;
  try {
    ReadPlotTimeout();
    app.parse(argc, argv);
  } catch (const CLI::Success& done) {  // --help, --version: printed, then checked like any output
    if (const int code = app.exit(done); code != 0) return code;
  } catch (const clutchopt::StopRequested& stop) {  // the exit code of a process ended by the signal, as shells report it
    std::fprintf(stderr, "clutchopt: %s\n", clutchopt::MessageText(stop.what()).c_str());
    return 128 + stop.signal();
  } catch (const CLI::RuntimeError& error) {  // a command's own exit code, e.g. 3
    return error.get_exit_code();
  } catch (const CLI::ParseError& error) {  // CLI11's own codes are 104-109: a bad command line is bad input
    std::fprintf(stderr, "clutchopt: error: %s (see clutchopt --help)\n", clutchopt::MessageText(error.what()).c_str());
    return 2;
  } catch (const clutchopt::InputError& error) {  // made safe to print when constructed
    std::fprintf(stderr, "clutchopt: error: %s\n", error.what());
    return 2;
  } catch (const clutchopt::InvalidResultError& error) {  // finished outside the model's validity: nothing written
    std::fprintf(stderr, "clutchopt: error: %s\n", error.what());
    return 3;
  } catch (const std::filesystem::filesystem_error& error) {
    std::string paths = error.path1().empty() ? "" : " '" + error.path1().string() + "'";
    if (!error.path2().empty()) paths += " -> '" + error.path2().string() + "'";
    std::fprintf(stderr, "clutchopt: error: file system:%s: %s; earlier results are left as they were\n",
                 clutchopt::MessageText(paths).c_str(),
                 error.code().message().c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "clutchopt: error: out of memory; earlier results are left as they were\n");
    return 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "clutchopt: error: %s\n", clutchopt::MessageText(error.what()).c_str());
    return 1;
  }
  // What a command printed is its result (params, quasi-static): a full disk or a closed
  // file must not pass for success. std::cout shares stdout's buffer (synchronised).
  std::cout.flush();
  if (!std::cout || std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::fprintf(stderr, "clutchopt: error: writing the standard output failed (%s); the output is incomplete\n",
                 errno != 0 ? std::strerror(errno) : "stream error");
    return 1;
  }
  return 0;
}
