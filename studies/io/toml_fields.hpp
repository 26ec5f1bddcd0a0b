// Reading typed fields from study-file tables with messages that name the file, line
// and field ("fig13.toml:12: surface[1].x.points: expected an integer").
#pragma once

#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "studies/io/input_error.hpp"

namespace clutchopt {

/// A table of a study file, its file name and its dotted path for messages.
struct TomlContext {
  const toml::table& table;
  std::string file;
  std::string path;  ///< e.g. "surface[1]"; empty at top level

  /// "file:line: " of `node` (of the table when null); "command line: " for a node the
  /// command line set (StudyOptions::section_settings: such nodes have no source line).
  std::string Where(const toml::node* node) const {
    if (node && node->source().begin.line == 0 && table.source().begin.line != 0) return "command line: ";
    const long line = node ? static_cast<long>(node->source().begin.line)
                           : static_cast<long>(table.source().begin.line);
    return Location(file, line);
  }
  std::string Field(const std::string& key) const { return path.empty() ? key : path + "." + key; }

  /// Throws for any key not in `allowed`.
  void CheckKeys(std::initializer_list<const char*> allowed) const { CheckKeys(std::vector<std::string>(allowed.begin(), allowed.end())); }
  void CheckKeys(const std::vector<std::string>& allowed) const {
    for (const auto& [key, node] : table) {
      bool known = false;
      for (const auto& name : allowed) known = known || key.str() == name;
      if (!known) {
        std::string list;
        for (const auto& name : allowed) list += (list.empty() ? "" : ", ") + name;
        throw InputError(Where(&node) + Field(std::string(key.str())) + ": unknown key; expected one of: " + list);
      }
    }
  }

  std::optional<double> Number(const std::string& key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    if (const auto* i = node->as_integer()) return static_cast<double>(i->get());
    if (const auto* f = node->as_floating_point()) {
      if (f->get() != f->get() || f->get() - f->get() != 0.0)
        throw InputError(Where(node) + Field(key) + ": value is not finite; expected a finite number");
      return f->get();
    }
    throw InputError(Where(node) + Field(key) + ": expected a number");
  }
  double RequireNumber(const std::string& key) const {
    const auto value = Number(key);
    if (!value) throw InputError(Where(nullptr) + Field(key) + ": missing; a number is required");
    return *value;
  }
  std::optional<long long> Integer(const std::string& key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    if (const auto* i = node->as_integer()) return i->get();
    throw InputError(Where(node) + Field(key) + ": expected an integer" +
                     (node->is_floating_point() ? std::string(" (without a decimal point or exponent)") : std::string()));
  }
  /// An integer in [lower, upper], range-checked before any narrowing.
  std::optional<long long> Integer(const std::string& key, long long lower, long long upper) const {
    const auto value = Integer(key);
    if (value && (*value < lower || *value > upper))
      throw InputError(Where(table.get(key)) + Field(key) + ": " + std::to_string(*value) + " is out of range; allowed [" +
                       std::to_string(lower) + ", " + std::to_string(upper) + "]");
    return value;
  }
  std::optional<bool> Boolean(const std::string& key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    if (const auto* b = node->as_boolean()) return b->get();
    throw InputError(Where(node) + Field(key) + ": expected true or false");
  }
  std::optional<std::string> String(const std::string& key) const {
    const toml::node* node = table.get(key);
    if (!node) return std::nullopt;
    if (const auto* s = node->as_string()) return s->get();
    throw InputError(Where(node) + Field(key) + ": expected a string");
  }
  std::string RequireString(const std::string& key) const {
    const auto value = String(key);
    if (!value) throw InputError(Where(nullptr) + Field(key) + ": missing; a string is required");
    return *value;
  }
  /// A sub-table, or nullptr.
  const toml::table* Table(const std::string& key) const {
    const toml::node* node = table.get(key);
    if (!node) return nullptr;
    if (const auto* t = node->as_table()) return t;
    throw InputError(Where(node) + Field(key) + ": expected a table");
  }
};

/// The [[path.key]] array of tables, or nullptr when absent; throws when key is no array.
inline const toml::array* ArrayOfTables(const TomlContext& context, const std::string& key) {
  const toml::node* node = context.table.get(key);
  if (!node) return nullptr;
  const toml::array* array = node->as_array();
  if (!array) throw InputError(context.Where(node) + context.Field(key) + ": expected [[" + context.path + "." + key + "]] tables");
  return array;
}

/// Element `index` of that array as a context named "path.key[index+1]".
inline TomlContext Element(const TomlContext& parent, const toml::array& array, std::size_t index, const std::string& key) {
  const toml::node& node = array[index];
  const toml::table* table = node.as_table();
  const std::string path = parent.Field(key) + "[" + std::to_string(index + 1) + "]";
  if (!table) throw InputError(parent.Where(&node) + path + ": expected a table");
  return TomlContext{*table, parent.file, path};
}

}  // namespace clutchopt
