"""clutchopt.quasi_static and clutchopt.jacobian: the CLI's numbers bit for bit (the same
model code), the paper's closed forms independently, the CLI's refusals, and the Jet
derivatives against central differences."""
import json
import math
import warnings

import numpy
import pytest

import clutchopt

OUTPUTS = clutchopt.quasi_static_outputs()


def cli_outputs(cli, at, *args):
    result = cli("quasi-static", "--at", at, *args)
    assert result.returncode == 0, result.stderr
    return result.json()["outputs"]


@pytest.mark.parametrize("at, kwargs, sets", [
    ("motor_angle_rad=36", {"motor_angle_rad": 36.0}, {}),
    ("lever_angle_rad=0.05", {"lever_angle_rad": 0.05}, {}),
    ("piston_travel_mm=4.5", {"piston_travel_mm": 4.5}, {"diaphragm": "downward"}),
    ("piston_travel_m=0.006", {"piston_travel_m": 0.006}, {"spring.stiffness": 9e4}),
    ("normal_force_N=3000", {"normal_force_N": 3000.0}, {"parameter_set": "paper-printed-ks"}),
    ("piston_force_N=1200", {"piston_force_N": 1200.0}, {"piston_arm_model": "virtual-work"}),
])
def test_every_output_equals_the_cli_bit_for_bit(cli, at, kwargs, sets):
    args = [arg for name, value in sets.items() for arg in ("--set", f"{name}={value}")]
    expected = cli_outputs(cli, at, *args)
    p = clutchopt.Parameters(set=sets)
    scalar = clutchopt.quasi_static(p, **kwargs)
    assert list(scalar) == list(expected) == OUTPUTS
    for name in OUTPUTS:
        assert scalar[name] == expected[name], name
    # The same point inside an array gives the same numbers.
    (variable, value), = kwargs.items()
    array = clutchopt.quasi_static(p, **{variable: numpy.array([0.5 * value, value, 0.75 * value])})
    for name in OUTPUTS:
        assert array[name].shape == (3,)
        assert array[name][1] == expected[name], name


def test_closed_forms_of_the_paper_over_an_array():
    p = clutchopt.Parameters()
    motor_angle = numpy.linspace(0.0, 40.0, 2001).reshape(3, 667)
    q = clutchopt.quasi_static(p, motor_angle_rad=motor_angle)
    assert q["motor_angle_rad"].shape == (3, 667)
    # (14) tan(theta) = k theta_m / l with k = r_m tan(alpha_b); (17) lp = l1 tan(theta).
    k = p["screw.acting_radius"] * math.tan(p["screw.lead_angle"])
    theta = numpy.arctan(k * motor_angle / p["lever.slider_arm"])
    numpy.testing.assert_allclose(q["lever_angle_rad"], theta, rtol=1e-13, atol=1e-16)
    numpy.testing.assert_allclose(q["piston_travel_m"], p["lever.piston_arm"] * numpy.tan(theta), rtol=1e-13, atol=1e-18)
    numpy.testing.assert_allclose(q["slider_travel_m"], k * motor_angle, rtol=1e-13, atol=1e-18)
    # Fail-safe margin Fc - Fseq, torque saving Fseq / Fc (0 at Fc = 0), current i = Tmo / Km, (33).
    numpy.testing.assert_allclose(q["fail_safe_margin_N"], q["piston_force_N"] - q["aiding_force_N"], rtol=1e-13, atol=1e-9)
    with numpy.errstate(invalid="ignore", divide="ignore"):
        saving = numpy.where(q["piston_force_N"] != 0.0, q["aiding_force_N"] / q["piston_force_N"], 0.0)
    numpy.testing.assert_allclose(q["torque_saving_1"], saving, rtol=1e-13, atol=1e-15)
    numpy.testing.assert_allclose(q["motor_current_engaging_A"], q["motor_torque_engaging_Nm"] / p["motor.torque_constant"],
                                  rtol=1e-13, atol=1e-15)
    # The polynomial (15) of the upward diaphragm at lp in mm.
    lp_mm = q["piston_travel_m"] * 1e3
    c = [p[f"diaphragm.piston_force_c{j}"] for j in range(11)]
    numpy.testing.assert_allclose(q["piston_force_N"], sum(c[j] * lp_mm**j for j in range(11)), rtol=1e-12, atol=1e-9)
    # The paper's torque saving at 36 rad: about 30 % (tests/model/quasi_static_test.cpp).
    assert clutchopt.quasi_static(p, motor_angle_rad=36.0)["torque_saving_1"] == pytest.approx(0.30, abs=0.02)


