// Property-based tests (RapidCheck): physical laws of the model checked over random designs
// drawn from every parameter's full allowed range (the FieldInfo bounds of VisitFields, so
// a new parameter is drawn without a change here). docs/testing.md, "Property-based
// tests", says how a design is drawn and shrunk, how many run, and how to rerun a seed.
//
// Expected values never come from the code under test: the reference below is written
// from the equations of docs/model.md (the lever, spring and diaphragm laws, the
// equilibrium (33), and the screw torque from the force balances (4)-(5) with friction a
// contact force of magnitude mu |Fbs| opposing the sliding), not from model/*.hpp.
#include <catch2/catch.hpp>
#include <rapidcheck.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <ceres/jet.h>

#include "model/actuator_dynamics.hpp"
#include "model/quasi_static.hpp"
#include "tests/support/model_test_support.hpp"
#include "tests/support/quasi_static_through_angle.hpp"

namespace model_property_test {  // each test file in its own namespace (unity batches)

using namespace clutchopt;

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// ---------------------------------------------------------------------------------------
// Running a property: the seed and the number of designs are set here, so that ctest and a
// hand run of the executable run the same designs; RC_PARAMS (RapidCheck's own syntax,
// e.g. RC_PARAMS="seed=7 max_success=100000") overrides any of them.

/// The seed every property runs with unless RC_PARAMS gives one.
constexpr std::uint64_t kDefaultSeed = 20261224;
/// Designs per quasi-static property (the floor).
constexpr int kQuasiStaticDesigns = 10000;

template <class Testable>
void CheckProperty(const std::string& name, int designs, Testable&& testable) {
  rc::detail::Configuration defaults;
  defaults.testParams.seed = kDefaultSeed;
  defaults.testParams.maxSuccess = designs;
  defaults.testParams.maxDiscardRatio = 20;
  const char* environment = std::getenv("RC_PARAMS");
  const rc::detail::Configuration config =
      environment ? rc::detail::configFromString(environment, defaults) : defaults;
  rc::detail::TestMetadata metadata;
  metadata.id = name;
  metadata.description = name;
  const rc::detail::TestResult result =
      rc::detail::checkTestable(std::forward<Testable>(testable), metadata, config.testParams);
  std::ostringstream message;
  rc::detail::printResultMessage(result, message);
  message << "\nproperty: " << name << "\nseed = " << config.testParams.seed
          << ", max_success = " << config.testParams.maxSuccess << " (rerun: RC_PARAMS=\"seed="
          << config.testParams.seed << " max_success=" << config.testParams.maxSuccess << "\" "
          << "build-test/tests/model_property_tests '" << Catch::getResultCapture().getCurrentTestName() << "')";
  if (rc::detail::SuccessResult success; result.match(success)) {
    INFO(message.str());
    CHECK(success.numSuccess == config.testParams.maxSuccess);
    std::cout << message.str() << "\n";
  } else {
    INFO(message.str());
    FAIL();
  }
}

// ---------------------------------------------------------------------------------------
// Drawing a design from the field list.

double Unit(rc::Random& random) { return double(random.next() >> 11) * 0x1.0p-53; }  // [0, 1)

/// One value in [lower, upper] of a field: 7 % the lower bound, 7 % the upper bound, 6 % the
/// default (Table 3), 45 % uniform over the range, 35 % log-uniform over its decades (12
/// decades below the upper bound when the range reaches 0; either sign for a range around 0).
double DrawValue(rc::Random& random, const FieldInfo& info, double default_value) {
  const double lower = info.lower, upper = info.upper;
  const std::uint64_t mode = random.next() % 100;
  if (mode < 7) return lower;
  if (mode < 14) return upper;
  if (mode < 20) return default_value;
  const double u = Unit(random);
  if (mode < 65) return std::min(upper, lower + (upper - lower) * u);
  if (lower > 0.0) return upper / lower > 100.0 ? std::clamp(lower * std::pow(upper / lower, u), lower, upper)
                                                : lower + (upper - lower) * u;
  const double top = std::max(std::abs(lower), std::abs(upper));
  const double magnitude = top * std::pow(10.0, -12.0 * u);
  const double sign = (lower < 0.0 && (upper <= 0.0 || random.next() % 2 == 0)) ? -1.0 : 1.0;
  return std::clamp(sign * magnitude, lower, upper);
}

/// Pointers to every scalar field of the params with its full name and FieldInfo.
struct FieldSlot {
  std::string name;
  FieldInfo info;
  double* value;
};

template <class Params>
std::vector<FieldSlot> Slots(Params& p) {
  std::vector<FieldSlot> slots;
  VisitFields(p, [&](const char* group, double& x, const FieldInfo& info) {
    slots.push_back({std::string(group) + "." + info.name, info, &x});
  });
  return slots;
}

/// Shrink candidates of one value towards its target (the default): the target, then half,
/// a quarter, an eighth of the way there, as long as the step exceeds 1e-12 of the field's
/// range `scale` (so that shrinking does not wander into subnormal numbers).
std::vector<double> TowardsTarget(double value, double target, double scale = 1.0) {
  std::vector<double> out;
  if (value == target) return out;
  out.push_back(target);
  double step = (target - value) / 2.0;
  for (int k = 0; k < 3 && std::abs(step) > 1e-12 * scale; ++k, step /= 2.0)
    if (value + step != value) out.push_back(value + step);
  return out;
}

/// A design and an operating point: lp = travel_fraction · diaphragm.valid_travel_max.
struct QuasiStaticCase {
  ActuatorParams<double> params;
  double travel_fraction{0.5};
  double piston_travel() const { return travel_fraction * params.diaphragm.valid_travel_max; }
};

/// Makes the cross-field checks of Validate hold by construction (swap or redraw inside the
/// allowed set), and sometimes draws a screw near self-locking.
void MakeConsistent(rc::Random& random, ActuatorParams<double>& p) {
  auto& lever = p.lever;
  if (lever.spring_attachment_arm > lever.spring_pivot_distance)
    std::swap(lever.spring_attachment_arm, lever.spring_pivot_distance);
  if (lever.spring_attachment_arm >= lever.spring_pivot_distance) {  // equal: l0 = l2 (1 - u) or l2 raised
    if (lever.spring_pivot_distance > 2e-4)
      lever.spring_attachment_arm = std::max(1e-4, lever.spring_pivot_distance * (1.0 - 0.999 * Unit(random) - 1e-3));
    else
      lever.spring_pivot_distance = 2e-4 + Unit(random) * 0.9;
  }
  auto& screw = p.screw;
  if (screw.kinetic_friction > screw.static_friction) std::swap(screw.kinetic_friction, screw.static_friction);
  if (random.next() % 10 == 0) {
    // Near self-locking: mu_sk tan(alpha_b) = 1 - eps, eps log-uniform in [1e-12, 0.1].
    screw.lead_angle = 0.8 + 0.4 * Unit(random);
    const double eps = std::pow(10.0, -12.0 + 11.0 * Unit(random));
    screw.static_friction = (1.0 - eps) / std::tan(screw.lead_angle);
    screw.kinetic_friction = random.next() % 2 ? screw.static_friction : screw.static_friction * Unit(random);
  } else if (screw.static_friction * std::tan(screw.lead_angle) >= 1.0) {
    const double top = std::min(1.2, std::atan(1.0 / screw.static_friction));
    screw.lead_angle = std::max(1e-6, top * (1.0 - 1e-9) * (1.0 - Unit(random)));
  }
  auto& diaphragm = p.diaphragm;
  if (diaphragm.kiss_point >= diaphragm.valid_travel_max)
    diaphragm.kiss_point = std::min(0.05, diaphragm.valid_travel_max) * Unit(random);
}

bool IsValid(const ActuatorParams<double>& p) {
  try {
    Validate(p);
    return true;
  } catch (const ValidationError&) {
    return false;
  }
}

QuasiStaticCase DrawQuasiStaticCase(rc::Random random) {
  QuasiStaticCase c;
  const ActuatorParams<double> defaults;
  auto default_slots = Slots(const_cast<ActuatorParams<double>&>(defaults));
  auto slots = Slots(c.params);
  for (std::size_t k = 0; k < slots.size(); ++k) *slots[k].value = DrawValue(random, slots[k].info, *default_slots[k].value);
  c.params.piston_arm_model = random.next() % 2 ? PistonArmModel::virtual_work : PistonArmModel::as_printed;
  MakeConsistent(random, c.params);
  const std::uint64_t where = random.next() % 100;
  if (where < 5) {
    c.travel_fraction = 0.0;  // the open end of the travel
  } else if (where < 10) {
    c.travel_fraction = 1.0;  // the end of the valid travel
  } else if (where < 15) {
    c.travel_fraction = c.params.diaphragm.kiss_point / c.params.diaphragm.valid_travel_max;  // the kiss point
  } else {
    c.travel_fraction = Unit(random);
  }
  return c;
}

/// Shrinks: each field towards its default, the piston arm model to as-printed, the
/// operating point towards mid-travel.
rc::Seq<QuasiStaticCase> ShrinkQuasiStaticCase(const QuasiStaticCase& c) {
  std::vector<QuasiStaticCase> out;
  if (c.params.piston_arm_model != PistonArmModel::as_printed) {
    out.push_back(c);
    out.back().params.piston_arm_model = PistonArmModel::as_printed;
  }
  const ActuatorParams<double> defaults;
  const std::vector<double> targets = PackValues(defaults);
  const std::vector<double> values = PackValues(c.params);
  auto copy = c.params;
  const auto slots = Slots(copy);
  for (std::size_t k = 0; k < values.size(); ++k) {
    for (double candidate : TowardsTarget(values[k], targets[k], slots[k].info.upper - slots[k].info.lower)) {
      QuasiStaticCase s = c;
      *Slots(s.params)[k].value = candidate;
      out.push_back(s);
    }
  }
  for (double candidate : TowardsTarget(c.travel_fraction, 0.5)) {
    QuasiStaticCase s = c;
    s.travel_fraction = candidate;
    out.push_back(s);
  }
  return rc::seq::fromContainer(std::move(out));
}

/// The design, as --set assignments of the fields that differ from the defaults.
void ShowParams(const ActuatorParams<double>& params, std::ostream& os) {
  auto p = params;
  const ActuatorParams<double> defaults;
  const std::vector<double> targets = PackValues(defaults);
  std::size_t k = 0, same = 0;
  char buffer[64];
  os << "  piston_arm_model = " << PistonArmModelName(p.piston_arm_model) << "\n";
  VisitFields(p, [&](const char* group, double& x, const FieldInfo& info) {
    if (x != targets[k]) {
      std::snprintf(buffer, sizeof buffer, "%.17g", x);
      os << "  --set " << group << "." << info.name << "=" << buffer << "\n";
    } else {
      ++same;
    }
    ++k;
  });
  os << "  (the other " << same << " fields at their defaults, Table 3)\n";
}

void showValue(const QuasiStaticCase& c, std::ostream& os) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.17g", c.piston_travel());
  os << "design:\n";
  ShowParams(c.params, os);
  os << "  at piston_travel_m=" << buffer << " (fraction " << c.travel_fraction << " of the valid travel)";
}

