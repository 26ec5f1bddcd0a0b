// Wall time of one diaphragm fit on 10 000 points (FitCurve: initial guess, solve,
// covariance, statistics, downward regions). Run:
//   build/bench/bench_fit --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <sstream>

#include "fit/fit.hpp"
#include "model/diaphragm.hpp"

namespace {

using namespace clutchopt::fit;

constexpr int kPoints = 10000;

ForceTravelData Data(bool normal_force) {
  const auto diaphragm = clutchopt::UpwardDiaphragm<double>();
  std::mt19937_64 random(12345);
  std::normal_distribution<double> noise(0.0, 10.0);
  ForceTravelData data;
  data.file = "bench";
  for (int i = 0; i < kPoints; ++i) {
    const double travel = 8e-3 * i / (kPoints - 1);
    data.travel_m.push_back(travel);
    data.force_N.push_back((normal_force ? clutchopt::NormalForce(diaphragm, travel) : clutchopt::PistonForce(diaphragm, travel)) +
                           noise(random));
    data.weight.push_back(1.0);
    data.branch.push_back(Branch::kLoading);
    data.line.push_back(i + 2);
  }
  return data;
}

void Run(benchmark::State& state, bool normal_force, const std::string& form, const std::string& loss) {
  const ForceTravelData data = Data(normal_force);
  FitOptions options;
  options.form.form = form;
  options.form.degree = 5;
  options.loss = ParseLoss(loss);
  for (auto _ : state) {
    FitResult result = FitCurve(data, options);
    benchmark::DoNotOptimize(result.rss);
    if (!result.converged) state.SkipWithError("fit did not converge");
  }
  state.counters["points"] = kPoints;
}

void BM_Poly5(benchmark::State& state) { Run(state, false, "poly", "squared"); }
void BM_Poly5Huber(benchmark::State& state) { Run(state, false, "poly", "huber:20"); }
void BM_ExpTanh(benchmark::State& state) { Run(state, true, "exp-tanh", "squared"); }
void BM_ExpTanhHuber(benchmark::State& state) { Run(state, true, "exp-tanh", "huber:20"); }
void BM_AlmenLaszlo(benchmark::State& state) { Run(state, false, "almen-laszlo", "squared"); }

void BM_ParseCsv(benchmark::State& state) {
  const ForceTravelData data = Data(false);
  std::ostringstream text;
  text << "travel_mm,force_N\n";
  for (std::size_t i = 0; i < data.size(); ++i) text << data.travel_m[i] * 1e3 << ',' << data.force_N[i] << '\n';
  const std::string csv = text.str();
  for (auto _ : state) benchmark::DoNotOptimize(ParseForceTravelCsv(csv, "bench.csv", {}).size());
}

}  // namespace

BENCHMARK(BM_Poly5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poly5Huber)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanhHuber)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlmenLaszlo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ParseCsv)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
