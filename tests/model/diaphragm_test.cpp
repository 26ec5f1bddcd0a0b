// Diaphragm (15)-(16): default shapes, kiss point, inverse, slope.
#include <catch2/catch.hpp>

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

#include "model/quasi_static.hpp"

namespace model_diaphragm_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

// Horner over all eleven coefficients of (15), every step taken: the form PistonForce skips
// the leading zero steps of.
double EveryStepHorner(const DiaphragmParams<double>& p, double piston_travel) {
  const double x = piston_travel / 1e-3;
  double sum = p.piston_force_coefficients[10];
  for (int k = 9; k >= 0; --k) sum = sum * x + p.piston_force_coefficients[static_cast<std::size_t>(k)];
  return sum;
}

TEST_CASE("PistonForce equals every-step Horner bit for bit, leading zero coefficients or not", "[diaphragm]") {
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int compared = 0;
  for (int design = 0; design < 2000; ++design) {
    DiaphragmParams<double> p;
    const int degree = design % 11;  // c_degree the highest nonzero; some lower ones zero too
    for (std::size_t k = 0; k <= 10; ++k)
      p.piston_force_coefficients[k] = int(k) > degree || (k > 0 && design % 3 == 0 && k % 2 == 0) ? 0.0 : 1e3 * unit(rng);
    for (double lp : {0.0, -0.0, 1e-3 * unit(rng), 8e-3 * unit(rng), 0.05 * unit(rng)}) {
      const double expected = EveryStepHorner(p, lp), value = PistonForce(p, lp);
      INFO("design " << design << ", lp = " << lp);
      CHECK(value == expected);
      CHECK(std::signbit(value) == std::signbit(expected));
      ++compared;
    }
  }
  // All coefficients zero, c0 = -0: the sign of the zero as every step gives it.
  DiaphragmParams<double> zero;
  zero.piston_force_coefficients.fill(0.0);
  zero.piston_force_coefficients[0] = -0.0;
  CHECK(std::signbit(PistonForce(zero, 2e-3)) == std::signbit(EveryStepHorner(zero, 2e-3)));
  // A non-finite travel takes every step too (0 · inf is NaN, not 0).
  DiaphragmParams<double> paper;
  CHECK(std::isnan(PistonForce(paper, std::numeric_limits<double>::infinity())) ==
        std::isnan(EveryStepHorner(paper, std::numeric_limits<double>::infinity())));
  CHECK(compared == 10000);
}

TEST_CASE("default diaphragm gives 3000 N at a 36 rad motor angle", "[diaphragm]") {
  ActuatorParams<double> p;
  const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, 36.0);
  CHECK(q.normal_force == Approx(3000.0).epsilon(0.005));
  CHECK(q.piston_travel * 1e3 == Approx(7.646).epsilon(1e-3));
}

TEST_CASE("Fn has zero value and zero slope at the kiss point and tends to slope a1", "[diaphragm]") {
  const auto d = UpwardDiaphragm<double>();
  CHECK(std::abs(NormalForce(d, d.kiss_point)) < 1e-12);
  const double h = 1e-9;
  CHECK(std::abs(NormalForce(d, d.kiss_point + h) - NormalForce(d, d.kiss_point - h)) / (2 * h) < 1e-3);
  CHECK(NormalForce(d, d.kiss_point - 0.5e-3) == Approx(0.0).margin(1e-6));  // gated off before the kiss point
  const double far = d.kiss_point + 20e-3;
  CHECK((NormalForce(d, far + 1e-6) - NormalForce(d, far - 1e-6)) / 2e-6 == Approx(d.normal_force_stiffness).epsilon(1e-6));
}

TEST_CASE("PistonTravelForNormalForce inverts (16) - also for Jets", "[diaphragm]") {
  const auto d = UpwardDiaphragm<double>();
  for (double target : {1.0, 100.0, 1000.0, 3000.0, 4000.0}) {
    const double travel = PistonTravelForNormalForce(d, target);
    CHECK(NormalForce(d, travel) == Approx(target).epsilon(1e-12));
  }
  CHECK(PistonTravelForNormalForce(d, 0.0) == d.kiss_point);
  // d lp / d Fn from the Jet equals 1 / (dFn/dlp).
  using Jet = ceres::Jet<double, 1>;
  const auto dj = UpwardDiaphragm<Jet>();
  const Jet travel = PistonTravelForNormalForce(dj, Jet(3000.0, 0));
  const double lp = travel.a;
  const double slope = (NormalForce(d, lp + 1e-9) - NormalForce(d, lp - 1e-9)) / 2e-9;
  CHECK(travel.v[0] == Approx(1.0 / slope).epsilon(1e-6));
}

