// Scalar-generic helpers shared by the model: the model is templated on its scalar type T
// (double, or ceres::Jet<double, N> for automatic differentiation) and must not depend on
// Ceres itself, so these helpers recognise a Jet by its value member `a`.
#pragma once

#include <limits>
#include <type_traits>

namespace clutchopt {

/// The double value of a scalar: the number itself, or a Jet's value part (recursively).
template <class T>
double ValueOf(const T& x) {
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<double>(x);
  } else {
    return ValueOf(x.a);
  }
}

/// NaN in the value and (for a Jet) in every derivative part: a quantity not computed.
template <class T>
T NotANumber() {
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  if constexpr (std::is_arithmetic_v<T>) {
    return static_cast<T>(nan);
  } else {
    T x(nan);
    x.v.setConstant(nan);
    return x;
  }
}

}  // namespace clutchopt
