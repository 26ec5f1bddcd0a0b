// Parameter sets, the field list and validation.
#include <catch2/catch.hpp>

#include <set>

#include "model/actuator_params.hpp"

namespace model_actuator_params_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("defaults are Table 3 with the docs/model.md decisions", "[params]") {
  const auto p = NamedParameterSet<double>("paper");
  CHECK(p.spring.stiffness == 7e4);
  CHECK(p.motor.back_emf_constant == p.motor.torque_constant);
  CHECK(p.lever.slider_arm == 0.18);
  CHECK(p.limits.current_limit == 8.0);
  CHECK(NamedParameterSet<double>("paper-printed-ks").spring.stiffness == 7e7);
  CHECK(NamedParameterSet<double>("no-spring").spring.preload == 0.0);
  CHECK_THROWS_WITH(NamedParameterSet<double>("papr"), Catch::Contains("paper, paper-printed-ks, no-spring"));
}

TEST_CASE("field names are unique and every default validates", "[params]") {
  const auto names = ParameterNames();
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
  for (const auto& set : ParameterSetNames()) {
    auto p = NamedParameterSet<double>(set);
    CHECK_NOTHROW(Validate(p));
    p.diaphragm = DownwardDiaphragm<double>();
    CHECK_NOTHROW(Validate(p));
  }
}

TEST_CASE("Validate names the field and the range and the value", "[params]") {
  ActuatorParams<double> p;
  p.spring.stiffness = -5.0;
  CHECK_THROWS_WITH(Validate(p), Catch::Contains("spring.stiffness") && Catch::Contains("[0, 1e+09] N/m") &&
                                     Catch::Contains("-5"));
  p = {};
  p.motor.coil_resistance = std::nan("");
  CHECK_THROWS_WITH(Validate(p), Catch::Contains("motor.coil_resistance") && Catch::Contains("not finite"));
  p = {};
  p.lever.spring_attachment_arm = 0.07;
  try {
    Validate(p);
    FAIL("expected a ValidationError");
  } catch (const ValidationError& error) {
    CHECK(error.field() == "lever.spring_attachment_arm");
    CHECK_THAT(error.what(), Catch::Contains("impossible geometry") && Catch::Contains("l2"));
  }
  p = {};
  p.screw.kinetic_friction = 0.2;
  CHECK_THROWS_WITH(Validate(p), Catch::Contains("screw.kinetic_friction"));
  // A screw that locks in the driving direction: αb + atan μsk ≥ π/2, i.e. μsk tan αb ≥ 1.
  // At μsk = 1 that is αb ≥ π/4; just below it is accepted, just above refused.
  p = {};
  p.screw.static_friction = 1.0;
  p.screw.kinetic_friction = 0.5;
  p.screw.lead_angle = std::atan(1.0) * (1.0 - 1e-9);
  CHECK_NOTHROW(Validate(p));
  p.screw.lead_angle = std::atan(1.0) * (1.0 + 1e-9);
  CHECK_THROWS_WITH(Validate(p), Catch::Contains("screw.lead_angle") && Catch::Contains("self-locking"));
  // (16) before the kiss point grows like e^((a3 − 2 g)|x|): a3 must stay below 2 g.
  p = {};
  p.diaphragm.gate_gain = 1e3;
  p.diaphragm.normal_force_curvature = 2e3 * (1.0 - 1e-12);
  CHECK_NOTHROW(Validate(p));
  p.diaphragm.normal_force_curvature = 2e3;
  CHECK_THROWS_WITH(Validate(p), Catch::Contains("diaphragm.normal_force_curvature") && Catch::Contains("2 g"));
}

TEST_CASE("CastParams round-trips every field", "[params]") {
  ActuatorParams<double> p;
  p.spring.preload = 1234.5;
  p.piston_arm_model = PistonArmModel::virtual_work;
  const auto back = CastParams<double>(CastParams<long double>(p));
  CHECK(back.spring.preload == 1234.5);
  CHECK(back.piston_arm_model == PistonArmModel::virtual_work);
  CHECK(PackValues(CastParams<long double>(p)) == PackValues(p));
}

}  // namespace model_actuator_params_test
