#!/usr/bin/python3
"""The Python package's cost, side by side in one run (Debian /usr/bin/python3, numpy):

  1. the call overhead of one scalar quasi-static evaluation: clutchopt.quasi_static(p,
     motor_angle_rad=36.0) (every output, a dict of floats), the bare extension call, and
     the C++ evaluation alone (per point of the vectorised call below);
  2. the vectorised call on N = 10^6 motor angles (every one of the 27 outputs, and 3 of
     them) against the same outputs written in plain numpy (array expressions of eqs.
     (11)-(17), (33)-(35); the as-printed piston arm), with the largest relative difference
     between the two as a check that they compute the same thing; and, when the process may
     use several cores, the wall time of the vectorised call with threads=1 and one per core.

Prints CPU-time medians of REPETITIONS round-robin timings and the ratios. Run after building
the module:

    PYTHONPATH=build/python taskset -c 1 /usr/bin/python3 bench/bench_python.py [--points N] [--repetitions R]

docs/python.md keeps the measured figures. Not a test: nothing here asserts a time.
"""
import argparse
import os
import resource
import statistics
import sys
import time

import numpy

import clutchopt
from clutchopt import _clutchopt


def numpy_quasi_static(p, motor_angle, outputs=None):
    """Every quasi-static output at the motor angles [rad] in numpy (the as-printed piston arm)."""
    rm, alpha, mu_k, mu_s = (p[f"screw.{name}"] for name in ("acting_radius", "lead_angle", "kinetic_friction",
                                                              "static_friction"))
    l, l1, l2, l0 = (p[f"lever.{name}"] for name in ("slider_arm", "piston_arm", "spring_pivot_distance",
                                                      "spring_attachment_arm"))
    fp, ks = p["spring.preload"], p["spring.stiffness"]
    km, current_limit = p["motor.torque_constant"], p["limits.current_limit"]
    c = [p[f"diaphragm.piston_force_c{k}"] for k in range(11)]
    a1, a2, a3, g = (p[f"diaphragm.{name}"] for name in ("normal_force_stiffness", "kiss_point", "normal_force_curvature",
                                                          "gate_gain"))
    k = rm * numpy.tan(alpha)                                  # (14) slider travel per motor radian [m/rad]
    theta = numpy.arctan(k * motor_angle / l)                  # (14)
    tan_theta, cos_theta, sin_theta = numpy.tan(theta), numpy.cos(theta), numpy.sin(theta)
    q = {}
    q["motor_angle_rad"] = l * tan_theta / k
    q["lever_angle_rad"] = theta
    lp = l1 * tan_theta                                        # (17)
    q["piston_travel_m"] = lp
    q["slider_travel_m"] = k * q["motor_angle_rad"]
    ls = numpy.sqrt(l2 * l2 + l0 * l0 - 2.0 * l2 * l0 * cos_theta)   # (12)
    q["spring_length_m"] = ls
    sin_alpha = l0 * sin_theta / ls                            # (13)
    q["spring_angle_rad"] = numpy.arcsin(sin_alpha)
    extension = ls - (l2 - l0)
    fs = fp - ks * extension                                   # (11)
    q["spring_force_N"] = fs
    q["spring_moment_Nm"] = fs * l2 * sin_alpha
    q["spring_energy_J"] = -fp * extension + 0.5 * ks * extension * extension
    r0 = l0 / l2                                               # (35)
    s = numpy.sqrt(1.0 + r0 * r0 - 2.0 * r0 * cos_theta)
    aiding = (fp - ks * l2 * (r0 - 1.0 + s)) * (r0 * sin_theta / s) * (l2 / l1)
    q["aiding_force_N"] = aiding
    x = lp / 1e-3                                              # (15), Horner in lp / 1 mm
    fc = numpy.full_like(x, c[10])
    for j in range(9, -1, -1):
        fc = fc * x + c[j]
    q["piston_force_N"] = fc
    slope = numpy.full_like(x, 10.0 * c[10])
    for j in range(9, 0, -1):
        slope = slope * x + j * c[j]
    q["piston_stiffness_N_per_m"] = slope / 1e-3
    d = lp - a2                                                # (16)
    q["normal_force_N"] = a1 * (d - (1.0 - numpy.exp(-a3 * d)) / a3) * (0.5 * numpy.tanh(g * d) + 0.5)
    ratio = l1 * cos_theta * cos_theta / l                     # (33)
    fm = (fc - aiding) * ratio
    q["slider_force_N"] = fm
    sign = numpy.sign(fm)
    forward, backward = numpy.tan(alpha + numpy.arctan(mu_k)), numpy.tan(alpha - numpy.arctan(mu_k))
    engaging = rm * fm * numpy.where(sign > 0, forward, numpy.where(sign < 0, backward, numpy.tan(alpha)))
    q["motor_torque_engaging_Nm"] = engaging
    q["motor_torque_releasing_Nm"] = rm * fm * numpy.where(sign < 0, forward, numpy.where(sign > 0, backward,
                                                                                          numpy.tan(alpha)))
    q["motor_torque_frictionless_Nm"] = rm * fm * numpy.tan(alpha)
    q["motor_torque_holding_Nm"] = rm * fm * numpy.tan(alpha - numpy.arctan(mu_s))
    for name in ("engaging", "releasing", "frictionless", "holding"):
        q[f"motor_current_{name}_A"] = q[f"motor_torque_{name}_Nm"] / km
    fm0 = fc * ratio
    sign0 = numpy.sign(fm0)
    q["motor_torque_engaging_no_spring_Nm"] = rm * fm0 * numpy.where(sign0 > 0, forward, numpy.where(
        sign0 < 0, backward, numpy.tan(alpha)))
    q["motor_current_engaging_no_spring_A"] = q["motor_torque_engaging_no_spring_Nm"] / km
    with numpy.errstate(divide="ignore", invalid="ignore"):
        q["torque_saving_1"] = numpy.where(fc != 0.0, aiding / fc, 0.0)
    q["fail_safe_margin_N"] = fc - aiding
    q["current_margin_A"] = current_limit - q["motor_current_engaging_A"]
    if outputs is not None:
        return {name: q[name] for name in outputs}
    return q


