// The case database, cases.sqlite (SQLite 3, WAL mode). Schema:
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
// A CaseStore is used from one thread only (the engine's main thread on rank 0).
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"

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

class CaseStore {
 public:
  /// Opens (creating if absent) the database at `file` and its tables.
  explicit CaseStore(const std::filesystem::path& file);
  ~CaseStore();
  CaseStore(const CaseStore&) = delete;
  CaseStore& operator=(const CaseStore&) = delete;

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
  /// Inserts finished cases of an added section in one transaction.
  void Insert(const std::string& section, const std::vector<CaseRecord>& records);
  /// Every recorded case of `section`, ordered by case id.
  std::vector<CaseRecord> Read(const std::string& section) const;
  /// Checkpoints the write-ahead log into the database file and closes it (idempotent).
  void Close();

  const std::filesystem::path& file() const { return file_; }

 private:
  void Execute(const std::string& sql) const;
  [[noreturn]] void Fail(const std::string& what) const;

  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  std::map<std::string, SectionInfo> sections_;
};

/// An SQL identifier in double quotes ("force_N"), with inner quotes doubled.
std::string QuoteIdentifier(const std::string& name);

}  // namespace clutchopt::engine
