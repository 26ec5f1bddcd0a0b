// The `clutchopt` executable end to end: exit codes, messages, and no partial output.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_cli_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using clutchopt::testing::CommandResult;
using clutchopt::testing::TemporaryDirectory;

namespace {

// Runs the CLI with arguments (shell syntax) from a scratch folder.
CommandResult RunCli(const std::string& arguments, const TemporaryDirectory& folder) {
  return clutchopt::testing::RunClutchopt(arguments, folder.path());
}

}  // namespace

TEST_CASE("quasi-static prints every output as JSON", "[cli]") {
  const TemporaryDirectory folder("cli_qs");
  const CommandResult run = RunCli("quasi-static --at motor_angle_rad=36", folder);
  REQUIRE(run.exit_code == 0);
  const auto json = nlohmann::json::parse(run.stdout_text);
  CHECK(json["outputs"]["normal_force_N"].get<double>() == Approx(3000.0).epsilon(0.005));
  CHECK(json["outputs"]["torque_saving_1"].get<double>() == Approx(0.30).margin(0.02));
  const CommandResult mm = RunCli("quasi-static --at piston_travel_mm=7.6477456", folder);
  REQUIRE(mm.exit_code == 0);
  CHECK(nlohmann::json::parse(mm.stdout_text)["outputs"]["motor_angle_rad"].get<double>() == Approx(36.0).epsilon(1e-6));
}

TEST_CASE("params lists every field with unit and origin", "[cli]") {
  const TemporaryDirectory folder("cli_params");
  const CommandResult run = RunCli("params --set spring.preload=3000", folder);
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.stdout_text, Catch::Contains("spring.preload") && Catch::Contains("--set") && Catch::Contains("N/m"));
}

TEST_CASE("bad input: exit code 2 and one message and nothing written", "[cli]") {
  const TemporaryDirectory folder("cli_bad");
  std::ofstream(folder / "bad.toml") << "[lever]\nspring_attachment_arm = 0.09\n";
  const CommandResult run = RunCli("surface --params bad.toml --x lever_angle_rad=0:0.3:5 --y spring.preload=0:10:3 --out out", folder);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.stderr_text, Catch::Contains("bad.toml:2") && Catch::Contains("lever.spring_attachment_arm") &&
                          Catch::Contains("impossible geometry"));
  CHECK_FALSE(fs::exists(folder / "out"));
  const CommandResult set = RunCli("surface --set spring.stiffness=-3 --x lever_angle_rad=0:0.3:5 --y spring.preload=0:10:3 --out out", folder);
  CHECK(set.exit_code == 2);
  CHECK_THAT(set.stderr_text, Catch::Contains("--set") && Catch::Contains("spring.stiffness") && Catch::Contains("N/m"));
  CHECK_FALSE(fs::exists(folder / "out"));
  // Nothing staged is left behind either.
  for (const auto& entry : fs::directory_iterator(folder.path())) CHECK(entry.path().filename().string().find("partial") == std::string::npos);
}

TEST_CASE("a study with a bad section writes nothing and names file and line and field", "[cli]") {
  const TemporaryDirectory folder("cli_study");
  std::ofstream(folder / "study.toml") << "name = \"s\"\n[[surface]]\nname = \"a\"\n"
                                          "x = { variable = \"lever_angle_rad\", from = 0, to = 0.3, points = 5 }\n"
                                          "y = { variable = \"spring.preload\", from = 0, to = 10, points = 3 }\n"
                                          "[[surface]]\nname = \"b\"\n"
                                          "x = { variable = \"lever_angle_rad\", from = 0, to = 0.3, points = \"many\" }\n"
                                          "y = { variable = \"spring.preload\", from = 0, to = 10, points = 3 }\n";
  const CommandResult run = RunCli("run study.toml --out out", folder);
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.stderr_text, Catch::Contains("study.toml:8") && Catch::Contains("surface[2].x.points") && Catch::Contains("integer"));
  CHECK_FALSE(fs::exists(folder / "out"));
}

