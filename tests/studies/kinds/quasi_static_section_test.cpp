// The [[quasi_static]] section through the executable: its summary against the
// `clutchopt quasi-static` command with the same parameters set another way (--set on the
// command line), the no-spring variant against the model's own no-spring output, and bad
// keys refused with exit 2, one message and nothing written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_quasi_static_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt::testing;  // CheckRunRefused, CommandResult, RunClutchopt, TemporaryDirectory

namespace {

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("quasi_static sections equal the quasi-static command with the same parameters", "[quasi_static]") {
  const TemporaryDirectory folder("quasi_static_section");
  std::ofstream(folder.path() / "study.toml")
      << "name = \"points\"\n"
         "[[quasi_static]]\nname = \"base\"\nat = { normal_force_N = 3000.0 }\n"
         "[[quasi_static]]\nname = \"stiff_downward\"\nat = { lever_angle_rad = 0.1268 }\ndiaphragm = \"downward\"\n"
         "set = { \"spring.stiffness\" = 1e6, \"lever.slider_arm\" = 0.17 }\n"
         "[[quasi_static]]\nname = \"no_spring\"\nat = { normal_force_N = 3000.0 }\nwithout_spring = true\n"
         "[[quasi_static]]\nname = \"in_mm\"\nat = { piston_travel_mm = 5.0 }\n";
  REQUIRE(RunClutchopt("run study.toml --out out", folder.path()).exit_code == 0);
  const auto base = ReadJson(folder.path() / "out" / "base" / "summary.json");
  const auto stiff = ReadJson(folder.path() / "out" / "stiff_downward" / "summary.json");
  const auto no_spring = ReadJson(folder.path() / "out" / "no_spring" / "summary.json");
  const auto in_mm = ReadJson(folder.path() / "out" / "in_mm" / "summary.json");

  const CommandResult cli = RunClutchopt("quasi-static --at normal_force_N=3000", folder.path());
  REQUIRE(cli.exit_code == 0);
  CHECK(nlohmann::json::parse(cli.stdout_text)["outputs"] == base["outputs"]);
  const CommandResult stiff_cli = RunClutchopt(
      "quasi-static --at lever_angle_rad=0.1268 --set diaphragm=downward --set spring.stiffness=1e6 --set lever.slider_arm=0.17",
      folder.path());
  REQUIRE(stiff_cli.exit_code == 0);
  CHECK(nlohmann::json::parse(stiff_cli.stdout_text)["outputs"] == stiff["outputs"]);
  CHECK(stiff["set"]["spring.stiffness"] == 1e6);
  CHECK(stiff["set"]["spring.stiffness"] == 1e6);
  // Without the spring the engaging torque is the model's no-spring torque of the same point
  // (a separate expression of model/quasi_static.hpp), and the spring's quantities vanish.
  CHECK(no_spring["outputs"]["motor_torque_engaging_Nm"].get<double>() ==
        Approx(base["outputs"]["motor_torque_engaging_no_spring_Nm"].get<double>()).epsilon(1e-12));
  CHECK(no_spring["outputs"]["aiding_force_N"].get<double>() == 0.0);
  // A travel in mm is the same point as in m, recorded as written.
  CHECK(in_mm["operating_point"] == nlohmann::json{{"piston_travel_mm", 5.0}});
  CHECK(in_mm["outputs"]["piston_travel_m"].get<double>() == Approx(0.005).epsilon(1e-12));
}

TEST_CASE("quasi_static: bad keys give exit 2, one message naming the field, and nothing written", "[quasi_static]") {
  const TemporaryDirectory folder("quasi_static_bad");
  const struct {
    const char* keys;
    const char* message;
  } bad[] = {
      {"at = { normal_force_N = 3000.0, motor_angle_rad = 3.0 }", "study.toml:4: quasi_static[1].at: expected one operating variable"},
      {"at = { torque_Nm = 1.0 }", "quasi_static[1].at: unknown operating variable 'torque_Nm'"},
      {"at = { normal_force_N = 3000.0 }\nset = { \"spring.stifness\" = 1e5 }", "quasi_static[1].set.spring.stifness: unknown parameter"},
      {"at = { normal_force_N = 3000.0 }\nset = { \"spring.stiffness\" = -1.0 }",
       "study.toml:5: quasi_static[1].set.spring.stiffness: -1 N/m is out of range; allowed [0, 1000000000] N/m\n"},
      {"at = { normal_force_N = 3000.0 }\nset = { \"spring.stiffness\" = 1000000000.5 }",
       "study.toml:5: quasi_static[1].set.spring.stiffness: 1000000000.5 N/m is out of range; allowed [0, 1000000000] N/m\n"},
      {"at = { normal_force_N = 3000.0 }\nset = { \"screw.kinetic_friction\" = 1.01 }",
       "study.toml:5: quasi_static[1].set.screw.kinetic_friction: 1.01 is out of range; allowed [0, 1]\n"},
      {"at = { normal_force_N = 3000.0 }\ndiaphragm = \"flat\"", "quasi_static[1].diaphragm: 'flat'; expected upward or downward"},
      {"at = { normal_force_N = 3000.0 }\ncolour = 1", "quasi_static[1].colour: unknown key"},
  };
  for (const auto& c : bad) {
    std::ofstream(folder.path() / "study.toml") << "name = \"points\"\n[[quasi_static]]\nname = \"p\"\n" << c.keys << "\n";
    INFO(c.keys);
    CheckRunRefused(folder.path(), "study.toml", c.message);
  }
}

TEST_CASE("quasi_static set: a parameter at each end of its range is accepted", "[quasi_static]") {
  // spring.stiffness [0, 1e9] N/m (model/spring.hpp), written here independently.
  const TemporaryDirectory folder("quasi_static_ends");
  for (const char* value : {"0.0", "1000000000.0"}) {
    INFO(value);
    std::ofstream(folder.path() / "study.toml") << "name = \"points\"\n[[quasi_static]]\nname = \"p\"\n"
                                                << "at = { motor_angle_rad = 10.0 }\nset = { \"spring.stiffness\" = " << value << " }\n";
    const CommandResult run = RunClutchopt("run study.toml --out out_" + std::string(value), folder.path());
    INFO(run.stderr_text);
    CHECK(run.exit_code == 0);
    CHECK(ReadJson(folder.path() / ("out_" + std::string(value)) / "p/summary.json")["set"]["spring.stiffness"] ==
          std::stod(value));
  }
}

TEST_CASE("quasi_static: a point outside the valid travel warns on stderr as the quasi-static command does", "[quasi_static]") {
  // The section's null outputs were explained only in summary.json; `clutchopt quasi-static
  // --at` prints the same warning, which is the expected text here (another code path).
  const TemporaryDirectory folder("quasi_static_warning");
  const CommandResult cli = RunClutchopt("quasi-static --at motor_angle_rad=1000", folder.path());
  REQUIRE(cli.exit_code == 0);
  const std::string prefix = "clutchopt: warning: ";
  REQUIRE(cli.stderr_text.rfind(prefix, 0) == 0);
  REQUIRE(cli.stderr_text.find('\n') == cli.stderr_text.size() - 1);  // one warning line
  const std::string warning = cli.stderr_text.substr(prefix.size());
  std::ofstream(folder.path() / "study.toml") << "name = \"points\"\n"
                                                 "[[quasi_static]]\nname = \"inside\"\nat = { normal_force_N = 3000.0 }\n"
                                                 "[[quasi_static]]\nname = \"far\"\nat = { motor_angle_rad = 1000.0 }\n";
  for (const bool progress : {false, true}) {
    INFO((progress ? "with progress" : "--no-progress"));
    const std::string out = progress ? "out_progress" : "out_quiet";
    const CommandResult run = RunClutchopt("run study.toml --out " + out + (progress ? "" : " --no-progress"), folder.path());
    INFO(run.stderr_text);
    CHECK(run.exit_code == 0);
    if (!progress) CHECK(run.stderr_text == prefix + "far: " + warning);  // the inside point warns of nothing
    else
      CHECK(run.stderr_text.find("\n" + prefix + "far: " + warning) != std::string::npos);  // its own line
    CHECK(run.stderr_text.find(prefix + "inside") == std::string::npos);
    const auto far = ReadJson(folder.path() / out / "far" / "summary.json");
    REQUIRE(far["warnings"].size() == 1);
    CHECK(far["warnings"][0].get<std::string>() + "\n" == warning);
  }
}

}  // namespace studies_quasi_static_section_test
