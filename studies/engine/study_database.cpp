#include "studies/engine/study_database.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <vector>

#include "studies/engine/case_engine.hpp"
#include "studies/io/emergency_cleanup.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/text.hpp"

namespace clutchopt::engine {
namespace fs = std::filesystem;
namespace {

constexpr const char* kDatabase = "cases.sqlite";
constexpr const char* kMarker = "clutchopt-work-folder.txt";

fs::path WorkFolderOf(fs::path target) {
  if (target.filename().empty()) target = target.parent_path();
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return parent / ("." + target.filename().string() + ".cases");
}

void WriteMarker(const fs::path& folder) {
  std::ofstream marker(folder / kMarker);
  marker << "clutchopt's work folder of a running or interrupted study: cases.sqlite holds the cases\n"
            "recorded so far. Continue with `clutchopt run STUDY.toml --resume`, discard with --restart.\n";
  if (!marker) throw std::runtime_error("cannot write " + (folder / kMarker).string());
}

void CreateWorkFolder(const fs::path& folder) {
  fs::create_directories(folder);
  WriteMarker(folder);
}

// A run killed between creating its work folder and writing the marker leaves the folder
// empty: nothing in it can be anyone's data, so the next run takes it as that run's.
bool IsEmptyFolder(const fs::path& folder) {
  std::error_code error;
  return fs::symlink_status(folder, error).type() == fs::file_type::directory && fs::is_empty(folder, error) && !error;
}

// The entries clutchopt writes into a work folder: its marker, the database and SQLite's
// files beside it (studies/engine/case_store.cpp opens it in WAL mode while a run is live),
// and the same for the database being created, cases.sqlite.new (CreateDatabaseFile).
bool IsWorkFolderEntry(const std::string& name) {
  if (name == kMarker) return true;
  for (const std::string& database : {std::string(kDatabase), std::string(kDatabase) + ".new"})
    for (const char* suffix : {"", "-journal", "-wal", "-shm"})
      if (name == database + suffix) return true;
  return false;
}

// The first entry of the work folder `folder` that clutchopt does not write, or nullopt. A
// user's notes put there were deleted with the folder when a --resume finished (the afternoon
// review of 2026-12-25).
std::optional<std::string> ForeignWorkFolderEntry(const fs::path& folder) {
  std::error_code error;
  for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (!IsWorkFolderEntry(name)) return name;  // one of its names as a link or folder: refused below, by name
  }
  return std::nullopt;
}

// What went wrong in a recorded database, for a message that gives its own advice: SQLite's
// text alone ("SQLite: file is not a database") or the error's.
std::string Reason(const std::runtime_error& failure) {
  if (const auto* store = dynamic_cast<const CaseStoreError*>(&failure)) return "SQLite: " + store->reason();
  return failure.what();
}

// A case database of 0 bytes: clutchopt puts one in place only with its first page written
// (CreateDatabaseFile), so an empty one was truncated (a full disk, a copy cut short); it is
// not taken for a fresh start, which would silently run every case again.
// The same for any file shorter than SQLite's 100-byte header: SQLite itself takes a 1-byte
// file for an empty database. "" when the file is long enough (SQLite then reads the header).
std::string ShortDatabaseMessage(const fs::path& database) {
  std::error_code error;
  const std::uintmax_t bytes = fs::file_size(database, error);
  if (error || bytes >= 100) return "";
  const std::string what = bytes == 0 ? "an empty database (0 bytes)"
                                      : "a truncated database (" + std::to_string(bytes) + (bytes == 1 ? " byte" : " bytes") +
                                            ", shorter than SQLite's 100-byte header)";
  return database.string() + ": --resume: " + what +
         ", not a case database clutchopt can continue (a truncated file is damage, not a fresh start); ";
}

}  // namespace

