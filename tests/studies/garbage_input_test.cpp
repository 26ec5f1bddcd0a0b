// Issue 25 through the `clutchopt` executable, "success on garbage": no numeric option or
// study-file integer is read as hexadecimal or octal; a force target below 0 N is refused
// instead of answered at 0 N; an infeasible optimum and a fit that did not converge exit 3
// whichever command ran them; a failed write of the standard output is not a success.
// And "unbounded work" on data files: a pipe, a device or a folder as the CSV is refused
// before anything is read or created, and so is an over-long line, with a short excerpt.
// Each refusal: the exact exit code, the one message, and the scratch folder unchanged.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/small_studies.hpp"

namespace studies_garbage_input_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt::testing;  // CliRun, CliScratch, SlurpFile, WriteTextFile

namespace {

const std::vector<std::string> kSubcommands = {"params", "quasi-static", "surface", "run",
                                                "upshift", "simulate", "optimize", "fit"};

// The options of `clutchopt SUBCOMMAND --help` whose type is INT, UINT or FLOAT: read from
// the help text, so an option added later is covered without editing this test.
std::vector<std::string> NumericOptions(const CliScratch& scratch, const std::string& subcommand) {
  const CliRun help = scratch.Cli(subcommand + " --help");
  REQUIRE(help.exit_code == 0);
  // CLI11's option lines: "  -j,--jobs INT  text" or "  --rtol FLOAT=1e-08  text".
  std::vector<std::string> options;
  std::istringstream text(help.out);
  for (std::string row; std::getline(text, row);) {
    std::istringstream words(row);
    std::string names, type;
    if (!(words >> names >> type) || names.rfind("-", 0) != 0) continue;
    type = type.substr(0, type.find_first_of("=:"));
    if (type != "INT" && type != "UINT" && type != "FLOAT") continue;
    const auto long_name = names.find("--");
    if (long_name == std::string::npos) continue;
    options.push_back(names.substr(long_name, names.find(',', long_name) - long_name));
  }
  return options;
}

// A one-section DOE of 4 quasi-static cases (a fraction of a second).
const std::string kSmallDoe = R"(name = "small_doe"
[[doe]]
name = "cases"
method = "full-factorial"
factors = [ { parameter = "spring.preload", from = 2000.0, to = 3000.0, levels = 2 },
            { parameter = "spring.stiffness", from = 2.0e4, to = 3.0e4, levels = 2 } ]
target_normal_force_N = 3000.0
outputs = [ "peak_motor_torque_engaging_Nm" ]
)";

// An [[optimize]] section whose last constraint no design can meet: 1e7 N of aid at 3000 N.
const std::string kInfeasibleOptimize = R"(name = "infeasible"
[[optimize]]
name = "sizing"
diaphragm = "upward"
target_normal_force_N = 3000.0
travel_points = 11
solvers = ["slsqp"]
[optimize.objective]
measure = "peak_abs"
quantity = "motor_torque_engaging_Nm"
sense = "minimize"
[[optimize.variable]]
parameter = "spring.preload"
lower = 500.0
upper = 8000.0
[[optimize.constraint]]
name = "impossible_aid"
quantity = "aiding_force_N"
over = "target"
at_least = 1.0e7
)";

}  // namespace

