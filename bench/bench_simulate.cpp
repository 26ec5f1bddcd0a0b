// Closed-loop 36 rad step of the force-aided actuator (step at 1 s, 2 s simulated,
// sampled every 1 ms), each integrator side by side: CPU time per simulation, right-
// hand-side evaluations, and the largest Fn error over the samples relative to 3000 N
// against a reference (RK4 at 2.5 µs; it agrees with CVODE at rtol 1e-12 to ~4e-10).
// Also the cost of one right-hand side (double and Jet<7>) and of the ITAE gradient with
// respect to 7 controller gains (RK4-Jet, CVODES forward sensitivities and CVODES adjoint),
// each with its cost ratio to one default simulation measured in the same benchmark
// (cost_ratio) and, for the *Accuracy and Adjoint ones, its error (error_rel).
// CVODE BDF methods: see MethodOptions (1 = the path before, 3 = the default now).
// BM_MinimalCvodeProgram is a plain use of the same CVODE. Compare them in one run with
// the repetitions interleaved, so that the shared machine's load hits all alike:
//   taskset -c 1 build/bench/bench_simulate
//     --benchmark_filter='StepAtZero|Minimal|RightHandSide|GradientOfItaeStepAtZero'
//     --benchmark_repetitions=5 --benchmark_enable_random_interleaving=true
//     --benchmark_report_aggregates_only=true
// (one command line).
#include <benchmark/benchmark.h>

#include <ceres/jet.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <ctime>
#include <random>
#include <vector>

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "simulate/adaptive.hpp"
#include "simulate/adjoint.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "simulate/sensitivity.hpp"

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

// The benchmark loop of the CVODE rows: the default system simulated once per iteration;
// returns the last trajectory for the counters.
Trajectory<double> SimulateRepeatedly(benchmark::State& state, const Scenario& scenario,
                                      const AdaptiveOptions& options) {
  const ForceAidedSystem<double> system;
  Trajectory<double> t;
  for (auto _ : state) {
    t = SimulateAdaptive(system, scenario, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
  }
  return t;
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

// method 0: the first path (dense Jacobian by CVODE's differences over all states, dense
// LU, outputs at every sample, the rest phase integrated); method 1: the path before
// (Jacobian and LU over the 6 dynamic states, energies in the ODE, SUNDIALS' own vector
// kernels); method 2: the energies as CVODES quadratures (compiled kernels); method 3:
// the default AdaptiveOptions (method 1 with the compiled vector kernels,
// simulate/fast_serial_vector.hpp: the same numbers bit for bit); method 4: method 3 with
// only the kinematic outputs at the samples (force_outputs = false: θm, lp, Fn, ...; what
// the Fn error and the minimal program read); method 5: method 4 without the energy
// states (energies = false: CVODE over the 6 dynamic states, what the minimal program
// integrates and reads). Tolerances: relative [1], absolute [state units].
AdaptiveOptions MethodOptions(std::int64_t method, double relative_tolerance = 1e-5, double absolute_tolerance = 1e-8) {
  AdaptiveOptions options;
  options.relative_tolerance = relative_tolerance;
  options.absolute_tolerance = absolute_tolerance;
  options.use_quadrature_structure = method >= 1;
  options.reuse_equal_samples = method >= 1;
  options.skip_equilibrium_segments = method >= 1;
  options.energy_as_quadratures = method == 2;
  options.compiled_vector_operations = method >= 2;
  options.force_outputs = method <= 3;
  options.energies = method <= 4;
  return options;
}

void BM_CvodeBdf(benchmark::State& state) {
  const AdaptiveOptions options = MethodOptions(state.range(2), std::pow(10.0, -static_cast<double>(state.range(0))),
                                                std::pow(10.0, -static_cast<double>(state.range(1))));
  const Trajectory<double> t = SimulateRepeatedly(state, Step36(), options);
  Report(state, t);
}
BENCHMARK(BM_CvodeBdf)
    ->ArgNames({"rtol_exp", "atol_exp", "method"})
    ->ArgsProduct({{5}, {8}, {1, 3}})
    ->ArgsProduct({{6}, {8}, {1, 3}})
    ->ArgsProduct({{8}, {10}, {1, 3}})
    ->Unit(benchmark::kMillisecond);

// The step at t = 0 (1 s, 1001 samples): the cost of the dynamics alone, without the
// rest phase that method 1 skips.
void BM_CvodeBdfStepAtZero(benchmark::State& state) {
  const AdaptiveOptions options = MethodOptions(state.range(0));
  const Trajectory<double> t = SimulateRepeatedly(state, Step36AtZero(), options);
  Report(state, t, true);
}
BENCHMARK(BM_CvodeBdfStepAtZero)->ArgName("method")->DenseRange(0, 5)->Unit(benchmark::kMillisecond);

// The default simulation of the step at zero at the gradient rows' tolerances (rtol
// 10^(−rtol_exp10/10), atol 1e-3 rtol): the denominator of a cost ratio at the same
// tolerance (the gradient rows divide by the simulation at rtol 1e-5).
void BM_CvodeBdfStepAtZeroTolerance(benchmark::State& state) {
  AdaptiveOptions options;
  options.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(0)) / 10.0);
  options.absolute_tolerance = 1e-3 * options.relative_tolerance;
  const Trajectory<double> t = SimulateRepeatedly(state, Step36AtZero(), options);
  state.counters["steps"] = static_cast<double>(t.steps);
}
BENCHMARK(BM_CvodeBdfStepAtZeroTolerance)
    ->ArgName("rtol_exp10")
    ->Arg(50)
    ->Arg(60)
    ->Arg(70)
    ->Unit(benchmark::kMillisecond);

