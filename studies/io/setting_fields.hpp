// A section's keys described once: each key's type, unit, allowed range or values, whether it
// is required, and a one-line description, in one list next to the members it fills, from
// which the reading, the checks, the messages, the keys a table may hold and the key table of
// the docs (studies/io/key_table.hpp) are derived -- as model/*.hpp's VisitFields describe the
// model's parameters, and as OpenMDAO's options.declare(name, default, values, types, lower,
// upper, desc) does.
//
//   constexpr auto kNsga2Fields = [](optimize::Nsga2Options& o, auto&& visit) {
//     visit(o.population, SettingInfo{"population", "", 8, 10000});
//     visit(o.crossover_probability, SettingInfo{"crossover_probability", "", 0, 1});
//   };
//   constexpr auto kDoeFields = [](DoeSpec& spec, auto&& visit) {
//     visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder"});
//     visit(spec.method, SettingInfo{.key = "method", .presence = Presence::required, .values = kDoeMethodNames,
//                                    .description = "the design"});
//     ReadBySection factors;  // an array the section reads itself: declared for the keys and the docs
//     visit(factors, BySectionSetting("factors", "array of tables", "the inputs"));
//   };
//   ReadSettings(table, options, kNsga2Fields);            // a table of only these keys
//   ReadSettings(table, options, kNsga2Fields, {"name"});  // and keys the section reads itself
//
// The member's type is the key's: double (also std::optional<double>: absent stays empty),
// an integer, bool, std::string (also std::optional<std::string>), an enum whose names are
// `values` in the enum's order, or ReadBySection. A field absent from the table keeps the
// struct's default (so the default, too, lives in one place: the member's initialiser; the
// docs show it). Messages:
//   "study.toml:12: pareto[1].nsga2.population: 2 is out of range; allowed [8, 10000]"
//   "study.toml:12: scenario[1].duration_s: 0 is out of range; allowed (0, 100] s"
//   "study.toml:3: doe[1].method: 'grid'; expected full-factorial, latin-hypercube or sobol"
//   "study.toml:1: doe[1].name: missing; a string is required"
//   "study.toml:1: montecarlo[1].samples: missing; the number of samples is required, allowed [2, 1000000]"
// Cross-field rules (step time before the duration, a population multiple of 4, a key only
// one method takes) stay with the section, after ReadSettings. A command-line flag that sets a
// field is checked by CheckOptionSetting against the same entry ("--degree 11: allowed [1, 10]").
//
// A model parameter's own entry (model/field_info.hpp: SI unit, closed range) is a setting
// too: ModelFieldSetting adapts it for a table of model fields ([[simulation]]'s controller,
// [[upshift]]'s groups); a value given for a parameter a section sweeps or sets (a [[doe]]
// factor's from and to, an axis', a design value), possibly in mm for a "_mm" name, is checked
// by CheckParameterValue against a ParameterRange, naming the value's unit:
//   "study.toml:5: doe[1].factors[1].to: 1200 mm is out of range; allowed [0.1, 1000] mm"
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "model/field_info.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"

namespace clutchopt {

/// Whether a table must hold a key.
enum class Presence {
  optional,  ///< absent: the member keeps its default
  required,  ///< absent: refused ("missing; ...")
  by_rule,   ///< required or refused by the section's rules between keys (e.g. by its method)
};

/// A key its section reads itself (an array of tables, a sub-table, a value whose range
/// depends on another key): declared in the field list for the keys a table may hold and
/// for the docs; ReadSettings leaves it to the section.
struct ReadBySection {};

struct SettingInfo {
  const char* key = "";
  const char* unit = "";  ///< shown after the range; "" when dimensionless
  double lower = -std::numeric_limits<double>::infinity();  ///< integers: exact up to 2^53
  double upper = std::numeric_limits<double>::infinity();
  bool open_lower = false;  ///< (lower, upper] instead of [lower, upper]
  bool open_upper = false;  ///< [lower, upper) (with open_lower: (lower, upper))
  const char* type = "";  ///< ReadBySection: the key's type for the docs ("array of tables")
  Presence presence = Presence::optional;
  std::span<const char* const> values = {};  ///< strings: the allowed values (an enum's names, in its order)
  const char* description = "";  ///< one line, for the docs; also in "missing; DESCRIPTION is required, allowed RANGE"

