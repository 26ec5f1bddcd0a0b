// Tests of simulate/sensitivity.hpp: CVODES forward-sensitivity gradients of step metrics
// (ITAE, t50, energy, a sampled signal) against central differences of CVODE simulations at a
// tight tolerance, and against the RK4-Jet path (simulate/fixed_step.hpp) — an independent
// integrator and an independent way of differentiating.
#include <catch2/catch.hpp>

#include <cmath>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "simulate/sensitivity.hpp"
#include "tests/support/closed_loop_test_support.hpp"

namespace simulate_sensitivity_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using namespace clutchopt::testing;  // ActuatorParameter, AngleStep, ForceStep, Gain

namespace {

using Jet = ceres::Jet<double, 6>;
constexpr std::size_t kGains = 5;

// The metrics of the test, for any scalar.
template <class T>
std::array<T, 4> Metrics(const Trajectory<T>& t) {
  const T itae = ItaeMotorAngle(t, 0.01, 0.3);
  const auto t50 = FractionTime<T>(t, 0.01, 0.3, MotorAngleSignal<T>, T(4.0), 0.5);
  const T energy = EnergyInWindow(t, 0.0, 0.3);
  const T angle = t.outputs[60].motor_angle;  // a sampled signal (t = 60 ms)
  return {itae, t50 ? *t50 : T(std::nan("")), energy, angle};
}

template <class T>
std::array<T, 4> ForceMetrics(const Trajectory<T>& t) {
  const T itae = Itae<T>(t, 0.01, 0.3, NormalForceSignal<T>, T(3000.0));
  const auto t50 = FractionTime<T>(t, 0.01, 0.3, NormalForceSignal<T>, T(3000.0), 0.5);
  const T energy = EnergyInWindow(t, 0.0, 0.3);
  const T force = t.outputs[150].normal_force;
  return {itae, t50 ? *t50 : T(std::nan("")), energy, force};
}

AdaptiveOptions Tight() {
  AdaptiveOptions o{.relative_tolerance = 1e-10, .absolute_tolerance = 1e-12};
  return o;
}

// Central differences of the metrics of CVODE simulations at rtol 1e-10 [metric / unit of p]
// w.r.t. the five parameters `parameter` names (Gain or ActuatorParameter).
template <class MetricsOf>
std::array<std::array<double, 4>, kGains> CentralDifferences(const Scenario& scenario, MetricsOf metrics_of,
                                                              double& (*parameter)(ForceAidedSystem<double>&, std::size_t)) {
  std::array<std::array<double, 4>, kGains> d{};
  for (std::size_t k = 0; k < kGains; ++k) {
    ForceAidedSystem<double> up, down;
    const double h = 1e-4 * std::abs(parameter(up, k));
    parameter(up, k) += h;
    parameter(down, k) -= h;
    const auto mu = metrics_of(SimulateAdaptive(up, scenario, Tight()));
    const auto md = metrics_of(SimulateAdaptive(down, scenario, Tight()));
    for (std::size_t i = 0; i < 4; ++i) d[k][i] = (mu[i] - md[i]) / (2.0 * h);
  }
  return d;
}

ForceAidedSystem<Jet> Seeded() {
  ForceAidedSystem<Jet> system = CastSystem<Jet>(ForceAidedSystem<double>{});
  for (std::size_t k = 0; k < kGains; ++k) Gain(system, k).v[static_cast<int>(k)] = 1.0;
  return system;
}

// The three correctors of SensitivitySettings: CVODES staggered, CVODES simultaneous, and
// the state with its sensitivities as one ODE in CVODE (augmented).
enum class Corrector { staggered, simultaneous, augmented };

const char* CorrectorName(Corrector corrector) {
  return corrector == Corrector::staggered ? "staggered" : corrector == Corrector::simultaneous ? "simultaneous" : "augmented";
}

SensitivityOptions Options(Corrector corrector = Corrector::staggered) {
  SensitivityOptions o;
  o.adaptive.relative_tolerance = 1e-8;
  o.adaptive.absolute_tolerance = 1e-10;
  o.settings.staggered = corrector == Corrector::staggered;
  o.settings.augmented = corrector == Corrector::augmented;
  ForceAidedSystem<double> base;
  for (std::size_t k = 0; k < kGains; ++k) o.settings.parameter_scales.push_back(Gain(base, k));
  return o;
}

// Scaled sensitivities p_k dM_i/dp_k against central differences (5e-4 of the largest
// scaled entry of metric i: their own noise is ~1e-4) and RK4-Jet (3e-2: RK4 at 0.1 ms is
// another discretisation; its current-loop sensitivities differ by up to ~2 %).
template <class Parameter>
void CheckAgainst(const std::array<Jet, 4>& cvodes, const std::array<std::array<double, 4>, kGains>& reference,
                  const std::array<Jet, 4>& rk4, Parameter parameter) {
  for (std::size_t i = 0; i < 4; ++i) {
    double scale = 0.0;
    for (std::size_t k = 0; k < kGains; ++k) scale = std::max(scale, std::abs(parameter(k) * reference[k][i]));
    REQUIRE(scale > 0.0);
    for (std::size_t k = 0; k < kGains; ++k) {
      const double p = parameter(k);
      const double exact = p * cvodes[i].v[static_cast<int>(k)], central = p * reference[k][i];
      const double jet = p * rk4[i].v[static_cast<int>(k)];
      INFO("parameter " << k << " metric " << i << ": cvodes " << exact << " central " << central << " rk4-jet " << jet
                        << " scale " << scale);
      CHECK(std::abs(exact - central) <= 5e-4 * scale);
      CHECK(std::abs(jet - exact) <= 3e-2 * scale);
    }
  }
}

}  // namespace

