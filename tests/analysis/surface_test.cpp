// Surfaces (analysis/surface.hpp): values equal the model's closed forms, ratio axes set
// what they name, grids are as asked, bad specs are refused with the field named, and the
// CSV column names carry the unit.
#include <catch2/catch.hpp>

#include <string>

#include "analysis/surface.hpp"
#include "model/aiding_force.hpp"
#include "model/quasi_static.hpp"

namespace analysis_surface_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

TEST_CASE("surface values equal direct evaluations of the model", "[surface]") {
  SurfaceSpec spec;
  spec.output = "aiding_force_N";
  spec.x = {"lever_angle_rad", 0.0, 0.3, 7, false};
  spec.y = {"spring.stiffness", 1e3, 1e8, 6, true};
  const ActuatorParams<double> params;
  const auto surface = ComputeSurface(params, spec);
  REQUIRE(surface.x.size() == 7);
  REQUIRE(surface.y.size() == 6);
  CHECK(surface.y[1] == Approx(1e4));  // log spacing: one decade a step
  for (std::size_t i = 0; i < surface.x.size(); ++i)
    for (std::size_t j = 0; j < surface.y.size(); ++j) {
      auto p = params;
      p.spring.stiffness = surface.y[j];
      // The model goes through tan θ (model/quasi_static.hpp), the closed form (35) through
      // cos θ and sin θ: equal to rounding, of the terms Fp and Ks l2 that (35) subtracts.
      const double terms = p.spring.preload + p.spring.stiffness * p.lever.spring_pivot_distance;
      CHECK(surface.At(i, j) == Approx(AidingForceClosedForm(p.spring, p.lever, surface.x[i])).epsilon(1e-12).margin(1e-13 * terms));
    }
}

TEST_CASE("ratio axes keep l2 and set l1 or l0 - the operating point is held", "[surface]") {
  SurfaceSpec spec;
  spec.output = "aiding_force_N";
  spec.x = {"lever.l1_over_l2", 0.5, 1.0, 3, false};
  spec.y = {"lever.l0_over_l2", 0.2, 0.6, 3, false};
  spec.at_variable = "lever_angle_rad";
  spec.at_value = 0.1;
  const ActuatorParams<double> params;
  const auto surface = ComputeSurface(params, spec);
  auto p = params;
  p.lever.piston_arm = 0.75 * p.lever.spring_pivot_distance;
  p.lever.spring_attachment_arm = 0.4 * p.lever.spring_pivot_distance;
  CHECK(surface.At(1, 1) == Approx(AidingForceClosedForm(p.spring, p.lever, 0.1)).epsilon(1e-14));
}

TEST_CASE("bad surface specs are refused with the field named", "[surface]") {
  using Catch::Contains;
  const ActuatorParams<double> params;
  SurfaceSpec spec;
  spec.x = {"lever_angle_rad", 0.0, 0.3, 7, false};
  spec.y = {"spring.preload", 0.0, 1000.0, 5, false};
  auto bad = spec;
  bad.output = "aiding_force";
  CHECK_THROWS_WITH(ComputeSurface(params, bad), Contains("output") && Contains("aiding_force_N"));
  bad = spec;
  bad.y.variable = "spring.prelod";
  CHECK_THROWS_WITH(ComputeSurface(params, bad), Contains("y.variable") && Contains("spring.prelod"));
  bad = spec;
  bad.x.points = 1;
  CHECK_THROWS_WITH(ComputeSurface(params, bad), Contains("x.points"));
  bad = spec;
  bad.y.log = true;
  CHECK_THROWS_WITH(ComputeSurface(params, bad), Contains("log axis"));
  bad = spec;
  bad.y = {"motor_angle_rad", 0.0, 10.0, 3, false};
  CHECK_THROWS_WITH(ComputeSurface(params, bad), Contains("at most one axis"));
  bad = spec;
  bad.y = {"lever.l0_over_l2", 0.5, 1.2, 3, false};
  CHECK_THROWS_WITH(ComputeSurface(params, bad), Contains("invalid parameters") && Contains("impossible geometry"));
}

TEST_CASE("surface column names: a parameter with its unit, a ratio with 1, an operating variable as it is", "[surface]") {
  // Units written here from model/spring.hpp and model/lever.hpp: Fp [N], Ks [N/m], l1 [m].
  CHECK(SurfaceColumnName("spring.preload") == "spring.preload_N");
  CHECK(SurfaceColumnName("spring.stiffness") == "spring.stiffness_N_m");
  CHECK(SurfaceColumnName("lever.piston_arm") == "lever.piston_arm_m");
  CHECK(SurfaceColumnName("lever.l1_over_l2") == "lever.l1_over_l2_1");
  CHECK(SurfaceColumnName("lever.l0_over_l2") == "lever.l0_over_l2_1");
  CHECK(SurfaceColumnName("motor_angle_rad") == "motor_angle_rad");
  CHECK(IsSurfaceVariable("lever.l0_over_l2"));
  CHECK(IsSurfaceVariable("piston_force_N"));
  CHECK_FALSE(IsSurfaceVariable("spring.prelod"));
}

TEST_CASE("surface axis values: linear ends exact, logarithmic spacing by a constant ratio", "[surface]") {
  const SurfaceAxis linear{"spring.preload", 0.0, 1.0, 5, false};
  CHECK(linear.Values() == std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0});
  const SurfaceAxis log{"spring.stiffness", 1e3, 1e6, 4, true};
  const auto values = log.Values();
  REQUIRE(values.size() == 4);
  CHECK(values[0] == Approx(1e3));
  CHECK(values[1] == Approx(1e4));
  CHECK(values[2] == Approx(1e5));
  CHECK(values[3] == 1e6);  // the last value is `to` itself
}

}  // namespace analysis_surface_test
