// Tests of model/actuator_dynamics.hpp, model/screw_friction.hpp and model/controller.hpp:
// the dynamic model at rest reproduces the quasi-static holding torques (33) with each
// friction direction, the stick-slip law holds exactly inside the static range, the
// smooth friction law tends to the exact one, saturations never exceed their limits,
// the reduced dynamics conserve energy instant by instant (power balance), and the force
// lookup inverts (16), (17), (14).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/jet.h>

#include "model/actuator_dynamics.hpp"
#include "model/controller.hpp"
#include "model/quasi_static.hpp"

namespace model_dynamics_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;

namespace {

// Current that gives zero motor acceleration at state (θm, ωm), by secant iteration
// (ωm' is affine in i up to the friction coefficient's dependence on Fm).
double CurrentForZeroAcceleration(const ActuatorParams<double>& p, const DynamicsParams<double>& d, double angle,
                                  double speed) {
  auto acceleration = [&](double current) {
    return EvaluateActuatorForces(p, d, ActuatorState<double>{angle, speed, current}, ActuatorInput<double>{})
        .motor_acceleration;
  };
  double a = 0.0, b = 5.0, fa = acceleration(a), fb = acceleration(b);
  for (int k = 0; k < 30 && std::abs(fb) > 1e-12; ++k) {
    const double c = b - fb * (b - a) / (fb - fa);
    a = b, fa = fb, b = c, fb = acceleration(b);
  }
  return b;
}

DynamicsParams<double> SharpFriction() {
  DynamicsParams<double> d;
  d.friction.sliding_velocity_width = 1e-5;
  d.friction.static_bump_width = 1e-5;
  d.friction.force_sign_width = 1e-6;
  return d;
}

}  // namespace

TEST_CASE("at rest the smooth model holds with the frictionless quasi-static torque", "[dynamics]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    ActuatorParams<double> p;
    p.diaphragm = NamedDiaphragm<double>(diaphragm);
    for (double motor_angle : {5.0, 20.0, 36.0}) {
      DynamicsParams<double> d;  // smooth law: no friction at ωm = 0
      const double current = CurrentForZeroAcceleration(p, d, motor_angle, 0.0);
      const double lever_angle = LeverAngleFromMotorAngle(p.lever, ScrewTravelPerRadian(p.screw), motor_angle);
      const QuasiStaticPoint<double> q = EvaluateQuasiStatic(p, lever_angle);
      CHECK(p.motor.torque_constant * current == Approx(q.motor_torque_frictionless).epsilon(1e-9));
      d.friction_law = FrictionLaw::frictionless;
      CHECK(CurrentForZeroAcceleration(p, d, motor_angle, 0.0) == Approx(q.motor_current_frictionless).epsilon(1e-9));
    }
  }
}

TEST_CASE("sliding slowly the dynamic torque equals the quasi-static one in each friction direction", "[dynamics]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    for (const auto law : {FrictionLaw::smooth, FrictionLaw::stick_slip}) {
      ActuatorParams<double> p;
      p.diaphragm = NamedDiaphragm<double>(diaphragm);
      DynamicsParams<double> d = SharpFriction();
      d.friction_law = law;
      const double speed = 1e-3;  // ≫ the widths above, ≫ e0; velocity terms ~1e-8 relative
      for (double motor_angle : {10.0, 36.0}) {
        const double lever_angle = LeverAngleFromMotorAngle(p.lever, ScrewTravelPerRadian(p.screw), motor_angle);
        const QuasiStaticPoint<double> q = EvaluateQuasiStatic(p, lever_angle);
        const auto torque = [&](double v) {
          const double i = CurrentForZeroAcceleration(p, d, motor_angle, v);
          return EvaluateActuatorForces(p, d, ActuatorState<double>{motor_angle, v, i}, ActuatorInput<double>{})
              .motor_load_torque;
        };
        CHECK(torque(+speed) == Approx(q.motor_torque_engaging).epsilon(1e-6));
        CHECK(torque(-speed) == Approx(q.motor_torque_releasing).epsilon(1e-6));
      }
    }
  }
}

