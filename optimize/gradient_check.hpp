// Checks every gradient callback of a Problem (objective gradient and each row of the
// constraint Jacobian) against central differences, in the solvers' scaled variables:
//   numeric = (F(z + h e_j) − F(z − h e_j)) / 2h,   z_j = x_j / scale_j,  h = step · max(1, |z_j|),
//   F = f / objective scale and g_i / constraint scale,
// with a mixed relative/absolute test (one entry passes when)
//   |analytic − numeric| <= atol + rtol · max(|analytic|, |numeric|),
//   rtol = `tolerance`,  atol = function_noise · max(1, |F(z)|, |F(z + h e_j)|, |F(z − h e_j)|) / h.
// atol is the rounding error of the difference quotient itself: each value of F carries a
// relative error of at most `function_noise` (default 1e-13, some 500 ulp of a double for a
// model that is a chain of closed forms; an iterative inner solve needs more), so the
// quotient carries up to function_noise · |F| / h; the 1 is the function's declared scale
// (F is divided by it), the rounding floor of a value that is near 0 by cancellation (the
// PID study's overshoot constraints are ~1e-14 at the start). With the defaults atol is 1e-7
// in scaled units, so an error e in a derivative d is caught once e |d| > 1e-7 + rtol |d|:
// the former |analytic − numeric| / max(1, |numeric|) <= rtol was an absolute test at rtol
// below 1 and let a 13 % error through for a function of size 1e-4 (issue 14). The error reported per entry is
//   error = |analytic − numeric| / (max(|analytic|, |numeric|) + atol / rtol),
// a relative error with a floor where the derivative is lost in rounding; passed ⇔ every
// error <= rtol (the same test as above).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "optimize/problem.hpp"

namespace clutchopt::optimize {

struct GradientCheckEntry {
  std::string function;  ///< "objective" or the constraint name
  std::string variable;
  double analytic = 0.0;  ///< scaled derivative
  double numeric = 0.0;   ///< scaled central difference
  double error = 0.0;      ///< |analytic − numeric| / (max(|analytic|, |numeric|) + atol / rtol)
  double absolute_floor = 0.0;  ///< atol [scaled units]
};

struct GradientCheckReport {
  int derivatives_checked = 0;
  double max_error = 0.0;
  bool passed = false;
  std::vector<GradientCheckEntry> worst;  ///< largest errors first (at most 5)
};

/// `step`: relative central-difference step in scaled variables; `tolerance`: rtol;
/// `function_noise`: relative error of one evaluation of f and g (sets atol, see above).
GradientCheckReport CheckGradients(const Problem& problem, std::span<const double> x, double step = 1e-6,
                                   double tolerance = 1e-5, double function_noise = 1e-13);

}  // namespace clutchopt::optimize
