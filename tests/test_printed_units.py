"""Every number a command prints carries its unit, in the unit the user wrote where there is one (issue
36, item 3): tune's optimum, estimate and objective; an optimum on a bound says it is the bound and that
the minimum may lie beyond it; calibrate's values with their standard errors ("17.29 ± 0.73 mm");
`cosim.sweep`'s points expose their `variant`."""

import json
import math
import re

import pytest

import cosim
from conftest import ROOT, run_cli
from cosim.analysis.sweep import SweepSetup
from cosim.analysis.tune import on_bound
from cosim.units import format_quantity, from_si, written_unit

SC = ROOT / "scenarios/chapter3/table-3.1-slider-crank.yaml"
T24 = ROOT / "scenarios/chapter2/table-2.4-optimal-mass-slider-crank.yaml"


@pytest.mark.parametrize("text, unit", [("50 mm", "mm"), ("0.25kg", "kg"), ("1787 rpm", "rpm"),
                                        ("1 kg*mm^2", "kg*mm^2"), ("40", None), (3.0, None), ("auto", None)])
def test_the_unit_written_in_a_quantity(text, unit):
    assert written_unit(text) == unit


def test_from_si_inverts_to_si():
    assert from_si(0.05, "mm", "length") == pytest.approx((50.0, 1e-3))
    assert from_si(1787 * 2 * math.pi / 60, "rpm", "angular_velocity")[0] == pytest.approx(1787)
    assert from_si(293.15, "degC", "temperature")[0] == pytest.approx(20.0)


def test_format_quantity_in_the_written_unit_with_its_error():
    # the value rounded to the error's second significant digit, both in the user's unit
    assert format_quantity(0.0172907, "length", "mm", 0.0007316) == "17.29 ± 0.73 mm"
    assert format_quantity(1290.4, "stiffness", None, 148.0) == "1290 ± 148 N/m"
    assert format_quantity(0.25, "mass", "kg") == "0.25 kg"
    assert format_quantity(2e-3, "inertia", None) == "0.002 kg*m^2"  # no unit written: the SI symbol
    assert format_quantity(0.05, "length", "kg") == "0.05 m"  # a unit that does not convert: SI, never wrong
    assert format_quantity(0.5, "dimensionless") == "0.5"


def test_the_written_unit_of_a_key():
    setup = SweepSetup(SC)
    assert setup.written_unit("mechanism.crank.length") == "mm"
    assert setup.written_unit("spring.stiffness", "resonance") == "N/m"
    assert setup.written_unit("drive.speed", given=("300rpm", "400rpm")) == "rpm"  # a command's own bounds first
    assert setup.written_unit("mechanism.slider.damping") is None  # not in the file: the caller prints SI


def test_a_bound_is_recognised_within_the_minimisers_tolerance():
    assert on_bound(0.250003, 0.25, 5.0) == "lower"  # the case: 0.25 kg printed as 0.250003 (SI)
    assert on_bound(4.99999, 0.25, 5.0) == "upper"
    assert on_bound(2.69985, 0.25, 5.0) is None


