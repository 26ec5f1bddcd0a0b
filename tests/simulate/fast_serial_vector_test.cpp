// Tests of simulate/fast_serial_vector.hpp: CVODE and CVODES with the compiled vector
// kernels give bit for bit the trajectories (states, sensitivities, step counts) of
// SUNDIALS' own serial kernels.
#include <catch2/catch.hpp>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/sensitivity.hpp"
#include "tests/support/closed_loop_test_support.hpp"

namespace simulate_fast_serial_vector_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("compiled vector kernels give bit for bit the trajectories of SUNDIALS' own", "[simulate][cvode]") {
  using Jet = ceres::Jet<double, 3>;
  const Scenario scenario = testing::MotorAngleStep(0.3, 0.01, 36.0);
  AdaptiveOptions compiled{.relative_tolerance = 1e-6, .absolute_tolerance = 1e-9};
  AdaptiveOptions library = compiled;
  library.compiled_vector_operations = false;
  const ForceAidedSystem<double> plain;
  const Trajectory<double> a = SimulateAdaptive(plain, scenario, compiled);
  const Trajectory<double> b = SimulateAdaptive(plain, scenario, library);
  REQUIRE(a.steps == b.steps);
  REQUIRE(a.states.size() == b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) REQUIRE(a.states[k] == b.states[k]);

  ForceAidedSystem<Jet> system = CastSystem<Jet>(plain);
  system.controller.position_gain.v[0] = 1.0;
  system.controller.current_gain.v[1] = 1.0;
  system.actuator.motor.back_emf_constant.v[2] = 1.0;
  SensitivityOptions options;
  options.adaptive = compiled;
  const Trajectory<Jet> c = SimulateSensitivities(system, scenario, 3, options);
  options.adaptive = library;
  const Trajectory<Jet> d = SimulateSensitivities(system, scenario, 3, options);
  REQUIRE(c.steps == d.steps);
  for (std::size_t k = 0; k < c.states.size(); ++k)
    for (std::size_t i = 0; i < c.states[k].size(); ++i) {
      REQUIRE(c.states[k][i].a == d.states[k][i].a);
      for (int j = 0; j < Jet::DIMENSION; ++j) REQUIRE(c.states[k][i].v[j] == d.states[k][i].v[j]);
    }
}

}  // namespace simulate_fast_serial_vector_test
