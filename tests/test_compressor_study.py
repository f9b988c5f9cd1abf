"""Section 5.1 compressor study: committed scenarios against the published values and the hand-off."""

import csv

import cosim
import textwrap

import numpy as np
import pytest

from conftest import ROOT, SCENARIOS, run_cli
from cosim.analysis.sweep import SweepSetup, parse_values, run_points
from cosim.analysis.tune import tune
from cosim.scenario import load_scenario

BAR = 1e5
P_AMB = 1.013e5


def test_fig_5_3_pressure_and_piston_force_are_one_check(run_scenario):
    """Fig. 5.3a's maximum cylinder pressure and Fig. 5.3b's peak piston force are one quantity:
    F = (p - p_amb) A with the 60 mm bore (the published value is checked in tests/test_published.py)."""
    from test_published import check_verdicts
    check_verdicts("compressor/fig-5.3-pressure-build-up.yaml")
    m = run_scenario("compressor/fig-5.3-pressure-build-up.yaml")["variants"]["base"]["metrics"]
    assert m["cylinder_gauge_pressure_max"] == pytest.approx(m["cylinder_pressure_max"] - P_AMB, rel=1e-12)
    assert m["piston_force_peak"] == pytest.approx(m["cylinder_gauge_pressure_max"] * np.pi / 4 * 0.06 ** 2, rel=1e-9)


def test_table_5_1_dead_volume_cannot_reach_the_published_pressure(tmp_path):
    """With the 0.62 L dead volume of Table 5.1 the cylinder stays below 1.013 (0.903/0.62)^1.4 = 1.71 bar
    absolute: the table value is inconsistent with Fig. 5.3, so the scenarios use 62 cm^3."""
    text = (SCENARIOS / "compressor/fig-5.3-pressure-build-up.yaml").read_text()
    text = text.replace("V_dead: 62 cm^3", "V_dead: 0.62 L").replace("duration: 4 s", "duration: 0.3 s")
    path = tmp_path / "dead.yaml"
    path.write_text(text.replace("path: fmus/", f"path: {ROOT}/fmus/"))
    out = tmp_path / "out"
    assert run_cli("run", str(path), "--out", str(out), "-q").returncode == 0
    import json
    m = json.loads((out / "summary.json").read_text())["variants"]["base"]["metrics"]
    swept = np.pi / 4 * 0.06 ** 2 * 0.1
    assert m["cylinder_pressure_max"] < P_AMB * ((0.62e-3 + swept) / 0.62e-3) ** 1.4 * 1.001
    assert m["cylinder_pressure_max"] < 1.75 * BAR


def read_spline(path):
    rows = [r for r in csv.reader(line for line in path.read_text().splitlines() if not line.startswith("#"))][1:]
    return np.array(rows, dtype=float).T


def test_committed_force_splines_are_what_the_fmu_gives(tmp_path):
    out = tmp_path / "splines"
    proc = run_cli("force-spline", str(SCENARIOS / "compressor/force-splines.yaml"), "--out", str(out),
                   "--variant", "relief-5bar", "-q")
    assert proc.returncode == 0, proc.stderr
    new = read_spline(out / "relief-5bar.csv")
    old = read_spline(SCENARIOS / "compressor/splines/relief-5bar.csv")
    # an adaptive solve reproduces to its tolerance, not to the last bit, on another CPU and libm: the
    # angles exactly, the forces to 100 times the scenario's rtol (1e-8) of their range (the committed
    # file came from an Intel machine; on an AMD EPYC the largest difference is 7.7e-5 N of 1550 N)
    np.testing.assert_array_equal(new[0], old[0])
    rtol = load_scenario(SCENARIOS / "compressor/force-splines.yaml").variants[0].spec.simulation.rtol
    np.testing.assert_allclose(new[1], old[1], rtol=0, atol=100 * rtol * np.abs(old[1]).max())
    # the peak grows with the relief setting (gauge pressure times piston area plus the valve drop)
    peaks = {p: -read_spline(SCENARIOS / f"compressor/splines/relief-{p}bar.csv")[1].min() for p in ("2.5", "5", "7.5", "10")}
    area = np.pi / 4 * 0.06 ** 2
    for p, peak in peaks.items():
        assert peak < (float(p) + 1.0) * BAR * area
        if p != "10":  # at 10 bar the cylinder never reaches the pre-charged tank: a gas spring
            assert float(p) * BAR * area < peak
    assert "WARNING" in (SCENARIOS / "compressor/splines/relief-10bar.csv").read_text()


def test_spline_driven_mechanism_equals_the_coupled_one(run_scenario):
    v = run_scenario("compressor/spline-vs-coupled.yaml")["variants"]
    for metric in ("torque_peak", "torque_rms", "work_per_cycle", "joint_A_peak", "joint_B_rms"):
        assert v["spline"]["metrics"][metric] == pytest.approx(v["coupled"]["metrics"][metric], rel=5e-3), metric


