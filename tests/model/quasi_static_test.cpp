// Quasi-static equilibrium (33): Jet gradients of every output against central
// differences, virtual work, limits and the paper's torque saving.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "model/quasi_static.hpp"
#include "tests/support/model_test_support.hpp"

// Explicit instantiation for double and Jet: every template of the model compiles for both
// (at global scope: an explicit instantiation must be in a namespace enclosing clutchopt).
template struct clutchopt::QuasiStaticPoint<double>;
template struct clutchopt::QuasiStaticPoint<clutchopt::testing::Jet1>;
template clutchopt::QuasiStaticPoint<double> clutchopt::EvaluateQuasiStatic(const clutchopt::ActuatorParams<double>&, const double&);
template clutchopt::QuasiStaticPoint<clutchopt::testing::Jet1> clutchopt::EvaluateQuasiStatic(
    const clutchopt::ActuatorParams<clutchopt::testing::Jet1>&, const clutchopt::testing::Jet1&);
template clutchopt::QuasiStaticPoint<clutchopt::testing::Jet1> clutchopt::EvaluateQuasiStaticAt(
    const clutchopt::ActuatorParams<clutchopt::testing::Jet1>&, clutchopt::OperatingVariable, const clutchopt::testing::Jet1&);

namespace model_quasi_static_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity batches

using namespace clutchopt;
using testing::Jet1;

namespace {

std::vector<double> Outputs(const ActuatorParams<double>& p, OperatingVariable variable, double value) {
  auto q = EvaluateQuasiStaticAt(p, variable, value);
  std::vector<double> out;
  VisitOutputs(q, [&](const char*, double& x) { out.push_back(x); });
  return out;
}

}  // namespace

TEST_CASE("Jet gradient of every quasi-static output w.r.t. every parameter matches central differences",
          "[quasi_static][gradient]") {
  const auto names = ParameterNames();
  const auto outputs = QuasiStaticOutputNames();
  for (const std::string set : {"paper", "paper-printed-ks"}) {
    for (const std::string diaphragm : {"upward", "downward"}) {
      for (const auto& [variable, value] : std::vector<std::pair<OperatingVariable, double>>{
               {OperatingVariable::motor_angle, 36.0},
               {OperatingVariable::lever_angle, 0.05},
               {OperatingVariable::normal_force, 1500.0}}) {
        auto base = NamedParameterSet<double>(set);
        base.diaphragm = NamedDiaphragm<double>(diaphragm);
        const std::vector<double> values = PackValues(base);
        for (std::size_t k = 0; k < values.size(); ++k) {
          // Jet seeded on parameter k.
          auto jet_params = CastParams<Jet1>(base);
          std::size_t index = 0;
          VisitFields(jet_params, [&](const char*, Jet1& x, const FieldInfo&) {
            if (index++ == k) x.v[0] = 1.0;
          });
          auto q = EvaluateQuasiStaticAt(jet_params, variable, Jet1(value));
          std::vector<Jet1> jets;
          VisitOutputs(q, [&](const char*, Jet1& x) { jets.push_back(x); });
          // Fourth-order central difference on parameter k (Richardson: (8 D(h) - D(2h)) / 12h).
          const double h = testing::StepFor(values[k]);
          auto shifted = [&](double delta) {
            auto moved = base;
            std::size_t position = 0;
            VisitFields(moved, [&](const char*, double& x, const FieldInfo&) { if (position++ == k) x += delta; });
            return Outputs(moved, variable, value);
          };
          const auto f_plus = shifted(h), f_minus = shifted(-h), f_plus2 = shifted(2 * h), f_minus2 = shifted(-2 * h);
          for (std::size_t o = 0; o < jets.size(); ++o) {
            const double central_h = (f_plus[o] - f_minus[o]) / (2.0 * h);
            const double central_2h = (f_plus2[o] - f_minus2[o]) / (4.0 * h);
            INFO(set << " " << diaphragm << " d " << outputs[o] << " / d " << names[k] << ": jet " << jets[o].v[0]
                     << " vs central difference " << testing::RichardsonDerivative(central_h, central_2h)
                     << " (tolerance "
                     << testing::DerivativeTolerance(jets[o].v[0], central_h, central_2h, std::abs(jets[o].a), h) << ")");
            REQUIRE(testing::DerivativesAgree(jets[o].v[0], central_h, central_2h, std::abs(jets[o].a), h));
          }
        }
      }
    }
  }
}

