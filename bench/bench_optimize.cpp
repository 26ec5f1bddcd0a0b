// Problem 1 of issue 5 (spring and lever sizing, studies/optimize_sizing.toml sections
// sizing_upward / sizing_downward) solved to the same optimum by Ipopt and NLopt SLSQP
// with exact Jet gradients and by derivative-free NLopt COBYLA (MMA and BOBYQA for
// reference), from the paper's design and from 3 seeded random starts.
//
// Two objectives: the study's least peak motor torque (peak_abs: an epigraph variable
// and two constraints per travel point, the optimum is a vertex of ~7-8 active
// constraints) and, built here in code from the same section, the smoother least motor
// energy per engage-release cycle (cycle_energy, no epigraph variable).
//
// Counting: every call of Problem::Evaluate is one model evaluation, whether plain
// (f, g) or Jet (f, ∇f, g and the whole Jacobian in one pass); BM_ModelEvaluation
// measures what a Jet evaluation costs relative to a plain one. "ipopt-separate" and
// "slsqp-separate" are the drivers before derivatives_at_every_point (plain values, then a
// second, Jet evaluation for derivatives at the same point), kept for the before/after.
//
// "The same optimum": the reference f* is the best objective of Ipopt (tol 1e-10) and SLSQP
// (tol 1e-12) over the four starts among their final points with scaled violation ≤ 1e-10. A run has reached it when its final point has
// scaled violation ≤ 1e-6 and relative gap (f − f*)/f* ≤ 1e-6; evaluations_to_accuracy is
// the first model evaluation of the run's history at which that held (independent of each
// algorithm's stopping test). Runs that never reach it are marked so and not compared.
// Every run uses the study's options (relative tolerance 1e-8, feasibility 1e-6, 5000
// evaluations per start): COBYLA reaches f* to 1e-8 or better wherever it converges; the
// one COBYLA run that does not (cycle_energy, downward, random start 2) stalls at a 3.6e-3
// gap even with a budget of 100 000 evaluations (checked once, 2.4 s), so the budget is left.
// After the benchmarks a markdown summary (medians of CPU time per solve over all
// benchmark iterations) and the COBYLA ratios are printed.
//   bench_optimize --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// takes ~12 min on 2 cores (MMA alone: up to 8 s per solve); for a quick look add
// --benchmark_min_time=0.01 (one solve per case; the counts are deterministic), or
// --benchmark_filter='algorithm:(0|2|4)/' for Ipopt, SLSQP and COBYLA only.
#include <benchmark/benchmark.h>

#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include "optimize/quasi_static_design.hpp"
#include "optimize/solver.hpp"
#include "studies/kinds/optimize_spec.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

constexpr double kAccuracy = 1e-6;           ///< relative objective gap that counts as the optimum
constexpr double kFeasibility = 1e-6;        ///< scaled violation that counts as feasible (the study's)
constexpr double kReferenceFeasibility = 1e-10;  ///< f* only from points this feasible, so that no run beats f* by violating
const std::vector<std::string> kAlgorithms = {"ipopt", "ipopt-separate", "slsqp", "slsqp-separate",
                                              "cobyla", "mma", "bobyqa"};
const std::vector<std::string> kDiaphragms = {"upward", "downward"};
const std::vector<std::string> kObjectives = {"peak_torque", "cycle_energy"};

OptimizeSectionSpec Section(const std::string& name) {
  const std::string path = std::string(CLUTCHOPT_SOURCE_DIR) + "/studies/optimize_sizing.toml";
  const toml::table root = ParseTomlFile(path);
  const toml::array& sections = *root["optimize"].as_array();
  for (std::size_t k = 0; k < sections.size(); ++k) {
    const TomlContext context{*sections[k].as_table(), path, "optimize[" + std::to_string(k + 1) + "]"};
    if (context.RequireString("name") == name) return ReadOptimizeSpec(context);
  }
  throw std::runtime_error("no section " + name);
}

double CpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t k = v.size() / 2;
  return v.size() % 2 ? v[k] : 0.5 * (v[k - 1] + v[k]);
}

