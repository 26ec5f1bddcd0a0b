// Issue 25, items 14, 15 and 17, through the `clutchopt` executable: --resume continues only
// from a case database whose every row a case of the study can have written (rows with ids
// out of range, of unknown sections or done without outputs went into the final database and
// CSVs); a refused --resume from a finished folder leaves nothing behind (a new .NAME.cases
// blocked every later plain run); garbage, a folder or a symbolic link as cases.sqlite is
// refused with one message and the --restart hint instead of SQLite's raw text.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/engine_test_support.hpp"
#include "tests/support/held_cli_run.hpp"
#include "tests/support/small_studies.hpp"

#include "model/format_number.hpp"

namespace studies_resume_refusals_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

// Runs `sql` on the database file (read-write), REQUIREs success.
void Execute(const fs::path& database, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open_v2(database.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK);
  char* error = nullptr;
  const int status = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error);
  INFO(sql << ": " << (error ? error : ""));
  sqlite3_free(error);
  sqlite3_close(db);
  REQUIRE(status == SQLITE_OK);
}

// The REAL in `column` of case `case_id` (read as stored, bit for bit).
double ReadInput(const fs::path& database, const std::string& column, int case_id) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open_v2(database.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* select = nullptr;
  const std::string sql = "SELECT \"" + column + "\" FROM cases WHERE case_id = " + std::to_string(case_id);
  REQUIRE(sqlite3_prepare_v2(db, sql.c_str(), -1, &select, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(select) == SQLITE_ROW);
  const double value = sqlite3_column_double(select, 0);
  sqlite3_finalize(select);
  sqlite3_close(db);
  return value;
}

// Writes `value` (bound, bit for bit) into `column` of case `case_id`.
void WriteInput(const fs::path& database, const std::string& column, int case_id, double value) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open_v2(database.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) == SQLITE_OK);
  sqlite3_stmt* update = nullptr;
  const std::string sql = "UPDATE cases SET \"" + column + "\" = ? WHERE case_id = " + std::to_string(case_id);
  REQUIRE(sqlite3_prepare_v2(db, sql.c_str(), -1, &update, nullptr) == SQLITE_OK);
  sqlite3_bind_double(update, 1, value);
  const int status = sqlite3_step(update);
  sqlite3_finalize(update);
  sqlite3_close(db);
  REQUIRE(status == SQLITE_DONE);
}

// A finished 16-case study in s.work/results/sizing (cases.sqlite in rollback-journal mode).
void RunSixteenCases(const CliScratch& s) {
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  REQUIRE(s.Cli("run study.toml --jobs 1 --no-progress").exit_code == 0);
}

// An interrupted run's work folder beside the finished one: its marker and a copy of the
// finished database (the path returned).
fs::path WorkFolderCopy(const CliScratch& s) {
  fs::create_directories(s.work / "results/.sizing.cases");
  WriteTextFile(s.work / "results/.sizing.cases/clutchopt-work-folder.txt", "clutchopt's work folder\n");
  fs::copy_file(s.work / "results/sizing/cases.sqlite", s.work / "results/.sizing.cases/cases.sqlite");
  return s.work / "results/.sizing.cases/cases.sqlite";
}

// The database a --resume refusal names, for a finished or an interrupted run.
std::string ShownDatabase(bool interrupted) {
  return interrupted ? "results/.sizing.cases/cases.sqlite" : "results/sizing/cases.sqlite";
}

// The end of a --resume refusal: what was kept and how to start afresh.
std::string RefusalHint(bool interrupted) {
  return interrupted ? "the recorded cases were left as they were; discard them with --restart "
                       "(deleting results/.sizing.cases) to run every case afresh\n"
                     : "nothing was changed; run with --restart instead of --resume to run every "
                       "case afresh (replacing results/sizing)\n";
}


std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

const std::string kTrust = "; no case of this study can have written it, so the recorded cases cannot be trusted; ";
// A schema object clutchopt does not create (a trigger rewrote every new case on resume).
const std::string kForeign = "; no run of clutchopt creates it, so the recorded cases cannot be trusted; ";

// The database a test edits before --resume: the finished run's, or a copy in an
// interrupted run's work folder holding cases 0..11 of 16.
fs::path DatabaseToEdit(const CliScratch& s, bool interrupted) {
  if (!interrupted) return s.work / "results/sizing/cases.sqlite";
  const fs::path database = WorkFolderCopy(s);
  Execute(database, "DELETE FROM cases WHERE case_id >= 12");
  return database;
}

// --resume refuses the edited `database` with exit 2 and
// "SHOWN: --resume: `refusal`" + `trust` + the hint, and changes nothing: not the files
// under work/ (a finished run's copy is gone again), not the rows.
void CheckResumeRefused(const CliScratch& s, bool interrupted, const fs::path& database, const std::string& refusal,
                        const std::string& trust = kTrust) {
  const auto rows = engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id");
  auto before = s.Snapshot();
  if (interrupted) before.erase("results/.sizing.cases/cases.sqlite");
  const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "clutchopt: error: " + ShownDatabase(interrupted) + ": --resume: " + refusal + trust + RefusalHint(interrupted));
  auto after = s.Snapshot();
  if (interrupted) CHECK(after.erase("results/.sizing.cases/cases.sqlite") == 1);
  CHECK(after == before);
  CHECK(engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id") == rows);
}

