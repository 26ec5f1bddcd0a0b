// Tests of simulate/: energy balance over whole closed-loop runs, saturation limits along
// trajectories, exact Jet gradients of ITAE through the RK4 simulation against central
// differences, the measured convergence order of RK4, and RK4 / CVODE agreement.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/existing_system.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"
#include "tests/support/closed_loop_test_support.hpp"

namespace simulate_closed_loop_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using clutchopt::testing::MotorAngleStep;

namespace {

// The 36 rad step at 0.1 s with a 15 N push at 0.6 s, 1 s, on the named diaphragm.
struct PushedStep {
  ForceAidedSystem<double> system;
  Scenario scenario;
};

PushedStep PushedStepOn(const char* diaphragm) {
  PushedStep case_;
  case_.system.actuator.diaphragm = NamedDiaphragm<double>(diaphragm);
  case_.scenario = MotorAngleStep(1.0, 0.1, 36.0);
  case_.scenario.disturbances = {{0.6, 15.0}};
  return case_;
}

template <class T>
std::array<T, kClosedLoopStateSize> Last(const Trajectory<T>& t) {
  std::array<T, kClosedLoopStateSize> x;
  std::copy(t.states.back().begin(), t.states.back().end(), x.begin());
  return x;
}

template <class T>
std::array<T, kClosedLoopStateSize> First(const Trajectory<T>& t) {
  std::array<T, kClosedLoopStateSize> x;
  std::copy(t.states.front().begin(), t.states.front().end(), x.begin());
  return x;
}

}  // namespace

TEST_CASE("energy balance over a 36 rad step to 1e-6 of the electrical energy", "[simulate][energy]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    ForceAidedSystem<double> system;
    system.actuator.diaphragm = NamedDiaphragm<double>(diaphragm);
    Scenario s = MotorAngleStep(1.0, 0.1, 36.0);
    s.disturbances = {{0.7, 15.0}};
    const auto t = SimulateFixedStep(system, s, 2.5e-5);
    const double energy_in = UnpackState(Last(t)).energy.electrical_input;
    REQUIRE(energy_in > 1.0);
    CHECK(std::abs(EnergyBalanceResidual(system, First(t), Last(t))) < 1e-6 * energy_in);
    // Each loss is non-negative and the diaphragm stores what it received.
    const auto e = UnpackState(Last(t)).energy;
    CHECK(e.resistive_loss > 0.0);
    CHECK(e.screw_friction_loss > 0.0);
    CHECK(e.lever_damping_loss > 0.0);
    CHECK(e.diaphragm_work > 0.0);
  }
}

TEST_CASE("current command and voltage never exceed ±8 A and ±12 V", "[simulate][controller]") {
  for (const auto model : {SaturationModel::smooth, SaturationModel::exact}) {
    ForceAidedSystem<double> system;
    system.saturation = model;
    Scenario s = MotorAngleStep(1.2, 0.1, 36.0);
    s.setpoints.push_back({0.7, 0.0});  // and back open: negative saturation
    const auto t = SimulateFixedStep(system, s, 5e-5);
    double peak_command = 0.0, peak_voltage = 0.0, lowest_command = 0.0;
    for (const auto& o : t.outputs) {
      peak_command = std::max(peak_command, std::abs(o.current_command));
      lowest_command = std::min(lowest_command, o.current_command);
      peak_voltage = std::max(peak_voltage, std::abs(o.voltage));
    }
    CHECK(peak_command <= 8.0);
    CHECK(peak_voltage <= 12.0);
    CHECK(peak_command > 7.9);     // the limits are actually reached
    CHECK(lowest_command < -7.9);
    CHECK(peak_voltage > 11.9);
  }
}

