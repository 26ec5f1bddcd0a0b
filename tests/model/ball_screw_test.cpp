// Ball screw (3)-(8): the closed form tan(alpha_b + atan(mu)) against the force balances.
#include <ceres/jet.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>

#include "model/ball_screw.hpp"
#include "model/screw_friction.hpp"

namespace model_ball_screw_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("Tmo from the closed form equals the force balances (4)-(5)", "[ball_screw]") {
  BallScrewParams<double> s;
  const double slider_force = 300.0;
  for (double sigma : {+1.0, -1.0}) {
    // Solve (5) for Fbs with FfB = sigma mu Fbs, then (4) and (3) for Tmo.
    const double mu = s.kinetic_friction;
    const double normal = slider_force / (std::cos(s.lead_angle) - sigma * mu * std::sin(s.lead_angle));
    const double tangential = normal * std::sin(s.lead_angle) + sigma * mu * normal * std::cos(s.lead_angle);
    const double torque = tangential * s.acting_radius;
    const auto motion = sigma > 0 ? ScrewMotion::engaging : ScrewMotion::releasing;
    CHECK(MotorTorqueForSliderForce(s, slider_force, motion) == Approx(torque).epsilon(1e-14));
  }
}

TEST_CASE("screw: engaging > frictionless > releasing > 0 - efficiency about 63 % - back-drivable", "[ball_screw]") {
  BallScrewParams<double> s;
  const double engaging = MotorTorqueForSliderForce(s, 100.0, ScrewMotion::engaging);
  const double frictionless = MotorTorqueForSliderForce(s, 100.0, ScrewMotion::frictionless);
  const double releasing = MotorTorqueForSliderForce(s, 100.0, ScrewMotion::releasing);
  CHECK(engaging > frictionless);
  CHECK(frictionless > releasing);
  CHECK(releasing > 0.0);
  CHECK(frictionless / engaging == Approx(0.63).margin(0.01));
  CHECK(IsBackDrivable(s));
  s.static_friction = 0.2;
  CHECK_FALSE(IsBackDrivable(s));
}

TEST_CASE("the screw ratio from tan(alpha_b) equals tan(alpha_b + atan(mu)), with its derivatives", "[ball_screw]") {
  // (t + mu) / (1 - mu t) against the composed tangent, and d/dmu against the closed form
  // of the composed expression: d tan(a + atan mu)/dmu = (1 + tan²(a + atan mu)) / (1 + mu²).
  for (const double lead_angle : {0.02, 0.06, 0.2}) {
    for (const double mu : {-0.3, -0.01, 0.0, 0.005, 0.1, 0.3}) {
      const double t = std::tan(lead_angle);
      const double composed = std::tan(lead_angle + std::atan(mu));
      CHECK(ScrewTorqueRatioFromLeadTangent(t, mu) == Approx(composed).epsilon(1e-14));
      using Jet = ceres::Jet<double, 1>;
      const Jet ratio = ScrewTorqueRatioFromLeadTangent(Jet(t), Jet(mu, 0));
      CHECK(ratio.v[0] == Approx((1.0 + composed * composed) / (1.0 + mu * mu)).epsilon(1e-12));
    }
  }
}

}  // namespace model_ball_screw_test

namespace model_ball_screw_test {

// DeriveScrewParams: tan αb and k = rm tan αb, the values the single-purpose functions give
// (bit for bit), with a Jet's derivative d tan / dαb = 1 + tan² αb.
TEST_CASE("screw: DeriveScrewParams gives tan(alpha_b) and ScrewTravelPerRadian bit for bit", "[ball_screw]") {
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  for (double angle : {0.158, 0.3, 1e-6, 0.0, -0.0, 1.2}) {
    BallScrewParams<double> s;
    s.lead_angle = angle;
    const DerivedScrewParams<double> d = DeriveScrewParams(s);
    CHECK(same_bits(d.lead_tangent, std::tan(angle)));
    CHECK(same_bits(d.travel_per_radian, ScrewTravelPerRadian(s)));
  }
  BallScrewParams<ceres::Jet<double, 1>> jet;
  jet.lead_angle = ceres::Jet<double, 1>(0.158, 0);
  const auto derived = DeriveScrewParams(jet);
  CHECK(derived.lead_tangent.a == std::tan(0.158));
  CHECK(derived.lead_tangent.v[0] == Approx(1.0 + std::tan(0.158) * std::tan(0.158)).epsilon(1e-15));
  CHECK(derived.travel_per_radian.v[0] == Approx(4e-3 * (1.0 + std::tan(0.158) * std::tan(0.158))).epsilon(1e-15));
}

}  // namespace model_ball_screw_test

