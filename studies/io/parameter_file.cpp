#include "studies/io/parameter_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "studies/io/decimal_number.hpp"
#include "studies/io/diaphragm_fit.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

namespace clutchopt {
namespace {

bool IsChoiceKey(const std::string& key) {
  return key == "parameter_set" || key == "diaphragm" || key == "piston_arm_model" || key == "diaphragm_fit";
}

// Flattens nested tables into dotted keys with the line each value stands on.
void Flatten(const toml::table& table, const std::string& prefix, const std::string& file,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [key, node] : table) {
    const std::string name = prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
    if (const auto* sub = node.as_table()) {
      Flatten(*sub, name, file, out);
    } else {
      out.emplace_back(name, &node);
    }
  }
}

}  // namespace

void CheckInputFile(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  RefuseEmptyPath(path, "input file");  // the callers name the field first; this is the last guard
  if (const std::string component = InvalidUtf8Component(path); !component.empty())
    throw InputError("'" + EscapedForMessage(path) + "': " + component + "; summary.json records every input's name as UTF-8 "
                     "text: rename " + (component.starts_with("the file") ? "the file" : "that folder"));
  RecordInputFile(path);  // an output folder holding it is refused (studies/io/input_files.hpp)
  CheckFileKindAndSize(path, max_bytes);
}

void CheckFileKindAndSize(const std::string& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  // A name too long or a folder that may not be searched is not "it does not exist".
  if (error && error != std::errc::no_such_file_or_directory && error != std::errc::not_a_directory)
    throw InputError(PathInMessage(path) + ": cannot open the file (" + error.message() + ")");
  if (!fs::exists(status)) throw InputError(PathInMessage(path) + ": cannot open the file (it does not exist)");
  if (status.type() != fs::file_type::regular)
    throw InputError(PathInMessage(path) + ": not a regular file (" +
                     std::string(status.type() == fs::file_type::directory ? "a folder" : "a device, pipe or socket") +
                     "); allowed: a regular file");
  // One this user may not read: said here, with the reason, so that a caller that names the
  // key (parameters_file, diaphragm_fit) names it too (it was "cannot open the file" alone).
  if (::access(path.c_str(), R_OK) != 0)
    throw InputError(PathInMessage(path) + ": cannot open the file (" + std::strerror(errno) + ")");
  const std::uintmax_t size = fs::file_size(path, error);
  if (error) throw InputError(PathInMessage(path) + ": cannot read the file size: " + error.message());
  if (size > max_bytes)
    throw InputError(PathInMessage(path) + ": " + std::to_string(size) + " bytes; allowed at most " + std::to_string(max_bytes) + " bytes");
}

