// Uncertain inputs of a robustness study ([[montecarlo]], robust sizing): the coefficients
// of a fitted diaphragm curve drawn from the fit's parameter covariance, and tolerances on
// model parameters, sampled plainly, by Latin hypercube or by Sobol points. The mathematics
// only; the study-file keys and the fit summaries are read by
// studies/io/uncertain_inputs_reader.hpp.
//
// A sample is a point u of the unit cube [0, 1)^d, d = Σ (fitted parameters) + tolerances,
// that depends only on (seed, sampling, d, samples, sample id). It is turned into values:
//   fit block      x = μ + A z,  z_j = Φ⁻¹(u_j),  A Aᵀ = Σ  (μ, Σ: the fit's reported
//                  parameters and their covariance). A = Pᵀ L D^½ from Eigen's pivoted LDLᵀ
//                  (Σ = Pᵀ L D Lᵀ P), which also factors a semi-definite Σ (a zero pivot gives
//                  a zero column; a pivot below −1e-10 max|D| is refused as indefinite).
//                  The values are mapped to the diaphragm fields the fit determines (poly:
//                  c_k; exp-tanh: a1, a2, a3, g; almen-laszlo: t, h0, r → c1..c3 by the
//                  form's own ModelDiaphragm()).
//   normal (sd)    x = x0 + sd z, z = Φ⁻¹(u); truncated to the parameter's valid range
//                  [a, b] by the inverse CDF, z = Φ⁻¹(Φ(α) + u (Φ(β) − Φ(α))),
//                  α = (a − x0)/sd, β = (b − x0)/sd (exact, and keeps the strata of a Latin
//                  hypercube or Sobol design).
//   uniform (±w)   x = x0 + w (2u − 1); truncated: uniform on [max(a, x0 − w), min(b, x0 + w)].
//   A _percent width is relative to the nominal x0: x = x0 (1 + f s), s the standard draw.
// Φ⁻¹ is Boost.Math's normal quantile. u is kept inside [2⁻⁵³, 1 − 2⁻⁵³] so Φ⁻¹ is finite.
// Fits are applied before tolerances (a tolerance on diaphragm.piston_force_scale scales the
// drawn curve).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <utility>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "model/actuator_params.hpp"
#include "uq/parameter_target.hpp"

namespace clutchopt {

enum class UncertainSampling { plain, latin_hypercube, sobol };

/// "plain", "latin-hypercube", "sobol".
const char* UncertainSamplingName(UncertainSampling sampling);

/// The parameter uncertainty of one `clutchopt fit` result.
struct FitUncertainty {
  std::string summary_path;                 ///< the fit's summary.json, as given (resolved against the study file's folder)
  std::string label;                        ///< column prefix: the fit's folder name ("downward_poly5")
  std::string form;                         ///< "poly", "exp-tanh", "almen-laszlo"
  std::vector<std::string> parameter_names; ///< reported parameters, "c1", "a1", "thickness"
  std::vector<std::string> units;           ///< their SI units
  std::vector<std::string> columns;         ///< "downward_poly5.c1_N"
  Eigen::VectorXd mean;                     ///< μ: the fitted values [SI]
  Eigen::MatrixXd covariance;               ///< Σ [SI²]
  Eigen::MatrixXd factor;                   ///< A with A Aᵀ = Σ
  int rank = 0;                             ///< number of pivots > 0
  std::map<std::string, double> fixed;      ///< almen-laszlo geometry: outer_diameter, ...

  /// The DiaphragmParams fields (names of model/diaphragm.hpp) at reported values x.
  std::map<std::string, double> DiaphragmFields(const Eigen::VectorXd& x) const;
};

enum class ToleranceDistribution { normal, uniform };

struct ParameterTolerance {
  ParameterTarget target;
  ToleranceDistribution distribution = ToleranceDistribution::normal;
  double width = 0.0;     ///< sd (normal) or half-width (uniform) [SI], or a fraction of x0 when relative
  bool relative = false;  ///< width given as a percentage of the nominal
  bool truncate = false;  ///< truncated to [target.lower, target.upper]
};

struct UncertainInputs {
  std::vector<FitUncertainty> fits;
  std::vector<ParameterTolerance> tolerances;
  UncertainSampling sampling = UncertainSampling::plain;
  std::uint64_t seed = 1;

