"""clutchopt.fit against `clutchopt fit`: the same summary values bit for bit (the same reader
and fitting code), from the CSV file, from arrays and from a DataFrame; the CLI's refusals;
predictions against the fitted polynomial evaluated independently."""
import json

import numpy
import pandas
import pytest

import clutchopt

# Keys of the CLI's summary.json that describe the run, not the fit.
RUN_KEYS = {"files", "plot", "clutchopt_version"}


def cli_fit(cli, tmp_path, data, *args):
    out = tmp_path / "cli_fit"
    result = cli("fit", data, "--out", out, *args)
    assert result.returncode in (0, 3), result.stderr
    with open(out / "summary.json", encoding="utf-8") as file:
        return json.load(file)


def assert_same_fit(python, cli_summary, same_inputs=True):
    """Every value of the CLI's summary in the Python result's summary, exactly."""
    for key, value in cli_summary.items():
        if key in RUN_KEYS or (key == "inputs" and not same_inputs) or key in ("name", "title"):
            continue
        assert python.summary[key] == value, key


def read_points(source_dir, name):
    return pandas.read_csv(source_dir / "data" / name, comment="#", float_precision="round_trip")


@pytest.mark.parametrize("name, args, kwargs", [
    ("diaphragm_upward.csv", ["--direction", "direction", "--loss", "huber:20"], {"direction": "direction", "loss": "huber:20"}),
    ("diaphragm_downward.csv", ["--direction", "direction", "--branch", "unloading", "--degree", "4"],
     {"direction": "direction", "branch": "unloading", "degree": 4}),
    ("clamp_force.csv", ["--y", "normal_force_kN", "--model", "exp-tanh", "--loss", "huber:30"],
     {"force_column": "normal_force_kN", "model": "exp-tanh", "loss": "huber:30"}),
    ("diaphragm_downward.csv", ["--direction", "direction", "--model", "almen-laszlo"],
     {"direction": "direction", "model": "almen-laszlo"}),
])
def test_a_file_fit_equals_the_cli_bit_for_bit(cli, source_dir, tmp_path, name, args, kwargs):
    data = source_dir / "data" / name
    expected = cli_fit(cli, tmp_path, data, *args)
    result = clutchopt.fit(data=data, **kwargs)
    assert_same_fit(result, expected)
    assert result.summary["inputs"]["data_file"] == str(data)
    assert result.status == expected["status"]
    assert result.values == {p["name"]: p["value"] for p in expected["parameters"]}
    assert result.standard_errors == {p["name"]: p["standard_error"] for p in expected["parameters"]}
    numpy.testing.assert_array_equal(result.covariance, numpy.array(expected["covariance"]["matrix"], dtype=float))
    assert result.rss_N2 == expected["rss_N2"]


def test_arrays_and_a_dataframe_give_the_cli_numbers(cli, source_dir, tmp_path):
    data = source_dir / "data" / "diaphragm_upward.csv"
    expected = cli_fit(cli, tmp_path, data, "--direction", "direction", "--degree", "5")
    points = read_points(source_dir, "diaphragm_upward.csv")
    from_arrays = clutchopt.fit(points["travel_mm"].to_numpy(), points["force_N"].to_numpy(),
                                direction=points["direction"].to_numpy(), degree=5)
    from_frame = clutchopt.fit(data=points, direction="direction", degree=5)
    for result in (from_arrays, from_frame):
        assert_same_fit(result, expected, same_inputs=False)
        assert result.summary["inputs"]["points_fitted"] == expected["inputs"]["points_fitted"]
    # Without a direction the rows split at the largest travel, as the CLI does.
    expected_split = cli_fit(cli, tmp_path, data, "--branch", "all", "--model", "poly", "--degree", "3")
    assert_same_fit(clutchopt.fit(points["travel_mm"], points["force_N"], branch="all", degree=3), expected_split,
                    same_inputs=False)


def test_compare_selects_the_cli_form(cli, source_dir, tmp_path):
    data = source_dir / "data" / "diaphragm_downward.csv"
    expected = cli_fit(cli, tmp_path, data, "--direction", "direction", "--compare")
    result = clutchopt.fit(data=data, direction="direction", compare=True)
    assert result.summary["comparison"] == expected["comparison"]
    assert result.description == expected["description"]


