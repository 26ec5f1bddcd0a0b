// The short co-design problem of the closed-loop Problem tests (Problem 3a and the
// closed-loop multi-objective problem over it): a 1000 N step on the downward diaphragm at
// 10 ms, 0.35 s, spring preload, current limit and position gain as variables, and the
// fail-safe margin of at least 50 N over the travel from 1.6 mm as mechanism constraint.
// t90 is about 0.22 s, inside the 0.26 s deadline.
#pragma once

#include "optimize/co_design.hpp"
#include "optimize/quasi_static_design.hpp"

namespace clutchopt::testing {

/// Fail-safe margin (the least engaged normal-force margin) >= 50 N over the travel from 1.6 mm.
inline optimize::QuasiStaticConstraintSpec FailSafeOverTravel() {
  optimize::QuasiStaticConstraintSpec c;
  c.name = "fail_safe";
  c.quantity = "fail_safe_margin_N";
  c.location = optimize::ConstraintLocation::over_travel;
  c.sense = optimize::ConstraintSense::at_least;
  c.bound = 50.0;
  c.travel_from = 1.6e-3;
  return c;
}

/// The short co-design problem (see the file comment), on the default integrator.
inline optimize::CoDesignSpec ShortCoDesignSpec() {
  optimize::CoDesignSpec spec;
  spec.variables = {{"spring.preload", 500.0, 8000.0},
                    {"limits.current_limit", 1.0, 8.0},
                    {"controller.position_gain", 1.0, 40.0}};
  spec.scenarios = {{"downward", 1000.0}};
  spec.mechanism_constraints = {FailSafeOverTravel()};
  spec.travel_points = 9;
  spec.step_time = 0.01;
  spec.duration = 0.35;
  spec.response_time_max = 0.26;
  spec.settle_by = 0.3;
  spec.sample_interval = 2e-4;
  spec.response_sample_interval = 2e-3;
  return spec;
}

}  // namespace clutchopt::testing