TEST_CASE("Jet gradient with respect to the operating point matches central differences", "[quasi_static][gradient]") {
  const ActuatorParams<double> base;
  const auto jet_params = CastParams<Jet1>(base);
  for (double motor_angle : {5.0, 20.0, 36.0}) {
    auto q = EvaluateQuasiStaticAt(jet_params, OperatingVariable::motor_angle, Jet1(motor_angle, 0));
    std::vector<Jet1> jets;
    VisitOutputs(q, [&](const char*, Jet1& x) { jets.push_back(x); });
    const double h = 1e-5;
    const auto f_plus = Outputs(base, OperatingVariable::motor_angle, motor_angle + h);
    const auto f_minus = Outputs(base, OperatingVariable::motor_angle, motor_angle - h);
    const auto f_plus2 = Outputs(base, OperatingVariable::motor_angle, motor_angle + 2 * h);
    const auto f_minus2 = Outputs(base, OperatingVariable::motor_angle, motor_angle - 2 * h);
    for (std::size_t o = 0; o < jets.size(); ++o) {
      const double central_h = (f_plus[o] - f_minus[o]) / (2 * h), central_2h = (f_plus2[o] - f_minus2[o]) / (4 * h);
      INFO("d " << QuasiStaticOutputNames()[o] << " / d motor_angle at " << motor_angle << ": jet " << jets[o].v[0]
                << " vs " << testing::RichardsonDerivative(central_h, central_2h));
      REQUIRE(testing::DerivativesAgree(jets[o].v[0], central_h, central_2h, std::abs(jets[o].a), h));
    }
  }
}

TEST_CASE("the derivative check rejects a 1 % error in a small SI output", "[quasi_static][gradient]") {
  // d lp / d l1 at 36 rad: lp = l1 tan(theta) ~ 7.6e-3 m, so the derivative tan(theta) ~ 0.13
  // is a small number in SI units. A Jet derivative 1 % off must fail the check (the former
  // tolerance 1e-9 (|f| + 1) / h = 0.017 accepted anything within 13 %).
  const ActuatorParams<double> base;
  const std::vector<double> values = PackValues(base);
  const auto names = ParameterNames();
  const auto outputs = QuasiStaticOutputNames();
  const auto k = static_cast<std::size_t>(std::find(names.begin(), names.end(), "lever.piston_arm") - names.begin());
  const auto o = static_cast<std::size_t>(std::find(outputs.begin(), outputs.end(), "piston_travel_m") - outputs.begin());
  REQUIRE(k < names.size());
  REQUIRE(o < outputs.size());
  const double h = testing::StepFor(values[k]);
  auto shifted = [&](double delta) {
    auto moved = base;
    moved.lever.piston_arm += delta;
    return Outputs(moved, OperatingVariable::motor_angle, 36.0)[o];
  };
  const double central_h = (shifted(h) - shifted(-h)) / (2 * h), central_2h = (shifted(2 * h) - shifted(-2 * h)) / (4 * h);
  const double value = shifted(0.0);
  // Independent value: lp = l1 tan(theta) with theta fixed by the motor angle, so dlp/dl1 = lp / l1.
  const double exact = value / base.lever.piston_arm;
  CHECK(testing::DerivativesAgree(exact, central_h, central_2h, std::abs(value), h));
  CHECK_FALSE(testing::DerivativesAgree(1.01 * exact, central_h, central_2h, std::abs(value), h));
  CHECK_FALSE(testing::DerivativesAgree(0.99 * exact, central_h, central_2h, std::abs(value), h));
  // The former tolerance, for the record: it accepted the 1 % error.
  const double former = 1e-5 * std::abs(exact) + 1e-9 * (std::abs(value) + 1.0) / h;
  CHECK(0.01 * exact < former);
}

