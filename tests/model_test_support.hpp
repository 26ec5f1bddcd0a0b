// Shared helpers for the model tests: random parameter sets and derivative checks.
#pragma once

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

/// |analytic − numeric| within rounding of a central difference of f with step h.
inline bool DerivativesAgree(double analytic, double numeric, double value_scale, double h) {
  const double tolerance = 1e-5 * std::max(std::abs(analytic), std::abs(numeric)) + 1e-9 * (value_scale + 1.0) / h;
  return std::abs(analytic - numeric) <= tolerance;
}

}  // namespace clutchopt::testing
