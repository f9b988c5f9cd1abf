"""FMI edge cases with analytic answers, each on a hand-written C FMU built at test time: an event whose
indicator depends only on a mechanism-driven input while the FMU's states stand still, and an indicator
an event leaves at zero."""

import textwrap

import numpy as np
import pytest
from fmpy.validation import validate_fmu
from scipy.optimize import brentq

import cosim
from conftest import MECHANISM_YAML, table_2_1
from cosim.mechanism.kinematics import slider_state

SWITCH = textwrap.dedent("""\
    fmus:
      sw: {{path: {fmu}}}
    connections:
      - [mechanism.slider_velocity, sw.u]
    record: [sw.y, sw.first_open, sw.openings, sw.open]
    drive: {{type: constant-speed, speed: {speed} rad/s}}
    simulation: {{duration: 2 s, output_step: 10 ms}}
    """)


def slider_velocity_crossings(speed: float, level: float, rising: bool, duration: float) -> list[float]:
    """The times at which the Table 2.1 slider's velocity crosses `level` (upwards or downwards), found on the
    closed-form kinematics, independently of any solver."""
    p = table_2_1("slider-crank")
    v = lambda t: slider_state(p, speed * t, speed)[1] - level
    grid = np.linspace(0.0, duration, 4001)
    values = np.array([v(t) for t in grid])
    crossings = []
    for a, b, va, vb in zip(grid[:-1], grid[1:], values[:-1], values[1:]):
        if (va <= 0 < vb) if rising else (va > 0 >= vb):
            crossings.append(brentq(v, a, b, xtol=1e-14))
    return crossings


@pytest.mark.parametrize("speed", [10.0, 25.0])
def test_a_crossing_of_a_mechanism_driven_input_is_never_stepped_over(tmp_path, switch_fmu, speed):
    """The switch's only state is a lag that sits at 0 while it is closed, so the solver's natural step spans
    the whole run (3 steps) and both crossings of a revolution lie inside one step with the indicator of
    the same sign at its ends; the indicators are read every 5 degrees of crank angle within a step, so
    every opening (velocity rising through 0.3 m/s) and closing (falling through 0.25 m/s) is located at
    its analytic time."""
    assert validate_fmu(str(switch_fmu)) == []
    path = tmp_path / "switch.yaml"
    path.write_text("name: switch\n" + MECHANISM_YAML + SWITCH.format(fmu=switch_fmu, speed=speed))
    quiet = path.with_name("quiet.yaml")
    quiet.write_text(path.read_text().replace("  - [mechanism.slider_velocity, sw.u]\n", "  []\n")
                     .replace("connections:\n  []", "connections: []"))
    natural = cosim.load(quiet).run()
    assert natural.info["solver"]["steps"] < 10  # one natural step holds many crossings
    run = cosim.load(path).run()
    assert run.complete, run.message
    opening = slider_velocity_crossings(speed, 0.3, True, 2.0)
    closing = slider_velocity_crossings(speed, 0.25, False, 2.0)
    expected = sorted(opening + [t for t in closing if t > opening[0]])
    np.testing.assert_allclose(run.info["events"]["sw"]["times"], expected, atol=1e-9)
    s = run.series
    assert s["sw.first_open"][-1] == pytest.approx(opening[0], abs=1e-9)
    assert s["sw.openings"][-1] == len(opening)
    assert s["sw.y"].max() > 0.5  # the lag followed the switch
