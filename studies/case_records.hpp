// Small helpers for writing a many-case kind's products from the engine's records.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "studies/engine/case_section.hpp"

namespace clutchopt {

/// Records ordered by id (the engine hands them so; a test loop may not).
inline std::vector<const engine::CaseRecord*> OrderedRecords(const std::vector<engine::CaseRecord>& records) {
  std::vector<const engine::CaseRecord*> ordered;
  for (const auto& r : records) ordered.push_back(&r);
  std::stable_sort(ordered.begin(), ordered.end(), [](const auto* a, const auto* b) { return a->id < b->id; });
  return ordered;
}

/// A CSV field in double quotes (quotes doubled, line breaks as spaces).
inline std::string CsvText(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += "\"\"";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out + "\"";
}

}  // namespace clutchopt
