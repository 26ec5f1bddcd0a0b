#include "fit/gradient_check.hpp"

#include <ceres/gradient_checker.h>

namespace clutchopt::fit {

bool CheckGradient(const ceres::CostFunction& cost, const std::vector<double>& parameters, double relative_precision,
                   std::string* report) {
  // GradientChecker differentiates by Ridders' extrapolation, which starts from a relative
  // step of 1e-2 by default: 0.016 mm on a 1.6 mm kiss point, wider than the 0.01 mm tanh
  // gate of eq. (16), so it would misjudge a correct derivative. Start much smaller.
  ceres::NumericDiffOptions numeric;
  numeric.ridders_relative_initial_step_size = 1e-5;
  const ceres::GradientChecker checker(&cost, static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), numeric);
  ceres::GradientChecker::ProbeResults results;
  const double* blocks[] = {parameters.data()};
  const bool ok = checker.Probe(blocks, relative_precision, &results);
  if (report) *report = results.error_log;
  return ok;
}

}  // namespace clutchopt::fit
