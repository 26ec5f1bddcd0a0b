// Plain-text helpers that several layers need for messages and input files: one copy here,
// at the bottom of the layers, as model/format_number.hpp is for numbers. No physics.
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace clutchopt {

/// `s` without leading and trailing spaces, tabs, carriage returns and line feeds.
inline std::string Trim(const std::string& s) {
  const auto begin = s.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  const auto end = s.find_last_not_of(" \t\r\n");
  return s.substr(begin, end - begin + 1);
}

/// "a, b, c": names joined as a message offers them (allowed values, known outputs).
inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

/// `text` with every byte outside printable ASCII written as \xNN, for messages: a name's
/// (a study file's key, a data file's column) invalid or control bytes never reach the
/// terminal raw.
inline std::string EscapedForMessage(const std::string& text) {
  std::string out;
  for (unsigned char c : text) {
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
      out += buffer;
    }
  }
  return out;
}

}  // namespace clutchopt
