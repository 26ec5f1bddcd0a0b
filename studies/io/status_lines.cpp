#include "studies/io/status_lines.hpp"

#include <atomic>
#include <cstdarg>
#include <cstdio>
#include <string>

namespace clutchopt {
namespace {

std::atomic<bool> status_lines_on{true};
std::atomic<bool> status_line_open{false};

}  // namespace

bool StatusLinesOn() { return status_lines_on.load(); }

void StatusLine(const char* format, ...) {
  if (!StatusLinesOn()) return;
  va_list arguments, again;
  va_start(arguments, format);
  va_copy(again, arguments);
  const int size = std::vsnprintf(nullptr, 0, format, arguments);
  va_end(arguments);
  if (size > 0) {
    std::string text(static_cast<std::size_t>(size) + 1, '\0');
    std::vsnprintf(text.data(), text.size(), format, again);
    text.pop_back();
    std::fputs(text.c_str(), stderr);
    status_line_open.store(text.back() != '\n');
  }
  va_end(again);
  std::fflush(stderr);
}

bool StatusLineOpen() { return status_line_open.load(); }

void Warning(const char* format, ...) {
  if (status_line_open.exchange(false)) std::fputc('\n', stderr);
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
