"""Section 5.2 punch press: committed scenarios against Tables 5.5-5.8 and Figs. 5.12-5.13."""

import numpy as np
import pytest

from conftest import SCENARIOS, read_timeseries

CONST = "punch_press/table-5.5-5.6-constant-speed.yaml"


def published(relative: str):
    """The scenario's published values (their one place), {variant: {metric: PublishedValue}}."""
    from conftest import SCENARIOS
    from cosim.scenario import load_scenario
    return load_scenario(SCENARIOS / relative).spec.published


@pytest.mark.parametrize("variant", ["resonance", "resonance-published"])
def test_resonance_lowers_torque_and_every_joint_force(run_scenario, variant):
    v = run_scenario(CONST)["variants"]
    conv, res = v["conventional"]["metrics"], v[variant]["metrics"]
    assert res["torque_peak"] < 0.4 * conv["torque_peak"] and res["torque_rms"] < 0.4 * conv["torque_rms"]
    for j in "ABCD":
        assert res[f"joint_{j}_rms"] < conv[f"joint_{j}_rms"], j


def test_published_resonance_values_need_more_than_the_documented_preload(run_scenario):
    """With the documented spring (k = (m2 + m3) w^2, full Eq. 2.61 preload) the resonance torque is far
    below Table 5.5's: the published resonance values do not follow from the documented parameters;
    a smaller preload (70 %, variant resonance-published) raises the torque towards them."""
    v = run_scenario(CONST)["variants"]
    pub = published(CONST)["resonance"]
    full, less = v["resonance"]["metrics"], v["resonance-published"]["metrics"]
    assert full["torque_peak"] < 0.5 * pub["torque_peak"].value and full["torque_rms"] < 0.5 * pub["torque_rms"].value
    assert full["torque_peak"] < less["torque_peak"] and full["torque_rms"] < less["torque_rms"]


def _envelopes(series):
    out = {}
    for variant, s in series.items():
        turn = np.floor(s["crank_angle"] / (2 * np.pi)).astype(int)
        cycles = np.unique(turn)[1:-1]
        out[variant] = (np.array([s["crank_speed"][turn == i].mean() for i in cycles]),
                        np.array([np.ptp(s["torque"][turn == i]) for i in cycles]))
    return out


def test_fig_5_12_5_13_ramp(scenario_output):
    env = _envelopes(read_timeseries(scenario_output("punch_press/fig-5.12-5.13-ramp.yaml")))
    speed, res = env["resonance"]
    best = speed[np.argmin(res)]
    assert 15.5 < best < 18.0  # near 17.1 rad/s (sqrt(k / (m2 + m3)) = 17.1, shifted by the rod)
    # on the 1 rad/s^2 ramp the speed changes by 0.37 rad/s within a revolution near 17 rad/s, and the
    # heavy slider's J(alpha) * 1 rad/s^2 adds a few N m: the narrow region stays well above zero
    assert np.min(res) < 0.3 * np.interp(best, *env["conventional"])
    # Fig. 5.13: under gravity the preload keeps the narrow region; without it the fluctuation stays large
    at = lambda v: np.interp(best, *env[v])  # noqa: E731
    assert at("gravity-with-preload") < 0.2 * at("gravity-without-preload")
    assert at("gravity-with-preload") == pytest.approx(at("resonance"), rel=0.2)


def test_table_5_7_resonance_needs_less_work_with_friction(run_scenario):
    v = run_scenario("punch_press/table-5.7-friction.yaml")["variants"]
    works = []
    for case in "abc":
        conv, res = v[f"{case}-conventional"]["metrics"], v[f"{case}-resonance"]["metrics"]
        assert res["work_per_cycle"] < 0.5 * conv["work_per_cycle"]
        assert res["torque_rms"] < conv["torque_rms"]
        works.append(conv["work_per_cycle"])
    assert works[0] < works[1] < works[2]  # more friction, more work (Table 5.7)


def test_table_5_7_contradicts_table_5_5_under_either_gravity_reading():
    """Table 5.7's conventional torques with friction (17.35 N m peak, 8.42 N m RMS at mu 0.1) lie below what
    the Table 5.5 press needs without any friction, with gravity along the slider axis (Table 5.5's, 34.5 N m)
    and without gravity (the other reading: 21.2 N m): friction only adds, so 'not reproducible' holds for both."""
    from cosim import load
    from cosim.scenario import load_scenario
    published = load_scenario(SCENARIOS / "punch_press/table-5.7-friction.yaml").variants[0].spec.published
    peak, rms = (published["a-conventional"][m].value for m in ("torque_peak", "torque_rms"))
    press = load(SCENARIOS / "punch_press/table-5.5-5.6-constant-speed.yaml")
    for gravity in (None, [0, 0, 0]):
        m = press.run("conventional", **({} if gravity is None else {"mechanism.gravity": gravity})).metrics
        assert m["torque_peak"] > 1.2 * peak and m["torque_rms"] > 1.4 * rms, (gravity, m["torque_peak"], m["torque_rms"])


