// The Ceres residual of AutoDiffCurveForm: sqrt_weight · (force − f(travel)), differentiated
// automatically (DynamicAutoDiffCostFunction, the parameter count is known at run time).
// Included only where the forms are instantiated (curve_forms.cpp): it pulls in glog.
#pragma once

#include <ceres/dynamic_autodiff_cost_function.h>

#include "fit/autodiff_curve_form.hpp"

namespace clutchopt::fit {

template <class Form>
struct AutoDiffCurveResidual {
  const Form* form;
  double travel_mm, force_N, sqrt_weight;
  template <class T>
  bool operator()(T const* const* p, T* residual) const {
    residual[0] = T(sqrt_weight) * (T(force_N) - form->Evaluate(p[0], travel_mm));
    return true;
  }
};

template <class Form>
ceres::CostFunction* AutoDiffCurveForm<Form>::NewResidual(double travel_mm, double force_N, double sqrt_weight) const {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<AutoDiffCurveResidual<Form>, 4>(
      new AutoDiffCurveResidual<Form>{&Self(), travel_mm, force_N, sqrt_weight});
  cost->AddParameterBlock(static_cast<int>(Parameters().size()));
  cost->SetNumResiduals(1);
  return cost;
}

}  // namespace clutchopt::fit