TEST_CASE("frictionless motor torque is the virtual work of piston force and spring (virtual-work arm)",
          "[quasi_static][energy]") {
  // With the arm consistent with lp = l1 tan(theta), Tmo dthetam = Fc dlp + dU: the
  // equilibrium (33) is the derivative of the stored energy.
  auto p = ActuatorParams<double>{};
  p.piston_arm_model = PistonArmModel::virtual_work;
  const double k = ScrewTravelPerRadian(p.screw);
  for (double motor_angle : {5.0, 20.0, 36.0, 45.0}) {
    const double h = 1e-4;
    auto travel = [&](double m) { return PistonTravelFromLeverAngle(p.lever, LeverAngleFromMotorAngle(p.lever, k, m)); };
    auto energy = [&](double m) { return SpringEnergy(p.spring, p.lever, LeverAngleFromMotorAngle(p.lever, k, m)); };
    const double piston_work_rate = PistonForce(p.diaphragm, travel(motor_angle)) * (travel(motor_angle + h) - travel(motor_angle - h)) / (2 * h);
    const double spring_rate = (energy(motor_angle + h) - energy(motor_angle - h)) / (2 * h);
    const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, motor_angle);
    CHECK(q.motor_torque_frictionless == Approx(piston_work_rate + spring_rate).epsilon(1e-7));
  }
  // The printed arm differs from it by the factor cos^2(theta) on the piston term.
  const auto printed = EvaluateQuasiStaticAt(ActuatorParams<double>{}, OperatingVariable::motor_angle, 36.0);
  const auto consistent = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, 36.0);
  CHECK(consistent.motor_torque_frictionless > printed.motor_torque_frictionless);
}

TEST_CASE("no-spring actuator: zero aid - zero saving - torque equal to the no-spring torque", "[quasi_static]") {
  const auto p = NamedParameterSet<double>("no-spring");
  for (double motor_angle : {0.0, 10.0, 36.0}) {
    const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, motor_angle);
    CHECK(q.aiding_force == 0.0);
    CHECK(q.torque_saving == 0.0);
    CHECK(q.motor_torque_engaging == q.motor_torque_engaging_no_spring);
    CHECK(q.fail_safe_margin == q.piston_force);
  }
}

TEST_CASE("paper design: about 30 % torque saving at 3000 N and fail-safe over the travel", "[quasi_static]") {
  const ActuatorParams<double> p;
  const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::normal_force, 3000.0);
  CHECK(q.torque_saving == Approx(0.30).margin(0.02));
  CHECK(q.motor_torque_engaging / q.motor_torque_engaging_no_spring == Approx(1.0 - q.torque_saving).epsilon(1e-12));
  CHECK(q.motor_current_engaging < p.limits.current_limit);
  for (double motor_angle = 0.5; motor_angle <= 40.0; motor_angle += 0.5) {
    const auto point = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, motor_angle);
    INFO("motor angle " << motor_angle);
    CHECK(point.fail_safe_margin > 0.0);
  }
  // Signs: engaging needs more current than holding, holding less than releasing (mu_sk > mu_Bk).
  CHECK(q.motor_current_engaging > q.motor_current_frictionless);
  CHECK(q.motor_current_frictionless > q.motor_current_releasing);
  CHECK(q.motor_current_releasing > q.motor_current_holding);
  CHECK(q.motor_current_holding > 0.0);
}

TEST_CASE("slider force holds the lever: moments balance (10) at rest", "[quasi_static]") {
  const ActuatorParams<double> p;
  for (double theta : {0.02, 0.08, 0.13}) {
    const auto q = EvaluateQuasiStatic(p, theta);
    const double moment = SliderMoment(p.lever, q.slider_force, theta) + q.spring_moment -
                          q.piston_force * PistonMomentArm(p.lever, p.piston_arm_model, theta);
    CHECK(moment == Approx(0.0).margin(1e-10));
    CHECK(SliderForceToHold(p, theta) == Approx(q.slider_force).epsilon(1e-14));
  }
}

