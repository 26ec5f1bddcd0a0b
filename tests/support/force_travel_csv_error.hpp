// What the force-travel CSV reader says of a text: its DataError message, or "" when it
// reads the text (the file is named "test.csv" in the messages).
#pragma once

#include <string>

#include "fit/force_travel_data.hpp"

namespace clutchopt::testing {

inline std::string ForceTravelCsvError(const std::string& text, const fit::CsvColumns& columns = {}) {
  try {
    fit::ParseForceTravelCsv(text, "test.csv", columns);
  } catch (const fit::DataError& error) {
    return error.what();
  }
  return "";
}

}  // namespace clutchopt::testing
