"""The sizing problem (Problem 1: spring and lever on the quasi-static model,
optimize/quasi_static_design.hpp) from Python dicts: read and checked by the study reader
of [[optimize]] (the same messages), solved by the same drivers (Ipopt, NLopt), and
evaluated with exact Jet gradients for scipy.optimize.minimize or any other framework."""

import numpy

from . import _clutchopt
from ._parameters import resolved

__all__ = ["SizingProblem", "OptimizationResult"]


class OptimizationResult:
    """What :meth:`SizingProblem.solve` found: ``summary`` is the section summary
    ``clutchopt optimize`` writes to summary.json (without its file list); the attributes are
    views of it: ``status`` ("optimal", "infeasible: ...", ...), ``feasible``, ``objective``
    [objective unit], ``x`` (the first solver's optimum, numpy, in the order of ``names``),
    ``design`` ({parameter: value [SI]}), ``figures`` (the optimum's figures on the 401-point
    check grid: peak_motor_torque_engaging_Nm, min_fail_safe_margin_N, ...), ``figures_start``,
    ``solvers_agree`` and ``results`` (one dict per solver: variables, constraints with
    multipliers, iterations, evaluations)."""

    def __init__(self, summary):
        self.summary = summary
        self.status = summary["status"]
        self.feasible = summary["feasible"]
        self.objective = summary["objective"]
        self.results = summary["results"]
        best = self.results[0]
        self.names = [v["name"] for v in best["variables"]]
        self.x = numpy.array([v["value"] for v in best["variables"]])
        self.design = {v["name"]: v["value"] for v in best["variables"] if not v["auxiliary"]}
        self.figures = summary["figures_optimum"]
        self.figures_start = summary["figures_start"]
        self.solvers_agree = summary["solvers_agree"]

    def __repr__(self):
        return f"<clutchopt.OptimizationResult {self.status}: objective {self.objective:.6g}>"


def _variable_table(name, spec):
    """One [[optimize.variable]] table from `name: (lower, upper)` or `name: {lower, upper, ...}`."""
    if isinstance(spec, dict):
        return {"parameter": name, **spec}
    try:
        lower, upper = spec
    except (TypeError, ValueError):
        raise _clutchopt.InputError(f"SizingProblem: variables: {name}: {spec!r}; expected (lower, upper) or "
                                    "{'lower': ..., 'upper': ..., 'scale': ..., 'initial': ...} [SI]") from None
    return {"parameter": name, "lower": lower, "upper": upper}


def _constraint_tables(constraints):
    if constraints is None:
        return []
    if isinstance(constraints, dict):
        return [{"name": name, **spec} for name, spec in constraints.items()]
    return [dict(spec) for spec in constraints]


