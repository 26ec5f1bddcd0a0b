// (35) closed form against (34) composed, limits and signs of the aiding force.
#include <catch2/catch.hpp>

#include "model/aiding_force.hpp"
#include "model/quasi_static.hpp"
#include "tests/support/model_test_support.hpp"

namespace model_aiding_force_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("(35) equals (34) over seeded random parameter sets to 1e-12 relative", "[aiding_force]") {
  std::mt19937_64 rng(20170720);
  std::uniform_real_distribution<double> angle(0.0, 1.5);
  for (int trial = 0; trial < 20000; ++trial) {
    const auto p = testing::RandomParams(rng);
    const double theta = angle(rng);
    const double closed = AidingForceClosedForm(p.spring, p.lever, theta);
    const double composed = AidingForceComposed(p.spring, p.lever, theta);
    // Scale: the size of the terms of Fs before cancellation (Fp and Ks l2, since both
    // forms subtract lengths of order l2) times the geometric factor, so that the
    // comparison stays relative where Fs or the spring extension cancel to zero.
    const double scale = (p.spring.preload + p.spring.stiffness * p.lever.spring_pivot_distance) *
                             (p.lever.spring_pivot_distance / p.lever.piston_arm) *
                             std::abs(SpringAngleSine(p.lever, theta)) + 1e-300;
    INFO("trial " << trial << " theta " << theta << " closed " << closed << " composed " << composed);
    REQUIRE(std::abs(closed - composed) <= 1e-12 * scale);
  }
}

TEST_CASE("Fseq is zero at theta = 0 and positive for small theta with a preload", "[aiding_force]") {
  ActuatorParams<double> p;
  CHECK(AidingForceClosedForm(p.spring, p.lever, 0.0) == 0.0);
  CHECK(AidingForceClosedForm(p.spring, p.lever, 0.05) > 0.0);
  CHECK(AidingForceClosedForm(p.spring, p.lever, -0.05) < 0.0);  // odd in theta
}

TEST_CASE("Ks = 0 gives Fs = Fp at every angle", "[aiding_force]") {
  ActuatorParams<double> p;
  p.spring.stiffness = 0.0;
  for (double theta = 0.0; theta < 1.5; theta += 0.1) CHECK(SpringForce(p.spring, p.lever, theta) == p.spring.preload);
}

TEST_CASE("Fseq is nearly linear in theta up to 0.26 rad (paper Fig. 13(a))", "[aiding_force]") {
  ActuatorParams<double> p;
  const double slope = AidingForceClosedForm(p.spring, p.lever, 1e-4) / 1e-4;
  const double at_026 = AidingForceClosedForm(p.spring, p.lever, 0.26);
  // Within 10 % of the tangent line at 0.26 rad, i.e. "approximately linear".
  CHECK(std::abs(at_026 - slope * 0.26) < 0.10 * slope * 0.26);
}

TEST_CASE("printed Ks = 7e7 turns Fs negative at theta ~ 0.044 rad - lp ~ 2.6 mm (docs/model.md)", "[aiding_force]") {
  const auto p = NamedParameterSet<double>("paper-printed-ks");
  double low = 0.0, high = 0.2;
  REQUIRE(SpringForce(p.spring, p.lever, low) > 0.0);
  REQUIRE(SpringForce(p.spring, p.lever, high) < 0.0);
  for (int i = 0; i < 100; ++i) {
    const double middle = 0.5 * (low + high);
    (SpringForce(p.spring, p.lever, middle) > 0.0 ? low : high) = middle;
  }
  CHECK(low == Approx(0.0436).margin(0.0005));
  CHECK(PistonTravelFromLeverAngle(p.lever, low) * 1e3 == Approx(2.62).margin(0.02));
  // Past that angle the "aid" fights the motor.
  CHECK(AidingForceClosedForm(p.spring, p.lever, 0.1) < 0.0);
  // With the default Ks = 7e4 the spring still pushes over the whole travel.
  const ActuatorParams<double> paper;
  CHECK(SpringForce(paper.spring, paper.lever, 0.2) > 0.0);
}

TEST_CASE("virtual-work arm divides the spring moment by l1/cos^2(theta)", "[aiding_force]") {
  ActuatorParams<double> p;
  const double theta = 0.1268;
  const double printed = AidingForce(p.spring, p.lever, PistonArmModel::as_printed, theta);
  const double virtual_work = AidingForce(p.spring, p.lever, PistonArmModel::virtual_work, theta);
  CHECK(printed / virtual_work == Approx(1.0 / std::pow(std::cos(theta), 2)).epsilon(1e-14));
  CHECK(printed / virtual_work - 1.0 == Approx(0.0163).margin(0.0005));  // docs/model.md: 1.6 % at 7.6 mm
}

}  // namespace model_aiding_force_test