TEST_CASE("over the travel: the paper design is fail-safe and within the current limit", "[quasi_static]") {
  const ActuatorParams<double> paper;
  const auto e = EvaluateOverTravel(paper, 401);
  CHECK(e.minimum_fail_safe_margin > 0.0);
  CHECK(e.maximum_engaging_current < paper.limits.current_limit);
  CHECK(e.minimum_spring_force > 0.0);
  // The sweep's extremes equal a direct evaluation at the reported location.
  const auto at = EvaluateQuasiStaticAt(paper, OperatingVariable::motor_angle, e.motor_angle_at_minimum_margin);
  CHECK(at.fail_safe_margin == Approx(e.minimum_fail_safe_margin).epsilon(1e-14));
  // A preload so large that the spring alone closes the clutch is not fail-safe.
  auto strong = paper;
  strong.spring.preload = 20000.0;
  CHECK(EvaluateOverTravel(strong).minimum_fail_safe_margin < 0.0);
  // Without a spring the margin is the piston force itself.
  const auto none = EvaluateOverTravel(NamedParameterSet<double>("no-spring"));
  CHECK(none.minimum_fail_safe_margin > 0.0);
  // The printed Ks makes the spring pull (negative Fs) over most of the travel.
  CHECK(EvaluateOverTravel(NamedParameterSet<double>("paper-printed-ks")).minimum_spring_force < 0.0);
}

TEST_CASE("over the travel: the sweep's extremes are those of its points, over random designs", "[quasi_static][property]") {
  // Independent of IncludeInTravelExtremes: the same uniform motor-angle sweep evaluated point
  // by point here, its minima and maxima taken with std::min/max (the margin's over k >= 1).
  std::mt19937_64 rng(20261225);
  const int points = 41;
  for (int trial = 0; trial < 200; ++trial) {
    const ActuatorParams<double> p = testing::RandomParams(rng);
    TravelExtremes<double> e;
    try {
      e = EvaluateOverTravel(p, points);
    } catch (const std::exception&) {
      continue;  // a design the sweep cannot evaluate is refused, not summarised
    }
    const double end_angle = MotorAngleFromLeverTangent(p.lever, DeriveScrewParams(p.screw).travel_per_radian,
                                                        LeverTangentFromPistonTravel(p.lever, p.diaphragm.valid_travel_max));
    double margin = 1e300, current = -1e300, spring = 1e300, torque = -1e300;
    for (int k = 0; k < points; ++k) {
      const auto q = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, end_angle * double(k) / double(points - 1));
      if (k >= 1) margin = std::min(margin, q.fail_safe_margin);
      current = std::max(current, q.motor_current_engaging);
      spring = std::min(spring, q.spring_force);
      torque = std::max(torque, q.motor_torque_engaging);
    }
    INFO("trial " << trial);
    // The sweep reaches each point's position by its own route (the screw's derived lead, the
    // lever tangent): equal to rounding, not to the bit.
    CHECK(e.minimum_fail_safe_margin == Approx(margin).epsilon(1e-12).margin(1e-9));
    CHECK(e.maximum_engaging_current == Approx(current).epsilon(1e-12).margin(1e-9));
    CHECK(e.minimum_spring_force == Approx(spring).epsilon(1e-12).margin(1e-9));
    CHECK(e.maximum_engaging_torque == Approx(torque).epsilon(1e-12).margin(1e-9));
    const auto at_margin = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, e.motor_angle_at_minimum_margin);
    const auto at_current = EvaluateQuasiStaticAt(p, OperatingVariable::motor_angle, e.motor_angle_at_maximum_current);
    CHECK(at_margin.fail_safe_margin == Approx(margin).epsilon(1e-12).margin(1e-9));
    CHECK(at_current.motor_current_engaging == Approx(current).epsilon(1e-12).margin(1e-9));
  }
}

