#include "studies/io/output_directory.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <optional>
#include <vector>
#include <stdexcept>
#include <thread>

#include "studies/io/input_error.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/output_marker.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/stop_request.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {
namespace fs = std::filesystem;

namespace {

std::string Quoted(const fs::path& path) { return "'" + path.string() + "'"; }

// A staging folder ".NAME.partial-PID" / ".NAME.old-PID" of this target name, exactly as
// clutchopt names them: PID a positive decimal without sign or leading zero, at most 7 digits
// (Linux's largest process id is 4194304, PID_MAX_LIMIT). Any other name is not clutchopt's
// and never removed or reported: ".o.partial-0", ".o.old-backup", ".o.partial-mycopy" (a
// user's copy carries the marker too, so the marker is no proof), and the working files of
// another output whose name starts with this one (".o.partial-1.partial-123",
// ".o.partial-1.lock" of the output "o.partial-1"). `pid` 0: not such a name.
struct StagingName {
  pid_t pid = 0;
};
StagingName StagingNameOf(const std::string& entry, const std::string& name) {
  for (const std::string& prefix : {"." + name + ".partial-", "." + name + ".old-"}) {
    if (!entry.starts_with(prefix)) continue;
    const std::string digits = entry.substr(prefix.size());
    if (!digits.empty() && digits.size() <= 7 && digits[0] != '0' && digits.find_first_not_of("0123456789") == std::string::npos)
      return {static_cast<pid_t>(std::stol(digits))};
  }
  return {};
}

bool ProcessAlive(pid_t pid) { return ::kill(pid, 0) == 0 || errno == EPERM; }

// The components of `inside` below `folder`, once as written (made absolute) and once with
// symbolic links resolved as far as they exist, for each of the two where `inside` is
// `folder` or lies below it: a link inside the folder and a link to a file in it both count.
// (Returning the first answer alone missed `lnk/summary.json` with lnk -> the output folder:
// as written it lies below "lnk", resolved it lies in the folder.)
std::vector<fs::path> PathsBelow(const fs::path& inside, const fs::path& folder) {
  // Both absolute and normal: "" when a is b, nullopt when a is not below b. (A component
  // loop tripped over the trailing separator of "/x/." normalised: `--out maps` missed maps/.)
  auto below = [](const fs::path& a, fs::path b) -> std::optional<fs::path> {
    if (b.has_parent_path() && b.filename().empty()) b = b.parent_path();  // "/x/" -> "/x"
    const fs::path rest = a.lexically_relative(b);
    if (rest.empty() || *rest.begin() == "..") return std::nullopt;
    return rest == "." ? fs::path() : rest;
  };
  std::error_code error;
  const fs::path written_inside = fs::absolute(inside, error).lexically_normal();
  const fs::path written_folder = fs::absolute(folder, error).lexically_normal();
  std::vector<fs::path> paths;
  if (auto rest = below(written_inside, written_folder)) paths.push_back(*rest);
  if (auto rest = below(fs::weakly_canonical(written_inside, error), fs::weakly_canonical(written_folder, error)))
    paths.push_back(*rest);
  return paths;
}

// True when `entry` (a name in the target's parent folder) is one that a run on `name` may
// delete: the target itself, its staging folders and the study database's work folder.
bool IsReplacedEntry(const std::string& entry, const std::string& name) {
  return entry == name || entry == "." + name + ".cases" || entry == OutputLockPath(name).filename().string() ||
         entry.starts_with("." + name + ".partial-") || entry.starts_with("." + name + ".old-");
}

// Refuses (InputError) an input that lies where a run on `target` may replace or delete.
void CheckInputOutside(const InputFile& input, const fs::path& target) {
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const std::string name = target.filename().string();
  std::string entry;
  for (const fs::path& below : PathsBelow(input.path, parent))
    if (!below.empty() && IsReplacedEntry(below.begin()->string(), name)) entry = below.begin()->string();
  if (entry.empty()) return;
  const std::string named = input.named_by.empty() ? "" : " (named by " + input.named_by + ")";
  const std::string allowed = "; allowed: an output folder that holds none of the files the command reads, directly "
                              "or named in another file: choose another output folder or move the input";
  if (entry == name)
    throw InputError("output folder " + Quoted(target) + ": holds the input " + Quoted(input.path) + named +
                     ", which replacing the folder would delete" + allowed);
  throw InputError("output folder " + Quoted(target) + ": the input " + Quoted(input.path) + named + " lies in " +
                   Quoted(parent / entry) + ", which a run on this folder may delete" + allowed);
}

// The inputs to check: those the caller names (the command line's), then every file the
// command has read so far (studies/io/input_files.hpp).
std::vector<InputFile> AllInputs(const std::vector<fs::path>& named) {
  std::vector<InputFile> inputs;
  for (const auto& path : named)
    if (!path.empty()) inputs.push_back({path, ""});
  for (auto& recorded : RecordedInputFiles()) inputs.push_back(std::move(recorded));
  return inputs;
}

// What a failed or stopped run leaves: "nothing was replaced ...; the cases done are kept in
// '.NAME.cases': continue ... --resume" for a study with a case database, else "run the
// command again".
// The case database a study keeps beside its output folder `target` for --resume.
fs::path CaseDatabaseFolder(const fs::path& target) {
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  return parent / ("." + target.filename().string() + ".cases");
}

std::string WhatIsKept(const fs::path& target, bool cases_kept) {
  return "nothing was replaced and the partial results were removed; " +
         (cases_kept ? "the cases done are kept in " + Quoted(CaseDatabaseFolder(target)) + ": continue with the same command and --resume"
                     : std::string("run the command again"));
}

std::string WhatIsKept(const fs::path& target) {
  std::error_code error;
  return WhatIsKept(target, fs::exists(CaseDatabaseFolder(target), error));
}

// A clean stop (studies/io/stop_request.hpp) before anything more is written into the staging
// folder of `target`; the destructor then removes it.
void StopIfRequested(const fs::path& target) { ThrowIfStopRequested("while writing " + Quoted(target) + "; " + WhatIsKept(target)); }

// gnuplot's log for a message: its non-empty lines joined by " | ", at most the last 600 bytes.
std::string LogExcerpt(const std::string& log) {
  std::string joined;
  std::size_t begin = 0;
  while (begin < log.size()) {
    const std::size_t end = std::min(log.find('\n', begin), log.size());
    const std::string line = Trim(log.substr(begin, end - begin));
    if (!line.empty()) joined += (joined.empty() ? "" : " | ") + line;
    begin = end + 1;
  }
  if (joined.empty()) return "(no output)";
  // Escaped as every message (a NUL in the log cut the message short, an ESC reached the
  // terminal); after the cut, so that no escape is split.
  return MessageText(joined.size() > 600 ? "..." + joined.substr(joined.size() - 600) : joined);
}

// Seconds a gnuplot call may take (SetPlotTimeout).
double plot_timeout_s = kDefaultPlotTimeout_s;

// The first folder at or below `folder` (symbolic links not followed) whose entries this
// process may not delete (no write or search permission, a read-only file system), nullopt
// when the whole tree can be removed. A root-owned result under a non-root user could be
// moved aside but not deleted, and its `.NAME.old-PID` stayed behind after every run.
struct Undeletable {
  fs::path folder;
  std::string reason;  ///< strerror of access(2), e.g. "Permission denied"
};
std::optional<Undeletable> FirstUndeletable(const fs::path& folder) {
  // Emptying a folder needs write and search permission on it; an empty one goes with its parent.
  const auto stuck = [](const fs::path& path) -> std::optional<Undeletable> {
    std::error_code ignored;
    if (fs::is_empty(path, ignored) || ::access(path.c_str(), W_OK | X_OK) == 0) return std::nullopt;
    return Undeletable{path, std::strerror(errno)};
  };
  if (auto found = stuck(folder)) return found;
  std::error_code error;
  for (fs::recursive_directory_iterator it(folder, fs::directory_options::none, error), end; !error && it != end;
       it.increment(error))
    if (it->symlink_status().type() == fs::file_type::directory)
      if (auto found = stuck(it->path())) return found;
  if (error) return Undeletable{folder, error.message()};  // a folder that cannot be read cannot be emptied either
  return std::nullopt;
}

// Refuses (InputError, nothing changed) to replace or remove the folder `target` while a live
// clutchopt run writes below it: a regular file `.*.lock` anywhere in its tree (links not
// followed) whose flock another process holds. `clutchopt run k1.toml --out o/k1` beside a
// finished `--out o` lost o/.k1.cases and o/.k1.lock under the live run when o was replaced.
void RefuseLiveRunInside(const fs::path& target) {
  std::error_code error;
  for (fs::recursive_directory_iterator it(target, fs::directory_options::skip_permission_denied, error), end;
       !error && it != end; it.increment(error)) {
    const std::string entry = it->path().filename().string();
    if (entry.size() < 6 || entry.front() != '.' || !entry.ends_with(".lock")) continue;
    if (it->symlink_status().type() != fs::file_type::regular) continue;
    if (const auto holder = LockFileHolder(it->path()))
      throw InputError("output folder " + Quoted(target) + ": another clutchopt run (" + *holder +
                       ") is writing inside it and holds the lock " + Quoted(it->path()) +
                       "; replacing the folder would delete that run's files; nothing was changed; allowed: wait for "
                       "that run to end or stop it, or choose another output folder");
  }
}

// The name of the marker file in a study's case-database work folder `.NAME.cases`
// (studies/engine/study_database.cpp), which holds an interrupted run's recorded cases.
constexpr const char* kWorkFolderMarkerName = "clutchopt-work-folder.txt";

// `folder` for a message: as the user wrote it when it lies at or below the working folder
// (made relative to it), else absolute.
std::string ShownFolder(const fs::path& folder) {
  std::error_code error;
  const fs::path current = fs::current_path(error);
  const fs::path relative = folder.lexically_relative(current);
  if (!error && !relative.empty() && *relative.begin() != ".." && relative != ".") return Quoted(relative);
  return Quoted(folder);
}

// Refuses (InputError, nothing changed) a target that lies inside another clutchopt output
// folder: a folder above it, as written (made absolute) or with symbolic links resolved,
// that carries the marker. Re-running the command that wrote the outer folder replaces it as
// a whole, and `clutchopt simulate step --out results/sim1/nested` was deleted with it, with
// the user's files inside (review of 7c05932).
// A name clutchopt gives its working files beside an output folder NAME: .NAME.partial-PID,
// .NAME.old-PID, .NAME.cases, .NAME.lock.
bool IsWorkingFileName(const std::string& name) {
  return !name.empty() && name.front() == '.' &&
         (name.ends_with(".lock") || name.ends_with(".cases") || name.find(".partial-", 1) != std::string::npos ||
          name.find(".old-", 1) != std::string::npos);
}

void RefuseInsideOtherOutput(const fs::path& target) {
  std::error_code error;
  const fs::path written = fs::absolute(target, error).lexically_normal();
  std::vector<fs::path> ancestors;
  for (const fs::path& start : {written, fs::weakly_canonical(written, error)})
    for (fs::path folder = start.parent_path(); !folder.empty(); folder = folder.parent_path()) {
      if (std::find(ancestors.begin(), ancestors.end(), folder) == ancestors.end()) ancestors.push_back(folder);
      if (folder == folder.parent_path()) break;
    }
  // A live run's output folder need not exist yet, nor carry its marker: its lock beside it
  // tells (`fit ... --out o/k1/mine` during `run k1.toml --out o/k1` created o/k1, and the
  // live run then could not keep its results).
  for (const fs::path& folder : ancestors) {
    if (!folder.has_filename() || folder == folder.parent_path()) continue;
    // Inside a run's work folder or staging folder (`--out o/.k1.cases/mine` beside a live
    // run on o/k1: the live run then kept its work folder and every later run was refused).
    if (IsWorkingFileName(folder.filename().string()) && fs::is_directory(fs::symlink_status(folder, error)))
      throw InputError(
          "output folder " + Quoted(target) + ": lies inside " + ShownFolder(folder) +
          ", a working folder of clutchopt (.NAME.partial-PID, .NAME.old-PID or .NAME.cases beside an "
          "output folder NAME), which clutchopt removes when its run ends; nothing was changed; allowed: an "
          "output folder outside every folder clutchopt writes: choose another output folder");
    const fs::path lock = OutputLockPath(folder);
    if (fs::symlink_status(lock, error).type() != fs::file_type::regular) continue;
    if (const auto holder = LockFileHolder(lock))
      throw InputError("output folder " + Quoted(target) + ": lies inside " + ShownFolder(folder) +
                       ", the output folder of a live clutchopt run (" + *holder + ", holding " + ShownFolder(lock) +
                       "), which it replaces as a whole when it ends, deleting this one with it; nothing was changed; "
                       "allowed: an output folder outside every folder clutchopt writes: wait for that run to end or "
                       "choose another output folder");
  }
  for (const fs::path& folder : ancestors)
    if (IsClutchoptOutput(folder))
      throw InputError("output folder " + Quoted(target) + ": lies inside " + ShownFolder(folder) +
                       ", an output folder of clutchopt (it carries " + kOutputMarkerName + "), which clutchopt replaces "
                       "as a whole when the command that wrote it runs again, deleting this one with it; nothing was "
                       "changed; allowed: an output folder outside every folder clutchopt wrote: choose another output "
                       "folder");
}

// Refuses (InputError, nothing changed) to replace `target` while its tree holds what another
// clutchopt run wrote: a folder below it with a marker of its own (the output folder of
// another run, nested before RefuseInsideOtherOutput existed or moved there; only the target
// itself carries the marker of this one) or a study's case-database work folder (an
// interrupted run's recorded cases). Replacing the target deleted them with it.
void RefuseOtherRunInside(const fs::path& target) {
  std::error_code error;
  for (fs::recursive_directory_iterator it(target, fs::directory_options::skip_permission_denied, error), end;
       !error && it != end; it.increment(error)) {
    const std::string entry = it->path().filename().string();
    if (entry != kOutputMarkerName && entry != kWorkFolderMarkerName) continue;
    const fs::path folder = it->path().parent_path();
    if (folder == target || it->symlink_status().type() != fs::file_type::regular) continue;
    const bool output = entry == kOutputMarkerName;
    throw InputError("output folder " + Quoted(target) + ": holds " + Quoted(folder) + ", " +
                     (output ? "the output folder of another clutchopt run (it carries its own " + std::string(kOutputMarkerName) + ")"
                             : "the case database of an interrupted clutchopt run (it holds " + std::string(kWorkFolderMarkerName) + ")") +
                     ", which replacing the folder would delete; nothing was changed; allowed: a folder that holds only "
                     "what the run that wrote it wrote: move " + Quoted(folder) + " out of it, or choose another output folder");
  }
}

// Removes the stale staging folders of `name` in `parent`: those whose process is gone
// and that carry the marker. Anything else is left alone, and said so on stderr (never a
// silent exit 0 beside debris): one that cannot be deleted is left whole (not half-deleted,
// which could remove its marker first), one whose marker is missing or cannot be read (a
// run killed before it wrote the marker, a folder of another user this one may not read) and
// one whose process id is in use again are named with what to do.
void RemoveStaleStaging(const fs::path& parent, const std::string& name) {
  std::error_code error;
  for (fs::directory_iterator it(parent, error), end; !error && it != end; it.increment(error)) {
    const pid_t pid = StagingNameOf(it->path().filename().string(), name).pid;
    if (pid <= 0 || pid == ::getpid()) continue;
    const std::string named = EscapedForMessage(Quoted(it->path()));
    const std::string made_by = "process " + std::to_string(pid);
    if (ProcessAlive(pid)) {
      Warning("%s was left by process %d, which is running now (this run holds the folder's lock, so it is not a "
              "clutchopt run on it); left as it is: remove it yourself once that process is not clutchopt",
              named.c_str(), static_cast<int>(pid));
      continue;
    }
    if (it->symlink_status().type() != fs::file_type::directory || !IsClutchoptOutput(it->path())) {
      std::error_code ignored;
      // Empty: killed before its marker was written; nothing to lose (fs::remove keeps a folder with entries).
      if (it->symlink_status().type() == fs::file_type::directory && fs::is_empty(it->path(), ignored) && !ignored &&
          fs::remove(it->path(), ignored))
        continue;
      const char* why = it->symlink_status().type() != fs::file_type::directory ? "it is not a folder"
                        : ::access(it->path().c_str(), R_OK | X_OK) != 0
                            ? "this user may not read it, so clutchopt cannot see its marker (Permission denied)"
                            : "it does not carry clutchopt's marker .clutchopt-output";
      Warning("%s, left by an ended run (%s), is not removed: %s; remove it yourself if it holds nothing you need",
              named.c_str(), made_by.c_str(), why);
      continue;
    }
    std::error_code failed;
    if (const auto stuck = FirstUndeletable(it->path())) {
      Warning("cannot remove %s, left by an ended run (%s): %s is not writable by this user (%s); remove it yourself",
              named.c_str(), made_by.c_str(), EscapedForMessage(Quoted(stuck->folder)).c_str(), stuck->reason.c_str());
      continue;
    }
    fs::remove_all(it->path(), failed);
    if (failed)
      Warning("cannot remove %s, left by an ended run (%s): %s; remove it yourself", named.c_str(), made_by.c_str(),
              failed.message().c_str());
  }
}

// The longest entry a run adds beside its target NAME: ".NAME.partial-PID" with a PID of up
// to 7 digits (Linux's PID_MAX_LIMIT, 4194304), 17 bytes more than NAME.
constexpr std::size_t kStagingExtraBytes = 17;
// Room kept below PATH_MAX (4096) for what a run writes inside its target: a section folder
// (up to 200 bytes), a calibrated report's sub-folders and the file names.
constexpr std::size_t kInsideBytes = 512;

// "'first 40 bytes...' (N bytes)" of a long name, for messages.
std::string LongNameExcerpt(const std::string& name) {
  return "'" + EscapedForMessage(name.substr(0, 40)) + (name.size() > 40 ? "..." : "") + "' (" + std::to_string(name.size()) +
         " bytes)";
}

// Refuses (InputError) a target whose path the file system cannot hold, naming the component
// at fault: a component over the name limit (NAME_MAX of the nearest existing folder, 255 on
// Linux's file systems), a folder name too long for its staging folder beside it, or a path
// too long for the files inside. (mkdir's "File name too long" blamed the folder '.'.)
void CheckPathLengths(const fs::path& target) {
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  fs::path existing = fs::absolute(parent);
  std::error_code error;
  while (!fs::is_directory(existing, error) && existing.has_parent_path() && existing != existing.parent_path())
    existing = existing.parent_path();
  long name_max = ::pathconf(existing.c_str(), _PC_NAME_MAX);
  if (name_max <= 0) name_max = 255;
  const std::string what = "output folder " + (target.string().size() > 80 ? LongNameExcerpt(target.string()) : Quoted(target));
  for (const auto& component : target)
    if (component.string().size() > static_cast<std::size_t>(name_max))
      throw InputError(what + ": the path component " + LongNameExcerpt(component.string()) +
                       " is longer than the file system's name limit; allowed at most " + std::to_string(name_max) +
                       " bytes per component");
  const std::string name = target.filename().string();
  if (name.size() + kStagingExtraBytes > static_cast<std::size_t>(name_max))
    throw InputError(what + ": the folder name " + LongNameExcerpt(name) + " is too long; allowed at most " +
                     std::to_string(name_max - static_cast<long>(kStagingExtraBytes)) +
                     " bytes (its staging folder beside it, .NAME.partial-PID, must fit the file system's " +
                     std::to_string(name_max) + "-byte name limit)");
  const std::size_t path_limit = 4095 - kInsideBytes - kStagingExtraBytes;
  if (target.string().size() > path_limit)
    throw InputError(what + ": the path is " + std::to_string(target.string().size()) + " bytes; allowed at most " +
                     std::to_string(path_limit) + " (the files written inside must stay below the 4096-byte path limit)");
}

}  // namespace