namespace model_ball_screw_test {

// BumpOf skips exp where it underflows to 0: it must be exp(−r²) bit for bit everywhere,
// also through the subnormal range just below the threshold and at the threshold itself.
TEST_CASE("screw friction: BumpOf is exp(-r^2) bit for bit, through the underflow", "[ball_screw]") {
  std::size_t differing = 0, checked = 0;
  for (double r_squared :
       {0.0,         1e-300, 0.5,         1.0,   10.0,  700.0,  708.4,
        709.0,       740.0,  744.4,       745.0, 745.1, 745.13, 745.14,
        745.9999999, 746.0,  746.0000001, 800.0, 1e6,   1e300,  std::numeric_limits<double>::infinity()}) {
    const double expected = std::exp(-r_squared), bump = BumpOf(r_squared);
    differing += std::memcmp(&expected, &bump, sizeof bump) != 0;
    ++checked;
  }
  for (double r_squared = 700.0; r_squared < 760.0; r_squared += 0.01) {
    const double expected = std::exp(-r_squared), bump = BumpOf(r_squared);
    differing += std::memcmp(&expected, &bump, sizeof bump) != 0;
    ++checked;
  }
  CHECK(checked > 6000);
  CHECK(differing == 0);
  CHECK(std::isnan(BumpOf(std::numeric_limits<double>::quiet_NaN())));
  // A Jet: value and every derivative part as ceres' exp gives them (signed zeros too).
  using Jet = ceres::Jet<double, 3>;
  std::size_t jet_differing = 0;
  for (double r_squared : {1.0, 745.0, 745.2, 746.0, 800.0, 1e300})
    for (double slope : {2.0, -3.0, 0.0, std::numeric_limits<double>::infinity()}) {
      Jet x(r_squared);
      x.v << slope, -slope, 1.0;
      const Jet expected = exp(-x), bump = BumpOf(x);
      jet_differing += std::memcmp(&expected.a, &bump.a, sizeof(double)) != 0;
      for (int k = 0; k < 3; ++k)
        jet_differing += std::memcmp(&expected.v[k], &bump.v[k], sizeof(double)) != 0 &&
                         !(std::isnan(expected.v[k]) && std::isnan(bump.v[k]));
    }
  CHECK(jet_differing == 0);
}

}  // namespace model_ball_screw_test

