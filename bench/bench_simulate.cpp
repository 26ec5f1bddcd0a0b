// Closed-loop 36 rad step of the force-aided actuator (step at 1 s, 2 s simulated,
// sampled every 1 ms), each integrator side by side: wall time per simulation, right-
// hand-side evaluations, and the largest Fn error over the samples relative to 3000 N
// against a reference (RK4 at 2.5 µs; it agrees with CVODE at rtol 1e-12 to ~4e-10).
// Also the cost of one right-hand side (double and Jet<7>) and of a whole simulation
// with Jet<7> (ITAE gradient with respect to 7 controller gains).
// CVODE BDF runs twice per tolerance: method 0 = the path before the quadrature
// structure (CVODE's dense difference-quotient Jacobian and dense LU over all 15 states,
// outputs computed at every sample), method 1 = the default (Jacobian and LU over the
// 6 non-energy states, outputs of bitwise-equal samples reused). Compare them in one run
// with the repetitions interleaved, so that the shared machine's load hits both alike:
//   build-sim/bench/bench_simulate --benchmark_filter=Cvode --benchmark_repetitions=10
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// (one command line).
#include <benchmark/benchmark.h>

#include <ceres/jet.h>

#include <cstdint>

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

// The same step at t = 0, 1 s simulated: no rest phase before it.
Scenario Step36AtZero() {
  Scenario s = Step36();
  s.duration_s = 1.0;
  s.setpoints = {{0.0, 36.0}};
  return s;
}

const Trajectory<double>& Reference(bool at_zero = false) {
  static const Trajectory<double> reference = SimulateFixedStep(ForceAidedSystem<double>{}, Step36(), 2.5e-6);
  static const Trajectory<double> reference_at_zero =
      SimulateFixedStep(ForceAidedSystem<double>{}, Step36AtZero(), 2.5e-6);
  return at_zero ? reference_at_zero : reference;
}

double FnError(const Trajectory<double>& t, bool at_zero = false) {
  const auto& r = Reference(at_zero);
  double worst = 0.0;
  for (std::size_t k = 0; k < t.time.size(); ++k)
    worst = std::max(worst, std::abs(t.outputs[k].normal_force - r.outputs[k].normal_force));
  return worst / 3000.0;
}

void Report(benchmark::State& state, const Trajectory<double>& t, bool at_zero = false) {
  state.counters["rhs_evaluations"] = static_cast<double>(t.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(t.steps);
  state.counters["fn_error_rel"] = FnError(t, at_zero);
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

// method 0: the previous path (dense Jacobian by CVODE's differences over all states,
// dense LU, outputs at every sample, the rest phase integrated); method 1: the default
// AdaptiveOptions.
void SetMethod(AdaptiveOptions& options, std::int64_t method) {
  options.use_quadrature_structure = method == 1;
  options.reuse_equal_samples = method == 1;
  options.skip_equilibrium_segments = method == 1;
}

void BM_CvodeBdf(benchmark::State& state) {
  AdaptiveOptions options;
  options.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  options.absolute_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)));
  SetMethod(options, state.range(2));
  const ForceAidedSystem<double> system;
  const Scenario s = Step36();
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateAdaptive(system, s, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  Report(state, t);
}
BENCHMARK(BM_CvodeBdf)
    ->ArgNames({"rtol_exp", "atol_exp", "method"})
    ->ArgsProduct({{5}, {8}, {0, 1}})
    ->ArgsProduct({{6}, {8}, {0, 1}})
    ->ArgsProduct({{8}, {10}, {0, 1}})
    ->Unit(benchmark::kMillisecond);

// The step at t = 0 (1 s, 1001 samples): the cost of the dynamics alone, without the
// rest phase that method 1 skips.
void BM_CvodeBdfStepAtZero(benchmark::State& state) {
  AdaptiveOptions options;
  options.relative_tolerance = 1e-5;
  options.absolute_tolerance = 1e-8;
  SetMethod(options, state.range(0));
  const ForceAidedSystem<double> system;
  const Scenario s = Step36AtZero();
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateAdaptive(system, s, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  Report(state, t, true);
}
BENCHMARK(BM_CvodeBdfStepAtZero)->ArgName("method")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The same, sampled every 10 ms instead of 1 ms (the cost of the samples).
void BM_CvodeBdfSparseSamples(benchmark::State& state) {
  AdaptiveOptions options;
  options.relative_tolerance = 1e-5;
  options.absolute_tolerance = 1e-8;
  SetMethod(options, state.range(0));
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
BENCHMARK(BM_CvodeBdfSparseSamples)->ArgName("method")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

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
