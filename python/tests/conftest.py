"""Shared fixtures of the Python package's tests: the `clutchopt` CLI built beside the module
(its outputs are the expected values: the same C++ code), the source tree, and a runner.

ctest sets CLUTCHOPT_CLI and CLUTCHOPT_SOURCE_DIR (python/CMakeLists.txt); run by hand:
    PYTHONPATH=build/python CLUTCHOPT_CLI=build/studies/clutchopt /usr/bin/python3 -m pytest python/tests
"""
import importlib.util
import json
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("CLUTCHOPT_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
CLI = pathlib.Path(os.environ.get("CLUTCHOPT_CLI", SOURCE_DIR / "build" / "studies" / "clutchopt"))


def load_example(source_dir, name):
    """The module examples/NAME.py, loaded without running its __main__ part."""
    spec = importlib.util.spec_from_file_location(name, source_dir / "examples" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


class CliResult:
    def __init__(self, completed):
        self.returncode = completed.returncode
        self.stdout = completed.stdout
        self.stderr = completed.stderr

    def json(self):
        return json.loads(self.stdout)

    def error(self):
        """The message after "clutchopt: error: " on stderr (the text InputError carries)."""
        for line in self.stderr.splitlines():
            if line.startswith("clutchopt: error: "):
                return line[len("clutchopt: error: "):]
        raise AssertionError(f"no error line in {self.stderr!r}")


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


@pytest.fixture(scope="session")
def cli():
    """Runs the clutchopt CLI: cli("quasi-static", "--at", "motor_angle_rad=36") -> CliResult."""
    if not CLI.exists():
        pytest.fail(f"the clutchopt CLI is not built at {CLI} (set CLUTCHOPT_CLI)")

    def run(*args, cwd=None):
        completed = subprocess.run([str(CLI), *map(str, args)], capture_output=True, text=True, cwd=cwd, timeout=600)
        return CliResult(completed)

    return run