rc::Gen<QuasiStaticCase> QuasiStaticCases() {
  return rc::Gen<QuasiStaticCase>([](const rc::Random& random, int) {
    return rc::shrinkable::shrinkRecur(DrawQuasiStaticCase(random), &ShrinkQuasiStaticCase);
  });
}

// ---------------------------------------------------------------------------------------
// The independent reference, from docs/model.md.

/// Screw torque Tmo [N·m] from the force balances (4)-(5) with Fa = Tmo / rm (3):
///   Fa = Fbs sin ab + FfB cos ab,   Fm = Fbs cos ab − FfB sin ab,
/// friction a contact force FfB = mu |Fbs| s that opposes the sliding s (+1: the slider
/// moves forward). Solved for Fbs by trying both signs of the normal force.
double TorqueFromBalances(double rm, double lead_angle, double mu, double slider_force, double sliding) {
  if (slider_force == 0.0) return 0.0;
  const double c = std::cos(lead_angle), s = std::sin(lead_angle);
  for (const double h : {+1.0, -1.0}) {  // hypothesis sign(Fbs) = h, so |Fbs| = h Fbs
    const double normal = slider_force / (c - mu * h * sliding * s);
    if ((normal > 0.0 ? 1.0 : -1.0) != h) continue;
    const double friction = mu * h * normal * sliding;
    return rm * (normal * s + friction * c);
  }
  throw std::logic_error("TorqueFromBalances: no consistent sign of the normal force");
}

/// Every reference quantity at piston travel lp [m], with the magnitudes of the terms that
/// are summed (for tolerances: a difference of large terms keeps their rounding).
struct Reference {
  double lever_angle, motor_angle, piston_travel;
  double piston_force, piston_force_magnitude, piston_stiffness, piston_stiffness_magnitude;
  double spring_length, spring_length_magnitude, extension, extension_relative_rounding, spring_force, spring_force_magnitude, sin_alpha, spring_moment;
  double spring_energy, spring_energy_magnitude;
  double arm, aiding_force, aiding_force_magnitude;
  double slider_force, slider_force_magnitude;    // Fm from (33)
  double transmission;                            // J = dθ/dθm
  double torque_engaging, torque_releasing, torque_frictionless, torque_holding;
  double torque_magnitude;                        // rm |Fm terms| max|G|
  double torque_relative_tolerance;               // 1e-9 + the screw's conditioning near self-locking
  double slider_force_no_spring, torque_engaging_no_spring, torque_no_spring_magnitude;
};

/// floor_weight: the absolute rounding floors enter the magnitudes multiplied by it, so that
/// a tolerance of magnitude / floor_weight covers them (1e9 for the 1e-9 comparisons; the
/// gradient check's noise term is 1e-13 · magnitude / h, so it asks for 1e13).
Reference ReferenceAt(const ActuatorParams<double>& p, double lp, double floor_weight = 1e9) {
  Reference r{};
  const auto& lever = p.lever;
  const double l = lever.slider_arm, l1 = lever.piston_arm, l2 = lever.spring_pivot_distance,
               l0 = lever.spring_attachment_arm;
  const double k = p.screw.acting_radius * std::tan(p.screw.lead_angle);  // slider travel per radian
  r.piston_travel = lp;
  r.lever_angle = std::atan(lp / l1);                 // (17) lp = l1 tan θ
  r.motor_angle = (lp / l1) * l / k;                  // (14) tan θ = k θm / l
  const double cos_theta = std::cos(r.lever_angle), sin_theta = std::sin(r.lever_angle);
  // (15): Fc = Σ c_k (lp / 1 mm)^k as a power sum (the model uses Horner).
  const double x = lp / 1e-3;
  double power = 1.0;
  for (std::size_t n = 0; n < p.diaphragm.piston_force_coefficients.size(); ++n) {
    const double c = p.diaphragm.piston_force_coefficients[n];
    r.piston_force += c * power;
    r.piston_force_magnitude += std::abs(c * power);
    if (n > 0) {
      const double term = double(n) * c * std::pow(x, double(n - 1)) / 1e-3;
      r.piston_stiffness += term;
      r.piston_stiffness_magnitude += std::abs(term);
    }
    power *= x;
  }
  // (11)-(13), law of cosines.
  r.spring_length = std::sqrt(l2 * l2 + l0 * l0 - 2.0 * l2 * l0 * cos_theta);
  r.extension = r.spring_length - (l2 - l0);
  r.spring_force = p.spring.preload - p.spring.stiffness * r.extension;
  // |Fp| + |Ks Δ|, plus the absolute rounding of Δ = ls − (l2 − l0), scaled so that the 1e-9
  // of the tolerances below covers it (… / 1e-9): a few ulp of l2 + l0 (whatever the formula:
  // (35) forms it as l2 (r0 − 1 + s)), and the law of cosines' own conditioning, a relative
  // error of ls of 8 eps (l2 + l0)² / ls² (large where l0 ≈ l2 and θ ≈ 0: ls ≪ l2).
  const double length_relative = 8.0 * kEpsilon * (l2 + l0) * (l2 + l0) / (r.spring_length * r.spring_length);
  const double extension_rounding = (32.0 * kEpsilon * (l2 + l0) + r.spring_length * length_relative) * floor_weight;
  const double sine_factor = 1.0 + length_relative * floor_weight;  // sin α = l0 sin θ / ls carries it too
  r.spring_length_magnitude = r.spring_length * sine_factor;
  r.extension_relative_rounding = extension_rounding / floor_weight / std::max(std::abs(r.extension), 1e-300);
  r.spring_force_magnitude = std::abs(p.spring.preload) + std::abs(p.spring.stiffness * r.extension) +
                             std::abs(p.spring.stiffness) * extension_rounding;
  r.sin_alpha = l0 * sin_theta / r.spring_length;
  r.spring_moment = r.spring_force * l2 * r.sin_alpha;
  r.spring_energy = -p.spring.preload * r.extension + 0.5 * p.spring.stiffness * r.extension * r.extension;
  r.spring_energy_magnitude =
      (std::abs(p.spring.preload) + p.spring.stiffness * (std::abs(r.extension) + extension_rounding / floor_weight)) *
      (std::abs(r.extension) + extension_rounding);
  r.spring_force_magnitude *= sine_factor;  // every use below multiplies it by sin α
  // Piston arm: l1 as printed, l1 / cos²θ by virtual work; Fseq = moment / arm.
  r.arm = p.piston_arm_model == PistonArmModel::virtual_work ? l1 / (cos_theta * cos_theta) : l1;
  r.aiding_force = r.spring_moment / r.arm;
  r.aiding_force_magnitude = r.spring_force_magnitude * l2 * r.sin_alpha / r.arm;
  // (33) generalised to the arm a: Fc a = Fm l / cos²θ + Fs l2 sin α.
  const double reduction = cos_theta * cos_theta / l;
  r.slider_force = (r.piston_force * r.arm - r.spring_moment) * reduction;
  r.slider_force_magnitude = (r.piston_force_magnitude * r.arm + r.spring_force_magnitude * l2 * r.sin_alpha) * reduction;
  r.transmission = k / l * cos_theta * cos_theta;
  const double rm = p.screw.acting_radius, ab = p.screw.lead_angle, mu = p.screw.kinetic_friction,
               mus = p.screw.static_friction;
  const double sign_fm = r.slider_force > 0.0 ? 1.0 : (r.slider_force < 0.0 ? -1.0 : 0.0);
  r.torque_engaging = TorqueFromBalances(rm, ab, mu, r.slider_force, +1.0);
  r.torque_releasing = TorqueFromBalances(rm, ab, mu, r.slider_force, -1.0);
  r.torque_frictionless = TorqueFromBalances(rm, ab, 0.0, r.slider_force, +1.0);
  // Holding: at the edge of slipping the way the load pushes (−sign Fm), with mu_sk.
  r.torque_holding = TorqueFromBalances(rm, ab, mus, r.slider_force, -sign_fm);
  const double largest_ratio = (std::sin(ab) + mus * std::cos(ab)) / (std::cos(ab) - mus * std::sin(ab));
  r.torque_magnitude = rm * r.slider_force_magnitude * largest_ratio;
  // tan(ab + atan mu) has a relative condition ~ 1 / cos(ab + atan mu): near self-locking
  // no double implementation agrees to 1e-9 (docs/testing.md).
  const double lock_margin = std::cos(ab) - mus * std::sin(ab);
  r.torque_relative_tolerance = 1e-9 + 32.0 * kEpsilon / lock_margin;
  r.slider_force_no_spring = r.piston_force * r.arm * reduction;
  r.torque_engaging_no_spring = TorqueFromBalances(rm, ab, mu, r.slider_force_no_spring, +1.0);
  r.torque_no_spring_magnitude = rm * r.piston_force_magnitude * r.arm * reduction * largest_ratio;
  return r;
}

/// (16) without overflow: Fn = a1 [x − (1 − e^(−a3 x)) / a3] · (½ tanh(g x) + ½), x = lp − a2,
/// with the gate written as 1 / (1 + e^(−2 g x)) and the product formed in logarithms where
/// the shape's exponential would overflow. Returns {value, magnitude of the summed terms}.
std::pair<double, double> NormalForceReference(const DiaphragmParams<double>& d, double lp) {
  const double x = lp - d.kiss_point, a1 = d.normal_force_stiffness, a3 = d.normal_force_curvature, g = d.gate_gain;
  const double log_gate = x >= 0.0 ? -std::log1p(std::exp(-2.0 * g * x)) : 2.0 * g * x - std::log1p(std::exp(2.0 * g * x));
  const double y = -a3 * x;  // the shape is (e^y − 1 − y) / a3 + 0 ... written as x − (1 − e^y) / a3
  double shape, magnitude;
  if (y > 700.0) {  // e^y overflows: log of the shape ≈ y − log a3 + log(1 − (1 + y) e^−y)
    const double log_value = std::log(a1) + y - std::log(a3) + std::log1p(-(1.0 + y) * std::exp(-y)) + log_gate;
    const double value = std::exp(log_value);
    return {value, value};
  }
  if (std::abs(y) < 1e-3) {
    shape = (y * y / 2.0 + y * y * y / 6.0 + y * y * y * y / 24.0) / a3;  // x − (1 − e^y)/a3 = (e^y − 1 − y)/a3
  } else {
    shape = (std::expm1(y) - y) / a3;
  }
  magnitude = std::abs(x) + std::abs(std::expm1(y)) / a3;
  const double gate = std::exp(log_gate);
  return {a1 * shape * gate, a1 * magnitude * gate};
}

/// Equal within the tolerance; differences below 1e-300 (subnormal rounding) never count.
bool Near(double actual, double expected, double tolerance) {
  return std::abs(actual - expected) <= tolerance + 1e-300;
}

