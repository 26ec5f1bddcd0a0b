// Exact first derivatives of a scalar-templated function by forward-mode automatic
// differentiation with ceres::Jet<double, N>: seed x_j = Jet(x_j, e_j), evaluate once,
// read f.v and g_i.v. One Jet evaluation gives the objective gradient and the whole
// constraint Jacobian (n ≤ N; unused dual parts stay zero).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

#include <ceres/jet.h>

namespace clutchopt::optimize {

/// Largest number of design variables the Jet evaluation supports.
inline constexpr int kMaxJetVariables = 16;
using GradientJet = ceres::Jet<double, kMaxJetVariables>;

/// Evaluates `function` (callable as function(std::span<const T> x, T& f, std::span<T> g)
/// -> bool for T = double and T = Jet, by default GradientJet) and, when the gradient spans are not
/// empty, its exact derivatives. Spans as in Problem::Evaluate.
template <class Function, class Jet = GradientJet>
bool JetEvaluate(const Function& function, std::span<const double> x, double& objective,
                 std::span<double> constraints, std::span<double> objective_gradient, std::span<double> jacobian) {
  const std::size_t n = x.size();
  const std::size_t m = constraints.size();
  if (objective_gradient.empty() && jacobian.empty()) {
    return function(x, objective, constraints);
  }
  if (n > static_cast<std::size_t>(Jet::DIMENSION))
    throw std::invalid_argument("JetEvaluate: more design variables than the Jet dimension");
  std::vector<Jet> xj(n), gj(m);
  for (std::size_t j = 0; j < n; ++j) xj[j] = Jet(x[j], static_cast<int>(j));
  Jet fj;
  if (!function(std::span<const Jet>(xj), fj, std::span<Jet>(gj))) return false;
  objective = fj.a;
  for (std::size_t i = 0; i < m; ++i) constraints[i] = gj[i].a;
  if (!objective_gradient.empty())
    for (std::size_t j = 0; j < n; ++j) objective_gradient[j] = fj.v[static_cast<int>(j)];
  if (!jacobian.empty())
    for (std::size_t i = 0; i < m; ++i)
      for (std::size_t j = 0; j < n; ++j) jacobian[i * n + j] = gj[i].v[static_cast<int>(j)];
  return true;
}

}  // namespace clutchopt::optimize
