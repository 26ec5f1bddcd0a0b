#include "simulate/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <cvodes/cvodes.h>
#include <cvodes/cvodes_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "simulate/custom_linear_solver.hpp"
#include "simulate/dense_lu.hpp"
#include "simulate/fast_serial_vector.hpp"

namespace clutchopt {

struct CvodeSolver::Impl {
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  bool custom_linear_solver = false;  // linear_solver is ours (SUNLinSolFreeEmpty)
  SUNNonlinearSolver fixed_point = nullptr;
  void* memory = nullptr;
  std::size_t n = 0;
  AdaptiveOptions options;
  Rhs rhs;
  bool initialised = false;
  long rhs_calls = 0;     // every call of rhs (CVODE's own, Newton, Jacobian)
  // Adjoint recording (EnableAdjoint): CVodeAdjInit after CVodeInit, CVodeF steps.
  long adjoint_steps = 0;  // steps between check points; 0 = no adjoint
  bool adjoint_hermite = true;
  N_Vector interpolated = nullptr;  // Interpolate's result (created on first use)
  long steps_before = 0;  // steps of earlier restarts (CVodeReInit resets CVODE's counters)

  // Forward sensitivities (EnableSensitivities): count vectors of n, packed column-major
  // in sensitivity_buffer / sensitivity_rate_buffer for the SensitivityRhs.
  std::size_t sensitivity_count = 0;
  SensitivitySettings sensitivity_settings;
  N_Vector* sensitivities = nullptr;
  SensitivityRhs sensitivity_rhs;
  std::vector<double> sensitivity_buffer, sensitivity_rate_buffer;
  long sensitivity_rhs_calls = 0;

  // Pure quadratures (EnableQuadratures): integrated by CVODES beside the ODE, in the error
  // test, never in the Newton iteration.
  std::size_t quadrature_count = 0;
  N_Vector quadrature_state = nullptr;
  QuadratureRhs quadrature_rhs;
  long quadrature_rhs_calls = 0;

  static int QuadratureCallback(realtype, N_Vector state, N_Vector rate, void* user) {
    auto* self = static_cast<Impl*>(user);
    ++self->quadrature_rhs_calls;
    try {
      self->quadrature_rhs(N_VGetArrayPointer(state), N_VGetArrayPointer(rate));
    } catch (...) {
      return -1;
    }
    return 0;
  }

  // Block-diagonal Newton (UseBlockDiagonalNewton): block size (0 = off), the first
  // block's right-hand side and its buffers, the per-state absolute tolerances.
  std::size_t block_size = 0;
  Rhs block_rhs;
  std::vector<double> block_state, block_rate0, block_rate1, absolute_tolerances;

  // Quadrature structure: dynamic (d) and quadrature (q) state indices; LU of M_dd.
  std::vector<sunindextype> dynamic, quadratures;
  std::vector<double> jacobian;   // n × nd, column-major: J(:, dynamic)
  std::vector<double> coupling;   // nq × nd, row-major: γ J_qd of the factorised M
  std::vector<double> lu;         // nd × nd, row-major, LU of M_dd with partial pivoting
  std::vector<std::size_t> pivot;  // row exchanged with row k at step k
  mutable std::vector<double> work;  // nd
  // The closed loop's 6 dynamic states with one right-hand side per solve: M_dd's LU by
  // Eigen's fixed-size partial-pivoting LU instead, the faster there (bench/bench_dense_lu.cpp,
  // figures in docs/dynamics-performance.md); the block-diagonal solve of many columns keeps
  // dense_lu.hpp's, the faster for it.
  static constexpr std::size_t kFixedSize = 6;
  using FixedMatrix = Eigen::Matrix<double, kFixedSize, kFixedSize>;
  using FixedVector = Eigen::Matrix<double, kFixedSize, 1>;
  Eigen::PartialPivLU<FixedMatrix> fixed_lu;
  bool UsesFixedSizeLu() const { return dynamic.size() == kFixedSize && block_size == 0; }

