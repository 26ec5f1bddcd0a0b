// `fit`, `simulate`, `optimize` and `upshift` run through the `clutchopt` executable, each
// small and fast: exit code 0 exactly (not signalled), the files it promises, and one
// number of its summary.json against an expectation derived independently of the code
// under test (a closed form or the paper's kinematics).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_commands_end_to_end_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using clutchopt::testing::CommandResult;
using clutchopt::testing::TemporaryDirectory;

namespace {

constexpr double kPi = 3.14159265358979323846;

// A run that must succeed: exit code 0 exactly, not signalled.
CommandResult RunClutchopt(const std::string& arguments, const TemporaryDirectory& folder) {
  const CommandResult run = clutchopt::testing::RunClutchopt(arguments, folder.path());
  INFO("clutchopt " << arguments << "\nstdout: " << run.stdout_text << "\nstderr: " << run.stderr_text);
  REQUIRE_FALSE(run.signalled);
  REQUIRE(run.exit_code == 0);
  return run;
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

void RequireFiles(const fs::path& folder, const std::vector<std::string>& names) {
  for (const auto& name : names) {
    INFO(folder / name);
    REQUIRE(fs::exists(folder / name));
    CHECK(fs::file_size(folder / name) > 0);
  }
}

}  // namespace

TEST_CASE("RunCommand reports exit codes exactly and a crash as a signal", "[cli]") {
  const TemporaryDirectory folder("e2e_run_command");
  const CommandResult exited = clutchopt::testing::RunCommand("sh -c 'echo out; echo err >&2; exit 3'", folder.path());
  CHECK_FALSE(exited.signalled);
  CHECK(exited.exit_code == 3);
  CHECK(exited.stdout_text == "out\n");
  CHECK(exited.stderr_text == "err\n");
  // The shell is replaced by the program (exec), so its death by a signal is seen as such,
  // not as the shell's exit code 128 + n that std::system would report.
  const CommandResult crashed = clutchopt::testing::RunCommand("sh -c 'kill -SEGV $$'", folder.path());
  CHECK(crashed.signalled);
  CHECK(crashed.signal_number == SIGSEGV);
  CHECK(crashed.exit_code == -1);
}

TEST_CASE("fit through the executable: the least-squares slope of a degree-1 fit", "[cli][fit]") {
  const TemporaryDirectory folder("e2e_fit");
  // F = 70 N/mm · lp plus a deterministic perturbation; the degree-1 fit without intercept
  // (eq. 15's form) has the closed-form estimate c1 = Σ x F / Σ x² and standard error
  // sqrt(RSS / (n − 1) / Σ x²), x = lp / 1 mm.
  std::ostringstream csv;
  csv << "# synthetic, for the end-to-end test\ntravel_mm,force_N\n";
  double sxy = 0.0, sxx = 0.0;
  std::vector<double> xs, ys;
  for (int i = 1; i <= 25; ++i) {
    const double x = 0.2 * i;
    const double y = 70.0 * x + ((i % 3) - 1) * 1.5 + ((i % 2) ? 0.4 : -0.4);
    csv << x << ',' << y << '\n';
    xs.push_back(x);
    ys.push_back(y);
    sxy += x * y;
    sxx += x * x;
  }
  const double slope = sxy / sxx;
  double rss = 0.0;
  for (std::size_t i = 0; i < xs.size(); ++i) rss += (ys[i] - slope * xs[i]) * (ys[i] - slope * xs[i]);
  const double standard_error = std::sqrt(rss / static_cast<double>(xs.size() - 1) / sxx);
  std::ofstream(folder / "line.csv") << csv.str();

  RunClutchopt("fit line.csv --model poly --degree 1 --out out", folder);
  RequireFiles(folder / "out", {"summary.json", "curve.csv", "points.csv", "fit.gp", "fit.png", "fit.svg"});
  const auto summary = ReadJson(folder / "out" / "summary.json");
  INFO(summary.dump(1));
  const auto& fit = summary;
  REQUIRE(fit["parameters"].size() == 1);
  CHECK(fit["status"] == "converged");
  CHECK(fit["parameters"][0]["value"].get<double>() == Approx(slope).epsilon(1e-9));
  CHECK(fit["parameters"][0]["standard_error"].get<double>() == Approx(standard_error).epsilon(1e-6));
  CHECK(fit["points"].get<int>() == 25);
}

TEST_CASE("simulate through the executable: the step ends at 36 rad with lp from the kinematics (14) and (17)",
          "[cli][simulate]") {
  const TemporaryDirectory folder("e2e_simulate");
  RunClutchopt("simulate step --out out", folder);
  RequireFiles(folder / "out", {"summary.json", "trajectory_with_spring.csv", "trajectory_without_spring.csv", "response.gp"});
  const auto summary = ReadJson(folder / "out" / "summary.json");
  const auto& final_state = summary["variants"][0]["final"];
  INFO(final_state.dump());
  const double motor_angle = final_state["motor_angle_rad"].get<double>();
  CHECK(motor_angle == Approx(36.0).epsilon(0.01));
  // Table 3: l = 0.18 m, l1 = 0.060 m, rm = 4e-3 m, αb = 0.158 rad; tan θ = rm tan αb θm / l, lp = l1 tan θ.
  const double expected_travel_mm = 1e3 * 0.060 * 4e-3 * std::tan(0.158) * motor_angle / 0.18;
  CHECK(final_state["piston_travel_mm"].get<double>() == Approx(expected_travel_mm).epsilon(1e-6));
  CHECK(final_state["normal_force_N"].get<double>() == Approx(3000.0).epsilon(0.02));
}

TEST_CASE("optimize through the executable: the largest preload the fail-safe margin allows (closed form from eq. 35)",
          "[cli][optimize]") {
  const TemporaryDirectory folder("e2e_optimize");
  // Least frictionless motor torque at 3000 N over the preload Fp, with Fc − Fseq ≥ 50 N at
  // the target: the torque falls as Fseq rises, so the optimum makes the margin exactly
  // 50 N: Fseq(Fp*) = Fc − 50 N, and Fseq is affine in Fp by (35).
  std::ofstream(folder / "study.toml") << R"(name = "e2e_optimize"
[[optimize]]
name = "preload"
target_normal_force_N = 3000.0
travel_points = 5
solvers = ["slsqp"]
relative_tolerance = 1e-10
[optimize.objective]
measure = "at_target"
quantity = "motor_torque_frictionless_Nm"
sense = "minimize"
[[optimize.variable]]
parameter = "spring.preload"
lower = 500.0
upper = 20000.0
[[optimize.constraint]]
name = "fail_safe"
quantity = "fail_safe_margin_N"
over = "target"
at_least = 50.0
)";
  RunClutchopt("optimize study.toml --out out", folder);
  RequireFiles(folder / "out", {"summary.json", "preload/summary.json", "preload/variables.csv"});
  const auto section = ReadJson(folder / "out" / "preload" / "summary.json");
  INFO(section.dump(1).substr(0, 4000));
  // The operating point at 3000 N from the quasi-static CLI output (piston travel and
  // force, lever angle): the closed form needs θ and Fc, which do not depend on Fp.
  const TemporaryDirectory scratch("e2e_optimize_point");
  const CommandResult point = RunClutchopt("quasi-static --at normal_force_N=3000", scratch);
  const auto outputs = nlohmann::json::parse(point.stdout_text)["outputs"];
  const double theta = outputs["lever_angle_rad"].get<double>();
  const double piston_force = outputs["piston_force_N"].get<double>();
  // (35): Fseq = [Fp − Ks l2 (r0 − 1 + s)] · r0 sin θ / s · (l2 / l1), Table 3 geometry, Ks = 7e4 N/m.
  const double l0 = 0.030, l1 = 0.060, l2 = 0.070, ks = 7e4, r0 = l0 / l2;
  const double s = std::sqrt(1.0 + r0 * r0 - 2.0 * r0 * std::cos(theta));
  const double gain = r0 * std::sin(theta) / s * (l2 / l1);
  const double expected_preload = (piston_force - 50.0) / gain + ks * l2 * (r0 - 1.0 + s);
  CHECK(section["status"] == "optimal");
  const auto& variable = section["results"][0]["variables"][0];
  REQUIRE(variable["name"] == "spring.preload");
  CHECK_FALSE(variable["at_upper"].get<bool>());
  CHECK(variable["value"].get<double>() == Approx(expected_preload).epsilon(1e-6));
}

