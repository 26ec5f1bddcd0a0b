// The text of a double in CSV files and messages: the shortest of "%.15g" and "%.17g" that
// reads back as the same double. Formed by std::to_chars with a precision, which the
// standard defines as printf's %.*g in the "C" locale (the same text), and read back by
// std::from_chars: several times faster than snprintf and strtod, which large cases.csv
// files spend most of their writing in (tests/model/format_number_test.cpp checks the text
// against snprintf's over random bit patterns).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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

/// The text of a double a person reads in a message: FormatNumber's "%.15g" when it reads
/// back as the same double (100000, 0.1, 15), else the shortest text that does (std::to_chars
/// without a precision): 1/3 as 0.3333333333333333, where FormatNumber gives
/// 0.33333333333333331; -0 as 0.
inline std::string FormatShortest(double value) {
  if (value == 0.0) return "0";
  char buffer[40];
  auto written = std::to_chars(buffer, buffer + sizeof buffer, value, std::chars_format::general, 15);
  double back = 0.0;
  const auto read = std::from_chars(buffer, written.ptr, back);
  if (read.ec != std::errc() || back != value) written = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, written.ptr);
}

/// The upper end of an allowed range as text: `largest` in 9 significant digits, rounded
/// down when "%.9g" would round it up, so that every value up to the one stated is accepted:
/// the largest 9-digit decimal not above `largest` (one unit of the 9th digit below what
/// "%.9g" gave; subtracting a relative 1e-9 first could round up again: 2252.8855694786
/// gave "2252.88557").
inline std::string FormatAtMost(double largest) {
  char digits[40];
  std::snprintf(digits, sizeof digits, "%.9g", largest);
  if (!(std::strtod(digits, nullptr) > largest)) return digits;
  char scientific[40];
  std::snprintf(scientific, sizeof scientific, "%.8e", largest);  // the same 9 digits: d.dddddddde±X
  const bool negative = scientific[0] == '-';
  long long mantissa = 0;  // the 9 digits as an integer
  const char* p = scientific + (negative ? 1 : 0);
  for (; *p != '\0' && *p != 'e'; ++p)
    if (*p != '.') mantissa = mantissa * 10 + (*p - '0');
  int exponent = std::atoi(p + 1);
  mantissa += negative ? 1 : -1;  // one unit toward minus infinity
  if (mantissa == 99999999) {     // 1.00000000eX less one unit: 9.99999999e(X-1)
    mantissa = 999999999;
    --exponent;
  } else if (mantissa == 1000000000) {  // -9.99999999eX less one unit: -1.00000000e(X+1)
    mantissa = 100000000;
    ++exponent;
  }
  std::snprintf(scientific, sizeof scientific, "%s%lld.%08llde%d", negative ? "-" : "", mantissa / 100000000,
                mantissa % 100000000, exponent);
  std::snprintf(digits, sizeof digits, "%.9g", std::strtod(scientific, nullptr));
  return digits;
}

}  // namespace clutchopt