  /// Whether the range bounds anything (numbers without bounds have none).
  bool HasRange() const { return lower > -std::numeric_limits<double>::infinity() || upper < std::numeric_limits<double>::infinity(); }
};

/// The entry of a key its section reads itself (ReadBySection), with its type in words for
/// the docs: `visit(by_section, BySectionSetting("factors", "array of tables", "the inputs"))`.
constexpr SettingInfo BySectionSetting(const char* key, const char* type, const char* description,
                                       Presence presence = Presence::optional) {
  return SettingInfo{.key = key, .type = type, .presence = presence, .description = description};
}

/// One end of a range over a model parameter (a factor's `from` and `to`), read by the section
/// once the parameter is known and checked by CheckParameterValue: a number in the parameter's
/// unit, or in mm for a length named "NAME_mm".
constexpr SettingInfo ParameterBoundSetting(const char* key, const char* description, Presence presence) {
  return BySectionSetting(key, "number, the parameter's unit (mm for `_mm`)", description, presence);
}

namespace setting_fields {

/// "[1, 100]", "(0, 1]": the range without its unit; a range bounded on one side only
/// reads "> 0", ">= 0", "< 1", "<= 1".
inline std::string RangeText(const SettingInfo& info, bool integer) {
  const auto bound = [&](double value) {
    // 2^63 (the double nearest the largest long long) is shown as that long long: the cast
    // itself would overflow.
    if (integer && value >= 9223372036854775807.0) return std::to_string(std::numeric_limits<long long>::max());
    return integer ? std::to_string(static_cast<long long>(value)) : FormatNumber(value);
  };
  constexpr double infinity = std::numeric_limits<double>::infinity();
  if (info.upper == infinity && info.lower > -infinity) return std::string(info.open_lower ? "> " : ">= ") + bound(info.lower);
  if (info.lower == -infinity && info.upper < infinity) return std::string(info.open_upper ? "< " : "<= ") + bound(info.upper);
  return std::string(info.open_lower ? "(" : "[") + bound(info.lower) + ", " + bound(info.upper) + (info.open_upper ? ")" : "]");
}

/// "[1, 100]", "(0, 100] s": the range and its unit, as messages show it.
inline std::string AllowedRange(const SettingInfo& info, bool integer) {
  std::string text = RangeText(info, integer);
  if (info.unit[0] != '\0') text += std::string(" ") + info.unit;
  return text;
}

/// "a, b or c": the allowed values of a string key.
inline std::string ChoiceList(std::span<const char* const> values) {
  std::string list;
  for (std::size_t k = 0; k < values.size(); ++k)
    list += std::string(k == 0 ? "" : k + 1 == values.size() ? " or " : ", ") + values[k];
  return list;
}

/// "file:line: FIELD: missing; ..." of a required key absent from `c`: for a number with a
/// range "DESCRIPTION is required, allowed RANGE", for one without "a number is required"
/// (TomlContext::RequireNumber's words), else "a string is required" (RequireString's).
inline InputError Missing(const TomlContext& c, const SettingInfo& info, bool number, bool integer) {
  std::string what = number ? "a number is required" : "a string is required";
  if (number && info.HasRange())
    what = std::string(info.description[0] != '\0' ? info.description : "a number") + " is required, allowed " +
           AllowedRange(info, integer);
  return InputError(c.Where(nullptr) + c.Field(info.key) + ": missing; " + what);
}

/// Whether `value` lies in the field's range (false for NaN): for the sections that also
/// check values given on the command line.
inline bool InRange(double value, const SettingInfo& info) {
  const bool low_ok = info.open_lower ? value > info.lower : value >= info.lower;
  const bool high_ok = info.open_upper ? value < info.upper : value <= info.upper;
  return low_ok && high_ok;
}

/// The one message of a value outside its range, in a study file:
/// "file:line: field: VALUE is out of range; allowed RANGE".
inline InputError OutOfRange(const std::string& where, const std::string& field, const std::string& value,
                             const std::string& allowed) {
  return InputError(where + field + ": " + value + " is out of range; allowed " + allowed);
}

/// ... and on the command line: "OPTION: allowed RANGE" (OPTION as typed, with its value).
inline InputError OptionOutOfRange(const std::string& option, const std::string& allowed) {
  return InputError(option + ": allowed " + allowed);
}

/// Checks a number against a (non-integer) field entry: the message of Read.
inline void CheckValue(const std::string& where, const std::string& field, double value, const SettingInfo& info) {
  if (!InRange(value, info)) throw OutOfRange(where, field, FormatNumber(value), AllowedRange(info, false));
}

inline void Read(const TomlContext& c, double& value, const SettingInfo& info) {
  const auto read = c.Number(info.key);
  if (!read) {
    if (info.presence == Presence::required) throw Missing(c, info, true, false);
    return;
  }
  CheckValue(c.Where(c.table.get(info.key)), c.Field(info.key), *read, info);
  value = *read;
}

/// Integers of any width: range-checked as long long before the narrowing.
template <class Integer, std::enable_if_t<std::is_integral_v<Integer> && !std::is_same_v<Integer, bool>, int> = 0>
void Read(const TomlContext& c, Integer& value, const SettingInfo& info) {
  const auto read = c.Integer(info.key);
  if (!read) {
    if (info.presence == Presence::required) throw Missing(c, info, true, true);
    return;
  }
  const long long lower = static_cast<long long>(info.lower) + (info.open_lower ? 1 : 0);
  if (*read < lower || static_cast<double>(*read) > info.upper || (info.open_upper && static_cast<double>(*read) == info.upper))
    throw OutOfRange(c.Where(c.table.get(info.key)), c.Field(info.key), std::to_string(*read), AllowedRange(info, true));
  value = static_cast<Integer>(*read);
}

/// An optional setting: set only when the table has the key.
inline void Read(const TomlContext& c, std::optional<double>& value, const SettingInfo& info) {
  if (!c.table.get(info.key)) {
    if (info.presence == Presence::required) throw Missing(c, info, true, false);
    return;
  }
  double read = 0.0;
  Read(c, read, info);
  value = read;
}

inline void Read(const TomlContext& c, bool& value, const SettingInfo& info) {
  if (const auto read = c.Boolean(info.key)) value = *read;
}

/// A string, one of `values` when the entry lists them.
inline void Read(const TomlContext& c, std::string& value, const SettingInfo& info) {
  const auto read = c.String(info.key);
  if (!read) {
    if (info.presence == Presence::required) throw Missing(c, info, false, false);
    return;
  }
  if (!info.values.empty() && std::find(info.values.begin(), info.values.end(), *read) == info.values.end())
    throw InputError(c.Where(c.table.get(info.key)) + c.Field(info.key) + ": '" + *read + "'; expected " + ChoiceList(info.values));
  value = *read;
}

inline void Read(const TomlContext& c, std::optional<std::string>& value, const SettingInfo& info) {
  std::string read;
  if (!c.table.get(info.key)) {
    if (info.presence == Presence::required) throw Missing(c, info, false, false);
    return;
  }
  Read(c, read, info);
  value = read;
}

/// An enum named by one of `values` (the names in the enum's order, from 0).
template <class Enum, std::enable_if_t<std::is_enum_v<Enum>, int> = 0>
void Read(const TomlContext& c, Enum& value, const SettingInfo& info) {
  if (info.values.empty()) throw std::logic_error(std::string("setting ") + info.key + ": an enum needs its values");
  std::string name;
  if (!c.table.get(info.key) && info.presence != Presence::required) return;
  Read(c, name, info);
  value = static_cast<Enum>(std::find(info.values.begin(), info.values.end(), name) - info.values.begin());
}

inline void Read(const TomlContext&, ReadBySection&, const SettingInfo&) {}

}  // namespace setting_fields

/// Checks a value given on the command line against field `key` of a field list, so that a
/// flag and the study file share one range: "--degree 11: allowed [1, 10]". A key not in the
/// list is a programming error (std::logic_error).
template <class Settings, class FieldList>
void CheckOptionSetting(FieldList&& fields, const char* key, double value, const std::string& option) {
  Settings unused{};
  bool found = false;
  fields(unused, [&](auto& field, const SettingInfo& info) {
    if (std::string(info.key) != key) return;
    found = true;
    const bool integer = std::is_integral_v<std::decay_t<decltype(field)>>;
    if (!setting_fields::InRange(value, info) || (integer && value != std::trunc(value)))
      throw setting_fields::OptionOutOfRange(option + " " + FormatNumber(value), setting_fields::AllowedRange(info, integer));
  });
  if (!found) throw std::logic_error(std::string("CheckOptionSetting: no setting ") + key);
}

/// The entry of field `key` of a field list (its range for a command-line option that sets
/// the key: one range for the flag and the file). A key not in the list: std::logic_error.
template <class Settings, class FieldList>
SettingInfo FindSetting(FieldList&& fields, const char* key) {
  Settings unused{};
  std::optional<SettingInfo> found;
  fields(unused, [&](auto&, const SettingInfo& info) {
    if (std::string(info.key) == key) found = info;
  });
  if (!found) throw std::logic_error(std::string("FindSetting: no setting ") + key);
  return *found;
}

/// A model parameter's entry (model/field_info.hpp) as a setting of a table of model fields:
/// its name, its unit ("1", dimensionless, shows none), its closed range [SI], its
/// description (for the docs' key tables).
inline SettingInfo ModelFieldSetting(const FieldInfo& info) {
  return SettingInfo{.key = info.name,
                     .unit = std::string(info.unit) == "1" ? "" : info.unit,
                     .lower = info.lower,
                     .upper = info.upper,
                     .description = info.description};
}

/// The range of a model parameter (its FieldInfo: closed, SI) in the unit a study file or a
/// flag gives the parameter's values: given value x `scale` = SI value (1e-3 and "mm" for a
/// "_mm" name). A unit "1" (dimensionless) is shown as none.
struct ParameterRange {
  double lower = 0.0;  ///< SI
  double upper = 0.0;  ///< SI
  std::string unit;    ///< of the given values
  double scale = 1.0;

