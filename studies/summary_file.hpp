// Reading a clutchopt summary.json that a study file refers to (a fit's, an optimisation's),
// with the study's "file:line: field: PATH: ..." prefix in every message.
#pragma once

#include <fstream>
#include <string>

#include "studies/input_error.hpp"
#include "studies/json.hpp"

namespace clutchopt {

/// The parsed file; InputError "PREFIX cannot open the file; expected EXPECTED" or
/// "PREFIX not valid JSON: ...".
inline Json ReadSummaryFile(const std::string& path, const std::string& prefix, const std::string& expected) {
  std::ifstream in(path);
  if (!in) throw InputError(prefix + "cannot open the file; expected " + expected);
  try {
    return Json::parse(in);
  } catch (const Json::parse_error& error) {
    throw InputError(prefix + "not valid JSON: " + error.what());
  }
}

}  // namespace clutchopt
