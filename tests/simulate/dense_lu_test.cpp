// Tests of simulate/dense_lu.hpp, the Newton matrices' LU: the solve against Eigen's
// partial-pivoting LU (an independent implementation), singular pivots reported, and the
// several-columns solve (the augmented sensitivities' block-diagonal Newton matrix) giving
// every column bit for bit what the one-column solve gives.
#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cstring>
#include <random>
#include <vector>

#include "simulate/dense_lu.hpp"

namespace simulate_dense_lu_test {  // each test file in its own namespace: tests/CMakeLists.txt compiles them in unity
                                    // batches

using namespace clutchopt;

// M = I − γJ with a random J, as CVODE forms it, row-major; every size the solvers meet.
std::vector<double> NewtonMatrix(std::size_t n, std::mt19937& random) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  std::vector<double> m(n * n);
  for (std::size_t r = 0; r < n; ++r)
    for (std::size_t c = 0; c < n; ++c) m[r * n + c] = (r == c ? 1.0 : 0.0) - 3.0 * entry(random);
  return m;
}

TEST_CASE("dense LU: the solve agrees with Eigen's partial-pivoting LU", "[simulate][dense_lu]") {
  std::mt19937 random(7);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (std::size_t n : {1u, 2u, 6u, 9u, 15u}) {
    const std::vector<double> m = NewtonMatrix(n, random);
    std::vector<double> lu = m, b(n);
    for (double& v : b) v = entry(random);
    std::vector<std::size_t> pivot(n);
    REQUIRE(FactorDenseLu(lu.data(), pivot.data(), n) == 0);
    std::vector<double> x = b;
    SolveDenseLu(lu.data(), pivot.data(), n, x.data());
    const Eigen::MatrixXd a = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        m.data(), static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
    const Eigen::VectorXd expected =
        a.partialPivLu().solve(Eigen::Map<const Eigen::VectorXd>(b.data(), static_cast<Eigen::Index>(n)));
    const double condition = a.norm() * a.inverse().norm();
    for (std::size_t i = 0; i < n; ++i)
      CHECK(std::abs(x[i] - expected[static_cast<Eigen::Index>(i)]) <=
            1e-14 * condition * (1.0 + expected.lpNorm<Eigen::Infinity>()));
  }
}

// The compile-time size (unrolled loops) runs the same operations in the same order.
template <std::size_t kSize>
std::size_t DifferingFromRuntimeSize(std::mt19937& random) {
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  std::vector<double> lu = NewtonMatrix(kSize, random);
  std::vector<std::size_t> pivot(kSize);
  REQUIRE(FactorDenseLu(lu.data(), pivot.data(), kSize) == 0);
  std::vector<double> runtime(kSize), fixed(kSize);
  for (double& v : runtime) v = entry(random);
  fixed = runtime;
  SolveDenseLu(lu.data(), pivot.data(), kSize, runtime.data());
  SolveDenseLu<kSize>(lu.data(), pivot.data(), 0, fixed.data());
  return kSize - static_cast<std::size_t>(
                     std::count_if(runtime.begin(), runtime.end(), [&, i = std::size_t{0}](double v) mutable {
                       return std::memcmp(&v, &fixed[i++], sizeof v) == 0;
                     }));
}

TEST_CASE("dense LU: the compile-time size gives the runtime size's solve bit for bit", "[simulate][dense_lu]") {
  std::mt19937 random(5);
  for (int repeat = 0; repeat < 20; ++repeat) {
    CHECK(DifferingFromRuntimeSize<6>(random) == 0);
    CHECK(DifferingFromRuntimeSize<15>(random) == 0);
  }
}

TEST_CASE("dense LU: an exactly zero pivot is reported as k + 1", "[simulate][dense_lu]") {
  // Column 1 is zero below and on the diagonal after the first elimination step.
  std::vector<double> lu = {2.0, 4.0, 1.0,  //
                            1.0, 2.0, 3.0,  //
                            4.0, 8.0, 5.0};
  std::vector<std::size_t> pivot(3);
  CHECK(FactorDenseLu(lu.data(), pivot.data(), 3) == 2);
}

TEST_CASE("dense LU: several columns at once give each column's one-column solve bit for bit", "[simulate][dense_lu]") {
  std::mt19937 random(11);
  std::uniform_real_distribution<double> entry(-1.0, 1.0);
  for (std::size_t n : {1u, 6u, 15u})
    for (std::size_t count : {1u, 3u, 8u}) {
      std::vector<double> lu = NewtonMatrix(n, random);
      std::vector<std::size_t> pivot(n);
      REQUIRE(FactorDenseLu(lu.data(), pivot.data(), n) == 0);
      std::vector<double> columns(n * count), together(n * count);  // column-major, row-major
      for (double& v : columns) v = entry(random);
      for (std::size_t j = 0; j < count; ++j)
        for (std::size_t r = 0; r < n; ++r) together[r * count + j] = columns[j * n + r];
      SolveDenseLuColumns(lu.data(), pivot.data(), n, together.data(), count);
      std::size_t differing = 0;
      for (std::size_t j = 0; j < count; ++j) {
        SolveDenseLu(lu.data(), pivot.data(), n, &columns[j * n]);
        for (std::size_t r = 0; r < n; ++r)
          differing += std::memcmp(&columns[j * n + r], &together[r * count + j], sizeof(double)) != 0;
      }
      INFO("n " << n << ", columns " << count);
      CHECK(differing == 0);
    }
}

}  // namespace simulate_dense_lu_test