def numpy_three_outputs(p, motor_angle):
    """Only motor_torque_engaging_Nm, aiding_force_N and fail_safe_margin_N, the shortest numpy path."""
    rm, alpha, mu_k = p["screw.acting_radius"], p["screw.lead_angle"], p["screw.kinetic_friction"]
    l, l1, l2, l0 = (p[f"lever.{name}"] for name in ("slider_arm", "piston_arm", "spring_pivot_distance",
                                                      "spring_attachment_arm"))
    fp, ks = p["spring.preload"], p["spring.stiffness"]
    c = [p[f"diaphragm.piston_force_c{k}"] for k in range(11)]
    k = rm * numpy.tan(alpha)
    tan_theta = k * motor_angle / l
    cos2 = 1.0 / (1.0 + tan_theta * tan_theta)
    cos_theta = numpy.sqrt(cos2)
    sin_theta = tan_theta * cos_theta
    r0 = l0 / l2
    s = numpy.sqrt(1.0 + r0 * r0 - 2.0 * r0 * cos_theta)
    aiding = (fp - ks * l2 * (r0 - 1.0 + s)) * (r0 * sin_theta / s) * (l2 / l1)
    x = l1 * tan_theta / 1e-3
    fc = numpy.full_like(x, c[10])
    for j in range(9, -1, -1):
        fc = fc * x + c[j]
    fm = (fc - aiding) * (l1 * cos2 / l)
    torque = rm * fm * numpy.where(fm > 0, numpy.tan(alpha + numpy.arctan(mu_k)), numpy.where(
        fm < 0, numpy.tan(alpha - numpy.arctan(mu_k)), numpy.tan(alpha)))
    return {"motor_torque_engaging_Nm": torque, "aiding_force_N": aiding, "fail_safe_margin_N": fc - aiding}


def median_seconds(cases, repetitions):
    """{label: median CPU seconds per call} of cases {label: (function, batch)}, measured
    round-robin (each repetition times every case once), so a change of the machine's load
    during the run falls on all cases alike. CPU time of this process (time.process_time), as
    Google Benchmark's CPU column: on a loaded machine wall time also counts waiting for a core."""
    times = {label: [] for label in cases}
    for _ in range(repetitions):
        for label, (function, batch) in cases.items():
            start = time.process_time()
            for _ in range(batch):
                function()
            times[label].append((time.process_time() - start) / batch)
    return {label: statistics.median(values) for label, values in times.items()}


