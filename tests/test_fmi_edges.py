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


def ball_height(t, h0: float = 2.0, e: float = 0.7, g: float = 9.81) -> np.ndarray:
    """The bouncing ball's height in closed form: a parabola between the analytic bounces (bounce_times)."""
    t = np.asarray(t, dtype=float)
    t1 = np.sqrt(2 * h0 / g)
    h = np.where(t < t1, h0 - 0.5 * g * t ** 2, 0.0)
    start, speed = t1, e * g * t1
    for _ in range(60):
        end = start + 2 * speed / g
        inside = (t >= start) & (t < end)
        h = np.where(inside, speed * (t - start) - 0.5 * g * (t - start) ** 2, h)
        start, speed = end, e * speed
    return h


def write(tmp_path, name: str, body: str, drive: str = "{type: constant-speed, speed: 10 rad/s}") -> "cosim.api.LoadedScenario":
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\n" + MECHANISM_YAML + textwrap.dedent(body) + f"drive: {drive}\n")
    return cosim.load(path)


@pytest.fixture
def ball3_slow_internal_step(tmp_path, bouncing_ball3_fmu):
    """The FMI 3 ball with fixedInternalStepSize 0.1 s and no default stepSize."""
    from conftest import patched_fmu
    first = patched_fmu(bouncing_ball3_fmu, tmp_path / "b1.fmu", b'fixedInternalStepSize="0.01"', b'fixedInternalStepSize="0.1"')
    return patched_fmu(first, tmp_path / "Ball3Slow.fmu", b'stopTime="3" stepSize="0.01"', b'stopTime="3"')


@pytest.mark.parametrize("drive", ["{type: constant-speed, speed: 10 rad/s}",
                                   "{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}"])
def test_a_communication_step_never_exceeds_the_output_step_unless_asked(tmp_path, ball3_slow_internal_step,
                                                                         feedthrough_cs_fmu, drive):
    """An FMI 3 CS ball whose only step hint is its 0.1 s fixedInternalStepSize, fed one way through a CS
    feed-through: the communication step is the 10 ms output step, every sample is a communication point
    and the feed-through gives the ball's analytic height there (its input set from the ball's new output
    at the point). A one-way chain is never 'not converged', however its outputs jump at the bounces."""
    body = f"""\
        fmus:
          ball: {{path: {ball3_slow_internal_step}, interface: co-simulation, parameters: {{h0: 2 m}}}}
          f: {{path: {feedthrough_cs_fmu}}}
        connections:
          - [ball.h, f.u]
        simulation: {{duration: 2.5 s, output_step: 10 ms}}
        """
    run = write(tmp_path, "chain", body, drive).run()
    assert run.complete, run.message
    com = run.info["communication"]
    assert com["step"] == 0.01 and com["halvings"] == 0 and com["feedback"] == []
    assert com["samples_between_communication_points"] == 0
    exact = ball_height(run.series["time"], e=float(np.float32(0.7)))  # the FMU's restitution is a Float32
    np.testing.assert_allclose(run.series["ball.h"], exact, atol=1e-9)
    np.testing.assert_allclose(run.series["f.y"], exact, atol=1e-9)
    # asked for: the FMU's own 0.1 s step under the 10 ms output; the samples between are said to be so
    asked = write(tmp_path, "asked", body.replace("interface: co-simulation,", "interface: co-simulation, step: 0.1 s,")
                  .replace(f"{feedthrough_cs_fmu}}}", f"{feedthrough_cs_fmu}, step: 0.1 s}}"), drive).run()
    com = asked.info["communication"]
    assert com["step"] == 0.1 and com["samples_between_communication_points"] == 225  # 250 samples, 25 points
    assert "interpolated" in com["note"]


def test_discrete_outputs_hold_between_communication_points(tmp_path, counter_cs_fmu):
    """A CS counter (Integer count, discrete Real level, Boolean odd) stepped every 0.5 s under a 0.1 s
    output: each discrete output holds its value from the last communication point, floor(t) exactly, never
    an interpolated 7.2 (the continuous clock output is interpolated, exactly so, being linear)."""
    run = write(tmp_path, "counter", f"""\
        fmus:
          c: {{path: {counter_cs_fmu}, step: 0.5 s}}
        simulation: {{duration: 10 s, output_step: 0.1 s}}
        """).run()
    assert run.complete, run.message
    t = run.series["time"]
    count = np.floor(t + 1e-9)
    np.testing.assert_array_equal(run.series["c.count"], count)
    np.testing.assert_array_equal(run.series["c.level"], count)
    np.testing.assert_array_equal(run.series["c.odd"], count % 2)
    np.testing.assert_allclose(run.series["c.clock"], t, atol=1e-12)


@pytest.mark.parametrize("drive", ["{type: constant-speed, speed: 10 rad/s}",
                                   "{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}"])
