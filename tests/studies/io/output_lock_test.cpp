// Issue 25, data loss 2, through the `clutchopt` executable: while a run writes an output
// folder, a second run on the same folder — plain, --resume or --restart, any command — is
// refused with exit 2 naming the live run's process, and changes nothing on disk; a run
// killed with kill -9 leaves no lock in the way of --resume.
//
// A live run is held at a known point without timing (tests/support/held_cli_run.hpp).
#include <catch2/catch.hpp>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/small_studies.hpp"
#include "tests/support/held_cli_run.hpp"

namespace studies_output_lock_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliRun, CliScratch, HeldRun, SlurpFile, WriteTextFile

namespace {

const char* const kDoeStudy = clutchopt::testing::kSixteenCaseDoeStudy;  // tests/support/small_studies.hpp

std::string LockedMessage(const std::string& folder, pid_t pid, const std::string& holder) {
  const fs::path lock = fs::path(folder).parent_path() / ("." + fs::path(folder).filename().string() + ".lock");
  return "clutchopt: error: output folder '" + folder + "': another clutchopt run (process " + std::to_string(pid) + ", " +
         holder + ") is writing it now and holds its lock '" + lock.string() + "'; nothing was changed; allowed: one run per output folder at a time: wait for that run to end or stop it, "
         "then run again (an interrupted run continues with --resume)\n";
}

// Entries of `folder` whose name starts with ".NAME." (staging, work folder, lock file).
std::vector<std::string> WorkingEntries(const fs::path& folder, const std::string& name) {
  std::vector<std::string> found;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename().string().starts_with("." + name + ".")) found.push_back(entry.path().filename().string());
  return found;
}

}  // namespace

TEST_CASE("issue 25: a second run on the folder of a live study is refused, --resume and --restart too", "[reliability][data-loss][lock]") {
  CliScratch s("lock");
  WriteTextFile(s.work / "study.toml", kDoeStudy);
  HeldRun first(s, "run study.toml --jobs 1");
  // Held in its products: its cases are in the work folder, its results in the staging folder.
  REQUIRE(fs::is_regular_file(s.work / "results/.sizing.cases/cases.sqlite"));
  REQUIRE(fs::is_directory(s.work / ("results/.sizing.partial-" + std::to_string(first.pid()))));
  CHECK(SlurpFile(s.work / "results/.sizing.lock") == std::to_string(first.pid()) + " clutchopt study sizing\n");
  const auto before = s.Snapshot();
  for (const std::string arguments : {"run study.toml", "run study.toml --resume", "run study.toml --restart",
                                      "run study.toml --out results/sizing --jobs 1"}) {
    INFO(arguments);
    const CliRun run = s.Cli(arguments);
    CHECK(run.exit_code == 2);
    CHECK(run.err == LockedMessage("results/sizing", first.pid(), "clutchopt study sizing"));
    CHECK(s.Snapshot() == before);
  }
  // The same folder spelled otherwise is the same lock.
  const CliRun spelled = s.Cli("run study.toml --out ./results//sizing/");
  CHECK(spelled.exit_code == 2);
  CHECK_THAT(spelled.err, Catch::Contains("another clutchopt run (process " + std::to_string(first.pid()) + ", clutchopt study sizing)"));
  CHECK(s.Snapshot() == before);
  // Another folder beside it is not locked.
  CHECK(s.Cli("run study.toml --out results/other --jobs 1").exit_code == 0);

  // The live run was not disturbed: it finishes with every case.
  CHECK(first.Finish() == 0);
  const auto summary = nlohmann::json::parse(SlurpFile(s.work / "results/sizing/summary.json"));
  CHECK(summary["cases"] == 16);
  CHECK(summary["failed_cases"] == 0);
  CHECK(fs::is_regular_file(s.work / "results/sizing/cases.sqlite"));
  CHECK(WorkingEntries(s.work / "results", "sizing").empty());  // no lock file, staging or work folder left
}