  static int Callback(realtype, N_Vector state, N_Vector rate, void* user) {
    auto* self = static_cast<Impl*>(user);
    ++self->rhs_calls;
    try {
      self->rhs(N_VGetArrayPointer(state), N_VGetArrayPointer(rate));
    } catch (...) {
      return -1;  // unrecoverable
    }
    return 0;
  }

  static int SensitivityCallback(int count, realtype, N_Vector state, N_Vector, N_Vector* s, N_Vector* ds, void* user,
                                 N_Vector, N_Vector) {
    auto* self = static_cast<Impl*>(user);
    ++self->sensitivity_rhs_calls;
    const std::size_t n = self->n;
    double* packed = self->sensitivity_buffer.data();
    for (int j = 0; j < count; ++j) {
      const double* column = N_VGetArrayPointer(s[j]);
      std::copy(column, column + n, packed + static_cast<std::size_t>(j) * n);
    }
    try {
      self->sensitivity_rhs(N_VGetArrayPointer(state), packed, self->sensitivity_rate_buffer.data());
    } catch (...) {
      return -1;
    }
    const double* rates = self->sensitivity_rate_buffer.data();
    for (int j = 0; j < count; ++j)
      std::copy(rates + static_cast<std::size_t>(j) * n, rates + static_cast<std::size_t>(j + 1) * n,
                N_VGetArrayPointer(ds[j]));
    return 0;
  }

  // The Newton matrix M = I − γJ for the quadrature structure (CVodeSetLinSysFn; CVODE's
  // dense matrix is left unused). J is needed only in its dynamic columns: the quadrature
  // columns are exactly zero (no rate depends on a quadrature state). They are formed by
  // forward differences with CVODE's increments (cvLsDenseDQJac: inc = max(√u·|y_j|,
  // minInc/w_j), minInc = 1000·|h|·u·N·‖f‖_WRMS) when CVODE asks for a new Jacobian
  // (!jok), else the stored one is reused; then M_dd = I − γJ_dd is LU-factored and
  // M_qd = −γJ_qd kept for the substitution in Solve.
  static int LinearSystem(realtype, N_Vector y, N_Vector fy, SUNMatrix, booleantype jacobian_ok,
                          booleantype* jacobian_current, realtype gamma, void* user, N_Vector perturbed,
                          N_Vector rate, N_Vector weights) {
    auto* self = static_cast<Impl*>(user);
    const std::size_t nd = self->dynamic.size();
    if (!jacobian_ok) {
      const double unit_roundoff = std::numeric_limits<double>::epsilon();
      if (CVodeGetErrWeights(self->memory, weights) < 0) return -1;
      realtype h = 0.0;
      CVodeGetCurrentStep(self->memory, &h);
      const double norm = N_VWrmsNorm(fy, weights);
      const double min_increment =
          norm != 0.0 ? 1000.0 * std::abs(h) * unit_roundoff * static_cast<double>(self->n) * norm : 1.0;
      N_VScale(1.0, y, perturbed);
      double* p = N_VGetArrayPointer(perturbed);
      const double* w = N_VGetArrayPointer(weights);
      const double* f0 = N_VGetArrayPointer(fy);
      const double* f1 = N_VGetArrayPointer(rate);
      for (std::size_t c = 0; c < nd; ++c) {
        const sunindextype j = self->dynamic[c];
        const double saved = p[j];
        const double increment = std::max(std::sqrt(unit_roundoff) * std::abs(saved), min_increment / w[j]);
        p[j] = saved + increment;
        if (Callback(0.0, perturbed, rate, user) != 0) return -1;
        p[j] = saved;
        double* column = &self->jacobian[c * self->n];  // column c of J(:, dynamic)
        for (std::size_t i = 0; i < self->n; ++i) column[i] = (f1[i] - f0[i]) / increment;
      }
      *jacobian_current = SUNTRUE;
    } else {
      *jacobian_current = SUNFALSE;
    }
    return self->FactorNewtonMatrix(gamma);
  }

