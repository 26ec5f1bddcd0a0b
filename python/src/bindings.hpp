// The parts of the `_clutchopt` extension module (python/src/module.cpp calls each once).
// Each Bind* adds the functions and classes of one library to the module; the pure-Python
// package python/clutchopt/ wraps them with keyword arguments, units and docstrings.
#pragma once

#include <pybind11/pybind11.h>

namespace clutchopt::python {

/// ActuatorParams, the field list, vectorised quasi-static outputs and their Jacobians
/// (model/, header-only).
void BindModel(pybind11::module_& module);

}  // namespace clutchopt::python