StudyDatabase::StudyDatabase(const fs::path& target, ResumeMode mode)
    : target_(target), work_folder_(WorkFolderOf(target)) {
  const fs::path database = work_folder_ / kDatabase;
  recorded_file_ = database;
  if (fs::exists(work_folder_)) {
    const bool unmarked_but_empty = !fs::exists(work_folder_ / kMarker) && IsEmptyFolder(work_folder_);
    if (!fs::exists(work_folder_ / kMarker) && !unmarked_but_empty)
      throw InputError(work_folder_.string() + ": exists but is not a clutchopt work folder (no " + kMarker +
                       "); move it away");
    if (const auto foreign = ForeignWorkFolderEntry(work_folder_))
      throw InputError(
          work_folder_.string() + ": holds '" + EscapedForMessage(*foreign) +
          "', which clutchopt did not write, and clutchopt removes this work folder when the study "
          "finishes or restarts; nothing was changed; allowed: only the files clutchopt wrote there: move '" +
          EscapedForMessage(*foreign) + "' out of it");
    if (mode == ResumeMode::kFresh)
      throw InputError(work_folder_.string() +
                       ": an interrupted run on this output folder is recorded here; continue it with --resume or "
                       "discard it with --restart");
    // A database this user may not write (another user's run) is no damage: --restart is no
    // remedy (SQLite's "attempt to write a readonly database" came with that hint).
    for (const fs::path& path : {work_folder_, database}) {
      std::error_code missing;
      if (!fs::exists(fs::symlink_status(path, missing)) || ::access(path.c_str(), W_OK) == 0) continue;
      const int error = errno;
      throw InputError(path.string() + ": " + (mode == ResumeMode::kResume ? "--resume" : "--restart") +
                       ": not writable by this user (" + std::strerror(error) +
                       "); nothing was changed; allowed: a work folder and case database this user may write: run as "
                       "the user who wrote them, or give this user write permission");
    }
    if (mode == ResumeMode::kRestart) {
      const CleanupScope cleanup;  // not cut in half by a second stop signal
      fs::remove_all(work_folder_);
    }
    else if (unmarked_but_empty) WriteMarker(work_folder_);  // --resume: nothing recorded, every case runs
  } else if (mode == ResumeMode::kResume) {
    const fs::path finished = target / kDatabase;
    recorded_file_ = finished;
    std::error_code error;
    const fs::file_status status = fs::symlink_status(finished, error);
    if (!fs::exists(status))
      throw InputError(target.string() + ": --resume: nothing to resume (no " + work_folder_.string() + " and no " +
                       finished.string() + "); run without --resume");
    if (status.type() != fs::file_type::regular)
      throw InputError(finished.string() + ": --resume: " +
                       (status.type() == fs::file_type::symlink     ? "a symbolic link"
                        : status.type() == fs::file_type::directory ? "a folder"
                                                                    : "not a regular file") +
                       ", not the case database clutchopt writes; nothing was changed; run with --restart to run every "
                       "case afresh (replacing " + target.string() + ")");
    if (const std::string message = ShortDatabaseMessage(finished); !message.empty()) throw InputError(message + RestartHint());
    // A copy to continue from: removed again unless Prepare takes it (the destructor), so a
    // refused --resume leaves no work folder that would block the next plain run.
    CreateWorkFolder(work_folder_);
    copied_from_finished_ = true;
    try {
      fs::copy_file(finished, database);
    } catch (...) {
      RemoveWorkFolder();
      throw;
    }
  }
  if (fs::exists(work_folder_)) {  // a recorded run (perhaps killed while its database was created)
    std::error_code error;
    const fs::file_type type = fs::symlink_status(database, error).type();
    if (!copied_from_finished_ && type != fs::file_type::regular && type != fs::file_type::not_found)
      throw InputError(database.string() + ": --resume: " +
                       (type == fs::file_type::symlink     ? "a symbolic link"
                        : type == fs::file_type::directory ? "a folder"
                                                           : "not a regular file") +
                       ", not the case database clutchopt writes; " + RestartHint());
    if (!copied_from_finished_ && type == fs::file_type::regular)
      if (const std::string message = ShortDatabaseMessage(database); !message.empty())
        throw InputError(message + RestartHint());
    // Opening a database whose header says WAL creates its -wal and -shm files: a refused
    // --resume removes those it made (a refusal leaves the work folder as it was).
    for (const char* suffix : {"-wal", "-shm"}) {
      fs::path sidecar = database;
      sidecar += suffix;
      if (!fs::exists(fs::symlink_status(sidecar, error))) absent_sidecars_.push_back(sidecar);
    }
    std::vector<std::string> missing;
    try {
      // Killed before its database was in place (CreateDatabaseFile): nothing was recorded.
      if (!fs::exists(fs::symlink_status(database))) CreateDatabaseFile(database);
      missing = MissingCaseTables(database);
      if (missing.empty()) {
        store_ = std::make_unique<CaseStore>(database);
        resumed_ = store_->CaseRowCount() > 0;
        signatures_ = store_->SectionSignatures();
      }
    } catch (const std::runtime_error& failure) {
      Abandon();
      RemoveSidecarsMadeHere();
      throw InputError(recorded_file_.string() + ": --resume: not a case database clutchopt can continue (" +
                       Reason(failure) + "); " + RestartHint());
    }
    if (!missing.empty()) {
      std::string names;
      for (const std::string& table : missing) names += (names.empty() ? "" : ", ") + table;
      Abandon();
      RemoveSidecarsMadeHere();
      throw InputError(recorded_file_.string() + ": --resume: a database without clutchopt's tables (missing: " + names +
                       "), not a case database clutchopt can continue (clutchopt puts its database in place only with "
                       "them: this is damage, not a fresh start); " + RestartHint());
    }
  }
}

