// Problem 1 solved for a section (studies/kinds/optimize_sizing.hpp).
#include "studies/kinds/optimize_sizing.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "optimize/system_parameters.hpp"
#include "studies/io/input_error.hpp"
#include "studies/kinds/optimize_common.hpp"

namespace clutchopt {

using namespace clutchopt::optimize;

ActuatorParams<double> SizingBase(const OptimizeSectionSpec& spec, const ActuatorParams<double>& params,
                                  const UserDiaphragmValues& user_diaphragm) {
  ActuatorParams<double> base = params;
  if (spec.diaphragm) base.diaphragm = NamedDiaphragm<double>(*spec.diaphragm, user_diaphragm);
  return base;
}

std::unique_ptr<QuasiStaticDesignProblem> BuildSizingProblem(const OptimizeSectionSpec& spec, const ActuatorParams<double>& params,
                                                             const std::string& where, const UserDiaphragmValues& user_diaphragm) {
  return BuildSectionProblem<QuasiStaticDesignProblem>(where, SizingBase(spec, params, user_diaphragm), spec.design);
}

OptimizeOutcome RunOptimize(const OptimizeSectionSpec& spec, const ActuatorParams<double>& params,
                            const std::string& where, const UserDiaphragmValues& user_diaphragm) {
  OptimizeOutcome outcome;
  outcome.base = SizingBase(spec, params, user_diaphragm);
  const std::unique_ptr<QuasiStaticDesignProblem> problem = BuildSizingProblem(spec, params, where, user_diaphragm);
  outcome.start.clear();
  for (const auto& v : problem->Variables()) outcome.start.push_back(v.initial);
  problem->CompleteStart(outcome.start);
  outcome.start_assessment = Assess(*problem, outcome.start, spec.options);
  outcome.gradient_check = CheckGradients(*problem, outcome.start);
  outcome.before = problem->Figures(problem->ParamsAt(outcome.start));
  outcome.results = RunSolvers(*problem, spec, outcome.start);
  const auto& first = outcome.results.front();
  outcome.after = problem->Figures(problem->ParamsAt(first.x));
  for (std::size_t s = 1; s < outcome.results.size(); ++s) {
    const auto& other = outcome.results[s];
    for (std::size_t j = 0; j < first.x.size(); ++j) {
      const auto& v = problem->Variables()[j];
      if (v.auxiliary) continue;
      outcome.largest_disagreement = std::max(outcome.largest_disagreement, std::abs(other.x[j] - first.x[j]) / (v.upper - v.lower));
    }
    outcome.objective_disagreement = std::max(
        outcome.objective_disagreement, std::abs(other.objective - first.objective) / std::max(1e-300, std::abs(first.objective)));
    if (other.feasible != first.feasible) outcome.agree = false;
  }
  outcome.agree = outcome.agree && outcome.objective_disagreement <= 1e-4 && outcome.largest_disagreement <= 1e-3;
  return outcome;
}

}  // namespace clutchopt