/// One (objective, diaphragm): the problem, its options, the four start points and f*.
struct Case {
  std::unique_ptr<QuasiStaticDesignProblem> problem;
  SolverOptions options;
  std::vector<std::vector<double>> starts;  ///< 0 = the paper's design, 1..3 = seeded random
  double reference = 0.0;                   ///< f* [objective unit]
};

Case& GetCase(int objective, int diaphragm) {
  static std::map<std::pair<int, int>, Case> cases;
  const auto key = std::make_pair(objective, diaphragm);
  auto found = cases.find(key);
  if (found != cases.end()) return found->second;
  const std::string name = kDiaphragms[static_cast<std::size_t>(diaphragm)];
  OptimizeSectionSpec spec = Section("sizing_" + name);
  if (kObjectives[static_cast<std::size_t>(objective)] == "cycle_energy") {
    spec.design.objective.measure = ObjectiveMeasure::cycle_energy;
    spec.design.objective.sense = ObjectiveSense::minimize;
    spec.design.objective.scale = 0.0;
  }
  ActuatorParams<double> params;
  params.diaphragm = NamedDiaphragm<double>(name);
  Case c;
  c.problem = std::make_unique<QuasiStaticDesignProblem>(params, spec.design);
  c.options = spec.options;
  c.options.start = c.problem->DesignOf(params);
  c.options.record_history = true;
  SolverOptions probe = c.options;  // the random starts of a 4-start run with the study's seed
  probe.algorithm = "slsqp";
  probe.starts = 4;
  probe.max_evaluations = 10;
  probe.record_history = false;
  for (const auto& s : Solve(*c.problem, probe).starts) c.starts.push_back(s.start_point);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [algorithm, tolerance] : {std::pair<std::string, double>{"ipopt", 1e-10}, {"slsqp", 1e-12}})
    for (const auto& start : c.starts) {
      SolverOptions o = c.options;
      o.algorithm = algorithm;
      o.relative_tolerance = tolerance;
      o.start = start;
      o.record_history = false;
      const OptimizationResult r = Solve(*c.problem, o);
      if (r.max_violation <= kReferenceFeasibility) best = std::min(best, r.objective);
    }
  c.reference = best;
  return cases.emplace(key, std::move(c)).first->second;
}

struct Row {
  int model_evaluations = 0, gradient_evaluations = 0, iterations = -1;
  int evaluations_to_accuracy = -1;  ///< −1: never within kAccuracy
  double gap = 0.0, violation = 0.0, reference = 0.0;
  bool reached = false;
  double evaluation_time_share = 0.0;
  std::vector<double> cpu_seconds;
};
std::map<std::tuple<int, int, int, int>, Row>& Rows() {  // (objective, diaphragm, start, algorithm)
  static std::map<std::tuple<int, int, int, int>, Row> rows;
  return rows;
}

SolverOptions OptionsFor(const std::string& algorithm, SolverOptions options) {
  options.derivatives_at_every_point = algorithm.find("-separate") == std::string::npos;
  options.algorithm = algorithm.substr(0, algorithm.find('-'));
  return options;
}