def test_outputs_subset_and_frame():
    p = clutchopt.Parameters()
    q = clutchopt.quasi_static(p, normal_force_N=[1000.0, 3000.0], outputs=["motor_torque_engaging_Nm", "motor_angle_rad"])
    assert list(q) == ["motor_torque_engaging_Nm", "motor_angle_rad"]
    full = clutchopt.quasi_static(p, normal_force_N=[1000.0, 3000.0])
    numpy.testing.assert_array_equal(q["motor_angle_rad"], full["motor_angle_rad"])
    frame = clutchopt.quasi_static(p, lever_angle_rad=numpy.zeros((2, 2)), frame=True)
    assert list(frame.columns) == OUTPUTS and len(frame) == 4
    assert clutchopt.quasi_static(motor_angle_rad=36.0) == clutchopt.quasi_static(clutchopt.Parameters(), motor_angle_rad=36.0)


def test_refusals_carry_the_cli_reason(cli):
    p = clutchopt.Parameters()
    expected = cli("quasi-static", "--at", "normal_force_N=-5")
    assert expected.returncode == 2
    reason = expected.error().split(": ", 1)[1]  # after the CLI's "--at normal_force_N = -5"
    with pytest.raises(clutchopt.InputError) as error:
        clutchopt.quasi_static(p, normal_force_N=[100.0, -5.0])
    assert str(error.value) == f"quasi_static: normal_force_N[1] = -5: {reason}"
    with pytest.raises(clutchopt.InputError, match=r"normal_force_N\[0\]: nan is not a finite number"):
        clutchopt.quasi_static(p, normal_force_N=[math.nan])
    with pytest.raises(clutchopt.InputError, match=r"piston_force_N = 10000000: beyond what this diaphragm's piston force reaches; allowed \[0, 1793.09316\] N"):
        clutchopt.quasi_static(p, piston_force_N=1e7)
    with pytest.raises(clutchopt.InputError, match="expected exactly one operating variable"):
        clutchopt.quasi_static(p, motor_angle_rad=1.0, lever_angle_rad=0.1)
    with pytest.raises(clutchopt.InputError, match="expected exactly one operating variable"):
        clutchopt.quasi_static(p)
    with pytest.raises(clutchopt.InputError, match="'torque_Nm' is no quasi-static output"):
        clutchopt.quasi_static(p, motor_angle_rad=1.0, outputs=["torque_Nm"])
    with pytest.raises(clutchopt.InputError, match="expected a number or an array of numbers"):
        clutchopt.quasi_static(p, motor_angle_rad="36")
    with pytest.raises(TypeError):
        clutchopt.quasi_static(p, motor_angle=36.0)


