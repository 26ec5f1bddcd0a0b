// Quasi-static equilibrium of the force-aided lever actuator, eqs. (32)-(33) of Liu et
// al. 2017, and every derived quantity at one operating point.
//   (32)  θ' = 0, θ'' = 0
//   (33)  Fc = Fm l / (l1 cos²θ) + Fs (l2 / l1) sin α = Fm l / (l1 cos²θ) + Fseq
// so the slider force that holds a piston force Fc is
//   Fm = (Fc − Fseq) · arm · cos²θ / l,   arm = l1 (printed) or l1 / cos²θ (virtual work),
// the motor torque through the screw (3)-(8) is Tmo = rm Fm tan(αb + atan(σ μ)), σ = ±sign(Fm)
// for engaging / releasing (model/ball_screw.hpp (S1): with an over-aiding spring, Fm < 0,
// the load drives the screw forward and friction's sign turns with Fm), and the
// current i = Tmo / Km from (2) at rest. The no-spring actuator needs Fm0 = Fc · arm ·
// cos²θ / l, so the torque saving at equal Fc is 1 − Tmo/Tmo0 = Fseq / Fc.
// Fail-safe margin: with the motor unpowered the net force Fc − Fseq must push the lever
// open (and the screw must be back-drivable), so Fc − Fseq > 0 over the whole travel.
// Evaluated without θ: every operating variable gives t = tan θ directly (t = k θm / l by
// (14), lp / l1 by (17); tan θ for a given θ), and then, by model/lever.hpp (T1) and
// model/ball_screw.hpp (S2), with tb = tan αb once per point,
//   lp = l1 t,  θm = l t / k,  cos²θ = 1/(1 + t²),  cos θ = 1/√(1 + t²),  sin θ = t cos θ,
//   ls from cos θ (12),  sin α = l0 sin θ / ls (13),  Ms = Fs l2 sin α,  Fseq = Ms / arm,
//   Fm = (Fc arm − Ms) cos²θ / l = (Fc − Fseq) arm cos²θ / l,
//   Tmo = rm Fm (tb ± μ) / (1 ∓ μ tb)   (holding: μsk, the sign the load pushes),
// with arm = l1 (printed) or l1 / cos²θ (virtual work; then arm cos²θ / l = l1 / l). Only
// the outputs θ = atan t and α = asin(sin α) call a trigonometric function. The composed
// θ-form of the same equations (tan, cos, sin of θ, tan(αb ± atan μ)) agrees to rounding
// (tests/model/property_test.cpp checks it over random designs).
// Where the laws hold: (15) and (16) are fitted on lp in [0, valid_travel_max]; the outputs
// that need them (DependsOnDiaphragmLaws) are given only there, the lever's and the spring's
// at any lever angle.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "model/actuator_params.hpp"
#include "model/aiding_force.hpp"
#include "model/ball_screw.hpp"
#include "model/diaphragm.hpp"
#include "model/format_number.hpp"
#include "model/lever.hpp"
#include "model/lever_range.hpp"
#include "model/motor.hpp"
#include "model/spring.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// What fixes the operating point.
enum class OperatingVariable {
  motor_angle,   ///< θm [rad]
  lever_angle,   ///< θ [rad]
  piston_travel, ///< lp [m]
  normal_force,  ///< target Fn [N] (engaged side of the kiss point)
  piston_force,  ///< target Fc [N] (first travel from the open position that reaches it)
};