void BM_Problem1(benchmark::State& state) {
  const int algorithm_index = static_cast<int>(state.range(0));
  const int diaphragm = static_cast<int>(state.range(1));
  const int start = static_cast<int>(state.range(2));
  const int objective = static_cast<int>(state.range(3));
  const std::string algorithm = kAlgorithms[static_cast<std::size_t>(algorithm_index)];
  Case& c = GetCase(objective, diaphragm);
  SolverOptions options = OptionsFor(algorithm, c.options);
  options.start = c.starts[static_cast<std::size_t>(start)];
  Row& row = Rows()[{objective, diaphragm, start, algorithm_index}];
  OptimizationResult result;
  for (auto _ : state) {
    const double begin = CpuSeconds();
    result = Solve(*c.problem, options);
    row.cpu_seconds.push_back(CpuSeconds() - begin);
    // (A const lvalue: benchmark 1.7's non-const DoNotOptimize("+m,r") corrupts a double with g++ 12.)
    const double value = result.objective;
    benchmark::DoNotOptimize(value);
  }
  row.model_evaluations = result.model_evaluations;
  row.gradient_evaluations = result.gradient_evaluations;
  row.iterations = result.iterations;
  row.reference = c.reference;
  row.gap = (result.objective - c.reference) / std::abs(c.reference);
  row.violation = result.max_violation;
  row.reached = row.violation <= kFeasibility && row.gap <= kAccuracy;
  row.evaluations_to_accuracy = -1;
  for (const auto& h : result.history)
    if (h.max_violation <= kFeasibility && (h.objective - c.reference) / std::abs(c.reference) <= kAccuracy) {
      row.evaluations_to_accuracy = h.evaluation;
      break;
    }
  row.evaluation_time_share = result.wall_time_s > 0 ? result.evaluation_time_s / result.wall_time_s : 0.0;
  state.SetLabel(algorithm + "/" + kObjectives[static_cast<std::size_t>(objective)] + "/" +
                 kDiaphragms[static_cast<std::size_t>(diaphragm)] +
                 (start ? "/random start " + std::to_string(start) : "/paper start") + ": " +
                 result.status.substr(0, 30));
  state.counters["model_evaluations"] = result.model_evaluations;
  state.counters["jet_evaluations"] = result.gradient_evaluations;
  state.counters["evaluations_to_accuracy"] = row.evaluations_to_accuracy;
  state.counters["iterations"] = result.iterations;
  state.counters["gap_rel"] = row.gap;
  state.counters["max_violation"] = row.violation;
  state.counters["reached_optimum"] = row.reached ? 1 : 0;
  state.counters["model_time_share"] = row.evaluation_time_share;
}

/// One Problem::Evaluate at the paper's design: plain (jet = 0) or with all derivatives.
std::map<std::tuple<int, int, int>, std::vector<double>>& EvaluationSeconds() {
  static std::map<std::tuple<int, int, int>, std::vector<double>> seconds;
  return seconds;
}

/// jet = 0: plain; 1: Jet of 16 dual parts; 2: Jet of 8 (Evaluate's choice for ≤ 8 variables).
void BM_ModelEvaluation(benchmark::State& state) {
  const int jet = static_cast<int>(state.range(0));
  const int diaphragm = static_cast<int>(state.range(1));
  const int objective = static_cast<int>(state.range(2));
  Case& c = GetCase(objective, diaphragm);
  const std::size_t n = c.problem->NumVariables(), m = c.problem->NumConstraints();
  std::vector<double> x = c.starts[0], g(m), gradient(jet ? n : 0), jacobian(jet ? n * m : 0);
  double f = 0.0;
  const double begin = CpuSeconds();
  for (auto _ : state) {
    const bool ok = jet == 0 ? c.problem->Evaluate(x, f, g, gradient, jacobian)
                             : c.problem->EvaluateWithJetWidth(jet == 1 ? 16 : 8, x, f, g, gradient, jacobian);
    benchmark::DoNotOptimize(ok);
    const double value = f;
    benchmark::DoNotOptimize(value);
  }
  EvaluationSeconds()[{objective, diaphragm, jet}].push_back((CpuSeconds() - begin) /
                                                              static_cast<double>(state.iterations()));
  state.SetLabel(std::string(jet == 0 ? "plain: f, g" : (jet == 1 ? "Jet<16>: f, grad f, g, Jacobian" : "Jet<8>: f, grad f, g, Jacobian")) + " / " +
                 kObjectives[static_cast<std::size_t>(objective)] + "/" + kDiaphragms[static_cast<std::size_t>(diaphragm)] +
                 " (" + std::to_string(m) + " constraints, " + std::to_string(n) + " variables)");
}

std::string Count(int v) { return v < 0 ? "–" : std::to_string(v); }

