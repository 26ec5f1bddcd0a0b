// What a run leaves behind when a second stop signal ends it at once (issue 25, review of
// 2026-12-25): the first SIGTERM, SIGINT or SIGHUP asks for a clean stop
// (studies/io/stop_request.hpp); a later one, for a run busy in a computation without a check
// point, ends the process from the signal handler. It used to take the default action and left
// the staging folder `.NAME.partial-PID` and the lock file `.NAME.lock` behind. Now the handler
// first ends the gnuplot process groups still running, removes every staging folder and lock
// file registered here, says so on stderr and only then ends the process with 128 + the signal.
//
// Everything the handler touches is prepared beforehand (paths and messages as fixed-size
// C strings in a fixed table); the handler uses only async-signal-safe calls (kill, waitpid,
// openat, getdents64, unlinkat, lstat, fstat, write, _exit). It runs on the main thread (a
// case worker that receives the signal passes it on with pthread_kill), so that nothing of
// clutchopt's writes into the staging folder while it is removed, and it waits for the
// killed gnuplot processes before removing it. While a CleanupScope is alive (the swap
// of a finished result into place, the removal of a staging folder on an error or a clean
// stop, the release of the lock), a repeated signal is ignored: that work is short and must
// not be cut in half (a half-done swap would leave the previous results under .NAME.old-PID).
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace clutchopt {

/// A staging folder (removed with everything in it) while alive. `stop_message` is printed
/// when a second signal ends the run: "while writing 'T'; ..." (after "clutchopt: stopped at
/// once by a second SIGTERM "), `stop_message_with_cases` instead when the file or folder
/// `cases` exists then (the case database a --resume continues from). Paths longer than the
/// table holds are not registered (the next run removes such a staging folder, as after kill -9).
/// `created_parents` (outermost first: the parent folders the run made) are removed after the
/// folder and the lock files, deepest first, each only while it is empty.
class EmergencyFolderRemoval {
 public:
  EmergencyFolderRemoval(const std::string& folder, const std::string& stop_message, const std::string& cases,
                         const std::string& stop_message_with_cases, const std::vector<std::string>& created_parents = {});
  ~EmergencyFolderRemoval();
  EmergencyFolderRemoval(const EmergencyFolderRemoval&) = delete;
  EmergencyFolderRemoval& operator=(const EmergencyFolderRemoval&) = delete;

 private:
  int slot_ = -1;
};

/// A lock file held through `descriptor` while alive: a second signal unlinks it when it is
/// still the file open as `descriptor` (as OutputLock's destructor does).
class EmergencyLockRelease {
 public:
  EmergencyLockRelease(const std::string& lock_file, int descriptor);
  ~EmergencyLockRelease();
  EmergencyLockRelease(const EmergencyLockRelease&) = delete;
  EmergencyLockRelease& operator=(const EmergencyLockRelease&) = delete;

 private:
  int slot_ = -1;
};

/// A child's process group (gnuplot), ended with SIGKILL by a second signal before the
/// folders are removed (it writes into the staging folder).
void RegisterEmergencyProcessGroup(pid_t group);
void UnregisterEmergencyProcessGroup(pid_t group);

/// While alive (on any thread), a repeated stop signal does not end the process.
class CleanupScope {
 public:
  CleanupScope();
  ~CleanupScope();
  CleanupScope(const CleanupScope&) = delete;
  CleanupScope& operator=(const CleanupScope&) = delete;
};

/// True while a CleanupScope is alive. Async-signal-safe.
bool CleanupUnderway();

/// Ends the registered process groups, removes the registered folders and lock files, writes
/// "clutchopt: stopped at once by a second SIGNAL " + the message of the first folder still
/// registered (or a generic one) to stderr, and ends the process with 128 + `signal`.
/// Async-signal-safe; for the stop handler only.
[[noreturn]] void EndAtOnceAfterCleanup(int signal, const char* signal_name);

}  // namespace clutchopt