/// Every quasi-static quantity at one operating point. Units are in the output names.
template <class T>
struct QuasiStaticPoint {
  T motor_angle;                      ///< θm [rad]
  T lever_angle;                      ///< θ [rad]
  T piston_travel;                    ///< lp [m]
  T slider_travel;                    ///< k θm [m]
  T spring_length;                    ///< ls [m]
  T spring_angle;                     ///< α [rad]
  T spring_force;                     ///< Fs [N], compression
  T spring_moment;                    ///< Fs l2 sin α [N·m]
  T spring_energy;                    ///< U relative to θ = 0 [J]
  T aiding_force;                     ///< Fseq [N]
  T piston_force;                     ///< Fc [N]
  T piston_stiffness;                 ///< dFc/dlp [N/m]
  T normal_force;                     ///< Fn [N]
  T slider_force;                     ///< Fm [N] that holds Fc (33)
  T motor_torque_engaging;            ///< Tmo [N·m], moving forward, friction opposing the sliding
  T motor_torque_releasing;           ///< Tmo [N·m], moving back, friction opposing the sliding
  T motor_torque_frictionless;        ///< Tmo [N·m], ideal screw
  T motor_torque_holding;             ///< Tmo [N·m] at the edge of slipping the way the load pushes (μsk)
  T motor_current_engaging;           ///< i [A]
  T motor_current_releasing;          ///< i [A]
  T motor_current_frictionless;       ///< i [A]
  T motor_current_holding;            ///< i [A]
  T motor_torque_engaging_no_spring;  ///< Tmo [N·m] of the same actuator without spring
  T motor_current_engaging_no_spring; ///< i [A] without spring
  T torque_saving;                    ///< 1 − Tmo/Tmo0 = Fseq / Fc [1] (0 where Fc = 0)
  T fail_safe_margin;                 ///< Fc − Fseq [N]; must stay > 0
  T current_margin;                   ///< i_max − i_engaging [A]
};

/// Visits the outputs as visit(name_with_unit, value).
template <class T, class Visitor>
void VisitOutputs(QuasiStaticPoint<T>& q, Visitor&& visit) {
  visit("motor_angle_rad", q.motor_angle);
  visit("lever_angle_rad", q.lever_angle);
  visit("piston_travel_m", q.piston_travel);
  visit("slider_travel_m", q.slider_travel);
  visit("spring_length_m", q.spring_length);
  visit("spring_angle_rad", q.spring_angle);
  visit("spring_force_N", q.spring_force);
  visit("spring_moment_Nm", q.spring_moment);
  visit("spring_energy_J", q.spring_energy);
  visit("aiding_force_N", q.aiding_force);
  visit("piston_force_N", q.piston_force);
  visit("piston_stiffness_N_per_m", q.piston_stiffness);
  visit("normal_force_N", q.normal_force);
  visit("slider_force_N", q.slider_force);
  visit("motor_torque_engaging_Nm", q.motor_torque_engaging);
  visit("motor_torque_releasing_Nm", q.motor_torque_releasing);
  visit("motor_torque_frictionless_Nm", q.motor_torque_frictionless);
  visit("motor_torque_holding_Nm", q.motor_torque_holding);
  visit("motor_current_engaging_A", q.motor_current_engaging);
  visit("motor_current_releasing_A", q.motor_current_releasing);
  visit("motor_current_frictionless_A", q.motor_current_frictionless);
  visit("motor_current_holding_A", q.motor_current_holding);
  visit("motor_torque_engaging_no_spring_Nm", q.motor_torque_engaging_no_spring);
  visit("motor_current_engaging_no_spring_A", q.motor_current_engaging_no_spring);
  visit("torque_saving_1", q.torque_saving);
  visit("fail_safe_margin_N", q.fail_safe_margin);
  visit("current_margin_A", q.current_margin);
}

/// Names of all quasi-static outputs, in visiting order.
inline std::vector<std::string> QuasiStaticOutputNames() {
  QuasiStaticPoint<double> q{};
  std::vector<std::string> names;
  VisitOutputs(q, [&](const char* name, double&) { names.push_back(name); });
  return names;
}

/// True for the outputs that need the diaphragm's laws (15), (16): every output but the
/// lever's position and the spring's geometry, force, moment, energy and aid, which hold at
/// any lever angle. The laws are fitted to data on lp in [0, diaphragm.valid_travel_max];
/// outside it they are extrapolations (a degree-5 polynomial gave Fc = -2e24 N at 1e6 rad of
/// motor angle), so clutchopt reports these outputs only within that travel
/// (WithinValidTravel; docs/model.md, "Where the laws hold").
inline bool DependsOnDiaphragmLaws(std::string_view output_name) {
  constexpr std::string_view kLawFree[] = {"motor_angle_rad",  "lever_angle_rad",  "piston_travel_m", "slider_travel_m",
                                           "spring_length_m",  "spring_angle_rad", "spring_force_N",  "spring_moment_Nm",
                                           "spring_energy_J",  "aiding_force_N"};
  for (std::string_view name : kLawFree)
    if (name == output_name) return false;
  return true;
}