TEST_CASE("every numeric option, key and variable refuses blanks around the number, hex, 1e and empty text", "[cli][garbage]") {
  // `--max-work "1e10 "` gave CLI11's raw "Could not convert"; a leading blank was accepted by
  // --step, --set key=value, --at and CLUTCHOPT_PLOT_TIMEOUT_S (the number read as written
  // without it). One strict decimal parser for all (studies/io/decimal_number.hpp). Also
  // hexadecimal and binary-float values, and an empty one: `--starts ''` and `--seed ''` (an
  // unset shell variable) were silently ignored.
  CliScratch scratch;
  WriteTextFile(scratch.work / "small_doe.toml", kSmallDoe);
  WriteTextFile(scratch.work / "data.csv", "travel_mm,force_N\n1,10\n2,20\n3,31\n4,39\n");
  const auto before = scratch.Snapshot();
  const std::vector<std::string> values = {" 1", "1 ", "0x1", "1e", ""};
  std::vector<std::string> option_values = values;
  option_values.insert(option_values.end(), {"0x10", "0x1p4", "1e400x", "inf"});
  std::set<std::string> seen;
  for (const std::string& subcommand : kSubcommands) {
    const std::string target = subcommand == "optimize" || subcommand == "run" ? " small_doe.toml"
                               : subcommand == "fit"                           ? " data.csv"
                               : subcommand == "simulate"                      ? " step"
                                                                               : "";
    for (const std::string& option : NumericOptions(scratch, subcommand)) {
      seen.insert(option);
      for (const std::string& value : option_values) {
        const CliRun run = scratch.Cli(subcommand + target + " " + option + " '" + value + "' --out out");
        INFO("clutchopt " << subcommand << " " << option << " '" << value << "'");
        CHECK(run.exit_code == 2);
        CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: " + option + ": '" + value + "' is not a decimal"));
        CHECK_THAT(run.err, Catch::EndsWith("(no spaces) (see clutchopt --help)\n") ||
                                Catch::EndsWith("(no spaces, hex, inf or nan) (see clutchopt --help)\n"));
        CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
        CHECK(scratch.Snapshot() == before);
      }
    }
  }
  for (const char* option :
       {"--max-work", "--step", "--rtol", "--jobs", "--degree", "--starts", "--seed", "--gate-gain"}) {
    INFO(option);
    CHECK(seen.count(option) == 1);
  }
  // The options whose value holds a number after a name, and the environment variable.
  for (const std::string& value : values) {
    const std::vector<std::pair<std::string, std::string>> refused = {
        {"params --set 'spring.stiffness=" + value + "'",
         "--set spring.stiffness: '" + value + "' is not a finite number in plain decimal notation; allowed: a finite decimal number"},
        {"quasi-static --at 'motor_angle_rad=" + value + "'",
         "--at motor_angle_rad: '" + value + "' is not a finite number; allowed: a finite decimal number"},
        {"surface --x 'lever_angle_rad=0:0.3:5' --y 'spring.preload=0:5000:5' --out out --at 'motor_angle_rad=" + value + "'",
         "--at motor_angle_rad=" + value + ": expected VARIABLE=VALUE with VALUE a finite decimal number"},
        {"surface --x 'lever_angle_rad=" + value + ":0.3:5' --y 'spring.preload=0:5000:5' --out out",
         "--x lever_angle_rad=" + value + ":0.3:5: expected NAME=FROM:TO:POINTS[:log] with plain decimal numbers and no spaces"},
        {"upshift --out out --shift-set 'engine.throttle=" + value + "'",
         "--shift-set engine.throttle=" + value + ": expected GROUP.FIELD=NUMBER with NUMBER a finite decimal number"},
    };
    for (const auto& [arguments, message] : refused) {
      const CliRun run = scratch.Cli(arguments);
      INFO("clutchopt " << arguments);
      CHECK(run.exit_code == 2);
      CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: " + message));
      CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
      CHECK(run.out.empty());
      CHECK(scratch.Snapshot() == before);
    }
    const CliRun timeout = scratch.Cli("params", "CLUTCHOPT_PLOT_TIMEOUT_S='" + value + "'");
    CHECK(timeout.exit_code == 2);
    CHECK(timeout.err == "clutchopt: error: environment variable CLUTCHOPT_PLOT_TIMEOUT_S: '" + value +
                             "' is not a number of seconds in range; allowed: a plain decimal number (no spaces) from 0.01 to "
                             "86400 s (unset: 600 s)\n");
    CHECK(timeout.out.empty());
  }
  // The same numbers without the blanks are accepted.
  CHECK(scratch.Cli("params --set spring.stiffness=7e4").exit_code == 0);
  CHECK(scratch.Cli("quasi-static --at motor_angle_rad=1").exit_code == 0);
  CHECK(scratch.Cli("params", "CLUTCHOPT_PLOT_TIMEOUT_S=1").exit_code == 0);
}

TEST_CASE("integer options state their own range for any number of digits, and 010 is ten", "[cli][garbage]") {
  // A 20-digit --starts gave toml++'s "not representable in 64 bits", --starts 010 its "leading
  // zeroes are prohibited", and --degree 99999999999999999999 int's range, not 1 .. 10.
  CliScratch scratch;
  WriteTextFile(scratch.work / "infeasible.toml", kInfeasibleOptimize);
  WriteTextFile(scratch.work / "data.csv", "travel_mm,force_N\n1,10\n2,20\n3,31\n4,39\n");
  const auto before = scratch.Snapshot();
  const std::string twenty = "99999999999999999999";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"optimize infeasible.toml --starts " + twenty, "--starts " + twenty + ": allowed [1, 1000]"},
      {"optimize infeasible.toml --starts -" + twenty, "--starts -" + twenty + ": allowed [1, 1000]"},
      {"optimize infeasible.toml --starts 0", "--starts 0: allowed [1, 1000]"},
      {"optimize infeasible.toml --starts 1001", "--starts 1001: allowed [1, 1000]"},
      {"optimize infeasible.toml --seed " + twenty, "--seed " + twenty + ": allowed [0, 4294967295]"},
      {"optimize infeasible.toml --seed 4294967296", "--seed 4294967296: allowed [0, 4294967295]"},
      {"optimize infeasible.toml --seed -1", "--seed -1: allowed [0, 4294967295]"},
      {"optimize infeasible.toml --seed 1.5", "--seed: '1.5' is not a decimal integer; allowed: digits with an optional sign, e.g. 2 (no spaces)"},
      {"fit data.csv --degree " + twenty, "--degree " + twenty + ": allowed [1, 10]"},
      {"fit data.csv --degree 11", "--degree 11: allowed [1, 10]"},
      {"fit data.csv --degree 0", "--degree 0: allowed [1, 10]"},
  };
  for (const auto& [arguments, message] : refused) {
    const CliRun run = scratch.Cli(arguments + " --out out");
    INFO("clutchopt " << arguments);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: " + message + (message.find(": allowed [") != std::string::npos ? "" : " (see clutchopt --help)") + "\n");
    CHECK(scratch.Snapshot() == before);
  }
  // The limits themselves are accepted: 010 is ten starts, the largest seed a seed (the
  // infeasible problem ends with exit 3, after the section ran with them).
  const CliRun ten = scratch.Cli("optimize infeasible.toml --starts 010 --seed 4294967295 --out out");
  CHECK(ten.exit_code == 3);
  const std::string summary = SlurpFile(scratch.work / "out/summary.json");
  CHECK(summary.find("\"optimize.starts = 10\"") != std::string::npos);
  CHECK(summary.find("\"optimize.seed = 4294967295\"") != std::string::npos);
}

