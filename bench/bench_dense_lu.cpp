// The Newton matrices' LU of the closed loop's CVODE runs: M = I − γJ over the 6 dynamic
// states (simulate/adaptive.cpp), factored and solved by three implementations in one run:
//   impl 0: simulate/dense_lu.hpp, FactorDenseLu<6> / SolveDenseLu<6> (row-major, in use);
//   impl 1: Eigen's fixed-size Eigen::PartialPivLU<Eigen::Matrix<double, 6, 6>>;
//   impl 2: SUNDIALS' dense linear solver (SUNLinSol_Dense on a SUNDenseMatrix: what CVODE
//           uses without the custom solver, through its setup and solve calls).
// The matrices: J of the closed loop at 16 states along the 36 rad step (forward
// differences of the prepared right-hand side, as CVODE forms it), γ from 1e-5 to 1e-3 s;
// each iteration takes the next one, so nothing is hoisted. The factorisation copies M in
// first (each implementation overwrites its input or keeps its own copy). Counter: the
// largest difference of the solutions from impl 0 relative to their largest entry (all
// three must solve the same systems).
//   taskset -c 1 build/bench/bench_dense_lu --benchmark_repetitions=10
//     --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
// (one command line).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <Eigen/Dense>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "simulate/closed_loop.hpp"
#include "simulate/dense_lu.hpp"

namespace {

using namespace clutchopt;

constexpr std::size_t kSize = 6;
constexpr std::size_t kMatrices = 16;
using Matrix6 = Eigen::Matrix<double, 6, 6>;  // column-major, Eigen's default
using Vector6 = Eigen::Matrix<double, 6, 1>;

struct NewtonSystem {
  Matrix6 matrix;  // M = I − γJ
  Vector6 rhs;     // a right-hand side of the Newton iteration's size
};

// J over the 6 dynamic states (plant 0-2, controller 3-5) at a state of the step, by
// forward differences with increments √eps |x| (CVODE's, without its weights).
Matrix6 DynamicJacobian(const ForceAidedSystem<double>& system, const std::array<double, kClosedLoopStateSize>& x) {
  const auto prepared = system.Prepare();
  std::array<double, kClosedLoopStateSize> f0{}, f1{}, shifted = x;
  prepared.Derivative(x, 36.0, 0.0, f0, false);
  Matrix6 jacobian;
  for (std::size_t c = 0; c < kSize; ++c) {
    const double increment = std::sqrt(2.2e-16) * std::max(std::abs(x[c]), 1e-3);
    shifted[c] = x[c] + increment;
    prepared.Derivative(shifted, 36.0, 0.0, f1, false);
    shifted[c] = x[c];
    for (std::size_t r = 0; r < kSize; ++r)
      jacobian(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c)) = (f1[r] - f0[r]) / increment;
  }
  return jacobian;
}

const std::vector<NewtonSystem>& Systems() {
  static const std::vector<NewtonSystem> systems = [] {
    const ForceAidedSystem<double> system;
    std::vector<NewtonSystem> out;
    for (std::size_t k = 0; k < kMatrices; ++k) {
      auto x = system.InitialState(0.0);
      const double u = double(k) / double(kMatrices - 1);
      x[0] = 36.0 * u;                                 // motor angle along the step [rad]
      x[1] = 90.0 * std::sin(3.0 * u);                 // motor speed [rad/s]
      x[2] = 8.0 * std::cos(5.0 * u);                  // current [A]
      x[3] = 1e-3 * u, x[4] = 36.0 * u - 0.5, x[5] = 1e-4 * u;  // controller states
      const double gamma = std::pow(10.0, -5.0 + 2.0 * u);     // [s]
      NewtonSystem s;
      s.matrix = Matrix6::Identity() - gamma * DynamicJacobian(system, x);
      for (std::size_t r = 0; r < kSize; ++r) s.rhs(static_cast<Eigen::Index>(r)) = std::cos(1.0 + double(r + k));
      out.push_back(s);
    }
    return out;
  }();
  return systems;
}

