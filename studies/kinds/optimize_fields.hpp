// The keys the optimisation sections share, declared once (studies/io/setting_fields.hpp):
// the solver settings, a design variable ([[NAME.variable]]) and a quasi-static constraint
// ([[NAME.constraint]]). Read by studies/kinds/optimize_common.cpp; the [[optimize]] key table
// (studies/kinds/optimize_spec.cpp) and the kinds that embed a problem list them too.
// Included by .cpp files only: it brings toml++ (studies/io/toml_fields.hpp).
#pragma once

#include <limits>
#include <optional>

#include "optimize/problem.hpp"
#include "optimize/quasi_static_design.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/kinds/optimize_spec.hpp"

namespace clutchopt {

/// A number > 0 without an upper bound (`unit` after it), as the sections' old "must be > 0".
constexpr SettingInfo PositiveSetting(const char* key, const char* unit, const char* description) {
  return SettingInfo{.key = key,
                     .unit = unit,
                     .lower = 0.0,
                     .upper = std::numeric_limits<double>::infinity(),
                     .open_lower = true,
                     .description = description};
}

/// A number >= 0 without an upper bound.
constexpr SettingInfo NonNegativeSetting(const char* key, const char* unit, const char* description) {
  return SettingInfo{.key = key, .unit = unit, .lower = 0.0, .upper = std::numeric_limits<double>::infinity(), .description = description};
}

/// `rk4_step_s` of the closed-loop problems: the current loop has time constants below 1 ms.
constexpr SettingInfo kRk4StepSetting{.key = "rk4_step_s",
                                      .unit = "s",
                                      .lower = 0.0,
                                      .upper = 1e-3,
                                      .open_lower = true,
                                      .description = "RK4 step (`integrator = rk4`, the validation path)"};

/// A step scenario's `target_normal_force_N` (required by its kind).
constexpr SettingInfo kScenarioTargetSetting{.key = "target_normal_force_N",
                                             .unit = "N",
                                             .lower = 0.0,
                                             .upper = 5000.0,
                                             .open_lower = true,
                                             .presence = Presence::required,
                                             .description = "the target normal force of the step"};

/// The solver settings of every optimisation section; defaults: the problem's
/// (OptimizeSectionSpec's initialisers, or what its reader sets before reading).
/// `solvers` (names of AlgorithmNames()) is read by ReadSolverOptions.
constexpr auto kSolverFields = [](OptimizeSectionSpec& spec, auto&& visit) {
  ReadBySection by_section;
  visit(by_section, BySectionSetting("solvers", "array of strings",
                                     "solver names, run in order: the first gives the result, the others are compared"));
  optimize::SolverOptions& o = spec.options;
  visit(o.starts, SettingInfo{.key = "starts", .lower = 1, .upper = 1000, .description = "k > 1 adds k - 1 seeded random starts"});
  visit(o.seed, SettingInfo{.key = "seed", .lower = 0, .upper = 4294967295.0, .description = "seeds the random starts"});
  visit(o.relative_tolerance, SettingInfo{.key = "relative_tolerance",
                                          .lower = 0.0,
                                          .upper = 1.0,
                                          .open_lower = true,
                                          .description = "on x and f (NLopt xtol_rel/ftol_rel, Ipopt tol)"});
  visit(o.feasibility_tolerance, SettingInfo{.key = "feasibility_tolerance",
                                             .lower = 0.0,
                                             .upper = 1.0,
                                             .open_lower = true,
                                             .description = "scaled violation that still counts as met"});
  visit(o.max_evaluations, SettingInfo{.key = "max_evaluations", .lower = 10, .upper = 10000000, .description = "per start"});
};

/// A [[NAME.variable]]: its bounds have the parameter's range and unit (checked with
/// CheckParameterValue once the parameter is known), lower < upper, initial inside them.
constexpr auto kDesignVariableFields = [](optimize::DesignVariableSpec& d, auto&& visit) {
  visit(d.parameter, SettingInfo{.key = "parameter",
                                 .presence = Presence::required,
                                 .description = "a model parameter by full name (`clutchopt params`), or a controller gain "
                                                "`controller.NAME` where the problem designs gains"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("lower", "number, the parameter's SI unit",
                                     "lower bound, inside the parameter's range", Presence::required));
  visit(by_section, BySectionSetting("upper", "number, the parameter's SI unit",
                                     "upper bound, inside the parameter's range and > lower", Presence::required));
  visit(d.scale, NonNegativeSetting("scale", "", "0: max(|lower|, |upper|)"));
  visit(by_section, BySectionSetting("initial", "number, the parameter's SI unit",
                                     "the start, in [lower, upper]; default the study's parameter value"));
};

/// A quasi-static [[NAME.constraint]]: exactly one of at_least and at_most; the quantity a
/// quasi-static output (over travel or target) or a design quantity (over design).
constexpr const char* kConstraintLocationNames[] = {"travel", "target", "design"};  // ConstraintLocation's order
constexpr auto kQuasiStaticConstraintFields = [](optimize::QuasiStaticConstraintSpec& s, auto&& visit) {
  visit(s.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "the constraint's name in the results"});
  visit(s.quantity, SettingInfo{.key = "quantity",
                                .presence = Presence::required,
                                .description = "a quasi-static output (`clutchopt quasi-static`); over design: a parameter "
                                               "name or a derived design quantity"});
  visit(s.location, SettingInfo{.key = "over",
                                .values = kConstraintLocationNames,
                                .description = "at every point of the travel grid, at the target force, or of the design"});
  // The bound and its sense: written back into s (the key table shows no default).
  std::optional<double> at_least, at_most;
  visit(at_least, SettingInfo{.key = "at_least", .presence = Presence::by_rule, .description = "quantity >= this; or at_most"});
  visit(at_most, SettingInfo{.key = "at_most", .presence = Presence::by_rule, .description = "quantity <= this; or at_least"});
  if (at_least) s.sense = optimize::ConstraintSense::at_least, s.bound = *at_least;
  else if (at_most) s.sense = optimize::ConstraintSense::at_most, s.bound = *at_most;
  visit(s.scale, NonNegativeSetting("scale", "", "0: max(|bound|, largest |value| at the start), or 1"));
  std::optional<double> travel_from_mm;  // in mm in the file, m in the spec
  visit(travel_from_mm, SettingInfo{.key = "travel_from_mm",
                                    .unit = "mm",
                                    .lower = 0.0,
                                    .upper = std::numeric_limits<double>::infinity(),
                                    .description = "over travel only: the smallest piston travel checked; default 0"});
  if (travel_from_mm) s.travel_from = *travel_from_mm * 1e-3;
};

}  // namespace clutchopt