TEST_CASE("a non-decimal --max-work suggests a value --max-work accepts", "[cli][garbage]") {
  // It suggested 1e-6, 0.25 or -3, which the limit (at least 1) then refused.
  CliScratch scratch;
  WriteTextFile(scratch.work / "small_doe.toml", kSmallDoe);
  const CliRun run = scratch.CheckRefused(
      "run small_doe.toml --max-work 0x10 --out out",
      "clutchopt: error: --max-work: '0x10' is not a decimal number; allowed: a finite decimal number such as "
      "1e10 (no spaces, hex, inf or nan) (see clutchopt --help)\n");
  CHECK(scratch.Cli("run small_doe.toml --max-work 1e10 --no-progress --out out").exit_code == 0);
  // Every floating-point option's suggestion is its default (shown by --help as =VALUE).
  for (const std::string& subcommand : kSubcommands) {
    const std::string help = scratch.Cli(subcommand + " --help").out;
    for (const std::string& option : NumericOptions(scratch, subcommand)) {
      const std::string target = subcommand == "optimize" || subcommand == "run" ? " small_doe.toml" : "";
      const CliRun refused = scratch.Cli(subcommand + target + " " + option + " 0x1p4");
      const std::size_t such = refused.err.find("such as ");
      if (such == std::string::npos) continue;  // an integer option: "e.g. 2"
      const std::string example = refused.err.substr(such + 8, refused.err.find(' ', such + 8) - such - 8);
      INFO(subcommand << " " << option << ": " << refused.err);
      const std::string shown = option + " FLOAT=" + example;
      const std::size_t at = help.find(shown);
      REQUIRE(at != std::string::npos);
      CHECK((help[at + shown.size()] == ' ' || help[at + shown.size()] == '\n'));  // the whole default
    }
  }
}

TEST_CASE("a thread count of 010 is ten threads, not eight (no octal)", "[cli][garbage]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "small_doe.toml", kSmallDoe);
  const CliRun run = scratch.Cli("run small_doe.toml --jobs 010 --out out");  // with progress: the section line says it
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  CHECK(run.err.find("4 cases on 10 thread(s)") != std::string::npos);
  const CliRun negative = scratch.Cli("run small_doe.toml --jobs -1 --out out2");
  CHECK(negative.exit_code == 2);
}

TEST_CASE("integers in hexadecimal, octal or binary are refused in study files and settings", "[cli][garbage]") {
  CliScratch scratch;
  for (const auto& [literal, form] : std::vector<std::pair<std::string, std::string>>{
           {"0x2", "hexadecimal"}, {"0o2", "octal"}, {"0b10", "binary"}}) {
    std::string study = kSmallDoe;
    study.replace(study.find("levels = 2 },\n"), std::string("levels = 2").size(), "levels = " + literal);
    WriteTextFile(scratch.work / "hex.toml", study);
    const auto before = scratch.Snapshot();
    const CliRun run = scratch.Cli("run hex.toml --out out");
    INFO(literal << "\n" << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: hex.toml:5: doe[1].factors[1].levels: an integer written in " + form +
                         "; write it in decimal (2)\n");
    CHECK(scratch.Snapshot() == before);
  }
  // The command line's section settings go through the same decimal check: --starts 0x10.
  WriteTextFile(scratch.work / "infeasible.toml", kInfeasibleOptimize);
  scratch.CheckRefused(
      "optimize infeasible.toml --starts 0x10 --out out",
      "clutchopt: error: --starts: '0x10' is not a decimal integer; allowed: digits with an optional sign, "
      "e.g. 2 (no spaces) (see clutchopt --help)\n");
}

TEST_CASE("a normal or piston force below 0 N is refused, not answered at 0 N", "[cli][garbage]") {
  CliScratch scratch;
  const auto before = scratch.Snapshot();
  for (const std::string variable : {"normal_force_N", "piston_force_N"}) {
    for (const std::string value : {"-100000", "-1e-9"}) {
      const CliRun run = scratch.Cli("quasi-static --at " + variable + "=" + value);
      INFO(run.err);
      CHECK(run.exit_code == 2);
      CHECK(run.err.find("--at " + variable + " = ") != std::string::npos);
      CHECK(run.err.find("below 0; allowed [0, inf) N") != std::string::npos);
      CHECK(run.out.empty());
    }
  }
  const CliRun zero = scratch.Cli("quasi-static --at normal_force_N=0");
  CHECK(zero.exit_code == 0);
  // A target beyond reach names no internal function.
  const CliRun huge = scratch.Cli("quasi-static --at normal_force_N=1e12");
  CHECK(huge.exit_code == 2);
  CHECK(huge.err == "clutchopt: error: --at normal_force_N = 1000000000000: beyond what this diaphragm's normal force "
                    "reaches within its valid travel; allowed [0, 4235] N (Fn (16) at diaphragm.valid_travel_max = 10 mm)\n");
  const CliRun surface = scratch.Cli("surface --x lever_angle_rad=0:0.2:3 --y spring.preload=1000:3000:3 "
                                     "--at normal_force_N=-5 --out s");
  CHECK(surface.exit_code == 2);
  CHECK(surface.err.find("normal_force_N = -5: -5 N is below 0") != std::string::npos);
  // The same in a study file's [[doe]] `at`.
  std::string study = kSmallDoe + "at = { normal_force_N = -5.0 }\n";
  WriteTextFile(scratch.work / "negative_at.toml", study);
  scratch.CheckRefused(
      "run negative_at.toml --out out",
      "clutchopt: error: negative_at.toml:9: doe[1].at.normal_force_N: -5 N is below 0; allowed [0, inf) N "
      "(a compressive force)\n");
}

