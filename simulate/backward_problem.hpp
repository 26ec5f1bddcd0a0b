// The backward (adjoint) problem of CVODES' adjoint sensitivity analysis, over the forward
// history a CvodeSolver recorded (CvodeSolver::EnableAdjoint, AdvanceStepwiseTo):
//   λ' = fB(t, x(t), λ),  λ(tB0) = λ0,        integrated backward from tB0 to t < tB0
//   q' = fQB(t, x(t), λ), q(tB0) = 0           (backward quadratures, CVodeQuadInitB)
// with x(t) the forward state interpolated between the recorded steps (CVODES' check
// points: a second forward pass over an interval when its data are not stored). BDF with
// Newton iteration; the Newton matrix I − γ ∂fB/∂λ from the caller's exact ∂fB/∂λ, LU-
// factored and solved by compiled loops here (CVodeSetLinSysFnB and a custom linear
// solver: SUNDIALS' dense LU is in Debian's unoptimised build); the vectors use the
// compiled kernels (simulate/fast_serial_vector.hpp). What λ and q mean is the caller's
// (simulate/adjoint.hpp: λ' = −Jᵀλ − g_xᵀ and q' = −(g_p + f_pᵀλ)).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <vector>

#include "simulate/adaptive.hpp"

namespace clutchopt {

struct BackwardTolerances {
  double relative = 1e-8;                   ///< for λ and q [1]
  std::vector<double> absolute;             ///< per λ component [unit of λ_i]
  std::vector<double> quadrature_absolute;  ///< per q component [unit of q_j]
  bool quadrature_error_control = true;     ///< q in the local error test (CVodeSetQuadErrConB)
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
  /// The same, each step at most max_step(tB) long [s] (0 = unlimited), tB the step's
  /// start. CVodeB step by step (CV_ONE_STEP; the last step CV_NORMAL), with
  /// CVodeSetMaxStep on the backward memory before each step, set one step ahead (CVODE
  /// chooses a step at the end of the previous one) and, while it binds, the upper end of
  /// CVODE's fixed-step band lowered from 1.5 to 1 + 1e-9 (CVodeSetEtaFixedStepBounds):
  /// CVODE applies hmax only to a step that keeps or grows its size, which is then every
  /// step whose error allows it. Where the step CVODE chose is still over 1.5 × the limit,
  /// a restart there (CVodeReInitB with the limit as the first step, CVodeSetInitStepB;
  /// the quadratures so far carried over). t must be the recording's start (where CVODES
  /// stops the backward steps).
  void BackwardTo(double t, double* lambda, double* q, const std::function<double(double)>& max_step);
  /// Statistics of the backward integration.
  long steps() const;
  long rhs_evaluations() const;
  long quadrature_rhs_evaluations() const;
  long jacobian_evaluations() const;
  long limit_restarts() const;  ///< restarts by BackwardTo's step limit

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clutchopt
