// Issue 25, items 6 and 7, through the `clutchopt` executable: the plot program is bounded
// and reported for what went wrong (a plot program that never returns hung clutchopt; every
// failure said "is gnuplot installed?"), and a section whose every case failed finishes with
// its tables and a note instead of each plot (gnuplot refuses empty data: the run exited 1,
// wrote nothing, and --resume failed the same way).
//
// Stand-in `gnuplot` programs are put first on PATH (as in tests/support/held_cli_run.hpp).
#include <catch2/catch.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/small_studies.hpp"

namespace studies_plot_failures_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

const std::string kSurface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --out maps";

// Writes root/bin/gnuplot with `body` and returns the PATH setting that puts it first.
std::string StandInGnuplot(const CliScratch& s, const std::string& body) {
  WriteTextFile(s.root / "bin/gnuplot", "#!/bin/sh\n" + body);
  fs::permissions(s.root / "bin/gnuplot", fs::perms::owner_all);
  return "PATH='" + (s.root / "bin").string() + "':\"$PATH\"";
}

// 16 cases of the doe_sizing kind none of which can be done: a spring attachment arm l0 of
// 95 to 99 mm is beyond the spring pivot distance l2 = 70 mm (the example).
const std::string kEveryCaseFailsDoe = clutchopt::testing::SixteenCaseDoeStudyWithFactor(
    "{ parameter = \"lever.spring_attachment_arm_mm\", from = 95.0, to = 99.0 }");

// The note that stands for the plot of `script` (a .gp file name) in a section of 16 failed cases.
std::string Note(const std::string& section, const std::string& script) {
  return "No plot: no case of section '" + section + "' is done (all 16 failed; their errors are in the study's "
         "cases.sqlite). The script " + script + " is kept: `gnuplot " + script + "` in this folder draws it once its "
         "data has points.\n";
}

