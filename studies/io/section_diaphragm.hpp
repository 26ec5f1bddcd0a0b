// A named diaphragm chosen below the study: `diaphragm = NAME` of a [[simulation]] variant, an
// [[optimize]] scenario or section, a [[pareto]], [[optimum_surface]], [[quasi_static]] or
// [robust.sizing] table. The one rule (docs/reliability.md, "A named diaphragm keeps the
// values you set"): NAME's laws, then every diaphragm.* value the user set explicitly (in
// [parameters], a parameter file or `--set`) on top, as over the study's own `diaphragm`.
// A study whose diaphragm comes from a `diaphragm_fit` cannot also name one below it: the
// fit and the name are two different laws, so that is refused before any work.
#pragma once

#include <string>

#include "model/diaphragm.hpp"
#include "studies/io/json.hpp"
#include "studies/io/parameter_file.hpp"

namespace clutchopt {

/// The diaphragm values the user set explicitly: each diaphragm.* field of `params.origin`
/// that no diaphragm_fit set, with its value in `params.params`.
UserDiaphragmValues UserDiaphragm(const ResolvedParameters& params);

/// The diaphragm `diaphragm = NAME` selects: NAME's laws with UserDiaphragm(params) on top.
DiaphragmParams<double> SectionDiaphragm(const ResolvedParameters& params, const std::string& name);

/// Refuses, before any work, a named diaphragm the rule cannot give, with InputError
/// "FIELD = "NAME"[ (the default)]: ...": when a diaphragm_fit set the study's diaphragm
/// (naming the fit and where it was set), or when a value the user set does not fit NAME's laws
/// (e.g. diaphragm.valid_travel_max below NAME's kiss point; naming that value and where it was
/// set). `field` is "FILE:LINE: PATH.diaphragm"; `written` false when NAME is the default.
void CheckSectionDiaphragm(const ResolvedParameters& params, const std::string& name, const std::string& field, bool written = true);

/// What a named diaphragm resolved to, for summary.json: {"name": NAME, "fields": {
/// "diaphragm.F": {"value", "unit", "set_by"}}}, set_by the user's origin of a kept value or
/// "diaphragm = \"NAME\"".
Json SectionDiaphragmJson(const ResolvedParameters& params, const std::string& name);

}  // namespace clutchopt