std::string ReadInputFile(const std::string& path, std::uintmax_t max_bytes) {
  CheckInputFile(path, max_bytes);
  // Read in blocks up to the bound, whatever the size the file system states: a file under
  // /proc (st_size 0, with content) was read as empty, and a file growing while it is read
  // is still bounded.
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(PathInMessage(path) + ": cannot open the file (" + std::strerror(errno) + ")");
  std::string text;
  char block[65536];
  while (in.read(block, sizeof block) || in.gcount() > 0) {
    text.append(block, static_cast<std::size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(PathInMessage(path) + ": more than " + std::to_string(max_bytes) + " bytes; allowed at most " +
                       std::to_string(max_bytes) + " bytes");
  }
  if (in.bad()) throw InputError(PathInMessage(path) + ": cannot read the file");
  return text;
}

// toml++ parses and frees nested tables and arrays recursively, so a table header
// nested 100 000 deep overflows the stack (it has no limit of its own for dotted keys).
// This cheap pre-scan bounds the nesting before parsing. Its depth is the number of open
// brackets and braces plus the dots of the keys on the way there (and of the header the
// line is under); a decimal point in a number counts too, so it errs on the deep side by
// about one. Strings and comments are skipped. Hand-written because no library offers a
// bounded TOML parse.
void CheckTomlNesting(std::string_view text, const std::string& path) {
  std::vector<int> open_dots;  // dots when each open bracket or brace was opened
  int dots = 0, header_dots = 0;
  bool line_start = true, in_header = false;
  long line = 1;
  auto too_deep = [&] {
    throw InputError(Location(path, line) + "TOML nesting deeper than " + std::to_string(kMaxTomlNesting) +
                     " levels (tables, dotted keys, arrays, inline tables); allowed at most " +
                     std::to_string(kMaxTomlNesting));
  };
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (c == '\n') {
      ++line;
      line_start = true;
      dots = open_dots.empty() ? header_dots : open_dots.back();
      continue;
    }
    if (c == '#') {
      while (k + 1 < text.size() && text[k + 1] != '\n') ++k;
      continue;
    }
    if (c == '"' || c == '\'') {
      const bool triple = text.substr(k, 3) == std::string(3, c);
      std::size_t j = k + (triple ? 3 : 1);
      for (; j < text.size(); ++j) {
        if (c == '"' && text[j] == '\\') {
          ++j;
          continue;
        }
        if (text[j] == '\n') {
          if (!triple) break;  // an unterminated string: toml++ reports it
          ++line;
        }
        if (triple ? text.substr(j, 3) == std::string(3, c) : text[j] == c) break;
      }
      k = triple ? j + 2 : j;
      if (k < text.size() && text[k] == '\n') --k;  // count the line break above
      line_start = false;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (c == '[' || c == '{') {
      if (c == '[' && line_start && open_dots.empty()) in_header = true, dots = 0;
      open_dots.push_back(dots);
    } else if (c == ']' || c == '}') {
      if (!open_dots.empty()) open_dots.pop_back();
      if (open_dots.empty() && in_header) in_header = false, header_dots = dots + 1;
    } else if (c == ',') {
      dots = open_dots.empty() ? header_dots : open_dots.back();
    } else if (c == '.') {
      ++dots;
    }
    line_start = false;
    if (static_cast<long>(open_dots.size()) + dots > kMaxTomlNesting) too_deep();
  }
}

namespace {

void RefuseNonDecimalIntegersIn(const toml::node& node, const std::string& key, const std::string& file) {
  if (const auto* table = node.as_table()) {
    for (const auto& [name, child] : *table)
      RefuseNonDecimalIntegersIn(child, key.empty() ? std::string(name.str()) : key + "." + std::string(name.str()), file);
  } else if (const auto* array = node.as_array()) {
    for (std::size_t k = 0; k < array->size(); ++k)
      RefuseNonDecimalIntegersIn((*array)[k], key + "[" + std::to_string(k + 1) + "]", file);
  } else if (const auto* integer = node.as_integer()) {
    const toml::value_flags flags = integer->flags();
    if (flags == toml::value_flags::none) return;
    const char* form = flags == toml::value_flags::format_as_hexadecimal ? "hexadecimal"
                       : flags == toml::value_flags::format_as_octal     ? "octal"
                                                                          : "binary";
    const auto line = static_cast<long>(node.source().begin.line);
    throw InputError((file.empty() ? std::string("command line: ") : Location(file, line)) + key + ": an integer written in " +
                     form + "; write it in decimal (" + std::to_string(integer->get()) + ")");
  }
}

}  // namespace

void RefuseNonDecimalIntegers(const toml::table& table, const std::string& file, const std::string& prefix) {
  RefuseNonDecimalIntegersIn(table, prefix, file);
}

toml::table ParseTomlFile(const std::string& path) {
  std::string text = ReadInputFile(path, kMaxTomlFileBytes);
  if (text.starts_with("\xEF\xBB\xBF")) text.erase(0, 3);  // a UTF-8 byte-order mark (some editors write one)
  CheckTomlNesting(text, path);
  try {
    toml::table table = toml::parse(text, path);
    RefuseNonDecimalIntegers(table, path);
    return table;
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    std::ostringstream message;
    message << Location(path, static_cast<long>(begin.line)) << "TOML syntax error: " << error.description();
    if (std::string(error.description()).find("File could not be opened") != std::string::npos)
      throw InputError(PathInMessage(path) + ": cannot open the file");
    throw InputError(message.str());
  }
}

void ParameterBuilder::AddTable(const TomlContext& context) {
  const toml::table& table = context.table;
  const std::string& file = context.file;
  std::vector<std::pair<std::string, const toml::node*>> flat;
  Flatten(table, "", file, flat);
  const int source = ++sources_;
  for (const auto& [key, node] : flat) {
    const std::string where = Location(file, static_cast<long>(node->source().begin.line));
    Entry entry{key, "", std::nullopt, where.substr(0, where.size() - 2), source};
    // A study's top-level key below [parameters]: TOML puts every key after a [table] header
    // into that table, and the key was refused as "expected a number, got a string".
    if (key == "parameters_file" || key == "name" || key == "description")
      throw InputError(where + key + ": not a parameter but a study file's top-level key; " +
                       (context.path == "parameters"
                            ? "here it stands inside [parameters] (TOML puts every key below a [table] header into that "
                              "table); allowed: at the top of the study, above the [parameters] line"
                            : "allowed: in the study file, above its [parameters] line, not in a parameter file"));
    if (key == "diaphragm_fit" && node->is_array()) {  // several fits, e.g. piston force and normal force
      for (const auto& element : *node->as_array()) {
        const auto* path = element.as_string();
        if (!path) throw InputError(where + key + ": expected a string or an array of strings");
        RefuseEmptyPath(path->get(), Location(file, static_cast<long>(element.source().begin.line)) + key);
        entries_.push_back({key, (std::filesystem::path(file).parent_path() / path->get()).lexically_normal().string(), std::nullopt, entry.where, source});
        RecordInputFile(entries_.back().text, Location(file, static_cast<long>(element.source().begin.line)) + key);
      }
      continue;
    }
    if (IsChoiceKey(key)) {
      const auto* text = node->as_string();
      if (!text) throw InputError(where + key + ": expected a string");
      entry.text = text->get();
      // diaphragm_fit: a fit's summary.json, relative to the parameter file.
      if (key == "diaphragm_fit") {
        RefuseEmptyPath(entry.text, where + key);
        entry.text = (std::filesystem::path(file).parent_path() / entry.text).lexically_normal().string();
        RecordInputFile(entry.text, where + key);
      }
    } else if (const auto* integer = node->as_integer()) {
      entry.number = static_cast<double>(integer->get());
    } else if (const auto* floating = node->as_floating_point()) {
      entry.number = floating->get();
      if (!std::isfinite(*entry.number))
        throw InputError(where + key + ": value is not finite (nan or inf); expected a finite number");
    } else {
      throw InputError(where + key + ": expected a number, got a " +
                       std::string(node->is_string() ? "string" : node->is_boolean() ? "boolean" : node->is_array() ? "array" : "non-number"));
    }
    entries_.push_back(std::move(entry));
  }
}

void ParameterBuilder::AddFile(const std::string& path) {
  const toml::table table = ParseTomlFile(path);
  AddTable(TomlContext{table, path, ""});
}

void ParameterBuilder::AddAssignment(const std::string& assignment) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0)
    throw InputError("--set " + assignment + ": expected name=value, e.g. --set spring.stiffness=7e4");
  // Numbers as written, no blanks around them (" 7e4" is a quoting slip): the key is not
  // trimmed either, so "--set ' spring.stiffness=7e4'" is an unknown key, not the stiffness.
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  Entry entry{key, "", std::nullopt, "--set", kCommandLine};
  if (IsChoiceKey(Trim(key))) {
    entry.key = Trim(key);
    entry.text = Trim(value);
    if (entry.key == "diaphragm_fit") {
      RefuseEmptyPath(entry.text, "--set diaphragm_fit");
      RecordInputFile(entry.text, "--set diaphragm_fit");
    }
  } else {
    const auto number = ParseDecimalNumber(value);
    if (!number)
      throw InputError("--set " + key + ": '" + value + "' is not a finite number in plain decimal notation; allowed: " +
                       std::string(kDecimalNumberForm));
    entry.number = *number;
  }
  entries_.push_back(std::move(entry));
}