TEST_CASE("Jet gradient of ITAE with respect to each gain matches central differences", "[simulate][gradient]") {
  constexpr int kGains = 7;
  using J = ceres::Jet<double, kGains>;
  ForceAidedSystem<double> base;
  const Scenario s = MotorAngleStep(0.45, 0.05, 10.0);
  const double step = 1e-4;
  auto gains = [](ControllerParams<double>& c) {
    return std::array<double*, kGains>{&c.position_gain,          &c.position_integral_time,
                                       &c.position_derivative_time, &c.derivative_filter_time,
                                       &c.position_tracking_time,  &c.current_gain,
                                       &c.current_integral_time};
  };
  ForceAidedSystem<J> jet_system = CastSystem<J>(base);
  {
    ControllerParams<double> copy = base.controller;
    const auto pointers = gains(copy);
    std::array<J*, kGains> jets{&jet_system.controller.position_gain,          &jet_system.controller.position_integral_time,
                                &jet_system.controller.position_derivative_time, &jet_system.controller.derivative_filter_time,
                                &jet_system.controller.position_tracking_time,  &jet_system.controller.current_gain,
                                &jet_system.controller.current_integral_time};
    for (int k = 0; k < kGains; ++k) *jets[k] = J(*pointers[k], k);
  }
  const auto jet_trajectory = SimulateFixedStep(jet_system, s, step);
  const J itae = ItaeMotorAngle(jet_trajectory, 0.05, 0.45);
  for (int k = 0; k < kGains; ++k) {
    auto value = [&](double relative) {
      ForceAidedSystem<double> system = base;
      double* gain = gains(system.controller)[static_cast<std::size_t>(k)];
      *gain *= 1.0 + relative;
      return ItaeMotorAngle(SimulateFixedStep(system, s, step), 0.05, 0.45);
    };
    const double h = 1e-5;
    const double nominal = *gains(base.controller)[static_cast<std::size_t>(k)];
    const double difference = (value(h) - value(-h)) / (2.0 * h * nominal);
    INFO("gain " << k << ": jet " << itae.v[k] << " central difference " << difference);
    CHECK(itae.v[k] == Approx(difference).epsilon(1e-4).margin(1e-9 * std::abs(itae.a) / nominal));
  }
}

TEST_CASE("RK4 converges with order 4 on smooth dynamics", "[simulate][convergence]") {
  // A small step from a loaded position keeps both loops out of saturation: the right-hand
  // side is then C-infinity. (Through the C1 saturation knees the measured order drops to
  // about 2, as expected for a discontinuous second derivative; see the README.)
  ForceAidedSystem<double> system;
  Scenario s = MotorAngleStep(0.2, 0.05, 20.3);
  s.initial_setpoint = 20.0;
  s.initial_motor_angle_rad = 20.0;
  s.sample_interval_s = 0.01;
  auto final_angle = [&](double h) { return SimulateFixedStep(system, s, h).outputs.back().motor_angle; };
  const double reference = final_angle(2.5e-6);
  const double e1 = std::abs(final_angle(1e-4) - reference);
  const double e2 = std::abs(final_angle(5e-5) - reference);
  const double e3 = std::abs(final_angle(2.5e-5) - reference);
  const double order1 = std::log2(e1 / e2), order2 = std::log2(e2 / e3);
  INFO("errors " << e1 << " " << e2 << " " << e3 << " orders " << order1 << " " << order2);
  CHECK(order1 > 3.5);
  CHECK(order2 > 3.5);
  CHECK(order2 < 4.6);
  for (const auto& o : SimulateFixedStep(system, s, 1e-4).outputs) {
    REQUIRE(std::abs(o.current_command) < 8.0 - 0.05);
    REQUIRE(std::abs(o.voltage) < 12.0 - 0.05);
  }
}

TEST_CASE("RK4 and CVODE agree on the closed-loop step", "[simulate][adaptive]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    const auto [system, s] = PushedStepOn(diaphragm);
    const auto fixed = SimulateFixedStep(system, s, 2.5e-5);
    AdaptiveOptions options{.relative_tolerance = 1e-9, .absolute_tolerance = 1e-10};
    const auto adaptive = SimulateAdaptive(system, s, options);
    REQUIRE(fixed.time.size() == adaptive.time.size());
    double worst = 0.0;
    for (std::size_t k = 0; k < fixed.time.size(); ++k) {
      CHECK(fixed.time[k] == Approx(adaptive.time[k]).margin(1e-12));
      worst = std::max(worst, std::abs(fixed.outputs[k].normal_force - adaptive.outputs[k].normal_force));
    }
    CHECK(worst < 1e-5 * 3000.0);
    CHECK(adaptive.rhs_evaluations < fixed.rhs_evaluations);
  }
}