#define PROPERTY_NEAR(actual, expected, tolerance)                                                              \
  do {                                                                                                          \
    const double property_actual = (actual), property_expected = (expected), property_tolerance = (tolerance); \
    if (!Near(property_actual, property_expected, property_tolerance)) {                                        \
      RC_LOG() << #actual << " = " << property_actual << ", expected " << property_expected << " (difference " \
               << property_actual - property_expected << ", tolerance " << property_tolerance << ")\n";         \
      RC_FAIL(#actual " differs from the reference");                                                           \
    }                                                                                                           \
  } while (false)

void LogReference(const Reference& r) {
  RC_LOG() << "reference: Fc = " << r.piston_force << " N, Fseq = " << r.aiding_force << " N, Fm = " << r.slider_force
           << " N, Tmo engaging / releasing / frictionless = " << r.torque_engaging << " / " << r.torque_releasing
           << " / " << r.torque_frictionless << " N*m\n";
}

QuasiStaticPoint<double> ModelAt(const QuasiStaticCase& c) {
  return EvaluateQuasiStaticAt(c.params, OperatingVariable::piston_travel, c.piston_travel());
}

// ---------------------------------------------------------------------------------------
// Properties of the quasi-static model.

TEST_CASE("property: quasi-static outputs equal an independent implementation of docs/model.md", "[property]") {
  CheckProperty("quasi-static = reference", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const Reference r = ReferenceAt(c.params, c.piston_travel());
    const QuasiStaticPoint<double> q = ModelAt(c);
    RC_TAG(r.slider_force < 0.0 ? "Fm < 0" : (r.slider_force > 0.0 ? "Fm > 0" : "Fm = 0"));
    LogReference(r);
    const double angle_tolerance = 8.0 * kEpsilon;
    PROPERTY_NEAR(q.lever_angle, r.lever_angle, angle_tolerance * std::abs(r.lever_angle));
    PROPERTY_NEAR(q.motor_angle, r.motor_angle, 1e-12 * std::abs(r.motor_angle));
    PROPERTY_NEAR(q.piston_travel, r.piston_travel, 1e-12 * std::abs(r.piston_travel));
    // (12) is ill-conditioned where l0 ≈ l2 and θ ≈ 0 (ls ≪ l2): the model's cos θ from
    // tan θ (T1) and the reference's cos(atan(lp / l1)) may differ by an ulp, which ls
    // carries times 8 (l2 + l0)² / ls² (the reference's spring_length_magnitude).
    PROPERTY_NEAR(q.spring_length, r.spring_length, 1e-12 * r.spring_length + 1e-9 * (r.spring_length_magnitude - r.spring_length));
    PROPERTY_NEAR(q.spring_force, r.spring_force, 1e-9 * r.spring_force_magnitude);
    PROPERTY_NEAR(q.spring_moment, r.spring_moment, 1e-9 * r.spring_force_magnitude * c.params.lever.spring_pivot_distance * r.sin_alpha);
    PROPERTY_NEAR(q.spring_energy, r.spring_energy, 1e-9 * r.spring_energy_magnitude);
    PROPERTY_NEAR(q.aiding_force, r.aiding_force, 1e-9 * r.aiding_force_magnitude);
    PROPERTY_NEAR(q.piston_force, r.piston_force, 1e-9 * r.piston_force_magnitude);
    PROPERTY_NEAR(q.piston_stiffness, r.piston_stiffness, 1e-9 * r.piston_stiffness_magnitude);
    PROPERTY_NEAR(q.slider_force, r.slider_force, 1e-9 * r.slider_force_magnitude);
    PROPERTY_NEAR(q.fail_safe_margin, r.piston_force - r.aiding_force, 1e-9 * (r.piston_force_magnitude + r.aiding_force_magnitude));
    const double torque_tolerance = r.torque_relative_tolerance * r.torque_magnitude;
    PROPERTY_NEAR(q.motor_torque_engaging, r.torque_engaging, torque_tolerance);
    PROPERTY_NEAR(q.motor_torque_releasing, r.torque_releasing, torque_tolerance);
    PROPERTY_NEAR(q.motor_torque_frictionless, r.torque_frictionless, torque_tolerance);
    PROPERTY_NEAR(q.motor_torque_holding, r.torque_holding, torque_tolerance);
    const double km = c.params.motor.torque_constant;
    PROPERTY_NEAR(q.motor_current_engaging, r.torque_engaging / km, torque_tolerance / km);
    PROPERTY_NEAR(q.motor_current_releasing, r.torque_releasing / km, torque_tolerance / km);
    PROPERTY_NEAR(q.motor_current_frictionless, r.torque_frictionless / km, torque_tolerance / km);
    PROPERTY_NEAR(q.motor_current_holding, r.torque_holding / km, torque_tolerance / km);
    PROPERTY_NEAR(q.current_margin, c.params.limits.current_limit - r.torque_engaging / km,
                  1e-12 * c.params.limits.current_limit + torque_tolerance / km);
    const double no_spring_tolerance = r.torque_relative_tolerance * r.torque_no_spring_magnitude;
    PROPERTY_NEAR(q.motor_torque_engaging_no_spring, r.torque_engaging_no_spring, no_spring_tolerance);
    PROPERTY_NEAR(q.motor_current_engaging_no_spring, r.torque_engaging_no_spring / km, no_spring_tolerance / km);
    if (r.piston_force != 0.0 && std::abs(r.piston_force) > 1e-6 * r.piston_force_magnitude) {
      const double saving = r.aiding_force / r.piston_force;
      PROPERTY_NEAR(q.torque_saving, saving,
                    1e-9 * (r.aiding_force_magnitude / std::abs(r.piston_force)) * (1.0 + r.piston_force_magnitude / std::abs(r.piston_force)));
    }
  });
}

TEST_CASE("property: the clamp force equals (16) up to the rounding of its cancellation", "[property][normal_force]") {
  // (16) as written forms x − (1 − e^(−a3 x)) / a3, two terms that cancel for a3 |x| ≪ 1:
  // rounding 1 − e^(−a3 x) leaves an absolute error of the order of eps a1 gate / a3 (2e-2 N
  // at a1 = 1e8 N/m, a3 = 1e-6 /m, the ranges' extremes), however small Fn is.
  CheckProperty("normal force = (16)", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const auto& d = c.params.diaphragm;
    const auto [expected, magnitude] = NormalForceReference(d, c.piston_travel());
    const double fn = NormalForce(d, c.piston_travel());
    RC_TAG(c.piston_travel() < d.kiss_point ? "before the kiss point" : "past the kiss point");
    RC_LOG() << "reference Fn = " << expected << " N, model " << fn << " N\n";
    RC_PRE(std::isfinite(expected) && !std::isnan(fn));  // NaN / overflow: the finite-outputs property
    // Rounding of (16) as written: the shape's cancellation (a few eps a1 gate / a3) and the
    // gate's ½ tanh + ½ (absolute eps, so relative eps / gate far before the kiss point).
    const double gate = 0.5 * std::tanh(d.gate_gain * (c.piston_travel() - d.kiss_point)) + 0.5;
    const double shape = magnitude / (d.normal_force_stiffness * std::max(gate, 1e-300));  // |x| + |1 − e^(−a3 x)| / a3
    PROPERTY_NEAR(fn, expected,
                  1e-9 * magnitude + 8.0 * kEpsilon * d.normal_force_stiffness * (gate / d.normal_force_curvature + shape));
  });
}

TEST_CASE("property: before the kiss point the clamp force stays below its bound where a3 < 2 g", "[property][normal_force]") {
  // docs/model.md: for x = lp − a2 < 0, Fn = a1 (e^y − 1 − y)/a3 · 1/(1 + e^(2 g |x|)), y = a3 |x|,
  // so Fn ≤ a1 a3 x² e^((a3 − 2 g)|x|) / 2 ≤ 2 a1 a3 e^−2 / (2 g − a3)² where a3 < 2 g; past the
  // kiss point Fn is non-decreasing in lp. Where a3 ≥ 2 g, (16) grows without bound before the
  // kiss point (not tested: the law does not hold there).
  CheckProperty("normal force before the kiss point", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const auto& d = c.params.diaphragm;
    const double lp = c.piston_travel(), x = lp - d.kiss_point;
    const double fn = NormalForce(d, lp);
    RC_PRE(!std::isnan(fn));
    if (x < 0.0) {
      RC_PRE(d.normal_force_curvature < 2.0 * d.gate_gain);
      const double gap = 2.0 * d.gate_gain - d.normal_force_curvature;
      const double bound = 2.0 * d.normal_force_stiffness * d.normal_force_curvature * std::exp(-2.0) / (gap * gap);
      RC_LOG() << "Fn = " << fn << " N before the kiss point, bound " << bound << " N\n";
      const double rounding = 8.0 * kEpsilon * d.normal_force_stiffness / d.normal_force_curvature;  // see above
      RC_ASSERT(fn >= -rounding);
      RC_ASSERT(fn <= bound * (1.0 + 1e-9) + rounding);
    } else {
      const double lp2 = lp + (d.valid_travel_max - lp) * *rc::gen::inRange(1, 1000) / 1000.0;
      const double fn2 = NormalForce(d, lp2);
      RC_LOG() << "Fn(" << lp << ") = " << fn << " N, Fn(" << lp2 << ") = " << fn2 << " N\n";
      RC_ASSERT(fn2 >= fn - 8.0 * kEpsilon * d.normal_force_stiffness * (lp2 + 1.0 / d.normal_force_curvature));
    }
  });
}

TEST_CASE("property: every quasi-static output is finite wherever the laws are", "[property][finite]") {
  // Over the valid travel every law's value is finite (Validate refuses a3 ≥ 2 g, where
  // (16) grows like e^((a3 − 2 g)|x|) before the kiss point; the check of the law's own
  // value stays for designs drawn without it). Before 2026-12-24 NormalForce gave NaN
  // before the kiss point where e^(−a3 x) overflowed while the gate rounded to 0 (inf · 0;
  // a3 = 1e6 /m, g = 1e8 /m, lp = 0, where (16) is 0): this property found it.
  CheckProperty("finite outputs", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    QuasiStaticPoint<double> q = ModelAt(c);
    const double fn_true = NormalForceReference(c.params.diaphragm, c.piston_travel()).first;
    VisitOutputs(q, [&](const char* name, double& value) {
      const bool law_finite = std::string(name) != "normal_force_N" || std::isfinite(fn_true);
      if ((law_finite && !std::isfinite(value)) || std::isnan(value)) {
        RC_LOG() << name << " = " << value << " (the law's value: "
                 << (std::string(name) == "normal_force_N" ? fn_true : 0.0) << ")\n";
        RC_FAIL(std::string(name) + " is not finite");
      }
    });
  });
}

/// Gauss-Legendre nodes and weights on [-1, 1], 8 points.
constexpr std::array<double, 8> kGaussNodes{-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                            -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                            0.7966664774136267,  0.9602898564975363};
constexpr std::array<double, 8> kGaussWeights{0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                              0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                              0.2223810344533745, 0.1012285362903763};

