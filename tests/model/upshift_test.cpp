// The 1st → 2nd clutch-to-clutch upshift (Figs. 12, 21, 22): energy balance over the
// shift, the torque-phase torque hole, the end state in 2nd gear, exact lock-up against
// the smooth law, the spring's saving with the same normal-force profile, and Jet
// gradients of shift metrics against central differences.
#include <catch2/catch.hpp>

#include <cmath>

#include <ceres/jet.h>

#include "model/upshift.hpp"

namespace driveline_upshift_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

const UpshiftResult<double>& SmoothDynamicRun() {
  static const UpshiftResult<double> result = SimulateUpshift(UpshiftParams<double>{}, UpshiftSettings{});
  return result;
}

}  // namespace

TEST_CASE("upshift: energy balance over the shift (smooth law with dynamic actuators)", "[upshift][energy]") {
  const auto& m = SmoothDynamicRun().metrics;
  INFO("work " << m.engine_work_J << " J, change " << m.driveline_energy_change_J << " J, losses " << m.driveline_losses_J);
  CHECK(m.engine_work_J > 0.0);
  CHECK(m.energy_balance_residual_J == Approx(0.0).margin(1e-8 * m.engine_work_J));
  // The heat of the oncoming clutch is a large share of the losses during the shift.
  CHECK(m.clutch_energy_2_J > 0.0);
  CHECK(m.clutch_energy_2_J < m.driveline_losses_J);
}

TEST_CASE("upshift: phases - torque hole and the end state in 2nd gear", "[upshift]") {
  const auto& r = SmoothDynamicRun();
  const auto& m = r.metrics;
  const UpshiftParams<double> p;
  CHECK(m.fill_phase_s == Approx(p.shift.fill_duration).margin(1e-9));
  CHECK(m.torque_phase_s == Approx(p.shift.torque_phase_duration).margin(1e-9));
  REQUIRE(m.inertia_phase_s > 0.0);
  CHECK(m.shift_time_s == Approx(m.fill_phase_s + m.torque_phase_s + m.inertia_phase_s).margin(1e-9));
  // Torque phase: once clutch 2 carries the engine torque, the output torque falls to about
  // r2/r1 of its 1st-gear level (the torque hole of a clutch-to-clutch upshift).
  const double ratio = p.driveline.second_gear_ratio / p.driveline.first_gear_ratio;
  CHECK(m.output_torque_min_Nm == Approx(ratio * m.output_torque_before_Nm).epsilon(0.15));
  // Inertia phase: pulling the engine down adds inertia torque to the output.
  CHECK(m.output_torque_rise_Nm > 0.0);
  // End: clutch 2 holds (slip within the smooth law's creep), clutch 1 carries nothing,
  // the engine turns at r2 times the final-drive speed.
  const UpshiftSample& last = r.samples.back();
  CHECK(std::abs(last.slip_2_rad_per_s) < p.shift.lock_slip);
  CHECK(std::abs(last.clutch_torque_1_Nm) < 1e-3);
  CHECK(last.secondary_speed_rad_per_s == Approx(last.second_gear_input_speed_rad_per_s).margin(p.shift.lock_slip));
  CHECK(last.normal_force_2_N == Approx(p.shift.clamp_force).epsilon(0.01));
  // The engine speed falls by about the ratio step (the car gains speed meanwhile).
  CHECK(m.engine_speed_after_rad_per_s < m.engine_speed_before_rad_per_s);
  CHECK(m.engine_speed_after_rad_per_s > ratio * m.engine_speed_before_rad_per_s);
}

TEST_CASE("upshift: exact lock-up agrees with the smooth law", "[upshift][lockup]") {
  UpshiftSettings settings;
  settings.friction_law = ClutchFrictionLaw::exact;
  settings.record = false;
  const auto exact = SimulateUpshift(UpshiftParams<double>{}, settings).metrics;
  const auto& smooth = SmoothDynamicRun().metrics;
  CHECK(exact.lock_events >= 1);
  CHECK(exact.unlock_events >= 1);  // the offgoing clutch breaks loose in the torque phase
  CHECK(exact.lock_time_s > exact.shift_time_s);  // locks after the slip falls below s_lock
  CHECK(exact.energy_balance_residual_J == Approx(0.0).margin(1e-4 * exact.engine_work_J));
  CHECK(exact.shift_time_s == Approx(smooth.shift_time_s).margin(0.005));
  CHECK(exact.clutch_energy_2_J == Approx(smooth.clutch_energy_2_J).epsilon(0.005));
  CHECK(exact.engine_speed_after_rad_per_s == Approx(smooth.engine_speed_after_rad_per_s).epsilon(0.005));
}

