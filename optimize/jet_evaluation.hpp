// Exact first derivatives of a scalar-templated function by forward-mode automatic
// differentiation with ceres::Jet<double, N>: seed x_j = Jet(x_j, e_j), evaluate once,
// read f.v and g_i.v. One Jet evaluation gives the objective gradient and the whole
// constraint Jacobian (n ≤ N; unused dual parts stay zero).
#pragma once

#include <cstddef>
#include <span>
#include <stdexcept>
#include <string_view>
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

/// JetEvaluate for a problem that simulates the closed loop: an integrator failure (CVODE
/// gives up on a diverging or stiff response: a std::runtime_error whose text starts with
/// "CVODE") or a set point the model refuses at this design (std::domain_error) is a failed
/// evaluation, false, which the solvers step back from and report ("failed: the model
/// cannot be evaluated"), not the integrator's text as the run's error.
template <class Function, class Jet = GradientJet>
bool SimulatingJetEvaluate(const Function& function, std::span<const double> x, double& objective,
                           std::span<double> constraints, std::span<double> objective_gradient, std::span<double> jacobian) {
  try {
    return JetEvaluate<Function, Jet>(function, x, objective, constraints, objective_gradient, jacobian);
  } catch (const std::domain_error&) {
    return false;
  } catch (const std::runtime_error& error) {
    if (std::string_view(error.what()).starts_with("CVODE")) return false;
    throw;
  }
}

}  // namespace clutchopt::optimize
