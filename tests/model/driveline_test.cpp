// Driveline (18)-(25), clutch torque (26)-(27) and the engine map (23): closed forms,
// limits, steady states, energy balance, exact lock-up as the limit of the smooth law,
// Jet derivatives against central differences.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <ceres/jet.h>

#include "model/clutch_torque.hpp"
#include "model/driveline.hpp"
#include "model/engine_map.hpp"

namespace driveline_model_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using Jet1 = ceres::Jet<double, 1>;

namespace {

// The same parameter struct with Jet scalars (fields copied through VisitFields).
template <template <class> class Params>
Params<Jet1> ToJet(Params<double> source) {
  std::vector<double> values;
  VisitFields(source, [&](double& x, const FieldInfo&) { values.push_back(x); });
  Params<Jet1> result;
  std::size_t index = 0;
  VisitFields(result, [&](Jet1& x, const FieldInfo&) { x = Jet1(values[index++]); });
  return result;
}

}  // namespace

TEST_CASE("clutch friction (27): static at zero slip - kinetic at large slip - odd", "[driveline][clutch]") {
  ClutchParams<double> c;
  // The Stribeck factor is μs at zero slip; the tanh width is 1/(ξ Rcp) = 0.1 rad/s.
  const double width = SmoothSlipWidth(c);
  CHECK(width == Approx(0.1));
  CHECK(ClutchSlippingFrictionMagnitude(c, 0.0) == Approx(c.static_friction).epsilon(1e-15));
  CHECK(SmoothClutchFrictionCoefficient(c, width) == Approx(std::tanh(1.0) * ClutchSlippingFrictionMagnitude(c, width)));
  // With ζ = 4 s/rad the static excess has decayed to e^-4 at 1 rad/s.
  CHECK(ClutchSlippingFrictionMagnitude(c, 1.0) - c.kinetic_friction ==
        Approx((c.static_friction - c.kinetic_friction) * std::exp(-4.0)));
  // Far out it is the kinetic coefficient.
  CHECK(SmoothClutchFrictionCoefficient(c, 20.0) == Approx(c.kinetic_friction).epsilon(1e-9));
  for (double slip : {-30.0, -1.0, -0.03, 0.0, 0.03, 1.0, 30.0})
    CHECK(SmoothClutchFrictionCoefficient(c, -slip) == Approx(-SmoothClutchFrictionCoefficient(c, slip)).margin(1e-15));
  // (26): torque = μ N Rcp Fn.
  CHECK(SmoothClutchTorque(c, 3000.0, 20.0) == Approx(c.kinetic_friction * 2 * 0.1 * 3000.0).epsilon(1e-9));
  CHECK(StaticClutchCapacity(c, 3000.0) == Approx(0.37 * 2 * 0.1 * 3000.0));
  // The magnitude never exceeds the static capacity.
  for (double slip = -5.0; slip <= 5.0; slip += 0.01)
    CHECK(std::abs(SmoothClutchTorque(c, 1000.0, slip)) <= StaticClutchCapacity(c, 1000.0) * (1 + 1e-12));
}

TEST_CASE("smooth clutch torque tends to the exact slipping torque as xi grows", "[driveline][clutch]") {
  ClutchParams<double> c;
  for (double slip : {-2.0, -0.5, 0.2, 1.0, 5.0}) {
    double previous = kInfinity;
    for (double sharpness : {1e2, 1e3, 1e4, 1e5}) {
      c.slip_sharpness = sharpness;
      const double error = std::abs(SmoothClutchTorque(c, 2000.0, slip) - SlippingClutchTorqueExact(c, 2000.0, slip));
      CHECK(error <= previous);
      previous = error;
    }
    CHECK(previous < 1e-9);
  }
}

TEST_CASE("clutch torque Jet derivative in slip and normal force matches central differences", "[driveline][clutch]") {
  ClutchParams<double> c;
  for (double slip : {-3.0, -0.05, 0.01, 0.08, 0.5, 4.0}) {
    const Jet1 js(slip, 0);
    const double analytic = SmoothClutchTorque(ToJet(c), Jet1(1500.0), js).v[0];
    const double step = 1e-7;
    const double numeric = (SmoothClutchTorque(c, 1500.0, slip + step) - SmoothClutchTorque(c, 1500.0, slip - step)) / (2 * step);
    CHECK(analytic == Approx(numeric).epsilon(1e-5).margin(1e-6));
    const double force_derivative = SmoothClutchTorque(ToJet(c), Jet1(1500.0, 0), Jet1(slip)).v[0];
    CHECK(force_derivative == Approx(SmoothClutchTorque(c, 1.0, slip)).epsilon(1e-12));
  }
}