// Files of `folder` with their content (no sub-folders), sorted by name.
std::map<std::string, std::string> Files(const fs::path& folder) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file()) files[entry.path().filename().string()] = SlurpFile(entry.path());
  return files;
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
  CHECK(run.err == "clutchopt: error: gnuplot did not finish 'results/sizing/quasi_static/scatter_matrix.gp' within 0.3 s "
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

TEST_CASE("a plot program that ends well without writing the images is a failure, not a plot", "[reliability][plots]") {
  CliScratch s("plots");
  const CliRun run = s.Cli(kSurface, StandInGnuplot(s, "exit 0\n"));
  CHECK(run.exit_code == 1);
  CHECK(run.err == "clutchopt: error: gnuplot ended without writing 'maps/surface.png' from 'maps/surface.gp'; " +
                       std::string("nothing was replaced and the partial results were removed; run the command again\n"));
  CHECK_FALSE(fs::exists(s.work / "maps"));
  // Only the SVG missing: named as well.
  const CliRun half = s.Cli(kSurface, StandInGnuplot(s, "touch \"${1%.gp}.png\"\nexit 0\n"));
  CHECK(half.exit_code == 1);
  CHECK_THAT(half.err, Catch::Contains("gnuplot ended without writing 'maps/surface.svg' from 'maps/surface.gp'"));
  CHECK_FALSE(fs::exists(s.work / "maps"));
}

TEST_CASE("with --jobs 2 a section's plots are drawn at once and a failure is reported in the order they started", "[reliability][plots]") {
  CliScratch s("plots");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  const std::string marks = s.root.string();
  // scatter_matrix.gp (started first) waits until main_effects.gp has started: drawn one after
  // the other, it gives up after 30 s and fails (exit 7), and so does the run.
  const std::string waits_for_the_other =
      "touch '" + marks + "/started-'\"$1\"\n"
      "if [ \"$1\" = scatter_matrix.gp ]; then\n"
      "  i=0\n"
      "  while [ ! -e '" + marks + "/started-main_effects.gp' ]; do i=$((i+1)); [ $i -gt 300 ] && exit 7; sleep 0.1; done\n"
      "fi\n";
  const std::string draws = "touch \"${1%.gp}.png\" \"${1%.gp}.svg\"\nexit 0\n";
  const CliRun together = s.Cli("run study.toml --jobs 2 --no-progress", StandInGnuplot(s, waits_for_the_other + draws));
  CHECK(together.exit_code == 0);
  CHECK(fs::is_regular_file(s.root / "started-scatter_matrix.gp"));
  CHECK(fs::is_regular_file(s.root / "started-main_effects.gp"));
  for (const auto& name : Entries(s.work / "results/sizing/quasi_static")) CHECK_FALSE(name.ends_with(".gnuplot.log"));
  // Both fail, main_effects.gp first (scatter_matrix.gp ends only after it): the one started
  // first is reported, as when they ran one after the other.
  fs::remove(s.root / "started-main_effects.gp");
  const std::string both_fail =
      "touch '" + marks + "/started-'\"$1\"\n"
      "if [ \"$1\" = main_effects.gp ]; then echo 'main effects failed'; touch '" + marks + "/ended-main_effects'; exit 5; fi\n"
      "i=0\n"
      "while [ ! -e '" + marks + "/ended-main_effects' ]; do i=$((i+1)); [ $i -gt 300 ] && exit 7; sleep 0.1; done\n"
      "sleep 0.2\necho 'scatter failed'\nexit 6\n";
  const CliRun failed = s.Cli("run study.toml --jobs 2 --no-progress", StandInGnuplot(s, both_fail));
  CHECK(failed.exit_code == 1);
  CHECK_THAT(failed.err, Catch::EndsWith("clutchopt: error: gnuplot failed on 'results/sizing/quasi_static/scatter_matrix.gp' "
                                         "(exit code 6): scatter failed; nothing was replaced and the partial results were "
                                         "removed; the cases done are kept in 'results/.sizing.cases': continue with the same "
                                         "command and --resume\n"));
  CHECK(fs::is_regular_file(s.root / "ended-main_effects"));
  CHECK(Entries(s.work / "results") == std::vector<std::string>{".sizing.cases", "sizing"});  // the earlier result kept
}

TEST_CASE("a plot timeout that is not a number of seconds in range is refused before any work", "[reliability][plots]") {
  CliScratch s("plots");
  const auto before = s.Snapshot();
  for (const std::string value : {"0x10", "-1", "0", "1e9", "ten", ""}) {
    INFO("CLUTCHOPT_PLOT_TIMEOUT_S=" << value);
    const CliRun run = s.Cli(kSurface, "CLUTCHOPT_PLOT_TIMEOUT_S='" + value + "'");
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: environment variable CLUTCHOPT_PLOT_TIMEOUT_S: '" + value +
                         "' is not a number of seconds in range; allowed: a plain decimal number (no spaces) from 0.01 to 86400 s (unset: 600 s)\n");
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
  // A NUL and an ESC in its output: escaped, and the message goes on after them.
  const CliRun nul = s.Cli(kSurface, StandInGnuplot(s, "printf 'bad\\000byte \\033[31mred' >&2\nexit 4\n"));
  CHECK(nul.exit_code == 1);
  CHECK(nul.err == "clutchopt: error: gnuplot failed on 'maps/surface.gp' (exit code 4): bad\\x00byte \\x1B[31mred; nothing "
                   "was replaced and the partial results were removed; run the command again\n");
  CHECK(s.Snapshot() == before);
}

TEST_CASE("issue 25: a study whose every case fails finishes with its tables and a note for each plot, exit 3", "[reliability][plots]") {
  CliScratch s("plots");
  WriteTextFile(s.work / "study.toml", kEveryCaseFailsDoe);
  const std::string expected_err =
      "clutchopt: quasi_static: no case is done, so no plot was drawn (a note quasi_static/*.no-plot.txt for each)\n"
      "clutchopt: 16 of 16 cases failed (status 'failed' in cases.sqlite); exit code 3\n";
  const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress");
  CHECK(run.exit_code == 3);  // was 1, "is gnuplot installed?", nothing written
  CHECK(run.err == expected_err);
  CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});  // no work folder, staging or lock left
  const fs::path section = s.work / "results/sizing/quasi_static";
  const auto files = Files(section);
  std::vector<std::string> names;
  for (const auto& [name, content] : files) names.push_back(name);
  CHECK(names == std::vector<std::string>{"cases.csv", "main_effects.csv", "main_effects.gp", "main_effects.no-plot.txt",
                                          "scatter_matrix.gp", "scatter_matrix.no-plot.txt", "summary.json"});
  CHECK(files.at("scatter_matrix.no-plot.txt") == Note("quasi_static", "scatter_matrix.gp"));
  CHECK(files.at("main_effects.no-plot.txt") == Note("quasi_static", "main_effects.gp"));
  // The tables: every case, each failed with its error.
  const std::string cases = files.at("cases.csv");
  CHECK(std::count(cases.begin(), cases.end(), '\n') == 17);
  CHECK(cases.find(",done,") == std::string::npos);
  const auto summary = nlohmann::json::parse(SlurpFile(s.work / "results/sizing/summary.json"));
  CHECK(summary["cases"] == 16);
  CHECK(summary["failed_cases"] == 16);
  CHECK(summary["sections"][0]["counts"]["done"] == 0);
  CHECK(summary["sections"][0]["plots_not_drawn"] ==
        nlohmann::json({{"reason", "no case is done"},
                        {"notes", {"quasi_static/scatter_matrix.no-plot.txt", "quasi_static/main_effects.no-plot.txt"}}}));

  // --resume of the finished run rewrites the same products from its database (it failed the
  // same way as the run); then a plain run is not blocked.
  const CliRun resumed = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(resumed.exit_code == 3);
  CHECK(resumed.err == expected_err);
  auto again = Files(section);
  CHECK(again.erase("summary.json") == 1);  // holds the wall time
  auto first = files;
  first.erase("summary.json");
  CHECK(again == first);
  CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
  CHECK(s.Cli("run study.toml --jobs 1 --no-progress").exit_code == 3);
}

