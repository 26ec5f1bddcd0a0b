// The study engine through the executable (clutchopt plus the tests' [[engine_test]] kind):
// a run killed with SIGKILL mid-study and continued with --resume records every case exactly
// once with the values of an uninterrupted run, also when killed while its database is being
// created; a leftover run without --resume and a changed
// study with --resume are refused with exit code 2; failed cases give exit code 3; --jobs 2
// equals --jobs 1 in the cases table.
#include <catch2/catch.hpp>

#include <signal.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <thread>

#include "tests/support/engine_test_support.hpp"

namespace studies_engine_cli_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using engine_test::Query;

namespace {

const std::string kExecutable = CLUTCHOPT_TEST_KIND_EXECUTABLE;

std::string Study(const std::string& description, const std::string& keys, int cases = 60) {
  return "name = \"engine_cli\"\ndescription = \"" + description + "\"\n\n[[engine_test]]\nname = \"slow\"\ncases = " +
         std::to_string(cases) + "\n" + keys;
}

std::vector<std::string> RunArgs(const std::string& study, const std::string& out, std::vector<std::string> extra) {
  std::vector<std::string> args = {kExecutable, "run", study, "--out", out, "--no-progress"};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

// A temporary folder (name prefix `temporary`) holding study.toml (`study_text`, when given),
// in which `clutchopt run STUDY --out OUT --no-progress EXTRA...` runs, its standard error in
// log.txt.
struct EngineCliFolder {
  explicit EngineCliFolder(const std::string& temporary, const std::string& study_text = "")
      : folder(engine_test::MakeTempFolder(temporary)), log(folder / "log.txt") {
    if (!study_text.empty()) engine_test::WriteText(folder / "study.toml", study_text);
  }
  // Runs to the end; returns the exit code.
  int Run(const std::string& study, const std::string& out, std::vector<std::string> extra) const {
    return engine_test::Run(RunArgs(study, out, std::move(extra)), folder, log);
  }
  // Starts the run and returns its process id.
  pid_t Spawn(const std::string& study, const std::string& out, std::vector<std::string> extra) const {
    return engine_test::Spawn(RunArgs(study, out, std::move(extra)), folder, log);
  }
  std::string Log() const { return engine_test::ReadText(log); }
  const fs::path folder, log;
};

// Rows of `cases` committed so far in a database being written (0 while it cannot be read).
long CommittedRows(const fs::path& database) {
  if (!fs::exists(database)) return 0;
  try {
    const auto rows = Query(database, "SELECT count(*) FROM cases");
    return rows.empty() ? 0 : std::stol(rows[0]);
  } catch (const std::exception&) {
    return 0;
  }
}

// The output folder `out` holds the cases and the section's cases.csv of the uninterrupted
// run in `reference`, row for row and byte for byte.
void CheckSameAsReference(const fs::path& folder) {
  CHECK(engine_test::DumpCases(folder / "out" / "cases.sqlite") == engine_test::DumpCases(folder / "reference" / "cases.sqlite"));
  CHECK(engine_test::ReadText(folder / "out" / "slow" / "cases.csv") ==
        engine_test::ReadText(folder / "reference" / "slow" / "cases.csv"));
}

}  // namespace

TEST_CASE("kill -9 mid-study then --resume records every case once with the uninterrupted values", "[engine_cli]") {
  const EngineCliFolder cli("engine_kill");
  const fs::path& folder = cli.folder;
  // The reference: uninterrupted, serial.
  engine_test::WriteText(folder / "reference.toml", Study("reference", "scale = 1.5\n"));
  REQUIRE(cli.Run("reference.toml", "reference", {"--jobs", "1"}) == 0);

  // 60 cases of 50 ms on one thread (3 s); the first batch is committed after about 1 s.
  engine_test::WriteText(folder / "study.toml", Study("first", "scale = 1.5\nsleep_s = 0.05\n"));
  const pid_t child = cli.Spawn("study.toml", "out", {"--jobs", "1"});
  const fs::path work_database = folder / ".out.cases" / "cases.sqlite";
  long seen = 0;
  for (int k = 0; k < 2000 && seen == 0; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    seen = CommittedRows(work_database);
  }
  REQUIRE(::kill(child, SIGKILL) == 0);
  const int status = engine_test::Wait(child);
  INFO(cli.Log());
  REQUIRE(WIFSIGNALED(status));  // killed, not finished
  CHECK(WTERMSIG(status) == SIGKILL);
  const long committed = CommittedRows(work_database);
  CHECK(committed >= seen);
  REQUIRE(committed > 0);
  REQUIRE(committed < 60);
  CHECK_FALSE(fs::exists(folder / "out"));
  const auto before = Query(work_database, "SELECT case_id, seconds, worker FROM cases ORDER BY case_id");

  // A plain run over the leftover is refused, and deletes nothing.
  CHECK(cli.Run("study.toml", "out", {}) == 2);
  CHECK(cli.Log().find("--resume or discard it with --restart") != std::string::npos);
  CHECK(CommittedRows(work_database) == committed);

  // A change that changes the cases is refused with --resume, naming the key.
  engine_test::WriteText(folder / "study.toml", Study("first", "scale = 2.5\nsleep_s = 0.05\n"));
  CHECK(cli.Run("study.toml", "out", {"--resume"}) == 2);
  const std::string refused = cli.Log();
  CHECK(refused.find("engine_test[1] ('slow'): --resume: its cases changed") != std::string::npos);
  CHECK(refused.find("'scale=1.5' -> 'scale=2.5'") != std::string::npos);
  CHECK(CommittedRows(work_database) == committed);

  // Description and sleep changed only: the resume goes ahead and runs only the rest.
  engine_test::WriteText(folder / "study.toml", Study("second", "scale = 1.5\n"));
  REQUIRE(cli.Run("study.toml", "out", {"--resume", "--jobs", "2"}) == 0);
  CHECK_FALSE(fs::exists(folder / ".out.cases"));
  const fs::path database = folder / "out" / "cases.sqlite";
  CHECK(Query(database, "SELECT count(*), count(DISTINCT case_id), min(case_id), max(case_id) FROM cases") ==
        std::vector<std::string>{"60|60|0|59"});
  CheckSameAsReference(folder);
  // The cases committed before the kill were kept, not recomputed (same seconds and worker).
  const auto after = Query(database, "SELECT case_id, seconds, worker FROM cases ORDER BY case_id");
  for (const auto& row : before) CHECK(std::find(after.begin(), after.end(), row) != after.end());
  // The study table holds the file that was resumed.
  CHECK(Query(database, "SELECT study_text FROM study") ==
        std::vector<std::string>{engine_test::ReadText(folder / "study.toml")});

  // --resume on a finished output folder rewrites the products from its database.
  REQUIRE(cli.Run("study.toml", "out", {"--resume"}) == 0);
  CheckSameAsReference(folder);
  fs::remove_all(folder);
}

// Issue 25, item 5: SIGTERM while the engine evaluates cases (not only while plotting) stops
// between cases, commits what is done and says how to continue; --resume then evaluates only
// the rest and gives the uninterrupted run.
TEST_CASE("SIGTERM between engine cases commits the cases done and --resume continues from them", "[engine_cli][signals]") {
  const EngineCliFolder cli("engine_sigterm");
  const fs::path& folder = cli.folder;
  engine_test::WriteText(folder / "reference.toml", Study("reference", "scale = 1.5\n", 200));
  REQUIRE(cli.Run("reference.toml", "reference", {"--jobs", "1"}) == 0);

  // 200 cases of 50 ms on one thread (10 s); the first batch is committed after about 1 s.
  engine_test::WriteText(folder / "study.toml", Study("first", "scale = 1.5\nsleep_s = 0.05\n", 200));
  const pid_t child = cli.Spawn("study.toml", "out", {"--jobs", "1"});
  const fs::path work_database = folder / ".out.cases" / "cases.sqlite";
  for (int k = 0; k < 4000 && CommittedRows(work_database) == 0; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  REQUIRE(::kill(child, SIGTERM) == 0);
  const int status = engine_test::Wait(child);
  const std::string err = cli.Log();
  INFO(err);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 128 + SIGTERM);
  const long committed = CommittedRows(work_database);
  REQUIRE(committed > 0);
  REQUIRE(committed < 200);  // stopped between cases, not at the end
  CHECK_THAT(err, Catch::EndsWith("clutchopt: stopped by SIGTERM in section 'slow': " + std::to_string(committed) +
                                  " case(s) evaluated by this run are kept in the case database; nothing was replaced: "
                                  "continue with the same command and --resume\n"));
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.path().filename().string().starts_with(".out.")) left.push_back(entry.path().filename().string());
  CHECK(left == std::vector<std::string>{".out.cases"});  // no staging folder, no lock file
  CHECK_FALSE(fs::exists(folder / "out"));

