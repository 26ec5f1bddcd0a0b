// Tests of simulate/adjoint.hpp: CVODES adjoint gradients of integral metrics (ITAE of θm,
// of Fn and of lp; electrical energy) against central differences of the same continuous
// integral computed independently (a forward CVODE quadrature of g over the closed loop at
// rtol 1e-12, with a clock state for the weight t − t0), and against the forward
// sensitivities of simulate/sensitivity.hpp (the trapezoid over 0.1 ms samples: another
// integrator of the gradient and another discretisation of the integral).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/adjoint.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/metrics.hpp"
#include "simulate/sensitivity.hpp"
#include "tests/support/closed_loop_test_support.hpp"

namespace simulate_adjoint_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::testing;  // ActuatorParameter, AngleStep, ForceStep, Gain, MotorAngleStep

namespace {

using Jet = ceres::Jet<double, 5>;
constexpr std::size_t kParameters = 5;

using Parameter = std::function<double&(ForceAidedSystem<double>&, std::size_t)>;
using JetParameter = std::function<Jet&(ForceAidedSystem<Jet>&, std::size_t)>;

// Problem 2's disturbance scenario: in equilibrium at the hold point lp* = 1.6 mm with
// Fd = 0, a 15 N push at 0.2 s.
Scenario Push(const ForceAidedSystem<double>& system) {
  Scenario s;
  s.duration_s = 0.3;
  s.sample_interval_s = 1e-3;
  s.setpoint_kind = SetpointKind::piston_travel;
  s.initial_setpoint = 1.6e-3;
  s.initial_motor_angle_rad = system.MotorAngleCommand(SetpointKind::piston_travel, 1.6e-3);
  s.disturbances = {{0.2, 15.0}};
  return s;
}

// The metric J = ∫_{t0}^{t1} g dt by CVODE with g as a forward quadrature in the local
// error test (rtol 1e-12, atol 1e-14): the states are the 6 dynamic ones and a clock τ
// (τ' = 1, for the ITAE's weight τ − t0), restarted at every event; e = r − y from
// KinematicOutputs (ITAE) or V i from the controller (energy). Independent of
// simulate/adjoint.hpp: no adjoint, no Jets, no pieces.
double ContinuousMetric(const ForceAidedSystem<double>& system, const Scenario& scenario, const IntegralMetric& metric,
                        bool equilibrium_start) {
  constexpr std::size_t n = kClosedLoopStateSize;
  std::vector<std::size_t> dynamic;
  const auto names = ForceAidedSystem<double>::StateNames();
  for (std::size_t i = 0; i < n; ++i)
    if (names[i].rfind("energy.", 0) != 0) dynamic.push_back(i);
  REQUIRE(dynamic.size() == 6);
  const std::array<double, n> start = equilibrium_start
                                          ? system.EquilibriumState(scenario.initial_motor_angle_rad,
                                                                    scenario.initial_disturbance_N)
                                          : system.InitialState(scenario.initial_motor_angle_rad);
  AdaptiveOptions options{.relative_tolerance = 1e-12, .absolute_tolerance = 1e-14};
  std::vector<double> times = {0.0, metric.window_start_s, metric.window_end_s};
  for (const auto& e : scenario.setpoints) times.push_back(e.time_s);
  for (const auto& e : scenario.disturbances) times.push_back(e.time_s);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  std::vector<double> y(7);
  for (std::size_t k = 0; k < 6; ++k) y[k] = start[dynamic[k]];
  y[6] = 0.0;
  std::array<double, n> frame = start;
  double total = 0.0;
  const double target = metric.target ? *metric.target : 0.0;
  for (std::size_t s = 0; s + 1 < times.size() && times[s] < metric.window_end_s; ++s) {
    const double a = times[s], b = times[s + 1];
    const double command = system.MotorAngleCommand(
        scenario.setpoint_kind, ScheduleValue(scenario.initial_setpoint, scenario.setpoints, a));
    const double force = ScheduleValue(scenario.initial_disturbance_N, scenario.disturbances, a);
    const double r = metric.target ? target : command;
    CvodeSolver solver(7, options);
    solver.EnableQuadratures(1);
    auto load = [&](const double* state) {
      for (std::size_t k = 0; k < 6; ++k) frame[dynamic[k]] = state[k];
    };
    double q = 0.0;
    solver.Restart(
        a, y.data(),
        [&](const double* state, double* rate) {
          load(state);
          std::array<double, n> out;
          system.Derivative(frame, command, force, out, false);
          for (std::size_t k = 0; k < 6; ++k) rate[k] = out[dynamic[k]];
          rate[6] = 1.0;
        },
        &q,
        [&](const double* state, double* rate) {
          const double t = state[6];
          if (t < metric.window_start_s) {
            rate[0] = 0.0;
            return;
          }
          load(state);
          if (metric.kind == IntegralMetric::Kind::electrical_energy) {
            const ClosedLoopState<double> c = UnpackState(frame);
            const double voltage = EvaluateController(system.controller, system.actuator.limits, system.saturation,
                                                      c.controller, command, c.plant.motor_angle, c.plant.current)
                                       .voltage;
            rate[0] = voltage * c.plant.current;
            return;
          }
          SampleOutputs<double> o = system.KinematicOutputs(frame, command, force);
          double value = 0.0;
          VisitOutputs(o, [&](const char* name, double& x) {
            if (name == metric.signal) value = x;
          });
          rate[0] = (t - metric.window_start_s) * std::abs(r - value);
        });
    solver.AdvanceWithQuadraturesTo(b, b, y.data(), &q);
    if (a >= metric.window_start_s - 1e-12) total += q;
  }
  return total;
}

// Central differences p dJ/dp of ContinuousMetric, relative step 3e-4. On the 1 s step the
// ITAE is strongly curved in the position integral time (the hold's creep): relative steps
// 3e-3, 1e-3, 3e-4 give −2.1534e-2, −2.1564e-2, −2.15679e-2 (O(h²), ~2e-5 left at 3e-4),
// and at rtol 1e-10 with 1e-4 the integrator's noise was ~3e-4 of the entry.
std::array<double, kParameters> CentralDifferences(const Scenario& scenario, const IntegralMetric& metric,
                                                   const Parameter& parameter, bool equilibrium_start) {
  std::array<double, kParameters> d{};
  for (std::size_t k = 0; k < kParameters; ++k) {
    ForceAidedSystem<double> up, down;
    const double p = parameter(up, k), h = 3e-4 * std::abs(p);
    parameter(up, k) += h;
    parameter(down, k) -= h;
    d[k] = p * (ContinuousMetric(up, scenario, metric, equilibrium_start) -
                ContinuousMetric(down, scenario, metric, equilibrium_start)) /
           (2.0 * h);
  }
  return d;
}

ForceAidedSystem<Jet> Seeded(const JetParameter& parameter) {
  ForceAidedSystem<Jet> system = CastSystem<Jet>(ForceAidedSystem<double>{});
  for (std::size_t k = 0; k < kParameters; ++k) parameter(system, k).v[static_cast<int>(k)] = 1.0;
  return system;
}

AdjointOptions Options(const Parameter& parameter) {
  AdjointOptions o;
  o.adaptive.relative_tolerance = 1e-8;
  o.adaptive.absolute_tolerance = 1e-10;
  ForceAidedSystem<double> base;
  for (std::size_t k = 0; k < kParameters; ++k) o.settings.parameter_scales.push_back(parameter(base, k));
  return o;
}

// Scaled adjoint derivatives p_k dJ/dp_k against a reference, within `tolerance` of the
// largest scaled reference entry.
void CheckScaled(const Jet& adjoint, const std::array<double, kParameters>& reference, const Parameter& parameter,
                 double tolerance, const char* what) {
  double scale = 0.0;
  for (double r : reference) scale = std::max(scale, std::abs(r));
  REQUIRE(scale > 0.0);
  for (std::size_t k = 0; k < kParameters; ++k) {
    ForceAidedSystem<double> base;
    const double scaled = parameter(base, k) * adjoint.v[static_cast<int>(k)];
    INFO(what << ": parameter " << k << " adjoint " << scaled << " reference " << reference[k] << " scale " << scale);
    CHECK(std::abs(scaled - reference[k]) <= tolerance * scale);
  }
}

const Parameter kGain = [](ForceAidedSystem<double>& s, std::size_t k) -> double& { return Gain(s, k); };
const JetParameter kJetGain = [](ForceAidedSystem<Jet>& s, std::size_t k) -> Jet& { return Gain(s, k); };
const Parameter kActuator = [](ForceAidedSystem<double>& s, std::size_t k) -> double& { return ActuatorParameter(s, k); };
const JetParameter kJetActuator = [](ForceAidedSystem<Jet>& s, std::size_t k) -> Jet& { return ActuatorParameter(s, k); };

}  // namespace