TEST_CASE("montecarlo and sensitivity sections with no case done write their tables and notes", "[reliability][plots]") {
  // Every case fails: a step of 20 ms never reaches 90 % of its target, so t90 is not finite.
  const std::string scenario = "scenarios = [ { name = \"step\", target_normal_force_N = 3000.0, duration_s = 0.02 } ]\n";
  struct Kind {
    std::string section, notes;
  };
  for (const auto& [study, expected] : std::vector<std::pair<std::string, Kind>>{
           {"name = \"mc\"\n[[montecarlo]]\nname = \"s\"\nsamples = 8\nseed = 1\n"
            "tolerances = [ { parameter = \"spring.preload\", sd_percent = 1.0 } ]\n"
            "outputs = [\"min_fail_safe_margin_N\", \"step.t90_s\"]\n" + scenario +
                "limits = [ { name = \"opens\", output = \"min_fail_safe_margin_N\", min = 0.0 } ]\n",
            {"s", "cdf.no-plot.txt,convergence.no-plot.txt,histograms.no-plot.txt"}},
           {"name = \"local\"\n[[sensitivity]]\nname = \"s\"\nmethod = \"local\"\n"
            "factors = [ { parameter = \"spring.preload\" }, { parameter = \"spring.stiffness\" } ]\n"
            "outputs = [\"step.t90_s\", \"step.peak_current_A\"]\n" + scenario,
            {"s", "tornado.no-plot.txt"}},
           {"name = \"sobol\"\n[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\nsamples = 8\nbootstrap = 10\nseed = 1\n"
            "factors = [ { parameter = \"spring.preload\", plus_minus_percent = 5.0 },\n"
            "            { parameter = \"spring.stiffness\", plus_minus_percent = 5.0 } ]\n"
            "outputs = [\"step.t90_s\", \"step.peak_current_A\"]\n" + scenario,
            {"s", "indices.no-plot.txt"}}}) {
    INFO(study);
    CliScratch s("plots");
    WriteTextFile(s.work / "study.toml", study);
    const CliRun run = s.Cli("run study.toml --jobs 2 --no-progress --out out");
    CHECK(run.exit_code == 3);
    CHECK_THAT(run.err, Catch::Contains("clutchopt: s: no case is done, so no plot was drawn"));
    std::string notes, images;
    for (const auto& [name, content] : Files(s.work / "out/s")) {
      if (name.ends_with(".no-plot.txt")) notes += (notes.empty() ? "" : ",") + name;
      if (name.ends_with(".png") || name.ends_with(".svg")) images += name + " ";
    }
    CHECK(notes == expected.notes);
    CHECK(images.empty());
    CHECK(fs::is_regular_file(s.work / "out/s/cases.csv"));
  }
}

