// Issue 25, "success on garbage", through the `clutchopt` executable: past the diaphragm's
// valid travel [0, valid_travel_max] its laws (15), (16) are extrapolations, and past the
// lever's physical range (model/lever_range.hpp) the kinematics (14), (17) do not hold.
// Every command and section kind that can reach either refuses the input before any work
// (exit 2, the one message naming the option or FILE:LINE and field with the range, nothing
// written), and a simulated response that leaves the valid travel is no success (exit 3, or a
// failed case). Expected ranges are computed here from the defaults' closed forms.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "model/actuator_params.hpp"
#include "model/diaphragm.hpp"
#include "tests/support/cli_scratch.hpp"
#include "tests/support/printf_text.hpp"

namespace studies_valid_travel_reach_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

// k = rm tan(αb) [m/rad] of the default screw (14), from its two fields.
double DefaultTravelPerRadian() {
  const clutchopt::ActuatorParams<double> p;
  return p.screw.acting_radius * std::tan(p.screw.lead_angle);
}

const std::string kDoeHead = R"(name = "reach"
[[doe]]
name = "cases"
method = "full-factorial"
factors = [ { parameter = "spring.preload", from = 2000.0, to = 3000.0, levels = 2 } ]
target_normal_force_N = 3000.0
)";

// `study` (kDoeHead's factor) with its spring.preload factor replaced by
// diaphragm.normal_force_stiffness from 5e5 to 6e5 N/m (Fn reaches 4033 and 4840 N), run into
// varied/: the reach then varies by case, so each case checks its own.
CliRun RunWithDiaphragmFactor(const CliScratch& scratch, std::string study) {
  const std::string factor = "spring.preload\", from = 2000.0, to = 3000.0";
  study.replace(study.find(factor), factor.size(), "diaphragm.normal_force_stiffness\", from = 5.0e5, to = 6.0e5");
  WriteTextFile(scratch.work / "varied.toml", study);
  return scratch.Cli("run varied.toml --out varied");
}

}  // namespace

TEST_CASE("lever angles, motor angles and travels outside the lever's range are refused", "[cli][garbage][reach]") {
  CliScratch scratch;
  const clutchopt::ActuatorParams<double> p;
  const double tangent = std::tan(1.5);
  const double motor_limit = p.lever.slider_arm * tangent / DefaultTravelPerRadian();
  const double travel_limit = p.lever.piston_arm * tangent;
  scratch.CheckRefused("quasi-static --at lever_angle_rad=1e6",
                       "clutchopt: error: --at lever_angle_rad = 1000000: outside the lever's physical range; allowed [-1.5, 1.5] "
                       "rad (|lever angle| <= 1.5 rad, where the kinematics (14), (17) hold)\n");
  scratch.CheckRefused("quasi-static --at lever_angle_rad=-1.6", Catch::Contains("allowed [-1.5, 1.5] rad"));
  // 1e300 rad of motor angle gave an aid that differed from the one at its own lever angle.
  const CliRun motor = scratch.CheckRefused("quasi-static --at motor_angle_rad=1e300",
                                            Catch::Contains("--at motor_angle_rad = 1e+300: outside the lever's physical range; allowed [" +
                                                            PrintfText("%.6g", -motor_limit).substr(0, 6)));
  CHECK(motor.err.find("through (14) with this lever and screw") != std::string::npos);
  scratch.CheckRefused("quasi-static --at piston_travel_m=1", Catch::Contains("allowed [-" + PrintfText("%.9g", travel_limit) + ", " +
                                                                               PrintfText("%.9g", travel_limit) + "] m"));
  // Inside the range the point is answered (the diaphragm's outputs null past its travel).
  CHECK(scratch.Cli("quasi-static --at lever_angle_rad=1.5").exit_code == 0);
  CHECK(scratch.Cli("quasi-static --at motor_angle_rad=" + PrintfText("%.6f", motor_limit * 0.999)).exit_code == 0);
  // The same rule in a surface's axis and fixed point, in [[quasi_static]] and in [[doe]] `at`.
  scratch.CheckRefused("surface --x lever_angle_rad=0:2:3 --y spring.preload=1000:3000:2 --output aiding_force_N --out s",
                       Catch::Contains("--x lever_angle_rad=0:2:3: lever_angle_rad = 2: outside the lever's physical range; "
                                       "allowed [-1.5, 1.5] rad"));
  scratch.CheckRefused("surface --x spring.stiffness=1e4:3e4:2 --y spring.preload=1000:3000:2 --at motor_angle_rad=-1e5 --out s",
                       Catch::Contains("motor_angle_rad = -100000: outside the lever's physical range"));
  WriteTextFile(scratch.work / "qs.toml", "name = \"qs\"\n[[quasi_static]]\nname = \"far\"\nat = { lever_angle_rad = 3.0 }\n");
  scratch.CheckRefused("run qs.toml --out out", "clutchopt: error: qs.toml:4: quasi_static[1].at: lever_angle_rad = 3: "
                                                "outside the lever's physical range; allowed [-1.5, 1.5] rad (|lever angle| <= 1.5 "
                                                "rad, where the kinematics (14), (17) hold)\n");
  WriteTextFile(scratch.work / "doe.toml", kDoeHead + "outputs = [ \"aiding_force_N\" ]\nat = { lever_angle_rad = 2.0 }\n");
  scratch.CheckRefused("run doe.toml --out out", "clutchopt: error: doe.toml:8: doe[1].at.lever_angle_rad = 2: outside the lever's "
                                                 "physical range; allowed [-1.5, 1.5] rad (|lever angle| <= 1.5 rad, where the "
                                                 "kinematics (14), (17) hold)\n");
}

