// Wall time of the 1st -> 2nd upshift of Figs. 21-22 (0.9 s of shift plus 0.1 s before
// and 0.35 s after; 1.35 s simulated, 67 500 RK4 steps of 2e-5 s over 33 states: the
// driveline, two dynamic actuators under their controllers and the no-spring twin).
// Note: DoNotOptimize is only given const objects here; with g++ 12 and Google Benchmark
// 1.7 its read-write form on a double ("+m,r") handed back garbage (0 or 1e279).
// Variants: clutch law (smooth/exact) x actuator model (dynamic/quasi-static); the same
// shift with ceres::Jet<double, 2> (two seeded parameters, gradients of every metric);
// and the step-size sweep that shows what the stiff smooth clutch law costs.
//   bench_driveline --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include <ceres/jet.h>

#include "model/upshift.hpp"

using namespace clutchopt;

namespace {

void BM_Upshift(benchmark::State& state) {
  UpshiftSettings settings;
  settings.friction_law = state.range(0) == 0 ? ClutchFrictionLaw::smooth : ClutchFrictionLaw::exact;
  settings.actuator_model = state.range(1) == 0 ? ActuatorModel::dynamic : ActuatorModel::quasi_static;
  settings.record = false;
  const UpshiftParams<double> params;
  double shift_time = 0.0, clutch_energy = 0.0;
  for (auto _ : state) {
    const auto result = SimulateUpshift(params, settings);
    shift_time = result.metrics.shift_time_s;
    benchmark::DoNotOptimize(result.metrics);  // const: an input-only asm operand
    clutch_energy = result.metrics.clutch_energy_2_J;
  }
  state.SetLabel(std::string(settings.friction_law == ClutchFrictionLaw::smooth ? "smooth" : "exact") + " clutch, " +
                 ActuatorModelName(settings.actuator_model) + " actuators, " +
                 std::to_string(static_cast<long>(std::ceil(1.35 / settings.time_step))) + " RK4 steps");
  state.counters["shift_time_s"] = shift_time;
  state.counters["clutch_energy_2_J"] = clutch_energy;
}
BENCHMARK(BM_Upshift)->ArgsProduct({{0, 1}, {0, 1}})->Unit(benchmark::kMillisecond);

void BM_UpshiftWithSamples(benchmark::State& state) {
  const UpshiftParams<double> params;
  const UpshiftSettings settings;  // records a sample every 1 ms, as the study does
  for (auto _ : state) benchmark::DoNotOptimize(SimulateUpshift(params, settings).samples.size());
}
BENCHMARK(BM_UpshiftWithSamples)->Unit(benchmark::kMillisecond);

void BM_UpshiftJetGradient(benchmark::State& state) {
  using Jet2 = ceres::Jet<double, 2>;
  UpshiftSettings settings;
  settings.record = false;
  settings.end_on_slip = false;
  UpshiftParams<Jet2> params = CastUpshiftParams<Jet2>(UpshiftParams<double>{});
  params.engine.throttle.v[0] = 1.0;
  params.driveline.shaft_stiffness.v[1] = 1.0;
  for (auto _ : state) benchmark::DoNotOptimize(SimulateUpshift(params, settings).metrics.clutch_energy_2_J.v[0]);
  state.SetLabel("Jet<double,2>: d(metrics)/d(throttle, shaft stiffness)");
}
BENCHMARK(BM_UpshiftJetGradient)->Unit(benchmark::kMillisecond);

void BM_UpshiftStepSize(benchmark::State& state) {
  UpshiftSettings settings;
  settings.record = false;
  settings.friction_law = ClutchFrictionLaw::exact;  // not stiff: larger steps stay stable
  settings.time_step = 1e-6 * static_cast<double>(state.range(0));
  const UpshiftParams<double> params;
  double clutch_energy = 0.0;
  for (auto _ : state) {
    const auto metrics = SimulateUpshift(params, settings).metrics;
    benchmark::DoNotOptimize(metrics);
    clutch_energy = metrics.clutch_energy_2_J;
  }
  state.counters["time_step_us"] = static_cast<double>(state.range(0));
  state.counters["clutch_energy_2_J"] = clutch_energy;
}
BENCHMARK(BM_UpshiftStepSize)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
