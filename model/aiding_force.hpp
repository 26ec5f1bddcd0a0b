// Equivalent aiding force of the spring at the piston, eqs. (34)-(35) of Liu et al. 2017.
//   (34)  Fseq = Fs (l2 / l1) sin α                      composed from (11)-(13) [N]
//   (35)  Fseq = [Fp − Ks l2 (r0 − 1 + s)] · (r0 sin θ / s) · (l2 / l1),
//         r0 = l0 / l2,  s = sqrt(1 + r0² − 2 r0 cos θ)   (closed form)
// (35) follows from (34) with ls = l2 s and sin α = r0 sin θ / s. Both use the printed
// piston arm l1; with PistonArmModel::virtual_work the arm is l1 / cos²θ and the
// equivalent force is the spring moment divided by that arm (AidingForce below).
#pragma once

#include <cmath>

#include "model/lever.hpp"
#include "model/spring.hpp"

namespace clutchopt {

/// (35) from cos θ and sin θ [1] (for a caller that has them; the same value as
/// AidingForceClosedForm bit for bit).
template <class T>
T AidingForceClosedFormFromTrig(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& lever_cosine,
                                const T& lever_sine) {
  using std::sqrt;
  const T ratio = lever.spring_attachment_arm / lever.spring_pivot_distance;  // r0 [1]
  const T s = sqrt(T(1.0) + ratio * ratio - T(2.0) * ratio * lever_cosine);
  return (spring.preload - spring.stiffness * lever.spring_pivot_distance * (ratio - T(1.0) + s)) *
         (ratio * lever_sine / s) * (lever.spring_pivot_distance / lever.piston_arm);
}

/// (35): Fseq [N] at lever angle θ [rad], closed form, printed piston arm l1.
template <class T>
T AidingForceClosedForm(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& lever_angle) {
  using std::cos;
  using std::sin;
  return AidingForceClosedFormFromTrig(spring, lever, T(cos(lever_angle)), T(sin(lever_angle)));
}

/// (34): Fseq [N] composed from (11)-(13), printed piston arm l1.
template <class T>
T AidingForceComposed(const SpringParams<T>& spring, const LeverParams<T>& lever, const T& lever_angle) {
  return SpringForce(spring, lever, lever_angle) * (lever.spring_pivot_distance / lever.piston_arm) *
         SpringAngleSine(lever, lever_angle);
}

/// Fseq [N] = spring moment / piston moment arm, for either PistonArmModel.
template <class T>
T AidingForce(const SpringParams<T>& spring, const LeverParams<T>& lever, PistonArmModel arm_model,
              const T& lever_angle) {
  if (arm_model == PistonArmModel::as_printed) return AidingForceClosedForm(spring, lever, lever_angle);
  return SpringMoment(spring, lever, lever_angle) / PistonMomentArm(lever, arm_model, lever_angle);
}

}  // namespace clutchopt