TEST_CASE("sliding slowly over an over-aiding spring (Fm < 0) the dynamic torque equals the quasi-static one",
          "[dynamics]") {
  // A preload that makes the spring push harder than the diaphragm over part of the travel:
  // there the load drives the screw forward, and friction's sign turns with Fm in both
  // models (quasi-static (S1) of model/ball_screw.hpp, dynamic (F1)-(F2)).
  // (The downward diaphragm needs ~1e3 N at 0.4 mm: no preload in range over-aids it there.)
  for (const char* diaphragm : {"upward"}) {
    for (const auto law : {FrictionLaw::smooth, FrictionLaw::stick_slip}) {
      ActuatorParams<double> p;
      p.diaphragm = NamedDiaphragm<double>(diaphragm);
      p.spring.preload = 9000.0;  // Fm < 0 from the open position to lp ≈ 3.5 mm
      DynamicsParams<double> d = SharpFriction();
      d.friction_law = law;
      const double speed = 1e-3;
      int negative = 0, positive = 0;
      for (double motor_angle : {2.0, 6.0, 10.0, 20.0, 30.0, 36.0}) {
        const double lever_angle = LeverAngleFromMotorAngle(p.lever, ScrewTravelPerRadian(p.screw), motor_angle);
        const QuasiStaticPoint<double> q = EvaluateQuasiStatic(p, lever_angle);
        (q.slider_force < 0.0 ? negative : positive) += 1;
        const auto torque = [&](double v) {
          const double i = CurrentForZeroAcceleration(p, d, motor_angle, v);
          return EvaluateActuatorForces(p, d, ActuatorState<double>{motor_angle, v, i}, ActuatorInput<double>{})
              .motor_load_torque;
        };
        INFO(diaphragm << " law " << int(law) << " motor angle " << motor_angle << " rad, Fm " << q.slider_force << " N");
        CHECK(torque(+speed) == Approx(q.motor_torque_engaging).epsilon(1e-6));
        CHECK(torque(-speed) == Approx(q.motor_torque_releasing).epsilon(1e-6));
        // Friction opposes the sliding: engaging needs more torque than the ideal screw.
        CHECK(q.motor_torque_engaging > q.motor_torque_frictionless);
        CHECK(q.motor_torque_releasing < q.motor_torque_frictionless);
      }
      CHECK(negative >= 2);  // the design does over-aid somewhere, and not everywhere
      CHECK(positive >= 1);
    }
  }
}

TEST_CASE("ValidateDynamics refuses Painleve's paradox at its boundary, the effective inertia's zero", "[dynamics]") {
  // Im + rm G A > 0 must hold for G = tan(αb − atan μsk) at θ = 0, A = I k / l²: the lever
  // inertia at which it vanishes, computed here from (D1)'s denominator.
  ActuatorParams<double> p;
  p.screw.static_friction = 1.0;  // > tan αb = 0.159: G_min < 0; the critical inertia is 0.32 kg m² (in range)
  p.screw.kinetic_friction = 1.0;
  const DynamicsParams<double> d;
  const double g_min = std::tan(p.screw.lead_angle - std::atan(p.screw.static_friction));
  REQUIRE(g_min < 0.0);
  const double k = p.screw.acting_radius * std::tan(p.screw.lead_angle);
  const double l = p.lever.slider_arm;
  const double critical_inertia = p.motor.rotor_inertia / (p.screw.acting_radius * -g_min * k / (l * l));
  REQUIRE(critical_inertia < 1.0);  // lever.inertia's upper bound
  p.lever.inertia = critical_inertia * (1.0 - 1e-9);
  CHECK_NOTHROW(ValidateDynamics(p, d));
  CHECK_NOTHROW(Validate(p));
  // Just below: the effective inertia of (D1) is still positive at θ = 0 for every G.
  CHECK(p.motor.rotor_inertia + p.screw.acting_radius * g_min * p.lever.inertia * k / (l * l) > 0.0);
  p.lever.inertia = critical_inertia * (1.0 + 1e-9);
  CHECK_THROWS_WITH(ValidateDynamics(p, d), Catch::Contains("lever.inertia") && Catch::Contains("Painleve"));
  // A back-drivable screw (μsk < tan αb) has G > 0: any lever inertia in range is accepted.
  ActuatorParams<double> back_drivable;
  back_drivable.lever.inertia = 1.0;
  CHECK_NOTHROW(ValidateDynamics(back_drivable, d));
}

