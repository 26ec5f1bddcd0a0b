#include "studies/io/status_lines.hpp"

#include <atomic>
#include <cstdarg>
#include <cstdio>

namespace clutchopt {
namespace {

std::atomic<bool> status_lines_on{true};

}  // namespace

bool StatusLinesOn() { return status_lines_on.load(); }

void StatusLine(const char* format, ...) {
  if (!StatusLinesOn()) return;
  va_list arguments;
  va_start(arguments, format);
  std::vfprintf(stderr, format, arguments);
  va_end(arguments);
  std::fflush(stderr);
}

StatusLinesScope::StatusLinesScope(bool on) : before_(status_lines_on.exchange(on)) {}

StatusLinesScope::~StatusLinesScope() { status_lines_on.store(before_); }

}  // namespace clutchopt