def test_tune_prints_the_optimum_in_the_written_unit(tmp_path):
    done = run_cli("tune", str(T24), "--vary", "slider.mass", "--bounds", "0.25kg", "5kg", "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    line = done.stdout.strip().splitlines()[-1]
    assert re.fullmatch(r"base: mechanism\.slider\.mass optimum 2\.6998\d kg, torque_rms 1\.544\d* N\*m; "
                        r"Eq\. 2\.3 estimate 2\.94466 kg", line), line
    assert "(SI)" not in done.stdout
    record = json.loads((tmp_path / "tune.json").read_text())["variants"]["base"]
    assert record["on_bound"] is None and record["optimum"] == pytest.approx(2.69985, abs=1e-4)


def test_tune_says_an_optimum_on_a_bound_is_the_bound(tmp_path):
    """Without a spring the RMS torque grows with the slider mass: the minimiser runs into the lower bound."""
    done = run_cli("tune", str(SC), "--vary", "slider.mass", "--bounds", "0.25kg", "5kg", "--variant", "conventional",
                   "--out", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("conventional: mechanism.slider.mass at the lower bound 0.25 kg (the optimum may lie "
                                  "beyond it), torque_rms "), done.stdout
    assert json.loads((tmp_path / "tune.json").read_text())["variants"]["conventional"]["on_bound"] == "lower"


def test_tune_in_rpm_when_the_bounds_are_in_rpm():
    done = run_cli("tune", str(ROOT / "scenarios/chapter2/table-2.3-optimal-speed-slider-crank.yaml"),
                   "--vary", "speed", "--bounds", "400rpm", "500rpm")
    assert done.returncode == 0, done.stderr
    # 48.148 rad/s = 459.78 rpm, inside the bounds; the Eq. 2.3 estimate 50 rad/s = 477.465 rpm
    assert re.match(r"base: drive\.speed optimum 459\.\d+ rpm, torque_rms [0-9.]+ N\*m; Eq\. 2\.3 estimate 477\.465 rpm",
                    done.stdout), done.stdout


def test_calibrate_prints_values_with_errors_in_the_written_unit(tmp_path):
    from test_calibrate import METRICS, TRUTH, _scenario, _truth_runs, _write_data
    import numpy as np
    f = _scenario(tmp_path, calibration={
        "parameters": {"slider.mass": {"bounds": ["500 g", "3000 g"]},
                       "spring.stiffness": {"bounds": ["0.5 N/mm", "3 N/mm"], "start": "1 N/mm"}},
        "data": "data.csv"})
    _write_data(f, _truth_runs(f, TRUTH), METRICS, noise={"torque_rms": 0.01, "joint_B_peak": 0.01},
                rng=np.random.default_rng(1))
    done = run_cli("calibrate", str(f), "--out", str(tmp_path / "out"), "--workers", "1")
    assert done.returncode == 0, done.stderr
    lines = {line.split(" = ")[0].strip(): line.split(" = ")[1] for line in done.stdout.splitlines() if " = " in line}
    record = json.loads((tmp_path / "out" / "calibration.json").read_text())["parameters"]
    for key, unit, scale in (("mechanism.slider.mass", "g", 1e3), ("spring.stiffness", "N/mm", 1e-3)):
        value, error = record[key]["value"] * scale, record[key]["standard_error"] * scale
        m = re.fullmatch(rf"([0-9.]+) ± ([0-9.]+) {re.escape(unit)}", lines[key])
        assert m, lines[key]
        assert float(m[1]) == pytest.approx(value, abs=error / 10) and float(m[2]) == pytest.approx(error, rel=0.05)


def test_sweep_points_expose_their_variant():
    points = cosim.sweep(SC, {"drive.speed": "20,25 rad/s"}, variants=["conventional", "resonance"])
    assert [p.variant for p in points] == [p.point.variant for p in points]
    assert sorted({p.variant for p in points}) == ["conventional", "resonance"]


# ---- the README's first screen and the pages its content moved to (issue 36, item 4) ----

README = (ROOT / "README.md").read_text(encoding="utf-8")
SET_UP = ("python3 -m venv .venv && .venv/bin/pip install -e . && .venv/bin/python -m compileall -q src && "
          ".venv/bin/cosim reproduce --out out/reports")
TESTS = ("python3 -m venv .venv && .venv/bin/pip install -e '.[test]' && .venv/bin/python -m compileall -q src && "
         ".venv/bin/python -m pytest -q")


def test_the_first_screen_says_what_it_is_then_how_to_install():
    """What cosim is, one figure, the platform, Python >= 3.11, the venv with its activation line and the two
    set-up commands, all before the first run; `.ci/run` runs the README's test command's steps."""
    first = README[:README.index("## A first run")]
    assert len(first.splitlines()) <= 50
    for needed in ("![", "x86-64", "Python 3.11 or newer", ". .venv/bin/activate", SET_UP, TESTS):
        assert needed in first, needed
    assert first.index("## Installation") > first.index("![") > first.index("cosim simulates")
    ci = (ROOT / ".ci" / "run").read_text()
    for step in ("python3 -m venv .venv", "-m pip install --quiet -e '.[test]'", ".venv/bin/python -m compileall -q src",
                 ".venv/bin/python -m pytest -q"):
        assert step in ci, step


def test_the_first_run_prints_what_the_readme_shows(tmp_path):
    shown = re.search(r"## A first run.*?```text\n(.*?)```", README, re.S).group(1).strip().splitlines()
    done = run_cli("run", "scenarios/chapter3/table-3.1-slider-crank.yaml", "--out", str(tmp_path / "t"))
    assert done.returncode == 0, done.stderr
    printed = done.stdout.strip().splitlines()
    assert printed[:-1] == shown[:-1] and shown[-1] == "results in out/table-3.1/ (summary.json, timeseries.csv)"


@pytest.mark.parametrize("page", ["README.md", "docs/usage.md", "docs/results.md", "docs/internals.md", "docs/speed.md"])
def test_relative_links_resolve(page):
    """Every relative Markdown link of the README and the moved pages names a file that exists, and an
    anchor a heading of it (GitHub's slugs: lower case, punctuation dropped, spaces to hyphens)."""
    text = (ROOT / page).read_text(encoding="utf-8")
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"[a-z]+://", target):
            continue
        path, _, anchor = target.partition("#")
        file = (ROOT / page).parent / path if path else ROOT / page
        assert file.exists(), f"{page}: {target}"
        if anchor:
            slugs = {re.sub(r"[^\w\- ]", "", h.strip().lower()).replace(" ", "-")
                     for h in re.findall(r"^#+ (.*)$", file.read_text(encoding="utf-8"), re.M)}
            assert anchor in slugs, f"{page}: {target}"