// The rows no case of the 16-case study can have written, with what --resume says of each.
struct Impossible {
  std::string sql;
  std::string refusal;  ///< "section 'S', case id N: WHY" (then kTrust) or "OBJECT: WHY" (then kForeign)
};
std::string TrustOf(const Impossible& row) { return row.refusal.rfind("section '", 0) == 0 ? kTrust : kForeign; }
const std::vector<Impossible> kImpossibleRows = {
    // Schema objects clutchopt never creates: a trigger rewrote each new case's outputs, an
    // extra column or index went into the final database.
    {"CREATE TRIGGER evil AFTER INSERT ON cases BEGIN UPDATE cases SET \"min_fail_safe_margin_N\" = -1e300 WHERE "
     "rowid = new.rowid; END",
     "trigger 'evil' on table cases: an object clutchopt does not create"},
    {"CREATE VIEW shown AS SELECT * FROM cases", "view 'shown' on table shown: an object clutchopt does not create"},
    {"CREATE INDEX by_worker ON cases (worker)", "index 'by_worker' on table cases: an object clutchopt does not create"},
    {"CREATE TABLE notes (x)", "table 'notes' on table notes: an object clutchopt does not create"},
    {"ALTER TABLE cases ADD COLUMN evil",
     "column 'evil' (declared type '') of table cases: a column clutchopt does not create"},
    {"ALTER TABLE study ADD COLUMN note TEXT",
     "column 'note' (declared type 'TEXT') of table study: a column clutchopt does not create"},
    // The engine's own columns of a done case and the recorded case count.
    {"UPDATE cases SET seconds = 'abc' WHERE case_id = 1",
     "section 'quasi_static', case id 1: a done case whose column seconds holds no number (allowed: a finite number >= 0)"},
    {"UPDATE cases SET seconds = -1 WHERE case_id = 2",
     "section 'quasi_static', case id 2: a done case whose column seconds holds a negative number (allowed: a finite "
     "number >= 0)"},
    {"UPDATE cases SET seconds = 9e999 WHERE case_id = 2",
     "section 'quasi_static', case id 2: a done case whose column seconds holds an infinity (allowed: a finite number >= 0)"},
    {"UPDATE cases SET worker = 'w' || char(27) || '[2J' WHERE case_id = 3",
     "section 'quasi_static', case id 3: a done case whose column worker holds a control character (allowed: text "
     "without control characters)"},
    {"UPDATE cases SET worker = NULL WHERE case_id = 3",
     "section 'quasi_static', case id 3: a done case whose column worker holds NULL (allowed: text without control "
     "characters)"},
    {"UPDATE cases SET error = 'x' WHERE case_id = 4",
     "section 'quasi_static', case id 4: a done case with an error text (column error holds text; allowed: NULL or "
     "empty)"},
    {"UPDATE sections SET case_count = 17",
     "section 'quasi_static', case id (none): the sections table records case_count 17, not 16, the number of cases "
     "this study gives the section"},
    {"INSERT INTO cases (section, case_id, status, error, seconds, worker) VALUES ('quasi_static', 16, 'failed', 'x', 0, 'w')",
     "section 'quasi_static', case id 16: outside the section's cases 0 .. 15"},
    {"INSERT INTO cases (section, case_id, status, error, seconds, worker) VALUES ('quasi_static', -1, 'failed', 'x', 0, 'w')",
     "section 'quasi_static', case id -1: outside the section's cases 0 .. 15"},
    {"INSERT INTO cases (section, case_id, status, error, seconds, worker) VALUES ('ghost', 0, 'failed', 'x', 0, 'w')",
     "section 'ghost', case id 0: a section this study does not have"},
    {"UPDATE cases SET \"min_fail_safe_margin_N\" = NULL WHERE case_id = 3",
     "section 'quasi_static', case id 3: a done case without a number in its output column min_fail_safe_margin_N (NULL)"},
    {"UPDATE cases SET \"peak_motor_current_engaging_A\" = 'abc' WHERE case_id = 5",
     "section 'quasi_static', case id 5: a done case without a number in its output column peak_motor_current_engaging_A "
     "(no number)"},
    // Non-finite values and NULL inputs (9e999 is SQLite's +infinity): cases.csv showed them as
    // nan or inf, as if computed.
    {"UPDATE cases SET \"min_fail_safe_margin_N\" = -9e999 WHERE case_id = 7",
     "section 'quasi_static', case id 7: a done case whose output column min_fail_safe_margin_N holds an infinity, not a "
     "finite number"},
    {"UPDATE cases SET \"spring.preload_N\" = NULL WHERE case_id = 2",
     "section 'quasi_static', case id 2: a done case whose input column spring.preload_N holds NULL"},
    {"UPDATE cases SET \"spring.stiffness_N_m\" = 9e999 WHERE case_id = 4",
     "section 'quasi_static', case id 4: a done case whose input column spring.stiffness_N_m holds an infinity, not a "
     "finite number"},
    {"UPDATE cases SET \"spring.preload_N\" = 'abc' WHERE case_id = 8",
     "section 'quasi_static', case id 8: a done case whose input column spring.preload_N holds no number"},
    {"UPDATE cases SET \"spring.stiffness_N_m\" = x'00' WHERE case_id = 9",
     "section 'quasi_static', case id 9: a done case whose input column spring.stiffness_N_m holds no number"},
    {"UPDATE cases SET status = 'failed', error = 'x', \"spring.preload_N\" = -9e999 WHERE case_id = 6",
     "section 'quasi_static', case id 6: a failed case whose input column spring.preload_N holds an infinity, not a finite "
     "number"},
    {"INSERT INTO cases (section, case_id, status, error, seconds, worker) VALUES ('quasi_static', 'x', 'failed', 'x', 0, 'w')",
     "section 'quasi_static', case id 'x': the case id is not an integer (allowed: 0 .. 15)"},
    // A section name is compared byte for byte: with a NUL in it (read as 'quasi_static' up to
    // the NUL) or as a blob, it is not the study's section; its row went into the final database.
    {"UPDATE cases SET section = CAST('quasi_static' || char(0) || 'x' AS TEXT) WHERE case_id = 3",
     "section 'quasi_static\\x00x', case id 3: a section this study does not have"},
    {"UPDATE cases SET section = CAST('quasi_static' AS BLOB) WHERE case_id = 4",
     "section 'quasi_static', case id 4: a section this study does not have"},
    {"UPDATE columns SET section = CAST('quasi_static' || char(0) AS TEXT) WHERE column_name = 'spring.preload_N'",
     "section 'quasi_static\\x00', case id (none): a row of the columns table naming a section this study does not have"},
};

}  // namespace

