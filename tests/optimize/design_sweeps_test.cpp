// The over-travel sweeps in vector lanes (optimize/design_sweeps.cpp, compiled for AVX2 and
// the x86-64 baseline) against the one-travel forms of model/quasi_static_sweep.hpp, compiled
// here without vectorization's options: over random designs (both piston-arm models, rising
// and falling diaphragms, slider forces of both signs) and sweeps with travels outside the
// diaphragm's range, at the open position and not finite. Expected: the same doubles (on
// x86-64, where neither build contracts a*b+c into an FMA; elsewhere within 4 ulp).
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "model/quasi_static_sweep.hpp"
#include "optimize/design_sweeps.hpp"
#include "tests/support/model_test_support.hpp"

namespace optimize_design_sweeps_test {  // each test file in its own namespace (unity batches)

using namespace clutchopt;

// The same double (NaN as NaN); off x86-64 within 4 ulp of the larger magnitude.
bool Same(double swept, double alone) {
  if (std::isnan(swept) || std::isnan(alone)) return std::isnan(swept) && std::isnan(alone);
#if defined(__x86_64__)
  return std::bit_cast<std::uint64_t>(swept) == std::bit_cast<std::uint64_t>(alone) || (swept == 0.0 && alone == 0.0);
#else
  return swept == alone || std::abs(swept - alone) <= 4.0 * std::numeric_limits<double>::epsilon() *
                                                          std::max(std::abs(swept), std::abs(alone));
#endif
}

ActuatorParams<double> RandomDesign(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  ActuatorParams<double> p = testing::RandomSweepDesign(rng);
  p.spring.preload *= 0.2 + 3.0 * unit(rng);  // some designs over-aid: slider forces below 0
  return p;
}

// A sweep's travels: an even grid over [0, valid_travel_max] (401 points, as
// EvaluateDesignFigures) or an odd count with random travels, some past either end.
std::vector<double> Travels(const ActuatorParams<double>& p, std::mt19937_64& rng, bool grid) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double end = p.diaphragm.valid_travel_max;
  std::vector<double> travel(grid ? 401 : 37);
  for (std::size_t k = 0; k < travel.size(); ++k)
    travel[k] = grid ? end * double(k) / double(travel.size() - 1) : end * (1.4 * unit(rng) - 0.2);
  if (!grid) travel[3] = 0.0, travel[5] = p.diaphragm.kiss_point;
  return travel;
}

TEST_CASE("the vectorized over-travel sweeps give the one-travel forms' doubles over random designs", "[optimize][sweep]") {
  std::mt19937_64 rng(2712);
  int points = 0, negative_slider_force = 0, positive_slider_force = 0;
  for (int design = 0; design < 400; ++design) {
    const ActuatorParams<double> p = RandomDesign(rng);
    const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
    const std::vector<double> travel = Travels(p, rng, design % 2 == 0);
    std::vector<double> margin(travel.size());
    optimize::SweepFailSafeMargins(p, travel, margin);
    EngagementSweep sweep;
    optimize::SweepEngagement(p, screw, travel, sweep);
    REQUIRE(sweep.motor_current_engaging.size() == travel.size());
    for (std::size_t k = 0; k < travel.size(); ++k) {
      INFO("design " << design << ", travel " << travel[k] << " m");
      CHECK(Same(margin[k], FailSafeMarginAtPistonTravel(p, travel[k])));
      const EngagementPoint<double> swept = sweep.At(k), alone = EngagementAtPistonTravel(p, screw, travel[k]);
      CHECK(Same(swept.motor_angle, alone.motor_angle));
      CHECK(Same(swept.spring_force, alone.spring_force));
      CHECK(Same(swept.aiding_force, alone.aiding_force));
      CHECK(Same(swept.piston_force, alone.piston_force));
      CHECK(Same(swept.slider_force, alone.slider_force));
      CHECK(Same(swept.motor_torque_engaging, alone.motor_torque_engaging));
      CHECK(Same(swept.motor_torque_releasing, alone.motor_torque_releasing));
      CHECK(Same(swept.motor_current_engaging, alone.motor_current_engaging));
      ++points;
      negative_slider_force += alone.slider_force < 0.0;
      positive_slider_force += alone.slider_force > 0.0;
    }
  }
  // Both friction directions of (S1) were met, so both selections of the ratio were compared.
  CHECK(negative_slider_force > 100);
  CHECK(positive_slider_force > 100);
  CHECK(points > 80000);
}

TEST_CASE("a travel that is not finite is swept as PistonForce evaluates it alone", "[optimize][sweep]") {
  const ActuatorParams<double> p;
  const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
  const std::vector<double> travel = {0.0, 0.004, std::numeric_limits<double>::quiet_NaN(),
                                      std::numeric_limits<double>::infinity(), 0.008, -0.001};
  std::vector<double> force(travel.size()), margin(travel.size());
  PistonForcesAt(p.diaphragm, travel, force);
  optimize::SweepFailSafeMargins(p, travel, margin);
  EngagementSweep sweep;
  optimize::SweepEngagement(p, screw, travel, sweep);
  for (std::size_t k = 0; k < travel.size(); ++k) {
    INFO("travel " << travel[k] << " m");
    CHECK(Same(force[k], PistonForce(p.diaphragm, travel[k])));
    CHECK(Same(margin[k], FailSafeMarginAtPistonTravel(p, travel[k])));
    CHECK(Same(sweep.At(k).piston_force, PistonForce(p.diaphragm, travel[k])));
  }
  CHECK(std::isfinite(force[1]));
  CHECK(std::isnan(force[2]));  // NaN travel: NaN force, as alone
}

}  // namespace optimize_design_sweeps_test
