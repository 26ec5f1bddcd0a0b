// Quasi-static Monte Carlo case throughput, the old generator against the new, side by side in
// one run: the [[montecarlo]] section of the shipped studies/montecarlo_fail_safe.toml
// (4000 Latin-hypercube samples of 13 uncertain inputs: two fits' covariances and 7
// tolerances) without its step scenario (the `scenarios` key and the `step.*` outputs and
// limits removed), its cases built and run in process on the engine, records in memory.
//   generator:1  today's path: each case's jitter draws from Philox4x64-10 streams
//                (uq/counter_random.hpp);
//   generator:0  the path before it: the same case plus, per case and dimension, the old
//                generator (a boost::random::mt19937_64 seeded through seed_seq from
//                (seed, id, dimension, "LHUJ") and uniform_real_distribution), kept callable
//                here. It runs in addition to the Philox draws, so this row overstates the
//                old cost by the Philox draws' cost, which BM_LatinHypercubeJitter gives
//                (a few ns of ~200 µs).
//   BM_LatinHypercubeJitter/generator:0|1  the d draws of one case alone, old and new.
// Run (one line): ./build/bench/bench_montecarlo --benchmark_repetitions=5
//          --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// The generator's share: the ratio of the generator:0 median to the generator:1 median at the same jobs.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include <boost/random/mersenne_twister.hpp>
#include <boost/random/seed_seq.hpp>
#include <boost/random/uniform_real_distribution.hpp>

#include "studies/engine/case_engine.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"
#include "studies/kinds/montecarlo_section.hpp"
#include "uq/counter_random.hpp"

using namespace clutchopt;

namespace {

constexpr std::uint32_t kJitter = 0x4c48554au;  // "LHUJ", as uq/doe_sampling.cpp

// The generator uq/doe_sampling.cpp used until 2026-12-24, verbatim.
boost::random::mt19937_64 OldGenerator(std::uint64_t seed, std::uint64_t a, std::uint64_t b, std::uint32_t purpose) {
  auto low = [](std::uint64_t v) { return static_cast<std::uint32_t>(v & 0xffffffffu); };
  auto high = [](std::uint64_t v) { return static_cast<std::uint32_t>(v >> 32); };
  boost::random::seed_seq sequence{low(seed), high(seed), low(a), high(a), low(b), high(b), purpose};
  return boost::random::mt19937_64(sequence);
}

// The jitter draws of case `id`, d dimensions, the old way: one seeded engine per dimension.
double OldJitterSum(std::uint64_t seed, std::int64_t id, std::size_t dimensions) {
  double sum = 0.0;
  for (std::size_t f = 0; f < dimensions; ++f) {
    auto generator = OldGenerator(seed, static_cast<std::uint64_t>(id), f, kJitter);
    boost::random::uniform_real_distribution<double> jitter(0.0, 1.0);
    sum += jitter(generator);
  }
  return sum;
}

double NewJitterSum(std::uint64_t seed, std::int64_t id, std::size_t dimensions) {
  double sum = 0.0;
  for (std::size_t f = 0; f < dimensions; ++f) sum += uq::PhiloxStream(seed, kJitter, static_cast<std::uint64_t>(id), f).Uniform();
  return sum;
}

// The section of studies/montecarlo_fail_safe.toml without its step scenario.
struct FailSafeQuasiStatic {
  static constexpr const char* kFile = CLUTCHOPT_SOURCE_DIR "/studies/montecarlo_fail_safe.toml";
  toml::table root = ParseTomlFile(kFile);
  toml::table section;
  ResolvedParameters params;
  std::unique_ptr<engine::CaseSection> cases;
  std::uint64_t seed = 0;
  std::size_t dimensions = 0;
  FailSafeQuasiStatic() {
    ParameterBuilder builder;
    builder.AddFile(CLUTCHOPT_SOURCE_DIR "/studies/" + std::string(*root["parameters_file"].value<std::string>()));
    params = builder.Resolve();
    const toml::array* sections = root["montecarlo"].as_array();
    if (!sections || sections->empty()) throw std::runtime_error("montecarlo_fail_safe.toml: no [[montecarlo]] section");
    section = *(*sections)[0].as_table();
    section.erase("scenarios");
    auto keep_quasi_static = [](toml::array& array, bool limits) {
      toml::array kept;
      for (const auto& node : array) {
        const std::string output = limits ? std::string(*node.as_table()->get("output")->value<std::string>())
                                          : std::string(*node.value<std::string>());
        if (output.rfind("step.", 0) != 0) kept.push_back(node);
      }
      array = kept;
    };
    keep_quasi_static(*section["outputs"].as_array(), false);
    keep_quasi_static(*section["limits"].as_array(), true);
    const TomlContext context{section, kFile, "montecarlo[1]"};
    const MonteCarloSpec spec = ReadMonteCarloSpec(context, params);
    seed = spec.inputs.seed;
    dimensions = spec.inputs.Dimension();
    cases = MakeMonteCarloCases(spec);
  }
};

const FailSafeQuasiStatic& Section() {
  static const FailSafeQuasiStatic section;
  return section;
}

// The section's cases with the old generator's draws added to every case's inputs.
class WithOldGenerator final : public engine::CaseSection {
 public:
  explicit WithOldGenerator(const FailSafeQuasiStatic& section) : section_(section) {}
  std::vector<std::string> InputColumns() const override { return section_.cases->InputColumns(); }
  std::vector<std::string> OutputColumns() const override { return section_.cases->OutputColumns(); }
  std::int64_t CaseCount() const override { return section_.cases->CaseCount(); }
  std::vector<double> CaseInputs(std::int64_t id) const override {
    double old = OldJitterSum(section_.seed, id, section_.dimensions);
    benchmark::DoNotOptimize(old);
    return section_.cases->CaseInputs(id);
  }
  std::vector<double> Evaluate(std::int64_t id, const std::vector<double>& inputs) const override {
    return section_.cases->Evaluate(id, inputs);
  }
  std::string Signature() const override { return section_.cases->Signature(); }

 private:
  const FailSafeQuasiStatic& section_;
};

// Arguments: generator (0: old, 1: Philox), jobs.
void BM_MonteCarloQuasiStatic(benchmark::State& state) {
  const FailSafeQuasiStatic& fail_safe = Section();
  const WithOldGenerator old(fail_safe);
  const engine::CaseSection& section = state.range(0) == 0 ? static_cast<const engine::CaseSection&>(old) : *fail_safe.cases;
  const engine::SectionInfo info{"fail_safe", "montecarlo", 1, section.CaseCount(), section.Signature(),
                                 section.InputColumns(), section.OutputColumns()};
  for (auto _ : state) {
    engine::CaseEngine engine(nullptr, nullptr, {static_cast<int>(state.range(1)), 1.0, false});
    const auto records = engine.RunAllCases(info, 0, section);
    benchmark::DoNotOptimize(records.data());
  }
  state.SetItemsProcessed(state.iterations() * section.CaseCount());
}
BENCHMARK(BM_MonteCarloQuasiStatic)
    ->ArgNames({"generator", "jobs"})
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The d jitter draws of one case (d = 13 here), old and new.
void BM_LatinHypercubeJitter(benchmark::State& state) {
  const std::size_t d = Section().dimensions;
  std::int64_t id = 0;
  for (auto _ : state) {
    double sum = state.range(0) == 0 ? OldJitterSum(1, id, d) : NewJitterSum(1, id, d);
    benchmark::DoNotOptimize(sum);
    ++id;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LatinHypercubeJitter)->ArgName("generator")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