// gnuplot replaces `command` by its output anywhere on a script's line, inside double quotes
// too: a title with backquotes ran the command (exit 0), and a title with a line break made
// every run of its study fail after the cases, --resume included (issue 25 review, D2 and D4).
TEST_CASE("titles with backquotes and line breaks are drawn as text and run nothing", "[reliability][plots]") {
  CliScratch s("plots");
  const fs::path ran = s.root / "ran";
  // In sh's single quotes a backquote and a line break are text (the scratch path has no space).
  const std::string title = "a`touch " + ran.string() + "`b\nsecond line";
  const CliRun surface =
      s.Cli("surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --title '" + title + "' --out maps");
  CHECK(surface.exit_code == 0);
  CHECK_FALSE(fs::exists(ran));
  CHECK(fs::is_regular_file(s.work / "maps/surface.png"));
  CHECK_THAT(SlurpFile(s.work / "maps/surface.gp"),
             Catch::Contains("a\\140touch " + ran.string() + "\\140b\\nsecond line"));

  const CliRun fit =
      s.Cli("fit '" CLUTCHOPT_SOURCE_DIR "/data/clamp_force.csv' --y normal_force_kN --model exp-tanh --title '" +
            title + "' --out fitted");
  CHECK(fit.exit_code == 0);
  CHECK_FALSE(fs::exists(ran));

  std::string study = clutchopt::testing::kSixteenCaseDoeStudy;
  study.replace(study.find("method ="), 0, "title = \"first line\\nsecond `touch " + ran.string() + "`\"\n");
  WriteTextFile(s.work / "study.toml", study);
  const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress");
  CHECK(run.exit_code == 0);
  CHECK_FALSE(fs::exists(ran));
  CHECK(fs::is_regular_file(s.work / "results/sizing/quasi_static/scatter_matrix.png"));
  CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});  // no work folder left
}

// Sobol indices need rows whose d + 2 cases are all done: with a spring attachment arm l0 of
// 60 to 99 mm most cases fail (l0 beyond the pivot distance, 70 mm) and fewer than two of the 8
// rows are complete. The summary said "EstimateSobolIndices: fewer than two complete rows" and
// a plot of empty panels was drawn (issue 25 review, D7).
TEST_CASE("a sobol section without indices says why in the user's terms and draws no empty plot",
          "[reliability][plots]") {
  CliScratch s("plots");
  WriteTextFile(s.work / "study.toml",
                "name = \"d7\"\n[[sensitivity]]\nname = \"s\"\nmethod = \"sobol\"\nsamples = 8\nbootstrap = 10\n"
                "factors = [ { parameter = \"lever.spring_attachment_arm_mm\", from = 60.0, to = 99.0 },\n"
                "            { parameter = \"spring.preload\", from = 2000.0, to = 5000.0 } ]\n"
                "at = { normal_force_N = 3000.0 }\noutputs = [\"aiding_force_N\"]\n");
  const CliRun run = s.Cli("run study.toml --out out --jobs 1 --no-progress");
  CHECK(run.exit_code == 3);  // cases failed
  const fs::path section = s.work / "out/s";
  const auto summary = nlohmann::json::parse(SlurpFile(section / "summary.json"));
  const std::string error = summary["sobol"]["aiding_force_N"].value("error", "");
  INFO(error);
  CHECK_THAT(error,
             Catch::Matches("only [01] of 8 rows have all their 4 cases done with a finite value; the indices need at "
                            "least two such rows"));
  CHECK(SlurpFile(section / "indices.no-plot.txt") ==
        "No plot: no output has Sobol indices (" + error +
            "). The script indices.gp is kept: `gnuplot indices.gp` in this "
            "folder draws it once indices.csv has rows.\n");
  CHECK(fs::is_regular_file(section / "indices.gp"));
  CHECK_FALSE(fs::exists(section / "indices.png"));
  CHECK(SlurpFile(s.work / "out/index.html").find("EstimateSobolIndices") == std::string::npos);
}

}  // namespace studies_plot_failures_test
