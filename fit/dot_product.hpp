// Σ a_i b_i with four partial sums: independent chains the compiler can vectorise (a single
// running sum is bound by the latency of one addition per element). Hand-written because
// Eigen's dot product of mapped arrays sums in another order (the row-block QR's results
// are fixed by this one) and this is the inner loop of the polynomial fits.
#pragma once

#include <cstddef>

namespace clutchopt::fit {

inline double Dot(const double* a, const double* b, std::size_t n) {
  double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    s0 += a[i] * b[i];
    s1 += a[i + 1] * b[i + 1];
    s2 += a[i + 2] * b[i + 2];
    s3 += a[i + 3] * b[i + 3];
  }
  for (; i < n; ++i) s0 += a[i] * b[i];
  return (s0 + s1) + (s2 + s3);
}

}  // namespace clutchopt::fit
