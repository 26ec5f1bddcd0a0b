// The [[doe]] section kind: case inputs from the design, outputs equal to direct model
// evaluations and scenario runs, failed cases, summary statistics against a hand
// computation, the products, bad specs, and the shipped studies/doe_sizing.toml.
// The cases are evaluated by a plain serial loop here (test-only); the study engine
// evaluates them in production.
#include <catch2/catch.hpp>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "model/aiding_force.hpp"
#include "model/quasi_static.hpp"
#include "optimize/pid_tuning.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "studies/kinds/doe_section.hpp"
#include "studies/io/input_error.hpp"
#include "studies/io/json.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"
#include "tests/support/input_error_of.hpp"
#include "tests/support/study_section.hpp"
#include "tests/support/temporary_directory.hpp"
#include "tests/support/text_file.hpp"

namespace studies_doe_section_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
namespace fs = std::filesystem;
using clutchopt::testing::ReadTextFile;

namespace {

// The spec of the one [[doe]] section of `text`.
DoeSpec Read(const std::string& text, const ResolvedParameters& params = {}) {
  const clutchopt::testing::StudySection section(text);
  return ReadDoeSpec(section.Context("doe"), params);
}

// Test-only serial evaluation of every case, as the engine records them.
std::vector<engine::CaseRecord> RunSerially(const engine::CaseSection& cases) {
  std::vector<engine::CaseRecord> records;
  for (std::int64_t id = 0; id < cases.CaseCount(); ++id) {
    engine::CaseRecord record;
    record.id = id;
    record.worker = "test";
    record.inputs = cases.CaseInputs(id);
    try {
      record.outputs = cases.Evaluate(id, record.inputs);
      record.done = true;
      for (double v : record.outputs) record.done = record.done && std::isfinite(v);
      if (!record.done) record.error = "non-finite output", record.outputs.clear();
    } catch (const std::exception& error) {
      record.error = error.what();
    }
    records.push_back(record);
  }
  return records;
}

fs::path TempFolder() { return clutchopt::testing::MakeTemporaryDirectory("doe_test"); }

const char* kQuasiStatic = R"([[doe]]
name = "qs"
method = "latin-hypercube"
samples = 12
seed = 3
factors = [ { parameter = "spring.preload", from = 2000.0, to = 5000.0 },
            { parameter = "lever.spring_attachment_arm_mm", from = 20.0, to = 40.0 } ]
at = { lever_angle_rad = 0.1 }
outputs = ["aiding_force_N", "min_fail_safe_margin_N", "peak_motor_current_engaging_A"]
)";

}  // namespace

TEST_CASE("doe full factorial: inputs are every level combination in SI units", "[doe]") {
  const DoeSpec spec = Read(R"([[doe]]
name = "ff"
method = "full-factorial"
factors = [ { parameter = "spring.preload", from = 1000.0, to = 3000.0, levels = 3 },
            { parameter = "lever.slider_arm_mm", from = 150.0, to = 210.0, levels = 4 } ]
outputs = ["aiding_force_N"]
)");
  const auto cases = MakeDoeCases(spec, {});
  REQUIRE(cases->CaseCount() == 12);
  CHECK(cases->InputColumns() == std::vector<std::string>{"spring.preload_N", "lever.slider_arm_m"});
  std::set<std::pair<double, double>> seen;
  for (std::int64_t id = 0; id < 12; ++id) {
    const auto x = cases->CaseInputs(id);
    const double preload = 1000.0 + 1000.0 * double(id / 4);
    const double slider = 0.150 + 0.020 * double(id % 4);
    CHECK(x[0] == Approx(preload).epsilon(1e-15));
    CHECK(x[1] == Approx(slider).epsilon(1e-14));
    seen.insert({x[0], x[1]});
  }
  CHECK(seen.size() == 12);
}