  // The block-diagonal Newton matrix (UseBlockDiagonalNewton): J of the first block by
  // forward differences of block_rhs with CVODE's increments over that block (as in
  // LinearSystem), then the LU of M = I − γJ, used for every block by BlockSolve.
  static int BlockLinearSystem(realtype, N_Vector y, N_Vector, SUNMatrix, booleantype jacobian_ok,
                               booleantype* jacobian_current, realtype gamma, void* user, N_Vector, N_Vector,
                               N_Vector weights) {
    auto* self = static_cast<Impl*>(user);
    const std::size_t nb = self->block_size;
    if (!jacobian_ok) {
      const double unit_roundoff = std::numeric_limits<double>::epsilon();
      if (CVodeGetErrWeights(self->memory, weights) < 0) return -1;
      realtype h = 0.0;
      CVodeGetCurrentStep(self->memory, &h);
      const double* w = N_VGetArrayPointer(weights);
      double* p = self->block_state.data();
      std::copy(N_VGetArrayPointer(y), N_VGetArrayPointer(y) + nb, p);
      double* f0 = self->block_rate0.data();
      double* f1 = self->block_rate1.data();
      try {
        self->block_rhs(p, f0);
        ++self->rhs_calls;
        double sum = 0.0;
        for (std::size_t i = 0; i < nb; ++i) sum += (f0[i] * w[i]) * (f0[i] * w[i]);
        const double norm = std::sqrt(sum / static_cast<double>(nb));
        const double min_increment =
            norm != 0.0 ? 1000.0 * std::abs(h) * unit_roundoff * static_cast<double>(nb) * norm : 1.0;
        for (std::size_t c = 0; c < nb; ++c) {
          const double saved = p[c];
          const double increment = std::max(std::sqrt(unit_roundoff) * std::abs(saved), min_increment / w[c]);
          p[c] = saved + increment;
          self->block_rhs(p, f1);
          ++self->rhs_calls;
          p[c] = saved;
          double* column = &self->jacobian[c * self->n];  // rows 0 .. nb of column c
          for (std::size_t i = 0; i < nb; ++i) column[i] = (f1[i] - f0[i]) / increment;
        }
      } catch (...) {
        return -1;
      }
      *jacobian_current = SUNTRUE;
    } else {
      *jacobian_current = SUNFALSE;
    }
    return self->FactorNewtonMatrix(gamma);
  }

