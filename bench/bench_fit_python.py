#!/usr/bin/python3
"""The fits of bench/bench_fit.cpp done the numpy/scipy way, on the same data, for a side-by-side
timing (Debian python3-numpy, python3-scipy). Run after `bench_fit --export-data=DIR`:

    env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE taskset -c 1 /usr/bin/python3 bench/bench_fit_python.py DIR [--json FILE]

(--json FILE also writes the medians as {"poly5": {"wall_ms": .., "cpu_ms": ..}, ...}, for
bench/bench_fit_ratios.sh.)

Each fit includes what clutchopt's includes: the solve, the covariance s^2 (J^T J)^-1 and the
standard errors. Prints the median of REPETITIONS timings (each the mean over a batch), the
BLAS kernel numpy runs, and the largest relative differences from clutchopt's values and
standard errors (DIR/clutchopt.json).
  poly5:            no intercept, basis (x/ref) T_j(u) as clutchopt (u the centred, scaled
                    travel), numpy.linalg.qr; reported as monomial coefficients c_1..c_5.
  exp-tanh:         eq. (16), gate gain fixed at 100 /mm, scipy.optimize.least_squares
                    method='lm' (MINPACK, numeric Jacobian), from clutchopt's kind of start.
  huber variants:   least_squares method='trf', loss='huber', f_scale=20 N (lm has no loss).
"""
import ctypes
import json
import os
import statistics
import sys
import time

import numpy as np
from numpy.polynomial import chebyshev
from scipy.optimize import least_squares

REPETITIONS = 9


def blas_kernel():
    """The OpenBLAS library numpy loaded and the core type it runs ("Haswell", "Zen", ...)."""
    with open("/proc/self/maps") as maps:
        paths = sorted({line.split()[-1] for line in maps if "blas" in line.lower() and "/" in line})
    for path in paths:
        try:
            library = ctypes.CDLL(path)
            library.openblas_get_corename.restype = ctypes.c_char_p
            library.openblas_get_config.restype = ctypes.c_char_p
            return f"{path}: {library.openblas_get_config().decode()}, core {library.openblas_get_corename().decode()}"
        except (OSError, AttributeError):
            continue
    return "not OpenBLAS: " + ", ".join(paths)


def timed(function, minimum_seconds=0.2):
    """Medians over REPETITIONS of the mean wall and CPU (process) time of a batch of calls [s]
    (Google Benchmark's "Time" and "CPU"); and the last result."""
    result = function()
    start = time.perf_counter()
    calls = 0
    while time.perf_counter() - start < 0.05:
        function()
        calls += 1
    batch = max(1, int(calls * minimum_seconds / 0.05 / REPETITIONS))
    wall, cpu = [], []
    for _ in range(REPETITIONS):
        start, start_cpu = time.perf_counter(), time.process_time()
        for _ in range(batch):
            result = function()
        wall.append((time.perf_counter() - start) / batch)
        cpu.append((time.process_time() - start_cpu) / batch)
    return statistics.median(wall), statistics.median(cpu), result


def poly5(x, y):
    """Degree 5 without intercept: f = (x/ref) sum_j b_j T_j(u), u = (x - centre)/half."""
    low, high = x.min(), x.max()
    centre, half, ref = 0.5 * (low + high), 0.5 * (high - low), max(abs(low), abs(high))
    u = (x - centre) / half
    a = (x / ref)[:, None] * chebyshev.chebvander(u, 4)
    q, r = np.linalg.qr(a)
    b = np.linalg.solve(r, q.T @ y)
    residual = y - a @ b
    s2 = residual @ residual / (len(x) - 5)
    r_inverse = np.linalg.inv(r)
    covariance_b = s2 * (r_inverse @ r_inverse.T)
    # b -> monomial coefficients c_1..c_5 of x (a linear map, as clutchopt reports them).
    m = np.zeros((5, 5))
    for j in range(5):
        t = chebyshev.cheb2poly(np.eye(5)[j])  # T_j in powers of u
        p = np.polynomial.Polynomial(t)(np.polynomial.Polynomial([-centre / half, 1 / half]))
        coefficients = np.zeros(5)
        coefficients[: len(p.coef)] = p.coef
        m[:, j] = coefficients / ref  # times x / ref: powers 1..5
    c = m @ b
    covariance = m @ covariance_b @ m.T
    return c, np.sqrt(np.diag(covariance))


def exp_tanh_force(p, x, gate=100.0):
    a1, a2, a3 = p
    z = x - a2
    g = 0.5 * np.tanh(gate * z) + 0.5
    # the overflow-safe product exp(-a3 z) * gate of fit/forms/exp_tanh_form.hpp
    exponent = np.minimum(np.where(z >= 0, -a3 * z, (2 * gate - a3) * z), 80.0)
    decaying = np.where(z >= 0, np.exp(exponent) * g, np.exp(exponent) / (1 + np.exp(np.minimum(2 * gate * z, 700))))
    return a1 * (z * g - (g - decaying) / a3)