TEST_CASE("at the end of the step the actuator holds 36 rad and Fn ≈ 3000 N", "[simulate]") {
  ForceAidedSystem<double> system;
  const auto t = SimulateAdaptive(system, MotorAngleStep(2.0, 1.0, 36.0));
  CHECK(t.outputs.back().motor_angle == Approx(36.0).margin(0.05));
  CHECK(t.outputs.back().normal_force == Approx(3000.0).epsilon(0.01));
  // Before the step nothing moves.
  CHECK(t.outputs[999].motor_angle == 0.0);
}

TEST_CASE("trajectories with the smooth friction law approach the stick-slip law as its widths shrink", "[simulate][friction]") {
  // During the 10 rad move (the screw slides the whole time) the smooth law must converge
  // to Karnopp's: compare the motor angle over the motion for shrinking widths.
  const Scenario s = MotorAngleStep(0.2, 0.02, 10.0);
  ForceAidedSystem<double> exact;
  exact.dynamics.friction_law = FrictionLaw::stick_slip;
  const auto reference = SimulateFixedStep(exact, s, 1e-5);
  double previous = 1e9;
  for (const auto& [width, step] : {std::pair{3.0, 5e-5}, std::pair{1.0, 5e-5}, std::pair{0.3, 2e-5}, std::pair{0.1, 1e-5}}) {
    ForceAidedSystem<double> smooth;
    smooth.dynamics.friction.sliding_velocity_width = width;
    smooth.dynamics.friction.static_bump_width = 2.0 * width;
    smooth.dynamics.friction.force_sign_width = width;  // [N], shrinks with the others
    const auto t = SimulateFixedStep(smooth, s, step);
    double worst = 0.0;
    for (std::size_t k = 0; k < t.time.size(); ++k)
      if (t.time[k] <= 0.13) worst = std::max(worst, std::abs(t.outputs[k].motor_angle - reference.outputs[k].motor_angle));
    INFO("width " << width << " rad/s: largest motor-angle difference " << worst << " rad");
    CHECK(worst < previous);
    previous = worst;
  }
  CHECK(previous < 1e-6);  // about width² convergence: 2.4e-4, 2.8e-5, 1.6e-6, 1.8e-7 rad
}

TEST_CASE("Jet gradient of the Fn ITAE with respect to design parameters matches central differences", "[simulate][gradient]") {
  // Spring preload, piston arm l1 and the diaphragm's a1: the gradient flows through the
  // plant (and, for the target Fn, through the kinematics), not only the controller.
  using J = ceres::Jet<double, 3>;
  const ForceAidedSystem<double> base;
  const Scenario s = MotorAngleStep(0.45, 0.05, 10.0);
  const double step = 1e-4;
  auto itae = [&](const auto& system) {
    using T = typename std::decay_t<decltype(system)>::Scalar;
    const auto t = SimulateFixedStep(system, s, step);
    const T travel = PistonTravelFromLeverAngle(system.actuator.lever,
        LeverAngleFromMotorAngle(system.actuator.lever, ScrewTravelPerRadian(system.actuator.screw), T(10.0)));
    return Itae<T>(t, 0.05, 0.45, NormalForceSignal<T>, NormalForce(system.actuator.diaphragm, travel));
  };
  ForceAidedSystem<J> jets = CastSystem<J>(base);
  jets.actuator.spring.preload.v[0] = 1.0;
  jets.actuator.lever.piston_arm.v[1] = 1.0;
  jets.actuator.diaphragm.normal_force_stiffness.v[2] = 1.0;
  const J value = itae(jets);
  REQUIRE(value.a > 0.0);
  auto perturbed = [&](int k, double relative) {
    ForceAidedSystem<double> system = base;
    double* p[3] = {&system.actuator.spring.preload, &system.actuator.lever.piston_arm,
                    &system.actuator.diaphragm.normal_force_stiffness};
    *p[k] *= 1.0 + relative;
    return itae(system);
  };
  const double nominal[3] = {base.actuator.spring.preload, base.actuator.lever.piston_arm,
                             base.actuator.diaphragm.normal_force_stiffness};
  for (int k = 0; k < 3; ++k) {
    const double h = 1e-5;
    const double difference = (perturbed(k, h) - perturbed(k, -h)) / (2.0 * h * nominal[k]);
    INFO("parameter " << k << ": jet " << value.v[k] << " central difference " << difference);
    CHECK(value.v[k] == Approx(difference).epsilon(1e-4));
  }
}


