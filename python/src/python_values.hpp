// Values crossing between Python and the studies library: summary JSON (nlohmann) as Python
// dicts and lists, Python dicts as TOML tables for the study-file readers (a SizingProblem's
// or a simulation's keyword arguments are read by the same code as a [[optimize]] or
// [[simulation]] section, with the same checks and messages).
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include <toml++/toml.h>

#include "studies/io/json.hpp"

namespace clutchopt::python {

/// A JSON value as Python objects: None, bool, int, float, str, list, dict (keys in order).
pybind11::object ToPython(const Json& value);

/// A Python dict as a TOML table: bool, int, float (numpy scalars too), str, list, tuple and
/// dict values. `where` names the argument in messages ("SizingProblem: variables").
/// Throws InputError for another type.
toml::table ToToml(const pybind11::dict& dict, const std::string& where);

}  // namespace clutchopt::python