TEST_CASE("the reach of the inverses: the largest Fn and Fc a design gives, and refusals above it", "[diaphragm]") {
  ActuatorParams<double> p;
  const auto& d = p.diaphragm;
  // (16) at the end of the valid travel, x = valid_travel_max - a2 = 8.4 mm past the kiss
  // point, where the gate tanh(1e5 * 8.4e-3) is 1 to the last bit: a1 (x - (1 - e^(-a3 x)) / a3).
  const double x = d.valid_travel_max - d.kiss_point;
  const double largest = d.normal_force_stiffness * (x - (1.0 - std::exp(-d.normal_force_curvature * x)) / d.normal_force_curvature);
  CHECK(MaxReachableNormalForce(d) == Approx(largest).epsilon(1e-12));
  CHECK(largest == Approx(4235.0).epsilon(1e-3));  // 525 kN/m (8.4 mm - 0.307 mm)
  const double travel = PistonTravelForNormalForce(d, MaxReachableNormalForce(d));
  CHECK(WithinValidTravel(d, travel));  // the inverse lands on the end of the travel, to its slack
  CHECK(travel == Approx(d.valid_travel_max).epsilon(1e-12));
  CHECK(OperatingReachError(p, OperatingVariable::normal_force, MaxReachableNormalForce(d)).empty());
  CHECK(OperatingReachError(p, OperatingVariable::normal_force, 1.001 * largest).starts_with("beyond what this diaphragm's normal force reaches"));
  // The inverse itself is mathematical: it still solves past the valid travel, up to
  // kNormalForceSearchTravel_m past the kiss point, and throws beyond.
  const double far = kNormalForceSearchTravel_m;
  const double search_largest = d.normal_force_stiffness * (far - (1.0 - std::exp(-d.normal_force_curvature * far)) / d.normal_force_curvature);
  CHECK(NormalForce(d, PistonTravelForNormalForce(d, 0.999 * search_largest)) == Approx(0.999 * search_largest).epsilon(1e-12));
  CHECK_THROWS_AS(PistonTravelForNormalForce(d, 1.001 * search_largest), std::domain_error);
  // Fc: the largest value of a scan 10 times finer than the inverse's bounds it from below and
  // lies close to it (Fc is smooth); every force up to the stated largest is inverted.
  double finer = 0.0;
  for (int k = 0; k <= 20000; ++k) finer = std::max(finer, PistonForce(d, d.valid_travel_max * k / 20000.0));
  const double piston_largest = MaxReachablePistonForce(d);
  CHECK(piston_largest <= finer);
  CHECK(piston_largest == Approx(finer).epsilon(1e-5));
  CHECK(PistonForce(d, PistonTravelForPistonForce(d, piston_largest)) == Approx(piston_largest).epsilon(1e-9));
  CHECK_THROWS_AS(PistonTravelForPistonForce(d, std::nextafter(piston_largest, 2 * piston_largest) * 1.0001), std::domain_error);
  CHECK(OperatingReachError(p, OperatingVariable::piston_force, piston_largest).empty());
  CHECK(!OperatingReachError(p, OperatingVariable::piston_force, 1.0001 * piston_largest).empty());
  // Angles and travels: any value within the lever's range (model/lever_range.hpp), none beyond.
  CHECK(OperatingReachError(p, OperatingVariable::motor_angle, 0.99 * MotorAngleLimit(p)).empty());
  CHECK(!OperatingReachError(p, OperatingVariable::motor_angle, 1e9).empty());
}

TEST_CASE("upward diaphragm rises - downward falls between 1.6 and 5.5 mm and rises after", "[diaphragm]") {
  const auto up = UpwardDiaphragm<double>();
  for (double mm = 0.0; mm <= 10.0; mm += 0.1) CHECK(PistonForceSlope(up, mm * 1e-3) > 0.0);
  const auto down = DownwardDiaphragm<double>();
  CHECK(PistonForceSlope(down, 1.0e-3) > 0.0);
  for (double mm = 1.8; mm <= 5.3; mm += 0.1) CHECK(PistonForceSlope(down, mm * 1e-3) < 0.0);
  for (double mm = 5.8; mm <= 8.5; mm += 0.1) CHECK(PistonForceSlope(down, mm * 1e-3) > 0.0);
  // The analytic slope matches a central difference of (15).
  for (double mm : {0.5, 3.0, 7.0}) {
    const double h = 1e-8;
    CHECK(PistonForceSlope(down, mm * 1e-3) ==
          Approx((PistonForce(down, mm * 1e-3 + h) - PistonForce(down, mm * 1e-3 - h)) / (2 * h)).epsilon(1e-6));
  }
}

TEST_CASE("PistonTravelForPistonForce inverts (15) at the first crossing - also for Jets", "[diaphragm]") {
  const auto down = DownwardDiaphragm<double>();
  // The downward curve peaks near 1.6 mm and dips near 5.5 mm: a force between the dip
  // and the peak is met three times; the engaging actuator reaches the first.
  const double peak = PistonForce(down, 1.6e-3), dip = PistonForce(down, 5.5e-3);
  REQUIRE(peak > dip);
  const double target = 0.5 * (peak + dip);
  const double travel = PistonTravelForPistonForce(down, target);
  CHECK(PistonForce(down, travel) == Approx(target).epsilon(1e-12));
  CHECK(travel < 1.6e-3);
  for (double lp = 0.0; lp < travel * 0.999; lp += travel / 100) CHECK(PistonForce(down, lp) < target);
  CHECK(PistonTravelForPistonForce(down, 0.0) == 0.0);
  CHECK_THROWS_AS(PistonTravelForPistonForce(down, 1e6), std::domain_error);
  using Jet = ceres::Jet<double, 1>;
  const auto up = UpwardDiaphragm<Jet>();
  const Jet lp = PistonTravelForPistonForce(up, Jet(1000.0, 0));
  const auto upd = UpwardDiaphragm<double>();
  // Derived independently of PistonForceSlope (which the Newton step itself uses):
  // (a) the inverse function rule with a central difference of the forward curve (15) ...
  const double h = 1e-8;  // [m]
  const double forward_slope = (PistonForce(upd, lp.a + h) - PistonForce(upd, lp.a - h)) / (2 * h);
  CHECK(lp.v[0] == Approx(1.0 / forward_slope).epsilon(1e-6));
  // ... and (b) a central difference of the inverse itself, in force.
  const double dF = 0.1;  // [N]
  const double inverse_slope =
      (PistonTravelForPistonForce(upd, 1000.0 + dF) - PistonTravelForPistonForce(upd, 1000.0 - dF)) / (2 * dF);
  CHECK(lp.v[0] == Approx(inverse_slope).epsilon(1e-6));
}

}  // namespace model_diaphragm_test