TEST_CASE("CVODES sensitivities of ITAE t50 energy and a sample match central differences and RK4-Jet",
          "[simulate][sensitivity]") {
  const Scenario scenario = AngleStep();
  const auto reference = CentralDifferences(scenario, [](const Trajectory<double>& t) { return Metrics(t); }, &Gain<double>);
  const ForceAidedSystem<Jet> system = Seeded();
  const auto rk4 = Metrics(SimulateFixedStep(system, scenario, 1e-4));
  for (Corrector corrector : {Corrector::staggered, Corrector::simultaneous, Corrector::augmented}) {
    const Trajectory<Jet> trajectory = SimulateSensitivities(system, scenario, kGains, Options(corrector));
    REQUIRE(trajectory.integrator == "cvodes");
    const auto cvodes = Metrics(trajectory);
    INFO("corrector " << CorrectorName(corrector));
    // Values: the CVODE trajectory itself (same integrator at rtol 1e-8).
    const auto plain = Metrics(SimulateAdaptive(ForceAidedSystem<double>{}, scenario, Tight()));
    for (std::size_t i = 0; i < 4; ++i) {
      INFO("metric " << i);
      CHECK(cvodes[i].a == Approx(plain[i]).epsilon(1e-5));
    }
    CheckAgainst(cvodes, reference, rk4, [](std::size_t k) { ForceAidedSystem<double> base; return Gain(base, k); });
  }
}

namespace {

// The system with the actuator parameters seeded, and the options with their scales.
std::pair<ForceAidedSystem<Jet>, SensitivityOptions> ActuatorSeeded() {
  ForceAidedSystem<Jet> system = CastSystem<Jet>(ForceAidedSystem<double>{});
  SensitivityOptions options = Options();
  options.settings.parameter_scales.clear();
  for (std::size_t k = 0; k < kGains; ++k) {
    ActuatorParameter(system, k).v[static_cast<int>(k)] = 1.0;
    options.settings.parameter_scales.push_back(ActuatorParameter(system, k).a);
  }
  return {system, options};
}

}  // namespace

TEST_CASE("CVODES sensitivities to actuator parameters on a normal-force step match central differences",
          "[simulate][sensitivity]") {
  const Scenario scenario = ForceStep();
  const auto reference = CentralDifferences(scenario, [](const Trajectory<double>& t) { return ForceMetrics(t); }, &ActuatorParameter<double>);
  auto [system, options] = ActuatorSeeded();
  const auto cvodes = ForceMetrics(SimulateSensitivities(system, scenario, kGains, options));
  const auto rk4 = ForceMetrics(SimulateFixedStep(system, scenario, 1e-4));
  CheckAgainst(cvodes, reference, rk4, [](std::size_t k) { ForceAidedSystem<double> base; return ActuatorParameter(base, k); });
}

// The reduced paths (SensitivityOutputs): without the energy states (6 states and their
// sensitivities in CVODES) and with Jets only in the kinematic outputs; what is not
// computed is NaN.
namespace {

// ITAE and t50 of Fn, Fn and lp at samples: what the kinematic outputs carry.
template <class T>
std::array<T, 4> KinematicMetrics(const Trajectory<T>& t) {
  const T itae = Itae<T>(t, 0.01, 0.3, NormalForceSignal<T>, T(3000.0));
  const auto t50 = FractionTime<T>(t, 0.01, 0.3, NormalForceSignal<T>, T(3000.0), 0.5);
  return {itae, t50 ? *t50 : T(std::nan("")), t.outputs[150].normal_force, t.outputs[40].piston_travel};
}

// ITAE of θm, V i, Km i and Fm at samples after the voltage saturation (which ends near
// 50 ms; while saturated they do not depend on the gains): force outputs, no energies.
template <class T>
std::array<T, 4> ForceOutputMetrics(const Trajectory<T>& t) {
  return {ItaeMotorAngle(t, 0.01, 0.3), t.outputs[60].electrical_power, t.outputs[100].motor_torque,
          t.outputs[150].slider_force};
}

}  // namespace

