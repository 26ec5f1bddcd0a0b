// AutoDiffCurveForm<Form>: the CRTP helper that gives a curve form (fit/curve_form.hpp) its
// force, its parameter gradient and its Jacobian over many travels by forward-mode automatic
// differentiation with ceres::Jet, and its Ceres residual (NewResidual, fit/autodiff_residual.hpp).
// A form derives from it and defines `T Evaluate(const T* p, double travel_mm) const`.
// (NewResidual is defined in fit/autodiff_residual.hpp and instantiated explicitly in
// curve_forms.cpp, so that this header does not pull in glog, whose CHECK macro would
// clash with Catch's in the tests.)
#pragma once

#include <array>
#include <cstddef>

#include <ceres/cost_function.h>
#include <ceres/jet.h>

#include "fit/curve_form.hpp"

namespace clutchopt::fit {

template <class Form>
class AutoDiffCurveForm : public CurveForm {
 public:
  double Force(const double* p, double travel_mm) const override { return Self().Evaluate(p, travel_mm); }

  double ForceAndGradient(const double* p, double travel_mm, double* gradient) const override {
    double force = 0.0;
    ForcesAndJacobian(p, &travel_mm, 1, &force, gradient);
    return force;
  }

  // Jets as wide as the form's parameter count (3 or 4 for the nonlinear forms), not the
  // widest form's: a Jet's cost grows with its width.
  void ForcesAndJacobian(const double* p, const double* travel_mm, std::size_t n, double* force, double* jacobian) const override {
    if (!jacobian) {
      for (std::size_t i = 0; i < n; ++i) force[i] = Self().Evaluate(p, travel_mm[i]);
      return;
    }
    switch (ParameterCount()) {
      case 3: return JetPass<3>(p, travel_mm, n, force, jacobian);
      case 4: return JetPass<4>(p, travel_mm, n, force, jacobian);
      default: return JetPass<kMaxCurveParameters>(p, travel_mm, n, force, jacobian);
    }
  }

  ceres::CostFunction* NewResidual(double travel_mm, double force_N, double sqrt_weight) const override;

 private:
  template <int kWidth>
  void JetPass(const double* p, const double* travel_mm, std::size_t n, double* force, double* jacobian) const {
    using Jet = ceres::Jet<double, kWidth>;
    const std::size_t count = ParameterCount();
    std::array<Jet, kWidth> jets;
    for (std::size_t k = 0; k < count; ++k) jets[k] = Jet(p[k], static_cast<int>(k));
    for (std::size_t i = 0; i < n; ++i) {
      const Jet value = Self().Evaluate(jets.data(), travel_mm[i]);
      force[i] = value.a;
      for (std::size_t k = 0; k < count; ++k) jacobian[i * count + k] = value.v[static_cast<Eigen::Index>(k)];
    }
  }

  const Form& Self() const { return static_cast<const Form&>(*this); }
};

}  // namespace clutchopt::fit
