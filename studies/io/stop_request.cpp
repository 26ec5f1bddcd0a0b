#include "studies/io/stop_request.hpp"

#include <signal.h>

#include <atomic>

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

void ThrowIfStopRequested(const std::string& where) {
  if (const int signal = StopSignal()) throw StopRequested(signal, "stopped by " + SignalName(signal) + " " + where);
}

}  // namespace clutchopt
