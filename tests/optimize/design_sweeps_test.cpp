// The over-travel sweeps in vector lanes (optimize/design_sweeps.cpp, built for AVX2 and for
// the x86-64 baseline; both builds are run here, whatever the processor) against the one-travel
// forms of model/quasi_static_sweep.hpp, compiled here without vectorization's options: over
// random designs (both piston-arm models, rising and falling diaphragms, slider forces of both
// signs) with travels outside the diaphragm's range, at the open position and not finite, and
// over designs at the edges of (15) (all coefficients zero, a constant, a -0 top coefficient,
// a NaN coefficient; a slider force of exactly 0). Expected: the same doubles, bit for bit
// (the sign of a zero and a NaN's bits included) on x86-64, where neither build contracts
// a*b+c into an FMA; elsewhere within 4 ulp.
#include <catch2/catch.hpp>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include "model/quasi_static_sweep.hpp"
#include "optimize/design_sweeps.hpp"
#include "tests/support/model_test_support.hpp"

namespace optimize_design_sweeps_test {  // each test file in its own namespace (unity batches)

using namespace clutchopt;

// The same double: on x86-64 the same bits; elsewhere the same value (NaN as NaN) or within
// 4 ulp of the larger magnitude.
bool Same(double swept, double alone) {
#if defined(__x86_64__)
  return std::bit_cast<std::uint64_t>(swept) == std::bit_cast<std::uint64_t>(alone);
#else
  if (std::isnan(swept) || std::isnan(alone)) return std::isnan(swept) && std::isnan(alone);
  return swept == alone || std::abs(swept - alone) <= 4.0 * std::numeric_limits<double>::epsilon() *
                                                          std::max(std::abs(swept), std::abs(alone));
#endif
}

constexpr optimize::SweepInstructions kBuilds[] = {optimize::SweepInstructions::best, optimize::SweepInstructions::baseline};

// Both sweeps of both builds at `travel` against the one-travel forms, field by field.
void CheckSweeps(const ActuatorParams<double>& p, const std::vector<double>& travel) {
  const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
  for (const optimize::SweepInstructions build : kBuilds) {
    std::vector<double> margin(travel.size());
    optimize::SweepFailSafeMargins(p, travel, margin, build);
    EngagementSweep sweep;
    optimize::SweepEngagement(p, screw, travel, sweep, build);
    REQUIRE(sweep.motor_current_engaging.size() == travel.size());
    for (std::size_t k = 0; k < travel.size(); ++k) {
      INFO((build == optimize::SweepInstructions::best ? "best" : "baseline") << " build, travel " << travel[k] << " m");
      CHECK(Same(margin[k], FailSafeMarginAtPistonTravel(p, travel[k])));
      const EngagementPoint<double> swept = sweep.At(k), alone = EngagementAtPistonTravel(p, screw, travel[k]);
      testing::CheckEngagementFields(swept, alone, [](const char* field, double a, double b) {
        INFO(field);
        CHECK(Same(a, b));
      });
    }
  }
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
    INFO("design " << design);
    const ActuatorParams<double> p = RandomDesign(rng);
    std::vector<double> travel = Travels(p, rng, design % 2 == 0);
    if (design % 4 == 1) {  // not finite: PistonForce's other path, one travel at a time
      travel[7] = std::numeric_limits<double>::quiet_NaN();
      travel[11] = std::numeric_limits<double>::infinity();
      travel[13] = -std::numeric_limits<double>::infinity();
    }
    CheckSweeps(p, travel);
    const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
    for (const double lp : travel) {
      const double slider_force = EngagementAtPistonTravel(p, screw, lp).slider_force;
      negative_slider_force += slider_force < 0.0;
      positive_slider_force += slider_force > 0.0;
      ++points;
    }
  }
  // Both friction directions of (S1) were met, so both selections of the ratio were compared.
  CHECK(negative_slider_force > 100);
  CHECK(positive_slider_force > 100);
  CHECK(points > 80000);
}

TEST_CASE("the vectorized sweeps give the one-travel forms' doubles at the edges of the piston force law", "[optimize][sweep]") {
  const std::vector<double> travel = {0.0, -0.0, 0.001, 0.004, -0.001, 0.008, 0.0121, 0.02,
                                      std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  ActuatorParams<double> p;
  SECTION("the default design") { CheckSweeps(p, travel); }
  SECTION("every coefficient zero and no spring: Fc = Fseq = 0, a slider force of exactly 0") {
    p.diaphragm.piston_force_coefficients.fill(0.0);
    p.spring.preload = 0.0;
    p.spring.stiffness = 0.0;
    const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
    CHECK(EngagementAtPistonTravel(p, screw, 0.004).slider_force == 0.0);
    CheckSweeps(p, travel);
  }
  SECTION("a constant force") {
    p.diaphragm.piston_force_coefficients.fill(0.0);
    p.diaphragm.piston_force_coefficients[0] = 1500.0;
    CheckSweeps(p, travel);
  }
  SECTION("a -0 top coefficient above the highest nonzero one") {
    p.diaphragm.piston_force_coefficients[kPistonForceMaxDegree] = -0.0;
    CheckSweeps(p, travel);
  }
  SECTION("a NaN coefficient") {
    p.diaphragm.piston_force_coefficients[2] = std::numeric_limits<double>::quiet_NaN();
    CheckSweeps(p, travel);
  }
  SECTION("the virtual-work piston arm") {
    p.piston_arm_model = PistonArmModel::virtual_work;
    CheckSweeps(p, travel);
  }
}

TEST_CASE("a sweep refuses a margin span of another length than its travels", "[optimize][sweep]") {
  const ActuatorParams<double> p;
  const std::vector<double> travel = {0.001, 0.002, 0.003};
  std::vector<double> margin(2);
  CHECK_THROWS_AS(optimize::SweepFailSafeMargins(p, travel, margin), std::invalid_argument);
}

}  // namespace optimize_design_sweeps_test