namespace {

// Smooth law: the creep slip at which the clutch carries `torque` at normal force Fn.
double CreepSlip(const ClutchParams<double>& c, double normal_force, double torque) {
  double slip = 0.0;
  for (int i = 0; i < 100; ++i) {
    const Jet1 value = SmoothClutchTorque(ToJet(c), Jet1(normal_force), Jet1(slip, 0));
    slip -= (value.a - torque) / value.v[0];
  }
  return slip;
}

void RequireRatesZero(const DrivelineState<double>& rate, double tolerance) {
  CHECK(rate.engine_speed == Approx(0.0).margin(tolerance));
  CHECK(rate.secondary_speed == Approx(0.0).margin(tolerance));
  CHECK(rate.final_drive_speed == Approx(0.0).margin(tolerance));
  CHECK(rate.vehicle_speed == Approx(0.0).margin(tolerance));
}

}  // namespace

TEST_CASE("locked driveline steady state matches the analytic solution", "[driveline]") {
  DrivelineParams<double> p;
  for (int gear : {1, 2}) {
    const double wheel_speed = 12.0;  // [rad/s], V = 3.77 m/s
    double engine_torque = 0.0;
    const DrivelineState<double> x = LockedSteadyState(p, gear, wheel_speed, &engine_torque);
    // Vehicle speed from engine speed and the ratios: V = θe' Rtr / (ik ifd).
    const double ratio = (gear == 1 ? p.first_gear_ratio : p.second_gear_ratio) * p.final_drive_ratio;
    CHECK(x.vehicle_speed * p.wheel_radius == Approx(x.engine_speed * p.wheel_radius / ratio));
    // Torque balance: Te = be θe' + (Tload + bfd θv') / rk.
    const double load = (p.road_load_constant + p.road_load_linear * 3.768 + p.road_load_quadratic * 3.768 * 3.768) *
                        p.wheel_radius;
    CHECK(engine_torque ==
          Approx(p.engine_damping * x.engine_speed + (load + p.final_drive_damping * wheel_speed) / ratio).epsilon(1e-12));
    DrivelineInput<double> u;
    u.engine_torque = engine_torque;
    (gear == 1 ? u.normal_force_1 : u.normal_force_2) = 3000.0;
    // Exact law, locked: every acceleration is zero.
    const ClutchLock lock = gear == 1 ? ClutchLock::first : ClutchLock::second;
    const auto rate = CalcDrivelineDerivative(p, x, u, ClutchFrictionLaw::exact, lock);
    RequireRatesZero(rate, 1e-9);
    const auto forces = CalcDrivelineForces(p, x, u, ClutchFrictionLaw::exact, lock);
    CHECK((gear == 1 ? forces.clutch_torque_1 : forces.clutch_torque_2) == Approx(engine_torque - p.engine_damping * x.engine_speed));
    CHECK(forces.output_torque == Approx(load).epsilon(1e-12));
    CHECK_FALSE(LockedClutchBreaksLoose(p, x, u, lock));

    // Smooth law: the same state with the creep slip that transmits the clutch torque.
    DrivelineState<double> creeping = x;
    const double clutch_torque = engine_torque - p.engine_damping * x.engine_speed;
    const double slip = CreepSlip(p.clutch, 3000.0, clutch_torque);
    CHECK(slip > 0.0);
    CHECK(slip < SmoothSlipWidth(p.clutch));
    creeping.secondary_speed = ratio * wheel_speed + slip;
    creeping.engine_speed = creeping.secondary_speed;
    u.engine_torque = clutch_torque + p.engine_damping * creeping.engine_speed;
    RequireRatesZero(CalcDrivelineDerivative(p, creeping, u), 1e-9);
    // ... and it stays there: 0.2 s of RK4.
    DrivelineState<double> y = creeping;
    for (int k = 0; k < 10000; ++k) y = StepDrivelineRk4(p, y, u, 2e-5, ClutchFrictionLaw::smooth, ClutchLock::none);
    CHECK(y.engine_speed == Approx(creeping.engine_speed).epsilon(1e-9));
    CHECK(y.vehicle_speed == Approx(creeping.vehicle_speed).epsilon(1e-9));
    CHECK(y.final_drive_angle - y.vehicle_angle == Approx(x.final_drive_angle - x.vehicle_angle).epsilon(1e-7));
  }
}

