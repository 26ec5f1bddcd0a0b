// Study engine: the case database's cost, on the quasi-static section of the shipped
// studies/doe_sizing.toml (4096 Sobol cases, 7 outputs, a 401-point over-travel sweep each,
// the real [[doe]] cases). Side by side in one run, at 1 and 2 evaluation threads: the
// records kept in memory (store:0) against cases.sqlite (WAL, synchronous=NORMAL, a batch
// committed every second, created, filled, checkpointed and closed inside each iteration),
// created before the cases as `clutchopt run` does (store:2, StudyDatabase::Prepare) or on
// a thread while the first cases run (store:1, CaseStore::CreateNew; the engine's way until
// 2026-12-23, dropped because it was slower at jobs 1).
// Run (one line): ./build/bench/bench_engine --benchmark_repetitions=5
//          --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// The database's cost is the ratio of the store:2 median to the store:0 median at the same jobs.
// CPU is the benchmark thread's (the engine's collecting, inserting thread); process_cpu_ms
// is every thread of the process per iteration (evaluation, collecting, creating the file).
// BM_EngineCeiling: the engine's own ceiling, 10^5 cases that do nothing (one input, one
// output, both the id), at 1 and 2 threads, in memory (store:0) and into cases.sqlite
// (store:2): items_per_second is the most cases/s the engine can record; a study whose cases
// take much longer than 1/that per thread is not engine-bound.
#include <benchmark/benchmark.h>

#include <sys/resource.h>
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "studies/kinds/doe_section.hpp"
#include "studies/engine/case_engine.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

using namespace clutchopt;

namespace {

// CPU time of the whole process (every thread: evaluation, collecting, the database's), s.
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// The quasi-static [[doe]] section of studies/doe_sizing.toml, read once.
struct DoeSizingQuasiStatic {
  toml::table root = ParseTomlFile(CLUTCHOPT_SOURCE_DIR "/studies/doe_sizing.toml");
  ResolvedParameters params = ParameterBuilder().Resolve();
  std::unique_ptr<engine::CaseSection> cases;
  DoeSizingQuasiStatic() {
    const toml::array* sections = root["doe"].as_array();
    if (!sections || sections->empty()) throw std::runtime_error("doe_sizing.toml: no [[doe]] section");
    const TomlContext context{*(*sections)[0].as_table(), "doe_sizing.toml", "doe[1]"};
    cases = MakeDoeCases(ReadDoeSpec(context, params), params);
  }
};

const DoeSizingQuasiStatic& Section() {
  static const DoeSizingQuasiStatic section;
  return section;
}

// One run of every case of `section` on `jobs` threads into a fresh `folder`, with the case
// store `store` asks for (0: none, in memory; 1: cases.sqlite created while the first cases
// run; 2: cases.sqlite created before the cases).
void RunAllCasesOnce(const std::filesystem::path& folder, std::int64_t store_kind, const engine::SectionInfo& info,
                     const engine::CaseSection& section, int jobs) {
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  std::unique_ptr<engine::CaseStore> store;
  if (store_kind == 1)
    store = engine::CaseStore::CreateNew(folder / "cases.sqlite", [&info](engine::CaseStore& created) {
      created.AddSection(info);
    });
  if (store_kind == 2) {
    store = std::make_unique<engine::CaseStore>(folder / "cases.sqlite");
    store->AddSection(info);
  }
  engine::CaseEngine engine(store.get(), nullptr, {jobs, 1.0, false});
  const auto records = engine.RunAllCases(info, 0, section);
  if (store) store->Close();
  benchmark::DoNotOptimize(records.data());
}

// Arguments: jobs, store (0: in memory, 1: cases.sqlite created while the first cases run,
// for comparison, 2: cases.sqlite created before the cases, as `clutchopt run` does).
void BM_DoeSizingQuasiStatic(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const engine::CaseSection& section = *Section().cases;
  const engine::SectionInfo info{"quasi_static", "doe", 1, section.CaseCount(), section.Signature(),
                                 section.InputColumns(), section.OutputColumns()};
  const auto folder = std::filesystem::temp_directory_path() / ("clutchopt_bench_engine_" + std::to_string(::getpid()));
  double process_cpu_s = 0.0;
  for (auto _ : state) {
    const double cpu_start_s = ProcessCpuSeconds();
    RunAllCasesOnce(folder, state.range(1), info, section, jobs);
    process_cpu_s += ProcessCpuSeconds() - cpu_start_s;
  }
  std::filesystem::remove_all(folder);
  state.SetItemsProcessed(state.iterations() * section.CaseCount());
  state.counters["process_cpu_ms"] = benchmark::Counter(1e3 * process_cpu_s, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_DoeSizingQuasiStatic)
    ->ArgNames({"jobs", "store"})
    ->ArgsProduct({{1, 2}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Cases that do nothing: the engine's cost alone.
class NothingCases final : public engine::CaseSection {
 public:
  std::vector<std::string> InputColumns() const override { return {"id"}; }
  std::vector<std::string> OutputColumns() const override { return {"value"}; }
  std::int64_t CaseCount() const override { return 100000; }
  std::vector<double> CaseInputs(std::int64_t id) const override { return {static_cast<double>(id)}; }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override { return inputs; }
  std::string Signature() const override { return "nothing"; }
};

// Arguments: jobs, store (0: in memory, 2: cases.sqlite created before the cases).
void BM_EngineCeiling(benchmark::State& state) {
  const int jobs = static_cast<int>(state.range(0));
  const NothingCases section;
  const engine::SectionInfo info{"nothing", "doe", 1, section.CaseCount(), section.Signature(),
                                 section.InputColumns(), section.OutputColumns()};
  const auto folder = std::filesystem::temp_directory_path() / ("clutchopt_bench_ceiling_" + std::to_string(::getpid()));
  for (auto _ : state) RunAllCasesOnce(folder, state.range(1), info, section, jobs);
  std::filesystem::remove_all(folder);
  state.SetItemsProcessed(state.iterations() * section.CaseCount());
}
BENCHMARK(BM_EngineCeiling)
    ->ArgNames({"jobs", "store"})
    ->ArgsProduct({{1, 2}, {0, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