TEST_CASE("stick-slip law: stuck exactly inside the static range - slipping outside", "[dynamics][friction]") {
  ActuatorParams<double> p;
  DynamicsParams<double> d;
  d.friction_law = FrictionLaw::stick_slip;
  const double motor_angle = 36.0;
  const double lever_angle = LeverAngleFromMotorAngle(p.lever, ScrewTravelPerRadian(p.screw), motor_angle);
  const double slider_force = SliderForceToHold(p, lever_angle);
  REQUIRE(slider_force > 0.0);
  const double rm = p.screw.acting_radius;
  const double low = rm * slider_force * std::tan(p.screw.lead_angle - std::atan(p.screw.static_friction));
  const double high = rm * slider_force * std::tan(p.screw.lead_angle + std::atan(p.screw.static_friction));
  auto forces = [&](double torque) {
    return EvaluateActuatorForces(p, d, ActuatorState<double>{motor_angle, 0.0, torque / p.motor.torque_constant},
                                  ActuatorInput<double>{});
  };
  for (double s : {0.001, 0.5, 0.999}) {
    const auto f = forces(low + s * (high - low));
    CHECK(f.stuck == 1.0);
    CHECK(f.motor_acceleration == 0.0);
  }
  CHECK(forces(high * 1.001).motor_acceleration > 0.0);
  CHECK(forces(low * 0.999).motor_acceleration < 0.0);
  CHECK(forces(high * 1.001).stuck == 0.0);
  // Zero current: the load back-drives the screw (μsk < tan αb), so the lever opens.
  CHECK(forces(0.0).motor_acceleration < 0.0);
}

TEST_CASE("smooth friction tends to the exact kinetic law as its widths shrink", "[friction]") {
  BallScrewParams<double> screw;
  double previous = 1.0;
  for (double width : {1.0, 0.1, 0.01, 0.001}) {
    FrictionParams<double> f;
    f.sliding_velocity_width = width;
    f.static_bump_width = 2.0 * width;
    f.force_sign_width = width;
    double worst = 0.0;
    for (double speed : {-5.0, -0.5, -0.05, 0.05, 0.5, 5.0}) {
      for (double force : {-300.0, -3.0, 3.0, 300.0}) {
        const double smooth = SmoothFrictionCoefficient(screw, f, speed, force);
        const double exact = KineticFrictionCoefficient(screw, speed, force);
        worst = std::max(worst, std::abs(smooth - exact));
      }
    }
    CHECK(worst < previous);
    previous = worst;
  }
  CHECK(previous < 1e-12);
  // The static bump: at low speed the smooth coefficient exceeds μBk (towards μsk).
  FrictionParams<double> f;
  double peak = 0.0;
  for (double v = 0.01; v < 10.0; v *= 1.05) peak = std::max(peak, SmoothFrictionCoefficient(screw, f, v, 1e3));
  CHECK(peak > screw.kinetic_friction);
  CHECK(peak < screw.static_friction);
}