// Success on garbage: past the diaphragm's valid travel [0, valid_travel_max] its fitted laws
// are extrapolations (a degree-5 polynomial: Fc = -2e24 N at 1e6 rad of motor angle), so no
// output that needs them is given there as a number: null in a quasi-static point, a failed
// case in a study, a refused grid point in a surface. The lever's and the spring's outputs
// hold at any angle and are still given.
TEST_CASE("past the diaphragm's valid travel no output of its laws is reported as a number", "[cli][garbage]") {
  CliScratch scratch;
  const auto before = scratch.Snapshot();
  // Fn is refused as input beyond what it reaches within the valid travel (4235 N here).
  const CliRun beyond = scratch.Cli("quasi-static --at normal_force_N=4300");
  CHECK(beyond.exit_code == 2);
  CHECK(beyond.err.find("--at normal_force_N = 4300: beyond what this diaphragm's normal force reaches within its valid travel") !=
        std::string::npos);
  CHECK(scratch.Cli("quasi-static --at normal_force_N=4235").exit_code == 0);
  for (const std::string at : {"motor_angle_rad=1000", "lever_angle_rad=-0.1", "piston_travel_mm=10.5"}) {
    const CliRun point = scratch.Cli("quasi-static --at " + at);
    INFO(at << "\n" << point.err);
    CHECK(point.exit_code == 0);
    CHECK(point.err.find("clutchopt: warning: piston travel ") == 0);
    CHECK(point.err.find("mm is outside the diaphragm's valid travel [0, 10] mm, where the laws (15), (16) hold: the outputs "
                         "that need them are null") != std::string::npos);
    const auto outputs = nlohmann::json::parse(point.out)["outputs"];
    CHECK(outputs["fail_safe_margin_N"].is_null());
    CHECK(outputs["piston_force_N"].is_null());
    CHECK(outputs["motor_current_engaging_A"].is_null());
    CHECK(outputs["aiding_force_N"].is_number());
    CHECK(outputs["spring_force_N"].is_number());
  }
  const CliRun inside = scratch.Cli("quasi-static --at piston_travel_mm=10");
  CHECK(inside.exit_code == 0);
  CHECK(inside.err.empty());
  CHECK(nlohmann::json::parse(inside.out)["outputs"]["fail_safe_margin_N"].is_number());
  CHECK(scratch.Snapshot() == before);

  // A surface of a diaphragm output over lever angles past the valid travel (0.3 rad: 18.6 mm)
  // is refused with nothing written; the aid, a spring output, is drawn over the same axes.
  const CliRun margin = scratch.Cli("surface --x lever_angle_rad=0:0.3:4 --y spring.preload=1000:3000:2 "
                                    "--output fail_safe_margin_N --out margin");
  CHECK(margin.exit_code == 2);
  CHECK(margin.err.find(", spring.preload = 1000: the piston travel 12.1626 mm is outside the "
                        "diaphragm's valid travel [0, 10] mm, where the laws (15), (16) hold, and fail_safe_margin_N needs them") !=
        std::string::npos);
  CHECK(scratch.Snapshot() == before);
  const CliRun aid = scratch.Cli("surface --x lever_angle_rad=0:0.3:4 --y spring.preload=1000:3000:2 --output aiding_force_N "
                                 "--out aid");
  CHECK(aid.exit_code == 0);

  // In a study whose cases vary neither the diaphragm nor the lever nor the screw, a point past
  // the valid travel fails every case alike: refused before any work (the afternoon review of 2026-12-25:
  // every case ran and failed, exit 3). (Only the quasi-static point's outputs read `at`; the
  // over-travel figures end at the target force.)
  std::string small = kSmallDoe;
  small.replace(small.find("outputs = [ \"peak_motor_torque_engaging_Nm\" ]"), std::string("outputs = [ \"peak_motor_torque_engaging_Nm\" ]").size(),
                "outputs = [ \"peak_motor_torque_engaging_Nm\", \"fail_safe_margin_N\" ]");
  WriteTextFile(scratch.work / "far.toml", small + "at = { motor_angle_rad = 1000.0 }\n");
  const CliRun doe = scratch.Cli("run far.toml --out far");
  CHECK(doe.exit_code == 2);
  CHECK_THAT(doe.err, Catch::EndsWith(
                          ": doe[1].at.motor_angle_rad = 1000: the piston travel 212.437 mm is outside the diaphragm's "
                          "valid travel [0, 10] mm, where the laws (15), (16) hold, and fail_safe_margin_N needs "
                          "them, in every case; allowed: a point whose piston travel lies within it (or outputs of "
                          "the lever and the spring alone)\n"));
  CHECK_FALSE(std::filesystem::exists(scratch.work / "far"));
  // With the lever varied the travel differs by case: each case past it fails, naming it; exit 3.
  std::string by_case = small;
  by_case.replace(by_case.find("{ parameter = \"spring.stiffness\", from = 2.0e4, to = 3.0e4, levels = 2 }"),
                  std::string("{ parameter = \"spring.stiffness\", from = 2.0e4, to = 3.0e4, levels = 2 }").size(),
                  "{ parameter = \"lever.piston_arm_mm\", from = 50.0, to = 60.0, levels = 2 }");
  WriteTextFile(scratch.work / "far_by_case.toml", by_case + "at = { motor_angle_rad = 1000.0 }\n");
  const CliRun by_case_run = scratch.Cli("run far_by_case.toml --out far");
  CHECK(by_case_run.exit_code == 3);
  CHECK(by_case_run.err.find("4 of 4 cases failed") != std::string::npos);
  const std::string table = SlurpFile(scratch.work / "far" / "cases" / "cases.csv");
  CHECK(table.find("output fail_safe_margin_N: at the operating point motor_angle_rad = 1000 the piston travel ") !=
        std::string::npos);
  CHECK(table.find("mm is outside the diaphragm's valid travel [0, 10] mm") != std::string::npos);
  // A target force whose travel lies past it (a clamp 100 times softer: 3000 N at 0.6 m) fails alike.
  std::string soft_study = small;
  soft_study.replace(soft_study.find("{ parameter = \"spring.stiffness\", from = 2.0e4, to = 3.0e4, levels = 2 }"),
               std::string("{ parameter = \"spring.stiffness\", from = 2.0e4, to = 3.0e4, levels = 2 }").size(),
               "{ parameter = \"diaphragm.normal_force_stiffness\", from = 5000.0, to = 6000.0, levels = 2 }");
  WriteTextFile(scratch.work / "soft.toml", soft_study);
  const CliRun soft = scratch.Cli("run soft.toml --out soft");
  INFO(soft.err);
  CHECK(soft.exit_code == 3);
  CHECK(SlurpFile(scratch.work / "soft" / "cases" / "cases.csv").find("target_normal_force_N = 3000 N: its piston travel 601.933 mm is outside") !=
        std::string::npos);
}

