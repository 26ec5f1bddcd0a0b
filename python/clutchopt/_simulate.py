"""Closed-loop simulations of the actuator (Liu et al. 2017, Figs. 14-20): a built-in
scenario as ``clutchopt simulate SCENARIO`` runs it, or a step, ramp or schedule of the set
point as a study file's [[simulation]] section describes it (the same reader: the same
checks, ranges and messages), integrated by the same code (CVODE or fixed-step RK4)."""

import numpy

from . import _clutchopt
from ._parameters import resolved

__all__ = ["simulate", "Simulation", "Run", "scenarios"]


def scenarios():
    """The built-in scenarios: step (36 rad at 1 s), engagement (0 -> 1000 -> 3000 -> 0 N),
    disturbance (hold 1.6 mm, 15 N at 6 s)."""
    return list(_clutchopt.builtin_scenario_names())


class Run:
    """One variant of a simulation: its trajectory and metrics.

    ``columns`` are the trajectory CSV's columns (``time_s``, every output with its unit,
    ``state.NAME_UNIT``), each a numpy array; ``frame()`` is the same as a DataFrame.
    ``summary`` is the variant's entry of the CLI's summary.json: ``manoeuvres`` (one dict
    per set-point step: t10_s, t50_s, t90_s, overshoot_1, settling_*_s, itae_*, peak_current_A,
    peak_electrical_power_W, energy_J, ...), ``disturbances``, ``final``, integrator counts.
    """

    def __init__(self, label, columns, summary):
        self.label = label
        self.columns = columns
        self.summary = summary
        self.time_s = columns["time_s"]

    def __repr__(self):
        return f"<clutchopt.Run {self.label!r}: {len(self.time_s)} samples>"

    def __getitem__(self, column):
        return self.columns[column]

    def frame(self):
        """The trajectory as a pandas DataFrame, columns as in trajectory_LABEL.csv."""
        import pandas
        return pandas.DataFrame(self.columns)

    @property
    def manoeuvres(self):
        return self.summary["manoeuvres"]

    @property
    def metrics(self):
        """The metrics of the first manoeuvre (the step) as a dict: t90_s, peak_electrical_power_W,
        energy_J, itae_normal_force_N_s2, ... (see ``manoeuvres`` for every step)."""
        return dict(self.summary["manoeuvres"][0]) if self.summary["manoeuvres"] else {}

    @property
    def final(self):
        return self.summary["final"]


class Simulation:
    """The result of :func:`simulate`: ``runs`` ({label: Run}, one per variant), and
    ``summary``, the dict the CLI writes to summary.json (without its file list)."""

    def __init__(self, runs, summary):
        self.runs = runs
        self.summary = summary

    def __getitem__(self, label):
        return self.runs[label]

    def __iter__(self):
        return iter(self.runs.values())

    def __len__(self):
        return len(self.runs)

    @property
    def labels(self):
        return list(self.runs)

    @property
    def run(self):
        """The only run (a simulation with one variant)."""
        if len(self.runs) != 1:
            raise _clutchopt.InputError(f"simulation: {len(self.runs)} runs ({', '.join(self.runs)}); pick one by label")
        return next(iter(self.runs.values()))

    def __repr__(self):
        return f"<clutchopt.Simulation {self.summary.get('name')!r}: runs {', '.join(map(repr, self.runs))}>"


def _events(name, events):
    table = []
    for event in events:
        if isinstance(event, dict):
            table.append(dict(event))
        else:
            try:
                time_s, value = event
            except (TypeError, ValueError):
                raise _clutchopt.InputError(f"simulate: {name}: {event!r}; expected (time_s, value) pairs") from None
            table.append({"time_s": time_s, "value": value})
    return table


def _ramp_steps(ramp, initial, sample_interval_s):
    """A ramp of the set point as the schedule the model takes: piecewise constant, one step
    per sample interval (a zero-order hold at the sampling rate, as a digital controller sees it)."""
    try:
        start_s, end_s, value = ramp
    except (TypeError, ValueError):
        raise _clutchopt.InputError(f"simulate: ramp: {ramp!r}; expected (start_s, end_s, value)") from None
    if not (end_s > start_s >= 0.0):
        raise _clutchopt.InputError(f"simulate: ramp: start_s {start_s!r}, end_s {end_s!r}; need 0 <= start_s < end_s")
    first, last = start_s / sample_interval_s, end_s / sample_interval_s
    if abs(first - round(first)) < 1e-9 and abs(last - round(last)) < 1e-9:
        # On the sample grid: the steps at the sample times themselves (k times the interval, as
        # the integrators' time grid has them), so each sample sees its own ramp value.
        first, last = int(round(first)), int(round(last))
        count = max(1, last - first)
        return [{"time_s": (first + k) * sample_interval_s, "value": initial + (value - initial) * k / count}
                for k in range(1, count + 1)]
    count = max(1, int(round((end_s - start_s) / sample_interval_s)))
    interval = (end_s - start_s) / count
    return [{"time_s": start_s + k * interval, "value": initial + (value - initial) * k / count}
            for k in range(1, count + 1)]


