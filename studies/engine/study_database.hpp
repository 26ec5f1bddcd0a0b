// Where a study's case database lives, and how --resume and --restart find it.
//
// While a study runs, cases.sqlite lives in a work folder beside the output folder:
//   results/NAME/            the finished products (replaced atomically at the end)
//   results/.NAME.cases/     cases.sqlite (+ -wal, -shm while open) and a marker file
// so that a kill -9 at any moment leaves every committed case in the work folder and the
// previous results untouched. A new run's database is created before its first case; a
// kill -9 before it is complete leaves a work folder that --resume
// continues like any other (SQLite rolls back or completes the creation, the missing tables
// and rows are written again). At the end the database is checkpointed, closed and hard-linked
// into the staging folder, the staging folder is renamed onto the target, and only then is
// the work folder removed. --resume continues from the work folder, or, when there is none,
// from a copy of a finished target's cases.sqlite (so the products are rewritten from it).
// Without --resume a leftover work folder is refused (nothing is deleted silently);
// --restart deletes it (only when it carries clutchopt's marker) and starts afresh.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"
#include "studies/engine/case_store.hpp"
#include "studies/io/input_error.hpp"

namespace clutchopt::engine {

enum class ResumeMode {
  kFresh,    ///< refuse a leftover work folder
  kResume,   ///< continue the recorded run
  kRestart,  ///< discard a recorded run
};

class StudyDatabase {
 public:
  /// Finds the database of the study whose output folder is `target`: a recorded run (the work
  /// folder, or with --resume a copy of the finished target's) is opened now; for a new run
  /// nothing is written yet (Prepare does). Throws InputError (nothing written or deleted) for
  /// a leftover run without --resume/--restart, or --resume with nothing to resume.
  StudyDatabase(const std::filesystem::path& target, ResumeMode mode);
  /// A copy of a finished target's database that Prepare did not take is removed with its
  /// work folder: a refused --resume leaves nothing that blocks the next run.
  ~StudyDatabase();
  StudyDatabase(const StudyDatabase&) = delete;
  StudyDatabase& operator=(const StudyDatabase&) = delete;

  /// The sections of the recorded run with their signatures; none for a new run.
  std::map<std::string, std::string> RecordedSignatures() const;
  /// Writes the `study` row and the many-case sections: into a recorded run's database, or,
  /// for a new run, into the database it creates in the work folder it creates. A recorded
  /// run is first checked for rows no case of `sections` can have written
  /// (CaseStore::FirstImpossibleRow): InputError naming the database, section and case id,
  /// with the --restart hint; nothing is written then.
  /// `cases`, when given, are the sections' CaseSections (one per entry of `sections`, or
  /// null): a recorded run is then also refused when a done case's inputs are not those its
  /// case id gives (ChangedRecordedInput; for kinds whose inputs are known before the rounds).
  void Prepare(const StudyInfo& study, const std::vector<SectionInfo>& sections,
               const std::vector<const CaseSection*>& cases = {});

  /// The InputError of a refused --resume for `row`, naming the database, with the --restart
  /// hint. After Prepare (a round's recorded case, engine::RecordedInputChanged), a copy of a
  /// finished target's database is removed with its work folder first, as before Prepare.
  InputError Refusal(const ImpossibleRow& row);

  /// The database; after Prepare.
  CaseStore& store();
  /// True when cases were recorded before this run.
  bool resumed() const { return resumed_; }
  const std::filesystem::path& work_folder() const { return work_folder_; }
  /// The database the recorded cases come from, for messages: the work folder's, or with
  /// --resume from a finished target, the target's cases.sqlite.
  const std::filesystem::path& recorded_file() const { return recorded_file_; }

  /// Checkpoints and closes the database (waiting for its creation and the last commit; the
  /// file is synced) and links (or copies) it into `folder` as cases.sqlite.
  void PlaceInto(const std::filesystem::path& folder);
  /// After the output folder is committed: removes the work folder.
  void RemoveWorkFolder();

 private:
  /// Closes the store and removes a copy of a finished target's database with its work folder.
  void Abandon();
  /// "...; discard them with --restart ..." for a refused --resume.
  std::string RestartHint() const;

  std::filesystem::path target_;
  std::filesystem::path work_folder_;
  std::filesystem::path recorded_file_;
  std::unique_ptr<CaseStore> store_;  ///< null for a new run until Prepare
  bool continues_finished_ = false;   ///< Prepare took a copy of a finished target's database
  std::map<std::string, std::string> signatures_;  ///< of the recorded run, read when it is opened
  bool resumed_ = false;
  bool copied_from_finished_ = false;  ///< the work folder holds a copy not yet taken by Prepare
  bool prepared_ = false;              ///< Prepare succeeded: the run goes on (and may write)
  /// The database's -wal and -shm files that did not exist when a recorded run was found;
  /// a refused --resume removes them again (RemoveSidecarsMadeHere).
  std::vector<std::filesystem::path> absent_sidecars_;
  void RemoveSidecarsMadeHere() noexcept;
};

}  // namespace clutchopt::engine