def test_fig_5_4_resonance_and_fig_5_6_power():
    """Fig. 5.4: the slider-crank's resonance lies below the Eq. 2.3 estimate sqrt(k / m) = 87.0 rad/s (two
    6.25 kN/m springs, M = 1.5 kg) and the springs cut the torque and the peak power (Fig. 5.6) there;
    the published values and their verdicts are in the scenario's published section."""
    setup = SweepSetup(SCENARIOS / "compressor/fig-5.4-5.6-torque-speed.yaml")
    r = tune(setup, "resonance", "drive.speed", ("40 rad/s", "120 rad/s"))
    assert r["estimate"] == pytest.approx(np.sqrt(12500 / 1.65), rel=1e-9)
    assert 0.9 * r["estimate"] < r["optimum"] < r["estimate"]
    points = setup.points({"drive.speed": [r["optimum"]]})
    res = {p.point.variant: p.metrics for p in run_points(setup, points, workers=1, progress=False)}
    assert res["resonance"]["torque_rms"] < 0.25 * res["conventional"]["torque_rms"]
    assert res["resonance"]["power_peak"] < 0.3 * res["conventional"]["power_peak"]


@pytest.mark.parametrize("pressure", ["2.5", "5", "7.5", "10"])
def test_fig_5_7_air_acts_as_a_spring(pressure):
    """Both setups have a torque minimum under load; the springless one through the air's stiffness. At its own
    resonant speed each needs about the same RMS torque (Section 5.1.2: 'no significant difference')."""
    setup = SweepSetup(SCENARIOS / "compressor/fig-5.7-loaded.yaml")
    conv = tune(setup, f"{pressure}bar-conventional", "drive.speed", ("20 rad/s", "200 rad/s"))
    res = tune(setup, f"{pressure}bar-resonance", "drive.speed", ("20 rad/s", "200 rad/s"))
    assert 20 < conv["optimum"] < res["optimum"] < 200  # the springs shift the resonance up
    assert conv["value"] == pytest.approx(res["value"], rel=0.1)
    scan = run_points(setup, setup.points({"drive.speed": [conv["optimum"] * 0.6, conv["optimum"] * 1.4]},
                                          [f"{pressure}bar-conventional"]), workers=1, progress=False)
    assert all(p.metrics["torque_rms"] > conv["value"] for p in scan)  # a real minimum, not a bound


def test_vfd_ramp_shows_the_resonance_region_in_the_rod_force(scenario_output):
    """Section 5.1.3 / Table 5.3 trends: on the induction-motor speed ramp the spring setup's peak-to-peak
    connecting-rod force has a minimum near its natural frequency (sqrt(2500 / 4.05) = 24.8 rad/s, shifted
    by the slider-crank), where it is clearly below the springless setup's (Table 5.3: 6-21 % lower)."""
    from conftest import run_committed
    from cosim.results.series import per_revolution
    maps = {}
    for variant, run in run_committed("compressor/section-5.1.3-vfd-ramp.yaml")[1].items():
        maps[variant] = per_revolution(run.series, "rod_force", np.ptp)
        assert maps[variant][0][-1] > 45  # the ramp swept through the resonance
    speed, pp = maps["resonance"]
    best = int(np.argmin(pp))
    assert 0 < best < len(pp) - 1 and 22 < speed[best] < 30
    conventional_there = np.interp(speed[best], *maps["conventional"])
    assert pp[best] < 0.92 * conventional_there


MIN_ROWS = 5


def check_study_verdicts(rows, relative: str) -> None:
    """The quantities the study computes for a scenario get the verdicts their evidence supports."""
    name = relative.split("/")[-1].removesuffix(".yaml")
    mine = [r for r in rows if r.source == name]
    assert mine, relative
    wrong = [f"{r.variant} {r.metric}: {r.verdict} vs {r.expect}" for r in mine if not r.consistent]
    assert not wrong, wrong
    assert all(r.explanation != "UNEXPLAINED" for r in mine)
    from test_published import check_fits
    check_fits(mine)


