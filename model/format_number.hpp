// The text of a double in CSV files and messages: the shortest of "%.15g" and "%.17g" that
// reads back as the same double.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace clutchopt {

/// Shortest round-trip-safe text of a double for CSV and messages ("%.17g" trimmed).
inline std::string FormatNumber(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  if (std::strtod(buffer, nullptr) != value) std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace clutchopt