// The same, sampled every 10 ms instead of 1 ms (the cost of the samples).
void BM_CvodeBdfSparseSamples(benchmark::State& state) {
  const AdaptiveOptions options = MethodOptions(state.range(0));
  Scenario s = Step36();
  s.sample_interval_s = 1e-2;
  const Trajectory<double> t = SimulateRepeatedly(state, s, options);
  state.counters["rhs_evaluations"] = static_cast<double>(t.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(t.steps);
}
BENCHMARK(BM_CvodeBdfSparseSamples)->ArgName("method")->Arg(1)->Arg(3)->Unit(benchmark::kMillisecond);

void BM_CvodeAdams(benchmark::State& state) {
  AdaptiveOptions options;
  options.stiff = false;
  options.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(0)));
  options.absolute_tolerance = options.relative_tolerance * 1e-2;
  const Trajectory<double> t = SimulateRepeatedly(state, Step36(), options);
  Report(state, t);
}
BENCHMARK(BM_CvodeAdams)->ArgName("rtol_exp")->Arg(6)->Unit(benchmark::kMillisecond);

// One right-hand side as the integrators evaluate it: Prepare()d (tan αb derived once).
template <class T>
void BM_RightHandSide(benchmark::State& state) {
  const ForceAidedSystem<T> system = CastSystem<T>(ForceAidedSystem<double>{});
  const auto prepared = system.Prepare();
  auto x = system.InitialState(T(20.0));
  x[1] = T(30.0);
  x[2] = T(2.0);
  std::array<T, kClosedLoopStateSize> rate;
  for (auto _ : state) {
    prepared.Derivative(x, T(36.0), T(0.0), rate);
    const auto& computed = rate;  // const: see bench_quasi_static.cpp on DoNotOptimize
    benchmark::DoNotOptimize(computed);
    x[1] = T(30.0) + T(1e-300) * rate[1];  // the next call depends on this one: nothing hoisted
  }
}
// The same through ForceAidedSystem::Derivative, which derives tan αb at every call.
void BM_RightHandSideDerivingEachCall(benchmark::State& state) {
  const ForceAidedSystem<double> system = CastSystem<double>(ForceAidedSystem<double>{});  // not constants to fold
  auto x = system.InitialState(20.0);
  x[1] = 30.0;
  x[2] = 2.0;
  std::array<double, kClosedLoopStateSize> rate;
  for (auto _ : state) {
    system.Derivative(x, 36.0, 0.0, rate);
    const auto& computed = rate;
    benchmark::DoNotOptimize(computed);
    x[1] = 30.0 + 1e-300 * rate[1];  // the next call depends on this one: nothing hoisted
  }
}
BENCHMARK_TEMPLATE(BM_RightHandSide, double);
BENCHMARK(BM_RightHandSideDerivingEachCall);
BENCHMARK_TEMPLATE(BM_RightHandSide, ceres::Jet<double, 7>);
BENCHMARK_TEMPLATE(BM_RightHandSide, ceres::Jet<double, 8>);