/// Relative slack [1] of WithinValidTravel at valid_travel_max: the inverses of (15), (16)
/// end with a Newton step, so a force reached exactly at the end of the travel comes back a
/// few ulps past it.
inline constexpr double kValidTravelSlack = 1e-9;

/// True when the piston travel lp [m] lies in the diaphragm's valid travel
/// [0, valid_travel_max], where the laws (15), (16) hold (to kValidTravelSlack at the end).
template <class T>
bool WithinValidTravel(const DiaphragmParams<T>& d, double piston_travel) {
  return piston_travel >= 0.0 && piston_travel <= ValueOf(d.valid_travel_max) * (1.0 + kValidTravelSlack);
}

/// "piston travel X mm is outside the diaphragm's valid travel [0, V] mm", the reason a
/// diaphragm output is not given at lp [m] (WithinValidTravel is false there).
template <class T>
std::string OutsideValidTravelText(const DiaphragmParams<T>& d, double piston_travel) {
  char text[200];
  std::snprintf(text, sizeof text, "piston travel %.6g mm is outside the diaphragm's valid travel [0, %.6g] mm, where the laws "
                "(15), (16) hold", piston_travel * 1e3, ValueOf(d.valid_travel_max) * 1e3);
  return text;
}

/// An operating-point key as a user writes it: the one table of the keys `clutchopt
/// quasi-static --at`, a [[quasi_static]], [[doe]] (and every case section's) or [[surface]]
/// `at`, and a surface axis (`--x`, [[surface]] x/y) accept. `si_name` is the variable's
/// name in SI ("piston_travel_m"), under which it is computed; a value written for `name` is
/// in `unit`, `to_si` times it in SI.
struct OperatingKey {
  const char* name;      ///< as written: "piston_travel_mm"
  OperatingVariable variable;
  const char* si_name;   ///< "piston_travel_m"
  const char* unit;      ///< of a value written for `name`: "mm"
  double to_si;          ///< written value × to_si = SI value
};
inline constexpr OperatingKey kOperatingKeys[] = {
    {"motor_angle_rad", OperatingVariable::motor_angle, "motor_angle_rad", "rad", 1.0},
    {"lever_angle_rad", OperatingVariable::lever_angle, "lever_angle_rad", "rad", 1.0},
    {"piston_travel_m", OperatingVariable::piston_travel, "piston_travel_m", "m", 1.0},
    {"piston_travel_mm", OperatingVariable::piston_travel, "piston_travel_m", "mm", 1e-3},
    {"normal_force_N", OperatingVariable::normal_force, "normal_force_N", "N", 1.0},
    {"piston_force_N", OperatingVariable::piston_force, "piston_force_N", "N", 1.0},
};

/// The key of kOperatingKeys named `name`, or nullptr.
inline const OperatingKey* FindOperatingKey(const std::string& name) {
  for (const OperatingKey& key : kOperatingKeys)
    if (name == key.name) return &key;
  return nullptr;
}

/// "motor_angle_rad, lever_angle_rad, piston_travel_m, piston_travel_mm, normal_force_N or
/// piston_force_N": every key of kOperatingKeys, for messages.
inline std::string OperatingKeyList() {
  std::string list;
  constexpr std::size_t count = sizeof kOperatingKeys / sizeof kOperatingKeys[0];
  for (std::size_t k = 0; k < count; ++k) list += (k == 0 ? "" : k + 1 == count ? " or " : ", ") + std::string(kOperatingKeys[k].name);
  return list;
}

/// The variable of an operating key in SI ("motor_angle_rad", "lever_angle_rad",
/// "piston_travel_m", "normal_force_N", "piston_force_N"); a key in another unit
/// ("piston_travel_mm") is converted by its OperatingKey first. Throws std::invalid_argument
/// naming every key of kOperatingKeys otherwise.
inline OperatingVariable ParseOperatingVariable(const std::string& name) {
  const OperatingKey* key = FindOperatingKey(name);
  if (key && key->to_si == 1.0) return key->variable;
  if (key) throw std::invalid_argument("operating variable '" + name + "' is in " + key->unit + "; convert it to " + key->si_name + " first");
  throw std::invalid_argument("unknown operating variable '" + name + "'; expected " + OperatingKeyList());
}

