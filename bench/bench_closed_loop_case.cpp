// A closed-loop case against the simulation it runs (issue 27, aim 4: a closed-loop case
// costs ≤ 1.2 × its simulation). The case: the closed-loop [[doe]] section of the shipped
// studies/doe_sizing.toml (256 Latin-hypercube designs of the spring and the four lever
// lengths; a 0 → 3000 N step at 10 ms, 0.8 s, samples every 1 ms, CVODE rtol 1e-6 /
// abstol 1e-8; outputs t90, peak electrical and mechanical power, energy, ITAE,
// overshoot and the fail-safe margin over the travel), the real DoeCases.
// Side by side, over the same designs (every one of the 256 in each iteration):
//   part:0  the simulation alone, called directly: SimulateAdaptive of the case's system
//           and step scenario with the scenario's tolerances (the parameters built before
//           the timing);
//   part:1  the whole case as the engine evaluates it: CaseInputs(id) and EvaluateCase
//           (parameters from the inputs, validation, the over-travel figure, the
//           simulation, the metrics, the record);
//   part:2  the same case without its quasi-static output (min_fail_safe_margin_N): the
//           closed-loop part of the case alone;
//   part:3  the section through the engine: RunAllCases, jobs 1, records in memory;
//   part:4  the simulation as the case runs it: part 0 with AdaptiveOptions::record_states
//           = false (the metrics read the outputs only; the states are not kept).
// Per case: 1 / items_per_second (the iteration's wall time / 256). BM_CaseOverSimulation
// alternates parts 0, 1, 2 and 4 design by design in one loop, timing each, so all see the
// same load: its counters case_over_simulation (part 1 / part 0), closed_loop_over_simulation
// (part 2 / part 0) and case_over_lean_simulation (part 1 / part 4) are the ratios of the
// summed wall times, cpu_* those of this thread's CPU times (robust to load).
// Run: taskset -c 1 ./build/bench/bench_closed_loop_case --benchmark_repetitions=5
//        --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <time.h>

#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "analysis/case_outputs.hpp"
#include "optimize/pid_tuning.hpp"
#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "studies/engine/case_engine.hpp"
#include "studies/kinds/doe_section.hpp"
#include "studies/io/toml_fields.hpp"
#include "studies/io/toml_file.hpp"

using namespace clutchopt;

namespace {

using Clock = std::chrono::steady_clock;

// CPU time of this thread [s]: under load the wall time includes waiting for a core.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

// The closed-loop [[doe]] section of studies/doe_sizing.toml, its cases and their parameters.
struct DoeSizingClosedLoop {
  toml::table root = ParseTomlFile(CLUTCHOPT_SOURCE_DIR "/studies/doe_sizing.toml");
  ResolvedParameters params = ParameterBuilder().Resolve();
  DoeSpec spec;
  std::unique_ptr<engine::CaseSection> cases;
  std::vector<std::vector<double>> inputs;           // per case id
  std::vector<ActuatorParams<double>> designs;       // per case id: the base with the factors set
  std::unique_ptr<CaseOutputEvaluator> closed_loop;  // the spec's closed-loop outputs only

  DoeSizingClosedLoop() {
    const toml::array* sections = root["doe"].as_array();
    if (!sections || sections->size() < 2) throw std::runtime_error("doe_sizing.toml: no second [[doe]] section");
    const TomlContext context{*(*sections)[1].as_table(), "doe_sizing.toml", "doe[2]"};
    spec = ReadDoeSpec(context, params);
    if (spec.name != "closed_loop" || spec.scenarios.size() != 1)
      throw std::runtime_error("doe_sizing.toml: doe[2] is not the closed-loop section");
    cases = MakeDoeCases(spec, params);
    for (std::int64_t id = 0; id < cases->CaseCount(); ++id) {
      inputs.push_back(cases->CaseInputs(id));
      ActuatorParams<double> p = params.params;
      VisitFields(p, [&](const char* group, double& x, const FieldInfo& info) {
        for (std::size_t f = 0; f < spec.factors.size(); ++f)
          if (spec.factors[f].parameter == std::string(group) + "." + info.name) x = inputs.back()[f];
      });
      designs.push_back(p);
    }
    CaseOutputSpec only_closed_loop = spec;
    std::erase_if(only_closed_loop.outputs, [](const CaseOutput& o) { return o.kind != CaseOutputKind::closed_loop; });
    closed_loop = std::make_unique<CaseOutputEvaluator>(only_closed_loop);
  }