void SetPlotTimeout(double seconds) { plot_timeout_s = seconds; }

double PlotTimeout() { return plot_timeout_s; }

void CheckPlainFolderName(const std::string& name, const std::string& where) {
  std::string problem;
  if (name.empty()) problem = "is empty";
  else if (name.size() > 200) problem = "is longer than 200 bytes";
  else if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos) problem = "contains a path separator";
  else if (name.front() == '.') problem = "starts with '.'";
  else if (FirstInvalidUtf8(name) != std::string::npos) problem = "is not valid UTF-8";
  // The files a study writes at the top of its folder (index.html: its report page; SQLite's
  // journal, WAL and shared-memory files beside cases.sqlite): a section folder of that name
  // would collide with them after every case had run, or break the database.
  else if (name == "summary.json" || name == "REPORT.md" || name == "index.html" || name.starts_with("cases.sqlite"))
    problem = "is the name of a file the study writes at the top of its folder";
  if (problem.empty()) problem = UnfitNameCharacter(name);
  if (!problem.empty())
    throw InputError(where + ": '" + EscapedForMessage(name) + "' " + problem +
                     "; allowed: a plain folder name (one path component, not starting with '.', no '/' or '\\', "
                     "UTF-8 without control, bidirectional or invisible format characters, 1 to 200 bytes, not "
                     "summary.json, REPORT.md, index.html or cases.sqlite*)");
}

