// Weighted nonlinear least squares of a curve form by a bounded Levenberg-Marquardt method
// that streams the points a block at a time, instead of Ceres's trust region over an n × p
// Jacobian held in memory:
//   min F(p) = ½ Σ r_i²,  r_i = sqrt(w_i) (y_i − f(x_i; p)),  lower ≤ p ≤ upper,
// fixed parameters held at their start. One pass over the points at p gives F, the
// gradient g = Jᵀr and the Gauss-Newton matrix A = JᵀJ (J = ∂r/∂p over the free
// parameters, J_i = −sqrt(w_i) ∇f(x_i; p)), summed a block of RowBlockQr::kBlockRows
// points at a time from one batch call of the form (CurveForm::ForcesAndJacobian): no
// array of n entries is built. A step solves (A + μ D) δ = −g, D = diag(A) clamped to
// [1e-6, 1e32] (Ceres's LM scaling), by Cholesky; the trial point Π(p + δ) is the step
// projected onto the bounds, and ONE pass there gives F, g and A at once (accepted: they
// are the next iteration's; rejected: μ grows). The ratio ρ of the actual to the
// predicted decrease −(gᵀd + ½ dᵀA d), d = Π(p + δ) − p, steers μ = 1 / radius as Ceres's
// LEVENBERG_MARQUARDT strategy does (radius × 1 / max(1/3, 1 − (2ρ − 1)³) after a
// success, ÷ 2, 4, 8, … after failures; start 1e4). Stops like Ceres with FitCurve's
// tolerances: an accepted step that lowers F by at most 1e-14 F, a step ‖d‖ ≤ 1e-12
// (‖p‖ + 1e-12), a projected gradient ‖p − Π(p − g)‖∞ ≤ 1e-14, or radius < 1e-32
// (converged); max_iterations (not converged). A trial point with a non-finite residual
// is rejected, as Ceres rejects it.
// Memory: a few blocks of 256 rows, independent of n (the page faults of large per-fit
// allocations were a third of an exp-tanh fit's time in a fresh process, docs/fit.md).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "fit/curve_form.hpp"

namespace clutchopt::fit {

/// The points of a fit as FitCurve holds them: travel [m] (the form takes mm), force [N],
/// weight (null: all 1).
struct StreamedPoints {
  const double* travel_m = nullptr;
  const double* force_N = nullptr;
  const double* weight = nullptr;
  std::size_t count = 0;
};

struct LevenbergMarquardtFit {
  std::vector<double> parameters;  ///< internal, at the end (the minimiser when converged)
  bool converged = false;
  int iterations = 0;              ///< steps tried (accepted or not)
  int passes = 0;                  ///< passes over the points
  double initial_cost = 0.0, final_cost = 0.0;  ///< F = ½ Σ r² [N²]
  std::string termination;         ///< why it stopped
};

/// The fit from `start` (internal units, inside the bounds of `specs`).
LevenbergMarquardtFit FitLevenbergMarquardt(const CurveForm& form, const std::vector<ParameterSpec>& specs,
                                            const StreamedPoints& points, std::vector<double> start, int max_iterations);

}  // namespace clutchopt::fit