  REQUIRE(cli.Run("study.toml", "out", {"--resume", "--jobs", "2"}) == 0);
  CheckSameAsReference(folder);
  CHECK(engine_test::ReadText(folder / "out" / "summary.json").find("\"evaluated_cases\": " + std::to_string(200 - committed)) !=
        std::string::npos);
  fs::remove_all(folder);
}

TEST_CASE("kill -9 while the database is created then --resume gives the uninterrupted run", "[engine_cli]") {
  const EngineCliFolder cli("engine_kill_creation", Study("creation", "scale = 0.8\nsleep_s = 0.002\nfail_ids = [3]\n"));
  const fs::path& folder = cli.folder;
  REQUIRE(cli.Run("study.toml", "reference", {"--jobs", "1"}) == 3);
  const auto expected = engine_test::DumpCases(folder / "reference" / "cases.sqlite");
  REQUIRE(expected.size() == 60);
  // The work folder appears just before the database is created (while the first cases run,
  // 60 cases of 2 ms); killed 0 to 16 ms after it appears, the run is in or near that window.
  for (const int delay_us : {0, 500, 1000, 2000, 4000, 8000, 16000}) {
    INFO("killed " << delay_us << " us after the work folder appeared");
    const pid_t child = cli.Spawn("study.toml", "out", {"--jobs", "1"});
    const fs::path work = folder / ".out.cases";
    for (int k = 0; k < 200000 && !fs::exists(work); ++k) std::this_thread::sleep_for(std::chrono::microseconds(50));
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    REQUIRE(::kill(child, SIGKILL) == 0);
    const int status = engine_test::Wait(child);
    REQUIRE(WIFSIGNALED(status));
    INFO("left: database " << fs::exists(work / "cases.sqlite") << ", rollback journal "
                          << fs::exists(work / "cases.sqlite-journal") << ", log " << fs::exists(work / "cases.sqlite-wal")
                          << ", being created " << fs::exists(work / "cases.sqlite.new")
                          << ", rows " << CommittedRows(work / "cases.sqlite"));
    REQUIRE(fs::exists(work));
    // Never an empty cases.sqlite (--resume refuses one as damage): it appears with its first page.
    CHECK_FALSE((fs::exists(work / "cases.sqlite") && fs::file_size(work / "cases.sqlite") == 0));
    CHECK_FALSE(fs::exists(folder / "out"));
    const int resumed = cli.Run("study.toml", "out", {"--resume", "--jobs", "2"});
    INFO(cli.Log());
    REQUIRE(resumed == 3);
    CHECK_FALSE(fs::exists(work));
    CheckSameAsReference(folder);
    fs::remove_all(folder / "out");
  }
  fs::remove_all(folder);
}

