"""Every FMI variable type, units from declared types and unit definitions, and state events driven by
an input the mechanism sets: the hand-written relay with hysteresis (tests/data/relay_me)."""

import math
import textwrap

import numpy as np
import pytest
from scipy.optimize import brentq

import cosim
from conftest import MECHANISM_YAML, patched_fmu
from cosim.errors import ScenarioError

L1, L2, W = 0.05, 0.15, 25.0
SCENARIO = textwrap.dedent("""\
    name: relay
    {mechanism}fmus:
      relay:
        path: {fmu}
        parameters: {parameters}
    connections:
      - [mechanism.slider_position, relay.u]
    {more}
    drive: {{type: constant-speed, speed: 25 rad/s}}
    simulation: {{duration: 0.6 s, output_step: 0.5 ms, rtol: 1e-8, atol: 1e-10}}
    """)
PARAMETERS = "{upper: 190 mm, lower: 0.13, gain: 50, mode: inverted, enabled: true, label: guide relay}"


def write(tmp_path, fmu, parameters=PARAMETERS, more="", name="relay.yaml"):
    path = tmp_path / name
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmu=fmu, parameters=parameters, more=more))
    return path


def slider(a):
    return L1 * math.cos(a) + math.sqrt(L2 ** 2 - (L1 * math.sin(a)) ** 2)


def switching_times(duration: float) -> list[float]:
    """Off where the slider falls through 130 mm, on where it rises through 190 mm (hysteresis)."""
    off = brentq(lambda a: slider(a) - 0.13, 0, math.pi)
    on = brentq(lambda a: slider(a) - 0.19, math.pi, 2 * math.pi)
    times = sorted(t for k in range(4) for t in ((off + 2 * math.pi * k) / W, (on + 2 * math.pi * k) / W))
    return [t for t in times if t < duration]


def test_relay_switched_by_the_slider_with_every_variable_type(tmp_path, relay_fmu):
    """Integer (gain), Enumeration by item name (mode), Boolean (enabled) and String (label) parameters
    are set; upper is a quantity and lower a plain SI number, both converted to the FMU's mm (declared
    type Position, unit definition factor 0.001); the input u is the slider position converted m -> mm.
    The relay's state events (indicators on an input) are located at the analytic crossings of the
    slider kinematics; its Integer and Boolean outputs are recorded as numbers; the same FMU through
    fmpy's simulate_fmu switches at the same times."""
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(relay_fmu)) == []
    run = cosim.load(write(tmp_path, relay_fmu)).run()
    assert run.complete, run.message
    expected = switching_times(0.6)
    events = run.info["events"]["relay"]["times"]
    np.testing.assert_allclose(events, expected, atol=1e-6)
    s = run.series
    assert s["relay.label_length"][-1] == len("guide relay")
    assert s["relay.switches"][-1] == len(expected)
    on, force, x = s["relay.on"], s["relay.force"], s["slider_position"]
    assert set(np.unique(on)) == {0.0, 1.0} and on[0] == 1.0  # starts on: the input was set at initialisation
    np.testing.assert_array_equal(force, 50.0 * (1.0 - on))  # inverted: active while off
    assert np.all(on[x > 0.1905] == 1.0) and np.all(on[x < 0.1295] == 0.0)
    assert run.units["relay.force"] == "N"
    t = np.linspace(0, 0.6, 6001)
    table = np.array(list(zip(t, [1000 * slider(W * x) for x in t])), dtype=[("time", float), ("u", float)])
    reference = simulate_fmu(str(relay_fmu), stop_time=0.6, input=table, solver="Euler", step_size=1e-4,
                             output_interval=1e-4, output=["switches"],
                             start_values={"upper": 190.0, "lower": 130.0, "gain": 50, "mode": 2, "label": "x"})
    first = [reference["time"][np.argmax(reference["switches"] >= k)] for k in range(1, len(expected) + 1)]
    np.testing.assert_allclose(first, expected, atol=3e-4)


def test_typed_outputs_feed_real_inputs_and_the_mechanism(tmp_path, relay_fmu):
    """An Integer output can drive the mechanism's slider force (a Real input); it shows in the torque."""
    more = "  - [relay.switches, mechanism.slider_force]"
    run = cosim.load(write(tmp_path, relay_fmu, more=more)).run()
    assert run.complete
    np.testing.assert_array_equal(run.series["external_force"], run.series["relay.switches"])


@pytest.mark.parametrize("parameters, more, message", [
    ("{gain: 2.5}", "", r"fmus.relay.parameters.gain: expected an integer"),
    ("{gain: 99999999999}", "", r"out of the range of an Integer"),
    ("{mode: sideways}", "", r"fmus.relay.parameters.mode: expected an integer or one of \['inverted', 'normal'\]"),
    ("{enabled: 1}", "", r"fmus.relay.parameters.enabled: expected true or false"),
    ("{label: 3}", "", r"fmus.relay.parameters.label: expected a string"),
    ("{upper: 2 s}", "", r"fmus.relay.parameters.upper: unit mismatch"),
    ("{}", "  - [mechanism.slider_velocity, relay.u]", r"unit mismatch, mechanism.slider_velocity is in 'm/s' but relay.u"),
    ("{}", "  - [mechanism.slider_position, relay.u]", r"relay.u is already driven"),
])
def test_typed_values_and_connections_are_checked_at_load(tmp_path, relay_fmu, parameters, more, message):
    with pytest.raises(ScenarioError, match=message):
        cosim.load(write(tmp_path, relay_fmu, parameters=parameters, more=more))


def test_a_real_output_into_an_integer_input_is_a_type_mismatch(tmp_path, relay_fmu):
    """The relay's `mode` is a parameter, so the check is shown on a patched description: a Real source
    into an Integer input names both ends and both types."""
    patched = patched_fmu(relay_fmu, tmp_path / "RelayIntInput.fmu",
                          b'name="gain" valueReference="0" causality="parameter" variability="fixed"',
                          b'name="gain" valueReference="0" causality="input" variability="discrete"')
    more = "  - [mechanism.crank_angle, relay.gain]"
    with pytest.raises(ScenarioError, match=r"type mismatch, mechanism.crank_angle is a Float64 \(the mechanism's\) "
                                            r"but relay.gain is an Integer input"):
        cosim.load(write(tmp_path, patched, parameters="{}", more=more))