/// Adaptive Gauss-Legendre (8 points, halving until two halves agree with the whole to
/// 1e-12 of the magnitude) of a vector-valued integrand; returns the integrals and the sum
/// of the leaves' error estimates.
template <std::size_t N, class F>
std::pair<std::array<double, N>, double> Integrate(F&& f, double a, double b, double magnitude, int depth = 0) {
  auto rule = [&](double lo, double hi) {
    std::array<double, N> sum{};
    const double half = 0.5 * (hi - lo), middle = 0.5 * (hi + lo);
    for (std::size_t n = 0; n < kGaussNodes.size(); ++n) {
      const std::array<double, N> v = f(middle + half * kGaussNodes[n]);
      for (std::size_t k = 0; k < N; ++k) sum[k] += half * kGaussWeights[n] * v[k];
    }
    return sum;
  };
  const double mid = 0.5 * (a + b);
  const std::array<double, N> whole = rule(a, b), left = rule(a, mid), right = rule(mid, b);
  double error = 0.0;
  std::array<double, N> halves{};
  for (std::size_t k = 0; k < N; ++k) {
    halves[k] = left[k] + right[k];
    error = std::max(error, std::abs(halves[k] - whole[k]));
  }
  if (error <= 1e-12 * magnitude || depth >= 14) return {halves, error};
  auto [l, el] = Integrate<N>(f, a, mid, magnitude, depth + 1);
  auto [r, er] = Integrate<N>(f, mid, b, magnitude, depth + 1);
  for (std::size_t k = 0; k < N; ++k) l[k] += r[k];
  return {l, el + er};
}

TEST_CASE("property: friction never produces energy - the screw efficiency in each direction is in [0 1]",
          "[property][energy]") {
  CheckProperty("friction dissipates", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const QuasiStaticPoint<double> q = ModelAt(c);
    const Reference r = ReferenceAt(c.params, c.piston_travel());
    LogReference(r);
    RC_TAG(r.slider_force < 0.0 ? "Fm < 0" : "Fm >= 0");
    const double rounding = r.torque_relative_tolerance * r.torque_magnitude;
    // Power per unit motor speed: the motor puts in Tmo, the slider takes Tmo_frictionless
    // (= Fm k); moving forward the screw dissipates Tmo_e − Tmo_f, moving back Tmo_f − Tmo_r.
    RC_LOG() << "model: engaging " << q.motor_torque_engaging << ", frictionless " << q.motor_torque_frictionless
             << ", releasing " << q.motor_torque_releasing << " N*m\n";
    RC_ASSERT(q.motor_torque_engaging - q.motor_torque_frictionless >= -rounding);
    RC_ASSERT(q.motor_torque_frictionless - q.motor_torque_releasing >= -rounding);
    // Efficiency of each direction of motion: delivered power / supplied power; 0 when both
    // sides supply power (nothing is delivered: the load cannot drive the screw).
    auto efficiency = [](double motor_power, double slider_power) {
      // motor_power = Tmo ω (into the screw), slider_power = Fm k ω (out of the screw).
      if (motor_power > 0.0 && slider_power > 0.0) return slider_power / motor_power;  // the motor drives
      if (motor_power < 0.0 && slider_power < 0.0) return motor_power / slider_power;  // the load drives
      return 0.0;
    };
    const double slack = rounding / std::max(std::abs(q.motor_torque_frictionless), 1e-300);
    const double forward = efficiency(q.motor_torque_engaging, q.motor_torque_frictionless);
    const double backward = efficiency(-q.motor_torque_releasing, -q.motor_torque_frictionless);
    RC_LOG() << "efficiency forward " << forward << ", backward " << backward << "\n";
    RC_ASSERT(forward >= 0.0);
    RC_ASSERT(forward <= 1.0 + slack);
    RC_ASSERT(backward >= 0.0);
    RC_ASSERT(backward <= 1.0 + slack);
    // Over a move from lp_a to lp_b: the motor's work engaging is at least the work done on
    // the load minus the spring's release, which the frictionless screw's work equals
    // (virtual work); releasing, the motor gets back at most that. Load work ∫ Fc a dθ,
    // spring release U(a) − U(b) in closed form, integrals in θm (adaptive Gauss).
    const double lp_a = c.piston_travel();
    const double lp_b = lp_a + (c.params.diaphragm.valid_travel_max - lp_a) * 0.37 + 1e-9;
    const Reference ra = r, rb = ReferenceAt(c.params, lp_b);
    const double magnitude = std::abs(rb.motor_angle - ra.motor_angle) *
                             std::max({ra.torque_magnitude, rb.torque_magnitude,
                                       ra.piston_force_magnitude * ra.arm * ra.transmission,
                                       rb.piston_force_magnitude * rb.arm * rb.transmission, 1e-300});
    const auto [w, quadrature] = Integrate<5>(
        [&](double theta_m) {
          const auto qn = EvaluateQuasiStaticAt(c.params, OperatingVariable::motor_angle, theta_m);
          const Reference rn = ReferenceAt(c.params, qn.piston_travel);
          return std::array<double, 5>{qn.motor_torque_engaging, qn.motor_torque_releasing, qn.motor_torque_frictionless,
                                       rn.piston_force * rn.arm * rn.transmission, rn.spring_moment * rn.transmission};
        },
        ra.motor_angle, rb.motor_angle, magnitude);
    const double release = ra.spring_energy - rb.spring_energy;
    const double frictionless_reference = w[3] - release;
    RC_LOG() << "move " << ra.motor_angle << " -> " << rb.motor_angle << " rad: motor work engaging " << w[0]
             << " J, releasing " << w[1] << " J, frictionless " << w[2] << " J; load work " << w[3]
             << " J, spring release " << release << " J (quadrature error " << quadrature << " J)\n";
    const double work_rounding = r.torque_relative_tolerance * magnitude;
    RC_ASSERT(w[0] >= frictionless_reference - work_rounding - 2.0 * quadrature - 1e-9 * (ra.spring_energy_magnitude + rb.spring_energy_magnitude));
    RC_ASSERT(w[1] <= frictionless_reference + work_rounding + 2.0 * quadrature + 1e-9 * (ra.spring_energy_magnitude + rb.spring_energy_magnitude));
    // The frictionless screw's work is the balance itself (∫ Ms dθ = U(a) − U(b)).
    RC_ASSERT(std::abs(w[2] - frictionless_reference) <=
              work_rounding + 2.0 * quadrature + 1e-9 * (ra.spring_energy_magnitude + rb.spring_energy_magnitude));
  });
}

// ---------------------------------------------------------------------------------------
// Monotonicities (at a fixed lever angle θ in [0, π/2)).

TEST_CASE("property: more preload gives more aid - stated monotonicities hold where docs/model.md says",
          "[property][monotone]") {
  CheckProperty("monotonicities", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const double theta = std::atan(c.piston_travel() / c.params.lever.piston_arm);
    const double u = *rc::gen::inRange(1, 1001) / 1000.0;
    const QuasiStaticPoint<double> q = EvaluateQuasiStatic(c.params, theta);
    const Reference r = ReferenceAt(c.params, c.piston_travel());
    auto more = [&](auto&& change) {
      ActuatorParams<double> p = c.params;
      change(p);
      return EvaluateQuasiStatic(p, theta);
    };
    const double tolerance_force = 1e-9 * (r.piston_force_magnitude + r.aiding_force_magnitude) + 1e-300;
    // Preload Fp → Fp + Δ within its range: dFseq/dFp = sin α l2 / a ≥ 0, dFm/dFp ≤ 0.
    const double preload = c.params.spring.preload + (1e5 - c.params.spring.preload) * u;
    const auto qp = more([&](auto& p) { p.spring.preload = preload; });
    RC_LOG() << "Fp " << c.params.spring.preload << " -> " << preload << " N: Fseq " << q.aiding_force << " -> "
             << qp.aiding_force << " N, Fm " << q.slider_force << " -> " << qp.slider_force << " N, Tmo_e "
             << q.motor_torque_engaging << " -> " << qp.motor_torque_engaging << " N*m\n";
    RC_ASSERT(qp.aiding_force >= q.aiding_force - tolerance_force);
    RC_ASSERT(qp.slider_force <= q.slider_force + tolerance_force);
    RC_ASSERT(qp.fail_safe_margin <= q.fail_safe_margin + tolerance_force);
    // The engaging torque falls with the preload where it is a rising function of Fm: where
    // Fm > 0 (slope rm tan(αb + atan μ)) and, for Fm < 0, where the load back-drives the
    // screw kinetically (μBk ≤ tan αb: slope rm tan(αb − atan μ) ≥ 0).
    const double torque_rounding = 1e-9 * r.torque_magnitude * (1.0 + preload / std::max(c.params.spring.preload, 1.0));
    if (qp.slider_force > 0.0 || c.params.screw.kinetic_friction <= std::tan(c.params.screw.lead_angle))
      RC_ASSERT(qp.motor_torque_engaging <= q.motor_torque_engaging + torque_rounding);
    if (q.piston_force > 0.0) RC_ASSERT(qp.torque_saving >= q.torque_saving - tolerance_force / q.piston_force);
    // Stiffness Ks → Ks + Δ: dFs/dKs = −Δ ≤ 0 (Δ ≥ 0 for θ ≥ 0), so less aid.
    const double stiffness = c.params.spring.stiffness + (1e9 - c.params.spring.stiffness) * u;
    const auto qk = more([&](auto& p) { p.spring.stiffness = stiffness; });
    RC_ASSERT(qk.aiding_force <= q.aiding_force + 1e-9 * r.aiding_force_magnitude * (1.0 + stiffness / std::max(c.params.spring.stiffness, 1.0)) + 1e-300);
    // μBk → larger (≤ μsk): friction opposing the sliding costs the motor more engaging and
    // gives it less releasing, whatever the sign of Fm.
    const double mu = c.params.screw.kinetic_friction + (c.params.screw.static_friction - c.params.screw.kinetic_friction) * u;
    const auto qm = more([&](auto& p) { p.screw.kinetic_friction = mu; });
    RC_LOG() << "muBk " << c.params.screw.kinetic_friction << " -> " << mu << ": Tmo_e " << q.motor_torque_engaging << " -> "
             << qm.motor_torque_engaging << ", Tmo_r " << q.motor_torque_releasing << " -> " << qm.motor_torque_releasing << "\n";
    const double mu_rounding = r.torque_relative_tolerance * r.torque_magnitude;
    RC_ASSERT(qm.motor_torque_engaging >= q.motor_torque_engaging - mu_rounding);
    RC_ASSERT(qm.motor_torque_releasing <= q.motor_torque_releasing + mu_rounding);
    // Piston arm l1 → larger at the same θ: Fseq = Ms / a with a ∝ l1, so less aid where the
    // spring is in compression (Fs ≥ 0, Ms ≥ 0) and more (less negative) where it pulls.
    const double l1 = c.params.lever.piston_arm + (1.0 - c.params.lever.piston_arm) * u;
    const auto ql = more([&](auto& p) { p.lever.piston_arm = l1; });
    if (q.spring_force >= 0.0)
      RC_ASSERT(ql.aiding_force <= q.aiding_force + 1e-9 * r.aiding_force_magnitude + 1e-300);
    else
      RC_ASSERT(ql.aiding_force >= q.aiding_force - 1e-9 * r.aiding_force_magnitude - 1e-300);
  });
}

// ---------------------------------------------------------------------------------------
// Continuity across Fm = 0, the kiss point and Fc = 0.

/// All outputs at piston travel lp, in visiting order.
std::vector<double> OutputsAt(const ActuatorParams<double>& p, double lp) {
  QuasiStaticPoint<double> q = EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, lp);
  std::vector<double> out;
  VisitOutputs(q, [&](const char*, double& v) { out.push_back(v); });
  return out;
}