/// Why `value` [SI] cannot be an operating point of `variable`, or "" when it can: a target
/// normal force Fn or piston force Fc is a compressive force, ≥ 0 N (the inverses below
/// would otherwise answer at the kiss point or the open position, as if it were 0 N).
/// Angles and travels are checked against the lever's range by OperatingReachError, which
/// needs the design (outside the diaphragm's valid travel the callers give no output that
/// depends on the diaphragm: DependsOnDiaphragmLaws).
inline std::string OperatingValueError(OperatingVariable variable, double value) {
  if ((variable == OperatingVariable::normal_force || variable == OperatingVariable::piston_force) && !(value >= 0.0)) {
    char text[160];
    std::snprintf(text, sizeof text, "%g N is below 0; allowed [0, inf) N (a compressive force)", value);
    return text;
  }
  return "";
}

/// Why the design `p` cannot stand at `variable` = `value` [SI], or "" when it can (checked
/// after OperatingValueError; the message leaves the value to the caller, "VARIABLE = VALUE: "
/// before it): a lever angle, motor angle or piston travel outside the lever's physical
/// range (LeverRangeError, model/lever_range.hpp), a normal force above
/// MaxReachableNormalForce (16) or a piston force above MaxReachablePistonForce (15). The message gives the value and the allowed
/// range, so that a caller can refuse it as input, naming its option or key, before any work
/// (the inverses threw in the middle of a surface or a study, exit 1, naming no input).
/// `travel_unit` is the unit of the message's travel range ("mm" for a travel written in mm).
inline std::string OperatingReachError(const ActuatorParams<double>& p, OperatingVariable variable, double value,
                                       const char* travel_unit = "m") {
  if (variable == OperatingVariable::lever_angle) return LeverRangeError(p, LeverCoordinate::lever_angle, value);
  if (variable == OperatingVariable::motor_angle) return LeverRangeError(p, LeverCoordinate::motor_angle, value);
  if (variable == OperatingVariable::piston_travel) return LeverRangeError(p, LeverCoordinate::piston_travel, value, travel_unit);
  char text[320];
  if (variable == OperatingVariable::normal_force) {
    const double largest = MaxReachableNormalForce(p.diaphragm);
    if (!(value <= largest)) {
      std::snprintf(text, sizeof text, "beyond what this diaphragm's normal force reaches within its valid travel; allowed "
                    "[0, %s] N (Fn (16) at diaphragm.valid_travel_max = %g mm)", FormatAtMost(largest).c_str(),
                    p.diaphragm.valid_travel_max * 1e3);
      return text;
    }
  } else if (variable == OperatingVariable::piston_force) {
    const double largest = MaxReachablePistonForce(p.diaphragm);
    if (!(value <= largest)) {
      std::snprintf(text, sizeof text, "beyond what this diaphragm's piston force reaches; allowed [0, %s] N "
                    "(the largest Fc (15) within diaphragm.valid_travel_max = %g mm)", FormatAtMost(largest).c_str(),
                    p.diaphragm.valid_travel_max * 1e3);
      return text;
    }
  }
  return "";
}

/// Where the lever stands, in every coordinate the quasi-static evaluation starts from.
template <class T>
struct LeverPosition {
  T tangent;        ///< t = tan θ [1]
  T lever_angle;    ///< θ [rad]
  T motor_angle;    ///< θm [rad]
  T piston_travel;  ///< lp [m]
};

