// Kinematics (14), (17) and their inverses.
#include <catch2/catch.hpp>

#include "model/actuator_params.hpp"

namespace model_lever_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("piston travel is exactly linear in motor angle: 0.2124 mm/rad with Table 3", "[lever]") {
  ActuatorParams<double> p;
  const double k = ScrewTravelPerRadian(p.screw);
  for (double motor_angle : {1.0, 10.0, 36.0, 50.0}) {
    const double theta = LeverAngleFromMotorAngle(p.lever, k, motor_angle);
    const double travel = PistonTravelFromLeverAngle(p.lever, theta);
    CHECK(travel / motor_angle * 1e3 == Approx(0.2124).epsilon(5e-4));
    CHECK(travel / motor_angle == Approx(p.lever.piston_arm * k / p.lever.slider_arm).epsilon(1e-13));
  }
}

TEST_CASE("kinematic inverses round-trip", "[lever]") {
  ActuatorParams<double> p;
  const double k = ScrewTravelPerRadian(p.screw);
  for (double theta : {0.0, 0.05, 0.13, 0.3, 1.0}) {
    CHECK(LeverAngleFromMotorAngle(p.lever, k, MotorAngleFromLeverAngle(p.lever, k, theta)) == Approx(theta).margin(1e-15));
    CHECK(LeverAngleFromPistonTravel(p.lever, PistonTravelFromLeverAngle(p.lever, theta)) == Approx(theta).margin(1e-15));
  }
}

TEST_CASE("transmission ratio J = dtheta/dthetam = (k/l) cos^2(theta)", "[lever]") {
  ActuatorParams<double> p;
  const double k = ScrewTravelPerRadian(p.screw);
  for (double motor_angle : {0.0, 20.0, 60.0}) {
    const double h = 1e-5;
    const double numeric = (LeverAngleFromMotorAngle(p.lever, k, motor_angle + h) -
                            LeverAngleFromMotorAngle(p.lever, k, motor_angle - h)) / (2 * h);
    const double theta = LeverAngleFromMotorAngle(p.lever, k, motor_angle);
    CHECK(LeverAnglePerMotorAngle(p.lever, k, theta) == Approx(numeric).epsilon(1e-8));
  }
}

}  // namespace model_lever_test