TEST_CASE("upshift through the executable: locked in 2nd the engine turns at i2 ifd V / Rtr", "[cli][upshift]") {
  const TemporaryDirectory folder("e2e_upshift");
  RunClutchopt("upshift --actuator-model quasi-static --out out", folder);
  RequireFiles(folder / "out", {"summary.json", "upshift.csv", "fig21.gp", "fig21.png", "fig22.svg"});
  const auto summary = ReadJson(folder / "out" / "summary.json");
  const auto& metrics = summary["metrics"];
  INFO(metrics.dump(1));
  // The shift is commanded at 2500 rpm in 1st.
  CHECK(metrics["engine_speed_before_rad_per_s"].get<double>() == Approx(2500.0 * 2.0 * kPi / 60.0).epsilon(1e-3));
  // At the end of the run the oncoming clutch holds 2nd: the engine follows the wheels through
  // the 2nd-gear and final-drive ratios, ωe = i2 ifd V / Rtr (Table 4: 2.249, 3.7, 0.314 m),
  // V the vehicle speed in the last row of upshift.csv.
  std::ifstream csv(folder / "out" / "upshift.csv");
  std::string header, line, last;
  std::getline(csv, header);
  while (std::getline(csv, line))
    if (!line.empty()) last = line;
  auto cells = [](const std::string& text) {
    std::vector<std::string> out;
    std::stringstream stream(text);
    for (std::string cell; std::getline(stream, cell, ',');) out.push_back(cell);
    return out;
  };
  const auto names = cells(header), values = cells(last);
  REQUIRE(names.size() == values.size());
  const auto column = std::find(names.begin(), names.end(), "vehicle_speed_m_per_s");
  REQUIRE(column != names.end());
  const double vehicle_speed = std::stod(values[static_cast<std::size_t>(column - names.begin())]);
  const double expected = 2.249 * 3.7 * vehicle_speed / 0.314;
  CHECK(metrics["engine_speed_after_rad_per_s"].get<double>() == Approx(expected).epsilon(0.005));
  // ... and the car has gained speed: above the 2500 rpm · i2 / i1 of an instantaneous shift.
  CHECK(metrics["engine_speed_after_rad_per_s"].get<double>() > 2500.0 * 2.0 * kPi / 60.0 * 2.249 / 3.917);
}

}  // namespace studies_commands_end_to_end_test
