// Checks every gradient callback of a Problem (objective gradient and each row of the
// constraint Jacobian) against central differences, in the solvers' scaled variables:
//   error = |analytic − numeric| / max(1, |numeric|),  numeric = (F(z + h e_j) − F(z − h e_j)) / 2h,
// F = f / objective scale and g_i / constraint scale, z_j = x_j / scale_j, h = step · max(1, |z_j|).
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
  double error = 0.0;
};

struct GradientCheckReport {
  int derivatives_checked = 0;
  double max_error = 0.0;
  bool passed = false;
  std::vector<GradientCheckEntry> worst;  ///< largest errors first (at most 5)
};

GradientCheckReport CheckGradients(const Problem& problem, std::span<const double> x, double step = 1e-6,
                                   double tolerance = 1e-5);

}  // namespace clutchopt::optimize
