// The case database, cases.sqlite (SQLite 3, WAL mode while a run writes it, a rollback
// journal once finished: Close). Schema:
//   study(study_file, study_text, study_hash_fnv1a64, clutchopt_version, parameters_json, written_utc)
//       one row: the study as last run (the text and hash of its file, resolved parameters)
//   sections(section PRIMARY KEY, kind, position, case_count, signature)
//       one row per many-case section; `signature` decides whether --resume may continue it
//   columns(section, column_name, role 'input'|'output', position)
//       which columns of `cases` belong to which section, in the kind's CSV order
//   cases(section, case_id, status 'done'|'failed', error, seconds, worker, <input and output
//         columns, REAL, named like the kind's CSV columns with units>, PRIMARY KEY(section, case_id))
//       one table for every section: the union of the sections' columns, NULL where a section
//       has no such column (and for the outputs of a failed case).
//   case_checksums(section, case_id, checksum, PRIMARY KEY(section, case_id))
//       one row per row of `cases` (studies/engine/case_checksum.hpp), in the work database
//       and the finished one alike: --resume from either refuses a row that does not match.
// A CaseStore is used from one thread only (the engine's main thread on rank 0); a store
// created in the background (CreateNew) lends its connection to its creating thread until the
// creation is done, and every method but Ready() first waits for that.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/engine/record_stream.hpp"

struct sqlite3;

namespace clutchopt::engine {

/// The study as a whole, for the `study` table.
struct StudyInfo {
  std::string study_file;
  std::string study_text;
  std::string clutchopt_version;
  std::string parameters_json;
};

/// One many-case section, for the `sections` and `columns` tables.
struct SectionInfo {
  std::string section;  ///< the section's folder name, unique in the study
  std::string kind;     ///< e.g. "doe"
  int position = 0;     ///< 1-based, among the study's sections in file order
  std::int64_t case_count = 0;
  std::string signature;
  std::vector<std::string> input_columns;
  std::vector<std::string> output_columns;
};

/// A failure of the case database: what() names the file, SQLite's text and what to do
/// (the committed cases stay: --resume, or --restart to discard them); `reason` is SQLite's
/// text alone ("file is not a database"), for messages that say more themselves.
class CaseStoreError : public std::runtime_error {
 public:
  CaseStoreError(const std::filesystem::path& file, const std::string& reason, const std::string& statement);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// A row of `cases` that no case of the study can have written (FirstImpossibleRow).
struct ImpossibleRow {
  std::string section;
  std::string case_id;  ///< as stored ("17", "'abc'"); empty: `section` names a schema object
                        ///< clutchopt does not create, e.g. "trigger 'evil' on table cases"
  std::string why;      ///< e.g. "outside the section's cases 0 .. 15"
  /// What follows `why` in the refusal; empty: "no case of this study can have written it"
  /// (for a schema object: "no run of clutchopt creates it"), "so the recorded cases cannot be trusted".
  std::string consequence = {};
};

class CaseStore {
 public:
  /// Opens (creating if absent) the database at `file` and its tables.
  explicit CaseStore(const std::filesystem::path& file);
  /// Creates a new database at `file` (which must not exist) on a thread of its own, then runs
  /// `prepare` on it there (the study row, the sections), so that the ~10-30 ms of mostly
  /// fsync waits overlap the first cases. Ready() tells without waiting whether it is done;
  /// every other method waits for it and rethrows what the creation threw. Not what the
  /// engine uses (StudyDatabase::Prepare creates the database before the first case): at rest
  /// this made a jobs-1 run 1.28-1.38 x slower in 5 of 9 runs, cause not found
  /// (docs/engine.md); kept for bench_engine's comparison (store:1).
  static std::unique_ptr<CaseStore> CreateNew(const std::filesystem::path& file,
                                              std::function<void(CaseStore&)> prepare);
  ~CaseStore();
  CaseStore(const CaseStore&) = delete;
  CaseStore& operator=(const CaseStore&) = delete;

  /// False while a database of CreateNew is still being created (never waits).
  bool Ready() const;

