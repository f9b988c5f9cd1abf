"""Where the coupling of a Co-Simulation FMU is judged converged (issue 34, item 5).

The hand-written CS DC motor (L_a = 0: the current is algebraic in the speed, I_a = (E_s - K_phi w) / R_a)
drives the Table 2.1 slider-crank from rest. At the stall the torque is 382 N m and the crank's
mechanical time constant J R_a / K_phi^2 is about 0.1 ms (J = 1.25e-3 kg m^2 at dead centre): a first
communication step of 0.1 ms with the stall torque held overshoots the no-load speed (30.2 rad/s) and the
crank reaches 46 rad/s where the Model Exchange motor, the reference here, gives 26 rad/s at 0.2 ms. The
master now begins the step at its floor (step / 2^10) and lets step doubling lengthen it. The verdict
rests on the samples the metrics use (the last full revolution); a defect above the tolerance before them
is a warning with its time and size.
"""

import textwrap

import numpy as np
import pytest

import cosim
from conftest import MECHANISM_YAML, ROOT, run_cli
from cosim.engine.clock import coupling_verdict
from cosim.results.metrics import Window

SCENARIO = "name: cs-start\n" + MECHANISM_YAML.replace("{", "{{").replace("}", "}}") + textwrap.dedent("""\
    fmus:
      motor: {{path: {fmu}{extra}}}
    connections:
      - [mechanism.crank_speed, motor.w]
      - [motor.tau, mechanism.crank_torque]
    drive: {{type: torque, initial_speed: 0 rad/s}}
    simulation: {{duration: {duration}{simulation}}}
    """)
ME_MOTOR = ROOT / "fmus/DCShuntMotor.fmu"


def write(tmp_path, fmu, extra="", duration="0.3 s", simulation="", name="s.yaml"):
    path = tmp_path / name
    path.write_text(SCENARIO.format(fmu=fmu, extra=extra, duration=duration, simulation=simulation))
    return path


def pair(tmp_path, cs_motor_fmu, step="0.1 ms", me_complete=True, **kw):
    """The CS motor at `step` and the Model Exchange motor on the same scenario."""
    cs = cosim.load(write(tmp_path, cs_motor_fmu, f", step: {step}", name="cs.yaml", **kw)).run()
    me = cosim.load(write(tmp_path, ME_MOTOR, name="me.yaml", **kw)).run()
    assert me.complete == me_complete, me.message
    return cs, me


def test_the_issue_run_includes_the_start_up_and_says_so(tmp_path, cs_motor_fmu):
    """0.3 s is 1.4 revolutions: the last full revolution is the first, t = 0-0.209 s, so the stall start is
    inside the metrics' window (the issue took it to be outside). The run is incomplete and says where (the
    first sample interval, the start-up), how large, what the step control did (its halvings, the smallest
    step, the floor) and what helps: a longer duration (test below)."""
    cs, me = pair(tmp_path, cs_motor_fmu, me_complete=False)
    # the ME run's energy books cannot balance either: its 1 ms output step misses the stall start's transient
    assert me.message.startswith("energy balance residual") and "between t = 0 and 0.001 s" in me.message
    assert "which begins at the run start: give a longer simulation.duration" in me.message
    assert cs.window.start_time == 0.0 and cs.window.end_time == pytest.approx(0.209)
    assert not cs.complete
    c = cs.info["communication"]
    assert c["largest_coupling_defect"] > c["tolerance"] and c["largest_coupling_defect_time"] < 1e-3
    assert c["step_floor"] == pytest.approx(1e-4 / 2 ** 10) and c["smallest_step"] >= c["step_floor"]
    message = cs.message
    assert "not converged over the last revolution (t = 0-0.209 s, which begins at the run start)" in message
    assert ("exceeds the tolerance 0.001 between t = 0 and 0.001 s (1 of the 210 sample intervals that end at its "
            "samples)") in message
    assert f"at most {c['largest_coupling_defect']:.3g} between t = 0 and 0.001 s" in message
    assert f"after {c['halvings']} halvings" in message and "the floor is 9.77e-08 s" in message
    assert c["largest_coupling_defect_at_floor"] > c["tolerance"]  # at 9.77e-08 s: 1.5e-3
    assert (f"where the defect still reached {c['largest_coupling_defect_at_floor']:.3g}: halving cannot bring it "
            "below the tolerance") in message
    assert "give a longer simulation.duration, so that the last revolution leaves the start-up, or" in message


def test_the_first_step_at_the_floor_keeps_the_start_up_on_the_reference(tmp_path, cs_motor_fmu):
    """The first communication step is blind (one point: its outputs are predicted constant, its defect is
    known only after the continuous part has used them). At the full 0.1 ms the held stall torque drove the
    crank to 45.6 rad/s (19.5 rad/s above the Model Exchange motor at 0.2 ms) and left its angle 4.3e-3 rad
    ahead for good (nothing restores an angle). Starting at the floor and doubling, the angle stays within
    1e-4 rad of the reference, the speed within 0.1 rad/s while it rises from rest and within 5e-3 rad/s
    after the first millisecond (the steady running's coupling error: the speed held over 0.1 ms)."""
    cs, me = pair(tmp_path, cs_motor_fmu, simulation=", output_step: 0.1 ms")
    t = me.series["time"]
    assert np.array_equal(cs.series["time"], t)
    assert np.max(np.abs(cs.series["crank_angle"] - me.series["crank_angle"])) < 1e-4
    error = np.abs(cs.series["crank_speed"] - me.series["crank_speed"])
    assert np.max(error[t <= 1e-3]) < 0.1 and np.max(error[t > 1e-3]) < 5e-3
    assert cs.info["communication"]["smallest_step"] == pytest.approx(1e-4 / 2 ** 10)