def test_a_co_simulation_terminate_keeps_every_sample_up_to_the_stop(tmp_path, counter_cs_fmu, drive):
    """The CS counter asks to terminate when it reaches 9 (its 0.5 s default step under a 0.1 s output):
    the run is complete, its samples reach 9 s, the last one holds the count there."""
    run = write(tmp_path, "stop", f"""\
        fmus:
          c: {{path: {counter_cs_fmu}, parameters: {{stop_at: 9}}}}
        simulation: {{duration: 10 s, output_step: 0.1 s}}
        """, drive).run()
    assert run.complete and "asked to terminate at t = 9 s" in run.message
    t = run.series["time"]
    assert t[-1] == pytest.approx(9.0) and len(t) == 91
    np.testing.assert_array_equal(run.series["c.count"], np.floor(t + 1e-9))


@pytest.mark.parametrize("drive", ["{type: constant-speed, speed: 10 rad/s}",
                                   "{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}"])
def test_a_sample_at_a_time_event_holds_the_value_after_it(tmp_path, counter_fmu, drive):
    """The ME counter steps at every whole second (time events): the sample at t = k holds k, the right
    limit, as simulate_fmu records it after the event."""
    run = write(tmp_path, "events", f"""\
        fmus:
          c: {{path: {counter_fmu}, parameters: {{stop_at: 100}}}}
        simulation: {{duration: 5 s, output_step: 0.5 s}}
        """, drive).run()
    assert run.complete, run.message
    t = run.series["time"]
    np.testing.assert_array_equal(run.series["c.count"], np.floor(t))


def counter_integral(t: np.ndarray) -> np.ndarray:
    """The integral of 2 floor(s) + (floor(s) odd) from 0 to t: what the discrete-input FMU's x becomes when
    fed the CS counter's level, count and odd outputs."""
    whole = np.floor(t + 1e-9)
    done = np.array([sum(2 * i + i % 2 for i in range(int(k))) for k in whole])
    return done + (2 * whole + whole % 2) * (t - whole)


@pytest.mark.parametrize("drive", ["{type: constant-speed, speed: 10 rad/s}",
                                   "{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}"])
def test_discrete_inputs_are_set_in_event_mode_only(tmp_path, discrete_in_fmu, counter_cs_fmu, drive):
    """A strict ME FMU refuses its discrete Real, Integer and Boolean inputs outside Initialization and Event
    Mode. Fed by the CS counter, each change at a communication point is an event where they are set: the
    run completes, the rate is 2 floor(t) + odd at every sample (the value after the change at t = k), and x
    its exact integral."""
    assert validate_fmu(str(discrete_in_fmu)) == []
    run = write(tmp_path, "discrete", f"""\
        fmus:
          c: {{path: {counter_cs_fmu}}}
          d: {{path: {discrete_in_fmu}}}
        connections:
          - [c.level, d.level]
          - [c.count, d.n]
          - [c.odd, d.flag]
        simulation: {{duration: 4 s, output_step: 0.1 s}}
        """, drive).run()
    assert run.complete, run.message
    t = run.series["time"]
    whole = np.floor(t + 1e-9)
    np.testing.assert_array_equal(run.series["d.rate"], 2 * whole + whole % 2)
    np.testing.assert_allclose(run.series["d.x_out"], counter_integral(t), atol=1e-9)
    np.testing.assert_allclose(run.info["events"]["d"]["times"], [1, 2, 3, 4], atol=1e-12)


def test_a_discrete_input_from_an_me_event_or_a_continuous_signal(tmp_path, discrete_in_fmu, counter_fmu):
    """The ME counter's Integer count changes at its time events: the discrete input follows at the same
    instant. The crank angle (continuous) into the discrete Real input is sampled and held at the output
    samples, each change an event there."""
    run = write(tmp_path, "mixed", f"""\
        fmus:
          c: {{path: {counter_fmu}, parameters: {{stop_at: 100}}}}
          d: {{path: {discrete_in_fmu}}}
        connections:
          - [c.count, d.n]
          - [mechanism.crank_angle, d.level]
        simulation: {{duration: 2 s, output_step: 0.1 s}}
        """).run()
    assert run.complete, run.message
    t = run.series["time"]
    np.testing.assert_allclose(run.series["d.rate"], np.floor(t + 1e-9) + 10.0 * t, atol=1e-9)
    held = np.floor(t[:-1] * 10 + 1e-9) / 10  # the angle held from the last sample: 10 rad/s times it
    x = np.concatenate([[0.0], np.cumsum((np.floor(t[:-1] + 1e-9) + 10.0 * held) * 0.1)])
    np.testing.assert_allclose(run.series["d.x_out"], x, atol=1e-9)


