// The [[optimum_surface]] section kind: every axis kind sets what it names; the rounds are the
// anti-diagonals and each cell warm-starts from its better neighbour; a cell equals a direct
// [[optimize]] run with the same limits; a cell infeasible by a hand argument is reported as
// infeasible and counted; through `clutchopt run`: --jobs 2 equals --jobs 1, a resume after an
// interruption (a database missing later rounds, in a finished output folder or a killed run's
// work folder) gives the same cells.csv, and bad specs exit 2 with one file:line: field
// message and write nothing.
#include <catch2/catch.hpp>

#include <sqlite3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <nlohmann/json.hpp>

#include "studies/engine/case_engine.hpp"
#include "studies/io/input_error.hpp"
#include "studies/kinds/optimize_sizing.hpp"
#include "studies/kinds/optimum_surface_output.hpp"
#include "studies/kinds/optimum_surface_section.hpp"
#include "studies/io/text.hpp"
#include "studies/io/toml_fields.hpp"
#include "tests/support/engine_test_support.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"

namespace studies_optimum_surface_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;

namespace {

// Problem 1 of studies/optimize_sizing.toml (upward diaphragm), under the table key `kind`,
// with the stroke and preload-deflection bounds and the spring open length given.
std::string SizingProblem(const std::string& kind, double stroke_rad = 40.0, double deflection_m = 0.06,
                          double open_length_m = 0.03) {
  std::string text = "diaphragm = \"upward\"\ntarget_normal_force_N = 3000.0\ntravel_points = 21\nsolvers = [\"slsqp\"]\n"
                     "[" + kind + ".objective]\nmeasure = \"peak_abs\"\nquantity = \"motor_torque_engaging_Nm\"\n";
  const std::tuple<const char*, double, double> variables[] = {
      {"spring.preload", 500.0, 8000.0},           {"spring.stiffness", 1.0e4, 3.0e5},
      {"lever.spring_attachment_arm", 0.010, 0.060}, {"lever.piston_arm", 0.030, 0.100},
      {"lever.spring_pivot_distance", 0.040, 0.120}, {"lever.slider_arm", 0.100, 0.180}};
  for (const auto& [parameter, lower, upper] : variables)
    text += "[[" + kind + ".variable]]\nparameter = \"" + parameter + "\"\nlower = " + FormatNumber(lower) +
            "\nupper = " + FormatNumber(upper) + "\n";
  // name, quantity, over, at_least / at_most = bound, extra line
  const std::tuple<const char*, const char*, const char*, std::string, std::string> constraints[] = {
      {"spring_compressed", "spring_force_N", "travel", "at_least = 100", ""},
      {"fail_safe", "fail_safe_margin_N", "travel", "at_least = 50", "travel_from_mm = 1.6\n"},
      {"stroke", "motor_angle_rad", "target", "at_most = " + FormatNumber(stroke_rad), ""},
      {"spring_open_length", "spring.open_length_m", "design", "at_least = " + FormatNumber(open_length_m), ""},
      {"preload_deflection", "spring.preload_deflection_m", "design", "at_most = " + FormatNumber(deflection_m), ""}};
  for (const auto& [name, quantity, over, bound, extra] : constraints)
    text += "[[" + kind + ".constraint]]\nname = \"" + name + "\"\nquantity = \"" + quantity + "\"\nover = \"" + over +
            "\"\n" + bound + "\n" + extra;
  return text;
}

// A target-force axis replaces the problem's target_normal_force_N line.
std::string SurfaceSection(const std::string& x, const std::string& y, const std::string& extra = "") {
  std::string problem = SizingProblem("optimum_surface");
  if ((x + y).find("\"target_normal_force_N\"") != std::string::npos)
    problem.erase(problem.find("target_normal_force_N = 3000.0\n"), 31);
  return "[[optimum_surface]]\nname = \"grid\"\nx = " + x + "\ny = " + y + "\n" + extra + problem;
}

using Section = clutchopt::testing::StudySection;  // tests/support/study_section.hpp

OptimumSurfaceSpec Read(const std::string& text) {
  const Section section(text);
  return ReadOptimumSurfaceSpec(section.Context("optimum_surface"), {});
}

std::string ReadError(const std::string& text) { return clutchopt::testing::InputErrorOf([&] { Read(text); }, "(accepted)"); }

// A round runner that evaluates serially with the engine's EvaluateCase and keeps the records.
struct SerialRounds {
  const engine::CaseSection& cases;
  std::map<std::int64_t, engine::CaseRecord> recorded;
  std::vector<std::vector<std::int64_t>> rounds;
  std::vector<engine::CaseRecord> operator()(const std::vector<std::int64_t>& ids) {
    rounds.push_back(ids);
    std::vector<engine::CaseRecord> records;
    for (const auto id : ids) {
      if (!recorded.count(id)) recorded[id] = engine::EvaluateCase(cases, id, cases.CaseInputs(id), "test");
      records.push_back(recorded[id]);
    }
    return records;
  }
};

// A section read from axes x and y, its cells, layout and output positions.
struct Grid {
  OptimumSurfaceSpec spec;
  std::unique_ptr<engine::CaseSection> cases;
  OptimumSurfaceLayout layout;
  OptimumSurfaceOutput at;
  Grid(const std::string& x, const std::string& y)
      : spec(Read(SurfaceSection(x, y))), cases(MakeOptimumSurfaceCases(spec, {})), layout(MakeOptimumSurfaceLayout(spec, {})),
        at(OptimumSurfaceOutputLayout(spec.problem.design.variables.size(), layout.group_names.size())) {}
  std::vector<engine::CaseRecord> RunSerially() {
    SerialRounds runner{*cases, {}, {}};
    return cases->RunRounds(std::ref(runner));
  }
};

const char* kStrokeAxis = R"({ axis = "constraint.stroke", from = 30.0, to = 40.0, points = 2 })";
const char* kDeflectionAxis = R"({ axis = "constraint.preload_deflection", from = 0.03, to = 0.06, points = 2 })";

fs::path Executable() { return CLUTCHOPT_EXECUTABLE; }

std::vector<std::string> RunArgs(const std::string& study, const std::string& out, std::vector<std::string> more) {
  std::vector<std::string> args = {Executable().string(), "run", study, "--out", out, "--no-progress"};
  args.insert(args.end(), more.begin(), more.end());
  return args;
}

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(engine_test::ReadText(path)); }