  static ParameterRange Of(const FieldInfo& info) { return {info.lower, info.upper, info.unit, 1.0}; }
  std::string ShownUnit() const { return unit == "1" ? std::string() : unit; }
  /// The range in the given unit: "[0.1, 1000] mm".
  std::string Allowed() const {
    const std::string shown = ShownUnit();
    return setting_fields::AllowedRange(SettingInfo{"", shown.c_str(), lower / scale, upper / scale}, false);
  }
  /// Whether a given value lies in the range as Allowed() shows it (false for NaN).
  bool Contains(double given) const { return given >= lower / scale && given <= upper / scale; }
  /// The SI value of a given value in the range; an end as shown maps to the end itself
  /// (given x scale may round off it by an ulp, even outside the range).
  double ToSI(double given) const {
    if (given == lower / scale) return lower;
    if (given == upper / scale) return upper;
    return std::min(std::max(given * scale, lower), upper);
  }
  /// "1200 mm", "0.5": a given value with its unit.
  std::string Text(double given) const {
    const std::string shown = ShownUnit();
    return FormatNumber(given) + (shown.empty() ? "" : " " + shown);
  }
};

/// The one check of a value given for a model parameter in a study file (key `key` of the
/// table `c`, given in `range`'s unit); returns the SI value. Refused as
/// "file:line: doe[1].factors[1].to: 1200 mm is out of range; allowed [0.1, 1000] mm".
inline double CheckParameterValue(const TomlContext& c, const std::string& key, double given, const ParameterRange& range) {
  if (!range.Contains(given)) throw setting_fields::OutOfRange(c.Where(c.table.get(key)), c.Field(key), range.Text(given), range.Allowed());
  return range.ToSI(given);
}

/// The same check of a value given on the command line (`option` as typed, with the value):
/// "--shift-set clutch.static_friction=5: allowed [1e-06, 2]".
inline double CheckParameterOption(const std::string& option, double given, const ParameterRange& range) {
  if (!range.Contains(given)) throw setting_fields::OptionOutOfRange(option, range.Allowed());
  return range.ToSI(given);
}

/// `other_keys`, then the keys of a field list.
template <class Settings, class FieldList>
std::vector<std::string> SettingKeys(FieldList&& fields, std::vector<std::string> other_keys = {}) {
  Settings unused{};
  std::vector<std::string> keys = std::move(other_keys);
  fields(unused, [&](auto&, const SettingInfo& info) { keys.emplace_back(info.key); });
  return keys;
}

/// The entry of field `key` of a field list, for the rules between keys that name its range
/// (std::logic_error when the list has no such field: a programming error).
template <class Settings, class FieldList>
SettingInfo FieldInfoOf(FieldList&& fields, const char* key) {
  Settings unused{};
  std::optional<SettingInfo> found;
  fields(unused, [&](auto&, const SettingInfo& info) {
    if (!found && std::string(info.key) == key) found = info;
  });
  if (!found) throw std::logic_error(std::string("FieldInfoOf: no setting ") + key);
  return *found;
}

/// Reads every field present in the table (the keys are checked elsewhere).
template <class Settings, class FieldList>
void ReadSettingValues(const TomlContext& c, Settings& settings, FieldList&& fields) {
  fields(settings, [&](auto& value, const SettingInfo& info) { setting_fields::Read(c, value, info); });
}

/// Refuses keys neither in the field list nor in `other_keys` (read by the section itself),
/// then reads every field present.
template <class Settings, class FieldList>
void ReadSettings(const TomlContext& c, Settings& settings, FieldList&& fields, std::vector<std::string> other_keys = {}) {
  c.CheckKeys(SettingKeys<Settings>(fields, std::move(other_keys)));
  ReadSettingValues(c, settings, fields);
}

}  // namespace clutchopt