  // Part 0: the simulation of design `id`, as the case runs it.
  // record_states = false: as the case runs it since 2026-12-24 (part 4); true: SimulateAdaptive's
  // default, what the case ran before (part 0).
  Trajectory<double> Simulate(std::size_t id, bool record_states = true) const {
    const StepScenario& s = spec.scenarios[0];
    ForceAidedSystem<double> system;
    system.actuator = designs[id];
    const Scenario run = optimize::NormalForceStepScenario(s.step_time_s, s.duration_s, s.sample_interval_s, s.target_normal_force_N);
    AdaptiveOptions options;
    options.relative_tolerance = s.relative_tolerance;
    options.absolute_tolerance = s.absolute_tolerance;
    options.record_states = record_states;
    return SimulateAdaptive(system, run, options);
  }
  // Part 1: the case as the engine evaluates it.
  engine::CaseRecord Case(std::int64_t id) const { return engine::EvaluateCase(*cases, id, cases->CaseInputs(id), "bench"); }
  // Part 2: the closed-loop outputs alone.
  // (A design whose Fn does not reach 90 % throws, as in the case: its simulation ran.)
  std::vector<double> ClosedLoopPart(std::size_t id) const {
    try {
      return closed_loop->Evaluate(designs[id]);
    } catch (const std::domain_error&) {
      return {};
    }
  }
};

const DoeSizingClosedLoop& Section() {
  static const DoeSizingClosedLoop section;
  return section;
}

void BM_ClosedLoopCase(benchmark::State& state) {
  const auto& section = Section();
  const auto count = static_cast<std::int64_t>(section.designs.size());
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0:
        for (std::int64_t id = 0; id < count; ++id) benchmark::DoNotOptimize(section.Simulate(static_cast<std::size_t>(id)));
        break;
      case 1:
        for (std::int64_t id = 0; id < count; ++id) {
          const engine::CaseRecord record = section.Case(id);
          benchmark::DoNotOptimize(record.outputs.data());
        }
        break;
      case 2:
        for (std::int64_t id = 0; id < count; ++id) benchmark::DoNotOptimize(section.ClosedLoopPart(static_cast<std::size_t>(id)));
        break;
      case 4:
        for (std::int64_t id = 0; id < count; ++id)
          benchmark::DoNotOptimize(section.Simulate(static_cast<std::size_t>(id), false));
        break;
      default: {
        const engine::SectionInfo info{"closed_loop", "doe", 1, count, section.cases->Signature(), section.cases->InputColumns(),
                                       section.cases->OutputColumns()};
        engine::CaseEngine engine(nullptr, nullptr, {1, 1.0, false});
        const auto records = engine.RunAllCases(info, 0, *section.cases);
        benchmark::DoNotOptimize(records.data());
      }
    }
  }
  state.SetItemsProcessed(state.iterations() * count);
}
BENCHMARK(BM_ClosedLoopCase)->ArgName("part")->DenseRange(0, 4)->Unit(benchmark::kMillisecond)->UseRealTime();

// Parts 0, 1, 2 and 4 design by design in one loop: the ratios under the same load.
void BM_CaseOverSimulation(benchmark::State& state) {
  const auto& section = Section();
  double simulation_s = 0.0, case_s = 0.0, closed_loop_s = 0.0, lean_s = 0.0;                  // wall
  double simulation_cpu_s = 0.0, case_cpu_s = 0.0, closed_loop_cpu_s = 0.0, lean_cpu_s = 0.0;  // this thread's CPU
  std::int64_t cases = 0;
  for (auto _ : state) {
    for (std::size_t id = 0; id < section.designs.size(); ++id) {
      const auto t0 = Clock::now();
      const double c0 = ThreadCpuSeconds();
      benchmark::DoNotOptimize(section.Simulate(id));
      const auto t1 = Clock::now();
      const double c1 = ThreadCpuSeconds();
      const engine::CaseRecord record = section.Case(static_cast<std::int64_t>(id));
      benchmark::DoNotOptimize(record.outputs.data());
      const auto t2 = Clock::now();
      const double c2 = ThreadCpuSeconds();
      benchmark::DoNotOptimize(section.ClosedLoopPart(id));
      const auto t3 = Clock::now();
      const double c3 = ThreadCpuSeconds();
      benchmark::DoNotOptimize(section.Simulate(id, false));
      const auto t4 = Clock::now();
      const double c4 = ThreadCpuSeconds();
      lean_s += std::chrono::duration<double>(t4 - t3).count();
      lean_cpu_s += c4 - c3;
      simulation_s += std::chrono::duration<double>(t1 - t0).count();
      case_s += std::chrono::duration<double>(t2 - t1).count();
      closed_loop_s += std::chrono::duration<double>(t3 - t2).count();
      simulation_cpu_s += c1 - c0, case_cpu_s += c2 - c1, closed_loop_cpu_s += c3 - c2;
      ++cases;
    }
  }
  state.counters["simulation_ms"] = 1e3 * simulation_s / double(cases);
  state.counters["case_ms"] = 1e3 * case_s / double(cases);
  state.counters["closed_loop_part_ms"] = 1e3 * closed_loop_s / double(cases);
  state.counters["case_over_simulation"] = case_s / simulation_s;
  state.counters["closed_loop_over_simulation"] = closed_loop_s / simulation_s;
  state.counters["cpu_case_over_simulation"] = case_cpu_s / simulation_cpu_s;
  state.counters["cpu_closed_loop_over_simulation"] = closed_loop_cpu_s / simulation_cpu_s;
  state.counters["cpu_simulation_ms"] = 1e3 * simulation_cpu_s / double(cases);
  state.counters["cpu_case_ms"] = 1e3 * case_cpu_s / double(cases);
  state.counters["cpu_lean_simulation_ms"] = 1e3 * lean_cpu_s / double(cases);
  state.counters["case_over_lean_simulation"] = case_s / lean_s;
  state.counters["cpu_case_over_lean_simulation"] = case_cpu_s / lean_cpu_s;
}
BENCHMARK(BM_CaseOverSimulation)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