void Execute(const fs::path& database, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(database.c_str(), &db) == SQLITE_OK);
  char* message = nullptr;
  const int status = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &message);
  INFO((message ? message : ""));
  sqlite3_free(message);
  sqlite3_close(db);
  REQUIRE(status == SQLITE_OK);
}

}  // namespace

TEST_CASE("optimum_surface axes set the parameter, bound, constraint bound or target they name", "[optimum_surface]") {
  const OptimumSurfaceSpec spec = Read(SurfaceSection(
      R"({ axis = "variable.lever.slider_arm.upper", from = 0.12, to = 0.2, points = 5 })",
      R"({ axis = "constraint.stroke", from = 30.0, to = 45.0, points = 4 })"));
  CHECK(spec.CellCount() == 20);
  CHECK(spec.x.column == "variable.lever.slider_arm.upper_m");
  CHECK(spec.y.column == "constraint.stroke.bound_rad");
  CHECK(spec.x.Value(0) == 0.12);
  CHECK(spec.x.Value(4) == 0.2);
  CHECK(spec.x.Value(2) == Approx(0.16).epsilon(1e-15));
  CHECK(spec.y.Value(1) == Approx(35.0).epsilon(1e-15));
  const auto cell = CellProblem(spec, {}, 0.15, 33.0);
  CHECK(cell.design.variables[5].upper == 0.15);
  CHECK(cell.design.variables[5].lower == 0.1);
  CHECK(cell.design.constraints[2].bound == 33.0);
  CHECK(cell.design.constraints[2].sense == optimize::ConstraintSense::at_most);

  const OptimumSurfaceSpec other = Read(SurfaceSection(
      R"({ axis = "motor.coil_resistance", from = 0.3, to = 0.6, points = 2 })",
      R"({ axis = "target_normal_force_N", from = 2000.0, to = 3500.0, points = 2 })"));
  const auto second = CellProblem(other, {}, 0.45, 2500.0);
  CHECK(second.base.motor.coil_resistance == 0.45);
  CHECK(second.design.target_normal_force == 2500.0);
  CHECK(other.x.column == "motor.coil_resistance_ohm");
}