TEST_CASE("issue 25: --resume refuses rows of a finished database that no case can have written", "[reliability][resume]") {
  for (const Impossible& row : kImpossibleRows) {
    INFO(row.sql);
    CliScratch s("resume");
    RunSixteenCases(s);
    Execute(s.work / "results/sizing/cases.sqlite", row.sql);
    const auto before = s.Snapshot();
    const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: results/sizing/cases.sqlite: --resume: " + row.refusal + TrustOf(row) +
                         "nothing was changed; run with --restart instead of --resume to run every case afresh (replacing "
                         "results/sizing)\n");
    CHECK(s.Snapshot() == before);  // also no .sizing.cases left to block the next run
    CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
  }
}

TEST_CASE("an interrupted run's database with rows no case can have written is refused on resume", "[reliability][resume]") {
  for (const Impossible& row : kImpossibleRows) {
    INFO(row.sql);
    CliScratch s("resume");
    RunSixteenCases(s);
    // An interrupted run's work folder: its marker and a database (here the finished one).
    const fs::path database = WorkFolderCopy(s);
    Execute(database, row.sql);
    const auto rows = engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id");
    auto before = s.Snapshot();
    before.erase("results/.sizing.cases/cases.sqlite");  // opening it may move it to WAL mode and back
    const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: " + row.refusal + TrustOf(row) +
                         "the recorded cases were left as they were; discard them with --restart (deleting "
                         "results/.sizing.cases) to run every case afresh\n");
    auto after = s.Snapshot();
    CHECK(after.erase("results/.sizing.cases/cases.sqlite") == 1);
    CHECK(after == before);
    CHECK(engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id") == rows);
    CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
    CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
  }
}

