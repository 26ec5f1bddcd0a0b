#include "simulate/fast_serial_vector.hpp"

#include <cmath>
#include <limits>

namespace clutchopt {
namespace {

// Element loops: every op reads element k of its inputs before it writes element k of its
// output, so an output may be one of its inputs (as SUNDIALS allows).
inline long Length(N_Vector v) { return static_cast<long>(NV_LENGTH_S(v)); }
inline double* Data(N_Vector v) { return NV_DATA_S(v); }

// z = a x + b y with NVECTOR_SERIAL's cases: a = b (≠ ±1) → a (x + y), a = −b (≠ ±1) →
// a (x − y); every other case there (axpy, sums, differences, one coefficient ±1) equals
// a x + b y exactly in IEEE arithmetic (1·x = x, negation exact, + commutative).
// The case depends on a and b only: chosen once per call (also for a whole vector array).
enum class SumCase { common_factor, common_factor_difference, sum, axpy, xpby, general };

inline SumCase ClassifySum(double a, double b) {
  const bool unit = a == 1.0 || a == -1.0 || b == 1.0 || b == -1.0;
  if (!unit && a == b) return SumCase::common_factor;
  if (!unit && a == -b) return SumCase::common_factor_difference;
  if (a == 1.0 && b == 1.0) return SumCase::sum;
  if (b == 1.0) return SumCase::axpy;
  if (a == 1.0) return SumCase::xpby;
  return SumCase::general;
}

inline void ApplySum(SumCase sum_case, double a, const double* xd, double b, const double* yd, double* zd, long n) {
  switch (sum_case) {
    case SumCase::common_factor:
      for (long k = 0; k < n; ++k) zd[k] = a * (xd[k] + yd[k]);
      return;
    case SumCase::common_factor_difference:
      for (long k = 0; k < n; ++k) zd[k] = a * (xd[k] - yd[k]);
      return;
    case SumCase::sum:
      for (long k = 0; k < n; ++k) zd[k] = xd[k] + yd[k];
      return;
    case SumCase::axpy:
      for (long k = 0; k < n; ++k) zd[k] = a * xd[k] + yd[k];
      return;
    case SumCase::xpby:
      for (long k = 0; k < n; ++k) zd[k] = xd[k] + b * yd[k];
      return;
    case SumCase::general:
      for (long k = 0; k < n; ++k) zd[k] = a * xd[k] + b * yd[k];
      return;
  }
}

void LinearSum(double a, N_Vector x, double b, N_Vector y, N_Vector z) {
  ApplySum(ClassifySum(a, b), a, Data(x), b, Data(y), Data(z), Length(z));
}

void Const(double c, N_Vector z) {
  const long n = Length(z);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = c;
}

void Prod(N_Vector x, N_Vector y, N_Vector z) {
  const long n = Length(z);
  const double *xd = Data(x), *yd = Data(y);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = xd[k] * yd[k];
}

void Div(N_Vector x, N_Vector y, N_Vector z) {
  const long n = Length(z);
  const double *xd = Data(x), *yd = Data(y);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = xd[k] / yd[k];
}

void Scale(double c, N_Vector x, N_Vector z) {
  const long n = Length(z);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = c * xd[k];
}

void Abs(N_Vector x, N_Vector z) {
  const long n = Length(z);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = std::abs(xd[k]);
}

void Inv(N_Vector x, N_Vector z) {
  const long n = Length(z);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = 1.0 / xd[k];
}

void AddConst(N_Vector x, double b, N_Vector z) {
  const long n = Length(z);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = xd[k] + b;
}

double DotProd(N_Vector x, N_Vector y) {
  const long n = Length(x);
  const double *xd = Data(x), *yd = Data(y);
  double sum = 0.0;
  for (long k = 0; k < n; ++k) sum += xd[k] * yd[k];
  return sum;
}

double MaxNorm(N_Vector x) {
  const long n = Length(x);
  const double* xd = Data(x);
  double max = 0.0;
  for (long k = 0; k < n; ++k)
    if (std::abs(xd[k]) > max) max = std::abs(xd[k]);
  return max;
}

double WeightedSquareSum(N_Vector x, N_Vector w) {
  const long n = Length(x);
  const double *xd = Data(x), *wd = Data(w);
  double sum = 0.0;
  for (long k = 0; k < n; ++k) {
    const double product = xd[k] * wd[k];
    sum += product * product;
  }
  return sum;
}

double WeightedSquareSumMask(N_Vector x, N_Vector w, N_Vector id) {
  const long n = Length(x);
  const double *xd = Data(x), *wd = Data(w), *mask = Data(id);
  double sum = 0.0;
  for (long k = 0; k < n; ++k)
    if (mask[k] > 0.0) {
      const double product = xd[k] * wd[k];
      sum += product * product;
    }
  return sum;
}

double WrmsNorm(N_Vector x, N_Vector w) {
  return std::sqrt(WeightedSquareSum(x, w) / static_cast<double>(Length(x)));
}

double WrmsNormMask(N_Vector x, N_Vector w, N_Vector id) {
  return std::sqrt(WeightedSquareSumMask(x, w, id) / static_cast<double>(Length(x)));
}

double Min(N_Vector x) {
  const long n = Length(x);
  const double* xd = Data(x);
  double min = xd[0];
  for (long k = 1; k < n; ++k)
    if (xd[k] < min) min = xd[k];
  return min;
}

double WL2Norm(N_Vector x, N_Vector w) { return std::sqrt(WeightedSquareSum(x, w)); }

double L1Norm(N_Vector x) {
  const long n = Length(x);
  const double* xd = Data(x);
  double sum = 0.0;
  for (long k = 0; k < n; ++k) sum += std::abs(xd[k]);
  return sum;
}

void Compare(double c, N_Vector x, N_Vector z) {
  const long n = Length(z);
  const double* xd = Data(x);
  double* zd = Data(z);
  for (long k = 0; k < n; ++k) zd[k] = std::abs(xd[k]) >= c ? 1.0 : 0.0;
}

booleantype InvTest(N_Vector x, N_Vector z) {
  const long n = Length(z);
  const double* xd = Data(x);
  double* zd = Data(z);
  booleantype no_zero = SUNTRUE;
  for (long k = 0; k < n; ++k) {
    if (xd[k] == 0.0) no_zero = SUNFALSE;
    else zd[k] = 1.0 / xd[k];
  }
  return no_zero;
}

booleantype ConstrMask(N_Vector c, N_Vector x, N_Vector m) {
  const long n = Length(x);
  const double *cd = Data(c), *xd = Data(x);
  double* md = Data(m);
  bool violated = false;
  for (long k = 0; k < n; ++k) {
    md[k] = 0.0;
    if (cd[k] == 0.0) continue;
    if ((std::abs(cd[k]) > 1.5 && xd[k] * cd[k] <= 0.0) || (std::abs(cd[k]) > 0.5 && xd[k] * cd[k] < 0.0)) {
      md[k] = 1.0;
      violated = true;
    }
  }
  return violated ? SUNFALSE : SUNTRUE;
}

double MinQuotient(N_Vector num, N_Vector denom) {
  const long n = Length(num);
  const double *nd = Data(num), *dd = Data(denom);
  bool first = true;
  double min = std::numeric_limits<double>::max();  // SUNDIALS' BIG_REAL
  for (long k = 0; k < n; ++k) {
    if (dd[k] == 0.0) continue;
    const double q = nd[k] / dd[k];
    if (first) min = q, first = false;
    else if (q < min) min = q;
  }
  return min;
}

// Fused and vector-array operations: the loops of SUNDIALS' generic fallbacks
// (sundials_nvector.c) over the ops above, in the same order — the same numbers, without
// the unoptimised library's dispatch loops.
int LinearCombination(int count, double* c, N_Vector* x, N_Vector z) {  // Scale, then z += c_i x_i
  Scale(c[0], x[0], z);
  for (int i = 1; i < count; ++i) LinearSum(c[i], x[i], 1.0, z, z);
  return 0;
}

int ScaleAddMulti(int count, double* a, N_Vector x, N_Vector* y, N_Vector* z) {
  for (int i = 0; i < count; ++i) LinearSum(a[i], x, 1.0, y[i], z[i]);
  return 0;
}

int DotProdMulti(int count, N_Vector x, N_Vector* y, double* products) {
  for (int i = 0; i < count; ++i) products[i] = DotProd(x, y[i]);
  return 0;
}

int LinearSumVectorArray(int count, double a, N_Vector* x, double b, N_Vector* y, N_Vector* z) {
  const SumCase sum_case = ClassifySum(a, b);
  for (int i = 0; i < count; ++i) ApplySum(sum_case, a, Data(x[i]), b, Data(y[i]), Data(z[i]), Length(z[i]));
  return 0;
}

int ScaleVectorArray(int count, double* c, N_Vector* x, N_Vector* z) {
  for (int i = 0; i < count; ++i) Scale(c[i], x[i], z[i]);
  return 0;
}

int ConstVectorArray(int count, double c, N_Vector* z) {
  for (int i = 0; i < count; ++i) Const(c, z[i]);
  return 0;
}

int WrmsNormVectorArray(int count, N_Vector* x, N_Vector* w, double* norms) {
  for (int i = 0; i < count; ++i) norms[i] = WrmsNorm(x[i], w[i]);
  return 0;
}

int WrmsNormMaskVectorArray(int count, N_Vector* x, N_Vector* w, N_Vector id, double* norms) {
  for (int i = 0; i < count; ++i) norms[i] = WrmsNormMask(x[i], w[i], id);
  return 0;
}

// Z[j][i] = a_j X[i] + Y[j][i], for i, for j (the fallback's order).
int ScaleAddMultiVectorArray(int count, int sums, double* a, N_Vector* x, N_Vector** y, N_Vector** z) {
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < sums; ++j)
      ApplySum(ClassifySum(a[j], 1.0), a[j], Data(x[i]), 1.0, Data(y[j][i]), Data(z[j][i]), Length(z[j][i]));
  return 0;
}

// Z[i] = Σ_j c_j X[j][i], for i (each as LinearCombination).
int LinearCombinationVectorArray(int count, int sums, double* c, N_Vector** x, N_Vector* z) {
  for (int i = 0; i < count; ++i) {
    Scale(c[0], x[0][i], z[i]);
    for (int j = 1; j < sums; ++j) LinearSum(c[j], x[j][i], 1.0, z[i], z[i]);
  }
  return 0;
}

}  // namespace