// impl 0: row-major copy, FactorDenseLu<6>, SolveDenseLu<6>.
struct OwnLu {
  std::array<double, kSize * kSize> lu{};
  std::array<std::size_t, kSize> pivot{};
  int Factor(const Matrix6& m) {
    for (std::size_t r = 0; r < kSize; ++r)
      for (std::size_t c = 0; c < kSize; ++c) lu[r * kSize + c] = m(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    return FactorDenseLu<kSize>(lu.data(), pivot.data(), kSize);
  }
  void Solve(const Vector6& b, Vector6& x) const {
    x = b;
    SolveDenseLu<kSize>(lu.data(), pivot.data(), kSize, x.data());
  }
};

// impl 1: Eigen's fixed-size partial-pivoting LU.
struct EigenLu {
  Eigen::PartialPivLU<Matrix6> lu{Matrix6::Identity()};
  int Factor(const Matrix6& m) {
    lu.compute(m);
    return 0;
  }
  void Solve(const Vector6& b, Vector6& x) const { x = lu.solve(b); }
};

// impl 2: SUNDIALS' dense linear solver (column-major SUNDenseMatrix, factored in place).
struct SundialsLu {
  SUNContext context = nullptr;
  N_Vector x = nullptr, b = nullptr;
  SUNMatrix matrix = nullptr;
  SUNLinearSolver solver = nullptr;
  SundialsLu() {
    SUNContext_Create(nullptr, &context);
    x = N_VNew_Serial(kSize, context);
    b = N_VNew_Serial(kSize, context);
    matrix = SUNDenseMatrix(kSize, kSize, context);
    solver = SUNLinSol_Dense(x, matrix, context);
    SUNLinSolInitialize(solver);
  }
  ~SundialsLu() {
    SUNLinSolFree(solver);
    SUNMatDestroy(matrix);
    N_VDestroy(b);
    N_VDestroy(x);
    SUNContext_Free(&context);
  }
  SundialsLu(const SundialsLu&) = delete;
  SundialsLu& operator=(const SundialsLu&) = delete;
  int Factor(const Matrix6& m) {
    std::copy(m.data(), m.data() + kSize * kSize, SUNDenseMatrix_Data(matrix));  // both column-major
    return SUNLinSolSetup(solver, matrix);
  }
  void Solve(const Vector6& rhs, Vector6& solution) {
    std::copy(rhs.data(), rhs.data() + kSize, N_VGetArrayPointer(b));
    SUNLinSolSolve(solver, matrix, x, b, 0.0);
    std::copy(N_VGetArrayPointer(x), N_VGetArrayPointer(x) + kSize, solution.data());
  }
};

// The largest difference of impl's solutions from impl 0's, relative to their largest entry.
template <class Lu>
double WorstDifference(Lu& lu) {
  OwnLu own;
  double worst = 0.0;
  for (const auto& s : Systems()) {
    Vector6 expected, actual;
    own.Factor(s.matrix);
    own.Solve(s.rhs, expected);
    lu.Factor(s.matrix);
    lu.Solve(s.rhs, actual);
    worst = std::max(worst, (actual - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff());
  }
  return worst;
}

// Factorisation then one solve, every entry of each factorisation's matrix depending on the
// last solution (by 1e-300 of it: the same numbers), as in CVODE where a solve follows each
// setup: the latency of the pair, not the throughput of independent calls.
template <class Lu>
void FactorAndSolve(benchmark::State& state) {
  Lu lu;
  const auto& systems = Systems();
  std::size_t k = 0;
  int failed = 0;
  Vector6 solution = Vector6::Zero();
  for (auto _ : state) {
    Matrix6 m = systems[k].matrix;
    m.array() += 1e-300 * solution(0);
    failed |= lu.Factor(m);
    lu.Solve(systems[k].rhs, solution);
    const Vector6& computed = solution;  // const: see bench_quasi_static.cpp on DoNotOptimize
    benchmark::DoNotOptimize(computed);
    k = (k + 1) % kMatrices;
  }
  if (failed != 0) state.SkipWithError("a factorisation reported a zero pivot");
  state.counters["difference_from_own"] = WorstDifference(lu);
}

// Solves with the factors of the 16 matrices; chained (Arg 1): every entry of each
// right-hand side depends on the last solution's last computed entry (by 1e-300 of it), as
// the Newton iterations' do — the solve's latency; independent (Arg 0): the throughput of
// independent solves.
template <class Lu>
void Solve(benchmark::State& state) {
  std::vector<Lu> factors(kMatrices);
  const auto& systems = Systems();
  for (std::size_t k = 0; k < kMatrices; ++k) factors[k].Factor(systems[k].matrix);
  const bool chained = state.range(1) == 1;
  Vector6 solution = Vector6::Zero(), rhs;
  std::size_t k = 0;
  for (auto _ : state) {
    rhs = systems[k].rhs;
    if (chained) rhs.array() += 1e-300 * solution(0);  // θ_m last of the back substitution
    factors[k].Solve(rhs, solution);
    const Vector6& computed = solution;  // const: see bench_quasi_static.cpp on DoNotOptimize
    benchmark::DoNotOptimize(computed);
    k = (k + 1) % kMatrices;
  }
}

// The augmented corrector's block-diagonal solve (simulate/adaptive.cpp BlockSolve): the
// 8 blocks (state and 7 sensitivities) as the columns of one 6 × 8 right-hand side, chained
// as above. impl 0: SolveDenseLuColumns (row-major columns), impl 1: Eigen's solve of a
// Matrix<double, 6, 8>.
constexpr int kColumns = 8;
using Columns = Eigen::Matrix<double, 6, kColumns>;

void BM_LuSolveColumns(benchmark::State& state) {
  const auto& systems = Systems();
  std::vector<OwnLu> own(kMatrices);
  std::vector<EigenLu> eigen(kMatrices);
  std::vector<Columns> rhs(kMatrices);
  for (std::size_t k = 0; k < kMatrices; ++k) {
    own[k].Factor(systems[k].matrix);
    eigen[k].Factor(systems[k].matrix);
    for (int j = 0; j < kColumns; ++j) rhs[k].col(j) = systems[(k + static_cast<std::size_t>(j)) % kMatrices].rhs;
  }
  const bool use_eigen = state.range(0) == 1;
  Columns solution = Columns::Zero(), b;
  Eigen::Matrix<double, 6, kColumns, Eigen::RowMajor> row_major;
  std::size_t k = 0;
  for (auto _ : state) {
    b = rhs[k];
    b.array() += 1e-300 * solution(0, kColumns - 1);
    if (use_eigen) {
      solution = eigen[k].lu.solve(b);
    } else {
      row_major = b;
      SolveDenseLuColumns(own[k].lu.data(), own[k].pivot.data(), kSize, row_major.data(), kColumns);
      solution = row_major;
    }
    const Columns& computed = solution;
    benchmark::DoNotOptimize(computed);
    k = (k + 1) % kMatrices;
  }
}
BENCHMARK(BM_LuSolveColumns)->ArgName("impl")->Arg(0)->Arg(1);

void BM_LuFactorAndSolve(benchmark::State& state) {
  switch (state.range(0)) {
    case 0: FactorAndSolve<OwnLu>(state); break;
    case 1: FactorAndSolve<EigenLu>(state); break;
    default: FactorAndSolve<SundialsLu>(state); break;
  }
}
void BM_LuSolve(benchmark::State& state) {
  switch (state.range(0)) {
    case 0: Solve<OwnLu>(state); break;
    case 1: Solve<EigenLu>(state); break;
    default: Solve<SundialsLu>(state); break;
  }
}
BENCHMARK(BM_LuFactorAndSolve)->ArgName("impl")->Arg(0)->Arg(1)->Arg(2);
BENCHMARK(BM_LuSolve)->ArgNames({"impl", "chained"})->ArgsProduct({{0, 1, 2}, {0, 1}});

}  // namespace

BENCHMARK_MAIN();
