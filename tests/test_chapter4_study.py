"""`cosim study chapter4`: the prototypes' unknowns identified from Table 4.1 and the two repeats of its
spring, everything else predicted, verdicts at the stated repeatability."""

import json

import pytest


@pytest.fixture(scope="module")
def chapter4(tmp_path_factory):
    from cosim.report.studies import study_builder
    out = tmp_path_factory.mktemp("chapter4")
    return out, study_builder("chapter4")(out, progress=False)


def test_chapter4_identifies_an_effective_stiffness_below_nominal(chapter4):
    out, report = chapter4
    for kind, (low, high) in (("slider-crank", (0.4, 0.9)), ("scotch-yoke", (0.2, 0.6))):
        record = json.loads((out / f"calibration-{kind}" / "calibration.json").read_text())
        k = record["parameters"]["spring.stiffness"]
        assert record["status"] == "converged" and k["identifiable"] and k["standard_error"] > 0
        assert record["reduced_chi2"] < 5
        radius = record["parameters"]["mechanism.crank.length"]
        assert radius["identifiable"] and 0.005 < radius["value"] < 0.03  # from the no-load power: a plausible crank
        # Table 4.1's mass steps and the two repeats: well below the nominal 4116.08 N/m, beyond its error
        assert low < k["value"] / 4116.08 < high and k["value"] + 2 * k["standard_error"] < 4116.08
    text = report.path.read_text()
    assert "of nominal" in text and "Section 6.2" in text


def test_chapter4_verdicts_follow_the_stated_repeatability(chapter4):
    _, report = chapter4
    rows = report.rows
    assert rows and all(r.computed_by == "chapter4" and r.explanation != "UNEXPLAINED" for r in rows)
    assert {r.tolerance for r in rows} == {0.05, 0.20, 0.10}  # fixed before running: speed, force, power
    fitted = [r for r in rows if r.verdict == "fitted"]
    # Table 4.1's three speeds and the two repeats, and Tables 4.4 / 4.6's 48 no-spring powers, per prototype
    assert len(fitted) == 2 * (5 + 48)
    from test_published import check_fits
    check_fits(rows)  # a calibration that no longer lands where it did is noticed
    # the slider-crank's resonance part fits within 5 %; the Scotch-yoke's speeds and power pull apart (reduced chi^2
    # about 3.5: its joint fit misses two speeds by 8-10 %), which the record says rather than hides
    assert all(r.within for r in fitted if "resonance_speed" in r.metric and r.source == "chapter4-slider-crank")
    # a resonance rod force below twice the stated brake contradicts it: not reproducible, from the data alone
    contradicted = [r for r in rows if r.verdict == "not reproducible"]
    assert len(contradicted) == 18 and all(r.published < 2 * 19.6 for r in contradicted)
    predicted = [r for r in rows if r.verdict in ("reproduced", "deviates")]
    assert all(r.verdict == ("reproduced" if r.within else "deviates") for r in predicted)
