"""clutchopt.SizingProblem against `clutchopt optimize studies/optimize_sizing.toml`: the same
start, objective and constraints bit for bit, the same optimum from the same drivers, exact
gradients against central differences, and the study reader's refusals."""
import json

import numpy
import pytest

import clutchopt
from conftest import SOURCE_DIR, load_example

# The section sizing_upward of studies/optimize_sizing.toml as examples/scipy_sizing.py states it;
# the comparisons with the CLI below hold only while it is the study file's, bit for bit.
SIZING = load_example(SOURCE_DIR, "scipy_sizing")
VARIABLES, LIMITS, OBJECTIVE = SIZING.VARIABLES, SIZING.LIMITS, SIZING.OBJECTIVE


def problem(diaphragm="upward", **settings):
    return clutchopt.SizingProblem(clutchopt.Parameters(), VARIABLES, LIMITS, OBJECTIVE, diaphragm=diaphragm,
                                   target_normal_force_N=3000.0, travel_points=41, **settings)


@pytest.fixture(scope="module")
def cli_summary(cli, tmp_path_factory, source_dir):
    out = tmp_path_factory.mktemp("optimize") / "sizing"
    result = cli("optimize", source_dir / "studies" / "optimize_sizing.toml", "--out", out)
    assert result.returncode == 0, result.stderr
    with open(out / "summary.json", encoding="utf-8") as file:
        return {section["name"]: section for section in json.load(file)["sections"]}


def test_start_objective_and_constraints_equal_the_cli(cli_summary):
    p = problem()
    start = cli_summary["sizing_upward"]["start_assessment"]
    assert p.names == [v["name"] for v in start["variables"]]
    numpy.testing.assert_array_equal(p.x0, [v["value"] for v in start["variables"]])
    f, g, _, _ = p.evaluate(p.x0, gradients=False)
    assert f == start["objective"] == cli_summary["sizing_upward"]["objective_at_start"]
    assert [c["name"] for c in p.constraint_info] == [c["name"] for c in start["constraints"]]
    # The drivers report g as bound -/+ margin of their scaled form (optimize/solver.cpp,
    # Assess), which rounds differently in the last bits.
    numpy.testing.assert_allclose(g, [c["value"] for c in start["constraints"]], rtol=1e-13, atol=1e-13)
    assert [c["bound"] for c in p.constraint_info] == [c["bound"] for c in start["constraints"]]
    assert [c["sense"] for c in p.constraint_info] == [c["sense"] for c in start["constraints"]]
    assert p.figures(p.x0) == cli_summary["sizing_upward"]["figures_start"]
    assert p.bounds == [(v["lower"], v["upper"]) for v in start["variables"]]


@pytest.mark.parametrize("diaphragm", ["upward", "downward"])
def test_solve_runs_the_cli_drivers_bit_for_bit(cli_summary, diaphragm):
    expected = cli_summary[f"sizing_{diaphragm}"]
    result = problem(diaphragm, solvers=["ipopt", "slsqp"], starts=1, seed=1, relative_tolerance=1e-8,
                     feasibility_tolerance=1e-6, max_evaluations=5000).solve()
    summary = result.summary
    assert result.status == expected["status"] and result.objective == expected["objective"]
    assert result.figures == expected["figures_optimum"] and result.feasible
    assert result.design == {v["name"]: v["value"] for v in expected["results"][0]["variables"] if not v["auxiliary"]}
    assert list(result.x) == [v["value"] for v in expected["results"][0]["variables"]]
    assert summary["status"] == expected["status"] and summary["feasible"] and summary["solvers_agree"]
    assert summary["objective"] == expected["objective"]
    for key in ("figures_start", "figures_optimum", "gradient_check_at_start", "diaphragm", "beats_start"):
        assert summary[key] == expected[key], key
    for ours, theirs in zip(summary["results"], expected["results"]):
        assert [v["value"] for v in ours["variables"]] == [v["value"] for v in theirs["variables"]]
        assert [c["multiplier"] for c in ours["constraints"]] == [c["multiplier"] for c in theirs["constraints"]]
        assert ours["iterations"] == theirs["iterations"]


def test_the_optimum_is_the_shipped_one(source_dir):
    with open(source_dir / "results" / "optimize_sizing" / "summary.json", encoding="utf-8") as file:
        shipped = {s["name"]: s for s in json.load(file)["sections"]}["sizing_upward"]
    summary = problem().solve(solvers=["ipopt"]).summary
    best = summary["results"][0]
    assert summary["objective"] == pytest.approx(shipped["objective"], rel=1e-9)
    for ours, theirs in zip(best["variables"], shipped["results"][0]["variables"]):
        assert ours["value"] == pytest.approx(theirs["value"], abs=1e-7 * (theirs["upper"] - theirs["lower"])), ours["name"]


