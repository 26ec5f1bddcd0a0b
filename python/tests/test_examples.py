"""The examples of examples/ run, and their findings are the shipped results': the pandas
analysis of results/doe_sizing against its summary.json and main_effects.csv, its notebook
executed by nbclient, and scipy.optimize.minimize with clutchopt's gradients against the
Problem 1 optimum of results/optimize_sizing."""
import json
import os
import subprocess
import sys

import numpy
import pandas
import pytest

from conftest import load_example


def read_json(path):
    with open(path, encoding="utf-8") as file:
        return json.load(file)


def test_doe_pandas_analysis_finds_what_the_study_summary_states(source_dir):
    folder = source_dir / "results" / "doe_sizing"
    findings = load_example(source_dir, "doe_sizing_pandas").analyse(folder)
    summary = read_json(folder / "quasi_static" / "summary.json")
    assert findings["cases"] == summary["counts"]["cases"] == 4096
    assert findings["feasible"] == summary["feasible"]
    assert findings["best_case_id"] == summary["best_feasible"]["case_id"]
    for column, value in {**summary["best_feasible"]["inputs"], **summary["best_feasible"]["outputs"]}.items():
        assert findings["best"][column] == value, column  # the same REAL read back from the database
    for output, statistics in summary["statistics"].items():
        assert findings["statistics"].loc["count", output] == statistics["count"]
        assert findings["statistics"].loc["min", output] == statistics["min"]
        assert findings["statistics"].loc["max", output] == statistics["max"]
        assert findings["statistics"].loc["mean", output] == pytest.approx(statistics["mean"], rel=1e-12)
    table = pandas.read_csv(folder / "quasi_static" / "main_effects.csv", float_precision="round_trip")
    for (output, factor), means in findings["main_effects"].items():
        numpy.testing.assert_allclose(means, table[f"{output}.mean_by.{factor}"], rtol=1e-12, err_msg=output)
    closed_loop = read_json(folder / "closed_loop" / "summary.json")
    assert len(findings["closed_loop_failed"]) == closed_loop["counts"]["failed"] > 0  # 7 in the shipped run
    assert findings["closed_loop_feasible"] == closed_loop["feasible"]
    assert set(findings["spearman"].index) == {factor["column"] for factor in summary["design"]["factors"]}
    assert findings["spearman"].abs().max() <= 1.0


def test_doe_pandas_analysis_runs_as_a_script(source_dir):
    completed = subprocess.run([sys.executable, str(source_dir / "examples" / "doe_sizing_pandas.py"),
                                str(source_dir / "results" / "doe_sizing")], capture_output=True, text=True, timeout=600)
    assert completed.returncode == 0, completed.stderr
    summary = read_json(source_dir / "results" / "doe_sizing" / "quasi_static" / "summary.json")
    feasible, best = summary["feasible"], summary["best_feasible"]["case_id"]
    assert f"quasi_static: {feasible} of 4096 cases feasible; best feasible case {best}" in completed.stdout


def test_doe_notebook_executes_and_agrees_with_the_summary(source_dir):
    nbformat = pytest.importorskip("nbformat")
    nbclient = pytest.importorskip("nbclient")
    notebook = nbformat.read(source_dir / "examples" / "doe_sizing_pandas.ipynb", as_version=4)
    environment_folder = str(source_dir / "results" / "doe_sizing")
    os.environ["CLUTCHOPT_DOE_FOLDER"] = environment_folder  # read by the notebook's first cell (the kernel inherits it)
    try:
        nbclient.NotebookClient(notebook, timeout=600, kernel_name="python3",
                                resources={"metadata": {"path": str(source_dir / "examples")}}).execute()
    finally:
        del os.environ["CLUTCHOPT_DOE_FOLDER"]
    texts = []
    for cell in notebook.cells:
        for output in cell.get("outputs", []):
            texts.append(output.get("text", "") + output.get("data", {}).get("text/plain", ""))
    text = "\n".join(texts)
    summary = read_json(source_dir / "results" / "doe_sizing" / "quasi_static" / "summary.json")
    feasible, best = summary["feasible"], summary["best_feasible"]["case_id"]
    assert f"{feasible} of 4096 feasible (summary: {feasible}); best case {best} (summary: {best})" in text
    difference = float(text.split("largest relative difference from main_effects.csv: ")[1].split()[0])
    assert difference < 1e-12
    assert any("image/png" in output.get("data", {}) for cell in notebook.cells for output in cell.get("outputs", []))


def test_scipy_minimize_with_clutchopt_gradients_reproduces_problem_1(source_dir):
    summary_file = source_dir / "results" / "optimize_sizing" / "summary.json"
    example = load_example(source_dir, "scipy_sizing")
    problem = example.sizing_problem()
    result, x = example.solve_with_scipy(problem)
    assert result.success, result.message
    expected = example.reference(summary_file)
    best = expected["results"][0]
    assert best["algorithm"] == "ipopt" and expected["feasible"]
    assert problem.objective(x) == pytest.approx(best["objective"], rel=1e-7)
    for variable, value in zip(best["variables"], x):
        assert value == pytest.approx(variable["value"], abs=1e-5 * (variable["upper"] - variable["lower"])), variable["name"]
    assert problem.margins(x).min() >= -1e-8  # feasible: every constraint met within the solvers' tolerance
    # The same active set as Ipopt's optimum.
    active = {c["name"] for c, margin in zip(problem.constraint_info, problem.margins(x)) if abs(margin) < 1e-6}
    assert active == {c["name"] for c in best["constraints"] if c["active"]}


def test_scipy_example_runs_as_a_script(source_dir):
    completed = subprocess.run([sys.executable, str(source_dir / "examples" / "scipy_sizing.py"),
                                str(source_dir / "results" / "optimize_sizing" / "summary.json")],
                               capture_output=True, text=True, timeout=600)
    assert completed.returncode == 0, completed.stderr
    assert "scipy SLSQP: Optimization terminated successfully" in completed.stdout