// The 7 controller gains the gradient rows differentiate (Kpp, Tpi, τp, τf, Tpt, Kip, Tii).
template <class T>
std::array<T*, 7> Gains(ForceAidedSystem<T>& system) {
  auto& c = system.controller;
  return {&c.position_gain,          &c.position_integral_time, &c.position_derivative_time, &c.derivative_filter_time,
          &c.position_tracking_time, &c.current_gain,           &c.current_integral_time};
}

// The system with the 7 gains seeded as the first 7 derivative directions of its Jets.
template <class J>
ForceAidedSystem<J> SeedGains(const ForceAidedSystem<double>& plain) {
  ForceAidedSystem<J> system = CastSystem<J>(plain);
  const auto gains = Gains(system);
  for (int k = 0; k < 7; ++k) gains[static_cast<std::size_t>(k)]->v[k] = 1.0;
  return system;
}

// The 7 gains' values [their units]: the parameter scales of the sensitivities.
std::vector<double> GainValues(ForceAidedSystem<double> plain) {
  std::vector<double> values;
  for (const double* gain : Gains(plain)) values.push_back(*gain);
  return values;
}

void BM_Rk4JetGradientOfItae(benchmark::State& state) {
  const ForceAidedSystem<ceres::Jet<double, 7>> system = SeedGains<ceres::Jet<double, 7>>(ForceAidedSystem<double>{});
  const Scenario s = Step36();
  for (auto _ : state) {
    const auto t = SimulateFixedStep(system, s, 1e-4);
    benchmark::DoNotOptimize(ItaeMotorAngle(t, 1.0, 2.0).v);
  }
}
BENCHMARK(BM_Rk4JetGradientOfItae)->Unit(benchmark::kMillisecond);

// A minimal independent program with the same CVODE: the six plant and controller states
// only (no energy states), the model's free functions as the right-hand side, dense BDF
// with CVODE's own difference-quotient Jacobian and dense LU, rtol 1e-5, atol 1e-8, CVode
// to each 1 ms sample (CV_NORMAL, stop time at the end) and Fn computed there.
struct MinimalLoop {
  ForceAidedSystem<double> system;
  DerivedScrewParams<double> screw = DeriveScrewParams(system.actuator.screw);  // tan αb once
  double command = 36.0;
  static int Rhs(realtype, N_Vector y, N_Vector ydot, void* user) {
    const auto* self = static_cast<const MinimalLoop*>(user);
    const double* x = N_VGetArrayPointer(y);
    double* r = N_VGetArrayPointer(ydot);
    const ActuatorState<double> plant{x[0], x[1], x[2]};
    const ControllerState<double> state{x[3], x[4], x[5]};
    const auto& s = self->system;
    const ControllerOutput<double> c =
        EvaluateController(s.controller, s.actuator.limits, s.saturation, state, self->command, plant.motor_angle, plant.current);
    const ActuatorForces<double> f =
        EvaluateActuatorForces(s.actuator, self->screw, s.dynamics, plant, ActuatorInput<double>{c.voltage, 0.0});
    r[0] = plant.motor_speed, r[1] = f.motor_acceleration, r[2] = f.current_rate;
    r[3] = c.rate.position_error_integral, r[4] = c.rate.filtered_motor_angle, r[5] = c.rate.current_error_integral;
    return 0;
  }
};

