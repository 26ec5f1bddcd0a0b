// Loading a fit's summary.json into the model's diaphragm (studies/io/diaphragm_fit.hpp).
#include "studies/io/diaphragm_fit.hpp"

#include <algorithm>
#include <cmath>

#include "fit/force_travel_data.hpp"
#include "model/actuator_params.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/summary_file.hpp"
#include "studies/io/text.hpp"

namespace clutchopt {

void CheckFitSummaryStatus(const Json& summary, const std::string& prefix, const std::string& use) {
  const std::string status = JsonString(summary, "status");
  const auto found = summary.find("r_squared");
  const bool has_number = found != summary.end() && found->is_number();
  const std::string r_squared = has_number ? FormatNumber(found->get<double>()) : found == summary.end() ? "missing" : found->dump();
  if (status == "worse than the mean")
    throw InputError(prefix + "the fit is worse than the mean (status \"worse than the mean\": R² = " + r_squared +
                     " < 0, its curve predicts the forces worse than their mean does); refit (another form or degree) before " + use);
  if (status != "converged") {
    const auto shown = summary.find("status");
    throw InputError(prefix + "the fit did not converge (status " + (shown == summary.end() ? std::string("missing") : shown->dump()) +
                     "); allowed: status \"converged\"; refit before " + use);
  }
  if (!has_number || !(found->get<double>() >= 0.0 && found->get<double>() <= 1.0))
    throw InputError(prefix + "r_squared: " + r_squared + "; allowed a number in [0, 1] for status \"converged\" (a fit "
                     "below 0 has status \"worse than the mean\"); refit, or restore the file the fit wrote");
}

bool SetByDiaphragmFit(const std::string& origin) { return origin.find("(diaphragm_fit ") != std::string::npos; }

FittedDiaphragmFields FittedDiaphragm(const std::map<std::string, std::string>& origin) {
  FittedDiaphragmFields fitted;
  for (const auto& [field, where] : origin) {
    if (!field.starts_with("diaphragm.") || !SetByDiaphragmFit(where)) continue;
    fitted.fields += (fitted.fields.empty() ? "" : ", ") + field;
    fitted.origin = where;
  }
  return fitted;
}

void ApplyDiaphragmFit(const std::string& summary_path, const std::string& where, DiaphragmParams<double>& diaphragm,
                       std::map<std::string, std::string>& origin) {
  const std::string prefix = where + ": diaphragm_fit: " + PathInMessage(summary_path) + ": ";
  const Json summary = ReadSummaryFile(summary_path, prefix, "the summary.json of `clutchopt fit`");
  if (JsonString(summary, "kind") != "fit" || !summary.contains("model_diaphragm") || !summary["model_diaphragm"].is_object())
    throw InputError(prefix + "not a fit summary (expected \"kind\": \"fit\" and a \"model_diaphragm\" object)");
  CheckFitSummaryStatus(summary, prefix, "using it in the model");
  ActuatorParams<double> params;
  params.diaphragm = diaphragm;
  for (const auto& [key, value] : summary["model_diaphragm"].items()) {
    FieldInfo info{};
    double* field = FindField(params, "diaphragm." + key, &info);
    if (!field) throw InputError(prefix + "model_diaphragm." + key + ": not a diaphragm parameter");
    if (!value.is_number() || !std::isfinite(value.get<double>()))
      throw InputError(prefix + "model_diaphragm." + key + ": " + value.dump() + " is not a finite number; expected the finite value a fit writes");
    if (key == "valid_travel_max" && !(value.get<double>() > 0.0 && value.get<double>() <= fit::kMaximumTravel_m))
      throw InputError(prefix + "model_diaphragm.valid_travel_max: " + value.dump() + " m is outside the allowed range (0, " +
                       FormatNumber(fit::kMaximumTravel_m) + "] m");
    // With several fits the laws hold only where all their data reach.
    const auto previous = origin.find("diaphragm." + key);
    const bool from_earlier_fit = previous != origin.end() && SetByDiaphragmFit(previous->second);
    *field = key == "valid_travel_max" && from_earlier_fit ? std::min(*field, value.get<double>()) : value.get<double>();
    origin["diaphragm." + key] = where + " (diaphragm_fit " + summary_path + ")";
  }
  diaphragm = params.diaphragm;
}

}  // namespace clutchopt