TEST_CASE("doe latin hypercube and sobol inputs: bounds and seed and order independence", "[doe]") {
  const DoeSpec a = Read(kQuasiStatic);
  std::string text = kQuasiStatic;
  text.replace(text.find("seed = 3"), 8, "seed = 4");
  const DoeSpec b = Read(text);
  const auto cases_a = MakeDoeCases(a, {});
  const auto again = MakeDoeCases(a, {});
  const auto cases_b = MakeDoeCases(b, {});
  int differing = 0;
  for (std::int64_t id = 11; id >= 0; --id) {
    const auto x = cases_a->CaseInputs(id);
    CHECK(x == again->CaseInputs(id));
    differing += x != cases_b->CaseInputs(id) ? 1 : 0;
    CHECK(x[0] >= 2000.0);
    CHECK(x[0] <= 5000.0);
    CHECK(x[1] >= 0.020);
    CHECK(x[1] <= 0.040);
  }
  CHECK(differing == 12);
  CHECK(cases_a->Signature() == again->Signature());
  CHECK(cases_a->Signature() != cases_b->Signature());

  std::string sobol = kQuasiStatic;
  sobol.replace(sobol.find("latin-hypercube"), 15, "sobol");
  const auto s1 = MakeDoeCases(Read(sobol), {});
  sobol.replace(sobol.find("seed = 3"), 8, "digital_shift = false");
  const auto plain = MakeDoeCases(Read(sobol), {});
  // Sobol's x_0 = (0, 0) is every factor at `from`; x_1 = (1/2, 1/2) the middle of both ranges.
  CHECK(plain->CaseInputs(0)[0] == 2000.0);
  CHECK(plain->CaseInputs(0)[1] == Approx(0.020).epsilon(1e-15));
  CHECK(plain->CaseInputs(1)[0] == 3500.0);
  CHECK(plain->CaseInputs(1)[1] == Approx(0.030).epsilon(1e-15));
  CHECK(s1->CaseInputs(0) != plain->CaseInputs(0));
}

TEST_CASE("doe quasi-static and over-travel outputs equal direct model evaluations", "[doe]") {
  const DoeSpec spec = Read(kQuasiStatic);
  const auto cases = MakeDoeCases(spec, {});
  REQUIRE(cases->OutputColumns() ==
          std::vector<std::string>{"aiding_force_N", "min_fail_safe_margin_N", "peak_motor_current_engaging_A"});
  for (std::int64_t id = 0; id < cases->CaseCount(); ++id) {
    const auto x = cases->CaseInputs(id);
    const auto y = cases->Evaluate(id, x);
    ActuatorParams<double> p;
    p.spring.preload = x[0];
    p.lever.spring_attachment_arm = x[1];
    // Fseq from the closed form of eqs. (11)-(13), (33), independent of the composed model.
    CHECK(y[0] == Approx(AidingForceClosedForm(p.spring, p.lever, 0.1)).epsilon(1e-12));
    // Problem 1's figures by hand: the peak current on 401 points over lp in [0, lp*],
    // Fn(lp*) = 3000 N; the least margin (exact in the figures) on 4001 points over
    // [kiss point, lp*], both ends included (1.5 um apart: within 1e-6 of the minimum).
    const double end = PistonTravelForNormalForce(p.diaphragm, 3000.0);
    double margin = 1e300, current = 0.0;
    for (int k = 0; k <= 400; ++k) {
      const double lp = end * k / 400.0;
      const auto q = EvaluateQuasiStatic(p, std::atan(lp / p.lever.piston_arm));
      current = std::max(current, std::abs(q.motor_current_engaging));
    }
    const double kiss = p.diaphragm.kiss_point;
    for (int k = 0; k <= 4000; ++k) {
      const double lp = kiss + (end - kiss) * k / 4000.0;
      const auto q = EvaluateQuasiStatic(p, std::atan(lp / p.lever.piston_arm));
      margin = std::min(margin, q.piston_force - q.aiding_force);
    }
    CHECK(y[1] == Approx(margin).epsilon(1e-6));
    CHECK(y[2] == Approx(current).epsilon(1e-12));
  }
}