class SizingProblem:
    """Problem 1 of the study files' [[optimize]] section, built from dicts.

    params : clutchopt.Parameters (the base design; default Table 3, upward diaphragm)
    variables : {parameter: (lower, upper)} or {parameter: {"lower", "upper", "scale", "initial"}}
        Design variables by full parameter name, bounds in the parameter's SI unit
        (``{"spring.preload": (500.0, 8000.0)}`` [N]); the start is the base value unless
        ``initial`` is given.
    constraints : {name: {"quantity", "over", "at_least" | "at_most", "travel_from_mm", "scale"}}
        The limits, as [[optimize.constraint]]: ``quantity`` a quasi-static output
        (``fail_safe_margin_N``) or a design quantity (``spring.open_length_m``, any
        parameter); ``over`` "travel" (every grid point from ``travel_from_mm`` [mm]),
        "target" (at the target travel) or "design"; the bound in the quantity's unit.
    objective : {"measure": "peak_abs" | "at_target" | "cycle_energy", "quantity": output, "sense": "minimize" | "maximize"}
    diaphragm : "upward" | "downward", optional (replaces the parameters' diaphragm)
    target_normal_force_N : float [N], the end of the engagement travel (default 3000)
    travel_points : int, grid points over [0, lp*] (default 41)
    solvers, starts, seed, relative_tolerance, feasibility_tolerance, max_evaluations :
        the solver settings of [[optimize]] (default ["ipopt", "slsqp"], 1, 1, 1e-8, 1e-6, 5000).

    Bad input raises InputError with the study reader's message (``SizingProblem: variable[2].lower: ...``).

    The design vector ``x`` holds the variables in order and, for ``measure = "peak_abs"``,
    an auxiliary epigraph variable ``peak_bound`` last (minimise t subject to t >= |q_k|).
    :meth:`objective`, :meth:`constraints` and their exact gradients evaluate it in physical
    units; :meth:`scipy_constraints` gives scipy's inequality form; :meth:`solve` runs the
    drivers of ``clutchopt optimize`` and returns the same summary it writes.
    """

    def __init__(self, params=None, variables=None, constraints=None, objective=None, *, diaphragm=None,
                 target_normal_force_N=None, travel_points=None, solvers=None, starts=None, seed=None,
                 relative_tolerance=None, feasibility_tolerance=None, max_evaluations=None, title=""):
        table = {"name": "python"}
        if title:
            table["title"] = title
        for key, value in (("diaphragm", diaphragm), ("target_normal_force_N", target_normal_force_N),
                           ("travel_points", travel_points), ("solvers", solvers), ("starts", starts), ("seed", seed),
                           ("relative_tolerance", relative_tolerance),
                           ("feasibility_tolerance", feasibility_tolerance), ("max_evaluations", max_evaluations)):
            if value is not None:
                table[key] = list(value) if key == "solvers" else value
        table["objective"] = dict(objective or {})
        table["variable"] = [_variable_table(name, spec) for name, spec in (variables or {}).items()]
        table["constraint"] = _constraint_tables(constraints)
        self._table = table
        self._params = params
        self._problem = _clutchopt.SizingProblem(resolved(params), table)
        self.variables = self._problem.variables()
        self.constraint_info = self._problem.constraints()
        self.objective_info = self._problem.objective_info()
        self._cache_x = None
        self._cache = None

    # --- the design vector -------------------------------------------------------------------
    @property
    def names(self):
        """Names of the entries of x (the variables, then ``peak_bound`` for peak_abs)."""
        return [v["name"] for v in self.variables]

    @property
    def x0(self):
        """The start design [units of the variables], auxiliary variables completed."""
        return numpy.array(self._problem.start())

    @property
    def bounds(self):
        """[(lower, upper)] of every entry of x, for scipy.optimize.minimize(bounds=...)."""
        return [(v["lower"], v["upper"]) for v in self.variables]

    def complete(self, x):
        """x with its auxiliary entries filled consistently (peak_bound = max |q_k|)."""
        return numpy.array(self._problem.complete_start(numpy.asarray(x, dtype=float)))

    def design(self, x):
        """{parameter: value [SI]} of the design part of x."""
        return {v["name"]: float(value) for v, value in zip(self.variables, x) if not v["auxiliary"]}

    # --- evaluation --------------------------------------------------------------------------
    def evaluate(self, x, gradients=True):
        """(f, g, df/dx, dg/dx) at x in physical units: the objective f [objective unit], the
        constraint functions g [their units] (g >= bound or g <= bound, see constraint_info),
        and with ``gradients`` their exact derivatives from one Jet evaluation (None
        otherwise). The last evaluation is remembered, so objective() and
        objective_gradient() at the same x cost one model evaluation."""
        x = numpy.asarray(x, dtype=float)
        if self._cache_x is not None and numpy.array_equal(x, self._cache_x) and (self._cache[2] is not None
                                                                                  or not gradients):
            return self._cache
        result = self._problem.evaluate(x, gradients)
        self._cache_x, self._cache = x.copy(), result
        return result

    def objective(self, x):
        """f(x) [objective unit]."""
        return self.evaluate(x)[0]

    def objective_gradient(self, x):
        """df/dx [objective unit / variable unit], exact."""
        return self.evaluate(x)[2]

    def constraints(self, x):
        """g(x), every constraint function [its unit]."""
        return self.evaluate(x)[1]

    def constraint_jacobian(self, x):
        """dg/dx, rows = constraints, columns = variables, exact."""
        return self.evaluate(x)[3]

    def margins(self, x):
        """Scaled margins m(x) = (g − bound)/scale (at_least) or (bound − g)/scale (at_most): met when >= 0."""
        g = self.constraints(x)
        return numpy.array([(value - c["bound"]) / c["scale"] if c["sense"] == ">=" else (c["bound"] - value) / c["scale"]
                            for value, c in zip(g, self.constraint_info)])

    def margins_jacobian(self, x):
        """d margins / dx, exact."""
        jacobian = self.constraint_jacobian(x)
        signs = numpy.array([1.0 / c["scale"] if c["sense"] == ">=" else -1.0 / c["scale"] for c in self.constraint_info])
        return jacobian * signs[:, None]

    def scipy_constraints(self):
        """The constraints as scipy.optimize.minimize wants them for SLSQP or trust-constr:
        one {"type": "ineq", "fun": margins, "jac": margins_jacobian} (margins >= 0)."""
        return [{"type": "ineq", "fun": self.margins, "jac": self.margins_jacobian}]

    def scaled(self):
        """(fun, jac, x0, bounds, constraints) of the problem in the drivers' scaling: z = x /
        scale, f / objective scale (negated for maximize), margins as scipy_constraints; for
        solvers that prefer order-one numbers. z_to_x(z) maps back."""
        scales = numpy.array([v["scale"] for v in self.variables])
        sign = 1.0 if self.objective_info["sense"] == "minimize" else -1.0
        f_scale = self.objective_info["scale"]

        def fun(z):
            return sign * self.objective(z * scales) / f_scale

        def jac(z):
            return sign * self.objective_gradient(z * scales) * scales / f_scale

        constraints = [{"type": "ineq", "fun": lambda z: self.margins(z * scales),
                        "jac": lambda z: self.margins_jacobian(z * scales) * scales[None, :]}]
        bounds = [(lower / s, upper / s) for (lower, upper), s in zip(self.bounds, scales)]
        return fun, jac, self.x0 / scales, bounds, constraints

    def z_to_x(self, z):
        return numpy.asarray(z) * numpy.array([v["scale"] for v in self.variables])

    def figures(self, x):
        """Key quasi-static figures of design x on the 401-point check grid (as
        summary.json's figures_optimum): peak_motor_torque_engaging_Nm, min_fail_safe_margin_N, ..."""
        return self._problem.figures(numpy.asarray(x, dtype=float))

    def parameters(self, x):
        """The design x as a clutchopt.Parameters (the base parameters with the variables set)."""
        from ._parameters import Parameters
        base = self._params.copy() if isinstance(self._params, Parameters) else Parameters()
        if "diaphragm" in self._table:
            base.set("diaphragm", self._table["diaphragm"])
        return base.set(self.design(x))

    # --- solving -----------------------------------------------------------------------------
    def solve(self, **settings):
        """Solves with the drivers of ``clutchopt optimize`` (every solver of ``solvers``, the
        first is the result, the others must agree) and returns an :class:`OptimizationResult`
        around the section summary it writes to summary.json (status, feasible, objective,
        results per solver with variables, constraints and multipliers, figures_start,
        figures_optimum, gradient_check_at_start, solvers_agree, ...). Keyword settings
        override the constructor's solver settings: solvers, starts, seed,
        relative_tolerance, feasibility_tolerance, max_evaluations. An infeasible optimum is
        returned with ``feasible`` False (the CLI's exit code 3), never as a success."""
        table = dict(self._table)
        allowed = {"solvers", "starts", "seed", "relative_tolerance", "feasibility_tolerance", "max_evaluations"}
        for key, value in settings.items():
            if key not in allowed:
                raise TypeError(f"solve() got an unexpected keyword argument {key!r}; allowed: {', '.join(sorted(allowed))}")
            table[key] = list(value) if key == "solvers" else value
        return OptimizationResult(_clutchopt.solve_sizing(resolved(self._params), table))
