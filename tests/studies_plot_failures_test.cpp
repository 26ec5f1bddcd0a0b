// Issue 25, item 7, through the `clutchopt` executable: the plot program is bounded and
// reported for what went wrong (a plot program that never returns hung clutchopt; every
// failure said "is gnuplot installed?").
//
// Stand-in `gnuplot` programs are put first on PATH (as in tests/held_cli_run.hpp).
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/cli_scratch.hpp"
#include "tests/small_studies.hpp"

namespace studies_plot_failures_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using clutchopt::testing::CliRun;
using clutchopt::testing::CliScratch;
using clutchopt::testing::SlurpFile;
using clutchopt::testing::WriteTextFile;

namespace {

const std::string kSurface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --out maps";

// Writes root/bin/gnuplot with `body` and returns the PATH setting that puts it first.
std::string StandInGnuplot(const CliScratch& s, const std::string& body) {
  WriteTextFile(s.root / "bin/gnuplot", "#!/bin/sh\n" + body);
  fs::permissions(s.root / "bin/gnuplot", fs::perms::owner_all);
  return "PATH='" + (s.root / "bin").string() + "':\"$PATH\"";
}

// The entries of `folder`, sorted.
std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("issue 25: a plot program that never returns is ended after the plot timeout and reported as such", "[reliability][plots]") {
  CliScratch s("plots");
  // It records its process id (the process group clutchopt made for it), then never returns.
  const std::string path = StandInGnuplot(s, "echo $$ > '" + (s.root / "gnuplot.pid").string() + "'\nexec sleep 1000\n");
  const auto before = s.Snapshot();
  const CliRun run = s.Cli(kSurface, path + " CLUTCHOPT_PLOT_TIMEOUT_S=0.5");
  CHECK(run.exit_code == 1);
  CHECK(run.err == "clutchopt: error: gnuplot did not finish 'maps/surface.gp' within 0.5 s and was stopped; nothing was "
                   "replaced and the partial results were removed; run the command again; a plot that needs longer: set "
                   "CLUTCHOPT_PLOT_TIMEOUT_S to more seconds\n");
  CHECK(s.Snapshot() == before);
  // The stand-in was killed and reaped: its process is gone.
  const pid_t stand_in = static_cast<pid_t>(std::stol(SlurpFile(s.root / "gnuplot.pid")));
  CHECK(::kill(stand_in, 0) == -1);
  CHECK(errno == ESRCH);
}

TEST_CASE("a study whose plot times out keeps its cases and continues with --resume", "[reliability][plots]") {
  CliScratch s("plots");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress", StandInGnuplot(s, "exec sleep 1000\n") +
                                                                       " CLUTCHOPT_PLOT_TIMEOUT_S=0.3");
  CHECK(run.exit_code == 1);
  CHECK(run.err == "[1/1] doe quasi_static: 16 cases on 1 thread(s)\n"
                   "clutchopt: error: gnuplot did not finish 'results/sizing/quasi_static/scatter_matrix.gp' within 0.3 s "
                   "and was stopped; nothing was replaced and the partial results were removed; the cases done are kept in "
                   "'results/.sizing.cases': continue with the same command and --resume; a plot that needs longer: set "
                   "CLUTCHOPT_PLOT_TIMEOUT_S to more seconds\n");
  CHECK(Entries(s.work / "results") == std::vector<std::string>{".sizing.cases"});  // no staging folder, no lock
  const CliRun resumed = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(resumed.exit_code == 0);
  const auto summary = nlohmann::json::parse(SlurpFile(s.work / "results/sizing/summary.json"));
  CHECK(summary["sections"][0]["evaluated_cases"] == 0);  // all 16 were kept
  CHECK(fs::is_regular_file(s.work / "results/sizing/quasi_static/scatter_matrix.png"));
}

TEST_CASE("a plot timeout that is not a number of seconds in range is refused before any work", "[reliability][plots]") {
  CliScratch s("plots");
  const auto before = s.Snapshot();
  for (const std::string value : {"0x10", "-1", "0", "1e9", "ten", ""}) {
    INFO("CLUTCHOPT_PLOT_TIMEOUT_S=" << value);
    const CliRun run = s.Cli(kSurface, "CLUTCHOPT_PLOT_TIMEOUT_S='" + value + "'");
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: environment variable CLUTCHOPT_PLOT_TIMEOUT_S: '" + value +
                         "' is not a number of seconds in range; allowed: 0.01 to 86400 s (unset: 600 s)\n");
    CHECK(s.Snapshot() == before);
  }
  // In range it is taken; a plot that ends in time is unaffected.
  CHECK(s.Cli(kSurface, "CLUTCHOPT_PLOT_TIMEOUT_S=120").exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "maps/surface.png"));
}

TEST_CASE("a missing or failing plot program is reported for what it is", "[reliability][plots]") {
  CliScratch s("plots");
  const auto before = s.Snapshot();
  // Not on PATH: the one case that asks whether gnuplot is installed.
  fs::create_directories(s.root / "empty_bin");
  const CliRun missing = s.Cli(kSurface, "PATH='" + (s.root / "empty_bin").string() + "'");
  CHECK(missing.exit_code == 1);
  CHECK(missing.err == "clutchopt: error: cannot plot 'maps/surface.gp': gnuplot was not found on PATH (is gnuplot "
                       "installed?); nothing was replaced and the partial results were removed; run the command again\n");
  CHECK(s.Snapshot() == before);
  // A gnuplot that fails: its exit code and its output, on the one line of the message.
  const CliRun failing = s.Cli(kSurface, StandInGnuplot(s, "echo 'line 3: x range is invalid' >&2\necho '  second  '\nexit 4\n"));
  CHECK(failing.exit_code == 1);
  CHECK(failing.err == "clutchopt: error: gnuplot failed on 'maps/surface.gp' (exit code 4): line 3: x range is invalid | "
                       "second; nothing was replaced and the partial results were removed; run the command again\n");
  CHECK(s.Snapshot() == before);
}

}  // namespace studies_plot_failures_test
