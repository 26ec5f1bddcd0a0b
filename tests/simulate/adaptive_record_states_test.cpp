// AdaptiveOptions::record_states = false (what a many-case section's closed-loop scenario
// runs, analysis/case_outputs.cpp): the same times and outputs, bit for bit, as the default
// that keeps the states, for random designs over the sizing space of studies/doe_sizing.toml
// on its 0 -> 3000 N step; only the states are left out.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"

namespace simulate_adaptive_record_states_test {  // each test file in its own namespace (unity batches)

using namespace clutchopt;

// Bit-for-bit equality of two samples' outputs (NaN equal to the same NaN).
bool SameBits(const SampleOutputs<double>& a, const SampleOutputs<double>& b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST_CASE("record_states false gives the trajectory of record_states true without its states, for random designs",
          "[simulate][cvode][closed_loop]") {
  std::mt19937_64 generator(20261224);
  auto uniform = [&](double from, double to) { return std::uniform_real_distribution<double>(from, to)(generator); };
  Scenario step;  // doe_sizing's closed-loop scenario: Fn 0 -> 3000 N at 10 ms, 0.8 s, 1 ms samples
  step.setpoint_kind = SetpointKind::normal_force;
  step.setpoints = {{0.01, 3000.0}};
  step.duration_s = 0.8;
  step.sample_interval_s = 1e-3;
  for (int design = 0; design < 4; ++design) {
    ForceAidedSystem<double> system;
    system.actuator.spring.preload = uniform(2000.0, 5000.0);
    system.actuator.spring.stiffness = uniform(2.0e4, 1.5e5);
    system.actuator.lever.slider_arm = uniform(0.150, 0.210);
    system.actuator.lever.piston_arm = uniform(0.045, 0.075);
    system.actuator.lever.spring_pivot_distance = uniform(0.060, 0.090);
    system.actuator.lever.spring_attachment_arm = uniform(0.020, 0.040);
    for (const bool energies : {true, false}) {
      INFO("design " << design << ", energies " << energies);
      AdaptiveOptions with_states{.relative_tolerance = 1e-6, .absolute_tolerance = 1e-8};
      with_states.energies = energies;
      AdaptiveOptions without_states = with_states;
      without_states.record_states = false;
      const Trajectory<double> a = SimulateAdaptive(system, step, with_states);
      const Trajectory<double> b = SimulateAdaptive(system, step, without_states);
      REQUIRE(a.time.size() == 801);
      REQUIRE(a.states.size() == a.time.size());
      CHECK(b.states.empty());
      REQUIRE(b.time == a.time);
      REQUIRE(b.outputs.size() == a.outputs.size());
      std::size_t differing = 0;
      for (std::size_t k = 0; k < a.outputs.size(); ++k) differing += SameBits(a.outputs[k], b.outputs[k]) ? 0 : 1;
      CHECK(differing == 0);
      CHECK(b.steps == a.steps);
      CHECK(b.rhs_evaluations == a.rhs_evaluations);
      CHECK(a.outputs.back().normal_force > 1000.0);  // the step moved the clutch
    }
  }
}

}  // namespace simulate_adaptive_record_states_test
