// The error of a run that finished but whose result lies outside where the model holds (a
// simulated trajectory that left the diaphragm's valid travel): not bad input (the input
// was checked before any work) and not a crash, so clutchopt exits 3, writes nothing, and
// the message names where the result left the model ("at t = T s, piston travel X mm").
#pragma once

#include <stdexcept>
#include <string>

#include "studies/io/text.hpp"

namespace clutchopt {

/// Exit code 3 (studies/cli/main.cpp); the message is made safe to print as InputError's.
class InvalidResultError : public std::runtime_error {
 public:
  explicit InvalidResultError(const std::string& what) : std::runtime_error(MessageText(what)) {}
};

}  // namespace clutchopt
