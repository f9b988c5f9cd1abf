"""Every published value of every committed scenario (its `published:` section, the one place it
lives) against the run, with an honest verdict: a row expected to reproduce is within its rounding
plus the model tolerance fixed in advance (at most 2 %); a row declared to deviate really is outside
and names its cause; fitted rows name the fitted parameter; nothing is UNEXPLAINED."""

import json
import re

import pytest

from conftest import ROOT, SCENARIOS, run_committed
from cosim.report.published import Row, drifted_fits, fit_record, rows_for
from cosim.scenario import load_scenario

FILES = [f for f in sorted(SCENARIOS.rglob("*.yaml")) if load_scenario(f).spec.published]
#: published scenarios whose verdicts are checked beside the other tests of their (expensive) runs, in
#: the same test file, so that a parallel test run simulates each of them once
CHECKED_ELSEWHERE = {"chapter3/section-3.9-dc-motor-slider-crank.yaml": "tests/test_master.py",
                     "chapter3/section-3.9-dc-motor-scotch-yoke.yaml": "tests/test_master.py",
                     "punch_press/table-5.9-servo.yaml": "tests/test_punch_press_study.py",
                     "compressor/fig-5.3-pressure-build-up.yaml": "tests/test_compressor_study.py",
                     "punch_press/fig-5.12-5.13-ramp.yaml": "tests/test_punch_press_study.py",
                     "compressor/table-5.3-valves.yaml": "tests/test_compressor_study.py",
                     "design/table-3.3-strain-energy-slider-crank.yaml": "tests/test_design.py",
                     "design/table-3.3-strain-energy-scotch-yoke.yaml": "tests/test_design.py",
                     "chapter2/table-2.3-optimal-speed-slider-crank.yaml": "tests/test_chapter2_study.py",
                     "chapter2/table-2.3-optimal-speed-scotch-yoke.yaml": "tests/test_chapter2_study.py",
                     "chapter2/table-2.4-optimal-mass-slider-crank.yaml": "tests/test_chapter2_study.py",
                     "chapter2/table-2.4-optimal-mass-scotch-yoke.yaml": "tests/test_chapter2_study.py",
                     "chapter2/table-2.5-optimal-stiffness-slider-crank.yaml": "tests/test_chapter2_study.py",
                     "chapter2/table-2.5-optimal-stiffness-scotch-yoke.yaml": "tests/test_chapter2_study.py",
                     "multi_slider/fig-3.26-in-line-slider-crank.yaml": "tests/test_multi_slider_study.py",
                     "multi_slider/fig-3.26-in-line-scotch-yoke.yaml": "tests/test_multi_slider_study.py"}


def rows_of(relative: str) -> list[Row]:
    scenario, runs = run_committed(relative)
    published = {v: {m: p.model_dump() for m, p in values.items()} for v, values in scenario.spec.published.items()}
    return rows_for(scenario.name, published, scenario.spec.published_tolerance, {v: r.metrics for v, r in runs.items()})


def check_verdicts(relative: str) -> None:
    """Every row of the scenario gets the verdict its evidence supports (see the module docstring)."""
    rows = rows_of(relative)
    assert rows
    wrong = [f"{r.variant} {r.metric}: published {r.published:g}, cosim {r.simulated}, allowance {r.allowance:.3g}, "
             f"expected {r.expect}, verdict {r.verdict} ({r.explanation})" for r in rows if not r.consistent]
    assert not wrong, wrong
    assert all(r.explanation != "UNEXPLAINED" for r in rows)
    assert all(r.tolerance <= 0.02 for r in rows)
    check_fits(rows)


#: how a fit says what it was fitted on
FITTED_ON = re.compile(r"\b(?:fitted|chosen|least squares) on\b|\(on the ")


def check_fits(rows: list[Row]) -> None:
    """No fitted row has moved from its fit: its deviation is the one reports/verdicts.json recorded (the
    last `cosim reproduce`), within the row's allowance; and every fit names the parameter chosen and the
    values it was chosen on."""
    record = json.loads((ROOT / "reports" / "verdicts.json").read_text()).get("fits", {})
    drifted = drifted_fits(rows, record)
    assert not drifted, drifted
    unnamed = sorted({r.fitted for r in rows if r.verdict == "fitted" and not FITTED_ON.search(r.fitted or "")})
    assert not unnamed, f"fits that do not say what they were fitted on: {unnamed}"


@pytest.mark.parametrize("relative", [r for r in (str(f.relative_to(SCENARIOS)) for f in FILES)
                                      if r not in CHECKED_ELSEWHERE])