def test_predictions_are_the_fitted_polynomial(source_dir):
    points = read_points(source_dir, "diaphragm_upward.csv")
    result = clutchopt.fit(data=points, direction="direction", degree=5)
    assert result.form == "poly" and result.converged
    # Eq. (15): Fc = sum_k c_k (lp / 1 mm)^k with the reported c_k [N].
    travel_mm = numpy.linspace(0.0, 8.0, 17)
    coefficients = result.summary["model_diaphragm"]
    expected = sum(coefficients.get(f"piston_force_c{k}", 0.0) * travel_mm**k for k in range(11))
    prediction = result.predict(travel_mm)
    numpy.testing.assert_allclose(prediction["force_N"], expected, rtol=1e-11, atol=1e-8)
    slope = sum(k * coefficients.get(f"piston_force_c{k}", 0.0) * travel_mm**(k - 1) for k in range(1, 11)) / 1e-3
    # The fit works in a scaled Chebyshev basis; the monomial c_k are its conversion (rounding ~1e-9).
    numpy.testing.assert_allclose(prediction["slope_N_per_m"], slope, rtol=1e-8, atol=1e-6)
    # Eq. (15) has no intercept: the curve passes through 0 N at 0 mm with no uncertainty there.
    assert prediction["standard_error_N"][0] == 0.0 and numpy.all(prediction["standard_error_N"][1:] > 0.0)
    numpy.testing.assert_array_equal(result.force(travel_mm), prediction["force_N"])
    assert result.parameter_names == [p["name"] for p in result.parameters]
    assert result.covariance.shape == (len(result.parameters),) * 2


@pytest.mark.parametrize("cli_args, kwargs", [
    (["--degree", "11"], {"degree": 11}),
    (["--loss", "huber:-1"], {"loss": "huber:-1"}),
    (["--model", "spline"], {"model": "spline"}),
    (["--branch", "up"], {"branch": "up"}),
    (["--gate-gain", "0"], {"gate_gain_per_m": 0.0}),
    (["--poissons-ratio", "0.6"], {"poissons_ratio": 0.6}),
])
def test_bad_options_raise_the_cli_reason(cli, source_dir, tmp_path, cli_args, kwargs):
    data = source_dir / "data" / "diaphragm_upward.csv"
    expected = cli("fit", data, "--out", tmp_path / "never", *cli_args)
    assert expected.returncode == 2
    assert not (tmp_path / "never").exists()
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.fit(data=data, **kwargs)
    # The CLI names its flag (--degree 11: ...), Python the keyword (fit: degree = 11: ...).
    cli_reason = expected.error().split(": ", 1)[1]
    assert str(error.value).startswith("fit: ")
    assert str(error.value).endswith(cli_reason)


def test_the_almen_laszlo_diameters_are_checked_as_the_cli(cli, source_dir, tmp_path):
    data = source_dir / "data" / "diaphragm_upward.csv"
    expected = cli("fit", data, "--out", tmp_path / "never", "--inner-diameter", "0.3")
    assert expected.error() == "--inner-diameter 0.3: must be less than --outer-diameter 0.2 m"
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.fit(data=data, inner_diameter_m=0.3)
    assert str(error.value) == "fit: inner_diameter_m = 0.3: must be less than outer_diameter_m = 0.2 m"


def test_bad_data_raise_the_cli_message(cli, tmp_path):
    file = tmp_path / "bad.csv"
    file.write_text("travel_mm,force_N\n0.0,1.0\n1.0,nan\n2.0,3.0\n")
    expected = cli("fit", file, "--out", tmp_path / "never")
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.fit(data=file)
    assert str(error.value) == expected.error()
    # The same point from arrays names the array element.
    with pytest.raises(clutchopt.InputError, match=r"^fit: force_N\[1\]: .*is not finite"):
        clutchopt.fit([0.0, 1.0, 2.0], [1.0, numpy.nan, 3.0])
    with pytest.raises(clutchopt.InputError, match=r"^fit: travel_mm\[2\]: travel 2000 is outside the allowed range 0..1000 mm"):
        clutchopt.fit([0.0, 1.0, 2000.0], [1.0, 2.0, 3.0])
    with pytest.raises(clutchopt.InputError, match="values; expected 3"):
        clutchopt.fit([0.0, 1.0, 2.0], [1.0, 2.0])
    with pytest.raises(clutchopt.InputError, match="expected travel_mm"):
        clutchopt.fit()
    with pytest.raises(clutchopt.InputError, match="not more points than free parameters|more points"):
        clutchopt.fit([0.0, 1.0, 2.0], [0.0, 1.0, 4.0], degree=5)


def test_help_shows_the_arguments_with_units():
    text = clutchopt.fit.__doc__
    for expected in ("travel_mm : array [mm]", "force_N : array [N]", "gate_gain_per_m : float [1/m]",
                     "youngs_modulus_Pa : float [Pa]"):
        assert expected in text


def test_a_dataframe_without_the_column_is_refused_as_the_cli_refuses_a_file(cli, source_dir, tmp_path):
    points = read_points(source_dir, "diaphragm_upward.csv")
    expected = cli("fit", source_dir / "data" / "diaphragm_upward.csv", "--y", "load_N", "--out", tmp_path / "never")
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.fit(data=points, force_column="load_N")
    assert str(error.value) == "fit: force column 'load_N': no such column; columns are: sample, direction, travel_mm, force_N"
    assert expected.error().endswith("force column 'load_N': no such column; columns are: sample, direction, travel_mm, force_N")