// The lever angle's range, |θ| <= 1.5 rad, is the same for every design: a [[doe]],
// [[sensitivity]] or [[montecarlo]] that varies the lever was not checked and failed every
// case, exit 3 (issue 25 review, D6). The motor angle's range is l tan θmax / k and the piston
// travel's l1 tan θmax: checked up front unless the study varies that l, l1 or the screw.
TEST_CASE("a lever angle out of range is refused up front also when the lever varies", "[cli][garbage][reach]") {
  CliScratch scratch;
  const std::string lever_factor = "{ parameter = \"lever.slider_arm_mm\", from = 150.0, to = 210.0, levels = 2 }";
  std::string doe = kDoeHead + "outputs = [ \"aiding_force_N\" ]\nat = { lever_angle_rad = 2.0 }\n";
  doe.replace(doe.find("{ parameter = \"spring.preload\""),
              doe.find(" ]\ntarget") - doe.find("{ parameter = \"spring.preload\""), lever_factor);
  WriteTextFile(scratch.work / "doe.toml", doe);
  const std::string range =
      ": outside the lever's physical range; allowed [-1.5, 1.5] rad (|lever angle| <= 1.5 rad, where "
      "the kinematics (14), (17) hold)\n";
  scratch.CheckRefused("run doe.toml --out out", "clutchopt: error: doe.toml:8: doe[1].at.lever_angle_rad = 2" + range);
  WriteTextFile(scratch.work / "local.toml",
                "name = \"s\"\n[[sensitivity]]\nname = \"local\"\nmethod = \"local\"\n"
                "factors = [ { parameter = \"lever.slider_arm\" } ]\n"
                "at = { lever_angle_rad = -1.6 }\noutputs = [\"aiding_force_N\"]\n");
  scratch.CheckRefused("run local.toml --out out",
                       "clutchopt: error: local.toml:6: sensitivity[1].at.lever_angle_rad = -1.6" + range);
  WriteTextFile(scratch.work / "mc.toml",
                "name = \"s\"\n[[montecarlo]]\nname = \"mc\"\nsamples = 8\n"
                "tolerances = [ { parameter = \"lever.piston_arm_mm\", plus_minus = 0.1 } ]\n"
                "at = { lever_angle_rad = 2.0 }\noutputs = [\"aiding_force_N\"]\n");
  scratch.CheckRefused("run mc.toml --out out",
                       "clutchopt: error: mc.toml:6: montecarlo[1].at.lever_angle_rad = 2" + range);
  // A piston travel beyond l1 tan θmax with only the slider arm varied: refused up front too.
  std::string travel = doe;
  travel.replace(travel.find("lever_angle_rad = 2.0"), std::string("lever_angle_rad = 2.0").size(),
                 "piston_travel_mm = 5000");
  WriteTextFile(scratch.work / "travel.toml", travel);
  scratch.CheckRefused(
      "run travel.toml --out out",
      Catch::StartsWith("clutchopt: error: travel.toml:8: doe[1].at.piston_travel_mm = 5000: outside the lever's "
                        "physical range; allowed ["));
  // With the piston arm l1 varied the range differs by case: each case checks its own.
  std::string by_case = travel;
  by_case.replace(by_case.find("lever.slider_arm_mm\", from = 150.0, to = 210.0"),
                  std::string("lever.slider_arm_mm\", from = 150.0, to = 210.0").size(),
                  "lever.piston_arm_mm\", from = 50.0, to = 60.0");
  WriteTextFile(scratch.work / "by_case.toml", by_case);
  const CliRun run = scratch.Cli("run by_case.toml --out by_case --jobs 1 --no-progress");
  CHECK(run.exit_code == 3);  // every case fails: 5 m of piston travel is beyond any of these levers
}

