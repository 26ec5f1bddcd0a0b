// A diaphragm named below the study (a [[simulation]] variant's, an [[optimize]] scenario's or
// section's, a [[quasi_static]] section's `diaphragm = NAME`) keeps every diaphragm.* value the
// user set (studies/io/section_diaphragm.hpp, docs/reliability.md "A named diaphragm keeps the
// values you set"). It used to replace them: a variant with diaphragm = "upward" and
// diaphragm.valid_travel_max = 5e-3 reached 7.66 mm with exit 0. Through the executable: the
// exact exit code, the one message, the disk before and after. Expected ranges are the closed
// form (16) of the defaults at the user's travel, computed here.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "model/diaphragm.hpp"
#include "tests/support/cli_scratch.hpp"

namespace studies_named_diaphragm_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

// Fn (16) of the default (upward) diaphragm's normal-force law at piston travel lp [m], written
// out here: a1 [x - (1 - exp(-a3 x)) / a3] (tanh(g x) / 2 + 1 / 2), x = lp - a2.
double DefaultNormalForce(double travel_m) {
  const clutchopt::DiaphragmParams<double> d;
  const double x = travel_m - d.kiss_point;
  return d.normal_force_stiffness * (x - (1.0 - std::exp(-d.normal_force_curvature * x)) / d.normal_force_curvature) *
         (0.5 * std::tanh(d.gate_gain * x) + 0.5);
}

std::string Nine(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

// The refusal of a 3000 N target with valid_travel_max = 5 mm: the named diaphragm's law at
// the user's travel, not at its own 10 mm (8.5 mm downward).
std::string BeyondReachAt5mm() {
  return "beyond what this diaphragm's normal force reaches within its valid travel; allowed [0, " + Nine(DefaultNormalForce(5e-3)) +
         "] N (Fn (16) at diaphragm.valid_travel_max = 5 mm)";
}

// A [[simulation]] of one 0 -> `target` N step whose variant carries `variant_keys`.
std::string SimulationStudy(const std::string& parameters, const std::string& target, const std::string& variant_keys) {
  return "name = \"named\"\n[parameters]\n" + parameters +
         "\n[[simulation]]\nname = \"s\"\nduration_s = 2\nsetpoint = \"normal_force_N\"\n"
         "steps = [ { time_s = 0.5, value = " + target + " } ]\n"
         "variants = [ { label = \"a\"" + variant_keys + " } ]\n";
}

// An [[optimize]] pid_gains section with one scenario of `scenario_keys` (its check runs
// before any solve).
std::string PidStudy(const std::string& scenario_keys) {
  return "name = \"pid\"\n[[optimize]]\nname = \"gains\"\nproblem = \"pid_gains\"\n"
         "[[optimize.variable]]\nparameter = \"controller.position_gain\"\nlower = 1\nupper = 20\n"
         "[[optimize.scenario]]\n" + scenario_keys;
}

}  // namespace

