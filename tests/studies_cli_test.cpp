// The `clutchopt` executable end to end: exit codes, messages, and no partial output.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Run {
  int status;
  std::string out;
  std::string err;
};

// Runs the CLI with arguments (shell syntax) from a scratch folder.
Run RunCli(const std::string& arguments, const fs::path& folder) {
  fs::create_directories(folder);
  const std::string command = "cd '" + folder.string() + "' && '" CLUTCHOPT_EXECUTABLE "' " + arguments +
                              " > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  auto slurp = [&](const char* name) {
    std::ifstream in(folder / name);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  return {status, slurp("stdout.txt"), slurp("stderr.txt")};
}

fs::path Scratch(const std::string& name) {
  const fs::path folder = fs::temp_directory_path() / ("clutchopt_cli_" + name);
  fs::remove_all(folder);
  return folder;
}

}  // namespace

TEST_CASE("quasi-static prints every output as JSON", "[cli]") {
  const auto folder = Scratch("qs");
  const Run run = RunCli("quasi-static --at motor_angle_rad=36", folder);
  REQUIRE(run.status == 0);
  const auto json = nlohmann::json::parse(run.out);
  CHECK(json["outputs"]["normal_force_N"].get<double>() == Approx(3000.0).epsilon(0.005));
  CHECK(json["outputs"]["torque_saving_1"].get<double>() == Approx(0.30).margin(0.02));
  const Run mm = RunCli("quasi-static --at piston_travel_mm=7.6477456", folder);
  REQUIRE(mm.status == 0);
  CHECK(nlohmann::json::parse(mm.out)["outputs"]["motor_angle_rad"].get<double>() == Approx(36.0).epsilon(1e-6));
}

TEST_CASE("params lists every field with unit and origin", "[cli]") {
  const auto folder = Scratch("params");
  const Run run = RunCli("params --set spring.preload=3000", folder);
  REQUIRE(run.status == 0);
  CHECK_THAT(run.out, Catch::Contains("spring.preload") && Catch::Contains("--set") && Catch::Contains("N/m"));
}

TEST_CASE("bad input: non-zero exit, one message, nothing written", "[cli]") {
  const auto folder = Scratch("bad");
  fs::create_directories(folder);
  std::ofstream(folder / "bad.toml") << "[lever]\nspring_attachment_arm = 0.09\n";
  const Run run = RunCli("surface --params bad.toml --x lever_angle_rad=0:0.3:5 --y spring.preload=0:10:3 --out out", folder);
  CHECK(run.status != 0);
  CHECK_THAT(run.err, Catch::Contains("bad.toml:2") && Catch::Contains("lever.spring_attachment_arm") &&
                          Catch::Contains("impossible geometry"));
  CHECK_FALSE(fs::exists(folder / "out"));
  const Run set = RunCli("surface --set spring.stiffness=-3 --x lever_angle_rad=0:0.3:5 --y spring.preload=0:10:3 --out out", folder);
  CHECK(set.status != 0);
  CHECK_THAT(set.err, Catch::Contains("--set") && Catch::Contains("spring.stiffness") && Catch::Contains("N/m"));
  CHECK_FALSE(fs::exists(folder / "out"));
  // Nothing staged is left behind either.
  for (const auto& entry : fs::directory_iterator(folder)) CHECK(entry.path().filename().string().find("partial") == std::string::npos);
}

TEST_CASE("a study with a bad section writes nothing and names file, line, field", "[cli]") {
  const auto folder = Scratch("study");
  fs::create_directories(folder);
  std::ofstream(folder / "study.toml") << "name = \"s\"\n[[surface]]\nname = \"a\"\n"
                                          "x = { variable = \"lever_angle_rad\", from = 0, to = 0.3, points = 5 }\n"
                                          "y = { variable = \"spring.preload\", from = 0, to = 10, points = 3 }\n"
                                          "[[surface]]\nname = \"b\"\n"
                                          "x = { variable = \"lever_angle_rad\", from = 0, to = 0.3, points = \"many\" }\n"
                                          "y = { variable = \"spring.preload\", from = 0, to = 10, points = 3 }\n";
  const Run run = RunCli("run study.toml --out out", folder);
  CHECK(run.status != 0);
  CHECK_THAT(run.err, Catch::Contains("study.toml:8") && Catch::Contains("surface[2].x.points") && Catch::Contains("integer"));
  CHECK_FALSE(fs::exists(folder / "out"));
}

TEST_CASE("surface writes CSV with units, summary.json, gnuplot script and plots", "[cli]") {
  const auto folder = Scratch("surface");
  const Run run = RunCli("surface --x lever_angle_rad=0:0.3:5 --y spring.stiffness=1e3:1e6:4:log --out out", folder);
  REQUIRE(run.status == 0);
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