TEST_CASE("a normal and a piston force target in a doe's at are refused by one rule", "[cli][garbage][reach]") {
  CliScratch scratch;
  const clutchopt::ActuatorParams<double> p;
  const double largest_normal = clutchopt::NormalForce(p.diaphragm, p.diaphragm.valid_travel_max);
  REQUIRE(std::floor(largest_normal) == 4235.0);
  WriteTextFile(scratch.work / "normal.toml", kDoeHead + "outputs = [ \"fail_safe_margin_N\" ]\nat = { normal_force_N = 5000.0 }\n");
  scratch.CheckRefused("run normal.toml --out out",
                       "clutchopt: error: normal.toml:8: doe[1].at.normal_force_N = 5000: beyond what this diaphragm's normal force "
                       "reaches within its valid travel; allowed [0, 4235] N (Fn (16) at diaphragm.valid_travel_max = 10 mm)\n");
  WriteTextFile(scratch.work / "piston.toml", kDoeHead + "outputs = [ \"fail_safe_margin_N\" ]\nat = { piston_force_N = 1.0e5 }\n");
  scratch.CheckRefused("run piston.toml --out out",
                       Catch::StartsWith("clutchopt: error: piston.toml:8: doe[1].at.piston_force_N = 100000: beyond what this "
                                         "diaphragm's piston force reaches; allowed [0, "));
  // Reach that varies by case (a diaphragm factor): each case past it fails, naming the travel.
  const CliRun run =
      RunWithDiaphragmFactor(scratch, kDoeHead + "outputs = [ \"fail_safe_margin_N\" ]\nat = { normal_force_N = 4500.0 }\n");
  INFO(run.err);
  CHECK(run.exit_code == 3);
  CHECK(run.err.find("1 of 2 cases failed") != std::string::npos);
  const std::string table = SlurpFile(scratch.work / "varied" / "cases" / "cases.csv");
  CHECK(table.find("at: normal_force_N = 4500: beyond what this diaphragm's normal force reaches within its valid travel; allowed "
                   "[0, 4033.33333] N (Fn (16) at diaphragm.valid_travel_max = 10 mm)") != std::string::npos);
}

