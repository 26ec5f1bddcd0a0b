// The reduced sweep quantities (model/quasi_static_sweep.hpp) against the whole quasi-static
// point (model/quasi_static.hpp, EvaluateQuasiStaticAt) over random designs and travels,
// both piston-arm models, diaphragms rising and falling: the same doubles, since both are
// formed by the same expressions (a few ulp allowed, should a compiler contract one of them
// differently). The whole point itself is checked against the equations elsewhere
// (tests/model/quasi_static_test.cpp, property_test.cpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <ceres/jet.h>

#include "model/quasi_static.hpp"
#include "model/quasi_static_sweep.hpp"
#include "tests/support/model_test_support.hpp"

// Both templates compile for a Jet too.
template clutchopt::EngagementPoint<clutchopt::testing::Jet1> clutchopt::EngagementAtPistonTravel(
    const clutchopt::ActuatorParams<clutchopt::testing::Jet1>&, const clutchopt::EngagementSweepScrew<clutchopt::testing::Jet1>&,
    const clutchopt::testing::Jet1&);
template clutchopt::testing::Jet1 clutchopt::FailSafeMarginAtPistonTravel(const clutchopt::ActuatorParams<clutchopt::testing::Jet1>&,
                                                                          const clutchopt::testing::Jet1&);

namespace model_quasi_static_sweep_test {  // each test file in its own namespace (unity batches)

using namespace clutchopt;

// |a − b| within 4 ulp of the larger magnitude (or both exactly 0).
bool SameDouble(double a, double b) {
  return std::abs(a - b) <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(std::abs(a), std::abs(b));
}

ActuatorParams<double> RandomDesign(std::mt19937_64& rng) { return testing::RandomSweepDesign(rng); }

TEST_CASE("the reduced sweep quantities equal the whole quasi-static point's over random designs", "[quasi_static][sweep]") {
  std::mt19937_64 rng(27);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int points = 0, negative_slider_force = 0, negative_margin = 0;
  for (int design = 0; design < 300; ++design) {
    const ActuatorParams<double> p = RandomDesign(rng);
    const EngagementSweepScrew<double> screw = DeriveEngagementSweepScrew(p.screw);
    for (int k = 0; k < 40; ++k) {
      // Travels over the diaphragm's range, the open position and the kiss point included.
      const double lp = k == 0 ? 0.0 : (k == 1 ? p.diaphragm.kiss_point : p.diaphragm.valid_travel_max * unit(rng));
      const QuasiStaticPoint<double> q = EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, lp);
      const EngagementPoint<double> e = EngagementAtPistonTravel(p, screw, lp);
      const double margin = FailSafeMarginAtPistonTravel(p, lp);
      INFO("design " << design << ", lp = " << lp << " m");
      CHECK(SameDouble(margin, q.fail_safe_margin));
      testing::CheckEngagementFields(e, q, [](const char* field, double a, double b) {
        INFO(field);
        CHECK(SameDouble(a, b));
      });
      ++points;
      negative_slider_force += q.slider_force < 0.0 ? 1 : 0;
      negative_margin += q.fail_safe_margin < 0.0 ? 1 : 0;
    }
  }
  CHECK(points == 12000);
  // Both branches of the screw's friction (S1) and both signs of the margin were visited.
  CHECK(negative_slider_force > 100);
  CHECK(negative_margin > 100);
}

TEST_CASE("the reduced sweep's Jet derivatives equal the whole point's", "[quasi_static][sweep][gradient]") {
  using testing::Jet1;
  std::mt19937_64 rng(2027);
  for (int design = 0; design < 50; ++design) {
    ActuatorParams<Jet1> p = CastParams<Jet1>(RandomDesign(rng));
    p.spring.preload.v[0] = 1.0;  // d/dFp
    const Jet1 lp(0.5 * ValueOf(p.diaphragm.valid_travel_max));
    const QuasiStaticPoint<Jet1> q = EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, lp);
    const EngagementPoint<Jet1> e = EngagementAtPistonTravel(p, DeriveEngagementSweepScrew(p.screw), lp);
    INFO("design " << design);
    CHECK(SameDouble(FailSafeMarginAtPistonTravel(p, lp).v[0], q.fail_safe_margin.v[0]));
    CHECK(SameDouble(e.motor_torque_engaging.v[0], q.motor_torque_engaging.v[0]));
    CHECK(e.motor_torque_engaging.v[0] != 0.0);
  }
}

}  // namespace model_quasi_static_sweep_test
