// The include rules of the source tree (docs/architecture.md), checked by reading every
// `#include` of every library file. Every target compiles with the repository root as its
// include root, so the linker cannot keep a lower layer from including a higher one; this
// check does.
//
// Libraries, lowest first; a file may include files of its own library and of lower ones:
//   model ← fit ← uq ← simulate ← optimize ← analysis ← studies
// Below studies/, no file reads or writes files or study formats: no <fstream>,
// <filesystem>, <iostream>, toml++, nlohmann/json, CLI11, SQLite or MPI.
// Inside studies/, by folder:
//   cli/     may include anything of studies/
//   (root)   the runner: kinds/, io/, engine/ and the root, not cli/
//   kinds/   io/, engine/, kinds/ support files and its own kind's files; no other kind, no
//            runner, no cli/. A kind is the files kinds/NAME_section.* and kinds/NAME_output.*;
//            the other files of kinds/ (the kinds' table types, shared optimize code) are
//            support, which includes no kind.
//   io/      io/ only
//   engine/  engine/ and io/ (input errors, the stop request)
// Only studies/engine/ includes <sqlite3.h> and <mpi.h>; only studies/cli/ includes CLI11.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

namespace clutchopt::testing {

struct SourceFile {
  std::string path;  ///< from the repository root, e.g. "studies/kinds/doe_section.cpp"
  std::string text;
};

namespace layering_detail {

inline int LibraryRank(const std::string& library) {
  static const std::vector<std::string> order{"model", "fit", "uq", "simulate", "optimize", "analysis", "studies"};
  auto it = std::find(order.begin(), order.end(), library);
  return it == order.end() ? -1 : static_cast<int>(it - order.begin());
}

inline std::string FirstComponent(const std::string& path) { return path.substr(0, path.find('/')); }

/// "cli", "kinds", "io", "engine" or "runner" (a file at studies/'s root).
inline std::string StudiesPart(const std::string& path) {
  const std::string rest = path.substr(std::string("studies/").size());
  const auto slash = rest.find('/');
  return slash == std::string::npos ? "runner" : rest.substr(0, slash);
}

/// The kind of a kinds/ file ("doe" for kinds/doe_section.cpp), "" for a support file.
inline std::string KindOf(const std::string& path) {
  std::string stem = path.substr(path.rfind('/') + 1);
  stem = stem.substr(0, stem.rfind('.'));
  for (const std::string& suffix : std::vector<std::string>{"_section", "_output"})
    if (stem.size() > suffix.size() && stem.ends_with(suffix)) return stem.substr(0, stem.size() - suffix.size());
  return "";
}

inline bool IsSystemHeaderForbiddenBelowStudies(const std::string& header) {
  for (const char* prefix : {"fstream", "filesystem", "iostream", "toml++", "nlohmann", "CLI/", "sqlite3", "mpi.h"})
    if (header.starts_with(prefix)) return true;
  return false;
}

/// Why `includer` may not include the project file `included` ("" when it may).
inline std::string ProjectIncludeRule(const std::string& includer, const std::string& included) {
  const std::string from = FirstComponent(includer), to = FirstComponent(included);
  const int from_rank = LibraryRank(from), to_rank = LibraryRank(to);
  if (to_rank < 0) return "a library includes only library files (" + to + "/ is not one)";
  if (to_rank > from_rank) return from + "/ is below " + to + "/ (model <- fit <- uq <- simulate <- optimize <- analysis <- studies)";
  if (from != "studies" || to != "studies") return "";
  const std::string from_part = StudiesPart(includer), to_part = StudiesPart(included);
  if (from_part == "cli") return "";
  if (to_part == "cli") return "only studies/cli/ includes studies/cli/";
  if (from_part == "runner") return "";
  if (to_part == "runner") return "only studies/cli/ and the runner include the runner (studies/*.hpp)";
  if (from_part == "io" && to_part != "io") return "studies/io/ includes only studies/io/";
  if (from_part == "engine" && to_part != "engine" && to_part != "io") return "studies/engine/ includes only studies/engine/ and studies/io/";
  if (from_part == "kinds" && to_part == "kinds") {
    const std::string from_kind = KindOf(includer), to_kind = KindOf(included);
    if (to_kind.empty() || to_kind == from_kind) return "";
    if (from_kind.empty()) return "a kinds/ support file includes no kind (" + to_kind + ")";
    return "a kind includes no other kind (" + from_kind + " includes " + to_kind + ")";
  }
  return "";
}

inline std::string SystemIncludeRule(const std::string& includer, const std::string& header) {
  const std::string library = FirstComponent(includer);
  if (library != "studies") return IsSystemHeaderForbiddenBelowStudies(header) ? library + "/ reads and writes no files or formats" : "";
  const std::string part = StudiesPart(includer);
  if ((header.starts_with("sqlite3") || header.starts_with("mpi.h")) && part != "engine") return "only studies/engine/ uses SQLite and MPI";
  if (header.starts_with("CLI/") && part != "cli") return "only studies/cli/ uses CLI11";
  return "";
}

}  // namespace layering_detail

/// Every broken rule as "path:line: includes X: why", in file order.
inline std::vector<std::string> IncludeRuleViolations(const std::vector<SourceFile>& files) {
  using namespace layering_detail;
  std::vector<std::string> violations;
  for (const auto& file : files) {
    if (LibraryRank(FirstComponent(file.path)) < 0) continue;  // tests/, bench/, fuzz/, ...
    std::size_t start = 0;
    int line_number = 0;
    while (start <= file.text.size()) {
      const auto end = std::min(file.text.find('\n', start), file.text.size());
      const std::string line = file.text.substr(start, end - start);
      ++line_number;
      start = end + 1;
      const auto first = line.find_first_not_of(" \t");
      if (first == std::string::npos || line.compare(first, 1, "#") != 0) continue;
      const auto directive = line.find_first_not_of(" \t", first + 1);
      if (directive == std::string::npos || line.compare(directive, 7, "include") != 0) continue;
      const auto open = line.find_first_of("\"<", directive + 7);
      if (open == std::string::npos) continue;
      const auto close = line.find(line[open] == '"' ? '"' : '>', open + 1);
      if (close == std::string::npos) continue;
      const std::string target = line.substr(open + 1, close - open - 1);
      const std::string why = line[open] == '"' ? ProjectIncludeRule(file.path, target) : SystemIncludeRule(file.path, target);
      if (!why.empty())
        violations.push_back(file.path + ":" + std::to_string(line_number) + ": includes " + target + ": " + why);
    }
  }
  return violations;
}

}  // namespace clutchopt::testing