/// A magnitude per output (visiting order) for the rounding of its value at lp: the summed
/// terms' magnitudes of the reference where the output is a difference of large terms.
std::vector<double> OutputScales(const ActuatorParams<double>& p, double lp, double floor_weight = 1e9) {
  const Reference r = ReferenceAt(p, lp, floor_weight);
  QuasiStaticPoint<double> q = EvaluateQuasiStaticAt(p, OperatingVariable::piston_travel, lp);
  const double km = p.motor.torque_constant;
  const double moment = r.spring_force_magnitude * p.lever.spring_pivot_distance * r.sin_alpha;
  // (16)'s rounding floors: the shape's cancellation (8 eps a1 / a3) and the gate's ½ tanh + ½
  // (absolute 4 eps: relative 4 eps / gate far before the kiss point).
  const auto& dia = p.diaphragm;
  const double gate = 0.5 * std::tanh(dia.gate_gain * (lp - dia.kiss_point)) + 0.5;
  const double fn = NormalForceReference(dia, lp).second * (1.0 + 4.0 * kEpsilon * floor_weight / std::max(gate, 1e-300)) +
                    8.0 * kEpsilon * floor_weight * dia.normal_force_stiffness / dia.normal_force_curvature;
  const double saving = std::abs(r.piston_force) > 0.0
                            ? r.aiding_force_magnitude / std::abs(r.piston_force) * (1.0 + r.piston_force_magnitude / std::abs(r.piston_force))
                            : 0.0;
  const double torque = r.torque_magnitude * (1.0 + (r.torque_relative_tolerance - 1e-9) * floor_weight);
  const double torque_no_spring = r.torque_no_spring_magnitude * (1.0 + (r.torque_relative_tolerance - 1e-9) * floor_weight);
  const std::vector<double> scales{
      std::abs(q.motor_angle), std::abs(q.lever_angle), std::abs(q.piston_travel), std::abs(q.slider_travel),
      r.spring_length_magnitude, std::abs(q.spring_angle) * (1.0 + (r.spring_length_magnitude / r.spring_length - 1.0)), r.spring_force_magnitude, moment, r.spring_energy_magnitude,
      r.aiding_force_magnitude, r.piston_force_magnitude, r.piston_stiffness_magnitude, fn, r.slider_force_magnitude,
      torque, torque, torque, torque, torque / km, torque / km, torque / km, torque / km, torque_no_spring,
      torque_no_spring / km, saving, r.piston_force_magnitude + r.aiding_force_magnitude,
      p.limits.current_limit + torque / km};
  // The model reaches cos θ through θ = atan(lp / l1) (the reference too): near θ = π/2
  // cos θ keeps a relative error of eps θ / cos θ, which every force and length carries.
  const double kinematic = 1.0 + 4.0 * kEpsilon * r.lever_angle / std::cos(r.lever_angle) * floor_weight;
  std::vector<double> out;
  std::size_t k = 0;
  VisitOutputs(q, [&](const char*, double& v) { out.push_back(std::max(std::abs(v), scales[k++] * kinematic)); });
  return out;
}

/// Bisection of a sign change of g on [a, b] (g(a) g(b) < 0), to the last bits.
template <class G>
double Crossing(G&& g, double a, double b) {
  const double ga = g(a);
  for (int k = 0; k < 200 && b - a > 4.0 * kEpsilon * std::abs(b); ++k) {
    const double m = 0.5 * (a + b);
    ((g(m) > 0.0) == (ga > 0.0) ? a : b) = m;
  }
  return 0.5 * (a + b);
}

TEST_CASE("property: outputs are continuous across Fm = 0 - the kiss point and Fc = 0", "[property][continuity]") {
  // At a crossing lp*, the jump |f(lp* + δ) − f(lp* − δ)| must shrink with δ like a
  // Lipschitz function's: at most 4 times the neighbouring differences f(lp* ± 2δ) − f(lp* ± δ)
  // (a kink passes, a jump of any size ≫ δ f' fails), plus rounding. torque_saving = Fseq / Fc
  // has a pole where Fc = 0 with Fseq ≠ 0 (docs/model.md) and is skipped there.
  const std::vector<std::string> names = QuasiStaticOutputNames();
  CheckProperty("continuity", kQuasiStaticDesigns, [&] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const double end = c.params.diaphragm.valid_travel_max;
    std::vector<std::pair<std::string, double>> crossings;
    if (c.params.diaphragm.kiss_point > 0.0) crossings.push_back({"kiss point", c.params.diaphragm.kiss_point});
    constexpr int kScan = 32;
    auto slider = [&](double lp) { return ReferenceAt(c.params, lp).slider_force; };
    auto piston = [&](double lp) { return ReferenceAt(c.params, lp).piston_force; };
    for (int k = 0; k < kScan; ++k) {
      const double a = end * k / kScan, b = end * (k + 1) / kScan;
      if ((slider(a) > 0.0) != (slider(b) > 0.0) && slider(a) != 0.0 && slider(b) != 0.0) {
        crossings.push_back({"Fm = 0", Crossing(slider, a, b)});
      }
      if ((piston(a) > 0.0) != (piston(b) > 0.0) && piston(a) != 0.0 && piston(b) != 0.0) {
        crossings.push_back({"Fc = 0", Crossing(piston, a, b)});
      }
    }
    RC_PRE(!crossings.empty());
    for (const auto& [kind, at] : crossings) {
      RC_TAG(kind);
      const double delta = 1e-7 * end;
      RC_PRE(at - 2.0 * delta >= 0.0);
      const auto minus2 = OutputsAt(c.params, at - 2.0 * delta), minus1 = OutputsAt(c.params, at - delta);
      const auto plus1 = OutputsAt(c.params, at + delta), plus2 = OutputsAt(c.params, at + 2.0 * delta);
      const auto scales = OutputScales(c.params, at);
      for (std::size_t o = 0; o < names.size(); ++o) {
        if (kind == "Fc = 0" && names[o] == "torque_saving_1") continue;
        if (!std::isfinite(minus2[o] + minus1[o] + plus1[o] + plus2[o])) continue;  // the finite-outputs property's
        const double jump = std::abs(plus1[o] - minus1[o]);
        const double neighbours = std::abs(plus2[o] - plus1[o]) + std::abs(minus1[o] - minus2[o]);
        const double rounding = 1e-9 * scales[o];
        if (!(jump <= 4.0 * neighbours + rounding)) {
          RC_LOG() << kind << " at lp = " << at << " m: " << names[o] << " " << minus2[o] << ", " << minus1[o] << " | "
                   << plus1[o] << ", " << plus2[o] << " (jump " << jump << ", neighbours " << neighbours << ")\n";
          RC_FAIL(names[o] + " jumps at the " + kind);
        }
      }
    }
  });
}

// ---------------------------------------------------------------------------------------
// Jet gradients against central differences.

constexpr int kJetSize = 40;
using JetN = ceres::Jet<double, kJetSize>;

TEST_CASE("property: the tangent form of the quasi-static model equals its composed theta form", "[property][tangent]") {
  // model/quasi_static.hpp evaluates through t = tan θ and tan αb ((T1), (S2)); the former
  // implementation, kept in tests/support/quasi_static_through_angle.hpp, turns every
  // operating variable into θ and composes the single-purpose functions of θ (tan, cos,
  // sin, tan(αb ± atan μ)). Both must agree to 1e-12 of each output's rounding scale
  // (OutputScales with its floors weighted for 1e-12), plus what the θ form's round trip
  // lp → θ → lp costs it: a relative error of lp of 4 eps (1 + θ tan θ), times the output's
  // slope in lp.
  const std::vector<std::string> names = QuasiStaticOutputNames();
  double largest = 0.0;  // largest |tangent − θ form| / (1e-12 scale) seen
  std::string largest_name;
  CheckProperty("tangent form = theta form", kQuasiStaticDesigns, [&] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const double lp = c.piston_travel();
    const Reference r = ReferenceAt(c.params, lp);
    const int choice = *rc::gen::inRange(0, 4);
    OperatingVariable variable = OperatingVariable::piston_travel;
    double value = lp;
    if (choice == 0) variable = OperatingVariable::motor_angle, value = r.motor_angle;
    if (choice == 1) variable = OperatingVariable::lever_angle, value = r.lever_angle;
    if (choice == 3 && lp > c.params.diaphragm.kiss_point) {
      const double fn = NormalForce(c.params.diaphragm, lp);
      if (fn > 0.0 && std::isfinite(fn)) variable = OperatingVariable::normal_force, value = fn;
    }
    RC_TAG(int(variable));
    auto outputs = [](QuasiStaticPoint<double> q) {
      std::vector<double> out;
      VisitOutputs(q, [&](const char*, double& x) { out.push_back(x); });
      return out;
    };
    std::vector<double> tangent_form, theta_form;
    try {
      tangent_form = outputs(EvaluateQuasiStaticAt(c.params, variable, value));
    } catch (const std::domain_error&) {
      RC_DISCARD("the target force is not reached");
    }
    theta_form = outputs(reference::EvaluateQuasiStaticAtThroughAngle(c.params, variable, value));
    const double lp0 = theta_form[2];
    const std::vector<double> scales = OutputScales(c.params, lp0, 1e12);
    std::vector<double> travel_noise(names.size(), 0.0);
    if (lp0 > 0.0) {
      const auto plus = OutputsAt(c.params, lp0 * (1.0 + 1e-6)), minus = OutputsAt(c.params, lp0 * (1.0 - 1e-6));
      const double theta = std::atan(lp0 / c.params.lever.piston_arm);
      const double relative = 4.0 * kEpsilon * (1.0 + theta * std::tan(theta));
      for (std::size_t o = 0; o < names.size(); ++o)
        travel_noise[o] = std::abs(plus[o] - minus[o]) / 2e-6 * relative;  // |slope| · lp · relative
    }
    for (std::size_t o = 0; o < names.size(); ++o) {
      if (!std::isfinite(theta_form[o]) && !std::isfinite(tangent_form[o])) continue;
      const double tolerance = 1e-12 * scales[o] + (std::isfinite(travel_noise[o]) ? travel_noise[o] : 0.0);
      const double difference = std::abs(tangent_form[o] - theta_form[o]);
      const double in_scale_units = difference / (1e-12 * scales[o] + 1e-300);
      if (difference > 1e-300 && in_scale_units > largest) largest = in_scale_units, largest_name = names[o];
      if (!(difference <= tolerance + 1e-300)) {
        RC_LOG() << names[o] << ": tangent form " << tangent_form[o] << ", theta form " << theta_form[o] << " (difference "
                 << difference << ", tolerance " << tolerance << "), operating variable " << int(variable) << " = " << value
                 << "\n";
        RC_FAIL(names[o] + " differs between the tangent and the theta form");
      }
    }
  });
  std::cout << "tangent form vs theta form: largest difference " << largest << " x 1e-12 of the scale (" << largest_name
            << ")\n";
}

