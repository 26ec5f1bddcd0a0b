// Every numeric command-line option read as a plain decimal number.
// CLI11 2.1 converts integers with strtoll(…, 0) and floating-point values with strtold, so
// "--jobs 010" is 8 (octal), "--jobs 0x2" is 2 and "--rtol 0x1p-20" a hexadecimal float.
// RequireDecimalNumbers puts a transform in front of every option whose type is INT, UINT
// or FLOAT, so the text is checked before any conversion or range check: integers are an
// optional sign and digits (leading zeros dropped, "010" is ten; no minus for
// unsigned options), floating-point values what
// ParseDecimalNumber accepts (studies/io/decimal_number.hpp, also used by --set and --at).
// Walking the options after the subcommands are registered covers every numeric option,
// including ones added later, without a check at each add_option.
#pragma once

#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "studies/io/decimal_number.hpp"
#include "studies/io/setting_fields.hpp"

namespace clutchopt {

/// Checks `text` as a decimal integer and drops its leading zeros; returns the error text
/// ("" when it is one).
///
/// With `int_range` false the option has its own range check (IntegerRange, run after this
/// one), which names the option's range for a value beyond int as for any other: "--degree
/// 99999999999999999999" stated int's range, not 1 .. 10.
inline std::string CheckDecimalInteger(std::string& text, bool int_range = true) {
  std::size_t digits_from = (!text.empty() && (text[0] == '+' || text[0] == '-')) ? 1 : 0;
  bool all_digits = text.size() > digits_from;
  for (std::size_t k = digits_from; k < text.size(); ++k) all_digits = all_digits && text[k] >= '0' && text[k] <= '9';
  if (!all_digits) return "'" + text + "' is not a decimal integer; allowed: digits with an optional sign, e.g. 2 (no spaces)";
  const std::size_t first_significant = text.find_first_not_of('0', digits_from);
  const std::string sign = (digits_from == 1 && text[0] == '-') ? "-" : "";
  const std::string normal = first_significant == std::string::npos ? std::string("0") : sign + text.substr(first_significant);
  // Beyond what an int option holds: CLI11's own "Could not convert: --jobs = 999..." otherwise.
  const std::string digits = normal.substr(sign.size());
  const std::string limit = sign.empty() ? "2147483647" : "2147483648";
  if (int_range && (digits.size() > limit.size() || (digits.size() == limit.size() && digits > limit)))
    return "'" + text + "' is out of range; expected an integer from -2147483648 to 2147483647";
  text = normal;
  return "";
}

/// A check after the decimal one: an integer option's own range, "'TEXT' is out of range;
/// expected an integer from `lowest` to `highest`" + `note` (e.g. ", 0 for all cores").
/// Named kIntegerRange: the decimal check then leaves the range to it.
inline constexpr const char* kIntegerRange = "INTEGER_RANGE";
inline CLI::Validator IntegerRange(long long lowest, long long highest, const std::string& note = "") {
  return CLI::Validator(
      [lowest, highest, note](std::string& text) {
        // Before or after the decimal check: text that is not an integer reads as 0 or as far as
        // its digits go and is refused by that check; one beyond long long saturates, out of range.
        const long long value = std::strtoll(text.c_str(), nullptr, 10);
        if (value >= lowest && value <= highest) return std::string();
        return "'" + text + "' is out of range; expected an integer from " + std::to_string(lowest) + " to " +
               std::to_string(highest) + note;
      },
      "", kIntegerRange);
}

/// The range check of an integer option that sets a study key, after the decimal one, in the
/// style of CheckOptionSetting (studies/io/setting_fields.hpp): InputError "--degree 11:
/// allowed [1, 10]", also for a value of any number of digits ("--degree
/// 99999999999999999999: allowed [1, 10]"), thrown past CLI11 to main's exit 2. Named
/// kIntegerRange, so the decimal check leaves the magnitude to it.
inline CLI::Validator SettingRange(const SettingInfo& info, const std::string& option) {
  return CLI::Validator(
      [info, option](std::string& text) {
        // The decimal check ran first: an optional minus and digits; strtod saturates far out.
        if (setting_fields::InRange(std::strtod(text.c_str(), nullptr), info)) return std::string();
        throw setting_fields::OptionOutOfRange(option + " " + text, setting_fields::AllowedRange(info, true));
      },
      "", kIntegerRange);
}

/// CheckDecimalInteger without a minus sign: strtoull reads "-5" as 2^64 − 5.
inline std::string CheckDecimalUnsigned(std::string& text, bool int_range = true) {
  if (!text.empty() && text[0] == '-')
    return "'" + text + "' is not a decimal integer >= 0; allowed: digits, e.g. 2 (no spaces)";
  return CheckDecimalInteger(text, int_range);
}

/// Checks `text` as a finite decimal number (ParseDecimalNumber); returns the error text. The
/// example is `example` (the option's default, a value it accepts) or none: fixed examples
/// such as -3 were refused by the option's own range (--max-work 0x10 suggested them).
inline std::string CheckDecimalReal(std::string& text, const std::string& example = "") {
  if (ParseDecimalNumber(text)) return "";
  return "'" + text + "' is not a decimal number; allowed: a finite decimal number" +
         (example.empty() ? std::string() : " such as " + example) + " (no spaces, hex, inf or nan)";
}

/// Whether `option` has a check named `name`.
inline bool HasValidator(CLI::Option* option, const std::string& name) {
  try {
    return option->get_validator(name)->get_name() == name;
  } catch (const CLI::OptionNotFound&) {
    return false;
  }
}

/// Puts the decimal check in front of every INT, UINT and FLOAT option of `app` and of its
/// subcommands, recursively.
inline void RequireDecimalNumbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    std::string type = option->get_type_name();
    type = type.substr(0, type.find(':'));
    // Decided when the value is checked: a range may be added after this walk (--jobs).
    if (type == "INT")
      option->transform(CLI::Validator(
          [option](std::string& text) { return CheckDecimalInteger(text, !HasValidator(option, kIntegerRange)); }, "",
          "DECIMAL_INTEGER"));
    else if (type == "UINT")
      option->transform(CLI::Validator(
          [option](std::string& text) { return CheckDecimalUnsigned(text, !HasValidator(option, kIntegerRange)); }, "",
          "DECIMAL_UNSIGNED"));
    else if (type == "FLOAT")
      option->transform(CLI::Validator(
          [option](std::string& text) {
            std::string example = option->get_default_str();
            if (!ParseDecimalNumber(example)) example.clear();
            return CheckDecimalReal(text, example);
          },
          "", "DECIMAL_NUMBER"));
  }
  for (CLI::App* subcommand : app.get_subcommands([](CLI::App*) { return true; })) RequireDecimalNumbers(*subcommand);
}

}  // namespace clutchopt
