"""Probes of the energy books' bound (issue 34: a correct run reported incomplete is wrong too): runs whose
power jumps between samples (a sliding joint's Coulomb friction reversing, a stroke profile turning with
the slider, an FMU event between samples), each checked to converge with the output step, so that the
residual is the samples' quadrature and not the run's; and the quadrature estimate on an odd number of
intervals seeing both end intervals."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cosim
from cosim.results.energy import jump_error, jump_intervals, quadrature_error, simpson

TABLE_2_1 = """\
mechanism:
  type: {kind}
  crank:  {{length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}}
  rod:    {{length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}}
  slider: {{mass: 1 kg}}
  gravity: [-9.81, 0, 0]
{extra}
drive: {{type: torque, stall_torque: 5 N*m, no_load_speed: 40 rad/s, initial_speed: 20 rad/s}}
"""


def _run(tmp_path: Path, name: str, step: str, rtol: float, kind="slider-crank", extra=""):
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\n" + TABLE_2_1.format(kind=kind, extra=extra)
                    + f"simulation: {{duration: 3 s, output_step: {step}, rtol: {rtol}}}\n")
    return cosim.load(path).run()


OFFSET_FRICTION = """\
  geometry: {offset: 20 mm}
spring: {stiffness: 1250 N/m, preload: auto}
friction: {static: 0.3, dynamic: 0.25, pin_radius: 10 mm}"""
LINEAR_PROFILE = "load: {type: profile, shape: linear, amplitude: 50 N}"


@pytest.mark.parametrize("kind,extra", [("offset-slider-crank", OFFSET_FRICTION), ("slider-crank", LINEAR_PROFILE)],
                         ids=["offset-friction", "linear-profile"])
def test_a_power_jump_between_samples_is_in_the_bound_and_converges(tmp_path, kind, extra):
    """The offset slider-crank with Coulomb friction (its slider's reversal makes every joint's friction
    power jump) and the linear stroke profile were reported incomplete (1.6e-5 > 7.9e-6 at 1 ms; 1.5e-6 >
    7.5e-7 at 0.25 ms and rtol 1e-11). The residual falls with the output step and not with rtol: the
    samples' quadrature, so the run is right and the bound must hold it."""
    coarse = _run(tmp_path, "coarse", "1 ms", 1e-8, kind, extra)
    fine = _run(tmp_path, "fine", "0.25 ms", 1e-11, kind, extra)
    for run in (coarse, fine):
        assert run.complete, run.message
        assert run.energy["balance_residual"] <= run.energy["balance_bound"]
        assert run.energy["bound_terms"]["friction_reversals"] > 0.0
    assert fine.energy["balance_residual"] < 0.5 * coarse.energy["balance_residual"]
    # the metrics of both agree (the window starts on a sample: within one output step of each other)
    assert fine.metrics["torque_rms"] == pytest.approx(coarse.metrics["torque_rms"], rel=2e-3)


def test_a_frictionless_run_without_events_gets_no_jump_term(tmp_path):
    run = _run(tmp_path, "plain", "1 ms", 1e-8)
    assert run.complete and run.energy["bound_terms"]["friction_reversals"] == 0.0


def test_jump_intervals_flag_reversals_and_events_inside_intervals_only():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    v = np.array([1.0, 0.5, -0.5, -1.0, -2.0])
    assert jump_intervals(t, [v], np.zeros(0)).tolist() == [False, True, False, False]
    # an event at 2.5 s falls inside [2, 3]; one on the sample at 3 s is split by the quadrature already
    assert jump_intervals(t, [], np.array([2.5, 3.0, 9.0])).tolist() == [False, False, True, False]


def test_a_step_inside_a_flagged_interval_is_bounded():
    """Simpson over a unit step between samples errs by up to 2/3 h; the jump term h |dP| covers it
    wherever the step falls, where Richardson's |S_h - S_2h| does not."""
    h = 0.01
    t = np.arange(0.0, 1.0 + h / 2, h)
    worst_ratio = 0.0
    for x in np.linspace(0.3005, 0.3195, 20):  # never on a sample
        p = (t > x).astype(float)
        error = abs(simpson(t, p) - (1.0 - x))
        flagged = (t[:-1] < x) & (t[1:] > x)
        assert error <= jump_error(t, p, flagged) + quadrature_error(t, p)
        worst_ratio = max(worst_ratio, error / quadrature_error(t, p) if quadrature_error(t, p) else np.inf)
    assert worst_ratio > 1.0  # Richardson alone misses some positions


def test_richardson_sees_the_last_interval_of_an_odd_count():
    """With an odd number of intervals the coarse sum kept the last interval at the fine spacing, so a kink
    there was in neither difference; the estimate now takes the larger of both parities."""
    t = np.linspace(0.0, 1.0, 10)  # 9 intervals
    kink = 0.5 * (t[-2] + t[-1])
    p = np.abs(t - kink)
    error = abs(simpson(t, p) - (kink ** 2 + (1 - kink) ** 2) / 2)
    assert error <= quadrature_error(t, p)


def test_an_event_between_samples_is_in_the_bound(tmp_path, relay_fmu):
    """A relay ME FMU's hysteresis force on the slider jumps at its events, which fall between the samples:
    at 0.25 ms the run was reported incomplete (1.4e-4 > 1.6e-5); at 1 ms it is 1.1e-3, at 0.0625 ms 6.1e-5
    (the jumps' quadrature, O(h))."""
    extra = (f"fmus: {{relay: {{path: {relay_fmu}, parameters: {{upper: 160 mm, lower: 140 mm}}}}}}\n"
             "connections:\n  - [mechanism.slider_position, relay.u]\n  - [relay.force, mechanism.slider_force]")
    run = _run(tmp_path, "relay", "0.25 ms", 1e-8, extra=extra)
    assert run.complete, run.message
    assert run.info["events"]["relay"]["count"] > 10
    assert run.energy["bonds"]["slider_force"]["power_peak_in"] > 0.0
    assert run.energy["bound_terms"]["friction_reversals"] > 0.0
    assert run.energy["balance_residual"] <= run.energy["balance_bound"]


def test_a_prescribed_run_with_friction_keeps_a_tight_bound():
    """Under a prescribed motion the net power is the stores' smooth rate of change: the jump term is
    O(h^3) there, and the bound stays near the round-off (it was 1e-12 before the term)."""
    run = cosim.load(Path(__file__).resolve().parents[1] / "scenarios" / "chapter3" / "table-3.4-slider-crank.yaml").run("d-resonance")
    e = run.energy
    assert run.complete and e["balance_residual"] <= 1e-12
    assert e["bound_terms"]["friction_reversals"] < 1e-8
