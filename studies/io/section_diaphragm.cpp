// A named diaphragm below the study keeps the user's diaphragm values
// (studies/io/section_diaphragm.hpp).
#include "studies/io/section_diaphragm.hpp"

#include "model/actuator_params.hpp"
#include "studies/io/input_error.hpp"

namespace clutchopt {

namespace {

constexpr const char* kDiaphragmPrefix = "diaphragm.";

bool SetByFit(const std::string& origin) { return origin.find("(diaphragm_fit ") != std::string::npos; }

}  // namespace

UserDiaphragmValues UserDiaphragm(const ResolvedParameters& params) {
  UserDiaphragmValues user;
  DiaphragmParams<double> diaphragm = params.params.diaphragm;
  VisitFields(diaphragm, [&](double& value, const FieldInfo& info) {
    const auto origin = params.origin.find(kDiaphragmPrefix + std::string(info.name));
    if (origin != params.origin.end() && !SetByFit(origin->second)) user.fields.emplace_back(info.name, value);
  });
  return user;
}

DiaphragmParams<double> SectionDiaphragm(const ResolvedParameters& params, const std::string& name) {
  return NamedDiaphragm<double>(name, UserDiaphragm(params));
}

void CheckSectionDiaphragm(const ResolvedParameters& params, const std::string& name, const std::string& field, bool written) {
  const std::string head = field + " = \"" + name + "\"" + (written ? "" : " (the default)") + ": ";
  std::string fitted, fit_origin;
  for (const auto& [key, origin] : params.origin) {
    if (key.rfind(kDiaphragmPrefix, 0) != 0 || !SetByFit(origin)) continue;
    fitted += (fitted.empty() ? "" : ", ") + key;
    fit_origin = origin;
  }
  if (!fitted.empty())
    throw InputError(head + "conflicts with the study's diaphragm_fit at " + fit_origin + ", which sets " + fitted +
                     "; a named diaphragm would replace the fitted laws; allowed: a named diaphragm or a diaphragm_fit, "
                     "not both (remove one of the two)");
  ActuatorParams<double> p = params.params;
  try {
    p.diaphragm = SectionDiaphragm(params, name);
  } catch (const std::invalid_argument& error) {
    throw InputError(head + error.what());
  }
  try {
    Validate(p);
  } catch (const ValidationError& error) {
    const auto origin = params.origin.find(error.field());
    const std::string set = origin != params.origin.end() ? " with " + error.field() + " set at " + origin->second : "";
    throw InputError(head + "the " + name + " diaphragm" + set + ": " + error.what());
  }
}

Json SectionDiaphragmJson(const ResolvedParameters& params, const std::string& name) {
  const UserDiaphragmValues user = UserDiaphragm(params);
  DiaphragmParams<double> diaphragm = NamedDiaphragm<double>(name, user);
  Json fields = Json::object();
  VisitFields(diaphragm, [&](double& value, const FieldInfo& info) {
    const std::string key = kDiaphragmPrefix + std::string(info.name);
    bool kept = false;
    for (const auto& [kept_name, kept_value] : user.fields) kept = kept || kept_name == info.name;
    fields[key] = {{"value", value},
                   {"unit", info.unit},
                   {"set_by", kept ? params.origin.at(key) : "diaphragm = \"" + name + "\""}};
  });
  return {{"name", name}, {"fields", fields}};
}

}  // namespace clutchopt
