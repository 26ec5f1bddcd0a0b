// Clutch diaphragm spring force-travel laws, eqs. (15)-(16) of Liu et al. 2017.
// The paper writes both with piston travel lp in mm; clutchopt keeps SI inside:
//   (15)  Fc = Σ_{k=0..10} c_k (lp / 1 mm)^k        piston force [N], c_k in N
//         (the paper's degree-5 form without intercept: p1..p5 = c5..c1, c0 = 0)
//   (16)  Fn = a1 [ x − (1 − exp(−a3 x)) / a3 ] · (0.5 tanh(g x) + 0.5),  x = lp − a2
//         a1 [N/m] asymptotic stiffness, a2 [m] kiss point, a3 [1/m] > 0, g [1/m] gate
//         gain (the paper's 100 /mm = 1e5 /m): zero value and slope at the kiss point.
// Fc is the force the piston needs (it loads the lever); Fn is the clamp force (output).
// docs/model.md decision: the paper gives no coefficients; the defaults below reproduce its
// stated shapes, 3000 N at a 36 rad motor angle and ~30 % torque saving at 3000 N.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "model/field_info.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// Highest polynomial degree of the piston-force law (15).
inline constexpr std::size_t kPistonForceMaxDegree = 10;
/// Travel unit of the polynomial (15): coefficients multiply (lp / 1 mm)^k.
inline constexpr double kPistonForceTravelUnit = 1e-3;  // [m]

template <class T>
struct DiaphragmParams {
  /// c_k, piston-force coefficients [N] of (lp / 1 mm)^k, k = 0..10; each in [-1e7, 1e7].
  std::array<T, kPistonForceMaxDegree + 1> piston_force_coefficients{
      T(0.0), T(70.0), T(26.28915354), T(-2.99166989), T(0.19183027), T(-0.00462455),
      T(0.0), T(0.0), T(0.0), T(0.0), T(0.0)};
  /// a1, asymptotic normal-force stiffness [N/m], (0, 1e8].
  T normal_force_stiffness{525.0e3};
  /// a2, kiss point: piston travel where the plates start to clamp [m], [0, 0.05].
  T kiss_point{1.6e-3};
  /// a3, curvature of the approach to a1 [1/m], (0, 1e6].
  T normal_force_curvature{3.0e3};
  /// g, gain of the tanh gate at the kiss point [1/m], (0, 1e8]; paper: 100 /mm.
  T gate_gain{1.0e5};
  /// Largest piston travel where the laws are valid (data range) [m], (0, 0.1].
  T valid_travel_max{10e-3};
};

template <class T, class Visitor>
void VisitFields(DiaphragmParams<T>& p, Visitor&& visit) {
  static constexpr const char* kNames[kPistonForceMaxDegree + 1] = {
      "piston_force_c0", "piston_force_c1", "piston_force_c2", "piston_force_c3",
      "piston_force_c4", "piston_force_c5", "piston_force_c6", "piston_force_c7",
      "piston_force_c8", "piston_force_c9", "piston_force_c10"};
  static constexpr const char* kSymbols[kPistonForceMaxDegree + 1] = {
      "c0", "c1 (p5)", "c2 (p4)", "c3 (p3)", "c4 (p2)", "c5 (p1)", "c6", "c7", "c8", "c9", "c10"};
  for (std::size_t k = 0; k <= kPistonForceMaxDegree; ++k) {
    visit(p.piston_force_coefficients[k],
          FieldInfo{kNames[k], kSymbols[k], "N", -1e7, 1e7, "piston-force coefficient of (lp/1mm)^k, eq. (15)"});
  }
  visit(p.normal_force_stiffness, FieldInfo{"normal_force_stiffness", "a1", "N/m", 1e-6, 1e8, "asymptotic normal-force stiffness, eq. (16)"});
  visit(p.kiss_point, FieldInfo{"kiss_point", "a2", "m", 0.0, 0.05, "kiss point travel, eq. (16)"});
  visit(p.normal_force_curvature, FieldInfo{"normal_force_curvature", "a3", "1/m", 1e-6, 1e6, "curvature of the normal-force law, eq. (16)"});
  visit(p.gate_gain, FieldInfo{"gate_gain", "g", "1/m", 1e-6, 1e8, "tanh gate gain at the kiss point (paper 100/mm)"});
  visit(p.valid_travel_max, FieldInfo{"valid_travel_max", "lp_max", "m", 1e-6, 0.1, "largest piston travel where the laws hold"});
}

