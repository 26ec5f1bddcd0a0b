// AdaptiveOptions::energy_as_quadratures: the energy states integrated as CVODES
// quadratures beside the 6 dynamic states give the same trajectory as the energies in the
// ODE (to the tolerance), and the energy balance still closes.
#include <catch2/catch.hpp>

#include <cmath>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "tests/support/closed_loop_test_support.hpp"

namespace simulate_adaptive_quadratures_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("energies as CVODES quadratures match energies in the ODE and close the energy balance",
          "[simulate][cvode][quadrature]") {
  const Scenario s = testing::MotorAngleStep(0.4, 0.01, 36.0);
  AdaptiveOptions in_ode{.relative_tolerance = 1e-9, .absolute_tolerance = 1e-11};
  AdaptiveOptions quadratures = in_ode;
  quadratures.energy_as_quadratures = true;
  const ForceAidedSystem<double> system;
  const Trajectory<double> a = SimulateAdaptive(system, s, in_ode);
  const Trajectory<double> b = SimulateAdaptive(system, s, quadratures);
  REQUIRE(a.time.size() == b.time.size());
  REQUIRE(b.outputs.back().electrical_energy > 1.0);  // a 36 rad step draws joules
  for (std::size_t k = 0; k < a.time.size(); ++k) {
    INFO("t = " << a.time[k]);
    CHECK(std::abs(a.outputs[k].normal_force - b.outputs[k].normal_force) <= 1e-5 * 3000.0);
    CHECK(std::abs(a.outputs[k].electrical_energy - b.outputs[k].electrical_energy) <=
          1e-6 * std::abs(a.outputs[k].electrical_energy) + 1e-9);
  }
  std::array<double, kClosedLoopStateSize> first, last;
  std::copy(b.states.front().begin(), b.states.front().end(), first.begin());
  std::copy(b.states.back().begin(), b.states.back().end(), last.begin());
  // Kb = Km by default: the balance residual is the integration error only.
  CHECK(std::abs(EnergyBalanceResidual(system, first, last)) <= 1e-6 * b.outputs.back().electrical_energy);
}

}  // namespace simulate_adaptive_quadratures_test
