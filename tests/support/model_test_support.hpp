// Shared helpers for the model tests: random parameter sets and derivative checks.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>

#include <ceres/jet.h>

#include "model/actuator_params.hpp"

namespace clutchopt::testing {

using Jet1 = ceres::Jet<double, 1>;

/// A random but physically possible geometry and spring (seeded).
inline ActuatorParams<double> RandomParams(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ActuatorParams<double> p;
  p.lever.spring_pivot_distance = 0.02 + 0.18 * unit(rng);
  p.lever.spring_attachment_arm = (0.05 + 0.9 * unit(rng)) * p.lever.spring_pivot_distance;
  p.lever.piston_arm = 0.02 + 0.18 * unit(rng);
  p.lever.slider_arm = 0.05 + 0.25 * unit(rng);
  p.spring.preload = 1e4 * unit(rng);
  p.spring.stiffness = std::pow(10.0, 2.0 + 6.0 * unit(rng));
  return p;
}

/// Central-difference step for a parameter of value x.
inline double StepFor(double x) { return x != 0.0 ? 1e-6 * std::abs(x) : 1e-8; }

/// Richardson-extrapolated central difference (4 D(h) − D(2h)) / 3 from the two
/// second-order central differences D(h) = (f(x+h) − f(x−h)) / 2 and D(2h).
inline double RichardsonDerivative(double central_h, double central_2h) { return (4.0 * central_h - central_2h) / 3.0; }

/// Whether an analytic derivative agrees with the Richardson estimate built from the central
/// differences D(h) and D(2h) of a function whose value has magnitude value_scale.
/// The tolerance is scaled to the quantity, not to 1 in SI units:
///  - 1e-6 relative to the derivative itself;
///  - the truncation error, estimated from the two step sizes: D(h) − D(2h) ≈ −3 c h²
///    bounds the O(h²) error of D(h) and so, generously, the O(h⁴) error of the estimate;
///  - rounding: f carries a relative error of a few hundred ulp after the model's
///    iterations, and a central difference divides it by h: 1e-13 |f| / h.
/// (The former bound 1e-9 (|f| + 1) / h let a 13 % error pass for small SI outputs: for
/// the piston travel ~7e-3 m and h = 6e-8 m it allowed 0.017 against a derivative of 0.13.)
inline double DerivativeTolerance(double analytic, double central_h, double central_2h, double value_scale, double h) {
  const double numeric = RichardsonDerivative(central_h, central_2h);
  return 1e-6 * std::max(std::abs(analytic), std::abs(numeric)) + std::abs(central_h - central_2h) +
         1e-13 * value_scale / h;
}

inline bool DerivativesAgree(double analytic, double central_h, double central_2h, double value_scale, double h) {
  const double numeric = RichardsonDerivative(central_h, central_2h);
  return std::abs(analytic - numeric) <= DerivativeTolerance(analytic, central_h, central_2h, value_scale, h);
}

/// RandomParams with what a sweep over the travel meets: a rising or a falling diaphragm (its
/// piston-force coefficients scaled), either piston-arm model, and a random screw and motor.
inline ActuatorParams<double> RandomSweepDesign(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ActuatorParams<double> p = RandomParams(rng);
  if (unit(rng) < 0.5) p.diaphragm = DownwardDiaphragm<double>();
  for (std::size_t k = 1; k <= 5; ++k) p.diaphragm.piston_force_coefficients[k] *= 0.5 + unit(rng);
  p.piston_arm_model = unit(rng) < 0.5 ? PistonArmModel::as_printed : PistonArmModel::virtual_work;
  p.screw.lead_angle = 0.05 + 0.3 * unit(rng);
  p.screw.acting_radius = 1e-3 + 9e-3 * unit(rng);
  p.screw.kinetic_friction = 0.2 * unit(rng);
  p.screw.static_friction = p.screw.kinetic_friction * (1.0 + unit(rng));
  p.motor.torque_constant = 0.01 + 0.1 * unit(rng);
  return p;
}

/// `check(name, a.field, b.field)` for each field of an EngagementPoint
/// (model/quasi_static_sweep.hpp) between `a` and `b`, which may be an EngagementPoint or a
/// QuasiStaticPoint (the fields of the same names).
template <class A, class B, class Check>
void CheckEngagementFields(const A& a, const B& b, const Check& check) {
  check("motor_angle", a.motor_angle, b.motor_angle);
  check("spring_force", a.spring_force, b.spring_force);
  check("aiding_force", a.aiding_force, b.aiding_force);
  check("piston_force", a.piston_force, b.piston_force);
  check("slider_force", a.slider_force, b.slider_force);
  check("motor_torque_engaging", a.motor_torque_engaging, b.motor_torque_engaging);
  check("motor_torque_releasing", a.motor_torque_releasing, b.motor_torque_releasing);
  check("motor_current_engaging", a.motor_current_engaging, b.motor_current_engaging);
}

}  // namespace clutchopt::testing
