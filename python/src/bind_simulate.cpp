// Closed-loop simulations (studies/kinds/simulation_section.hpp): a built-in scenario with the
// integrator settings `clutchopt simulate` takes and checks (--integrator, --step, --rtol), or
// a [[simulation]] table built from keyword arguments and read by ReadSimulationSpec; both
// run by ComputeSimulation and summarised by SimulationSummary, as the CLI and the study
// runner do. The trajectories come back as numpy arrays under the CSV's column names.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>
#include <utility>
#include <vector>

#include "python/src/bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/python_values.hpp"
#include "simulate/sample_outputs.hpp"
#include "studies/io/json.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/kinds/simulation_section.hpp"

namespace py = pybind11;

namespace clutchopt::python {
namespace {

/// Every run's trajectory as {column: array} (the columns of trajectory_LABEL.csv), and the summary.
py::tuple Results(const SimulationSpec& spec, const ResolvedParameters& params) {
  std::vector<VariantRun> runs;
  Json summary;
  {
    py::gil_scoped_release release;
    runs = ComputeSimulation(spec, params);
    summary = SimulationSummary(spec, params, runs);
  }
  const std::vector<std::string> output_names = SampleOutputNames();
  py::list results;
  for (const VariantRun& run : runs) {
    const Trajectory<double>& trajectory = run.trajectory;
    const auto n = static_cast<py::ssize_t>(trajectory.time.size());
    std::vector<py::array_t<double>> columns;
    for (std::size_t j = 0; j < 1 + output_names.size() + trajectory.state_names.size(); ++j) columns.emplace_back(n);
    std::vector<double*> data;
    for (auto& column : columns) data.push_back(column.mutable_data());
    for (py::ssize_t k = 0; k < n; ++k) {
      const auto index = static_cast<std::size_t>(k);
      data[0][k] = trajectory.time[index];
      std::size_t j = 1;
      auto outputs = trajectory.outputs[index];
      VisitOutputs(outputs, [&](const char*, double& value) { data[j++][k] = value; });
      for (double value : trajectory.states[index]) data[j++][k] = value;
    }
    py::dict named;
    named["time_s"] = columns[0];
    for (std::size_t j = 0; j < output_names.size(); ++j) named[py::str(output_names[j])] = columns[1 + j];
    for (std::size_t j = 0; j < trajectory.state_names.size(); ++j)
      named[py::str("state." + trajectory.state_names[j])] = columns[1 + output_names.size() + j];
    results.append(py::make_tuple(run.variant.label, named));
  }
  return py::make_tuple(results, ToPython(summary));
}

/// A built-in scenario with `clutchopt simulate`'s settings, checked as its flags are.
py::tuple SimulateBuiltin(const ResolvedParameters& params, const std::string& name, const std::string& integrator, double step_s,
                          double relative_tolerance) {
  SimulationSpec spec = BuiltinScenario(name);  // InputError "simulate: unknown scenario ...", as the CLI's
  if (integrator != "cvode" && integrator != "rk4")
    ThrowInputError("simulate: integrator '" + integrator + "': expected cvode or rk4");
  CheckSimulationSetting("step_s", step_s, "simulate: step_s =");
  CheckSimulationSetting("relative_tolerance", relative_tolerance, "simulate: relative_tolerance =");
  spec.integrator = integrator;
  spec.step_s = step_s;
  spec.adaptive.relative_tolerance = relative_tolerance;
  CheckSimulationBounds(spec, [&](const char*) { return "simulate: scenario " + name + ": "; });
  return Results(spec, params);
}

/// A [[simulation]] table from keyword arguments, read as a study section is.
py::tuple SimulateTable(const ResolvedParameters& params, const py::dict& table) {
  const toml::table toml_table = ToToml(table, "simulate");
  const SimulationSpec spec = ReadSimulationSpec(TomlContext{toml_table, "simulate", ""});
  return Results(spec, params);
}

}  // namespace

void BindSimulate(py::module_& m) {
  m.def("builtin_scenario_names", &BuiltinScenarioNames);
  m.def("simulate_builtin", &SimulateBuiltin, py::arg("params"), py::arg("scenario"), py::arg("integrator"), py::arg("step_s"),
        py::arg("relative_tolerance"), "([(label, {column: array})], summary) of a built-in scenario.");
  m.def("simulate_table", &SimulateTable, py::arg("params"), py::arg("table"),
        "([(label, {column: array})], summary) of a [[simulation]] table.");
}

}  // namespace clutchopt::python
