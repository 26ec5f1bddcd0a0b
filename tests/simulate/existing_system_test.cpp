// Tests of the existing moving-pivot actuator (model/existing_actuator.hpp) and the
// disturbance comparison of Figs. 19-20: with the upward diaphragm its lever equilibrium
// is stable and a 15 N push at the piston moves it by Fd / stiffness; with the downward
// diaphragm the push carries it from the kiss point 1.6 mm to the far branch (~7.5 mm),
// while the force-aided actuator, whose lever is tied to the motor, holds 1.6 mm.
#include <catch2/catch.hpp>

#include <cmath>

#include "model/existing_actuator.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/existing_system.hpp"
#include "simulate/fixed_step.hpp"

namespace simulate_existing_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

Scenario DisturbanceScenario() {
  Scenario s;
  s.duration_s = 8.0;
  s.sample_interval_s = 1e-3;
  s.setpoint_kind = SetpointKind::piston_travel;
  s.setpoints = {{0.5, 1.4e-3}, {2.5, 1.6e-3}};
  s.disturbances = {{5.0, 15.0}};
  return s;
}

double At(const Trajectory<double>& t, double time) {
  return t.outputs[static_cast<std::size_t>(std::lround(time / 1e-3))].piston_travel;
}

}  // namespace

TEST_CASE("existing actuator: the force lookup puts the lever equilibrium at the target travel", "[existing]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    ExistingActuatorParams<double> p;
    p.diaphragm = NamedDiaphragm<double>(diaphragm);
    for (double travel : {1.0e-3, 1.6e-3, 7.0e-3}) {
      const double angle = ExistingMotorAngleForPistonTravel(p, travel);
      const double roller = p.lever.roller_position_min + ScrewTravelPerRadian(p.screw) * angle;
      CHECK(std::abs(ExistingEquilibriumResidual(p, roller, travel)) < 1e-9);
      // The dynamic lever moment vanishes there too.
      const double lever_angle = std::atan(travel / (p.lever.lever_length - roller));
      const auto f = EvaluateExistingActuator(p, ExistingActuatorState<double>{angle, 0.0, 0.0, lever_angle, 0.0}, 0.0, 0.0);
      CHECK(std::abs(f.lever_moment) < 1e-7);
      CHECK(f.piston_travel == Approx(travel).epsilon(1e-12));
    }
  }
}

TEST_CASE("existing actuator: lever stiffness positive with the upward diaphragm - negative past the downward crest", "[existing]") {
  ExistingActuatorParams<double> up;
  ExistingActuatorParams<double> down;
  down.diaphragm = DownwardDiaphragm<double>();
  const double roller_up = ScrewTravelPerRadian(up.screw) * ExistingMotorAngleForPistonTravel(up, 1.6e-3);
  const double roller_down = ScrewTravelPerRadian(down.screw) * ExistingMotorAngleForPistonTravel(down, 1.6e-3);
  CHECK(ExistingLeverStiffness(up, roller_up, 1.6e-3) > 0.0);
  CHECK(ExistingLeverStiffness(down, roller_down, 1.6e-3) > 0.0);  // just stable at the crest
  CHECK(ExistingLeverStiffness(down, roller_down, 3.0e-3) < 0.0);   // unstable on the falling branch
}

TEST_CASE("15 N at the piston: existing actuator leaves 1.6 mm with the downward diaphragm - force-aided holds", "[existing][disturbance]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    ExistingSystem<double> existing;
    existing.actuator.diaphragm = NamedDiaphragm<double>(diaphragm);
    ForceAidedSystem<double> aided;
    aided.actuator.diaphragm = NamedDiaphragm<double>(diaphragm);
    const Scenario s = DisturbanceScenario();
    const auto e = SimulateAdaptive(existing, s);
    const auto a = SimulateAdaptive(aided, s);
    INFO(diaphragm << ": existing " << At(e, 4.99) * 1e3 << " -> " << At(e, 8.0) * 1e3 << " mm, force-aided "
                   << At(a, 4.99) * 1e3 << " -> " << At(a, 8.0) * 1e3 << " mm");
    // Both hold the kiss point before the push.
    CHECK(At(e, 4.99) == Approx(1.6e-3).margin(2e-6));
    CHECK(At(a, 4.99) == Approx(1.6e-3).margin(2e-6));
    // The force-aided lever is tied to the motor: the position loop holds it.
    CHECK(std::abs(At(a, 8.0) - 1.6e-3) < 1e-6);
    if (std::string(diaphragm) == "upward") {
      // Stable: the push moves the lever by about Fd / (Fc' + Ksp x²/(L − x)²).
      const double roller = ScrewTravelPerRadian(existing.actuator.screw) * e.outputs.back().motor_angle;
      const double expected = 15.0 / ExistingLeverStiffness(existing.actuator, roller, 1.6e-3);
      CHECK(At(e, 8.0) - 1.6e-3 == Approx(expected).epsilon(0.1));
    } else {
      CHECK(At(e, 8.0) > 6.5e-3);   // carried to the far branch (paper: about 8 mm)
      CHECK(e.outputs.back().normal_force > 2000.0);
      CHECK(At(e, 8.0) < existing.actuator.lever.piston_travel_max);  // not on the stop
    }
  }
}

TEST_CASE("existing actuator: RK4 and CVODE agree", "[existing][adaptive]") {
  ExistingSystem<double> existing;
  Scenario s;
  s.duration_s = 1.0;
  s.setpoint_kind = SetpointKind::normal_force;
  s.setpoints = {{0.1, 3000.0}};
  const auto fixed = SimulateFixedStep(existing, s, 2.5e-5);
  const auto adaptive = SimulateAdaptive(existing, s, AdaptiveOptions{1e-9, 1e-11});
  double worst = 0.0;
  for (std::size_t k = 0; k < fixed.time.size(); ++k)
    worst = std::max(worst, std::abs(fixed.outputs[k].normal_force - adaptive.outputs[k].normal_force));
  CHECK(worst < 1e-2);
  CHECK(fixed.outputs.back().normal_force == Approx(3000.0).epsilon(0.01));
}

}  // namespace simulate_existing_test