def test_a_point_outside_the_valid_travel_warns_as_the_cli(cli):
    expected = cli("quasi-static", "--at", "motor_angle_rad=60")
    assert "outside the diaphragm's valid travel [0, 10] mm" in expected.stderr
    printed = json.loads(expected.stdout)["outputs"]
    with pytest.warns(UserWarning, match=r"outside the diaphragm's valid travel \[0, 10\] mm at 1 of 2 points"):
        both = clutchopt.quasi_static(motor_angle_rad=[36.0, 60.0])
    # Where the CLI gives null (the diaphragm's laws), Python gives NaN; the lever's and the
    # spring's outputs are the CLI's numbers.
    for name, value in printed.items():
        if value is None:
            assert math.isnan(both[name][1]) and not math.isnan(both[name][0])
        else:
            assert both[name][1] == value
    assert printed["aiding_force_N"] is not None and printed["fail_safe_margin_N"] is None
    with pytest.raises(clutchopt.InputError, match=r"within its valid travel; allowed \[0, 4235"):
        clutchopt.quasi_static(normal_force_N=[3000.0, 5000.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        clutchopt.quasi_static(motor_angle_rad=[0.0, 36.0])


def test_angles_outside_the_lever_range_are_refused_as_the_cli(cli):
    # The lever's range |theta| <= 1.5 rad (model/lever_range.hpp), in every coordinate,
    # scalar and array, with the CLI's reason; a ValueError like every refusal.
    for variable, value in (("lever_angle_rad", 1e6), ("motor_angle_rad", 1e300), ("piston_travel_m", -1.0)):
        expected = cli("quasi-static", "--at", f"{variable}={value!r}")
        assert expected.returncode == 2
        reason = expected.error().split(": ", 1)[1]
        assert reason.startswith("outside the lever's physical range; allowed [")
        with pytest.raises(ValueError) as error:
            clutchopt.quasi_static(**{variable: value})
        assert str(error.value).endswith(reason)
        with pytest.raises(clutchopt.InputError) as error:
            clutchopt.quasi_static(**{variable: [0.0, value]})
        assert str(error.value).startswith(f"quasi_static: {variable}[1] = ") and str(error.value).endswith(reason)
        with pytest.raises(clutchopt.InputError):
            clutchopt.jacobian(wrt=["spring.preload"], **{variable: [value]})
    with pytest.warns(UserWarning, match="outside the diaphragm's valid travel"):  # 1.5 rad is 846 mm of travel
        assert math.isfinite(clutchopt.quasi_static(lever_angle_rad=1.5)["aiding_force_N"])


WRT = ["spring.preload", "spring.stiffness", "lever.slider_arm", "lever.piston_arm", "lever.spring_pivot_distance",
       "lever.spring_attachment_arm", "screw.lead_angle", "screw.kinetic_friction", "motor.torque_constant",
       "diaphragm.piston_force_c2"]


@pytest.mark.parametrize("variable, points, diaphragm", [
    ("motor_angle_rad", [5.0, 20.0, 36.0], "upward"),
    ("normal_force_N", [500.0, 3000.0], "downward"),
    ("piston_travel_mm", [2.0, 6.0], "upward"),
])
def test_jacobian_matches_central_differences(variable, points, diaphragm):
    p = clutchopt.Parameters(diaphragm=diaphragm)
    outputs = ["motor_torque_engaging_Nm", "aiding_force_N", "fail_safe_margin_N", "motor_current_engaging_A",
               "spring_energy_J", "piston_travel_m"]
    wrt = WRT + [variable]
    values, jac = clutchopt.jacobian(p, outputs, wrt, values=True, **{variable: points})
    assert jac.shape == (len(points), len(outputs), len(wrt))
    base = clutchopt.quasi_static(p, outputs=outputs, **{variable: points})
    for j, name in enumerate(outputs):
        numpy.testing.assert_array_equal(values[:, j], base[name])  # the values are the double evaluation
    for k, parameter in enumerate(wrt):
        if parameter == variable:
            x = numpy.asarray(points)
            h = 1e-6 * numpy.maximum(numpy.abs(x), 1.0)
            plus = clutchopt.quasi_static(p, outputs=outputs, **{variable: x + h})
            minus = clutchopt.quasi_static(p, outputs=outputs, **{variable: x - h})
        else:
            h = 1e-6 * max(abs(p[parameter]), 1e-3)
            plus = clutchopt.quasi_static(p.copy().set(parameter, p[parameter] + h), outputs=outputs, **{variable: points})
            minus = clutchopt.quasi_static(p.copy().set(parameter, p[parameter] - h), outputs=outputs, **{variable: points})
        for j, name in enumerate(outputs):
            central = (plus[name] - minus[name]) / (2.0 * h)
            # Central-difference error ~ h^2 f''' plus rounding |f| eps / h: the floor scales with |f| / h.
            floor = 1e-13 * (numpy.abs(base[name]) + 1e-9) / h
            error = numpy.abs(jac[:, j, k] - central)
            assert numpy.all(error <= 2e-5 * numpy.abs(central) + floor), (
                f"d {name} / d {parameter}: jet {jac[:, j, k]} vs central {central} (floor {floor})")


def test_jacobian_passes_of_eight_give_the_same_numbers():
    p = clutchopt.Parameters()
    names = clutchopt.parameter_names()
    assert len(names) > 16  # three Jet passes of 8
    full = clutchopt.jacobian(p, "motor_torque_engaging_Nm", names, motor_angle_rad=[10.0, 30.0])
    assert full.shape == (2, len(names))
    for k in (0, 9, len(names) - 1):
        alone = clutchopt.jacobian(p, "motor_torque_engaging_Nm", [names[k]], motor_angle_rad=[10.0, 30.0])
        numpy.testing.assert_array_equal(alone[:, 0], full[:, k])
    # A parameter the output does not depend on has a zero derivative.
    assert numpy.all(full[:, names.index("motor.rotor_inertia")] == 0.0)


def test_jacobian_refusals():
    p = clutchopt.Parameters()
    with pytest.raises(clutchopt.InputError, match="unknown parameter 'spring.stifness'"):
        clutchopt.jacobian(p, "aiding_force_N", ["spring.stifness"], motor_angle_rad=1.0)
    with pytest.raises(clutchopt.InputError, match="given twice"):
        clutchopt.jacobian(p, "aiding_force_N", ["spring.preload", "spring.preload"], motor_angle_rad=1.0)
    with pytest.raises(clutchopt.InputError, match="outputs"):
        clutchopt.jacobian(p, None, ["spring.preload"], motor_angle_rad=1.0)
    scalar = clutchopt.jacobian(p, "aiding_force_N", "spring.preload", motor_angle_rad=36.0)
    assert scalar.shape == (1,)


def test_threads_give_the_same_numbers_and_the_first_error():
    p = clutchopt.Parameters(diaphragm="downward")
    forces = numpy.linspace(0.0, 3000.0, 20001)
    one = clutchopt.quasi_static(p, normal_force_N=forces)
    for threads in (2, 3, 0):
        many = clutchopt.quasi_static(p, normal_force_N=forces, threads=threads)
        for name in OUTPUTS:
            numpy.testing.assert_array_equal(many[name], one[name], err_msg=name)
    jac_one = clutchopt.jacobian(p, OUTPUTS, WRT, normal_force_N=forces[::2])
    numpy.testing.assert_array_equal(clutchopt.jacobian(p, OUTPUTS, WRT, normal_force_N=forces[::2], threads=2), jac_one)
    bad = forces.copy()
    bad[15000], bad[5000] = 1e9, 2e9  # not reached: the first bad index is named, whichever thread meets it
    with pytest.raises(clutchopt.InputError, match=r"normal_force_N\[5000\] = 2000000000: "):
        clutchopt.quasi_static(p, normal_force_N=bad, threads=3)
    with pytest.warns(UserWarning, match=r"at 2 of 20001 points \(first: index 7\)"):
        travel = numpy.full(20001, 1.0)
        travel[7] = travel[19000] = 20.0
        clutchopt.quasi_static(p, piston_travel_mm=travel, threads=2)
    with pytest.raises(clutchopt.InputError, match="threads"):
        clutchopt.quasi_static(p, motor_angle_rad=1.0, threads=-1)
