// Helpers for reading the arrays of many-case sections ([[doe]], [[montecarlo]],
// [[sensitivity]]) with "file:line: field: what; allowed ..." messages (their numbers:
// studies/io/setting_fields.hpp).
#pragma once

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"

namespace clutchopt::section_fields {

/// "a, b, c" (model/plain_text.hpp's JoinNames, under the name the key readers use).
inline std::string Join(const std::vector<std::string>& names) { return JoinNames(names); }

inline bool Contains(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

/// 1-40 characters a-z, 0-9, _.
inline bool IsPlainName(const std::string& name) {
  if (name.empty() || name.size() > 40) return false;
  for (char c : name)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

/// An array under `key` (nullptr when absent), or InputError.
inline const toml::array* ArrayOf(const TomlContext& c, const std::string& key) {
  const toml::node* node = c.table.get(key);
  if (!node) return nullptr;
  if (const auto* array = node->as_array()) return array;
  throw InputError(c.Where(node) + c.Field(key) + ": expected an array");
}

/// The table of element `index` (0-based) of an array, as a context "key[index+1]".
inline TomlContext ElementTable(const TomlContext& c, const std::string& key, const toml::array& array, std::size_t index) {
  const toml::node& element = array[index];
  const std::string path = c.Field(key) + "[" + std::to_string(index + 1) + "]";
  const toml::table* table = element.as_table();
  if (!table) throw InputError(c.Where(&element) + path + ": expected a table { ... }");
  return TomlContext{*table, c.file, path};
}

}  // namespace clutchopt::section_fields
