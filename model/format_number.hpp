// The text of a double in CSV files and messages: the shortest of "%.15g" and "%.17g" that
// reads back as the same double. Formed by std::to_chars with a precision, which the
// standard defines as printf's %.*g in the "C" locale (the same text), and read back by
// std::from_chars: several times faster than snprintf and strtod, which large cases.csv
// files spend most of their writing in (tests/model/format_number_test.cpp checks the text
// against snprintf's over random bit patterns).
#pragma once

#include <charconv>
#include <string>
#include <system_error>

namespace clutchopt {

/// Shortest round-trip-safe text of a double for CSV and messages ("%.17g" trimmed).
inline std::string FormatNumber(double value) {
  char buffer[40];
  auto written = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 15);
  double back = 0.0;
  const auto read = std::from_chars(buffer, written.ptr, back);
  if (read.ec != std::errc() || back != value)
    written = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 17);
  return std::string(buffer, written.ptr);
}

}  // namespace clutchopt