TEST_CASE("optimum_surface rounds are the anti-diagonals - a cell starts from its better neighbour", "[optimum_surface]") {
  Grid grid(R"({ axis = "constraint.stroke", from = 30.0, to = 40.0, points = 3 })", kDeflectionAxis);
  const auto& cases = grid.cases;
  const auto& at = grid.at;
  // Fabricated records (no optimisation): cell id k has objective 10 - k and variables all k,
  // feasible except cell 1.
  std::vector<std::vector<std::int64_t>> rounds;
  std::map<std::int64_t, std::vector<double>> inputs_seen;
  const auto records = cases->RunRounds([&](const std::vector<std::int64_t>& ids) {
    rounds.push_back(ids);
    std::vector<engine::CaseRecord> out;
    for (const auto id : ids) {
      engine::CaseRecord r;
      r.id = id;
      r.done = true;
      r.inputs = cases->CaseInputs(id);
      inputs_seen[id] = r.inputs;
      r.outputs.assign(at.count, 0.0);
      for (std::size_t v = 0; v < 6; ++v) r.outputs[at.variables + v] = double(id);
      r.outputs[at.objective] = 10.0 - double(id);
      r.outputs[at.feasible] = id == 1 ? 0.0 : 1.0;
      out.push_back(r);
    }
    return out;
  });
  // 3 x 2 grid, id = j * 3 + i: rounds {0}, {1, 3}, {2, 4}, {5}.
  CHECK(rounds == std::vector<std::vector<std::int64_t>>{{0}, {1, 3}, {2, 4}, {5}});
  REQUIRE(records.size() == 6);
  for (std::size_t k = 0; k < records.size(); ++k) CHECK(records[k].id == std::int64_t(k));
  CHECK(inputs_seen[0][2] == 0.0);  // no neighbour
  CHECK(inputs_seen[1][2] == 1.0);  // (i-1, j) = cell 0
  CHECK(inputs_seen[1][3] == 0.0);
  CHECK(inputs_seen[3][2] == 2.0);  // (i, j-1) = cell 0
  // Cell 4 = (1, 1): neighbours cell 3 (feasible, objective 7) and cell 1 (infeasible): cell 3.
  CHECK(inputs_seen[4][2] == 1.0);
  CHECK(inputs_seen[4][3] == 3.0);
  // Cell 5 = (2, 1): cell 4 (objective 6) beats cell 2 (objective 8).
  CHECK(inputs_seen[5][2] == 1.0);
  CHECK(inputs_seen[5][8] == 4.0);
  CHECK(inputs_seen[0][0] == 30.0);
  CHECK(inputs_seen[5][0] == 40.0);
  CHECK(inputs_seen[5][1] == 0.06);
}

TEST_CASE("an optimum_surface cell equals a direct [[optimize]] run with the same limits", "[optimum_surface]") {
  Grid grid(kStrokeAxis, kDeflectionAxis);
  const auto& [layout, at] = std::tie(grid.layout, grid.at);
  const auto records = grid.RunSerially();
  REQUIRE(records.size() == 4);
  int equal_exactly = 0;
  for (const auto& record : records) {
    INFO("cell " << record.id << ": " << record.error);
    REQUIRE(record.done);
    const double stroke = record.inputs[0], deflection = record.inputs[1];
    const Section direct("[[optimize]]\nname = \"direct\"\n" + SizingProblem("optimize", stroke, deflection));
    const OptimizeSectionSpec optimize_spec = ReadOptimizeSpec(direct.Context("optimize"));
    const OptimizeOutcome outcome = RunOptimize(optimize_spec, ActuatorParams<double>{}, "direct: ");
    const auto& best = outcome.results.front();
    REQUIRE(best.feasible);
    CHECK(record.outputs[at.feasible] == 1.0);
    CHECK(record.outputs[at.status] == kCellOptimal);
    // The cell keeps the better of its base-design start (the direct run's start) and its
    // warm start: never worse than the direct run, and equal to it (all variables too).
    CHECK(record.outputs[at.objective] <= best.objective * (1.0 + 1e-12));
    CHECK(record.outputs[at.objective] == Approx(best.objective).epsilon(1e-6));
    for (std::size_t v = 0; v < 6; ++v) {
      const auto& info = best.variables[v].info;
      CHECK(std::abs(record.outputs[at.variables + v] - best.x[v]) <= 1e-4 * (info.upper - info.lower));
    }
    if (record.outputs[at.start_used] == 0.0) {
      CHECK(record.outputs[at.objective] == best.objective);  // the same computation
      ++equal_exactly;
    }
    // The active flags agree with the direct result's constraints.
    for (std::size_t g = 0; g < layout.group_names.size(); ++g) {
      bool active = false;
      for (const auto& c : best.constraints) active = active || (c.info.group == layout.group_names[g] && c.active);
      CHECK((record.outputs[at.active + g] != 0.0) == active);
    }
  }
  CHECK(equal_exactly >= 1);
  // A tighter stroke limit costs torque: the stroke constraint is active in every cell.
  CHECK(records[0].outputs[at.objective] > records[1].outputs[at.objective]);
}