TEST_CASE("an infeasible optimum exits 3 through run and through optimize", "[cli][garbage]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "infeasible.toml", kInfeasibleOptimize);
  for (const std::string command : {"run", "optimize"}) {
    const CliRun run = scratch.Cli(command + " infeasible.toml --out out_" + command);
    INFO(command << "\n" << run.err);
    CHECK(run.exit_code == 3);
    CHECK(run.err.find("sizing") != std::string::npos);
    CHECK(run.err.find("INFEASIBLE") != std::string::npos);
    // The results are written: the user looks at what was violated.
    CHECK(std::filesystem::is_regular_file(scratch.work / ("out_" + command) / "sizing" / "summary.json"));
  }
}

TEST_CASE("a fit that did not converge exits 3, and a study refuses it with exit 2", "[cli][garbage]") {
  CliScratch scratch;
  // Three distinct travels for the 5 coefficients of a degree-5 polynomial: rank 3 of 5.
  std::string data = "travel_mm,force_N\n";
  for (int travel = 1; travel <= 3; ++travel)
    for (int k = 1; k <= 4; ++k) data += std::to_string(travel) + "," + std::to_string(10 * travel + k) + "\n";
  WriteTextFile(scratch.work / "rank_deficient.csv", data);
  const CliRun fit = scratch.Cli("fit rank_deficient.csv --degree 5 --branch all --out fit");
  INFO(fit.err);
  CHECK(fit.exit_code == 3);
  CHECK(fit.err.find("the fit's status is 'not converged'") != std::string::npos);
  REQUIRE(std::filesystem::is_regular_file(scratch.work / "fit" / "summary.json"));
  CHECK(SlurpFile(scratch.work / "fit" / "summary.json").find("\"status\": \"not converged\"") != std::string::npos);
  WriteTextFile(scratch.work / "params.toml", "diaphragm_fit = \"fit/summary.json\"\n");
  scratch.CheckRefused(
      "quasi-static --params params.toml",
      "clutchopt: error: params.toml:1: diaphragm_fit: fit/summary.json: the fit did not converge (status \"not converged\"); "
      "allowed: status \"converged\"; refit before using it in the model\n");
}

