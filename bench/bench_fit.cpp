// Wall time of one diaphragm fit on 10 000 points (FitCurve: starting values, solve,
// covariance, statistics, downward regions), the new path (one Ceres residual block for
// all points, batch Jets, QR covariance; see fit/fit.cpp) beside the path it replaced
// (ReferenceFitCurve: one residual block per point, ceres::Covariance), in one run. The
// numpy/scipy figures come from bench/bench_fit_python.py on the same data:
//   build/bench/bench_fit --export-data=DIR       # writes DIR/poly.csv, DIR/normal.csv, DIR/clutchopt.json
//   taskset -c 1 build/bench/bench_fit --benchmark_repetitions=9 --benchmark_report_aggregates_only=true
//   env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE taskset -c 1 python3 bench/bench_fit_python.py DIR   # DIR must exist
// BM_*Reference are the old path; BM_Poly5HuberCeres and BM_ExpTanhCeres the Ceres path of
// today's FitCurve that the exact Newton Huber fit and the streaming Levenberg-Marquardt
// fit replaced; BM_Poly5_1e6 is the 1e6-point fit. Run with glibc's
// default allocator (no tunables, no mallopt): a fit that allocates more than glibc's
// 128 KiB trim threshold per call pays page faults in every iteration, and that is part
// of its cost (docs/fit.md: the poly fits allocate ~95-260 KB, no block >= 128 KiB).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include "fit/fit.hpp"
#include "tests/support/reference_fit.hpp"
#include "tests/support/synthetic_force_travel.hpp"
#include "model/diaphragm.hpp"