// The quadrature structure SimulateAdaptive uses (simulate/adaptive.hpp): no rate depends
// on a state named "energy.*". Checked at states along a whole step (rest, current
// transient, motion, hold) for both Systems by changing every energy state by large
// amounts: the rates must be bit for bit the same.
template <class System>
void CheckEnergyStatesAreQuadratures(const System& system, const Scenario& scenario) {
  const auto names = System::StateNames();
  const auto trajectory = SimulateFixedStep(system, scenario, 1e-4);
  int energy_states = 0;
  for (const auto& name : names) energy_states += name.rfind("energy.", 0) == 0 ? 1 : 0;
  REQUIRE(energy_states >= 2);
  for (std::size_t k = 0; k < trajectory.time.size(); k += 25) {
    typename System::StateVector x{};
    std::copy(trajectory.states[k].begin(), trajectory.states[k].end(), x.begin());
    const double command = trajectory.outputs[k].motor_angle_command;
    const double disturbance = trajectory.outputs[k].disturbance_force;
    typename System::StateVector rate{}, rate_changed{};
    system.Derivative(x, command, disturbance, rate);
    auto changed = x;
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i].rfind("energy.", 0) == 0) changed[i] = 1e3 * (1.0 + static_cast<double>(i)) - 7.0 * x[i];
    system.Derivative(changed, command, disturbance, rate_changed);
    INFO("t = " << trajectory.time[k]);
    for (std::size_t i = 0; i < names.size(); ++i) {
      INFO(names[i]);
      REQUIRE(rate_changed[i] == rate[i]);
    }
  }
}

TEST_CASE("energy states are quadratures: no rate depends on them (both Systems)", "[simulate][adaptive]") {
  Scenario s = MotorAngleStep(0.6, 0.05, 36.0);
  s.disturbances = {{0.4, 15.0}};
  CheckEnergyStatesAreQuadratures(ForceAidedSystem<double>{}, s);
  ForceAidedSystem<double> stick_slip;
  stick_slip.dynamics.friction_law = FrictionLaw::stick_slip;
  CheckEnergyStatesAreQuadratures(stick_slip, s);
  Scenario engagement = s;
  engagement.setpoint_kind = SetpointKind::normal_force;
  engagement.setpoints = {{0.05, 3000.0}};
  CheckEnergyStatesAreQuadratures(ExistingSystem<double>{}, engagement);
}

