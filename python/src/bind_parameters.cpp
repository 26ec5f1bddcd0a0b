// Resolving the actuator parameters as the CLI does (studies/io/parameter_file.hpp): a
// parameter file, then `name=value` assignments (the CLI's --set), range-checked with the
// CLI's messages. The Python Parameters class keeps the sources and resolves them again on
// every change, so a refused change leaves the previous values.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "python/src/bindings.hpp"
#include "studies/io/parameter_file.hpp"

namespace py = pybind11;

namespace clutchopt::python {

void BindParameters(py::module_& m) {
  py::class_<ResolvedParameters>(m, "ResolvedParameters", "Parameters resolved from their sources, with where each was set.")
      .def_readonly("params", &ResolvedParameters::params)
      .def_readonly("parameter_set", &ResolvedParameters::parameter_set)
      .def_readonly("diaphragm", &ResolvedParameters::diaphragm)
      .def_property_readonly("origin", [](const ResolvedParameters& r) { return r.origin; });
  m.def(
      "resolve_parameters",
      [](const std::vector<std::string>& files, const std::vector<std::string>& assignments) {
        ParameterBuilder builder;
        for (const auto& file : files) builder.AddFile(file);
        for (const auto& assignment : assignments) builder.AddAssignment(assignment);
        return builder.Resolve();
      },
      py::arg("files"), py::arg("assignments"),
      "Parameter files in order, then name=value assignments (as --params and --set); InputError for bad input.");
}

}  // namespace clutchopt::python