TEST_CASE("adjoint gradient of the ITAE of the motor angle matches central differences and forward sensitivities",
          "[simulate][adjoint]") {
  const Scenario scenario = AngleStep();  // two segments: rest, then the 4 rad step at 10 ms
  IntegralMetric metric;
  metric.signal = "motor_angle_rad";  // target: the command at t1 (4 rad)
  metric.window_start_s = 0.01;
  metric.window_end_s = 0.3;
  const auto result = AdjointGradientOfIntegral(Seeded(kJetGain), scenario, metric, kParameters, Options(kGain));
  CHECK(result.segments == 2);
  // The value: the same integral by the independent forward quadrature.
  IntegralMetric reference_metric = metric;
  reference_metric.target = 4.0;
  const double value = ContinuousMetric(ForceAidedSystem<double>{}, scenario, reference_metric, false);
  CHECK(result.metric.a == Approx(value).epsilon(1e-6));
  CheckScaled(result.metric, CentralDifferences(scenario, reference_metric, kGain, false), kGain, 1e-4,
              "central differences");
  // Central differences: within 1e-4 of the largest entry (their own truncation error is
  // ~2e-5 on the 1 s step; the adjoint at rtol 1e-8 agrees to ~1e-6 here). Forward
  // sensitivities of the trapezoid over 0.1 ms samples (rtol 1e-9): the trapezoid differs
  // from the integral by O(Δ²) (~3e-3 of the gradient at 1 ms on the bench step, so ~3e-5
  // at 0.1 ms): within 2e-4.
  Scenario fine = scenario;
  fine.sample_interval_s = 1e-4;
  SensitivityOptions forward;
  forward.adaptive.relative_tolerance = 1e-9;
  forward.adaptive.absolute_tolerance = 1e-11;
  forward.outputs.energies = false;
  forward.outputs.forces = false;
  const auto trajectory = SimulateSensitivities(Seeded(kJetGain), fine, kParameters, forward);
  const Jet trapezoid = ItaeMotorAngle(trajectory, 0.01, 0.3);
  std::array<double, kParameters> sensitivities{};
  for (std::size_t k = 0; k < kParameters; ++k) {
    ForceAidedSystem<double> base;
    sensitivities[k] = Gain(base, k) * trapezoid.v[static_cast<int>(k)];
  }
  CHECK(trapezoid.a == Approx(value).epsilon(1e-5));
  CheckScaled(result.metric, sensitivities, kGain, 2e-4, "forward sensitivities");
}

