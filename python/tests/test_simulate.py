"""clutchopt.simulate against `clutchopt simulate`: the trajectories and metrics bit for bit
(the same spec, integrator and summary code), a custom step equal to the built-in one, a
ramp as the sampled staircase it is, and the CLI's and the study reader's refusals."""
import json

import numpy
import pandas
import pytest

import clutchopt


def cli_simulate(cli, tmp_path, scenario, *args):
    out = tmp_path / f"cli_{scenario}"
    result = cli("simulate", scenario, "--out", out, *args)
    assert result.returncode == 0, result.stderr
    with open(out / "summary.json", encoding="utf-8") as file:
        summary = json.load(file)
    trajectories = {variant["label"]: pandas.read_csv(out / variant["trajectory"], float_precision="round_trip")
                    for variant in summary["variants"]}
    return summary, trajectories


def without_timing(variant):
    return {key: value for key, value in variant.items() if key != "wall_time_s"}


@pytest.mark.parametrize("scenario, args, kwargs", [
    ("step", [], {}),
    ("step", ["--integrator", "rk4", "--step", "1e-4"], {"integrator": "rk4", "step_s": 1e-4}),
    ("engagement", ["--rtol", "1e-7"], {"relative_tolerance": 1e-7}),
])
def test_a_builtin_scenario_equals_the_cli_bit_for_bit(cli, tmp_path, scenario, args, kwargs):
    summary, trajectories = cli_simulate(cli, tmp_path, scenario, *args)
    simulation = clutchopt.simulate(clutchopt.Parameters(), scenario, **kwargs)
    assert simulation.labels == [variant["label"] for variant in summary["variants"]]
    for key in ("scenario", "integrator", "saturation", "controller", "dynamics", "parameters", "kind", "name", "title"):
        assert simulation.summary[key] == summary[key], key
    for variant in summary["variants"]:
        run = simulation[variant["label"]]
        assert without_timing(run.summary) == without_timing(variant)
        expected = trajectories[variant["label"]]
        frame = run.frame()
        assert list(frame.columns) == list(expected.columns)
        for column in expected.columns:
            numpy.testing.assert_array_equal(frame[column].to_numpy(), expected[column].to_numpy(), err_msg=column)
        assert run.metrics == variant["manoeuvres"][0]
    with_spring = simulation["with spring"].metrics
    assert with_spring["t90_s"] is not None and with_spring["t90_s"] > 0.0
    assert {"peak_electrical_power_W", "energy_J", "itae_normal_force_N_s2"} <= set(with_spring)


def test_a_custom_step_is_the_builtin_step(tmp_path):
    p = clutchopt.Parameters()
    builtin = clutchopt.simulate(p, "step")
    custom = clutchopt.simulate(p, setpoint="motor_angle_rad", step=(1.0, 36.0), duration_s=2.0,
                                variants=[{"label": "with spring"}, {"label": "without spring", "without_spring": True}])
    for label in ("with spring", "without spring"):
        for column, values in builtin[label].columns.items():
            numpy.testing.assert_array_equal(custom[label][column], values, err_msg=column)
        assert custom[label].manoeuvres == builtin[label].manoeuvres


def test_a_ramp_is_sampled_at_the_sampling_rate():
    p = clutchopt.Parameters()
    run = clutchopt.simulate(p, setpoint="motor_angle_rad", ramp=(0.1, 0.3, 30.0), duration_s=0.5).run
    time, command = run["time_s"], run["motor_angle_command_rad"]
    # The set point the controller sees at sample t: 30 rad x (t - 0.1 s) / 0.2 s within the ramp.
    expected = numpy.clip(30.0 * (time - 0.1) / 0.2, 0.0, 30.0)
    numpy.testing.assert_allclose(command, expected, rtol=0, atol=1e-9)
    assert run["motor_angle_rad"][-1] == pytest.approx(30.0, abs=0.5)
    assert len(run.manoeuvres) == 200
    assert clutchopt.simulate(p, setpoint="normal_force_N", steps=[(0.01, 1000.0), (0.2, 2000.0)],
                              duration_s=0.4).run.manoeuvres[1]["target_normal_force_N"] == 2000.0


def test_the_existing_actuator_and_the_frame():
    simulation = clutchopt.simulate(clutchopt.Parameters(), setpoint="piston_travel_m", step=(0.05, 1.4e-3), duration_s=0.5,
                                    variants=[{"label": "force-aided"}, {"label": "existing", "actuator": "existing"}])
    assert len(simulation) == 2
    for run in simulation:
        assert run.final["piston_travel_mm"] == pytest.approx(1.4, abs=0.05)
        assert run.frame()["time_s"].iloc[-1] == 0.5
    with pytest.raises(clutchopt.InputError, match="2 runs"):
        simulation.run


def test_builtin_refusals_carry_the_cli_reason(cli, tmp_path):
    for args, kwargs in ((["--step", "0.1", "--integrator", "rk4"], {"step_s": 0.1, "integrator": "rk4"}),
                         (["--rtol", "0"], {"relative_tolerance": 0.0}),
                         (["--integrator", "euler"], {"integrator": "euler"})):
        expected = cli("simulate", "step", "--out", tmp_path / "never", *args)
        assert expected.returncode == 2
        reason = expected.error().split(": ", 1)[1] if ": " in expected.error() else expected.error()
        with pytest.raises(clutchopt.InputError) as error:
            clutchopt.simulate(None, "step", **kwargs)
        assert str(error.value).startswith("simulate: ") and str(error.value).endswith(reason), (str(error.value), reason)
    expected = cli("simulate", "sideways", "--out", tmp_path / "never")
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.simulate(None, "sideways")
    assert str(error.value) == expected.error()
    with pytest.raises(clutchopt.InputError, match="do not apply to a built-in scenario"):
        clutchopt.simulate(None, "step", duration_s=3.0)
    assert not (tmp_path / "never").exists()


def test_custom_refusals_are_the_study_reader_messages(tmp_path, cli):
    # The same mistake in a study file: the study reader's message, with the file and line.
    study = tmp_path / "study.toml"
    study.write_text('name = "s"\n[[simulation]]\nname = "x"\nduration_s = 1.0\nstep_s = 0.5\n'
                     'steps = [ { time_s = 0.1, value = 36.0 } ]\n')
    expected = cli("run", study, "--out", tmp_path / "never")
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.simulate(step=(0.1, 36.0), duration_s=1.0, step_s=0.5, name="x")
    reason = expected.error().split("step_s: ", 1)[1]
    assert str(error.value) == f"simulate: step_s: {reason}"
    with pytest.raises(clutchopt.InputError, match="controller.position_gain"):
        clutchopt.simulate(step=(0.1, 36.0), duration_s=1.0, controller={"position_gain": -1.0})
    with pytest.raises(clutchopt.InputError, match="unknown key"):
        clutchopt.simulate(step=(0.1, 36.0), duration_s=1.0, controller={"gain": 1.0})
    with pytest.raises(clutchopt.InputError, match="give one of step, ramp, steps"):
        clutchopt.simulate(step=(0.1, 36.0), ramp=(0.1, 0.2, 3.0))
    with pytest.raises(clutchopt.InputError, match="expected \\(time_s, value\\) pairs"):
        clutchopt.simulate(steps=[1.0])
    with pytest.raises(clutchopt.InputError, match="event time"):
        clutchopt.simulate(step=(5.0, 36.0), duration_s=1.0)
