// A bad input in a later section of a study is refused before the first case of any section
// and before the output folder exists (review of 27069c5: a [[surface]] axis past the valid
// travel after a [[doe]] exited 2 after the doe's cases ran, leaving the parents of --out and
// the case database). Through the executable: exit 2, the one message naming FILE:LINE of the
// key, the value as written (mm for piston_travel_mm) and the allowed range, and the disk
// before and after (CliScratch::CheckRefused: no --out, no parents, no .NAME.cases). Then a
// piston_travel_mm axis or `at` recorded in mm in every product. Expected values from the
// defaults' closed forms (lp = l1 tan θ, (17); valid_travel_max).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "model/actuator_params.hpp"
#include "tests/support/cli_scratch.hpp"
#include "tests/support/printf_text.hpp"

namespace studies_later_section_refusals_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

// An upper end as the messages state it: 9 digits, rounded down when %.9g rounds up.
std::string AtMost(double largest) {
  std::string text = PrintfText("%.9g", largest);
  if (std::strtod(text.c_str(), nullptr) > largest) text = PrintfText("%.9g", largest - std::fabs(largest) * 1e-9);
  return text;
}

// A [[doe]] of two cases (lines 1-6) before the section under test (from line 7 on).
std::string AfterDoe(const std::string& section) {
  return "name = \"later\"\n[[doe]]\nname = \"cases\"\nmethod = \"full-factorial\"\n"
         "factors = [ { parameter = \"spring.preload\", from = 2000.0, to = 3000.0, levels = 2 } ]\n"
         "outputs = [\"aiding_force_N\"]\n" + section;
}

// A [[surface]] (lines 7-11) of normal_force_N over `x` (line 10) and spring.stiffness.
std::string SurfaceAfterDoe(const std::string& x) {
  return AfterDoe("[[surface]]\nname = \"map\"\noutput = \"normal_force_N\"\nx = " + x +
                  "\ny = { variable = \"spring.stiffness\", from = 5000.0, to = 6000.0, points = 3 }\n");
}

const double kValidTravelMm = clutchopt::ActuatorParams<double>{}.diaphragm.valid_travel_max * 1e3;

}  // namespace

TEST_CASE("a surface axis past the valid travel after a doe is refused before the doe runs", "[cli][reliability][later_section]") {
  CliScratch scratch;
  // 0 to 30 mm in 5 points: 0, 7.5, 15, ...; 15 mm is the first past the 10 mm of the default diaphragm.
  WriteTextFile(scratch.work / "later.toml", SurfaceAfterDoe("{ variable = \"piston_travel_mm\", from = 0.0, to = 30.0, points = 5 }"));
  const std::string valid = PrintfText("%g", kValidTravelMm);
  scratch.CheckRefused("run later.toml --out deep/er/out",
                       "clutchopt: error: later.toml:10: surface[1].x.to: grid point piston_travel_mm = 15, spring.stiffness = 5000: "
                       "the piston travel 15 mm is outside the diaphragm's valid travel [0, " + valid + "] mm, where the laws (15), "
                       "(16) hold, and normal_force_N needs them; allowed piston_travel_mm in [0, " + valid +
                       "] mm there (or an output of the lever or the spring)\n");
  // The first grid value itself outside: named at `from`.
  WriteTextFile(scratch.work / "below.toml", SurfaceAfterDoe("{ variable = \"piston_travel_mm\", from = -1.0, to = 5.0, points = 3 }"));
  scratch.CheckRefused("run below.toml --out out", Catch::StartsWith("clutchopt: error: below.toml:10: surface[1].x.from: grid point "
                                                                     "piston_travel_mm = -1, spring.stiffness = 5000: the piston travel -1 mm"));
  // `clutchopt surface` alike, before its --out exists.
  scratch.CheckRefused("surface --x piston_travel_mm=0:30:5 --y spring.stiffness=5000:6000:3 --output normal_force_N --out deep/map",
                       Catch::StartsWith("clutchopt: error: --x piston_travel_mm=0:30:5: grid point piston_travel_mm = 15, "
                                         "spring.stiffness = 5000: the piston travel 15 mm is outside"));
}

