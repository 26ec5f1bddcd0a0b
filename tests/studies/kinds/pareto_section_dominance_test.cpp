// The shipped torque–margin fronts against random designs (issue 24, part 4): a reported front
// claims that nothing better exists, so no feasible design may beat a point of it by more than
// 0.1 % of its peak torque and 0.5 N of fail-safe margin at once.
//
// studies/pareto_torque_margin.toml is run as shipped through `clutchopt run` (both sections,
// both methods, NSGA-II polished); its problems are rebuilt in process from the same file, and
// seeded random designs drawn uniformly within the variables' bounds are assessed with the same
// EvaluateDesign (model, constraints, feasibility tolerance) the section uses. Every point of
// front.csv, front_epsilon_constraint.csv and front_nsga2.csv is checked against every feasible
// random design.
//
// The check can fail: the same designs are checked against NSGA-II's front as it was found
// (each point's objectives minus its moved.<q> columns), and there they find dominated points.
//
// studies/pareto_power_t90.toml (the closed-loop front) is not checked here: its NSGA-II front
// is not polished (t90 has no gradient), and each of its random designs costs a CVODE run
// (docs/pareto.md, "What is not done").
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "optimize/multi_objective.hpp"
#include "studies/kinds/pareto_section.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"
#include "tests/support/clutchopt_cli.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_pareto_front_dominance_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

namespace fs = std::filesystem;
using namespace clutchopt;
using namespace clutchopt::optimize;
using clutchopt::testing::RunClutchopt;
using clutchopt::testing::TemporaryDirectory;

namespace {

// The thresholds: a random design counts as beating a front point when it has less
// peak torque by more than this share of the point's torque and more margin by more than this.
constexpr double kTorqueShare = 1e-3;
constexpr double kMarginStep = 0.5;  // N
// Random designs per section: 41 % are feasible (16 224 upward, 16 235 downward when written),
// enough to find 45 of the 470 points of the upward NSGA-II front as found beaten (16 of 225
// downward) and 20 of the 375 points of the unpolished best known front upward.
constexpr int kRandomDesigns = 40000;

const std::string kStudy = CLUTCHOPT_SOURCE_DIR "/studies/pareto_torque_margin.toml";

struct FrontPoint {
  std::string file, method;
  long long case_id = 0;
  double torque = 0.0, margin = 0.0;  // N*m, N
};

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  return cells;
}

std::size_t Column(const std::vector<std::string>& header, const std::string& name) {
  const auto at = std::find(header.begin(), header.end(), name);
  if (at == header.end()) FAIL("no column " << name);
  return static_cast<std::size_t>(at - header.begin());
}

/// The points of a front file; `as_found`: the objectives before polishing (value − moved.<q>).
std::vector<FrontPoint> ReadFront(const fs::path& path, bool as_found = false) {
  std::ifstream in(path);
  std::string line;
  REQUIRE(std::getline(in, line));
  const auto header = Cells(line);
  const std::size_t method = Column(header, "method"), id = Column(header, "case_id");
  const std::size_t torque = Column(header, "peak_motor_torque_engaging_Nm"), margin = Column(header, "min_fail_safe_margin_N");
  const std::size_t moved_torque = Column(header, "moved.peak_motor_torque_engaging_Nm");
  const std::size_t moved_margin = Column(header, "moved.min_fail_safe_margin_N");
  std::vector<FrontPoint> points;
  while (std::getline(in, line)) {
    const auto cells = Cells(line);
    REQUIRE(cells.size() > moved_margin);
    FrontPoint p{path.filename().string(), cells[method], std::stoll(cells[id]), std::stod(cells[torque]), std::stod(cells[margin])};
    if (as_found) {
      p.torque -= std::stod(cells[moved_torque]);
      p.margin -= std::stod(cells[moved_margin]);
    }
    points.push_back(p);
  }
  return points;
}

struct RandomDesign {
  std::vector<double> x;
  double torque = 0.0, margin = 0.0;
};

struct Sample {
  std::vector<RandomDesign> feasible;
  int drawn = 0;
};

