"""A variant that removes a section (`spring: null`) keeps it removed on every path that sets keys: the
README's sweep gives the conventional rows the spring-free numbers (Table 3.1: 1.070 N*m at 25 rad/s, not
the 1250 N/m spring's 0.1916) and says the stiffness does not apply; tune gives such a variant no optimum;
a direct run, a calibration column and a design that ask for it are refused in one line. Issue 34, item 1."""

import csv
from pathlib import Path

import pytest
import yaml

import cosim
from conftest import ROOT, SCENARIOS, run_cli
from cosim.analysis.sweep import SweepPoint, SweepSetup, run_points
from cosim.analysis.sweep_output import NOT_APPLICABLE, sweep_rows
from cosim.analysis.tune import tune
from cosim.errors import ScenarioError
from cosim.scenario.loader import removed_section

SC = SCENARIOS / "chapter3/table-3.1-slider-crank.yaml"
#: Table 3.1, conventional (no spring) at 25 rad/s: torque RMS [N*m]; with the 1250 N/m spring: 0.19
CONVENTIONAL_RMS, RESONANCE_RMS = 1.070, 0.1916


def read_csv(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_the_rule_names_the_removed_section_of_any_key_below_it():
    tree = {"spring": None, "drive": {"speed": 25.0}, "friction": None,
            "mechanism": {"layout": {"unit": {"spring": None, "slider": {"mass": 1.0}}}}}
    assert removed_section(tree, "spring.stiffness") == "spring"
    assert removed_section(tree, "spring.preload") == "spring"
    assert removed_section(tree, "friction.joints.B.radius") == "friction"
    assert removed_section(tree, "mechanism.layout.unit.spring.stiffness") == "mechanism.layout.unit.spring"
    assert removed_section(tree, "mechanism.layout.unit.slider.mass") is None
    assert removed_section(tree, "drive.speed") is None
    assert removed_section(tree, "spring") is None  # setting the section itself (to null) applies
    assert removed_section(tree, "spring", into=True) == "spring"  # writing a mapping into it does not
    assert removed_section(tree, "load.scale") is None  # a section the tree does not mention is not removed


def test_the_readme_sweep_gives_the_conventional_rows_the_spring_free_values(tmp_path):
    out = tmp_path / "sweep"
    proc = run_cli("sweep", str(SC), "--param", "drive.speed=24:25:1rad/s", "--param", "spring.stiffness=625,1250N/m",
                   "--out", str(out), "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    assert "conventional: spring.stiffness does not apply: the variant removes the spring section" in proc.stdout
    rows = read_csv(out / "sweep.csv")
    conventional = [r for r in rows if r["variant"] == "conventional"]
    # run once per speed, as written: the stiffness grid does not multiply a run it cannot change
    assert [float(r["drive.speed"]) for r in conventional] == [24.0, 25.0]
    assert all(r["spring.stiffness"] == "" for r in conventional)  # never the grid value it did not take
    assert all(r[NOT_APPLICABLE] == "spring.stiffness (the variant removes spring)" for r in conventional)
    at25 = next(r for r in conventional if float(r["drive.speed"]) == 25)
    assert float(at25["torque_rms"]) == pytest.approx(CONVENTIONAL_RMS, abs=1e-3)
    resonance = {(float(r["drive.speed"]), float(r["spring.stiffness"])): r for r in rows if r["variant"] == "resonance"}
    assert len(resonance) == 4 and all(r[NOT_APPLICABLE] == "" for r in resonance.values())
    assert float(resonance[25.0, 1250.0]["torque_rms"]) == pytest.approx(RESONANCE_RMS, abs=1e-3)
    assert len(rows) == 2 + 2 * 4
    assert (out / "sweep.png").stat().st_size > 1000  # conventional drawn dashed, "does not apply" in its label


def test_the_api_sweep_marks_the_points_and_a_key_no_variant_takes_is_refused():
    points = cosim.sweep(SC, {"spring.stiffness": "625,1250 N/m", "drive.speed": "25 rad/s"},
                         variants=["conventional", "resonance"])
    conventional = [p for p in points if p.point.variant == "conventional"]
    assert len(conventional) == 1 and conventional[0].point.not_applicable == (("spring.stiffness", "spring"),)
    assert conventional[0].parameters == {"drive.speed": 25.0}
    assert conventional[0].metrics["torque_rms"] == pytest.approx(CONVENTIONAL_RMS, abs=1e-3)
    columns, rows = sweep_rows(points)
    assert columns[:4] == ["variant", "spring.stiffness", "drive.speed", NOT_APPLICABLE]  # the grid's order
    assert rows[0]["spring.stiffness"] is None and set(rows[0]) == set(columns) == set(rows[1])
    with pytest.raises(ScenarioError, match=r"spring\.stiffness: applies to none of the selected variants"):
        cosim.sweep(SC, {"spring.stiffness": "625,1250 N/m"}, variants=["conventional"])


def test_a_point_never_merges_a_key_back_into_a_removed_section():
    setup = SweepSetup(SC)
    with pytest.raises(ScenarioError, match="variants.conventional: spring.preload does not apply"):
        setup.variant_raw(SweepPoint("conventional", (("spring.preload", "0 N"),)))


def test_tune_gives_a_variant_without_the_section_no_optimum(tmp_path):
    setup = SweepSetup(SC)
    record = tune(setup, "conventional", "spring.stiffness", ("600 N/m", "1500 N/m"))
    assert record["optimum"] is None and record["value"] is None
    assert "the variant removes the spring section (spring: null)" in record["not_applicable"]
    proc = run_cli("tune", str(SC), "--vary", "spring.stiffness", "--bounds", "1000N/m", "1500N/m",
                   "--variant", "conventional", "--variant", "resonance")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert lines[0] == ("conventional: no optimum: spring.stiffness does not apply: the variant removes the spring "
                        "section (spring: null)")
    assert lines[1].startswith("resonance: spring.stiffness optimum")
    only = run_cli("tune", str(SC), "--vary", "stiffness", "--bounds", "1000N/m", "1500N/m", "--variant", "conventional")
    assert only.returncode == 2 and len(only.stderr.strip().splitlines()) == 1
    assert "--vary spring.stiffness: applies to none of the selected variants" in only.stderr


@pytest.mark.parametrize("overrides", [{"spring.stiffness": "1100 N/m"}, {"spring__preload": "0 N"},
                                       {"spring": {"stiffness": "1100 N/m"}}, {"spring": {}}])
def test_a_direct_run_that_asks_for_a_removed_section_is_refused(overrides):
    scenario = cosim.load(SC)
    with pytest.raises(ScenarioError) as info:
        scenario.run("conventional", **overrides)
    (line,) = info.value.problems
    assert str(SC) in line and "variants.conventional: spring" in line
    assert "does not apply: the variant removes the spring section (spring: null)" in line
    # setting the section to null, or a key that applies, still runs
    assert scenario.run("conventional", spring=None).metrics == scenario.run("conventional").metrics
    assert scenario.run("conventional", **{"drive.speed": "25 rad/s"}).metrics["torque_rms"] == pytest.approx(
        CONVENTIONAL_RMS, abs=1e-3)


def _friction_scenario(folder: Path) -> Path:
    """Table 2.1's slider-crank with Coulomb friction in the base and a variant that removes it."""
    src = yaml.safe_load(SC.read_text())
    for key in ("published", "published_tolerance"):
        src.pop(key, None)
    src["simulation"] = {"cycles": 2, "samples_per_cycle": 360}
    src["friction"] = {"static": 0.5, "dynamic": 0.25, "pin_radius": "10 mm"}
    src["variants"] = {"frictionless": {"friction": None}, "rubbing": {}}
    f = folder / "friction.yaml"
    f.write_text(yaml.safe_dump(src, sort_keys=False))
    return f


def test_another_section_friction_follows_the_same_rule(tmp_path):
    f = _friction_scenario(tmp_path)
    scenario = cosim.load(f)
    as_written = scenario.run("frictionless").metrics["torque_rms"]
    points = cosim.sweep(f, {"friction.dynamic": [0.1, 0.3]})
    frictionless = [p for p in points if p.point.variant == "frictionless"]
    assert len(frictionless) == 1 and frictionless[0].point.not_applicable == (("friction.dynamic", "friction"),)
    assert frictionless[0].metrics["torque_rms"] == pytest.approx(as_written, rel=1e-12)
    rubbing = [p.metrics["torque_rms"] for p in points if p.point.variant == "rubbing"]
    assert len(rubbing) == 2 and rubbing[0] != rubbing[1]
    with pytest.raises(ScenarioError, match=r"variants\.frictionless: friction\.dynamic does not apply: the variant "
                                            r"removes the friction section \(friction: null\)"):
        scenario.run("frictionless", **{"friction.dynamic": 0.3})


def test_a_multi_slider_units_removed_spring_is_named_by_its_nested_key():
    setup = SweepSetup(SCENARIOS / "multi_slider/fig-3.26-in-line-slider-crank.yaml")
    key = "mechanism.layout.unit.spring.stiffness"
    assert setup.removed("conventional", key) == "mechanism.layout.unit.spring"
    assert setup.removed("resonance", key) is None
    points = setup.points({"drive.speed": ["25 rad/s"], key: ["1000 N/m", "1250 N/m"]})
    assert [(p.variant, len(p.overrides)) for p in points] == [("conventional", 1), ("resonance", 2), ("resonance", 2)]


def test_a_calibration_column_in_a_removed_section_is_refused(tmp_path):
    src = yaml.safe_load(SC.read_text())
    for key in ("published", "published_tolerance"):
        src.pop(key, None)
    src["variants"].pop("resonance-case2")
    src["calibration"] = {"parameters": {"spring.stiffness": {"bounds": ["500 N/m", "3000 N/m"]}}, "data": "data.csv"}
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(src, sort_keys=False))
    (tmp_path / "data.csv").write_text("variant,drive.speed [rad/s],spring.preload [N],torque_rms [N*m]\n"
                                       "resonance,25,0,0.2\nconventional,25,0,1.07\n")
    r = run_cli("calibrate", str(f), "--out", str(tmp_path / "out"), "-q")
    assert r.returncode == 2, r.stderr
    (line,) = r.stderr.strip().splitlines()
    assert "row 2: column 'spring.preload': variant 'conventional': spring.preload does not apply" in line
    assert not (tmp_path / "out" / "calibration.json").exists()


def test_a_design_of_a_variant_without_its_spring_is_refused(tmp_path):
    path = SCENARIOS / "design/table-3.1-slider-crank.yaml"
    r = run_cli("design", str(path), "--variant", "conventional", "--out", str(tmp_path / "out"), "-q")
    assert r.returncode == 2, r.stderr
    (line,) = r.stderr.strip().splitlines()
    assert "--variant: variant 'conventional': spring.stiffness does not apply" in line
    assert not (tmp_path / "out").exists()