TEST_CASE("a refused grid point shows its values as a person reads them, with the allowed angles", "[cli][reliability][later_section]") {
  CliScratch scratch;
  const clutchopt::ActuatorParams<double> p;
  // lever_angle_rad 0 to 1 in 4 points: 1/3 is the first whose travel l1 tan θ passes the valid travel.
  const double l1 = p.lever.piston_arm, end = p.diaphragm.valid_travel_max;
  REQUIRE(l1 * std::tan(1.0 / 3.0) > end);
  REQUIRE(l1 * std::tan(0.0) <= end);
  scratch.CheckRefused("surface --x lever_angle_rad=0:1:4 --y spring.preload=1000:3000:2 --output fail_safe_margin_N --out m",
                       "clutchopt: error: --x lever_angle_rad=0:1:4: grid point lever_angle_rad = 0.3333333333333333, spring.preload = "
                       "1000: the piston travel " + PrintfText("%.6g", l1 * std::tan(1.0 / 3.0) * 1e3) +
                       " mm is outside the diaphragm's valid travel [0, " + PrintfText("%g", kValidTravelMm) + "] mm, where the laws "
                       "(15), (16) hold, and fail_safe_margin_N needs them; allowed lever_angle_rad in [0, " +
                       AtMost(std::atan(end / l1)) + "] rad there (or an output of the lever or the spring)\n");
}

TEST_CASE("a surface cell with impossible geometry after a doe is refused at its axis key", "[cli][reliability][later_section]") {
  CliScratch scratch;
  // l0 / l2 from 0.5 to 1.2 in 3 points: 0.85 is fine, 1.2 gives l0 >= l2.
  WriteTextFile(scratch.work / "geometry.toml",
                AfterDoe("[[surface]]\nname = \"map\"\noutput = \"aiding_force_N\"\n"
                         "x = { variable = \"spring.preload\", from = 1000.0, to = 2000.0, points = 2 }\n"
                         "y = { variable = \"lever.l0_over_l2\", from = 0.5, to = 1.2, points = 3 }\n"));
  scratch.CheckRefused("run geometry.toml --out out",
                       Catch::StartsWith("clutchopt: error: geometry.toml:11: surface[1].y.to: grid point spring.preload = 1000, "
                                         "lever.l0_over_l2 = 1.2 at motor_angle_rad = 36 gives invalid parameters: "
                                         "lever.spring_attachment_arm: impossible geometry"));
}

TEST_CASE("what a later optimize, simulation or fit section refuses is refused before the first case", "[cli][reliability][later_section]") {
  CliScratch scratch;
  // A calibration whose start cannot reach 90 % of the step within 50 ms: its problem refuses it.
  WriteTextFile(scratch.work / "calibration.toml",
                AfterDoe("[[optimize]]\nname = \"cal\"\nproblem = \"calibration\"\nsolvers = [\"slsqp\"]\nmax_evaluations = 10\n"
                         "motor_angle_step_rad = 36.0\nstep_time_s = 0.01\nduration_s = 0.05\nrk4_step_s = 1e-4\n"
                         "sample_interval_s = 1e-3\nresponse_fraction = 0.9\n[[optimize.variable]]\n"
                         "parameter = \"motor.back_emf_constant\"\nlower = 0.02\nupper = 0.3\n[[optimize.scenario]]\n"
                         "diaphragm = \"upward\"\nwith_spring = true\nresponse_time_ms = 160.0\n"));
  scratch.CheckRefused("run calibration.toml --out deep/out",
                       "clutchopt: error: calibration.toml:7: optimize[1]: the start parameters do not reach the response "
                       "fraction within duration_s\n");
  // A design the dynamics refuse (Painleve's paradox: mu_sk = 1 > tan(alpha_b), a heavy lever).
  WriteTextFile(scratch.work / "simulation.toml", AfterDoe("[[simulation]]\nname = \"sim\"\nduration_s = 0.1\n"));
  scratch.CheckRefused("run simulation.toml --set screw.static_friction=1 --set screw.kinetic_friction=1 --set lever.inertia=0.9 "
                       "--out deep/out",
                       Catch::StartsWith("clutchopt: error: simulation.toml:7: simulation[1]: variant 'run': lever.inertia: "
                                         "Painleve's paradox of Coulomb friction"));
  // Three points cannot carry a degree-5 polynomial (5 free parameters without intercept).
  WriteTextFile(scratch.root / "few.csv", "travel_mm,force_N\n0,0\n1,100\n2,300\n");
  WriteTextFile(scratch.work / "fit.toml", AfterDoe("[[fit]]\nname = \"f\"\ndata = \"" + (scratch.root / "few.csv").string() +
                                                    "\"\nmodel = \"poly\"\ndegree = 5\n"));
  scratch.CheckRefused("run fit.toml --out deep/out",
                       "clutchopt: error: fit.toml:9: fit[1].data: " + (scratch.root / "few.csv").string() +
                           ": 3 data points for the 5 free parameters of the polynomial degree 5 without intercept fit; need more "
                           "points than parameters\n");
}

