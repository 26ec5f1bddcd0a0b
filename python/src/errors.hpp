// Bad input raises clutchopt.InputError, a subclass of ValueError, with the message the CLI
// prints after "clutchopt: error: " (file, line, field and allowed range).
#pragma once

#include <pybind11/pybind11.h>

namespace clutchopt::python {

/// Registers clutchopt.InputError (from clutchopt::InputError and fit::DataError) and the
/// translation of the other C++ exceptions the libraries throw for bad input
/// (std::invalid_argument, std::domain_error: ValueError).
void RegisterErrors(pybind11::module_& module);

/// Throws clutchopt::InputError(message): the one way the bindings refuse bad input.
[[noreturn]] void ThrowInputError(const std::string& message);

}  // namespace clutchopt::python
