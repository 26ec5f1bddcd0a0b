// Status lines on stderr: what a run is doing and has done (a section starting, its estimated
// work, the solver running, what was written). `clutchopt run --no-progress` turns them off
// for the run, so that stderr then holds nothing but warnings and errors, which are printed
// with Warning (or std::fprintf), whatever this says. On by default (every other command).
#pragma once

namespace clutchopt {

/// Whether StatusLine prints (process-wide; thread-safe).
bool StatusLinesOn();

/// printf-style text to stderr, flushed, while status lines are on; nothing otherwise.
void StatusLine(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// True when the last StatusLine text did not end its line ("[1/2] optimize sizing ... ipopt"),
/// so that a message printed now starts with a newline. Async-signal-safe.
bool StatusLineOpen();

/// "clutchopt: warning: " and the printf-style text, one line on stderr, also with status
/// lines off; a status line left open ("[4/18] quasi_static NAME ...") is ended first, so
/// that the warning starts its own line.
void Warning(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// Turns status lines on or off for its lifetime, then back to what they were.
class StatusLinesScope {
 public:
  explicit StatusLinesScope(bool on);
  ~StatusLinesScope();
  StatusLinesScope(const StatusLinesScope&) = delete;
  StatusLinesScope& operator=(const StatusLinesScope&) = delete;

 private:
  bool before_;
};

}  // namespace clutchopt
