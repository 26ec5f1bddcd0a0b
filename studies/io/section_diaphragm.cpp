// A named diaphragm below the study keeps the user's diaphragm values
// (studies/io/section_diaphragm.hpp).
#include "studies/io/section_diaphragm.hpp"

#include "model/actuator_params.hpp"
#include "studies/io/diaphragm_fit.hpp"
#include "studies/io/input_error.hpp"

namespace clutchopt {

namespace {

constexpr const char* kDiaphragmPrefix = "diaphragm.";

}  // namespace

UserDiaphragmValues UserDiaphragm(const ResolvedParameters& params) {
  UserDiaphragmValues user;
  DiaphragmParams<double> diaphragm = params.params.diaphragm;
  VisitFields(diaphragm, [&](double& value, const FieldInfo& info) {
    const auto origin = params.origin.find(kDiaphragmPrefix + std::string(info.name));
    if (origin != params.origin.end() && !SetByDiaphragmFit(origin->second)) user.fields.emplace_back(info.name, value);
  });
  return user;
}

DiaphragmParams<double> SectionDiaphragm(const ResolvedParameters& params, const std::string& name) {
  return NamedDiaphragm<double>(name, UserDiaphragm(params));
}

void CheckSectionDiaphragm(const ResolvedParameters& params, const std::string& name, const std::string& field, bool written) {
  const std::string head = field + " = \"" + name + "\"" + (written ? "" : " (the default)") + ": ";
  if (const FittedDiaphragmFields fitted = FittedDiaphragm(params.origin); !fitted.fields.empty())
    throw InputError(head + "conflicts with the study's diaphragm_fit at " + fitted.origin + ", which sets " + fitted.fields +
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
