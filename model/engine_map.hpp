// Engine brake torque map Te = f(TP, θe'), eq. (23) of Liu et al. 2017. The paper gives
// no engine; docs/model.md asks for a published ~1.9 L gasoline engine, blended by throttle
// with closed-throttle drag, with idle.
//
// Source of the data (numbers only, re-entered here):
//  - Full-load (wide-open-throttle) torque: ADVISOR 2003 data file FC_SI95.m, "Saturn
//    1.9L (95kW) DOHC SI Engine" (T. Markel, NREL, 1998), from D. J. Reilly et al.,
//    "Saturn DOHC and SOHC Four Cylinder Engines", SAE Technical Paper 910676 (1991):
//    fc_max_trq = [7.2 8.6 9.4 10.15 10.6 10.4 10.2 10.25 10.6 10.55 10.3 9.7] bar BMEP
//    × 15.6 N·m/bar at 500, 1000, ..., 6000 rpm (112.3 ... 165.4 N·m; 165 N·m at 4800 rpm).
//  - Closed-throttle (motoring) torque: the correlation used by the same ADVISOR files
//    (JDMA, 1998), for displacement Vd = 1.9 L:
//      Tct(ω) = −(4.448/3.281) Vd[L] (61.02/24) (9 r² + 14 r) [N·m],  r = ω / ω(6000 rpm)
//    (−48 N·m at 2500 rpm, −151 N·m at 6000 rpm).
//
// Model (clutchopt decisions, each a parameter):
//   Te = Tct(ω) + λ (Tfull(ω) − Tct(ω))                                  [N·m]
//   λ  = λTP + (1 − λTP) g,   λTP = 1 − (1 − TP)^γ,   g = 1 − exp(−kidle S(ωidle − ω))
//  - λTP, the load fraction at throttle TP ∈ [0, 1]: γ = 1 blends linearly; the default
//    γ = 2 makes the load saturate as the throttle opens, as the airflow of a throttle
//    plate does once the manifold pressure nears ambient (λTP(25 %) = 0.44, 45 N·m at
//    2500 rpm; the linear blend would give 5 N·m, too little to accelerate a 1400 kg car).
//  - g, an idle governor: it opens the throttle when the speed falls below ωidle.
//    S is max(0, ·) in the exact variant and the softplus w ln(1 + exp(x / w)) with the
//    named width w [rad/s] in the smooth variant (g is a smooth saturating function, so
//    λ ≤ 1 without a clamp).
//  - Tfull between the tabulated speeds: cubic Hermite with finite-difference slopes
//    (C¹, through every point); held constant outside 500-6000 rpm (no rev limiter; the
//    shift scenarios stay between 1400 and 2600 rpm).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "model/field_info.hpp"
#include "model/scalar.hpp"