StudyDatabase::~StudyDatabase() {
  if (copied_from_finished_) Abandon();
  if (!prepared_) {  // refused before the first write: closed, then the files its opening made removed
    store_.reset();
    RemoveSidecarsMadeHere();
  }
}

void StudyDatabase::Abandon() {
  store_.reset();
  if (copied_from_finished_) RemoveWorkFolder();
  copied_from_finished_ = false;
}

std::string StudyDatabase::RestartHint() const {
  return recorded_file_.parent_path() != work_folder_  // --resume from a finished target: its copy is gone
             ? "nothing was changed; run with --restart instead of --resume to run every case afresh (replacing " +
                   target_.string() + ")"
             : "the recorded cases were left as they were; discard them with --restart (deleting " + work_folder_.string() +
                   ") to run every case afresh";
}

std::map<std::string, std::string> StudyDatabase::RecordedSignatures() const { return signatures_; }

void StudyDatabase::Prepare(const StudyInfo& study, const std::vector<SectionInfo>& sections,
                            const std::vector<const CaseSection*>& cases) {
  const auto write = [study, sections](CaseStore& store) {
    store.WriteStudy(study);
    for (const SectionInfo& section : sections) store.AddSection(section);
  };
  if (store_) {
    // A resumed run continues only from rows a case of this study can have written (ids in
    // range, known sections, a number in every output of a done case): anything else would
    // go into the products as if computed.
    std::optional<ImpossibleRow> impossible;
    try {
      impossible = store_->FirstImpossibleRow(sections, signatures_);
    } catch (const std::runtime_error& failure) {
      throw InputError(recorded_file_.string() + ": --resume: the recorded cases cannot be read (" +
                       Reason(failure) + "); " + RestartHint());
    }
    if (impossible) throw Refusal(*impossible);
    // A done case's inputs are those its id gives now: an edited input would stand beside the
    // outputs of another case. Kinds whose rounds set the inputs are checked at each round.
    for (std::size_t k = 0; k < sections.size() && k < cases.size(); ++k) {
      if (!cases[k] || !cases[k]->InputsKnownBeforeRounds()) continue;
      std::optional<ImpossibleRow> changed;
      try {
        store_->ForEachOf(sections[k], [&](const CaseRecord& record) {
          if (!changed) changed = ChangedRecordedInput(sections[k], *cases[k], record);
        });
      } catch (const CaseStoreError& failure) {
        throw InputError(recorded_file_.string() + ": --resume: the recorded cases cannot be read (" + Reason(failure) +
                         "); " + RestartHint());
      }
      if (changed) throw Refusal(*changed);
    }
    // A case's row as it was written (after the input check, whose message names the input):
    // its checksum in case_checksums still matches.
    std::optional<ImpossibleRow> edited;
    try {
      edited = store_->FirstChangedCase(sections);
    } catch (const std::runtime_error& failure) {
      throw InputError(recorded_file_.string() + ": --resume: the recorded cases cannot be read (" +
                       Reason(failure) + "); " + RestartHint());
    }
    if (edited) throw Refusal(*edited);
    try {
      write(*store_);
    } catch (const std::runtime_error& failure) {
      throw InputError(recorded_file_.string() + ": --resume: the recorded run cannot be continued (" +
                       Reason(failure) + "); " + RestartHint());
    }
    continues_finished_ = copied_from_finished_;
    copied_from_finished_ = false;  // the copy is this run's database now
    prepared_ = true;
    return;
  }
  CreateWorkFolder(work_folder_);  // the marker first: a kill from here on leaves a run to resume
  // Created here, before the first case, not on a thread while the cases run
  // (CaseStore::CreateNew): at rest that cost 1.28-1.38 x the in-memory time at jobs 1 in 5
  // of 9 runs, this 1.03-1.04 x in all (bench_engine store:1 and store:2, docs/engine.md).
  CreateDatabaseFile(work_folder_ / kDatabase);  // never there empty: a 0-byte one is damage
  store_ = std::make_unique<CaseStore>(work_folder_ / kDatabase);
  write(*store_);
  prepared_ = true;
}