TEST_CASE("a closed-loop scenario target beyond reach is refused up front, or fails its case", "[cli][garbage][reach]") {
  CliScratch scratch;
  const std::string scenario = "outputs = [ \"step.t90_s\" ]\nscenarios = [ { name = \"step\", target_normal_force_N = 5000.0, "
                               "duration_s = 0.8 } ]\n";
  WriteTextFile(scratch.work / "doe.toml", kDoeHead + scenario);
  scratch.CheckRefused("run doe.toml --out out",
                       "clutchopt: error: doe.toml:8: doe[1].scenarios[1].target_normal_force_N = 5000 N: beyond what this "
                       "diaphragm's normal force reaches within its valid travel; allowed [0, 4235] N (Fn (16) at "
                       "diaphragm.valid_travel_max = 10 mm)\n");
  WriteTextFile(scratch.work / "sens.toml", "name = \"sens\"\n[[sensitivity]]\nname = \"local\"\nmethod = \"local\"\n"
                                            "factors = [ { parameter = \"spring.preload\" } ]\ntarget_normal_force_N = 3000.0\n" +
                                                scenario);
  scratch.CheckRefused("run sens.toml --out out", Catch::Contains("sensitivity[1].scenarios[1].target_normal_force_N = 5000 N: beyond "
                                                                  "what this diaphragm's normal force reaches"));
  const CliRun run = RunWithDiaphragmFactor(scratch, kDoeHead + scenario);
  CHECK(run.exit_code == 3);
  CHECK(SlurpFile(scratch.work / "varied" / "cases" / "cases.csv")
            .find("scenario step: target_normal_force_N = 5000 N: beyond what this diaphragm's normal force reaches within its "
                  "valid travel; allowed [0, 4840] N") != std::string::npos);
}

// The review of 7c05932: a section's own target_normal_force_N (the end of the over-travel
// figures) beyond reach failed every case with exit 3; scenario targets were refused up front.
TEST_CASE("a section's over-travel target beyond reach is refused up front, or fails its case", "[cli][garbage][reach]") {
  CliScratch scratch;
  std::string doe = kDoeHead + "outputs = [ \"min_fail_safe_margin_N\" ]\n";
  doe.replace(doe.find("target_normal_force_N = 3000.0"), std::string("target_normal_force_N = 3000.0").size(),
              "target_normal_force_N = 5000.0");
  WriteTextFile(scratch.work / "doe.toml", doe);
  scratch.CheckRefused("run doe.toml --out out",
                       "clutchopt: error: doe.toml:6: doe[1].target_normal_force_N = 5000 N: beyond what this diaphragm's "
                       "normal force reaches within its valid travel; allowed [0, 4235] N (Fn (16) at "
                       "diaphragm.valid_travel_max = 10 mm)\n");
  WriteTextFile(scratch.work / "sens.toml", "name = \"sens\"\n[[sensitivity]]\nname = \"local\"\nmethod = \"local\"\n"
                                            "factors = [ { parameter = \"spring.preload\" } ]\ntarget_normal_force_N = 4300.0\n"
                                            "outputs = [ \"min_fail_safe_margin_N\" ]\n");
  scratch.CheckRefused("run sens.toml --out out", Catch::StartsWith("clutchopt: error: sens.toml:6: sensitivity[1].target_normal_force_N "
                                                                    "= 4300 N: beyond what this diaphragm's normal force reaches"));
  // With a diaphragm factor each case checks its own reach: 4500 N is beyond a1 = 5e5 N/m's
  // (4033 N) and within a1 = 6e5 N/m's (4840 N).
  std::string varied = doe;
  varied.replace(varied.find("target_normal_force_N = 5000.0"), std::string("target_normal_force_N = 5000.0").size(),
                 "target_normal_force_N = 4500.0");
  const CliRun run = RunWithDiaphragmFactor(scratch, varied);
  INFO(run.err);
  CHECK(run.exit_code == 3);
  CHECK(run.err.find("1 of 2 cases failed") != std::string::npos);
}

