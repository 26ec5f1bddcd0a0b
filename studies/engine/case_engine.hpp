// Evaluates the cases of a many-case section on threads of this process and, under MPI, on
// worker ranks; records finished cases in the case store in batches; shows progress.
//
//   CaseEngine engine(&store, &cluster, options);
//   store.AddSection(info);                       // the section's columns and signature
//   records = engine.RunCases(info, index, section, ids);   // a round: any subset of ids
//
// RunCases may be called repeatedly for one section (rounds: generations of an evolutionary
// algorithm, steps of a chain): ids already recorded are not evaluated again. The records
// returned are those of an earlier run read from the store (once per section) and those
// finished here as the store holds them (AsStored), so a resumed run returns what a fresh one
// would. The store may be a new database still being created (CaseStore::CreateNew): the
// finished cases wait in memory until it is ready.
// This process's threads (LocalEvaluation: oneTBB workers) take the next case from one atomic
// counter (PendingCases); worker ranks get chunks of ids from the same counter, whose
// size follows the measured cost of a case (about 0.2 s of work per chunk), so 1000x costlier
// closed-loop cases and cheap quasi-static ones both keep every rank busy.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/engine/case_store.hpp"
#include "studies/engine/cluster.hpp"
#include "studies/engine/progress.hpp"

namespace clutchopt::engine {

struct EngineOptions {
  /// Evaluation threads of this process; 0: std::thread::hardware_concurrency() in a
  /// single process, 1 per rank under MPI (run one rank per core).
  int jobs = 0;
  /// Finished cases are committed at least this often, s.
  double commit_interval_s = 1.0;
  /// Progress lines on `progress_stream`.
  bool progress = true;
  std::FILE* progress_stream = stderr;
};

/// For a `record` of an earlier run: the first input that is not what `section` gives the
/// case now (CaseInputs(record.id), as the store would hold it: NaN as NaN, -0 as 0, every
/// other double exactly), as a row no case of this study can have written; nothing when they
/// all are, or the record failed and CaseInputs(record.id) throws (its inputs could not be
/// computed: NULL is then what the engine wrote). A section makes its cases from (spec, case id) alone, so an
/// input changed in the database would show the outputs of one case beside another's inputs.
std::optional<ImpossibleRow> ChangedRecordedInput(const SectionInfo& info, const CaseSection& section,
                                                  const CaseRecord& record);

/// What RunCases throws for a recorded case whose inputs are not the section's at its round
/// (ChangedRecordedInput); the study runner turns it into a refusal naming the database.
class RecordedInputChanged : public std::runtime_error {
 public:
  explicit RecordedInputChanged(ImpossibleRow row)
      : std::runtime_error("section '" + row.section + "', case id " + row.case_id + ": " + row.why), row_(std::move(row)) {}
  const ImpossibleRow& row() const { return row_; }

 private:
  ImpossibleRow row_;
};

/// Evaluates one case: catches what Evaluate throws and non-finite outputs as failures.
CaseRecord EvaluateCase(const CaseSection& section, std::int64_t id, std::vector<double> inputs,
                        const std::string& worker);
/// The same with the section's OutputColumns() given, for a caller that evaluates many cases
/// of it (a DOE case spent about 2 % of its time building the column names again).
CaseRecord EvaluateCase(const CaseSection& section, const std::vector<std::string>& output_columns, std::int64_t id,
                        std::vector<double> inputs, const std::string& worker);

/// The cases of a section recorded in the store, and how many of them failed.
struct SectionCounts {
  std::int64_t cases = 0;
  std::int64_t failed = 0;
};

class CaseEngine {
 public:
  /// `store` null: records kept in memory (benchmarks); `cluster` null: this process only.
  CaseEngine(CaseStore* store, Cluster* cluster, EngineOptions options);

  /// Evaluates the cases `ids` of `section` not yet recorded, records them and returns the
  /// records of all `ids`, ordered by id. `section_index`: the section's index among the
  /// study's many-case sections (the same on every rank).
  std::vector<CaseRecord> RunCases(const SectionInfo& info, int section_index, const CaseSection& section,
                                   const std::vector<std::int64_t>& ids);
  /// Every case 0 .. CaseCount() - 1, then FinishSection.
  std::vector<CaseRecord> RunAllCases(const SectionInfo& info, int section_index, const CaseSection& section);
  /// Every case 0 .. CaseCount() - 1 not yet recorded, into the store, keeping none in memory
  /// (each record is dropped once appended; an earlier run's are not read back, only their
  /// ids), then FinishSection. For sections of one round (CaseSection's default RunRounds)
  /// whose products read the records from the store (StoredRecords). Needs a store.
  SectionCounts RecordAllCases(const SectionInfo& info, int section_index, const CaseSection& section);
  /// Prints the last progress line of the section's rounds (one line counts all rounds
  /// against CaseCount(); nothing when no round ran or progress is off).
  void FinishSection(const SectionInfo& info);

  /// Cases evaluated by this engine (not those found recorded).
  std::int64_t evaluated() const { return evaluated_; }
  /// Threads used for evaluation on this process.
  int threads() const { return threads_; }

 private:
  /// Evaluates `pending_ids` (of a section with `already` cases recorded, `failed_recorded`
  /// of them failed), appends and commits them; with `keep`, the records as stored go there
  /// too. Returns how many of the evaluated cases failed.
  std::int64_t Evaluate(const SectionInfo& info, int section_index, const CaseSection& section,
                        std::vector<std::int64_t> pending_ids, std::int64_t already, std::int64_t failed_recorded,
                        std::map<std::int64_t, CaseRecord>* keep);

  CaseStore* store_;
  Cluster* cluster_;
  EngineOptions options_;
  int threads_ = 1;
  std::int64_t evaluated_ = 0;
  /// Per section, by id: the records recorded before (read from the store at the section's
  /// first round) and those finished by this engine; with a store, freed by FinishSection.
  std::map<std::string, std::map<std::int64_t, CaseRecord>> records_;
  /// Per section: the done cases read from the store whose inputs were not yet compared with
  /// the section's (ChangedRecordedInput, at the round that asks for them).
  std::map<std::string, std::set<std::int64_t>> recorded_unchecked_;
  struct SectionProgress {
    std::optional<Progress> line;
    std::int64_t done = 0;    ///< cases evaluated in this run, over all rounds so far
    std::int64_t failed = 0;  ///< failed cases of the section, recorded before or now
  };
  std::map<std::string, SectionProgress> progress_;  ///< sections whose rounds are running
};

/// A worker rank's loop: evaluates the chunks rank 0 sends, with `sections` indexed as on
/// rank 0, until rank 0 says stop.
void ServeCases(Cluster& cluster, const std::vector<const CaseSection*>& sections);

}  // namespace clutchopt::engine