TEST_CASE("a run killed with kill -9 leaves no lock in the way of --resume", "[reliability][data-loss][lock]") {
  CliScratch s("lock");
  WriteTextFile(s.work / "study.toml", kDoeStudy);
  HeldRun first(s, "run study.toml --jobs 1");
  const pid_t killed = first.pid();
  first.Kill();
  // The lock file stays with the dead run's id; its stand-in gnuplot, a child that outlived
  // it, is still blocked: neither may hold the lock.
  CHECK(fs::exists(s.work / "results/.sizing.lock"));
  const CliRun resumed = s.Cli("run study.toml --resume --jobs 1", first.environment());
  CHECK(resumed.exit_code == 0);
  CHECK_THAT(resumed.err, !Catch::Contains(std::to_string(killed)));
  const auto summary = nlohmann::json::parse(SlurpFile(s.work / "results/sizing/summary.json"));
  CHECK(summary["cases"] == 16);
  CHECK(summary["sections"][0]["evaluated_cases"] == 0);  // every case was committed before the kill
  CHECK(WorkingEntries(s.work / "results", "sizing").empty());
}

TEST_CASE("a user's own file or FIFO named like the lock file is not taken over", "[reliability][data-loss][lock]") {
  // The review of 2026-12-24: a regular file `.NAME.lock` holding "important", or a FIFO there,
  // was truncated and then deleted by the run.
  for (const std::string what : {"file", "fifo"}) {
    INFO(what);
    CliScratch s("lock");
    WriteTextFile(s.work / "study.toml", kDoeStudy);
    fs::create_directories(s.work / "results");
    const fs::path lock = s.work / "results/.sizing.lock";
    if (what == "file")
      WriteTextFile(lock, "important\n");
    else
      REQUIRE(::mkfifo(lock.c_str(), 0644) == 0);
    const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress");
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: output folder 'results/sizing': its lock file 'results/.sizing.lock' " +
                         std::string(what == "file" ? "holds something clutchopt did not write (a lock file holds the line "
                                                      "\"PID COMMAND\")"
                                                    : "is not a regular file") +
                         "; nothing was changed; allowed: no file of that name, or one a clutchopt run left: move that "
                         "file away\n");
    if (what == "file") CHECK(SlurpFile(lock) == "important\n");
    else CHECK(fs::is_fifo(lock));
    CHECK_FALSE(fs::exists(s.work / "results/sizing"));
  }
}

TEST_CASE("every command that writes an output folder refuses a second run while one is live", "[reliability][data-loss][lock]") {
  struct Case {
    std::string arguments, folder, holder;
  };
  const std::string surface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3";
  for (const Case& c : std::vector<Case>{
           {surface + " --out maps", "maps", "clutchopt surface"},
           {"fit measurement.csv", "results/fit_measurement", "clutchopt fit"},
           {"simulate step --integrator rk4 --step 1e-4 --out response", "response", "clutchopt simulate step"},
           // --jobs 1: plots are drawn one at a time, so the run stays held at its first plot (at
           // --jobs 2 a second plot would go on beside it and change the folder under the snapshot).
           {"run study.toml --jobs 1", "results/sizing", "clutchopt study sizing"},
       }) {
    INFO(c.arguments);
    CliScratch s("lock");
    WriteTextFile(s.work / "study.toml", kDoeStudy);
    std::string csv = "travel_mm,force_N\n";
    for (int k = 0; k <= 20; ++k) csv += std::to_string(0.2 * k) + "," + std::to_string(400.0 * 0.2 * k - 20.0 * 0.04 * k * k) + "\n";
    WriteTextFile(s.work / "measurement.csv", csv);
    HeldRun first(s, c.arguments);
    s.CheckRefused(c.arguments, LockedMessage(c.folder, first.pid(), c.holder));
    CHECK(first.Finish() == 0);
    CHECK(fs::is_regular_file(s.work / c.folder / ".clutchopt-output"));
    CHECK(WorkingEntries((s.work / c.folder).parent_path(), fs::path(c.folder).filename().string()).empty());
  }
}

