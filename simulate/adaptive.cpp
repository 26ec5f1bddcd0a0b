#include "simulate/adaptive.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

namespace clutchopt {

struct CvodeSolver::Impl {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver fixed_point = nullptr;
  void* memory = nullptr;
  std::size_t n = 0;
  AdaptiveOptions options;
  Rhs rhs;
  bool initialised = false;
  long rhs_before = 0, steps_before = 0;  // totals of earlier restarts (CVodeReInit resets CVODE's counters)

  static int Callback(realtype, N_Vector state, N_Vector rate, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->rhs(N_VGetArrayPointer(state), N_VGetArrayPointer(rate));
    } catch (...) {
      return -1;  // unrecoverable
    }
    return 0;
  }
  void Check(int flag, const char* what) const {
    if (flag < 0) throw std::runtime_error(std::string("CVODE ") + what + " failed with flag " + std::to_string(flag));
  }
  long Counter(int (*get)(void*, long*)) const {
    long value = 0;
    if (memory) get(memory, &value);
    return value;
  }
};

CvodeSolver::CvodeSolver(std::size_t n, const AdaptiveOptions& options) : impl_(std::make_unique<Impl>()) {
  impl_->n = n;
  impl_->options = options;
  impl_->Check(SUNContext_Create(nullptr, &impl_->context), "SUNContext_Create");
  impl_->y = N_VNew_Serial(static_cast<sunindextype>(n), impl_->context);
  if (!impl_->y) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  impl_->memory = CVodeCreate(options.stiff ? CV_BDF : CV_ADAMS, impl_->context);
  if (!impl_->memory) throw std::runtime_error("CVODE: CVodeCreate failed");
}

CvodeSolver::~CvodeSolver() {
  if (impl_->memory) CVodeFree(&impl_->memory);
  if (impl_->linear_solver) SUNLinSolFree(impl_->linear_solver);
  if (impl_->fixed_point) SUNNonlinSolFree(impl_->fixed_point);
  if (impl_->matrix) SUNMatDestroy(impl_->matrix);
  if (impl_->y) N_VDestroy(impl_->y);
  if (impl_->context) SUNContext_Free(&impl_->context);
}

void CvodeSolver::Restart(double t0, const double* x0, Rhs rhs) {
  Impl& s = *impl_;
  s.rhs = std::move(rhs);
  double* data = N_VGetArrayPointer(s.y);
  std::copy(x0, x0 + s.n, data);
  if (!s.initialised) {
    s.Check(CVodeInit(s.memory, Impl::Callback, t0, s.y), "CVodeInit");
    s.Check(CVodeSetUserData(s.memory, &s), "CVodeSetUserData");
    s.Check(CVodeSStolerances(s.memory, s.options.relative_tolerance, s.options.absolute_tolerance), "CVodeSStolerances");
    s.Check(CVodeSetMaxNumSteps(s.memory, s.options.max_steps), "CVodeSetMaxNumSteps");
    if (s.options.max_step_s > 0.0) s.Check(CVodeSetMaxStep(s.memory, s.options.max_step_s), "CVodeSetMaxStep");
    if (s.options.stiff) {
      s.matrix = SUNDenseMatrix(static_cast<sunindextype>(s.n), static_cast<sunindextype>(s.n), s.context);
      s.linear_solver = SUNLinSol_Dense(s.y, s.matrix, s.context);
      if (!s.matrix || !s.linear_solver) throw std::runtime_error("CVODE: dense linear solver creation failed");
      s.Check(CVodeSetLinearSolver(s.memory, s.linear_solver, s.matrix), "CVodeSetLinearSolver");
    } else {
      s.fixed_point = SUNNonlinSol_FixedPoint(s.y, 0, s.context);
      if (!s.fixed_point) throw std::runtime_error("CVODE: fixed-point nonlinear solver creation failed");
      s.Check(CVodeSetNonlinearSolver(s.memory, s.fixed_point), "CVodeSetNonlinearSolver");
    }
    s.initialised = true;
  } else {
    s.rhs_before += s.Counter(CVodeGetNumRhsEvals) + (s.options.stiff ? s.Counter(CVodeGetNumLinRhsEvals) : 0);
    s.steps_before += s.Counter(CVodeGetNumSteps);
    s.Check(CVodeReInit(s.memory, t0, s.y), "CVodeReInit");
  }
}

void CvodeSolver::AdvanceTo(double t, double stop_time, double* x) {
  Impl& s = *impl_;
  s.Check(CVodeSetStopTime(s.memory, stop_time), "CVodeSetStopTime");
  realtype reached = 0.0;
  const int flag = CVode(s.memory, t, s.y, &reached, CV_NORMAL);
  s.Check(flag, "CVode");
  const double* data = N_VGetArrayPointer(s.y);
  std::copy(data, data + s.n, x);
}

long CvodeSolver::rhs_evaluations() const {
  return impl_->rhs_before + impl_->Counter(CVodeGetNumRhsEvals) +
         (impl_->options.stiff ? impl_->Counter(CVodeGetNumLinRhsEvals) : 0);
}

long CvodeSolver::steps() const { return impl_->steps_before + impl_->Counter(CVodeGetNumSteps); }

}  // namespace clutchopt