TEST_CASE("doe closed-loop metrics equal a direct scenario run", "[doe]") {
  const DoeSpec spec = Read(R"([[doe]]
name = "cl"
method = "latin-hypercube"
samples = 2
factors = [ { parameter = "spring.preload", from = 3000.0, to = 4000.0 } ]
scenarios = [ { name = "up", target_normal_force_N = 2500.0, duration_s = 0.5 },
              { name = "fast", target_normal_force_N = 2500.0, duration_s = 0.5, integrator = "rk4", rk4_step_s = 5e-5 } ]
outputs = ["up.t90_s", "up.peak_electrical_power_W", "up.energy_J", "up.itae_normal_force_N_s2", "fast.t90_s"]
)");
  const auto cases = MakeDoeCases(spec, {});
  const auto x = cases->CaseInputs(1);
  const auto y = cases->Evaluate(1, x);
  ForceAidedSystem<double> system;
  system.actuator.spring.preload = x[0];
  const Scenario step = optimize::NormalForceStepScenario(0.01, 0.5, 1e-3, 2500.0);
  AdaptiveOptions options{.relative_tolerance = 1e-6, .absolute_tolerance = 1e-8};
  const auto trajectory = SimulateAdaptive(system, step, options);
  const auto m = EvaluateManoeuvre(trajectory, 0.01, 0.5, 2500.0, system.actuator.diaphragm.kiss_point);
  REQUIRE(m.t90_s);
  CHECK(y[0] == *m.t90_s);
  CHECK(y[1] == m.peak_electrical_power_W);
  CHECK(y[2] == m.energy_J);
  CHECK(y[3] == m.itae_normal_force_N_s2);
  // The fixed-step RK4 run of the same step is an independent integrator: t90 agrees to
  // well within one 1 ms sample.
  CHECK(y[4] == Approx(y[0]).margin(2e-4));
  CHECK(y[0] > 0.02);
  CHECK(y[0] < 0.5);
}

TEST_CASE("doe: parameters the model refuses fail that case and not the study", "[doe]") {
  // l0 = 30, 60, 90 mm with l2 = 70 mm: the last case (l0 >= l2) is impossible.
  const DoeSpec spec = Read(R"([[doe]]
name = "fail"
method = "full-factorial"
factors = [ { parameter = "lever.spring_attachment_arm_mm", from = 30.0, to = 90.0, levels = 3 } ]
outputs = ["aiding_force_N"]
)");
  const auto cases = MakeDoeCases(spec, {});
  const auto records = RunSerially(*cases);
  REQUIRE(records.size() == 3);
  CHECK(records[0].done);
  CHECK(records[1].done);
  CHECK_FALSE(records[2].done);
  CHECK(records[2].outputs.empty());
  CHECK_THAT(records[2].error, Catch::Contains("lever.spring_attachment_arm") && Catch::Contains("impossible geometry"));
  const auto statistics = ComputeDoeStatistics(spec, records);
  CHECK(statistics.done == 2);
  CHECK(statistics.failed == 1);
}

TEST_CASE("doe summary statistics and best feasible case match a hand computation", "[doe]") {
  std::string text = kQuasiStatic;
  text += "objective = { output = \"peak_motor_current_engaging_A\", sense = \"minimize\" }\n"
          "constraints = [ { output = \"min_fail_safe_margin_N\", min = 0.0 } ]\n";
  const DoeSpec spec = Read(text);
  const auto cases = MakeDoeCases(spec, {});
  auto records = RunSerially(*cases);
  // One failed record (as the engine would hand it) and the records out of order.
  records[4].done = false;
  records[4].outputs.clear();
  records[4].error = "made to fail";
  std::swap(records[0], records[7]);
  const auto s = ComputeDoeStatistics(spec, records);
  CHECK(s.cases == 12);
  CHECK(s.done == 11);
  CHECK(s.failed == 1);
  for (std::size_t o = 0; o < 3; ++o) {
    double low = 1e300, high = -1e300, sum = 0.0;
    int count = 0;
    for (const auto& r : records)
      if (r.done) low = std::min(low, r.outputs[o]), high = std::max(high, r.outputs[o]), sum += r.outputs[o], ++count;
    CHECK(s.outputs[o].count == count);
    CHECK(s.outputs[o].min == low);
    CHECK(s.outputs[o].max == high);
    CHECK(s.outputs[o].mean == Approx(sum / count).epsilon(1e-14));
  }
  std::int64_t best = -1, feasible = 0;
  double best_current = 1e300;
  for (const auto& r : records)
    if (r.done && r.outputs[1] >= 0.0) {
      ++feasible;
      if (r.outputs[2] < best_current) best_current = r.outputs[2], best = r.id;
    }
  CHECK(s.feasible == feasible);
  REQUIRE(s.best);
  CHECK(records[*s.best].id == best);

  // The written summary says the same; cases.csv has one row per case, in id order.
  const fs::path folder = TempFolder();
  {
    OutputDirectory out(folder / "result");
    const Json summary = WriteDoeProducts(spec, records, out, "qs");
    out.Commit();
    CHECK(summary["counts"]["done"] == 11);
    CHECK(summary["counts"]["failed"] == 1);
    CHECK(summary["statistics"]["aiding_force_N"]["max"].get<double>() == s.outputs[0].max);
    CHECK(summary["best_feasible"]["case_id"] == best);
  }
  const std::string csv = ReadTextFile(folder / "result/qs/cases.csv");
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);
  CHECK(line == "case_id,spring.preload_N,lever.spring_attachment_arm_m,aiding_force_N,min_fail_safe_margin_N,"
                "peak_motor_current_engaging_A,status,error");
  int row = 0;
  while (std::getline(lines, line)) {
    CHECK(line.rfind(std::to_string(row) + ",", 0) == 0);
    if (row == 4) CHECK(line.find(",,,,failed,\"made to fail\"") != std::string::npos);
    ++row;
  }
  CHECK(row == 12);
  const Json written = Json::parse(ReadTextFile(folder / "result/qs/summary.json"));
  CHECK(written["statistics"]["min_fail_safe_margin_N"]["mean"].get<double>() == s.outputs[1].mean);
  for (const char* file : {"scatter_matrix.gp", "scatter_matrix.png", "scatter_matrix.svg", "main_effects.csv",
                           "main_effects.gp", "main_effects.png", "main_effects.svg"})
    CHECK(fs::file_size(folder / "result/qs" / file) > 0);
  fs::remove_all(folder);
}