TEST_CASE("an optimum_surface cell infeasible by hand is reported infeasible and counted", "[optimum_surface]") {
  // spring.open_length = l2 - l0 <= 0.120 - 0.010 = 0.110 m over the variables' bounds, so
  // open_length >= 0.15 m cannot be met: every cell of the second column is infeasible.
  Grid grid(R"({ axis = "constraint.spring_open_length", from = 0.03, to = 0.15, points = 2 })", kStrokeAxis);
  const auto& [spec, layout, at] = std::tie(grid.spec, grid.layout, grid.at);
  const auto records = grid.RunSerially();
  REQUIRE(records.size() == 4);
  for (const auto& record : records) {
    REQUIRE(record.done);
    const bool impossible = record.inputs[0] == 0.15;
    CHECK(record.outputs[at.feasible] == (impossible ? 0.0 : 1.0));
    CHECK(record.outputs[at.status] == (impossible ? kCellInfeasible : kCellOptimal));
    if (impossible) {
      // Within the bounds the shortfall is at least 0.15 - 0.11 = 0.04 m.
      CHECK(record.outputs[at.margins + 3] <= -0.04 + 1e-12);
      CHECK(record.outputs[at.max_violation] > 0.0);
    }
  }
  const OptimumSurfaceCounts counts = CountCells(spec, layout, records);
  CHECK(counts.cells == 4);
  CHECK(counts.infeasible == 2);
  CHECK(counts.optimal == 2);
  CHECK(counts.failed == 0);
}