def test_study_report_is_complete(tmp_path):
    """`cosim study compressor` writes the Markdown report; every figure it names exists."""
    import re
    from cosim.report.studies import study_builder
    study = study_builder("compressor")(tmp_path / "report", progress=False)
    text = (tmp_path / "report" / "README.md").read_text()
    for relative in ("compressor/table-5.3-no-valves.yaml", "compressor/table-5.3-valves.yaml"):
        check_study_verdicts(study.rows, relative)
    table_5_3 = [r for r in study.rows if r.source.startswith("table-5.3-")]
    assert len(table_5_3) == 9  # the study's: 4 resonance speeds, 4 decreases and the text's 1.53 %
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    assert len(images) == 4 + 1  # and the energy figure of Section 5.1.3
    for image in images:
        assert (tmp_path / "report" / image).stat().st_size > 10_000
    for reference in ("Fig. 5.3", "Fig. 5.4", "Fig. 5.6", "Fig. 5.7", "Table 5.3", "Published vs simulated"):
        assert reference in text
    table = text[text.index("## Published vs simulated"):].split("\n## ")[0]
    rows = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith(("| source", "| ---"))]
    verdicts = [line.split(" | ")[8] for line in rows]  # source, variant, metric, unit, published, cosim, deviation, allowance, verdict
    assert len(rows) >= MIN_ROWS and set(verdicts) <= {"reproduced", "fitted", "deviates", "not reproducible"}
    assert "UNEXPLAINED" not in table
    from test_published import check_verdicts
    check_verdicts("compressor/table-5.3-valves.yaml")


def test_table_5_3_rows_run_at_their_published_speed_through_one_belt_ratio():
    """Each Table 5.3 row's variants run at the row's omega_r divided by the belt ratio of the VFD scenario
    (the speed is the motor's, one ratio for every row), and the spring setup without valves resonates
    where Eq. 2.3 says for the slider and the rod's share of the mass (a second formulation)."""
    from cosim.report.studies.compressor import SCENARIOS, TABLE_5_3_ROWS, belt_ratio
    from cosim.report.studies.common import load_scenario_published
    from cosim.scenario import load_scenario
    ratio = belt_ratio()
    for _, name, springless, spring, resonating in TABLE_5_3_ROWS:
        scenario = load_scenario(SCENARIOS / f"{name}.yaml")
        published = load_scenario_published(SCENARIOS / f"{name}.yaml")
        omega_r = published[spring if resonating == "spring" else springless]["resonance_motor_speed"]
        for variant in (springless, spring):
            speed = next(v.spec.drive.speed for v in scenario.variants if v.name == variant)
            assert speed * ratio == pytest.approx(omega_r, abs=0.05), (name, variant)
    found = tune(SweepSetup(SCENARIOS / "table-5.3-no-valves.yaml"), "spring", "drive.speed", ("10 rad/s", "60 rad/s"),
                 objective="rod_force_ptp", xatol=1e-4)
    m_rod, com, length = 0.15, 0.084, 0.168  # Table 5.2's rod: its share m2 (l - c) / l moves with the slider
    assert found["optimum"] == pytest.approx(np.sqrt(2500 / (3.9 + m_rod * (1 - com / length))), rel=0.02)


def test_spline_hand_off_is_exact_only_at_the_export_speed():
    """The force spline is the piston force of one operating point. At the export speed (84.69 rad/s) the
    spline-driven mechanism equals the coupled one to 0.1 %; off that speed (63.5 rad/s, M = 3 kg) the air's
    state differs (valve timing, re-expansion) and the hand-off errs by several tenths of a per cent in
    RMS torque and more in work, which the report states."""
    scenario = cosim.load(SCENARIOS / "compressor/spline-vs-coupled.yaml")
    at = {v: scenario.run(v).metrics for v in ("spline", "coupled")}
    off = {v: scenario.run(v, **{"drive.speed": "63.5 rad/s", "mechanism.slider.mass": "3 kg"}).metrics
           for v in ("spline", "coupled")}

    def gap(m, metric):
        return abs(m["spline"][metric] - m["coupled"][metric]) / abs(m["coupled"][metric])

    assert gap(at, "torque_rms") < 1e-3 and gap(at, "work_per_cycle") < 1e-3
    assert 2e-3 < gap(off, "torque_rms") < 2e-2
    assert 5e-3 < gap(off, "work_per_cycle") < 5e-2


def test_smooth_and_switching_valves_give_the_same_figures():
    """The compressor stage with its valves as switching states with hysteresis (FMI state events from the
    Modelica `when` clauses) gives the smooth valves' figures within the tolerance fixed in advance, with
    the relief valve closed and open, with the events a revolution the valves' openings and closings make."""
    from cosim.report.studies.compressor import VALVE_FORM_TOLERANCE, valve_forms
    results = valve_forms()
    assert len(results) == 2
    for result in results.values():
        assert result["largest"] <= VALVE_FORM_TOLERANCE
        assert set(result["figures"]) >= {"delivered_mass_per_cycle", "indicated_work_per_cycle"}
        # suction and discharge: an opening and a closing each, and each indicator crossing back
        assert result["events_last_revolution"] == 8
        assert result["events"] >= 8 * 12  # 13.5 revolutions in the second, the first ones starting up
    closed, opened = results.values()
    assert opened["events"] > closed["events"]  # the relief valve's own switching