TEST_CASE("a variant's named diaphragm keeps the user's valid travel: refused as without the name", "[cli][named_diaphragm]") {
  CliScratch scratch;
  REQUIRE(DefaultNormalForce(5e-3) < 3000.0);  // 3000 N lies past 5 mm of the upward law
  REQUIRE(DefaultNormalForce(10e-3) > 3000.0);  // and within its own 10 mm
  WriteTextFile(scratch.work / "named.toml", SimulationStudy("diaphragm.valid_travel_max = 5e-3", "3000", ", diaphragm = \"upward\""));
  WriteTextFile(scratch.work / "plain.toml", SimulationStudy("diaphragm.valid_travel_max = 5e-3", "3000", ""));
  const std::string expected = "clutchopt: error: named.toml:8: simulation[1].steps[1].value: normal_force_N = 3000 (variant 'a'): " +
                               BeyondReachAt5mm() + "\n";
  scratch.CheckRefused("run named.toml --out out", expected);
  // The same refusal, word for word, as the study without the variant's name.
  const std::string plain = expected.substr(0, expected.find("named.toml")) + "plain.toml" + expected.substr(expected.find(":8:"));
  scratch.CheckRefused("run plain.toml --out out", plain);
  // --set and a parameter file are kept alike.
  WriteTextFile(scratch.work / "set.toml", SimulationStudy("", "3000", ", diaphragm = \"downward\""));
  scratch.CheckRefused("run set.toml --set diaphragm.valid_travel_max=5e-3 --out out",
                       Catch::Contains("set.toml:8: simulation[1].steps[1].value: normal_force_N = 3000 (variant 'a'): " +
                                       BeyondReachAt5mm()));
  WriteTextFile(scratch.work / "limit.toml", "diaphragm.valid_travel_max_mm = 5\n");
  WriteTextFile(scratch.work / "file.toml", "parameters_file = \"limit.toml\"\n" + SimulationStudy("", "3000", ", diaphragm = \"upward\""));
  scratch.CheckRefused("run file.toml --out out", Catch::Contains("file.toml:9: simulation[1].steps[1].value: normal_force_N = 3000 "
                                                                 "(variant 'a'): " + BeyondReachAt5mm()));
}

TEST_CASE("a variant's named diaphragm runs its laws with the user's values, and summary.json says so", "[cli][named_diaphragm]") {
  CliScratch scratch;
  // 9 mm is past the downward diaphragm's own 8.5 mm: kept, the run uses it.
  WriteTextFile(scratch.work / "kept.toml", SimulationStudy("diaphragm.valid_travel_max = 9e-3", "1000", ", diaphragm = \"downward\""));
  const CliRun run = scratch.Cli("run kept.toml --out out");
  REQUIRE(run.exit_code == 0);
  const auto summary = nlohmann::json::parse(SlurpFile(scratch.work / "out" / "s" / "summary.json"));
  const auto& used = summary["variants"][0]["diaphragm_parameters"];
  CHECK(used["name"] == "downward");
  CHECK(used["fields"]["diaphragm.valid_travel_max"]["value"].get<double>() == 9e-3);
  CHECK(used["fields"]["diaphragm.valid_travel_max"]["set_by"] == "kept.toml:3");
  // The downward law's coefficient (model/diaphragm.hpp's DownwardDiaphragm), not the upward one.
  CHECK(used["fields"]["diaphragm.piston_force_c1"]["value"].get<double>() == 2304.15);
  CHECK(used["fields"]["diaphragm.piston_force_c1"]["set_by"] == "diaphragm = \"downward\"");
}

TEST_CASE("a named diaphragm with a diaphragm_fit, or with a value its laws cannot take, is refused", "[cli][named_diaphragm]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "fit.json",
                R"({"kind": "fit", "status": "converged", "r_squared": 0.99, "model_diaphragm": {"piston_force_c1": 100.0}})");
  WriteTextFile(scratch.work / "fit.toml", SimulationStudy("diaphragm_fit = \"fit.json\"", "1000", ", diaphragm = \"upward\""));
  scratch.CheckRefused("run fit.toml --out out",
                       "clutchopt: error: fit.toml:9: simulation[1].variants[1].diaphragm = \"upward\": conflicts with the "
                       "study's diaphragm_fit at fit.toml:3 (diaphragm_fit fit.json), which sets diaphragm.piston_force_c1; a "
                       "named diaphragm would replace the fitted laws; allowed: a named diaphragm or a diaphragm_fit, not both "
                       "(remove one of the two)\n");
  // A closed-loop scenario's default diaphragm ("upward") is a name too.
  WriteTextFile(scratch.work / "pid.toml", PidStudy("target_normal_force_N = 1000\n"));
  scratch.CheckRefused("optimize pid.toml --set diaphragm_fit=fit.json --out out",
                       Catch::StartsWith("clutchopt: error: pid.toml:9: optimize[1].scenario[1].diaphragm = \"upward\" (the "
                                         "default): conflicts with the study's diaphragm_fit at --set (diaphragm_fit fit.json)"));
  // The user's kiss point 9 mm lies past the downward diaphragm's valid travel, 8.5 mm.
  WriteTextFile(scratch.work / "kiss.toml", SimulationStudy("diaphragm.kiss_point_mm = 9", "10", ", diaphragm = \"downward\""));
  scratch.CheckRefused("run kiss.toml --out out",
                       "clutchopt: error: kiss.toml:9: simulation[1].variants[1].diaphragm = \"downward\": the downward "
                       "diaphragm with diaphragm.kiss_point set at kiss.toml:3: diaphragm.kiss_point: kiss point 0.009 m must "
                       "be below diaphragm.valid_travel_max = 0.0085 m\n");
}