def simulate(params=None, scenario=None, *, setpoint=None, step=None, ramp=None, steps=None, initial_setpoint=None,
             disturbances=None, duration_s=None, sample_interval_s=None, integrator=None, step_s=None,
             relative_tolerance=None, absolute_tolerance=None, friction_law=None, saturation=None, controller=None,
             friction=None, end_stops=None, variants=None, initial_motor_angle_rad=None, initial_disturbance_N=None,
             name="simulation", title=""):
    """A closed-loop simulation: a built-in scenario, or a set-point step, ramp or schedule.

    params : clutchopt.Parameters, optional (default Table 3, upward diaphragm)
    scenario : "step", "engagement" or "disturbance" — as ``clutchopt simulate SCENARIO``
        (two variants each); only integrator, step_s and relative_tolerance apply then, as
        the CLI's --integrator, --step and --rtol.
    setpoint : "motor_angle_rad" (default), "normal_force_N" or "piston_travel_m" — what is commanded.
    step : (time_s [s], value [setpoint unit]) — one step of the set point.
    ramp : (start_s [s], end_s [s], value [setpoint unit]) — from initial_setpoint to value; the
        model's set point is piecewise constant, so the ramp is a staircase with one step per
        sample interval (a zero-order hold at the sampling rate).
    steps : [(time_s, value), ...] — any piecewise-constant schedule.
    initial_setpoint : float [setpoint unit], before the first step (default 0).
    disturbances : [(time_s [s], force [N]), ...] — a push at the piston (+ engaging).
    duration_s : float [s] (default 2); sample_interval_s : float [s] (default 1e-3).
    integrator : "cvode" (adaptive BDF, default) or "rk4" (fixed step step_s [s], default 5e-5).
    relative_tolerance, absolute_tolerance : CVODE's (defaults 1e-8, 1e-10).
    friction_law : "smooth" (default), "stick-slip" or "frictionless"; saturation : "smooth" or "exact".
    controller, friction, end_stops : {field: value} of ControllerParams, FrictionParams,
        EndStopParams (SI, each field range-checked), as the [[simulation]] tables.
    variants : [{"label", "actuator": "force-aided" | "existing", "diaphragm", "without_spring",
        "friction_law"}, ...] — several runs of the same scenario (default one run "run").

    Returns a :class:`Simulation`: ``runs`` by label with their trajectories (numpy arrays or
    a DataFrame, the CSV's column names with units) and metrics (t90_s, peak power, energy,
    ITAE, ...), and the CLI's summary. Bad input raises InputError with the CLI's or the
    study reader's message.
    """
    native = resolved(params)
    if scenario is not None:
        custom = {key: value for key, value in dict(
            setpoint=setpoint, step=step, ramp=ramp, steps=steps, initial_setpoint=initial_setpoint,
            disturbances=disturbances, duration_s=duration_s, sample_interval_s=sample_interval_s,
            absolute_tolerance=absolute_tolerance, friction_law=friction_law, saturation=saturation,
            controller=controller, friction=friction, end_stops=end_stops, variants=variants,
            initial_motor_angle_rad=initial_motor_angle_rad, initial_disturbance_N=initial_disturbance_N).items()
            if value is not None}
        if custom:
            raise _clutchopt.InputError(f"simulate: scenario {scenario!r}: {', '.join(custom)} do not apply to a built-in "
                                        "scenario (only integrator, step_s, relative_tolerance, as clutchopt simulate's "
                                        "--integrator, --step, --rtol); leave scenario out to describe your own")
        results, summary = _clutchopt.simulate_builtin(native, scenario, integrator or "cvode",
                                                       5e-5 if step_s is None else step_s,
                                                       1e-8 if relative_tolerance is None else relative_tolerance)
    else:
        given = [key for key, value in (("step", step), ("ramp", ramp), ("steps", steps)) if value is not None]
        if len(given) > 1:
            raise _clutchopt.InputError(f"simulate: {' and '.join(given)}: give one of step, ramp, steps")
        table = {"name": name}
        if title:
            table["title"] = title
        for key, value in (("setpoint", setpoint), ("initial_setpoint", initial_setpoint), ("duration_s", duration_s),
                           ("sample_interval_s", sample_interval_s), ("integrator", integrator), ("step_s", step_s),
                           ("relative_tolerance", relative_tolerance), ("absolute_tolerance", absolute_tolerance),
                           ("friction_law", friction_law), ("saturation", saturation), ("controller", controller),
                           ("friction", friction), ("end_stops", end_stops),
                           ("initial_motor_angle_rad", initial_motor_angle_rad),
                           ("initial_disturbance_N", initial_disturbance_N)):
            if value is not None:
                table[key] = dict(value) if isinstance(value, dict) else value
        if step is not None:
            table["steps"] = _events("step", [step])
        elif ramp is not None:
            table["steps"] = _ramp_steps(ramp, 0.0 if initial_setpoint is None else initial_setpoint,
                                         1e-3 if sample_interval_s is None else sample_interval_s)
        elif steps is not None:
            table["steps"] = _events("steps", steps)
        if disturbances is not None:
            table["disturbances"] = _events("disturbances", disturbances)
        if variants is not None:
            table["variants"] = [dict(v) for v in variants]
        results, summary = _clutchopt.simulate_table(native, table)
    runs = {}
    for (label, columns), variant in zip(results, summary["variants"]):
        runs[label] = Run(label, columns, variant)
    return Simulation(runs, summary)
