#include "studies/io/uncertain_inputs_reader.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "model/field_info.hpp"
#include "studies/io/diaphragm_fit.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/json.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/summary_file.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "uq/doe_sampling.hpp"

namespace clutchopt {

namespace {

// The folder that holds a summary.json names its fit ("downward_poly5").
std::string FitLabel(const std::string& path) {
  const std::filesystem::path p(path);
  std::string label = p.parent_path().filename().string();
  if (label.empty() || label == "." || label == "..") label = "fit";
  return label;
}

}  // namespace

FitUncertainty ReadFitUncertainty(const std::string& summary_path, const std::string& where) {
  const std::string prefix = where + ": " + PathInMessage(summary_path) + ": ";
  const Json summary = ReadSummaryFile(summary_path, prefix, "the summary.json of `clutchopt fit` or a [[fit]] section");
  if (JsonString(summary, "kind") != "fit" || !summary.contains("parameters") ||
      !summary["parameters"].is_array() || !summary.contains("covariance") || !summary["covariance"].is_object())
    throw InputError(prefix + "not a fit summary (expected \"kind\": \"fit\", \"parameters\" and \"covariance\")");
  CheckFitSummaryStatus(summary, prefix, "sampling from it");
  FitUncertainty fit;
  fit.summary_path = summary_path;
  fit.label = FitLabel(summary_path);
  fit.form = JsonString(summary, "form");
  if (fit.form != "poly" && fit.form != "exp-tanh" && fit.form != "almen-laszlo")
    throw InputError(prefix + "form '" + fit.form + "' is unknown; allowed poly, exp-tanh, almen-laszlo");
  const Json& covariance = summary["covariance"];
  if (!JsonBool(covariance, "available"))
    throw InputError(prefix + "the fit has no parameter covariance (\"covariance.available\" is false); nothing to sample");
  const Json& parameters = summary["parameters"];
  const auto n = static_cast<Eigen::Index>(parameters.size());
  if (n == 0) throw InputError(prefix + "the fit has no parameters");
  // Bounded before anything is sized by it: the largest form is the degree-10 polynomial.
  constexpr Eigen::Index kMaxFitParameters = static_cast<Eigen::Index>(kPistonForceMaxDegree) + 1;
  if (n > kMaxFitParameters)
    throw InputError(prefix + "parameters: " + std::to_string(n) + " entries; allowed at most " + std::to_string(kMaxFitParameters) +
                     " (c0..c10 of a polynomial fit)");
  fit.mean.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Json& p = parameters[static_cast<std::size_t>(i)];
    if (!p.is_object() || !p.contains("name") || !p["name"].is_string() || !p.contains("value") || !p["value"].is_number())
      throw InputError(prefix + "parameters[" + std::to_string(i + 1) + "]: expected { name, unit, value }");
    fit.parameter_names.push_back(p["name"].get<std::string>());
    fit.units.push_back(JsonString(p, "unit", "1"));
    fit.mean(i) = p["value"].get<double>();
    if (!std::isfinite(fit.mean(i))) throw InputError(prefix + "parameters[" + std::to_string(i + 1) + "].value is not finite");
    fit.columns.push_back(fit.label + "." + fit.parameter_names.back() + "_" + ColumnSafeUnit(fit.units.back()));
  }
  const Json& matrix = JsonArray(covariance, "matrix");
  if (!matrix.is_array() || static_cast<Eigen::Index>(matrix.size()) != n)
    throw InputError(prefix + "covariance.matrix: expected " + std::to_string(n) + " rows, one per parameter");
  fit.covariance.resize(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Json& row = matrix[static_cast<std::size_t>(i)];
    if (!row.is_array() || static_cast<Eigen::Index>(row.size()) != n)
      throw InputError(prefix + "covariance.matrix[" + std::to_string(i + 1) + "]: expected " + std::to_string(n) + " numbers");
    for (Eigen::Index j = 0; j < n; ++j) {
      const Json& v = row[static_cast<std::size_t>(j)];
      if (!v.is_number() || !std::isfinite(v.get<double>()))
        throw InputError(prefix + "covariance.matrix[" + std::to_string(i + 1) + "][" + std::to_string(j + 1) + "]: not a finite number");
      fit.covariance(i, j) = v.get<double>();
    }
  }
  try {
    fit.factor = CovarianceFactor(fit.covariance, &fit.rank);
  } catch (const std::invalid_argument& error) {
    throw InputError(prefix + "covariance.matrix: " + error.what() + "; allowed: a symmetric positive semi-definite matrix");
  }
  if (fit.form == "poly") {
    for (const auto& name : fit.parameter_names) {
      const bool ok = name.size() >= 2 && name.size() <= 3 && name[0] == 'c' && name.find_first_not_of("0123456789", 1) == std::string::npos &&
                      std::stoi(name.substr(1)) <= static_cast<int>(kPistonForceMaxDegree);
      if (!ok) throw InputError(prefix + "parameter '" + name + "' is not a polynomial coefficient c0..c10");
    }
  } else if (fit.form == "exp-tanh") {
    for (const auto& name : fit.parameter_names)
      if (name != "a1" && name != "a2" && name != "a3" && name != "gate_gain")
        throw InputError(prefix + "parameter '" + name + "' is not one of a1, a2, a3, gate_gain");
  } else {
    if (fit.parameter_names != std::vector<std::string>{"thickness", "cone_height", "lever_ratio"})
      throw InputError(prefix + "expected the parameters thickness, cone_height, lever_ratio");
    const Json& fixed = JsonArray(summary, "fixed_quantities");
    for (const auto& q : fixed)
      if (q.is_object() && q.contains("name") && q["name"].is_string() && q.contains("value") && q["value"].is_number())
        fit.fixed[q["name"].get<std::string>()] = q["value"].get<double>();
    for (const char* name : {"outer_diameter", "inner_diameter", "youngs_modulus", "poissons_ratio"})
      if (!fit.fixed.count(name)) throw InputError(prefix + "fixed_quantities: '" + name + "' missing (the disc geometry)");
  }
  return fit;
}