TEST_CASE("surface writes CSV with units and summary.json and gnuplot script and plots", "[cli]") {
  const TemporaryDirectory folder("cli_surface");
  const CommandResult run = RunCli("surface --x lever_angle_rad=0:0.3:5 --y spring.stiffness=1e3:1e6:4:log --out out", folder);
  REQUIRE(run.exit_code == 0);
  for (const char* file : {"surface.csv", "summary.json", "surface.gp", "surface.png", "surface.svg"})
    CHECK(fs::file_size(folder / "out" / file) > 0);
  std::ifstream csv(folder / "out" / "surface.csv");
  std::string header;
  std::getline(csv, header);
  CHECK(header == "lever_angle_rad,spring.stiffness_N_m,aiding_force_N");
  std::ifstream summary_file(folder / "out" / "summary.json");
  const auto summary = nlohmann::json::parse(summary_file);
  CHECK(summary["maximum"]["aiding_force_N"].get<double>() > 0.0);
}

TEST_CASE("optimize --solver --starts --seed set the sections' keys and are checked like the file's own", "[cli]") {
  const TemporaryDirectory folder("cli_optimize_settings");
  {
    // A small Problem 1 (two variables) the file solves with Ipopt from 2 starts, seed 1.
    std::ofstream study(folder.path() / "study.toml");
    study << "name = \"settings\"\n[[optimize]]\nname = \"sizing\"\ntravel_points = 11\nsolvers = [\"ipopt\"]\n"
             "starts = 2\nseed = 1\n[optimize.objective]\nmeasure = \"peak_abs\"\nquantity = \"motor_torque_engaging_Nm\"\n"
             "[[optimize.variable]]\nparameter = \"spring.preload\"\nlower = 500.0\nupper = 8000.0\n"
             "[[optimize.variable]]\nparameter = \"spring.stiffness\"\nlower = 1.0e4\nupper = 3.0e5\n";
  }
  const CommandResult run = RunCli("optimize study.toml --solver slsqp cobyla --starts 1 --seed 7 --out out", folder);
  REQUIRE(run.exit_code == 0);
  std::ifstream file(folder.path() / "out" / "summary.json");
  const auto summary = nlohmann::json::parse(file);
  CHECK(summary["command_line_settings"] ==
        nlohmann::json::array({"optimize.solvers = [ 'slsqp', 'cobyla' ]", "optimize.starts = 1", "optimize.seed = 7"}));
  const auto& results = summary["sections"][0]["results"];
  REQUIRE(results.size() == 2);  // the command line's two solvers, not the file's one
  CHECK(results[0]["algorithm"] == "slsqp");
  CHECK(results[1]["algorithm"] == "cobyla");
  CHECK(results[0]["starts"].size() == 1);  // --starts 1, not the file's 2

  // Bad values get the one decimal check with the study file's ranges (integers), or the study
  // file's checks at "command line" (solvers), and write nothing.
  const struct {
    const char* arguments;
    const char* message;
  } bad[] = {
      {"--starts 0", "--starts 0: allowed [1, 1000]"},
      {"--starts 2.5", "--starts: '2.5' is not a decimal integer"},
      {"--seed -1", "--seed -1: allowed [0, 4294967295]"},
      {"--solver bogus", "command line: optimize[1].solvers: unknown solver; expected one of: "},
      {"--seed x", "--seed: 'x' is not a decimal integer"},
  };
  for (const auto& c : bad) {
    const CommandResult refused = RunCli(std::string("optimize study.toml --out refused ") + c.arguments, folder);
    INFO(c.arguments << ": " << refused.stderr_text);
    CHECK(refused.exit_code == 2);
    CHECK(refused.stderr_text.find(c.message) != std::string::npos);
    CHECK_FALSE(fs::exists(folder.path() / "refused"));
  }
}

}  // namespace studies_cli_test