def test_a_start_up_defect_inside_the_window_is_not_excused(tmp_path, cs_motor_fmu):
    """Why the start-up's defect counts when the window holds it: there the samples are off. With samples
    every 0.1 ms, those of the first millisecond lie in the transient and their speed is more than 10x further
    from the Model Exchange motor's than the steady running's (0.03-0.05 against 2e-3 rad/s), and the peak
    power, reached there (2.7 kW at the stall's end), is off by 0.4 %, beyond the tolerance the defect is held
    to. A rule that excused the start-up would report those numbers complete."""
    cs, me = pair(tmp_path, cs_motor_fmu, simulation=", output_step: 0.1 ms")
    t = me.series["time"]
    error = np.abs(cs.series["crank_speed"] - me.series["crank_speed"])
    assert not cs.complete and "which begins at the run start" in cs.message
    assert np.min(error[1:6]) > 10 * np.max(error[t > 2e-3])
    assert t[np.argmax(me.series["power"])] < 1e-3
    tolerance = cs.info["communication"]["tolerance"]
    assert abs(cs.metrics["power_peak"] / me.metrics["power_peak"] - 1) > tolerance


def test_a_longer_run_leaves_the_start_up_complete_with_a_warning(tmp_path, cs_motor_fmu):
    """0.6 s: the last revolution (t = 0.209-0.417 s) is past the start-up, its defects are within the
    tolerance, the run is complete, and the start-up's defect is said (communication.warning, and on the
    command line even with -q) with its time and size. The metrics are the Model Exchange motor's to the
    coupling's own error (the speed held over the 0.1 ms step: 1e-4 rad/s in the speed, 2e-4 in the RMS
    torque), the start-up's angle offset forgotten as the motor's damping forgets its speed error."""
    cs, me = pair(tmp_path, cs_motor_fmu, duration="0.6 s")
    assert cs.complete, cs.message
    assert cs.window.start_time == pytest.approx(0.209)
    c = cs.info["communication"]
    assert c["largest_coupling_defect"] > c["tolerance"]
    warning = c["warning"]
    assert f"reached {c['largest_coupling_defect']:.3g} (tolerance 0.001) at t = " in warning
    assert "before the last revolution (t = 0.209-0.417 s) that the metrics use" in warning
    a, b = me.metrics, cs.metrics
    for key in ("speed_min", "speed_max", "speed_mean"):
        assert b[key] == pytest.approx(a[key], abs=1e-4)
    assert b["torque_rms"] == pytest.approx(a["torque_rms"], rel=5e-4)
    proc = run_cli("run", str(write(tmp_path, cs_motor_fmu, ", step: 0.1 ms", duration="0.6 s", name="q.yaml")),
                   "--out", str(tmp_path / "out"), "-q")
    assert proc.returncode == 0, proc.stderr
    assert "cosim: warning:" in proc.stderr and "coupling defect reached" in proc.stderr


def test_a_defect_inside_the_last_revolution_is_still_incomplete(tmp_path, cs_motor_fmu):
    """The genuinely unconverged run: a 0.5 ms step is beyond the explicit coupling's stability limit against
    the crank's inertia, and the defect stays above the tolerance in the last revolution itself, far from the
    start-up: incomplete, the interval named inside the window, the step the remedy."""
    cs = cosim.load(write(tmp_path, cs_motor_fmu, ", step: 0.5 ms", duration="0.6 s")).run()
    assert not cs.complete
    w = cs.window
    assert w.start_time > 0.2
    assert f"not converged over the last revolution (t = {w.start_time:.6g}-{w.end_time:.6g} s)" in cs.message
    assert "start" not in cs.message
    assert "give the FMU a smaller communication step (fmus.<name>.step, now 0.0005 s)" in cs.message
    for span in cs.message.split("between t = ")[1:]:  # where it exceeds the tolerance, and its largest
        t0, t1 = (float(x) for x in span.split(" s")[0].split(" and "))
        assert w.start_time - 1e-3 <= t0 < t1 <= w.end_time


COMMUNICATION = {"tolerance": 1e-3, "step": 1e-4, "halvings": 7, "smallest_step": 1e-6, "step_floor": 1e-7,
                 "largest_coupling_defect": 0.5, "largest_coupling_defect_time": 0.0002,
                 "largest_coupling_defect_step": 1e-4, "largest_coupling_defect_at_floor": 0.0}


@pytest.mark.parametrize("where, verdict", [(1, "incomplete"), (4, "warning"), (None, "clean")])
def test_the_verdict_rests_on_the_window(where, verdict):
    """coupling_verdict on a run of 10 samples whose window is samples 5-9: a defect in the window's sample
    intervals makes the run incomplete; one before it is a warning; none, neither."""
    time = np.linspace(0.0, 0.009, 10)
    window = Window(5, 9, 0.005, 0.009, 0.0, 2 * np.pi, True)
    defect = np.full(10, 1e-5)
    communication = dict(COMMUNICATION)
    if where is None:
        communication["largest_coupling_defect"] = 1e-5
    else:
        defect[where if verdict == "warning" else 5 + where] = 0.5
    why, warning = coupling_verdict(defect, time, window, communication)
    if verdict == "incomplete":
        assert warning is None
        assert "exceeds the tolerance 0.001 between t = 0.005 and 0.006 s (1 of the 5 sample intervals" in why
        assert "at most 0.5 between t = 0.005 and 0.006 s" in why and "begins at the run start" not in why
        assert "after 7 halvings of the communication step over the run, down to 1e-06 s (the floor is 1e-07 s)" in why
    elif verdict == "warning":
        assert why is None and "at t = 0.0002 s" in warning and "where it is at most 1e-05" in warning
    else:
        assert why is None and warning is None