TEST_CASE("a bad --loss or --branch, or a [[fit]] loss, names its key once", "[cli][garbage]") {
  // "--loss loss 'bogus': ..." named the option twice (the parser's message began with it).
  CliScratch scratch;
  WriteTextFile(scratch.work / "curve.csv", "travel_mm,force_N\n0,0\n1,100\n2,180\n3,250\n4,330\n5,400\n");
  scratch.CheckRefused("fit curve.csv --loss bogus --out fit",
                       "clutchopt: error: --loss 'bogus': expected squared, huber:SCALE_N or cauchy:SCALE_N\n");
  scratch.CheckRefused("fit curve.csv --loss huber:x --out fit",
                       "clutchopt: error: --loss 'huber:x': scale 'x' must be a plain decimal number > 0 (N)\n");
  scratch.CheckRefused("fit curve.csv --branch sideways --out fit",
                       "clutchopt: error: --branch 'sideways': expected loading, unloading or all\n");
  WriteTextFile(scratch.work / "f.toml", "name = \"f\"\n[[fit]]\nname = \"a\"\ndata = \"curve.csv\"\nloss = \"bogus\"\n");
  scratch.CheckRefused("run f.toml --out out",
                       "clutchopt: error: f.toml:5: fit[1].loss: 'bogus': expected squared, huber:SCALE_N or cauchy:SCALE_N\n");
}

TEST_CASE("negative forces are refused up front by fit and by a [[fit]] section", "[cli][garbage]") {
  // Negative clamp forces were fitted as "converged" with R^2 -2.3 and exit 0.
  CliScratch scratch;
  WriteTextFile(scratch.work / "negative.csv", "travel_mm,force_N\n0,-100\n1,-300\n2,-200\n3,-500\n4,-100\n5,-900\n");
  // Within the noise allowance of 10 % of the largest force (1000 N): -50 N; beyond it: -150 N.
  WriteTextFile(scratch.work / "offset.csv", "# a comment\ntravel_mm,force_N\n0,-50\n0.5,-150\n1,1000\n2,900\n3,950\n");
  WriteTextFile(scratch.work / "offset_kN.csv", "travel_mm,force_kN\n0,-0.05\n0.5,-0.15\n1,1\n2,0.9\n3,0.95\n");
  WriteTextFile(scratch.work / "negative.toml", "name = \"negative\"\n[[fit]]\nname = \"clamp\"\ndata = \"negative.csv\"\ndegree = 2\n");
  const auto before = scratch.Snapshot();
  const std::string why = ": a diaphragm's force is >= 0 N, a small negative reading near zero travel is sensor offset or noise\n";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {"fit negative.csv --degree 2",
       "negative.csv:2: column 'force_N': force -100 N is physically impossible; allowed: forces >= 0 N (no force of the file is "
       "above 0 N)" + why},
      {"fit offset.csv --degree 2 --branch all",
       "offset.csv:4: column 'force_N': force -150 N is physically impossible; allowed: forces >= -10 % of the file's largest "
       "force (>= -100 N here; the largest is 1000 N at line 5)" + why},
      {"fit offset_kN.csv --y force_kN --degree 2 --branch all",
       "offset_kN.csv:3: column 'force_kN': force -0.15 kN is physically impossible; allowed: forces >= -10 % of the file's "
       "largest force (>= -0.1 kN here; the largest is 1 kN at line 4)" + why},
      {"run negative.toml",
       "negative.csv:2: column 'force_N': force -100 N is physically impossible; allowed: forces >= 0 N (no force of the file is "
       "above 0 N)" + why},
  };
  for (const auto& [arguments, message] : refused) {
    const CliRun run = scratch.Cli(arguments + " --out out");
    INFO("clutchopt " << arguments);
    CHECK(run.exit_code == 2);
    CHECK_THAT(run.err, Catch::StartsWith("clutchopt: error: "));
    CHECK_THAT(run.err, Catch::EndsWith(message));
    CHECK(std::count(run.err.begin(), run.err.end(), '\n') == 1);
    CHECK(scratch.Snapshot() == before);
  }
  // A reading within the allowance is data (the shipped clamp_force.csv has -11 N at 0 mm).
  WriteTextFile(scratch.work / "noise.csv", "travel_mm,force_N\n0,-50\n0.5,400\n1,1000\n2,1700\n3,2500\n4,3100\n");
  CHECK(scratch.Cli("fit noise.csv --degree 2 --out noise").exit_code == 0);
}

