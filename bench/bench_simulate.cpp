// Closed-loop 36 rad step of the force-aided actuator (step at 1 s, 2 s simulated,
// sampled every 1 ms), each integrator side by side: wall time per simulation, right-
// hand-side evaluations, and the largest Fn error over the samples relative to 3000 N
// against a reference (RK4 at 2.5 µs; it agrees with CVODE at rtol 1e-12 to ~4e-10).
// Also the cost of one right-hand side (double and Jet<7>) and of a whole simulation
// with Jet<7> (ITAE gradient with respect to 7 controller gains).
//   build-dyn/bench/bench_simulate --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"

namespace {

using namespace clutchopt;

Scenario Step36() {
  Scenario s;
  s.duration_s = 2.0;
  s.sample_interval_s = 1e-3;
  s.setpoints = {{1.0, 36.0}};
  return s;
}

const Trajectory<double>& Reference() {
  static const Trajectory<double> reference = SimulateFixedStep(ForceAidedSystem<double>{}, Step36(), 2.5e-6);
  return reference;
}

double FnError(const Trajectory<double>& t) {
  const auto& r = Reference();
  double worst = 0.0;
  for (std::size_t k = 0; k < t.time.size(); ++k)
    worst = std::max(worst, std::abs(t.outputs[k].normal_force - r.outputs[k].normal_force));
  return worst / 3000.0;
}

void Report(benchmark::State& state, const Trajectory<double>& t) {
  state.counters["rhs_evaluations"] = static_cast<double>(t.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(t.steps);
  state.counters["fn_error_rel"] = FnError(t);
}

void BM_Rk4(benchmark::State& state) {
  const double step = static_cast<double>(state.range(0)) * 1e-6;
  const ForceAidedSystem<double> system;
  const Scenario s = Step36();
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateFixedStep(system, s, step);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  Report(state, t);
}
BENCHMARK(BM_Rk4)->ArgName("step_us")->Arg(150)->Arg(100)->Arg(50)->Unit(benchmark::kMillisecond);

void BM_CvodeBdf(benchmark::State& state) {
  AdaptiveOptions options;
  options.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  options.absolute_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  const ForceAidedSystem<double> system;
  const Scenario s = Step36();
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateAdaptive(system, s, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  Report(state, t);
}
BENCHMARK(BM_CvodeBdf)->ArgNames({"rtol_exp", "atol_exp"})->Args({5, 8})->Args({6, 8})->Args({8, 10})->Unit(benchmark::kMillisecond);

// The same, sampled every 10 ms instead of 1 ms (sampling is ~40 % of the 1 ms cost).
void BM_CvodeBdfSparseSamples(benchmark::State& state) {
  AdaptiveOptions options;
  options.relative_tolerance = 1e-5;
  options.absolute_tolerance = 1e-8;
  const ForceAidedSystem<double> system;
  Scenario s = Step36();
  s.sample_interval_s = 1e-2;
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateAdaptive(system, s, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  state.counters["rhs_evaluations"] = static_cast<double>(t.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(t.steps);
}
BENCHMARK(BM_CvodeBdfSparseSamples)->Unit(benchmark::kMillisecond);

void BM_CvodeAdams(benchmark::State& state) {
  AdaptiveOptions options;
  options.stiff = false;
  options.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  options.absolute_tolerance = options.relative_tolerance * 1e-2;
  const ForceAidedSystem<double> system;
  const Scenario s = Step36();
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateAdaptive(system, s, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  Report(state, t);
}
BENCHMARK(BM_CvodeAdams)->ArgName("rtol_exp")->Arg(6)->Unit(benchmark::kMillisecond);

template <class T>
void BM_RightHandSide(benchmark::State& state) {
  const ForceAidedSystem<T> system = CastSystem<T>(ForceAidedSystem<double>{});
  auto x = system.InitialState(T(20.0));
  x[1] = T(30.0);
  x[2] = T(2.0);
  std::array<T, kClosedLoopStateSize> rate;
  for (auto _ : state) {
    system.Derivative(x, T(36.0), T(0.0), rate);
    benchmark::DoNotOptimize(rate);
  }
}
BENCHMARK_TEMPLATE(BM_RightHandSide, double);
BENCHMARK_TEMPLATE(BM_RightHandSide, ceres::Jet<double, 7>);

void BM_Rk4JetGradientOfItae(benchmark::State& state) {
  using J = ceres::Jet<double, 7>;
  ForceAidedSystem<J> system = CastSystem<J>(ForceAidedSystem<double>{});
  J* gains[7] = {&system.controller.position_gain,          &system.controller.position_integral_time,
                 &system.controller.position_derivative_time, &system.controller.derivative_filter_time,
                 &system.controller.position_tracking_time,  &system.controller.current_gain,
                 &system.controller.current_integral_time};
  for (int k = 0; k < 7; ++k) gains[k]->v[k] = 1.0;
  const Scenario s = Step36();
  for (auto _ : state) {
    const auto t = SimulateFixedStep(system, s, 1e-4);
    benchmark::DoNotOptimize(ItaeMotorAngle(t, 1.0, 2.0).v);
  }
}
BENCHMARK(BM_Rk4JetGradientOfItae)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