TEST_CASE("an output folder named like a run's working files is refused before any work", "[reliability][data-loss][lock][refus]") {
  // The review of 2026-12-25: `--out results/.live.partial-PID` replaced the staging folder of
  // the live run on results/live.
  CliScratch s("lock");
  const std::string surface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3";
  HeldRun live(s, surface + " --out results/live");
  const std::string staging = "results/.live.partial-" + std::to_string(live.pid());
  REQUIRE(fs::is_regular_file(s.work / staging / ".clutchopt-output"));
  const auto before = s.Snapshot();
  for (const std::string& out : {staging, "results/.live.old-" + std::to_string(live.pid()), std::string("results/.live.lock"),
                                std::string("results/.live.cases"), std::string(".x.partial-mine"), std::string(".x.old-1")}) {
    INFO(out);
    const CliRun run = s.Cli(surface + " --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: output folder '" + out + "': a name clutchopt uses for its working files "
                     "(.NAME.partial-PID, .NAME.old-PID, .NAME.cases, .NAME.lock); choose another\n");
    CHECK(s.Snapshot() == before);
  }
  CHECK(live.Finish() == 0);
  CHECK(fs::is_regular_file(s.work / "results/live/surface.csv"));
  // A hidden name that is not one of them is an output folder as any other.
  CHECK(s.Cli(surface + " --out .hidden").exit_code == 0);
  CHECK(fs::is_regular_file(s.work / ".hidden/surface.csv"));
}

TEST_CASE("an output folder inside a live run's output folder is refused before any work",
          "[reliability][data-loss][lock][refus]") {
  // The afternoon review of 2026-12-25 (D1): during `run long.toml --out scratch/long`, `fit ... --out
  // scratch/long/mine` created scratch/long (which the live run had not made yet, nor
  // marked) and exited 0; the live run then could not keep its results (exit 1).
  CliScratch s("lock");
  WriteTextFile(s.work / "study.toml", kDoeStudy);
  const std::string surface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3";
  HeldRun live(s, "run study.toml --jobs 1 --out o/k1");
  REQUIRE(fs::is_regular_file(s.work / "o/.k1.lock"));
  REQUIRE_FALSE(fs::exists(s.work / "o/k1"));
  const auto before = s.Snapshot();
  const std::string refused =
      "lies inside 'o/k1', the output folder of a live clutchopt run (process " + std::to_string(live.pid()) +
      ", clutchopt study sizing, holding 'o/.k1.lock'), which it "
      "replaces as a whole when it ends, deleting this one with it; nothing was changed; allowed: "
      "an output folder outside every folder clutchopt writes: wait for that run to end or choose "
      "another output folder\n";
  for (const auto& [out, shown] : std::vector<std::pair<std::string, std::string>>{
           {"o/k1/mine", "o/k1/mine"}, {"o/k1/a/b", "o/k1/a/b"}, {"./o//k1/mine/", "./o//k1/mine"}}) {
    INFO(out);
    const CliRun run = s.Cli(surface + " --out " + out);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: output folder '" + shown + "': " + refused);
    CHECK(s.Snapshot() == before);
  }
  // Nor inside its work folder: the live run kept it at its end, and every later run was
  // refused (the second review of 2026-12-25).
  REQUIRE(fs::is_directory(s.work / "o/.k1.cases"));
  const CliRun working = s.Cli(surface + " --out o/.k1.cases/mine");
  CHECK(working.exit_code == 2);
  CHECK(working.err ==
        "clutchopt: error: output folder 'o/.k1.cases/mine': lies inside 'o/.k1.cases', a working folder of "
        "clutchopt (.NAME.partial-PID, .NAME.old-PID or .NAME.cases beside an output folder NAME), which "
        "clutchopt removes when its run ends; nothing was changed; allowed: an output folder outside every "
        "folder clutchopt writes: choose another output folder\n");
  CHECK(s.Snapshot() == before);
  // A sibling is not inside: drawn while the run is live.
  CHECK(s.Cli(surface + " --out o/k2").exit_code == 0);
  CHECK(live.Finish() == 0);
  CHECK(fs::is_regular_file(s.work / "o/k1/summary.json"));
}