ResolvedParameters ParameterBuilder::Resolve() const {
  ResolvedParameters resolved;
  std::string arm_model = "as-printed";
  for (const auto& entry : entries_) {
    if (entry.key == "parameter_set") resolved.parameter_set = entry.text;
    if (entry.key == "diaphragm") resolved.diaphragm = entry.text;
    if (entry.key == "piston_arm_model") arm_model = entry.text;
  }
  auto where_of = [&](const std::string& key) {
    std::string where = "(default)";
    for (const auto& entry : entries_)
      if (entry.key == key) where = entry.where;
    return where;
  };
  try {
    resolved.params = NamedParameterSet<double>(resolved.parameter_set);
  } catch (const std::invalid_argument& error) {
    throw InputError(where_of("parameter_set") + ": parameter_set: " + error.what());
  }
  try {
    resolved.params.diaphragm = NamedDiaphragm<double>(resolved.diaphragm);
  } catch (const std::invalid_argument& error) {
    throw InputError(where_of("diaphragm") + ": diaphragm: " + error.what());
  }
  try {
    resolved.params.piston_arm_model = ParsePistonArmModel(arm_model);
  } catch (const std::invalid_argument& error) {
    throw InputError(where_of("piston_arm_model") + ": piston_arm_model: " + error.what());
  }
  for (const auto& entry : entries_)
    if (entry.key == "diaphragm_fit") ApplyDiaphragmFit(entry.text, entry.where, resolved.params.diaphragm, resolved.origin);
  // A named diaphragm and a diaphragm_fit are two different laws: the fit's replaced the
  // name's while summary.json named the diaphragm (review of 27069c5). Refused, as below the
  // study (studies/io/section_diaphragm.hpp), in whichever sources the two were set.
  const auto named = std::find_if(entries_.rbegin(), entries_.rend(), [](const Entry& e) { return e.key == "diaphragm"; });
  if (const FittedDiaphragmFields fitted = FittedDiaphragm(resolved.origin); named != entries_.rend() && !fitted.fields.empty())
    throw InputError(named->where + ": diaphragm = \"" + named->text + "\": conflicts with the diaphragm_fit at " + fitted.origin +
                     ", which sets " + fitted.fields + "; the fitted laws would replace the named diaphragm's; allowed: a "
                     "named diaphragm or a diaphragm_fit, not both (remove one of the two)");
  // The field each entry sets, for the once-per-source rule: (source, field) -> entry.
  std::map<std::pair<int, std::string>, const Entry*> set_in_source;
  auto once_per_source = [&](const Entry& entry, const std::string& field) {
    const auto [it, inserted] = set_in_source.emplace(std::pair{entry.source, field}, &entry);
    if (inserted) return;
    const Entry& first = *it->second;
    const std::string how = first.key == entry.key ? "again" : "again (as " + entry.key + ")";
    throw InputError(entry.where + ": " + entry.key + ": sets " + field + " " + how + "; first set at " + first.where +
                     (first.key == entry.key ? "" : " as " + first.key) +
                     "; allowed: each parameter once per file or table, and once on the command line");
  };
  for (const auto& entry : entries_)
    if (IsChoiceKey(entry.key) && entry.key != "diaphragm_fit") once_per_source(entry, entry.key);
  // The entry that set each field last, and its unit as written ("mm" for a NAME_mm key):
  // a refusal names the key and value the user wrote, not the SI field.
  std::map<std::string, std::pair<const Entry*, std::string>> written;
  for (const auto& entry : entries_) {
    if (IsChoiceKey(entry.key)) continue;
    std::string field = entry.key;
    double scale = 1.0;
    FieldInfo info{};
    double* target = FindField(resolved.params, field, &info);
    if (!target && field.size() > 3 && field.ends_with("_mm")) {
      field = field.substr(0, field.size() - 3);
      target = FindField(resolved.params, field, &info);
      if (target && std::string(info.unit) != "m")
        throw InputError(entry.where + ": " + entry.key + ": only lengths (unit m) take a _mm key; " + field +
                         " is in " + info.unit);
      scale = 1e-3;
    }
    if (!target) throw InputError(entry.where + ": " + UnknownParameterMessage(entry.key));
    once_per_source(entry, field);
    *target = *entry.number * scale;
    resolved.origin[field] = entry.where;
    written[field] = {&entry, scale == 1.0 ? std::string(info.unit) : std::string("mm")};
  }
  try {
    Validate(resolved.params);
  } catch (const ValidationError& error) {
    const std::string& field = error.field();
    const std::string what = error.what();
    const std::string detail = what.rfind(field + ": ", 0) == 0 ? what.substr(field.size() + 2) : what;
    auto as_written = [](const std::pair<const Entry*, std::string>& set) {
      return set.first->key + " = " + FormatNumber(*set.first->number) + (set.second == "1" ? "" : " " + set.second);
    };
    if (const auto set = written.find(field); set != written.end()) {
      const Entry& entry = *set->second.first;
      if (set->second.second != "mm") throw InputError(entry.where + ": " + what);
      // A NAME_mm key: its value and range in mm, as written (not "value 0.099 ... m").
      FieldInfo info{};
      FindField(resolved.params, field, &info);
      const double value_mm = *entry.number;
      if (!(value_mm * 1e-3 >= info.lower && value_mm * 1e-3 <= info.upper))
        throw InputError(entry.where + ": " + as_written(set->second) + " is out of range; allowed [" + FormatNumber(info.lower * 1e3) +
                         ", " + FormatNumber(info.upper * 1e3) + "] mm");
      throw InputError(entry.where + ": " + as_written(set->second) + ": " + detail);
    }
    // Set by a diaphragm fit (its summary's path in the origin).
    if (const auto origin = resolved.origin.find(field); origin != resolved.origin.end())
      throw InputError(origin->second + ": " + what);
    // The field refused kept its default: the conflict is with a value the user set, named in
    // the message (e.g. a3 of the default against --set diaphragm.gate_gain): blame that key.
    for (const auto& [other, set] : written) {
      for (std::size_t at = detail.find(other); at != std::string::npos; at = detail.find(other, at + 1)) {
        const std::size_t end = at + other.size();
        const auto name_char = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.'; };
        if ((at > 0 && name_char(detail[at - 1])) || (end < detail.size() && name_char(detail[end]))) continue;
        throw InputError(set.first->where + ": " + as_written(set) + " conflicts with the default " + field + ": " + detail);
      }
    }
    throw InputError("(default value): " + what);
  }
  return resolved;
}

}  // namespace clutchopt