  /// Replaces the one row of `study`.
  void WriteStudy(const StudyInfo& study);
  /// The section names recorded, with their signatures.
  std::map<std::string, std::string> SectionSignatures() const;
  /// Records a section (idempotent for the same info) and adds its missing columns to `cases`.
  void AddSection(const SectionInfo& section);
  /// The case ids of `section` already recorded, ascending.
  std::vector<std::int64_t> RecordedIds(const std::string& section) const;
  /// Number of rows of `cases` (all sections).
  std::int64_t CaseRowCount() const;
  /// The first row of `cases` that none of `sections` (the study's many-case sections, with
  /// `recorded` the sections recorded with a signature) can have written: a section not among
  /// them or without a recorded signature, a case id that is not an integer in 0 ..
  /// case_count - 1 or recorded twice, a status other than done/failed, a done case without a
  /// number in each output column (or an output column missing), an input that is not a
  /// number, a done case with an error text, seconds that are not a finite number >= 0 or a
  /// worker that is not text without control characters, a sections row whose case_count is
  /// not the study's; before any row, a schema object clutchopt does not create
  /// (FirstForeignSchemaObject); nothing when every row could be the engine's.
  std::optional<ImpossibleRow> FirstImpossibleRow(const std::vector<SectionInfo>& sections,
                                                  const std::map<std::string, std::string>& recorded) const;
  /// The first entry of sqlite_master other than clutchopt's four tables and their primary-key
  /// indexes (a trigger, view, index, table), or column whose name or declared type is not the
  /// one clutchopt creates (in `cases`, past the fixed columns: a REAL column of one of
  /// `sections`); nothing when the schema is clutchopt's.
  std::optional<ImpossibleRow> FirstForeignSchemaObject(const std::vector<SectionInfo>& sections) const;
  /// The first recorded case of `sections` whose row no longer has the checksum recorded
  /// with it (CaseChecksum: its inputs, outputs, status or error were edited after the case
  /// was written), or that has none; nothing when all match. A database whose cases rows
  /// exist but that has no case_checksums table (a finished cases.sqlite of a clutchopt that
  /// dropped it there, before 2026-12-25, or one whose table was deleted) cannot be verified:
  /// answered with an ImpossibleRow naming the table (case_id empty). A database without rows
  /// and without the table (killed before its first case) gets the table now.
  std::optional<ImpossibleRow> FirstChangedCase(const std::vector<SectionInfo>& sections);
  /// Inserts finished cases of an added section into the open transaction (beginning one if
  /// none is open); they are committed, and visible to readers, by the next Commit().
  void Append(const std::string& section, const std::vector<CaseRecord>& records);
  /// Commits the open transaction, if any.
  void Commit();
  /// Every recorded case of `section`, ordered by case id. On a database this store created,
  /// a section into which nothing was appended is answered at once ({}, without waiting).
  std::vector<CaseRecord> Read(const std::string& section) const;
  /// As Read, one record at a time: `visit` sees each recorded case of `section` by id (the
  /// record lives only for the call), so that 10^6 cases are never all in memory.
  void ForEach(const std::string& section, const std::function<void(const CaseRecord&)>& visit) const;
  /// As ForEach, for a section described by `info` that need not have been added (yet): the
  /// rows of a recorded run, before Prepare writes into it.
  void ForEachOf(const SectionInfo& info, const std::function<void(const CaseRecord&)>& visit) const;
  /// Number of recorded cases of `section` that failed.
  std::int64_t FailedCount(const std::string& section) const;
  /// Commits, checkpoints the write-ahead log into the database file (synced: the file alone
  /// then holds every case) and closes it (idempotent). Throws when the checkpoint cannot
  /// complete (a reader holding the log for longer than the busy timeout).
  void Close();

  const std::filesystem::path& file() const { return file_; }

 private:
  struct Deferred {};
  CaseStore(const std::filesystem::path& file, Deferred);
  void Open();
  /// Joins the creating thread, if any, and rethrows what it threw.
  void WaitUntilReady() const;
  void Execute(const std::string& sql) const;
  /// Puts the database into write-ahead-log mode before the first write through this store.
  void BeginWriting();

  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  std::map<std::string, SectionInfo> sections_;
  bool in_transaction_ = false;
  bool writing_ = false;                  ///< something was (about to be) written through this connection
  bool created_ = false;                  ///< the file was created by this store (CreateNew)
  bool had_checksums_ = true;             ///< the case_checksums table existed when the file was opened
  std::set<std::string> appended_;        ///< sections appended to through this store
  mutable std::thread creating_;          ///< CreateNew's thread until joined
  mutable std::exception_ptr creation_error_;
  std::atomic<bool> ready_{true};
};

/// The recorded cases of one section of a store, streamed from the database on each pass
/// (CaseStore::ForEach); the store must outlive it.
class StoredRecords final : public RecordStream {
 public:
  StoredRecords(const CaseStore& store, std::string section) : store_(store), section_(std::move(section)) {}
  void ForEach(const std::function<void(const CaseRecord&)>& visit) const override { store_.ForEach(section_, visit); }

 private:
  const CaseStore& store_;
  std::string section_;
};

/// `record` as Read() returns it once stored: one input per input column (NaN for a missing
/// or NaN value), the outputs of a done case likewise and none for a failed one, -0.0 as 0.0
/// (SQLite stores an integral REAL as an integer), NaN as the quiet NaN (stored as NULL), texts
/// up to a NUL, no error text for a done case. The engine hands these to the products, so
/// a run's products equal those of a resumed run, which reads earlier cases from the file.
CaseRecord AsStored(const SectionInfo& section, CaseRecord record);

/// An SQL identifier in double quotes ("force_N"), with inner quotes doubled.
std::string QuoteIdentifier(const std::string& name);

/// Creates the empty case database `file` (absent) so that `file` never exists empty: SQLite
/// creates a file of 0 bytes and writes its first page a moment later, and a run killed in
/// between left a 0-byte cases.sqlite that cannot be told from a truncated one. The file is
/// made as FILE.new (leftovers of a killed creation removed first), switched to WAL (its
/// first page written and synced), closed and renamed to `file`. CaseStoreError on failure.
void CreateDatabaseFile(const std::filesystem::path& file);

/// The tables of a case database (study, sections, columns, cases) that `file` lacks; empty
/// when it has them all. CreateDatabaseFile puts a database in place only with every table,
/// so a valid SQLite file without them (`sqlite3 f 'pragma user_version=1'`, or its tables
/// dropped) is damage, not an empty run. CaseStoreError when it cannot be read.
std::vector<std::string> MissingCaseTables(const std::filesystem::path& file);

}  // namespace clutchopt::engine