/// The lever position where `variable` = value (SI), from t without a round trip through θ:
/// the given coordinate is kept as given, the others follow from t by (14), (17); θ = atan t
/// (or the given θ, whose tangent is taken once). k = screw travel per radian [m/rad].
template <class T>
LeverPosition<T> LeverPositionAt(const ActuatorParams<T>& p, const T& travel_per_radian, OperatingVariable variable,
                                 const T& value) {
  using std::atan;
  using std::tan;
  LeverPosition<T> at;
  auto from_travel = [&](const T& travel) {
    at.piston_travel = travel;
    at.tangent = LeverTangentFromPistonTravel(p.lever, travel);
    at.lever_angle = atan(at.tangent);
    at.motor_angle = MotorAngleFromLeverTangent(p.lever, travel_per_radian, at.tangent);
  };
  switch (variable) {
    case OperatingVariable::motor_angle:
      at.motor_angle = value;
      at.tangent = LeverTangentFromMotorAngle(p.lever, travel_per_radian, value);
      at.lever_angle = atan(at.tangent);
      at.piston_travel = PistonTravelFromLeverTangent(p.lever, at.tangent);
      return at;
    case OperatingVariable::lever_angle:
      at.lever_angle = value;
      at.tangent = tan(value);
      at.motor_angle = MotorAngleFromLeverTangent(p.lever, travel_per_radian, at.tangent);
      at.piston_travel = PistonTravelFromLeverTangent(p.lever, at.tangent);
      return at;
    case OperatingVariable::piston_travel:
      from_travel(value);
      return at;
    case OperatingVariable::normal_force:
      from_travel(PistonTravelForNormalForce(p.diaphragm, value));
      return at;
    case OperatingVariable::piston_force:
      from_travel(PistonTravelForPistonForce(p.diaphragm, value));
      return at;
  }
  throw std::invalid_argument("LeverPositionAt: bad operating variable");
}

/// θ [rad] at the operating point given by `variable` = value (SI).
template <class T>
T LeverAngleAt(const ActuatorParams<T>& p, OperatingVariable variable, const T& value) {
  if (variable == OperatingVariable::lever_angle) return value;
  return LeverPositionAt(p, ScrewTravelPerRadian(p.screw), variable, value).lever_angle;
}

/// Fm [N] that holds the lever at t = tan θ [1] against Fc, from (33) (see the top).
template <class T>
T SliderForceToHoldAtTangent(const ActuatorParams<T>& p, const T& lever_tangent) {
  const LeverAngleFunctions<T> trig = LeverAngleFunctionsFromTangent(lever_tangent);
  const T piston_force = PistonForce(p.diaphragm, PistonTravelFromLeverTangent(p.lever, lever_tangent));
  const T spring_length = SpringLengthFromCosine(p.lever, trig.cosine);
  const T spring_moment = SpringMomentFromLength(p.spring, p.lever, spring_length, trig.sine);
  const T arm = PistonMomentArmFromCosineSquared(p.lever, p.piston_arm_model, trig.cosine_squared);
  return (piston_force * arm - spring_moment) * trig.cosine_squared / p.lever.slider_arm;
}

/// Fm [N] that holds the lever at θ [rad] against Fc, from (33).
template <class T>
T SliderForceToHold(const ActuatorParams<T>& p, const T& lever_angle) {
  using std::tan;
  return SliderForceToHoldAtTangent(p, T(tan(lever_angle)));
}

/// The spring's side of (33) at t = tan θ, by (T1) and (11)-(13): ls, sin α, Fs, Ms, the
/// piston's moment arm and Fseq = Ms / arm. No trigonometric function; shared by
/// EvaluateQuasiStaticAtPosition and the reduced sweeps below, so that they agree bit for bit.
template <class T>
struct SpringAidAtTangent {
  LeverAngleFunctions<T> trig;  ///< cos θ, sin θ, cos²θ [1]
  T spring_length;              ///< ls [m] (12)
  T spring_angle_sine;          ///< sin α [1] (13)
  T spring_force;               ///< Fs [N] (11)
  T spring_moment;              ///< Ms = Fs l2 sin α [N·m]
  T piston_moment_arm;          ///< arm [m]: l1 (printed) or l1 / cos²θ (virtual work)
  T aiding_force;               ///< Fseq = Ms / arm [N]
};

template <class T>
SpringAidAtTangent<T> SpringAidAt(const ActuatorParams<T>& p, const T& lever_tangent) {
  SpringAidAtTangent<T> a;
  a.trig = LeverAngleFunctionsFromTangent(lever_tangent);
  a.spring_length = SpringLengthFromCosine(p.lever, a.trig.cosine);
  a.spring_angle_sine = SpringAngleSineFromLength(p.lever, a.spring_length, a.trig.sine);
  a.spring_force = SpringForceFromLength(p.spring, p.lever, a.spring_length);
  a.spring_moment = a.spring_force * p.lever.spring_pivot_distance * a.spring_angle_sine;
  a.piston_moment_arm = PistonMomentArmFromCosineSquared(p.lever, p.piston_arm_model, a.trig.cosine_squared);
  a.aiding_force = a.spring_moment / a.piston_moment_arm;
  return a;
}