namespace {

// A tolerance's width: exactly one of these keys (cross-field, checked after the reading); sd
// and plus_minus in the unit the parameter is given in (`unit`: mm for a _mm name), the
// _percent ones of |nominal|.
struct ToleranceWidths {
  double sd = 0.0;
  double plus_minus = 0.0;
  double sd_percent = 0.0;
  double plus_minus_percent = 0.0;
};
auto ToleranceFields(const char* unit) {
  return [unit](ToleranceWidths& widths, auto&& visit) {
    visit(widths.sd, SettingInfo{"sd", unit, 0.0, 1e12, true});
    visit(widths.plus_minus, SettingInfo{"plus_minus", unit, 0.0, 1e12, true});
    visit(widths.sd_percent, SettingInfo{"sd_percent", "%", 0.0, 100.0, true});
    visit(widths.plus_minus_percent, SettingInfo{"plus_minus_percent", "%", 0.0, 100.0, true});
  };
}

constexpr auto kUncertainInputFields = [](UncertainInputs& inputs, auto&& visit) {
  visit(inputs.seed, SettingInfo{"seed", "", 0, 9223372036854775807.0});  // [0, 2^63 - 1]
};

}  // namespace

UncertainInputs ReadUncertainInputs(const TomlContext& c) {
  UncertainInputs inputs;
  const std::filesystem::path folder = std::filesystem::path(c.file).parent_path();
  if (const toml::node* node = c.table.get("diaphragm_fit")) {
    std::vector<std::pair<std::string, const toml::node*>> paths;
    if (const auto* text = node->as_string()) {
      paths.push_back({text->get(), node});
    } else if (const auto* array = node->as_array()) {
      for (const auto& element : *array) {
        const auto* item = element.as_string();
        if (!item) throw InputError(c.Where(&element) + c.Field("diaphragm_fit") + ": expected a path string");
        paths.push_back({item->get(), &element});
      }
    } else {
      throw InputError(c.Where(node) + c.Field("diaphragm_fit") + ": expected a path (string) or an array of paths to fit summary.json files");
    }
    for (const auto& [path, element] : paths) {
      RefuseEmptyPath(path, c.Where(element) + c.Field("diaphragm_fit"));
      const std::string resolved = (folder / path).lexically_normal().string();
      RecordInputFile(resolved, c.Where(element) + c.Field("diaphragm_fit"));  // the output may not hold it
      FitUncertainty fit = ReadFitUncertainty(resolved, c.Where(element) + c.Field("diaphragm_fit"));
      for (const auto& other : inputs.fits) {
        if (other.summary_path == fit.summary_path)
          throw InputError(c.Where(element) + c.Field("diaphragm_fit") + ": '" + path + "' is given twice");
        if (other.label == fit.label) fit.label += "_" + std::to_string(inputs.fits.size() + 1);
        // Two fits setting the same field would draw it twice.
        const auto a = other.DiaphragmFields(other.mean), b = fit.DiaphragmFields(fit.mean);
        for (const auto& [name, value] : b)
          if (a.count(name))
            throw InputError(c.Where(element) + c.Field("diaphragm_fit") + ": '" + path + "' sets diaphragm." + name +
                             ", which an earlier fit sets too; allowed: fits of different laws (piston force, normal force)");
      }
      fit.columns.clear();
      for (std::size_t k = 0; k < fit.parameter_names.size(); ++k)
        fit.columns.push_back(fit.label + "." + fit.parameter_names[k] + "_" + ColumnSafeUnit(fit.units[k]));
      inputs.fits.push_back(std::move(fit));
    }
  }
  if (const toml::node* node = c.table.get("tolerances")) {
    const auto* array = node->as_array();
    if (!array) throw InputError(c.Where(node) + c.Field("tolerances") + ": expected an array of { parameter, sd | plus_minus | sd_percent | plus_minus_percent }");
    for (std::size_t k = 0; k < array->size(); ++k) {
      const toml::node& element = (*array)[k];
      const std::string path = c.Field("tolerances") + "[" + std::to_string(k + 1) + "]";
      const toml::table* table = element.as_table();
      if (!table) throw InputError(c.Where(&element) + path + ": expected a table { parameter = ..., sd = ... }");
      const TomlContext t{*table, c.file, path};
      std::vector<std::string> keys = SettingKeys<ToleranceWidths>(ToleranceFields(""), {"parameter"});
      keys.emplace_back("truncate");
      t.CheckKeys(keys);
      ParameterTolerance tolerance;
      const std::string name = t.RequireString("parameter");
      std::string why;
      if (!ResolveParameterTarget(name, tolerance.target, &why))
        throw InputError(t.Where(table->get("parameter")) + t.Field("parameter") + ": " + why);
      for (const auto& other : inputs.tolerances)
        if (other.target.parameter == tolerance.target.parameter)
          throw InputError(t.Where(table->get("parameter")) + t.Field("parameter") + ": '" + tolerance.target.parameter +
                           "' has a tolerance twice");
      const std::string unit = tolerance.target.shown_unit == "1" ? "" : tolerance.target.shown_unit;
      const auto width_fields = ToleranceFields(unit.c_str());
      ToleranceWidths widths;
      ReadSettingValues(t, widths, width_fields);
      int given = 0;
      width_fields(widths, [&](double& value, const SettingInfo& info) {
        if (!table->get(info.key)) return;
        ++given;
        const std::string k_name = info.key;
        tolerance.distribution = k_name.starts_with("sd") ? ToleranceDistribution::normal : ToleranceDistribution::uniform;
        tolerance.relative = k_name.ends_with("_percent");
        tolerance.width = tolerance.relative ? value / 100.0 : value * tolerance.target.shown_scale;
      });
      if (given != 1)
        throw InputError(t.Where(nullptr) + path + ": expected exactly one of sd, plus_minus, sd_percent, plus_minus_percent (" +
                         std::to_string(given) + " given)");
      tolerance.truncate = t.Boolean("truncate").value_or(false);
      inputs.tolerances.push_back(tolerance);
    }
  }
  if (const auto sampling = c.String("sampling")) {
    if (*sampling == "plain") inputs.sampling = UncertainSampling::plain;
    else if (*sampling == "latin-hypercube") inputs.sampling = UncertainSampling::latin_hypercube;
    else if (*sampling == "sobol") inputs.sampling = UncertainSampling::sobol;
    else
      throw InputError(c.Where(c.table.get("sampling")) + c.Field("sampling") + ": unknown sampling '" + *sampling +
                       "'; allowed plain, latin-hypercube, sobol");
  }
  ReadSettingValues(c, inputs, kUncertainInputFields);
  if (inputs.sampling == UncertainSampling::sobol && inputs.Dimension() > doe::SobolMaxDimension())
    throw InputError(c.Where(c.table.get("sampling")) + c.Field("sampling") + ": sobol supports at most " +
                     std::to_string(doe::SobolMaxDimension()) + " dimensions; these inputs have " + std::to_string(inputs.Dimension()));
  return inputs;
}