TEST_CASE("power balance of the reduced dynamics at arbitrary states", "[dynamics][energy]") {
  // d/dt(stored) must equal V i − losses − Fc a θ' + Fd a θ' + (Km − Kb) i ωm, with the
  // stored-energy rate computed by a Jet through StoredEnergy along the state derivative.
  using J = ceres::Jet<double, 1>;
  for (const auto law : {FrictionLaw::smooth, FrictionLaw::stick_slip, FrictionLaw::frictionless}) {
    for (const auto arm : {PistonArmModel::as_printed, PistonArmModel::virtual_work}) {
      for (const auto& x : {ActuatorState<double>{20.0, 30.0, 2.0}, ActuatorState<double>{36.0, -40.0, -1.0},
                            ActuatorState<double>{47.02, 5.0, 4.0}, ActuatorState<double>{-0.003, -2.0, 0.5}}) {
        ActuatorParams<double> p;
        p.piston_arm_model = arm;
        p.motor.back_emf_constant = 0.12;  // Kb ≠ Km: the mismatch term must account for it
        DynamicsParams<double> d;
        d.friction_law = law;
        const ActuatorInput<double> u{7.0, 15.0};
        const ActuatorForces<double> f = EvaluateActuatorForces(p, d, x, u);
        const PowerFlows<double> w = EvaluatePowerFlows(p, d, x, u, f);
        const ActuatorState<double> rate = ActuatorStateDerivative(p, d, x, u);
        // Directional derivative of the stored energy along the rate.
        ActuatorParams<J> pj = CastParams<J>(p);
        DynamicsParams<J> dj;
        dj.friction_law = law;
        ActuatorState<J> xj{J(x.motor_angle, 0), J(x.motor_speed, 0), J(x.current, 0)};
        xj.motor_angle.v[0] = rate.motor_angle;
        xj.motor_speed.v[0] = rate.motor_speed;
        xj.current.v[0] = rate.current;
        const ActuatorForces<J> fj = EvaluateActuatorForces(pj, dj, xj, ActuatorInput<J>{J(7.0), J(15.0)});
        const double stored_rate = StoredEnergy(pj, xj, fj).v[0];
        const double supplied = w.electrical_input + w.disturbance_power + w.conversion_mismatch - w.resistive_loss -
                                w.motor_viscous_loss - w.lever_damping_loss - w.screw_friction_loss -
                                w.end_stop_damping_loss - w.diaphragm_power;
        const double scale = std::abs(w.electrical_input) + std::abs(w.diaphragm_power) + 1.0;
        CHECK(std::abs(stored_rate - supplied) < 1e-9 * scale);
        if (law != FrictionLaw::stick_slip) CHECK(w.screw_friction_loss >= 0.0);
      }
    }
  }
}

TEST_CASE("saturations never exceed their limits and are exact inside", "[controller]") {
  for (const auto model : {SaturationModel::smooth, SaturationModel::exact}) {
    for (double u = -30.0; u <= 30.0; u += 0.01) {
      const double y = Saturate(u, 8.0, 0.05, model);
      CHECK(std::abs(y) <= 8.0);
      if (std::abs(u) <= 8.0 - 0.025) CHECK(y == u);
      if (std::abs(u) >= 8.0 + 0.025) CHECK(std::abs(y) == 8.0);
    }
  }
  // C¹: the smooth slope is continuous across the knee.
  using J = ceres::Jet<double, 1>;
  double last = 1.0;
  for (double u = 7.9; u <= 8.1; u += 1e-4) {
    const double slope = Saturate(J(u, 0), J(8.0), J(0.05), SaturationModel::smooth).v[0];
    CHECK(std::abs(slope - last) < 0.01);
    last = slope;
  }
}

TEST_CASE("controller: no derivative kick on a set-point step - anti-windup bounds the integrator", "[controller]") {
  ControllerParams<double> c;
  ElectricalLimits<double> limits;
  const ControllerState<double> rest = ControllerStateAtRest(10.0);
  // Step of the command from 10 to 10.5 rad: only the proportional part jumps.
  const auto before = EvaluateController(c, limits, SaturationModel::exact, rest, 10.0, 10.0, 0.0);
  const auto after = EvaluateController(c, limits, SaturationModel::exact, rest, 10.5, 10.0, 0.0);
  CHECK(after.current_command_unsaturated - before.current_command_unsaturated == Approx(c.position_gain * 0.5));
  // Saturated: back-calculation drives the integral state back (z' < e).
  const auto saturated = EvaluateController(c, limits, SaturationModel::exact, rest, 46.0, 10.0, 0.0);
  CHECK(saturated.current_command == limits.current_limit);
  CHECK(saturated.rate.position_error_integral < 36.0);
  CHECK(std::abs(saturated.voltage) <= limits.supply_voltage);
}

TEST_CASE("force lookup inverts the normal-force law through the kinematics", "[controller]") {
  for (const char* diaphragm : {"upward", "downward"}) {
    ActuatorParams<double> p;
    p.diaphragm = NamedDiaphragm<double>(diaphragm);
    for (double target : {100.0, 1000.0, 3000.0}) {
      const double motor_angle = MotorAngleForNormalForce(p, target);
      const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, motor_angle);
      CHECK(q.normal_force == Approx(target).epsilon(1e-9));
    }
    CHECK(MotorAngleForNormalForce(p, 0.0) == 0.0);
  }
  ActuatorParams<double> p;
  CHECK(MotorAngleForNormalForce(p, 3000.0) == Approx(36.0).epsilon(0.01));  // docs/model.md: 3000 N ↔ 36 rad
}