TEST_CASE("issue 25: garbage, 0 bytes, a folder or a link as a finished cases.sqlite is refused and leaves nothing behind", "[reliability][resume]") {
  const std::string restart = "nothing was changed; run with --restart instead of --resume to run every case afresh "
                              "(replacing results/sizing)\n";
  struct Case {
    std::string what;
    std::string message;
  };
  for (const Case& c : std::vector<Case>{
           {"garbage", "clutchopt: error: results/sizing/cases.sqlite: --resume: not a case database clutchopt can continue "
                       "(SQLite: file is not a database); " + restart},
           // 0 bytes: a truncated file, not a fresh start (it was taken for an empty database and
           // every case ran again, replacing the results)
           {"empty", "clutchopt: error: results/sizing/cases.sqlite: --resume: an empty database (0 bytes), not a case "
                     "database clutchopt can continue (a truncated file is damage, not a fresh start); " + restart},
           // A folder where clutchopt wrote the file is not clutchopt's: the output folder is not
           // replaced (its marker lists cases.sqlite as a file), with --resume or without.
           {"folder", "clutchopt: error: output folder 'results/sizing': holds the folder 'results/sizing/cases.sqlite', "
                      "which clutchopt did not write (its .clutchopt-output does not list it); replacing the folder would "
                      "delete it; nothing was changed; allowed: a folder that holds only what clutchopt wrote into it: move "
                      "'results/sizing/cases.sqlite' out of the folder or delete it, then run again\n"},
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
    CHECK(run.exit_code == 2);
    CHECK(run.err == c.message);
    CHECK(s.Snapshot() == before);  // no .sizing.cases: the next plain run is not blocked
    if (c.what == "folder") {
      s.CheckRefused("run study.toml --jobs 1 --no-progress", c.message);
      fs::remove(database);
    }
    CHECK(s.Cli("run study.toml --jobs 1 --no-progress").exit_code == 0);
  }
}

TEST_CASE("garbage as an interrupted run's database is refused with the --restart hint", "[reliability][resume]") {
  CliScratch s("resume");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  WriteTextFile(s.work / "results/.sizing.cases/clutchopt-work-folder.txt", "clutchopt's work folder\n");
  WriteTextFile(s.work / "results/.sizing.cases/cases.sqlite", std::string(4096, 'x'));
  const CliRun run = s.CheckRefused(
      "run study.toml --resume --jobs 1 --no-progress",
      "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: not a case database clutchopt can "
      "continue (SQLite: file is not a database); the recorded cases were left as they were; discard them with "
      "--restart (deleting results/.sizing.cases) to run every case afresh\n");
  CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
}

TEST_CASE("issue 25: an interrupted run's database of 0 bytes is refused, not run afresh", "[reliability][resume]") {
  CliScratch s("resume");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  WriteTextFile(s.work / "results/.sizing.cases/clutchopt-work-folder.txt", "clutchopt's work folder\n");
  WriteTextFile(s.work / "results/.sizing.cases/cases.sqlite", "");
  const auto before = s.Snapshot();
  const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(run.exit_code == 2);
  CHECK(run.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: an empty database (0 bytes), not a case "
                   "database clutchopt can continue (a truncated file is damage, not a fresh start); the recorded cases were "
                   "left as they were; discard them with --restart (deleting results/.sizing.cases) to run every case afresh\n");
  CHECK(s.Snapshot() == before);  // not opened: still 0 bytes, no -wal or -shm beside it
  CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
  CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
}

TEST_CASE("an interrupted run's database shorter than SQLite's header or a link is refused, not followed", "[reliability][resume]") {
  const std::string hint = "the recorded cases were left as they were; discard them with --restart (deleting "
                           "results/.sizing.cases) to run every case afresh\n";
  for (const std::string what : {"1 byte", "99 bytes", "link"}) {
    INFO(what);
    CliScratch s("resume");
    WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
    WriteTextFile(s.work / "results/.sizing.cases/clutchopt-work-folder.txt", "clutchopt's work folder\n");
    const fs::path database = s.work / "results/.sizing.cases/cases.sqlite";
    if (what == "link") {
      WriteTextFile(s.work / "elsewhere.sqlite", "");  // SQLite would have written every case into it
      fs::create_symlink("../../elsewhere.sqlite", database);
    } else {
      WriteTextFile(database, std::string(what == "1 byte" ? 1 : 99, 'x'));
    }
    const auto before = s.Snapshot();
    const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
    CHECK(run.exit_code == 2);
    if (what == "link")
      CHECK(run.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: a symbolic link, not the case "
                       "database clutchopt writes; " + hint);
    else
      CHECK(run.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: a truncated database (" +
                           what +
                           ", shorter than SQLite's 100-byte header), not a case database clutchopt can continue (a "
                           "truncated file is damage, not a fresh start); " + hint);
    CHECK(s.Snapshot() == before);
  }
}

TEST_CASE("issue 25: a NULL input of a done case is refused and a corrected resume then continues the run", "[reliability][resume]") {
  CliScratch s("resume");
  RunSixteenCases(s);
  const std::string finished_csv = SlurpFile(s.work / "results/sizing/quasi_static/cases.csv");
  REQUIRE(finished_csv.find("nan") == std::string::npos);
  // An interrupted run: its work folder holds the first 10 cases; case 2 lost its preload.
  const fs::path database = WorkFolderCopy(s);
  Execute(database, "DELETE FROM cases WHERE case_id >= 10");
  Execute(database, "UPDATE cases SET \"spring.preload_N\" = NULL WHERE case_id = 2");
  const auto rows = engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id");
  auto before = s.Snapshot();
  before.erase("results/.sizing.cases/cases.sqlite");
  const CliRun refused = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(refused.exit_code == 2);
  CHECK(refused.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: section 'quasi_static', case id 2: a "
                       "done case whose input column spring.preload_N holds NULL" + kTrust +
                       "the recorded cases were left as they were; discard them with --restart (deleting "
                       "results/.sizing.cases) to run every case afresh\n");
  auto after = s.Snapshot();
  CHECK(after.erase("results/.sizing.cases/cases.sqlite") == 1);
  CHECK(after == before);  // the finished results and the work folder as they were
  CHECK(engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id") == rows);
  // The value put back (from the finished database, bit for bit): --resume runs the 6 missing
  // cases and gives the finished run's table.
  Execute(database, "ATTACH '" + (s.work / "results/sizing/cases.sqlite").string() + "' AS finished; UPDATE cases SET "
                    "\"spring.preload_N\" = (SELECT \"spring.preload_N\" FROM finished.cases WHERE case_id = 2) WHERE "
                    "case_id = 2");
  const CliRun resumed = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(resumed.exit_code == 0);
  CHECK(resumed.err.empty());
  CHECK(SlurpFile(s.work / "results/sizing/quasi_static/cases.csv") == finished_csv);
  CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
}

TEST_CASE("issue 25: --resume refuses a done case whose stored input is not the one its case id gives", "[reliability][resume]") {
  // The cases are made from (seed, case id): an input changed in the database (by as little as
  // one unit in the last place) stood beside the outputs computed for the original one.
  struct Change {
    std::string column;
    int case_id;
    bool one_ulp;  ///< else + 1
  };
  for (const Change& change : std::vector<Change>{{"spring.preload_N", 3, false}, {"spring.stiffness_N_m", 11, true},
                                                  {"spring.preload_N", 0, true}}) {
    for (const bool interrupted : {false, true}) {
      INFO(change.column << ", case " << change.case_id << (change.one_ulp ? ", one ulp" : ", + 1")
                         << (interrupted ? ", interrupted run" : ", finished run"));
      CliScratch s("resume");
      RunSixteenCases(s);
      const fs::path database = DatabaseToEdit(s, interrupted);
      const double expected = ReadInput(database, change.column, change.case_id);
      const double stored = change.one_ulp ? std::nextafter(expected, 1e300) : expected + 1.0;
      REQUIRE(stored != expected);
      WriteInput(database, change.column, change.case_id, stored);
      REQUIRE(ReadInput(database, change.column, change.case_id) == stored);
      const std::string id = std::to_string(change.case_id);
      CheckResumeRefused(s, interrupted, database,
                         "section 'quasi_static', case id " + id + ": a done case whose input column " + change.column +
                             " holds " + clutchopt::FormatNumber(stored) + ", not " + clutchopt::FormatNumber(expected) +
                             ", the value this study gives case " + id);
      // The value put back: --resume continues (the interrupted run's 4 cases are run).
      WriteInput(database, change.column, change.case_id, expected);
      CHECK(s.Cli("run study.toml --resume --jobs 1 --no-progress").exit_code == 0);
      CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
    }
  }
}

TEST_CASE("issue 25: a valid SQLite file without clutchopt's tables is refused on resume, not run afresh", "[reliability][resume]") {
  // `sqlite3 f 'pragma user_version=1'` (4096 bytes, no tables) or a database whose tables were
  // dropped was taken for an empty database and every case ran again.
  for (const bool interrupted : {false, true}) {
    for (const std::string what : {"user_version", "dropped", "no cases table"}) {
      INFO(what << (interrupted ? ", interrupted run" : ", finished run"));
      CliScratch s("resume");
      RunSixteenCases(s);
      fs::path database = s.work / "results/sizing/cases.sqlite";
      if (interrupted) database = WorkFolderCopy(s);
      std::string missing = "study, sections, columns, cases";
      if (what == "user_version") {
        fs::remove(database);
        sqlite3* db = nullptr;
        REQUIRE(sqlite3_open_v2(database.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) == SQLITE_OK);
        REQUIRE(sqlite3_exec(db, "PRAGMA user_version=1", nullptr, nullptr, nullptr) == SQLITE_OK);
        sqlite3_close(db);
        REQUIRE(fs::file_size(database) > 100);  // past the check for truncated files
      } else if (what == "dropped") {
        Execute(database, "DROP TABLE cases; DROP TABLE columns; DROP TABLE sections; DROP TABLE study; VACUUM");
      } else {
        Execute(database, "DROP TABLE cases");
        missing = "cases";
      }
      auto before = s.Snapshot();
      const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
      CHECK(run.exit_code == 2);
      const std::string shown = ShownDatabase(interrupted);
      const std::string hint = RefusalHint(interrupted);
      CHECK(run.err == "clutchopt: error: " + shown + ": --resume: a database without clutchopt's tables (missing: " +
                           missing + "), not a case database clutchopt can continue (clutchopt puts its database in place "
                           "only with them: this is damage, not a fresh start); " + hint);
      CHECK(s.Snapshot() == before);
      CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
      CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
    }
  }
}

TEST_CASE("issue 25: --resume refuses an invented failed case with NULL inputs the study can compute", "[reliability][resume]") {
  // A failed case holds NULL inputs only when CaseInputs could not compute them; this study
  // computes every case's inputs, so a failure with NULL inputs was written by no case.
  for (const bool interrupted : {false, true}) {
    INFO((interrupted ? "interrupted run" : "finished run"));
    CliScratch s("resume");
    RunSixteenCases(s);
    const fs::path database = DatabaseToEdit(s, interrupted);
    const double preload = ReadInput(database, "spring.preload_N", 5);
    Execute(database, "UPDATE cases SET status = 'failed', error = 'x', \"spring.preload_N\" = NULL, "
                      "\"spring.stiffness_N_m\" = NULL, \"min_fail_safe_margin_N\" = NULL, "
                      "\"peak_motor_current_engaging_A\" = NULL WHERE case_id = 5");
    CheckResumeRefused(s, interrupted, database,
                       "section 'quasi_static', case id 5: a failed case whose input column spring.preload_N holds NULL, not " +
                           clutchopt::FormatNumber(preload) + ", the value this study gives case 5");
    CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
  }
}

}  // namespace studies_resume_refusals_test

namespace studies_resume_refusals_test {

// An interrupted run of the 16-case study, killed (kill -9) in its products: every case
// committed, with its checksum, in results/.sizing.cases/cases.sqlite (the path returned).
fs::path KilledInProducts(const CliScratch& s) {
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  HeldRun held(s, "run study.toml --jobs 1 --no-progress");
  held.Kill();
  const fs::path database = s.work / "results/.sizing.cases/cases.sqlite";
  REQUIRE(fs::is_regular_file(database));
  REQUIRE(engine_test::Query(database, "SELECT count(*) FROM cases") == std::vector<std::string>{"16"});
  REQUIRE(engine_test::Query(database, "SELECT count(*) FROM case_checksums") == std::vector<std::string>{"16"});
  return database;
}

}  // namespace studies_resume_refusals_test

namespace studies_resume_refusals_test {

// The edits a checksum catches (values that pass every other rule), with the refusal.
const std::vector<std::pair<std::string, std::string>> kEditedRows = {
    // A last-digit change of an output (a value that passes every range check).
    {"UPDATE cases SET \"min_fail_safe_margin_N\" = \"min_fail_safe_margin_N\" * (1 + 1e-15) WHERE case_id = 3",
     "section 'quasi_static', case id 3: a done case whose inputs, outputs or error were changed after it was written "
     "(the checksum recorded with it in case_checksums does not match the row)"},
    {"UPDATE cases SET \"peak_motor_current_engaging_A\" = 1 WHERE case_id = 0",
     "section 'quasi_static', case id 0: a done case whose inputs, outputs or error were changed after it was written "
     "(the checksum recorded with it in case_checksums does not match the row)"},
    // A done case turned into a failed one (its outputs are then not read): a forged failure.
    {"UPDATE cases SET status = 'failed', error = 'edited' WHERE case_id = 5",
     "section 'quasi_static', case id 5: a failed case whose inputs, outputs or error were changed after it was "
     "written (the checksum recorded with it in case_checksums does not match the row)"},
    {"UPDATE cases SET status = 'failed', error = 'forged', \"min_fail_safe_margin_N\" = NULL, "
     "\"peak_motor_current_engaging_A\" = NULL WHERE case_id = 9",
     "section 'quasi_static', case id 9: a failed case whose inputs, outputs or error were changed after it was "
     "written (the checksum recorded with it in case_checksums does not match the row)"},
    {"DELETE FROM case_checksums WHERE case_id = 2",
     "section 'quasi_static', case id 2: a done case without a checksum in the case_checksums table (clutchopt records "
     "one with every case)"},
};

TEST_CASE("issue 25: --resume refuses a case whose stored outputs or error were edited after it was written", "[reliability][resume]") {
  // Edited outputs of done cases (a spreadsheet round trip, a script) were accepted by
  // --resume and went into the products as computed. Each row keeps a checksum over its
  // case id, status, error, inputs and outputs.
  const std::string edited = "; no case of this study can have written it, so the recorded cases cannot be trusted; ";
  for (const auto& [sql, refusal] : kEditedRows) {
    INFO(sql);
    CliScratch s("resume");
    const fs::path database = KilledInProducts(s);
    Execute(database, sql);
    const auto rows = engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id");
    const auto checksums = engine_test::Query(database, "SELECT * FROM case_checksums ORDER BY section, case_id");
    // The killed run's files beside the results: its database (with its log), its staging
    // folder (removed by the next run, its process being gone) and lock.
    const auto kept = [&] {
      auto snapshot = s.Snapshot();
      for (auto it = snapshot.begin(); it != snapshot.end();)
        it = it->first.rfind("results/.", 0) == 0 ? snapshot.erase(it) : std::next(it);
      return snapshot;
    };
    const auto before = kept();
    const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: results/.sizing.cases/cases.sqlite: --resume: " + refusal + edited + RefusalHint(true));
    CHECK(kept() == before);
    CHECK(fs::is_regular_file(database));
    CHECK(engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id") == rows);
    CHECK(engine_test::Query(database, "SELECT * FROM case_checksums ORDER BY section, case_id") == checksums);
    CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
  }
}

TEST_CASE("issue 25: --resume from a finished folder refuses rows edited in its cases.sqlite", "[reliability][resume]") {
  // The review of 7c05932: the finished cases.sqlite carried no checksums, so an edited t90
  // or a forged failed case there went into cases.csv and the plots with exit 0. It keeps
  // them now and --resume checks them as in a work database; a work folder holding a copy
  // of a finished database (what a resumed run continues from) is checked the same way.
  for (const bool interrupted : {false, true}) {
    for (const auto& [sql, refusal] : kEditedRows) {
      INFO(sql << (interrupted ? ", interrupted run" : ", finished run"));
      CliScratch s("resume");
      RunSixteenCases(s);
      const std::string finished_csv = SlurpFile(s.work / "results/sizing/quasi_static/cases.csv");
      const fs::path database = DatabaseToEdit(s, interrupted);
      Execute(database, sql);
      CheckResumeRefused(s, interrupted, database, refusal);
      CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
      CHECK(SlurpFile(s.work / "results/sizing/quasi_static/cases.csv") == finished_csv);
      CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
    }
  }
}

TEST_CASE("issue 25: a case database with rows and without its case_checksums table is refused, not taken as it is", "[reliability][resume]") {
  // A finished cases.sqlite of a clutchopt before 2026-12-25 (which dropped the table there),
  // or any database whose table was deleted: its rows cannot be verified. Taking them as
  // they were let an edit plus `DROP TABLE case_checksums` pass as a finished database.
  for (const bool interrupted : {false, true}) {
    INFO((interrupted ? "interrupted run" : "finished run"));
    CliScratch s("resume");
    RunSixteenCases(s);
    const fs::path database = DatabaseToEdit(s, interrupted);
    Execute(database, "UPDATE cases SET \"min_fail_safe_margin_N\" = 1 WHERE case_id = 3; DROP TABLE case_checksums; VACUUM");
    CheckResumeRefused(s, interrupted, database,
                       "the database has no case_checksums table: none of its " + std::string(interrupted ? "12" : "16") +
                           " recorded case(s) can be verified (a finished cases.sqlite written by a clutchopt before "
                           "2026-12-25 carries no checksums; or the table was deleted)",
                       "; clutchopt continues only from cases whose checksums it can check; ");
    CHECK(engine_test::Query(database, "SELECT count(*) FROM sqlite_master WHERE name = 'case_checksums'") ==
          std::vector<std::string>{"0"});
    // --restart runs every case afresh; the new finished database has its checksums again.
    CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
    CHECK(engine_test::Query(s.work / "results/sizing/cases.sqlite", "SELECT count(*) FROM case_checksums") ==
          std::vector<std::string>{"16"});
    CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
  }
}

TEST_CASE("an interrupted run killed before its first case resumes although its database has no checksum table yet", "[reliability][resume]") {
  // Nothing recorded, nothing to verify: a database with clutchopt's tables and no rows.
  CliScratch s("resume");
  RunSixteenCases(s);
  const std::string finished_csv = SlurpFile(s.work / "results/sizing/quasi_static/cases.csv");
  const fs::path database = WorkFolderCopy(s);
  Execute(database, "DELETE FROM cases; DROP TABLE case_checksums");
  const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(run.exit_code == 0);
  CHECK(run.err.empty());
  CHECK(SlurpFile(s.work / "results/sizing/quasi_static/cases.csv") == finished_csv);
  CHECK(engine_test::Query(s.work / "results/sizing/cases.sqlite", "SELECT count(*) FROM case_checksums") ==
        std::vector<std::string>{"16"});
}

TEST_CASE("a resumed run with unedited rows finishes, and the finished cases.sqlite keeps its checksums", "[reliability][resume]") {
  CliScratch s("resume");
  const fs::path database = KilledInProducts(s);
  // A worker or seconds edit is no result: not covered, still resumed.
  Execute(database, "UPDATE cases SET worker = 'edited', seconds = 7 WHERE case_id = 1");
  const auto recorded = engine_test::Query(database, "SELECT * FROM cases ORDER BY section, case_id");
  const auto checksums = engine_test::Query(database, "SELECT * FROM case_checksums ORDER BY section, case_id");
  const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
  CHECK(run.exit_code == 0);
  const fs::path finished = s.work / "results/sizing/cases.sqlite";
  const std::vector<std::string> tables = {"case_checksums", "cases", "columns", "sections", "study"};
  CHECK(engine_test::Query(finished, "SELECT * FROM cases ORDER BY section, case_id") == recorded);
  CHECK(engine_test::Query(finished, "SELECT * FROM case_checksums ORDER BY section, case_id") == checksums);
  CHECK(engine_test::Query(finished, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name") == tables);
  // A plain run's finished database has the same tables, in rollback-journal mode, and a
  // read-only reader sees them without leaving -wal or -shm files; --resume from it checks
  // the checksums and goes on, to the same products.
  CHECK(s.Cli("run study.toml --restart --jobs 1 --no-progress").exit_code == 0);
  CHECK(engine_test::Query(finished, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name") == tables);
  const auto before = s.Snapshot();
  {
    sqlite3* db = nullptr;
    REQUIRE(sqlite3_open_v2(finished.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
    sqlite3_stmt* select = nullptr;
    REQUIRE(sqlite3_prepare_v2(db, "SELECT (SELECT count(*) FROM case_checksums), (SELECT journal_mode FROM pragma_journal_mode)",
                               -1, &select, nullptr) == SQLITE_OK);
    REQUIRE(sqlite3_step(select) == SQLITE_ROW);
    CHECK(sqlite3_column_int(select, 0) == 16);
    CHECK(std::string(reinterpret_cast<const char*>(sqlite3_column_text(select, 1))) == "delete");
    sqlite3_finalize(select);
    sqlite3_close(db);
  }
  CHECK(s.Snapshot() == before);
  const std::string csv = SlurpFile(s.work / "results/sizing/quasi_static/cases.csv");
  CHECK(s.Cli("run study.toml --resume --jobs 1 --no-progress").exit_code == 0);
  CHECK(SlurpFile(s.work / "results/sizing/quasi_static/cases.csv") == csv);
  CHECK(engine_test::Query(finished, "SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name") == tables);
}

}  // namespace studies_resume_refusals_test

namespace studies_resume_refusals_test {

// Every file of the interrupted run's work folder, byte for byte (its database, its log).
std::map<std::string, std::string> WorkFolderBytes(const CliScratch& s) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::directory_iterator(s.work / "results/.sizing.cases"))
    files[entry.path().filename().string()] = SlurpFile(entry.path());
  return files;
}

TEST_CASE("a refused --resume leaves an interrupted run's database and its log byte for byte as they were",
          "[reliability][resume]") {
  // The refused run used to close the database as a finishing run does: its log checkpointed
  // into the file and the journal mode switched back, so the file changed with no row
  // changed (review of 27069c5). Killed in WAL mode, and in rollback-journal mode (as a
  // stopped run leaves it). And in WAL mode with its log and index folded in and removed, as
  // SQLite's last connection does when it closes with a checkpoint (the header still says WAL:
  // bytes 18 and 19 are 2): opening it made them again, and a refused --resume left them (the
  // third review of 2026-12-25: cases.sqlite-shm of 32768 bytes and an empty -wal).
  enum class Found { wal_with_log, rollback_journal, wal_without_log };
  for (const Found found : {Found::wal_with_log, Found::rollback_journal, Found::wal_without_log}) {
    INFO("state " << static_cast<int>(found));
    CliScratch s("resume");
    const fs::path database = KilledInProducts(s);
    if (found == Found::rollback_journal) Execute(database, "PRAGMA journal_mode=DELETE");
    if (found == Found::wal_without_log) {
      Execute(database, "PRAGMA wal_checkpoint(TRUNCATE)");
      for (const char* suffix : {"-wal", "-shm"}) fs::remove(database.string() + suffix);
      REQUIRE(SlurpFile(database).substr(18, 2) == std::string("\x02\x02"));
    }
    const auto files = WorkFolderBytes(s);
    REQUIRE(files.count("cases.sqlite") == 1);
    CHECK(files.count("cases.sqlite-wal") == (found == Found::wal_with_log ? 1 : 0));
    CHECK(files.count("cases.sqlite-shm") == (found == Found::wal_with_log ? 1 : 0));
    std::string edited = clutchopt::testing::kSixteenCaseDoeStudy;
    edited.replace(edited.find("seed = 1"), 8, "seed = 2");
    WriteTextFile(s.work / "study.toml", edited);
    const CliRun run = s.Cli("run study.toml --resume --jobs 1 --no-progress");
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::Contains("--resume: its cases changed since the recorded run"));
    CHECK(WorkFolderBytes(s) == files);
    // Undone, the same database continues: all 16 cases were recorded, none runs again.
    WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
    CHECK(s.Cli("run study.toml --resume --jobs 1 --no-progress").exit_code == 0);
    CHECK(engine_test::Query(s.work / "results/sizing/cases.sqlite", "SELECT count(*) FROM cases") ==
          std::vector<std::string>{"16"});
  }
}

}  // namespace studies_resume_refusals_test

namespace studies_resume_refusals_test {

// clutchopt removes a study's work folder when the study finishes or restarts: a user's file
// put there was deleted with it, exit 0 (the afternoon review of 2026-12-25). Such a folder is refused
// before any work, and a file put there while the run is live keeps the folder.
TEST_CASE("a user's file in an interrupted run's work folder is refused and never deleted", "[reliability][resume]") {
  CliScratch s("resume");
  const fs::path database = KilledInProducts(s);
  WriteTextFile(s.work / "results/.sizing.cases/notes.txt", "mine\n");
  // The killed run's staging folder is removed by the next run (its process is gone), before
  // the work folder is read: the first refusal is compared on the work folder alone.
  const std::string recorded = SlurpFile(database);
  const std::vector<std::string> entries = Entries(s.work / "results/.sizing.cases");
  CHECK(s.Cli("run study.toml --jobs 1 --no-progress --resume").exit_code == 2);
  CHECK(SlurpFile(database) == recorded);
  CHECK(Entries(s.work / "results/.sizing.cases") == entries);
  const auto before = s.Snapshot();
  const std::string refused =
      "clutchopt: error: results/.sizing.cases: holds 'notes.txt', which clutchopt did not write, and clutchopt "
      "removes "
      "this work folder when the study finishes or restarts; nothing was changed; allowed: only the files clutchopt "
      "wrote there: move 'notes.txt' out of it\n";
  for (const std::string mode : {" --resume", " --restart", ""}) {
    INFO(mode);
    const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress" + mode);
    CHECK(run.exit_code == 2);
    CHECK(run.err == refused);
    CHECK(s.Snapshot() == before);
  }
  fs::rename(s.work / "results/.sizing.cases/notes.txt", s.work / "notes.txt");
  CHECK(s.Cli("run study.toml --resume --jobs 1 --no-progress").exit_code == 0);
  CHECK(Entries(s.work / "results") == std::vector<std::string>{"sizing"});
  CHECK(SlurpFile(s.work / "notes.txt") == "mine\n");
}

TEST_CASE("a user's file put into a live run's work folder is kept when the run finishes", "[reliability][resume]") {
  CliScratch s("resume");
  WriteTextFile(s.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  HeldRun held(s, "run study.toml --jobs 1");
  WriteTextFile(s.work / "results/.sizing.cases/notes.txt", "mine\n");
  CHECK(held.Finish() == 0);
  CHECK(SlurpFile(s.root / "held.err")
            .find("clutchopt: warning: results/.sizing.cases: kept: it holds files clutchopt did "
                  "not write (the recorded cases in it were removed)\n") != std::string::npos);
  CHECK(Entries(s.work / "results/.sizing.cases") == std::vector<std::string>{"notes.txt"});
  CHECK(SlurpFile(s.work / "results/.sizing.cases/notes.txt") == "mine\n");
  CHECK(fs::is_regular_file(s.work / "results/sizing/cases.sqlite"));
}

}  // namespace studies_resume_refusals_test
