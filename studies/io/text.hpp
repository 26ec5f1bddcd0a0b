// Small text helpers for parsing user input and writing tables.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "model/format_number.hpp"  // FormatNumber: the text of a double, shared with analysis/
#include "model/plain_text.hpp"     // Trim, JoinNames, EscapedForMessage: shared with fit/ and optimize/

namespace clutchopt {

/// `text` as one CSV field (RFC 4180): as it is when it holds no comma, double quote or line
/// break, else in double quotes with each quote doubled. Names such as "upward, with spring"
/// stay one cell.
inline std::string CsvField(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

/// `text` as one CSV field always in double quotes (quotes doubled), line breaks written as
/// spaces so that a message stays one row (cases.csv's error column, the limits table).
inline std::string CsvQuotedLine(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

/// Offset of the first byte of `text` that is not part of valid UTF-8 (RFC 3629: no
/// overlong forms, no surrogates, at most U+10FFFF), or npos when all of it is. Written
/// here: a dozen lines, where a library (ICU, Boost.Locale) would be a large dependency
/// for one check. summary.json and the CSVs hold names as UTF-8 text, so a file or folder
/// name that is not UTF-8 is refused where it enters.
inline std::size_t FirstInvalidUtf8(const std::string& text) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char lead = byte(k);
    std::size_t length = lead < 0x80 ? 1 : (lead >> 5) == 0x6 ? 2 : (lead >> 4) == 0xE ? 3 : (lead >> 3) == 0x1E ? 4 : 0;
    if (length == 0 || k + length > text.size() || (length == 2 && lead < 0xC2) || (length == 4 && lead > 0xF4)) return k;
    for (std::size_t j = 1; j < length; ++j)
      if ((byte(k + j) >> 6) != 0x2) return k;
    if (length == 3 && ((lead == 0xE0 && byte(k + 1) < 0xA0) || (lead == 0xED && byte(k + 1) >= 0xA0))) return k;
    if (length == 4 && ((lead == 0xF0 && byte(k + 1) < 0x90) || (lead == 0xF4 && byte(k + 1) >= 0x90))) return k;
    k += length;
  }
  return std::string::npos;
}

/// What makes a character unfit for a name (a folder or a file name part): a control
/// character (C0 below U+0020, DEL, the C1 controls U+0080..U+009F, among them NEL U+0085),
/// a bidirectional control (U+202A..U+202E embeddings and overrides, U+2066..U+2069
/// isolates, the marks U+200E, U+200F, U+061C), which shows the text around it reordered
/// ("abc\u202Etxt.exe" reads "abcexe.txt"), or an invisible format character that makes two
/// different names look the same (U+00AD soft hyphen, U+180E, U+200B zero width space,
/// U+2028/U+2029 line and paragraph separators, U+2060..U+2064, U+206A..U+206F, U+FEFF,
/// U+FFF9..U+FFFB). U+200C/U+200D (ZWNJ, ZWJ) are kept: Persian, Indic scripts and emoji need
/// them. kNone for any other character.
enum class NameCharacterProblem { kNone, kControl, kBidirectional, kInvisible };
inline NameCharacterProblem NameCharacterProblemOf(char32_t c) {
  if (c < 0x20 || c == 0x7F || (c >= 0x80 && c <= 0x9F)) return NameCharacterProblem::kControl;
  if ((c >= 0x202A && c <= 0x202E) || (c >= 0x2066 && c <= 0x2069) || c == 0x200E || c == 0x200F || c == 0x061C)
    return NameCharacterProblem::kBidirectional;
  if (c == 0x00AD || c == 0x180E || c == 0x200B || c == 0x2028 || c == 0x2029 || (c >= 0x2060 && c <= 0x2064) ||
      (c >= 0x206A && c <= 0x206F) || c == 0xFEFF || (c >= 0xFFF9 && c <= 0xFFFB))
    return NameCharacterProblem::kInvisible;
  return NameCharacterProblem::kNone;
}

/// For a name that is valid UTF-8 (FirstInvalidUtf8): "" when no character is unfit
/// (NameCharacterProblemOf), else why, e.g. "contains a control character", "contains the
/// bidirectional control character U+202E" or "contains the invisible character U+200B".
inline std::string UnfitNameCharacter(const std::string& text) {
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char lead = static_cast<unsigned char>(text[k]);
    const std::size_t length = lead < 0x80 ? 1 : lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : 2;
    char32_t c = length == 1 ? lead : length == 2 ? lead & 0x1F : length == 3 ? lead & 0x0F : lead & 0x07;
    for (std::size_t j = 1; j < length && k + j < text.size(); ++j) c = (c << 6) | (static_cast<unsigned char>(text[k + j]) & 0x3F);
    k += length;
    char code[16];
    std::snprintf(code, sizeof code, "U+%04X", static_cast<unsigned>(c));
    switch (NameCharacterProblemOf(c)) {
      case NameCharacterProblem::kNone: continue;
      case NameCharacterProblem::kControl: return "contains a control character";
      case NameCharacterProblem::kBidirectional:
        return std::string("contains the bidirectional control character ") + code + ", which shows the text around it reordered";
      case NameCharacterProblem::kInvisible: return std::string("contains the invisible character ") + code;
    }
  }
  return "";
}