TEST_CASE("holding a given Fc: piston_force operating variable", "[quasi_static]") {
  const ActuatorParams<double> paper;
  const auto q = EvaluateQuasiStaticAt(paper, OperatingVariable::piston_force, 1270.0);
  CHECK(q.piston_force == Approx(1270.0).epsilon(1e-12));
  CHECK(q.motor_angle == Approx(36.0).epsilon(1e-4));
}

// DependsOnDiaphragmLaws decides which outputs are withheld outside the valid travel; here the
// dependence is found by evaluation instead: changing every diaphragm parameter at a fixed
// lever angle must leave each law-free output bit for bit and move each other output.
TEST_CASE("the outputs said to need the diaphragm's laws are exactly those that move with the diaphragm", "[quasi_static]") {
  // Over random spring and lever designs (doe_sizing's ranges) and lever angles whose travel
  // lies past both kiss points (lp >= 45 mm tan 0.04 = 1.8 mm), so that Fn > 0 in both.
  std::mt19937 random(25);
  const auto uniform = [&](double low, double high) { return std::uniform_real_distribution<double>(low, high)(random); };
  const std::vector<std::string> names = QuasiStaticOutputNames();
  for (int design = 0; design < 25; ++design) {
    ActuatorParams<double> base;
    base.spring.preload = uniform(2000.0, 5000.0);
    base.spring.stiffness = uniform(2.0e4, 1.5e5);
    base.lever.slider_arm = uniform(0.150, 0.210);
    base.lever.piston_arm = uniform(0.045, 0.075);
    base.lever.spring_pivot_distance = uniform(0.060, 0.090);
    base.lever.spring_attachment_arm = uniform(0.020, 0.040);
    REQUIRE_NOTHROW(Validate(base));
    ActuatorParams<double> other = base;
    for (auto& c : other.diaphragm.piston_force_coefficients) c *= uniform(1.1, 1.5);
    other.diaphragm.piston_force_coefficients[0] = 5.0;
    other.diaphragm.normal_force_stiffness *= uniform(1.1, 1.3);
    other.diaphragm.kiss_point *= 0.8;
    other.diaphragm.normal_force_curvature *= uniform(1.2, 2.0);
    other.diaphragm.gate_gain *= 0.7;
    REQUIRE_NOTHROW(Validate(other));
    const double lever_angle = uniform(0.04, 0.13);
    auto a = EvaluateQuasiStaticAt(base, OperatingVariable::lever_angle, lever_angle);
    auto b = EvaluateQuasiStaticAt(other, OperatingVariable::lever_angle, lever_angle);
    std::vector<double> values_a, values_b;
    VisitOutputs(a, [&](const char*, double& x) { values_a.push_back(x); });
    VisitOutputs(b, [&](const char*, double& x) { values_b.push_back(x); });
    for (std::size_t k = 0; k < names.size(); ++k) {
      INFO("design " << design << ", " << names[k] << " at theta = " << lever_angle << ": " << values_a[k] << " and "
                     << values_b[k]);
      CHECK(DependsOnDiaphragmLaws(names[k]) == (values_a[k] != values_b[k]));
    }
  }
}

TEST_CASE("the valid travel: its ends are inside to the inverses' slack, and a negative travel is outside", "[quasi_static]") {
  const DiaphragmParams<double> d;
  CHECK(WithinValidTravel(d, 0.0));
  CHECK(WithinValidTravel(d, d.valid_travel_max));
  CHECK(WithinValidTravel(d, d.valid_travel_max * (1.0 + 0.5 * kValidTravelSlack)));
  CHECK_FALSE(WithinValidTravel(d, d.valid_travel_max * (1.0 + 2.0 * kValidTravelSlack)));
  CHECK_FALSE(WithinValidTravel(d, -1e-12));
  CHECK_FALSE(WithinValidTravel(d, std::nan("")));
  CHECK(OutsideValidTravelText(d, 0.0125) == "piston travel 12.5 mm is outside the diaphragm's valid travel [0, 10] mm, where the laws (15), (16) hold");
}

}  // namespace model_quasi_static_test
