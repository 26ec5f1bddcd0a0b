#include "studies/uncertain_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include <boost/math/distributions/normal.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/seed_seq.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include "fit/forms/almen_laszlo_form.hpp"
#include "uq/doe_sampling.hpp"
#include "studies/io/input_files.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/summary_file.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"

namespace clutchopt {

const char* UncertainSamplingName(UncertainSampling sampling) {
  switch (sampling) {
    case UncertainSampling::plain: return "plain";
    case UncertainSampling::latin_hypercube: return "latin-hypercube";
    case UncertainSampling::sobol: return "sobol";
  }
  return "plain";
}

namespace {

constexpr double kSmallestUnit = 0x1p-53;  // keeps Φ⁻¹(u) finite (|z| ≤ 8.2)

double ClampUnit(double u) { return std::clamp(u, kSmallestUnit, 1.0 - kSmallestUnit); }

double StandardNormalQuantile(double u) { return boost::math::quantile(boost::math::normal_distribution<double>(), ClampUnit(u)); }
double StandardNormalCdf(double z) { return boost::math::cdf(boost::math::normal_distribution<double>(), z); }

std::string UnitSuffix(std::string unit) {
  for (char& c : unit)
    if (c == '*' || c == '/' || c == '^') c = '_';
  return unit;
}

// The folder that holds a summary.json names its fit ("downward_poly5").
std::string FitLabel(const std::string& path) {
  const std::filesystem::path p(path);
  std::string label = p.parent_path().filename().string();
  if (label.empty() || label == "." || label == "..") label = "fit";
  return label;
}

// A generator seeded from (seed, id): plain sampling's point id. The purpose word keeps it
// apart from the doe sampler's streams.
boost::random::mt19937_64 PlainGenerator(std::uint64_t seed, std::uint64_t id) {
  auto low = [](std::uint64_t v) { return static_cast<std::uint32_t>(v & 0xffffffffu); };
  auto high = [](std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); };
  boost::random::seed_seq sequence{low(seed), high(seed), low(id), high(id), 0x4d43504cu /* "MCPL" */};
  return boost::random::mt19937_64(sequence);
}

// x = μ + A z, z_i = Φ⁻¹(u_d), d running on from `d`.
Eigen::VectorXd DrawFit(const FitUncertainty& fit, std::span<const double> u, std::size_t& d) {
  Eigen::VectorXd z(fit.mean.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = StandardNormalQuantile(u[d++]);
  return fit.mean + fit.factor * z;
}

}  // namespace

std::map<std::string, double> FitUncertainty::DiaphragmFields(const Eigen::VectorXd& x) const {
  std::map<std::string, double> fields;
  if (form == "poly") {
    for (std::size_t k = 0; k < parameter_names.size(); ++k)
      fields["piston_force_" + parameter_names[k]] = x(static_cast<Eigen::Index>(k));  // "c3" → piston_force_c3
  } else if (form == "exp-tanh") {
    static const std::map<std::string, std::string> kFields = {{"a1", "normal_force_stiffness"},
                                                               {"a2", "kiss_point"},
                                                               {"a3", "normal_force_curvature"},
                                                               {"gate_gain", "gate_gain"}};
    for (std::size_t k = 0; k < parameter_names.size(); ++k) fields[kFields.at(parameter_names[k])] = x(static_cast<Eigen::Index>(k));
  } else {  // almen-laszlo: internal units t [mm], h0 [mm], r [1]
    const fit::AlmenLaszloForm form_law(fit::AlmenLaszloGeometry{fixed.at("outer_diameter"), fixed.at("inner_diameter"),
                                                                 fixed.at("youngs_modulus"), fixed.at("poissons_ratio")});
    Eigen::VectorXd internal(3);
    for (std::size_t k = 0; k < 3; ++k) {
      const double value = x(static_cast<Eigen::Index>(k));
      internal(static_cast<Eigen::Index>(k)) = parameter_names[k] == "lever_ratio" ? value : value * 1e3;
    }
    fields = form_law.ModelDiaphragm(internal);
  }
  return fields;
}

Eigen::MatrixXd CovarianceFactor(const Eigen::MatrixXd& covariance, int* rank) {
  const Eigen::Index n = covariance.rows();
  if (covariance.cols() != n) throw std::invalid_argument("covariance is not square");
  const double largest = covariance.cwiseAbs().maxCoeff();
  if (!std::isfinite(largest)) throw std::invalid_argument("covariance has a non-finite entry");
  if ((covariance - covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * std::max(largest, 1e-300))
    throw std::invalid_argument("covariance is not symmetric");
  if (rank) *rank = 0;
  if (n == 0 || largest == 0.0) return Eigen::MatrixXd::Zero(n, n);
  // Scale to unit diagonal first (the fit's parameters differ by orders of magnitude).
  Eigen::VectorXd scale(n);
  for (Eigen::Index i = 0; i < n; ++i) scale(i) = covariance(i, i) > 0.0 ? std::sqrt(covariance(i, i)) : 1.0;
  const Eigen::MatrixXd scaled = scale.asDiagonal().inverse() * covariance * scale.asDiagonal().inverse();
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(scaled);
  const Eigen::VectorXd d = ldlt.vectorD();
  const double d_max = std::max(d.maxCoeff(), 0.0);
  int positive = 0;
  Eigen::VectorXd root(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (d(i) < -1e-10 * std::max(d_max, 1e-300)) throw std::invalid_argument("covariance is indefinite (negative pivot)");
    root(i) = d(i) > 1e-14 * d_max ? std::sqrt(d(i)) : 0.0;
    positive += root(i) > 0.0 ? 1 : 0;
  }
  if (rank) *rank = positive;
  // scaled = Pᵀ L D Lᵀ P  →  A = S Pᵀ L D^½.
  const Eigen::MatrixXd l = ldlt.matrixL();
  Eigen::MatrixXd a = ldlt.transpositionsP().transpose() * (l * root.asDiagonal());
  return scale.asDiagonal() * a;
}

FitUncertainty ReadFitUncertainty(const std::string& summary_path, const std::string& where) {
  const std::string prefix = where + ": " + summary_path + ": ";
  const Json summary = ReadSummaryFile(summary_path, prefix, "the summary.json of `clutchopt fit` or a [[fit]] section");
  if (JsonString(summary, "kind") != "fit" || !summary.contains("parameters") ||
      !summary["parameters"].is_array() || !summary.contains("covariance") || !summary["covariance"].is_object())
    throw InputError(prefix + "not a fit summary (expected \"kind\": \"fit\", \"parameters\" and \"covariance\")");
  if (JsonString(summary, "status") != "converged") throw InputError(prefix + "the fit did not converge; refit before sampling from it");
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
    fit.columns.push_back(fit.label + "." + fit.parameter_names.back() + "_" + UnitSuffix(fit.units.back()));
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

std::size_t UncertainInputs::Dimension() const {
  std::size_t d = tolerances.size();
  for (const auto& f : fits) d += static_cast<std::size_t>(f.mean.size());
  return d;
}

std::vector<std::string> UncertainInputs::Columns() const {
  std::vector<std::string> columns;
  for (const auto& f : fits) columns.insert(columns.end(), f.columns.begin(), f.columns.end());
  for (const auto& t : tolerances) columns.push_back(t.target.column);
  return columns;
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
        fit.columns.push_back(fit.label + "." + fit.parameter_names[k] + "_" + UnitSuffix(fit.units[k]));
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

struct UncertainSampler::Design {
  std::unique_ptr<doe::LatinHypercube> hypercube;
  std::vector<std::uint64_t> shift;
};

UncertainSampler::UncertainSampler(const UncertainInputs& inputs, std::int64_t samples)
    : samples_(samples), dimension_(inputs.Dimension()), sampling_(inputs.sampling), seed_(inputs.seed),
      design_(std::make_unique<Design>()) {
  if (samples < 1) throw std::invalid_argument("UncertainSampler: at least one sample");
  if (sampling_ == UncertainSampling::latin_hypercube && dimension_ > 0)
    design_->hypercube = std::make_unique<doe::LatinHypercube>(samples, dimension_, seed_);
  if (sampling_ == UncertainSampling::sobol) design_->shift = doe::SobolDigitalShift(dimension_, seed_);
}

UncertainSampler::~UncertainSampler() = default;
UncertainSampler::UncertainSampler(UncertainSampler&&) noexcept = default;

std::vector<double> UncertainSampler::Point(std::int64_t id) const {
  if (id < 0 || id >= samples_) throw std::out_of_range("UncertainSampler: sample id " + std::to_string(id) + " outside the set");
  std::vector<double> u(dimension_);
  if (dimension_ == 0) return u;
  if (sampling_ == UncertainSampling::latin_hypercube) {
    u = design_->hypercube->Point(id);
  } else if (sampling_ == UncertainSampling::sobol) {
    u = doe::SobolPoint(dimension_, id, design_->shift);
  } else {
    auto generator = PlainGenerator(seed_, static_cast<std::uint64_t>(id));
    boost::random::uniform_real_distribution<double> uniform(0.0, 1.0);
    for (auto& v : u) v = uniform(generator);
  }
  for (auto& v : u) v = ClampUnit(v);
  return u;
}

std::vector<std::vector<double>> UnitPoints(const UncertainInputs& inputs, std::int64_t samples) {
  const UncertainSampler sampler(inputs, samples);
  std::vector<std::vector<double>> points;
  points.reserve(static_cast<std::size_t>(samples));
  for (std::int64_t id = 0; id < samples; ++id) points.push_back(sampler.Point(id));
  return points;
}

double ToleranceDraw(const ParameterTolerance& t, double u, double x0) {
  u = ClampUnit(u);
  const double width = t.relative ? t.width * std::abs(x0) : t.width;  // absolute width [SI]
  // Standardised bounds of the valid range, as multiples of the width.
  double low = -std::numeric_limits<double>::infinity(), high = std::numeric_limits<double>::infinity();
  if (t.truncate && width > 0.0) {
    low = (t.target.lower - x0) / width;
    high = (t.target.upper - x0) / width;
    if (t.relative && x0 < 0.0) {  // x = x0 (1 + f s) = x0 − width s: the bounds swap and change sign
      const double swapped_low = -high;
      high = -low;
      low = swapped_low;
    }
  }
  double s = 0.0;
  if (t.distribution == ToleranceDistribution::normal) {
    if (!t.truncate) return StandardNormalQuantile(u);
    const double a = StandardNormalCdf(low), b = StandardNormalCdf(high);
    if (!(b > a)) return std::clamp(0.0, low, high);
    s = StandardNormalQuantile(a + u * (b - a));
    s = std::clamp(s, low, high);
  } else {
    const double a = std::max(-1.0, low), b = std::min(1.0, high);
    if (!(b > a)) return std::clamp(0.0, low, high);
    s = a + u * (b - a);
  }
  return s;
}

std::vector<std::pair<int, double>> FitFieldValues(const UncertainInputs& inputs, std::span<const double> u) {
  std::vector<std::pair<int, double>> assignments;
  std::size_t d = 0;
  for (const auto& fit : inputs.fits) {
    const Eigen::VectorXd x = DrawFit(fit, u, d);
    ActuatorParams<double> probe;
    // Named references, not a structured binding: clang 14 (the fuzz build) cannot capture
    // a structured binding in the lambda below.
    for (const auto& field : fit.DiaphragmFields(x)) {
      const std::string& name = field.first;
      const double value = field.second;
      int index = 0, found = -1;
      VisitFields(probe, [&](const char* group, double&, const FieldInfo& info) {
        if (found < 0 && std::string(group) == "diaphragm" && name == info.name) found = index;
        ++index;
      });
      if (found < 0) throw std::logic_error("FitFieldValues: unknown diaphragm field " + name);
      assignments.push_back({found, value});
    }
  }
  return assignments;
}

std::vector<double> SampleValues(const UncertainInputs& inputs, std::span<const double> u, const ActuatorParams<double>& nominal) {
  if (u.size() != inputs.Dimension()) throw std::invalid_argument("SampleValues: one unit value per dimension expected");
  std::vector<double> values;
  std::size_t d = 0;
  for (const auto& fit : inputs.fits) {
    const Eigen::VectorXd x = DrawFit(fit, u, d);
    values.insert(values.end(), x.data(), x.data() + x.size());
  }
  for (const auto& t : inputs.tolerances) {
    const double x0 = TargetValue(t.target, nominal);
    const double s = ToleranceDraw(t, u[d++], x0);
    values.push_back(t.relative ? x0 * (1.0 + t.width * s) : x0 + t.width * s);
  }
  return values;
}

ActuatorParams<double> ApplySampleValues(const UncertainInputs& inputs, const ActuatorParams<double>& nominal,
                                         std::span<const double> values) {
  if (values.size() != inputs.Dimension()) throw std::invalid_argument("ApplySampleValues: one value per column expected");
  ActuatorParams<double> p = nominal;
  std::size_t d = 0;
  for (const auto& fit : inputs.fits) {
    const Eigen::Index n = fit.mean.size();
    Eigen::VectorXd x(n);
    for (Eigen::Index i = 0; i < n; ++i) x(i) = values[d++];
    for (const auto& [name, value] : fit.DiaphragmFields(x)) {
      double* field = FindField(p, "diaphragm." + name);
      if (!field) throw std::logic_error("ApplySampleValues: unknown diaphragm field " + name);
      *field = value;
    }
  }
  for (const auto& t : inputs.tolerances) SetTarget(t.target, values[d++], p);
  return p;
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
    else j[std::string(width) + "_" + UnitSuffix(t.target.unit)] = t.width;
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