TEST_CASE("a fit worse than the data's mean is not converged: exit 3 and refused as diaphragm_fit", "[cli][garbage]") {
  // Forces near 1000 N over 1..2 mm: eq. (15) of degree 1 without intercept (a line through
  // 0 N at 0 mm) misses them by far more than their mean does (R^2 about -1350); it was
  // reported as "converged" with exit 0.
  CliScratch scratch;
  WriteTextFile(scratch.work / "offset.csv", "travel_mm,force_N\n1,1000\n1.2,1010\n1.4,990\n1.6,1005\n1.8,1000\n2,1000\n");
  const CliRun fit = scratch.Cli("fit offset.csv --degree 1 --out fit");
  CHECK(fit.exit_code == 3);
  CHECK(fit.err.find("R^2 -1350.") != std::string::npos);
  CHECK(fit.err.find("(worse than the mean)") != std::string::npos);
  CHECK(fit.err.find("clutchopt: note: the curve fits worse than the data's mean force (R^2 = -1350.") != std::string::npos);
  CHECK(fit.err.find("the fit's status is 'worse than the mean' (see solver_report in its summary.json); exit code 3") != std::string::npos);
  REQUIRE(std::filesystem::is_regular_file(scratch.work / "fit" / "summary.json"));
  const auto summary = nlohmann::json::parse(SlurpFile(scratch.work / "fit" / "summary.json"));
  CHECK(summary["status"] == "worse than the mean");
  CHECK(summary["r_squared"].get<double>() < 0.0);
  // The same data with an intercept fit well: a valid fit of the same points.
  CHECK(scratch.Cli("fit offset.csv --degree 1 --intercept --out fit_intercept").exit_code == 0);
  // No study reads the bad fit as a diaphragm.
  WriteTextFile(scratch.work / "params.toml", "diaphragm_fit = \"fit/summary.json\"\n");
  // Refused as what it is (it read "did not converge"), with its R² and the range.
  const CliRun refused = scratch.CheckRefused(
      "quasi-static --params params.toml",
      Catch::StartsWith("clutchopt: error: params.toml:1: diaphragm_fit: fit/summary.json: the fit is worse than the mean "
                        "(status \"worse than the mean\": R² = -1350.") &&
          Catch::EndsWith(" < 0, its curve predicts the forces worse than their mean does); refit (another form or degree) "
                          "before using it in the model\n"));
  CHECK(std::count(refused.err.begin(), refused.err.end(), '\n') == 1);
}

TEST_CASE("a failed write of the standard output is an error, not a success", "[cli][garbage]") {
  CliScratch scratch;
  for (const std::string command : {"params", "quasi-static --at motor_angle_rad=36", "--help", "--version", "params --help"}) {
    const CliRun run = scratch.CliWithStdout(command, "/dev/full");
    INFO(command << "\n" << run.err);
    CHECK(run.exit_code == 1);
    CHECK(run.err == "clutchopt: error: writing the standard output failed (No space left on device); the output is "
                     "incomplete\n");
  }
  CHECK(scratch.CliWithStdout("params", "/dev/null").exit_code == 0);
  CHECK(scratch.CliWithStdout("--help", "/dev/null").exit_code == 0);
}

TEST_CASE("a data file that is a pipe, a device or a folder is refused before any work", "[cli][garbage]") {
  CliScratch scratch;
  REQUIRE(::mkfifo((scratch.work / "pipe.csv").c_str(), 0600) == 0);
  std::filesystem::create_directories(scratch.work / "folder.csv");
  const auto before = scratch.Snapshot();
  for (const auto& [file, kind] : std::vector<std::pair<std::string, std::string>>{
           {"pipe.csv", "a device, pipe or socket"}, {"/dev/zero", "a device, pipe or socket"}, {"folder.csv", "a folder"}}) {
    const CliRun run = scratch.Cli("fit " + file + " --out out");
    INFO(file << "\n" << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err == "clutchopt: error: " + file + ": not a regular file (" + kind + "); allowed: a regular file\n");
    CHECK(scratch.Snapshot() == before);
  }
}

TEST_CASE("an over-long CSV line is refused by its length, a long bad cell shown as a short excerpt", "[cli][garbage]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "long_line.csv", "travel_mm,force_N\n1," + std::string(5000, '7') + "\n");
  const CliRun line = scratch.Cli("fit long_line.csv --out out");
  CHECK(line.exit_code == 2);
  CHECK(line.err == "clutchopt: error: long_line.csv:2: a line of 5002 bytes; allowed at most 4096 bytes (a row of a few "
                    "numbers)\n");
  WriteTextFile(scratch.work / "long_cell.csv", "travel_mm,force_N\n1," + std::string(3000, 'x') + "\n");
  const CliRun cell = scratch.Cli("fit long_cell.csv --out out");
  INFO(cell.err);
  CHECK(cell.exit_code == 2);
  CHECK(cell.err.find("'" + std::string(40, 'x') + "... (3000 bytes)' is not a number") != std::string::npos);
  CHECK(cell.err.size() < 400);
  CHECK_FALSE(std::filesystem::exists(scratch.work / "out"));
}

TEST_CASE("a finished cases.sqlite is in rollback-journal mode: reading it leaves no -wal or -shm", "[cli][garbage]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "study.toml", clutchopt::testing::kSixteenCaseDoeStudy);
  REQUIRE(scratch.Cli("run study.toml --no-progress --out out").exit_code == 0);
  // The file format's write and read versions, bytes 18 and 19 of the header: 1 rollback
  // journal, 2 WAL (sqlite.org/fileformat.html).
  const std::string header = SlurpFile(scratch.work / "out" / "cases.sqlite").substr(0, 20);
  REQUIRE(header.size() == 20);
  CHECK(int(header[18]) == 1);
  CHECK(int(header[19]) == 1);
  const std::string count_file = (scratch.root / "count.txt").string();
  REQUIRE(std::system(("sqlite3 '" + (scratch.work / "out" / "cases.sqlite").string() +
                       "' 'SELECT COUNT(*) FROM cases' > '" + count_file + "'")
                          .c_str()) == 0);
  CHECK(SlurpFile(count_file) == "16\n");
  CHECK_FALSE(std::filesystem::exists(scratch.work / "out" / "cases.sqlite-wal"));
  CHECK_FALSE(std::filesystem::exists(scratch.work / "out" / "cases.sqlite-shm"));
}