def exp_tanh_start(x, y):
    """clutchopt's starting values in short: asymptote from the upper half, kiss point by the
    lowest RSS over a grid (on at most 256 points, as clutchopt)."""
    upper = y >= 0.5 * y.max()
    slope, intercept = np.polyfit(x[upper], y[upper], 1)
    crossing = -intercept / slope
    stride = max(1, len(x) // 256)
    xs, ys = x[::stride], y[::stride]
    best, best_rss = None, np.inf
    for kiss in np.linspace(x.min(), min(max(crossing, x.min()), x.max()), 41):
        curvature = 1 / (crossing - kiss) if crossing - kiss > 1e-3 * (x.max() - x.min()) else 10 / (x.max() - x.min())
        p = np.array([slope, kiss, np.clip(curvature, 2e-3, 5e2)])
        rss = np.sum((ys - exp_tanh_force(p, xs)) ** 2)
        if rss < best_rss:
            best, best_rss = p, rss
    return best


def covariance_from(solution, scale2):
    j = solution.jac
    _, r = np.linalg.qr(j)
    r_inverse = np.linalg.inv(r)
    return scale2 * (r_inverse @ r_inverse.T)


def exp_tanh(x, y, loss):
    start = exp_tanh_start(x, y)
    residual = lambda p: y - exp_tanh_force(p, x)
    if loss == "squared":
        solution = least_squares(residual, start, method="lm", xtol=1e-12, ftol=1e-14, gtol=1e-14)
        s2 = 2 * solution.cost / (len(x) - 3)
    else:
        solution = least_squares(residual, start, method="trf", loss="huber", f_scale=20.0, xtol=1e-12, ftol=1e-14, gtol=1e-14)
        s2 = (1.482602218505602 * np.median(np.abs(solution.fun))) ** 2
    # reported in SI: a1 N/mm -> N/m, a2 mm -> m, a3 1/mm -> 1/m
    to_si = np.array([1e3, 1e-3, 1e3])
    return solution.x * to_si, np.sqrt(np.diag(covariance_from(solution, s2))) * to_si


def poly5_huber(x, y):
    low, high = x.min(), x.max()
    centre, half, ref = 0.5 * (low + high), 0.5 * (high - low), max(abs(low), abs(high))
    a = (x / ref)[:, None] * chebyshev.chebvander((x - centre) / half, 4)
    start = np.linalg.lstsq(a[:: max(1, len(x) // 256)], y[:: max(1, len(x) // 256)], rcond=None)[0]
    solution = least_squares(lambda b: y - a @ b, start, jac=lambda b: -a, method="trf", loss="huber", f_scale=20.0,
                             xtol=1e-12, ftol=1e-14, gtol=1e-14)
    s2 = (1.482602218505602 * np.median(np.abs(solution.fun))) ** 2
    return solution.x, np.sqrt(np.diag(covariance_from(solution, s2)))


def main():
    folder = sys.argv[1]
    json_file = sys.argv[sys.argv.index("--json") + 1] if "--json" in sys.argv else None
    medians = {}
    poly = np.loadtxt(os.path.join(folder, "poly.csv"), delimiter=",", skiprows=1)
    normal = np.loadtxt(os.path.join(folder, "normal.csv"), delimiter=",", skiprows=1)
    with open(os.path.join(folder, "clutchopt.json")) as file:
        reference = json.load(file)
    print(f"numpy {np.__version__}, BLAS {blas_kernel()}")
    print(f"OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')} "
          f"OPENBLAS_L2_SIZE={os.environ.get('OPENBLAS_L2_SIZE', '(unset)')}, CPUs {sorted(os.sched_getaffinity(0))}")
    cases = [("poly5", "poly 5, squared (numpy QR + covariance)", lambda: poly5(poly[:, 0], poly[:, 1]), True),
             ("poly5_huber", "poly 5, Huber 20 N (scipy trf huber, analytic J)", lambda: poly5_huber(poly[:, 0], poly[:, 1]), False),
             ("exp_tanh", "exp-tanh, squared (scipy lm, numeric J)", lambda: exp_tanh(normal[:, 0], normal[:, 1], "squared"), True),
             ("exp_tanh_huber", "exp-tanh, Huber 20 N (scipy trf huber, numeric J)",
              lambda: exp_tanh(normal[:, 0], normal[:, 1], "huber"), True)]
    print(f"{'fit (10 000 points)':55s} {'wall [ms]':>10s} {'CPU [ms]':>9s} {'max rel. diff values':>21s} {'max rel. diff s.e.':>19s}")
    for key, label, function, compare_values in cases:
        seconds, cpu_seconds, (values, errors) = timed(function)
        ours = reference[key]
        if compare_values and len(values) == len(ours["values"]):
            dv = np.max(np.abs(values - ours["values"]) / np.abs(ours["values"]))
            de = np.max(np.abs(errors - ours["standard_errors"]) / np.abs(ours["standard_errors"]))
            diff = f"{dv:21.2e} {de:19.2e}"
        else:
            diff = f"{'(Chebyshev b_j)':>21s} {'':>19s}"
        print(f"{label:55s} {seconds * 1e3:10.3f} {cpu_seconds * 1e3:9.3f} {diff}")
        medians[key] = {"wall_ms": seconds * 1e3, "cpu_ms": cpu_seconds * 1e3}
    if json_file:
        with open(json_file, "w") as file:
            json.dump(medians, file, indent=1)


if __name__ == "__main__":
    main()
