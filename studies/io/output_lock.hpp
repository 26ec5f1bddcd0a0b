// One run at a time per output folder: an exclusive lock held for the whole run.
//
// Without it a second run on the same folder while the first was live deleted the first
// one's case database (`--restart`) or attached to it (`--resume`) and failed with raw
// SQLite errors (issue 25). The lock is flock(2) on the file `.NAME.lock` beside the output
// folder NAME, so the kernel releases it whenever the process ends, by kill -9 too: a killed
// run never blocks `--resume`. The holder writes its process id into the file, so a refused
// run names it. The file is removed when the lock is released normally; after a kill it stays
// (holding a stale id, which the next holder overwrites) and is not in the way.
//
// The descriptor is close-on-exec, so gnuplot and other children do not inherit the lock and
// keep it after clutchopt died. Under MPI only rank 0 writes the output and takes the lock.
// On NFS, Linux maps flock to fcntl byte-range locks, which the server arbitrates.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "studies/io/emergency_cleanup.hpp"

namespace clutchopt {

/// The lock file of output folder `target`: `.NAME.lock` in the same parent folder.
std::filesystem::path OutputLockPath(const std::filesystem::path& target);

/// Who holds the lock file `lock_file` now, as "process PID, COMMAND" from the line its holder
/// wrote; nullopt when no process holds it, or when it is no regular file or cannot be opened.
/// It is probed with flock(LOCK_EX | LOCK_NB) on a read-only descriptor opened without
/// following a symbolic link, released at once.
std::optional<std::string> LockFileHolder(const std::filesystem::path& lock_file);

class OutputLock {
 public:
  /// Takes the lock of output folder `target` (its parent folder must exist), without
  /// waiting; `holder` ("clutchopt fit", ...) goes into the lock file after the process id.
  /// Throws InputError "output folder 'T': another clutchopt run (process PID, HOLDER) is
  /// writing it now ..." when another process (or another OutputLock of this process) holds
  /// it, and InputError when the lock file cannot be created.
  OutputLock(const std::filesystem::path& target, const std::string& holder);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  int descriptor_ = -1;
  std::unique_ptr<EmergencyLockRelease> emergency_release_;  ///< a second stop signal removes the file too
};

}  // namespace clutchopt
