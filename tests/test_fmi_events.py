"""The bouncing ball (tests/data/bouncing_ball_me: FMI 2, bouncing_ball3: FMI 3, both with Model Exchange
and Co-Simulation) beside a running mechanism: state events located to the analytic bounce times,
terminate requests of both interfaces, FMI 3 Float32/Int32/Boolean variables, and fmpy's simulate_fmu on
the same FMU."""

import textwrap

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

import cosim
from conftest import MECHANISM_YAML, bounce_times

SCENARIO = textwrap.dedent("""\
    name: ball
    {mechanism}spring: {{stiffness: 1817.98 N/m, preload: auto}}
    fmus:
      ball: {{path: {fmu}, interface: {interface}, parameters: {{h0: 2 m, max_bounces: {max_bounces}}}}}
    drive: {{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}}
    simulation: {{duration: 3 s, output_step: 0.5 ms, rtol: 1e-9, atol: 1e-10}}
    """)


@pytest.fixture(params=["2", "3"])
def ball(request, bouncing_ball_fmu, bouncing_ball3_fmu):
    return bouncing_ball_fmu if request.param == "2" else bouncing_ball3_fmu


def load(tmp_path, fmu, interface="model-exchange", max_bounces=0):
    path = tmp_path / "ball.yaml"
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmu=fmu, interface=interface, max_bounces=max_bounces))
    return cosim.load(path)


def test_model_exchange_bounces_beside_a_running_mechanism(tmp_path, ball):
    """FMI 2 and 3: the first four bounces within 1e-4 s of t1 = sqrt(2 h0 / g), t(k+1) = t(k) + 2 e^k t1
    while the torque-driven crank spins up; the ball never goes through the floor; simulate_fmu agrees."""
    assert validate_fmu(str(ball)) == []
    run = load(tmp_path, ball).run()
    assert run.complete, run.message
    assert run.series["crank_speed"][-1] > 5.0  # the mechanism was running all along
    np.testing.assert_allclose(run.info["events"]["ball"]["state_changes"][:4], bounce_times(4), atol=1e-4)
    assert run.series["ball.h"].min() > -1e-6
    reference = simulate_fmu(str(ball), stop_time=3.0, fmi_type="ModelExchange", start_values={"h0": 2.0},
                             output=["bounces"])
    first = [reference["time"][np.argmax(reference["bounces"] >= k)] for k in range(1, 5)]
    np.testing.assert_allclose(first, bounce_times(4), atol=2e-3)  # fmpy reports them on its output grid


def test_fmi3_types_are_set_and_recorded(tmp_path, bouncing_ball3_fmu):
    """The FMI 3 ball's restitution is a Float32 parameter, max_bounces an Int32, bounces an Int32 output and
    rising a Boolean output: set, recorded as numbers, and a smaller e gives the shorter bounces."""
    path = tmp_path / "e.yaml"
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmu=bouncing_ball3_fmu, interface="model-exchange", max_bounces=0)
                    .replace("max_bounces: 0}", "max_bounces: 0, e: 0.5}"))
    run = cosim.load(path).run()
    changes = run.info["events"]["ball"]["state_changes"]
    np.testing.assert_allclose(changes[:3], bounce_times(3, e=0.5), atol=1e-4)
    s = run.series
    assert set(np.unique(s["ball.rising"])) == {0.0, 1.0}
    assert s["ball.bounces"][-1] == sum(t <= s["time"][-1] for t in changes)
    np.testing.assert_array_equal(s["ball.rising"], (s["ball.v"] > 0).astype(float))
    # with e = 0.5 the bounces accumulate at the Zeno time t1 (1 + 2 e / (1 - e)) = 3 t1, inside the 3 s:
    # the run stops there, incomplete and named, instead of letting the ball fall through the floor
    zeno = 3 * bounce_times(1)[0]
    assert not run.complete and "chattering" in run.message
    assert float(run.message.rsplit("t = ", 1)[1].split()[0]) == pytest.approx(zeno, abs=1e-4)
    assert s["ball.h"].min() > -1e-6


def test_a_model_exchange_terminate_request_ends_the_run_complete(tmp_path, ball):
    run = load(tmp_path, ball, max_bounces=3).run()
    assert run.complete and "asked to terminate at t = 2.1583 s" in run.message
    assert run.series["time"][-1] == pytest.approx(bounce_times(3)[-1], abs=5e-4)


