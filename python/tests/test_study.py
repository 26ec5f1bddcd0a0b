"""clutchopt.run_study against `clutchopt run`: the same case database, resume after a stop,
Ctrl-C stopping as the CLI does, the CLI's refusals; and the readers of a finished study."""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time

import pandas
import pytest

import clutchopt

SMALL_DOE = """\
name = "{name}"
description = "a small design of experiments for the Python tests"

[[doe]]
name = "sizing"
method = "sobol"
samples = {samples}
seed = 1
factors = [
  {{ parameter = "spring.preload", from = 2000.0, to = 5000.0 }},
  {{ parameter = "lever.piston_arm_mm", from = 45.0, to = 75.0 }},
]
target_normal_force_N = 3000.0
at = {{ normal_force_N = 3000.0 }}
outputs = ["min_fail_safe_margin_N", "peak_motor_current_engaging_A", "aiding_force_N"]
objective = {{ output = "peak_motor_current_engaging_A", sense = "minimize" }}
constraints = [{{ output = "min_fail_safe_margin_N", min = 50.0 }}]
main_effect_bins = 4
"""


def write_study(folder, name="small", samples=64):
    path = folder / f"{name}.toml"
    path.write_text(SMALL_DOE.format(name=name, samples=samples))
    return path


def database_cases(path):
    with sqlite3.connect(path) as connection:
        frame = pandas.read_sql_query("SELECT * FROM cases ORDER BY section, case_id", connection)
    return frame.drop(columns=["seconds", "worker"])


def test_a_study_gives_the_cli_case_database(cli, tmp_path):
    study_file = write_study(tmp_path)
    expected = cli("run", study_file, "--out", tmp_path / "cli", "--jobs", "1", "--no-progress")
    assert expected.returncode == 0, expected.stderr
    study = clutchopt.run_study(study_file, tmp_path / "python", jobs=2, progress=False)
    assert study.folder == tmp_path / "python"
    assert (tmp_path / "python" / "index.html").is_file() == (tmp_path / "cli" / "index.html").is_file() == True
    assert not (clutchopt.run_study(study_file, tmp_path / "plain", html=False).folder / "index.html").exists()
    assert study.outcome["cases"] == 64 and study.outcome["failed_cases"] == 0
    assert study.outcome["evaluated_cases"] == 64
    assert study.outcome["requirements_not_met"] == []
    pandas.testing.assert_frame_equal(database_cases(tmp_path / "python" / "cases.sqlite"),
                                      database_cases(tmp_path / "cli" / "cases.sqlite"))
    cases = study.cases()
    assert list(cases.columns[:5]) == ["case_id", "status", "error", "seconds", "worker"]
    assert list(cases.columns[5:]) == ["spring.preload_N", "lever.piston_arm_m", "min_fail_safe_margin_N",
                                       "peak_motor_current_engaging_A", "aiding_force_N"]
    assert len(cases) == 64 and (cases["status"] == "done").all()
    sections = study.sections()
    assert list(sections["name"]) == ["sizing"] and list(sections["kind"]) == ["doe"]
    summary = study.section("sizing")
    feasible = (cases["min_fail_safe_margin_N"] >= 50.0).sum()
    assert summary["feasible"] == feasible
    effects = study.table("sizing", "main_effects.csv")
    assert len(effects) == 4 and "bin" in effects.columns


def test_set_overrides_the_study_parameters_as_the_cli(cli, tmp_path):
    study_file = write_study(tmp_path, samples=8)
    expected = cli("run", study_file, "--out", tmp_path / "cli", "--set", "spring.stiffness=9e4", "--no-progress")
    assert expected.returncode == 0, expected.stderr
    clutchopt.run_study(study_file, tmp_path / "python", set={"spring.stiffness": 9e4}, progress=False)
    pandas.testing.assert_frame_equal(database_cases(tmp_path / "python" / "cases.sqlite"),
                                      database_cases(tmp_path / "cli" / "cases.sqlite"))
    default = clutchopt.run_study(study_file, tmp_path / "default", progress=False)
    assert not database_cases(default.folder / "cases.sqlite").equals(database_cases(tmp_path / "cli" / "cases.sqlite"))