def largest_relative_difference(a, b):
    """max |a - b| / max(|b|, 1e-6 max|b| of the column) over every output: relative, except
    where a value is tiny against its column (a spring energy of 1e-8 J near the open
    position, the normal force before the kiss point), where cancellation makes it noise."""
    worst, where = 0.0, ""
    for name in b:
        x, y = numpy.asarray(a[name]), numpy.asarray(b[name])
        scale = numpy.maximum(numpy.abs(y), 1e-6 * float(numpy.max(numpy.abs(y))))
        with numpy.errstate(invalid="ignore", divide="ignore"):
            difference = numpy.where(scale > 0, numpy.abs(x - y) / scale, numpy.abs(x - y))
        if float(numpy.nanmax(difference)) > worst:
            worst, where = float(numpy.nanmax(difference)), name
    return worst, where


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repetitions", type=int, default=9)
    parser.add_argument("--scalar-batch", type=int, default=20000)
    arguments = parser.parse_args()
    p = clutchopt.Parameters()
    native = p._native
    n = arguments.points
    angles = numpy.linspace(0.0, 36.0, n)  # 0 to 3000 N
    three = ["motor_torque_engaging_Nm", "aiding_force_N", "fail_safe_margin_N"]

    batch = arguments.scalar_batch
    medians = median_seconds({
        "vector_all": (lambda: clutchopt.quasi_static(p, motor_angle_rad=angles), 1),
        "vector_three": (lambda: clutchopt.quasi_static(p, motor_angle_rad=angles, outputs=three), 1),
        "numpy_all": (lambda: numpy_quasi_static(p, angles), 1),
        "numpy_three": (lambda: numpy_three_outputs(p, angles), 1),
        "scalar": (lambda: clutchopt.quasi_static(p, motor_angle_rad=36.0), batch),
        "bare": (lambda: _clutchopt.quasi_static(native, "motor_angle_rad", 36.0, []), batch),
        "scalar_numpy": (lambda: numpy_quasi_static(p, numpy.float64(36.0)), max(1, batch // 20)),
    }, arguments.repetitions)
    vector_all, vector_three = medians["vector_all"], medians["vector_three"]
    numpy_all, numpy_three = medians["numpy_all"], medians["numpy_three"]
    scalar, bare, scalar_numpy = medians["scalar"], medians["bare"], medians["scalar_numpy"]
    per_point = vector_all / n

    difference_all = largest_relative_difference(clutchopt.quasi_static(p, motor_angle_rad=angles),
                                                 numpy_quasi_static(p, angles))
    difference_three = largest_relative_difference(clutchopt.quasi_static(p, motor_angle_rad=angles, outputs=three),
                                                   numpy_three_outputs(p, angles))

    print(f"clutchopt {clutchopt.__version__}, Python {sys.version.split()[0]}, numpy {numpy.__version__}; "
          f"CPU-time medians of {arguments.repetitions}, round-robin; load average {os.getloadavg()[0]:.1f}")
    print()
    print("1. one scalar quasi-static evaluation (motor_angle_rad=36, all 27 outputs)")
    print(f"   {'clutchopt.quasi_static(p, motor_angle_rad=36.0)':58s} {scalar * 1e6:9.2f} us")
    print(f"   {'_clutchopt.quasi_static (the extension call alone)':58s} {bare * 1e6:9.2f} us")
    print(f"   {'C++ evaluation per point (from the 10^6-point call)':58s} {per_point * 1e6:9.3f} us")
    print(f"   {'plain numpy formulas on one numpy.float64':58s} {scalar_numpy * 1e6:9.2f} us")
    print(f"   call overhead (first minus C++ per point): {(scalar - per_point) * 1e6:.2f} us; "
          f"wrapper share {(scalar - bare) * 1e6:.2f} us")
    print()
    print(f"2. {n:.0e} motor angles, vectorised (one call)")
    print(f"   {'':44s} {'median':>10s} {'per point':>12s} {'numpy / clutchopt':>18s}")
    for label, seconds, reference in (("clutchopt.quasi_static, 27 outputs", vector_all, vector_all),
                                      ("plain numpy, the same 27 outputs", numpy_all, vector_all),
                                      ("clutchopt.quasi_static, 3 outputs", vector_three, vector_three),
                                      ("plain numpy, those 3 outputs only", numpy_three, vector_three)):
        print(f"   {label:44s} {seconds * 1e3:8.1f} ms {seconds / n * 1e9:9.1f} ns {seconds / reference:17.2f}x")
    print(f"   largest relative difference numpy vs clutchopt: {difference_all[0]:.1e} ({difference_all[1]}; 27 outputs), "
          f"{difference_three[0]:.1e} ({difference_three[1]}; 3 outputs)")
    print("   user and system CPU of one more call each (system: mostly page faults of fresh arrays):")
    for label, function in (("clutchopt, 27 outputs", lambda: clutchopt.quasi_static(p, motor_angle_rad=angles)),
                            ("plain numpy, 27 outputs", lambda: numpy_quasi_static(p, angles))):
        before = resource.getrusage(resource.RUSAGE_SELF)
        function()
        after = resource.getrusage(resource.RUSAGE_SELF)
        print(f"   {label:44s} user {(after.ru_utime - before.ru_utime) * 1e3:6.1f} ms, system "
              f"{(after.ru_stime - before.ru_stime) * 1e3:6.1f} ms, {after.ru_minflt - before.ru_minflt} page faults")
    cores = len(os.sched_getaffinity(0))
    if cores > 1:  # wall time: what threads= buys on the cores this process may use
        walls = {threads: [] for threads in (1, cores)}
        for _ in range(arguments.repetitions):
            for threads in walls:
                start = time.perf_counter()
                clutchopt.quasi_static(p, motor_angle_rad=angles, threads=threads)
                walls[threads].append(time.perf_counter() - start)
        one, many = statistics.median(walls[1]), statistics.median(walls[cores])
        print(f"   wall time, 27 outputs: threads=1 {one * 1e3:.1f} ms, threads={cores} {many * 1e3:.1f} ms "
              f"({one / many:.2f}x faster; run without taskset to give it the cores)")


if __name__ == "__main__":
    main()