TEST_CASE("bad optimum_surface specs give one file:line: field message", "[optimum_surface]") {
  const std::string y = kStrokeAxis;
  struct Bad {
    std::string x;
    std::string expected;
  };
  const std::vector<Bad> cases = {
      {R"({ axis = "lever.no_such_arm", from = 0.1, to = 0.2, points = 3 })", "study.toml:3: optimum_surface[1].x.axis: unknown axis 'lever.no_such_arm'"},
      {R"({ axis = "lever.slider_arm", from = 0.1, to = 0.2, points = 3 })", "study.toml:3: optimum_surface[1].x.axis: 'lever.slider_arm' is also design variable[6]"},
      {R"({ axis = "variable.motor.coil_resistance.upper", from = 0.1, to = 0.2, points = 3 })", "study.toml:3: optimum_surface[1].x.axis: 'motor.coil_resistance' is no design variable"},
      {R"({ axis = "constraint.no_such", from = 1.0, to = 2.0, points = 3 })", "study.toml:3: optimum_surface[1].x.axis: 'no_such' is no constraint"},
      {R"({ axis = "constraint.stroke", from = 40.0, to = 40.0, points = 3 })", "study.toml:3: optimum_surface[1].x.to: 40 must be greater than from = 40 (the range is empty)"},
      {R"({ axis = "constraint.fail_safe", from = 10.0, to = 50.0, points = 1 })", "study.toml:3: optimum_surface[1].x.points: 1 is out of range; allowed [2, 60]"},
      {R"({ axis = "variable.lever.slider_arm.upper", from = 0.09, to = 0.2, points = 3 })", "study.toml:3: optimum_surface[1].x.from: 0.09 must be greater than the variable's lower = 0.1"},
      {R"({ axis = "target_normal_force_N", from = -5.0, to = 3000.0, points = 3 })", "study.toml:3: optimum_surface[1].x.from: -5 N is out of range; allowed (0, 100000] N"},
      {R"({ axis = "constraint.stroke", from = 30.0, to = 50.0, points = 3 })", "study.toml:4: optimum_surface[1].y.axis: 'constraint.stroke' is the x axis too"},
      {R"({ axis = "constraint.fail_safe", from = 10.0, to = 50.0, points = 3, step = 2 })", "study.toml:3: optimum_surface[1].x.step: unknown key"},
  };
  for (const auto& bad : cases) {
    const std::string message = ReadError(SurfaceSection(bad.x, y));
    INFO(bad.x << "\n-> " << message);
    CHECK(message.rfind(bad.expected, 0) == 0);
    CHECK(message.find('\n') == std::string::npos);
  }
  CHECK(ReadError("[[optimum_surface]]\nname = \"grid\"\ny = " + y + "\n" + SizingProblem("optimum_surface"))
            .rfind("study.toml:1: optimum_surface[1].x: missing", 0) == 0);
  // points from the field list: [2, 60], required; each end accepted, just outside refused
  // (on both axes: each axis is read with the same list).
  const auto fail_safe = [](const std::string& points) {
    return R"({ axis = "constraint.fail_safe", from = 10.0, to = 50.0)" + points + " }";
  };
  CHECK(ReadError(SurfaceSection(fail_safe(", points = 2"), y)) == "(accepted)");
  CHECK(ReadError(SurfaceSection(fail_safe(", points = 60"), y)) == "(accepted)");
  CHECK(Read(SurfaceSection(fail_safe(", points = 60"), y)).x.points == 60);
  CHECK(ReadError(SurfaceSection(fail_safe(", points = 61"), y)) ==
        "study.toml:3: optimum_surface[1].x.points: 61 is out of range; allowed [2, 60]");
  CHECK(ReadError(SurfaceSection(y, fail_safe(", points = 0"))) ==
        "study.toml:4: optimum_surface[1].y.points: 0 is out of range; allowed [2, 60]");
  CHECK(ReadError(SurfaceSection(fail_safe(""), y)) == "study.toml:3: optimum_surface[1].x.points: missing; the number of grid points is required, allowed [2, 60]");
  // A target set twice: by the axis and by the key.
  CHECK(ReadError(SurfaceSection(R"({ axis = "target_normal_force_N", from = 2000.0, to = 3000.0, points = 2 })", y,
                                 "target_normal_force_N = 2500.0\n"))
            .find("target_normal_force_N: set by an axis") != std::string::npos);
}

