// Issue 25, items 15 and 17, through the `clutchopt` executable: a refused --resume from a
// finished folder leaves nothing behind (a new .NAME.cases blocked every later plain run);
// garbage, a folder or a symbolic link as cases.sqlite is refused with one message and the
// --restart hint instead of SQLite's raw text.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/cli_scratch.hpp"
#include "tests/small_studies.hpp"

namespace studies_resume_refusals_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using clutchopt::testing::CliRun;
using clutchopt::testing::CliScratch;
using clutchopt::testing::SlurpFile;
using clutchopt::testing::WriteTextFile;

namespace {

// A finished 16-case study in s.work/results/sizing (cases.sqlite in rollback-journal mode).
void RunSixteenCases(const CliScratch& s) {
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  REQUIRE(s.Cli("run study.toml --jobs 1 --no-progress").exit_code == 0);
}

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace

TEST_CASE("issue 25: garbage, a folder or a link as a finished cases.sqlite is refused and leaves nothing behind", "[reliability][resume]") {
  const std::string restart = "nothing was changed; run with --restart instead of --resume to run every case afresh "
                              "(replacing results/sizing)\n";
  struct Case {
    std::string what;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {"garbage", "clutchopt: error: results/sizing/cases.sqlite: --resume: not a case database clutchopt can continue "
                       "(SQLite: file is not a database); " + restart},
           {"empty", ""},  // an empty file is an empty database: every case runs again
           {"folder", "clutchopt: error: results/sizing/cases.sqlite: --resume: a folder, not the case database clutchopt "
                      "writes; nothing was changed; run with --restart to run every case afresh (replacing results/sizing)\n"},
           {"link", "clutchopt: error: results/sizing/cases.sqlite: --resume: a symbolic link, not the case database "
                    "clutchopt writes; nothing was changed; run with --restart to run every case afresh (replacing "
                    "results/sizing)\n"},
       }) {
    INFO(c.what);
    CliScratch s("resume");
    RunSixteenCases(s);
    const fs::path database = s.work / "results/sizing/cases.sqlite";
    if (c.what == "folder" || c.what == "link") {
      fs::rename(database, s.work / "elsewhere.sqlite");
      if (c.what == "folder") fs::create_directory(database);
      else fs::create_symlink("../../elsewhere.sqlite", database);
    } else {
      WriteTextFile(database, c.what == "garbage" ? std::string(4096, 'x') : std::string());
    }
    const auto before = s.Snapshot();
    const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
    if (c.what == "empty") {
      CHECK(run.exit_code == 0);
      CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
      continue;
    }
    CHECK(run.exit_code == 2);
    CHECK(run.err == c.message);
    CHECK(s.Snapshot() == before);  // no .sizing.cases: the next plain run is not blocked
    CHECK(s.Cli("run study.toml --jobs 1 --no-progress").exit_code == 0);
  }
}

TEST_CASE("garbage as an interrupted run's database is refused with the --restart hint", "[reliability][resume]") {
  CliScratch s("resume");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  WriteTextFile(s.work / "results/.sizing.cases/clutchopt-work-folder.txt", "clutchopt's work folder\n");
  WriteTextFile(s.work / "results/.sizing.cases/cases.sqlite", std::string(4096, 'x'));
  const auto before = s.Snapshot();
  const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: not a case database clutchopt can "
                   "continue (SQLite: file is not a database); the recorded cases were left as they were; discard them with "
                   "--restart (deleting results/.sizing.cases) to run every case afresh\n");
  CHECK(s.Snapshot() == before);
  CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
}

}  // namespace studies_resume_refusals_test
