"""The package as a user meets it: documented arguments with units, the CLI's version, and the
install rule of `cmake --install BUILD --component python` (what scripts/quickstart.sh runs)."""
import inspect
import os
import pathlib
import pydoc
import subprocess
import sys

import pytest

import clutchopt


def test_help_shows_every_argument_with_its_unit():
    text = pydoc.render_doc(clutchopt.fit, renderer=pydoc.plaintext)
    for line in ("travel_mm : array [mm]", "force_N : array [N]", "degree : int, 1..10", "gate_gain_per_m : float [1/m]"):
        assert line in text
    for function, expected in ((clutchopt.quasi_static, "motor_angle_rad : float or array [rad]"),
                               (clutchopt.simulate, "duration_s : float [s]"),
                               (clutchopt.jacobian, "[output unit / wrt unit]"),
                               (clutchopt.run_study, "jobs : threads"),
                               (clutchopt.Parameters.set, "value : float [SI unit of the field; mm for a _mm key]")):
        assert expected in pydoc.render_doc(function, renderer=pydoc.plaintext), function.__name__


def test_every_public_name_is_documented():
    for name in clutchopt.__all__:
        item = getattr(clutchopt, name)
        if callable(item):
            assert inspect.getdoc(item), name
    assert clutchopt.__doc__ and "InputError" in clutchopt.__doc__
    assert issubclass(clutchopt.InputError, ValueError)
    assert issubclass(clutchopt.StudyStopped, KeyboardInterrupt)


def test_the_version_is_the_cli_version(cli):
    result = cli("--version")
    assert result.returncode == 0
    assert clutchopt.__version__ in result.stdout


def test_the_install_rule_gives_an_importable_package(tmp_path):
    build = os.environ.get("CLUTCHOPT_BUILD_DIR")
    cmake = os.environ.get("CLUTCHOPT_CMAKE", "cmake")
    if not build:
        pytest.skip("CLUTCHOPT_BUILD_DIR is not set (ctest sets it)")
    completed = subprocess.run([cmake, "--install", build, "--component", "python"], capture_output=True, text=True,
                               env={**os.environ, "DESTDIR": str(tmp_path)}, timeout=600)
    assert completed.returncode == 0, completed.stderr
    installed = sorted(tmp_path.rglob("clutchopt/__init__.py"))
    assert len(installed) == 1, installed
    site = installed[0].parent.parent
    assert sorted(p.name for p in installed[0].parent.glob("*.py")) == sorted(
        p.name for p in pathlib.Path(clutchopt.__file__).parent.glob("*.py"))
    environment = {key: value for key, value in os.environ.items() if key != "PYTHONPATH"}
    environment["PYTHONPATH"] = str(site)
    check = subprocess.run([sys.executable, "-c", "import clutchopt; print(clutchopt.__file__); "
                            "print(clutchopt.quasi_static(motor_angle_rad=36.0)['aiding_force_N'])"],
                           capture_output=True, text=True, env=environment, cwd=tmp_path, timeout=600)
    assert check.returncode == 0, check.stderr
    assert check.stdout.splitlines()[0].startswith(str(site))
    assert float(check.stdout.splitlines()[1]) == clutchopt.quasi_static(motor_angle_rad=36.0)["aiding_force_N"]
