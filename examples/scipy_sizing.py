#!/usr/bin/python3
"""Problem 1 (spring and lever sizing, upward diaphragm) solved by scipy.optimize.minimize
with clutchopt's exact gradients, against the optimum clutchopt's own drivers wrote to
results/optimize_sizing/summary.json (`clutchopt optimize studies/optimize_sizing.toml`,
section sizing_upward: Ipopt, checked by NLopt's SLSQP).

    PYTHONPATH=build/python /usr/bin/python3 examples/scipy_sizing.py [results/optimize_sizing/summary.json]

The problem is the study file's section as Python dicts: six design variables with bounds
[SI], the limits of the packaging and the function (the clutch opens unpowered with 50 N
margin from the kiss point, the spring stays compressed, the current stays within 8 A, the
stroke at 3000 N within 40 rad, three geometric limits), and the objective, the least peak
engaging motor torque over the engagement travel. scipy sees the drivers' scaled form
(variables / their scale, objective / its scale, margins >= 0) and calls clutchopt for the
values and the exact Jacobian (one Jet evaluation serves both). python/tests/test_examples.py
runs it and compares the optimum with the summary's.
"""
import json
import sys

import numpy
import scipy.optimize

import clutchopt

VARIABLES = {  # [SI]: N, N/m, m
    "spring.preload": (500.0, 8000.0),
    "spring.stiffness": (1.0e4, 3.0e5),
    "lever.spring_attachment_arm": (0.010, 0.060),
    "lever.piston_arm": (0.030, 0.100),
    "lever.spring_pivot_distance": (0.040, 0.120),
    "lever.slider_arm": (0.100, 0.180),
}
LIMITS = {
    "spring_compressed": {"quantity": "spring_force_N", "over": "travel", "at_least": 100.0},
    "fail_safe": {"quantity": "fail_safe_margin_N", "over": "travel", "at_least": 50.0, "travel_from_mm": 1.6},
    "current_limit": {"quantity": "motor_current_engaging_A", "over": "travel", "at_most": 8.0},
    "stroke": {"quantity": "motor_angle_rad", "over": "target", "at_most": 40.0},
    "spring_open_length": {"quantity": "spring.open_length_m", "over": "design", "at_least": 0.030},
    "preload_deflection": {"quantity": "spring.preload_deflection_m", "over": "design", "at_most": 0.060},
    "piston_inside_slider": {"quantity": "lever.slider_minus_piston_arm_m", "over": "design", "at_least": 0.030},
}
OBJECTIVE = {"measure": "peak_abs", "quantity": "motor_torque_engaging_Nm", "sense": "minimize"}


def sizing_problem():
    return clutchopt.SizingProblem(clutchopt.Parameters(), VARIABLES, LIMITS, OBJECTIVE, diaphragm="upward",
                                   target_normal_force_N=3000.0, travel_points=41)


def solve_with_scipy(problem):
    """scipy's SLSQP on the scaled problem with clutchopt's exact gradients."""
    fun, jac, z0, bounds, constraints = problem.scaled()
    result = scipy.optimize.minimize(fun, z0, jac=jac, bounds=bounds, constraints=constraints, method="SLSQP",
                                     options={"ftol": 1e-12, "maxiter": 500})
    return result, problem.z_to_x(result.x)


def reference(summary_file, section="sizing_upward"):
    with open(summary_file, encoding="utf-8") as file:
        summary = json.load(file)
    return next(s for s in summary["sections"] if s["name"] == section)


def main(argv):
    summary_file = argv[1] if len(argv) > 1 else "results/optimize_sizing/summary.json"
    problem = sizing_problem()
    result, x = solve_with_scipy(problem)
    margins = problem.margins(x)
    expected = reference(summary_file)
    best = expected["results"][0]
    print(f"scipy SLSQP: {result.message} after {result.nit} iterations, {result.nfev} evaluations, "
          f"{result.njev} gradients; smallest scaled margin {margins.min():.2e}")
    print(f"{'variable':32s} {'scipy':>16s} {'clutchopt ' + best['algorithm']:>16s} {'difference / range':>20s}")
    for v, value in zip(best["variables"], x):
        difference = (value - v["value"]) / (v["upper"] - v["lower"])
        print(f"{v['name'] + ' [' + v['unit'] + ']':32s} {value:16.10g} {v['value']:16.10g} {difference:20.1e}")
    objective = problem.objective(x)
    print(f"{'objective [' + best['objective_unit'] + ']':32s} {objective:16.10g} {best['objective']:16.10g} "
          f"{(objective - best['objective']) / best['objective']:20.1e} (relative)")
    figures = problem.figures(x)
    print(f"at the optimum: peak torque {figures['peak_motor_torque_engaging_Nm']:.6g} N*m "
          f"(start {expected['figures_start']['peak_motor_torque_engaging_Nm']:.6g}), "
          f"min fail-safe margin {figures['min_fail_safe_margin_N']:.6g} N, "
          f"motor angle at 3000 N {figures['motor_angle_at_target_rad']:.6g} rad")
    return 0 if result.success else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
