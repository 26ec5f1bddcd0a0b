// One table of operating-point keys (kOperatingKeys, model/quasi_static.hpp) accepted alike by
// `quasi-static --at`, [[quasi_static]] and [[doe]] `at`, [[surface]] and `surface --x/--at`;
// a key in mm answered in mm as written; a surface axis also as a length's NAME_mm, as --set
// takes it; a surface's POINTS a whole number in decimal digits. Through the executable: exit
// code, the one message, the disk before and after. Ranges are the defaults' closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "model/actuator_params.hpp"
#include "tests/support/cli_scratch.hpp"

namespace studies_operating_keys_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

std::string Nine(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

// The lever's piston-travel range in mm, l1 tan(1.5 rad) by (17), and its message.
std::string TravelRangeInMm() {
  const clutchopt::ActuatorParams<double> p;
  const double limit_mm = p.lever.piston_arm * std::tan(1.5) * 1e3;
  char arm[40];
  std::snprintf(arm, sizeof arm, "%g", p.lever.piston_arm * 1e3);
  return "outside the lever's physical range; allowed [" + Nine(-limit_mm) + ", " + Nine(limit_mm) +
         "] mm (|lever angle| <= 1.5 rad through (17) with lever.piston_arm = " + arm + " mm)";
}

const std::string kKeyList =
    "motor_angle_rad, lever_angle_rad, piston_travel_m, piston_travel_mm, normal_force_N or piston_force_N";

std::string DoeStudy(const std::string& at) {
  return "name = \"d\"\n[[doe]]\nname = \"cases\"\nmethod = \"full-factorial\"\n"
         "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 3000.0, levels = 2 } ]\n"
         "outputs = [\"aiding_force_N\", \"motor_torque_engaging_Nm\"]\nat = { " + at + " }\n";
}

}  // namespace

TEST_CASE("quasi-static --at piston_travel_mm answers in mm as written", "[cli][operating_keys]") {
  CliScratch scratch;
  scratch.CheckRefused("quasi-static --at piston_travel_mm=5000",
                       "clutchopt: error: --at piston_travel_mm = 5000: " + TravelRangeInMm() + "\n");
  const CliRun run = scratch.Cli("quasi-static --at piston_travel_mm=9");
  REQUIRE(run.exit_code == 0);
  const auto result = nlohmann::json::parse(run.out);
  CHECK(result["operating_point"] == nlohmann::json{{"piston_travel_mm", 9}});
  CHECK(result["outputs"]["piston_travel_m"].get<double>() == Approx(9e-3).epsilon(1e-12));
  // The same point as in m.
  const auto in_m = nlohmann::json::parse(scratch.Cli("quasi-static --at piston_travel_m=0.009").out);
  CHECK(result["outputs"]["normal_force_N"].get<double>() == Approx(in_m["outputs"]["normal_force_N"].get<double>()).epsilon(1e-12));
  scratch.CheckRefused("quasi-static --at piston_travel_cm=1",
                       "clutchopt: error: --at unknown operating variable 'piston_travel_cm'; expected " + kKeyList + "\n");
  // [[quasi_static]] answers as written too.
  WriteTextFile(scratch.work / "qs.toml", "name = \"qs\"\n[[quasi_static]]\nname = \"p\"\nat = { piston_travel_mm = 5000 }\n");
  scratch.CheckRefused("run qs.toml --out out", "clutchopt: error: qs.toml:4: quasi_static[1].at: piston_travel_mm = 5000: " +
                                                    TravelRangeInMm() + "\n");
}

TEST_CASE("a [[doe]] at takes every operating key, piston_travel_mm in mm", "[cli][operating_keys]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "mm.toml", DoeStudy("piston_travel_mm = 5"));
  WriteTextFile(scratch.work / "m.toml", DoeStudy("piston_travel_m = 0.005"));
  REQUIRE(scratch.Cli("run mm.toml --out mm").exit_code == 0);
  REQUIRE(scratch.Cli("run m.toml --out m").exit_code == 0);
  CHECK(SlurpFile(scratch.work / "mm" / "cases" / "cases.csv") == SlurpFile(scratch.work / "m" / "cases" / "cases.csv"));
  CHECK_FALSE(SlurpFile(scratch.work / "mm" / "cases" / "cases.csv").empty());
  WriteTextFile(scratch.work / "far.toml", DoeStudy("piston_travel_mm = 5000"));
  scratch.CheckRefused("run far.toml --out out", "clutchopt: error: far.toml:7: doe[1].at.piston_travel_mm = 5000: " + TravelRangeInMm() + "\n");
  WriteTextFile(scratch.work / "bad.toml", DoeStudy("travel_mm = 5"));
  scratch.CheckRefused("run bad.toml --out out", "clutchopt: error: bad.toml:7: doe[1].at.travel_mm: unknown operating variable "
                                                 "'travel_mm'; expected " + kKeyList + "\n");
}