void BM_MinimalCvodeProgram(benchmark::State& state) {
  MinimalLoop loop;
  std::vector<double> fn(1001);
  long steps = 0;
  for (auto _ : state) {
    SUNContext context;
    SUNContext_Create(nullptr, &context);
    N_Vector y = N_VNew_Serial(6, context);
    N_VConst(0.0, y);
    N_VGetArrayPointer(y)[4] = 0.0;  // filter at the start angle 0
    void* memory = CVodeCreate(CV_BDF, context);
    CVodeInit(memory, MinimalLoop::Rhs, 0.0, y);
    CVodeSetUserData(memory, &loop);
    CVodeSStolerances(memory, 1e-5, 1e-8);
    CVodeSetMaxNumSteps(memory, 100000);
    SUNMatrix matrix = SUNDenseMatrix(6, 6, context);
    SUNLinearSolver solver = SUNLinSol_Dense(y, matrix, context);
    CVodeSetLinearSolver(memory, solver, matrix);
    CVodeSetStopTime(memory, 1.0);
    realtype t = 0.0;
    for (int k = 0; k <= 1000; ++k) {
      if (k > 0) CVode(memory, 1e-3 * k, y, &t, CV_NORMAL);
      const double* x = N_VGetArrayPointer(y);
      fn[static_cast<std::size_t>(k)] =
          EvaluateActuatorForces(loop.system.actuator, loop.screw, loop.system.dynamics,
                                 ActuatorState<double>{x[0], x[1], x[2]}, ActuatorInput<double>{})
              .normal_force;
    }
    CVodeGetNumSteps(memory, &steps);
    benchmark::DoNotOptimize(fn.back());
    CVodeFree(&memory);
    SUNLinSolFree(solver);
    SUNMatDestroy(matrix);
    N_VDestroy(y);
    SUNContext_Free(&context);
  }
  const auto& r = Reference(true);
  double worst = 0.0;
  for (std::size_t k = 0; k < fn.size(); ++k) worst = std::max(worst, std::abs(fn[k] - r.outputs[k].normal_force));
  state.counters["fn_error_rel"] = worst / 3000.0;
  state.counters["steps"] = static_cast<double>(steps);
}
BENCHMARK(BM_MinimalCvodeProgram)->Unit(benchmark::kMillisecond);

// Gradient of the ITAE of the motor angle (the step at zero, 1 s, 1001 samples) with
// respect to the 7 gains: RK4-Jet at 0.1 ms (the path CVODES replaces) and CVODES forward
// sensitivities at the simulation's tolerances (rtol 1e-5, atol 1e-8), staggered or
// simultaneous corrector, sensitivities in the error test or not. cost_ratio = CPU per
// gradient / CPU per default simulation (BM_CvodeBdfStepAtZero/method:3), both measured
// inside the benchmark.
// Jet<8> with 7 directions: what Problem 2 (optimize/pid_tuning.hpp) evaluates with (an even
// dimension vectorises: one Jet<8> right-hand side costs ~0.83 of a Jet<7> one).
using GradientJet = ceres::Jet<double, 8>;
ForceAidedSystem<GradientJet> SeededGains() {
  return SeedGains<GradientJet>(ForceAidedSystem<double>{});
}