TEST_CASE("end stops: zero force before contact - restoring after - energy = integral of the torque", "[dynamics]") {
  EndStopParams<double> e;
  for (const auto model : {EndStopModel::smooth, EndStopModel::exact}) {
    CHECK(EvaluateEndStops(e, model, 0.0, 0.0).torque == 0.0);
    CHECK(EvaluateEndStops(e, model, 30.0, 3.0).torque == 0.0);
    CHECK(EvaluateEndStops(e, model, -0.01, 0.0).torque < 0.0);
    CHECK(EvaluateEndStops(e, model, 47.01, 0.0).torque > 0.0);
    // U(θ) − U(θ0) = ∫ elastic torque dθ (Simpson).
    const double a = 46.99, b = 47.02;
    const int n = 3000;
    double integral = 0.0;
    for (int k = 0; k <= n; ++k) {
      const double t = a + (b - a) * k / n;
      const double weight = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      integral += weight * EvaluateEndStops(e, model, t, 0.0).elastic_torque;
    }
    integral *= (b - a) / (3.0 * n);
    CHECK(EvaluateEndStops(e, model, b, 0.0).energy - EvaluateEndStops(e, model, a, 0.0).energy ==
          Approx(integral).epsilon(1e-6));
  }
}

// ForceDetail::rates (what the closed loop's right-hand side asks for) computes the same
// rates and forces as ForceDetail::everything, bit for bit, and leaves the outputs-only
// fields NaN so that a use of one shows. Also for Jets (the sensitivities' pass).
TEST_CASE("forces for the rates only: the same rates bit for bit, the outputs-only fields NaN", "[dynamics]") {
  using Jet = ceres::Jet<double, 2>;
  for (const auto law : {FrictionLaw::smooth, FrictionLaw::stick_slip, FrictionLaw::frictionless}) {
    for (const auto arm : {PistonArmModel::as_printed, PistonArmModel::virtual_work}) {
      for (const double angle : {-0.5, 5.0, 20.0, 36.0, 47.5}) {
        for (const double speed : {-40.0, -1e-4, 0.0, 3.0, 80.0}) {
          ActuatorParams<Jet> p = CastParams<Jet>(ActuatorParams<double>{});
          p.piston_arm_model = arm;
          p.spring.preload.v[0] = 1.0;
          DynamicsParams<Jet> d;
          d.friction_law = law;
          ActuatorState<Jet> x{Jet(angle), Jet(speed), Jet(2.5)};
          x.motor_angle.v[1] = 1.0;
          const ActuatorInput<Jet> u{Jet(9.0), Jet(15.0)};
          const auto all = EvaluateActuatorForces(p, d, x, u);
          const auto rates = EvaluateActuatorForces(p, d, x, u, ForceDetail::rates);
          INFO("law " << int(law) << ", arm " << int(arm) << ", angle " << angle << ", speed " << speed);
          for (auto member : {&ActuatorForces<Jet>::lever_angle, &ActuatorForces<Jet>::lever_rate,
                              &ActuatorForces<Jet>::transmission, &ActuatorForces<Jet>::piston_travel,
                              &ActuatorForces<Jet>::piston_force, &ActuatorForces<Jet>::spring_moment,
                              &ActuatorForces<Jet>::piston_moment_arm, &ActuatorForces<Jet>::slider_force,
                              &ActuatorForces<Jet>::screw_torque_ratio, &ActuatorForces<Jet>::motor_load_torque,
                              &ActuatorForces<Jet>::motor_torque, &ActuatorForces<Jet>::end_stop_torque,
                              &ActuatorForces<Jet>::stuck, &ActuatorForces<Jet>::motor_acceleration,
                              &ActuatorForces<Jet>::current_rate}) {
            REQUIRE((rates.*member).a == (all.*member).a);
            REQUIRE((rates.*member).v[0] == (all.*member).v[0]);
            REQUIRE((rates.*member).v[1] == (all.*member).v[1]);
          }
          CHECK(std::isnan(rates.normal_force.a));
          CHECK(std::isnan(rates.aiding_force.a));
          CHECK(std::isnan(rates.spring_energy.a));
          CHECK(std::isfinite(all.normal_force.a));
          CHECK(std::isfinite(all.aiding_force.a));
          CHECK(std::isfinite(all.spring_energy.a));
        }
      }
    }
  }
}