  /// d, the dimension of the unit cube: the fits' parameters, then one per tolerance.
  std::size_t Dimension() const;
  /// One column per dimension, with unit: fit parameters, then the tolerated parameters.
  std::vector<std::string> Columns() const;
  bool Empty() const { return Dimension() == 0; }
};

/// Factor A of a symmetric positive semi-definite Σ with A Aᵀ = Σ (pivoted LDLᵀ); `rank`
/// receives the number of positive pivots. Throws std::invalid_argument when Σ is not
/// symmetric or is indefinite.
Eigen::MatrixXd CovarianceFactor(const Eigen::MatrixXd& covariance, int* rank = nullptr);

/// Points of the unit cube for a sample set of `samples` points; Point(id) depends only on
/// the inputs' sampling, seed and dimension, `samples` (Latin hypercube strata) and id.
/// Const and thread-safe.
class UncertainSampler {
 public:
  UncertainSampler(const UncertainInputs& inputs, std::int64_t samples);
  ~UncertainSampler();
  UncertainSampler(UncertainSampler&&) noexcept;
  std::int64_t samples() const { return samples_; }
  std::size_t dimension() const { return dimension_; }
  /// Point `id` in [2⁻⁵³, 1 − 2⁻⁵³]^d.
  std::vector<double> Point(std::int64_t id) const;

 private:
  struct Design;
  std::int64_t samples_;
  std::size_t dimension_;
  UncertainSampling sampling_;
  std::uint64_t seed_;
  std::unique_ptr<Design> design_;
};

/// The values (Columns() order, SI) of unit point `u` at the nominal parameters.
std::vector<double> SampleValues(const UncertainInputs& inputs, std::span<const double> u,
                                 const ActuatorParams<double>& nominal);

/// The parameters of one sample: `nominal` with the sample's values (SampleValues) set.
/// Pure; the piston-force scale multiplies the (drawn) coefficients.
ActuatorParams<double> ApplySampleValues(const UncertainInputs& inputs, const ActuatorParams<double>& nominal,
                                         std::span<const double> values);

/// A fixed sample set of N points (common random numbers for a robust design), in id order.
std::vector<std::vector<double>> UnitPoints(const UncertainInputs& inputs, std::int64_t samples);

/// The standard draw s of tolerance `t` at unit value u and nominal x0 [SI]: the sample is
/// x0 + width s (absolute) or x0 (1 + width s) (relative); truncation included.
double ToleranceDraw(const ParameterTolerance& t, double u, double x0);

/// The fit block of unit point `u`: (index in VisitFields order, value [SI]) of every
/// diaphragm field the fits set.
std::vector<std::pair<int, double>> FitFieldValues(const UncertainInputs& inputs, std::span<const double> u);

/// Unit point `u` applied to parameters of any scalar (double or ceres::Jet): fit fields
/// become constants, a tolerated parameter x0 becomes x0 + width s or x0 (1 + width s) with
/// s = ToleranceDraw(t, u, value of x0), so its derivative with respect to the nominal is
/// exact except for the truncation bounds' dependence on x0 (treated as fixed). For a robust
/// design whose variables carry tolerances. Equals ApplySampleValues(nominal,
/// SampleValues(u, nominal)) for T = double.
template <class T>
ActuatorParams<T> ApplyUnitPoint(const UncertainInputs& inputs, const ActuatorParams<T>& nominal, std::span<const double> u) {
  if (u.size() != inputs.Dimension()) throw std::invalid_argument("ApplyUnitPoint: one unit value per dimension expected");
  ActuatorParams<T> p = nominal;
  const auto fit_fields = FitFieldValues(inputs, u);
  int index = 0;
  VisitFields(p, [&](const char*, T& x, const FieldInfo&) {
    for (const auto& [field, value] : fit_fields)
      if (field == index) x = T(value);
    ++index;
  });
  std::size_t d = inputs.Dimension() - inputs.tolerances.size();
  for (const auto& t : inputs.tolerances) {
    const T x0 = TargetValue(t.target, p);
    const double s = ToleranceDraw(t, u[d++], ValueOf(x0));
    SetTarget(t.target, t.relative ? T(x0 * T(1.0 + t.width * s)) : T(x0 + T(t.width * s)), p);
  }
  return p;
}

}  // namespace clutchopt