def test_every_published_value_gets_the_verdict_its_evidence_supports(relative):
    check_verdicts(relative)


def test_every_published_scenario_is_checked_somewhere():
    for relative, where in CHECKED_ELSEWHERE.items():
        assert (SCENARIOS / relative).is_file()
        text = (SCENARIOS.parent / where).read_text()
        assert re.search(r"check_\w*verdicts\(", text) and f'"{relative}"' in text, where


def test_the_verdict_rules():
    row = Row("s", "v", "m", 2.04, 1.999, 0.005, 0.015, "reproduced")
    assert not row.within and row.verdict == "deviates" and row.explanation == "UNEXPLAINED" and not row.consistent
    assert Row("s", "v", "m", 1.07, 1.0703, 0.005, 0.015, "reproduced").verdict == "reproduced"
    fitted = Row("s", "v", "m", 12.21, 12.9, 0.005, 0.015, "fitted", fitted="spring.preload")
    assert fitted.verdict == "fitted" and "spring.preload" in fitted.explanation
    stale = Row("s", "v", "m", 1.0, 1.001, 0.005, 0.015, "deviates", cause="was off once")
    assert stale.verdict == "reproduced" and not stale.consistent  # a stale deviation note is noticed
    healed = Row("s", "v", "m", 1.0, 1.001, 0.005, 0.015, "not reproducible", cause="contradicted once")
    assert not healed.consistent  # a 'not reproducible' value the model now reproduces is noticed too
    record = fit_record([fitted])  # a least-squares fit may leave a row outside its allowance: held to that
    assert drifted_fits([fitted], record) == []
    moved = Row("s", "v", "m", 12.21, 12.9 + 0.02 * 12.21, 0.005, 0.015, "fitted", fitted="spring.preload")
    assert "drifted from its fit" in drifted_fits([moved], record)[0]
    assert "no recorded fit" in drifted_fits([fitted], {})[0]


def test_default_rounding_is_half_a_unit_of_the_last_printed_digit():
    from cosim.scenario.schema import PublishedValue
    assert PublishedValue.model_validate(1.07).rounding == pytest.approx(0.005)
    assert PublishedValue.model_validate(2500).rounding == pytest.approx(50.0)
    p = PublishedValue.model_validate("8.84 bar")
    assert p.value == pytest.approx(8.84e5) and p.rounding == pytest.approx(500.0)
    with pytest.raises(ValueError, match="needs a cause"):
        PublishedValue.model_validate({"value": 1.0, "expect": "deviates"})
    with pytest.raises(ValueError, match="less than or equal to 0.02"):
        PublishedValue.model_validate({"value": 1.0, "tolerance": 0.05})


def test_a_plain_number_keeps_the_digits_it_was_printed_with(tmp_path):
    """YAML reads 62.50 as the float 62.5; the printed rounding is still half a unit of the second decimal
    (a bare number, and a value without its own rounding), never the 10 times wider one of 62.5."""
    text = (SCENARIOS / "chapter3/table-3.1-slider-crank.yaml").read_text().split("published:")[0] + (
        "published:\n  conventional: {joint_A_peak: 93.750, joint_B_peak: {value: 78.10}, joint_C_peak: 41.7,\n"
        "                 joint_D_peak: {value: 13.60, rounding: 0.1}, torque_peak: 2}\n")
    path = tmp_path / "s.yaml"
    path.write_text(text)
    published = load_scenario(path).variants[0].spec.published["conventional"]
    assert published["joint_A_peak"].rounding == pytest.approx(0.0005)
    assert published["joint_B_peak"].rounding == pytest.approx(0.005)
    assert published["joint_C_peak"].rounding == pytest.approx(0.05)
    assert published["joint_D_peak"].rounding == pytest.approx(0.1)  # its own, as written
    assert published["torque_peak"].rounding == pytest.approx(0.5)


def test_a_value_shown_again_names_its_one_computation():
    """`same_as` points at a published row of another scenario with the same printed value (the value lives
    in both tables of the dissertation; it is counted once)."""
    found = 0
    for f in FILES:
        scenario = load_scenario(f)
        for variant, values in scenario.spec.published.items():
            for metric, p in values.items():
                if not p.same_as:
                    continue
                found += 1
                name, other_variant, other_metric = p.same_as.split("/")
                other = load_scenario(SCENARIOS / f.parent.name / f"{name}.yaml").spec.published
                assert other[other_variant][other_metric].value == p.value, p.same_as
                assert metric == other_metric
    assert found == 8  # Tables 2.2 and 3.4a repeat Table 3.1's conventional torques, for both kinds
