// fit(): a diaphragm force-travel curve fitted as `clutchopt fit` fits it
// (studies/cli/command_fit.cpp): the same option checks in the same order, the same reader
// of the data (fit::ParseForceTravelCsv: ranges, branches, directions, weights) and the same
// ComputeFit and summary (studies/kinds/fit_section.hpp). Arrays are handed to the reader
// as the CSV text they would be in a file (numbers in their shortest round-trip form, so the
// reader gets the same doubles), and its "FILE:LINE: column 'NAME': ..." messages are
// reworded as "fit: NAME[index]: ...".
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "fit/fit.hpp"
#include "python/src/bindings.hpp"
#include "python/src/errors.hpp"
#include "python/src/python_values.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/text.hpp"
#include "studies/kinds/fit_section.hpp"

namespace py = pybind11;

namespace clutchopt::python {
namespace {

/// The label the reader's messages carry for data given as arrays (rewritten by Reworded).
constexpr const char* kArrayLabel = "fit(arrays)";

/// The predictions of a fit (fit::FitResult::Predict), kept for FitResult.predict.
struct FittedCurve {
  fit::FitResult result;
};

/// The fit options of fit(), checked as `clutchopt fit` checks its flags (same order, same
/// ranges), into a FitSpec without its data.
FitSpec SpecOf(const py::dict& options) {
  auto text = [&](const char* key) { return options[key].cast<std::string>(); };
  auto number = [&](const char* key) { return options[key].cast<double>(); };
  FitSpec spec;
  spec.compare = options["compare"].cast<bool>();
  try {
    spec.branch = fit::ParseBranchSelection(text("branch"));
  } catch (const std::invalid_argument& error) {
    ThrowInputError(std::string("fit: ") + error.what());
  }
  const std::string model = text("model");
  const auto names = fit::CurveFormNames();
  if (std::find(names.begin(), names.end(), model) == names.end())
    ThrowInputError("fit: model '" + model + "': not a curve form; expected poly, exp-tanh or almen-laszlo");
  const py::object degree_object = options["degree"];
  if (py::isinstance<py::bool_>(degree_object) || !PyIndex_Check(degree_object.ptr()))
    ThrowInputError("fit: degree = " + py::repr(degree_object).cast<std::string>() + ": expected an integer in [1, 10]");
  const long long degree = degree_object.cast<long long>();
  CheckFitSetting("degree", static_cast<double>(degree), "fit: degree =");
  try {
    spec.options.loss = fit::ParseLoss(text("loss"));
  } catch (const std::invalid_argument& error) {
    ThrowInputError(std::string("fit: ") + error.what());
  }
  const double gate_gain = number("gate_gain_per_m"), outer = number("outer_diameter_m"), inner = number("inner_diameter_m");
  const double modulus = number("youngs_modulus_Pa"), poisson = number("poissons_ratio");
  CheckFitSetting("gate_gain_per_m", gate_gain, "fit: gate_gain_per_m =");
  CheckFitSetting("outer_diameter_m", outer, "fit: outer_diameter_m =");
  CheckFitSetting("inner_diameter_m", inner, "fit: inner_diameter_m =");
  CheckFitSetting("youngs_modulus_Pa", modulus, "fit: youngs_modulus_Pa =");
  CheckFitSetting("poissons_ratio", poisson, "fit: poissons_ratio =");
  spec.options.form = {model, static_cast<int>(degree), options["intercept"].cast<bool>(), options["gate_gain_free"].cast<bool>(),
                       gate_gain, outer, inner, modulus, poisson};
  CheckFitDiameters(spec.options.form, "fit: inner_diameter_m = " + FormatNumber(inner) + ": must be less than outer_diameter_m = ");
  return spec;
}

/// The shortest text that reads back as `value` (what the CSV reader parses).
std::string CellOf(double value) {
  char buffer[40];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : std::string("nan");
}

/// "fit(arrays):LINE: column 'NAME': REST" as "fit: NAME[LINE - 2]: REST" (line 1 is the
/// header, line k + 2 the element k), and " at line N" inside as " at index N - 2".
std::string Reworded(const std::string& message) {
  const std::string prefix = std::string(kArrayLabel) + ":";
  if (!message.starts_with(prefix)) return message;
  if (message.size() > prefix.size() && message[prefix.size()] == ' ') return "fit:" + message.substr(prefix.size());  // no line
  const std::size_t position = prefix.size();
  const std::size_t colon = message.find(": ", position);
  if (colon == std::string::npos) return message;
  const long line = std::strtol(message.substr(position, colon - position).c_str(), nullptr, 10);
  std::string rest = message.substr(colon + 2);
  for (std::size_t at = rest.find(" at line "); at != std::string::npos; at = rest.find(" at line ", at + 1)) {
    const std::size_t digits = at + 9;
    std::size_t end = digits;
    while (end < rest.size() && rest[end] >= '0' && rest[end] <= '9') ++end;
    if (end == digits) continue;
    const long other = std::strtol(rest.substr(digits, end - digits).c_str(), nullptr, 10);
    rest = rest.substr(0, at) + " at index " + std::to_string(other - 2) + rest.substr(end);
  }
  const std::string column = "column '";
  if (line >= 2 && rest.starts_with(column)) {
    const std::size_t quote = rest.find("': ", column.size());
    if (quote != std::string::npos)
      return "fit: " + rest.substr(column.size(), quote - column.size()) + "[" + std::to_string(line - 2) + "]: " + rest.substr(quote + 3);
  }
  if (line >= 2) return "fit: row " + std::to_string(line - 2) + ": " + rest;
  return "fit: " + rest;
}

py::tuple Fit(FitSpec spec) {
  FitComputation computed;
  Json summary;
  {
    py::gil_scoped_release release;
    try {
      computed = ComputeFit(spec);
      summary = FitSummary(spec, computed);
    } catch (const InputError& error) {
      throw InputError(Reworded(error.what()));
    }
  }
  return py::make_tuple(FittedCurve{computed.result}, ToPython(summary));
}

py::tuple FitFile(const std::string& path, const std::string& travel, const std::string& force, const std::string& direction,
                  const std::string& weight, const py::dict& options) {
  FitSpec spec = SpecOf(options);
  spec.data_file = path;
  spec.name = std::filesystem::path(path).stem().string();
  spec.columns = {travel, force, direction, weight};
  CheckInputFile(path, kMaxDataFileBytes);  // a pipe or /dev/zero: refused before it is read, as the CLI does
  return Fit(std::move(spec));
}

/// Columns {name: float array or list of str} as CSV text: a header line, then one line per element.
py::tuple FitColumns(const py::dict& columns, const std::string& travel, const std::string& force, const std::string& direction,
                     const std::string& weight, const py::dict& options) {
  FitSpec spec = SpecOf(options);
  std::vector<std::string> names;
  std::vector<std::vector<std::string>> cells;
  for (const auto& [key, value] : columns) {
    const std::string name = key.cast<std::string>();
    if (name.find_first_of(",\"\n\r") != std::string::npos)
      ThrowInputError("fit: column name '" + name + "': a name without commas, quotes or line breaks");
    names.push_back(name);
    std::vector<std::string> column;
    if (py::isinstance<py::list>(value)) {
      for (const auto& element : value) {
        std::string cell = element.cast<std::string>();
        if (cell.find_first_of(",\"\n\r") != std::string::npos)
          ThrowInputError("fit: " + name + "[" + std::to_string(column.size()) + "]: '" + cell +
                          "': expected loading, unloading, load, unload, up, down, +1 or -1");
        column.push_back(std::move(cell));
      }
    } else {
      const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
      if (!array) ThrowInputError("fit: " + name + ": expected an array of numbers");
      for (py::ssize_t k = 0; k < array.size(); ++k) column.push_back(CellOf(array.data()[k]));
    }
    cells.push_back(std::move(column));
  }
  std::string text;
  for (std::size_t j = 0; j < names.size(); ++j) text += (j ? "," : "") + names[j];
  text += '\n';
  const std::size_t rows = cells.empty() ? 0 : cells.front().size();
  for (std::size_t k = 0; k < rows; ++k) {
    for (std::size_t j = 0; j < cells.size(); ++j) text += (j ? "," : "") + cells[j][k];
    text += '\n';
  }
  spec.data_file = kArrayLabel;
  spec.name = "arrays";
  spec.data_text = std::move(text);
  spec.columns = {travel, force, direction, weight};
  return Fit(std::move(spec));
}

}  // namespace

void BindFit(py::module_& m) {
  py::class_<FittedCurve>(m, "FittedCurve", "A fitted force-travel curve (for predictions).")
      .def(
          "predict",
          [](const FittedCurve& curve, const py::array_t<double, py::array::c_style | py::array::forcecast>& travel_m) {
            py::array_t<double> force(travel_m.request().shape), error(travel_m.request().shape), slope(travel_m.request().shape);
            for (py::ssize_t k = 0; k < travel_m.size(); ++k) {
              const fit::Prediction p = curve.result.Predict(travel_m.data()[k]);
              force.mutable_data()[k] = p.force_N;
              error.mutable_data()[k] = p.standard_error_N;
              slope.mutable_data()[k] = p.slope_N_per_m;
            }
            return py::make_tuple(force, error, slope);
          },
          py::arg("travel_m"), "(force [N], standard error of the mean curve [N], slope [N/m]) at travels [m].");
  m.def("curve_form_names", &fit::CurveFormNames);
  m.def("fit_file", &FitFile, py::arg("path"), py::arg("travel_column"), py::arg("force_column"), py::arg("direction_column"),
        py::arg("weight_column"), py::arg("options"), "(FittedCurve, summary) of a CSV file, as `clutchopt fit`.");
  m.def("fit_columns", &FitColumns, py::arg("columns"), py::arg("travel_column"), py::arg("force_column"),
        py::arg("direction_column"), py::arg("weight_column"), py::arg("options"), "(FittedCurve, summary) of columns.");
}

}  // namespace clutchopt::python