// The scatter matrix reads cases.csv once, into $drawn, and each panel plots two of its
// columns. Checked against cases.csv itself: gnuplot runs the script's lines up to the
// datablock and prints it, every row must be the file's row as written (a failed case's
// outputs empty), and each panel's two columns must be, by cases.csv's header, the factor
// of its column and the output of its row.
TEST_CASE("doe scatter matrix: one read of cases.csv and each panel its factor and output", "[doe]") {
  const DoeSpec spec = Read(kQuasiStatic);
  auto records = RunSerially(*MakeDoeCases(spec, {}));
  records[4].done = false;
  records[4].outputs.clear();
  records[4].error = "made to fail";
  const clutchopt::testing::TemporaryDirectory folder("doe_scatter");
  {
    OutputDirectory out(folder.path() / "result");
    WriteDoeProducts(spec, records, out, "qs");
    out.Commit();
  }
  const fs::path qs = folder.path() / "result/qs";
  const std::vector<std::string> csv = clutchopt::testing::TextLines(ReadTextFile(qs / "cases.csv"));
  const auto fields = [](const std::string& line) {
    std::vector<std::string> cells;
    std::stringstream stream(line);
    for (std::string cell; std::getline(stream, cell, ',');) {
      const auto first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
      cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
    }
    if (!line.empty() && line.back() == ',') cells.push_back("");
    return cells;
  };
  const std::vector<std::string> header = fields(csv.at(0));
  const std::size_t factors = spec.factors.size(), outputs = spec.outputs.size();

  // The lines up to the datablock, then its rows printed into drawn.txt.
  const std::vector<std::string> script = clutchopt::testing::TextLines(ReadTextFile(qs / "scatter_matrix.gp"));
  std::string probe;
  std::vector<std::string> plots;
  bool in_block = true;
  for (const auto& line : script) {
    if (in_block) probe += line + "\n";
    if (line == "unset table") in_block = false;
    if (line.rfind("plot ", 0) == 0) plots.push_back(line);
  }
  REQUIRE_FALSE(in_block);
  probe += "set print 'drawn.txt'\ndo for [i=1:|$drawn|] { print $drawn[i] }\nunset print\n";
  clutchopt::testing::WriteTextFile(qs / "probe.gp", probe);
  REQUIRE(std::system(("cd '" + qs.string() + "' && gnuplot probe.gp").c_str()) == 0);
  const std::vector<std::string> drawn = clutchopt::testing::TextLines(ReadTextFile(qs / "drawn.txt"));
  REQUIRE(drawn.size() == records.size());  // 12 cases, all drawn
  for (std::size_t row = 0; row < drawn.size(); ++row) {
    const std::vector<std::string> file = fields(csv.at(row + 1)), block = fields(drawn[row]);
    REQUIRE(block.size() == factors + outputs);
    for (std::size_t c = 0; c < block.size(); ++c) CHECK(block[c] == file.at(c + 1));  // column c + 1 is cases.csv's c + 2
  }
  CHECK(fields(drawn[4]).back().empty());  // the failed case's outputs

  // One read of cases.csv (the datablock), then one panel per (output, factor), rows first,
  // once for the PNG and once for the SVG.
  const std::size_t panels = factors * outputs;
  REQUIRE(plots.size() == 1 + 2 * panels);
  CHECK(plots[0].find("'cases.csv'") != std::string::npos);
  for (std::size_t p = 1; p < plots.size(); ++p) {
    CHECK(plots[p].find("cases.csv") == std::string::npos);
    unsigned x = 0, y = 0;
    REQUIRE(std::sscanf(plots[p].c_str(), "plot $drawn using %u:%u", &x, &y) == 2);
    // $drawn's column k is cases.csv's column k + 1, header[k] (header[0] is case_id).
    const std::size_t panel = (p - 1) % panels;
    CHECK(header.at(x) == spec.factors[panel % factors].column);
    CHECK(header.at(y) == spec.Names()[panel / factors]);
  }
}

