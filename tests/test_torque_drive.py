"""Torque-driven mode (crank speed as a state, Section 3.9) through `cosim run`."""

import textwrap

import numpy as np
import pytest

import cosim

COAST = textwrap.dedent("""\
    name: coast
    mechanism:
      type: {kind}
      crank:  {{length: 50 mm, mass: 1 kg, inertia: 100 kg*mm^2, com: 25 mm}}
      rod:    {{length: 150 mm, mass: 1 kg, inertia: 1000 kg*mm^2, com: 60 mm}}
      slider: {{mass: 1 kg}}
      gravity: [0, -9.81 m/s^2, 0]
    spring: {{stiffness: 1000 N/m, preload: 3 N}}
    drive: {{type: torque, stall_torque: 0 N*m, initial_speed: 20 rad/s}}
    simulation: {{duration: 0.5 s, output_step: 1 ms, rtol: 1e-10}}
    """)


@pytest.mark.parametrize("kind", ["slider-crank", "scotch-yoke"])
def test_free_coast_conserves_energy(tmp_path, kind):
    path = tmp_path / "coast.yaml"
    path.write_text(COAST.format(kind=kind))
    result = cosim.load(path).run()
    s = result.series
    energy = s["kinetic_energy"] + s["potential_energy"]
    assert np.ptp(energy) < 1e-7 * np.max(s["kinetic_energy"])
    assert np.ptp(s["crank_speed"]) > 0.1  # the speed really fluctuates
    np.testing.assert_allclose(s["torque"], 0.0, atol=1e-9)


@pytest.mark.parametrize("mech, variant, low, high", [
    ("slider-crank", "conventional", 29.96, 30.35), ("slider-crank", "resonance", 30.11, 30.19),
    ("scotch-yoke", "conventional", 29.98, 30.33), ("scotch-yoke", "resonance", 30.15, 30.16),
])
def test_section_3_9_speed_range_with_motor_characteristic(run_scenario, mech, variant, low, high):
    """Fig. 3.24 speed extremes within 0.03 rad/s, with the Table 3.5 motor's steady-state torque line."""
    m = run_scenario(f"chapter3/section-3.9-linear-motor-{mech}.yaml")["variants"][variant]["metrics"]
    assert m["speed_min"] == pytest.approx(low, abs=0.03)
    assert m["speed_max"] == pytest.approx(high, abs=0.03)