  // M_dd = I − γJ_dd LU-factored with partial pivoting (row-major) and γ J_qd kept for
  // the substitution in Solve. Returns CVODE's code: 0, or k + 1 when M is singular at k.
  // The closed loop's 6 dynamic states with unrolled loops (the same operations).
  int FactorNewtonMatrix(double gamma) {
    if (UsesFixedSizeLu()) return FactorFixedSizeNewtonMatrix(gamma);
    return dynamic.size() == 6 ? FactorNewtonMatrixOfSize<6>(gamma) : FactorNewtonMatrixOfSize<0>(gamma);
  }
  // The same with Eigen's fixed-size LU (UsesFixedSizeLu). An exactly zero pivot (Eigen
  // leaves it on U's diagonal and goes on) is CVODE's "singular, recoverable", k + 1.
  int FactorFixedSizeNewtonMatrix(double gamma) {
    constexpr std::size_t nd = kFixedSize;
    const std::size_t nq = quadratures.size();
    for (std::size_t r = 0; r < nq; ++r)
      for (std::size_t c = 0; c < nd; ++c) coupling[r * nd + c] = gamma * jacobian[c * n + quadratures[r]];
    FixedMatrix m;
    for (std::size_t r = 0; r < nd; ++r)
      for (std::size_t c = 0; c < nd; ++c)
        m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) =
            (r == c ? 1.0 : 0.0) - gamma * jacobian[c * n + dynamic[r]];
    fixed_lu.compute(m);
    for (std::size_t k = 0; k < nd; ++k)
      if (fixed_lu.matrixLU()(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k)) == 0.0)
        return static_cast<int>(k + 1);
    return 0;
  }
  template <std::size_t kDynamic>
  int FactorNewtonMatrixOfSize(double gamma) {
    const std::size_t nd = kDynamic > 0 ? kDynamic : dynamic.size(), nq = quadratures.size();
    // γ J_qd (row-major, nq × nd) for the substitution in Solve.
    for (std::size_t r = 0; r < nq; ++r)
      for (std::size_t c = 0; c < nd; ++c) coupling[r * nd + c] = gamma * jacobian[c * n + quadratures[r]];
    // M_dd = I − γJ_dd (row-major), then its LU with partial pivoting.
    for (std::size_t r = 0; r < nd; ++r)
      for (std::size_t c = 0; c < nd; ++c) lu[r * nd + c] = (r == c ? 1.0 : 0.0) - gamma * jacobian[c * n + dynamic[r]];
    return FactorDenseLu<kDynamic>(lu.data(), pivot.data(), nd);
  }

  // The linear solver CVODE calls with M (simulate/custom_linear_solver.hpp): the
  // factorisation is made in LinearSystem.
  // Solves M x = b: M_dd x_d = b_d by the LU, then x_q = b_q − M_qd x_d = b_q + γ J_qd x_d
  // (M_qq = I, M_dq = 0). kDynamic > 0: nd is that compile-time size, for unrolled loops
  // (the same operations in the same order as the general case).
  template <std::size_t kDynamic>
  static int SolveStructured(const Impl* self, N_Vector x, N_Vector b) {
    const std::size_t nd = kDynamic > 0 ? kDynamic : self->dynamic.size(), nq = self->quadratures.size();
    const double* rhs = N_VGetArrayPointer(b);
    double* solution = N_VGetArrayPointer(x);
    const double* coupling = self->coupling.data();
    double* z = self->work.data();
    const sunindextype* dynamic = self->dynamic.data();
    const sunindextype* quadratures = self->quadratures.data();
    for (std::size_t r = 0; r < nd; ++r) z[r] = rhs[dynamic[r]];
    SolveDenseLu<kDynamic>(self->lu.data(), self->pivot.data(), nd, z);
    for (std::size_t r = 0; r < nq; ++r) {
      double value = rhs[quadratures[r]];
      for (std::size_t c = 0; c < nd; ++c) value += coupling[r * nd + c] * z[c];
      solution[quadratures[r]] = value;
    }
    for (std::size_t r = 0; r < nd; ++r) solution[dynamic[r]] = z[r];
    return 0;
  }

  // The linear solver's solve: the closed loop's 6 dynamic states unrolled, any other size
  // by the general loops.
  static int LinearSolverSolve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    const auto* self = static_cast<const Impl*>(solver->content);
    return self->UsesFixedSizeLu() ? SolveFixedSize(self, x, b) : SolveStructured<0>(self, x, b);
  }
  // SolveStructured with the factors of FactorFixedSizeNewtonMatrix.
  static int SolveFixedSize(const Impl* self, N_Vector x, N_Vector b) {
    constexpr std::size_t nd = kFixedSize;
    const std::size_t nq = self->quadratures.size();
    const double* rhs = N_VGetArrayPointer(b);
    double* solution = N_VGetArrayPointer(x);
    const double* coupling = self->coupling.data();
    const sunindextype* dynamic = self->dynamic.data();
    const sunindextype* quadratures = self->quadratures.data();
    FixedVector dynamic_rhs;
    for (std::size_t r = 0; r < nd; ++r) dynamic_rhs(static_cast<Eigen::Index>(r)) = rhs[dynamic[r]];
    const FixedVector z = self->fixed_lu.solve(dynamic_rhs);
    for (std::size_t r = 0; r < nq; ++r) {
      double value = rhs[quadratures[r]];
      for (std::size_t c = 0; c < nd; ++c) value += coupling[r * nd + c] * z(static_cast<Eigen::Index>(c));
      solution[quadratures[r]] = value;
    }
    for (std::size_t r = 0; r < nd; ++r) solution[dynamic[r]] = z(static_cast<Eigen::Index>(r));
    return 0;
  }

  // Solves diag(M, .., M) x = b with the LU of BlockLinearSystem: the blocks of b are the
  // columns of one nb × (n / nb) right-hand side, solved together (SolveDenseLuColumns: per
  // block the same operations as one SolveDenseLu).
  static int BlockSolve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, realtype) {
    const auto* self = static_cast<const Impl*>(solver->content);
    const std::size_t nb = self->block_size, blocks = self->n / nb;
    double* z = self->work.data();
    const double* rhs = N_VGetArrayPointer(b);
    for (std::size_t j = 0; j < blocks; ++j)
      for (std::size_t r = 0; r < nb; ++r) z[r * blocks + j] = rhs[j * nb + r];
    SolveDenseLuColumns(self->lu.data(), self->pivot.data(), nb, z, blocks);
    double* solution = N_VGetArrayPointer(x);
    for (std::size_t j = 0; j < blocks; ++j)
      for (std::size_t r = 0; r < nb; ++r) solution[j * nb + r] = z[r * blocks + j];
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

CvodeSolver::CvodeSolver(std::size_t n, const AdaptiveOptions& options, const std::vector<bool>& quadrature)
    : impl_(std::make_unique<Impl>()) {
  impl_->n = n;
  impl_->options = options;
  for (std::size_t i = 0; i < n; ++i)
    (i < quadrature.size() && quadrature[i] ? impl_->quadratures : impl_->dynamic).push_back(static_cast<sunindextype>(i));
  impl_->Check(SUNContext_Create(nullptr, &impl_->context), "SUNContext_Create");
  impl_->y = N_VNew_Serial(static_cast<sunindextype>(n), impl_->context);
  if (!impl_->y) throw std::runtime_error("CVODE: N_VNew_Serial failed");
  if (options.compiled_vector_operations) UseCompiledSerialOperations(impl_->y);  // clones inherit them
  impl_->memory = CVodeCreate(options.stiff ? CV_BDF : CV_ADAMS, impl_->context);
  if (!impl_->memory) throw std::runtime_error("CVODE: CVodeCreate failed");
}

CvodeSolver::~CvodeSolver() {
  if (impl_->memory) CVodeFree(&impl_->memory);
  if (impl_->sensitivities) N_VDestroyVectorArray(impl_->sensitivities, static_cast<int>(impl_->sensitivity_count));
  if (impl_->quadrature_state) N_VDestroy(impl_->quadrature_state);
  if (impl_->interpolated) N_VDestroy(impl_->interpolated);
  if (impl_->linear_solver) {
    if (impl_->custom_linear_solver) SUNLinSolFreeEmpty(impl_->linear_solver);
    else SUNLinSolFree(impl_->linear_solver);
  }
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
    if (s.absolute_tolerances.empty()) {
      s.Check(CVodeSStolerances(s.memory, s.options.relative_tolerance, s.options.absolute_tolerance), "CVodeSStolerances");
    } else {
      N_Vector tolerances = N_VClone(s.y);
      if (!tolerances) throw std::runtime_error("CVODE: N_VClone failed");
      std::copy(s.absolute_tolerances.begin(), s.absolute_tolerances.end(), N_VGetArrayPointer(tolerances));
      const int flag = CVodeSVtolerances(s.memory, s.options.relative_tolerance, tolerances);  // copies them
      N_VDestroy(tolerances);
      s.Check(flag, "CVodeSVtolerances");
    }
    s.Check(CVodeSetMaxNumSteps(s.memory, s.options.max_steps), "CVodeSetMaxNumSteps");
    if (s.options.max_step_s > 0.0) s.Check(CVodeSetMaxStep(s.memory, s.options.max_step_s), "CVodeSetMaxStep");
    if (s.options.nonlinear_convergence_coefficient != 0.1)
      s.Check(CVodeSetNonlinConvCoef(s.memory, s.options.nonlinear_convergence_coefficient), "CVodeSetNonlinConvCoef");
    if (s.options.stiff) {
      s.matrix = SUNDenseMatrix(static_cast<sunindextype>(s.n), static_cast<sunindextype>(s.n), s.context);
      if (!s.matrix) throw std::runtime_error("CVODE: dense matrix creation failed");
      const bool structured = s.options.use_quadrature_structure;  // also with no quadratures: our LU
      if (structured) {
        s.linear_solver = NewCustomLinearSolver(s.context, &s, s.block_size > 0 ? Impl::BlockSolve : Impl::LinearSolverSolve,
                                                "CVODE: linear solver creation failed");
        s.custom_linear_solver = true;
        const std::size_t nd = s.dynamic.size();
        s.jacobian.assign(s.n * nd, 0.0);
        s.coupling.assign(s.quadratures.size() * nd, 0.0);
        s.lu.assign(nd * nd, 0.0);
        s.pivot.assign(nd, 0);
        s.work.assign(s.block_size > 0 ? s.n : nd, 0.0);  // BlockSolve: every block
      } else {
        s.linear_solver = SUNLinSol_Dense(s.y, s.matrix, s.context);
        if (!s.linear_solver) throw std::runtime_error("CVODE: dense linear solver creation failed");
      }
      s.Check(CVodeSetLinearSolver(s.memory, s.linear_solver, s.matrix), "CVodeSetLinearSolver");
      if (structured)
        s.Check(CVodeSetLinSysFn(s.memory, s.block_size > 0 ? Impl::BlockLinearSystem : Impl::LinearSystem),
                "CVodeSetLinSysFn");
    } else {
      s.fixed_point = SUNNonlinSol_FixedPoint(s.y, 0, s.context);
      if (!s.fixed_point) throw std::runtime_error("CVODE: fixed-point nonlinear solver creation failed");
      s.Check(CVodeSetNonlinearSolver(s.memory, s.fixed_point), "CVodeSetNonlinearSolver");
    }
    s.initialised = true;
    if (s.adjoint_steps > 0)
      s.Check(CVodeAdjInit(s.memory, s.adjoint_steps, s.adjoint_hermite ? CV_HERMITE : CV_POLYNOMIAL), "CVodeAdjInit");
    if (s.quadrature_count > 0) {
      s.Check(CVodeQuadInit(s.memory, Impl::QuadratureCallback, s.quadrature_state), "CVodeQuadInit");
      s.Check(CVodeSetQuadErrCon(s.memory, SUNTRUE), "CVodeSetQuadErrCon");
      s.Check(CVodeQuadSStolerances(s.memory, s.options.relative_tolerance, s.options.absolute_tolerance),
              "CVodeQuadSStolerances");
    }
    if (s.sensitivity_count > 0) {
      const int count = static_cast<int>(s.sensitivity_count);
      const int method = s.sensitivity_settings.staggered ? CV_STAGGERED : CV_SIMULTANEOUS;
      s.Check(CVodeSensInit(s.memory, count, method, Impl::SensitivityCallback, s.sensitivities), "CVodeSensInit");
      s.Check(CVodeSensEEtolerances(s.memory), "CVodeSensEEtolerances");
      s.Check(CVodeSetSensErrCon(s.memory, s.sensitivity_settings.error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
      std::vector<double> scales(s.sensitivity_count, 1.0);
      for (std::size_t j = 0; j < s.sensitivity_count && j < s.sensitivity_settings.parameter_scales.size(); ++j)
        if (std::isfinite(s.sensitivity_settings.parameter_scales[j]) && s.sensitivity_settings.parameter_scales[j] != 0.0)
          scales[j] = std::abs(s.sensitivity_settings.parameter_scales[j]);
      s.Check(CVodeSetSensParams(s.memory, nullptr, scales.data(), nullptr), "CVodeSetSensParams");
    }
  } else {
    if (s.adjoint_steps > 0) throw std::logic_error("CvodeSolver::Restart: an adjoint recording has one segment only");
    s.steps_before += s.Counter(CVodeGetNumSteps);
    s.Check(CVodeReInit(s.memory, t0, s.y), "CVodeReInit");
    if (s.quadrature_count > 0) s.Check(CVodeQuadReInit(s.memory, s.quadrature_state), "CVodeQuadReInit");
    if (s.sensitivity_count > 0)
      s.Check(CVodeSensReInit(s.memory, s.sensitivity_settings.staggered ? CV_STAGGERED : CV_SIMULTANEOUS, s.sensitivities),
              "CVodeSensReInit");
  }
}

void CvodeSolver::EnableSensitivities(std::size_t count, const SensitivitySettings& settings) {
  Impl& s = *impl_;
  if (s.initialised) throw std::logic_error("CvodeSolver::EnableSensitivities: call before the first Restart");
  if (count == 0 || s.sensitivities) return;
  s.sensitivity_count = count;
  s.sensitivity_settings = settings;
  s.sensitivities = N_VCloneVectorArray(static_cast<int>(count), s.y);
  if (!s.sensitivities) throw std::runtime_error("CVODES: sensitivity vectors could not be created");
  s.sensitivity_buffer.assign(count * s.n, 0.0);
  s.sensitivity_rate_buffer.assign(count * s.n, 0.0);
}

void CvodeSolver::UseBlockDiagonalNewton(std::size_t block_size, Rhs block_rhs,
                                         const std::vector<double>& absolute_tolerances) {
  Impl& s = *impl_;
  if (s.initialised) throw std::logic_error("CvodeSolver::UseBlockDiagonalNewton: call before the first Restart");
  if (block_size == 0 || s.n % block_size != 0 || absolute_tolerances.size() != s.n || !s.options.stiff ||
      !s.options.use_quadrature_structure || s.sensitivity_count > 0 || s.quadrature_count > 0)
    throw std::invalid_argument(
        "CvodeSolver::UseBlockDiagonalNewton: n must be a multiple of the block size, one tolerance per state, "
        "BDF with use_quadrature_structure, no CVODES sensitivities or quadratures");
  s.block_size = block_size;
  s.block_rhs = std::move(block_rhs);
  s.absolute_tolerances = absolute_tolerances;
  s.dynamic.clear();
  s.quadratures.clear();
  for (std::size_t i = 0; i < block_size; ++i) s.dynamic.push_back(static_cast<sunindextype>(i));
  s.block_state.assign(block_size, 0.0);
  s.block_rate0.assign(block_size, 0.0);
  s.block_rate1.assign(block_size, 0.0);
}

void CvodeSolver::Restart(double t0, const double* x0, Rhs rhs, const double* s0, SensitivityRhs sensitivity_rhs) {
  Impl& s = *impl_;
  if (s.sensitivity_count == 0) throw std::logic_error("CvodeSolver::Restart: sensitivities not enabled");
  for (std::size_t j = 0; j < s.sensitivity_count; ++j)
    std::copy(s0 + j * s.n, s0 + (j + 1) * s.n, N_VGetArrayPointer(s.sensitivities[j]));
  s.sensitivity_rhs = std::move(sensitivity_rhs);
  Restart(t0, x0, std::move(rhs));
}

void CvodeSolver::AdvanceTo(double t, double stop_time, double* x, double* sensitivities) {
  AdvanceTo(t, stop_time, x);
  Impl& s = *impl_;
  realtype reached = 0.0;
  s.Check(CVodeGetSens(s.memory, &reached, s.sensitivities), "CVodeGetSens");
  for (std::size_t j = 0; j < s.sensitivity_count; ++j) {
    const double* column = N_VGetArrayPointer(s.sensitivities[j]);
    std::copy(column, column + s.n, sensitivities + j * s.n);
  }
}

void CvodeSolver::EnableQuadratures(std::size_t count) {
  Impl& s = *impl_;
  if (s.initialised) throw std::logic_error("CvodeSolver::EnableQuadratures: call before the first Restart");
  if (count == 0 || s.quadrature_state) return;
  s.quadrature_count = count;
  s.quadrature_state = N_VNew_Serial(static_cast<sunindextype>(count), s.context);
  if (!s.quadrature_state) throw std::runtime_error("CVODES: quadrature vector could not be created");
  if (s.options.compiled_vector_operations) UseCompiledSerialOperations(s.quadrature_state);
}

void CvodeSolver::Restart(double t0, const double* x0, Rhs rhs, const double* q0, QuadratureRhs quadrature_rhs) {
  Impl& s = *impl_;
  if (s.quadrature_count == 0) throw std::logic_error("CvodeSolver::Restart: quadratures not enabled");
  std::copy(q0, q0 + s.quadrature_count, N_VGetArrayPointer(s.quadrature_state));
  s.quadrature_rhs = std::move(quadrature_rhs);
  Restart(t0, x0, std::move(rhs));
}

void CvodeSolver::AdvanceWithQuadraturesTo(double t, double stop_time, double* x, double* q) {
  AdvanceTo(t, stop_time, x);
  Impl& s = *impl_;
  realtype reached = 0.0;
  s.Check(CVodeGetQuad(s.memory, &reached, s.quadrature_state), "CVodeGetQuad");
  const double* data = N_VGetArrayPointer(s.quadrature_state);
  std::copy(data, data + s.quadrature_count, q);
}

long CvodeSolver::quadrature_rhs_evaluations() const { return impl_->quadrature_rhs_calls; }

long CvodeSolver::sensitivity_rhs_evaluations() const { return impl_->sensitivity_rhs_calls; }

void CvodeSolver::AdvanceTo(double t, double stop_time, double* x) {
  Impl& s = *impl_;
  s.Check(CVodeSetStopTime(s.memory, stop_time), "CVodeSetStopTime");
  realtype reached = 0.0;
  const int flag = CVode(s.memory, t, s.y, &reached, CV_NORMAL);
  s.Check(flag, "CVode");
  const double* data = N_VGetArrayPointer(s.y);
  std::copy(data, data + s.n, x);
}

void CvodeSolver::EnableAdjoint(long steps_between_checkpoints, bool hermite) {
  Impl& s = *impl_;
  if (s.initialised) throw std::logic_error("CvodeSolver::EnableAdjoint: call before the first Restart");
  if (steps_between_checkpoints <= 0) throw std::invalid_argument("CvodeSolver::EnableAdjoint: steps must be > 0");
  s.adjoint_steps = steps_between_checkpoints;
  s.adjoint_hermite = hermite;
}

void CvodeSolver::AdvanceStepwiseTo(double t, const std::function<void(double, const double*)>& each_step, double* x) {
  Impl& s = *impl_;
  if (s.adjoint_steps == 0) throw std::logic_error("CvodeSolver::AdvanceStepwiseTo: needs EnableAdjoint");
  s.Check(CVodeSetStopTime(s.memory, t), "CVodeSetStopTime");
  realtype reached = 0.0;
  int checkpoints = 0;
  const double* data = N_VGetArrayPointer(s.y);
  for (long steps = 0;; ++steps) {
    if (steps >= s.options.max_steps) throw std::runtime_error("CVodeF: more than max_steps steps");
    const int flag = CVodeF(s.memory, t, s.y, &reached, CV_ONE_STEP, &checkpoints);
    s.Check(flag, "CVodeF");
    each_step(reached, data);
    if (flag == CV_TSTOP_RETURN || reached >= t) break;
  }
  std::copy(data, data + s.n, x);
}

void CvodeSolver::Interpolate(double t, double* x) {
  Impl& s = *impl_;
  if (!s.interpolated) {
    s.interpolated = N_VClone(s.y);
    if (!s.interpolated) throw std::runtime_error("CVODE: N_VClone failed");
  }
  s.Check(CVodeGetDky(s.memory, t, 0, s.interpolated), "CVodeGetDky");
  const double* data = N_VGetArrayPointer(s.interpolated);
  std::copy(data, data + s.n, x);
}

void* CvodeSolver::cvodes_memory() const { return impl_->memory; }

void* CvodeSolver::sundials_context() const { return impl_->context; }

long CvodeSolver::rhs_evaluations() const { return impl_->rhs_calls; }

long CvodeSolver::steps() const { return impl_->steps_before + impl_->Counter(CVodeGetNumSteps); }

}  // namespace clutchopt