// The kill test above lands in this window only by chance: a run killed between creating its
// work folder and writing the marker leaves an empty folder. --resume takes it (every case
// runs); a run without --resume is refused as for any interrupted run, writing nothing; an
// unmarked folder that holds anything is never touched.
TEST_CASE("an empty work folder left by a kill is resumed - an unmarked one with content is refused untouched", "[engine_cli]") {
  const EngineCliFolder cli("engine_empty_work_folder", Study("empty work folder", "scale = 0.8\nfail_ids = [3]\n", 12));
  const fs::path& folder = cli.folder;
  REQUIRE(cli.Run("study.toml", "reference", {"--jobs", "1"}) == 3);
  const fs::path work = folder / ".out.cases";

  fs::create_directory(work);
  CHECK(cli.Run("study.toml", "out", {}) == 2);
  CHECK(cli.Log().find("an interrupted run on this output folder is recorded here") != std::string::npos);
  CHECK(fs::is_empty(work));
  CHECK_FALSE(fs::exists(folder / "out"));

  CHECK(cli.Run("study.toml", "out", {"--resume"}) == 3);
  CHECK_FALSE(fs::exists(work));
  CheckSameAsReference(folder);

  const fs::path other = folder / ".other.cases";
  fs::create_directory(other);
  engine_test::WriteText(other / "notes.txt", "mine\n");
  for (const char* mode : {"--resume", "--restart"}) {
    INFO(mode);
    CHECK(cli.Run("study.toml", "other", {mode}) == 2);
    CHECK(cli.Log().find(".other.cases: exists but is not a clutchopt work folder") != std::string::npos);
    CHECK(engine_test::ReadText(other / "notes.txt") == "mine\n");
    CHECK_FALSE(fs::exists(folder / "other"));
  }
  fs::remove_all(folder);
}

TEST_CASE("failed cases give exit code 3 and --jobs 2 equals --jobs 1 byte for byte", "[engine_cli]") {
  const EngineCliFolder cli("engine_jobs", Study("jobs", "scale = 0.3\nfail_ids = [5, 77]\nnan_ids = [300]\n", 400));
  const fs::path& folder = cli.folder;
  REQUIRE(cli.Run("study.toml", "one", {"--jobs", "1"}) == 3);
  CHECK(cli.Log().find("3 of 400 cases failed") != std::string::npos);
  REQUIRE(cli.Run("study.toml", "two", {"--jobs", "2"}) == 3);
  const auto one = engine_test::DumpCases(folder / "one" / "cases.sqlite");
  CHECK(one.size() == 400);
  CHECK(one == engine_test::DumpCases(folder / "two" / "cases.sqlite"));
  CHECK(Query(folder / "two" / "cases.sqlite", "SELECT case_id, error FROM cases WHERE status = 'failed' ORDER BY case_id") ==
        std::vector<std::string>{"5|case 5: deliberately failed", "77|case 77: deliberately failed",
                                 "300|output energy_J is not finite (nan)"});
  // A bad --jobs is refused before anything is written.
  CHECK(cli.Run("study.toml", "three", {"--jobs", "-1"}) == 2);
  CHECK_FALSE(fs::exists(folder / "three"));
  fs::remove_all(folder);
}

}  // namespace studies_engine_cli_test
