// Issue 25, item 5, through the `clutchopt` executable: a closed progress stream does not
// stop a run, and SIGTERM, SIGHUP and SIGINT stop it cleanly (cases committed, staging
// folder and lock removed, a message saying how to continue). `clutchopt run studies/doe_sizing.toml 2>&1 | head -1` died of SIGPIPE (141)
// once head had exited, leaving `.NAME.cases` and `.NAME.partial-PID`, and the next plain
// run was refused. Here stdout and stderr are a pipe whose reader is gone before clutchopt
// starts, so every write it makes meets a closed pipe (no timing involved).
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/small_studies.hpp"
#include "tests/support/held_cli_run.hpp"
#include "tests/support/engine_test_support.hpp"
#include "studies/io/stop_request.hpp"

namespace studies_signals_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliScratch, HeldRun, SlurpFile, WaitForText, WriteTextFile

namespace {

// `clutchopt ARGUMENTS` in work/ with stdout and stderr on a pipe nobody reads; its exit
// code, -1 when a signal ended it.
int RunIntoClosedPipe(const CliScratch& s, const std::string& arguments) {
  int pipe_ends[2];
  REQUIRE(::pipe(pipe_ends) == 0);
  ::close(pipe_ends[0]);  // the reader is gone (head -1 after its line)
  const std::string command = "cd '" + s.work.string() + "' && exec '" CLUTCHOPT_EXECUTABLE "' " + arguments;
  const pid_t child = ::fork();
  if (child == 0) {
    ::signal(SIGPIPE, SIG_DFL);  // as from a shell, whatever the test runner set
    ::dup2(pipe_ends[1], 1);
    ::dup2(pipe_ends[1], 2);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(pipe_ends[1]);
  REQUIRE(child > 0);
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  if (WIFSIGNALED(status)) UNSCOPED_INFO("ended by signal " << WTERMSIG(status));
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* const kDoeStudy = clutchopt::testing::kSixteenCaseDoeStudy;  // tests/support/small_studies.hpp

}  // namespace

TEST_CASE("issue 25: a run whose progress stream is closed finishes and leaves nothing behind", "[reliability][signals]") {
  CliScratch s("signals");
  WriteTextFile(s.work / "study.toml", kDoeStudy);
  CHECK(RunIntoClosedPipe(s, "run study.toml --jobs 1") == 0);
  const auto summary = nlohmann::json::parse(SlurpFile(s.work / "results/sizing/summary.json"));
  CHECK(summary["cases"] == 16);
  CHECK(summary["failed_cases"] == 0);
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(s.work / "results"))
    if (entry.path().filename() != "sizing") left.push_back(entry.path().filename().string());
  CHECK(left.empty());  // no .sizing.cases, .sizing.partial-PID or .sizing.lock
  // The next plain run is not refused.
  CHECK(s.Cli("run study.toml --jobs 1").exit_code == 0);
  // Single-run commands too.
  CHECK(RunIntoClosedPipe(s, "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --out maps") == 0);
  CHECK(fs::is_regular_file(s.work / "maps/surface.csv"));
}

TEST_CASE("SIGTERM and SIGHUP stop a study cleanly and --resume continues it", "[reliability][signals]") {
  for (const int signal : {SIGTERM, SIGHUP}) {
    const std::string name = signal == SIGTERM ? "SIGTERM" : "SIGHUP";
    INFO(name);
    CliScratch s("signals");
    WriteTextFile(s.work / "study.toml", kDoeStudy);
    HeldRun first(s, "run study.toml --jobs 1");  // its cases committed, plotting
    // The stop ends the plot: clutchopt kills the held stand-in gnuplot's process group.
    REQUIRE(::kill(first.pid(), signal) == 0);
    CHECK(first.Finish() == 128 + signal);
    const std::string err = SlurpFile(s.root / "held.err");
    CHECK_THAT(err, Catch::EndsWith("clutchopt: stopped by " + name + " while plotting into 'results/sizing'; nothing was replaced and "
                                    "the partial results were removed; the cases done are kept in 'results/.sizing.cases': "
                                    "continue with the same command and --resume\n"));
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(s.work / "results")) left.push_back(entry.path().filename().string());
    CHECK(left == std::vector<std::string>{".sizing.cases"});  // no staging folder, no lock file, no result
    const clutchopt::testing::CliRun resumed = s.Cli("run study.toml --resume --jobs 1");
    CHECK(resumed.exit_code == 0);
    const auto summary = nlohmann::json::parse(SlurpFile(s.work / "results/sizing/summary.json"));
    CHECK(summary["cases"] == 16);
    CHECK(summary["sections"][0]["evaluated_cases"] == 0);  // all 16 were committed before the stop
  }
}