TEST_CASE("locked accelerating state: every inertia accelerates as one rigid body", "[driveline]") {
  DrivelineParams<double> p;
  double a = 0.0;
  const DrivelineState<double> x = LockedAcceleratingState(p, 1, 15.0, 60.0, &a);
  CHECK(a > 0.0);
  DrivelineInput<double> u;
  u.engine_torque = 60.0;
  u.normal_force_1 = 3000.0;
  const auto rate = CalcDrivelineDerivative(p, x, u, ClutchFrictionLaw::exact, ClutchLock::first);
  const double r1 = OverallRatio(p, 1);
  CHECK(rate.vehicle_speed == Approx(a).epsilon(1e-10));
  CHECK(rate.final_drive_speed == Approx(a).epsilon(1e-10));
  CHECK(rate.secondary_speed == Approx(r1 * a).epsilon(1e-10));
  CHECK(rate.engine_speed == Approx(r1 * a).epsilon(1e-10));
}

namespace {

// A prescribed clutch-to-clutch handover at constant engine torque: Fn1 ramps 3000 → 0
// over 0.2 s, Fn2 ramps 0 → 2000 N over 0.3 s; integrated with the given law.
struct HandoverRun {
  DrivelineState<double> final_state;
  double engine_work = 0, losses = 0, clutch_energy_2 = 0, impact = 0, energy_change = 0, lock_time = -1;
};

HandoverRun RunHandover(const DrivelineParams<double>& p, ClutchFrictionLaw law, double h, double duration,
                        bool energy = true) {
  HandoverRun run;
  DrivelineState<double> x = LockedAcceleratingState(p, 1, 18.0, 50.0, static_cast<double*>(nullptr));
  ClutchLock lock = law == ClutchFrictionLaw::exact ? ClutchLock::first : ClutchLock::none;
  const double start_energy = DrivelineEnergy(p, x);
  const auto steps = static_cast<long>(std::llround(duration / h));
  auto input_at = [](double t) {
    DrivelineInput<double> u;
    u.engine_torque = 50.0;
    u.normal_force_1 = 3000.0 * std::max(0.0, 1.0 - t / 0.2);
    u.normal_force_2 = 2000.0 * std::min(1.0, t / 0.3);
    return u;
  };
  auto power_loss = [&](const DrivelineState<double>& s, const DrivelineInput<double>& u, ClutchLock mode) {
    const auto f = CalcDrivelineForces(p, s, u, law, mode);
    return CalcDrivelinePowers(p, s, u, f);
  };
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) * h;
    const DrivelineInput<double> u = input_at(t + 0.5 * h);  // held over the step
    const DrivelineState<double> next = StepDrivelineRk4(p, x, u, h, law, lock);
    if (energy) {
      // Simpson's rule of the power flows over the step (exact to the RK4 order).
      const DrivelineState<double> mid = StepDrivelineRk4(p, x, u, 0.5 * h, law, lock);
      const auto w0 = power_loss(x, u, lock), w1 = power_loss(mid, u, lock), w2 = power_loss(next, u, lock);
      run.engine_work += h / 6 * (w0.engine + 4 * w1.engine + w2.engine);
      run.losses += h / 6 * (w0.Losses() + 4 * w1.Losses() + w2.Losses());
      run.clutch_energy_2 += h / 6 * (w0.clutch_2 + 4 * w1.clutch_2 + w2.clutch_2);
    } else {
      // Trapezoidal rule: enough for the comparison of the clutch heat between laws.
      const auto w0 = power_loss(x, u, lock), w2 = power_loss(next, u, lock);
      run.clutch_energy_2 += h / 2 * (w0.clutch_2 + w2.clutch_2);
    }
    const auto f = CalcDrivelineForces(p, x, u, law, lock);
    x = next;
    if (law == ClutchFrictionLaw::exact) {
      const auto change = UpdateClutchLock(p, x, input_at(t + h), f.slip_1, f.slip_2, lock);
      run.impact += change.impact_loss;
      if (change.locked_clutch == 2 && run.lock_time < 0) run.lock_time = t + h;
    }
  }
  run.final_state = x;
  run.energy_change = DrivelineEnergy(p, x) - start_energy;
  return run;
}

}  // namespace

