"""The saving explained (issue 38 items 4 and 5): the table of each sink, conventional against
resonance, whose differences add up to the saving in drive work, checked against an independent
computation from the recorded series; and the report's energy-flow diagrams and power plots."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import cosim
from cosim.results.energy import pairs, saving_check, saving_table

ROOT = Path(__file__).resolve().parents[1]
CH3 = ROOT / "scenarios" / "chapter3"


def _work(run, power) -> float:
    """int power dt over the run's window by the trapezoid (not the books' Simpson) [J]."""
    sl = slice(run.window.start, run.window.stop + 1)
    return float(np.trapezoid(power[sl], run.series["time"][sl]))


def test_table_3_1_saving_is_zero_without_losses():
    """Table 3.1 at zero losses: neither setup does net work over a revolution, so the saving is ~0, and
    the table has no sink (nothing dissipated, no load, no bond); the stores come back."""
    s = cosim.load(CH3 / "table-3.1-slider-crank.yaml")
    conventional, resonance = s.run("conventional"), s.run("resonance")
    rows = saving_table(conventional, resonance)
    check = saving_check(rows)
    throughput = conventional.energy["throughput"]
    assert abs(check["drive_saving"]) <= 1e-9 * throughput
    assert [r.term for r in rows if r.group == "sink"] == ["load_work"] and rows[0].conventional == 0.0
    assert all(abs(r.saving) <= 1e-9 * throughput for r in rows if r.group == "store")
    # independently, the drive's work torque x speed over the window: zero for both
    for run in (conventional, resonance):
        assert abs(_work(run, run.series["torque"] * run.series["crank_speed"])) <= 1e-9 * throughput


def test_table_3_4_saving_adds_up_and_matches_the_series():
    """Table 3.4 d (joint friction and slider damping): the sinks' savings plus the stores' and the residual's
    add up to the saving in drive work to round-off; the resonance saves in friction (smaller joint forces),
    not in damping (the same slider motion); and the saving agrees with the trapezoid of the recorded drive
    power (torque x speed) and of the losses (power_loss: friction and damping) to the quadrature's size."""
    s = cosim.load(CH3 / "table-3.4-slider-crank.yaml")
    conventional, resonance = s.run("d-conventional"), s.run("d-resonance")
    rows = saving_table(conventional, resonance)
    by = {r.term: r for r in rows}
    check = saving_check(rows)
    assert abs(check["miss"]) <= 1e-12 * conventional.energy["throughput"]
    assert by["residual"].conventional == conventional.energy["residual"]
    assert by["drive_work"].saving == conventional.energy["drive_work"] - resonance.energy["drive_work"]
    assert by["drive_work"].saving > 0.3  # J per revolution, about a third of the conventional's 3.04 J
    assert by["dissipated damping"].saving == pytest.approx(0.0, abs=1e-9)
    friction = sum(r.saving for r in rows if r.term.startswith("dissipated friction_"))
    assert friction == pytest.approx(by["drive_work"].saving, rel=1e-9)
    # independent: the trapezoid of the recorded series (output step 1/360 rev: a relative 1e-4 of the work)
    drive = [_work(r, r.series["torque"] * r.series["crank_speed"]) for r in (conventional, resonance)]
    losses = [_work(r, r.series["power_loss"]) for r in (conventional, resonance)]
    assert drive[0] - drive[1] == pytest.approx(check["drive_saving"], rel=1e-3)
    assert losses[0] - losses[1] == pytest.approx(check["explained"], rel=1e-3)
    assert drive[0] - drive[1] == pytest.approx(losses[0] - losses[1], rel=1e-3)


def test_pairs_and_a_run_without_books():
    assert pairs(["conventional", "resonance", "b-conventional", "b-resonance", "x-conventional"]) == [
        ("conventional", "resonance"), ("b-conventional", "b-resonance")]
    assert pairs(["conventional-punching", "resonance-punching"]) == [("conventional-punching", "resonance-punching")]
    assert pairs(["1bar-conventional", "1bar-spring", "0bar-conventional"]) == [("1bar-conventional", "1bar-spring")]
    with pytest.raises(ValueError, match="without energy books"):
        saving_table({"metrics": {}}, {"metrics": {}})


def test_the_report_shows_the_saving_explained_with_figures_that_decode(tmp_path, scenario_output):
    """`cosim report` of Tables 3.1 and 3.4: per conventional/resonance pair a folded energy section, its table
    the books' (the residual row shown) and its figure (Sankey diagrams, power through each flow) decoding;
    report.md the same."""
    import json
    import re

    import matplotlib.image

    from cosim.report.html import build_report
    folders = [scenario_output(f"chapter3/table-{t}-slider-crank.yaml") for t in ("3.1", "3.4")]
    build_report(folders, tmp_path / "report")
    page = (tmp_path / "report" / "index.html").read_text()
    md = (tmp_path / "report" / "report.md").read_text()
    names = ["table-3.1-slider-crank-energy-conventional.png"] + [
        f"table-3.4-slider-crank-energy-{p}-conventional.png" for p in "abcd"]
    for name in names:
        assert f'src="{name}"' in page and f"({name})" in md
        image = matplotlib.image.imread(tmp_path / "report" / name)
        assert image.shape[0] > 300 and image.shape[1] > 600
    assert page.count("<b>Energy</b>: the saving in drive work explained") == 2  # one per run section, folded
    summary = json.loads((folders[1] / "summary.json").read_text())
    rows = saving_table(summary["variants"]["d-conventional"], summary["variants"]["d-resonance"])
    saving = next(r for r in rows if r.term == "drive_work").saving
    assert f"the drive saves {saving:.6g} J per revolution" in page and "the drive saves 0 (&lt; " in page
    line = re.search(r"\| balance residual \| residual \| ([^|]+) \|", md)
    assert line is not None


