// The sizing problem (Problem 1, optimize/quasi_static_design.hpp) from an [[optimize]]
// table built from Python dicts and read by ReadOptimizeSpec (the study reader: the same
// checks and messages). SizingProblem evaluates the objective and the constraints with their
// exact Jet gradients (QuasiStaticDesignProblem::Evaluate, what the drivers call);
// solve_sizing runs RunOptimize (the drivers of `clutchopt optimize`) and returns
// OptimizeSummary, the section's summary.json without its file list.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "optimize/quasi_static_design.hpp"
#include "python/src/bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/python_values.hpp"
#include "studies/io/json.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/kinds/optimize_common.hpp"
#include "studies/kinds/optimize_section.hpp"

namespace py = pybind11;

namespace clutchopt::python {
namespace {

constexpr const char* kWhere = "SizingProblem";

/// The sizing section of `table` (a problem other than sizing is refused).
OptimizeSectionSpec ReadSizing(const py::dict& table) {
  const toml::table toml_table = ToToml(table, kWhere);
  OptimizeSectionSpec spec = ReadOptimizeSpec(TomlContext{toml_table, kWhere, ""});
  if (spec.problem != "sizing") ThrowInputError(std::string(kWhere) + ": problem: only the sizing problem (Problem 1)");
  return spec;
}

class SizingProblem {
 public:
  SizingProblem(const ResolvedParameters& params, const py::dict& table) : spec_(ReadSizing(table)) {
    ActuatorParams<double> base = params.params;
    if (spec_.diaphragm) base.diaphragm = NamedDiaphragm<double>(*spec_.diaphragm);  // as RunOptimize
    try {
      problem_ = std::make_unique<optimize::QuasiStaticDesignProblem>(base, spec_.design);
    } catch (const std::exception& error) {
      ThrowInputError(std::string(kWhere) + ": " + error.what());
    }
  }

  py::list Variables() const {
    py::list list;
    for (const auto& v : problem_->Variables())
      list.append(py::dict(py::arg("name") = v.name, py::arg("unit") = v.unit, py::arg("lower") = v.lower,
                           py::arg("upper") = v.upper, py::arg("scale") = v.scale, py::arg("initial") = v.initial,
                           py::arg("auxiliary") = v.auxiliary));
    return list;
  }

  py::list Constraints() const {
    py::list list;
    for (const auto& c : problem_->Constraints())
      list.append(py::dict(py::arg("name") = c.name, py::arg("group") = c.group, py::arg("unit") = c.unit,
                           py::arg("sense") = c.sense == optimize::ConstraintSense::at_least ? ">=" : "<=",
                           py::arg("bound") = c.bound, py::arg("scale") = c.scale));
    return list;
  }

  py::dict Objective() const {
    const auto& o = problem_->Objective();
    return py::dict(py::arg("name") = o.name, py::arg("unit") = o.unit,
                    py::arg("sense") = o.sense == optimize::ObjectiveSense::minimize ? "minimize" : "maximize",
                    py::arg("scale") = o.scale);
  }

  /// The start design with its auxiliary variables completed (what RunOptimize starts from).
  std::vector<double> Start() const {
    std::vector<double> start;
    for (const auto& v : problem_->Variables()) start.push_back(v.initial);
    problem_->CompleteStart(start);
    return start;
  }

  std::vector<double> CompleteStart(std::vector<double> x) const {
    CheckSize(x);
    problem_->CompleteStart(x);
    return x;
  }

  /// (f, g, df/dx or None, dg/dx or None) at x [physical units].
  py::tuple Evaluate(const std::vector<double>& x, bool gradients) const {
    CheckSize(x);
    const std::size_t n = problem_->NumVariables(), m = problem_->NumConstraints();
    double objective = 0.0;
    py::array_t<double> constraints(static_cast<py::ssize_t>(m));
    py::array_t<double> gradient(static_cast<py::ssize_t>(gradients ? n : 0));
    py::array_t<double> jacobian(std::vector<py::ssize_t>{static_cast<py::ssize_t>(gradients ? m : 0), static_cast<py::ssize_t>(n)});
    bool ok = false;
    {
      py::gil_scoped_release release;
      ok = problem_->Evaluate(x, objective, std::span<double>(constraints.mutable_data(), m),
                              std::span<double>(gradient.mutable_data(), gradients ? n : 0),
                              std::span<double>(jacobian.mutable_data(), gradients ? m * n : 0));
    }
    if (!ok) ThrowInputError(std::string(kWhere) + ": the model cannot be evaluated at this design");
    if (!gradients) return py::make_tuple(objective, constraints, py::none(), py::none());
    return py::make_tuple(objective, constraints, gradient, jacobian);
  }

  py::object Figures(const std::vector<double>& x) const {
    CheckSize(x);
    return ToPython(FiguresToJson(problem_->Figures(problem_->ParamsAt(x))));
  }

 private:
  void CheckSize(const std::vector<double>& x) const {
    if (x.size() != problem_->NumVariables())
      ThrowInputError(std::string(kWhere) + ": x has " + std::to_string(x.size()) + " entries; expected " +
                      std::to_string(problem_->NumVariables()) + " (the variables, then the auxiliary ones)");
  }

  OptimizeSectionSpec spec_;
  std::unique_ptr<optimize::QuasiStaticDesignProblem> problem_;
};

py::object SolveSizing(const ResolvedParameters& params, const py::dict& table) {
  const OptimizeSectionSpec spec = ReadSizing(table);
  Json summary;
  {
    py::gil_scoped_release release;
    const OptimizeOutcome outcome = RunOptimize(spec, params.params, std::string(kWhere) + ": ");
    summary = OptimizeSummary(spec, outcome, params);
  }
  return ToPython(summary);
}

}  // namespace

void BindOptimize(py::module_& m) {
  py::class_<SizingProblem>(m, "SizingProblem", "Problem 1 read from an [[optimize]] table.")
      .def(py::init<const ResolvedParameters&, const py::dict&>(), py::arg("params"), py::arg("table"))
      .def("variables", &SizingProblem::Variables)
      .def("constraints", &SizingProblem::Constraints)
      .def("objective_info", &SizingProblem::Objective)
      .def("start", &SizingProblem::Start)
      .def("complete_start", &SizingProblem::CompleteStart, py::arg("x"))
      .def("evaluate", &SizingProblem::Evaluate, py::arg("x"), py::arg("gradients"))
      .def("figures", &SizingProblem::Figures, py::arg("x"));
  m.def("solve_sizing", &SolveSizing, py::arg("params"), py::arg("table"),
        "The drivers of `clutchopt optimize` on the table's problem: the section summary.");
}

}  // namespace clutchopt::python