@pytest.mark.parametrize("max_bounces", [0, 3])
def test_co_simulation_bounces_and_terminates(tmp_path, ball, max_bounces):
    """The CS ball integrates each step exactly, so its bounce count steps at the analytic times to within
    the output step; with max_bounces the FMU asks to terminate (FMI 2: fmi2Discard with fmi2Terminated,
    FMI 3: terminateSimulation) and the run ends complete there, as simulate_fmu's does."""
    run = load(tmp_path, ball, interface="co-simulation", max_bounces=max_bounces).run()
    assert run.complete, run.message
    t, bounces = run.series["time"], run.series["ball.bounces"]
    shown = 2 if max_bounces else 4  # the third bounce is where the FMU stops
    steps = [t[np.argmax(bounces >= k)] for k in range(1, shown + 1)]
    # a communication step (the FMU's default 10 ms) brackets each bounce; the output shows it at the next
    np.testing.assert_allclose(steps, bounce_times(shown), atol=0.0105)
    assert np.all(np.array(steps) >= np.array(bounce_times(shown)) - 1e-9)
    reference = simulate_fmu(str(ball), stop_time=3.0, fmi_type="CoSimulation",
                             start_values={"h0": 2.0, "max_bounces": max_bounces}, output=["bounces"])
    if max_bounces:
        assert "asked to terminate at t = 2.1583 s" in run.message
        assert reference["time"][-1] == pytest.approx(bounce_times(3)[-1], abs=0.0105)  # FMI 2: its step end
        assert t[-1] <= bounce_times(3)[-1] + 1e-9
    else:
        assert "terminate" not in run.message and t[-1] == pytest.approx(3.0)
        assert bounces[-1] == reference["bounces"][-1]


def test_fmi3_arrays_are_set_and_recorded(tmp_path, bouncing_ball3_fmu):
    """An FMI 3 Float64 array parameter (a list of quantities, each converted), a UInt8 array parameter and
    an array output recorded one column per element (state[1] = h, state[2] = v)."""
    path = tmp_path / "arrays.yaml"
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmu=bouncing_ball3_fmu, interface="model-exchange",
                                    max_bounces=0)
                    .replace("max_bounces: 0}", "max_bounces: 0, weights: [1 mm, 2 mm, 0.0035], codes: [3, 4]}"))
    run = cosim.load(path).run()
    s = run.series
    assert run.complete and s["ball.weighted"][-1] == pytest.approx(0.0065, rel=1e-12) and s["ball.code_sum"][-1] == 7
    np.testing.assert_array_equal(s["ball.state[1]"], s["ball.h"])
    np.testing.assert_array_equal(s["ball.state[2]"], s["ball.v"])
    assert run.units["ball.state[1]"] == "" and run.units["ball.weighted"] == "m"


@pytest.mark.parametrize("change, message", [
    ("weights: [1, 2]", r"fmus.ball.parameters.weights: an array of shape \[3\] takes a list of 3 values"),
    ("weights: 1", r"fmus.ball.parameters.weights: an array of shape \[3\] takes a list of 3 values"),
    ("codes: [3, 300]", r"fmus.ball.parameters.codes: 300 is out of the range of an UInt8"),
    ("g: [1, 2]", r"fmus.ball.parameters.g: a scalar Float64 variable takes one value, not a list"),
])
def test_fmi3_array_values_are_checked_at_load(tmp_path, bouncing_ball3_fmu, change, message):
    from cosim.errors import ScenarioError
    path = tmp_path / "bad.yaml"
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmu=bouncing_ball3_fmu, interface="model-exchange",
                                    max_bounces=0).replace("max_bounces: 0}", f"max_bounces: 0, {change}}}"))
    with pytest.raises(ScenarioError, match=message):
        cosim.load(path)


def test_an_array_cannot_be_connected(tmp_path, bouncing_ball3_fmu):
    from cosim.errors import ScenarioError
    path = tmp_path / "connected.yaml"
    path.write_text(SCENARIO.format(mechanism=MECHANISM_YAML, fmu=bouncing_ball3_fmu, interface="model-exchange",
                                    max_bounces=0).replace("drive:", "connections:\n  - [ball.state, mechanism.slider_force]\ndrive:"))
    with pytest.raises(ScenarioError, match=r"'ball.state': is a Float64 array variable, which cosim cannot connect"):
        cosim.load(path)


def test_events_piling_up_end_the_run_as_chattering(tmp_path, bouncing_ball_fmu, monkeypatch):
    """The bound on a Zeno phase: so many events within so short a span fail the run, named, with the
    samples so far (shown with the span widened so that the ball's first bounces count as chattering)."""
    from cosim.engine.events import _EventLocator
    monkeypatch.setattr(_EventLocator, "ZENO_EVENTS", 2)
    monkeypatch.setattr(_EventLocator, "ZENO_SPAN", 10.0)
    run = load(tmp_path, bouncing_ball_fmu).run()
    assert run.status == -1 and "FMU ball: 2 events within" in run.message and "chattering" in run.message
    assert run.series["time"][-1] <= bounce_times(3)[-1]  # it ends at an early bounce, not at 3 s
