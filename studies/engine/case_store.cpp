#include "studies/engine/case_store.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <set>
#include <stdexcept>
#include <string>

#include "studies/engine/case_checksum.hpp"
#include "studies/engine/fnv_hash.hpp"

namespace clutchopt::engine {
namespace {

// The fixed columns of `cases`, before the sections' own.
const char* const kFixedColumns[] = {"section", "case_id", "status", "error", "seconds", "worker"};

// The tables of a case database, with the statements that create them. CreateDatabaseFile
// puts a database in place only with all of them, so one without them is damage
// (MissingCaseTables), not an empty run.
struct TableSchema {
  const char* name;
  const char* create;
};
const TableSchema kTables[] = {
    {"study", "CREATE TABLE IF NOT EXISTS study (study_file TEXT, study_text TEXT, study_hash_fnv1a64 TEXT, "
              "clutchopt_version TEXT, parameters_json TEXT, written_utc TEXT)"},
    {"sections", "CREATE TABLE IF NOT EXISTS sections (section TEXT PRIMARY KEY, kind TEXT NOT NULL, position INTEGER, "
                 "case_count INTEGER, signature TEXT NOT NULL)"},
    {"columns", "CREATE TABLE IF NOT EXISTS columns (section TEXT NOT NULL, column_name TEXT NOT NULL, "
                "role TEXT NOT NULL CHECK (role IN ('input', 'output')), position INTEGER, "
                "PRIMARY KEY (section, column_name))"},
    {"cases", "CREATE TABLE IF NOT EXISTS cases (section TEXT NOT NULL, case_id INTEGER NOT NULL, "
              "status TEXT NOT NULL CHECK (status IN ('done', 'failed')), error TEXT, seconds REAL, worker TEXT, "
              "PRIMARY KEY (section, case_id))"},
};

// The checksum of each recorded case (studies/engine/case_checksum.hpp), kept in the work
// database and in the finished cases.sqlite: not one of kTables (a finished cases.sqlite of a
// clutchopt before 2026-12-25 has none, and MissingCaseTables would call that damage), created
// by WriteStudy or by FirstChangedCase for a database that has no rows yet.
const char* const kChecksumTable = "case_checksums";
const char* const kCreateChecksumTable =
    "CREATE TABLE IF NOT EXISTS case_checksums (section TEXT NOT NULL, case_id INTEGER NOT NULL, "
    "checksum TEXT NOT NULL, PRIMARY KEY (section, case_id))";

// The file of a connection's main database, for messages.
std::filesystem::path FileOf(sqlite3* db) {
  const char* file = sqlite3_db_filename(db, "main");
  return file ? std::filesystem::path(file) : std::filesystem::path("cases.sqlite");
}

// A prepared statement that finalizes itself.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &statement_, nullptr) != SQLITE_OK)
      throw CaseStoreError(FileOf(db), sqlite3_errmsg(db), sql);
  }
  ~Statement() { sqlite3_finalize(statement_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  void Bind(int index, const std::string& text) {
    Check(sqlite3_bind_text(statement_, index, text.c_str(), static_cast<int>(text.size()), SQLITE_TRANSIENT));
  }
  void Bind(int index, std::int64_t value) { Check(sqlite3_bind_int64(statement_, index, value)); }
  void Bind(int index, double value) { Check(sqlite3_bind_double(statement_, index, value)); }
  void BindNull(int index) { Check(sqlite3_bind_null(statement_, index)); }
  /// Steps once: true while a row is available.
  bool Step() {
    const int status = sqlite3_step(statement_);
    if (status == SQLITE_ROW) return true;
    if (status == SQLITE_DONE) return false;
    throw CaseStoreError(FileOf(db_), sqlite3_errmsg(db_), sqlite3_sql(statement_) ? sqlite3_sql(statement_) : "");
  }
  void Reset() {
    sqlite3_reset(statement_);
    sqlite3_clear_bindings(statement_);
  }
  std::string Text(int column) const {
    const unsigned char* text = sqlite3_column_text(statement_, column);
    return text ? reinterpret_cast<const char*>(text) : "";
  }
  /// The column's text with every byte, a NUL too (Text stops at the first NUL).
  std::string Bytes(int column) const {
    const unsigned char* text = sqlite3_column_text(statement_, column);
    return text ? std::string(reinterpret_cast<const char*>(text), static_cast<std::size_t>(sqlite3_column_bytes(statement_, column)))
                : std::string();
  }
  std::int64_t Integer(int column) const { return sqlite3_column_int64(statement_, column); }
  double Real(int column) const { return sqlite3_column_double(statement_, column); }
  bool IsNull(int column) const { return sqlite3_column_type(statement_, column) == SQLITE_NULL; }

 private:
  void Check(int status) const {
    if (status != SQLITE_OK) throw CaseStoreError(FileOf(db_), sqlite3_errmsg(db_), "");
  }
  sqlite3* db_;
  sqlite3_stmt* statement_ = nullptr;
};

// The store whose creation this thread runs (CreateNew): its prepare step calls the public
// methods, which must not wait for the thread they run on.
thread_local const CaseStore* creating_store = nullptr;

std::string UtcNow() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace

CaseStoreError::CaseStoreError(const std::filesystem::path& file, const std::string& reason, const std::string& statement)
    : std::runtime_error(file.string() + ": SQLite: " + reason + (statement.empty() ? "" : " (in: " + statement.substr(0, 80) +
                         (statement.size() > 80 ? "..." : "") + ")") +
                         "; what was committed before stays in it: continue with --resume once the cause is "
                         "fixed, or discard the recorded cases with --restart"),
      reason_(reason) {}

std::string QuoteIdentifier(const std::string& name) {
  std::string quoted = "\"";
  for (const char c : name) quoted += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

void CreateDatabaseFile(const std::filesystem::path& file) {
  std::filesystem::path fresh = file;
  fresh += ".new";
  for (const char* suffix : {"", "-journal", "-wal", "-shm"}) {
    std::filesystem::path leftover = fresh;
    leftover += suffix;
    std::error_code ignored;
    std::filesystem::remove(leftover, ignored);
  }
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(fresh.c_str(), &db, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw CaseStoreError(fresh, "cannot create the database: " + message, "");
  }
  const auto execute = [&](const char* sql) {
    char* error = nullptr;
    if (sqlite3_exec(db, sql, nullptr, nullptr, &error) != SQLITE_OK) {
      const std::string message = error ? error : "unknown error";
      sqlite3_free(error);
      sqlite3_close(db);
      throw CaseStoreError(fresh, message, sql);
    }
  };
  execute("PRAGMA journal_mode=WAL");
  for (const TableSchema& table : kTables) execute(table.create);  // in place only with its tables
  if (sqlite3_close(db) != SQLITE_OK) throw CaseStoreError(fresh, "cannot close the new database", "");
  std::error_code renamed;
  std::filesystem::rename(fresh, file, renamed);
  if (renamed) throw CaseStoreError(file, "cannot rename " + fresh.string() + " to it: " + renamed.message(), "");
}

CaseStore::CaseStore(const std::filesystem::path& file) : file_(file) {
  try {
    Open();
  } catch (...) {  // a file that is not a database fails after the connection is open: no destructor runs
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

CaseStore::CaseStore(const std::filesystem::path& file, Deferred) : file_(file) {}

std::unique_ptr<CaseStore> CaseStore::CreateNew(const std::filesystem::path& file,
                                                std::function<void(CaseStore&)> prepare) {
  if (std::filesystem::exists(file))
    throw std::logic_error("CaseStore::CreateNew: " + file.string() + " exists already");
  std::unique_ptr<CaseStore> store(new CaseStore(file, Deferred{}));
  store->created_ = true;
  store->ready_ = false;
  CaseStore* const raw = store.get();
  // Until ready_ is set the thread alone touches the connection and sections_; the owner
  // waits for it (join) before using them.
  store->creating_ = std::thread([raw, prepare = std::move(prepare)] {
    creating_store = raw;
    try {
      raw->Open();
      if (prepare) prepare(*raw);
    } catch (...) {
      raw->creation_error_ = std::current_exception();
    }
    raw->ready_ = true;
  });
  return store;
}

bool CaseStore::Ready() const { return ready_; }

void CaseStore::WaitUntilReady() const {
  if (creating_store == this) return;  // the prepare step, on the creating thread
  if (creating_.joinable()) creating_.join();
  if (creation_error_) std::rethrow_exception(creation_error_);
}

void CaseStore::Open() {
  if (sqlite3_open_v2(file_.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    const std::string message = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw CaseStoreError(file_, "cannot open the database: " + message, "");
  }
  sqlite3_busy_timeout(db_, 10000);  // a reader (sqlite3, pandas) may hold a lock briefly
  // synchronous=NORMAL: a committed transaction survives the process being killed (only an
  // operating-system crash may lose the last ones). The journal mode is left as found until
  // the first write (BeginWriting), so that a refused --resume leaves the file as it was.
  Execute("PRAGMA synchronous=NORMAL");
  for (const TableSchema& table : kTables) Execute(table.create);
  {
    Statement select(db_, "SELECT count(*) FROM sqlite_master WHERE type = 'table' AND name = ?");
    select.Bind(1, std::string(kChecksumTable));
    had_checksums_ = select.Step() && select.Integer(0) > 0;
  }
  // Created by WriteStudy (after a resumed run's checks) or FirstChangedCase, not here: a
  // refused --resume must not leave an empty table that the next one reads as "no checksum".
}

std::vector<std::string> MissingCaseTables(const std::filesystem::path& file) {
  sqlite3* db = nullptr;
  if (sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr) != SQLITE_OK) {
    const std::string message = db ? sqlite3_errmsg(db) : "out of memory";
    sqlite3_close(db);
    throw CaseStoreError(file, "cannot open the database: " + message, "");
  }
  std::set<std::string> present;
  sqlite3_db_config(db, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);  // it only reads: the log stays as found
  try {
    sqlite3_busy_timeout(db, 10000);
    Statement select(db, "SELECT name FROM sqlite_master WHERE type = 'table'");
    while (select.Step()) present.insert(select.Bytes(0));
  } catch (...) {
    sqlite3_close(db);
    throw;
  }
  sqlite3_close(db);
  std::vector<std::string> missing;
  for (const TableSchema& table : kTables)
    if (!present.count(table.name)) missing.push_back(table.name);
  return missing;
}

CaseStore::~CaseStore() {
  try {
    if (creating_.joinable()) creating_.join();
    if (!creation_error_) Close();
  } catch (...) {
  }
  if (db_) sqlite3_close(db_);
}

void CaseStore::Close() {
  WaitUntilReady();
  if (!db_) return;
  if (!writing_) {
    // Nothing was written through this connection (a refused --resume): no checkpoint and no
    // change of journal mode, so the database and its log stay byte for byte as found.
    sqlite3_db_config(db_, SQLITE_DBCONFIG_NO_CKPT_ON_CLOSE, 1, nullptr);
    sqlite3_close(db_);
    db_ = nullptr;
    return;
  }
  Commit();
  // The checkpoint syncs the log and then the database file: after it the file alone holds
  // every case durably, so it may be linked into results/. A reader still holding the log
  // after the busy timeout would leave cases only in the log: refuse rather than link.
  int log_frames = 0;
  int checkpointed = 0;
  const int status = sqlite3_wal_checkpoint_v2(db_, nullptr, SQLITE_CHECKPOINT_TRUNCATE, &log_frames, &checkpointed);
  if (status != SQLITE_OK) {
    const std::string message = sqlite3_errmsg(db_);
    throw CaseStoreError(file_, "the final checkpoint failed: " + message, "");
  }
  // Back to a rollback journal: a finished cases.sqlite in WAL mode made every reader
  // create -wal and -shm files beside it, and a reader without write permission failed
  // with "attempt to write a readonly database". A reopened store sets WAL again.
  char* error = nullptr;
  if (sqlite3_exec(db_, "PRAGMA journal_mode=DELETE", nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw CaseStoreError(file_, "cannot leave WAL mode: " + message, "PRAGMA journal_mode=DELETE");
  }
  sqlite3_close(db_);
  db_ = nullptr;
}

void CaseStore::BeginWriting() {
  if (writing_) return;
  // WAL: readers do not block the writer. Switching a database in rollback-journal mode
  // (a finished cases.sqlite, a stopped run's) rewrites its header, so only a run that is
  // about to write switches.
  Execute("PRAGMA journal_mode=WAL");
  writing_ = true;
}

void CaseStore::Execute(const std::string& sql) const {
  char* error = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &error) != SQLITE_OK) {
    const std::string message = error ? error : "unknown error";
    sqlite3_free(error);
    throw CaseStoreError(file_, message, sql);
  }
}

void CaseStore::WriteStudy(const StudyInfo& study) {
  WaitUntilReady();
  BeginWriting();
  Commit();
  Execute("BEGIN");
  Execute(kCreateChecksumTable);  // every case appended from now on gets its checksum
  Execute("DELETE FROM study");
  Statement insert(db_, "INSERT INTO study VALUES (?, ?, ?, ?, ?, ?)");
  insert.Bind(1, study.study_file);
  insert.Bind(2, study.study_text);
  insert.Bind(3, Fnv1a64Hex(study.study_text));
  insert.Bind(4, study.clutchopt_version);
  insert.Bind(5, study.parameters_json);
  insert.Bind(6, UtcNow());
  insert.Step();
  Execute("COMMIT");
}

std::map<std::string, std::string> CaseStore::SectionSignatures() const {
  WaitUntilReady();
  std::map<std::string, std::string> signatures;
  Statement select(db_, "SELECT section, signature FROM sections");
  while (select.Step()) signatures[select.Bytes(0)] = select.Text(1);  // names byte for byte
  return signatures;
}

void CaseStore::AddSection(const SectionInfo& section) {
  WaitUntilReady();
  BeginWriting();
  Commit();
  std::set<std::string> existing;
  {
    Statement info(db_, "PRAGMA table_info(cases)");
    while (info.Step()) existing.insert(info.Text(1));
  }
  std::set<std::string> own;
  for (const auto* list : {&section.input_columns, &section.output_columns})
    for (const auto& column : *list) {
      for (const char* fixed : kFixedColumns)
        if (column == fixed)
          throw std::logic_error("section " + section.section + ": column '" + column + "' is reserved by the engine");
      if (!own.insert(column).second)
        throw std::logic_error("section " + section.section + ": column '" + column + "' appears twice");
    }
  Execute("BEGIN");
  try {
    for (const auto* list : {&section.input_columns, &section.output_columns})  // in the kind's CSV order
      for (const auto& column : *list)
        if (!existing.count(column)) Execute("ALTER TABLE cases ADD COLUMN " + QuoteIdentifier(column) + " REAL");
    Statement put(db_, "INSERT OR REPLACE INTO sections VALUES (?, ?, ?, ?, ?)");
    put.Bind(1, section.section);
    put.Bind(2, section.kind);
    put.Bind(3, static_cast<std::int64_t>(section.position));
    put.Bind(4, section.case_count);
    put.Bind(5, section.signature);
    put.Step();
    Statement drop(db_, "DELETE FROM columns WHERE section = ?");
    drop.Bind(1, section.section);
    drop.Step();
    Statement column_row(db_, "INSERT INTO columns VALUES (?, ?, ?, ?)");
    std::int64_t position = 0;
    for (const auto& [list, role] : {std::pair{&section.input_columns, "input"}, {&section.output_columns, "output"}})
      for (const auto& column : *list) {
        column_row.Reset();
        column_row.Bind(1, section.section);
        column_row.Bind(2, column);
        column_row.Bind(3, std::string(role));
        column_row.Bind(4, ++position);
        column_row.Step();
      }
    Execute("COMMIT");
  } catch (...) {
    Execute("ROLLBACK");
    throw;
  }
  sections_[section.section] = section;
}

std::vector<std::int64_t> CaseStore::RecordedIds(const std::string& section) const {
  WaitUntilReady();
  std::vector<std::int64_t> ids;
  Statement select(db_, "SELECT case_id FROM cases WHERE section = ? ORDER BY case_id");
  select.Bind(1, section);
  while (select.Step()) ids.push_back(select.Integer(0));
  return ids;
}

std::int64_t CaseStore::CaseRowCount() const {
  WaitUntilReady();
  Statement select(db_, "SELECT count(*) FROM cases");
  select.Step();
  return select.Integer(0);
}

std::optional<ImpossibleRow> CaseStore::FirstForeignSchemaObject(const std::vector<SectionInfo>& sections) const {
  // The schema clutchopt creates (kTables, AddSection): its four tables, the indexes SQLite
  // makes for their primary keys, and REAL columns of the study's sections added to `cases`.
  // Anything else (a trigger rewriting new cases, a view, an index, a column of no section)
  // was not written by clutchopt and may change what a resumed run records.
  const std::set<std::string> indexes = {"sqlite_autoindex_sections_1", "sqlite_autoindex_columns_1",
                                         "sqlite_autoindex_cases_1", "sqlite_autoindex_case_checksums_1"};
  const auto printable = [](const std::string& text) {
    std::string shown;
    for (const char c : text) {
      const auto byte = static_cast<unsigned char>(c);
      if (byte < 0x20 || byte == 0x7f) {
        char escaped[8];
        std::snprintf(escaped, sizeof escaped, "\\x%02x", byte);
        shown += escaped;
      } else {
        shown += c;
      }
    }
    return shown;
  };
  {
    Statement select(db_, "SELECT type, name, tbl_name FROM sqlite_master ORDER BY rowid");
    while (select.Step()) {
      const std::string type = select.Bytes(0), name = select.Bytes(1), table = select.Bytes(2);
      const bool own_table = type == "table" && name == table &&
                             (name == kChecksumTable || std::any_of(std::begin(kTables), std::end(kTables),
                                                                    [&](const TableSchema& t) { return name == t.name; }));
      const bool own_index = type == "index" && indexes.count(name) && name == "sqlite_autoindex_" + table + "_1";
      if (!own_table && !own_index)
        return ImpossibleRow{printable(type) + " '" + printable(name) + "' on table " + printable(table), "",
                             "an object clutchopt does not create"};
    }
  }
  // Each table's columns: names and declared types as created; `cases` then only REAL columns
  // of the study's sections.
  struct Column {
    const char* name;
    const char* type;
  };
  const std::vector<std::pair<const char*, std::vector<Column>>> expected = {
      {"study", {{"study_file", "TEXT"}, {"study_text", "TEXT"}, {"study_hash_fnv1a64", "TEXT"},
                 {"clutchopt_version", "TEXT"}, {"parameters_json", "TEXT"}, {"written_utc", "TEXT"}}},
      {"sections", {{"section", "TEXT"}, {"kind", "TEXT"}, {"position", "INTEGER"}, {"case_count", "INTEGER"},
                    {"signature", "TEXT"}}},
      {"columns", {{"section", "TEXT"}, {"column_name", "TEXT"}, {"role", "TEXT"}, {"position", "INTEGER"}}},
      {"cases", {{"section", "TEXT"}, {"case_id", "INTEGER"}, {"status", "TEXT"}, {"error", "TEXT"},
                 {"seconds", "REAL"}, {"worker", "TEXT"}}},
      {kChecksumTable, {{"section", "TEXT"}, {"case_id", "INTEGER"}, {"checksum", "TEXT"}}},
  };
  std::set<std::string> section_columns;
  for (const SectionInfo& info : sections)
    for (const auto* list : {&info.input_columns, &info.output_columns}) section_columns.insert(list->begin(), list->end());
  for (const auto& [table, columns] : expected) {
    Statement info(db_, std::string("PRAGMA table_info(") + table + ")");
    std::size_t index = 0;
    while (info.Step()) {
      const std::string name = info.Bytes(1), type = info.Bytes(2);
      const bool fixed = index < columns.size();
      const bool fits = fixed ? name == columns[index].name && type == columns[index].type
                              : std::string(table) == "cases" && section_columns.count(name) && type == "REAL";
      if (!fits)
        return ImpossibleRow{std::string("column '") + printable(name) + "' (declared type '" + printable(type) +
                                 "') of table " + table,
                             "",
                             fixed ? std::string("not the column clutchopt creates there (") + columns[index].name + " " +
                                         columns[index].type + ")"
                                   : "a column clutchopt does not create"};
      ++index;
    }
    if (index == 0 && std::string(table) == kChecksumTable) continue;  // not created yet (a finished database)
    if (index < columns.size())
      return ImpossibleRow{std::string("column '") + columns[index].name + "' of table " + table, "",
                           "missing from the table (clutchopt creates it)"};
  }
  return std::nullopt;
}

std::optional<ImpossibleRow> CaseStore::FirstImpossibleRow(const std::vector<SectionInfo>& sections,
                                                           const std::map<std::string, std::string>& recorded) const {
  WaitUntilReady();
  if (auto foreign = FirstForeignSchemaObject(sections)) return foreign;
  std::set<std::string> existing;
  {
    Statement info(db_, "PRAGMA table_info(cases)");
    while (info.Step()) existing.insert(info.Text(1));
  }
  // Rows of sections the study does not have (or whose signature is not recorded), compared
  // byte for byte: a name with a NUL in it ('quasi_static' NUL 'x') or stored as a blob is
  // not the section of that name (its rows went into the final database untouched).
  const auto known = [&](const std::string& section) {
    return std::any_of(sections.begin(), sections.end(), [&](const SectionInfo& s) { return s.section == section; });
  };
  {
    Statement select(db_, "SELECT section, typeof(section), min(case_id) FROM cases GROUP BY section ORDER BY section");
    while (select.Step()) {
      const std::string section = select.Bytes(0);
      if (select.Text(1) != "text" || !known(section))
        return ImpossibleRow{section, select.Text(2), "a section this study does not have"};
      if (!recorded.count(section)) return ImpossibleRow{section, select.Text(2), "its section has no recorded signature"};
    }
  }
  // The same for the rows that describe the sections: clutchopt writes only names of the
  // study's sections there, as text without a NUL.
  for (const char* table : {"sections", "columns"}) {
    Statement select(db_, std::string("SELECT section, typeof(section) FROM ") + table +
                              " WHERE typeof(section) != 'text' OR instr(CAST(section AS BLOB), x'00') > 0 LIMIT 1");
    if (select.Step())
      return ImpossibleRow{select.Bytes(0), "(none)", std::string("a row of the ") + table + " table naming a section "
                           "this study does not have"};
  }
  // The sections rows: clutchopt records each section's case count as the study gives it.
  for (const SectionInfo& info : sections) {
    Statement count(db_, "SELECT typeof(case_count), case_count FROM sections WHERE section = ?");
    count.Bind(1, info.section);
    if (count.Step() && (count.Text(0) != "integer" || count.Integer(1) != info.case_count))
      return ImpossibleRow{info.section, "(none)", "the sections table records case_count " +
                           (count.Text(0) == "integer" ? count.Text(1) : "of type " + count.Text(0)) + ", not " +
                           std::to_string(info.case_count) + ", the number of cases this study gives the section"};
  }
  // What a column of a row holds: 0 a finite number, 1 NULL, 2 not a number (text, a blob),
  // 3 an infinity. The engine writes a finite number into every input (NULL only when a failed
  // case's inputs could not be computed) and every output of a done case; SQLite stores NaN
  // as NULL, so NULL in a done case is a value no case computed.
  const auto kind = [](const std::string& column) {
    const std::string c = QuoteIdentifier(column);
    return "(CASE WHEN typeof(" + c + ") = 'null' THEN 1 WHEN typeof(" + c + ") NOT IN ('integer', 'real') THEN 2 WHEN " + c +
           " IN (9e999, -9e999) THEN 3 ELSE 0 END)";
  };
  for (const SectionInfo& info : sections) {
    // One query for the section's first impossible row; which rule it breaks is told below.
    std::vector<std::string> outputs, inputs;
    bool output_missing = false;
    for (const auto& column : info.output_columns) {
      if (existing.count(column)) outputs.push_back(column);
      else output_missing = true;
    }
    for (const auto& column : info.input_columns)
      if (existing.count(column)) inputs.push_back(column);
    std::string done_bad = output_missing ? "1" : "0";
    for (const auto& column : outputs) done_bad += " OR " + kind(column) + " != 0";
    for (const auto& column : inputs) done_bad += " OR " + kind(column) + " = 1";
    std::string input_bad = "0";
    for (const auto& column : inputs) input_bad += " OR " + kind(column) + " >= 2";
    std::string columns = "case_id, typeof(case_id), status";
    for (const auto& column : outputs) columns += ", " + kind(column);
    for (const auto& column : inputs) columns += ", " + kind(column);
    Statement select(db_, "SELECT " + columns + " FROM cases WHERE section = ?1 AND (typeof(case_id) != 'integer' OR case_id < 0 OR "
                          "case_id >= ?2 OR status IS NULL OR status NOT IN ('done', 'failed') OR (status = 'done' AND (" + done_bad +
                          ")) OR " + input_bad + ") ORDER BY case_id LIMIT 1");
    select.Bind(1, info.section);
    select.Bind(2, info.case_count);
    if (select.Step()) {
      ImpossibleRow row{info.section, select.Text(0), ""};
      const std::string range = "0 .. " + std::to_string(info.case_count - 1);
      const bool done = select.Text(2) == "done";
      const auto holds = [](std::int64_t what) {
        return what == 1 ? "NULL" : what == 2 ? "no number" : "an infinity, not a finite number";
      };
      if (select.Text(1) != "integer") {
        row.case_id = "'" + select.Text(0) + "'";
        row.why = "the case id is not an integer (allowed: " + range + ")";
      } else if (select.Integer(0) < 0 || select.Integer(0) >= info.case_count) {
        row.why = "outside the section's cases " + range;
      } else if (!done && select.Text(2) != "failed") {
        row.why = "status '" + select.Text(2) + "' (allowed: done, failed)";
      } else {
        int index = 3;
        for (const auto& column : outputs) {
          const std::int64_t what = select.Integer(index++);
          if (what != 0 && done && row.why.empty())
            row.why = what == 3 ? "a done case whose output column " + column + " holds an infinity, not a finite number"
                                : "a done case without a number in its output column " + column + " (" + holds(what) + ")";
        }
        for (const auto& column : inputs) {
          const std::int64_t what = select.Integer(index++);
          if (row.why.empty() && (what >= 2 || (what == 1 && done)))
            row.why = std::string(done ? "a done case whose" : "a failed case whose") + " input column " + column + " holds " +
                      holds(what);
        }
        if (row.why.empty()) row.why = "a done case, but the output columns of its section are missing from the cases table";
      }
      return row;
    }
    // The engine's own columns of a done case: no error text, the seconds it took (a finite
    // number >= 0), the worker's name as text without control characters.
    {
      Statement fixed(db_, "SELECT case_id, typeof(error), length(CAST(error AS BLOB)), typeof(seconds), seconds, "
                           "typeof(worker), CAST(worker AS BLOB) FROM cases WHERE section = ? AND status = 'done' "
                           "ORDER BY case_id");
      fixed.Bind(1, info.section);
      while (fixed.Step()) {
        std::string why;
        const std::string error_type = fixed.Text(1), seconds_type = fixed.Text(3), worker_type = fixed.Text(5);
        if (error_type != "null" && !(error_type == "text" && fixed.Integer(2) == 0))
          why = "a done case with an error text (column error holds " +
                (error_type == "text" ? std::string("text") : "a value of type " + error_type) + "; allowed: NULL or empty)";
        else if (seconds_type != "integer" && seconds_type != "real")
          why = "a done case whose column seconds holds " + (seconds_type == "null" ? std::string("NULL") : "no number") +
                " (allowed: a finite number >= 0)";
        else if (!std::isfinite(fixed.Real(4)) || fixed.Real(4) < 0)
          why = "a done case whose column seconds holds " + std::string(std::isfinite(fixed.Real(4)) ? "a negative number" : "an infinity") +
                " (allowed: a finite number >= 0)";
        else if (worker_type != "text")
          why = "a done case whose column worker holds " + (worker_type == "null" ? std::string("NULL") : "no text") +
                " (allowed: text without control characters)";
        else {
          const std::string worker = fixed.Bytes(6);
          if (std::any_of(worker.begin(), worker.end(), [](char c) {
                const auto byte = static_cast<unsigned char>(c);
                return byte < 0x20 || byte == 0x7f;
              }))
            why = "a done case whose column worker holds a control character (allowed: text without control characters)";
        }
        if (!why.empty()) return ImpossibleRow{info.section, fixed.Text(0), why};
      }
    }
    Statement twice(db_, "SELECT case_id FROM cases WHERE section = ? GROUP BY case_id HAVING count(*) > 1 ORDER BY case_id LIMIT 1");
    twice.Bind(1, info.section);
    if (twice.Step()) return ImpossibleRow{info.section, twice.Text(0), "recorded more than once"};
  }
  return std::nullopt;
}

void CaseStore::Append(const std::string& section, const std::vector<CaseRecord>& records) {
  WaitUntilReady();
  if (records.empty()) return;
  const auto found = sections_.find(section);
  if (found == sections_.end()) throw std::logic_error("CaseStore::Append: section " + section + " was not added");
  const SectionInfo& info = found->second;
  std::string names;
  std::string marks;
  for (const char* fixed : kFixedColumns) {
    names += (names.empty() ? "" : ", ") + std::string(fixed);
    marks += marks.empty() ? "?" : ", ?";
  }
  for (const auto* list : {&info.input_columns, &info.output_columns})
    for (const auto& column : *list) {
      names += ", " + QuoteIdentifier(column);
      marks += ", ?";
    }
  BeginWriting();
  Statement insert(db_, "INSERT INTO cases (" + names + ") VALUES (" + marks + ")");
  if (!in_transaction_) {
    Execute("BEGIN");
    in_transaction_ = true;
  }
  Execute(kCreateChecksumTable);  // in the transaction: a no-op once it exists (WriteStudy)
  Statement checksum(db_, "INSERT OR REPLACE INTO case_checksums VALUES (?, ?, ?)");
  appended_.insert(section);
  try {
    for (const CaseRecord& record : records) {
      insert.Reset();
      insert.Bind(1, section);
      insert.Bind(2, record.id);
      insert.Bind(3, std::string(record.done ? "done" : "failed"));
      if (record.done)
        insert.BindNull(4);
      else
        insert.Bind(4, record.error);
      insert.Bind(5, record.seconds);
      insert.Bind(6, record.worker);
      int index = 7;
      // Values missing from a record (a failed case's outputs) stay NULL; SQLite stores NaN as NULL.
      for (std::size_t k = 0; k < info.input_columns.size(); ++k, ++index)
        if (k < record.inputs.size()) insert.Bind(index, record.inputs[k]);
      for (std::size_t k = 0; k < info.output_columns.size(); ++k, ++index)
        if (record.done && k < record.outputs.size()) insert.Bind(index, record.outputs[k]);
      insert.Step();
      checksum.Reset();
      checksum.Bind(1, section);
      checksum.Bind(2, record.id);
      checksum.Bind(3, CaseChecksum(section, AsStored(info, record)));
      checksum.Step();
    }
  } catch (...) {
    in_transaction_ = false;
    Execute("ROLLBACK");
    throw;
  }
}

std::optional<ImpossibleRow> CaseStore::FirstChangedCase(const std::vector<SectionInfo>& sections) {
  WaitUntilReady();
  if (!had_checksums_) {
    // Rows without the table cannot be verified: a finished cases.sqlite of a clutchopt that
    // dropped its checksums there (before 2026-12-25), a work database of one that kept none,
    // or a table deleted by hand (which made edited rows look like such a database). Taking
    // them as they are put edited values into the products with exit 0.
    if (const std::int64_t rows = CaseRowCount(); rows > 0)
      return ImpossibleRow{"the database has no case_checksums table", "",
                           "none of its " + std::to_string(rows) + " recorded case(s) can be verified (a finished "
                           "cases.sqlite written by a clutchopt before 2026-12-25 carries no checksums; or the table was "
                           "deleted)",
                           "clutchopt continues only from cases whose checksums it can check"};
    // Nothing recorded yet (a run killed before its first case): every case is checked from
    // now on (WriteStudy creates the table; created here, a refused --resume would write).
    had_checksums_ = true;
    return std::nullopt;
  }
  for (const SectionInfo& info : sections) {
    std::map<std::int64_t, std::string> recorded;
    {
      Statement select(db_, "SELECT case_id, checksum FROM case_checksums WHERE section = ?");
      select.Bind(1, info.section);
      while (select.Step()) recorded[select.Integer(0)] = select.Bytes(1);
    }
    std::optional<ImpossibleRow> changed;
    ForEachOf(info, [&](const CaseRecord& record) {
      if (changed) return;
      const auto found = recorded.find(record.id);
      const std::string kind = record.done ? "a done case" : "a failed case";
      if (found == recorded.end())
        changed = ImpossibleRow{info.section, std::to_string(record.id),
                                kind + " without a checksum in the case_checksums table (clutchopt records one with every case)"};
      else if (found->second != CaseChecksum(info.section, record))
        changed = ImpossibleRow{info.section, std::to_string(record.id),
                                kind + " whose inputs, outputs or error were changed after it was written (the checksum "
                                       "recorded with it in case_checksums does not match the row)"};
    });
    if (changed) return changed;
  }
  return std::nullopt;
}

void CaseStore::Commit() {
  WaitUntilReady();
  if (!in_transaction_) return;
  in_transaction_ = false;
  try {
    Execute("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::vector<CaseRecord> CaseStore::Read(const std::string& section) const {
  std::vector<CaseRecord> records;
  ForEach(section, [&](const CaseRecord& record) { records.push_back(record); });
  return records;
}

void CaseStore::ForEach(const std::string& section, const std::function<void(const CaseRecord&)>& visit) const {
  // Only this store writes the cases of a database it created (the work folder is its own).
  if (created_ && !appended_.count(section)) return;
  WaitUntilReady();
  const auto found = sections_.find(section);
  if (found == sections_.end()) throw std::logic_error("CaseStore::ForEach: section " + section + " was not added");
  ForEachOf(found->second, visit);
}

void CaseStore::ForEachOf(const SectionInfo& info, const std::function<void(const CaseRecord&)>& visit) const {
  WaitUntilReady();
  std::string names = "case_id, status, error, seconds, worker";
  for (const auto* list : {&info.input_columns, &info.output_columns})
    for (const auto& column : *list) names += ", " + QuoteIdentifier(column);
  Statement select(db_, "SELECT " + names + " FROM cases WHERE section = ? ORDER BY case_id");
  select.Bind(1, info.section);
  const int inputs = static_cast<int>(info.input_columns.size());
  const int outputs = static_cast<int>(info.output_columns.size());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CaseRecord record;  // one record reused for every row: no allocation once its vectors have grown
  while (select.Step()) {
    record.id = select.Integer(0);
    record.done = select.Text(1) == "done";
    record.error = select.Text(2);
    record.seconds = select.Real(3);
    record.worker = select.Text(4);
    record.inputs.clear();
    record.outputs.clear();
    for (int k = 0; k < inputs; ++k) record.inputs.push_back(select.IsNull(5 + k) ? nan : select.Real(5 + k));
    if (record.done)
      for (int k = 0; k < outputs; ++k)
        record.outputs.push_back(select.IsNull(5 + inputs + k) ? nan : select.Real(5 + inputs + k));
    visit(record);
  }
}

std::int64_t CaseStore::FailedCount(const std::string& section) const {
  WaitUntilReady();
  Statement select(db_, "SELECT count(*) FROM cases WHERE section = ? AND status != 'done'");
  select.Bind(1, section);
  select.Step();
  return select.Integer(0);
}

CaseRecord AsStored(const SectionInfo& section, CaseRecord record) {
  // A REAL column: NaN is stored as NULL (read as the quiet NaN); an integral value as an
  // integer, so -0.0 comes back as 0.0; every other double comes back bit for bit.
  const auto stored = [](double value) {
    if (std::isnan(value)) return std::numeric_limits<double>::quiet_NaN();
    return value == 0.0 ? 0.0 : value;
  };
  // TEXT: read back up to the first NUL.
  const auto text = [](std::string value) {
    value.resize(std::char_traits<char>::length(value.c_str()));
    return value;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  record.inputs.resize(section.input_columns.size(), nan);
  for (double& value : record.inputs) value = stored(value);
  if (record.done) {
    record.outputs.resize(section.output_columns.size(), nan);
    for (double& value : record.outputs) value = stored(value);
    record.error.clear();
  } else {
    record.outputs.clear();
    record.error = text(std::move(record.error));
  }
  record.seconds = std::isnan(record.seconds) ? 0.0 : stored(record.seconds);  // Read(): NULL as 0
  record.worker = text(std::move(record.worker));
  return record;
}

}  // namespace clutchopt::engine