void CheckNameInFileName(const std::string& name, const std::string& where, const std::string& file_name) {
  std::string problem;
  if (name.empty()) problem = "is empty";
  else if (name.size() > kMaxNameInFileBytes) problem = "is longer than " + std::to_string(kMaxNameInFileBytes) + " bytes";
  else if (FirstInvalidUtf8(name) != std::string::npos) problem = "is not valid UTF-8";
  if (problem.empty()) problem = UnfitNameCharacter(name);
  if (problem.empty()) return;
  const std::string shown = name.size() > 40 ? LongNameExcerpt(name) : "'" + EscapedForMessage(name) + "'";
  throw InputError(where + ": " + shown + " " + problem + "; allowed: 1 to " + std::to_string(kMaxNameInFileBytes) +
                   " bytes of UTF-8 text without control, bidirectional or invisible format characters (it names the "
                   "file " + file_name + ")");
}

bool IsClutchoptOutput(const fs::path& folder) {
  std::error_code error;
  return fs::symlink_status(folder / kOutputMarkerName, error).type() == fs::file_type::regular;
}

OutputDirectory::OutputDirectory(fs::path target, std::string written_by, const std::vector<fs::path>& inputs)
    : target_(std::move(target)) {
  if (target_.filename().empty()) target_ = target_.parent_path();
  const std::string name = target_.filename().string();
  if (target_.empty() || name.empty() || name == "." || name == "..")
    throw InputError("output folder " + Quoted(target_) + ": not a folder name clutchopt can replace; "
                     "allowed: a path ending in a plain folder name, e.g. results/my_run");
  if (const std::string component = InvalidUtf8Component(target_.string(), "name"); !component.empty())
    throw InputError("output folder '" + EscapedForMessage(target_.string()) + "': " + component +
                     "; summary.json records it as UTF-8 text: choose another name");
  for (std::size_t k = 0; k < target_.string().size(); ++k)
    if (const unsigned char c = static_cast<unsigned char>(target_.string()[k]); c < 0x20 || c == 0x7F)
      throw InputError("output folder '" + EscapedForMessage(target_.string()) + "': the name holds a control character (byte " +
                       std::to_string(k + 1) + "); choose another name");
  // A run's working entries beside its target (.NAME.partial-PID, .NAME.old-PID, .NAME.cases,
  // .NAME.lock) are never an output folder: `--out results/.live.partial-11544` replaced the
  // staging folder of the live run on results/live.
  if (IsWorkingFileName(name))
    throw InputError("output folder '" + EscapedForMessage(target_.string()) +
                     "': a name clutchopt uses for its working files (.NAME.partial-PID, .NAME.old-PID, .NAME.cases, "
                     ".NAME.lock); choose another");
  CheckPathLengths(target_);
  const std::string what = "output folder " + Quoted(target_) + ": ";
  const std::string rule = "; clutchopt replaces only folders it wrote (marked with " + std::string(kOutputMarkerName) +
                           ") or empty folders: choose another output folder or remove it yourself";
  std::error_code error;
  const fs::file_status status = fs::symlink_status(target_, error);
  if (status.type() == fs::file_type::symlink) throw InputError(what + "exists and is a symbolic link" + rule);
  if (fs::exists(status) && status.type() != fs::file_type::directory)
    throw InputError(what + "exists and is " + (status.type() == fs::file_type::regular ? "a file" : "not a folder") + rule);
  if (status.type() == fs::file_type::directory && !IsClutchoptOutput(target_) && !fs::is_empty(target_, error))
    throw InputError(what + "exists, is not empty and was not written by clutchopt (no " + kOutputMarkerName + ")" + rule);
  inputs_ = inputs;
  for (const InputFile& input : AllInputs(inputs_)) CheckInputOutside(input, target_);
  RefuseInsideOtherOutput(target_);

  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  // The missing parent folders are created one by one and recorded, so that a run that then
  // fails (bad data found while reading it, a refusal below) removes exactly those it made:
  // `clutchopt fit bad.csv --out deep/a/b` left the empty folders deep/ and deep/a behind.
  try {
    std::vector<fs::path> missing;
    for (fs::path folder = parent; !folder.empty() && !fs::exists(fs::symlink_status(folder, error));
         folder = folder.parent_path()) {
      missing.push_back(folder);
      if (!folder.has_parent_path() || folder.parent_path() == folder) break;
    }
    for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
      if (fs::create_directory(*it)) created_parents_.push_back(*it);
    }
  } catch (const fs::filesystem_error& failure) {
    RemoveCreatedParents();
    throw InputError(what + "cannot create its parent folder " + Quoted(parent) + ": " + failure.code().message());
  }
  if (!fs::is_directory(parent, error)) {  // it exists and is a file (`--out notes.txt/maps`)
    RemoveCreatedParents();
    throw InputError(what + "cannot create its parent folder " + Quoted(parent) + ": " +
                     std::make_error_code(std::errc::not_a_directory).message());
  }
  try {
    Prepare(parent, name, written_by);
  } catch (...) {
    const CleanupScope cleanup;  // not cut short by a second stop signal
    std::error_code ignored;
    if (!staging_.empty() && IsClutchoptOutput(staging_)) fs::remove_all(staging_, ignored);
    lock_.reset();
    RemoveCreatedParents();
    throw;
  }
  stop_context_ = std::make_unique<StopContext>([target = target_] { return WhatIsKept(target); });
}