def test_an_array_state_counts_by_its_dimensions(tmp_path, decay3_fmu):
    """An FMI 3 ME FMU whose continuous state is one Float64 array x[3] (der x_i = -rate_i x_i): three states,
    recorded per element, x_i(t) = x0_i exp(-rate_i t) to the solver's tolerance; a start for the array
    sets its three elements after initialisation."""
    assert validate_fmu(str(decay3_fmu)) == []
    run = write(tmp_path, "decay", f"""\
        fmus:
          d: {{path: {decay3_fmu}, parameters: {{rates: [1, 2, 3], x0: [1, 2, 3]}}, start: {{x: [1, 5, 3]}}}}
        simulation: {{duration: 1 s, output_step: 10 ms, rtol: 1e-9, atol: 1e-12}}
        """).run()
    assert run.complete, run.message
    t = run.series["time"]
    for i, (x0, rate) in enumerate(zip([1, 5, 3], [1, 2, 3]), start=1):
        np.testing.assert_allclose(run.series[f"d.x[{i}]"], x0 * np.exp(-rate * t), rtol=1e-7, atol=1e-10)
    np.testing.assert_allclose(run.series["d.total"], sum(run.series[f"d.x[{i}]"] for i in (1, 2, 3)), rtol=1e-12)


def test_a_start_on_a_discrete_state_of_a_model_exchange_fmu(tmp_path, counter_fmu):
    """The ME counter's `count` is a discrete state: a start of 2 is set before initialisation, so it counts on
    from there (3 at t = 3, 4 at t = 4)."""
    run = write(tmp_path, "count", f"""\
        fmus:
          c: {{path: {counter_fmu}, parameters: {{stop_at: 100}}, start: {{count: 2}}}}
        simulation: {{duration: 4 s, output_step: 0.5 s}}
        """).run()
    assert run.complete, run.message
    t = run.series["time"]
    np.testing.assert_array_equal(run.series["c.count"], np.maximum(2, np.floor(t)))


def test_values_the_full_integer_range_numeric_strings_one_array_element_and_the_start_time(tmp_path, decay3_fmu):
    """Int64/UInt64 parameters beyond 2^53 arrive exactly (their remainders modulo 1000003 come back); "1e0"
    (a string to YAML) is a plain number, SI; record: takes one element of an array; the FMU's default
    experiment starts at 0.5 s, so its own time is the run's plus 0.5 (its clock output)."""
    run = write(tmp_path, "values", f"""\
        fmus:
          d: {{path: {decay3_fmu}, parameters: {{rates: ["1e0", 2, 3], big: 9007199254740993, ubig: "18446744073709551615"}}}}
        record: ["d.x[2]", d.big_mod, d.ubig_mod, d.clock]
        simulation: {{duration: 1 s, output_step: 0.1 s}}
        """).run()
    assert run.complete, run.message
    assert sorted(k for k in run.series if k.startswith("d.")) == ["d.big_mod", "d.clock", "d.ubig_mod", "d.x[2]"]
    assert run.series["d.big_mod"][-1] == 9007199254740993 % 1000003
    assert run.series["d.ubig_mod"][-1] == 18446744073709551615 % 1000003
    np.testing.assert_allclose(run.series["d.clock"], run.series["time"] + 0.5, atol=1e-12)
    np.testing.assert_allclose(run.series["d.x[2]"], np.exp(-2 * run.series["time"]), rtol=1e-4)


@pytest.mark.parametrize("parameters, message", [
    ("{rates: [-1, 2, 3]}", "fmus.d.parameters.rates: -1 1/s is outside the variable's range [0, 100] 1/s"),
    ("{big: 9223372036854775808}", "fmus.d.parameters.big: 9223372036854775808 is out of the range of an Int64"),
    ("{ubig: -1}", "fmus.d.parameters.ubig: -1 is out of the range of an UInt64"),
])
def test_values_outside_a_variables_range_are_refused(tmp_path, decay3_fmu, parameters, message):
    from conftest import run_cli
    path = tmp_path / "range.yaml"
    path.write_text("name: range\n" + MECHANISM_YAML + f"fmus:\n  d: {{path: {decay3_fmu}, parameters: {parameters}}}\n"
                    "drive: {type: constant-speed, speed: 10 rad/s}\nsimulation: {duration: 1 s}\n")
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2 and message in proc.stderr and len(proc.stderr.splitlines()) == 1, proc.stderr


def test_an_fmu_with_scheduled_execution_only_is_named_so(tmp_path, decay3_fmu):
    from conftest import patched_fmu, run_cli
    fmu = patched_fmu(decay3_fmu, tmp_path / "Scheduled.fmu",
                      b'<ModelExchange modelIdentifier="decay3" canGetAndSetFMUState="false" needsCompletedIntegratorStep="false"/>',
                      b'<ScheduledExecution modelIdentifier="decay3"/>')
    path = tmp_path / "scheduled.yaml"
    path.write_text("name: scheduled\n" + MECHANISM_YAML + f"fmus:\n  d: {{path: {fmu}}}\n"
                    "drive: {type: constant-speed, speed: 10 rad/s}\nsimulation: {duration: 1 s}\n")
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"))
    assert proc.returncode == 2 and "only FMI 3 Scheduled Execution" in proc.stderr, proc.stderr
