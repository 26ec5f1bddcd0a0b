// Quasi-static model throughput: Fseq points per second over a grid (eq. 35), every output
// at one point and over the travel through t = tan θ (model/quasi_static.hpp) beside the
// former θ form (tests/support/quasi_static_through_angle.hpp) in the same run, and the
// cost of a full Jet gradient of every quasi-static output relative to a value.
// Run: ./build/bench/bench_quasi_static --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
// DoNotOptimize is given const objects only: with g++ 12, Google Benchmark 1.7's
// non-const overload ("+m,r" asm constraint) was seen to corrupt doubles here.
#include <benchmark/benchmark.h>

#include <chrono>
#include <vector>

#include <ceres/jet.h>

#include "model/quasi_static.hpp"
#include "tests/support/quasi_static_through_angle.hpp"

using namespace clutchopt;

namespace {

constexpr int kAngles = 256;
constexpr int kPreloads = 256;

// Every grid point evaluated from scratch: (35) with its sin, cos and sqrt each time
// (the angle varies in the inner loop, so nothing can be hoisted out of it).
void BM_AidingForceGridFullFormula(benchmark::State& state) {
  ActuatorParams<double> p;
  std::vector<double> out(kAngles * kPreloads);
  for (auto _ : state) {
    for (int j = 0; j < kPreloads; ++j) {
      const SpringParams<double> spring{5000.0 * j / kPreloads, p.spring.stiffness};
      for (int i = 0; i < kAngles; ++i) {
        const double theta = 0.3 * i / kAngles;
        out[static_cast<std::size_t>(i * kPreloads + j)] = AidingForceClosedForm(spring, p.lever, theta);
      }
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kAngles * kPreloads);
}
BENCHMARK(BM_AidingForceGridFullFormula)->Unit(benchmark::kMicrosecond);

// The same grid as a surface evaluates it: (35) is affine in Fp, so the angle terms
// r0 sin(theta)/s and Ks l2 (r0 - 1 + s) are computed once per angle row.
void BM_AidingForceGridPerRow(benchmark::State& state) {
  ActuatorParams<double> p;
  std::vector<double> out(kAngles * kPreloads);
  const double l2 = p.lever.spring_pivot_distance, r0 = p.lever.spring_attachment_arm / l2;
  for (auto _ : state) {
    for (int i = 0; i < kAngles; ++i) {
      const double theta = 0.3 * i / kAngles;
      const double s = std::sqrt(1.0 + r0 * r0 - 2.0 * r0 * std::cos(theta));
      const double geometry = r0 * std::sin(theta) / s * (l2 / p.lever.piston_arm);
      const double stiffness_term = p.spring.stiffness * l2 * (r0 - 1.0 + s);
      for (int j = 0; j < kPreloads; ++j)
        out[static_cast<std::size_t>(i * kPreloads + j)] = (5000.0 * j / kPreloads - stiffness_term) * geometry;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kAngles * kPreloads);
}
BENCHMARK(BM_AidingForceGridPerRow)->Unit(benchmark::kMicrosecond);

// Every quasi-static output at one point, double: the tangent form (the model) and the θ
// form (the reference), at a motor angle (Arg 0) and at a piston travel (Arg 1, what the
// over-travel figures of optimize/ sweep).
template <bool kThroughAngle>
void QuasiStaticValue(benchmark::State& state) {
  ActuatorParams<double> p;
  const bool at_travel = state.range(0) == 1;
  const OperatingVariable variable = at_travel ? OperatingVariable::piston_travel : OperatingVariable::motor_angle;
  const double base = at_travel ? 7.6e-3 : 36.0;
  double value = base;
  for (auto _ : state) {
    const auto q = kThroughAngle ? reference::EvaluateQuasiStaticAtThroughAngle(p, variable, value)
                                 : EvaluateQuasiStaticAt(p, variable, value);
    benchmark::DoNotOptimize(q);
    value = base * (1.0 + 1e-15 * q.aiding_force);  // keeps the call from being hoisted
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_QuasiStaticValue(benchmark::State& state) { QuasiStaticValue<false>(state); }
void BM_QuasiStaticValueThroughAngle(benchmark::State& state) { QuasiStaticValue<true>(state); }
BENCHMARK(BM_QuasiStaticValue)->Arg(0)->Arg(1);
BENCHMARK(BM_QuasiStaticValueThroughAngle)->Arg(0)->Arg(1);

// The extremes over the travel (201 points), tangent form and θ form.
void BM_OverTravel(benchmark::State& state) {
  ActuatorParams<double> p;
  for (auto _ : state) {
    const auto e = EvaluateOverTravel(p);
    benchmark::DoNotOptimize(e);
  }
  state.SetItemsProcessed(state.iterations() * 201);
}
void BM_OverTravelThroughAngle(benchmark::State& state) {
  ActuatorParams<double> p;
  for (auto _ : state) {
    const auto e = reference::EvaluateOverTravelThroughAngle(p);
    benchmark::DoNotOptimize(e);
  }
  state.SetItemsProcessed(state.iterations() * 201);
}
BENCHMARK(BM_OverTravel)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_OverTravelThroughAngle)->Unit(benchmark::kMicrosecond);

// Side by side in one loop, alternating: time(θ form) / time(tangent form) of every output
// at one point, over a range of piston travels (Arg 1) or motor angles (Arg 0).
void BM_ThetaFormOverTangentForm(benchmark::State& state) {
  const ActuatorParams<double> p;
  const bool at_travel = state.range(0) == 1;
  const OperatingVariable variable = at_travel ? OperatingVariable::piston_travel : OperatingVariable::motor_angle;
  const double base = at_travel ? 7.6e-3 : 36.0;
  constexpr int kInner = 2000;
  double tangent_seconds = 0.0, theta_seconds = 0.0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kInner; ++k) {
      const auto q = EvaluateQuasiStaticAt(p, variable, base * (0.5 + 0.5 * k / kInner));
      benchmark::DoNotOptimize(q);
    }
    auto middle = std::chrono::steady_clock::now();
    for (int k = 0; k < kInner; ++k) {
      const auto q = reference::EvaluateQuasiStaticAtThroughAngle(p, variable, base * (0.5 + 0.5 * k / kInner));
      benchmark::DoNotOptimize(q);
    }
    auto end = std::chrono::steady_clock::now();
    tangent_seconds += std::chrono::duration<double>(middle - start).count();
    theta_seconds += std::chrono::duration<double>(end - middle).count();
  }
  state.counters["tangent_ns"] = 1e9 * tangent_seconds / (double(state.iterations()) * kInner);
  state.counters["theta_ns"] = 1e9 * theta_seconds / (double(state.iterations()) * kInner);
  state.counters["theta_over_tangent"] = theta_seconds / tangent_seconds;
}
BENCHMARK(BM_ThetaFormOverTangentForm)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// Every quasi-static output with its gradient w.r.t. all parameters (one Jet pass).
constexpr int kParameterCount = 37;
using JetAll = ceres::Jet<double, kParameterCount>;

ActuatorParams<JetAll> SeededParams() {
  auto p = CastParams<JetAll>(ActuatorParams<double>{});
  int index = 0;
  VisitFields(p, [&](const char*, JetAll& x, const FieldInfo&) { x.v[index++] = 1.0; });
  return p;
}

template <bool kThroughAngle>
void QuasiStaticJetGradient(benchmark::State& state) {
  if (static_cast<int>(ParameterNames().size()) != kParameterCount) {
    state.SkipWithError("kParameterCount differs from the number of parameters");
    return;
  }
  const auto p = SeededParams();
  JetAll motor_angle(36.0);
  for (auto _ : state) {
    const auto q = kThroughAngle ? reference::EvaluateQuasiStaticAtThroughAngle(p, OperatingVariable::motor_angle, motor_angle)
                                 : EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, motor_angle);
    benchmark::DoNotOptimize(q);
  }
  state.SetItemsProcessed(state.iterations());
}
void BM_QuasiStaticJetGradient(benchmark::State& state) { QuasiStaticJetGradient<false>(state); }
void BM_QuasiStaticJetGradientThroughAngle(benchmark::State& state) { QuasiStaticJetGradient<true>(state); }
BENCHMARK(BM_QuasiStaticJetGradient);
BENCHMARK(BM_QuasiStaticJetGradientThroughAngle);

// Side by side in one loop: time(Jet gradient of all outputs) / time(value of all outputs).
void BM_JetOverValueRatio(benchmark::State& state) {
  const ActuatorParams<double> value_params;
  const auto jet_params = SeededParams();
  constexpr int kInner = 2000;
  double value_seconds = 0.0, jet_seconds = 0.0;
  for (auto _ : state) {
    auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kInner; ++k) {
      const auto q = EvaluateQuasiStaticAt(value_params, OperatingVariable::motor_angle, 36.0 + 1e-9 * k);
      benchmark::DoNotOptimize(q);
    }
    auto middle = std::chrono::steady_clock::now();
    for (int k = 0; k < kInner; ++k) {
      const auto q = EvaluateQuasiStaticAt(jet_params, OperatingVariable::motor_angle, JetAll(36.0 + 1e-9 * k));
      benchmark::DoNotOptimize(q);
    }
    auto end = std::chrono::steady_clock::now();
    value_seconds += std::chrono::duration<double>(middle - start).count();
    jet_seconds += std::chrono::duration<double>(end - middle).count();
  }
  state.counters["jet_over_value"] = jet_seconds / value_seconds;
  state.counters["parameters"] = kParameterCount;
}
BENCHMARK(BM_JetOverValueRatio)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
