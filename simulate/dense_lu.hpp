// A small dense LU with partial pivoting, in place (row-major), and its solve: the Newton
// matrices M = I − γJ of the CVODE solvers (simulate/adaptive.cpp: the block-diagonal
// solve of the augmented corrector and sizes other than 6; simulate/backward_problem.cpp:
// the adjoint's). Why by hand: CVODE calls the factorisation and the solve thousands of
// times per simulation on matrices this small, where a call into SUNDIALS' dense solver
// (built unoptimised in Debian) costs more than the arithmetic; these loops are the
// textbook Doolittle elimination. The closed loop's 6 × 6 matrix with one right-hand side
// uses Eigen's fixed-size PartialPivLU instead, faster there; SolveDenseLuColumns is faster
// than Eigen for the block solve's 8 columns (bench/bench_dense_lu.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>

namespace clutchopt {

/// Factors the n × n row-major matrix in `lu` in place: P A = L U (unit L below the
/// diagonal, U on and above). pivot[k] is the row exchanged with row k at step k. Returns 0,
/// or k + 1 when the pivot of column k is exactly 0 (CVODE's "singular, recoverable").
/// kSize > 0: n is that compile-time size (size is ignored), for unrolled loops — the
/// same operations in the same order.
template <std::size_t kSize = 0>
inline int FactorDenseLu(double* lu, std::size_t* pivot, std::size_t size) {
  const std::size_t n = kSize > 0 ? kSize : size;
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t best = k;
    for (std::size_t r = k + 1; r < n; ++r)
      if (std::abs(lu[r * n + k]) > std::abs(lu[best * n + k])) best = r;
    pivot[k] = best;
    if (lu[best * n + k] == 0.0) return static_cast<int>(k + 1);
    if (best != k)
      for (std::size_t c = 0; c < n; ++c) std::swap(lu[k * n + c], lu[best * n + c]);
    const double inverse = 1.0 / lu[k * n + k];
    for (std::size_t r = k + 1; r < n; ++r) {
      const double factor = lu[r * n + k] *= inverse;
      if (factor != 0.0)
        for (std::size_t c = k + 1; c < n; ++c) lu[r * n + c] -= factor * lu[k * n + c];
    }
  }
  return 0;
}

/// z ← A⁻¹ z in place by the factors of FactorDenseLu. Each row's sum in a register (the
/// same operations in the same order as z[r] -= l_rc z[c] in place, without a store and
/// reload per term). kSize > 0: n is that compile-time size (n is ignored), so the
/// compiler unrolls the loops (the closed loop's 6 dynamic states: 963 → ~300 instructions
/// per solve) — the same operations in the same order, the same bits.
template <std::size_t kSize = 0>
inline void SolveDenseLu(const double* lu, const std::size_t* pivot, std::size_t size, double* z) {
  const std::size_t n = kSize > 0 ? kSize : size;
  for (std::size_t k = 0; k < n; ++k) std::swap(z[k], z[pivot[k]]);
  for (std::size_t r = 1; r < n; ++r) {
    double value = z[r];
    for (std::size_t c = 0; c < r; ++c) value -= lu[r * n + c] * z[c];
    z[r] = value;
  }
  for (std::size_t r = n; r-- > 0;) {
    double value = z[r];
    for (std::size_t c = r + 1; c < n; ++c) value -= lu[r * n + c] * z[c];
    z[r] = value / lu[r * n + r];
  }
}

/// Z ← A⁻¹ Z in place for `count` right-hand sides at once, Z n × count row-major
/// (z[r · count + j] is entry r of column j): each column gets exactly the operations of
/// SolveDenseLu in the same order, so the same bits; the inner loops run across the
/// columns, whose chains of multiply-subtracts are independent (SolveDenseLu's one chain
/// per row waits on every term; here the compiler vectorises across the columns).
inline void SolveDenseLuColumns(const double* lu, const std::size_t* pivot, std::size_t n, double* z,
                                std::size_t count) {
  for (std::size_t k = 0; k < n; ++k)
    if (pivot[k] != k)
      for (std::size_t j = 0; j < count; ++j) std::swap(z[k * count + j], z[pivot[k] * count + j]);
  for (std::size_t r = 1; r < n; ++r) {
    double* row = z + r * count;
    for (std::size_t c = 0; c < r; ++c) {
      const double factor = lu[r * n + c];
      const double* known = z + c * count;
      for (std::size_t j = 0; j < count; ++j) row[j] -= factor * known[j];
    }
  }
  for (std::size_t r = n; r-- > 0;) {
    double* row = z + r * count;
    for (std::size_t c = r + 1; c < n; ++c) {
      const double factor = lu[r * n + c];
      const double* known = z + c * count;
      for (std::size_t j = 0; j < count; ++j) row[j] -= factor * known[j];
    }
    const double diagonal = lu[r * n + r];
    for (std::size_t j = 0; j < count; ++j) row[j] /= diagonal;
  }
}

}  // namespace clutchopt
