"""clutchopt: design optimisation of the force-aided lever clutch actuator of Liu et al. 2017,
from Python.

The same C++ libraries as the ``clutchopt`` command line (model, fit, simulate, optimize,
studies), through the pybind11 extension ``clutchopt._clutchopt``: the numbers are those the
CLI writes. SI units everywhere; every name that crosses the interface carries its unit
(``motor_torque_engaging_Nm``, ``travel_mm``). Bad input raises :class:`InputError`, a
subclass of ValueError, with the CLI's message (file or argument, field, allowed range).

    import clutchopt
    p = clutchopt.Parameters(diaphragm="downward")
    q = clutchopt.quasi_static(p, motor_angle_rad=numpy.linspace(0, 36, 1001))
    q["motor_torque_engaging_Nm"]                    # numpy array [N*m]

See docs/python.md for a tour.
"""

from ._clutchopt import InputError, __version__
from ._fit import FitResult, curve_forms, fit
from ._optimize import OptimizationResult, SizingProblem
from ._parameters import Parameters, diaphragms, parameter_names, parameter_sets, piston_arm_models
from ._quasi_static import OPERATING_VARIABLES, jacobian, quasi_static, quasi_static_outputs
from ._simulate import Run, Simulation, scenarios, simulate
from ._study import Study, StudyStopped, check_study, read_cases, run_study

__all__ = [
    "FitResult",
    "InputError",
    "OPERATING_VARIABLES",
    "OptimizationResult",
    "Parameters",
    "Run",
    "Simulation",
    "SizingProblem",
    "Study",
    "StudyStopped",
    "__version__",
    "check_study",
    "curve_forms",
    "diaphragms",
    "fit",
    "jacobian",
    "parameter_names",
    "parameter_sets",
    "piston_arm_models",
    "quasi_static",
    "quasi_static_outputs",
    "read_cases",
    "run_study",
    "scenarios",
    "simulate",
]
