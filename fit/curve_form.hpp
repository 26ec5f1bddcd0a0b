// The interface every force-travel curve form implements (the CRTP helper that gives a form
// its Ceres residual and its parameter gradient by automatic differentiation is
// AutoDiffCurveForm, fit/autodiff_curve_form.hpp: only the forms' headers parse ceres/jet.h).
//
// A form works in internal units chosen for conditioning (travel x in mm, force in N,
// parameters of order one); Report() maps the internal parameters to the reported SI
// ones, ReportJacobian() carries the covariance along (C_reported = J C Jᵀ).
// Adding a form = one header deriving from AutoDiffCurveForm<Form> with a templated
// `T Evaluate(const T* p, double travel_mm) const`, plus one line in curve_forms.cpp.
#pragma once

#include <array>
#include <cstddef>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <ceres/cost_function.h>

namespace clutchopt::fit {

inline constexpr int kMaxCurveParameters = 11;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// One parameter: its name, SI unit, meaning, internal → SI factor and internal bounds.
struct ParameterSpec {
  std::string name;
  std::string unit;         ///< SI unit of the reported value ("1" if dimensionless)
  std::string description;
  double internal_to_si = 1.0;
  double lower = -kInfinity, upper = kInfinity;  ///< bounds on the internal value
  bool fixed = false;                            ///< held at its initial value
};

/// A reported quantity that is not fitted (geometry, material) [SI].
struct FixedQuantity {
  std::string name, unit, description;
  double value;
};

class CurveForm {
 public:
  virtual ~CurveForm() = default;
  virtual std::string Name() const = 0;         ///< "poly", "exp-tanh", "almen-laszlo"
  virtual std::string Description() const = 0;  ///< one line for tables and plots
  virtual std::vector<ParameterSpec> Parameters() const = 0;  ///< internal parameters
  /// Force [N] at travel [mm] for internal parameters p.
  virtual double Force(const double* p, double travel_mm) const = 0;
  /// Force [N] and its gradient with respect to the internal parameters.
  virtual double ForceAndGradient(const double* p, double travel_mm, double* gradient) const = 0;
  /// Forces [N] at n travels [mm] and, unless `jacobian` is null, their gradients as an
  /// n × ParameterCount() row-major matrix (Ceres's layout): the fit's hot loop, one call.
  virtual void ForcesAndJacobian(const double* p, const double* travel_mm, std::size_t n, double* force, double* jacobian) const = 0;
  /// Parameters().size(), without building the specs.
  virtual std::size_t ParameterCount() const { return Parameters().size(); }
  /// Residual sqrt_weight · (force − f(travel)) as a new Ceres cost function (caller owns it).
  virtual ceres::CostFunction* NewResidual(double travel_mm, double force_N, double sqrt_weight) const = 0;
  /// Starting values (internal units) from the data (x in mm, y in N, weights).
  virtual std::vector<double> InitialGuess(const std::vector<double>& travel_mm, const std::vector<double>& force_N,
                                           const std::vector<double>& weight) const = 0;
  /// Linear in its parameters: squared-loss fits are solved exactly by QR instead of Ceres.
  virtual bool IsLinear() const { return false; }

  /// Reported parameters (SI); by default the free internal ones scaled by internal_to_si.
  virtual std::vector<ParameterSpec> ReportedParameters() const;
  virtual Eigen::VectorXd Report(const Eigen::VectorXd& internal) const;
  virtual Eigen::MatrixXd ReportJacobian(const Eigen::VectorXd& internal) const;
  virtual std::vector<FixedQuantity> FixedQuantities() const { return {}; }
  /// DiaphragmParams fields (names of model/diaphragm.hpp, SI) this fit determines.
  virtual std::map<std::string, double> ModelDiaphragm(const Eigen::VectorXd& internal) const = 0;
};

/// Creates a form by name for the given data (x in mm); see curve_forms.cpp.
struct CurveFormOptions {
  std::string form = "poly";      ///< poly, exp-tanh, almen-laszlo
  int degree = 5;                 ///< poly: 1..10
  bool intercept = false;         ///< poly: with c0
  bool gate_gain_free = false;    ///< exp-tanh: fit the gate gain too
  double gate_gain_per_m = 1e5;   ///< exp-tanh: gate gain g [1/m] (start value when free)
  double outer_diameter_m = 0.200;  ///< almen-laszlo: De [m]
  double inner_diameter_m = 0.150;  ///< almen-laszlo: Di [m] (finger root)
  double youngs_modulus_Pa = 206e9;  ///< almen-laszlo: E [Pa]
  double poissons_ratio = 0.3;       ///< almen-laszlo: ν [1]
};
std::unique_ptr<CurveForm> MakeCurveForm(const CurveFormOptions& options, const std::vector<double>& travel_mm);
/// The same for data whose travels span [travel_min_mm, travel_max_mm] (all a form needs of them).
std::unique_ptr<CurveForm> MakeCurveForm(const CurveFormOptions& options, double travel_min_mm, double travel_max_mm);
/// The names MakeCurveForm knows.
std::vector<std::string> CurveFormNames();

}  // namespace clutchopt::fit
