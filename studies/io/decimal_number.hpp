// Plain decimal numbers from the command line (every numeric option, --set, --at,
// --shift-set, surface axes) and the environment (CLUTCHOPT_PLOT_TIMEOUT_S): "7e4", "-0.25",
// "+3", ".5". Refused: hexadecimal ("0x10"), "inf", "nan", trailing text, and any space, tab
// or line break, also before or after the number (" 1", "1 ": a quoting slip, not a value). std::from_chars (chars_format::general) does the conversion, so the
// locale plays no part and nothing is accepted that strtod would also read as hex.
#pragma once

#include <charconv>
#include <cmath>
#include <optional>
#include <string_view>
#include <system_error>

namespace clutchopt {

/// The form every refusal of ParseDecimalNumber names (after the option or key).
inline constexpr const char* kDecimalNumberForm =
    "a finite decimal number such as 7e4, -0.25 or 1.5e-3 (no spaces, hexadecimal, inf or nan)";

/// The whole of `text` as a finite decimal number, or nothing (no blanks anywhere).
inline std::optional<double> ParseDecimalNumber(std::string_view text) {
  if (text.size() > 1 && text.front() == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  // Only digits, one sign, '.', and an exponent: keeps out "inf", "nan" and "0x...".
  for (char c : text)
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) return std::nullopt;
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value, std::chars_format::general);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) return std::nullopt;
  return value;
}

}  // namespace clutchopt
