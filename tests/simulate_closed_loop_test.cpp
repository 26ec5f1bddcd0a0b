// Tests of simulate/: energy balance over whole closed-loop runs, saturation limits along
// trajectories, exact Jet gradients of ITAE through the RK4 simulation against central
// differences, the measured convergence order of RK4, and RK4 / CVODE agreement.
#include <catch2/catch.hpp>

#include <cmath>

#include <ceres/jet.h>

#include "simulate/adaptive.hpp"
#include "simulate/closed_loop.hpp"
#include "simulate/fixed_step.hpp"
#include "simulate/metrics.hpp"

using namespace clutchopt;

namespace {

Scenario StepScenario(double duration, double step_time, double target_rad) {
  Scenario s;
  s.duration_s = duration;
  s.sample_interval_s = 1e-3;
  s.setpoints = {{step_time, target_rad}};
  return s;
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
    Scenario s = StepScenario(1.0, 0.1, 36.0);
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
    Scenario s = StepScenario(1.2, 0.1, 36.0);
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
  const Scenario s = StepScenario(0.45, 0.05, 10.0);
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
  Scenario s = StepScenario(0.2, 0.05, 20.3);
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
    ForceAidedSystem<double> system;
    system.actuator.diaphragm = NamedDiaphragm<double>(diaphragm);
    Scenario s = StepScenario(1.0, 0.1, 36.0);
    s.disturbances = {{0.6, 15.0}};
    const auto fixed = SimulateFixedStep(system, s, 2.5e-5);
    AdaptiveOptions options;
    options.relative_tolerance = 1e-9;
    options.absolute_tolerance = 1e-10;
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
  const auto t = SimulateAdaptive(system, StepScenario(2.0, 1.0, 36.0));
  CHECK(t.outputs.back().motor_angle == Approx(36.0).margin(0.05));
  CHECK(t.outputs.back().normal_force == Approx(3000.0).epsilon(0.01));
  // Before the step nothing moves.
  CHECK(t.outputs[999].motor_angle == 0.0);
}

TEST_CASE("trajectories with the smooth friction law approach the stick-slip law as its widths shrink", "[simulate][friction]") {
  // During the 10 rad move (the screw slides the whole time) the smooth law must converge
  // to Karnopp's: compare the motor angle over the motion for shrinking widths.
  const Scenario s = StepScenario(0.2, 0.02, 10.0);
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
  const Scenario s = StepScenario(0.45, 0.05, 10.0);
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