/// `text` safe to print on a terminal as one line: control characters (bytes below 0x20, DEL,
/// the C1 controls U+0080..U+009F, among them ESC and CSI, which start terminal escape
/// sequences), NUL and bytes that are not valid UTF-8 are written as \xNN; printable ASCII
/// and valid UTF-8 (units such as "µ", "±") stay as they are. Every message the CLI prints
/// goes through it; InputError applies it when constructed, so that a NUL inside a message
/// does not cut it short (what() is a C string).
inline std::string MessageText(const std::string& text) {
  std::string out;
  auto escape = [&](unsigned char c) {
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\x%02X", c);
    out += buffer;
  };
  for (std::size_t k = 0; k < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[k]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
      ++k;
      continue;
    }
    if (c < 0x80) {  // C0 control or DEL
      escape(c);
      ++k;
      continue;
    }
    const std::string rest = text.substr(k, 4);
    const std::size_t bad = FirstInvalidUtf8(rest);
    const std::size_t length = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : 2;
    const bool c1 = c == 0xC2 && k + 1 < text.size() && static_cast<unsigned char>(text[k + 1]) < 0xA0;
    if ((bad != std::string::npos && bad < length) || c1) {
      escape(c);
      ++k;
      continue;
    }
    out += text.substr(k, length);
    k += length;
  }
  return out;
}

/// A file or folder name as messages show it: as it is when it holds only printable ASCII
/// without a space, quote or backslash ("studies/fig13.toml", "bad.csv:1: ..."), else in single
/// quotes with every byte outside printable ASCII as \xNN ("' '", "'caf\xE9.csv'"): a
/// name of one space read as nothing before the colon.
inline std::string PathInMessage(const std::string& path) {
  bool plain = !path.empty();
  for (const unsigned char c : path) plain = plain && c > 0x20 && c < 0x7F && c != '\'' && c != '"' && c != '\\';
  return plain ? path : "'" + EscapedForMessage(path) + "'";
}

/// "'…old…' -> '…new…'" for the first line where two texts differ, for messages such as
/// --resume's "its cases changed since the recorded run": each side is cut to a window
/// around the first differing character (up to 40 bytes before it, 80 after), so a long
/// line shows the change, not the same first 160 bytes twice. "(nothing)" stands for a
/// missing line; control characters are shown as \xNN.
inline std::string FirstDifference(const std::string& recorded, const std::string& current) {
  auto lines = [](const std::string& text) {
    std::vector<std::string> out;
    std::size_t begin = 0;
    while (begin < text.size()) {
      const std::size_t end = std::min(text.find('\n', begin), text.size());
      out.push_back(text.substr(begin, end - begin));
      begin = end + 1;
    }
    return out;
  };
  const std::vector<std::string> a = lines(recorded), b = lines(current);
  for (std::size_t k = 0; k < std::max(a.size(), b.size()); ++k) {
    const std::string line_a = k < a.size() ? a[k] : "(nothing)";
    const std::string line_b = k < b.size() ? b[k] : "(nothing)";
    if (k < a.size() && k < b.size() && line_a == line_b) continue;
    std::size_t common = 0;
    while (common < line_a.size() && common < line_b.size() && line_a[common] == line_b[common]) ++common;
    const std::size_t from = common > 40 ? common - 40 : 0;
    auto window = [&](const std::string& line) {
      const std::string middle = from < line.size() ? line.substr(from, 120) : std::string();
      return (from > 0 ? "..." : "") + EscapedForMessage(middle) + (from + 120 < line.size() ? "..." : "");
    };
    return "'" + window(line_a) + "' -> '" + window(line_b) + "'";
  }
  return "signatures differ";
}

}  // namespace clutchopt