TEST_CASE("the dynamics transmission J is the lever's dtheta/dthetam and matches a central difference of theta(thetam)", "[dynamics]") {
  // EvaluateActuatorForces writes J = (k/l) cos^2(theta) inline from the cos(theta) it shares;
  // checked here against model/lever.hpp's LeverAnglePerMotorAngle and, independently, against
  // a central difference of LeverAngleFromMotorAngle.
  const ActuatorParams<double> p;
  const DynamicsParams<double> d;
  const double k = ScrewTravelPerRadian(p.screw);
  for (const double motor_angle : {-0.5, 5.0, 20.0, 36.0, 47.5}) {
    const ActuatorState<double> x{motor_angle, 3.0, 2.5};
    const auto f = EvaluateActuatorForces(p, d, x, ActuatorInput<double>{9.0, 15.0}, ForceDetail::rates);
    CHECK(f.transmission == Approx(LeverAnglePerMotorAngle(p.lever, k, f.lever_angle)).epsilon(1e-14));
    const double h = 1e-5;
    const double numeric = (LeverAngleFromMotorAngle(p.lever, k, motor_angle + h) -
                            LeverAngleFromMotorAngle(p.lever, k, motor_angle - h)) / (2.0 * h);
    CHECK(f.transmission == Approx(numeric).epsilon(1e-8));
    CHECK(f.lever_rate == Approx(numeric * 3.0).epsilon(1e-8));
  }
}

}  // namespace model_dynamics_test

namespace model_dynamics_test {

// The dynamics take lp, cos θ and sin θ from t = tan θ = k θm / l (eq. 14): lp = l1 t (17),
// cos θ = 1/√(1 + t²), sin θ = t cos θ. Against the single-purpose functions of θ = atan t
// (tan, cos, sin of the angle itself): θ bit for bit, the rest to a few ulp, over the whole
// stroke and beyond it (negative angles too).
TEST_CASE("dynamics: lever kinematics from tan(theta) equal the functions of theta to rounding", "[dynamics]") {
  const ActuatorParams<double> p;
  const DynamicsParams<double> d;
  const double k = ScrewTravelPerRadian(p.screw);
  double worst_travel = 0.0, worst_transmission = 0.0, worst_spring_length = 0.0;
  std::size_t angle_differs = 0;
  for (double motor_angle = -20.0; motor_angle <= 120.0; motor_angle += 0.37) {
    const ActuatorForces<double> f =
        EvaluateActuatorForces(p, d, ActuatorState<double>{motor_angle, 3.0, 1.0}, ActuatorInput<double>{});
    const double theta = std::atan(k * motor_angle / p.lever.slider_arm);
    angle_differs += f.lever_angle != theta;
    const double travel = PistonTravelFromLeverAngle(p.lever, theta);
    worst_travel = std::max(worst_travel, std::abs(f.piston_travel - travel) / std::max(std::abs(travel), 1e-300));
    const double transmission = LeverAnglePerMotorAngle(p.lever, k, theta);
    worst_transmission = std::max(worst_transmission, std::abs(f.transmission - transmission) / transmission);
    const double spring_length = SpringLength(p.lever, theta);
    const double tangent = k * motor_angle / p.lever.slider_arm;  // what the dynamics take cos θ from
    const double spring_from_forces = SpringLengthFromCosine(p.lever, 1.0 / std::sqrt(1.0 + tangent * tangent));
    worst_spring_length = std::max(worst_spring_length, std::abs(spring_from_forces - spring_length) / spring_length);
  }
  INFO("relative: lp " << worst_travel << ", J " << worst_transmission << ", spring length " << worst_spring_length);
  CHECK(angle_differs == 0);
  CHECK(worst_travel < 8.0 * std::numeric_limits<double>::epsilon());
  CHECK(worst_transmission < 8.0 * std::numeric_limits<double>::epsilon());
  CHECK(worst_spring_length < 8.0 * std::numeric_limits<double>::epsilon());
}

}  // namespace model_dynamics_test
