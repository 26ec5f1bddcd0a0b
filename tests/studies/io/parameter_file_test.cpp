// Parameter files and --set: every bad input gives one message with file, line, field
// and allowed range.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "studies/io/input_error.hpp"
#include "studies/io/parameter_file.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_parameter_file_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

// One unique folder for this test process (mkdtemp), removed at exit: parallel test
// processes never share a file.
const testing::TemporaryDirectory& Scratch() {
  static const testing::TemporaryDirectory folder("parameter_file_test");
  return folder;
}

std::string WriteTemp(const std::string& name, const std::string& text) {
  const auto path = Scratch() / name;
  std::ofstream(path) << text;
  return path.string();
}

ResolvedParameters FromFile(const std::string& name, const std::string& text) {
  ParameterBuilder builder;
  builder.AddFile(WriteTemp(name, text));
  return builder.Resolve();
}

}  // namespace

TEST_CASE("a parameter file overrides fields by name - as tables or dotted keys - mm allowed", "[parameter_file]") {
  const auto r = FromFile("good.toml",
                          "parameter_set = \"paper-printed-ks\"\n"
                          "diaphragm = \"downward\"\n"
                          "motor.coil_resistance = 0.6\n"
                          "[spring]\npreload = 3000\n"
                          "[lever]\nslider_arm_mm = 170.0\n");
  CHECK(r.params.spring.stiffness == 7e7);
  CHECK(r.params.spring.preload == 3000.0);
  CHECK(r.params.lever.slider_arm == Approx(0.170).epsilon(1e-15));
  CHECK(r.params.motor.coil_resistance == 0.6);
  CHECK(r.params.diaphragm.piston_force_coefficients[1] == 2304.15);
  CHECK(r.origin.at("spring.preload").ends_with("good.toml:5"));
}

TEST_CASE("set assignments apply after the file and report their origin", "[parameter_file]") {
  ParameterBuilder builder;
  builder.AddFile(WriteTemp("set.toml", "spring.preload = 3000\n"));
  builder.AddAssignment("spring.preload=2500");
  builder.AddAssignment("diaphragm=downward");
  const auto r = builder.Resolve();
  CHECK(r.params.spring.preload == 2500.0);
  CHECK(r.diaphragm == "downward");
  CHECK(r.origin.at("spring.preload") == "--set");
}

TEST_CASE("bad parameter files give one message naming file and line and field and range", "[parameter_file]") {
  using Catch::Contains;
  CHECK_THROWS_WITH(FromFile("unknown.toml", "\n[spring]\nstifness = 7e4\n"),
                    Contains("unknown.toml:3") && Contains("spring.stifness") && Contains("did you mean 'spring.stiffness'"));
  CHECK_THROWS_WITH(FromFile("type.toml", "spring.preload = \"big\"\n"),
                    Contains("type.toml:1") && Contains("spring.preload") && Contains("expected a number"));
  CHECK_THROWS_WITH(FromFile("nan.toml", "\n\nspring.preload = nan\n"),
                    Contains("nan.toml:3") && Contains("spring.preload") && Contains("not finite"));
  CHECK_THROWS_WITH(FromFile("inf.toml", "spring.preload = inf\n"), Contains("inf.toml:1") && Contains("not finite"));
  CHECK_THROWS_WITH(FromFile("range.toml", "[spring]\n\nstiffness = -1.0\n"),
                    Contains("range.toml:3") && Contains("spring.stiffness") && Contains("[0, 1e+09] N/m") && Contains("-1"));
  CHECK_THROWS_WITH(FromFile("geometry.toml", "lever.spring_attachment_arm = 0.08\n"),
                    Contains("geometry.toml:1") && Contains("lever.spring_attachment_arm") && Contains("impossible geometry"));
  // The rule broken is the default l0's, against the user's l2: the user's key, line and
  // value as written (in mm) are named, not "(default value)".
  CHECK_THROWS_WITH(FromFile("geometry2.toml", "lever.spring_pivot_distance_mm = 25\n"),
                    Contains("geometry2.toml:1: lever.spring_pivot_distance_mm = 25 mm conflicts with the default "
                             "lever.spring_attachment_arm: impossible geometry") && Contains("l2"));
  CHECK_THROWS_WITH(FromFile("set.toml", "parameter_set = \"papr\"\n"),
                    Contains("set.toml:1") && Contains("parameter_set") && Contains("paper, paper-printed-ks, no-spring"));
  CHECK_THROWS_WITH(FromFile("diaphragm.toml", "diaphragm = 3\n"), Contains("diaphragm.toml:1") && Contains("expected a string"));
  CHECK_THROWS_WITH(FromFile("mm.toml", "spring.preload_mm = 3\n"), Contains("mm.toml:1") && Contains("only lengths"));
  CHECK_THROWS_WITH(FromFile("syntax.toml", "spring.preload = = 3\n"), Contains("syntax.toml:1") && Contains("TOML syntax error"));
  ParameterBuilder missing;
  CHECK_THROWS_WITH(missing.AddFile("/nonexistent/params.toml"), Contains("/nonexistent/params.toml") && Contains("cannot open"));
}

TEST_CASE("bad --set assignments give one message", "[parameter_file]") {
  using Catch::Contains;
  auto resolve = [](const std::string& assignment) {
    ParameterBuilder builder;
    builder.AddAssignment(assignment);
    return builder.Resolve();
  };
  CHECK_THROWS_WITH(resolve("spring.preload"), Contains("expected name=value"));
  CHECK_THROWS_WITH(resolve("spring.preload=abc"), Contains("--set spring.preload") && Contains("not a finite number"));
  CHECK_THROWS_WITH(resolve("spring.preload=nan"), Contains("not a finite number"));
  CHECK_THROWS_WITH(resolve("spring.prelaod=1"), Contains("--set") && Contains("did you mean 'spring.preload'"));
  CHECK_THROWS_WITH(resolve("screw.lead_angle=2"), Contains("--set") && Contains("screw.lead_angle") && Contains("[1e-06, 1.2] rad"));
  CHECK_THROWS_AS(resolve("diaphragm=sideways"), InputError);
}

}  // namespace studies_parameter_file_test