TEST_CASE("property: the largest reachable normal force stands inside the valid travel, one lever range for every coordinate",
          "[property][reach]") {
  // MaxReachableNormalForce (model/diaphragm.hpp) is claimed to be the largest Fn a design
  // can be asked for within its valid travel: asked for it, the force lookup (28) (the
  // inverse of (16), then (17) and (14), LeverPositionAt) must stand at a travel within
  // [kiss point, valid_travel_max] (to kValidTravelSlack), and its motor-angle command must
  // map back by (14), (17) to the same travel; a force 1e-6 above it is refused. And the
  // lever's range (model/lever_range.hpp) must be one rule: a lever angle 1e-6 inside
  // ±1.5 rad is accepted, and so are the motor angle and travel of its tangent; 1e-6
  // outside, all three are refused.
  CheckProperty("reach and lever range", kQuasiStaticDesigns, [&] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const ActuatorParams<double>& p = c.params;
    const double largest = MaxReachableNormalForce(p.diaphragm);
    RC_PRE(std::isfinite(largest) && largest > 0.0);
    // Where (16) is its own rounding (docs/model.md: an absolute error of eps a1 / a3 from its
    // cancellation; a3 = 7e-5 /m gave Fn(valid_travel_max) = 5e-4 N against 1.6 N of noise),
    // its inverse cannot place a force to kValidTravelSlack (1e-9 of the travel: a3 = 3.3 /m
    // at 50 um of travel gave 8e-4 N with a relative error of 2e-8): the claim is made where
    // Fn stands 1e10 times above that error.
    RC_PRE(largest > 1e10 * kEpsilon * p.diaphragm.normal_force_stiffness / p.diaphragm.normal_force_curvature);
    RC_ASSERT(OperatingReachError(p, OperatingVariable::normal_force, largest).empty());
    RC_ASSERT(!OperatingReachError(p, OperatingVariable::normal_force, largest * (1.0 + 1e-6)).empty());
    const double k = ScrewTravelPerRadian(p.screw);
    LeverPosition<double> at;
    try {
      at = LeverPositionAt(p, k, OperatingVariable::normal_force, largest);
    } catch (const std::domain_error&) {
      RC_FAIL("the largest reachable normal force is not reached");
    }
    RC_ASSERT(WithinValidTravel(p.diaphragm, at.piston_travel));
    RC_ASSERT(at.piston_travel >= p.diaphragm.kiss_point * (1.0 - 1e-12));
    const double command_travel = PistonTravelFromLeverTangent(p.lever, LeverTangentFromMotorAngle(p.lever, k, at.motor_angle));
    RC_ASSERT(std::abs(command_travel - at.piston_travel) <= 1e-12 * p.diaphragm.valid_travel_max);
    RC_ASSERT(WithinValidTravel(p.diaphragm, command_travel));

    const double sign = *rc::gen::element(-1.0, 1.0);
    for (const double factor : {1.0 - 1e-6, 1.0 + 1e-6}) {
      const double angle = sign * kLeverAngleLimit_rad * factor;
      const double tangent = std::tan(angle);
      const bool inside = factor < 1.0;
      RC_ASSERT(OperatingReachError(p, OperatingVariable::lever_angle, angle).empty() == inside);
      RC_ASSERT(OperatingReachError(p, OperatingVariable::motor_angle, MotorAngleFromLeverTangent(p.lever, k, tangent)).empty() ==
                inside);
      RC_ASSERT(OperatingReachError(p, OperatingVariable::piston_travel, PistonTravelFromLeverTangent(p.lever, tangent)).empty() ==
                inside);
    }
  });
}

TEST_CASE("property: Jet gradients equal central differences at random designs", "[property][gradient]") {
  // Every output's derivative with respect to every parameter and the operating value
  // (motor angle, lever angle, piston travel or a target clamp force), Richardson-checked
  // (tests/support/model_test_support.hpp DerivativesAgree) on the same side of the kinks: an input
  // whose steps change sign(Fm) (or sign(Fc), for torque_saving) is skipped.
  const std::vector<std::string> names = QuasiStaticOutputNames();
  CheckProperty("gradients", kQuasiStaticDesigns, [&] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const int choice = *rc::gen::inRange(0, 4);
    const double lp = c.piston_travel();
    // Lever angles within 0.01 rad of π/2 (lp > 100 l1) are left out: a given lever angle
    // passes through tan θ (a relative error of eps θ tan θ near π/2), and the central
    // differences there are rounding noise.
    RC_PRE(lp <= 100.0 * c.params.lever.piston_arm);
    OperatingVariable variable = OperatingVariable::piston_travel;
    double value = lp;
    const Reference r = ReferenceAt(c.params, lp);
    if (choice == 0) variable = OperatingVariable::motor_angle, value = r.motor_angle;
    if (choice == 1) variable = OperatingVariable::lever_angle, value = r.lever_angle;
    if (choice == 3 && lp > c.params.diaphragm.kiss_point) {
      // A target clamp force, where (16)'s rounding floor (8 eps a1 / a3, its cancellation)
      // is below 1e-12 of it: below that the inverse's noise swamps the central differences.
      const auto& d = c.params.diaphragm;
      const double fn = NormalForce(d, lp);
      if (fn > 0.0 && std::isfinite(fn) && 8.0 * kEpsilon * d.normal_force_stiffness / d.normal_force_curvature < 1e-12 * fn)
        variable = OperatingVariable::normal_force, value = fn;
    }
    RC_TAG(int(variable));
    ActuatorParams<double> base = c.params;
    std::vector<double*> inputs;
    VisitFields(base, [&](const char*, double& x, const FieldInfo&) { inputs.push_back(&x); });
    std::vector<std::string> input_names = ParameterNames();
    input_names.push_back("operating value");
    const std::size_t count = inputs.size() + 1;
    RC_ASSERT(count <= std::size_t(kJetSize));  // raise kJetSize when a parameter is added
    auto evaluate = [&](const ActuatorParams<double>& p, double v) -> std::optional<std::vector<double>> {
      try {
        QuasiStaticPoint<double> q = EvaluateQuasiStaticAt(p, variable, v);
        std::vector<double> out;
        VisitOutputs(q, [&](const char*, double& x) { out.push_back(x); });
        return out;
      } catch (const std::domain_error&) {
        return std::nullopt;
      }
    };
    const auto at = evaluate(base, value);
    RC_PRE(at.has_value());
    // The Jet: one derivative part per parameter, the last for the operating value.
    ActuatorParams<JetN> pj = CastParams<JetN>(base);
    std::size_t index = 0;
    VisitFields(pj, [&](const char*, JetN& x, const FieldInfo&) { x.v[index++] = 1.0; });
    JetN vj(value);
    vj.v[count - 1] = 1.0;
    QuasiStaticPoint<JetN> qj = EvaluateQuasiStaticAt(pj, variable, vj);
    std::vector<JetN> jet_outputs;
    VisitOutputs(qj, [&](const char*, JetN& x) { jet_outputs.push_back(x); });
    const double lp0 = (*at)[2];
    const auto scales = OutputScales(base, lp0, 1e13);
    const Reference base_reference = ReferenceAt(base, lp0);
    // A lever-angle input passes through lp = l1 tan θ: a relative error of lp of a few eps
    // (1 + θ tan θ), which an output carries times its slope in lp (kept for every input:
    // a bound, not an estimate).
    std::vector<double> travel_noise(names.size(), 0.0), travel_slope(names.size(), 0.0);
    if (lp0 > 0.0) {
      const auto plus = EvaluateQuasiStaticAt(base, OperatingVariable::piston_travel, lp0 * (1.0 + 1e-6));
      const auto minus = EvaluateQuasiStaticAt(base, OperatingVariable::piston_travel, lp0 * (1.0 - 1e-6));
      auto plus_copy = plus, minus_copy = minus;
      std::vector<double> fp, fm;
      VisitOutputs(plus_copy, [&](const char*, double& x) { fp.push_back(x); });
      VisitOutputs(minus_copy, [&](const char*, double& x) { fm.push_back(x); });
      const double theta = std::atan(lp0 / base.lever.piston_arm);
      const double relative = 4.0 * kEpsilon * (1.0 + theta * std::tan(theta));
      for (std::size_t o = 0; o < names.size(); ++o) {
        travel_slope[o] = (fp[o] - fm[o]) / (2e-6 * lp0);
        travel_noise[o] = std::abs(fp[o] - fm[o]) / 2e-6 * relative * 1e13;  // slope · lp · relative, as a scale
      }
    }
    const double fm0 = (*at)[13], fc0 = (*at)[10];
    int compared = 0, unresolved = 0;
    for (std::size_t j = 0; j < count; ++j) {
      const bool operating = j + 1 == count;
      const double x0 = operating ? value : *inputs[j];
      const double h = testing::StepFor(x0);
      auto shifted = [&](double step) {
        ActuatorParams<double> p = base;
        double v = value;
        if (operating) {
          v = x0 + step;
        } else {
          std::vector<double*> slots;
          VisitFields(p, [&](const char*, double& x, const FieldInfo&) { slots.push_back(&x); });
          *slots[j] = x0 + step;
        }
        return evaluate(p, v);
      };
      const auto p1 = shifted(h), m1 = shifted(-h), p2 = shifted(2.0 * h), m2 = shifted(-2.0 * h);
      std::optional<std::vector<std::optional<std::vector<double>>>> small_steps;
      if (!p1 || !m1 || !p2 || !m2) continue;
      auto same_sign = [&](std::size_t o, double base_value) {
        for (const auto* v : {&*p1, &*m1, &*p2, &*m2})
          if (((*v)[o] > 0.0) != (base_value > 0.0) || ((*v)[o] < 0.0) != (base_value < 0.0)) return false;
        return true;
      };
      if (!same_sign(13, fm0)) continue;  // the step crosses the kink of the screw torque at Fm = 0
      // Rounding at the shifted points (where sin α, say, is no longer 0) counts as well.
      std::vector<double> step_scales = scales;
      for (const auto* v : {&*p2, &*m2}) {
        if ((*v)[2] == lp0) continue;
        const auto there = OutputScales(base, (*v)[2], 1e13);
        for (std::size_t o = 0; o < there.size(); ++o) step_scales[o] = std::max(step_scales[o], there[o]);
      }
      for (std::size_t o = 0; o < names.size(); ++o) {
        const bool uses_sign_of_fc = names[o] == "torque_saving_1" || names[o] == "motor_torque_engaging_no_spring_Nm" ||
                                     names[o] == "motor_current_engaging_no_spring_A";
        if (uses_sign_of_fc && !same_sign(10, fc0)) continue;  // 1 / Fc, or the no-spring torque's kink at Fc = 0
        const double analytic = jet_outputs[o].v[j];
        const double d1 = ((*p1)[o] - (*m1)[o]) / (2.0 * h), d2 = ((*p2)[o] - (*m2)[o]) / (4.0 * h);
        double scale = step_scales[o] + (std::isfinite(travel_noise[o]) ? travel_noise[o] : 0.0);
        for (const auto* v : {&*p1, &*m1, &*p2, &*m2}) scale = std::max(scale, std::abs((*v)[o]));
        if (!std::isfinite(analytic) || !std::isfinite(d1) || !std::isfinite(d2)) continue;
        // Central differences that do not resolve the function (the two steps disagree by more
        // than 0.1 %: a pole within reach near self-locking, a feature narrower than the step
        // such as a steep gate, or noise) say nothing: skipped, and counted.
        ++compared;
        if (std::abs(d1 - d2) > 1e-3 * std::max(std::abs(d1), std::abs(d2))) {
          ++unresolved;
          continue;
        }
        // Outputs of the spring carry Δ = ls − (l2 − l0), formed by a cancellation (θ ≈ 0):
        // its relative rounding enters their derivatives too (by Ks, say, dFs/dKs = −Δ).
        const bool of_spring = (o >= 6 && o <= 9) || o >= 13;
        const double extension_floor =
            of_spring ? std::abs(analytic) * std::min(1.0, 4.0 * base_reference.extension_relative_rounding) : 0.0;
        // At a fixed target (an inverse) the derivative is a difference of the output's
        // partial derivatives through lp and directly: 1e-8 of the chain-rule term is rounding.
        const double chain = std::isfinite(travel_slope[o]) ? 1e-8 * std::abs(travel_slope[o] * jet_outputs[2].v[j]) : 0.0;
        auto disagree = [&](double c1, double c2, double step) {
          return std::abs(analytic - testing::RichardsonDerivative(c1, c2)) >
                 testing::DerivativeTolerance(analytic, c1, c2, scale, step) + extension_floor + chain;
        };
        if (disagree(d1, d2, h)) {
          // A feature narrower than the steps can make D(h) and D(2h) agree by chance and
          // both be off: a second look with steps 16 times smaller before failing.
          if (!small_steps) {
            small_steps.emplace();
            for (const double step : {h / 16.0, -h / 16.0, h / 8.0, -h / 8.0}) small_steps->push_back(shifted(step));
          }
          const auto& ss = *small_steps;
          if (ss[0] && ss[1] && ss[2] && ss[3]) {
            const double e1 = ((*ss[0])[o] - (*ss[1])[o]) / (h / 8.0), e2 = ((*ss[2])[o] - (*ss[3])[o]) / (h / 4.0);
            if (std::isfinite(e1) && std::isfinite(e2) && !disagree(e1, e2, h / 16.0)) continue;
          }
        }
        if (disagree(d1, d2, h)) {
          RC_LOG() << "d " << names[o] << " / d " << input_names[j] << ": Jet " << analytic << ", central differences "
                   << d1 << " (h) " << d2 << " (2h), Richardson " << testing::RichardsonDerivative(d1, d2)
                   << ", tolerance " << testing::DerivativeTolerance(analytic, d1, d2, scale, h) << "; value "
                   << (*at)[o] << ", operating variable " << int(variable) << " = " << value << "\n";
          RC_FAIL("Jet derivative differs from the central differences");
        }
      }
    }
    RC_CLASSIFY(unresolved > compared / 10, "more than 10 % of the derivatives unresolved by the differences");
  });
}