TEST_CASE("optimum_surface axis from and to: the range of what the axis sweeps, each end accepted, just outside refused", "[optimum_surface]") {
  // Written here independently: screw.kinetic_friction [0, 1] (model/ball_screw.hpp),
  // lever.damping [0, 100] N*m*s/rad (model/lever.hpp), a bound
  // of lever.slider_arm [1e-4, 1] m (model/lever.hpp), the target (0, 1e5] N; on line 3.
  const std::string y = kStrokeAxis;
  const auto x = [](const std::string& axis, const std::string& from, const std::string& to) {
    return "{ axis = \"" + axis + "\", from = " + from + ", to = " + to + ", points = 2 }";
  };
  const std::string at = "study.toml:3: optimum_surface[1].x.";
  CHECK(ReadError(SurfaceSection(x("screw.kinetic_friction", "-0.0001", "0.5"), y)) ==
        at + "from: -0.0001 is out of range; allowed [0, 1]");
  CHECK(ReadError(SurfaceSection(x("screw.kinetic_friction", "0.0", "1.0000001"), y)) ==
        at + "to: 1.0000001 is out of range; allowed [0, 1]");
  CHECK(ReadError(SurfaceSection(x("screw.kinetic_friction", "0.0", "0.1"), y)) == "(accepted)");  // above mu_sk = 0.1 no cell builds
  CHECK(ReadError(SurfaceSection(x("lever.damping", "-0.0001", "50.0"), y)) ==
        at + "from: -0.0001 N*m*s/rad is out of range; allowed [0, 100] N*m*s/rad");
  CHECK(ReadError(SurfaceSection(x("lever.damping", "0.0", "100.001"), y)) ==
        at + "to: 100.001 N*m*s/rad is out of range; allowed [0, 100] N*m*s/rad");
  CHECK(ReadError(SurfaceSection(x("lever.damping", "0.0", "100.0"), y)) == "(accepted)");
  CHECK(ReadError(SurfaceSection(x("variable.lever.slider_arm.upper", "0.2", "1.0000001"), y)) ==
        at + "to: 1.0000001 m is out of range; allowed [0.0001, 1] m");
  CHECK(ReadError(SurfaceSection(x("variable.lever.slider_arm.upper", "0.2", "1.0"), y)) == "(accepted)");
  CHECK(ReadError(SurfaceSection(x("variable.lever.slider_arm.lower", "0.00009", "0.17"), y)) ==
        at + "from: 9e-05 m is out of range; allowed [0.0001, 1] m");
  CHECK(ReadError(SurfaceSection(x("variable.lever.slider_arm.lower", "0.0001", "0.17"), y)) == "(accepted)");
  CHECK(ReadError(SurfaceSection(x("target_normal_force_N", "0.0", "3000.0"), y)) ==
        at + "from: 0 N is out of range; allowed (0, 100000] N");
  CHECK(ReadError(SurfaceSection(x("target_normal_force_N", "2000.0", "100000.001"), y)) ==
        at + "to: 100000.001 N is out of range; allowed (0, 100000] N");
  // The axis' upper end passes the range check; the reach rule (model/quasi_static.hpp) then
  // refuses it at the corner cell for the upward diaphragm (4235 N at 10 mm), and accepts it
  // for one whose a1 (set as by --set) carries Fn (16), linear in a1, past 1e5 N at 10 mm.
  CHECK(ReadError(SurfaceSection(x("target_normal_force_N", "1e-9", "100000.0"), y)) ==
        "study.toml:1: optimum_surface[1]: the cell at target_normal_force_N = 100000, constraint.stroke = 30 cannot be built: "
        "target_normal_force_N: 1e+05 N: beyond what this diaphragm's normal force reaches within its valid travel; allowed "
        "[0, 4235] N (Fn (16) at diaphragm.valid_travel_max = 10 mm)");
  ResolvedParameters stiff;
  stiff.params.diaphragm.normal_force_stiffness = 525.0e3 * 1e5 / 4235.0 * 1.01;  // the default a1 reaches 4235.x N
  stiff.origin["diaphragm.normal_force_stiffness"] = "--set";
  CHECK(clutchopt::testing::InputErrorOf([&] {
          const Section section(SurfaceSection(x("target_normal_force_N", "1e-9", "100000.0"), y));
          ReadOptimumSurfaceSpec(section.Context("optimum_surface"), stiff);
        }, "(accepted)") == "(accepted)");
}