// The structured Newton iteration (Jacobian and LU over the non-energy states, the
// default) against CVODE's dense difference-quotient Jacobian and dense LU over all 15
// states (the path before it): the same trajectory to within the tolerance-scale error
// of either, both against a fine RK4 reference, for Fn, the motor angle and the energy.
TEST_CASE("CVODE: structured Newton iteration matches the dense one and the RK4 reference", "[simulate][adaptive]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    const auto [system, s] = PushedStepOn(diaphragm);
    const auto reference = SimulateFixedStep(system, s, 1e-5);
    AdaptiveOptions dense_options;
    dense_options.use_quadrature_structure = false;
    dense_options.reuse_equal_samples = false;
    dense_options.skip_equilibrium_segments = false;
    const auto dense = SimulateAdaptive(system, s, dense_options);
    const auto structured = SimulateAdaptive(system, s, AdaptiveOptions{});
    REQUIRE(dense.time.size() == reference.time.size());
    REQUIRE(structured.time.size() == reference.time.size());
    double fn_dense = 0.0, fn_structured = 0.0, fn_between = 0.0, angle_between = 0.0, energy_between = 0.0;
    for (std::size_t k = 0; k < reference.time.size(); ++k) {
      fn_dense = std::max(fn_dense, std::abs(dense.outputs[k].normal_force - reference.outputs[k].normal_force));
      fn_structured = std::max(fn_structured, std::abs(structured.outputs[k].normal_force - reference.outputs[k].normal_force));
      fn_between = std::max(fn_between, std::abs(structured.outputs[k].normal_force - dense.outputs[k].normal_force));
      angle_between = std::max(angle_between, std::abs(structured.outputs[k].motor_angle - dense.outputs[k].motor_angle));
      energy_between =
          std::max(energy_between, std::abs(structured.outputs[k].electrical_energy - dense.outputs[k].electrical_energy));
    }
    INFO(diaphragm << ": |Fn - RK4| dense " << fn_dense << " N, structured " << fn_structured << " N; between "
                   << fn_between << " N, " << angle_between << " rad, " << energy_between << " J");
    // Default tolerances (rtol 1e-8, atol 1e-10): both within 1e-7 of 3000 N of RK4 at
    // 10 µs (whose own error is ~1e-9 of 3000 N), and of each other.
    CHECK(fn_dense < 1e-7 * 3000.0);
    CHECK(fn_structured < 1e-7 * 3000.0);
    CHECK(fn_between < 1e-7 * 3000.0);
    CHECK(angle_between < 1e-7 * 36.0);
    CHECK(energy_between < 1e-7 * structured.outputs.back().electrical_energy);
    // The structured Jacobian costs 6 right-hand sides instead of 15.
    CHECK(structured.rhs_evaluations < dense.rhs_evaluations);
    // Energy balance holds on the structured path as on the dense one.
    const double residual = EnergyBalanceResidual(system, First(structured), Last(structured));
    CHECK(std::abs(residual) < 1e-6 * structured.outputs.back().electrical_energy);
  }
}

// The two exact shortcuts change nothing: a segment at an exact equilibrium (at rest
// before the step) stays there, and a sample equal to the previous one has its outputs.
TEST_CASE("CVODE: skipping equilibrium segments and reusing equal samples leave the trajectory bit for bit", "[simulate][adaptive]") {
  const ForceAidedSystem<double> system;
  const Scenario s = MotorAngleStep(1.5, 1.0, 36.0);
  AdaptiveOptions all;
  AdaptiveOptions none = all;
  none.reuse_equal_samples = false;
  none.skip_equilibrium_segments = false;
  const auto fast = SimulateAdaptive(system, s, all);
  const auto plain = SimulateAdaptive(system, s, none);
  REQUIRE(fast.time.size() == plain.time.size());
  for (std::size_t k = 0; k < fast.time.size(); ++k) {
    INFO("t = " << fast.time[k]);
    REQUIRE(fast.time[k] == plain.time[k]);
    REQUIRE(fast.states[k] == plain.states[k]);
    auto a = fast.outputs[k], b = plain.outputs[k];
    std::vector<double> values_a, values_b;
    VisitOutputs(a, [&](const char*, double& v) { values_a.push_back(v); });
    VisitOutputs(b, [&](const char*, double& v) { values_b.push_back(v); });
    REQUIRE(values_a == values_b);
  }
  // The rest segment [0, 1) s took no steps: only the 1 s after the step did.
  CHECK(fast.steps < plain.steps);
  // Not at rest (the step at t = 0): nothing is skipped and the result is still right.
  const Scenario at_zero = MotorAngleStep(0.5, 0.0, 36.0);
  const auto moving = SimulateAdaptive(system, at_zero, all);
  const auto reference = SimulateFixedStep(system, at_zero, 1e-5);
  double worst = 0.0;
  for (std::size_t k = 0; k < moving.time.size(); ++k)
    worst = std::max(worst, std::abs(moving.outputs[k].normal_force - reference.outputs[k].normal_force));
  CHECK(worst < 1e-7 * 3000.0);
  CHECK(moving.outputs.back().motor_angle > 30.0);
}

