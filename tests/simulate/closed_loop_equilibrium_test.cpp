// ForceAidedSystem::EquilibriumState: the closed loop held at a motor angle is a true
// equilibrium of the dynamic model (every plant and controller rate zero, for every
// friction law), its current is the quasi-static frictionless holding current of (33),
// and an RK4 run started there stays put until something pushes it.
#include <catch2/catch.hpp>

#include <cmath>

#include "model/quasi_static.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"

namespace simulate_equilibrium_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("equilibrium state: zero rates and the quasi-static frictionless holding current", "[simulate][equilibrium]") {
  for (const std::string diaphragm : {"upward", "downward"}) {
    for (const double travel : {1.0e-3, 1.6e-3, 4.0e-3, 7.0e-3}) {
      for (const auto law : {FrictionLaw::smooth, FrictionLaw::stick_slip, FrictionLaw::frictionless}) {
       for (const double push : {0.0, 15.0}) {  // a constant disturbance at the piston [N]
        ForceAidedSystem<double> system;
        system.actuator.diaphragm = NamedDiaphragm<double>(diaphragm);
        system.dynamics.friction_law = law;
        const double angle = system.MotorAngleCommand(SetpointKind::piston_travel, travel);
        const auto x = system.EquilibriumState(angle, push);
        std::array<double, ForceAidedSystem<double>::kStateSize> rate{};
        system.Derivative(x, angle, push, rate);
        const ClosedLoopState<double> r = UnpackState(rate);
        INFO(diaphragm << " lp = " << travel * 1e3 << " mm, law " << int(law) << ", Fd = " << push << " N");
        CHECK(r.plant.motor_angle == 0.0);
        CHECK(std::abs(r.plant.motor_speed) < 1e-9);  // [rad/s²]
        CHECK(std::abs(r.plant.current) < 1e-9);      // [A/s]
        CHECK(std::abs(r.controller.position_error_integral) < 1e-12);
        CHECK(std::abs(r.controller.current_error_integral) < 1e-12);
        CHECK(r.controller.filtered_motor_angle == 0.0);
        if (push != 0.0) continue;  // the quasi-static model has no disturbance input
        const auto q = EvaluateQuasiStatic(system.actuator, LeverAngleFromPistonTravel(system.actuator.lever, travel));
        CHECK(UnpackState(x).plant.current == Approx(q.motor_current_frictionless).epsilon(1e-9));
       }
      }
    }
  }
}

TEST_CASE("equilibrium state: a run started there holds still - a 15 N push moves it", "[simulate][equilibrium]") {
  ForceAidedSystem<double> system;
  system.actuator.diaphragm = DownwardDiaphragm<double>();
  Scenario scenario;
  scenario.duration_s = 0.4;
  scenario.sample_interval_s = 0.01;
  scenario.setpoint_kind = SetpointKind::piston_travel;
  scenario.initial_setpoint = 1.6e-3;
  scenario.disturbances = {{0.2, 15.0}};
  const double angle = system.MotorAngleCommand(SetpointKind::piston_travel, 1.6e-3);
  const auto start = system.EquilibriumState(angle, 0.0);
  const auto trajectory = SimulateFixedStep(system, scenario, 1e-4, &start);
  double before = 0.0, after = 0.0;
  for (std::size_t k = 0; k < trajectory.time.size(); ++k) {
    const double deviation = std::abs(trajectory.outputs[k].piston_travel - 1.6e-3);
    (trajectory.time[k] < 0.2 - 1e-12 ? before : after) = std::max(trajectory.time[k] < 0.2 - 1e-12 ? before : after, deviation);
  }
  CHECK(before < 1e-12);  // [m]
  CHECK(after > 1e-8);
}

}  // namespace simulate_equilibrium_test