TEST_CASE("Ctrl-C while plotting is a stop, not a gnuplot failure", "[reliability][signals]") {
  // Ctrl-C reaches gnuplot in the same process group while system() ignores it in clutchopt:
  // a stand-in gnuplot that ends by SIGINT is what clutchopt then sees.
  CliScratch s("signals");
  WriteTextFile(s.root / "bin/gnuplot", "#!/bin/sh\nkill -INT $$\n");
  fs::permissions(s.root / "bin/gnuplot", fs::perms::owner_all);
  const auto before = s.Snapshot();
  const clutchopt::testing::CliRun run = s.Cli("surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 --out maps",
                                               "PATH='" + (s.root / "bin").string() + "':\"$PATH\"");
  CHECK(run.exit_code == 128 + SIGINT);
  CHECK(run.err == "clutchopt: stopped by SIGINT while plotting into 'maps'; nothing was replaced and the partial results were "
                   "removed; run the command again\n");
  CHECK(s.Snapshot() == before);
}

namespace {

// A [[simulation]] of `variants` 2 s RK4 variants (each about 20 000 steps): long enough that
// a stop comes while it runs, whatever the load.
std::string ManyVariantStudy(int variants) {
  std::string list;
  for (int k = 0; k < variants; ++k) list += std::string(k ? ", " : "") + "{ label = \"v" + std::to_string(k) + "\" }";
  return "name = \"sims\"\n[[simulation]]\nname = \"long\"\nduration_s = 2.0\nintegrator = \"rk4\"\nstep_s = 1e-4\n"
         "steps = [ { time_s = 1.0, value = 36.0 } ]\nvariants = [ " + list + " ]\n";
}

}  // namespace