// KinematicOutputs (the outputs a Jet trajectory carries without the force balance).
using KinematicJet = ceres::Jet<double, 2>;

TEST_CASE("kinematic outputs equal the full outputs in the fields they compute", "[simulate][sensitivity]") {
  ForceAidedSystem<KinematicJet> system = CastSystem<KinematicJet>(ForceAidedSystem<double>{});
  system.actuator.lever.slider_arm.v[0] = 1.0;
  auto state = system.InitialState(KinematicJet(20.0));
  state[0].v[1] = 1.0;
  state[1] = KinematicJet(30.0);
  state[2] = KinematicJet(2.0);
  const auto full = system.Outputs(state, KinematicJet(36.0), KinematicJet(100.0));
  const auto kinematic = system.KinematicOutputs(state, KinematicJet(36.0), KinematicJet(100.0));
  for (auto member : {&SampleOutputs<KinematicJet>::motor_angle, &SampleOutputs<KinematicJet>::motor_speed, &SampleOutputs<KinematicJet>::current,
                      &SampleOutputs<KinematicJet>::motor_angle_command, &SampleOutputs<KinematicJet>::disturbance_force,
                      &SampleOutputs<KinematicJet>::lever_angle, &SampleOutputs<KinematicJet>::piston_travel,
                      &SampleOutputs<KinematicJet>::piston_force, &SampleOutputs<KinematicJet>::normal_force}) {
    CHECK(kinematic.*member == full.*member);
    for (int j = 0; j < KinematicJet::DIMENSION; ++j) CHECK((kinematic.*member).v[j] == (full.*member).v[j]);
  }
  CHECK(std::isnan(kinematic.motor_torque.a));
  CHECK(std::isnan(kinematic.stored_energy.a));

  // The same in a double simulation (AdaptiveOptions::force_outputs = false).
  const Scenario s = MotorAngleStep(0.1, 0.01, 20.0);
  AdaptiveOptions options;
  const Trajectory<double> all = SimulateAdaptive(ForceAidedSystem<double>{}, s, options);
  options.force_outputs = false;
  const Trajectory<double> some = SimulateAdaptive(ForceAidedSystem<double>{}, s, options);
  REQUIRE(all.outputs.size() == some.outputs.size());
  for (std::size_t k = 0; k < all.outputs.size(); ++k) {
    CHECK(some.outputs[k].normal_force == all.outputs[k].normal_force);
    CHECK(std::isnan(some.outputs[k].voltage));
  }
}

