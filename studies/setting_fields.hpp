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
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "studies/text.hpp"
#include "studies/toml_fields.hpp"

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

inline void Read(const TomlContext& c, double& value, const SettingInfo& info) {
  const auto read = c.Number(info.key);
  if (!read) return;
  if (!InRange(*read, info))
    throw InputError(c.Where(c.table.get(info.key)) + c.Field(info.key) + ": " + FormatNumber(*read) +
                     " is out of range; allowed " + AllowedRange(info, false));
  value = *read;
}

/// Integers of any width: range-checked as long long before the narrowing.
template <class Integer, std::enable_if_t<std::is_integral_v<Integer> && !std::is_same_v<Integer, bool>, int> = 0>
void Read(const TomlContext& c, Integer& value, const SettingInfo& info) {
  const auto read = c.Integer(info.key);
  if (!read) return;
  const long long lower = static_cast<long long>(info.lower) + (info.open_lower ? 1 : 0);
  if (*read < lower || static_cast<double>(*read) > info.upper || (info.open_upper && static_cast<double>(*read) == info.upper))
    throw InputError(c.Where(c.table.get(info.key)) + c.Field(info.key) + ": " + std::to_string(*read) +
                     " is out of range; allowed " + AllowedRange(info, true));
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
      throw InputError(option + " " + FormatNumber(value) + ": allowed " + setting_fields::AllowedRange(info, integer));
  });
  if (!found) throw std::logic_error(std::string("CheckOptionSetting: no setting ") + key);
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