TEST_CASE("SIGTERM between the variants of a long simulation stops it cleanly", "[reliability][signals]") {
  CliScratch s("signals");
  // Earlier results in the same folder, from the same study with two variants.
  WriteTextFile(s.work / "study.toml", ManyVariantStudy(2));
  REQUIRE(s.Cli("run study.toml").exit_code == 0);
  const auto before = s.Snapshot();
  WriteTextFile(s.work / "study.toml", ManyVariantStudy(2000));
  const auto with_long_study = s.Snapshot();
  const pid_t run = s.Start("run study.toml --max-work 1e12", "long");
  // The section has started (its line is printed before the first variant), then a short while.
  REQUIRE(WaitForText(s.root / "long.err", "[1/1] simulation long ...", run));
  ::usleep(300000);
  REQUIRE(::kill(run, SIGTERM) == 0);
  CHECK(CliScratch::Wait(run) == 128 + SIGTERM);
  const std::string err = SlurpFile(s.root / "long.err");
  // The section's line is ended, then the one message: where it stopped, and how to go on.
  CHECK_THAT(err, Catch::Contains("[1/1] simulation long ...\nclutchopt: stopped by SIGTERM in simulation 'long' before "
                                  "variant 'v"));
  CHECK_THAT(err, Catch::EndsWith(" of 2000 done); nothing was replaced and the partial results were removed; run the "
                                  "command again\n"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 3);  // the estimate, the section, the stop
  CHECK(err.find("nothing was replaced") == err.rfind("nothing was replaced"));  // said once
  // The earlier results are untouched; no staging folder, lock or case database is left.
  auto after = s.Snapshot();
  CHECK(after == with_long_study);
  after.erase("study.toml");
  auto earlier = before;
  earlier.erase("study.toml");
  CHECK(after == earlier);
}

namespace {

// A shipped study file's text, its first section only, with each `from` replaced by its `to`.
std::string ShippedFirstSection(const std::string& file, const std::string& kind,
                                const std::vector<std::pair<std::string, std::string>>& replacements) {
  std::string text = SlurpFile(fs::path(CLUTCHOPT_SOURCE_DIR) / "studies" / file);
  const std::string head = "[[" + kind + "]]\n";
  const std::size_t second = text.find(head, text.find(head) + head.size());
  if (second != std::string::npos) text.erase(second);
  for (const auto& [from, to] : replacements) {
    const std::size_t at = text.find(from);
    REQUIRE(at != std::string::npos);
    text.replace(at, from.size(), to);
  }
  return text;
}

// Runs `small` to the end into results/NAME, then starts `large` (the same name) and stops it
// with SIGTERM once its section has started: exit 143, one message saying how to continue,
// the earlier results untouched and nothing left but the case database for --resume.
void StopDuringSection(const std::string& small, const std::string& large, const std::string& name,
                       const std::string& started) {
  CliScratch s("signals");
  WriteTextFile(s.work / "study.toml", small);
  REQUIRE(s.Cli("run study.toml --jobs 1 --no-html").exit_code == 0);
  WriteTextFile(s.work / "study.toml", large);
  const auto before = s.Snapshot();
  const pid_t run = s.Start("run study.toml --jobs 1 --no-html", "long");
  REQUIRE(WaitForText(s.root / "long.err", started, run));
  ::usleep(300000);
  REQUIRE(::kill(run, SIGTERM) == 0);
  CHECK(CliScratch::Wait(run) == 128 + SIGTERM);
  const std::string err = SlurpFile(s.root / "long.err");
  INFO(err);
  const std::size_t stop = err.find("clutchopt: stopped by SIGTERM in ");
  REQUIRE(stop != std::string::npos);
  CHECK(err.find("stopped by", stop + 22) == std::string::npos);  // said once
  CHECK(err.find("error") == std::string::npos);
  CHECK_THAT(err, Catch::EndsWith("continue with the same command and --resume\n"));
  CHECK(std::count(err.begin() + static_cast<std::ptrdiff_t>(stop), err.end(), '\n') == 1);  // one line
  // The earlier results are untouched; beside them only the case database is left.
  auto after = s.Snapshot();
  std::vector<std::string> added;
  for (auto entry = after.begin(); entry != after.end();)
    if (entry->first.starts_with("results/." + name + ".cases")) {
      if (entry->first == "results/." + name + ".cases") added.push_back(entry->first);
      entry = after.erase(entry);
    } else {
      ++entry;
    }
  CHECK(after == before);
  CHECK(added.size() <= 1);
}

}  // namespace

TEST_CASE("SIGTERM during a pareto section stops it cleanly", "[reliability][signals]") {
  // The first section of studies/pareto_torque_margin.toml: 17 epsilon-constraint solves, 81
  // NSGA-II generations of 48 and the polishing solves (7793 cases); the earlier run a small one.
  const std::string large = ShippedFirstSection("pareto_torque_margin.toml", "pareto", {});
  const std::string small =
      ShippedFirstSection("pareto_torque_margin.toml", "pareto", {{"points = 15", "points = 2"}, {"population = 48", "population = 8"},
                                                                   {"generations = 80", "generations = 1"}});
  StopDuringSection(small, large, "pareto_torque_margin", "[1/1] pareto upward: 7793 cases on 1 thread(s)");
}

TEST_CASE("SIGTERM during an optimum_surface section stops it cleanly", "[reliability][signals]") {
  // studies/surface_of_optima.toml: 19 x 19 cells, each a Problem 1 solve; the earlier run 2 x 2.
  const std::string large = ShippedFirstSection("surface_of_optima.toml", "optimum_surface", {});
  const std::string small = ShippedFirstSection("surface_of_optima.toml", "optimum_surface",
                                                {{"points = 19", "points = 2"}, {"points = 19", "points = 2"}});
  StopDuringSection(small, large, "surface_of_optima", "[1/1] optimum_surface torque_over_packaging: 361 cases on 1 thread(s)");
}

TEST_CASE("SIGTERM during a multi-start optimize stops it within the starts - progress counts them", "[reliability][signals]") {
  // The first problem of studies/optimize_sizing.toml with 1000 starts per solver (Ipopt,
  // then SLSQP): it ran to the end of all of them before it saw a stop, and said nothing of
  // its starts meanwhile.
  CliScratch s("signals");
  WriteTextFile(s.work / "study.toml", ShippedFirstSection("optimize_sizing.toml", "optimize", {}));
  const auto before = s.Snapshot();
  // `optimize --starts 1000`: stopped once its first progress line is out (5 s into Ipopt's starts).
  pid_t run = s.Start("optimize study.toml --starts 1000 --max-work 1e12", "long");
  REQUIRE(WaitForText(s.root / "long.err", "/1000 starts, ", run));
  REQUIRE(::kill(run, SIGTERM) == 0);
  CHECK(CliScratch::Wait(run) == 128 + SIGTERM);
  std::string err = SlurpFile(s.root / "long.err");
  INFO(err);
  CHECK_THAT(err, Catch::Contains("[1/1] optimize sizing_upward ... ipopt\n  sizing_upward ipopt: "));
  CHECK_THAT(err, Catch::Contains("\nclutchopt: stopped by SIGTERM in section 'sizing_upward' during solver ipopt ("));
  CHECK_THAT(err, Catch::EndsWith(" of 1000 starts done, 0 of 2 solvers done); nothing was replaced and the partial results "
                                  "were removed; run the command again\n"));
  CHECK(s.Snapshot() == before);  // no results, staging folder or lock
  // `run` with starts = 1000 in the file, stopped during the first solver's first starts.
  WriteTextFile(s.work / "study.toml", ShippedFirstSection("optimize_sizing.toml", "optimize", {{"starts = 1", "starts = 1000"}}));
  const auto with_starts = s.Snapshot();
  // Its own output file: waiting in long.err found the first run's line before this run's
  // shell had truncated it, and the stop then came before the section (under load).
  run = s.Start("run study.toml --max-work 1e12", "long_run");
  REQUIRE(WaitForText(s.root / "long_run.err", "[1/1] optimize sizing_upward ... ipopt", run));
  ::usleep(300000);
  REQUIRE(::kill(run, SIGTERM) == 0);
  CHECK(CliScratch::Wait(run) == 128 + SIGTERM);
  err = SlurpFile(s.root / "long_run.err");
  INFO(err);
  CHECK_THAT(err, Catch::Contains("clutchopt: stopped by SIGTERM in section 'sizing_upward' during solver ipopt ("));
  CHECK_THAT(err, Catch::EndsWith("run the command again\n"));
  CHECK(s.Snapshot() == with_starts);
}

TEST_CASE("a second SIGTERM during a computation without check points removes the staging folder and the lock", "[reliability][signals]") {
  // One RK4 variant of 4000 s (4e7 steps): the first SIGTERM waits for it to end; the second,
  // later than the 1 s in which a repeat is the same request, ends the run at once. It used to
  // take the default action and leave .sims.lock and .sims.partial-PID.
  CliScratch s("signals");
  WriteTextFile(s.work / "study.toml", "name = \"sims\"\n[[simulation]]\nname = \"long\"\nduration_s = 4000.0\nsample_interval_s = 1.0\n"
                                       "integrator = \"rk4\"\nstep_s = 1e-4\nsteps = [ { time_s = 1.0, value = 36.0 } ]\n"
                                       "variants = [ { label = \"v0\" } ]\n");
  const auto before = s.Snapshot();
  const pid_t run = s.Start("run study.toml --max-work 1e12", "long");
  REQUIRE(WaitForText(s.root / "long.err", "[1/1] simulation long ...", run));
  REQUIRE(::kill(run, SIGTERM) == 0);
  ::usleep(static_cast<useconds_t>((clutchopt::kRepeatedStopSignalWindow_s + 0.5) * 1e6));
  CHECK(fs::exists(s.work / "results/.sims.lock"));  // still running, in its variant
  REQUIRE(::kill(run, SIGTERM) == 0);
  CHECK(CliScratch::Wait(run) == 128 + SIGTERM);
  CHECK(SlurpFile(s.root / "long.err") ==
        "clutchopt: estimated work: simulation long: 4e+07 model evaluations (1 variant(s) x 4e+07 each)\n"
        "[1/1] simulation long ...\n"
        "clutchopt: stopped at once by a second SIGTERM while writing 'results/sims'; nothing was replaced and the partial "
        "results were removed; run the command again\n");
  CHECK(s.Snapshot() == before);
}

namespace {

// Every case of a finished or interrupted run: its case database, as text (without times).
std::vector<std::string> CasesOf(const fs::path& database) { return engine_test::DumpCases(database); }

}  // namespace

TEST_CASE("a stop signal sent twice at any moment of a doe --resume stops it cleanly", "[reliability][signals]") {
  // timeout(1) signals its command and then its process group: the second copy took the
  // default action whenever the handler had run in between (exit 143 without the message,
  // .NAME.lock and .NAME.partial-PID left; 3 of 4 times at one moment of a --resume). Here
  // at several moments of a --resume (startup, loading, cases, products, plots, the swap,
  // after it; the whole resumed run takes about 0.7 s on the test build) both copies
  // come at once; each time the run ends with 143 and its one message, or finishes (0);
  // nothing but the case database is left, and a further --resume has the cases of an
  // uninterrupted run.
  std::string large = kDoeStudy;
  large.replace(large.find("samples = 16"), 12, "samples = 2048");  // 0.7 s on the test build
  CliScratch reference("signals");
  WriteTextFile(reference.work / "study.toml", large);
  REQUIRE(reference.Cli("run study.toml --jobs 1 --no-html").exit_code == 0);
  const std::vector<std::string> all_cases = CasesOf(reference.work / "results/sizing/cases.sqlite");
  REQUIRE(all_cases.size() == 2048);
  for (const double delay_s : {0.03, 0.08, 0.15, 0.25, 0.35, 0.5, 0.7}) {
    CAPTURE(delay_s);
    CliScratch s("signals");
    WriteTextFile(s.work / "study.toml", large);
    // An interrupted run (stopped during its cases, or finished).
    pid_t run = s.Start("run study.toml --jobs 1 --no-html", "first");
    REQUIRE(WaitForText(s.root / "first.err", "[1/1] doe quasi_static: 2048 cases", run));
    REQUIRE(::kill(run, SIGTERM) == 0);
    const int first = CliScratch::Wait(run);
    REQUIRE((first == 128 + SIGTERM || first == 0));
    run = s.Start("run study.toml --jobs 1 --no-html --resume", "resumed");
    ::usleep(static_cast<useconds_t>(delay_s * 1e6));
    REQUIRE(::kill(run, SIGTERM) == 0);
    // The second copy 2 ms later, as timeout(1) sends it: late enough that the handler has run
    // (the release build of b6a393f then died at 4 of 4 moments), within the 1 s window.
    ::usleep(2000);
    ::kill(run, SIGTERM);  // it may have ended meanwhile
    const int code = CliScratch::Wait(run);
    const std::string err = SlurpFile(s.root / "resumed.err");
    INFO(err);
    std::vector<std::string> left;
    for (const auto& entry : fs::directory_iterator(s.work / "results"))
      if (entry.path().filename() != "sizing" && entry.path().filename() != ".sizing.cases") left.push_back(entry.path().filename().string());
    CHECK(left.empty());  // no .sizing.lock, no .sizing.partial-PID
    if (code == -1) {
      CHECK(err.empty());  // ended by the signal before main() had started: nothing written
    } else if (code == 128 + SIGTERM) {
      const std::size_t stop = err.find("clutchopt: stopped by SIGTERM ");
      REQUIRE(stop != std::string::npos);
      CHECK(err.find("stopped", stop + 20) == std::string::npos);  // one message
      CHECK_THAT(err, Catch::EndsWith("continue with the same command and --resume\n"));
    } else {
      CHECK(code == 0);
    }
    if (code != 0) REQUIRE(s.Cli("run study.toml --jobs 1 --no-html --resume").exit_code == 0);
    CHECK(CasesOf(s.work / "results/sizing/cases.sqlite") == all_cases);
    CHECK_FALSE(fs::exists(s.work / "results/.sizing.cases"));
  }
}

}  // namespace studies_signals_test
