// "a, b, c": the names an error message offers as the allowed values.
#pragma once

#include <string>
#include <vector>

namespace clutchopt::optimize {

inline std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const auto& n : names) text += (text.empty() ? "" : ", ") + n;
  return text;
}

}  // namespace clutchopt::optimize