namespace {

using namespace clutchopt::fit;

constexpr int kPoints = 10000;

// Upward diaphragm piston force (eq. 15) or normal force (eq. 16) over 0..8 mm + N(0, 10 N).
ForceTravelData Data(bool normal_force, int points = kPoints) {
  const auto diaphragm = clutchopt::UpwardDiaphragm<double>();
  std::mt19937_64 random(12345);
  std::normal_distribution<double> noise(0.0, 10.0);
  return SyntheticForceTravel(
      "bench", points, 8e-3,
      [&](double travel) {
        return normal_force ? clutchopt::NormalForce(diaphragm, travel) : clutchopt::PistonForce(diaphragm, travel);
      },
      [&](int) { return noise(random); }, [](int) { return 1.0; });
}

FitOptions Options(const std::string& form, const std::string& loss) {
  FitOptions options;
  options.form.form = form;
  options.form.degree = 5;
  options.loss = ParseLoss(loss);
  return options;
}

template <class Fit>
void Run(benchmark::State& state, Fit fit, bool normal_force, const std::string& form, const std::string& loss, int points = kPoints) {
  const ForceTravelData data = Data(normal_force, points);
  const FitOptions options = Options(form, loss);
  for (auto _ : state) {
    FitResult result = fit(data, options);
    benchmark::DoNotOptimize(result.rss);
    if (!result.converged) state.SkipWithError("fit did not converge");
  }
  state.counters["points"] = points;
}

void BM_Poly5(benchmark::State& state) { Run(state, FitCurve, false, "poly", "squared"); }
void BM_Poly5Reference(benchmark::State& state) { Run(state, ReferenceFitCurve, false, "poly", "squared"); }
void BM_Poly5Huber(benchmark::State& state) { Run(state, FitCurve, false, "poly", "huber:20"); }
// The Ceres path the exact Newton Huber fit replaced (same FitCurve, FitOptions::ceres_only).
void BM_Poly5HuberCeres(benchmark::State& state) {
  Run(state, [](const ForceTravelData& data, FitOptions options) { options.ceres_only = true; return FitCurve(data, options); }, false, "poly",
      "huber:20");
}
void BM_Poly5HuberReference(benchmark::State& state) { Run(state, ReferenceFitCurve, false, "poly", "huber:20"); }
void BM_ExpTanh(benchmark::State& state) { Run(state, FitCurve, true, "exp-tanh", "squared"); }
// The Ceres path the streaming Levenberg-Marquardt fit replaced (FitOptions::ceres_only).
void BM_ExpTanhCeres(benchmark::State& state) {
  Run(state, [](const ForceTravelData& data, FitOptions options) { options.ceres_only = true; return FitCurve(data, options); }, true,
      "exp-tanh", "squared");
}
void BM_ExpTanhReference(benchmark::State& state) { Run(state, ReferenceFitCurve, true, "exp-tanh", "squared"); }
void BM_ExpTanhHuber(benchmark::State& state) { Run(state, FitCurve, true, "exp-tanh", "huber:20"); }
void BM_ExpTanhHuberReference(benchmark::State& state) { Run(state, ReferenceFitCurve, true, "exp-tanh", "huber:20"); }
void BM_AlmenLaszlo(benchmark::State& state) { Run(state, FitCurve, false, "almen-laszlo", "squared"); }
void BM_AlmenLaszloReference(benchmark::State& state) { Run(state, ReferenceFitCurve, false, "almen-laszlo", "squared"); }
void BM_Poly5_1e6(benchmark::State& state) { Run(state, FitCurve, false, "poly", "squared", 1000000); }
void BM_ExpTanh_1e6(benchmark::State& state) { Run(state, FitCurve, true, "exp-tanh", "squared", 1000000); }

void BM_ParseCsv(benchmark::State& state) {
  const ForceTravelData data = Data(false);
  std::ostringstream text;
  text << "travel_mm,force_N\n";
  for (std::size_t i = 0; i < data.size(); ++i) text << data.travel_m[i] * 1e3 << ',' << data.force_N[i] << '\n';
  const std::string csv = text.str();
  for (auto _ : state) benchmark::DoNotOptimize(ParseForceTravelCsv(csv, "bench.csv", {}).size());
}

// The benchmark data as CSV (17 significant digits) for bench_fit_python.py, and the fits'
// results, for comparing values as well as times. False (and a message) when a file cannot
// be written, e.g. `folder` does not exist.
bool ExportData(const std::string& folder) {
  const auto written = [](std::ofstream& stream, const std::string& file) {
    stream.flush();
    if (stream) return true;
    std::fprintf(stderr, "bench_fit: cannot write %s (does the folder exist?)\n", file.c_str());
    return false;
  };
  for (bool normal_force : {false, true}) {
    const ForceTravelData data = Data(normal_force);
    const std::string file = folder + (normal_force ? "/normal.csv" : "/poly.csv");
    std::ofstream csv(file);
    csv << "travel_mm,force_N\n";
    char line[96];
    for (std::size_t i = 0; i < data.size(); ++i) {
      std::snprintf(line, sizeof line, "%.17g,%.17g\n", data.travel_m[i] * 1e3, data.force_N[i]);
      csv << line;
    }
    if (!written(csv, file)) return false;
  }
  std::ofstream json(folder + "/clutchopt.json");
  json << "{\n";
  const char* names[][3] = {{"poly5", "poly", "squared"}, {"poly5_huber", "poly", "huber:20"}, {"exp_tanh", "exp-tanh", "squared"},
                            {"exp_tanh_huber", "exp-tanh", "huber:20"}};
  for (std::size_t k = 0; k < 4; ++k) {
    const FitResult fit = FitCurve(Data(std::strcmp(names[k][1], "exp-tanh") == 0), Options(names[k][1], names[k][2]));
    json << "  \"" << names[k][0] << "\": {\"values\": [";
    char number[40];
    for (std::size_t i = 0; i < fit.parameters.size(); ++i) {
      std::snprintf(number, sizeof number, "%.17g", fit.parameters[i].value);
      json << (i ? ", " : "") << number;
    }
    json << "], \"standard_errors\": [";
    for (std::size_t i = 0; i < fit.parameters.size(); ++i) {
      std::snprintf(number, sizeof number, "%.17g", fit.parameters[i].standard_error);
      json << (i ? ", " : "") << number;
    }
    std::snprintf(number, sizeof number, "%.17g", fit.rss);
    json << "], \"rss_N2\": " << number << "}" << (k + 1 < 4 ? "," : "") << "\n";
  }
  json << "}\n";
  if (!written(json, folder + "/clutchopt.json")) return false;
  std::printf("wrote %s/{poly.csv,normal.csv,clutchopt.json}\n", folder.c_str());
  return true;
}

}  // namespace

BENCHMARK(BM_Poly5)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poly5Reference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poly5Huber)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poly5HuberCeres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poly5HuberReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanh)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanhCeres)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanhReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanhHuber)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ExpTanhHuberReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlmenLaszlo)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_AlmenLaszloReference)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Poly5_1e6)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_ExpTanh_1e6)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_ParseCsv)->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string argument = argv[i];
    if (argument.rfind("--export-data=", 0) == 0) {
      return ExportData(argument.substr(std::strlen("--export-data="))) ? 0 : 1;
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