void OutputDirectory::RemoveCreatedParents() noexcept {
  // Only folders this object created, deepest first, and only while empty (fs::remove does
  // not delete a folder with entries: a case database kept for --resume keeps its parents).
  for (auto it = created_parents_.rbegin(); it != created_parents_.rend(); ++it) {
    std::error_code ignored;
    fs::remove(*it, ignored);
  }
  created_parents_.clear();
}

void OutputDirectory::Prepare(const fs::path& parent, const std::string& name, const std::string& written_by) {
  const std::string what = "output folder " + Quoted(target_) + ": ";
  const std::string rule = "; clutchopt replaces only folders it wrote (marked with " + std::string(kOutputMarkerName) +
                           ") or empty folders: choose another output folder or remove it yourself";
  std::error_code error;
  // From here to the end of the run no other run may touch this target (studies/io/output_lock.hpp).
  lock_ = std::make_unique<OutputLock>(target_, written_by);
  target_existed_ = fs::exists(fs::symlink_status(target_, error));
  if (fs::symlink_status(target_, error).type() == fs::file_type::directory) {
    RefuseLiveRunInside(target_);
    RefuseOtherRunInside(target_);
    if (IsClutchoptOutput(target_)) RefuseEntriesNotWritten(target_);
  }
  // Replacing the target deletes it at the end: refused now, before any work, if that cannot
  // be done (checked under the lock: no other run is moving it meanwhile).
  if (fs::symlink_status(target_, error).type() == fs::file_type::directory)
    if (const auto stuck = FirstUndeletable(target_))
      throw InputError(what + "clutchopt could not delete the previous results in it: " + Quoted(stuck->folder) +
                       " is not writable by this user (" + stuck->reason + "); nothing was changed; allowed: a "
                       "folder clutchopt may replace as a whole: make it writable, remove it yourself, or choose another "
                       "output folder");
  RemoveStaleStaging(parent, name);
  staging_ = parent / ("." + name + ".partial-" + std::to_string(::getpid()));
  // Before the folder exists: a second stop signal from now on removes it and the lock.
  emergency_removal_ = std::make_unique<EmergencyFolderRemoval>(
      staging_.string(), MessageText("while writing " + Quoted(target_) + "; " + WhatIsKept(target_, false)),
      CaseDatabaseFolder(target_).string(), MessageText("while writing " + Quoted(target_) + "; " + WhatIsKept(target_, true)),
      std::vector<std::string>(created_parents_.begin(), created_parents_.end()));
  const fs::file_status staged = fs::symlink_status(staging_, error);
  if (fs::exists(staged)) {  // left by an earlier OutputDirectory of this process
    if (staged.type() != fs::file_type::directory || !IsClutchoptOutput(staging_))
      throw InputError(what + "the staging path " + Quoted(staging_) + " exists and is not clutchopt's" + rule);
    fs::remove_all(staging_);
  }
  if (!fs::create_directory(staging_, error) || error)
    throw InputError(what + "cannot write into the folder " + Quoted(parent) + ": " + error.message() +
                     "; allowed: a folder you may write to");
  written_by_ = written_by;
  try {
    Write(kOutputMarkerName, OutputMarkerText(written_by, {}));  // the list of what it holds comes with Commit()
  } catch (const StopRequested&) {  // a stop signal, not a folder it cannot write into: exit 128 + signal
    fs::remove_all(staging_, error);
    throw;
  } catch (const std::exception& failure) {
    fs::remove_all(staging_, error);
    throw InputError(what + "cannot write into the folder " + Quoted(parent) + ": " + failure.what());
  }
}

