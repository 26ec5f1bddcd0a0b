// studies/engine/case_store.hpp: cases written into cases.sqlite in a unique temporary
// folder and read back (a done case's values bit for bit, a failed case's message and no
// outputs), the rows a resumed run finds after reopening the file, the schema's tables read
// with SQLite directly, FirstImpossibleRow on rows no case can have written, AsStored's
// normalisations, QuoteIdentifier, and CaseStoreError's message.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "studies/engine/case_store.hpp"
#include "tests/support/case_record.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_case_store_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::engine;
namespace fs = std::filesystem;

// Section "grid" of kind doe, first in its study: 4 cases of x_m and force_N giving power_W.
SectionInfo GridSection() { return {"grid", "doe", 1, 4, "grid v1", {"x_m", "force_N"}, {"power_W"}}; }

// A record as a worker thread stores it (0.5 s, "thread 1").
CaseRecord StoreRecord(std::int64_t id, bool done, std::vector<double> inputs, std::vector<double> outputs, std::string error = "") {
  CaseRecord r = clutchopt::testing::MakeCaseRecord(id, done, std::move(inputs), std::move(outputs), std::move(error));
  r.seconds = 0.5;
  r.worker = "thread 1";
  return r;
}

// One value of an SQL query on `file` as text ("" for NULL or no row).
std::string QueryText(const fs::path& file, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK);
  sqlite3_stmt* statement = nullptr;
  REQUIRE(sqlite3_prepare_v2(db, sql.c_str(), -1, &statement, nullptr) == SQLITE_OK);
  std::string text;
  if (sqlite3_step(statement) == SQLITE_ROW && sqlite3_column_text(statement, 0))
    text = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
  sqlite3_finalize(statement);
  sqlite3_close(db);
  return text;
}

TEST_CASE("CaseStore writes cases and reads them back by id", "[case_store]") {
  const clutchopt::testing::TemporaryDirectory folder("case_store");
  const fs::path file = folder / "cases.sqlite";
  const double third = 1.0 / 3.0;  // not exact in decimal: must come back bit for bit
  {
    CaseStore store(file);
    store.WriteStudy({"study.toml", "name = \"s\"\n", "0.1.0", "{}"});
    store.AddSection(GridSection());
    store.Append("grid", {StoreRecord(2, true, {third, 2e5}, {-7.25}), StoreRecord(0, false, {1.0, 0.0}, {}, "diverged at t = 0.1 s")});
    store.Commit();
    const auto records = store.Read("grid");
    REQUIRE(records.size() == 2);
    CHECK(records[0].id == 0);
    CHECK_FALSE(records[0].done);
    CHECK(records[0].error == "diverged at t = 0.1 s");
    CHECK(records[0].outputs.empty());
    CHECK(records[1].id == 2);
    CHECK(records[1].done);
    CHECK(records[1].inputs == std::vector<double>{third, 2e5});
    CHECK(records[1].outputs == std::vector<double>{-7.25});
    CHECK(records[1].worker == "thread 1");
    CHECK(records[1].seconds == 0.5);
    CHECK(store.CaseRowCount() == 2);
    store.Close();
  }
  // The schema, as docs/engine.md documents it, read with SQLite itself.
  // FNV-1a 64 of the study text "name = \"s\"\n", computed outside this code base.
  CHECK(QueryText(file, "SELECT study_hash_fnv1a64 FROM study") == "086e3f49d5e7e2a8");
  CHECK(QueryText(file, "SELECT study_file FROM study") == "study.toml");
  CHECK(QueryText(file, "SELECT signature FROM sections WHERE section = 'grid'") == "grid v1");
  CHECK(QueryText(file, "SELECT group_concat(column_name || ':' || role, ' ') FROM (SELECT * FROM columns ORDER BY position)") ==
        "x_m:input force_N:input power_W:output");
  CHECK(QueryText(file, "SELECT status FROM cases WHERE case_id = 0") == "failed");
  CHECK(QueryText(file, "SELECT count(*) FROM cases WHERE case_id = 0 AND power_W IS NULL") == "1");
}

TEST_CASE("a reopened CaseStore gives the rows a resumed run continues from", "[case_store]") {
  const clutchopt::testing::TemporaryDirectory folder("case_store");
  const fs::path file = folder / "cases.sqlite";
  {
    CaseStore store(file);
    store.AddSection(GridSection());
    store.Append("grid", {StoreRecord(3, true, {1, 2}, {3}), StoreRecord(1, true, {4, 5}, {6})});
    store.Commit();
  }
  CaseStore reopened(file);
  CHECK(reopened.SectionSignatures() == std::map<std::string, std::string>{{"grid", "grid v1"}});
  reopened.AddSection(GridSection());  // idempotent
  CHECK(reopened.RecordedIds("grid") == std::vector<std::int64_t>{1, 3});
  const auto records = reopened.Read("grid");
  REQUIRE(records.size() == 2);
  CHECK(records[0].outputs == std::vector<double>{6});
  CHECK(records[1].inputs == std::vector<double>{1, 2});
  CHECK_FALSE(reopened.FirstImpossibleRow({GridSection()}, reopened.SectionSignatures()).has_value());
}

