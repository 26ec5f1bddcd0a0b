// The `_clutchopt` extension module: the C++ libraries of clutchopt for the pure-Python
// package `clutchopt` (python/clutchopt/__init__.py), which is its documented interface.
#include <pybind11/pybind11.h>

#include "python/src/bindings.hpp"
#include "python/src/errors.hpp"
#include "studies/io/version.hpp"

PYBIND11_MODULE(_clutchopt, module) {
  module.doc() = "clutchopt's C++ libraries (model, fit, simulate, optimize, studies); use the `clutchopt` package";
  module.attr("__version__") = clutchopt::kVersion;
  clutchopt::python::RegisterErrors(module);
  clutchopt::python::BindModel(module);
  clutchopt::python::BindParameters(module);
  clutchopt::python::BindFit(module);
  clutchopt::python::BindSimulate(module);
  clutchopt::python::BindOptimize(module);
  clutchopt::python::BindStudy(module);
}
