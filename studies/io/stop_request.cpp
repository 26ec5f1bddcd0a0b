#include "studies/io/stop_request.hpp"

#include <pthread.h>
#include <signal.h>
#include <time.h>

#include <atomic>
#include <cerrno>
#include <mutex>
#include <utility>

#include "studies/io/emergency_cleanup.hpp"

namespace clutchopt {
namespace {

std::atomic<int> stop_signal{0};
pthread_t main_thread;                      ///< the thread that installed the handlers (set before they are installed)
std::atomic<long long> first_signal_ns{0};  ///< CLOCK_MONOTONIC when the first stop signal came, 0: none
static_assert(std::atomic<int>::is_always_lock_free && std::atomic<long long>::is_always_lock_free,
              "the flags are set in a signal handler");

long long MonotonicNanoseconds() {
  timespec now{};
  ::clock_gettime(CLOCK_MONOTONIC, &now);  // async-signal-safe
  return static_cast<long long>(now.tv_sec) * 1000000000LL + now.tv_nsec;
}

const char* NameOf(int signal) {
  switch (signal) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal";
  }
}

extern "C" void OnStopSignal(int signal) {
  const int saved_errno = errno;
  long long none_yet = 0;
  first_signal_ns.compare_exchange_strong(none_yet, MonotonicNanoseconds());  // before the flag: see below
  int no_signal = 0;
  // The first asks for the clean stop. A repeat within kRepeatedStopSignalWindow_s is the same request
  // delivered twice: timeout(1) signals its command and then its whole process group, and
  // the second copy took the default action and left the lock and the staging folder (the
  // intermittent exit 143 after a stop during a --resume). A later one while the clean stop
  // removes its files is ignored (that work is short); any other ends the run at once, after
  // removing what it would have removed (studies/io/emergency_cleanup.hpp).
  if (!stop_signal.compare_exchange_strong(no_signal, signal) &&
      MonotonicNanoseconds() - first_signal_ns.load() >= static_cast<long long>(kRepeatedStopSignalWindow_s * 1e9) &&
      !CleanupUnderway()) {
    // The cleanup runs on the main thread, which writes the products into the staging folder:
    // run on a case worker instead, it raced with a file the main thread was creating there.
    // The main thread's handler takes the same decision (the flag is set, the time only grows).
    if (!pthread_equal(pthread_self(), main_thread)) {
      ::pthread_kill(main_thread, signal);  // async-signal-safe, as pthread_self
      errno = saved_errno;
      return;
    }
    EndAtOnceAfterCleanup(signal, NameOf(signal));
  }
  errno = saved_errno;
}

}  // namespace

void InstallStopHandlers() {
  main_thread = pthread_self();
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  for (int signal : {SIGTERM, SIGINT, SIGHUP}) sigaddset(&action.sa_mask, signal);  // one handler at a time per thread
  action.sa_flags = SA_RESTART;  // system calls in progress (a write, waiting for gnuplot) go on
  for (int signal : {SIGTERM, SIGINT, SIGHUP}) ::sigaction(signal, &action, nullptr);
}

int StopSignal() { return stop_signal.load(); }

void ClearStopRequest() {
  stop_signal.store(0);
  first_signal_ns.store(0);
}

std::string SignalName(int signal) {
  switch (signal) {
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    default: return "signal " + std::to_string(signal);
  }
}

namespace {
std::mutex context_mutex;
StopContext* innermost_context = nullptr;  // guarded by context_mutex
}  // namespace

StopContext::StopContext(std::function<std::string()> what_is_kept) : what_is_kept_(std::move(what_is_kept)) {
  const std::lock_guard<std::mutex> lock(context_mutex);
  outer_ = innermost_context;
  innermost_context = this;
}

StopContext::~StopContext() {
  const std::lock_guard<std::mutex> lock(context_mutex);
  if (innermost_context == this) innermost_context = outer_;
}

void ThrowIfStopRequested(const std::string& where) {
  const int signal = StopSignal();
  if (signal == 0) return;
  std::string kept;
  {
    const std::lock_guard<std::mutex> lock(context_mutex);
    if (innermost_context && innermost_context->what_is_kept_) kept = "; " + innermost_context->what_is_kept_();
  }
  // A caller that already says what is kept (the output folder's own stop) is not repeated.
  if (!kept.empty() && where.find(kept.substr(2)) != std::string::npos) kept.clear();
  throw StopRequested(signal, "stopped by " + SignalName(signal) + " " + where + kept);
}

}  // namespace clutchopt
