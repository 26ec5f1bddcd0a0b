#include "studies/kinds/quasi_static_section.hpp"

#include <cstdio>

#include "analysis/case_outputs.hpp"
#include "model/diaphragm.hpp"
#include "model/quasi_static.hpp"
#include "studies/io/parameter_json.hpp"
#include "studies/io/section_diaphragm.hpp"
#include "studies/io/setting_fields.hpp"
#include "studies/io/status_lines.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/version.hpp"

namespace clutchopt {

Json QuasiStaticJson(const ActuatorParams<double>& params, const std::string& variable, double value, const std::string& where) {
  if (value == 0.0) value = 0.0;  // -0 as 0: `--at piston_travel_mm=-0` printed -0.0
  // The key and value as written ("piston_travel_mm = 9"), computed in SI; every message and
  // the output's operating_point name them as written.
  const OperatingKey* key = FindOperatingKey(variable);
  if (!key) throw InputError(where + "unknown operating variable '" + variable + "'; expected " + OperatingKeyList());
  const OperatingVariable kind = key->variable;
  const double si_value = value * key->to_si;
  const std::string written = variable + " = " + FormatNumber(value);
  if (const std::string error = OperatingValueError(kind, si_value); !error.empty()) throw InputError(where + written + ": " + error);
  if (const std::string error = OperatingReachError(params, kind, si_value, key->unit); !error.empty())
    throw InputError(where + written + ": " + error);
  QuasiStaticPoint<double> q;
  try {
    q = EvaluateQuasiStaticAt(params, kind, si_value);
  } catch (const std::exception& error) {
    throw InputError(where + written + ": " + error.what());
  }
  // Outside the diaphragm's valid travel its laws are extrapolations: the outputs that need
  // them are null there (the warning says why), the lever's and the spring's stay.
  const bool within_valid_travel = WithinValidTravel(params.diaphragm, q.piston_travel);
  Json outputs = Json::object();
  VisitOutputs(q, [&](const char* name, double& x) {
    outputs[name] = within_valid_travel || !DependsOnDiaphragmLaws(name) ? Json(x) : Json(nullptr);
  });
  const auto travel = EvaluateOverTravel(params);
  Json over_travel = {{"travel_end_m", params.diaphragm.valid_travel_max},
                      {"minimum_fail_safe_margin_N", travel.minimum_fail_safe_margin},
                      {"motor_angle_at_minimum_margin_rad", travel.motor_angle_at_minimum_margin},
                      {"fail_safe", travel.minimum_fail_safe_margin > 0.0 && IsBackDrivable(params.screw)},
                      {"screw_back_drivable", IsBackDrivable(params.screw)},
                      {"maximum_engaging_current_A", travel.maximum_engaging_current},
                      {"motor_angle_at_maximum_current_rad", travel.motor_angle_at_maximum_current},
                      {"within_current_limit", travel.maximum_engaging_current <= params.limits.current_limit},
                      {"minimum_spring_force_N", travel.minimum_spring_force},
                      {"maximum_engaging_torque_Nm", travel.maximum_engaging_torque}};
  Json result = {{"operating_point", {{variable, value}}}, {"outputs", outputs}, {"over_travel", over_travel}};
  if (!within_valid_travel)
    result["warnings"].push_back(OutsideValidTravelText(params.diaphragm, q.piston_travel) +
                                 ": the outputs that need them are null (the lever's and the spring's are given)");
  return result;
}

namespace {

// The keys of a [[quasi_static]] section (studies/io/setting_fields.hpp); the defaults are
// QuasiStaticSectionSpec's member initialisers.
constexpr const char* kQuasiStaticDiaphragmNames[] = {"upward", "downward"};
constexpr auto kQuasiStaticFields = [](QuasiStaticSectionSpec& spec, auto&& visit) {
  visit(spec.name, SettingInfo{.key = "name", .presence = Presence::required, .description = "output sub-folder, a plain folder name"});
  visit(spec.title, SettingInfo{.key = "title", .description = "title"});
  ReadBySection by_section;
  visit(by_section, BySectionSetting("at", "table with one operating variable",
                                     "the operating point: exactly one of `motor_angle_rad`, `lever_angle_rad`, "
                                     "`piston_travel_m`, `piston_travel_mm`, `normal_force_N`, `piston_force_N`",
                                     Presence::required));
  visit(spec.without_spring, SettingInfo{.key = "without_spring", .description = "Fp = Ks = 0: the same actuator without the aid"});
  visit(spec.diaphragm, SettingInfo{.key = "diaphragm", .values = kQuasiStaticDiaphragmNames, .description = "its laws replace the study's diaphragm's; the diaphragm.* values you set are kept"});
  visit(by_section, BySectionSetting("set", "table `{ \"group.field\" = value }`",
                                     "parameters by full name, SI, each inside its range"));
};

}  // namespace

QuasiStaticSectionSpec ReadQuasiStaticSpec(const TomlContext& c) {
  QuasiStaticSectionSpec spec;
  ReadSettings(c, spec, kQuasiStaticFields);
  const toml::table* at = c.Table("at");
  if (!at || at->size() != 1)
    throw InputError(c.Where(c.table.get("at")) + c.Field("at") +
                     ": expected one operating variable, e.g. at = { normal_force_N = 3000.0 }");
  const TomlContext point{*at, c.file, c.Field("at")};
  spec.variable = std::string(at->begin()->first.str());
  spec.value = point.RequireNumber(spec.variable);
  spec.where = point.Where(&at->begin()->second) + point.path + ": ";
  if (const toml::table* set = c.Table("set")) {
    const TomlContext fields{*set, c.file, c.Field("set")};
    ActuatorParams<double> probe;
    for (const auto& [key, node] : *set) {
      const std::string name(key.str());
      FieldInfo info{};
      if (!FindField(probe, name, &info))
        throw InputError(fields.Where(&node) + fields.Field(name) + ": " + UnknownParameterMessage(name));
      const double value = CheckParameterValue(fields, name, fields.RequireNumber(name), ParameterRange::Of(info));
      spec.set.emplace_back(name, value);
    }
  }
  return spec;
}

namespace {

// What the point is evaluated with: the study's parameters, the section's diaphragm (its laws,
// keeping the user's diaphragm values: studies/io/section_diaphragm.hpp), spring and `set`.
ResolvedParameters EvaluatedParameters(const QuasiStaticSectionSpec& spec, const ResolvedParameters& resolved) {
  ResolvedParameters evaluated = resolved;
  if (!spec.diaphragm.empty()) evaluated.params.diaphragm = SectionDiaphragm(resolved, spec.diaphragm), evaluated.diaphragm = spec.diaphragm;
  if (spec.without_spring) evaluated.params.spring.preload = 0.0, evaluated.params.spring.stiffness = 0.0;
  for (const auto& [name, value] : spec.set) *FindField(evaluated.params, name) = value;
  return evaluated;
}

}  // namespace

Json ComputeQuasiStaticSection(const QuasiStaticSectionSpec& spec, const ResolvedParameters& resolved) {
  return QuasiStaticJson(EvaluatedParameters(spec, resolved).params, spec.variable, spec.value, spec.where);
}

Json RunQuasiStaticSection(const QuasiStaticSectionSpec& spec, const ResolvedParameters& params, const OutputDirectory& out,
                           const std::string& folder) {
  Json summary = {{"kind", "quasi_static"},
                  {"name", spec.name},
                  {"title", spec.title},
                  {"clutchopt_version", kVersion},
                  {"diaphragm", spec.diaphragm.empty() ? params.diaphragm : spec.diaphragm},
                  {"without_spring", spec.without_spring},
                  {"set", Json::object()}};
  for (const auto& [name, value] : spec.set) summary["set"][name] = value;
  summary.update(ComputeQuasiStaticSection(spec, params));
  // As `clutchopt quasi-static --at` does: a null output is explained on stderr too, not only
  // in summary.json (warnings stay with --no-progress).
  // Named by its folder: a report's calibrated column runs the section again, into
  // REPORT/calibrated/NAME, and its warning must not read as a repeat of the first.
  for (const auto& warning : summary.value("warnings", Json::array()))
    Warning("%s: %s", MessageText(folder).c_str(), MessageText(warning.get<std::string>()).c_str());
  summary["parameters"] = ParametersToJson(EvaluatedParameters(spec, params));  // what the point was evaluated with
  summary["files"] = {folder + "/summary.json"};
  out.Write(folder + "/summary.json", summary.dump(2) + "\n");
  return summary;
}

namespace {

// [[quasi_static]]: every quasi-static quantity at one operating point.
// The point is evaluated when checking (cheap), so a point the model refuses stops the study
// before anything runs.
void CheckQuasiStaticSection(const TomlContext& section, const ResolvedParameters& params) {
  const QuasiStaticSectionSpec spec = ReadQuasiStaticSpec(section);
  if (!spec.diaphragm.empty())
    CheckSectionDiaphragm(params, spec.diaphragm, section.Where(section.table.get("diaphragm")) + section.Field("diaphragm"));
  ComputeQuasiStaticSection(spec, params);
}

std::vector<KeyRow> QuasiStaticKeyRows() { return KeyRows<QuasiStaticSectionSpec>(kQuasiStaticFields); }

Json RunQuasiStatic(const TomlContext& section, const ResolvedParameters& params, const OutputDirectory& out,
                    const std::string& folder) {
  return RunQuasiStaticSection(ReadQuasiStaticSpec(section), params, out, folder);
}

}  // namespace

SectionWork EstimateQuasiStaticWork() {
  return {1.0 + kOverTravelFiguresWork, "1 quasi-static point + " + FormatWorkCount(kOverTravelFiguresWork) + " for the over-travel figures"};
}

StudySectionKind QuasiStaticSectionKind() {
  return SingleRunKind{.check = CheckQuasiStaticSection,
                       .run = RunQuasiStatic,
                       .keys = QuasiStaticKeyRows,
                       .estimate = [](const TomlContext&) { return EstimateQuasiStaticWork(); }};
}

}  // namespace clutchopt
