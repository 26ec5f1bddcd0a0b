"""Fitting a diaphragm force-travel curve with uncertainty (fit/fit.hpp: eq. (15)
polynomial, eq. (16) exp-tanh, Almen-Laszlo; least squares or a robust loss), through the
code of `clutchopt fit`: the same data checks, the same options with the same ranges, the
same values in the result as the CLI's summary.json."""

import os

import numpy

from . import _clutchopt

__all__ = ["fit", "FitResult", "curve_forms"]


def curve_forms():
    """The curve forms fit() knows: poly, exp-tanh, almen-laszlo."""
    return list(_clutchopt.curve_form_names())


class FitResult:
    """A fitted curve: ``summary`` is the dict the CLI writes to summary.json (without its
    file list), the other attributes are views of it in numpy form.

    Attributes: ``form``, ``description``, ``status`` ("converged" or "not converged"),
    ``converged``, ``parameters`` (list of {name, unit, value, standard_error, ci95_lower,
    ci95_upper, at_bound, description}, SI), ``values`` and ``standard_errors`` ({name:
    value [SI]}), ``covariance`` (numpy array, SI, rows as ``parameter_names``), ``rss_N2``,
    ``rmse_N``, ``r_squared``, ``aic``, ``bic``, ``points``, ``model_diaphragm`` (the
    DiaphragmParams fields the fit determines, SI), ``warnings``.
    """

    def __init__(self, native, summary):
        self._native = native
        self.summary = summary
        self.form = summary["form"]
        self.description = summary["description"]
        self.status = summary["status"]
        self.converged = self.status == "converged"
        self.parameters = summary["parameters"]
        self.parameter_names = [p["name"] for p in self.parameters]
        self.values = {p["name"]: p["value"] for p in self.parameters}
        self.standard_errors = {p["name"]: p["standard_error"] for p in self.parameters}
        matrix = summary["covariance"]["matrix"]
        self.covariance = numpy.array([[numpy.nan if v is None else v for v in row] for row in matrix], dtype=float) \
            .reshape(len(self.parameters), len(self.parameters))
        for key in ("rss_N2", "rmse_N", "r_squared", "aic", "bic", "points", "free_parameters", "model_diaphragm",
                    "warnings", "solver", "loss"):
            setattr(self, key, summary.get(key))

    def __repr__(self):
        return f"<clutchopt.FitResult {self.description}: {self.status}, RMSE {self.rmse_N:.4g} N>"

    def predict(self, travel_mm):
        """The fitted force [N], its standard error [N] (of the mean curve) and slope [N/m] at
        travels [mm]: a dict of arrays force_N, standard_error_N, slope_N_per_m."""
        travel_m = numpy.asarray(travel_mm, dtype=float) * 1e-3
        force, error, slope = self._native.predict(travel_m)
        return {"force_N": force, "standard_error_N": error, "slope_N_per_m": slope}

    def force(self, travel_mm):
        """The fitted force [N] at travels [mm] (no band)."""
        return self.predict(travel_mm)["force_N"]


