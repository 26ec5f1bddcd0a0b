// The [[surface]] section kind and `clutchopt surface --x/--y` (studies/kinds/surface_section.hpp):
// axis points and parameter ranges from the field lists, each end accepted, just outside refused.
#include <catch2/catch.hpp>

#include "studies/io/input_error.hpp"
#include "studies/kinds/surface_section.hpp"
#include "studies/io/toml_fields.hpp"

namespace studies_surface_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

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
  CHECK_THROWS_WITH(ParseAxisArgument("--x", "lever_angle_rad=0:0.3:2.5"),
                    "--x lever_angle_rad=0:0.3:2.5: POINTS '2.5' is not a whole number in decimal digits; allowed a whole number "
                    "in [2, 100000], in decimal digits");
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

}  // namespace studies_surface_section_test
