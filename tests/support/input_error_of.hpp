// What a reader says of bad input: the message of the InputError (studies/io/input_error.hpp)
// a call throws, or `accepted` when it throws none. Other exceptions pass through.
#pragma once

#include <string>

#include "studies/io/input_error.hpp"

namespace clutchopt::testing {

template <class Call>
std::string InputErrorOf(Call&& call, const std::string& accepted = "") {
  try {
    call();
  } catch (const InputError& error) {
    return error.what();
  }
  return accepted;
}

}  // namespace clutchopt::testing