TEST_CASE("a surface axis or at in piston_travel_mm is recorded in mm in every product", "[cli][later_section][operating_keys]") {
  CliScratch scratch;
  for (const auto& [name, x] : {std::pair<std::string, std::string>{"mm", "piston_travel_mm\", from = 0.0, to = 9.0"},
                                {"m", "piston_travel_m\", from = 0.0, to = 0.009"}}) {
    WriteTextFile(scratch.work / (name + ".toml"), SurfaceAfterDoe("{ variable = \"" + x + ", points = 5 }"));
    REQUIRE(scratch.Cli("run " + name + ".toml --out " + name).exit_code == 0);
  }
  // surface.csv: the column as written and the grid in mm; the output as in the m run.
  const std::string mm_csv = SlurpFile(scratch.work / "mm" / "map" / "surface.csv");
  const std::string m_csv = SlurpFile(scratch.work / "m" / "map" / "surface.csv");
  CHECK(mm_csv.rfind("piston_travel_mm,spring.stiffness_N_m,normal_force_N\n0,5000,", 0) == 0);
  CHECK(m_csv.rfind("piston_travel_m,spring.stiffness_N_m,normal_force_N\n0,5000,", 0) == 0);
  std::set<std::string> travels;  // the first column of every row
  std::istringstream rows(mm_csv.substr(mm_csv.find('\n') + 1));
  for (std::string row; std::getline(rows, row);)
    if (!row.empty()) travels.insert(row.substr(0, row.find(',')));
  CHECK(travels == std::set<std::string>{"0", "2.25", "4.5", "6.75", "9"});
  const auto mm = nlohmann::json::parse(SlurpFile(scratch.work / "mm" / "map" / "summary.json"));
  const auto m = nlohmann::json::parse(SlurpFile(scratch.work / "m" / "map" / "summary.json"));
  CHECK(mm["x"]["variable"] == "piston_travel_mm");
  CHECK(mm["x"]["column"] == "piston_travel_mm");
  CHECK(mm["x"]["from"].get<double>() == 0.0);
  CHECK(mm["x"]["to"].get<double>() == 9.0);
  CHECK(mm["maximum"]["piston_travel_mm"].get<double>() == 9.0);
  CHECK(mm["maximum"]["normal_force_N"].get<double>() == Approx(m["maximum"]["normal_force_N"].get<double>()).epsilon(1e-12));
  CHECK(m["x"]["variable"] == "piston_travel_m");
  CHECK(m["maximum"]["piston_travel_m"].get<double>() == 0.009);
  const std::string plot = SlurpFile(scratch.work / "mm" / "map" / "surface.gp");
  CHECK(plot.find("set xlabel \"piston_travel_mm\" noenhanced\n") != std::string::npos);
  CHECK(plot.find("set xrange [0:9]\n") != std::string::npos);
  CHECK(plot.find("piston_travel_m\"") == std::string::npos);
  // The fixed point of a surface and a doe's at, as written.
  WriteTextFile(scratch.work / "at.toml",
                AfterDoe("at = { piston_travel_mm = 5.0 }\n[[surface]]\nname = \"map\"\noutput = \"aiding_force_N\"\n"
                         "x = { variable = \"spring.preload\", from = 1000.0, to = 2000.0, points = 2 }\n"
                         "y = { variable = \"spring.stiffness\", from = 5000.0, to = 6000.0, points = 2 }\n"
                         "at = { piston_travel_mm = 2.5 }\n"));
  REQUIRE(scratch.Cli("run at.toml --out at").exit_code == 0);
  const auto surface = nlohmann::json::parse(SlurpFile(scratch.work / "at" / "map" / "summary.json"));
  CHECK(surface["fixed_operating_point"] == nlohmann::json({{"piston_travel_mm", 2.5}}));
  const auto doe = nlohmann::json::parse(SlurpFile(scratch.work / "at" / "cases" / "summary.json"));
  CHECK(doe["design"]["operating_point"] == nlohmann::json({{"piston_travel_mm", 5.0}}));
}

TEST_CASE("an operating point of -0 reads 0", "[cli][operating_keys]") {
  CliScratch scratch;
  const CliRun run = scratch.Cli("quasi-static --at piston_travel_mm=-0");
  REQUIRE(run.exit_code == 0);
  const auto result = nlohmann::json::parse(run.out);
  CHECK(result["operating_point"] == nlohmann::json({{"piston_travel_mm", 0.0}}));
  CHECK_FALSE(std::signbit(result["operating_point"]["piston_travel_mm"].get<double>()));
  CHECK(run.out.find("-0.0,") == std::string::npos);  // no output of exactly -0 either
  CHECK(run.out.find("-0.0\n") == std::string::npos);
}

}  // namespace studies_later_section_refusals_test