TEST_CASE("adjoint gradient of the ITAE of Fn and of the electrical energy w.r.t. actuator parameters",
          "[simulate][adjoint]") {
  // The force lookup's command θm*(p) carries derivatives: Kb, R, preload, slider arm, Jm.
  const Scenario scenario = ForceStep();
  IntegralMetric itae;
  itae.signal = "normal_force_N";
  itae.target = 3000.0;
  itae.window_start_s = 0.01;
  itae.window_end_s = 0.3;
  const auto result = AdjointGradientOfIntegral(Seeded(kJetActuator), scenario, itae, kParameters, Options(kActuator));
  CHECK(result.metric.a == Approx(ContinuousMetric(ForceAidedSystem<double>{}, scenario, itae, false)).epsilon(1e-6));
  CheckScaled(result.metric, CentralDifferences(scenario, itae, kActuator, false), kActuator, 1e-4, "ITAE of Fn");

  IntegralMetric energy;
  energy.kind = IntegralMetric::Kind::electrical_energy;
  energy.window_start_s = 0.0;
  energy.window_end_s = 0.2;  // the window ends before the scenario (the forward stops at t1)
  const auto energy_result =
      AdjointGradientOfIntegral(Seeded(kJetActuator), scenario, energy, kParameters, Options(kActuator));
  CHECK(energy_result.crossings == 0);
  CHECK(energy_result.metric.a ==
        Approx(ContinuousMetric(ForceAidedSystem<double>{}, scenario, energy, false)).epsilon(1e-6));
  CheckScaled(energy_result.metric, CentralDifferences(scenario, energy, kActuator, false), kActuator, 1e-4,
              "electrical energy");
}