void PrintSummary() {
  if (Rows().empty()) return;
  std::printf("\n## Problem 1 summary (medians of CPU time per solve; f* reached = violation <= %.0e and gap <= %.0e)\n",
              kFeasibility, kAccuracy);
  for (const auto& [key, seconds] : EvaluationSeconds())
    if (std::get<2>(key) >= 1) {
      const auto plain = EvaluationSeconds().find({std::get<0>(key), std::get<1>(key), 0});
      if (plain == EvaluationSeconds().end()) continue;
      std::printf("model evaluation, %s/%s: plain %.1f us, Jet<%d> %.1f us (Jet / plain = %.2f)\n",
                  kObjectives[static_cast<std::size_t>(std::get<0>(key))].c_str(),
                  kDiaphragms[static_cast<std::size_t>(std::get<1>(key))].c_str(), 1e6 * Median(plain->second),
                  std::get<2>(key) == 1 ? 16 : 8, 1e6 * Median(seconds), Median(seconds) / Median(plain->second));
    }
  std::printf("\n| objective | diaphragm | start | algorithm | evaluations (Jet) | evaluations to f* | iterations | CPU ms | model share | gap (f-f*)/f* | max violation | f* reached |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [key, row] : Rows()) {
    const auto [objective, diaphragm, start, algorithm] = key;
    std::printf("| %s | %s | %s | %s | %d (%d) | %s | %s | %.2f | %.0f %% | %.1e | %.1e | %s |\n",
                kObjectives[static_cast<std::size_t>(objective)].c_str(), kDiaphragms[static_cast<std::size_t>(diaphragm)].c_str(),
                start ? ("random " + std::to_string(start)).c_str() : "paper", kAlgorithms[static_cast<std::size_t>(algorithm)].c_str(),
                row.model_evaluations, row.gradient_evaluations, Count(row.evaluations_to_accuracy).c_str(),
                Count(row.iterations).c_str(), 1e3 * Median(row.cpu_seconds), 100.0 * row.evaluation_time_share, row.gap,
                row.violation, row.reached ? "yes" : "NO");
  }
  // COBYLA evaluations / each gradient-based algorithm's, where both reached f*.
  const int cobyla = 4;
  std::printf("\n| objective | diaphragm | start | COBYLA evals (to f*) | ratio COBYLA / ipopt | / slsqp | / mma | / ipopt-separate | / slsqp-separate |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& [key, row] : Rows()) {
    const auto [objective, diaphragm, start, algorithm] = key;
    if (algorithm != cobyla) continue;
    std::string line;
    for (int other : {0, 2, 5, 1, 3}) {
      const auto found = Rows().find({objective, diaphragm, start, other});
      char cell[96];
      if (found == Rows().end()) std::snprintf(cell, sizeof cell, " | ");
      else if (!row.reached || !found->second.reached) std::snprintf(cell, sizeof cell, " | not comparable (%s missed f*)", !row.reached ? "COBYLA" : kAlgorithms[static_cast<std::size_t>(other)].c_str());
      else
        std::snprintf(cell, sizeof cell, " | %.1f (%.1f)",
                      static_cast<double>(row.model_evaluations) / found->second.model_evaluations,
                      static_cast<double>(row.evaluations_to_accuracy) / found->second.evaluations_to_accuracy);
      line += cell;
    }
    std::printf("| %s | %s | %s | %d (%s)%s |\n", kObjectives[static_cast<std::size_t>(objective)].c_str(),
                kDiaphragms[static_cast<std::size_t>(diaphragm)].c_str(),
                start ? ("random " + std::to_string(start)).c_str() : "paper", row.model_evaluations,
                Count(row.evaluations_to_accuracy).c_str(), line.c_str());
  }
  std::printf("(ratio = COBYLA's evaluations to its stop / the other's, in brackets the same for evaluations to f*)\n");
}

}  // namespace

BENCHMARK(BM_ModelEvaluation)
    ->ArgsProduct({{0, 1, 2}, {0, 1}, {0, 1}})
    ->ArgNames({"jet", "diaphragm", "objective"})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK(BM_Problem1)
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6}, {0, 1}, {0, 1, 2, 3}, {0, 1}})
    ->ArgNames({"algorithm", "diaphragm", "start", "objective"})
    ->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  PrintSummary();
  return 0;
}
