// What a fuzz target treats as the expected outcome of bad input, and what as a bug.
//
// Expected (the input is refused with a message; the CLI exits 2 or reports the field):
//   clutchopt::InputError, clutchopt::fit::DataError (the CSV reader's own error type)
//   and std::invalid_argument (Validate's ValidationError and the parsers of names).
// A bug (the target lets it escape, libFuzzer reports it as a crash with the input):
//   any other exception — std::out_of_range, std::length_error, std::bad_alloc,
//   std::domain_error, std::filesystem::filesystem_error, toml::parse_error escaping
//   ParseTomlFile, a bare std::runtime_error — because the CLI would print it as an
//   internal failure (exit 1) instead of one FILE:LINE: FIELD message; and of course a
//   segfault, an abort or a sanitizer report. A result that breaks its own contract
//   (a NaN in accepted data, arrays of different lengths) is reported with Violation().
#pragma once

#include <cstdio>
#include <cstdlib>

namespace clutchopt::fuzzing {

/// Reports a broken postcondition on accepted input and aborts (libFuzzer saves the input).
[[noreturn]] inline void Violation(const char* what) {
  std::fprintf(stderr, "fuzz: accepted input breaks a postcondition: %s\n", what);
  std::abort();
}

}  // namespace clutchopt::fuzzing
