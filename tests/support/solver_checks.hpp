// Checks of a solver's result at an optimum the test derived in closed form (the optimize
// tests' one-variable sizing problems).
#pragma once

#include <catch2/catch.hpp>

#include "optimize/solver.hpp"

namespace clutchopt::testing {

/// `r` is "optimal" with its first variable at `expected_x0` and its objective at
/// `expected_objective` (both to 1e-6 relative), its first constraint active.
inline void CheckOptimumWithFirstConstraintActive(const optimize::OptimizationResult& r, double expected_x0,
                                                  double expected_objective) {
  CHECK(r.status == "optimal");
  CHECK(r.x[0] == Approx(expected_x0).epsilon(1e-6));
  CHECK(r.objective == Approx(expected_objective).epsilon(1e-6));
  CHECK(r.constraints[0].active);
}

}  // namespace clutchopt::testing