/// The default diaphragm with a monotone rising ("upward") piston-force characteristic.
template <class T>
DiaphragmParams<T> UpwardDiaphragm() {
  return DiaphragmParams<T>{};
}

/// The default "downward" diaphragm: Fc falls between about 1.6 and 5.5 mm, rises after.
template <class T>
DiaphragmParams<T> DownwardDiaphragm() {
  DiaphragmParams<T> p;
  p.piston_force_coefficients = {T(0.0),      T(2304.15), T(-1318.47), T(319.038), T(-35.7441), T(1.53738),
                                 T(0.0),      T(0.0),     T(0.0),      T(0.0),     T(0.0)};
  p.valid_travel_max = T(8.5e-3);
  return p;
}

/// Named diaphragms: "upward", "downward". Throws std::invalid_argument otherwise.
template <class T>
DiaphragmParams<T> NamedDiaphragm(const std::string& name) {
  if (name == "upward") return UpwardDiaphragm<T>();
  if (name == "downward") return DownwardDiaphragm<T>();
  throw std::invalid_argument("unknown diaphragm '" + name + "'; expected one of: upward, downward");
}

/// The diaphragm values a user set explicitly (in [parameters], a parameter file or `--set`),
/// each by its field name of VisitFields ("valid_travel_max") and its value in the field's SI
/// unit. A section, variant or scenario that names a diaphragm takes that diaphragm's laws
/// and keeps these, as the study's `diaphragm = NAME` does (docs/reliability.md, "A named
/// diaphragm keeps the values you set").
struct UserDiaphragmValues {
  std::vector<std::pair<std::string, double>> fields;  ///< field name, value [the field's unit]
};

/// NAME's diaphragm (NamedDiaphragm) with the user's values applied on top of it. Throws
/// std::invalid_argument for an unknown name or field.
template <class T>
DiaphragmParams<T> NamedDiaphragm(const std::string& name, const UserDiaphragmValues& user) {
  DiaphragmParams<T> p = NamedDiaphragm<T>(name);
  for (const auto& [field, value] : user.fields) {
    bool found = false;
    VisitFields(p, [&](T& x, const FieldInfo& info) {
      if (field == info.name) x = T(value), found = true;
    });
    if (!found) throw std::invalid_argument("unknown diaphragm field '" + field + "'");
  }
  return p;
}

/// (15): Fc [N] at piston travel lp [m] (Horner in lp / 1 mm). Horner's steps over leading
/// zero coefficients (c6..c10 of the paper's degree 5) give 0 · x + 0 = 0 exactly for a
/// finite x, so a double starts at the highest nonzero coefficient: the same value in half
/// the steps of a degree-5 law (a Jet or a non-finite travel takes every step).
template <class T>
T PistonForce(const DiaphragmParams<T>& p, const T& piston_travel) {
  const T x = piston_travel / kPistonForceTravelUnit;
  std::size_t top = kPistonForceMaxDegree;
  if constexpr (std::is_same_v<T, double>) {
    std::size_t highest = kPistonForceMaxDegree;
    while (highest > 0 && p.piston_force_coefficients[highest] == 0.0) --highest;
    if (std::isfinite(x) && p.piston_force_coefficients[highest] != 0.0) top = highest;  // all zero: every step (the sign of 0)
  }
  T sum = p.piston_force_coefficients[top];
  for (std::size_t k = top; k-- > 0;) sum = sum * x + p.piston_force_coefficients[k];
  return sum;
}

/// dFc/dlp [N/m], the diaphragm's piston stiffness (negative on a "downward" branch).
template <class T>
T PistonForceSlope(const DiaphragmParams<T>& p, const T& piston_travel) {
  const T x = piston_travel / kPistonForceTravelUnit;
  T sum = T(double(kPistonForceMaxDegree)) * p.piston_force_coefficients[kPistonForceMaxDegree];
  for (std::size_t k = kPistonForceMaxDegree - 1; k >= 1; --k) sum = sum * x + T(double(k)) * p.piston_force_coefficients[k];
  return sum / kPistonForceTravelUnit;
}

