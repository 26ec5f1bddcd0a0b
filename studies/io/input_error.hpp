// The one error type for bad user input (parameter files, study files, --set, data).
// Its message is complete: "FILE:LINE: FIELD: what is wrong; allowed RANGE".
#pragma once

#include <stdexcept>
#include <string>

namespace clutchopt {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// "file:line: " or "file: " when the line is unknown (0).
inline std::string Location(const std::string& file, long line) {
  if (line > 0) return file + ":" + std::to_string(line) + ": ";
  return file + ": ";
}

}  // namespace clutchopt