def test_bad_studies_raise_the_cli_message_and_write_nothing(cli, tmp_path):
    study_file = tmp_path / "bad.toml"
    study_file.write_text(SMALL_DOE.format(name="bad", samples=64).replace('"spring.preload"', '"spring.prelod"'))
    expected = cli("run", study_file, "--out", tmp_path / "cli")
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.run_study(study_file, tmp_path / "python")
    assert str(error.value) == expected.error()
    assert "bad.toml:" in str(error.value) and "did you mean 'spring.preload'" in str(error.value)
    assert not (tmp_path / "python").exists()
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.check_study(study_file)
    assert str(error.value) == expected.error()
    clutchopt.check_study(write_study(tmp_path))  # a good one passes
    with pytest.raises(clutchopt.InputError, match="resume and restart"):
        clutchopt.run_study(study_file, resume=True, restart=True)
    with pytest.raises(clutchopt.InputError, match="jobs"):
        clutchopt.run_study(study_file, jobs=-1)
    # An output folder that is not clutchopt's is refused, as by the CLI.
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("keep me")
    good = write_study(tmp_path, name="good")
    expected = cli("run", good, "--out", tmp_path / "mine")
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.run_study(good, tmp_path / "mine")
    assert str(error.value) == expected.error()
    assert (tmp_path / "mine" / "notes.txt").read_text() == "keep me"


STOPPER = textwrap.dedent("""\
    import sys
    import clutchopt
    try:
        study = clutchopt.run_study(sys.argv[1], sys.argv[2], jobs=1)
    except clutchopt.StudyStopped as stop:
        print("STOPPED", stop.signal, str(stop), flush=True)
        sys.exit(130)
    print("FINISHED", study.outcome["evaluated_cases"], flush=True)
""")


def test_ctrl_c_stops_a_run_as_the_cli_and_resume_completes_it(tmp_path):
    study_file = write_study(tmp_path, name="long", samples=1 << 13)
    script = tmp_path / "stopper.py"
    script.write_text(STOPPER)
    out = tmp_path / "long"
    process = subprocess.Popen([sys.executable, str(script), str(study_file), str(out)], stdout=subprocess.PIPE,
                               stderr=subprocess.PIPE, text=True)
    work = tmp_path / ".long.cases" / "cases.sqlite"
    deadline = time.monotonic() + 300
    while not work.exists() and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.05)
    time.sleep(0.3)  # some cases committed
    process.send_signal(signal.SIGINT)
    stdout, stderr = process.communicate(timeout=300)
    assert process.returncode == 130, (stdout, stderr)
    assert stdout.startswith(f"STOPPED {int(signal.SIGINT)} stopped by SIGINT"), (stdout, stderr)
    assert "--resume" in stdout
    assert not out.exists()  # partial results removed, the work folder kept
    with sqlite3.connect(work) as connection:
        recorded = connection.execute("SELECT COUNT(*) FROM cases").fetchone()[0]
    assert 0 < recorded < 1 << 13
    study = clutchopt.run_study(study_file, out, resume=True, jobs=2, progress=False)
    assert study.outcome["cases"] == 1 << 13
    assert study.outcome["evaluated_cases"] == (1 << 13) - recorded
    assert len(study.cases()) == 1 << 13
    assert not (tmp_path / ".long.cases").exists()


def test_progress_goes_to_stderr(tmp_path):
    study_file = write_study(tmp_path, samples=256)
    completed = subprocess.run([sys.executable, "-c", "import sys, clutchopt; clutchopt.run_study(sys.argv[1], sys.argv[2])",
                                str(study_file), str(tmp_path / "out")], capture_output=True, text=True, timeout=600)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout == ""
    assert "256" in completed.stderr  # the engine's progress line: done/total


def test_reading_a_shipped_study(source_dir):
    study = clutchopt.Study(source_dir / "results" / "doe_sizing")
    assert study.name == "doe_sizing"
    assert study.section_names() == ["quasi_static", "closed_loop"]
    cases = study.cases("closed_loop")
    assert len(cases) == 256
    with open(source_dir / "results" / "doe_sizing" / "closed_loop" / "summary.json", encoding="utf-8") as file:
        failed = json.load(file)["counts"]["failed"]
    assert len(study.cases("closed_loop", status="failed")) == failed > 0  # 7 in the shipped run
    assert (study.cases("closed_loop", status="failed")["error"].str.contains("t90_s undefined")).all()
    frame = clutchopt.read_cases(source_dir / "results" / "doe_sizing" / "cases.sqlite", "quasi_static")
    assert len(frame) == 4096
    with pytest.raises(clutchopt.InputError, match="2 sections"):
        study.cases()
    with pytest.raises(clutchopt.InputError, match="no section 'nothing'"):
        study.cases("nothing")
    with pytest.raises(KeyError):
        study.section("nothing")
    with pytest.raises(clutchopt.InputError, match="no such table"):
        study.table("quasi_static", "nothing.csv")
    with pytest.raises(clutchopt.InputError, match="no summary.json"):
        clutchopt.Study(source_dir / "data")
    optimize = clutchopt.Study(source_dir / "results" / "optimize_sizing").sections()
    assert list(optimize["name"]) == ["sizing_upward", "sizing_downward"]
    assert optimize["feasible"].all()