TEST_CASE("energy balance over a prescribed clutch-to-clutch handover", "[driveline][energy]") {
  DrivelineParams<double> p;
  const HandoverRun run = RunHandover(p, ClutchFrictionLaw::smooth, 2e-5, 0.6);
  INFO("work " << run.engine_work << " J, change " << run.energy_change << " J, losses " << run.losses << " J");
  CHECK(run.engine_work > 0.0);
  CHECK(run.clutch_energy_2 > 0.0);
  CHECK(run.engine_work - run.energy_change - run.losses == Approx(0.0).margin(1e-7 * run.engine_work));
  // The oncoming clutch ends locked in 2nd: engine speed = r2 × final-drive speed.
  CHECK(run.final_state.secondary_speed ==
        Approx(OverallRatio(p, 2) * run.final_state.final_drive_speed).margin(SmoothSlipWidth(p.clutch)));
}

TEST_CASE("exact lock-up is the limit of the smooth law as its width shrinks", "[driveline][lockup]") {
  DrivelineParams<double> p;
  const double duration = 0.5;
  // Energy balance of the hybrid run, lock-up impact losses included.
  const HandoverRun coarse = RunHandover(p, ClutchFrictionLaw::exact, 2e-5, duration);
  CHECK(coarse.engine_work - coarse.energy_change - coarse.losses - coarse.impact ==
        Approx(0.0).margin(1e-5 * coarse.engine_work));
  // Reference: the exact law with a fine step (its lock instant is quantised by h).
  const HandoverRun exact = RunHandover(p, ClutchFrictionLaw::exact, 1e-6, duration, false);
  REQUIRE(exact.lock_time > 0.0);
  REQUIRE(exact.lock_time < duration - 0.05);
  double previous_energy_error = kInfinity, previous_speed_error = kInfinity;
  for (double sharpness : {100.0, 300.0, 1000.0, 3000.0}) {
    p.clutch.slip_sharpness = sharpness;
    // RK4 stability: the locked-slip mode rate is μs N Rcp Fn ξ Rcp (1/Id2 + r1²/Ifd,eq).
    const double r1 = OverallRatio(p, 1);
    const double rate = 0.37 * 0.2 * 3000.0 * sharpness * 0.1 * (1 / p.secondary_inertia + r1 * r1 / ReflectedGearboxInertia(p));
    const double h = std::min(2e-5, 2.0 / rate);
    const HandoverRun smooth = RunHandover(p, ClutchFrictionLaw::smooth, h, duration, false);
    const double energy_error = std::abs(smooth.clutch_energy_2 - exact.clutch_energy_2);
    const double speed_error = std::abs(smooth.final_state.engine_speed - exact.final_state.engine_speed);
    INFO("xi " << sharpness << ": clutch-2 energy " << smooth.clutch_energy_2 << " vs " << exact.clutch_energy_2
               << " J, engine speed " << smooth.final_state.engine_speed << " vs " << exact.final_state.engine_speed);
    CHECK(energy_error < previous_energy_error);
    CHECK(speed_error < previous_speed_error);
    previous_energy_error = energy_error;
    previous_speed_error = speed_error;
  }
  CHECK(previous_energy_error < 1e-4 * exact.clutch_energy_2);
  CHECK(previous_speed_error < 5e-3);
}

