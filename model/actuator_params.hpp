// All parameters of the force-aided lever actuator, their single field list, the named
// parameter sets and validation. Defaults: Table 3 of Liu et al. 2017 with the docs/model.md
// decisions (Ks = 7e4 N/m, Kb = Km, the "upward" default diaphragm).
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "model/ball_screw.hpp"
#include "model/diaphragm.hpp"
#include "model/electrical_limits.hpp"
#include "model/field_info.hpp"
#include "model/lever.hpp"
#include "model/motor.hpp"
#include "model/scalar.hpp"
#include "model/spring.hpp"

namespace clutchopt {

template <class T>
struct ActuatorParams {
  MotorParams<T> motor;
  BallScrewParams<T> screw;
  LeverParams<T> lever;
  SpringParams<T> spring;
  DiaphragmParams<T> diaphragm;
  ElectricalLimits<T> limits;
  /// Moment arm of the piston force (paper: l1 as printed). Not a scalar: not visited.
  PistonArmModel piston_arm_model{PistonArmModel::as_printed};
};

/// Visits every scalar field as visit(group, value, info); the full name of a field is
/// "group.name", e.g. "spring.stiffness". This is the one list of parameter names.
template <class T, class Visitor>
void VisitFields(ActuatorParams<T>& p, Visitor&& visit) {
  VisitFields(p.motor, [&](T& x, const FieldInfo& i) { visit("motor", x, i); });
  VisitFields(p.screw, [&](T& x, const FieldInfo& i) { visit("screw", x, i); });
  VisitFields(p.lever, [&](T& x, const FieldInfo& i) { visit("lever", x, i); });
  VisitFields(p.spring, [&](T& x, const FieldInfo& i) { visit("spring", x, i); });
  VisitFields(p.diaphragm, [&](T& x, const FieldInfo& i) { visit("diaphragm", x, i); });
  VisitFields(p.limits, [&](T& x, const FieldInfo& i) { visit("limits", x, i); });
}

/// Full names "group.field" of all scalar parameters, in visiting order.
inline std::vector<std::string> ParameterNames() {
  ActuatorParams<double> p;
  std::vector<std::string> names;
  VisitFields(p, [&](const char* group, double&, const FieldInfo& info) {
    names.push_back(std::string(group) + "." + info.name);
  });
  return names;
}

/// All scalar parameters as doubles, in visiting order.
template <class T>
std::vector<double> PackValues(const ActuatorParams<T>& p) {
  auto copy = p;
  std::vector<double> values;
  VisitFields(copy, [&](const char*, T& x, const FieldInfo&) { values.push_back(ValueOf(x)); });
  return values;
}

/// The same parameters with scalar type U (e.g. double → ceres::Jet).
template <class U, class T>
ActuatorParams<U> CastParams(const ActuatorParams<T>& source) {
  const std::vector<double> values = PackValues(source);
  ActuatorParams<U> result;
  std::size_t index = 0;
  VisitFields(result, [&](const char*, U& x, const FieldInfo&) { x = U(values[index++]); });
  result.piston_arm_model = source.piston_arm_model;
  return result;
}

inline const char* PistonArmModelName(PistonArmModel model) {
  return model == PistonArmModel::virtual_work ? "virtual-work" : "as-printed";
}

inline PistonArmModel ParsePistonArmModel(const std::string& name) {
  if (name == "as-printed") return PistonArmModel::as_printed;
  if (name == "virtual-work") return PistonArmModel::virtual_work;
  throw std::invalid_argument("unknown piston arm model '" + name + "'; expected as-printed or virtual-work");
}

/// Names of the parameter sets accepted by NamedParameterSet.
inline std::vector<std::string> ParameterSetNames() { return {"paper", "paper-printed-ks", "no-spring"}; }

/// Named parameter sets:
///  - "paper": Table 3 with Ks = 7e4 N/m (docs/model.md: the printed 7e7 is an exponent misprint);
///  - "paper-printed-ks": Table 3 as printed, Ks = 7e7 N/m (Fs turns negative at θ ≈ 0.044 rad);
///  - "no-spring": the same actuator without the aiding spring (Fp = 0, Ks = 0).
template <class T>
ActuatorParams<T> NamedParameterSet(const std::string& name) {
  ActuatorParams<T> p;
  if (name == "paper") return p;
  if (name == "paper-printed-ks") {
    p.spring.stiffness = T(7e7);
    return p;
  }
  if (name == "no-spring") {
    p.spring.preload = T(0.0);
    p.spring.stiffness = T(0.0);
    return p;
  }
  throw std::invalid_argument("unknown parameter set '" + name + "'; expected one of: paper, paper-printed-ks, no-spring");
}

/// Thrown by Validate: `field` is the full name ("lever.spring_attachment_arm").
class ValidationError : public std::invalid_argument {
 public:
  ValidationError(std::string field, const std::string& message)
      : std::invalid_argument(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// Checks every field is finite and in its range, and that the geometry is possible.
/// Throws ValidationError naming the field, the allowed range and the value.
inline void Validate(const ActuatorParams<double>& params) {
  auto p = params;
  VisitFields(p, [](const char* group, double& x, const FieldInfo& info) {
    if (std::isfinite(x) && x >= info.lower && x <= info.upper) return;  // the name is spelled only for a message
    const std::string name = std::string(group) + "." + info.name;
    if (!std::isfinite(x)) throw ValidationError(name, "value " + std::to_string(x) + " is not finite; allowed " + RangeText(info));
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g", x);
    throw ValidationError(name, std::string("value ") + buffer + " is out of range; allowed " + RangeText(info));
  });
  auto text = [](double v) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%g", v);
    return std::string(buffer);
  };
  if (p.lever.spring_attachment_arm >= p.lever.spring_pivot_distance)
    throw ValidationError("lever.spring_attachment_arm",
                          "impossible geometry: l0 = " + text(p.lever.spring_attachment_arm) +
                              " m must be less than l2 = lever.spring_pivot_distance = " +
                              text(p.lever.spring_pivot_distance) + " m");
  if (p.screw.kinetic_friction > p.screw.static_friction)
    throw ValidationError("screw.kinetic_friction", "mu_Bk = " + text(p.screw.kinetic_friction) +
                                                        " must not exceed mu_sk = screw.static_friction = " +
                                                        text(p.screw.static_friction));
  // (S1) needs αb + atan μ < π/2 for every friction coefficient the laws use (μBk, and μsk
  // at the static bump): at μsk tan αb ≥ 1 the screw locks in the driving direction, no
  // finite motor torque moves the load and tan(αb + atan μ) turns negative.
  if (p.screw.static_friction * std::tan(p.screw.lead_angle) >= 1.0)
    throw ValidationError("screw.lead_angle", "self-locking screw: mu_sk tan(alpha_b) = " +
                                                  text(p.screw.static_friction * std::tan(p.screw.lead_angle)) +
                                                  " must be below 1 (alpha_b = " + text(p.screw.lead_angle) +
                                                  " rad, mu_sk = screw.static_friction = " +
                                                  text(p.screw.static_friction) + ")");
  // (16) before the kiss point behaves like e^((a3 − 2 g)|x|): with a3 ≥ 2 g the clamp force
  // of an open clutch grows without bound (docs/model.md, "Where the laws hold").
  if (p.diaphragm.normal_force_curvature >= 2.0 * p.diaphragm.gate_gain)
    throw ValidationError("diaphragm.normal_force_curvature",
                          "a3 = " + text(p.diaphragm.normal_force_curvature) +
                              " /m must be below 2 g = 2 x diaphragm.gate_gain = " + text(2.0 * p.diaphragm.gate_gain) +
                              " /m: otherwise (16) grows without bound before the kiss point");
  if (p.diaphragm.kiss_point >= p.diaphragm.valid_travel_max)
    throw ValidationError("diaphragm.kiss_point", "kiss point " + text(p.diaphragm.kiss_point) +
                                                      " m must be below diaphragm.valid_travel_max = " +
                                                      text(p.diaphragm.valid_travel_max) + " m");
}

}  // namespace clutchopt