// The review of 27069c5: the study's own `diaphragm = NAME` with a diaphragm_fit in its
// parameters ran with the fit's laws while summary.json named the diaphragm. Refused as below
// the study, in any of the sources (a study's [parameters], its parameters_file, --params,
// --set), by every command that resolves parameters.
TEST_CASE("a study's or a command's named diaphragm with a diaphragm_fit is refused before any work", "[cli][named_diaphragm]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "fit.json",
                R"({"kind": "fit", "status": "converged", "r_squared": 0.99, "model_diaphragm": {"piston_force_c1": 100.0}})");
  const std::string conflict = "conflicts with the diaphragm_fit at ";
  const std::string tail = " (diaphragm_fit fit.json), which sets diaphragm.piston_force_c1; the fitted laws would replace the named "
                           "diaphragm's; allowed: a named diaphragm or a diaphragm_fit, not both (remove one of the two)\n";
  // Both in [parameters], then the fit in the parameters_file and the name in [parameters].
  WriteTextFile(scratch.work / "both.toml", SimulationStudy("diaphragm = \"downward\"\ndiaphragm_fit = \"fit.json\"", "1000", ""));
  scratch.CheckRefused("run both.toml --out deep/out",
                       "clutchopt: error: both.toml:3: diaphragm = \"downward\": " + conflict + "both.toml:4" + tail);
  WriteTextFile(scratch.work / "fit.toml", "diaphragm_fit = \"fit.json\"\n");
  WriteTextFile(scratch.work / "file.toml", "parameters_file = \"fit.toml\"\n" + SimulationStudy("diaphragm = \"upward\"", "1000", ""));
  scratch.CheckRefused("run file.toml --out deep/out",
                       "clutchopt: error: file.toml:4: diaphragm = \"upward\": " + conflict + "fit.toml:1" + tail);
  WriteTextFile(scratch.work / "plain.toml", SimulationStudy("", "1000", ""));
  scratch.CheckRefused("run plain.toml --set diaphragm_fit=fit.json --set diaphragm=downward --out deep/out",
                       "clutchopt: error: --set: diaphragm = \"downward\": " + conflict + "--set" + tail);
  // Every command taking --params and --set.
  for (const std::string command : {"quasi-static", "params", "surface --x spring.preload=1000:2000:2 --y spring.stiffness=1e4:2e4:2 "
                                    "--out deep/out", "simulate step --out deep/out", "upshift --out deep/out"})
    scratch.CheckRefused(command + " --params fit.toml --set diaphragm=downward",
                         "clutchopt: error: --set: diaphragm = \"downward\": " + conflict + "fit.toml:1" + tail);
  // Either alone is used: the fit's coefficient, and the downward law's (model/diaphragm.hpp).
  const CliRun fitted = scratch.Cli("params --params fit.toml");
  CHECK(fitted.exit_code == 0);
  CHECK(fitted.out.find("fit.toml:1 (diaphragm_fit fit.json)") != std::string::npos);
  const CliRun named = scratch.Cli("params --set diaphragm=downward");
  CHECK(named.exit_code == 0);
  CHECK(named.out.find("2304.15") != std::string::npos);
}