/// arm cos²θ / l [1], the slider force per unit of Fc − Fseq in (33): l1 cos²θ / l as
/// printed, l1 / l by virtual work (cos²θ cancels).
template <class T>
T SliderForcePerNetPistonForce(const ActuatorParams<T>& p, const T& lever_cosine_squared) {
  return p.piston_arm_model == PistonArmModel::virtual_work ? T(p.lever.piston_arm / p.lever.slider_arm)
                                                            : T(p.lever.piston_arm * lever_cosine_squared / p.lever.slider_arm);
}

/// The motor currents (S3) of q's five torques, the torque saving and the fail-safe and
/// current margins: what follows from q's torques and forces, however they were found.
template <class T>
void CompleteFromMotorTorques(const ActuatorParams<T>& p, QuasiStaticPoint<T>& q) {
  q.motor_current_engaging = MotorCurrentForTorque(p.motor, q.motor_torque_engaging);
  q.motor_current_releasing = MotorCurrentForTorque(p.motor, q.motor_torque_releasing);
  q.motor_current_frictionless = MotorCurrentForTorque(p.motor, q.motor_torque_frictionless);
  q.motor_current_holding = MotorCurrentForTorque(p.motor, q.motor_torque_holding);
  q.motor_current_engaging_no_spring = MotorCurrentForTorque(p.motor, q.motor_torque_engaging_no_spring);
  q.torque_saving = ValueOf(q.piston_force) != 0.0 ? q.aiding_force / q.piston_force : T(0.0);
  q.fail_safe_margin = q.piston_force - q.aiding_force;
  q.current_margin = p.limits.current_limit - q.motor_current_engaging;
}

/// Every quasi-static quantity at the lever position `at` (LeverPositionAt), with the
/// screw's derived parameters (DeriveScrewParams(p.screw)) given: the equations at the top.
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStaticAtPosition(const ActuatorParams<T>& p, const DerivedScrewParams<T>& screw,
                                                  const LeverPosition<T>& at) {
  using std::asin;
  QuasiStaticPoint<T> q;
  const SpringAidAtTangent<T> aid = SpringAidAt(p, at.tangent);
  q.lever_angle = at.lever_angle;
  q.motor_angle = at.motor_angle;
  q.piston_travel = at.piston_travel;
  q.slider_travel = p.lever.slider_arm * at.tangent;  // k θm = l tan θ (14)
  q.spring_length = aid.spring_length;
  q.spring_angle = asin(aid.spring_angle_sine);
  q.spring_force = aid.spring_force;
  q.spring_moment = aid.spring_moment;
  q.spring_energy = SpringEnergyFromLength(p.spring, p.lever, q.spring_length);
  q.aiding_force = aid.aiding_force;
  q.piston_force = PistonForce(p.diaphragm, q.piston_travel);
  q.piston_stiffness = PistonForceSlope(p.diaphragm, q.piston_travel);
  q.normal_force = NormalForce(p.diaphragm, q.piston_travel);

  const T lever_ratio = SliderForcePerNetPistonForce(p, aid.trig.cosine_squared);
  q.slider_force = (q.piston_force - q.aiding_force) * lever_ratio;
  const T& tb = screw.lead_tangent;
  q.motor_torque_engaging = MotorTorqueForSliderForceFromLeadTangent(p.screw, tb, q.slider_force, ScrewMotion::engaging);
  q.motor_torque_releasing = MotorTorqueForSliderForceFromLeadTangent(p.screw, tb, q.slider_force, ScrewMotion::releasing);
  q.motor_torque_frictionless = p.screw.acting_radius * q.slider_force * tb;
  q.motor_torque_holding = p.screw.acting_radius * q.slider_force *
                           ScrewTorqueRatioFromLeadTangent(tb, T(-p.screw.static_friction));  // tan(αb − atan μsk)
  const T slider_force_no_spring = q.piston_force * lever_ratio;
  q.motor_torque_engaging_no_spring =
      MotorTorqueForSliderForceFromLeadTangent(p.screw, tb, slider_force_no_spring, ScrewMotion::engaging);
  CompleteFromMotorTorques(p, q);
  return q;
}

