"""Every quasi-static output of the actuator over numpy arrays of operating points, and its
exact Jacobian with respect to any parameters: model/quasi_static.hpp evaluated in C++ in
one call (eqs. (11)-(17), (32)-(35) of Liu et al. 2017)."""

import warnings

import numpy

from . import _clutchopt
from ._parameters import as_native

__all__ = ["quasi_static", "jacobian", "quasi_static_outputs", "OPERATING_VARIABLES"]

#: The operating variables, as `clutchopt quasi-static --at` names them (unit in the name).
OPERATING_VARIABLES = ("motor_angle_rad", "lever_angle_rad", "piston_travel_m", "piston_travel_mm", "normal_force_N",
                       "piston_force_N")


def quasi_static_outputs():
    """Names of every quasi-static output, unit in the name (motor_torque_engaging_Nm, ...)."""
    return list(_clutchopt.quasi_static_output_names())


def _operating_point(**at):
    given = [(name, value) for name, value in at.items() if value is not None]
    if len(given) != 1:
        raise _clutchopt.InputError("quasi_static: expected exactly one operating variable of " +
                                    ", ".join(OPERATING_VARIABLES) + f"; got {', '.join(n for n, _ in given) or 'none'}")
    return given[0]


def _threads(threads):
    if isinstance(threads, bool) or not isinstance(threads, int) or threads < 0:
        raise _clutchopt.InputError(f"quasi_static: threads = {threads!r}; allowed: an integer >= 0 (0: one per core)")
    return threads


def quasi_static(params=None, *, motor_angle_rad=None, lever_angle_rad=None, piston_travel_m=None,
                 piston_travel_mm=None, normal_force_N=None, piston_force_N=None, outputs=None, frame=False, threads=1):
    """Every quasi-static output at the given operating points, computed in C++ in one call.

    params : clutchopt.Parameters, optional
        The actuator (default: ``clutchopt.Parameters()``, Table 3 with the upward diaphragm).
    motor_angle_rad : float or array [rad]
    lever_angle_rad : float or array [rad]
    piston_travel_m : float or array [m]
    piston_travel_mm : float or array [mm]
    normal_force_N : float or array [N], >= 0 (the engaged side of the kiss point)
    piston_force_N : float or array [N], >= 0 (the first travel from open that reaches it)
        Exactly one of these fixes the operating points, as ``clutchopt quasi-static --at``.
    outputs : list of str, optional
        The outputs to return (default: all of :func:`quasi_static_outputs`).
    frame : bool
        Return a pandas DataFrame (one row per point, flattened) instead of a dict.
    threads : int
        Threads evaluating the points (0: one per core; default 1). Each point's numbers are
        the same whatever the count; a thread takes at least 4096 points.

    Returns {output name with unit: array of the input's shape} (floats for a scalar input),
    e.g. ``motor_torque_engaging_Nm``, ``aiding_force_N``, ``fail_safe_margin_N``. At a point
    outside the diaphragm's valid travel [0, diaphragm.valid_travel_max], where its laws (15)
    and (16) are not known to hold, the outputs that need them are NaN (the lever's and the
    spring's are given) and a UserWarning says so, as the CLI gives null and warns; a point the
    model refuses (a negative force, one the diaphragm does not reach within its valid travel,
    a non-finite number) raises InputError.
    """
    variable, values = _operating_point(motor_angle_rad=motor_angle_rad, lever_angle_rad=lever_angle_rad,
                                        piston_travel_m=piston_travel_m, piston_travel_mm=piston_travel_mm,
                                        normal_force_N=normal_force_N, piston_force_N=piston_force_N)
    native = as_native(params)
    if isinstance(outputs, str):
        outputs = [outputs]
    result, outside, first = _clutchopt.quasi_static(native, variable, values, outputs or [], _threads(threads))
    if outside:
        scalar = numpy.ndim(values) == 0
        where = "" if scalar else f" at {outside} of {numpy.size(values)} points (first: index {first})"
        warnings.warn(f"quasi_static: piston travel outside the diaphragm's valid travel [0, "
                      f"{native.get('diaphragm.valid_travel_max') * 1e3:g}] mm{where}: the outputs that need its laws "
                      f"are NaN there", UserWarning, stacklevel=2)
    if frame:
        import pandas
        return pandas.DataFrame({name: numpy.ravel(column) for name, column in result.items()})
    # A scalar point: {name: float} (the extension returns floats for a 0-d input).
    return result


def jacobian(params=None, outputs=None, wrt=(), *, motor_angle_rad=None, lever_angle_rad=None, piston_travel_m=None,
             piston_travel_mm=None, normal_force_N=None, piston_force_N=None, values=False, threads=1):
    """Exact derivatives of quasi-static outputs with respect to parameters, from the same model
    code evaluated with ceres::Jet dual numbers (forward-mode automatic differentiation).

    params : clutchopt.Parameters, optional
    outputs : str or list of str
        Output name(s) of :func:`quasi_static_outputs`, e.g. ``"motor_torque_engaging_Nm"`` [unit in the name].
    wrt : list of str
        Full parameter names (``spring.stiffness`` [N/m], ``lever.slider_arm`` [m], ...; SI, no _mm keys),
        and optionally the operating variable itself (e.g. ``"motor_angle_rad"``).
    motor_angle_rad, lever_angle_rad, piston_travel_m, piston_travel_mm, normal_force_N, piston_force_N :
        Exactly one: the operating points [unit in the name], held fixed while the parameters
        vary. With normal_force_N or piston_force_N the travel follows the parameters
        (implicit function theorem through the diaphragm's inverse).
    values : bool
        Also return the outputs' values (those of quasi_static, the double evaluation).
    threads : int
        Threads evaluating the points (0: one per core; default 1), as for quasi_static.

    Returns an array of shape ``points.shape + (len(wrt),)`` for one output name, or
    ``points.shape + (len(outputs), len(wrt))`` for a list, in [output unit / wrt unit];
    with ``values=True`` the tuple (values, jacobian).
    """
    variable, at = _operating_point(motor_angle_rad=motor_angle_rad, lever_angle_rad=lever_angle_rad,
                                    piston_travel_m=piston_travel_m, piston_travel_mm=piston_travel_mm,
                                    normal_force_N=normal_force_N, piston_force_N=piston_force_N)
    if outputs is None:
        raise _clutchopt.InputError("jacobian: outputs: expected an output name or a list of them")
    one = isinstance(outputs, str)
    names = [outputs] if one else list(outputs)
    if not names:
        raise _clutchopt.InputError("jacobian: outputs: expected at least one output name")
    wrt = [wrt] if isinstance(wrt, str) else list(wrt)
    value, derivative = _clutchopt.quasi_static_jacobian(as_native(params), variable, at, names, wrt, _threads(threads))
    if one:
        value, derivative = value[..., 0], derivative[..., 0, :]
    return (value, derivative) if values else derivative
