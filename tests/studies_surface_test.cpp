// Surfaces: values equal the model's, grids are as asked, bad specs are refused.
#include <catch2/catch.hpp>

#include "model/quasi_static.hpp"
#include "studies/input_error.hpp"
#include "studies/surface.hpp"
#include "studies/surface_section.hpp"
#include "studies/toml_fields.hpp"

namespace studies_surface_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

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

TEST_CASE("[[surface]] axis points from the field list: each end accepted, just outside refused - --x uses the same range", "[surface]") {
  auto read = [](const std::string& x_points, const std::string& y_extra = "") {
    const std::string text = "[[surface]]\nname = \"s\"\nx = { variable = \"lever_angle_rad\", from = 0.0, to = 0.3, points = " + x_points +
                             " }\ny = { variable = \"spring.preload\", from = 1.0, to = 1000.0" + y_extra + " }\n";
    const toml::table root = toml::parse(text, std::string_view("study.toml"));
    return ReadSurfaceSpec(TomlContext{*root["surface"][0].as_table(), "study.toml", "surface[1]"});
  };
  auto message = [&](const std::string& x_points, const std::string& y_extra = "") {
    try {
      read(x_points, y_extra);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  CHECK(read("2").x.points == 2);
  CHECK(read("100000", ", points = 2").x.points == 100000);
  CHECK(read("3").y.points == 41);  // the default
  CHECK(read("3", ", log = true").y.log);
  CHECK(message("1") == "study.toml:3: surface[1].x.points: 1 is out of range; allowed [2, 100000]");
  CHECK(message("100001") == "study.toml:3: surface[1].x.points: 100001 is out of range; allowed [2, 100000]");
  CHECK(message("3", ", points = 0") == "study.toml:4: surface[1].y.points: 0 is out of range; allowed [2, 100000]");
  CHECK(message("3", ", log = 1") == "study.toml:4: surface[1].y.log: expected true or false");
  CHECK(message("3", ", pionts = 3") == "study.toml:4: surface[1].y.pionts: unknown key; expected one of: variable, from, to, points, log");
  // clutchopt surface --x/--y: the same range, and an integer.
  CHECK(ParseAxisArgument("--x", "lever_angle_rad=0:0.3:2").points == 2);
  CHECK(ParseAxisArgument("--x", "lever_angle_rad=0:0.3:100000").points == 100000);
  CHECK_THROWS_WITH(ParseAxisArgument("--x", "lever_angle_rad=0:0.3:1"), "--x lever_angle_rad=0:0.3:1: POINTS 1: allowed [2, 100000]");
  CHECK_THROWS_WITH(ParseAxisArgument("--y", "spring.preload=1:1000:100001"),
                    "--y spring.preload=1:1000:100001: POINTS 100001: allowed [2, 100000]");
  CHECK_THROWS_WITH(ParseAxisArgument("--x", "lever_angle_rad=0:0.3:2.5"), "--x lever_angle_rad=0:0.3:2.5: POINTS 2.5: allowed [2, 100000]");
}

TEST_CASE("a [[surface]] parameter axis' from and to: the parameter's range, the same for --x/--y", "[surface]") {
  // spring.preload [0, 1e5] N and screw.kinetic_friction [0, 1] (model/spring.hpp,
  // model/ball_screw.hpp), written here independently. An operating variable or a lever
  // ratio has no such range.
  auto message = [](const std::string& y) {
    const std::string text = "[[surface]]\nname = \"s\"\nx = { variable = \"lever_angle_rad\", from = 0.0, to = 0.3, points = 3 }\ny = " + y + "\n";
    try {
      const toml::table root = toml::parse(text, std::string_view("study.toml"));
      ReadSurfaceSpec(TomlContext{*root["surface"][0].as_table(), "study.toml", "surface[1]"});
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string();
  };
  CHECK(message("{ variable = \"spring.preload\", from = -0.001, to = 1000.0 }") ==
        "study.toml:4: surface[1].y.from: -0.001 N is out of range; allowed [0, 100000] N");
  CHECK(message("{ variable = \"spring.preload\", from = 1.0, to = 100000.001 }") ==
        "study.toml:4: surface[1].y.to: 100000.001 N is out of range; allowed [0, 100000] N");
  CHECK(message("{ variable = \"spring.preload\", from = 0.0, to = 100000.0 }").empty());
  CHECK(message("{ variable = \"screw.kinetic_friction\", from = 0.0, to = 1.5 }") ==
        "study.toml:4: surface[1].y.to: 1.5 is out of range; allowed [0, 1]");
  CHECK(message("{ variable = \"lever.l1_over_l2\", from = 0.5, to = 1.5 }").empty());
  CHECK(message("{ variable = \"piston_travel_m\", from = -1.0, to = 1.5 }").find("at most one axis may be an operating variable") !=
        std::string::npos);
  // clutchopt surface --y: the same range, in the flag's form.
  CHECK_THROWS_WITH(ParseAxisArgument("--y", "spring.preload=-0.001:1000:3"),
                    "--y spring.preload=-0.001:1000:3: FROM -0.001: allowed [0, 100000] N");
  CHECK_THROWS_WITH(ParseAxisArgument("--y", "spring.preload=1:100000.001:3"),
                    "--y spring.preload=1:100000.001:3: TO 100000.001: allowed [0, 100000] N");
  const SurfaceAxis ends = ParseAxisArgument("--y", "spring.preload=0:100000:3");
  CHECK(ends.from == 0.0);
  CHECK(ends.to == 100000.0);
  CHECK(ParseAxisArgument("--x", "lever.l1_over_l2=0.5:1.5:3").to == 1.5);
}

}  // namespace studies_surface_test