TEST_CASE("sensitivities without energies and with kinematic outputs match central differences and RK4-Jet",
          "[simulate][sensitivity]") {
  const Scenario scenario = ForceStep();
  const auto reference = CentralDifferences(scenario, [](const Trajectory<double>& t) { return KinematicMetrics(t); }, &ActuatorParameter<double>);
  auto [system, options] = ActuatorSeeded();
  options.outputs.energies = false;
  options.outputs.forces = false;
  const bool augmented = GENERATE(false, true);
  INFO("augmented " << augmented);
  options.settings.augmented = augmented;
  const Trajectory<Jet> trajectory = SimulateSensitivities(system, scenario, kGains, options);
  const auto cvodes = KinematicMetrics(trajectory);
  const auto rk4 = KinematicMetrics(SimulateFixedStep(system, scenario, 1e-4));
  CheckAgainst(cvodes, reference, rk4, [](std::size_t k) { ForceAidedSystem<double> base; return ActuatorParameter(base, k); });
  // What was not computed is NaN, value and derivatives; the states' energies too.
  const SampleOutputs<Jet>& o = trajectory.outputs[100];
  CHECK(std::isnan(o.voltage.a));
  CHECK(std::isnan(o.electrical_energy.a));
  CHECK(std::isnan(o.slider_force.v[0]));
  CHECK(std::isnan(trajectory.states[100].back().a));
  CHECK(std::isfinite(o.normal_force.a));
}

TEST_CASE("sensitivities without energies but with force outputs match central differences and RK4-Jet",
          "[simulate][sensitivity]") {
  const Scenario scenario = AngleStep();
  const auto reference = CentralDifferences(scenario, [](const Trajectory<double>& t) { return ForceOutputMetrics(t); }, &Gain<double>);
  const ForceAidedSystem<Jet> system = Seeded();
  SensitivityOptions options = Options();
  options.outputs.energies = false;
  const auto cvodes = ForceOutputMetrics(SimulateSensitivities(system, scenario, kGains, options));
  const auto rk4 = ForceOutputMetrics(SimulateFixedStep(system, scenario, 1e-4));
  CheckAgainst(cvodes, reference, rk4, [](std::size_t k) { ForceAidedSystem<double> base; return Gain(base, k); });
}

// The augmented corrector converges to the same derivatives as CVODES' staggered one, two
// different iterations and error tests: at rtol 1e-10 (Newton convergence coefficient
// 0.01) within 1e-8 of the largest scaled entry of each metric (4e-10 when written); at
// looser tolerances the augmented one is the less accurate (docs/dynamics-performance.md).
// The gains on the normal-force step, the kinematic outputs.
TEST_CASE("augmented and staggered sensitivities agree at tight tolerances", "[simulate][sensitivity]") {
  const Scenario scenario = ForceStep();
  const ForceAidedSystem<Jet> system = Seeded();
  SensitivityOptions staggered = Options(Corrector::staggered), augmented = Options(Corrector::augmented);
  for (SensitivityOptions* o : {&staggered, &augmented}) {
    o->adaptive.relative_tolerance = 1e-10;
    o->adaptive.absolute_tolerance = 1e-12;
    o->adaptive.nonlinear_convergence_coefficient = 0.01;
    o->outputs.energies = false;
    o->outputs.forces = false;
  }
  const auto a = KinematicMetrics(SimulateSensitivities(system, scenario, kGains, augmented));
  const auto b = KinematicMetrics(SimulateSensitivities(system, scenario, kGains, staggered));
  ForceAidedSystem<double> base;  // (Gain gives a reference)
  for (std::size_t i = 0; i < 4; ++i) {
    double scale = 0.0;
    for (std::size_t k = 0; k < kGains; ++k) scale = std::max(scale, std::abs(Gain(base, k) * b[i].v[static_cast<int>(k)]));
    REQUIRE(scale > 0.0);
    CHECK(a[i].a == Approx(b[i].a).epsilon(1e-8));
    for (std::size_t k = 0; k < kGains; ++k) {
      const double p = Gain(base, k);
      INFO("metric " << i << " gain " << k << ": augmented " << p * a[i].v[static_cast<int>(k)] << " staggered "
                     << p * b[i].v[static_cast<int>(k)] << " scale " << scale);
      CHECK(std::abs(p * (a[i].v[static_cast<int>(k)] - b[i].v[static_cast<int>(k)])) <= 1e-8 * scale);
    }
  }
}

}  // namespace simulate_sensitivity_test
