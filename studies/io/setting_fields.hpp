// A section's settings described once: each field's key, unit and allowed range in one
// list, from which the reading, the range check, the message and the keys a table may
// hold are derived — as model/*.hpp's VisitFields describe the model's parameters.
//
//   constexpr auto kNsga2Fields = [](optimize::Nsga2Options& o, auto&& visit) {
//     visit(o.population, SettingInfo{"population", "", 8, 10000});
//     visit(o.crossover_probability, SettingInfo{"crossover_probability", "", 0, 1});
//   };
//   ReadSettings(table, options, kNsga2Fields);            // a table of only these keys
//   ReadSettings(table, options, kNsga2Fields, {"name"});  // and keys the section reads itself
//
// A field absent from the table keeps the struct's default (so the default, too, lives in
// one place: the struct's member initialiser). Messages:
//   "study.toml:12: pareto[1].nsga2.population: 2 is out of range; allowed [8, 10000]"
//   "study.toml:12: scenario[1].duration_s: 0 is out of range; allowed (0, 100] s"
// Cross-field rules (step time before the duration, a population multiple of 4) stay
// with the section, after ReadSettings. A command-line flag that sets a field is checked by
// CheckOptionSetting against the same entry ("--degree 11: allowed [1, 10]").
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
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "model/field_info.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"

namespace clutchopt {

struct SettingInfo {
  const char* key;
  const char* unit;  ///< shown after the range; "" when dimensionless
  double lower;      ///< integers: exact up to 2^53
  double upper;
  bool open_lower = false;  ///< (lower, upper] instead of [lower, upper]
  bool open_upper = false;  ///< [lower, upper) (with open_lower: (lower, upper))
};

namespace setting_fields {

inline std::string AllowedRange(const SettingInfo& info, bool integer) {
  const auto bound = [&](double value) {
    // 2^63 (the double nearest the largest long long) is shown as that long long: the cast
    // itself would overflow.
    if (integer && value >= 9223372036854775807.0) return std::to_string(std::numeric_limits<long long>::max());
    return integer ? std::to_string(static_cast<long long>(value)) : FormatNumber(value);
  };
  std::string text = std::string(info.open_lower ? "(" : "[") + bound(info.lower) + ", " + bound(info.upper) + (info.open_upper ? ")" : "]");
  if (info.unit[0] != '\0') text += std::string(" ") + info.unit;
  return text;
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
  if (!read) return;
  CheckValue(c.Where(c.table.get(info.key)), c.Field(info.key), *read, info);
  value = *read;
}

/// Integers of any width: range-checked as long long before the narrowing.
template <class Integer, std::enable_if_t<std::is_integral_v<Integer> && !std::is_same_v<Integer, bool>, int> = 0>
void Read(const TomlContext& c, Integer& value, const SettingInfo& info) {
  const auto read = c.Integer(info.key);
  if (!read) return;
  const long long lower = static_cast<long long>(info.lower) + (info.open_lower ? 1 : 0);
  if (*read < lower || static_cast<double>(*read) > info.upper || (info.open_upper && static_cast<double>(*read) == info.upper))
    throw OutOfRange(c.Where(c.table.get(info.key)), c.Field(info.key), std::to_string(*read), AllowedRange(info, true));
  value = static_cast<Integer>(*read);
}

/// An optional setting: set only when the table has the key.
inline void Read(const TomlContext& c, std::optional<double>& value, const SettingInfo& info) {
  if (!c.table.get(info.key)) return;
  double read = 0.0;
  Read(c, read, info);
  value = read;
}

inline void Read(const TomlContext& c, bool& value, const SettingInfo& info) {
  if (const auto read = c.Boolean(info.key)) value = *read;
}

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

/// A model parameter's entry (model/field_info.hpp) as a setting of a table of model fields:
/// its name, its unit ("1", dimensionless, shows none), its closed range [SI].
inline SettingInfo ModelFieldSetting(const FieldInfo& info) {
  return SettingInfo{info.name, std::string(info.unit) == "1" ? "" : info.unit, info.lower, info.upper};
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
