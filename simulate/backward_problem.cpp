#include "simulate/backward_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "simulate/custom_linear_solver.hpp"
#include "simulate/dense_lu.hpp"
#include "simulate/fast_serial_vector.hpp"

namespace clutchopt {

struct BackwardProblem::Impl {
  void* memory = nullptr;  // the forward solver's CVODES memory
  int which = -1;          // index of this backward problem
  std::size_t n = 0, quadrature_count = 0;
  N_Vector lambda = nullptr, quadratures = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  Rhs rhs;
  QuadratureRhs quadrature_rhs;
  Jacobian jacobian;
  std::vector<double> jacobian_buffer;
  long rhs_calls = 0, quadrature_calls = 0, jacobian_calls = 0;
  double time = 0.0;      // the time the backward integration has reached [s]
  long steps_before = 0;  // steps before the last Restart (CVodeReInitB resets the counter)
  long restarts = 0;      // restarts by BackwardTo's step limit

  // CVODES's callback of the right-hand side `function` (rhs or quadrature_rhs), counted in
  // `calls`; an exception is CVODES's unrecoverable failure -1.
  template <auto function, auto calls>
  static int Callback(realtype t, N_Vector x, N_Vector lambda, N_Vector rate, void* user) {
    auto* self = static_cast<Impl*>(user);
    ++(self->*calls);
    try {
      (self->*function)(t, N_VGetArrayPointer(x), N_VGetArrayPointer(lambda), N_VGetArrayPointer(rate));
    } catch (...) {
      return -1;
    }
    return 0;
  }
  // The Newton matrix M = I − γ ∂fB/∂λ, LU-factored here with partial pivoting (row-major)
  // and solved by the linear solver below (CVodeSetLinSysFnB): SUNDIALS' dense LU is in
  // Debian's unoptimised build.
  std::vector<double> lu;
  std::vector<std::size_t> pivot;
  static int LinearSystem(realtype t, N_Vector x, N_Vector, N_Vector, SUNMatrix, booleantype jacobian_ok,
                          booleantype* jacobian_current, realtype gamma, void* user, N_Vector, N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    const std::size_t n = self->n;
    if (!jacobian_ok) {
      ++self->jacobian_calls;
      try {
        self->jacobian(t, N_VGetArrayPointer(x), self->jacobian_buffer.data());
      } catch (...) {
        return -1;
      }
      *jacobian_current = SUNTRUE;
    } else {
      *jacobian_current = SUNFALSE;
    }
    std::vector<double>& lu = self->lu;
    for (std::size_t r = 0; r < n; ++r)
      for (std::size_t c = 0; c < n; ++c)
        lu[r * n + c] = (r == c ? 1.0 : 0.0) - gamma * self->jacobian_buffer[c * n + r];
    return FactorDenseLu(lu.data(), self->pivot.data(), n);
  }
  static int LinearSolverSolve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    const auto* self = static_cast<const Impl*>(solver->content);
    const std::size_t n = self->n;
    const double* lu = self->lu.data();
    double* z = N_VGetArrayPointer(x);
    const double* rhs = N_VGetArrayPointer(b);
    if (z != rhs) std::copy(rhs, rhs + n, z);
    SolveDenseLu(lu, self->pivot.data(), n, z);
    return 0;
  }
  // Copies λ (and the quadratures) where CVODES's backward integration stands into
  // lambda_out (and q); returns that time [s].
  double CopyState(double* lambda_out, double* q) const {
    realtype reached = 0.0;
    Check(CVodeGetB(memory, which, &reached, lambda), "CVodeGetB");
    const double* data = N_VGetArrayPointer(lambda);
    std::copy(data, data + n, lambda_out);
    if (quadrature_count > 0) {
      realtype quadratures_reached = 0.0;
      Check(CVodeGetQuadB(memory, which, &quadratures_reached, quadratures), "CVodeGetQuadB");
      const double* qdata = N_VGetArrayPointer(quadratures);
      std::copy(qdata, qdata + quadrature_count, q);
    }
    return reached;
  }
  void Check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(std::string("CVODES ") + what + " failed with flag " + std::to_string(flag));
  }
};

