// Study engine throughput: cases per second at 1 and 2 threads, with the case database
// (cases.sqlite, WAL, batches committed every second) and without it (records kept in
// memory), side by side in one run, on cheap quasi-static cases:
//   point:  one quasi-static evaluation per case (about the cheapest case a study has)
//   travel: the over-travel figures, 201 quasi-static points per case (a [[doe]] quasi-static case)
// Run: ./build/bench/bench_engine --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// The database's cost is the ratio of store:1 to store:0 at the same case and jobs.
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <memory>

#include "model/quasi_static.hpp"
#include "studies/engine/case_engine.hpp"

using namespace clutchopt;

namespace {

constexpr std::int64_t kCases = 20000;

// Case k: spring preload and stiffness on a 100 x 200 grid.
class QuasiStaticCases : public engine::CaseSection {
 public:
  explicit QuasiStaticCases(int points) : points_(points) {}
  std::vector<std::string> InputColumns() const override { return {"spring_preload_N", "spring_stiffness_N_per_m"}; }
  std::vector<std::string> OutputColumns() const override {
    return {"minimum_fail_safe_margin_N", "maximum_engaging_current_A", "maximum_engaging_torque_Nm"};
  }
  std::int64_t CaseCount() const override { return kCases; }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    return {2000.0 + 20.0 * static_cast<double>(id % 100), 4e4 + 300.0 * static_cast<double>(id / 100)};
  }
  std::vector<double> Evaluate(std::int64_t, const std::vector<double>& inputs) const override {
    ActuatorParams<double> p;
    p.spring.preload = inputs[0];
    p.spring.stiffness = inputs[1];
    if (points_ == 1) {
      const auto q = EvaluateQuasiStatic(p, 0.1);
      return {q.fail_safe_margin, q.motor_current_engaging, q.motor_torque_engaging};
    }
    const auto e = EvaluateOverTravel(p, points_);
    return {e.minimum_fail_safe_margin, e.maximum_engaging_current, e.maximum_engaging_torque};
  }
  std::string Signature() const override { return "points=" + std::to_string(points_) + "\n"; }

 private:
  int points_;
};

// Arguments: points per case, jobs, store (0: in memory, 1: cases.sqlite).
void BM_EngineCases(benchmark::State& state) {
  const int points = static_cast<int>(state.range(0));
  const int jobs = static_cast<int>(state.range(1));
  const bool with_store = state.range(2) != 0;
  const QuasiStaticCases section(points);
  const engine::SectionInfo info{"bench", "bench", 1, kCases, section.Signature(), section.InputColumns(),
                                 section.OutputColumns()};
  const auto folder = std::filesystem::temp_directory_path() / ("clutchopt_bench_engine_" + std::to_string(::getpid()));
  for (auto _ : state) {
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    std::unique_ptr<engine::CaseStore> store;
    if (with_store) {
      store = std::make_unique<engine::CaseStore>(folder / "cases.sqlite");
      store->AddSection(info);
    }
    engine::CaseEngine engine(store.get(), nullptr, {jobs, 1.0, false});
    const auto records = engine.RunAllCases(info, 0, section);
    if (store) store->Close();
    benchmark::DoNotOptimize(records.data());
  }
  std::filesystem::remove_all(folder);
  state.SetItemsProcessed(state.iterations() * kCases);
}
BENCHMARK(BM_EngineCases)
    ->ArgNames({"points", "jobs", "store"})
    ->ArgsProduct({{1, 201}, {1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
