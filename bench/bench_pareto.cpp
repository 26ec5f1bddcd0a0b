// The two Pareto methods on studies/pareto_torque_margin.toml (section `upward` or `downward`):
// model evaluations and wall time to reach 99 % of the best known hypervolume, side by side.
//
// The best known front is the non-dominated union of a dense epsilon-constraint run (41
// points) and a long NSGA-II run (48 × 301 designs); the reference point is its worst value
// per objective plus 10 % of its range (as the [[pareto]] section's default). Then:
//   epsilon-constraint: the whole method for points = 5, 9, 15, 25, 41, 81 (its front is only
//     complete at the end of the chains), hypervolume ratio, evaluations and time of each;
//   NSGA-II (the study's settings: 48 per generation, seed 1): the archive's hypervolume after
//     every generation, the first generation reaching 99 %.
// Both serially on one thread (the study runs them on the engine; see docs/pareto.md).
// The table is printed first; the Google Benchmark timings of single runs follow.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "optimize/epsilon_constraint.hpp"
#include "optimize/nsga2.hpp"
#include "studies/kinds/pareto_section.hpp"
#include "studies/io/parameter_file.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

using namespace clutchopt;
using namespace clutchopt::optimize;

namespace {

struct Setup {
  toml::table root;
  ResolvedParameters params;
  ParetoSpec spec;
  std::unique_ptr<QuasiStaticMultiObjectiveProblem> problem;
  std::vector<double> reference;
  double best = 0.0;
};

Setup& TheSetup(const std::string& section = "upward") {
  static Setup setup = [&] {
    Setup s;
    s.root = ParseTomlFile(CLUTCHOPT_SOURCE_DIR "/studies/pareto_torque_margin.toml");
    const toml::array* sections = s.root["pareto"].as_array();
    for (std::size_t i = 0; sections && i < sections->size(); ++i) {
      const TomlContext context{*(*sections)[i].as_table(), "pareto_torque_margin.toml", "pareto[" + std::to_string(i + 1) + "]"};
      if (context.String("name").value_or("") != section) continue;
      s.spec = ReadParetoSpec(context, s.params);
      s.problem = MakeParetoProblem(s.spec, s.params);
    }
    if (!s.problem) throw std::runtime_error("pareto_torque_margin.toml: no section " + section);
    return s;
  }();
  return setup;
}

std::vector<std::vector<double>> FrontPoints(const MultiObjectiveProblem& problem, const std::vector<EvaluatedDesign>& designs) {
  std::vector<std::vector<double>> front;
  for (std::size_t i : FrontOf(problem, designs)) front.push_back(MinimizationForm(problem, designs[i].objectives));
  return front;
}

std::vector<EvaluatedDesign> DesignsOf(const std::vector<EpsilonPoint>& points) {
  std::vector<EvaluatedDesign> designs;
  for (const auto& p : points) designs.push_back(p.design);
  return designs;
}

int EvaluationsOf(const std::vector<EpsilonPoint>& points) {
  int total = 0;
  for (const auto& p : points) total += p.model_evaluations;
  return total;
}

double Seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void PrintTable(Setup& s) {
  const auto& problem = *s.problem;
  // Best known front and reference point.
  EpsilonOptions dense{41, problem.StartDesign()};
  auto designs = DesignsOf(RunEpsilonConstraint(problem, dense, s.spec.solver));
  Nsga2Options long_run = s.spec.nsga2;
  long_run.generations = 300;
  const auto archive = RunNsga2(problem, long_run, s.spec.solver.feasibility_tolerance);
  designs.insert(designs.end(), archive.begin(), archive.end());
  const auto best_front = FrontPoints(problem, designs);
  const auto ideal = IdealPoint(best_front), nadir = NadirPoint(best_front);
  for (std::size_t i = 0; i < ideal.size(); ++i) s.reference.push_back(nadir[i] + 0.1 * (nadir[i] - ideal[i]));
  s.best = Hypervolume(best_front, s.reference);
  std::printf("best known front: %zu points, hypervolume %.6g against (%.6g, %.6g) in minimisation form\n\n",
              best_front.size(), s.best, s.reference[0], s.reference[1]);
  std::printf("| method | setting | front points | hypervolume / best known | model evaluations | wall time, s |\n");
  std::printf("|---|---|---|---|---|---|\n");
  for (int points : {5, 9, 15, 25, 41, 81}) {
    const auto begin = std::chrono::steady_clock::now();
    const auto result = RunEpsilonConstraint(problem, {points, problem.StartDesign()}, s.spec.solver);
    const double seconds = Seconds(begin);
    const auto front = FrontPoints(problem, DesignsOf(result));
    std::printf("| epsilon-constraint (%s) | points = %d | %zu | %.4f | %d | %.3f |\n", s.spec.solver.algorithm.c_str(), points,
                front.size(), Hypervolume(front, s.reference) / s.best, EvaluationsOf(result), seconds);
  }
  // NSGA-II generation by generation (the study's population and seed).
  std::vector<double> lower, upper;
  for (const auto& v : problem.Variables()) lower.push_back(v.lower), upper.push_back(v.upper);
  Nsga2Options options = s.spec.nsga2;
  options.generations = 300;
  Nsga2 loop(lower, upper, options);
  std::vector<EvaluatedDesign> all;
  // The time of the method alone (Ask, evaluations, Tell), without the front and hypervolume
  // computed here after every generation for the table.
  double seconds = 0.0;
  bool reported99 = false;
  for (;;) {
    const auto begin = std::chrono::steady_clock::now();
    const auto batch = loop.Ask();
    if (batch.empty()) break;
    std::vector<Nsga2Fitness> fitness;
    for (const auto& x : batch) {
      all.push_back(EvaluateDesign(problem, x, s.spec.solver.feasibility_tolerance));
      fitness.push_back(FitnessOf(problem, all.back()));
    }
    loop.Tell(fitness);
    seconds += Seconds(begin);
    const int generation = loop.rounds_asked() - 1;
    const bool milestone = generation == s.spec.nsga2.generations || generation % 40 == 0;
    if (!milestone && reported99) continue;
    const auto front = FrontPoints(problem, all);
    const double ratio = Hypervolume(front, s.reference) / s.best;
    if (ratio >= 0.99 && !reported99) {
      reported99 = true;
      std::printf("| NSGA-II | first generation at 99 %%: %d | %zu | %.4f | %zu | %.3f |\n", generation, front.size(), ratio,
                  all.size(), seconds);
    } else if (milestone) {
      std::printf("| NSGA-II | generations = %d | %zu | %.4f | %zu | %.3f |\n", generation, front.size(), ratio, all.size(),
                  seconds);
    }
  }
  std::printf("\n");
  std::fflush(stdout);
}

void BM_EpsilonConstraint(benchmark::State& state) {
  auto& s = TheSetup();
  const int points = static_cast<int>(state.range(0));
  std::vector<EpsilonPoint> result;
  for (auto _ : state) result = RunEpsilonConstraint(*s.problem, {points, s.problem->StartDesign()}, s.spec.solver);
  state.counters["model_evaluations"] = EvaluationsOf(result);
  state.counters["hypervolume_ratio"] = Hypervolume(FrontPoints(*s.problem, DesignsOf(result)), s.reference) / s.best;
}
BENCHMARK(BM_EpsilonConstraint)->Arg(5)->Arg(15)->Arg(41)->Unit(benchmark::kMillisecond);

void BM_Nsga2(benchmark::State& state) {
  auto& s = TheSetup();
  Nsga2Options options = s.spec.nsga2;
  options.generations = static_cast<int>(state.range(0));
  std::vector<EvaluatedDesign> all;
  for (auto _ : state) all = RunNsga2(*s.problem, options, s.spec.solver.feasibility_tolerance);
  state.counters["model_evaluations"] = static_cast<double>(all.size());
  state.counters["hypervolume_ratio"] = Hypervolume(FrontPoints(*s.problem, all), s.reference) / s.best;
}
BENCHMARK(BM_Nsga2)->Arg(20)->Arg(80)->Arg(300)->Unit(benchmark::kMillisecond);

}  // namespace

int main(int argc, char** argv) {
  PrintTable(TheSetup());
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
