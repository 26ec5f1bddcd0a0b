// The one error type for bad user input (parameter files, study files, --set, data).
// Its message is complete: "FILE:LINE: FIELD: what is wrong; allowed RANGE", on one line.
#pragma once

#include <stdexcept>
#include <string>

#include "studies/io/text.hpp"

namespace clutchopt {

/// The message is made safe to print when the error is made (MessageText): control
/// characters and bytes that are not UTF-8 as \xNN, so that a NUL from a file does not cut the
/// message short and an ESC does not reach the terminal.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& what) : std::runtime_error(MessageText(what)) {}
  explicit InputError(const char* what) : std::runtime_error(MessageText(what)) {}
};

/// Throws InputError "`field`: an empty path; allowed: ..." when `path` is "": an empty
/// argument or key (`clutchopt fit ''`, `diaphragm_fit = ""`, an unset shell variable) was
/// read as the current folder or opened as "", and failed as ": cannot open the file".
/// `field` names the option or key, with "FILE:LINE: " for a key in a file.
inline void RefuseEmptyPath(const std::string& path, const std::string& field) {
  if (path.empty()) throw InputError(field + ": an empty path; allowed: a file or folder name");
}

/// "the `last` is not valid UTF-8 (byte N)" when the last component of `path` is not, "the
/// folder name 'COMPONENT' is not valid UTF-8 (byte N of it)" for the first parent folder that
/// is not (a parent folder's name was blamed on the file); "" when every component is.
inline std::string InvalidUtf8Component(const std::string& path, const std::string& last = "file name") {
  std::size_t begin = 0;
  while (begin <= path.size()) {
    const std::size_t end = std::min(path.find('/', begin), path.size());
    const std::string component = path.substr(begin, end - begin);
    if (const std::size_t at = FirstInvalidUtf8(component); at != std::string::npos) {
      if (end == path.size()) return "the " + last + " is not valid UTF-8 (byte " + std::to_string(at + 1) + ")";
      return "the folder name '" + EscapedForMessage(component) + "' is not valid UTF-8 (byte " + std::to_string(at + 1) +
             " of it)";
    }
    begin = end + 1;
  }
  return "";
}

/// "file:line: " or "file: " when the line is unknown (0); the file as PathInMessage shows it.
inline std::string Location(const std::string& file, long line) {
  if (line > 0) return PathInMessage(file) + ":" + std::to_string(line) + ": ";
  return PathInMessage(file) + ": ";
}

}  // namespace clutchopt