TEST_CASE("clutchopt run: optimum_surface with --jobs 1 and 2 and after an interrupted run", "[optimum_surface]") {
  const fs::path folder = engine_test::MakeTempFolder("optimum_surface_cli");
  const fs::path log = folder / "log.txt";
  // 3 x 2 cells; the column at spring open length 0.15 m is infeasible (see above).
  engine_test::WriteText(folder / "study.toml",
                         "name = \"surface\"\n" +
                             SurfaceSection(R"({ axis = "constraint.spring_open_length", from = 0.03, to = 0.15, points = 3 })",
                                            kStrokeAxis));
  REQUIRE(engine_test::Run(RunArgs("study.toml", "one", {"--jobs", "1"}), folder, log) == 0);
  INFO(engine_test::ReadText(log));
  REQUIRE(engine_test::Run(RunArgs("study.toml", "two", {"--jobs", "2"}), folder, log) == 0);
  const std::string cells = engine_test::ReadText(folder / "one" / "grid" / "cells.csv");
  CHECK(cells == engine_test::ReadText(folder / "two" / "grid" / "cells.csv"));
  CHECK(engine_test::DumpCases(folder / "one" / "cases.sqlite") == engine_test::DumpCases(folder / "two" / "cases.sqlite"));
  const auto summary = ReadJson(folder / "one" / "grid" / "summary.json");
  CHECK(summary["counts"]["cells"] == 6);
  CHECK(summary["counts"]["infeasible"] == 2);
  CHECK(summary["counts"]["failed"] == 0);
  CHECK(summary["counts"]["feasible"].get<int>() + summary["counts"]["infeasible"].get<int>() == 6);
  CHECK(cells.find(",0.15,30,infeasible,2,0,") != std::string::npos);
  CHECK(cells.find(",0.15,40,infeasible,2,0,") != std::string::npos);
  CHECK(engine_test::ReadText(folder / "one" / "grid" / "optimum.gp").find("'infeasible (2 cells)'") == std::string::npos);
  CHECK(engine_test::ReadText(folder / "one" / "grid" / "optimum.gp").find("\"infeasible (2 cells)\"") != std::string::npos);
  for (const char* file : {"optimum.png", "optimum.svg", "active_constraints.png", "active_constraints.svg"})
    CHECK(fs::file_size(folder / "one" / "grid" / file) > 1000);

  // An interrupted run: the database holds round 0 and part of round 1 (cells 0 and 1; cell 3
  // of round 1 and the later rounds missing), as a kill between two commits leaves it.
  // --resume replays the rounds, evaluates the missing cells and writes the same cells.csv.
  fs::copy(folder / "one", folder / "resumed", fs::copy_options::recursive);
  Execute(folder / "resumed" / "cases.sqlite", "DELETE FROM cases WHERE case_id >= 2");
  REQUIRE(engine_test::Run(RunArgs("study.toml", "resumed", {"--resume", "--jobs", "2"}), folder, log) == 0);
  CHECK(engine_test::ReadText(folder / "resumed" / "grid" / "cells.csv") == cells);
  CHECK(engine_test::DumpCases(folder / "resumed" / "cases.sqlite") == engine_test::DumpCases(folder / "one" / "cases.sqlite"));
  CHECK(ReadJson(folder / "resumed" / "summary.json")["sections"][0]["evaluated_cases"] == 4);
  // The same partial database left in the work folder of a run killed before it finished
  // (no output folder yet): --resume continues it and removes the work folder.
  fs::create_directories(folder / ".killed.cases");
  engine_test::WriteText(folder / ".killed.cases" / "clutchopt-work-folder.txt", "interrupted\n");
  fs::copy_file(folder / "one" / "cases.sqlite", folder / ".killed.cases" / "cases.sqlite");
  Execute(folder / ".killed.cases" / "cases.sqlite", "DELETE FROM cases WHERE case_id IN (1, 3, 4, 5)");
  CHECK(engine_test::Run(RunArgs("study.toml", "killed", {}), folder, log) == 2);  // refused without --resume
  REQUIRE(engine_test::Run(RunArgs("study.toml", "killed", {"--resume", "--jobs", "2"}), folder, log) == 0);
  CHECK(engine_test::ReadText(folder / "killed" / "grid" / "cells.csv") == cells);
  CHECK(ReadJson(folder / "killed" / "summary.json")["sections"][0]["evaluated_cases"] == 4);
  CHECK_FALSE(fs::exists(folder / ".killed.cases"));
  fs::remove_all(folder);
}

TEST_CASE("clutchopt run refuses a bad optimum_surface with exit code 2 and writes nothing", "[optimum_surface]") {
  const fs::path folder = engine_test::MakeTempFolder("optimum_surface_bad");
  const fs::path log = folder / "log.txt";
  engine_test::WriteText(folder / "study.toml",
                         "name = \"surface\"\n" + SurfaceSection(R"({ axis = "spring.preload", from = 1000.0, to = 2000.0, points = 3 })",
                                                                 kStrokeAxis));
  CHECK(engine_test::Run(RunArgs("study.toml", "out", {}), folder, log) == 2);
  const std::string message = engine_test::ReadText(log);
  INFO(message);
  CHECK(message.find("study.toml:4: optimum_surface[1].x.axis: 'spring.preload' is also design variable[1]") != std::string::npos);
  CHECK(std::count(message.begin(), message.end(), '\n') == 1);
  CHECK_FALSE(fs::exists(folder / "out"));
  CHECK_FALSE(fs::exists(folder / ".out.cases"));
  fs::remove_all(folder);
}

TEST_CASE("the shipped surface_of_optima study reads: 19 x 19 cells over two packaging limits", "[optimum_surface]") {
  const std::string path = CLUTCHOPT_SOURCE_DIR "/studies/surface_of_optima.toml";
  const toml::table root = toml::parse_file(path);
  const TomlContext context{*root["optimum_surface"][0].as_table(), path, "optimum_surface[1]"};
  const OptimumSurfaceSpec spec = ReadOptimumSurfaceSpec(context, {});
  CHECK(spec.CellCount() == 361);
  CHECK(spec.x.axis == "constraint.stroke");
  CHECK(spec.y.axis == "constraint.preload_deflection");
  CHECK(spec.problem.design.variables.size() == 6);
}

}  // namespace studies_optimum_surface_test
