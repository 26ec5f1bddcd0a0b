// The key tables of the docs generated from the kinds' field lists (studies/io/key_table.hpp):
// `clutchopt section-keys` prints or rewrites them, tests/studies/section_key_docs_test.cpp checks
// that the committed docs equal them.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace clutchopt {

/// The key table (markdown) of every built-in kind whose keys are declared, by study-file key.
std::map<std::string, std::string> GeneratedKeyTables();

/// What the docs hold against the generated tables.
struct KeyTablesInDocs {
  std::vector<std::string> differing;  ///< "docs/doe.md: [[doe]]": a table that differs from the code
  std::vector<std::string> missing;    ///< kinds whose markers no page holds
};

/// Compares the tables between the markers of every docs/*.md page of `docs_folder` with the
/// generated ones; with `write`, rewrites those that differ (and then lists them as differing,
/// now written).
KeyTablesInDocs CompareKeyTables(const std::string& docs_folder, bool write);

}  // namespace clutchopt