// ---------------------------------------------------------------------------------------
// The dynamic model: its slow-ramp equilibrium and its energy balance.

/// A uniform number in [0, 1) that shrinks towards 0.5.
rc::Gen<double> UnitNumber() {
  return rc::Gen<double>([](const rc::Random& random, int) {
    rc::Random r = random;
    return rc::shrinkable::shrinkRecur(Unit(r), [](double u) { return rc::seq::fromContainer(TowardsTarget(u, 0.5)); });
  });
}

/// Drives the motor acceleration to zero by secant steps in the current (ωm' is affine in
/// i while sign(Fm) holds); returns the current and the acceleration left.
std::pair<double, double> CurrentForZeroAcceleration(const ActuatorParams<double>& p, const DynamicsParams<double>& d,
                                                     double angle, double speed, double guess) {
  auto acceleration = [&](double current) {
    return EvaluateActuatorForces(p, d, ActuatorState<double>{angle, speed, current}, ActuatorInput<double>{})
        .motor_acceleration;
  };
  double a = guess, b = guess * (1.0 + 1e-6) + 1e-9, fa = acceleration(a), fb = acceleration(b);
  for (int k = 0; k < 40 && fb != 0.0 && fb != fa; ++k) {
    const double next = b - fb * (b - a) / (fb - fa);
    a = b, fa = fb, b = next, fb = acceleration(b);
    if (std::abs(fb) >= std::abs(fa) && k > 2) break;
  }
  return std::abs(fa) < std::abs(fb) ? std::pair{a, fa} : std::pair{b, fb};
}

TEST_CASE("property: the quasi-static torques equal the dynamic model's slow-ramp equilibrium", "[property][dynamics]") {
  // At constant speed ±ω with the current that gives zero acceleration, the dynamic model's
  // screw torque must equal the quasi-static engaging (+ω) and releasing (−ω) torque, for the
  // smooth and the stick-slip law. By construction (docs/testing.md): ω small enough that
  // the velocity terms I J' ω² + c J ω of the lever are ≤ 1e-11 of the load, the friction
  // widths ωt, ωs and e0 well below ω, Fw at most |Fm| / 12 (away from Fm = 0, where the
  // smooth law's tanh(Fm / Fw) and the exact sign differ). Tolerance: 1e-9 of the torque's
  // terms (more near self-locking, as for the reference) + what the velocity terms, the
  // acceleration left and the regularisation (1 − tanh) can change, each bounded here.
  CheckProperty("quasi-static = dynamic equilibrium", kQuasiStaticDesigns, [] {
    const QuasiStaticCase c = *QuasiStaticCases();
    RC_PRE(IsValid(c.params));
    const auto& p = c.params;
    const Reference r = ReferenceAt(p, c.piston_travel());
    RC_PRE(std::abs(r.slider_force) > 1.26e-8);
    RC_TAG(r.slider_force < 0.0 ? "Fm < 0" : "Fm > 0");
    const bool smooth = *rc::gen::inRange(0, 2) == 0;
    const double u_t = *UnitNumber(), u_s = *UnitNumber(), u_w = *UnitNumber(), u_e = *UnitNumber();
    const double theta = r.lever_angle, cos_theta = std::cos(theta), sin_theta = std::sin(theta);
    const double k = p.screw.acting_radius * std::tan(p.screw.lead_angle), l = p.lever.slider_arm;
    const double reduction = cos_theta * cos_theta / l;
    const double J = r.transmission, J_slope = 2.0 * (k / l) * cos_theta * sin_theta * J;
    const double load_scale = r.slider_force_magnitude / reduction;  // |Fc a| + |Ms| [N·m]
    double speed = 1.0;
    if (p.lever.damping * J > 0.0) speed = std::min(speed, 1e-11 * load_scale / (p.lever.damping * J));
    if (p.lever.inertia * J_slope > 0.0) speed = std::min(speed, std::sqrt(1e-11 * load_scale / (p.lever.inertia * J_slope)));
    speed = std::max(speed, 2e-8);
    DynamicsParams<double> d;
    d.friction_law = smooth ? FrictionLaw::smooth : FrictionLaw::stick_slip;
    d.friction.sliding_velocity_width = std::clamp(speed / std::pow(10.0, 1.3 + 4.0 * u_t), 1e-9, 100.0);
    d.friction.static_bump_width = std::clamp(speed / std::pow(10.0, 0.8 + 4.0 * u_s), 1e-9, 1000.0);
    d.friction.force_sign_width = std::clamp(std::abs(r.slider_force) / std::pow(10.0, 1.1 + 8.0 * u_w), 1e-9, 1e4);
    d.friction.stick_velocity_window = std::clamp(speed / std::pow(10.0, 0.3 + 6.0 * u_e), 1e-12, 100.0);
    RC_PRE(std::abs(r.slider_force) >= 12.0 * d.friction.force_sign_width);
    const QuasiStaticPoint<double> q = ModelAt(c);
    const double angle = q.motor_angle;
    const double mus = p.screw.static_friction, ab = p.screw.lead_angle;
    const double largest_ratio = (std::sin(ab) + mus * std::cos(ab)) / (std::cos(ab) - mus * std::sin(ab));
    for (const double direction : {+1.0, -1.0}) {
      const double v = direction * speed;
      const double expected = direction > 0.0 ? q.motor_torque_engaging : q.motor_torque_releasing;
      const ActuatorForces<double> at_zero =
          EvaluateActuatorForces(p, d, ActuatorState<double>{angle, v, 0.0}, ActuatorInput<double>{});
      const double guess = (p.motor.viscous_friction * v + at_zero.end_stop_torque + expected) / p.motor.torque_constant;
      const auto [current, residual] = CurrentForZeroAcceleration(p, d, angle, v, guess);
      const ActuatorForces<double> f =
          EvaluateActuatorForces(p, d, ActuatorState<double>{angle, v, current}, ActuatorInput<double>{});
      const double velocity_terms = reduction * (p.lever.inertia * J_slope * v * v + p.lever.damping * J * speed);
      const double acceleration_terms = reduction * p.lever.inertia * J * std::abs(residual);
      double regularisation = 0.0;
      if (smooth) {
        const double mu_error = mus * (1.0 - std::tanh(speed / d.friction.sliding_velocity_width)) +
                                (mus - p.screw.kinetic_friction) * std::exp(-std::pow(speed / d.friction.static_bump_width, 2)) +
                                mus * (1.0 - std::tanh(std::abs(r.slider_force) / d.friction.force_sign_width));
        regularisation = p.screw.acting_radius * std::abs(r.slider_force) * (1.0 + largest_ratio * largest_ratio) * mu_error;
      }
      const double tolerance = r.torque_relative_tolerance * r.torque_magnitude * 4.0 +
                               p.screw.acting_radius * largest_ratio * (velocity_terms + acceleration_terms) + regularisation;
      RC_LOG() << (smooth ? "smooth" : "stick-slip") << " law at " << angle << " rad, speed " << v
               << " rad/s (widths: omega_t " << d.friction.sliding_velocity_width << ", omega_s "
               << d.friction.static_bump_width << ", F_w " << d.friction.force_sign_width << ", e0 "
               << d.friction.stick_velocity_window << "): dynamic Tmo " << f.motor_load_torque << " N*m at i = " << current
               << " A (acceleration left " << residual << "), quasi-static " << expected << " N*m, tolerance " << tolerance << "\n";
      RC_ASSERT(std::abs(f.motor_load_torque - expected) <= tolerance);
    }
  });
}

struct DynamicCase {
  QuasiStaticCase design;
  DynamicsParams<double> dynamics;
  ActuatorState<double> state;
  ActuatorInput<double> input;
};

void showValue(const DynamicCase& c, std::ostream& os) {
  showValue(c.design, os);
  auto d = c.dynamics;
  const DynamicsParams<double> defaults_d;
  auto defaults = defaults_d;
  std::vector<double> targets;
  VisitFields(defaults, [&](const char*, double& x, const FieldInfo&) { targets.push_back(x); });
  std::size_t k = 0;
  char buffer[64];
  os << "\n  friction_law = " << FrictionLawName(d.friction_law) << ", end_stop_model = "
     << (d.end_stop_model == EndStopModel::exact ? "exact" : "smooth") << "\n";
  VisitFields(d, [&](const char* group, double& x, const FieldInfo& info) {
    if (x != targets[k++]) {
      std::snprintf(buffer, sizeof buffer, "%.17g", x);
      os << "  " << group << "." << info.name << " = " << buffer << "\n";
    }
  });
  os << "  state: motor_angle " << c.state.motor_angle << " rad, motor_speed " << c.state.motor_speed
     << " rad/s, current " << c.state.current << " A; input: voltage " << c.input.voltage << " V, disturbance "
     << c.input.disturbance_force << " N";
}

