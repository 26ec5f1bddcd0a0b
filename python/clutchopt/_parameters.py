"""Actuator parameters: the named sets, parameter files and `set` by name, resolved by the
CLI's own code (studies/io/parameter_file.cpp: same order, range checks and messages as
`clutchopt params --params FILE --set name=value`)."""

import numbers
import os

from . import _clutchopt

__all__ = ["Parameters", "parameter_names", "parameter_sets", "diaphragms", "piston_arm_models"]

_CHOICE_KEYS = ("parameter_set", "diaphragm", "piston_arm_model", "diaphragm_fit")


def parameter_names():
    """Full names ``group.field`` of every scalar parameter (SI units), in field order."""
    return list(_clutchopt.parameter_names())


def parameter_sets():
    """Names of the base parameter sets: paper, paper-printed-ks, no-spring."""
    return list(_clutchopt.parameter_set_names())


def diaphragms():
    """Names of the built-in diaphragms: upward, downward."""
    return ["upward", "downward"]


def piston_arm_models():
    """Moment arm of the piston force: as-printed (the paper's l1) or virtual-work (l1 / cos^2 theta)."""
    return ["as-printed", "virtual-work"]


def _value_text(name, value):
    """A value as the command line's `--set name=value` text (shortest round-trip form)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _clutchopt.InputError(f"--set {name}: {value!r} is not a number; allowed: a finite number (SI unit of "
                                    "the field) or, for parameter_set, diaphragm, piston_arm_model, a name")
    value = float(value)
    return repr(value)  # the shortest text that reads back; 'inf' and 'nan' are refused as on the command line


def _field_of(key):
    """The field a key sets: lever.slider_arm_mm sets lever.slider_arm."""
    return key[:-3] if key.endswith("_mm") else key


class Parameters:
    """Actuator parameters resolved as the CLI resolves them.

    A base set (``parameter_set``: paper, paper-printed-ks, no-spring; ``diaphragm``: upward,
    downward; ``piston_arm_model``: as-printed, virtual-work), then a TOML parameter file
    (``file``, as ``--params FILE``), then assignments (``set``, as ``--set name=value``, in
    order). Values are SI; a length also takes a ``NAME_mm`` key in millimetres. Every value
    is range-checked; bad input raises :class:`clutchopt.InputError` (a ValueError) with the
    CLI's message, and the object keeps its previous values.

    Examples::

        p = clutchopt.Parameters()                                  # Table 3, upward diaphragm
        p = clutchopt.Parameters(diaphragm="downward", set={"spring.stiffness": 7e4})
        p.set("lever.slider_arm_mm", 170.0)                         # l = 0.170 m
        p["spring.preload"]                                         # 3500.0 [N]
        p.table()                                                   # name, value, unit, symbol, range, set_by
    """

    def __init__(self, parameter_set=None, diaphragm=None, piston_arm_model=None, file=None, set=None):
        self._file = os.fspath(file) if file is not None else None
        self._assignments = {}  # key -> value text, in the order set
        for key, value in (("parameter_set", parameter_set), ("diaphragm", diaphragm),
                           ("piston_arm_model", piston_arm_model)):
            if value is not None:
                self._assignments[key] = _value_text(key, value)
        for key, value in (set or {}).items():
            self._put(key, value)
        self._resolve()

    @classmethod
    def from_file(cls, path):
        """The parameters of a TOML parameter file (as ``clutchopt params --params PATH``)."""
        return cls(file=path)

    def _put(self, key, value):
        if key not in _CHOICE_KEYS:
            for other in [k for k in self._assignments if k not in _CHOICE_KEYS and _field_of(k) == _field_of(key)]:
                del self._assignments[other]  # a later set replaces an earlier one, also in the other spelling
        self._assignments.pop(key, None)
        self._assignments[key] = _value_text(key, value)

    def _resolve(self):
        assignments = [f"{key}={text}" for key, text in self._assignments.items()]
        files = [self._file] if self._file is not None else []
        self._set_resolved(_clutchopt.resolve_parameters(files, assignments))

    def _set_resolved(self, native):
        self._resolved = native
        self._params = native.params
        self._parameter_set, self._diaphragm, self._origin = native.parameter_set, native.diaphragm, native.origin

    def set(self, name, value=None, **more):
        """Sets parameters by full name, as ``--set name=value``: ``p.set("spring.stiffness", 7e4)``.

        name : str
            Full parameter name (``spring.stiffness``), a length in millimetres (``lever.slider_arm_mm``),
            or ``parameter_set``, ``diaphragm``, ``piston_arm_model``, ``diaphragm_fit`` (a fit's summary.json).
        value : float [SI unit of the field; mm for a _mm key] or str (for the choices)

        A dict works too: ``p.set({"spring.preload": 3000.0, "spring.stiffness": 7e4})``.
        Raises InputError with the CLI's message (field, value, allowed range) and keeps the
        previous values. Returns the object, for chaining.
        """
        items = dict(name) if isinstance(name, dict) else {name: value}
        items.update(more)
        saved = dict(self._assignments)
        try:
            for key, item in items.items():
                self._put(key, item)
            self._resolve()
        except BaseException:
            self._assignments = saved
            raise
        return self

    def copy(self):
        """An independent copy (same sources, same values)."""
        other = Parameters.__new__(Parameters)
        other._file = self._file
        other._assignments = dict(self._assignments)
        other._set_resolved(self._resolved)  # resolved values are never changed in place
        return other

    def __getitem__(self, name):
        """The value of parameter `name` [SI unit of the field]."""
        if name.endswith("_mm") and name[:-3] in self._units():
            return self._params.get(name[:-3]) * 1e3
        return self._params.get(name)

    def __setitem__(self, name, value):
        self.set(name, value)

    def __contains__(self, name):
        return name in self._units()

    def __iter__(self):
        return iter(parameter_names())

    def _units(self):
        return {field[0]: field[1] for field in _clutchopt.parameter_fields()}

    @property
    def parameter_set(self):
        """The base set: paper, paper-printed-ks or no-spring."""
        return self._parameter_set

    @property
    def diaphragm(self):
        """The base diaphragm: upward or downward."""
        return self._diaphragm

    @property
    def piston_arm_model(self):
        """as-printed or virtual-work."""
        return self._params.piston_arm_model

    @property
    def origin(self):
        """Where each overridden field was set: {name: "file:line" or "--set"}."""
        return dict(self._origin)

    @property
    def file(self):
        """The parameter file read (None when none)."""
        return self._file

    @property
    def assignments(self):
        """The ``name=value`` assignments applied after the file, in order (as --set)."""
        return [f"{key}={text}" for key, text in self._assignments.items()]

    def to_dict(self):
        """{full name: value [SI]} of every scalar parameter."""
        return dict(zip(parameter_names(), self._params.values()))

    def fields(self):
        """Every field as a dict: name, value [SI], unit, symbol, lower, upper, set_by, description."""
        rows = []
        for (name, unit, symbol, lower, upper, description), value in zip(_clutchopt.parameter_fields(),
                                                                          self._params.values()):
            rows.append({"name": name, "value": value, "unit": unit, "symbol": symbol, "lower": lower, "upper": upper,
                         "set_by": self._origin.get(name, "default"), "description": description})
        return rows

    def table(self):
        """The field list as a pandas DataFrame (as ``clutchopt params``): name, value [SI], unit,
        symbol, lower, upper (the allowed range), set_by ("default", "file:line" or "--set"), description."""
        import pandas
        return pandas.DataFrame(self.fields())

    def __repr__(self):
        changed = {name: self[name] for name in self._origin}
        text = f"parameter_set={self._parameter_set!r}, diaphragm={self._diaphragm!r}"
        if self._params.piston_arm_model != "as-printed":
            text += f", piston_arm_model={self._params.piston_arm_model!r}"
        if changed:
            text += f", set={changed!r}"
        return f"clutchopt.Parameters({text})"

    def __eq__(self, other):
        return (isinstance(other, Parameters) and self._params.values() == other._params.values()
                and self.piston_arm_model == other.piston_arm_model)

    def __reduce__(self):
        return (_rebuild, (self._file, dict(self._assignments)))

    @property
    def _native(self):
        """The resolved C++ ActuatorParams (for the bindings)."""
        return self._params


def _rebuild(file, assignments):
    p = Parameters.__new__(Parameters)
    p._file = file
    p._assignments = dict(assignments)
    p._resolve()
    return p


def resolved(params):
    """The C++ ResolvedParameters of `params` (a Parameters, or None for the defaults)."""
    if params is None:
        return _default()._resolved
    if isinstance(params, Parameters):
        return params._resolved
    raise TypeError(f"expected clutchopt.Parameters, got {type(params).__name__}")


def as_native(params):
    """The C++ ActuatorParams of `params` (a Parameters, or None for the defaults)."""
    return resolved(params).params


_default_parameters = None


def _default():
    global _default_parameters
    if _default_parameters is None:
        _default_parameters = Parameters()
    return _default_parameters