/// kRandomDesigns designs uniform within the section's bounds (seeded), the feasible ones kept.
Sample FeasibleRandomDesigns(const std::string& section, std::uint64_t seed) {
  const toml::table root = ParseTomlFile(kStudy);
  const toml::array* sections = root["pareto"].as_array();
  REQUIRE(sections);
  std::unique_ptr<QuasiStaticMultiObjectiveProblem> problem;
  ParetoSpec spec;
  const ResolvedParameters params;
  for (std::size_t i = 0; i < sections->size(); ++i) {
    const TomlContext context{*(*sections)[i].as_table(), kStudy, "pareto[" + std::to_string(i + 1) + "]"};
    if (context.String("name").value_or("") != section) continue;
    spec = ReadParetoSpec(context, params);
    problem = MakeParetoProblem(spec, params);
  }
  REQUIRE(problem);
  REQUIRE(problem->Objectives().at(0).name == "peak_motor_torque_engaging_Nm");
  REQUIRE(problem->Objectives().at(1).name == "min_fail_safe_margin_N");
  std::mt19937_64 random(seed);
  Sample sample;
  std::vector<double> x(problem->NumVariables());
  for (; sample.drawn < kRandomDesigns; ++sample.drawn) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      const auto& v = problem->Variables()[j];
      x[j] = std::uniform_real_distribution<double>(v.lower, v.upper)(random);
    }
    const EvaluatedDesign d = EvaluateDesign(*problem, x, spec.solver.feasibility_tolerance);
    if (d.evaluated && d.feasible) sample.feasible.push_back({x, d.objectives[0], d.objectives[1]});
  }
  return sample;
}

/// How far a random design beats a point, in thresholds: the lesser of its torque saving in
/// units of kTorqueShare × the point's torque and its margin gain in units of kMarginStep.
/// Above 1: it beats the point by more than both thresholds.
double Excess(const RandomDesign& r, const FrontPoint& p) {
  return std::min((p.torque - r.torque) / (kTorqueShare * std::abs(p.torque)), (r.margin - p.margin) / kMarginStep);
}

struct Check {
  std::size_t beaten_points = 0;  // points beaten by more than the thresholds
  double worst = -std::numeric_limits<double>::infinity();
  std::string report;             // the worst pair, for the test's output
};

Check CheckFront(const std::vector<FrontPoint>& front, const Sample& sample) {
  Check check;
  for (const auto& p : front) {
    bool beaten = false;
    for (const auto& r : sample.feasible) {
      const double excess = Excess(r, p);
      beaten = beaten || excess > 1.0;
      if (excess <= check.worst) continue;
      check.worst = excess;
      std::ostringstream s;
      s.precision(6);
      s << p.file << " " << p.method << " case " << p.case_id << " (" << p.torque << " N*m, " << p.margin << " N) vs random ("
        << r.torque << " N*m, " << r.margin << " N) at x =";
      for (double v : r.x) s << ' ' << v;
      check.report = s.str();
    }
    if (beaten) ++check.beaten_points;
  }
  return check;
}

}  // namespace

TEST_CASE("no feasible random design beats a point of the shipped torque-margin fronts by 0.1 % and 0.5 N", "[pareto][polish]") {
  const TemporaryDirectory folder("pareto_dominance");
  const auto run = RunClutchopt("run '" + kStudy + "' --out out --no-progress", folder.path());
  REQUIRE(run.exit_code == 0);
  std::size_t beaten_as_found = 0;
  for (const auto& [section, seed] : {std::pair<std::string, std::uint64_t>{"upward", 24}, {"downward", 25}}) {
    CAPTURE(section);
    const Sample sample = FeasibleRandomDesigns(section, seed);
    CAPTURE(sample.drawn, sample.feasible.size());
    REQUIRE(sample.feasible.size() >= 1000);
    const fs::path out = folder.path() / "out" / section;
    for (const char* file : {"front.csv", "front_epsilon_constraint.csv", "front_nsga2.csv"}) {
      CAPTURE(file);
      const auto front = ReadFront(out / file);
      REQUIRE(front.size() >= 10);
      const Check check = CheckFront(front, sample);
      WARN(section << " " << file << ": " << front.size() << " points, " << sample.feasible.size() << " feasible of "
                   << sample.drawn << " random designs; worst excess " << check.worst << " thresholds: " << check.report);
      CAPTURE(check.worst, check.report);
      CHECK(check.beaten_points == 0);
    }
    // The same check on NSGA-II's front as it was found: it must be able to fail.
    const Check found = CheckFront(ReadFront(out / "front_nsga2.csv", true), sample);
    WARN(section << " front_nsga2.csv as found (before polishing): " << found.beaten_points << " points beaten; worst excess "
                 << found.worst << " thresholds: " << found.report);
    beaten_as_found += found.beaten_points;
  }
  CHECK(beaten_as_found > 0);
}

}  // namespace studies_pareto_front_dominance_test