TEST_CASE("upshift: the aiding spring saves oncoming motor energy at the same normal force (Fig. 22)", "[upshift][spring]") {
  for (ActuatorModel model : {ActuatorModel::quasi_static, ActuatorModel::dynamic}) {
    UpshiftSettings settings;
    settings.actuator_model = model;
    settings.record = false;
    const auto m = model == ActuatorModel::dynamic ? SmoothDynamicRun().metrics
                                                   : SimulateUpshift(UpshiftParams<double>{}, settings).metrics;
    INFO(ActuatorModelName(model) << ": " << m.motor_energy_2_J << " J with spring, " << m.motor_energy_2_no_spring_J
                                  << " J without; Fn RMS difference " << m.normal_force_2_no_spring_rms_difference_N << " N");
    CHECK(m.motor_energy_2_J > 0.0);
    CHECK(m.motor_energy_2_J < m.motor_energy_2_no_spring_J);
    CHECK(m.peak_power_2_engaged_W < m.peak_power_2_engaged_no_spring_W);
    if (model == ActuatorModel::quasi_static) {
      CHECK(m.normal_force_2_no_spring_rms_difference_N == 0.0);  // same motion by construction
    } else {
      CHECK(m.normal_force_2_no_spring_rms_difference_N < 0.02 * UpshiftParams<double>{}.shift.clamp_force);
    }
  }
}

TEST_CASE("upshift: Jet gradients of shift metrics match central differences", "[upshift][gradient]") {
  using Jet2 = ceres::Jet<double, 2>;
  UpshiftSettings settings;
  settings.end_on_slip = false;  // phase timing independent of the state: the metrics are smooth
  settings.record = false;
  settings.pre_shift_time = 0.02;
  settings.post_shift_time = 0.0;
  const UpshiftParams<double> base;
  UpshiftParams<Jet2> seeded = CastUpshiftParams<Jet2>(base);
  seeded.engine.throttle = Jet2(base.engine.throttle, 0);
  seeded.driveline.shaft_stiffness = Jet2(base.driveline.shaft_stiffness, 1);
  const auto jet = SimulateUpshift(seeded, settings).metrics;
  auto run = [&](double throttle, double stiffness) {
    UpshiftParams<double> p = base;
    p.engine.throttle = throttle;
    p.driveline.shaft_stiffness = stiffness;
    return SimulateUpshift(p, settings).metrics;
  };
  const double dt = 1e-5 * base.engine.throttle, dk = 1e-5 * base.driveline.shaft_stiffness;
  const auto tp = run(base.engine.throttle + dt, base.driveline.shaft_stiffness);
  const auto tm = run(base.engine.throttle - dt, base.driveline.shaft_stiffness);
  const auto kp = run(base.engine.throttle, base.driveline.shaft_stiffness + dk);
  const auto km = run(base.engine.throttle, base.driveline.shaft_stiffness - dk);
  const double clutch_throttle = (tp.clutch_energy_2_J - tm.clutch_energy_2_J) / (2 * dt);
  const double clutch_stiffness = (kp.clutch_energy_2_J - km.clutch_energy_2_J) / (2 * dk);
  const double motor_throttle = (tp.motor_energy_2_J - tm.motor_energy_2_J) / (2 * dt);
  INFO("dE_clutch2/dTP " << jet.clutch_energy_2_J.v[0] << " vs " << clutch_throttle << "; dE_clutch2/dkv "
                         << jet.clutch_energy_2_J.v[1] << " vs " << clutch_stiffness << "; dE_motor2/dTP "
                         << jet.motor_energy_2_J.v[0] << " vs " << motor_throttle);
  CHECK(jet.clutch_energy_2_J.a == Approx(run(base.engine.throttle, base.driveline.shaft_stiffness).clutch_energy_2_J).epsilon(1e-12));
  CHECK(std::abs(clutch_throttle) > 1.0);  // the throttle matters: more torque, more heat
  CHECK(jet.clutch_energy_2_J.v[0] == Approx(clutch_throttle).epsilon(1e-4));
  CHECK(jet.clutch_energy_2_J.v[1] == Approx(clutch_stiffness).epsilon(1e-3).margin(1e-9));
  CHECK(jet.motor_energy_2_J.v[0] == Approx(motor_throttle).epsilon(1e-3).margin(1e-6));
}

}  // namespace driveline_upshift_test
