// Spring (11)-(13): the moment equals −dU/dθ; geometry of (12)-(13).
#include <catch2/catch.hpp>

#include "model/spring.hpp"
#include "tests/support/model_test_support.hpp"

namespace model_spring_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("spring moment equals -dU/dtheta", "[spring]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0.01, 1.4);
  for (int trial = 0; trial < 500; ++trial) {
    const auto p = testing::RandomParams(rng);
    const double theta = angle(rng);
    const double h = 1e-6;
    const double dU = (SpringEnergy(p.spring, p.lever, theta + h) - SpringEnergy(p.spring, p.lever, theta - h)) / (2 * h);
    const double moment = SpringMoment(p.spring, p.lever, theta);
    const double scale = (p.spring.preload + p.spring.stiffness * p.lever.spring_pivot_distance) * p.lever.spring_pivot_distance;
    INFO("trial " << trial);
    REQUIRE(moment == Approx(-dU).margin(1e-7 * scale));
  }
}

TEST_CASE("spring length and angle: law of cosines and law of sines", "[spring]") {
  ActuatorParams<double> p;
  CHECK(SpringLength(p.lever, 0.0) == Approx(p.lever.spring_pivot_distance - p.lever.spring_attachment_arm));
  // At theta = pi the spring lies along the line D-O-B: ls = l2 + l0, alpha = 0.
  CHECK(SpringLength(p.lever, M_PI) == Approx(p.lever.spring_pivot_distance + p.lever.spring_attachment_arm));
  // sin(alpha) is largest where DB is perpendicular to OB: cos(theta) = l0 / l2, sin(alpha) = l0 / l2.
  const double theta_max = std::acos(p.lever.spring_attachment_arm / p.lever.spring_pivot_distance);
  CHECK(SpringAngleSine(p.lever, theta_max) == Approx(p.lever.spring_attachment_arm / p.lever.spring_pivot_distance));
  CHECK(SpringAngleSine(p.lever, theta_max) > SpringAngleSine(p.lever, theta_max - 0.01));
  CHECK(SpringAngleSine(p.lever, theta_max) > SpringAngleSine(p.lever, theta_max + 0.01));
}

TEST_CASE("spring energy is zero at theta = 0 and falls as the preloaded spring extends", "[spring]") {
  ActuatorParams<double> p;
  CHECK(SpringEnergy(p.spring, p.lever, 0.0) == Approx(0.0).margin(1e-12));  // rounding of ls - (l2 - l0)
  CHECK(SpringEnergy(p.spring, p.lever, 0.1) < 0.0);  // the spring gives energy to the lever
}

// The shared-geometry forms the dynamics use (one cos, one sqrt per right-hand side) are
// the single-purpose functions' expressions: equal bit for bit, not just close.
TEST_CASE("spring moment and energy from the spring length equal SpringMoment and SpringEnergy bit for bit", "[spring]") {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> angle(-0.2, 1.4);
  for (int trial = 0; trial < 500; ++trial) {
    const auto p = testing::RandomParams(rng);
    const double theta = angle(rng);
    const double length = SpringLengthFromCosine(p.lever, std::cos(theta));
    INFO("trial " << trial << ", theta " << theta);
    REQUIRE(length == SpringLength(p.lever, theta));
    REQUIRE(SpringMomentFromLength(p.spring, p.lever, length, std::sin(theta)) == SpringMoment(p.spring, p.lever, theta));
    REQUIRE(SpringEnergyFromLength(p.spring, p.lever, length) == SpringEnergy(p.spring, p.lever, theta));
  }
}

}  // namespace model_spring_test
