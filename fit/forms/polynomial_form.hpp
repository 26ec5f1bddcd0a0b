// Polynomial piston-force law, eq. (15) generalised: degree 1..10, with or without the
// intercept (the paper's form is degree 5 without). Fitted in the scaled Chebyshev basis
// of fit/polynomial_basis.hpp; reported as the model's monomial coefficients
//   Fc = Σ_k c_k (lp / 1 mm)^k   [N],  c_k in N.
#pragma once

#include <string>

#include "fit/autodiff_curve_form.hpp"
#include "fit/polynomial_basis.hpp"

namespace clutchopt::fit {

class PolynomialForm : public AutoDiffCurveForm<PolynomialForm> {
 public:
  explicit PolynomialForm(PolynomialBasis basis) : basis_(basis) {}

  template <class T>
  T Evaluate(const T* p, double travel_mm) const {
    double row[kMaxCurveParameters];
    basis_.Row(travel_mm, row);
    T sum(0.0);
    for (std::size_t j = 0; j < basis_.Size(); ++j) sum += T(row[j]) * p[j];
    return sum;
  }

  // Linear in p: the gradient is the basis row itself, no Jets needed.
  double Force(const double* p, double travel_mm) const override {
    double row[kMaxCurveParameters];
    basis_.Row(travel_mm, row);
    double sum = 0.0;
    for (std::size_t j = 0; j < basis_.Size(); ++j) sum += row[j] * p[j];
    return sum;
  }
  double ForceAndGradient(const double* p, double travel_mm, double* gradient) const override {
    double force = 0.0;
    ForcesAndJacobian(p, &travel_mm, 1, &force, gradient);
    return force;
  }
  void ForcesAndJacobian(const double* p, const double* travel_mm, std::size_t n, double* force, double* jacobian) const override {
    const std::size_t size = basis_.Size();
    double row[kMaxCurveParameters];
    for (std::size_t i = 0; i < n; ++i) {
      basis_.Row(travel_mm[i], row);
      double sum = 0.0;
      for (std::size_t j = 0; j < size; ++j) sum += row[j] * p[j];
      force[i] = sum;
      if (jacobian)
        for (std::size_t j = 0; j < size; ++j) jacobian[i * size + j] = row[j];
    }
  }
  std::size_t ParameterCount() const override { return basis_.Size(); }
  std::string Name() const override { return "poly"; }
  std::string Description() const override {
    return "polynomial degree " + std::to_string(basis_.degree) + (basis_.intercept ? " with" : " without") + " intercept";
  }
  std::vector<ParameterSpec> Parameters() const override {
    std::vector<ParameterSpec> specs;
    for (std::size_t j = 0; j < basis_.Size(); ++j)
      specs.push_back({"b" + std::to_string(j), "N", "Chebyshev coefficient in the scaled travel", 1.0});
    return specs;
  }
  std::vector<double> InitialGuess(const std::vector<double>& x, const std::vector<double>& y,
                                   const std::vector<double>& w) const override;
  bool IsLinear() const override { return true; }

  std::vector<ParameterSpec> ReportedParameters() const override {
    std::vector<ParameterSpec> specs;
    for (int k = basis_.intercept ? 0 : 1; k <= basis_.degree; ++k)
      specs.push_back({"c" + std::to_string(k), "N", "coefficient of (lp/1mm)^" + std::to_string(k) + ", eq. (15)", 1.0});
    return specs;
  }
  Eigen::VectorXd Report(const Eigen::VectorXd& internal) const override { return ReportedMap() * internal; }
  Eigen::MatrixXd ReportJacobian(const Eigen::VectorXd&) const override { return ReportedMap(); }
  std::map<std::string, double> ModelDiaphragm(const Eigen::VectorXd& internal) const override {
    const Eigen::VectorXd c = basis_.MonomialMap() * internal;
    std::map<std::string, double> fields;
    for (int k = 0; k <= 10; ++k) fields["piston_force_c" + std::to_string(k)] = k <= basis_.degree ? c(k) : 0.0;
    if (!basis_.intercept) fields["piston_force_c0"] = 0.0;
    return fields;
  }
  const PolynomialBasis& basis() const { return basis_; }

 private:
  Eigen::MatrixXd ReportedMap() const {
    const Eigen::MatrixXd map = basis_.MonomialMap();
    return basis_.intercept ? map : Eigen::MatrixXd(map.bottomRows(map.rows() - 1));
  }
  PolynomialBasis basis_;
};

extern template class AutoDiffCurveForm<PolynomialForm>;  // instantiated in curve_forms.cpp

}  // namespace clutchopt::fit
