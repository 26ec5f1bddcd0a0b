// Scalar inputs by name (uq/parameter_target.hpp): a parameter and its "_mm" spelling, the
// piston-force scale, controller settings only where allowed, and the messages for names
// that are none of these; getting and setting a target in double and in Jets.
#include <catch2/catch.hpp>

#include <ceres/jet.h>

#include <string>

#include "uq/parameter_target.hpp"

namespace uq_parameter_target_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("uq: a parameter target by full name and by its _mm name", "[parameter_target]") {
  // lever.piston_arm: l1 [m], range [1e-4, 1] m (model/lever.hpp), written here independently.
  ParameterTarget arm, arm_mm;
  REQUIRE(ResolveParameterTarget("lever.piston_arm", arm));
  REQUIRE(ResolveParameterTarget("lever.piston_arm_mm", arm_mm));
  CHECK(arm.parameter == "lever.piston_arm");
  CHECK(arm.column == "lever.piston_arm_m");
  CHECK(arm.unit == "m");
  CHECK(arm.shown_unit == "m");
  CHECK(arm.shown_scale == 1.0);
  CHECK(arm.lower == 1e-4);
  CHECK(arm.upper == 1.0);
  CHECK(arm_mm.parameter == "lever.piston_arm");
  CHECK(arm_mm.column == "lever.piston_arm_m");
  CHECK(arm_mm.shown_unit == "mm");
  CHECK(arm_mm.shown_scale == 1e-3);
  CHECK(arm_mm.field_index == arm.field_index);
  CHECK_FALSE(arm.IsController());
  CHECK_FALSE(arm.IsPistonForceScale());
  // A unit with '/' is written with '_' in the column.
  ParameterTarget stiffness;
  REQUIRE(ResolveParameterTarget("spring.stiffness", stiffness));
  CHECK(stiffness.column == "spring.stiffness_N_m");
  // Get and set, in double and in Jets.
  ActuatorParams<double> p;
  CHECK(TargetValue(arm, p) == p.lever.piston_arm);
  SetTarget(arm, 0.07, p);
  CHECK(p.lever.piston_arm == 0.07);
  using Jet = ceres::Jet<double, 1>;
  ActuatorParams<Jet> jets = CastParams<Jet>(p);
  SetTarget(arm, Jet(0.08, 0), jets);
  CHECK(jets.lever.piston_arm.a == 0.08);
  CHECK(jets.lever.piston_arm.v[0] == 1.0);
  CHECK(TargetValue(arm, jets).v[0] == 1.0);
}

TEST_CASE("uq: the piston-force scale multiplies every coefficient and reads as 1", "[parameter_target]") {
  ParameterTarget scale;
  REQUIRE(ResolveParameterTarget(kPistonForceScaleName, scale));
  CHECK(scale.IsPistonForceScale());
  CHECK(scale.column == "diaphragm.piston_force_scale_1");
  CHECK(scale.lower == 0.0);
  CHECK(scale.upper == 10.0);
  ActuatorParams<double> p;
  const auto before = p.diaphragm.piston_force_coefficients;
  CHECK(TargetValue(scale, p) == 1.0);
  SetTarget(scale, 1.25, p);
  for (std::size_t k = 0; k < before.size(); ++k) CHECK(p.diaphragm.piston_force_coefficients[k] == before[k] * 1.25);
}

TEST_CASE("uq: controller settings are targets only where allowed, and live outside the actuator", "[parameter_target]") {
  ParameterTarget gain;
  std::string why;
  CHECK_FALSE(ResolveParameterTarget("controller.position_gain", gain, &why));
  CHECK(why == "controller settings ('controller.position_gain') are allowed only as sensitivity factors");
  REQUIRE(ResolveParameterTarget("controller.position_gain", gain, &why, true));
  CHECK(gain.IsController());
  CHECK(gain.column == "controller.position_gain_A_rad");  // Kpp [A/rad], model/controller.hpp
  ControllerParams<double> controller;
  CHECK(ControllerTargetValue(gain, controller) == controller.position_gain);
  SetControllerTarget(gain, 123.0, controller);
  CHECK(controller.position_gain == 123.0);
  ActuatorParams<double> p;
  const auto values = PackValues(p);
  CHECK(TargetValue(gain, p) == 0.0);
  SetTarget(gain, 5.0, p);
  CHECK(PackValues(p) == values);
  CHECK_FALSE(ResolveParameterTarget("controller.position_gian", gain, &why, true));
  CHECK(why == "unknown controller setting 'controller.position_gian' (model/controller.hpp: controller.position_gain, ...)");
}

TEST_CASE("uq: names that are no target say why", "[parameter_target]") {
  ParameterTarget target;
  std::string why;
  CHECK_FALSE(ResolveParameterTarget("spring.preloud", target, &why));
  CHECK(why == "unknown parameter 'spring.preloud'; did you mean 'spring.preload'? (`clutchopt params` lists them all); "
               "besides the parameters: diaphragm.piston_force_scale");
  CHECK_FALSE(ResolveParameterTarget("motor.torque_constant_mm", target, &why));
  CHECK(why == "only lengths (unit m) take a _mm name; motor.torque_constant is in N*m/A");
  CHECK_FALSE(ResolveParameterTarget("x", target));  // no message asked for
}

}  // namespace uq_parameter_target_test
