// The key table of a section kind in the docs, generated from the kind's field lists
// (studies/io/setting_fields.hpp), so that a key's type, unit, range, default and meaning are
// written once, in the code. A docs page holds the table between two markers,
//   <!-- keys of [[doe]]: generated from the code by `clutchopt section-keys`, do not edit -->
//   | key | type, unit | range / default | meaning |
//   ...
//   <!-- end of keys of [[doe]] -->
// which `clutchopt section-keys --write DOCS` rewrites and tests/studies/section_key_docs_test.cpp
// compares with the code.
#pragma once

#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "studies/io/setting_fields.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

/// One row of a key table.
struct KeyRow {
  std::string key;            ///< "factors[].levels"
  std::string type;           ///< "integer", "number, N", "array of tables"
  std::string range_default;  ///< "[2, 1000]; required", "default 1"
  std::string meaning;
};

namespace key_table {

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

/// The docs' type of a member: number, integer, bool or string (or the entry's `type`).
template <class Member>
std::string TypeName(const Member&, const SettingInfo& info) {
  using T = std::decay_t<Member>;
  if constexpr (std::is_same_v<T, ReadBySection>) return info.type;
  else if constexpr (std::is_same_v<T, bool>) return "bool";
  else if constexpr (std::is_integral_v<T>) return "integer";
  else if constexpr (std::is_same_v<T, double> || std::is_same_v<T, std::optional<double>>) return "number";
  else if constexpr (std::is_enum_v<T> || std::is_same_v<T, std::string> || std::is_same_v<T, std::optional<std::string>>)
    return "string";
  else static_assert(sizeof(T) == 0, "a setting's member is a number, integer, bool, string, enum or ReadBySection");
}

/// The default a default-constructed member holds, as a study file writes it ("" for none).
template <class Member>
std::string DefaultText(const Member& value, const SettingInfo& info) {
  using T = std::decay_t<Member>;
  if constexpr (std::is_same_v<T, bool>) return value ? "true" : "false";
  else if constexpr (std::is_integral_v<T>) return std::to_string(value);
  else if constexpr (std::is_same_v<T, double>) return FormatNumber(value);
  else if constexpr (std::is_same_v<T, std::string>) return value.empty() ? std::string() : "\"" + value + "\"";
  else if constexpr (std::is_enum_v<T>) {
    const auto index = static_cast<std::size_t>(value);
    return index < info.values.size() ? std::string("\"") + info.values[index] + "\"" : std::string();
  } else return "";
}

}  // namespace key_table

/// The rows of a field list, its keys prefixed by `prefix` ("factors[]."), with the defaults
/// `defaults` holds (for settings whose defaults a reader sets before reading, such as an
/// [[optimize]] problem's solver settings).
template <class Settings, class FieldList>
std::vector<KeyRow> KeyRowsOf(Settings defaults, FieldList&& fields, const std::string& prefix = "") {
  std::vector<KeyRow> rows;
  fields(defaults, [&](auto& value, const SettingInfo& info) {
    using T = std::decay_t<decltype(value)>;
    KeyRow row;
    row.key = prefix + info.key;
    row.type = key_table::TypeName(value, info);
    if (info.unit[0] != '\0') row.type += std::string(", ") + info.unit;
    std::vector<std::string> parts;
    if constexpr (!std::is_same_v<T, ReadBySection> && !std::is_same_v<T, bool>)
      if (info.HasRange()) parts.push_back(setting_fields::RangeText(info, std::is_integral_v<T>));
    if (!info.values.empty()) {
      std::string list;
      for (const char* v : info.values) list += (list.empty() ? "" : ", ") + std::string("`") + v + "`";
      parts.push_back(list);
    }
    if (info.presence == Presence::required) {
      parts.push_back("required");
    } else if (info.presence == Presence::optional) {
      const std::string fallback = key_table::DefaultText(value, info);
      parts.push_back(fallback.empty() ? "optional" : "default `" + fallback + "`");
    }
    for (const auto& part : parts) row.range_default += (row.range_default.empty() ? "" : "; ") + part;
    row.meaning = info.description;
    rows.push_back(row);
  });
  return rows;
}

/// ... with the defaults of a default-constructed Settings.
template <class Settings, class FieldList>
std::vector<KeyRow> KeyRows(FieldList&& fields, const std::string& prefix = "") {
  return KeyRowsOf(Settings{}, std::forward<FieldList>(fields), prefix);
}

/// A cell's text with each '|' escaped ("\\|"), so that "max(|lower|, |upper|)" stays in its cell.
inline std::string MarkdownCell(const std::string& text) {
  std::string cell;
  for (char c : text) {
    if (c == '|') cell += '\\';
    cell += c;
  }
  return cell;
}

/// The markdown table of `rows`.
inline std::string KeyTableMarkdown(const std::vector<KeyRow>& rows) {
  std::string text = "| key | type, unit | range / default | meaning |\n|---|---|---|---|\n";
  for (const auto& row : rows)
    text += "| `" + MarkdownCell(row.key) + "` | " + MarkdownCell(row.type) + " | " + MarkdownCell(row.range_default) + " | " +
            MarkdownCell(row.meaning) + " |\n";
  return text;
}

/// The markers around the key table of kind `kind` ("doe").
inline std::string KeyTableBegin(const std::string& kind) {
  return "<!-- keys of [[" + kind + "]]: generated from the code by `clutchopt section-keys`, do not edit -->\n";
}
inline std::string KeyTableEnd(const std::string& kind) { return "<!-- end of keys of [[" + kind + "]] -->\n"; }

/// The text between the markers of `kind` in `page` (nullopt when the page has no such
/// table or its end marker is missing).
inline std::optional<std::string> KeyTableIn(const std::string& page, const std::string& kind) {
  const std::string begin = KeyTableBegin(kind), end = KeyTableEnd(kind);
  const auto from = page.find(begin);
  if (from == std::string::npos) return std::nullopt;
  const auto to = page.find(end, from + begin.size());
  if (to == std::string::npos) return std::nullopt;
  return page.substr(from + begin.size(), to - from - begin.size());
}

/// `page` with the text between the markers of `kind` replaced by `table` (the page as it
/// was when it has no such table).
inline std::string WithKeyTable(const std::string& page, const std::string& kind, const std::string& table) {
  const std::string begin = KeyTableBegin(kind), end = KeyTableEnd(kind);
  const auto from = page.find(begin);
  if (from == std::string::npos) return page;
  const auto to = page.find(end, from + begin.size());
  if (to == std::string::npos) return page;
  return page.substr(0, from + begin.size()) + table + page.substr(to);
}

}  // namespace clutchopt