TEST_CASE("names the outputs cannot hold are refused before any work: non-UTF-8, reserved", "[cli][garbage]") {
  CliScratch scratch;
  const std::string latin1 = "caf\xE9";  // 'café' in Latin-1: not UTF-8
  WriteTextFile(scratch.work / (latin1 + ".csv"), "travel_mm,force_N\n1,10\n2,20\n3,31\n4,39\n5,52\n6,60\n7,71\n");
  WriteTextFile(scratch.work / (latin1 + ".toml"), clutchopt::testing::kSixteenCaseDoeStudy);
  WriteTextFile(scratch.work / "data.csv", "travel_mm,force_N\n1,10\n2,20\n3,31\n4,39\n5,52\n6,60\n7,71\n");
  const auto before = scratch.Snapshot();
  const CliRun fit = scratch.Cli("fit '" + latin1 + ".csv' --degree 2 --out out");
  CHECK(fit.exit_code == 2);
  CHECK(fit.err == "clutchopt: error: 'caf\\xE9.csv': the file name is not valid UTF-8 (byte 4); summary.json records "
                   "every input's name as UTF-8 text: rename the file\n");
  const CliRun study = scratch.Cli("run '" + latin1 + ".toml' --out out");
  CHECK(study.exit_code == 2);
  CHECK(study.err.find("'caf\\xE9.toml': the file name is not valid UTF-8") != std::string::npos);
  const CliRun out = scratch.Cli("fit data.csv --degree 2 --out '" + latin1 + "'");
  CHECK(out.exit_code == 2);
  CHECK(out.err.find("output folder 'caf\\xE9': the name is not valid UTF-8 (byte 4)") != std::string::npos);
  CHECK(scratch.Snapshot() == before);
  // A section folder named like a file the study writes at its top.
  for (const std::string reserved : {"summary.json", "cases.sqlite", "REPORT.md", "index.html", "cases.sqlite-journal",
                                     "cases.sqlite-wal", "cases.sqlite-shm"}) {
    std::string text = clutchopt::testing::kSixteenCaseDoeStudy;
    text.replace(text.find("name = \"quasi_static\""), std::string("name = \"quasi_static\"").size(),
                 "name = \"" + reserved + "\"");
    WriteTextFile(scratch.work / "reserved.toml", text);
    const auto with_study = scratch.Snapshot();
    const CliRun run = scratch.Cli("run reserved.toml --out reserved");
    INFO(reserved << "\n" << run.err);
    CHECK(run.exit_code == 2);
    CHECK(run.err.find("reserved.toml:3: doe[1].name: '" + reserved +
                       "' is the name of a file the study writes at the top of its folder") != std::string::npos);
    CHECK(scratch.Snapshot() == with_study);
  }
}

// The review of 27069c5: `parameters_file = "..."` written below [parameters] (TOML puts it
// into that table) was refused as "parameters_file: expected a number, got a string". Now the
// message says what the key is and where it belongs; the same for description, and for the
// key in a parameter file.
TEST_CASE("a study's top-level key written inside its parameters table is refused naming where it belongs", "[cli][garbage]") {
  CliScratch scratch;
  WriteTextFile(scratch.work / "p.toml", "spring.preload = 3000\n");
  const std::string section = "[[quasi_static]]\nname = \"q\"\nat = { lever_angle_rad = 0.1 }\n";
  WriteTextFile(scratch.work / "inside.toml",
                "name = \"x\"\n[parameters]\nspring.stiffness = 7e4\nparameters_file = \"p.toml\"\n" + section);
  const std::string inside = ": not a parameter but a study file's top-level key; here it stands inside [parameters] (TOML puts "
                             "every key below a [table] header into that table); allowed: at the top of the study, above the "
                             "[parameters] line\n";
  scratch.CheckRefused("run inside.toml --out deep/out", "clutchopt: error: inside.toml:4: parameters_file" + inside);
  WriteTextFile(scratch.work / "description.toml", "name = \"x\"\n[parameters]\ndescription = \"d\"\n" + section);
  scratch.CheckRefused("run description.toml --out deep/out", "clutchopt: error: description.toml:3: description" + inside);
  WriteTextFile(scratch.work / "params.toml", "spring.stiffness = 7e4\nparameters_file = \"p.toml\"\n");
  scratch.CheckRefused("quasi-static --params params.toml",
                       "clutchopt: error: params.toml:2: parameters_file: not a parameter but a study file's top-level key; "
                       "allowed: in the study file, above its [parameters] line, not in a parameter file\n");
  // Above [parameters] it is read: the preload of p.toml, then the table's stiffness.
  WriteTextFile(scratch.work / "above.toml",
                "name = \"x\"\nparameters_file = \"p.toml\"\n[parameters]\nspring.stiffness = 7e4\n" + section);
  REQUIRE(scratch.Cli("run above.toml --out above").exit_code == 0);
  const auto summary = nlohmann::json::parse(SlurpFile(scratch.work / "above" / "summary.json"));
  INFO(summary.dump());
  CHECK(summary.dump().find("p.toml:1") != std::string::npos);
}

}  // namespace studies_garbage_input_test