OutputDirectory::~OutputDirectory() {
  const CleanupScope cleanup;  // not cut short by a second stop signal
  stop_context_.reset();
  EndPlots();
  if (!committed_) {
    std::error_code ignored;
    fs::remove_all(staging_, ignored);
    lock_.reset();  // the lock file lies in the parent: removed before the parents this run made
    RemoveCreatedParents();
  }
}

void OutputDirectory::Write(const std::string& name, const std::string& content) const {
  WriteWith(name, [&](std::ostream& out) { out << content; });
}

void OutputDirectory::WriteWith(const std::string& name, const std::function<void(std::ostream&)>& write) const {
  StopIfRequested(target_);
  const fs::path path = File(name);
  std::error_code error;
  fs::create_directories(path.parent_path(), error);
  if (error) throw std::runtime_error("cannot create the folder " + Quoted(path.parent_path()) + ": " + error.message());
  std::ofstream out(path, std::ios::binary);
  write(out);
  out.close();
  if (!out) throw std::runtime_error("cannot write " + Quoted(path) + " (disk full or not writable?)");
}

void OutputDirectory::RunGnuplot(const std::string& script_name) const {
  StopIfRequested(target_);
  const fs::path script = File(script_name);
  const fs::path folder = script.parent_path();
  const std::string stem = script_name.ends_with(".gp") ? script_name.substr(0, script_name.size() - 3) : script_name;
  const fs::path log = File(stem + ".gnuplot.log");
  const std::string folder_text = folder.string(), script_text = script.filename().string(), log_text = log.string();
  const std::string named = Quoted(target_ / script_name);  // where the script will be
  if (!skip_plots_reason_.empty()) {
    Write(stem + ".no-plot.txt", "No plot: " + skip_plots_reason_ + ". The script " + script.filename().string() +
                                     " is kept: `gnuplot " + script.filename().string() +
                                     "` in this folder draws it once its data has points.\n");
    plot_notes_.push_back(stem + ".no-plot.txt");
    return;
  }
  // At most plot_parallelism_ gnuplot processes at once: wait for a slot (a failure of an
  // earlier plot is thrown here).
  WaitForPlots(static_cast<std::size_t>(plot_parallelism_ - 1));
  // gnuplot runs in a process group of its own, without the terminal's input, so that a
  // timeout or a stop ends it and whatever it started: a plot program that never returned
  // hung clutchopt for good. A stop signal (Ctrl-C reaches clutchopt, the foreground group)
  // ends gnuplot within one poll.
  const pid_t child = ::fork();
  if (child < 0)
    throw std::runtime_error("cannot start gnuplot for " + named + ": " + std::strerror(errno));
  if (child == 0) {  // only async-signal-safe calls until exec
    ::setpgid(0, 0);
    ::signal(SIGPIPE, SIG_DFL);  // ignored in clutchopt; an ignored signal stays ignored across exec
    sigset_t none;
    sigemptyset(&none);
    ::sigprocmask(SIG_SETMASK, &none, nullptr);
    const int input = ::open("/dev/null", O_RDONLY);
    const int output = ::open(log_text.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (input < 0 || output < 0 || ::dup2(input, 0) < 0 || ::dup2(output, 1) < 0 || ::dup2(output, 2) < 0) ::_exit(126);
    if (::chdir(folder_text.c_str()) != 0) ::_exit(126);
    ::execlp("gnuplot", "gnuplot", script_text.c_str(), static_cast<char*>(nullptr));
    ::_exit(errno == ENOENT ? 127 : 126);
  }
  ::setpgid(child, child);  // as in the child: whichever runs first, the group exists before a kill
  RegisterEmergencyProcessGroup(child);  // a second stop signal ends it
  running_plots_.push_back({child, std::chrono::steady_clock::now(), script_name, log});
  if (plot_parallelism_ <= 1) WaitForPlots(0);
}

void OutputDirectory::SetPlotParallelism(int plots) { plot_parallelism_ = std::max(plots, 1); }

void OutputDirectory::FinishPlots() const { WaitForPlots(0); }

void OutputDirectory::EndPlots() const noexcept {
  for (const RunningPlot& plot : running_plots_) ::kill(-plot.child, SIGKILL);
  for (const RunningPlot& plot : running_plots_) {
    int ignored = 0;
    while (::waitpid(plot.child, &ignored, 0) < 0 && errno == EINTR) {
    }
    UnregisterEmergencyProcessGroup(plot.child);
  }
  running_plots_.clear();
}

void OutputDirectory::WaitForPlots(std::size_t running) const {
  const auto stopped_while_plotting = [&](int signal) {
    return StopRequested(signal, "stopped by " + SignalName(signal) + " while plotting into " + Quoted(target_) + "; " +
                                     WhatIsKept(target_));
  };
  // A stop or a timeout, thrown at once once every plot is ended.
  const auto fail = [&](auto&& failure) {
    EndPlots();
    throw failure;
  };
  // A plot that failed: thrown once every plot started before it has ended (one of them that
  // fails too is thrown instead), so that the failure reported does not depend on which plot
  // ended first. `earlier`: how many of the running plots were started before it.
  std::exception_ptr failed;
  std::size_t earlier = 0;
  auto pause = std::chrono::milliseconds(1);
  while (failed ? earlier > 0 : running_plots_.size() > running) {
    bool ended_one = false;
    for (std::size_t k = 0; k < (failed ? earlier : running_plots_.size()); ++k) {
      const RunningPlot plot = running_plots_[k];
      const std::string named = Quoted(target_ / plot.script_name);
      int status = 0;
      const pid_t done = ::waitpid(plot.child, &status, WNOHANG);
      if (done < 0 && errno == EINTR) continue;
      if (done < 0) fail(std::runtime_error("cannot wait for gnuplot on " + named + ": " + std::strerror(errno)));
      if (done != plot.child) {
        const double elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - plot.start).count();
        if (elapsed_s >= plot_timeout_s)
          fail(std::runtime_error("gnuplot did not finish " + named + " within " + FormatNumber(plot_timeout_s) +
                                  " s and was stopped; " + WhatIsKept(target_) + "; a plot that needs longer: set " +
                                  kPlotTimeoutVariable + " to more seconds"));
        continue;
      }
      running_plots_.erase(running_plots_.begin() + static_cast<std::ptrdiff_t>(k));
      UnregisterEmergencyProcessGroup(plot.child);
      if (failed) --earlier;
      ended_one = true;
      // A stop that came while gnuplot ran is one while plotting, also when gnuplot ended before
      // the next poll. A gnuplot ended by SIGINT (sent to it directly; Ctrl-C at the terminal
      // reaches clutchopt) is the user's stop too, not a gnuplot failure.
      if (const int signal = StopSignal()) fail(stopped_while_plotting(signal));
      if ((WIFSIGNALED(status) && WTERMSIG(status) == SIGINT) || (WIFEXITED(status) && WEXITSTATUS(status) == 128 + SIGINT))
        fail(stopped_while_plotting(SIGINT));
      std::string failure;
      if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
        failure = "cannot plot " + named + ": gnuplot was not found on PATH (is gnuplot installed?); " + WhatIsKept(target_);
      } else if (WIFEXITED(status) && WEXITSTATUS(status) == 126) {
        failure = "cannot plot " + named + ": gnuplot could not be started (not executable, or " +
                  Quoted(File(plot.script_name).parent_path()) + " not writable); " + WhatIsKept(target_);
      } else if (status != 0) {
        std::ifstream log(plot.log);
        const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
        failure = "gnuplot failed on " + named + " (" +
                  (WIFSIGNALED(status) ? "ended by signal " + std::to_string(WTERMSIG(status))
                                       : "exit code " + std::to_string(WEXITSTATUS(status))) +
                  "): " + LogExcerpt(text) + "; " + WhatIsKept(target_);
      } else {
        // Every plot script draws STEM.png and STEM.svg (studies/io/gnuplot_script.hpp): a plot
        // program that ended well without them has not drawn the plot the summary lists.
        const fs::path script = File(plot.script_name);
        const std::string stem = script.stem().string();
        std::error_code ignored;
        for (const char* extension : {".png", ".svg"})
          if (failure.empty() && !fs::is_regular_file(script.parent_path() / (stem + extension), ignored))
            failure = "gnuplot ended without writing " + Quoted(target_ / fs::path(plot.script_name).parent_path() /
                                                                 (stem + extension)) +
                      " from " + named + "; " + WhatIsKept(target_);
        if (failure.empty()) fs::remove(plot.log, ignored);
      }
      if (!failure.empty()) {  // the earliest failed plot so far: wait for those started before it
        failed = std::make_exception_ptr(std::runtime_error(MessageText(failure)));  // what() is a C string: no NUL
        earlier = k;
      }
      --k;
    }
    if (failed ? earlier == 0 : running_plots_.size() <= running) break;
    // A stop signal ends every plot within one poll.
    if (const int signal = StopSignal()) fail(stopped_while_plotting(signal));
    if (ended_one) pause = std::chrono::milliseconds(1);
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, std::chrono::milliseconds(50));
  }
  if (failed) {
    EndPlots();
    std::rethrow_exception(failed);
  }
}