TEST_CASE("adjoint gradient from an equilibrium start includes lambda(0) dx0/dp", "[simulate][adjoint]") {
  // Problem 2's push: the start EquilibriumState depends on the gains (z = Tpi i / Kpp,
  // w = Tii R i / Kip), so λ(0)ᵀ ∂x0/∂p is part of the gradient; without it the check
  // below fails (asserted: the term is many times the tolerance).
  const ForceAidedSystem<double> base;
  const Scenario scenario = Push(base);
  const ForceAidedSystem<Jet> system = Seeded(kJetGain);
  const auto start = system.EquilibriumState(Jet(scenario.initial_motor_angle_rad), Jet(scenario.initial_disturbance_N));
  IntegralMetric metric;
  metric.signal = "piston_travel_m";
  metric.target = 1.6e-3;
  metric.window_start_s = 0.2;
  metric.window_end_s = 0.3;
  const auto result = AdjointGradientOfIntegral(system, scenario, metric, kParameters, Options(kGain), &start);
  const auto reference = CentralDifferences(scenario, metric, kGain, true);
  CheckScaled(result.metric, reference, kGain, 1e-4, "with the start's term");
  double scale = 0.0, term = 0.0;
  for (std::size_t k = 0; k < kParameters; ++k) {
    scale = std::max(scale, std::abs(reference[k]));
    ForceAidedSystem<double> b;
    term = std::max(term, std::abs(Gain(b, k) * result.initial_state_term[k]));
  }
  INFO("largest scaled lambda(0) dx0/dp " << term << " of the largest scaled entry " << scale);
  CHECK(term > 20.0 * 1e-4 * scale);
}

TEST_CASE("adjoint gradient at the benchmark's tolerances resolves the current loop's first milliseconds",
          "[simulate][adjoint]") {
  // The 36 rad step at t = 0 of bench_simulate (1 s): forward rtol 1e-6, backward 1e-5.
  // Without AdjointSettings::start_grading one backward step of 15 ms crossed the first
  // millisecond, where the current-loop gains act, and their derivatives came out with
  // the wrong sign (5e-2 of the largest entry; measured, docs/dynamics-performance.md).
  const Scenario scenario = MotorAngleStep(1.0, 0.0, 36.0);
  IntegralMetric metric;
  metric.signal = "motor_angle_rad";
  metric.target = 36.0;
  metric.window_start_s = 0.0;
  metric.window_end_s = 1.0;
  AdjointOptions options = Options(kGain);
  options.adaptive.relative_tolerance = 1e-6;
  options.adaptive.absolute_tolerance = 1e-9;
  options.settings.relative_tolerance = 1e-5;
  const auto result = AdjointGradientOfIntegral(Seeded(kJetGain), scenario, metric, kParameters, options);
  CHECK(result.crossings > 0);  // |e| has kinks here: the backward restarts there
  CheckScaled(result.metric, CentralDifferences(scenario, metric, kGain, false), kGain, 2e-4,
              "bench step at the bench tolerances");
}

TEST_CASE("adjoint gradient with fewer directions than the Jet has", "[simulate][adjoint]") {
  // Jet<8> seeded in 5 directions: the same 5 derivatives (each derivative part is computed
  // by the same operations on the same values, the steps depend on the values only) and
  // zeros in the other 3.
  using Wide = ceres::Jet<double, 8>;
  ForceAidedSystem<Wide> wide = CastSystem<Wide>(ForceAidedSystem<double>{});
  for (std::size_t k = 0; k < kParameters; ++k) Gain(wide, k).v[static_cast<int>(k)] = 1.0;
  IntegralMetric metric;
  metric.signal = "motor_angle_rad";
  metric.window_start_s = 0.01;
  metric.window_end_s = 0.3;
  const auto narrow = AdjointGradientOfIntegral(Seeded(kJetGain), AngleStep(), metric, kParameters, Options(kGain));
  const auto result = AdjointGradientOfIntegral(wide, AngleStep(), metric, kParameters, Options(kGain));
  CHECK(result.metric.a == narrow.metric.a);
  for (int k = 0; k < 8; ++k) {
    INFO("direction " << k);
    CHECK(result.metric.v[k] == (k < 5 ? narrow.metric.v[k] : 0.0));
  }
}

TEST_CASE("adjoint gradient refuses what it cannot differentiate", "[simulate][adjoint]") {
  const ForceAidedSystem<Jet> system = Seeded(kJetGain);
  IntegralMetric metric;
  metric.signal = "normal_force_N";
  metric.window_start_s = 0.0;
  metric.window_end_s = 0.3;
  CHECK_THROWS_AS(AdjointGradientOfIntegral(system, AngleStep(), metric, kParameters), std::invalid_argument);  // no target
  metric.target = 3000.0;
  metric.signal = "no_such_signal";
  CHECK_THROWS_AS(AdjointGradientOfIntegral(system, AngleStep(), metric, kParameters), std::invalid_argument);
  metric.signal = "normal_force_N";
  metric.window_end_s = 0.5;  // beyond the scenario
  CHECK_THROWS_AS(AdjointGradientOfIntegral(system, AngleStep(), metric, kParameters), std::invalid_argument);
  metric.window_end_s = 0.3;
  CHECK_THROWS_AS(AdjointGradientOfIntegral(system, AngleStep(), metric, 0), std::invalid_argument);
}

}  // namespace simulate_adjoint_test
