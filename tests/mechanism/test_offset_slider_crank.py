"""The offset slider-crank, the example of adding a mechanism kind (one module plus a registry line):
at zero offset it is the in-line slider-crank; with an offset its kinematics follow an independent
position model and its dynamics keep the energy balance."""

from dataclasses import replace

import numpy as np
import pytest

from conftest import run_cli, table_2_1
from cosim.mechanism import Mechanism, kinematics

ANGLES = np.linspace(0.0, 2 * np.pi, 73)


def offset(p, e):
    return replace(p, kind="offset-slider-crank", geometry={"offset": e})


def test_zero_offset_equals_the_in_line_slider_crank():
    inline = table_2_1("slider-crank", stiffness=1250.0, gravity=(-9.81, -3.0, 0.0), damping=2.0)
    zero = offset(inline, 0.0)
    a, b = Mechanism(inline).inverse_dynamics(ANGLES, 25.0, 3.0, 5.0), Mechanism(zero).inverse_dynamics(ANGLES, 25.0, 3.0, 5.0)
    np.testing.assert_array_equal(a.torque, b.torque)
    for j in inline.joints:
        np.testing.assert_array_equal(a.joints[j], b.joints[j])
    assert zero.mid_stroke == pytest.approx(inline.mid_stroke, rel=1e-15)


def test_offset_kinematics_match_an_independent_position_model():
    p = offset(table_2_1("slider-crank"), 0.02)
    l1, l2, e = p.crank.length, p.rod.length, 0.02
    w, h = 10.0, 1e-6
    x = lambda a: l1 * np.cos(a) + np.sqrt(l2 ** 2 - (e - l1 * np.sin(a)) ** 2)  # noqa: E731 slider on y = e
    k = kinematics(p, ANGLES, w, 0.0)
    np.testing.assert_allclose(k.slider_position, x(ANGLES), rtol=1e-14)
    np.testing.assert_allclose(k.slider_velocity, w * (x(ANGLES + h) - x(ANGLES - h)) / (2 * h), atol=1e-7)
    h2 = 1e-4
    np.testing.assert_allclose(k.slider_acceleration, w * w * (x(ANGLES + h2) - 2 * x(ANGLES) + x(ANGLES - h2)) / h2 ** 2,
                               atol=1e-5)
    rod_end = k.pin + l2 * np.stack([np.cos(k.rod_angle), np.sin(k.rod_angle)], -1)  # the rod reaches the slider
    np.testing.assert_allclose(rod_end, np.stack([k.slider_position, np.full_like(ANGLES, e)], -1), atol=1e-15)


def test_offset_dynamics_keep_the_energy_balance():
    """tau w = dE/dt + losses - external power, at a speed ramp with gravity, spring and damping."""
    p = offset(table_2_1("slider-crank", stiffness=800.0, gravity=(-9.81, 2.0, 0.0), damping=3.0), 0.03)
    d = Mechanism(p).inverse_dynamics(ANGLES, 12.0, 4.0, -7.0)
    np.testing.assert_allclose(d.power, d.energy_rate + d.power_loss - d.external_power, atol=1e-9)


def test_offset_scenario_runs_and_bad_offset_is_an_input_error(tmp_path):
    text = """name: offset
mechanism:
  type: offset-slider-crank
  crank: {length: 50 mm, mass: 1 kg}
  rod: {length: 150 mm, mass: 1 kg}
  slider: {mass: 1 kg}
  geometry: {offset: OFFSET}
drive: {type: constant-speed, speed: 25 rad/s}
"""
    good = tmp_path / "good.yaml"
    good.write_text(text.replace("OFFSET", "20 mm"))
    assert run_cli("run", str(good), "--out", str(tmp_path / "o"), "-q").returncode == 0
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("OFFSET", "120 mm"))
    proc = run_cli("run", str(bad), "--out", str(tmp_path / "b"), "-q")
    assert proc.returncode == 2 and "mechanism" in proc.stderr and "offset" in proc.stderr
    wrong = tmp_path / "wrong.yaml"
    wrong.write_text(text.replace("OFFSET", "2 kg"))
    proc = run_cli("run", str(wrong), "--out", str(tmp_path / "w"), "-q")
    assert proc.returncode == 2 and "mechanism.geometry" in proc.stderr and "length" in proc.stderr