def fit(travel_mm=None, force_N=None, *, data=None, travel_column="travel_mm", force_column="force_N", direction=None,
        weight=None, branch="loading", model="poly", degree=5, intercept=False, loss="squared", gate_gain_free=False,
        gate_gain_per_m=1e5, outer_diameter_m=0.200, inner_diameter_m=0.150, youngs_modulus_Pa=206e9,
        poissons_ratio=0.3, compare=False):
    """Fits a diaphragm force-travel curve with standard errors, as ``clutchopt fit``.

    travel_mm : array [mm]
        Piston (release) travel of each point, in [0, 1000] mm.
    force_N : array [N]
        Force of each point, within +-1e8 N.
    data : path of a CSV file, or a pandas DataFrame, instead of the two arrays
        The columns are chosen by name (``travel_column``, ``force_column``), and their unit
        by the name's suffix as in the CLI: travel ``_m`` or ``_mm``, force ``_N`` or ``_kN``.
    direction : array or column name, optional
        loading/unloading (or load/unload, up/down, +1/-1) of each point; without it the
        points are loading up to the largest travel and unloading after (one stroke out and back).
    weight : array or column name, optional
        Relative weight (1/variance) of each point, in (0, 1e12].
    branch : "loading", "unloading" or "all" — the points fitted.
    model : "poly" (eq. 15), "exp-tanh" (eq. 16) or "almen-laszlo".
    degree : int, 1..10 — poly only.
    intercept : bool — poly: fit c0 too (eq. 15 has none).
    loss : "squared", "huber:SCALE_N" or "cauchy:SCALE_N" (the residual scale in N).
    gate_gain_free : bool — exp-tanh: fit the gate gain g too.
    gate_gain_per_m : float [1/m], (0, 1e8) — exp-tanh: the gate gain (start value when free).
    outer_diameter_m, inner_diameter_m : float [m], (0, 2), inner < outer — almen-laszlo geometry.
    youngs_modulus_Pa : float [Pa], (0, 1e13); poissons_ratio : float [1], (0, 0.5) — almen-laszlo.
    compare : bool — every form and degree, the lowest AIC is returned (the table in summary["comparison"]).

    Returns a :class:`FitResult`: values, standard errors, covariance, residual sum of
    squares, status and the rest of the CLI's summary.json, the same numbers. Bad data or
    options raise InputError with the CLI's message (file, line, column and allowed range;
    for arrays "travel_mm[k]"); a fit that does not converge returns with status "not converged".
    """
    options = dict(branch=branch, model=model, degree=degree, intercept=intercept, loss=loss,
                   gate_gain_free=gate_gain_free, gate_gain_per_m=gate_gain_per_m, outer_diameter_m=outer_diameter_m,
                   inner_diameter_m=inner_diameter_m, youngs_modulus_Pa=youngs_modulus_Pa,
                   poissons_ratio=poissons_ratio, compare=compare)
    if data is not None and (travel_mm is not None or force_N is not None):
        raise _clutchopt.InputError("fit: give either travel_mm and force_N or data, not both")
    if isinstance(data, (str, os.PathLike)):  # a CSV file, read as the CLI reads it
        if not all(column is None or isinstance(column, str) for column in (direction, weight)):
            raise _clutchopt.InputError("fit: with a data file, direction and weight are column names")
        native, summary = _clutchopt.fit_file(os.fspath(data), travel_column, force_column, direction or "",
                                              weight or "", options)
        return FitResult(native, summary)
    def column_of(role, name):
        """A column of `data` by name, refused as the CLI's reader refuses a missing column."""
        if name not in data:
            raise _clutchopt.InputError(f"fit: {role} column '{name}': no such column; columns are: "
                                        + ", ".join(map(str, data.keys())))
        return data[name]

    if data is not None:  # a DataFrame (or any mapping of columns)
        columns = {travel_column: column_of("travel", travel_column), force_column: column_of("force", force_column)}
        names = [travel_column, force_column, "", ""]
    elif travel_mm is None or force_N is None:
        raise _clutchopt.InputError("fit: expected travel_mm [mm] and force_N [N] arrays, or data= (a CSV file or a "
                                    "DataFrame)")
    else:
        columns = {"travel_mm": travel_mm, "force_N": force_N}
        names = ["travel_mm", "force_N", "", ""]
    for slot, (given, default) in ((2, (direction, "direction")), (3, (weight, "weight_1"))):
        if given is None:
            continue
        if isinstance(given, str):
            if data is None:
                raise _clutchopt.InputError(f"fit: {default}: a column name needs data=; give an array instead")
            columns[given], names[slot] = column_of(default.split("_")[0], given), given
        else:
            columns[default], names[slot] = given, default
    arrays = {}
    length = None
    for name, column in columns.items():
        values = numpy.asarray(column)
        if values.ndim != 1:
            raise _clutchopt.InputError(f"fit: {name}: expected a one-dimensional array, got shape {values.shape}")
        if length is not None and len(values) != length:
            raise _clutchopt.InputError(f"fit: {name}: {len(values)} values; expected {length} as {names[0]}")
        length = len(values)
        arrays[name] = [str(v) for v in values] if values.dtype.kind in "OUS" else numpy.asarray(values, dtype=float)
    native, summary = _clutchopt.fit_columns(arrays, *names, options)
    return FitResult(native, summary)