BackwardProblem::BackwardProblem(CvodeSolver& forward, std::size_t n, std::size_t quadratures, double tB0,
                                 const double* lambda0, Rhs rhs, QuadratureRhs quadrature_rhs, Jacobian jacobian,
                                 const BackwardTolerances& tolerances, bool compiled_vector_operations)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  if (tolerances.absolute.size() != n || tolerances.quadrature_absolute.size() != quadratures)
    throw std::invalid_argument("BackwardProblem: one absolute tolerance per value and per quadrature");
  if (!jacobian) throw std::invalid_argument("BackwardProblem: needs the Jacobian of the backward right-hand side");
  s.memory = forward.cvodes_memory();
  s.n = n, s.quadrature_count = quadratures;
  s.rhs = std::move(rhs), s.quadrature_rhs = std::move(quadrature_rhs), s.jacobian = std::move(jacobian);
  s.jacobian_buffer.assign(n * n, 0.0);
  auto context = static_cast<SUNContext>(forward.sundials_context());
  s.lambda = N_VNew_Serial(static_cast<sunindextype>(n), context);
  if (!s.lambda) throw std::runtime_error("CVODES: backward vector could not be created");
  if (compiled_vector_operations) UseCompiledSerialOperations(s.lambda);  // CVODES' clones inherit them
  std::copy(lambda0, lambda0 + n, N_VGetArrayPointer(s.lambda));
  s.time = tB0;
  s.Check(CVodeCreateB(s.memory, CV_BDF, &s.which), "CVodeCreateB");
  s.Check(CVodeInitB(s.memory, s.which, Impl::Callback<&Impl::rhs, &Impl::rhs_calls>, tB0, s.lambda), "CVodeInitB");
  s.Check(CVodeSetUserDataB(s.memory, s.which, &s), "CVodeSetUserDataB");
  N_Vector absolute = N_VClone(s.lambda);
  std::copy(tolerances.absolute.begin(), tolerances.absolute.end(), N_VGetArrayPointer(absolute));
  const int flag = CVodeSVtolerancesB(s.memory, s.which, tolerances.relative, absolute);
  N_VDestroy(absolute);
  s.Check(flag, "CVodeSVtolerancesB");
  s.matrix = SUNDenseMatrix(static_cast<sunindextype>(n), static_cast<sunindextype>(n), context);
  if (!s.matrix) throw std::runtime_error("CVODES: backward matrix could not be created");
  s.linear_solver =
      NewCustomLinearSolver(context, &s, Impl::LinearSolverSolve, "CVODES: backward linear solver could not be created");
  s.lu.assign(n * n, 0.0);
  s.pivot.assign(n, 0);
  s.Check(CVodeSetLinearSolverB(s.memory, s.which, s.linear_solver, s.matrix), "CVodeSetLinearSolverB");
  s.Check(CVodeSetLinSysFnB(s.memory, s.which, Impl::LinearSystem), "CVodeSetLinSysFnB");
  s.Check(CVodeSetMaxNumStepsB(s.memory, s.which, 2000000), "CVodeSetMaxNumStepsB");
  if (quadratures > 0) {
    s.quadratures = N_VNew_Serial(static_cast<sunindextype>(quadratures), context);
    if (!s.quadratures) throw std::runtime_error("CVODES: backward quadrature vector could not be created");
    if (compiled_vector_operations) UseCompiledSerialOperations(s.quadratures);
    N_VConst(0.0, s.quadratures);
    s.Check(CVodeQuadInitB(s.memory, s.which, Impl::Callback<&Impl::quadrature_rhs, &Impl::quadrature_calls>, s.quadratures),
            "CVodeQuadInitB");
    s.Check(CVodeSetQuadErrConB(s.memory, s.which, tolerances.quadrature_error_control ? SUNTRUE : SUNFALSE),
            "CVodeSetQuadErrConB");
    N_Vector quadrature_absolute = N_VClone(s.quadratures);
    std::copy(tolerances.quadrature_absolute.begin(), tolerances.quadrature_absolute.end(),
              N_VGetArrayPointer(quadrature_absolute));
    const int quadrature_flag = CVodeQuadSVtolerancesB(s.memory, s.which, tolerances.relative, quadrature_absolute);
    N_VDestroy(quadrature_absolute);
    s.Check(quadrature_flag, "CVodeQuadSVtolerancesB");
  }
}

BackwardProblem::~BackwardProblem() {
  // The backward memory itself belongs to the forward CVODES memory (freed with it).
  if (impl_->linear_solver) SUNLinSolFreeEmpty(impl_->linear_solver);
  if (impl_->matrix) SUNMatDestroy(impl_->matrix);
  if (impl_->quadratures) N_VDestroy(impl_->quadratures);
  if (impl_->lambda) N_VDestroy(impl_->lambda);
}

void BackwardProblem::BackwardTo(double t, double* lambda, double* q) {
  Impl& s = *impl_;
  s.Check(CVodeB(s.memory, t, CV_NORMAL), "CVodeB");
  s.time = s.CopyState(lambda, q);
}