TEST_CASE("simulate refuses set points past the valid travel and fails a response that leaves it", "[cli][garbage][reach]") {
  CliScratch scratch;
  // A longer piston arm carries the step's 36 rad to lp = l1 k 36 / l, past 10 mm.
  const clutchopt::ActuatorParams<double> p;
  const double k = DefaultTravelPerRadian(), arm = 0.079;
  const double travel_mm = arm * k * 36.0 / p.lever.slider_arm * 1e3;
  const double largest_rad = p.lever.slider_arm * 0.010 / (arm * k);
  // The allowed range's end rounded down to 9 digits (7 decimals between 10 and 100 rad), so
  // that the value stated is itself accepted.
  REQUIRE((largest_rad >= 10.0 && largest_rad < 100.0));
  const double largest_at_most = std::floor(largest_rad * 1e7) / 1e7;
  REQUIRE(travel_mm > 10.0);
  scratch.CheckRefused(
      "simulate step --set lever.piston_arm=0.079 --out s",
      "clutchopt: error: simulation step: steps[1].value: motor_angle_rad = 36 (variant 'with spring'): its steady "
      "state, piston travel " +
          PrintfText("%.6g", travel_mm) +
          " mm by (14), (17), lies outside the diaphragm's valid "
          "travel [0, 10] mm, where the laws (15), (16) hold; allowed [0, " +
          PrintfText("%.7f", largest_at_most) +
          "] rad with this lever (lever.piston_arm = 0.079 m, lever.slider_arm = 0.18 m) and screw\n");
  // In a study: a travel set point past the valid travel, at its FILE:LINE.
  const std::string head = "name = \"sim\"\n[[simulation]]\nname = \"hold\"\nduration_s = 2.0\nsample_interval_s = 5e-3\n"
                           "setpoint = \"piston_travel_m\"\n";
  WriteTextFile(scratch.work / "far.toml", head + "steps = [ { time_s = 0.1, value = 10.5e-3 } ]\n");
  scratch.CheckRefused("run far.toml --out out",
                       "clutchopt: error: far.toml:7: simulation[1].steps[1].value: piston_travel_m = 0.0105 (variant 'run'): its "
                       "steady state lies outside the diaphragm's valid travel, where the laws (15), (16) hold; allowed [0, 0.01] m "
                       "(diaphragm.valid_travel_max)\n");
  WriteTextFile(scratch.work / "force.toml", "name = \"sim\"\n[[simulation]]\nname = \"f\"\nduration_s = 1.0\nsetpoint = "
                                             "\"normal_force_N\"\nsteps = [ { time_s = 0.1, value = 5000.0 } ]\n");
  scratch.CheckRefused("run force.toml --out out", Catch::Contains("force.toml:6: simulation[1].steps[1].value: normal_force_N = 5000 "
                                                                   "(variant 'run'): beyond what this diaphragm's normal force"));
  // A set point inside, pushed past the end by a disturbance: the response leaves the valid
  // travel, so the run is no success (exit 3) and writes nothing.
  WriteTextFile(scratch.work / "push.toml", head + "steps = [ { time_s = 0.1, value = 9.9e-3 } ]\n"
                                                   "disturbances = [ { time_s = 1.0, value = 30000.0 } ]\n"
                                                   "end_stops = { upper_motor_angle = 100.0 }\n");
  const auto before = scratch.Snapshot();
  const CliRun push = scratch.Cli("run --no-progress push.toml --out out");
  CHECK(push.exit_code == 3);
  CHECK_THAT(push.err, Catch::StartsWith("clutchopt: error: simulation hold, variant 'run': the trajectory leaves the diaphragm's "
                                         "valid travel at t = 1.005 s: piston travel "));
  CHECK(push.err.find("mm is outside the diaphragm's valid travel [0, 10] mm, where the laws (15), (16) hold (the farthest sample: ") !=
        std::string::npos);
  CHECK(push.err.find("nothing was written") != std::string::npos);
  CHECK(scratch.Snapshot() == before);
  // Without the push the same hold is a success.
  WriteTextFile(scratch.work / "hold.toml", head + "steps = [ { time_s = 0.1, value = 9.9e-3 } ]\n");
  CHECK(scratch.Cli("run hold.toml --out hold").exit_code == 0);
}

