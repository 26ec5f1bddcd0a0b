// The lever's physical angle range: where the kinematics (14), (17) of Liu et al. 2017
// (model/lever.hpp) describe the mechanism.
//   (14)  tan θ = k θm / l      (17)  lp = l1 tan θ
// The slider pushes the lever along a line at distance l from the pivot O, so the contact
// lies l / cos θ along the lever and the slider travel l tan θ grows without bound as θ
// nears ±π/2: the geometry holds on the open interval (−π/2, π/2) only, and near its ends
// every conversion between θm, θ and lp loses its digits (at θm = 1e300 rad, t² overflows
// and cos θ rounds to 0, so the aid differed from the one at the equivalent θ = atan t).
// clutchopt takes the closed range
//   |θ| ≤ θmax = kLeverAngleLimit_rad = 1.5 rad    (|t| ≤ tan 1.5 = 14.1, cos θ ≥ 0.0707)
// and, through (14) and (17), the same range in the other coordinates:
//   |θm| ≤ l tan θmax / k,   |lp| ≤ l1 tan θmax.
// A lever angle, motor angle or piston travel outside it is refused as input (exit 2); the
// shipped studies stay within 1 rad (Fig. 13's aid over [0, 1] rad).
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include "model/actuator_params.hpp"
#include "model/ball_screw.hpp"
#include "model/lever.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// θmax [rad]: the largest |θ| clutchopt evaluates (the header comment says why).
inline constexpr double kLeverAngleLimit_rad = 1.5;

/// tan θmax [1], the largest |tan θ| within the range.
inline double LeverTangentLimit() { return std::tan(kLeverAngleLimit_rad); }

/// The largest |θm| [rad] within the range, l tan θmax / k by (14).
template <class T>
double MotorAngleLimit(const ActuatorParams<T>& p) {
  return ValueOf(p.lever.slider_arm) * LeverTangentLimit() / ValueOf(ScrewTravelPerRadian(p.screw));
}

/// The largest |lp| [m] within the range, l1 tan θmax by (17).
template <class T>
double PistonTravelLimit(const ActuatorParams<T>& p) {
  return ValueOf(p.lever.piston_arm) * LeverTangentLimit();
}

/// Which coordinate a lever position is given in.
enum class LeverCoordinate { lever_angle, motor_angle, piston_travel };

/// Why the lever cannot stand at `coordinate` = `value` [rad or m], or "" when it can: a
/// value outside the range, with the range in the coordinate's unit ("allowed [-a, a] rad"); a
/// piston travel's range in `travel_unit` ("m", or "mm" for a travel written in mm).
template <class T>
std::string LeverRangeError(const ActuatorParams<T>& p, LeverCoordinate coordinate, double value, const char* travel_unit = "m") {
  double limit = kLeverAngleLimit_rad;
  if (coordinate == LeverCoordinate::motor_angle) limit = MotorAngleLimit(p);
  if (coordinate == LeverCoordinate::piston_travel) limit = PistonTravelLimit(p);
  if (std::fabs(value) <= limit) return "";
  char text[360];
  if (coordinate == LeverCoordinate::lever_angle)
    std::snprintf(text, sizeof text, "outside the lever's physical range; allowed [%.9g, %.9g] rad (|lever angle| <= %g rad, "
                  "where the kinematics (14), (17) hold)", -limit, limit, kLeverAngleLimit_rad);
  else if (coordinate == LeverCoordinate::motor_angle)
    std::snprintf(text, sizeof text, "outside the lever's physical range; allowed [%.9g, %.9g] rad (|lever angle| <= %g rad "
                  "through (14) with this lever and screw)", -limit, limit, kLeverAngleLimit_rad);
  else if (std::string(travel_unit) == "mm")
    std::snprintf(text, sizeof text, "outside the lever's physical range; allowed [%.9g, %.9g] mm (|lever angle| <= %g rad "
                  "through (17) with lever.piston_arm = %g mm)", -limit * 1e3, limit * 1e3, kLeverAngleLimit_rad,
                  ValueOf(p.lever.piston_arm) * 1e3);
  else
    std::snprintf(text, sizeof text, "outside the lever's physical range; allowed [%.9g, %.9g] m (|lever angle| <= %g rad "
                  "through (17) with lever.piston_arm = %g m)", -limit, limit, kLeverAngleLimit_rad, ValueOf(p.lever.piston_arm));
  return text;
}

}  // namespace clutchopt
