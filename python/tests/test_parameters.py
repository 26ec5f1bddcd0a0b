"""clutchopt.Parameters against `clutchopt params`: the same values, units, symbols, ranges,
origins and, for bad input, the same message (the CLI's own resolution code runs in both)."""
import copy
import math
import pickle

import pytest

import clutchopt


def cli_fields(cli, *args):
    result = cli("params", "--json", *args)
    assert result.returncode == 0, result.stderr
    return result.json()


def test_defaults_are_the_cli_defaults_bit_for_bit(cli):
    expected = cli_fields(cli)
    p = clutchopt.Parameters()
    assert p.parameter_set == expected["parameter_set"] == "paper"
    assert p.diaphragm == expected["diaphragm"] == "upward"
    assert p.piston_arm_model == expected["piston_arm_model"]
    fields = {row["name"]: row for row in p.fields()}
    assert list(fields) == list(expected["fields"])
    for name, field in expected["fields"].items():
        assert fields[name]["value"] == field["value"], name
        assert fields[name]["unit"] == field["unit"], name
        assert fields[name]["symbol"] == field["symbol"], name
        assert fields[name]["set_by"] == field["set_by"] == "default", name
        assert p[name] == field["value"]


def test_table_has_every_field_with_unit_symbol_and_the_cli_range(cli):
    table = clutchopt.Parameters().table()
    assert list(table.columns) == ["name", "value", "unit", "symbol", "lower", "upper", "set_by", "description"]
    assert len(table) == len(clutchopt.parameter_names())
    # The CLI's table prints each range as "[lower, upper]" (%g).
    lines = cli("params").stdout.splitlines()[2:]
    printed = {line.split()[0]: line for line in lines}

    def g(value):
        return "inf" if value == math.inf else "-inf" if value == -math.inf else f"{value:g}"

    for row in table.itertuples():
        assert f"[{g(row.lower)}, {g(row.upper)}]" in printed[row.name], row.name
        assert row.lower <= row.value <= row.upper


def test_named_sets_and_assignments_match_the_cli(cli):
    expected = cli_fields(cli, "--set", "parameter_set=paper-printed-ks", "--set", "diaphragm=downward", "--set",
                          "spring.preload=3000", "--set", "lever.slider_arm_mm=170", "--set",
                          "piston_arm_model=virtual-work")
    p = clutchopt.Parameters(parameter_set="paper-printed-ks", diaphragm="downward", piston_arm_model="virtual-work",
                             set={"spring.preload": 3000.0, "lever.slider_arm_mm": 170.0})
    assert p.parameter_set == "paper-printed-ks" and p.diaphragm == "downward"
    assert p.piston_arm_model == "virtual-work"
    for name, field in expected["fields"].items():
        assert p[name] == field["value"], name
        assert p.origin.get(name, "default") == field["set_by"], name
    assert p["lever.slider_arm"] == 170.0 * 1e-3  # the _mm key scaled as the CLI scales it
    assert p["spring.stiffness"] == 7e7  # the printed Ks of the paper-printed-ks set


def test_parameter_file_then_set_as_the_cli(cli, tmp_path):
    file = tmp_path / "params.toml"
    file.write_text('diaphragm = "downward"\n[spring]\nstiffness = 9e4\n[lever]\nslider_arm_mm = 175.0\n')
    expected = cli_fields(cli, "--params", file, "--set", "spring.stiffness=8e4")
    p = clutchopt.Parameters(file=file, set={"spring.stiffness": 8e4})
    for name, field in expected["fields"].items():
        assert p[name] == field["value"], name
        assert p.origin.get(name, "default") == field["set_by"], name
    assert p.origin["lever.slider_arm"] == f"{file}:5"
    assert p.diaphragm == "downward"
    assert clutchopt.Parameters.from_file(file)["spring.stiffness"] == 9e4


