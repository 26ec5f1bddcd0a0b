// A number as a message states it, by the printf format the message's code uses ("%g",
// "%.6g", "%.9g"), so that a test can expect the exact text from an independently computed
// value.
#pragma once

#include <cstdio>
#include <string>

namespace clutchopt::testing {

inline std::string PrintfText(const char* format, double value) {
  char text[64];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

}  // namespace clutchopt::testing