TEST_CASE("upshift refuses a clamp force beyond the diaphragm's reach", "[cli][garbage][reach]") {
  CliScratch scratch;
  scratch.CheckRefused("upshift --shift-set shift.clamp_force=9000 --out u",
                       "clutchopt: error: --shift-set shift.clamp_force = 9000 N: beyond what this diaphragm's normal force reaches "
                       "within its valid travel; allowed [0, 4235] N (Fn (16) at diaphragm.valid_travel_max = 10 mm) (both clutches "
                       "use the actuator of the parameter set)\n");
  // The default 3000 N beyond a softer clamp's reach (a1 = 2e5 N/m: 1613 N at 10 mm) names the default.
  scratch.CheckRefused("upshift --set diaphragm.normal_force_stiffness=2e5 --out u",
                       Catch::StartsWith("clutchopt: error: clutchopt upshift: shift.clamp_force = 3000 N (the default): beyond what "
                                         "this diaphragm's normal force reaches"));
  WriteTextFile(scratch.work / "up.toml", "name = \"up\"\n[[upshift]]\nname = \"u\"\nshift = { clamp_force = 9000.0 }\n");
  scratch.CheckRefused("run up.toml --out out", Catch::StartsWith("clutchopt: error: up.toml:4: upshift[1].shift.clamp_force = 9000 N: "
                                                                  "beyond what this diaphragm's normal force reaches"));
}

TEST_CASE("an optimize closed-loop target beyond reach is refused before any evaluation", "[cli][garbage][reach]") {
  CliScratch scratch;
  const std::string study = R"(name = "pid"
[[optimize]]
name = "pid"
problem = "pid_gains"
[[optimize.variable]]
parameter = "controller.position_gain"
lower = 0.1
upper = 10.0
[[optimize.scenario]]
diaphragm = "downward"
target_normal_force_N = 4900.0
)";
  WriteTextFile(scratch.work / "pid.toml", study);
  scratch.CheckRefused("run pid.toml --out out",
                       Catch::StartsWith("clutchopt: error: pid.toml:11: optimize[1].scenario[1].target_normal_force_N: 4900 N with "
                                         "the downward diaphragm: beyond what this diaphragm's normal force reaches within its "
                                         "valid travel; allowed [0, "));
  std::string hold = study;
  hold.replace(hold.find("target_normal_force_N = 4900.0"), std::string("target_normal_force_N = 4900.0").size(),
               "kind = \"disturbance\"\nhold_piston_travel_mm = 9.0");
  WriteTextFile(scratch.work / "hold.toml", hold);
  scratch.CheckRefused("run hold.toml --out out",
                       Catch::StartsWith("clutchopt: error: hold.toml:12: optimize[1].scenario[1].hold_piston_travel_mm: 9 mm is "
                                         "outside the downward diaphragm's valid travel, where the laws (15), (16) hold; allowed (0, "));
  std::string co_design = study;
  co_design.replace(co_design.find("problem = \"pid_gains\""), std::string("problem = \"pid_gains\"").size(), "problem = \"co_design\"");
  WriteTextFile(scratch.work / "co.toml", co_design);
  scratch.CheckRefused("run co.toml --out out", Catch::Contains("optimize[1].scenario[1].target_normal_force_N: 4900 N with the "
                                                                "downward diaphragm: beyond"));
}

