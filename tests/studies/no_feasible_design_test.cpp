// Issue 25, item 9, through the `clutchopt` executable: a many-case optimisation that finds
// no feasible design is no success. An [[optimum_surface]] without one feasible cell and a
// [[pareto]] section whose front is empty exited 0; now, as an infeasible [[optimize]] and an
// uncertified [[robust]], the run exits 3 with one "not met" line on stderr and the reason in
// summary.json's requirements_not_met, and the section's tables are written all the same.
// The limits are ones no design within the bounds can meet (the argument beside each study).
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tests/support/cli_scratch.hpp"
#include "tests/support/text_file.hpp"

namespace studies_no_feasible_design_test {  // each test file in its own namespace: unity batches

namespace fs = std::filesystem;
using clutchopt::testing::CliRun;
using clutchopt::testing::CliScratch;
using clutchopt::testing::SlurpFile;
using clutchopt::testing::TextLines;
using clutchopt::testing::WriteTextFile;

namespace {

// 2 x 2 cells of Problem 1 (tests/studies/kinds/optimum_surface_section_test.cpp): the spring's
// open length l2 - l0 <= 0.120 - 0.010 = 0.110 m over the variables' bounds, so an open length
// of at least 0.15 m (the x axis) cannot be met in any cell.
const char* const kInfeasibleSurfaceStudy =
    "name = \"surface\"\n"
    "[[optimum_surface]]\n"
    "name = \"grid\"\n"
    "x = { axis = \"constraint.spring_open_length\", from = 0.15, to = 0.2, points = 2 }\n"
    "y = { axis = \"constraint.stroke\", from = 30.0, to = 40.0, points = 2 }\n"
    "diaphragm = \"upward\"\ntarget_normal_force_N = 3000.0\ntravel_points = 11\nsolvers = [\"slsqp\"]\n"
    "[optimum_surface.objective]\nmeasure = \"peak_abs\"\nquantity = \"motor_torque_engaging_Nm\"\n"
    "[[optimum_surface.variable]]\nparameter = \"spring.preload\"\nlower = 500.0\nupper = 8000.0\n"
    "[[optimum_surface.variable]]\nparameter = \"spring.stiffness\"\nlower = 1.0e4\nupper = 3.0e5\n"
    "[[optimum_surface.variable]]\nparameter = \"lever.spring_attachment_arm\"\nlower = 0.010\nupper = 0.060\n"
    "[[optimum_surface.variable]]\nparameter = \"lever.piston_arm\"\nlower = 0.030\nupper = 0.100\n"
    "[[optimum_surface.variable]]\nparameter = \"lever.spring_pivot_distance\"\nlower = 0.040\nupper = 0.120\n"
    "[[optimum_surface.variable]]\nparameter = \"lever.slider_arm\"\nlower = 0.100\nupper = 0.180\n"
    "[[optimum_surface.constraint]]\nname = \"spring_compressed\"\nquantity = \"spring_force_N\"\nover = \"travel\"\nat_least = 100\n"
    "[[optimum_surface.constraint]]\nname = \"stroke\"\nquantity = \"motor_angle_rad\"\nover = \"target\"\nat_most = 40\n"
    "[[optimum_surface.constraint]]\nname = \"spring_open_length\"\nquantity = \"spring.open_length_m\"\nover = \"design\"\n"
    "at_least = 0.03\n";

// A small front of tests/studies/kinds/pareto_section_test.cpp with a spring force of at least
// 10 MN over the travel: the spring (preload <= 8 kN, the paper's stiffness, a few mm of
// compression) pushes with tens of kN at most, so no design is feasible and the front is empty.
const char* const kEmptyFrontStudy =
    "name = \"pareto\"\n"
    "[[pareto]]\n"
    "name = \"front\"\n"
    "diaphragm = \"upward\"\ntravel_points = 11\nmethods = [\"epsilon_constraint\", \"nsga2\"]\n"
    "[[pareto.objective]]\nquantity = \"peak_motor_torque_engaging_Nm\"\nsense = \"minimize\"\n"
    "[[pareto.objective]]\nquantity = \"min_fail_safe_margin_N\"\nsense = \"maximize\"\ntravel_from_mm = 1.6\n"
    "[pareto.epsilon_constraint]\nsolver = \"slsqp\"\npoints = 3\n"
    "[pareto.nsga2]\npopulation = 8\ngenerations = 1\nseed = 1\n"
    "[[pareto.variable]]\nparameter = \"spring.preload\"\nlower = 500.0\nupper = 8000.0\n"
    "[[pareto.variable]]\nparameter = \"lever.spring_attachment_arm\"\nlower = 0.010\nupper = 0.060\n"
    "[[pareto.constraint]]\nname = \"spring_compressed\"\nquantity = \"spring_force_N\"\nover = \"travel\"\nat_least = 1.0e7\n";

nlohmann::json ReadJson(const fs::path& file) { return nlohmann::json::parse(SlurpFile(file)); }

std::vector<std::string> Entries(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// The run's exit code 3, its stderr (only the unmet requirement under --no-progress), and the
// requirement in the study's and the section's summary.json.
void CheckNotMet(const CliScratch& s, const CliRun& run, const std::string& study, const std::string& section,
                 const std::string& why) {
  CHECK(run.exit_code == 3);
  CHECK(run.err == "clutchopt: not met: " + section + ": " + why + "\nclutchopt: 1 requirement(s) not met; exit code 3\n");
  CHECK(Entries(s.work / "results") == std::vector<std::string>{study});  // no work folder, staging or lock left
  const auto summary = ReadJson(s.work / "results" / study / "summary.json");
  CHECK(summary["requirements_not_met"] == nlohmann::json::array({section + ": " + why}));
  CHECK(ReadJson(s.work / "results" / study / section / "summary.json")["requirements_not_met"] ==
        nlohmann::json::array({why}));
}

}  // namespace

TEST_CASE("issue 25: an optimum_surface without a feasible cell exits 3 with its tables written", "[reliability][optimum_surface]") {
  CliScratch s("no_feasible");
  WriteTextFile(s.work / "study.toml", kInfeasibleSurfaceStudy);
  const std::string why = "no cell has a feasible optimum: 4 of 4 cells infeasible, 0 failed (see cells.csv)";
  const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress");
  CheckNotMet(s, run, "surface", "grid", why);
  const fs::path grid = s.work / "results/surface/grid";
  const auto summary = ReadJson(grid / "summary.json");
  CHECK(summary["counts"]["cells"] == 4);
  CHECK(summary["counts"]["infeasible"] == 4);
  CHECK(summary["counts"]["feasible"] == 0);
  CHECK(summary["best_feasible"].is_null());
  const auto cells = TextLines(SlurpFile(grid / "cells.csv"));
  REQUIRE(cells.size() == 1 + 4);
  for (std::size_t k = 1; k < cells.size(); ++k) CHECK(cells[k].find(",infeasible,2,0,") != std::string::npos);
  for (const char* plot : {"optimum.png", "optimum.svg", "active_constraints.png", "active_constraints.svg"})
    CHECK(fs::is_regular_file(grid / plot));
  // --resume from the finished folder: no case to evaluate, the same verdict.
  CheckNotMet(s, s.Cli("run study.toml --resume --jobs 1 --no-progress"), "surface", "grid", why);
}

TEST_CASE("issue 25: a pareto section whose front is empty exits 3 with its tables written", "[reliability][pareto]") {
  CliScratch s("no_feasible");
  WriteTextFile(s.work / "study.toml", kEmptyFrontStudy);
  const CliRun run = s.Cli("run study.toml --jobs 1 --no-progress");
  const fs::path front = s.work / "results/pareto/front";
  const auto summary = ReadJson(front / "summary.json");
  const int cases = summary["methods"]["epsilon_constraint"]["cases"].get<int>() + summary["methods"]["nsga2"]["cases"].get<int>();
  CHECK(summary["methods"]["nsga2"]["cases"] == 8 * 2);  // population x (1 + generations), no polishing of an empty front
  const std::string why = "the Pareto front is empty: none of the " + std::to_string(cases) +
                          " cases found a feasible design (0 failed; the cases are in cases.sqlite)";
  CheckNotMet(s, run, "pareto", "front", why);
  CHECK(summary["best_known_front"]["points"] == 0);
  for (const char* table : {"front.csv", "front_epsilon_constraint.csv", "front_nsga2.csv"}) {
    const auto lines = TextLines(SlurpFile(front / table));
    REQUIRE(lines.size() == 1);  // the header alone
    CHECK(lines[0].rfind("method,case_id,", 0) == 0);
  }
  CHECK(fs::is_regular_file(front / "markers.csv"));
  CheckNotMet(s, s.Cli("run study.toml --resume --jobs 1 --no-progress"), "pareto", "front", why);
}

}  // namespace studies_no_feasible_design_test
