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