def test_gradients_are_exact():
    p = problem()
    rng = numpy.random.default_rng(7)
    lower, upper = numpy.array(p.bounds).T
    for x in (p.x0, p.complete(lower + (upper - lower) * rng.uniform(0.3, 0.7, len(lower)))):
        f, g, df, dg = p.evaluate(x)
        assert df.shape == (len(x),) and dg.shape == (len(g), len(x))
        for j in range(len(x)):
            h = 1e-6 * (upper[j] - lower[j])
            plus, minus = x.copy(), x.copy()
            plus[j] += h
            minus[j] -= h
            fp, gp, _, _ = p.evaluate(plus, gradients=False)
            fm, gm, _, _ = p.evaluate(minus, gradients=False)
            # peak_abs is the epigraph form: the objective is the auxiliary variable itself.
            assert df[j] == pytest.approx((fp - fm) / (2 * h), rel=1e-5, abs=1e-9)
            central = (gp - gm) / (2 * h)
            floor = 1e-12 * (1.0 + numpy.abs(g)) / h  # rounding of the difference quotient
            error = numpy.abs(dg[:, j] - central)
            worst = int(numpy.argmax(error - 1e-5 * numpy.abs(central) - floor))
            assert numpy.all(error <= 1e-5 * numpy.abs(central) + floor), (
                f"d {p.constraint_info[worst]['name']} / d {p.names[j]}: {dg[worst, j]} vs {central[worst]}")
        margins = p.margins(x)
        jacobian = p.margins_jacobian(x)
        signs = numpy.array([1.0 if c["sense"] == ">=" else -1.0 for c in p.constraint_info])
        scales = numpy.array([c["scale"] for c in p.constraint_info])
        numpy.testing.assert_allclose(margins, signs * (g - [c["bound"] for c in p.constraint_info]) / scales)
        numpy.testing.assert_allclose(jacobian, dg * (signs / scales)[:, None])
    assert p.objective(p.x0) == p.evaluate(p.x0)[0]
    numpy.testing.assert_array_equal(p.objective_gradient(p.x0), p.evaluate(p.x0)[2])


def test_the_design_as_parameters():
    p = problem("downward")
    x = p.x0
    x[0] = 3000.0
    params = p.parameters(p.complete(x))
    assert params["spring.preload"] == 3000.0 and params.diaphragm == "downward"
    q = clutchopt.quasi_static(params, normal_force_N=3000.0)
    assert p.figures(p.complete(x))["motor_angle_at_target_rad"] == pytest.approx(q["motor_angle_rad"], rel=1e-12)


def test_refusals_are_the_study_reader_messages(cli, tmp_path, source_dir):
    text = (source_dir / "studies" / "optimize_sizing.toml").read_text()
    bad = tmp_path / "bad.toml"
    bad.write_text(text.replace('parameter = "spring.preload"', 'parameter = "spring.prelod"', 1))
    expected = cli("optimize", bad, "--out", tmp_path / "never")
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.SizingProblem(None, {"spring.prelod": (500.0, 8000.0)}, LIMITS, OBJECTIVE)
    reason = expected.error().split("parameter: ", 1)[1]
    assert str(error.value) == f"SizingProblem: variable[1].parameter: {reason}"
    assert "did you mean 'spring.preload'" in str(error.value)
    with pytest.raises(clutchopt.InputError, match=r"variable\[1\].lower/variable\[1\].upper: need lower < upper"):
        clutchopt.SizingProblem(None, {"spring.preload": (8000.0, 500.0)}, LIMITS, OBJECTIVE)
    with pytest.raises(clutchopt.InputError, match=r"variable\[1\].upper: 200000 N is out of range; allowed \[0, 100000\] N"):
        clutchopt.SizingProblem(None, {"spring.preload": (500.0, 2e5)}, LIMITS, OBJECTIVE)
    with pytest.raises(clutchopt.InputError, match=r"objective.quantity: 'torque' is no quasi-static output"):
        clutchopt.SizingProblem(None, VARIABLES, LIMITS, {"quantity": "torque"})
    with pytest.raises(clutchopt.InputError, match=r"constraint\[1\]"):
        clutchopt.SizingProblem(None, VARIABLES, {"x": {"quantity": "fail_safe_margin_N", "over": "sideways",
                                                         "at_least": 1.0}}, OBJECTIVE)
    with pytest.raises(clutchopt.InputError, match="solvers"):
        problem(solvers=["simplex"])
    with pytest.raises(clutchopt.InputError, match="expected \\(lower, upper\\)"):
        clutchopt.SizingProblem(None, {"spring.preload": 500.0}, LIMITS, OBJECTIVE)
    with pytest.raises(clutchopt.InputError, match="x has 3 entries"):
        problem().objective([1.0, 2.0, 3.0])
    with pytest.raises(TypeError, match="unexpected keyword"):
        problem().solve(population=5)
