// The backward (adjoint) problem of CVODES' adjoint sensitivity analysis, over the forward
// history a CvodeSolver recorded (CvodeSolver::EnableAdjoint, AdvanceStepwiseTo):
//   λ' = fB(t, x(t), λ),  λ(tB0) = λ0,        integrated backward from tB0 to t < tB0
//   q' = fQB(t, x(t), λ), q(tB0) = 0           (backward quadratures, CVodeQuadInitB)
// with x(t) the forward state interpolated between the recorded steps (CVODES' check
// points: a second forward pass over an interval when its data are not stored). BDF with
// Newton iteration and a dense LU of I − γ ∂fB/∂λ (SUNDIALS' dense solver), the Jacobian
// ∂fB/∂λ supplied by the caller; the vectors use the compiled kernels
// (simulate/fast_serial_vector.hpp). What λ and q mean is the caller's
// (simulate/adjoint.hpp: λ' = −Jᵀλ − g_xᵀ and q' = −(g_p + f_pᵀλ)).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "simulate/adaptive.hpp"

namespace clutchopt {

struct BackwardTolerances {
  double relative = 1e-8;                ///< for λ and q [1]
  std::vector<double> absolute;          ///< per λ component [unit of λ_i]
  std::vector<double> quadrature_absolute;  ///< per q component [unit of q_j]
  bool quadrature_error_control = true;  ///< q in the local error test (CVodeSetQuadErrConB)
};

class BackwardProblem {
 public:
  /// λ' (rate) at t from the forward state x and λ; n values each.
  using Rhs = std::function<void(double t, const double* x, const double* lambda, double* rate)>;
  /// q' at t (count values).
  using QuadratureRhs = std::function<void(double t, const double* x, const double* lambda, double* rate)>;
  /// ∂fB/∂λ at t, n × n column-major.
  using Jacobian = std::function<void(double t, const double* x, double* jacobian)>;

  /// A backward problem of n values and `quadratures` quadratures on the forward
  /// solver's recording (which must outlive it), starting at tB0 ≤ the forward's end.
  BackwardProblem(CvodeSolver& forward, std::size_t n, std::size_t quadratures, double tB0, const double* lambda0,
                  Rhs rhs, QuadratureRhs quadrature_rhs, Jacobian jacobian, const BackwardTolerances& tolerances,
                  bool compiled_vector_operations = true);
  ~BackwardProblem();
  BackwardProblem(const BackwardProblem&) = delete;
  BackwardProblem& operator=(const BackwardProblem&) = delete;

  /// Integrates backward to t (CVodeB, CV_NORMAL) and writes λ(t) and q(t).
  void BackwardTo(double t, double* lambda, double* q);
  /// Restarts the backward integration at t with λ(t) = lambda and the quadratures at 0
  /// (CVodeReInitB, CVodeQuadReInitB): for a right-hand side that changes at t.
  void Restart(double t, const double* lambda);
  /// The same step by step (CVodeB, CV_ONE_STEP), each step at most max_step(tB) long
  /// [s] (CVodeSetMaxStep on the backward memory before each step; 0 = unlimited), tB the
  /// time reached. t must be the forward recording's start (the first check point's
  /// time, where CVODES stops the backward steps).
  void BackwardStepwiseTo(double t, const std::function<double(double)>& max_step, double* lambda, double* q);
  /// Statistics of the backward integration.
  long steps() const;
  long rhs_evaluations() const;
  long quadrature_rhs_evaluations() const;
  long jacobian_evaluations() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clutchopt