// CPU time of this thread [s] (the benchmark's own CPU column, per call).
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Median CPU time of one default simulation of the step at zero (BM_CvodeBdfStepAtZero's
// default method) [s], measured in the gradient benchmark itself, so that the cost ratio
// is of two figures taken under the same load.
double SimulationCpuSeconds() {
  const ForceAidedSystem<double> system;
  const Scenario s = Step36AtZero();
  AdaptiveOptions options;
  options.relative_tolerance = 1e-5;
  options.absolute_tolerance = 1e-8;
  std::vector<double> times;
  for (int k = 0; k < 21; ++k) {
    const double start = ThreadCpuSeconds();
    const auto t = SimulateAdaptive(system, s, options);
    benchmark::DoNotOptimize(t.outputs.back().normal_force);
    times.push_back(ThreadCpuSeconds() - start);
  }
  std::nth_element(times.begin(), times.begin() + 10, times.end());
  return times[10];
}

// gradient_ms: CPU per gradient; simulation_ms: CPU per default simulation (same run);
// cost_ratio = gradient_ms / simulation_ms.
void ReportRatio(benchmark::State& state, double gradient_cpu_s, std::int64_t gradients) {
  const double gradient = gradient_cpu_s / static_cast<double>(std::max<std::int64_t>(gradients, 1));
  const double simulation = SimulationCpuSeconds();
  state.counters["gradient_ms"] = 1e3 * gradient;
  state.counters["simulation_ms"] = 1e3 * simulation;
  state.counters["cost_ratio"] = gradient / simulation;
}

void BM_Rk4JetGradientOfItaeStepAtZero(benchmark::State& state) {
  const ForceAidedSystem<GradientJet> system = SeededGains();
  const Scenario s = Step36AtZero();
  double cpu = 0.0;
  std::int64_t count = 0;
  for (auto _ : state) {
    const double start = ThreadCpuSeconds();
    const auto t = SimulateFixedStep(system, s, 1e-4);
    benchmark::DoNotOptimize(ItaeMotorAngle(t, 0.0, 1.0).v);
    cpu += ThreadCpuSeconds() - start, ++count;
  }
  ReportRatio(state, cpu, count);
}
BENCHMARK(BM_Rk4JetGradientOfItaeStepAtZero)->Unit(benchmark::kMillisecond);

// outputs 0: everything computed (energies in the ODE, all outputs with Jets: the path
// before); 1: without the energies (6 states and their sensitivities in CVODES); 2: also
// only the kinematic outputs with Jets (what the ITAE of θm reads; Problems 2 and 3b's
// setting). compiled 0: SUNDIALS' own (unoptimised) vector kernels, 1: compiled ones.
void BM_CvodesGradientOfItaeStepAtZero(benchmark::State& state) {
  const ForceAidedSystem<GradientJet> system = SeededGains();
  const Scenario s = Step36AtZero();
  SensitivityOptions options;
  options.adaptive.relative_tolerance = 1e-5;
  options.adaptive.absolute_tolerance = 1e-8;
  options.settings.staggered = state.range(0) == 1;
  options.settings.error_control = state.range(1) == 1;
  options.outputs.energies = state.range(2) == 0;
  options.outputs.forces = state.range(2) <= 1;
  options.adaptive.compiled_vector_operations = state.range(3) == 1;
  options.settings.parameter_scales = GainValues(ForceAidedSystem<double>{});
  Trajectory<GradientJet> t;
  double cpu = 0.0;
  std::int64_t count = 0;
  for (auto _ : state) {
    const double start = ThreadCpuSeconds();
    t = SimulateSensitivities(system, s, 7, options);
    benchmark::DoNotOptimize(ItaeMotorAngle(t, 0.0, 1.0).v);
    cpu += ThreadCpuSeconds() - start, ++count;
  }
  state.counters["rhs_evaluations"] = static_cast<double>(t.rhs_evaluations);
  state.counters["steps"] = static_cast<double>(t.steps);
  ReportRatio(state, cpu, count);
}
BENCHMARK(BM_CvodesGradientOfItaeStepAtZero)
    ->ArgNames({"staggered", "error_control", "outputs", "compiled"})
    ->Args({1, 1, 0, 0})
    ->ArgsProduct({{0, 1}, {0, 1}, {0, 1, 2}, {1}})
    ->Unit(benchmark::kMillisecond);

// The same 7 gains, each entry scaled by its gain: the worst entry's error relative to the
// largest entry (docs/dynamics-performance.md's accuracy table).
std::vector<double> GainScales() {
  return GainValues(ForceAidedSystem<double>{});
}

double WorstScaledError(const GradientJet& gradient, const GradientJet& reference) {
  const std::vector<double> scales = GainScales();
  double largest = 0.0, worst = 0.0;
  for (int k = 0; k < 7; ++k) largest = std::max(largest, std::abs(scales[k] * reference.v[k]));
  for (int k = 0; k < 7; ++k) worst = std::max(worst, std::abs(scales[k] * (gradient.v[k] - reference.v[k])));
  return worst / largest;
}

// The gradient of the sampled (trapezoid, 1 ms) ITAE of θm by CVODES staggered at rtol
// 1e-11, atol 1e-13: the reference of the accuracy table.
const GradientJet& TrapezoidReference() {
  static const GradientJet reference = [] {
    SensitivityOptions options;
    options.adaptive.relative_tolerance = 1e-11;
    options.adaptive.absolute_tolerance = 1e-13;
    options.outputs.energies = false;
    options.outputs.forces = false;
    options.settings.parameter_scales = GainScales();
    return ItaeMotorAngle(SimulateSensitivities(SeededGains(), Step36AtZero(), 7, options), 0.0, 1.0);
  }();
  return reference;
}

// Forward sensitivities in the Problems' setting (kinematic outputs, no energies, in the
// error test) with the accuracy against TrapezoidReference, for the table beside the
// adjoint and the accuracy-cost table of the three correctors. method 0: CVODES staggered
// (the default), 1: CVODES simultaneous, 2: augmented (state and sensitivities as one ODE
// in CVODE, SensitivitySettings::augmented); rtol = 10^(-rtol_exp10 / 10), atol = 1e-3 rtol;
// CVODE's Newton convergence coefficient 10^(-nlconv_exp) (1: its default 0.1).
void BM_CvodesGradientOfItaeStepAtZeroAccuracy(benchmark::State& state) {
  const ForceAidedSystem<GradientJet> system = SeededGains();
  SensitivityOptions options;
  options.adaptive.relative_tolerance = std::pow(10.0, -static_cast<double>(state.range(1)) / 10.0);
  options.adaptive.absolute_tolerance = 1e-3 * options.adaptive.relative_tolerance;
  options.adaptive.nonlinear_convergence_coefficient = std::pow(10.0, -static_cast<double>(state.range(2)));
  options.settings.staggered = state.range(0) == 0;
  options.settings.augmented = state.range(0) == 2;
  options.outputs.energies = false;
  options.outputs.forces = false;
  options.settings.parameter_scales = GainScales();
  Trajectory<GradientJet> trajectory;
  GradientJet itae;
  double cpu = 0.0;
  std::int64_t count = 0;
  for (auto _ : state) {
    const double start = ThreadCpuSeconds();
    trajectory = SimulateSensitivities(system, Step36AtZero(), 7, options);
    itae = ItaeMotorAngle(trajectory, 0.0, 1.0);
    benchmark::DoNotOptimize(itae.v);
    cpu += ThreadCpuSeconds() - start, ++count;
  }
  state.counters["error_rel"] = WorstScaledError(itae, TrapezoidReference());
  state.counters["steps"] = static_cast<double>(trajectory.steps);
  ReportRatio(state, cpu, count);
}
BENCHMARK(BM_CvodesGradientOfItaeStepAtZeroAccuracy)
    ->ArgNames({"method", "rtol_exp10", "nlconv_exp"})
    ->ArgsProduct({{0, 1, 2}, {50, 55, 60, 65, 70}, {1}})
    ->ArgsProduct({{2}, {50, 55, 60, 65, 70}, {2}})
    ->Unit(benchmark::kMillisecond);

// The accuracy of one gain point (the rows above) moves by up to 10 × with a rounding-level
// change of the model or the tolerance, so the correctors are compared over 30 gain points
// instead: point 0 the default gains, the others each gain × U(0.7, 1.4) (seed 3). At each
// point the ITAE gradient w.r.t. the 7 gains and the sampled Fn gradients (the Problems'
// epigraph rows: every 1 ms sample) against CVODES staggered at rtol 1e-11, each entry
// scaled by its gain, the worst relative to the largest; the counters are the median and
// largest over the points, and the median CPU of one gradient. method 0: CVODES
// staggered, 2: augmented; rtol 10^(−rtol_exp10/10), atol 1e-3 rtol, Problems' outputs.
// One iteration: the whole distribution (~0.2-1 s per row).
void BM_GradientErrorOverGainPoints(benchmark::State& state) {
  const Scenario scenario = Step36AtZero();
  const double rtol = std::pow(10.0, -static_cast<double>(state.range(1)) / 10.0);
  constexpr int kPoints = 30;
  struct Point {
    ForceAidedSystem<GradientJet> system;
    std::vector<double> scales;  // the 7 gains [their units]
  };
  auto gradient = [&](const Point& point, bool augmented, double relative_tolerance) {
    SensitivityOptions options;
    options.adaptive.relative_tolerance = relative_tolerance;
    options.adaptive.absolute_tolerance = 1e-3 * relative_tolerance;
    options.settings.augmented = augmented;
    options.outputs.energies = false;
    options.outputs.forces = false;
    options.settings.parameter_scales = point.scales;
    return SimulateSensitivities(point.system, scenario, 7, options);
  };
  std::vector<double> itae_errors, fn_errors, cpu;
  for (auto _ : state) {
    std::mt19937 random(3);
    std::uniform_real_distribution<double> factor(0.7, 1.4);
    std::vector<Point> points;
    std::vector<Trajectory<GradientJet>> references;
    for (int p = 0; p < kPoints; ++p) {
      ForceAidedSystem<double> plain;
      if (p > 0)
        for (double* gain : Gains(plain)) *gain *= factor(random);
      Point point{SeedGains<GradientJet>(plain), GainValues(plain)};
      references.push_back(gradient(point, false, 1e-11));
      points.push_back(std::move(point));
    }
    // The timed gradients one after the other, as a study runs them (a gradient right after
    // a 1e-11 reference paid glibc's heap trimming: 3 × the time, in page faults).
    itae_errors.clear(), fn_errors.clear(), cpu.clear();
    for (int p = 0; p < kPoints; ++p) {
      const Point& point = points[static_cast<std::size_t>(p)];
      const Trajectory<GradientJet>& reference = references[static_cast<std::size_t>(p)];
      const double start = ThreadCpuSeconds();
      const Trajectory<GradientJet> trajectory = gradient(point, state.range(0) == 2, rtol);
      cpu.push_back(ThreadCpuSeconds() - start);
      const GradientJet itae = ItaeMotorAngle(trajectory, 0.0, 1.0), exact = ItaeMotorAngle(reference, 0.0, 1.0);
      double largest = 0.0, worst = 0.0, fn_largest = 0.0, fn_worst = 0.0;
      for (int k = 0; k < 7; ++k) {
        const double scale = point.scales[static_cast<std::size_t>(k)];
        largest = std::max(largest, std::abs(scale * exact.v[k]));
        worst = std::max(worst, std::abs(scale * (itae.v[k] - exact.v[k])));
        for (std::size_t i = 0; i < reference.outputs.size(); ++i) {
          fn_largest = std::max(fn_largest, std::abs(scale * reference.outputs[i].normal_force.v[k]));
          fn_worst = std::max(fn_worst, std::abs(scale * (trajectory.outputs[i].normal_force.v[k] -
                                                          reference.outputs[i].normal_force.v[k])));
        }
      }
      itae_errors.push_back(worst / largest);
      fn_errors.push_back(fn_worst / fn_largest);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  state.counters["itae_error_median"] = median(itae_errors);
  state.counters["itae_error_max"] = *std::max_element(itae_errors.begin(), itae_errors.end());
  state.counters["fn_error_median"] = median(fn_errors);
  state.counters["fn_error_max"] = *std::max_element(fn_errors.begin(), fn_errors.end());
  state.counters["gradient_ms_median"] = 1e3 * median(cpu);
}
BENCHMARK(BM_GradientErrorOverGainPoints)
    ->ArgNames({"method", "rtol_exp10"})
    ->ArgsProduct({{0, 2}, {50, 60, 70}})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

// CVODES adjoint (simulate/adjoint.hpp): the gradient of the continuous ITAE ∫ t |36 − θm|
// dt over [0, 1 s] w.r.t. the same 7 gains, one forward recording and one backward
// integration. forward_rtol_exp: the forward's rtol 10^(−arg/10) (50: the simulation's
// 1e-5; atol 1e-3 rtol); the backward's rtol 1e-5 (atol scaled to the metric, default
// AdjointSettings). error_rel: against the adjoint at rtol 1e-11 (forward and backward) —
// the continuous integral's gradient, which the sampled one above differs from.
AdjointOptions AdjointBenchOptions(double forward_rtol, double backward_rtol) {
  AdjointOptions options;
  options.adaptive.relative_tolerance = forward_rtol;
  options.adaptive.absolute_tolerance = 1e-3 * forward_rtol;
  options.settings.relative_tolerance = backward_rtol;
  options.settings.parameter_scales = GainScales();
  return options;
}

IntegralMetric ItaeOfMotorAngleStepAtZero() {
  IntegralMetric metric;
  metric.signal = "motor_angle_rad";  // target: the command, 36 rad
  metric.window_start_s = 0.0;
  metric.window_end_s = 1.0;
  return metric;
}

const GradientJet& AdjointReference() {
  static const GradientJet reference =
      AdjointGradientOfIntegral(SeededGains(), Step36AtZero(), ItaeOfMotorAngleStepAtZero(), 7,
                                AdjointBenchOptions(1e-11, 1e-11))
          .metric;
  return reference;
}

void BM_CvodesAdjointGradientOfItaeStepAtZero(benchmark::State& state) {
  const ForceAidedSystem<GradientJet> system = SeededGains();
  const Scenario s = Step36AtZero();
  const IntegralMetric metric = ItaeOfMotorAngleStepAtZero();
  const AdjointOptions options = AdjointBenchOptions(std::pow(10.0, -static_cast<double>(state.range(0)) / 10.0), 1e-5);
  AdjointGradient<GradientJet> result;
  double cpu = 0.0;
  std::int64_t count = 0;
  for (auto _ : state) {
    const double start = ThreadCpuSeconds();
    result = AdjointGradientOfIntegral(system, s, metric, 7, options);
    benchmark::DoNotOptimize(result.metric.v);
    cpu += ThreadCpuSeconds() - start, ++count;
  }
  state.counters["forward_steps"] = static_cast<double>(result.forward_steps);
  state.counters["backward_steps"] = static_cast<double>(result.backward_steps);
  state.counters["jet_passes"] = static_cast<double>(result.jet_evaluations);
  state.counters["crossings"] = static_cast<double>(result.crossings);
  state.counters["error_rel"] = WorstScaledError(result.metric, AdjointReference());
  ReportRatio(state, cpu, count);
}
BENCHMARK(BM_CvodesAdjointGradientOfItaeStepAtZero)
    ->ArgName("forward_rtol_exp")
    ->Arg(50)
    ->Arg(55)
    ->Arg(60)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