// The review of 27069c5: [[pareto]] (the quasi-static front) and [[optimum_surface]] did not
// apply the rule to target_normal_force_N: with valid_travel_max = 5 mm (the upward diaphragm
// then reaches 1610.0065 N) the shipped studies reported their 3000 N designs with exit 0,
// and a 9000 N target (beyond the 4235 N of the full 10 mm) ran. Each is refused now while
// the study is read, at the key, before the output folder's parents or the case database.
TEST_CASE("pareto and optimum_surface refuse a target beyond the diaphragm's reach before any work", "[cli][garbage][reach]") {
  CliScratch scratch;
  const clutchopt::ActuatorParams<double> p;
  REQUIRE(std::floor(clutchopt::NormalForce(p.diaphragm, 5e-3) * 1e4) == 16100065.0);  // the stated 1610.0065 N
  const std::string at_5mm = "beyond what this diaphragm's normal force reaches within its valid travel; allowed [0, 1610.0065] N "
                             "(Fn (16) at diaphragm.valid_travel_max = 5 mm)\n";
  const std::string at_10mm = "beyond what this diaphragm's normal force reaches within its valid travel; allowed [0, 4235] N "
                              "(Fn (16) at diaphragm.valid_travel_max = 10 mm)\n";
  // The shipped studies as they are, and with every 3000 N target raised to 9000 N.
  for (const char* study : {"pareto_torque_margin", "surface_of_optima"}) {
    std::string text = SlurpFile(std::string(CLUTCHOPT_SOURCE_DIR "/studies/") + study + ".toml");
    WriteTextFile(scratch.work / (std::string(study) + ".toml"), text);
    for (std::size_t at = text.find("target_normal_force_N = 3000.0"); at != std::string::npos;
         at = text.find("target_normal_force_N = 3000.0", at))
      text.replace(at, std::string("target_normal_force_N = 3000.0").size(), "target_normal_force_N = 9000.0");
    WriteTextFile(scratch.work / (std::string(study) + "_9000.toml"), text);
  }
  scratch.CheckRefused("run pareto_torque_margin.toml --set diaphragm.valid_travel_max=5e-3 --out deep/out",
                       "clutchopt: error: pareto_torque_margin.toml:16: pareto[1].target_normal_force_N: 3000 N: " + at_5mm);
  scratch.CheckRefused("run pareto_torque_margin_9000.toml --out deep/out",
                       "clutchopt: error: pareto_torque_margin_9000.toml:16: pareto[1].target_normal_force_N: 9000 N: " + at_10mm);
  scratch.CheckRefused("run surface_of_optima.toml --set diaphragm.valid_travel_max=5e-3 --out deep/out",
                       "clutchopt: error: surface_of_optima.toml:21: optimum_surface[1].target_normal_force_N: 3000 N: " + at_5mm);
  scratch.CheckRefused("run surface_of_optima_9000.toml --out deep/out",
                       "clutchopt: error: surface_of_optima_9000.toml:21: optimum_surface[1].target_normal_force_N: 9000 N: " +
                           at_10mm);
  // The second [[pareto]] (downward, 8.5 mm of its own) alone: its section's diaphragm, the
  // user's 5 mm kept on it (studies/io/section_diaphragm.hpp).
  std::string downward = SlurpFile(scratch.work / "pareto_torque_margin.toml");
  downward.erase(downward.find("[[pareto]]"), downward.find("[[pareto]]", downward.find("[[pareto]]") + 1) - downward.find("[[pareto]]"));
  WriteTextFile(scratch.work / "downward.toml", downward);
  scratch.CheckRefused("run downward.toml --set diaphragm.valid_travel_max=5e-3 --out deep/out",
                       Catch::StartsWith("clutchopt: error: downward.toml:16: pareto[1].target_normal_force_N: 3000 N: beyond what "
                                         "this diaphragm's normal force reaches within its valid travel; allowed [0, ") &&
                           Catch::EndsWith("] N (Fn (16) at diaphragm.valid_travel_max = 5 mm)\n"));
  // A target axis: the corner cell beyond reach, named by both axes as written.
  std::string axis = SlurpFile(scratch.work / "surface_of_optima.toml");
  axis.erase(axis.find("target_normal_force_N = 3000.0"), std::string("target_normal_force_N = 3000.0\n").size());
  const std::string x_axis = "x = { axis = \"constraint.stroke\", from = 12.0, to = 48.0, points = 19 }";
  axis.replace(axis.find(x_axis), x_axis.size(), "x = { axis = \"target_normal_force_N\", from = 1000.0, to = 9000.0, points = 3 }");
  WriteTextFile(scratch.work / "axis.toml", axis);
  scratch.CheckRefused("run axis.toml --out deep/out",
                       "clutchopt: error: axis.toml:17: optimum_surface[1]: the cell at target_normal_force_N = 9000, "
                       "constraint.preload_deflection = 0.002 cannot be built: target_normal_force_N: 9000 N: " + at_10mm);
}

}  // namespace studies_valid_travel_reach_test