TEST_CASE("a surface axis takes piston_travel_mm and a length's NAME_mm as --set does", "[cli][operating_keys]") {
  CliScratch scratch;
  const std::string y = " --y spring.preload=1000:3000:2 --output aiding_force_N";
  REQUIRE(scratch.Cli("surface --x piston_travel_mm=0:5:3" + y + " --out mm").exit_code == 0);
  REQUIRE(scratch.Cli("surface --x piston_travel_m=0:0.005:3" + y + " --out m").exit_code == 0);
  // The same grid and outputs; the mm axis recorded as written: its column and values in mm.
  std::string in_mm = SlurpFile(scratch.work / "m" / "surface.csv");
  for (const auto& [m, mm] : {std::pair<std::string, std::string>{"piston_travel_m,", "piston_travel_mm,"}, {"\n0.0025,", "\n2.5,"},
                              {"\n0.005,", "\n5,"}})
    for (auto at = in_mm.find(m); at != std::string::npos; at = in_mm.find(m, at + mm.size())) in_mm.replace(at, m.size(), mm);
  CHECK(SlurpFile(scratch.work / "mm" / "surface.csv") == in_mm);
  CHECK(in_mm.rfind("piston_travel_mm,spring.preload_N,aiding_force_N\n0,1000,", 0) == 0);
  REQUIRE(scratch.Cli("surface --x lever.slider_arm_mm=100:200:3" + y + " --out arm_mm").exit_code == 0);
  REQUIRE(scratch.Cli("surface --x lever.slider_arm=0.1:0.2:3" + y + " --out arm_m").exit_code == 0);
  CHECK(SlurpFile(scratch.work / "arm_mm" / "surface.csv") == SlurpFile(scratch.work / "arm_m" / "surface.csv"));
  // An axis in mm is refused in mm as written, its cell's NAME_mm value too.
  scratch.CheckRefused("surface --x piston_travel_mm=0:5000:3" + y + " --out out",
                       "clutchopt: error: --x piston_travel_mm=0:5000:3: piston_travel_mm = 5000: " + TravelRangeInMm() + "\n");
  scratch.CheckRefused("surface --x lever.slider_arm_mm=1:2:3" + y + " --out out",
                       Catch::StartsWith("clutchopt: error: --at motor_angle_rad=36: motor_angle_rad = 36 (at lever.slider_arm_mm "
                                         "= 1): outside the lever's physical range; allowed ["));
  // The ends of a NAME_mm axis are checked in mm, against the parameter's own range.
  clutchopt::FieldInfo info{};
  clutchopt::ActuatorParams<double> probe;
  REQUIRE(clutchopt::FindField(probe, "lever.slider_arm", &info));
  char range[80];
  std::snprintf(range, sizeof range, "[%g, %g] mm", info.lower * 1e3, info.upper * 1e3);
  scratch.CheckRefused("surface --x lever.slider_arm_mm=100:1e9:3" + y + " --out out",
                       Catch::StartsWith("clutchopt: error: --x lever.slider_arm_mm=100:1e9:3: TO 1000000000: allowed ") &&
                           Catch::Contains(std::string(range)));
  // A _mm name of what is not a length, and an unknown name, list what is accepted.
  scratch.CheckRefused("surface --x spring.preload_mm=1:2:3 --y lever_angle_rad=0:0.5:2 --out out",
                       Catch::Contains("x.variable: unknown variable 'spring.preload_mm'; expected an operating variable (" +
                                       kKeyList + "), lever.l1_over_l2, lever.l0_over_l2 or a parameter name, a length also as "
                                       "NAME_mm in mm (clutchopt params)"));
  // [[surface]] and its `at` alike.
  WriteTextFile(scratch.work / "s.toml",
                "name = \"s\"\n[[surface]]\nname = \"a\"\noutput = \"aiding_force_N\"\n"
                "x = { variable = \"piston_travel_mm\", from = 0.0, to = 5.0, points = 3 }\n"
                "y = { variable = \"lever.slider_arm_mm\", from = 100.0, to = 200.0, points = 2 }\n");
  CHECK(scratch.Cli("run s.toml --out s").exit_code == 0);
  REQUIRE(scratch.Cli("surface --x spring.stiffness=1e4:3e4:2" + y.substr(0, y.find(" --output")) +
                      " --output aiding_force_N --at piston_travel_mm=2 --out at_mm")
              .exit_code == 0);
  REQUIRE(scratch.Cli("surface --x spring.stiffness=1e4:3e4:2" + y.substr(0, y.find(" --output")) +
                      " --output aiding_force_N --at piston_travel_m=0.002 --out at_m")
              .exit_code == 0);
  CHECK(SlurpFile(scratch.work / "at_mm" / "surface.csv") == SlurpFile(scratch.work / "at_m" / "surface.csv"));
}

TEST_CASE("a surface's POINTS is a whole number in decimal digits", "[cli][operating_keys]") {
  CliScratch scratch;
  for (const std::string points : {"3.0", "3e0", "+3", "0x3", " 3"}) {
    INFO(points);
    const std::string axis = "lever_angle_rad=0:0.3:" + points;
    scratch.CheckRefused("surface --x '" + axis + "' --y spring.preload=1000:3000:2 --out out",
                         "clutchopt: error: --x " + axis + ": POINTS '" + points + "' is not a whole number in decimal digits; "
                         "allowed a whole number in [2, 100000], in decimal digits\n");
  }
  CHECK(scratch.Cli("surface --x lever_angle_rad=0:0.3:3 --y spring.preload=1000:3000:2 --out ok").exit_code == 0);
}

}  // namespace studies_operating_keys_test