void BackwardProblem::Restart(double t, const double* lambda) {
  Impl& s = *impl_;
  s.steps_before = steps();
  std::copy(lambda, lambda + s.n, N_VGetArrayPointer(s.lambda));
  s.Check(CVodeReInitB(s.memory, s.which, t, s.lambda), "CVodeReInitB");
  if (s.quadrature_count > 0) {
    N_VConst(0.0, s.quadratures);
    s.Check(CVodeQuadReInitB(s.memory, s.which, s.quadratures), "CVodeQuadReInitB");
  }
  s.time = t;
}

void BackwardProblem::BackwardTo(double t, double* lambda, double* q, const std::function<double(double)>& max_step) {
  Impl& s = *impl_;
  void* backward = CVodeGetAdjCVodeBmem(s.memory, s.which);
  if (!backward) throw std::runtime_error("CVODES: no backward memory");
  std::vector<double> carried(s.quadrature_count, 0.0);  // q of the parts before a restart
  bool narrowed = false, reached_t = false;
  while (s.time > t) {
    realtype next = 0.0;  // the step CVODE attempts next (0 before the first)
    s.Check(CVodeGetCurrentStep(backward, &next), "CVodeGetCurrentStep");
    const double here = max_step(s.time);
    if (next != 0.0 && here > 0.0 && std::abs(next) > 1.5 * here) {
      // The step chosen is well over the limit here (CVODE applies hmax only when
      // a step grows): restart here with the limit as the first step.
      if (s.quadrature_count > 0) {
        realtype at = 0.0;
        s.Check(CVodeGetQuadB(s.memory, s.which, &at, s.quadratures), "CVodeGetQuadB");
        const double* qdata = N_VGetArrayPointer(s.quadratures);
        for (std::size_t j = 0; j < s.quadrature_count; ++j) carried[j] += qdata[j];
      }
      realtype at = 0.0;
      s.Check(CVodeGetB(s.memory, s.which, &at, s.lambda), "CVodeGetB");
      Restart(s.time, N_VGetArrayPointer(s.lambda));
      s.Check(CVodeSetInitStepB(s.memory, s.which, -here), "CVodeSetInitStepB");
      ++s.restarts;
      continue;
    }
    // CVODE chooses the step after this one at this one's end: the limit of that time.
    const double limit = max_step(std::max(t, s.time - std::abs(next)));
    const bool binds = limit > 0.0 && (next == 0.0 || limit < 2.0 * std::abs(next));
    s.Check(CVodeSetMaxStep(backward, binds ? limit : 0.0), "CVodeSetMaxStep");
    if (binds != narrowed) {
      s.Check(CVodeSetEtaFixedStepBounds(backward, 0.0, binds ? 1.0 + 1e-9 : 1.5), "CVodeSetEtaFixedStepBounds");
      narrowed = binds;
    }
    if (next != 0.0 && s.time - std::abs(next) <= t) break;  // the last step: CV_NORMAL below
    s.Check(CVodeB(s.memory, t, CV_ONE_STEP), "CVodeB");
    realtype reached = 0.0;
    s.Check(CVodeGetB(s.memory, s.which, &reached, s.lambda), "CVodeGetB");
    if (reached < t) throw std::logic_error("BackwardProblem::BackwardTo: a step passed t (not the recording's start)");
    s.time = reached;
    if (reached <= t) reached_t = true;
  }
  if (narrowed) s.Check(CVodeSetEtaFixedStepBounds(backward, 0.0, 1.5), "CVodeSetEtaFixedStepBounds");
  s.Check(CVodeSetMaxStep(backward, 0.0), "CVodeSetMaxStep");
  if (!reached_t) {
    BackwardTo(t, lambda, q);
  } else {
    s.CopyState(lambda, q);
  }
  for (std::size_t j = 0; j < s.quadrature_count; ++j) q[j] += carried[j];
}

long BackwardProblem::steps() const {
  long value = 0;
  void* backward = CVodeGetAdjCVodeBmem(impl_->memory, impl_->which);
  if (backward) CVodeGetNumSteps(backward, &value);
  return impl_->steps_before + value;
}

long BackwardProblem::rhs_evaluations() const {
  return impl_->rhs_calls;
}
long BackwardProblem::quadrature_rhs_evaluations() const {
  return impl_->quadrature_calls;
}
long BackwardProblem::jacobian_evaluations() const {
  return impl_->jacobian_calls;
}
long BackwardProblem::limit_restarts() const {
  return impl_->restarts;
}

}  // namespace clutchopt