void OutputDirectory::SkipPlots(std::string reason) { skip_plots_reason_ = std::move(reason); }

std::vector<std::string> OutputDirectory::TakePlotNotes() {
  std::vector<std::string> notes;
  notes.swap(plot_notes_);
  return notes;
}

void OutputDirectory::Commit() {
  FinishPlots();
  const fs::path parent = target_.has_parent_path() ? target_.parent_path() : fs::path(".");
  const fs::path old = parent / ("." + target_.filename().string() + ".old-" + std::to_string(::getpid()));
  StopIfRequested(target_);
  const std::string what = "output folder " + Quoted(target_) + ": ";
  // Checked again, with the files read since the constructor: none may be replaced.
  for (const InputFile& input : AllInputs(inputs_)) CheckInputOutside(input, target_);
  // What this run wrote, recorded in its marker: the next run on the target replaces exactly that.
  try {
    Write(kOutputMarkerName, OutputMarkerText(written_by_, OutputEntries(staging_)));
  } catch (const StopRequested&) {
    throw;
  } catch (const std::exception& failure) {
    throw std::runtime_error(what + "cannot record its entries in " + kOutputMarkerName + ": " + failure.what() + "; " +
                             WhatIsKept(target_));
  }
  // Checked again: the target may have changed while the work ran.
  std::error_code error;
  const fs::file_status status = fs::symlink_status(target_, error);
  const bool exists = fs::exists(status);
  if (exists && (status.type() != fs::file_type::directory ||
                 (!IsClutchoptOutput(target_) && !fs::is_empty(target_, error))))
    throw std::runtime_error(what + (target_existed_ ? "was replaced" : "was created") +
                             " by something clutchopt did not write while the work ran (move it away before you run "
                             "again); " +
                             WhatIsKept(target_));
  // From moving the previous results aside to deleting them: not cut in half by a second stop
  // signal (the previous results would be left under .NAME.old-PID).
  const CleanupScope swap;
  if (StopSignal() != 0) StopIfRequested(target_);  // a signal that came since the check above
  if (exists) {
    RefuseLiveRunInside(target_);  // again: a run may have started inside while this one worked
    RefuseOtherRunInside(target_);
    if (IsClutchoptOutput(target_)) RefuseEntriesNotWritten(target_);  // again: a file may have been put there meanwhile
    fs::rename(target_, old, error);
    if (error) throw std::runtime_error(what + "cannot move the previous results aside: " + error.message());
  }
  fs::rename(staging_, target_, error);
  if (error) {
    std::error_code ignored;
    if (exists) fs::rename(old, target_, ignored);  // put the previous results back
    throw std::runtime_error(what + "cannot move the new results into place: " + error.message());
  }
  committed_ = true;
  emergency_removal_.reset();
  fs::remove_all(old, error);
  if (error)  // checked before the work (FirstUndeletable); the folder changed since
    Warning("the previous results, moved aside to %s, could not be deleted: %s; delete that folder yourself",
            EscapedForMessage(Quoted(old)).c_str(), error.message().c_str());
}

}  // namespace clutchopt
