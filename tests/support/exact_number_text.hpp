// A number as a test writes it into a study file: 17 significant digits, so that the reader
// gets back the same double (a range end written this way is the end itself, not a neighbour).
#pragma once

#include <sstream>
#include <string>

namespace clutchopt::testing {

inline std::string ExactNumberText(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

}  // namespace clutchopt::testing
