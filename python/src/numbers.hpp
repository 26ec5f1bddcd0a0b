// Numbers in messages, as the CLI prints them (studies/text.hpp's FormatNumber: %.15g, or
// %.17g when that does not read back).
#pragma once

#include <cstdio>
#include <cstdlib>
#include <string>

namespace clutchopt::python {

inline std::string FormatValue(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  if (std::strtod(buffer, nullptr) != value) std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

}  // namespace clutchopt::python