/// (16): Fn [N] at piston travel lp [m].
/// Before the kiss point (x = lp − a2 < 0) with a3 |x| > 709, e^(−a3 x) overflows while the
/// gate ½ tanh(g x) + ½ rounds to 0, and the product was inf · 0 = NaN (found by the
/// property tests: a3 = 1e6 /m at lp = 0). There the same product is formed with the
/// exponentials combined, gate = 1 / (1 + e^(2 g |x|)):
///   shape · gate = x gate + (e^(a3 |x|) − 1) gate / a3,
///   e^(a3 |x|) gate = exp(a3 |x| − 2 g |x| − log1p(e^(−2 g |x|))),
/// finite because Validate requires a3 < 2 g. Wherever the plain form is finite it is
/// used unchanged (the same bits as before).
template <class T>
T NormalForce(const DiaphragmParams<T>& p, const T& piston_travel) {
  using std::exp;
  using std::log1p;
  using std::tanh;
  const T x = piston_travel - p.kiss_point;
  const T a3 = p.normal_force_curvature;
  const T shape = x - (T(1.0) - exp(-a3 * x)) / a3;
  const T gate = T(0.5) * tanh(p.gate_gain * x) + T(0.5);
  const T force = p.normal_force_stiffness * shape * gate;
  if (std::isfinite(ValueOf(force)) || !(ValueOf(x) < 0.0)) return force;
  const T distance = -x;  // |x| [m]
  const T twice_gate_exponent = T(2.0) * p.gate_gain * distance;
  const T log_gate = -twice_gate_exponent - log1p(exp(-twice_gate_exponent));
  const T gate_combined = exp(log_gate);
  return p.normal_force_stiffness * (x * gate_combined + (exp(a3 * distance + log_gate) - gate_combined) / a3);
}

/// How far past the kiss point [m] the inverse of (16) searches. The inverse is a
/// mathematical one (the dynamics may ask for a travel past the data); what a design can be
/// asked for as input is MaxReachableNormalForce, within the valid travel.
inline constexpr double kNormalForceSearchTravel_m = 10.0;

/// The largest normal force Fn [N] a design can be asked for: Fn (16) at
/// diaphragm.valid_travel_max, the end of the travel where the laws hold (Fn rises
/// monotonically past the kiss point, so every force up to it is reached within the valid
/// travel). A target above it is refused as input: beyond the data the law is an
/// extrapolation, and the figures computed there (a margin of -7e12 N at 3 m of travel) were
/// reported as results.
template <class T>
double MaxReachableNormalForce(const DiaphragmParams<T>& p) {
  DiaphragmParams<double> pd;
  pd.normal_force_stiffness = ValueOf(p.normal_force_stiffness);
  pd.kiss_point = ValueOf(p.kiss_point);
  pd.normal_force_curvature = ValueOf(p.normal_force_curvature);
  pd.gate_gain = ValueOf(p.gate_gain);
  return NormalForce(pd, ValueOf(p.valid_travel_max));
}