// Prepare(): the screw's tan αb derived once, the rates and outputs the same bits as the
// system's own (which derive it at every call), for doubles and for Jets, at states that
// reach the stick band, both signs of Fm, the end stops, and for each friction law.
TEST_CASE("a prepared system gives the rates and outputs of the system bit for bit", "[simulate][prepared]") {
  auto same_bits = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0 || (std::isnan(a) && std::isnan(b)); };
  for (const FrictionLaw law : {FrictionLaw::smooth, FrictionLaw::stick_slip, FrictionLaw::frictionless}) {
    ForceAidedSystem<double> system;
    system.dynamics.friction_law = law;
    system.actuator.screw.lead_angle = 0.21;
    const auto prepared = system.Prepare();
    for (const double angle : {-0.5, 0.0, 20.0, 36.0, 60.0}) {
      for (const double speed : {-40.0, 0.0, 5e-4, 30.0}) {
        auto x = system.InitialState(angle);
        x[1] = speed;
        x[2] = 2.0;
        std::array<double, kClosedLoopStateSize> own{}, from_prepared{};
        system.Derivative(x, 36.0, 50.0, own);
        prepared.Derivative(x, 36.0, 50.0, from_prepared);
        for (std::size_t i = 0; i < own.size(); ++i) CHECK(same_bits(own[i], from_prepared[i]));
        auto outputs = system.Outputs(x, 36.0, 50.0), prepared_outputs = prepared.Outputs(x, 36.0, 50.0);
        auto kinematic = system.KinematicOutputs(x, 36.0, 50.0), prepared_kinematic = prepared.KinematicOutputs(x, 36.0, 50.0);
        std::vector<double> a, b, c, d;
        VisitOutputs(outputs, [&](const char*, double& v) { a.push_back(v); });
        VisitOutputs(prepared_outputs, [&](const char*, double& v) { b.push_back(v); });
        VisitOutputs(kinematic, [&](const char*, double& v) { c.push_back(v); });
        VisitOutputs(prepared_kinematic, [&](const char*, double& v) { d.push_back(v); });
        for (std::size_t i = 0; i < a.size(); ++i) CHECK(same_bits(a[i], b[i]));
        for (std::size_t i = 0; i < c.size(); ++i) CHECK(same_bits(c[i], d[i]));
      }
    }
  }
  using Jet = ceres::Jet<double, 2>;
  ForceAidedSystem<Jet> jets = CastSystem<Jet>(ForceAidedSystem<double>{});
  jets.actuator.screw.lead_angle.v[0] = 1.0;
  jets.controller.position_gain.v[1] = 1.0;
  auto x = jets.InitialState(Jet(20.0));
  x[1] = Jet(30.0);
  x[2] = Jet(2.0);
  std::array<Jet, kClosedLoopStateSize> own, from_prepared;
  jets.Derivative(x, Jet(36.0), Jet(0.0), own);
  jets.Prepare().Derivative(x, Jet(36.0), Jet(0.0), from_prepared);
  for (std::size_t i = 0; i < own.size(); ++i) {
    CHECK(same_bits(own[i].a, from_prepared[i].a));
    for (int j = 0; j < 2; ++j) CHECK(same_bits(own[i].v[j], from_prepared[i].v[j]));
  }
}

// AdaptiveOptions::energies = false: CVODE integrates the 6 dynamic states only. The
// dynamics must be as accurate as with the energy states (against RK4 at 10 µs, whose own
// error is ~1e-9 of 3000 N), and what was not integrated must show as NaN.
TEST_CASE("CVODE without the energy states: the same dynamics, energies NaN", "[simulate][adaptive]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    const auto [system, s] = PushedStepOn(diaphragm);
    const auto reference = SimulateFixedStep(system, s, 1e-5);
    AdaptiveOptions options;
    const auto with = SimulateAdaptive(system, s, options);
    options.energies = false;
    const auto without = SimulateAdaptive(system, s, options);
    REQUIRE(without.time.size() == reference.time.size());
    double fn_without = 0.0, fn_with = 0.0, angle_between = 0.0, current_between = 0.0;
    for (std::size_t k = 0; k < reference.time.size(); ++k) {
      fn_without = std::max(fn_without, std::abs(without.outputs[k].normal_force - reference.outputs[k].normal_force));
      fn_with = std::max(fn_with, std::abs(with.outputs[k].normal_force - reference.outputs[k].normal_force));
      angle_between = std::max(angle_between, std::abs(without.outputs[k].motor_angle - with.outputs[k].motor_angle));
      current_between = std::max(current_between, std::abs(without.outputs[k].current - with.outputs[k].current));
      CHECK(std::isnan(without.outputs[k].electrical_energy));
      CHECK(std::isfinite(without.outputs[k].stored_energy));
      CHECK(without.outputs[k].voltage == Approx(reference.outputs[k].voltage).margin(1e-4));
      for (std::size_t i = 0; i < without.states[k].size(); ++i)
        CHECK(std::isnan(without.states[k][i]) == (without.state_names[i].rfind("energy.", 0) == 0));
    }
    INFO(diaphragm << ": |Fn - RK4| without energies " << fn_without << " N, with " << fn_with << " N; between "
                   << angle_between << " rad, " << current_between << " A");
    CHECK(fn_without < 1e-7 * 3000.0);
    CHECK(angle_between < 1e-7 * 36.0);
    CHECK(current_between < 1e-6 * 8.0);
    CHECK(without.rhs_evaluations > 0);
  }
}

}  // namespace simulate_closed_loop_test
