// A SUNDIALS linear solver of our own for an integrator that factors its Newton matrix
// M = I − γ J itself, in its linear-system callback: type direct, id custom, a setup that
// does nothing (the factorisation is made already), the caller's solve (M x = b by that
// factorisation) and a free that releases the solver's empty shell only (the content is the
// caller's). Used by the forward integrator (simulate/adaptive.cpp) and by the adjoint's
// backward problem (simulate/backward_problem.cpp).
#pragma once

#include <stdexcept>

#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

namespace clutchopt {

/// The solve of a custom linear solver: x = M⁻¹ b with the factorisation held by its content.
using CustomLinearSolve = int (*)(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, realtype tolerance);

/// A new custom linear solver holding `content` and solving by `solve`; throws
/// std::runtime_error(failure) when SUNDIALS cannot create it. The caller frees it
/// (SUNLinSolFree) before its content.
inline SUNLinearSolver NewCustomLinearSolver(SUNContext context, void* content, CustomLinearSolve solve, const char* failure) {
  SUNLinearSolver solver = SUNLinSolNewEmpty(context);
  if (!solver) throw std::runtime_error(failure);
  solver->content = content;
  solver->ops->gettype = [](SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; };
  solver->ops->getid = [](SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; };
  solver->ops->setup = [](SUNLinearSolver, SUNMatrix) { return 0; };
  solver->ops->solve = solve;
  solver->ops->free = [](SUNLinearSolver self) {
    SUNLinSolFreeEmpty(self);
    return 0;
  };
  return solver;
}

}  // namespace clutchopt