TEST_CASE("optimize scenarios and sections keep the user's valid travel", "[cli][named_diaphragm]") {
  CliScratch scratch;
  // The review's case: `optimize pid` with --set diaphragm.valid_travel_max=5e-3 ran past 5 mm.
  WriteTextFile(scratch.work / "pid.toml", PidStudy("diaphragm = \"upward\"\ntarget_normal_force_N = 3000\n"));
  scratch.CheckRefused("optimize pid.toml --set diaphragm.valid_travel_max=5e-3 --out out",
                       "clutchopt: error: pid.toml:11: optimize[1].scenario[1].target_normal_force_N: 3000 N with the upward "
                       "diaphragm: " + BeyondReachAt5mm() + "\n");
  WriteTextFile(scratch.work / "push.toml", PidStudy("kind = \"disturbance\"\ndiaphragm = \"downward\"\nhold_piston_travel_mm = 6\n"
                                                     "disturbance_force_N = 15\ndisturbance_time_s = 0.2\n"));
  scratch.CheckRefused("optimize push.toml --set diaphragm.valid_travel_max=5e-3 --out out",
                       "clutchopt: error: push.toml:12: optimize[1].scenario[1].hold_piston_travel_mm: 6 mm is outside the "
                       "downward diaphragm's valid travel, where the laws (15), (16) hold; allowed (0, 5] mm\n");
  // The shipped Problem 2 and 3a studies (the review's commands), refused before any solve.
  for (const auto& [study, scenario] : {std::pair{"optimize_pid.toml", "scenario[2]"}, std::pair{"optimize_co_design.toml", "scenario[1]"}}) {
    std::filesystem::copy_file(std::string(CLUTCHOPT_SOURCE_DIR "/studies/") + study, scratch.work / study);
    scratch.CheckRefused(std::string("optimize ") + study + " --set diaphragm.valid_travel_max=5e-3 --out out",
                         Catch::StartsWith("clutchopt: error: " + std::string(study) + ":") &&
                             Catch::EndsWith(": optimize[1]." + std::string(scenario) + ".target_normal_force_N: 3000 N with the upward "
                                             "diaphragm: " + BeyondReachAt5mm() + "\n"));
  }
  // Problem 1 with the section's diaphragm.
  WriteTextFile(scratch.work / "sizing.toml",
                "name = \"sizing\"\n[[optimize]]\nname = \"s\"\ndiaphragm = \"downward\"\ntarget_normal_force_N = 3000\n"
                "[optimize.objective]\nmeasure = \"peak_abs\"\nquantity = \"motor_torque_engaging_Nm\"\nsense = \"minimize\"\n"
                "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 500\nupper = 8000\n");
  scratch.CheckRefused("optimize sizing.toml --set diaphragm.valid_travel_max=5e-3 --out out",
                       "clutchopt: error: sizing.toml:5: optimize[1].target_normal_force_N: 3000 N at the start design: " +
                           BeyondReachAt5mm() + "\n");
}

TEST_CASE("a quasi_static section's named diaphragm is evaluated with the user's valid travel", "[cli][named_diaphragm]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "qs.toml",
                "name = \"qs\"\n[[quasi_static]]\nname = \"p\"\ndiaphragm = \"downward\"\nat = { piston_travel_mm = 6 }\n");
  const CliRun run = scratch.Cli("run qs.toml --set diaphragm.valid_travel_max=5e-3 --out out");
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.err, Catch::Contains("piston travel 6 mm is outside the diaphragm's valid travel [0, 5] mm"));
  const auto summary = nlohmann::json::parse(SlurpFile(scratch.work / "out" / "p" / "summary.json"));
  CHECK(summary["over_travel"]["travel_end_m"].get<double>() == 5e-3);
  CHECK(summary["outputs"]["normal_force_N"].is_null());  // past the user's travel: no law there
  CHECK(summary["parameters"]["fields"]["diaphragm.valid_travel_max"]["value"].get<double>() == 5e-3);
  CHECK(summary["parameters"]["fields"]["diaphragm.piston_force_c1"]["value"].get<double>() == 2304.15);  // downward's law
}

}  // namespace studies_named_diaphragm_test
