#include "uq/uncertain_inputs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/distributions/normal.hpp>

#include "fit/forms/almen_laszlo_form.hpp"
#include "model/parameter_lookup.hpp"
#include "uq/counter_random.hpp"
#include "uq/doe_sampling.hpp"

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

// The stream of plain sampling's point id: coordinate j is draw j. The purpose word keeps
// it apart from the doe sampler's streams.
uq::PhiloxStream PlainGenerator(std::uint64_t seed, std::uint64_t id) {
  return uq::PhiloxStream(seed, 0x4d43504cu /* "MCPL" */, id);
}

// x = μ + A z, z_i = Φ⁻¹(u_d), d running on from `d`.
Eigen::VectorXd DrawFit(const FitUncertainty& fit, std::span<const double> u, std::size_t& d) {
  Eigen::VectorXd z(fit.mean.size());
  for (Eigen::Index i = 0; i < z.size(); ++i) z(i) = StandardNormalQuantile(u[d++]);
  return fit.mean + fit.factor * z;
}

// The field `name` ("kiss_point") of p.diaphragm, or nullptr: FindField(p, "diaphragm." + name)
// without spelling every field's full name (once per case and field of a Monte Carlo).
double* DiaphragmField(ActuatorParams<double>& p, const std::string& name) {
  double* found = nullptr;
  VisitFields(p.diaphragm, [&](double& x, const FieldInfo& info) {
    if (!found && name == info.name) found = &x;
  });
  return found;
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

struct UncertainSampler::Design {
  std::unique_ptr<doe::LatinHypercube> hypercube;
  std::unique_ptr<doe::SobolSequence> sobol;  ///< sampling sobol: the points, shifted
};

UncertainSampler::UncertainSampler(const UncertainInputs& inputs, std::int64_t samples)
    : samples_(samples), dimension_(inputs.Dimension()), sampling_(inputs.sampling), seed_(inputs.seed),
      design_(std::make_unique<Design>()) {
  if (samples < 1) throw std::invalid_argument("UncertainSampler: at least one sample");
  if (sampling_ == UncertainSampling::latin_hypercube && dimension_ > 0)
    design_->hypercube = std::make_unique<doe::LatinHypercube>(samples, dimension_, seed_);
  if (sampling_ == UncertainSampling::sobol)
    design_->sobol = std::make_unique<doe::SobolSequence>(dimension_, doe::SobolDigitalShift(dimension_, seed_));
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
    u = design_->sobol->Point(id);
  } else {
    auto generator = PlainGenerator(seed_, static_cast<std::uint64_t>(id));
    for (auto& v : u) v = generator.Uniform();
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
      double* field = DiaphragmField(p, name);
      if (!field) throw std::logic_error("ApplySampleValues: unknown diaphragm field " + name);
      *field = value;
    }
  }
  for (const auto& t : inputs.tolerances) SetTarget(t.target, values[d++], p);
  return p;
}

}  // namespace clutchopt