/// Every quasi-static quantity at lever angle θ [rad].
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStatic(const ActuatorParams<T>& p, const T& lever_angle) {
  const DerivedScrewParams<T> screw = DeriveScrewParams(p.screw);
  return EvaluateQuasiStaticAtPosition(
      p, screw, LeverPositionAt(p, screw.travel_per_radian, OperatingVariable::lever_angle, lever_angle));
}

/// Extremes of the quasi-static quantities over the travel, for fail-safe and
/// current-limit checks: the motor angle is swept uniformly from 0 to the angle where the
/// piston reaches `travel_end` [m] (default: the diaphragm's valid_travel_max).
template <class T>
struct TravelExtremes {
  T minimum_fail_safe_margin;           ///< min over the travel of Fc − Fseq [N]
  T motor_angle_at_minimum_margin;      ///< where it occurs [rad]
  T maximum_engaging_current;           ///< max of i_engaging [A]
  T motor_angle_at_maximum_current;     ///< where it occurs [rad]
  T minimum_spring_force;               ///< min of Fs [N] (the spring must stay in compression)
  T maximum_engaging_torque;            ///< max of Tmo_engaging [N·m]
};

/// Takes point k of the sweep (k = 0 the open position), at `motor_angle` [rad], into `e`.
template <class T>
void IncludeInTravelExtremes(TravelExtremes<T>& e, int k, const T& motor_angle, const QuasiStaticPoint<T>& q) {
  // The open position (k = 0) has Fc = Fseq = 0: the margin there is 0 by definition, so
  // the minimum is taken over the points that press the diaphragm.
  if (k == 1 || (k > 1 && ValueOf(q.fail_safe_margin) < ValueOf(e.minimum_fail_safe_margin))) {
    e.minimum_fail_safe_margin = q.fail_safe_margin;
    e.motor_angle_at_minimum_margin = motor_angle;
  }
  if (k == 0 || ValueOf(q.motor_current_engaging) > ValueOf(e.maximum_engaging_current)) {
    e.maximum_engaging_current = q.motor_current_engaging;
    e.motor_angle_at_maximum_current = motor_angle;
  }
  if (k == 0 || ValueOf(q.spring_force) < ValueOf(e.minimum_spring_force)) e.minimum_spring_force = q.spring_force;
  if (k == 0 || ValueOf(q.motor_torque_engaging) > ValueOf(e.maximum_engaging_torque))
    e.maximum_engaging_torque = q.motor_torque_engaging;
}

template <class T>
TravelExtremes<T> EvaluateOverTravel(const ActuatorParams<T>& p, int points = 201, const T* travel_end = nullptr) {
  const T end = travel_end ? *travel_end : p.diaphragm.valid_travel_max;
  const DerivedScrewParams<T> screw = DeriveScrewParams(p.screw);
  const T end_angle =
      MotorAngleFromLeverTangent(p.lever, screw.travel_per_radian, LeverTangentFromPistonTravel(p.lever, end));
  TravelExtremes<T> e;
  for (int k = 0; k < points; ++k) {
    const T motor_angle = end_angle * T(double(k) / double(points - 1));
    const auto q = EvaluateQuasiStaticAtPosition(
        p, screw, LeverPositionAt(p, screw.travel_per_radian, OperatingVariable::motor_angle, motor_angle));
    IncludeInTravelExtremes(e, k, motor_angle, q);
  }
  return e;
}

/// Every quasi-static quantity where `variable` = value [SI unit of the variable].
template <class T>
QuasiStaticPoint<T> EvaluateQuasiStaticAt(const ActuatorParams<T>& p, OperatingVariable variable, const T& value) {
  const DerivedScrewParams<T> screw = DeriveScrewParams(p.screw);
  return EvaluateQuasiStaticAtPosition(p, screw, LeverPositionAt(p, screw.travel_per_radian, variable, value));
}

}  // namespace clutchopt
