// The parts of the `_clutchopt` extension module (python/src/module.cpp calls each once).
// Each Bind* adds the functions and classes of one library to the module; the pure-Python
// package python/clutchopt/ wraps them with keyword arguments, units and docstrings.
#pragma once

#include <pybind11/pybind11.h>

namespace clutchopt::python {

/// ActuatorParams, the field list, vectorised quasi-static outputs and their Jacobians
/// (model/, header-only).
void BindModel(pybind11::module_& module);

/// ResolvedParameters and their resolution from files and assignments (studies/io/parameter_file).
void BindParameters(pybind11::module_& module);

/// fit(): force-travel data from a file or arrays, fitted as `clutchopt fit` fits them.
void BindFit(pybind11::module_& module);

/// Closed-loop simulations: built-in scenarios and [[simulation]] tables.
void BindSimulate(pybind11::module_& module);

/// The sizing problem (Problem 1) from an [[optimize]] table: evaluation with exact
/// gradients, and the drivers.
void BindOptimize(pybind11::module_& module);

/// Study files: run (with the CLI's clean stop on SIGINT, SIGTERM, SIGHUP) and check.
void BindStudy(pybind11::module_& module);

}  // namespace clutchopt::python
