// A scalar input of a robustness or sensitivity study: a model parameter by its full name
// ("spring.preload"; a length also as "NAME_mm", given in mm), or the one derived input
// "diaphragm.piston_force_scale" [1], a factor on every piston-force coefficient c_k of
// eq. (15) (nominal 1: Fc(lp) scaled as a whole, the part-to-part scatter of a diaphragm's
// force level). Values are SI inside; `shown_scale` converts a value given in the study file
// to SI (1e-3 for a "_mm" name).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "model/actuator_params.hpp"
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
  int field_index = -1;      ///< index in VisitFields order; −1 for the piston-force scale

  bool IsPistonForceScale() const { return field_index < 0; }
};

/// Resolves a study-file name; false when it is neither a parameter nor the scale (or a
/// "_mm" name of a field whose unit is not m; `why` then says so).
bool ResolveParameterTarget(const std::string& name, ParameterTarget& target, std::string* why = nullptr);

/// The target's value in `params` [SI]; the piston-force scale is 1 (it is not stored).
template <class T>
T TargetValue(const ParameterTarget& target, const ActuatorParams<T>& params) {
  if (target.IsPistonForceScale()) return T(1.0);
  auto copy = params;
  T value(0.0);
  int index = 0;
  VisitFields(copy, [&](const char*, T& x, const FieldInfo&) {
    if (index++ == target.field_index) value = x;
  });
  return value;
}

/// Sets the target in `params` [SI]; the piston-force scale multiplies every c_k by `value`.
template <class T>
void SetTarget(const ParameterTarget& target, const T& value, ActuatorParams<T>& params) {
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
