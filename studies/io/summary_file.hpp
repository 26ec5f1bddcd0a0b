// Reading a clutchopt summary.json that a study or parameter file refers to (a fit's for
// `diaphragm_fit`, an optimisation's for `design_from`), with the referring place's
// "file:line: field: PATH: " prefix in every message. The file is bounded before it is
// parsed: a regular file (not a folder, a device or a pipe) of at most kMaxSummaryFileBytes,
// JSON nested at most kMaxSummaryNesting levels. Fields are read with the type-tolerant
// helpers below, so a field of the wrong type reads as missing and is refused with the
// caller's message instead of escaping as a JSON library exception.
#pragma once

#include <cstdint>
#include <string>

#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

/// Largest summary.json accepted, bytes. The shipped summaries are at most 0.64 MB (an
/// optimisation's with every start); a fit's is at most 15 kB.
inline constexpr std::uintmax_t kMaxSummaryFileBytes = std::uintmax_t{4} << 20;
/// Deepest JSON nesting accepted (arrays and objects); clutchopt writes at most 6.
inline constexpr int kMaxSummaryNesting = 64;

/// The parsed file; InputError "PREFIX cannot open the file ...; expected EXPECTED",
/// "PREFIX N bytes; allowed at most ...", "PREFIX not valid JSON: ..." or
/// "PREFIX JSON nested deeper than 64 levels ...".
inline Json ReadSummaryFile(const std::string& path, const std::string& prefix, const std::string& expected) {
  std::string text;
  try {
    text = ReadInputFile(path, kMaxSummaryFileBytes);
  } catch (const InputError& error) {
    std::string what = error.what();
    if (const std::string shown = PathInMessage(path) + ": "; what.rfind(shown, 0) == 0) what.erase(0, shown.size());  // the prefix names the path already
    throw InputError(prefix + what + "; expected " + expected);
  }
  // nlohmann's parser keeps its own stack and does not overflow, but an input of brackets
  // only costs ~50 bytes of memory per byte; the depth is bounded by a pre-scan (brackets
  // outside strings) rather than a parser callback, which made the parse 3x slower.
  int depth = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\') ++k;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxSummaryNesting)
        throw InputError(prefix + "JSON nested deeper than " + std::to_string(kMaxSummaryNesting) + " levels; allowed at most " +
                         std::to_string(kMaxSummaryNesting) + "; expected " + expected);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  try {
    return Json::parse(text);
  } catch (const Json::parse_error& error) {
    throw InputError(prefix + "not valid JSON: " + error.what());
  }
}

/// object[key] when object is an object holding a string there, else `fallback`.
inline std::string JsonString(const Json& object, const char* key, const std::string& fallback = "") {
  if (!object.is_object()) return fallback;
  const auto found = object.find(key);
  return found != object.end() && found->is_string() ? found->get<std::string>() : fallback;
}

/// object[key] when object is an object holding a boolean there, else `fallback`.
inline bool JsonBool(const Json& object, const char* key, bool fallback = false) {
  if (!object.is_object()) return fallback;
  const auto found = object.find(key);
  return found != object.end() && found->is_boolean() ? found->get<bool>() : fallback;
}

/// object[key] when object is an object holding an array there, else an empty array.
inline const Json& JsonArray(const Json& object, const char* key) {
  static const Json empty = Json::array();
  if (!object.is_object()) return empty;
  const auto found = object.find(key);
  return found != object.end() && found->is_array() ? *found : empty;
}

}  // namespace clutchopt
