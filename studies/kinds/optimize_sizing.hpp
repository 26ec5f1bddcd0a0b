// Problem 1 (optimize/quasi_static_design.hpp) solved as an [[optimize]] section with
// problem = "sizing" does it, without files: the start design assessed and gradient-checked,
// every solver of the spec run, the solvers compared. Shared by [[optimize]] and [[robust]]
// (its nominal design).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "optimize/gradient_check.hpp"
#include "optimize/quasi_static_design.hpp"
#include "optimize/result.hpp"
#include "studies/kinds/optimize_spec.hpp"

namespace clutchopt {

/// Everything one section computes (no files).
struct OptimizeOutcome {
  ActuatorParams<double> base;      ///< the study's parameters with the section's diaphragm
  std::vector<double> start;        ///< the start design (the paper's, unless `initial` given)
  optimize::OptimizationResult start_assessment;
  std::vector<optimize::OptimizationResult> results;  ///< one per solver, in order
  optimize::GradientCheckReport gradient_check;       ///< at the start design
  optimize::DesignFigures before, after;              ///< on a 401-point check grid
  double largest_disagreement = 0.0;  ///< max over solvers of |Δx_j| / (upper_j − lower_j)
  double objective_disagreement = 0.0;  ///< max relative objective difference to the first solver
  bool agree = true;
};

/// The study's parameters with the section's named diaphragm, which keeps `user_diaphragm`.
ActuatorParams<double> SizingBase(const OptimizeSectionSpec& spec, const ActuatorParams<double>& params,
                                  const UserDiaphragmValues& user_diaphragm = {});

/// Problem 1 on SizingBase; what it refuses is an InputError prefixed by `where`. Built by the
/// section's check too, before the study's first case (studies/kinds/optimize_common.hpp,
/// BuildSectionProblem).
std::unique_ptr<optimize::QuasiStaticDesignProblem> BuildSizingProblem(const OptimizeSectionSpec& spec,
                                                                       const ActuatorParams<double>& params, const std::string& where,
                                                                       const UserDiaphragmValues& user_diaphragm = {});

/// Builds the problem and runs every solver. Throws InputError for bad specs, prefixed by
/// `where` ("file:line: optimize[1]: "). The section's named diaphragm keeps `user_diaphragm`
/// (studies/io/section_diaphragm.hpp: UserDiaphragm of the study's parameters).
OptimizeOutcome RunOptimize(const OptimizeSectionSpec& spec, const ActuatorParams<double>& params,
                            const std::string& where, const UserDiaphragmValues& user_diaphragm = {});

}  // namespace clutchopt