TEST_CASE("doe main effects: per-level means of a full factorial", "[doe]") {
  const DoeSpec spec = Read(R"([[doe]]
name = "me"
method = "full-factorial"
factors = [ { parameter = "spring.preload", from = 1000.0, to = 3000.0, levels = 3 },
            { parameter = "spring.stiffness", from = 5e4, to = 9e4, levels = 2 } ]
at = { lever_angle_rad = 0.1 }
outputs = ["aiding_force_N"]
)");
  const auto records = RunSerially(*MakeDoeCases(spec, {}));
  const auto effects = ComputeDoeMainEffects(spec, records);
  REQUIRE(effects.factors.size() == 2);
  REQUIRE(effects.factors[0].count == std::vector<std::int64_t>{2, 2, 2});
  // Level k of the preload: cases 2k and 2k + 1 (the stiffness varies fastest).
  for (std::size_t k = 0; k < 3; ++k)
    CHECK(effects.factors[0].mean[0][k] == Approx(0.5 * (records[2 * k].outputs[0] + records[2 * k + 1].outputs[0])));
  CHECK(effects.factors[1].mean[0][1] ==
        Approx((records[1].outputs[0] + records[3].outputs[0] + records[5].outputs[0]) / 3.0));
  CHECK(effects.factors[0].centre[2] == 3000.0);
}