namespace clutchopt {

/// rad/s per rpm.
inline constexpr double kRadPerSecondPerRpm = 3.14159265358979323846 / 30.0;

/// Tabulated full-load torque of the Saturn 1.9 L DOHC engine (ADVISOR FC_SI95.m).
struct FullLoadCurve {
  static constexpr std::size_t kPoints = 12;
  static constexpr std::array<double, kPoints> speed_rpm = {500, 1000, 1500, 2000, 2500, 3000,
                                                            3500, 4000, 4500, 5000, 5500, 6000};
  static constexpr std::array<double, kPoints> bmep_bar = {7.2, 8.6, 9.4, 10.15, 10.6, 10.4,
                                                           10.2, 10.25, 10.6, 10.55, 10.3, 9.7};
  static constexpr double torque_per_bar = 15.6;  // [N·m/bar], ADVISOR's conversion (165 N·m / 10.6 bar)
};

template <class T>
struct EngineParams {
  /// TP, throttle position [1], [0, 1]. Paper's shift: 25 %.
  T throttle{0.25};
  /// γ, throttle progression of λTP = 1 − (1 − TP)^γ [1], [0.2, 10]; 1 = linear blend.
  T throttle_progression{2.0};
  /// Scale of the full-load curve [1], (0, 10] (1 = the Saturn 1.9 L engine).
  T full_load_scale{1.0};
  /// Vd, displacement in the closed-throttle correlation [m³], [0, 0.02]; 1.9 L.
  T displacement{1.9e-3};
  /// ωidle, idle speed [rad/s], [0, 300]; 800 rpm.
  T idle_speed{800.0 * kRadPerSecondPerRpm};
  /// kidle, idle-governor gain [s/rad], [0, 10].
  T idle_gain{0.05};
  /// w, smoothing width of the idle governor's max(0, ·) [rad/s], (0, 100].
  T idle_smoothing{2.0};
};

template <class T, class Visitor>
void VisitFields(EngineParams<T>& p, Visitor&& visit) {
  visit(p.throttle, FieldInfo{"throttle", "TP", "1", 0.0, 1.0, "throttle position, eq. (23)"});
  visit(p.throttle_progression, FieldInfo{"throttle_progression", "gamma", "1", 0.2, 10.0, "load fraction 1-(1-TP)^gamma; 1 = linear"});
  visit(p.full_load_scale, FieldInfo{"full_load_scale", "s_full", "1", 1e-6, 10.0, "scale of the Saturn 1.9 L full-load curve"});
  visit(p.displacement, FieldInfo{"displacement", "Vd", "m^3", 0.0, 0.02, "displacement in the closed-throttle correlation"});
  visit(p.idle_speed, FieldInfo{"idle_speed", "w_idle", "rad/s", 0.0, 300.0, "idle speed"});
  visit(p.idle_gain, FieldInfo{"idle_gain", "k_idle", "s/rad", 0.0, 10.0, "idle governor gain"});
  visit(p.idle_smoothing, FieldInfo{"idle_smoothing", "w", "rad/s", 1e-9, 100.0, "smoothing width of the idle governor"});
}

/// Full-load torque Tfull [N·m] at engine speed ω [rad/s] (C¹ cubic Hermite, held outside).
template <class T>
T FullLoadTorque(const EngineParams<T>& p, const T& engine_speed) {
  constexpr auto& rpm = FullLoadCurve::speed_rpm;
  constexpr auto& bmep = FullLoadCurve::bmep_bar;
  constexpr std::size_t n = FullLoadCurve::kPoints;
  const double scale = FullLoadCurve::torque_per_bar;
  const double w = ValueOf(engine_speed) / kRadPerSecondPerRpm;
  if (w <= rpm[0]) return p.full_load_scale * T(scale * bmep[0]);
  if (w >= rpm[n - 1]) return p.full_load_scale * T(scale * bmep[n - 1]);
  std::size_t k = 0;
  while (w > rpm[k + 1]) ++k;
  auto slope = [&](std::size_t i) {  // [bar/rpm]
    if (i == 0) return (bmep[1] - bmep[0]) / (rpm[1] - rpm[0]);
    if (i == n - 1) return (bmep[n - 1] - bmep[n - 2]) / (rpm[n - 1] - rpm[n - 2]);
    return (bmep[i + 1] - bmep[i - 1]) / (rpm[i + 1] - rpm[i - 1]);
  };
  const double width = rpm[k + 1] - rpm[k];
  const T s = (engine_speed / kRadPerSecondPerRpm - T(rpm[k])) / width;
  const T s2 = s * s;
  const T s3 = s2 * s;
  const T value = (T(2.0) * s3 - T(3.0) * s2 + T(1.0)) * bmep[k] + (s3 - T(2.0) * s2 + s) * (width * slope(k)) +
                  (T(-2.0) * s3 + T(3.0) * s2) * bmep[k + 1] + (s3 - s2) * (width * slope(k + 1));
  return p.full_load_scale * scale * value;
}

/// Closed-throttle (motoring) torque Tct [N·m] ≤ 0 at ω [rad/s]: the JDMA correlation.
template <class T>
T ClosedThrottleTorque(const EngineParams<T>& p, const T& engine_speed) {
  const double foot_pound = 4.448 / 3.281;                // N·m per ft·lbf
  const double cubic_inch_per_litre = 61.02;
  const double reference_speed = 6000.0 * kRadPerSecondPerRpm;  // [rad/s]
  const T r = engine_speed / reference_speed;
  const T displacement_litre = p.displacement / 1e-3;
  return -foot_pound * displacement_litre * (cubic_inch_per_litre / 24.0) * (T(9.0) * r * r + T(14.0) * r);
}

/// λTP = 1 − (1 − TP)^γ [1].
template <class T>
T ThrottleLoadFraction(const EngineParams<T>& p) {
  using std::pow;
  return T(1.0) - pow(T(1.0) - p.throttle, p.throttle_progression);
}

/// Idle-governor opening g ∈ [0, 1) at ω [rad/s]; smooth (softplus) or exact (max).
template <class T>
T IdleGovernorFraction(const EngineParams<T>& p, const T& engine_speed, bool smooth = true) {
  using std::exp;
  using std::log;
  const T deficit = p.idle_speed - engine_speed;
  T positive;
  if (smooth) {
    const T z = deficit / p.idle_smoothing;
    // softplus, written to avoid overflow for large z
    positive = ValueOf(z) > 30.0 ? deficit : p.idle_smoothing * log(T(1.0) + exp(z));
  } else {
    positive = ValueOf(deficit) > 0.0 ? deficit : T(0.0);
  }
  return T(1.0) - exp(-p.idle_gain * positive);
}

/// (23): engine brake torque Te [N·m] at the throttle p.throttle and speed ω [rad/s].
template <class T>
T EngineTorque(const EngineParams<T>& p, const T& engine_speed, bool smooth = true) {
  const T closed = ClosedThrottleTorque(p, engine_speed);
  const T full = FullLoadTorque(p, engine_speed);
  const T lambda_throttle = ThrottleLoadFraction(p);
  const T lambda = lambda_throttle + (T(1.0) - lambda_throttle) * IdleGovernorFraction(p, engine_speed, smooth);
  return closed + lambda * (full - closed);
}

/// Throws std::invalid_argument naming "engine.field", the range and the value.
inline void ValidateEngine(const EngineParams<double>& params) {
  auto p = params;
  VisitFields(p, [](double& x, const FieldInfo& info) {
    if (!std::isfinite(x) || x < info.lower || x > info.upper) {
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%g", x);
      throw std::invalid_argument(std::string("engine.") + info.name + ": value " + buffer +
                                  " is out of range; allowed " + RangeText(info));
    }
  });
}

}  // namespace clutchopt
