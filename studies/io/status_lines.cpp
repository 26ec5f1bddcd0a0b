#include "studies/io/status_lines.hpp"

#include <algorithm>
#include <atomic>
#include <cstdarg>
#include <cstdio>

namespace clutchopt {
namespace {

std::atomic<bool> status_lines_on{true};
std::atomic<bool> line_open{false};  ///< the last status text did not end its line

}  // namespace

bool StatusLinesOn() { return status_lines_on.load(); }

void StatusLine(const char* format, ...) {
  if (!StatusLinesOn()) return;
  va_list arguments;
  va_start(arguments, format);
  char text[4096];
  const int length = std::vsnprintf(text, sizeof text, format, arguments);
  va_end(arguments);
  if (length < 0) return;
  std::fputs(text, stderr);  // a longer text is cut: status lines are short
  std::fflush(stderr);
  const std::size_t shown = std::min(static_cast<std::size_t>(length), sizeof text - 1);
  if (shown > 0) line_open.store(text[shown - 1] != '\n');
}

void Warning(const char* format, ...) {
  if (line_open.exchange(false)) std::fputc('\n', stderr);
  std::fputs("clutchopt: warning: ", stderr);
  va_list arguments;
  va_start(arguments, format);
  std::vfprintf(stderr, format, arguments);
  va_end(arguments);
  std::fputc('\n', stderr);
  std::fflush(stderr);
}

StatusLinesScope::StatusLinesScope(bool on) : before_(status_lines_on.exchange(on)) {}

StatusLinesScope::~StatusLinesScope() { status_lines_on.store(before_); }

}  // namespace clutchopt