DynamicCase DrawDynamicCase(rc::Random random) {
  DynamicCase c;
  c.design = DrawQuasiStaticCase(random.split());
  const DynamicsParams<double> defaults_d;
  auto defaults = defaults_d;
  std::vector<double> targets;
  VisitFields(defaults, [&](const char*, double& x, const FieldInfo&) { targets.push_back(x); });
  std::size_t k = 0;
  VisitFields(c.dynamics, [&](const char*, double& x, const FieldInfo& info) { x = DrawValue(random, info, targets[k++]); });
  auto& stops = c.dynamics.end_stops;
  if (stops.lower_motor_angle > stops.upper_motor_angle) std::swap(stops.lower_motor_angle, stops.upper_motor_angle);
  if (stops.lower_motor_angle == stops.upper_motor_angle) stops.upper_motor_angle = stops.lower_motor_angle + 1.0;
  c.dynamics.friction_law = std::array{FrictionLaw::smooth, FrictionLaw::stick_slip, FrictionLaw::frictionless}[random.next() % 3];
  c.dynamics.end_stop_model = random.next() % 2 ? EndStopModel::exact : EndStopModel::smooth;
  // The motor angle: over the valid travel, or in contact with an end stop (inside the
  // smooth hinge's width or beyond it).
  const Reference r = ReferenceAt(c.design.params, c.design.piston_travel());
  const std::uint64_t where = random.next() % 4;
  const double width = stops.contact_width;
  if (where == 0) c.state.motor_angle = stops.lower_motor_angle - width * std::pow(10.0, 1.0 - 3.0 * Unit(random));
  else if (where == 1) c.state.motor_angle = stops.upper_motor_angle + width * std::pow(10.0, 1.0 - 3.0 * Unit(random));
  else c.state.motor_angle = r.motor_angle;
  auto signed_log = [&](double top) {
    if (random.next() % 20 == 0) return 0.0;
    return (random.next() % 2 ? 1.0 : -1.0) * top * std::pow(10.0, -9.0 * Unit(random));
  };
  c.state.motor_speed = signed_log(1e3);
  c.state.current = signed_log(1e3);
  c.input.voltage = signed_log(c.design.params.limits.supply_voltage);
  c.input.disturbance_force = signed_log(1e4);
  return c;
}

bool IsValidDynamics(const DynamicCase& c) {
  if (!IsValid(c.design.params)) return false;
  try {
    ValidateDynamics(c.design.params, c.dynamics);  // Validate(dynamics) and no Painleve paradox
    return true;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

rc::Seq<DynamicCase> ShrinkDynamicCase(const DynamicCase& c) {
  std::vector<DynamicCase> out;
  // The design first (its own shrinks), then the dynamics' fields towards their defaults.
  auto design_shrinks = ShrinkQuasiStaticCase(c.design);
  while (auto next = design_shrinks.next()) {
    out.push_back(c);
    out.back().design = *next;
  }
  const DynamicsParams<double> defaults_d;
  auto defaults = defaults_d;
  std::vector<double> targets, values;
  VisitFields(defaults, [&](const char*, double& x, const FieldInfo&) { targets.push_back(x); });
  auto copy = c.dynamics;
  VisitFields(copy, [&](const char*, double& x, const FieldInfo&) { values.push_back(x); });
  for (std::size_t k = 0; k < values.size(); ++k) {
    for (double candidate : TowardsTarget(values[k], targets[k])) {
      DynamicCase s = c;
      std::size_t n = 0;
      VisitFields(s.dynamics, [&](const char*, double& x, const FieldInfo&) {
        if (n++ == k) x = candidate;
      });
      out.push_back(s);
    }
  }
  for (double candidate : TowardsTarget(c.state.motor_speed, 1.0)) (out.push_back(c), out.back().state.motor_speed = candidate);
  for (double candidate : TowardsTarget(c.state.current, 1.0)) (out.push_back(c), out.back().state.current = candidate);
  for (double candidate : TowardsTarget(c.input.voltage, 0.0)) (out.push_back(c), out.back().input.voltage = candidate);
  for (double candidate : TowardsTarget(c.input.disturbance_force, 0.0))
    (out.push_back(c), out.back().input.disturbance_force = candidate);
  return rc::seq::fromContainer(std::move(out));
}

rc::Gen<DynamicCase> DynamicCases() {
  return rc::Gen<DynamicCase>([](const rc::Random& random, int) {
    return rc::shrinkable::shrinkRecur(DrawDynamicCase(random), &ShrinkDynamicCase);
  });
}

TEST_CASE("property: the dynamic model's energy balance closes at random designs - states and inputs",
          "[property][dynamics][energy]") {
  // d/dt(stored energy), by a Jet along the state derivative, equals V i − losses − Fc a θ'
  // + Fd a θ' + (Km − Kb) i ωm (model/actuator_dynamics.hpp), to 1e-9 of the largest power
  // that enters the sum (each term and the internal powers Km i ωm, Tmo ωm, Ms θ', ...).
  using J = ceres::Jet<double, 1>;
  CheckProperty("energy balance", kQuasiStaticDesigns, [] {
    const DynamicCase c = *DynamicCases();
    RC_PRE(IsValidDynamics(c));
    const auto& p = c.design.params;
    const auto& d = c.dynamics;
    const ActuatorForces<double> f = EvaluateActuatorForces(p, d, c.state, c.input);
    const PowerFlows<double> w = EvaluatePowerFlows(p, d, c.state, c.input, f);
    const ActuatorState<double> rate = ActuatorStateDerivative(p, d, c.state, c.input);
    ActuatorParams<J> pj = CastParams<J>(p);
    DynamicsParams<J> dj;
    {
      std::vector<double> values;
      auto copy = d;
      VisitFields(copy, [&](const char*, double& x, const FieldInfo&) { values.push_back(x); });
      std::size_t k = 0;
      VisitFields(dj, [&](const char*, J& x, const FieldInfo&) { x = J(values[k++]); });
      dj.friction_law = d.friction_law;
      dj.end_stop_model = d.end_stop_model;
    }
    ActuatorState<J> xj{J(c.state.motor_angle, 0), J(c.state.motor_speed, 0), J(c.state.current, 0)};
    xj.motor_angle.v[0] = rate.motor_angle;
    xj.motor_speed.v[0] = rate.motor_speed;
    xj.current.v[0] = rate.current;
    const ActuatorForces<J> fj =
        EvaluateActuatorForces(pj, dj, xj, ActuatorInput<J>{J(c.input.voltage), J(c.input.disturbance_force)});
    const double stored_rate = StoredEnergy(pj, xj, fj).v[0];
    const double supplied = w.electrical_input + w.disturbance_power + w.conversion_mismatch - w.resistive_loss -
                            w.motor_viscous_loss - w.lever_damping_loss - w.screw_friction_loss -
                            w.end_stop_damping_loss - w.diaphragm_power;
    const double omega = c.state.motor_speed;
    const double lever_cosine = std::cos(f.lever_angle);
    const double inertia_coefficient = lever_cosine * lever_cosine / p.lever.slider_arm * p.lever.inertia * f.transmission;  // A
    const double scale =
        std::abs(w.electrical_input) + std::abs(w.disturbance_power) + std::abs(w.conversion_mismatch) +
        std::abs(w.resistive_loss) + std::abs(w.motor_viscous_loss) + std::abs(w.lever_damping_loss) +
        std::abs(w.screw_friction_loss) + std::abs(w.end_stop_damping_loss) + std::abs(w.diaphragm_power) +
        std::abs(p.motor.torque_constant * c.state.current * omega) + std::abs(p.motor.back_emf_constant * c.state.current * omega) +
        std::abs(f.motor_load_torque * omega) + std::abs(p.screw.acting_radius * f.lead_tangent * f.slider_force * omega) +
        std::abs(f.spring_moment * f.lever_rate) + std::abs(f.end_stop_torque * omega) +
        std::abs(p.motor.rotor_inertia * omega * rate.motor_speed) +
        std::abs(p.lever.inertia * f.lever_rate * (f.transmission * rate.motor_speed)) +
        std::abs(p.lever.inertia * f.lever_rate * fj.transmission.v[0] * omega) +
        std::abs(p.motor.coil_inductance * c.state.current * rate.current) +
        // the reflected-inertia power before its cancellation: Tmo = rm G (A ωm' + B), and
        // A ωm' and B nearly cancel where G is large (near self-locking)
        std::abs(p.screw.acting_radius * f.screw_torque_ratio * omega) *
            (std::abs(inertia_coefficient * rate.motor_speed) + std::abs(f.slider_force - inertia_coefficient * rate.motor_speed));
    RC_TAG(FrictionLawName(d.friction_law));
    RC_LOG() << "stored energy rate " << stored_rate << " W, supplied " << supplied << " W, scale " << scale << " W\n";
    RC_ASSERT(std::isfinite(stored_rate));
    RC_ASSERT(std::abs(stored_rate - supplied) <= 1e-9 * scale);
  });
}

TEST_CASE("property: the dynamic model's screw friction never produces energy", "[property][dynamics][energy]") {
  // Pfriction = (Tmo − rm tan αb Fm) ωm ≥ 0 (model/actuator_dynamics.hpp), except inside the
  // Karnopp stick band |ωm| < e0, where the screw slides the way of the excess torque, not
  // of ωm (docs/model.md).
  // With μBk > tan αb and a large reflected lever inertia the exact law has no consistent
  // sliding solution for one of the signs of Fm (Painlevé's paradox: Im + rm G A < 0 for
  // G = tan(αb − atan μ) < 0), and the two fixed-point passes returned Fm with the sign
  // opposite to the one its friction coefficient assumed: friction delivered power. Such
  // designs are refused for the dynamic model (ValidateDynamics), so they are not drawn.
  CheckProperty("dynamic friction dissipates", kQuasiStaticDesigns, [] {
    const DynamicCase c = *DynamicCases();
    RC_PRE(IsValidDynamics(c));
    const auto& p = c.design.params;
    const auto& d = c.dynamics;
    RC_PRE(d.friction_law != FrictionLaw::stick_slip || std::abs(c.state.motor_speed) >= d.friction.stick_velocity_window);
    const ActuatorForces<double> f = EvaluateActuatorForces(p, d, c.state, c.input);
    const PowerFlows<double> w = EvaluatePowerFlows(p, d, c.state, c.input, f);
    RC_TAG(FrictionLawName(d.friction_law));
    const double scale = std::abs(f.motor_load_torque * c.state.motor_speed) +
                         std::abs(p.screw.acting_radius * f.lead_tangent * f.slider_force * c.state.motor_speed);
    RC_LOG() << "friction power " << w.screw_friction_loss << " W: Tmo " << f.motor_load_torque << " N*m, Fm "
             << f.slider_force << " N, G " << f.screw_torque_ratio << ", tan ab " << f.lead_tangent << ", motor acceleration "
             << f.motor_acceleration << " rad/s^2\n";
    RC_ASSERT(w.screw_friction_loss >= -1e-12 * scale);
  });
}

}  // namespace model_property_test