/// Inverse of (16): the piston travel lp [m] at which Fn equals target [N]; the kiss
/// point for a target ≤ 0. Fn rises monotonically past the kiss point, so bisection on
/// the double values brackets the root; one Newton step in T then carries exact
/// derivatives through (implicit function theorem: the residual is zero at the root).
/// Throws std::domain_error when the target is not reached within kNormalForceSearchTravel_m.
template <class T>
T PistonTravelForNormalForce(const DiaphragmParams<T>& p, const T& target) {
  if (!(ValueOf(target) > 0.0)) return p.kiss_point;
  DiaphragmParams<double> pd;
  pd.normal_force_stiffness = ValueOf(p.normal_force_stiffness);
  pd.kiss_point = ValueOf(p.kiss_point);
  pd.normal_force_curvature = ValueOf(p.normal_force_curvature);
  pd.gate_gain = ValueOf(p.gate_gain);
  const double goal = ValueOf(target);
  double low = pd.kiss_point;
  double step = 1e-3;
  double high = low + step;
  const double limit = pd.kiss_point + kNormalForceSearchTravel_m;
  while (NormalForce(pd, high) < goal) {
    if (high >= limit) {
      char text[200];
      std::snprintf(text, sizeof text, "the normal force %g N is not reached within %g m of piston travel past the kiss point "
                    "(at most %g N)", goal, kNormalForceSearchTravel_m, NormalForce(pd, limit));
      throw std::domain_error(text);
    }
    low = high;
    step *= 2.0;
    high = std::min(low + step, limit);
  }
  for (int iteration = 0; iteration < 200 && high - low > 1e-15 * (1.0 + high); ++iteration) {
    const double middle = 0.5 * (low + high);
    (NormalForce(pd, middle) < goal ? low : high) = middle;
  }
  const T travel(0.5 * (low + high));
  // dFn/dlp by the analytic derivative of (16) for the Newton step.
  using std::exp;
  using std::tanh;
  const T x = travel - p.kiss_point;
  const T a3 = p.normal_force_curvature;
  const T shape = x - (T(1.0) - exp(-a3 * x)) / a3;
  const T th = tanh(p.gate_gain * x);
  const T gate = T(0.5) * th + T(0.5);
  const T slope = p.normal_force_stiffness *
                  ((T(1.0) - exp(-a3 * x)) * gate + shape * T(0.5) * p.gate_gain * (T(1.0) - th * th));
  return travel - (NormalForce(p, travel) - target) / slope;
}

/// The largest piston force Fc (15) [N] the inverse of (15) reaches: the largest Fc at the
/// points it scans in [0, valid_travel_max] (PistonTravelForPistonForce brackets a target
/// exactly when one of them reaches it).
inline constexpr int kPistonForceScanSteps = 2000;
template <class T>
double MaxReachablePistonForce(const DiaphragmParams<T>& p) {
  DiaphragmParams<double> pd;
  for (std::size_t k = 0; k <= kPistonForceMaxDegree; ++k) pd.piston_force_coefficients[k] = ValueOf(p.piston_force_coefficients[k]);
  const double end = ValueOf(p.valid_travel_max);
  double largest = PistonForce(pd, 0.0);
  for (int step = 1; step <= kPistonForceScanSteps; ++step) largest = std::max(largest, PistonForce(pd, end * step / kPistonForceScanSteps));
  return largest;
}

/// Inverse of (15): the smallest piston travel lp in [0, valid_travel_max] [m] at which
/// Fc equals target [N]. Fc need not be monotone (a "downward" diaphragm has up to three
/// travels for one force); the first crossing from the open position is the one an
/// engaging actuator reaches. A scan brackets it, bisection on the double values refines
/// it, and one Newton step in T carries exact derivatives. Throws std::domain_error when
/// the force is not reached within the valid range.
template <class T>
T PistonTravelForPistonForce(const DiaphragmParams<T>& p, const T& target) {
  DiaphragmParams<double> pd;
  for (std::size_t k = 0; k <= kPistonForceMaxDegree; ++k) pd.piston_force_coefficients[k] = ValueOf(p.piston_force_coefficients[k]);
  const double goal = ValueOf(target);
  const double end = ValueOf(p.valid_travel_max);
  constexpr int kScanSteps = kPistonForceScanSteps;
  double low = 0.0;
  if (PistonForce(pd, low) - goal >= 0.0) return T(0.0);  // reached at the open position already
  double high = low;
  bool bracketed = false;
  for (int step = 1; step <= kScanSteps && !bracketed; ++step) {
    high = end * step / kScanSteps;
    if (PistonForce(pd, high) - goal >= 0.0) {
      bracketed = true;
    } else {
      low = high;
    }
  }
  if (!bracketed) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the piston force %g N is not reached within the diaphragm's valid travel (diaphragm.valid_travel_max = %g mm)",
                  goal, end * 1e3);
    throw std::domain_error(text);
  }
  for (int iteration = 0; iteration < 200 && high - low > 1e-15 * (1.0 + high); ++iteration) {
    const double middle = 0.5 * (low + high);
    (PistonForce(pd, middle) < goal ? low : high) = middle;
  }
  const T travel(0.5 * (low + high));
  return travel - (PistonForce(p, travel) - target) / PistonForceSlope(p, travel);
}

}  // namespace clutchopt
