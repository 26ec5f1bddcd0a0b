// A scalar input of a robustness or sensitivity study: a model parameter by its full name
// ("spring.preload"; a length also as "NAME_mm", given in mm), a controller setting of the
// closed-loop scenarios ("controller.position_gain", model/controller.hpp), or the derived input
// "diaphragm.piston_force_scale" [1], a factor on every piston-force coefficient c_k of
// eq. (15) (nominal 1: Fc(lp) scaled as a whole, the part-to-part scatter of a diaphragm's
// force level). Values are SI inside; `shown_scale` converts a value given in the study file
// to SI (1e-3 for a "_mm" name). Resolved from the field lists of model/actuator_params.hpp
// and model/controller.hpp; no files.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/controller.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// Name of the derived input that scales the piston-force law (15) as a whole.
inline constexpr const char* kPistonForceScaleName = "diaphragm.piston_force_scale";

struct ParameterTarget {
  std::string parameter;     ///< full SI name, "lever.piston_arm" or kPistonForceScaleName
  std::string column;        ///< CSV column with unit, "lever.piston_arm_m"
  std::string unit;          ///< SI unit ("1" for the scale)
  std::string shown_unit;    ///< unit in the study file ("mm" for a _mm name)
  double shown_scale = 1.0;  ///< study-file value × shown_scale = SI value
  double lower = 0.0;        ///< valid range [SI unit], from the parameter's metadata
  double upper = 0.0;
  int field_index = -1;      ///< index in VisitFields order of ActuatorParams; −1 otherwise
  int controller_index = -1; ///< index in VisitFields order of ControllerParams; −1 otherwise

  bool IsController() const { return controller_index >= 0; }
  bool IsPistonForceScale() const { return field_index < 0 && controller_index < 0; }
};

/// Resolves a study-file name; false when it is neither a parameter nor the scale (or a
/// "_mm" name of a field whose unit is not m, or a controller setting when
/// `allow_controller` is false; `why` then says so).
bool ResolveParameterTarget(const std::string& name, ParameterTarget& target, std::string* why = nullptr,
                            bool allow_controller = false);

/// A controller target's value [SI].
double ControllerTargetValue(const ParameterTarget& target, const ControllerParams<double>& controller);
/// Sets a controller target [SI].
void SetControllerTarget(const ParameterTarget& target, double value, ControllerParams<double>& controller);

/// The target's value in `params` [SI]; the piston-force scale is 1 (it is not stored); a
/// controller target is not in `params` (0).
template <class T>
T TargetValue(const ParameterTarget& target, const ActuatorParams<T>& params) {
  if (target.IsController()) return T(0.0);
  if (target.IsPistonForceScale()) return T(1.0);
  auto copy = params;
  T value(0.0);
  int index = 0;
  VisitFields(copy, [&](const char*, T& x, const FieldInfo&) {
    if (index++ == target.field_index) value = x;
  });
  return value;
}

/// Sets the target in `params` [SI]; the piston-force scale multiplies every c_k by `value`;
/// a controller target leaves `params` as it is.
template <class T>
void SetTarget(const ParameterTarget& target, const T& value, ActuatorParams<T>& params) {
  if (target.IsController()) return;
  if (target.IsPistonForceScale()) {
    for (auto& c : params.diaphragm.piston_force_coefficients) c = c * value;
    return;
  }
  int index = 0;
  VisitFields(params, [&](const char*, T& x, const FieldInfo&) {
    if (index++ == target.field_index) x = value;
  });
}

}  // namespace clutchopt
