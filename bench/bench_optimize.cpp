// Problem 1 (studies/optimize_sizing.toml, spring and lever sizing) solved to the same
// optimum by Ipopt with exact Jet gradients, NLopt SLSQP with exact Jet gradients, and
// derivative-free NLopt COBYLA (plus MMA and BOBYQA for reference), from the paper's
// design and from seeded random starts. Counters: model evaluations (function +
// gradient), gradient evaluations, the objective and its gap to Ipopt's optimum.
//   bench_optimize --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>

#include "optimize/quasi_static_design.hpp"
#include "optimize/solver.hpp"
#include "studies/optimize_section.hpp"

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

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

const std::vector<std::string> kAlgorithms = {"ipopt", "slsqp", "cobyla", "mma", "bobyqa"};
const std::vector<std::string> kDiaphragms = {"upward", "downward"};

/// Solves Problem 1 with `algorithm`; start 0 = the paper's design, start s > 0 = the
/// s-th seeded uniform random point in the bounds.
void BM_Problem1(benchmark::State& state) {
  const std::string algorithm = kAlgorithms[static_cast<std::size_t>(state.range(0))];
  const std::string diaphragm = kDiaphragms[static_cast<std::size_t>(state.range(1))];
  const int start = static_cast<int>(state.range(2));
  const OptimizeSectionSpec spec = Section("sizing_" + diaphragm);
  ActuatorParams<double> params;
  params.diaphragm = NamedDiaphragm<double>(diaphragm);
  const QuasiStaticDesignProblem problem(params, spec.design);
  SolverOptions options = spec.options;
  options.start = problem.DesignOf(params);
  options.record_history = false;
  if (start > 0) {  // the random start of index `start` of a multi-start run with this seed
    SolverOptions probe = options;
    probe.algorithm = "slsqp";
    probe.starts = start + 1;
    probe.max_evaluations = 10;
    options.start = Solve(problem, probe).starts.back().start_point;
  }
  SolverOptions reference = options;
  reference.algorithm = "ipopt";
  const double best = Solve(problem, reference).objective;
  options.algorithm = algorithm;
  OptimizationResult result;
  for (auto _ : state) {
    result = Solve(problem, options);
    // (A const lvalue: benchmark 1.7's non-const DoNotOptimize("+m,r") corrupts a double with g++ 12.)
    const double objective = result.objective;
    benchmark::DoNotOptimize(objective);
  }
  state.SetLabel(algorithm + "/" + diaphragm + (start ? "/random start " + std::to_string(start) : "/paper start") + ": " +
                 result.status.substr(0, 40));
  state.counters["model_evaluations"] = result.model_evaluations;
  state.counters["gradient_evaluations"] = result.gradient_evaluations;
  state.counters["objective_Nm"] = result.objective;
  state.counters["gap_to_ipopt_rel"] = std::abs(result.objective - best) / best;
  state.counters["feasible"] = result.feasible ? 1 : 0;
}

}  // namespace

BENCHMARK(BM_Problem1)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}, {0, 1, 2, 3}})
    ->ArgNames({"algorithm", "diaphragm", "start"})
    ->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