InputError StudyDatabase::Refusal(const ImpossibleRow& row) {
  if (continues_finished_) {
    copied_from_finished_ = true;
    continues_finished_ = false;
    Abandon();
  }
  const bool object = row.case_id.empty();  // a schema object, not a row
  const std::string where = object ? row.section : "section '" + row.section + "', case id " + row.case_id;
  const std::string consequence =
      !row.consequence.empty() ? row.consequence
                               : std::string(object ? "no run of clutchopt creates it" : "no case of this study can have written it") +
                                     ", so the recorded cases cannot be trusted";
  return InputError(recorded_file_.string() + ": --resume: " + where + ": " + row.why + "; " + consequence + "; " +
                    RestartHint());
}

CaseStore& StudyDatabase::store() {
  if (!store_) throw std::logic_error("StudyDatabase::store() before Prepare");
  return *store_;
}

void StudyDatabase::PlaceInto(const fs::path& folder) {
  // The finished cases.sqlite keeps its case_checksums table: --resume from a finished folder
  // checks its rows as it checks a work database's (an edited t90 there went into the
  // products with exit 0 while the table was dropped here).
  store().Close();
  const fs::path database = work_folder_ / kDatabase;
  std::error_code link_error;
  fs::create_hard_link(database, folder / kDatabase, link_error);
  if (link_error) fs::copy_file(database, folder / kDatabase, fs::copy_options::overwrite_existing);
}

void StudyDatabase::RemoveSidecarsMadeHere() noexcept {
  // Only an empty log (a connection that wrote nothing; a log with frames would hold data).
  for (const fs::path& sidecar : absent_sidecars_) {
    std::error_code error;
    if (fs::symlink_status(sidecar, error).type() != fs::file_type::regular) continue;
    if (sidecar.string().ends_with("-wal") && fs::file_size(sidecar, error) != 0) continue;
    fs::remove(sidecar, error);
  }
  absent_sidecars_.clear();
}

void StudyDatabase::RemoveWorkFolder() {
  const CleanupScope cleanup;  // not cut in half by a second stop signal
  // Only what clutchopt writes there; a file put in during the run keeps the folder (and the
  // next run names it). The entries a run checked at its start are all clutchopt's.
  std::error_code error;
  std::vector<fs::path> ours;
  for (fs::directory_iterator it(work_folder_, error), end; !error && it != end; it.increment(error))
    if (IsWorkFolderEntry(it->path().filename().string()) && it->symlink_status().type() == fs::file_type::regular)
      ours.push_back(it->path());
  for (const fs::path& entry : ours) fs::remove(entry, error);
  fs::remove(work_folder_, error);  // only when empty
  if (fs::exists(fs::symlink_status(work_folder_, error)))
    Warning("%s: kept: it holds files clutchopt did not write (the recorded cases in it were removed)",
            MessageText(work_folder_.string()).c_str());
}

}  // namespace clutchopt::engine
