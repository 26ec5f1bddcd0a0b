#include "studies/section_key_docs.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "studies/io/input_error.hpp"
#include "studies/io/key_table.hpp"
#include "studies/section_kinds.hpp"

namespace clutchopt {

std::map<std::string, std::string> GeneratedKeyTables() {
  std::map<std::string, std::string> tables;
  for (const auto& [key, kind] : BuiltInSectionKinds()) {
    const std::vector<KeyRow> rows = kind.Keys();
    if (!rows.empty()) tables[key] = KeyTableMarkdown(rows);
  }
  return tables;
}

KeyTablesInDocs CompareKeyTables(const std::string& docs_folder, bool write) {
  namespace fs = std::filesystem;
  std::vector<fs::path> pages;
  for (const auto& entry : fs::directory_iterator(docs_folder))
    if (entry.is_regular_file() && entry.path().extension() == ".md") pages.push_back(entry.path());
  if (pages.empty()) throw InputError(docs_folder + ": no docs pages (*.md)");
  std::sort(pages.begin(), pages.end());
  KeyTablesInDocs result;
  for (const auto& [kind, table] : GeneratedKeyTables()) {
    bool found = false;
    for (const auto& page : pages) {
      std::ifstream in(page, std::ios::binary);
      std::stringstream text;
      text << in.rdbuf();
      const auto committed = KeyTableIn(text.str(), kind);
      if (!committed) continue;
      found = true;
      if (*committed == table) continue;
      result.differing.push_back(page.string() + ": [[" + kind + "]]");
      if (write) {
        std::ofstream out(page, std::ios::binary | std::ios::trunc);
        out << WithKeyTable(text.str(), kind, table);
        if (!out.flush()) throw InputError(page.string() + ": cannot write the key table of [[" + kind + "]]");
      }
    }
    if (!found) result.missing.push_back(kind);
  }
  return result;
}

}  // namespace clutchopt