TEST_CASE("bad doe specs give one message with file line and field", "[doe]") {
  using Catch::StartsWith;
  const std::string head = "[[doe]]\nname = \"bad\"\nmethod = \"latin-hypercube\"\nsamples = 10\n";
  const std::string factor = "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0 } ]\n";
  const std::string output = "outputs = [\"aiding_force_N\"]\n";
  auto message = [](const std::string& text) {
    try {
      Read(text);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("no error");
  };
  // Unknown parameter, with the nearest name.
  CHECK_THAT(message(head + "factors = [ { parameter = \"spring.prelod\", from = 1.0, to = 2.0 } ]\n" + output),
             StartsWith("study.toml:5: doe[1].factors[1].parameter: unknown parameter 'spring.prelod'; did you mean 'spring.preload'?"));
  // from >= to.
  CHECK_THAT(message(head + "factors = [ { parameter = \"spring.preload\", from = 3000.0, to = 3000.0 } ]\n" + output),
             StartsWith("study.toml:5: doe[1].factors[1].to: 3000 N must be greater than from = 3000 N"));
  // Outside the parameter's range, in the mm of the key.
  CHECK_THAT(message(head + "factors = [ { parameter = \"lever.slider_arm_mm\", from = 100.0, to = 1200.0 } ]\n" + output),
             StartsWith("study.toml:5: doe[1].factors[1].to: 1200 mm is out of range; allowed [0.1, 1000] mm"));
  // Unknown output, and an unknown scenario.
  CHECK_THAT(message(head + factor + "outputs = [\"aiding_force_N\",\n  \"aiding_forse_N\"]\n"),
             StartsWith("study.toml:7: doe[1].outputs[2]: unknown output 'aiding_forse_N'; expected a quasi-static output"));
  CHECK_THAT(message(head + factor + "outputs = [\"step.t90_s\"]\n"),
             StartsWith("study.toml:6: doe[1].outputs[1]: 'step.t90_s' names scenario 'step', which is not declared"));
  // Zero samples; too many cases.
  CHECK_THAT(message("[[doe]]\nname = \"bad\"\nmethod = \"sobol\"\nsamples = 0\n" + factor + output),
             StartsWith("study.toml:4: doe[1].samples: 0 is out of range; allowed [1, 1000000]"));
  CHECK_THAT(message("[[doe]]\nname = \"bad\"\nmethod = \"sobol\"\nsamples = 1000001\n" + factor + output),
             StartsWith("study.toml:4: doe[1].samples: 1000001 is out of range; allowed [1, 1000000]"));
  CHECK_THAT(message("[[doe]]\nname = \"bad\"\nmethod = \"full-factorial\"\n"
                     "factors = [ { parameter = \"spring.preload\", from = 1.0, to = 2.0, levels = 1000 },\n"
                     "            { parameter = \"spring.stiffness\", from = 1.0, to = 2.0, levels = 1000 },\n"
                     "            { parameter = \"lever.inertia\", from = 0.001, to = 0.002, levels = 2 } ]\n" + output),
             StartsWith("study.toml:4: doe[1].factors: the full factorial 1000 x 1000 x 2 has more than 1000000 cases"));
  // Levels missing in a full factorial; an objective on an output not listed.
  CHECK_THAT(message("[[doe]]\nname = \"bad\"\nmethod = \"full-factorial\"\n" + factor + output),
             StartsWith("study.toml:4: doe[1].factors[1].levels: missing"));
  CHECK_THAT(message(head + factor + output + "objective = { output = \"energy_J\" }\n"),
             StartsWith("study.toml:7: doe[1].objective.output: 'energy_J' is not one of the outputs"));
  CHECK_THAT(message(head + factor + output + "colour = 1\n"), StartsWith("study.toml:7: doe[1].colour: unknown key"));
}

// The message of reading a study text's [[doe]] section; empty when it is accepted.
std::string ReadMessage(const std::string& text) { return clutchopt::testing::InputErrorOf([&] { Read(text); }); }

TEST_CASE("doe settings from the field lists: each end of each range accepted, just outside refused", "[doe]") {
  const std::string factor = "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0 } ]\n";
  const std::string output = "outputs = [\"aiding_force_N\"]\n";
  const auto message = &ReadMessage;
  // The setting on line 4 of a sampled design; the expected range written out here.
  struct Range {
    const char* method;
    const char* key;
    long long lower, upper;
    const char* allowed;
  };
  const Range ranges[] = {
      {"latin-hypercube", "samples", 1, 1000000, "[1, 1000000]"},
      {"sobol", "main_effect_bins", 2, 100, "[2, 100]"},
      {"latin-hypercube", "seed", 0, 9223372036854775807LL, "[0, 9223372036854775807]"},
  };
  for (const Range& range : ranges) {
    CAPTURE(range.key);
    const auto section = [&](long long value) {
      const std::string samples = std::string(range.key) == "samples" ? "" : "samples = 8\n";
      return "[[doe]]\nname = \"ends\"\nmethod = \"" + std::string(range.method) + "\"\n" + range.key + " = " +
             std::to_string(value) + "\n" + samples + factor + output;
    };
    CHECK(message(section(range.lower)).empty());
    CHECK(message(section(range.upper)).empty());
    CHECK(message(section(range.lower - 1)) == "study.toml:4: doe[1]." + std::string(range.key) + ": " + std::to_string(range.lower - 1) +
                                                   " is out of range; allowed " + range.allowed);
    if (range.upper < 9223372036854775807LL)
      CHECK(message(section(range.upper + 1)) == "study.toml:4: doe[1]." + std::string(range.key) + ": " +
                                                     std::to_string(range.upper + 1) + " is out of range; allowed " + range.allowed);
  }
  CHECK(Read("[[doe]]\nname = \"ends\"\nmethod = \"sobol\"\nseed = 9223372036854775807\nsamples = 8\n" + factor + output).seed ==
        9223372036854775807ULL);
  CHECK(Read("[[doe]]\nname = \"ends\"\nmethod = \"sobol\"\nmain_effect_bins = 100\nsamples = 8\n" + factor + output).main_effect_bins == 100);
  // A factor's levels (full-factorial): [2, 1000], on the factor's line.
  const auto levels = [&](int value) {
    return "[[doe]]\nname = \"ends\"\nmethod = \"full-factorial\"\n"
           "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0, levels = " +
           std::to_string(value) + " } ]\n" + output;
  };
  CHECK(Read(levels(2)).factors.at(0).levels == 2);
  CHECK(Read(levels(1000)).factors.at(0).levels == 1000);
  CHECK(message(levels(1)) == "study.toml:4: doe[1].factors[1].levels: 1 is out of range; allowed [2, 1000]");
  CHECK(message(levels(1001)) == "study.toml:4: doe[1].factors[1].levels: 1001 is out of range; allowed [2, 1000]");
  // Each method's settings only: refused by the others with the same words as before.
  CHECK(message("[[doe]]\nname = \"m\"\nmethod = \"full-factorial\"\nmain_effect_bins = 4\n" + factor + output) ==
        "study.toml:4: doe[1].main_effect_bins: not used by full-factorial (its main effects are per level)");
  CHECK(message("[[doe]]\nname = \"m\"\nmethod = \"full-factorial\"\nseed = 4\n" + factor + output) ==
        "study.toml:4: doe[1].seed: not used by full-factorial (its cases are the level combinations; give levels per factor)");
  CHECK(message("[[doe]]\nname = \"m\"\nmethod = \"latin-hypercube\"\nsamples = 8\ndigital_shift = false\n" + factor + output) ==
        "study.toml:5: doe[1].digital_shift: only sobol takes digital_shift");
  CHECK(message("[[doe]]\nname = \"m\"\nmethod = \"sobol\"\n" + factor + output) ==
        "study.toml:1: doe[1].samples: missing; sobol needs the number of cases, allowed [1, 1000000]");
  CHECK(message("[[doe]]\nname = \"m\"\nmethod = \"sobol\"\nsamples = 8\n"
                "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0, levels = 3 } ]\n" + output) ==
        "study.toml:5: doe[1].factors[1].levels: only full-factorial takes levels; sobol takes samples");
  CHECK(message("[[doe]]\nname = \"m\"\nmethod = \"sobol\"\nsamples = 8\n"
                "factors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0, level = 3 } ]\n" + output) ==
        "study.toml:5: doe[1].factors[1].level: unknown key; expected one of: parameter, from, to, levels");
}

TEST_CASE("a doe factor's from and to: the parameter's own range, each end accepted, just outside refused", "[doe]") {
  // The ranges of model/spring.hpp, model/lever.hpp and model/ball_screw.hpp written here
  // independently: spring.preload [0, 1e5] N; lever.slider_arm [1e-4, 1] m, in mm for the
  // _mm name; screw.kinetic_friction [0, 1] (dimensionless: no unit shown).
  const std::string head = "[[doe]]\nname = \"ends\"\nmethod = \"latin-hypercube\"\nsamples = 4\n";
  const std::string output = "outputs = [\"aiding_force_N\"]\n";
  const auto factor = [&](const std::string& parameter, const std::string& from, const std::string& to) {
    return head + "factors = [ { parameter = \"" + parameter + "\", from = " + from + ", to = " + to + " } ]\n" + output;
  };
  const auto message = &ReadMessage;
  const std::string at = "study.toml:5: doe[1].factors[1].";
  CHECK(message(factor("spring.preload", "-0.001", "3000.0")) == at + "from: -0.001 N is out of range; allowed [0, 100000] N");
  CHECK(message(factor("spring.preload", "1000.0", "100000.001")) == at + "to: 100000.001 N is out of range; allowed [0, 100000] N");
  const DoeSpec si = Read(factor("spring.preload", "0.0", "100000.0"));
  CHECK(si.factors.at(0).from == 0.0);
  CHECK(si.factors.at(0).to == 100000.0);
  CHECK(message(factor("lever.slider_arm_mm", "0.0999", "200.0")) == at + "from: 0.0999 mm is out of range; allowed [0.1, 1000] mm");
  CHECK(message(factor("lever.slider_arm_mm", "100.0", "1000.001")) == at + "to: 1000.001 mm is out of range; allowed [0.1, 1000] mm");
  const DoeSpec mm = Read(factor("lever.slider_arm_mm", "0.1", "1000.0"));
  CHECK(mm.factors.at(0).from == 1e-4);  // the end as shown is the end itself in SI
  CHECK(mm.factors.at(0).to == 1.0);
  CHECK(message(factor("lever.slider_arm", "0.0000999", "0.2")) == at + "from: 9.99e-05 m is out of range; allowed [0.0001, 1] m");
  CHECK(message(factor("screw.kinetic_friction", "0.0", "1.0000001")) == at + "to: 1.0000001 is out of range; allowed [0, 1]");
  CHECK(message(factor("screw.kinetic_friction", "0.0", "1.0")).empty());
  // The cross-field rule stays: to > from (after both are in range).
  CHECK(message(factor("screw.kinetic_friction", "0.5", "0.5")) == at + "to: 0.5 must be greater than from = 0.5");
  // The case outputs' target_normal_force_N (0, 1e5] N, from their field list.
  const std::string target = head + "target_normal_force_N = ";
  const std::string rest = "\nfactors = [ { parameter = \"spring.preload\", from = 1000.0, to = 3000.0 } ]\n" + output;
  CHECK(message(target + "0.0" + rest) == "study.toml:5: doe[1].target_normal_force_N: 0 is out of range; allowed (0, 100000] N");
  CHECK(message(target + "100000.5" + rest) == "study.toml:5: doe[1].target_normal_force_N: 100000.5 is out of range; allowed (0, 100000] N");
  CHECK(Read(target + "100000.0" + rest).target_normal_force_N == 100000.0);
  CHECK(Read(target + "1e-9" + rest).target_normal_force_N == 1e-9);
}

TEST_CASE("the shipped doe_sizing study reads and its first cases evaluate", "[doe]") {
  const std::string path = std::string(CLUTCHOPT_SOURCE_DIR) + "/studies/doe_sizing.toml";
  const toml::table root = ParseTomlFile(path);
  ParameterBuilder builder;
  if (const toml::table* parameters = root["parameters"].as_table()) builder.AddTable(TomlContext{*parameters, path, "parameters"});
  const ResolvedParameters params = builder.Resolve();
  const toml::array* sections = root["doe"].as_array();
  REQUIRE(sections);
  REQUIRE(sections->size() == 2);
  const std::set<std::string> sizing = {"spring.preload", "spring.stiffness", "lever.slider_arm", "lever.piston_arm",
                                        "lever.spring_pivot_distance", "lever.spring_attachment_arm"};
  std::vector<std::int64_t> counts;
  for (std::size_t k = 0; k < sections->size(); ++k) {
    const TomlContext context{*(*sections)[k].as_table(), path, "doe[" + std::to_string(k + 1) + "]"};
    const DoeSpec spec = ReadDoeSpec(context, params);
    std::set<std::string> factors;
    for (const auto& f : spec.factors) factors.insert(f.parameter);
    CHECK(factors == sizing);
    const auto cases = MakeDoeCases(spec, params);
    counts.push_back(cases->CaseCount());
    const auto outputs = cases->Evaluate(0, cases->CaseInputs(0));
    for (double v : outputs) CHECK(std::isfinite(v));
  }
  CHECK(counts[0] >= 2000);
  CHECK(counts[1] >= 200);
}

// Not run by ctest (hidden tag): evaluates studies/doe_sizing.toml serially and writes its
// products into $CLUTCHOPT_DOE_OUT, printing the time per case. For looking at the
// products before the study engine runs the kind.
TEST_CASE("doe_sizing evaluated serially into CLUTCHOPT_DOE_OUT", "[.][doe-run]") {
  const char* target = std::getenv("CLUTCHOPT_DOE_OUT");
  if (!target) {
    WARN("set CLUTCHOPT_DOE_OUT to the folder to write");
    return;
  }
  const std::string path = std::string(CLUTCHOPT_SOURCE_DIR) + "/studies/doe_sizing.toml";
  const toml::table root = ParseTomlFile(path);
  const ResolvedParameters params = ParameterBuilder().Resolve();
  OutputDirectory out(target);
  const toml::array* sections = root["doe"].as_array();
  REQUIRE(sections);
  for (std::size_t k = 0; k < sections->size(); ++k) {
    const TomlContext context{*(*sections)[k].as_table(), path, "doe[" + std::to_string(k + 1) + "]"};
    const DoeSpec spec = ReadDoeSpec(context, params);
    const auto cases = MakeDoeCases(spec, params);
    const auto start = std::chrono::steady_clock::now();
    const auto records = RunSerially(*cases);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const Json summary = WriteDoeProducts(spec, records, out, spec.name);
    std::printf("%s: %lld cases in %.3f s serially = %.3f ms per case; done %lld, failed %lld\n", spec.name.c_str(),
                static_cast<long long>(records.size()), seconds, 1e3 * seconds / double(records.size()),
                static_cast<long long>(summary["counts"]["done"].get<std::int64_t>()),
                static_cast<long long>(summary["counts"]["failed"].get<std::int64_t>()));
  }
  out.Commit();
}

}  // namespace studies_doe_section_test