namespace model_ball_screw_test {

// The force balances (4)-(5) solved for either sign of the slider force, with friction
// written as a force on the contact, independently of (S1): the ball flank that carries
// the load turns with sign(Fm), so the contact normal force Fbs has the sign of Fm, and
// the friction force FfB = μ |Fbs| s always opposes the sliding direction s.
double TorqueFromForceBalance(const BallScrewParams<double>& p, double slider_force, double sliding_direction) {
  const double mu = p.kinetic_friction, a = p.lead_angle;
  // (5): Fm = Fbs cos a − μ |Fbs| s sin a, with sign(Fbs) = sign(Fm).
  const double contact_sign = slider_force > 0.0 ? 1.0 : -1.0;
  const double normal = slider_force / (std::cos(a) - contact_sign * mu * sliding_direction * std::sin(a));
  // (4) and (3): Tmo = rm (Fbs sin a + μ |Fbs| s cos a).
  return p.acting_radius * (normal * std::sin(a) + mu * std::abs(normal) * sliding_direction * std::cos(a));
}

TEST_CASE("screw: Tmo equals the force balances for both signs of the slider force", "[ball_screw]") {
  for (const double lead_angle : {0.05, 0.158, 0.6, 1.0}) {
    for (const double mu : {0.0, 0.02, 0.09, 0.3}) {
      BallScrewParams<double> s;
      s.lead_angle = lead_angle;
      s.kinetic_friction = mu;
      s.static_friction = mu;
      for (const double slider_force : {-2000.0, -114.3, -1e-3, 1e-3, 114.3, 2000.0}) {
        INFO("alpha_b " << lead_angle << " mu " << mu << " Fm " << slider_force);
        CHECK(MotorTorqueForSliderForce(s, slider_force, ScrewMotion::engaging) ==
              Approx(TorqueFromForceBalance(s, slider_force, +1.0)).epsilon(1e-13));
        CHECK(MotorTorqueForSliderForce(s, slider_force, ScrewMotion::releasing) ==
              Approx(TorqueFromForceBalance(s, slider_force, -1.0)).epsilon(1e-13));
      }
    }
  }
}

TEST_CASE("screw: friction never produces energy - its power is >= 0 for either sign of Fm", "[ball_screw]") {
  // Moving forward by dθm the motor delivers Tmo dθm and the load takes Fm k dθm; the screw
  // dissipates the difference, which must be >= 0; backwards the signs of both turn.
  BallScrewParams<double> s;
  const double k = ScrewTravelPerRadian(s);
  for (const double slider_force : {-500.0, -1.0, 0.0, 1.0, 500.0}) {
    const double forward = MotorTorqueForSliderForce(s, slider_force, ScrewMotion::engaging) - slider_force * k;
    const double backward = -(MotorTorqueForSliderForce(s, slider_force, ScrewMotion::releasing) - slider_force * k);
    INFO("Fm " << slider_force);
    CHECK(forward >= 0.0);
    CHECK(backward >= 0.0);
    CHECK((slider_force == 0.0) == (forward == 0.0));
  }
  // The example of issue 24: Fm = −114.3 N, engaging −0.0313 N·m (not −0.1157).
  CHECK(MotorTorqueForSliderForce(s, -114.3, ScrewMotion::engaging) == Approx(-0.0313).margin(1e-4));
}

TEST_CASE("screw: Tmo is continuous across Fm = 0 - its Jet derivative is the one-sided slope", "[ball_screw][gradient]") {
  // dTmo/dFm = rm tan(αb ± atan μ) on either side of 0 (the one-sided derivative), and the
  // frictionless rm tan αb exactly at 0; each checked against central differences taken on
  // that side (h below |Fm| so the difference does not cross the kink).
  using Jet = ceres::Jet<double, 1>;
  BallScrewParams<double> s;
  BallScrewParams<Jet> sj;
  sj.lead_angle = Jet(s.lead_angle), sj.acting_radius = Jet(s.acting_radius);
  sj.kinetic_friction = Jet(s.kinetic_friction), sj.static_friction = Jet(s.static_friction);
  for (const auto motion : {ScrewMotion::engaging, ScrewMotion::releasing}) {
    const auto torque = [&](double f) { return MotorTorqueForSliderForce(s, f, motion); };
    CHECK(std::abs(torque(1e-12)) < 1e-14);
    CHECK(std::abs(torque(-1e-12)) < 1e-14);
    for (const double slider_force : {-300.0, -1e-3, 1e-3, 300.0}) {
      const double h = 1e-3 * std::abs(slider_force);
      const double central = (torque(slider_force + h) - torque(slider_force - h)) / (2.0 * h);
      const Jet jet = MotorTorqueForSliderForce(sj, Jet(slider_force, 0), motion);
      INFO("Fm " << slider_force);
      CHECK(jet.v[0] == Approx(central).epsilon(1e-10));
      const double sigma = (motion == ScrewMotion::engaging ? 1.0 : -1.0) * (slider_force > 0.0 ? 1.0 : -1.0);
      CHECK(jet.v[0] == Approx(s.acting_radius * std::tan(s.lead_angle + std::atan(sigma * s.kinetic_friction))).epsilon(1e-14));
    }
    const Jet at_zero = MotorTorqueForSliderForce(sj, Jet(0.0, 0), motion);
    CHECK(at_zero.a == 0.0);
    CHECK(at_zero.v[0] == Approx(s.acting_radius * std::tan(s.lead_angle)).epsilon(1e-15));
  }
}

}  // namespace model_ball_screw_test
