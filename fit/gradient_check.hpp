// Ceres's gradient checker (analytic/automatic Jacobian against central differences) for
// one residual at one parameter point, behind a glog-free header. Ridders' extrapolation
// starts from a relative step of 1e-5 (see the .cpp).
#pragma once

#include <string>
#include <vector>

#include <ceres/cost_function.h>

namespace clutchopt::fit {

/// True when every Jacobian entry of `cost` (one parameter block) at `parameters` agrees
/// with numeric differentiation to `relative_precision`; `report` receives Ceres's text.
bool CheckGradient(const ceres::CostFunction& cost, const std::vector<double>& parameters, double relative_precision,
                   std::string* report = nullptr);

}  // namespace clutchopt::fit
