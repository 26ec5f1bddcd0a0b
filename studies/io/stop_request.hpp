// A clean stop on SIGTERM, SIGINT and SIGHUP (issue 25, item 5): the signal only sets a flag;
// the run stops at the next point that checks it — between cases on the study engine, and
// before each file or plot written into an output folder — by throwing StopRequested, so the
// cases done so far are committed, the staging folder is removed as on any error, the lock is
// released, and main() says how to continue. A second stop signal, for a run that does not
// reach a check point soon enough, ends the process at once from the handler, after it removed
// the staging folder and the lock file (studies/io/emergency_cleanup.hpp); it used to take the
// default action and leave both. A second signal that comes within
// kRepeatedStopSignalWindow_s of the first is the same request (timeout(1) signals its command
// and then its process group), and one that comes while the clean stop removes its files is
// ignored.
#pragma once

#include <functional>
#include <stdexcept>
#include <string>

namespace clutchopt {

/// Seconds after the first stop signal in which another one counts as the same request.
inline constexpr double kRepeatedStopSignalWindow_s = 1.0;

/// Installs the handlers (main() does, once).
void InstallStopHandlers();

/// The signal that asked to stop, 0 when none did.
int StopSignal();

/// Forgets a stop request, for a process that runs again after a stopped run (the Python
/// package: one interpreter, several studies).
void ClearStopRequest();

/// "SIGTERM", "SIGINT", "SIGHUP" or "signal N".
std::string SignalName(int signal);

class StopRequested : public std::runtime_error {
 public:
  StopRequested(int signal, const std::string& what) : std::runtime_error(what), signal_(signal) {}
  int signal() const { return signal_; }

 private:
  int signal_;
};

/// Throws StopRequested ("stopped by SIGTERM " + `where`) when a signal asked to stop; while
/// a StopContext is alive, its text follows ("; " + what the run keeps and how to go on).
/// Every long loop outside the case engine calls it between its steps (the variants of a
/// [[simulation]] or [[upshift]], the rounds of [[optimize]] and [[robust]], the rows of a
/// surface, the fits of a [[fit]] section): a SIGTERM between 2000 variants of a long
/// simulation was honoured only when the last had run.
void ThrowIfStopRequested(const std::string& where);

/// While alive, ThrowIfStopRequested ends its message with `what_is_kept()` (OutputDirectory
/// holds one for its target: "nothing was replaced ...; run the command again" or "...
/// continue with the same command and --resume"). The innermost one alive counts. Not
/// copyable; made and ended on one thread.
class StopContext {
 public:
  explicit StopContext(std::function<std::string()> what_is_kept);
  ~StopContext();
  StopContext(const StopContext&) = delete;
  StopContext& operator=(const StopContext&) = delete;

 private:
  friend void ThrowIfStopRequested(const std::string& where);
  std::function<std::string()> what_is_kept_;
  StopContext* outer_ = nullptr;
};

}  // namespace clutchopt
