// Ceres's gradient checker (analytic/automatic Jacobian against central differences) for
// one residual at one parameter point, behind a glog-free header. Ridders' extrapolation
// starts from a relative step of 1e-5 (see the .cpp). Each Jacobian entry J_ij passes when
//   |J_ij − N_ij| <= atol_ij + rtol · max(|J_ij|, |N_ij|),
//   rtol = relative_precision,  atol_ij = kGradientCheckNoise · max(|r_i|, function_scale) / h_j,
//   h_j = 1e-5 · |p_j| (1e-5 when p_j = 0),
// N the numeric Jacobian, r the residuals at p. atol is the rounding error of a difference
// quotient of r at the starting step: each residual carries a relative error of at most
// kGradientCheckNoise. Ceres's own test is purely relative (absolute only where an entry is
// exactly 0), which refuses a correct derivative that rounding swamps; a test absolute
// below 1, the form issue 14 found elsewhere, lets a 13 % error through when the residual
// is ~1e-4 in SI units. Give `function_scale` when r is a small difference of large values
// (r = F_model − F_measured with F ~ 500 N and r ~ 1 N: the rounding is that of 500 N).
#pragma once

#include <string>
#include <vector>

#include <ceres/cost_function.h>

namespace clutchopt::fit {

/// Relative error of one residual evaluation assumed by CheckGradient's absolute floor
/// (some 500 ulp of a double: a residual that is a chain of closed forms).
inline constexpr double kGradientCheckNoise = 1e-13;

/// True when every Jacobian entry of `cost` (one parameter block) at `parameters` passes
/// the mixed test above; `report` receives Ceres's table and the entries that failed.
bool CheckGradient(const ceres::CostFunction& cost, const std::vector<double>& parameters, double relative_precision,
                   std::string* report = nullptr, double function_scale = 0.0);

}  // namespace clutchopt::fit
