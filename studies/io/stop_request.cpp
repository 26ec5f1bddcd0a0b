#include "studies/io/stop_request.hpp"

#include <signal.h>

#include <atomic>
#include <mutex>
#include <utility>

namespace clutchopt {
namespace {

std::atomic<int> stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free, "the flag is set in a signal handler");

extern "C" void OnStopSignal(int signal) {
  // The second time, the default action: the user insists.
  if (stop_signal.exchange(signal) == signal) {
    ::signal(signal, SIG_DFL);
    ::raise(signal);
  }
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // system calls in progress (a write, waiting for gnuplot) go on
  for (int signal : {SIGTERM, SIGINT, SIGHUP}) ::sigaction(signal, &action, nullptr);
}

int StopSignal() { return stop_signal.load(); }

void ClearStopRequest() { stop_signal.store(0); }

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