Json UncertainInputsJson(const UncertainInputs& inputs) {
  Json fits = Json::array();
  for (const auto& f : inputs.fits) {
    Json parameters = Json::array();
    for (std::size_t k = 0; k < f.parameter_names.size(); ++k) {
      const auto i = static_cast<Eigen::Index>(k);
      parameters.push_back({{"name", f.parameter_names[k]},
                            {"unit", f.units[k]},
                            {"column", f.columns[k]},
                            {"mean", f.mean(i)},
                            {"standard_deviation", std::sqrt(std::max(f.covariance(i, i), 0.0))}});
    }
    Json matrix = Json::array();
    for (Eigen::Index i = 0; i < f.covariance.rows(); ++i) {
      Json row = Json::array();
      for (Eigen::Index j = 0; j < f.covariance.cols(); ++j) row.push_back(f.covariance(i, j));
      matrix.push_back(row);
    }
    fits.push_back({{"summary", f.summary_path},
                    {"form", f.form},
                    {"distribution", "multivariate normal (the fit's parameter covariance)"},
                    {"rank", f.rank},
                    {"parameters", parameters},
                    {"covariance", matrix}});
  }
  Json tolerances = Json::array();
  for (const auto& t : inputs.tolerances) {
    Json j = {{"parameter", t.target.parameter},
              {"column", t.target.column},
              {"distribution", t.distribution == ToleranceDistribution::normal ? "normal" : "uniform"},
              {"truncated_to_valid_range", t.truncate}};
    const char* width = t.distribution == ToleranceDistribution::normal ? "sd" : "plus_minus";
    if (t.relative) j[std::string(width) + "_percent"] = t.width * 100.0;
    else j[std::string(width) + "_" + ColumnSafeUnit(t.target.unit)] = t.width;
    if (t.truncate) j["valid_range"] = {t.target.lower, t.target.upper};
    tolerances.push_back(j);
  }
  return {{"sampling", UncertainSamplingName(inputs.sampling)},
          {"seed", inputs.seed},
          {"dimension", inputs.Dimension()},
          {"diaphragm_fits", fits},
          {"tolerances", tolerances}};
}

}  // namespace clutchopt