TEST_CASE("a folder made where a live run writes is kept and the run says how to go on",
          "[reliability][data-loss][lock]") {
  // Not a clutchopt command (those are refused above): a user's own file put where the live
  // run will write. The run keeps its cases and names them; the message said "was replaced"
  // for a folder that did not exist and gave no way on (afternoon review of 2026-12-25, D1).
  CliScratch s("lock");
  WriteTextFile(s.work / "study.toml", kDoeStudy);
  HeldRun live(s, "run study.toml --jobs 1 --out o/k1");
  WriteTextFile(s.work / "o/k1/notes.txt", "mine\n");
  CHECK(live.Finish() == 1);
  CHECK(SlurpFile(s.root / "held.err")
            .ends_with("clutchopt: error: output folder 'o/k1': was created by something clutchopt did not write while "
                       "the work ran (move "
                       "it away before you run again); nothing was replaced and the partial results were removed; the "
                       "cases done are kept "
                       "in 'o/.k1.cases': continue with the same command and --resume\n"));
  CHECK(SlurpFile(s.work / "o/k1/notes.txt") == "mine\n");
  fs::rename(s.work / "o/k1", s.work / "mine");
  CHECK(s.Cli("run study.toml --jobs 1 --out o/k1 --resume --no-progress").exit_code == 0);
  CHECK(fs::is_regular_file(s.work / "o/k1/summary.json"));
}

TEST_CASE("an output folder that holds a live run's lock is not replaced", "[reliability][data-loss][lock][refus]") {
  // The review of 2026-12-25: `clutchopt run k1.toml --out o/k1` live, then `clutchopt surface
  // --out o` replaced o and deleted o/.k1.cases and o/.k1.lock under the live run. A run into
  // o/k1 is refused now while o carries the marker (reliability_test.cpp); o is marked here
  // after the inner run started, as by a clutchopt before that rule (a marker without the list
  // of entries, which would refuse o/k1 as not written by the run that wrote o).
  CliScratch s("lock");
  WriteTextFile(s.work / "study.toml", kDoeStudy);
  const std::string surface = "surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3";
  HeldRun inner(s, "run study.toml --jobs 1 --out o/k1");
  REQUIRE(fs::is_regular_file(s.work / "o/.k1.lock"));
  REQUIRE(fs::is_regular_file(s.work / "o/.k1.cases/cases.sqlite"));
  WriteTextFile(s.work / "o/.clutchopt-output", "{\"tool\": \"clutchopt\", \"written_by\": \"clutchopt surface\"}\n");
  const CliRun run = s.CheckRefused(
      surface + " --out o",
      "clutchopt: error: output folder 'o': another clutchopt run (process " + std::to_string(inner.pid()) +
          ", clutchopt study sizing) is writing inside it and holds the lock 'o/.k1.lock'; replacing the "
          "folder would delete that run's files; nothing was changed; allowed: wait for that run to end or "
          "stop it, or choose another output folder\n");
  // The probe kept no lock: the live run finishes.
  CHECK(inner.Finish() == 0);
  CHECK(fs::is_regular_file(s.work / "o/k1/summary.json"));
  // Its result is another run's output folder: o is still not replaced (reliability_test.cpp).
  CHECK(s.Cli(surface + " --out o").exit_code == 2);
  CHECK(fs::is_regular_file(s.work / "o/k1/summary.json"));
  // Once that run has ended and its result moved out, a stale lock file (a killed run's, here
  // written by hand) is no obstacle: replacing o goes ahead.
  fs::rename(s.work / "o/k1", s.work / "k1");
  WriteTextFile(s.work / "o/sub/.old.lock", "4194305 clutchopt surface\n");
  CHECK(s.Cli(surface + " --out o").exit_code == 0);
  CHECK_FALSE(fs::exists(s.work / "o/sub"));
  CHECK(fs::is_regular_file(s.work / "k1/summary.json"));
}

}  // namespace studies_output_lock_test
