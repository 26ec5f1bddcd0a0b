// The rotating preloaded aiding spring, eqs. (11)-(13) of Liu et al. 2017 (Fig. 6).
// The spring runs from the fixed pivot D to the attachment B on the lever; it is
// compressed by the preload Fp at θ = 0, where it lies along DO and gives no moment.
//   (12)  ls² = l2² + l0² − 2 l2 l0 cos θ                spring length |DB| [m]
//   (11)  Fs = Fp − Ks (ls − (l2 − l0))                  compression force [N]
//   (13)  sin α = l0 sin θ / ls                          α angle at D between DO and DB
// Spring moment on the lever about O: Ms = Fs l2 sin α [N·m], the aiding moment.
// Energy: with Δ = ls − (l2 − l0), U(θ) = −Fp Δ + ½ Ks Δ²  [J] (U = 0 at θ = 0), and
//   −dU/dθ = (Fp − Ks Δ) dls/dθ = Fs l2 l0 sin θ / ls = Fs l2 sin α = Ms.
#pragma once

#include <cmath>

#include "model/field_info.hpp"
#include "model/lever.hpp"

namespace clutchopt {

template <class T>
struct SpringParams {
  /// Fp, spring preload at θ = 0 [N], [0, 1e5].
  T preload{3500.0};
  /// Ks, spring stiffness [N/m], [0, 1e9]. Table 3 prints 7e7; docs/model.md decision: 7e4.
  T stiffness{7e4};
};

template <class T, class Visitor>
void VisitFields(SpringParams<T>& p, Visitor&& visit) {
  visit(p.preload, FieldInfo{"preload", "Fp", "N", 0.0, 1e5, "aiding-spring preload at theta = 0"});
  visit(p.stiffness, FieldInfo{"stiffness", "Ks", "N/m", 0.0, 1e9, "aiding-spring stiffness (Table 3 prints 7e7; default 7e4)"});
}

/// (12): ls [m] from cos θ [1] (for a caller that has cos θ already; the same value as
/// SpringLength bit for bit).
template <class T>
T SpringLengthFromCosine(const LeverParams<T>& lever, const T& lever_cosine) {
  using std::sqrt;
  const T& l2 = lever.spring_pivot_distance;
  const T& l0 = lever.spring_attachment_arm;
  return sqrt(l2 * l2 + l0 * l0 - T(2.0) * l2 * l0 * lever_cosine);
}

/// (12): ls [m] at lever angle θ [rad].
template <class T>
T SpringLength(const LeverParams<T>& lever, const T& lever_angle) {
  using std::cos;
  return SpringLengthFromCosine(lever, T(cos(lever_angle)));
}

/// Δ = ls − (l2 − l0), spring extension from its θ = 0 length [m].
template <class T>
T SpringExtension(const LeverParams<T>& lever, const T& lever_angle) {
  return SpringLength(lever, lever_angle) - (lever.spring_pivot_distance - lever.spring_attachment_arm);
}

/// (11): Fs [N] from the spring length ls [m] (SpringLength): the same expression as
/// SpringForce, for a caller that has ls already.
template <class T>
T SpringForceFromLength(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& spring_length) {
  return spring.preload - spring.stiffness * (spring_length - (lever.spring_pivot_distance - lever.spring_attachment_arm));
}

/// (13): sin α = l0 sin θ / ls [1] from ls [m] and sin θ [1] (SpringAngleSine without θ).
template <class T>
T SpringAngleSineFromLength(const LeverParams<T>& lever, const T& spring_length, const T& lever_sine) {
  return lever.spring_attachment_arm * lever_sine / spring_length;
}

/// (11): Fs [N], positive in compression (pushing B away from D).
template <class T>
T SpringForce(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& lever_angle) {
  return spring.preload - spring.stiffness * SpringExtension(lever, lever_angle);
}

/// (13): sin α [1].
template <class T>
T SpringAngleSine(const LeverParams<T>& lever, const T& lever_angle) {
  using std::sin;
  return lever.spring_attachment_arm * sin(lever_angle) / SpringLength(lever, lever_angle);
}

/// Ms [N·m] from the spring length ls [m] (SpringLength) and sin θ [1]: the same
/// expression as SpringMoment, for a caller that has ls and sin θ already (one sqrt, no
/// trigonometry; the same value bit for bit).
template <class T>
T SpringMomentFromLength(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& spring_length,
                         const T& lever_sine) {
  const T force = spring.preload - spring.stiffness * (spring_length - (lever.spring_pivot_distance -
                                                                        lever.spring_attachment_arm));
  return force * lever.spring_pivot_distance * (lever.spring_attachment_arm * lever_sine / spring_length);
}

/// Ms = Fs l2 sin α [N·m], the spring's moment on the lever about O (aiding when > 0).
template <class T>
T SpringMoment(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& lever_angle) {
  return SpringForce(spring, lever, lever_angle) * lever.spring_pivot_distance * SpringAngleSine(lever, lever_angle);
}

/// U [J] from the spring length ls [m] (SpringLength): the same value as SpringEnergy.
template <class T>
T SpringEnergyFromLength(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& spring_length) {
  const T extension = spring_length - (lever.spring_pivot_distance - lever.spring_attachment_arm);
  return -spring.preload * extension + T(0.5) * spring.stiffness * extension * extension;
}

/// U = −Fp Δ + ½ Ks Δ² [J], stored spring energy relative to θ = 0; Ms = −dU/dθ.
template <class T>
T SpringEnergy(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& lever_angle) {
  return SpringEnergyFromLength(spring, lever, SpringLength(lever, lever_angle));
}

}  // namespace clutchopt
