"""`cosim study multi_slider`: Fig. 3.26's four layouts with their published resonances, and the
two-cylinder compressor (one CompressorStage FMU per cylinder) against one cylinder and against the
single-mechanism model of the same cylinder."""

import numpy as np
import pytest

from conftest import SCENARIOS, run_committed
from cosim.report.studies import study_builder


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("multi_slider")
    return study_builder("multi_slider")(out, progress=False)


def check_study_verdicts(rows, relative: str) -> None:
    name = relative.split("/")[-1].removesuffix(".yaml")
    mine = [r for r in rows if r.source == name]
    assert len(mine) == 1, relative  # the resonance speed the text gives
    wrong = [f"{r.metric}: {r.verdict} vs {r.expect} ({r.explanation})" for r in mine if not r.consistent]
    assert not wrong, wrong
    assert all(r.explanation != "UNEXPLAINED" and r.tolerance <= 0.02 for r in mine)
    from test_published import check_fits
    check_fits(mine)


@pytest.mark.parametrize("relative", ["multi_slider/fig-3.26-in-line-slider-crank.yaml",
                                      "multi_slider/fig-3.26-in-line-scotch-yoke.yaml"])
def test_fig_3_26_gets_the_verdicts_its_evidence_supports(report, relative):
    check_study_verdicts(report.rows, relative)


def test_the_report_has_every_layout_and_its_figure(report):
    text = report.path.read_text()
    for name in ("in-line-slider-crank", "opposed-slider-crank", "in-line-scotch-yoke", "opposed-scotch-yoke"):
        assert f"fig-3.26-{name} |" in text
    assert (report.path.parent / "fig-3.26-torque-envelopes.png").stat().st_size > 10_000
    assert "two cylinders, v90-resonance" in text


def test_the_scotch_yoke_layouts_resonate_at_eq_2_3_and_cancel_their_torque_there():
    """Four Scotch-yokes, in line or opposed: the torque range is least at sqrt(k / (m2 + m3)) = 25 rad/s
    (within the ramp's 0.25 rad/s per revolution there), and the springs take 99 % of it away."""
    from cosim.report.studies.multi_slider import resonance
    for layout in ("in-line", "opposed"):
        _, runs = run_committed(f"multi_slider/fig-3.26-{layout}-scotch-yoke.yaml")
        found = resonance(runs)
        assert found["resonance_speed"] == pytest.approx(25.0, abs=0.25)
        assert found["torque_range_reduction"] > 98


def test_two_cylinders_deliver_twice_one_cylinder_and_the_opposed_pair_does_not_shake():
    _, one = run_committed("multi_slider/compressor-one-cylinder.yaml")
    _, two = run_committed("multi_slider/compressor-two-cylinder.yaml")
    single = one["conventional"].metrics
    opposed = two["opposed-conventional"].metrics
    # the opposed pair's cylinders run at the same crank phase: each exactly as one cylinder alone
    assert opposed["free_air_delivery"] == pytest.approx(2 * single["free_air_delivery"], rel=1e-6)
    assert opposed["torque_rms"] == pytest.approx(2 * single["torque_rms"], rel=1e-6)
    assert opposed["cyl1.free_air_delivery"] == pytest.approx(opposed["cyl2.free_air_delivery"], rel=1e-9)
    assert opposed["shaking_force_peak"] < 1e-9 * single["shaking_force_peak"]
    assert opposed["rocking_moment_peak"] == pytest.approx(0.080 * single["shaking_force_peak"], rel=1e-6)
    # the V's cylinders run 90 deg apart: their deliveries over the last revolution are each one cylinder's,
    # to within the tanks' settling at that time (0.5 %)
    v = two["v90-conventional"].metrics
    assert v["free_air_delivery"] == pytest.approx(2 * single["free_air_delivery"], rel=5e-3)
    assert v["shaking_force_h1"] > 0.5 * single["shaking_force_h1"]
    for run in list(one.values()) + list(two.values()):
        assert run.status == 0, run.message


def test_one_unit_machine_is_the_single_mechanism_coupled_to_the_same_fmu():
    """The one-cylinder machine against scenarios/compressor/spline-vs-coupled.yaml's coupled variant:
    the same mechanism, FMU and solver settings through the single-mechanism path, to the solver's tolerance."""
    _, machine = run_committed("multi_slider/compressor-one-cylinder.yaml")
    _, reference = run_committed("compressor/spline-vs-coupled.yaml")
    m, r = machine["conventional"], reference["coupled"]
    for key in ("torque_rms", "torque_peak", "power_mean", "free_air_delivery", "cylinder_pressure_max"):
        assert m.metrics[key] == pytest.approx(r.metrics[key], rel=1e-6), key
    np.testing.assert_allclose(m.series["c1.slider_position"], r.series["slider_position"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(m.series["torque"], r.series["torque"], rtol=0,
                               atol=1e-5 * float(np.max(np.abs(r.series["torque"]))))