def test_table_5_8_punching_work_definitions(run_scenario):
    """Net work per cycle equals the punching work (10 J) in both setups, so the published 72.58 / 22.7 J
    must be the positive-only work of Eq. 3.13; the resonance setup's peak is higher but its RMS lower."""
    v = run_scenario("punch_press/table-5.8-punching.yaml")["variants"]
    conv, res = v["conventional"]["metrics"], v["resonance"]["metrics"]
    for m in (conv, res):
        assert m["work_per_cycle"] == pytest.approx(10.0, rel=2e-3)
    assert conv["work_positive_per_cycle"] == pytest.approx(72.58, rel=0.25)
    assert res["work_positive_per_cycle"] == pytest.approx(22.7, rel=0.25)
    assert res["torque_peak"] > conv["torque_peak"]  # Table 5.8: 207.18 vs 191.39
    assert res["torque_rms"] < 0.6 * conv["torque_rms"]  # 14.88 vs 28.16


def test_blanking_load_does_its_work_against_the_downstroke():
    from cosim.mechanism import Link, MechanismParameters
    from cosim.mechanism.kinematics import kinematics
    from cosim.mechanism.punching import blanking_force_spline, penetration_depth
    p = MechanismParameters("slider-crank", Link(0.05, 4.33, 1.5e-3, 0.0045), Link(0.17013, 1.8, 6.9e-3, 0.085), 42.71)
    spline = blanking_force_spline(p, 10.3e3, 10.0)
    a = np.linspace(0, 2 * np.pi, 200001)
    k = kinematics(p, a, 1.0, 0.0)
    f = spline(a)
    assert np.max(f) == pytest.approx(10.3e3, rel=5e-3)  # the 0.1 deg table samples the peak
    assert -np.trapezoid(f * k.slider_velocity, a) == pytest.approx(10.0, rel=2e-3)
    assert np.all(f[a > np.pi + 1e-3] == 0)
    assert penetration_depth(10.3e3, 10.0) == pytest.approx(1.894e-3, rel=1e-3)


def test_table_5_9_servo_drive_electrical_power(run_scenario):
    """Servo FMU through a 10.9 belt ratio at 1787 rpm: the crank runs at 17.17 rad/s. Resonance lowers the
    mean active power with and without punching (Table 5.9: -2.8 % and -4.6 %) and the RMS without punching
    (-8.8 %). Not reproduced: with punching the resonance setup's RMS is higher here (its punching torque
    peak is higher, Table 5.8), where the prototype measured -6.4 %: the prototype's ~200 W of losses,
    which flatten its power curve, are not in the model (README)."""
    from test_published import check_verdicts
    check_verdicts("punch_press/table-5.9-servo.yaml")
    v = run_scenario("punch_press/table-5.9-servo.yaml")["variants"]
    for name, r in v.items():
        assert r["metrics"]["speed_mean"] == pytest.approx(1787 * 2 * np.pi / 60 / 10.9, rel=1e-3), name
    m = {name: r["metrics"] for name, r in v.items()}
    assert m["resonance"]["electrical_power_mean"] < m["conventional"]["electrical_power_mean"]
    assert m["resonance"]["electrical_power_rms"] < m["conventional"]["electrical_power_rms"]
    assert m["resonance-punching"]["electrical_power_mean"] < m["conventional-punching"]["electrical_power_mean"]
    assert m["resonance-punching"]["electrical_power_rms"] > m["conventional-punching"]["electrical_power_rms"]
    for kind in ("conventional", "resonance"):
        assert m[f"{kind}-punching"]["electrical_power_mean"] > m[kind]["electrical_power_mean"]


MIN_ROWS = 40


def test_study_report_is_complete(tmp_path):
    import re

    from cosim.report.studies import study_builder
    study = study_builder("punch_press")(tmp_path / "report", progress=False)
    text = (tmp_path / "report" / "README.md").read_text()
    images = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    # and the energy figures of Tables 5.8 and 5.9 (two pairs)
    assert len(images) == 4 + 3 and all((tmp_path / "report" / i).stat().st_size > 10_000 for i in images)
    for reference in ("5.12", "5.13", "Table 5.5", "Table 5.6", "Table 5.7", "Table 5.8", "Table 5.9"):
        assert reference in text
    table = text[text.index("## Published vs simulated"):].split("\n## ")[0]
    rows = [line for line in table.splitlines() if line.startswith("| ") and not line.startswith(("| source", "| ---"))]
    verdicts = [line.split(" | ")[8] for line in rows]  # source, variant, metric, unit, published, cosim, deviation, allowance, verdict
    assert len(rows) >= MIN_ROWS and set(verdicts) <= {"reproduced", "fitted", "deviates", "not reproducible"}
    assert "UNEXPLAINED" not in table
    # the rows of the quantities the study computes, as check_verdicts does for run metrics (the study is
    # where "punch_press/fig-5.12-5.13-ramp.yaml" is checked: its narrow region's speed)
    computed = study.rows
    assert {r.metric for r in computed} >= {"narrow_region_speed", "electrical_power_per_phase_mean_saving"}
    # Table 5.9's savings: the published difference of the scenario's own published means (5.9 and 11.5 W)
    savings = {r.variant: r for r in computed if r.metric == "electrical_power_per_phase_mean_saving"}
    assert savings["resonance"].published == pytest.approx(211.8 - 205.9)
    assert savings["resonance-punching"].published == pytest.approx(250.3 - 238.8)
    assert all(r.consistent and r.explanation != "UNEXPLAINED" for r in computed), [
        (r.metric, r.simulated, r.verdict) for r in computed if not r.consistent]
    from test_published import check_fits
    check_fits(computed)
    narrow = next(r for r in computed if r.metric == "narrow_region_speed")
    assert f"{narrow.simulated:.2f} rad/s" in text  # the report's text is the computed number, not a fixed one
