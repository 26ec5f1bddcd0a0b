// ActuatorParams, its field list, and every quasi-static output over numpy arrays of
// operating points with exact Jacobians (model/quasi_static.hpp: eqs. (11)-(17), (32)-(35)),
// evaluated in C++ in one call: the loop over the points runs without the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <ceres/jet.h>

#include "model/actuator_params.hpp"
#include "model/format_number.hpp"
#include "model/parameter_lookup.hpp"
#include "model/quasi_static.hpp"
#include "python/src/bindings.hpp"
#include "python/src/errors.hpp"

namespace py = pybind11;

namespace clutchopt::python {
namespace {

using Params = ActuatorParams<double>;
/// Dual parts per Jet pass of the Jacobian: `wrt` is taken 8 names at a time.
constexpr int kJacobianJetWidth = 8;
using JacobianJet = ceres::Jet<double, kJacobianJetWidth>;

/// Fewest points a thread of a vectorised call takes (below, starting it costs more).
constexpr std::size_t kMinimumPointsPerThread = 4096;

/// Runs body(begin, end) over [0, n) in contiguous chunks on `threads` threads (0: one per
/// core; 1: this thread only). Each point's result depends on that point alone, so the numbers
/// do not depend on the thread count. When chunks throw, the exception of the first chunk
/// (the smallest index that failed) is rethrown after every chunk has finished.
template <class Body>
void ForChunks(std::size_t n, int threads, Body&& body) {
  std::size_t count = threads > 0 ? static_cast<std::size_t>(threads) : std::max(1u, std::thread::hardware_concurrency());
  count = std::min(count, std::max<std::size_t>(1, n / kMinimumPointsPerThread));
  if (count <= 1) {
    body(std::size_t{0}, n);
    return;
  }
  std::vector<std::exception_ptr> errors(count);
  std::vector<std::thread> workers;
  for (std::size_t c = 0; c < count; ++c)
    workers.emplace_back([&, c] {
      try {
        body(n * c / count, n * (c + 1) / count);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    });
  for (auto& worker : workers) worker.join();
  for (const auto& error : errors)
    if (error) std::rethrow_exception(error);
}

/// An operating variable as the CLI's --at names it: a key of the one table, kOperatingKeys
/// (model/quasi_static.hpp); piston_travel_mm is piston_travel_m scaled by 1e-3 (`to_si`).
struct OperatingPoint {
  OperatingVariable variable;
  double to_si = 1.0;
};

OperatingPoint ParseOperatingPoint(const std::string& name) {
  if (const OperatingKey* key = FindOperatingKey(name)) return {key->variable, key->to_si};
  ThrowInputError("quasi_static: unknown operating variable '" + name + "'; expected " + OperatingKeyList());
}

/// Indices into QuasiStaticOutputNames() of `outputs` (every output when empty).
std::vector<std::size_t> OutputIndices(const std::vector<std::string>& outputs) {
  static const std::vector<std::string> names = QuasiStaticOutputNames();
  std::vector<std::size_t> indices;
  if (outputs.empty()) {
    for (std::size_t k = 0; k < names.size(); ++k) indices.push_back(k);
    return indices;
  }
  for (const auto& output : outputs) {
    const auto it = std::find(names.begin(), names.end(), output);
    if (it == names.end()) {
      std::string list;
      for (const auto& name : names) list += (list.empty() ? "" : ", ") + name;
      ThrowInputError("quasi_static: '" + output + "' is no quasi-static output; expected one of: " + list);
    }
    indices.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  return indices;
}

/// The values as a flat C-contiguous double array, each finite and a valid operating value.
py::array_t<double, py::array::c_style | py::array::forcecast> CheckedValues(const Params& params, const py::handle& values,
                                                                            const std::string& name,
                                                                            const OperatingPoint& point) {
  // Numbers only: numpy would also turn the text "36" or True into a double.
  const py::array raw = py::array::ensure(values);
  if (!raw || py::isinstance<py::str>(values) || std::string("biuf").find(raw.dtype().kind()) == std::string::npos ||
      raw.dtype().kind() == 'b')
    ThrowInputError("quasi_static: " + name + ": expected a number or an array of numbers");
  auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
  if (!array) ThrowInputError("quasi_static: " + name + ": expected a number or an array of numbers");
  const double* data = array.data();
  for (py::ssize_t k = 0; k < array.size(); ++k) {
    const std::string where = "quasi_static: " + name + (array.ndim() == 0 ? "" : "[" + std::to_string(k) + "]");
    if (!std::isfinite(data[k])) ThrowInputError(where + ": " + FormatNumber(data[k]) + " is not a finite number");
    if (const std::string error = OperatingValueError(point.variable, data[k] * point.to_si); !error.empty())
      ThrowInputError(where + " = " + FormatNumber(data[k]) + ": " + error);
  }
  // A force beyond what the diaphragm reaches within its valid travel, as the CLI refuses it
  // (OperatingReachError): the first such point is named.
  const bool normal = point.variable == OperatingVariable::normal_force;
  if (!normal && point.variable != OperatingVariable::piston_force) {  // an angle or a travel: the lever's range
    for (py::ssize_t k = 0; k < array.size(); ++k)
      if (const std::string error = OperatingReachError(params, point.variable, data[k] * point.to_si); !error.empty())
        ThrowInputError("quasi_static: " + name + (array.ndim() == 0 ? "" : "[" + std::to_string(k) + "]") + " = " +
                        FormatNumber(data[k]) + ": " + error);
  }
  if (normal || point.variable == OperatingVariable::piston_force) {
    const double largest = normal ? MaxReachableNormalForce(params.diaphragm) : MaxReachablePistonForce(params.diaphragm);
    for (py::ssize_t k = 0; k < array.size(); ++k)
      if (!(data[k] * point.to_si <= largest))
        ThrowInputError("quasi_static: " + name + (array.ndim() == 0 ? "" : "[" + std::to_string(k) + "]") + " = " +
                        FormatNumber(data[k]) + ": " + OperatingReachError(params, point.variable, data[k] * point.to_si));
  }
  return array;
}

/// For each output of VisitOutputs: true when it needs the diaphragm's laws, so is NaN at a
/// point outside the valid travel (DependsOnDiaphragmLaws; the CLI gives null there).
const std::vector<bool>& DiaphragmOutputs() {
  static const std::vector<bool> depends = [] {
    std::vector<bool> made;
    for (const auto& output : QuasiStaticOutputNames()) made.push_back(DependsOnDiaphragmLaws(output));
    return made;
  }();
  return depends;
}

std::vector<py::ssize_t> ShapeOf(const py::array& array) { return {array.shape(), array.shape() + array.ndim()}; }

/// Every requested output at every point; `outside` counts the points whose piston travel
/// lies outside [0, valid_travel_max] (the CLI warns about each); there the outputs that need
/// the diaphragm's laws are NaN.
/// One Python float or int: {output: float} without numpy (most of a scalar call's cost
/// would otherwise be the 0-d arrays).
py::tuple QuasiStaticScalar(const Params& params, const std::string& name, double value, const OperatingPoint& point,
                            const std::vector<std::size_t>& indices, const std::vector<std::string>& names) {
  const std::string where = "quasi_static: " + name;
  if (!std::isfinite(value)) ThrowInputError(where + ": " + FormatNumber(value) + " is not a finite number");
  if (const std::string error = OperatingValueError(point.variable, value * point.to_si); !error.empty())
    ThrowInputError(where + " = " + FormatNumber(value) + ": " + error);
  if (const std::string error = OperatingReachError(params, point.variable, value * point.to_si); !error.empty())
    ThrowInputError(where + " = " + FormatNumber(value) + ": " + error);
  QuasiStaticPoint<double> q;
  try {
    q = EvaluateQuasiStaticAt(params, point.variable, value * point.to_si);
  } catch (const std::exception& error) {
    ThrowInputError(where + " = " + FormatNumber(value) + ": " + error.what());
  }
  const bool outside = !WithinValidTravel(params.diaphragm, q.piston_travel);
  std::vector<double> all;
  VisitOutputs(q, [&](const char*, double& x) { all.push_back(outside && DiaphragmOutputs()[all.size()] ? std::nan("") : x); });
  // The output names as Python strings made once (interned, kept for the process's life:
  // a static py::object would be released after the interpreter is gone).
  static const std::vector<PyObject*> keys = [&] {
    std::vector<PyObject*> made;
    for (const auto& output : names) made.push_back(PyUnicode_InternFromString(output.c_str()));
    return made;
  }();
  py::dict result;
  for (std::size_t index : indices) {
    const py::float_ number(all[index]);
    if (PyDict_SetItem(result.ptr(), keys[index], number.ptr()) != 0) throw py::error_already_set();
  }
  return py::make_tuple(result, outside ? 1 : 0, 0);
}

py::tuple QuasiStatic(const Params& params, const std::string& name, const py::handle& values,
                      const std::vector<std::string>& outputs, int threads) {
  const OperatingPoint point = ParseOperatingPoint(name);
  const std::vector<std::size_t> indices = OutputIndices(outputs);
  static const std::vector<std::string> names = QuasiStaticOutputNames();
  if (PyFloat_Check(values.ptr()) || (PyLong_Check(values.ptr()) && !PyBool_Check(values.ptr())))
    return QuasiStaticScalar(params, name, values.cast<double>(), point, indices, names);
  const auto array = CheckedValues(params, values, name, point);
  const auto n = static_cast<std::size_t>(array.size());
  std::vector<py::array_t<double>> columns;
  std::vector<double*> target(names.size(), nullptr);
  for (std::size_t index : indices) {
    columns.emplace_back(ShapeOf(array));
    target[index] = columns.back().mutable_data();
  }
  const double* in = array.data();
  const bool is_array = array.ndim() != 0;
  std::mutex mutex;
  std::size_t outside = 0;
  std::size_t first_outside = n;
  {
    py::gil_scoped_release release;
    ForChunks(n, threads, [&](std::size_t begin, std::size_t end) {
      std::size_t chunk_outside = 0, chunk_first = n;
      for (std::size_t k = begin; k < end; ++k) {
        QuasiStaticPoint<double> q;
        try {
          q = EvaluateQuasiStaticAt(params, point.variable, in[k] * point.to_si);
        } catch (const std::exception& error) {
          ThrowInputError("quasi_static: " + name + (is_array ? "[" + std::to_string(k) + "]" : "") + " = " +
                          FormatNumber(in[k]) + ": " + error.what());
        }
        const bool point_outside = !WithinValidTravel(params.diaphragm, q.piston_travel);
        std::size_t index = 0;
        VisitOutputs(q, [&](const char*, double& x) {
          const bool unknown = point_outside && DiaphragmOutputs()[index];
          if (double* column = target[index++]) column[k] = unknown ? std::nan("") : x;
        });
        if (point_outside) {
          if (chunk_outside == 0) chunk_first = k;
          ++chunk_outside;
        }
      }
      const std::lock_guard<std::mutex> lock(mutex);
      outside += chunk_outside;
      first_outside = std::min(first_outside, chunk_first);
    });
  }
  // A scalar point gives Python floats (what a scalar call wants, and 27 0-d arrays cost
  // more than the evaluation).
  py::dict result;
  for (std::size_t j = 0; j < indices.size(); ++j) {
    if (array.ndim() == 0)
      result[py::str(names[indices[j]])] = py::float_(*columns[j].data());
    else
      result[py::str(names[indices[j]])] = columns[j];
  }
  return py::make_tuple(result, outside, outside > 0 ? first_outside : 0);
}

/// Where each name of `wrt` sits: a parameter (its VisitFields index) or the operating
/// variable itself (-1).
std::vector<int> WrtIndices(const std::vector<std::string>& wrt, const std::string& variable) {
  const std::vector<std::string> parameters = ParameterNames();
  std::vector<int> indices;
  for (const auto& name : wrt) {
    if (name == variable) {
      indices.push_back(-1);
      continue;
    }
    const auto it = std::find(parameters.begin(), parameters.end(), name);
    if (it == parameters.end())
      ThrowInputError("jacobian: wrt: " + UnknownParameterMessage(name) + "; or the operating variable " + variable);
    if (std::find(indices.begin(), indices.end(), static_cast<int>(it - parameters.begin())) != indices.end())
      ThrowInputError("jacobian: wrt: '" + name + "' is given twice");
    indices.push_back(static_cast<int>(it - parameters.begin()));
  }
  return indices;
}

/// Values (points × outputs) and exact derivatives (points × outputs × wrt) of the
/// requested outputs, from Jet<double, 8> evaluations of the same model code, 8 names of
/// `wrt` per pass; the operating variable is held at its value unless it is in `wrt`.
py::tuple QuasiStaticJacobian(const Params& params, const std::string& name, const py::handle& values,
                              const std::vector<std::string>& outputs, const std::vector<std::string>& wrt, int threads) {
  const OperatingPoint point = ParseOperatingPoint(name);
  const auto array = CheckedValues(params, values, name, point);
  const std::vector<std::size_t> indices = OutputIndices(outputs);
  const std::vector<int> wrt_indices = WrtIndices(wrt, name);
  const auto n = static_cast<std::size_t>(array.size());
  const std::size_t m = indices.size(), p = wrt.size();
  std::vector<py::ssize_t> value_shape = ShapeOf(array), jacobian_shape = ShapeOf(array);
  value_shape.push_back(static_cast<py::ssize_t>(m));
  jacobian_shape.push_back(static_cast<py::ssize_t>(m));
  jacobian_shape.push_back(static_cast<py::ssize_t>(p));
  py::array_t<double> value_array(value_shape), jacobian_array(jacobian_shape);
  double* value_out = value_array.mutable_data();
  double* jacobian_out = jacobian_array.mutable_data();
  const double* in = array.data();
  const bool is_array = array.ndim() != 0;
  std::vector<int> output_slot(QuasiStaticOutputNames().size(), -1);
  for (std::size_t j = 0; j < m; ++j) output_slot[indices[j]] = static_cast<int>(j);
  {
    py::gil_scoped_release release;
    const std::size_t passes = std::max<std::size_t>(1, (p + kJacobianJetWidth - 1) / kJacobianJetWidth);
    for (std::size_t pass = 0; pass < passes; ++pass) {
      const std::size_t first = pass * kJacobianJetWidth, last = std::min(p, first + kJacobianJetWidth);
      ActuatorParams<JacobianJet> jet_params = CastParams<JacobianJet>(params);
      int variable_slot = -1;
      int field = 0;
      VisitFields(jet_params, [&](const char*, JacobianJet& x, const FieldInfo&) {
        for (std::size_t s = first; s < last; ++s)
          if (wrt_indices[s] == field) x.v[static_cast<int>(s - first)] = 1.0;
        ++field;
      });
      for (std::size_t s = first; s < last; ++s)
        if (wrt_indices[s] == -1) variable_slot = static_cast<int>(s - first);
      ForChunks(n, threads, [&](std::size_t begin, std::size_t end) {
        for (std::size_t k = begin; k < end; ++k) {
          JacobianJet value(in[k] * point.to_si);
          if (variable_slot >= 0) value.v[variable_slot] = point.to_si;
          QuasiStaticPoint<JacobianJet> q;
          try {
            q = EvaluateQuasiStaticAt(jet_params, point.variable, value);
          } catch (const std::exception& error) {
            ThrowInputError("jacobian: " + name + (is_array ? "[" + std::to_string(k) + "]" : "") + " = " +
                            FormatNumber(in[k]) + ": " + error.what());
          }
          // Outside the valid travel the diaphragm's outputs and their derivatives are NaN, as in quasi_static.
          const bool outside = !WithinValidTravel(params.diaphragm, q.piston_travel.a);
          std::size_t index = 0;
          VisitOutputs(q, [&](const char*, JacobianJet& x) {
            const bool unknown = outside && DiaphragmOutputs()[index];
            const int j = output_slot[index++];
            if (j < 0) return;
            for (std::size_t s = first; s < last; ++s)
              jacobian_out[(k * m + static_cast<std::size_t>(j)) * p + s] = unknown ? std::nan("") : x.v[static_cast<int>(s - first)];
          });
          if (pass == 0) {
            // The values of the double evaluation, as quasi_static gives them (a Jet's value part
            // can differ in the last bit: ceres divides as a * (1 / b)).
            auto point_values = EvaluateQuasiStaticAt(params, point.variable, in[k] * point.to_si);
            index = 0;
            VisitOutputs(point_values, [&](const char*, double& x) {
              const bool unknown = outside && DiaphragmOutputs()[index];
              const int j = output_slot[index++];
              if (j >= 0) value_out[k * m + static_cast<std::size_t>(j)] = unknown ? std::nan("") : x;
            });
          }
        }
      });
    }
  }
  return py::make_tuple(value_array, jacobian_array);
}

}  // namespace

void BindModel(py::module_& m) {
  py::class_<Params>(m, "ActuatorParams",
                     "All scalar parameters of the force-aided lever actuator (SI units), resolved and validated.")
      .def(py::init<>(), "The default set: Table 3 of Liu et al. 2017 (Ks = 7e4 N/m), upward diaphragm.")
      .def("get",
           [](Params& p, const std::string& name) {
             double value = 0.0;
             bool found = false;
             VisitFields(p, [&](const char* group, double& x, const FieldInfo& info) {
               if (!found && name == std::string(group) + "." + info.name) value = x, found = true;
             });
             if (!found) throw py::key_error(name);
             return value;
           },
           py::arg("name"), "The value of parameter `name` (full name, e.g. spring.stiffness) [SI unit of the field].")
      .def("values", [](const Params& p) { return PackValues(p); }, "Every value in field order [SI].")
      .def_property_readonly("piston_arm_model", [](const Params& p) { return PistonArmModelName(p.piston_arm_model); })
      .def("__copy__", [](const Params& p) { return Params(p); })
      .def("__deepcopy__", [](const Params& p, py::dict) { return Params(p); }, py::arg("memo"))
      .def(py::pickle([](const Params& p) { return py::make_tuple(PackValues(p), PistonArmModelName(p.piston_arm_model)); },
                      [](const py::tuple& state) {
                        Params p;
                        const auto values = state[0].cast<std::vector<double>>();
                        std::size_t k = 0;
                        VisitFields(p, [&](const char*, double& x, const FieldInfo&) { x = values.at(k++); });
                        p.piston_arm_model = ParsePistonArmModel(state[1].cast<std::string>());
                        Validate(p);
                        return p;
                      }));

  m.def("parameter_names", &ParameterNames, "Full names group.field of every scalar parameter, in field order.");
  m.def("parameter_fields",
        [] {
          py::list fields;
          Params p;
          VisitFields(p, [&](const char* group, double&, const FieldInfo& info) {
            fields.append(py::make_tuple(std::string(group) + "." + info.name, info.unit, info.symbol, info.lower, info.upper,
                                         info.description));
          });
          return fields;
        },
        "(name, unit, symbol, lower, upper, description) of every scalar parameter, in field order.");
  m.def("parameter_set_names", &ParameterSetNames);
  m.def("quasi_static_output_names", &QuasiStaticOutputNames);
  m.def("quasi_static", &QuasiStatic, py::arg("params"), py::arg("variable"), py::arg("values"), py::arg("outputs"),
        py::arg("threads") = 1,
        "({output: array}, points outside the valid travel, index of the first) at every operating point.");
  m.def("quasi_static_jacobian", &QuasiStaticJacobian, py::arg("params"), py::arg("variable"), py::arg("values"),
        py::arg("outputs"), py::arg("wrt"), py::arg("threads") = 1,
        "(values [points × outputs], d output / d wrt [points × outputs × wrt]).");
}

}  // namespace clutchopt::python
