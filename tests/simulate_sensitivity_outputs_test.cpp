// Tests of the reduced CVODES sensitivity paths (simulate/sensitivity.hpp,
// SensitivityOutputs): without the energy states (6 states and their sensitivities in
// CVODES) and with only the kinematic outputs carried by Jets. Their gradients against
// central differences of CVODE simulations at rtol 1e-10 and against RK4-Jet (an
// independent integrator and way of differentiating); what is not computed is NaN; the
// kinematic outputs equal the full outputs. And the compiled vector kernels
// (simulate/fast_serial_vector.hpp) give bit for bit the numbers of SUNDIALS' own.
#include <catch2/catch.hpp>

#include <cmath>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "simulate/sensitivity.hpp"

using namespace clutchopt;

namespace {

using Jet = ceres::Jet<double, 5>;
constexpr std::size_t kParameters = 5;

template <class T>
T& Gain(ForceAidedSystem<T>& system, std::size_t k) {
  switch (k) {
    case 0: return system.controller.position_gain;
    case 1: return system.controller.position_integral_time;
    case 2: return system.controller.position_derivative_time;
    case 3: return system.controller.current_gain;
    default: return system.controller.current_integral_time;
  }
}

template <class T>
T& ActuatorParameter(ForceAidedSystem<T>& system, std::size_t k) {
  switch (k) {
    case 0: return system.actuator.motor.back_emf_constant;
    case 1: return system.actuator.motor.coil_resistance;
    case 2: return system.actuator.spring.preload;
    case 3: return system.actuator.lever.slider_arm;
    default: return system.actuator.motor.rotor_inertia;
  }
}

Scenario Step(SetpointKind kind, double value) {
  Scenario s;
  s.duration_s = 0.3;
  s.sample_interval_s = 1e-3;
  s.setpoint_kind = kind;
  s.setpoints = {{0.01, value}};
  return s;
}

AdaptiveOptions Tight() {
  AdaptiveOptions o;
  o.relative_tolerance = 1e-10;
  o.absolute_tolerance = 1e-12;
  return o;
}

// Metrics that read only kinematic outputs: ITAE and t50 of Fn, Fn and lp at samples.
template <class T>
std::array<T, 4> KinematicMetrics(const Trajectory<T>& t) {
  const T itae = Itae<T>(t, 0.01, 0.3, NormalForceSignal<T>, T(3000.0));
  const auto t50 = FractionTime<T>(t, 0.01, 0.3, NormalForceSignal<T>, T(3000.0), 0.5);
  return {itae, t50 ? *t50 : T(std::nan("")), t.outputs[150].normal_force, t.outputs[40].piston_travel};
}

// Metrics of an angle step that read force outputs (no energies): ITAE of θm, the
// electrical power, the motor torque and the slider force at samples after the voltage
// saturation (which ends near 50 ms; while saturated they do not depend on the gains).
template <class T>
std::array<T, 4> ForceMetrics(const Trajectory<T>& t) {
  return {ItaeMotorAngle(t, 0.01, 0.3), t.outputs[60].electrical_power, t.outputs[100].motor_torque,
          t.outputs[150].slider_force};
}

template <class Parameter, class MetricsOf>
std::array<std::array<double, 4>, kParameters> CentralDifferences(const Scenario& scenario, Parameter parameter,
                                                                  MetricsOf metrics_of) {
  std::array<std::array<double, 4>, kParameters> d{};
  for (std::size_t k = 0; k < kParameters; ++k) {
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

// Scaled sensitivities p_k dM_i/dp_k: against central differences within 5e-4 of the
// largest scaled entry of metric i (their own noise ~1e-4), against RK4-Jet at 0.1 ms
// within 3e-2 (another discretisation).
void CheckAgainst(const std::array<Jet, 4>& cvodes, const std::array<std::array<double, 4>, kParameters>& reference,
                  const std::array<Jet, 4>& rk4, const std::array<double, kParameters>& p) {
  for (std::size_t i = 0; i < 4; ++i) {
    double scale = 0.0;
    for (std::size_t k = 0; k < kParameters; ++k) scale = std::max(scale, std::abs(p[k] * reference[k][i]));
    REQUIRE(scale > 0.0);
    for (std::size_t k = 0; k < kParameters; ++k) {
      const double exact = p[k] * cvodes[i].v[static_cast<int>(k)], central = p[k] * reference[k][i];
      const double jet = p[k] * rk4[i].v[static_cast<int>(k)];
      INFO("parameter " << k << " metric " << i << ": cvodes " << exact << " central " << central << " rk4-jet " << jet
                        << " scale " << scale);
      CHECK(std::abs(exact - central) <= 5e-4 * scale);
      CHECK(std::abs(jet - exact) <= 3e-2 * scale);
    }
  }
}

template <class Parameter>
std::pair<ForceAidedSystem<Jet>, SensitivityOptions> Seeded(Parameter parameter, bool energies, bool forces) {
  ForceAidedSystem<Jet> system = CastSystem<Jet>(ForceAidedSystem<double>{});
  SensitivityOptions options;
  options.adaptive.relative_tolerance = 1e-8;
  options.adaptive.absolute_tolerance = 1e-10;
  options.outputs.energies = energies;
  options.outputs.forces = forces;
  for (std::size_t k = 0; k < kParameters; ++k) {
    parameter(system, k).v[static_cast<int>(k)] = 1.0;
    options.settings.parameter_scales.push_back(parameter(system, k).a);
  }
  return {system, options};
}

}  // namespace

TEST_CASE("sensitivities without energies and with kinematic outputs match central differences and RK4-Jet",
          "[simulate][sensitivity]") {
  const Scenario scenario = Step(SetpointKind::normal_force, 3000.0);
  auto parameter = [](auto& system, std::size_t k) -> auto& { return ActuatorParameter(system, k); };
  const auto reference =
      CentralDifferences(scenario, parameter, [](const Trajectory<double>& t) { return KinematicMetrics(t); });
  const auto [system, options] = Seeded(parameter, false, false);
  const Trajectory<Jet> trajectory = SimulateSensitivities(system, scenario, kParameters, options);
  const auto cvodes = KinematicMetrics(trajectory);
  const auto rk4 = KinematicMetrics(SimulateFixedStep(system, scenario, 1e-4));
  std::array<double, kParameters> p{};
  for (std::size_t k = 0; k < kParameters; ++k) p[k] = options.settings.parameter_scales[k];
  CheckAgainst(cvodes, reference, rk4, p);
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
  const Scenario scenario = Step(SetpointKind::motor_angle, 4.0);
  auto parameter = [](auto& system, std::size_t k) -> auto& { return Gain(system, k); };
  const auto reference = CentralDifferences(scenario, parameter, [](const Trajectory<double>& t) { return ForceMetrics(t); });
  const auto [system, options] = Seeded(parameter, false, true);
  const auto cvodes = ForceMetrics(SimulateSensitivities(system, scenario, kParameters, options));
  const auto rk4 = ForceMetrics(SimulateFixedStep(system, scenario, 1e-4));
  std::array<double, kParameters> p{};
  for (std::size_t k = 0; k < kParameters; ++k) p[k] = options.settings.parameter_scales[k];
  CheckAgainst(cvodes, reference, rk4, p);
}

TEST_CASE("kinematic outputs equal the full outputs in the fields they compute", "[simulate][sensitivity]") {
  ForceAidedSystem<Jet> system = CastSystem<Jet>(ForceAidedSystem<double>{});
  system.actuator.lever.slider_arm.v[0] = 1.0;
  auto state = system.InitialState(Jet(20.0));
  state[0].v[1] = 1.0;
  state[1] = Jet(30.0);
  state[2] = Jet(2.0);
  const auto full = system.Outputs(state, Jet(36.0), Jet(100.0));
  const auto kinematic = system.KinematicOutputs(state, Jet(36.0), Jet(100.0));
  for (auto member : {&SampleOutputs<Jet>::motor_angle, &SampleOutputs<Jet>::motor_speed, &SampleOutputs<Jet>::current,
                      &SampleOutputs<Jet>::motor_angle_command, &SampleOutputs<Jet>::disturbance_force,
                      &SampleOutputs<Jet>::lever_angle, &SampleOutputs<Jet>::piston_travel,
                      &SampleOutputs<Jet>::piston_force, &SampleOutputs<Jet>::normal_force}) {
    CHECK(kinematic.*member == full.*member);
    for (int j = 0; j < Jet::DIMENSION; ++j) CHECK((kinematic.*member).v[j] == (full.*member).v[j]);
  }
  CHECK(std::isnan(kinematic.motor_torque.a));
  CHECK(std::isnan(kinematic.stored_energy.a));
}

TEST_CASE("compiled vector kernels give bit for bit the trajectories of SUNDIALS' own", "[simulate][cvode]") {
  const Scenario scenario = Step(SetpointKind::motor_angle, 36.0);
  AdaptiveOptions compiled;
  compiled.relative_tolerance = 1e-6;
  compiled.absolute_tolerance = 1e-9;
  AdaptiveOptions library = compiled;
  library.compiled_vector_operations = false;
  const ForceAidedSystem<double> plain;
  const Trajectory<double> a = SimulateAdaptive(plain, scenario, compiled);
  const Trajectory<double> b = SimulateAdaptive(plain, scenario, library);
  REQUIRE(a.steps == b.steps);
  REQUIRE(a.states.size() == b.states.size());
  for (std::size_t k = 0; k < a.states.size(); ++k) REQUIRE(a.states[k] == b.states[k]);

  auto parameter = [](auto& system, std::size_t k) -> auto& { return Gain(system, k); };
  auto [system, options] = Seeded(parameter, true, true);
  options.adaptive = compiled;
  const Trajectory<Jet> c = SimulateSensitivities(system, scenario, kParameters, options);
  options.adaptive = library;
  const Trajectory<Jet> d = SimulateSensitivities(system, scenario, kParameters, options);
  REQUIRE(c.steps == d.steps);
  for (std::size_t k = 0; k < c.states.size(); ++k)
    for (std::size_t i = 0; i < c.states[k].size(); ++i) {
      REQUIRE(c.states[k][i].a == d.states[k][i].a);
      for (int j = 0; j < Jet::DIMENSION; ++j) REQUIRE(c.states[k][i].v[j] == d.states[k][i].v[j]);
    }
}