@pytest.mark.parametrize("name, value, cli_value", [
    ("spring.stiffness", -1.0, "-1.0"),
    ("spring.stiffness", 2e9, "2000000000.0"),
    ("spring.stifness", 7e4, "70000.0"),
    ("lever.slider_arm_mm", 0.0, "0.0"),
    ("spring.preload_mm", 3.0, "3.0"),
    ("lever.spring_attachment_arm", 0.08, "0.08"),
    ("parameter_set", "papr", "papr"),
    ("diaphragm", "sideways", "sideways"),
    ("piston_arm_model", "exact", "exact"),
    ("spring.stiffness", math.inf, "inf"),
    ("spring.stiffness", math.nan, "nan"),
    ("spring.stiffness", "0x10", "0x10"),
])
def test_bad_assignments_raise_the_cli_message(cli, name, value, cli_value):
    expected = cli("params", "--set", f"{name}={cli_value}")
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.Parameters(set={name: value})
    assert str(error.value) == expected.error()
    assert isinstance(error.value, ValueError)


def test_bad_parameter_file_raises_the_cli_message(cli, tmp_path):
    file = tmp_path / "bad.toml"
    file.write_text("[spring]\nstiffness = 7e4\n[lever]\nslider_arm = 0.2\nslider_arm_mm = 150\n")
    expected = cli("params", "--params", file)
    assert expected.returncode == 2
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.Parameters(file=file)
    assert str(error.value) == expected.error()
    assert "bad.toml:5" in str(error.value)
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.Parameters(file=tmp_path / "missing.toml")
    assert str(error.value) == cli("params", "--params", tmp_path / "missing.toml").error()


def test_a_refused_set_keeps_the_previous_values():
    p = clutchopt.Parameters(set={"spring.stiffness": 8e4})
    with pytest.raises(clutchopt.InputError, match=r"spring\.preload: value -5 is out of range; allowed \[0, "):
        p.set({"spring.stiffness": 9e4, "spring.preload": -5.0})
    assert p["spring.stiffness"] == 8e4
    assert p["spring.preload"] == 3500.0
    assert p.assignments == ["spring.stiffness=80000.0"]


def test_a_later_set_replaces_the_earlier_one_also_in_millimetres():
    p = clutchopt.Parameters()
    p.set("lever.slider_arm", 0.17).set("lever.slider_arm_mm", 160.0)
    assert p["lever.slider_arm"] == 160.0 * 1e-3
    assert p["lever.slider_arm_mm"] == pytest.approx(160.0, rel=1e-15)
    p["lever.slider_arm"] = 0.15
    assert p["lever.slider_arm"] == 0.15
    assert p.assignments == ["lever.slider_arm=0.15"]
    assert p.origin["lever.slider_arm"] == "--set"


def test_non_numbers_are_refused():
    with pytest.raises(clutchopt.InputError, match="is not a number"):
        clutchopt.Parameters(set={"spring.stiffness": True})
    with pytest.raises(clutchopt.InputError, match="is not a number"):
        clutchopt.Parameters(set={"spring.stiffness": [1.0]})
    with pytest.raises(KeyError):
        clutchopt.Parameters()["spring.nothing"]


def test_copies_and_pickles_are_independent_and_equal():
    p = clutchopt.Parameters(diaphragm="downward", set={"spring.preload": 3100.0})
    for other in (p.copy(), copy.deepcopy(p), pickle.loads(pickle.dumps(p))):
        assert other == p
        assert other.to_dict() == p.to_dict()
        other.set("spring.preload", 3200.0)
        assert p["spring.preload"] == 3100.0
        assert other != p


def test_lists_of_names():
    assert clutchopt.parameter_sets() == ["paper", "paper-printed-ks", "no-spring"]
    assert clutchopt.diaphragms() == ["upward", "downward"]
    names = clutchopt.parameter_names()
    assert "spring.stiffness" in names and "lever.slider_arm" in names
    assert len(names) == len(set(names))
    assert repr(clutchopt.Parameters(set={"spring.preload": 3000.0})) == (
        "clutchopt.Parameters(parameter_set='paper', diaphragm='upward', set={'spring.preload': 3000.0})")