N_Vector UseCompiledSerialOperations(N_Vector v) {
  if (!v || N_VGetVectorID(v) != SUNDIALS_NVEC_SERIAL) return v;
  N_Vector_Ops ops = v->ops;
  ops->nvlinearsum = LinearSum;
  ops->nvconst = Const;
  ops->nvprod = Prod;
  ops->nvdiv = Div;
  ops->nvscale = Scale;
  ops->nvabs = Abs;
  ops->nvinv = Inv;
  ops->nvaddconst = AddConst;
  ops->nvdotprod = DotProd;
  ops->nvmaxnorm = MaxNorm;
  ops->nvwrmsnorm = WrmsNorm;
  ops->nvwrmsnormmask = WrmsNormMask;
  ops->nvmin = Min;
  ops->nvwl2norm = WL2Norm;
  ops->nvl1norm = L1Norm;
  ops->nvcompare = Compare;
  ops->nvinvtest = InvTest;
  ops->nvconstrmask = ConstrMask;
  ops->nvminquotient = MinQuotient;
  ops->nvdotprodlocal = DotProd;
  ops->nvmaxnormlocal = MaxNorm;
  ops->nvminlocal = Min;
  ops->nvl1normlocal = L1Norm;
  ops->nvinvtestlocal = InvTest;
  ops->nvconstrmasklocal = ConstrMask;
  ops->nvminquotientlocal = MinQuotient;
  ops->nvwsqrsumlocal = WeightedSquareSum;
  ops->nvwsqrsummasklocal = WeightedSquareSumMask;
  ops->nvlinearcombination = LinearCombination;
  ops->nvscaleaddmulti = ScaleAddMulti;
  ops->nvdotprodmulti = DotProdMulti;
  ops->nvlinearsumvectorarray = LinearSumVectorArray;
  ops->nvscalevectorarray = ScaleVectorArray;
  ops->nvconstvectorarray = ConstVectorArray;
  ops->nvwrmsnormvectorarray = WrmsNormVectorArray;
  ops->nvwrmsnormmaskvectorarray = WrmsNormMaskVectorArray;
  ops->nvscaleaddmultivectorarray = ScaleAddMultiVectorArray;
  ops->nvlinearcombinationvectorarray = LinearCombinationVectorArray;
  return v;
}

}  // namespace clutchopt