TEST_CASE("FirstImpossibleRow finds rows no case of the study can have written", "[case_store]") {
  const clutchopt::testing::TemporaryDirectory folder("case_store");
  const fs::path file = folder / "cases.sqlite";
  CaseStore store(file);
  store.AddSection(GridSection());
  store.Append("grid", {StoreRecord(7, true, {1, 2}, {3})});  // case_count 4: ids 0 .. 3
  store.Commit();
  const auto recorded = store.SectionSignatures();
  const auto outside = store.FirstImpossibleRow({GridSection()}, recorded);
  REQUIRE(outside.has_value());
  CHECK(outside->section == "grid");
  CHECK(outside->case_id == "7");
  CHECK(outside->why == "outside the section's cases 0 .. 3");
  // The same row when the study no longer has the section.
  SectionInfo other = GridSection();
  other.section = "other";
  const auto unknown = store.FirstImpossibleRow({other}, {{"other", "grid v1"}});
  REQUIRE(unknown.has_value());
  CHECK(unknown->section == "grid");
  CHECK(unknown->why == "a section this study does not have");
}

TEST_CASE("FirstImpossibleRow refuses NULL and infinite values no case writes, and keeps a failed case without inputs", "[case_store]") {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  struct Row {
    CaseRecord record;
    std::string why;  ///< empty: a row the engine writes
  };
  const std::vector<Row> rows = {
      // CaseInputs threw: a failed case with no inputs (NULL in every input column) is the engine's.
      {StoreRecord(1, false, {}, {}, "inputs: out of range"), ""},
      {StoreRecord(1, true, {nan, 2.0}, {3.0}), "a done case whose input column x_m holds NULL"},
      {StoreRecord(1, true, {1.0, -inf}, {3.0}), "a done case whose input column force_N holds an infinity, not a finite number"},
      {StoreRecord(1, false, {inf, 2.0}, {}, "diverged"), "a failed case whose input column x_m holds an infinity, not a finite number"},
      {StoreRecord(1, true, {1.0, 2.0}, {nan}), "a done case without a number in its output column power_W (NULL)"},
      {StoreRecord(1, true, {1.0, 2.0}, {inf}), "a done case whose output column power_W holds an infinity, not a finite number"},
  };
  for (const Row& row : rows) {
    INFO(row.why);
    const clutchopt::testing::TemporaryDirectory folder("case_store");
    CaseStore store(folder / "cases.sqlite");
    store.AddSection(GridSection());
    store.Append("grid", {StoreRecord(0, true, {1.0, 2.0}, {3.0}), row.record});
    store.Commit();
    const auto impossible = store.FirstImpossibleRow({GridSection()}, store.SectionSignatures());
    if (row.why.empty()) {
      CHECK_FALSE(impossible.has_value());
      continue;
    }
    REQUIRE(impossible.has_value());
    CHECK(impossible->case_id == "1");
    CHECK(impossible->why == row.why);
  }
}

TEST_CASE("AsStored gives a record as Read returns it", "[case_store]") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CaseRecord done = StoreRecord(1, true, {-0.0}, {nan, 2.0}, "ignored");
  done.worker = std::string("thread\0x", 8);
  const CaseRecord stored = AsStored(GridSection(), done);
  REQUIRE(stored.inputs.size() == 2);  // one per input column
  CHECK(stored.inputs[0] == 0.0);
  CHECK_FALSE(std::signbit(stored.inputs[0]));  // -0.0 as 0.0
  CHECK(std::isnan(stored.inputs[1]));
  REQUIRE(stored.outputs.size() == 1);  // cut to the output columns
  CHECK(std::isnan(stored.outputs[0]));
  CHECK(stored.error.empty());
  CHECK(stored.worker == "thread");  // up to the NUL
  const CaseRecord failed = AsStored(GridSection(), StoreRecord(2, false, {1, 2}, {5}, "bad"));
  CHECK(failed.outputs.empty());
  CHECK(failed.error == "bad");
}

TEST_CASE("QuoteIdentifier and CaseStoreError", "[case_store]") {
  CHECK(QuoteIdentifier("force_N") == "\"force_N\"");
  CHECK(QuoteIdentifier("a\"b") == "\"a\"\"b\"");
  const CaseStoreError error("/x/cases.sqlite", "disk I/O error", "COMMIT");
  CHECK(error.reason() == "disk I/O error");
  CHECK(std::string(error.what()) ==
        "/x/cases.sqlite: SQLite: disk I/O error (in: COMMIT); what was committed before stays in it: continue with --resume "
        "once the cause is fixed, or discard the recorded cases with --restart");
}

TEST_CASE("CaseStore refuses a file that is not a database", "[case_store]") {
  const clutchopt::testing::TemporaryDirectory folder("case_store");
  const fs::path file = folder / "cases.sqlite";
  std::ofstream(file) << std::string(4096, 'x');
  CHECK_THROWS_AS(CaseStore(file), CaseStoreError);
}

}  // namespace studies_case_store_test