def test_the_power_profile_is_the_recorded_power_at_recorded_samples():
    """The books' power_profile (the power plot's data): about 181 of the window's recorded samples, its first
    and last and each flow's largest and least among them, each flow's value there the recorded one to 5
    significant digits (drive: torque x speed; friction and damping together: power_loss)."""
    R = 5e-5  # 5 significant digits: half a unit of the fifth, relative
    run = cosim.load(CH3 / "table-3.4-slider-crank.yaml").run("d-conventional")
    profile = run.energy["power_profile"]
    sl = slice(run.window.start, run.window.stop + 1)
    t = run.series["time"][sl] - run.series["time"][run.window.start]
    assert len(profile["time"]) <= 181 + 2 * len(profile["power"])
    assert profile["time"][0] == 0.0 and profile["time"][-1] == pytest.approx(t[-1], rel=R)
    at = np.searchsorted(t, np.asarray(profile["time"]) * (1 - R))  # the recorded sample each is, rounded
    assert np.allclose(t[at], profile["time"], rtol=R, atol=0)
    drive = (run.series["torque"] * run.series["crank_speed"])[sl]
    assert np.allclose(profile["power"]["drive"], drive[at], rtol=R, atol=1e-9 * np.max(np.abs(drive)))
    assert max(profile["power"]["drive"]) == pytest.approx(np.max(drive), rel=R)  # the peak kept
    losses = sum(np.asarray(v) for k, v in profile["power"].items() if k not in ("drive", "load"))
    assert np.allclose(losses, run.series["power_loss"][sl][at], rtol=R, atol=1e-9)


def test_an_fmu_on_the_crank_is_the_drive():
    """A servo or VFD motor FMU drives the crank through the bond crank_torque: its work into the mechanism is a
    drive row (the bond's work negated), so the saving is the drive's, never '0 saved' because the mechanism's
    own drive term is 0."""
    def books(drive, crank, slider):
        return {"drive_work": drive, "dissipated": {}, "load_work": 0.0, "kinetic_energy_change": {},
                "potential_energy_change": {}, "residual": drive - crank - slider,
                "bonds": {"crank_torque": {"work": crank}, "slider_force": {"work": slider}}}
    rows = saving_table(books(0.0, -25.0, 24.9), books(0.0, -24.0, 23.95))
    by = {r.term: r for r in rows}
    assert by["crank_torque in (FMU drive)"].group == "drive" and by["crank_torque in (FMU drive)"].saving == 1.0
    assert "bond crank_torque" not in by and by["bond slider_force"].group == "sink"
    check = saving_check(rows)
    assert check["drive_saving"] == 1.0 and check["explained"] == pytest.approx(0.95)
    assert check["miss"] == pytest.approx(0.0, abs=1e-14)


def test_a_saving_within_the_residuals_is_said_to_be_unresolved():
    from cosim.report.energy_plots import _check_line
    def books(drive, residual):
        return {"drive_work": drive, "dissipated": {"friction_A": drive - residual}, "load_work": 0.0, "bonds": {},
                "kinetic_energy_change": {}, "potential_energy_change": {}, "residual": residual}
    small = saving_table(books(10.0, 0.01), books(9.995, -0.01))
    assert "these books do not resolve it" in _check_line("c", "r", small, 100.0)
    large = saving_table(books(10.0, 0.01), books(8.0, -0.01))
    assert "resolve" not in _check_line("c", "r", large, 100.0) and "the sinks explain it only" not in _check_line(
        "c", "r", large, 100.0)
    shared = saving_table(books(10.0, 0.05), books(9.9, -0.01))  # residuals 0.06 J of a 0.1 J saving
    assert "The balance residuals are 60% of the saving" in _check_line("c", "r", shared, 100.0)


def test_a_motor_s_rows_add_up_to_its_electrical_saving():
    """A prescribed motion's DC motor (motor:): its electrical work, shaft work, drag, copper and refused rows, whose
    savings add up to the electrical work's (the Chapter 4 prototype: the same load, the supply refuses more of
    the resonance setup's returned power)."""
    s = cosim.load(ROOT / "scenarios" / "chapter4" / "prototype-slider-crank.yaml")
    conventional, resonance = s.run("conventional"), s.run("resonance")
    rows = saving_table(conventional, resonance)
    motor = {r.term: r for r in rows if r.group == "motor"}
    assert set(motor) == {f"motor {k}" for k in ("shaft_work", "drag_loss", "copper_loss", "refused", "residual",
                                                 "electrical_work")}
    assert motor["motor electrical_work"].conventional == conventional.energy["motor"]["electrical_work"]
    check = saving_check(rows)
    assert abs(check["electrical_miss"]) <= 1e-12 * abs(motor["motor electrical_work"].conventional)
    assert check["electrical_saving"] == motor["motor electrical_work"].saving