TEST_CASE("engine map: published full-load points - blend limits - C1 interpolation", "[driveline][engine]") {
  EngineParams<double> e;
  const auto& rpm = FullLoadCurve::speed_rpm;
  const auto& bmep = FullLoadCurve::bmep_bar;
  for (std::size_t k = 0; k < FullLoadCurve::kPoints; ++k)
    CHECK(FullLoadTorque(e, rpm[k] * kRadPerSecondPerRpm) == Approx(15.6 * bmep[k]).epsilon(1e-12));
  CHECK(FullLoadTorque(e, 4800.0 * kRadPerSecondPerRpm) == Approx(165.0).epsilon(0.01));  // SAE 910676: 165 N·m @ 4800 rpm
  // C¹ across every interior knot.
  for (std::size_t k = 1; k + 1 < FullLoadCurve::kPoints; ++k) {
    const double w = rpm[k] * kRadPerSecondPerRpm;
    const double left = FullLoadTorque(ToJet(e), Jet1(w - 1e-9, 0)).v[0];
    const double right = FullLoadTorque(ToJet(e), Jet1(w + 1e-9, 0)).v[0];
    CHECK(left == Approx(right).epsilon(1e-6));
  }
  const double w = 2500.0 * kRadPerSecondPerRpm;
  e.throttle = 0.0;
  CHECK(EngineTorque(e, w) == Approx(ClosedThrottleTorque(e, w)).epsilon(1e-12));
  CHECK(ClosedThrottleTorque(e, w) < 0.0);
  e.throttle = 1.0;
  CHECK(EngineTorque(e, w) == Approx(FullLoadTorque(e, w)).epsilon(1e-12));
  double previous = -kInfinity;
  for (double tp = 0.0; tp <= 1.0; tp += 0.05) {
    e.throttle = tp;
    CHECK(EngineTorque(e, w) > previous);
    previous = EngineTorque(e, w);
  }
  // Linear blend with γ = 1.
  e.throttle = 0.25;
  e.throttle_progression = 1.0;
  CHECK(EngineTorque(e, w) == Approx(0.75 * ClosedThrottleTorque(e, w) + 0.25 * FullLoadTorque(e, w)).epsilon(1e-12));
}

TEST_CASE("engine map: Jet derivative in speed and throttle matches central differences", "[driveline][engine]") {
  for (double rpm : {700.0, 1234.0, 2500.0, 3333.0, 5900.0}) {
    EngineParams<Jet1> e;
    e.throttle = Jet1(0.3, 0);
    const double w = rpm * kRadPerSecondPerRpm;
    const double analytic_throttle = EngineTorque(e, Jet1(w)).v[0];
    e.throttle = Jet1(0.3);
    const double analytic_speed = EngineTorque(e, Jet1(w, 0)).v[0];
    EngineParams<double> d;
    d.throttle = 0.3;
    const double hs = 1e-4;
    const double numeric_speed = (EngineTorque(d, w + hs) - EngineTorque(d, w - hs)) / (2 * hs);
    d.throttle = 0.3 + 1e-6;
    const double up = EngineTorque(d, w);
    d.throttle = 0.3 - 1e-6;
    const double numeric_throttle = (up - EngineTorque(d, w)) / 2e-6;
    INFO(rpm << " rpm");
    CHECK(analytic_speed == Approx(numeric_speed).epsilon(1e-5).margin(1e-8));
    CHECK(analytic_throttle == Approx(numeric_throttle).epsilon(1e-6));
  }
}

TEST_CASE("engine idle governor: an unloaded engine at closed throttle settles just below idle", "[driveline][engine]") {
  for (bool smooth : {true, false}) {
    EngineParams<double> e;
    e.throttle = 0.0;
    CHECK(EngineTorque(e, 0.5 * e.idle_speed, smooth) > 0.0);  // below idle the governor drives
    // Id1 ω' = Te(0, ω), from 1500 rpm (explicit Euler is fine for this slow first-order system).
    double w = 1500.0 * kRadPerSecondPerRpm;
    for (int k = 0; k < 20000; ++k) w += 1e-4 * EngineTorque(e, w, smooth) / 0.058;
    INFO((smooth ? "smooth" : "exact") << ": settled at " << w / kRadPerSecondPerRpm << " rpm");
    CHECK(EngineTorque(e, w, smooth) == Approx(0.0).margin(1e-6));
    CHECK(w < e.idle_speed);
    CHECK(w > 0.8 * e.idle_speed);
  }
}

}  // namespace driveline_model_test
