// Metadata of one model parameter: the single source for TOML keys, --set names, bounds,
// CSV headers and error messages. Each parameter struct has one VisitFields() that hands
// every field with its FieldInfo to a visitor.
#pragma once

#include <cstdio>
#include <limits>
#include <string>

namespace clutchopt {

struct FieldInfo {
  const char* name;         ///< field name inside its struct, e.g. "coil_resistance"
  const char* symbol;       ///< the paper's symbol, e.g. "R"
  const char* unit;         ///< SI unit, e.g. "ohm"; "1" for dimensionless
  double lower;             ///< smallest allowed value (inclusive)
  double upper;             ///< largest allowed value (inclusive)
  const char* description;  ///< one line for --help and `clutchopt params`
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// "[0, 1e+09] N/m" for messages.
inline std::string RangeText(const FieldInfo& info) {
  auto number = [](double v) {
    if (v == kInfinity) return std::string("inf");
    if (v == -kInfinity) return std::string("-inf");
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return std::string(buffer);
  };
  return "[" + number(info.lower) + ", " + number(info.upper) + "] " + info.unit;
}

/// A unit as it ends a CSV column name: '*', '/' and '^' become '_' ("N/m" → "N_m",
/// "kg*m^2" → "kg_m_2"), so that "spring.stiffness_N_m" is one word for every tool.
inline std::string ColumnSafeUnit(std::string unit) {
  for (char& c : unit)
    if (c == '*' || c == '/' || c == '^') c = '_';
  return unit;
}

}  // namespace clutchopt
