"""The Python API (cosim.load / Run / cosim.sweep), the results round trip and the comparison tool,
the coupling-plan checks and one evaluation of the coupled system, all in-process."""

import json
import math
import re

import numpy as np
import pytest

import cosim
from conftest import ROOT, SCENARIOS
from cosim.errors import InputError, ScenarioError

TABLE_3_1 = SCENARIOS / "chapter3/table-3.1-slider-crank.yaml"


def test_load_run_and_overrides():
    scenario = cosim.load(TABLE_3_1)
    assert scenario.variants[:2] == ["conventional", "resonance"]
    run = scenario.run("resonance")
    assert run.complete and run.status == 0
    assert run.metrics["torque_rms"] == pytest.approx(0.19, abs=0.005)  # Table 3.1
    assert run.units["torque"] == "N*m" and run.units["joint_B_x"] == "N"
    assert run.series["torque"].shape == run.series["time"].shape
    # overrides: dotted keys, "__" keys and nested mappings give the same system
    a = scenario.run("resonance", **{"drive.speed": "30 rad/s"})
    b = scenario.run("resonance", drive__speed=30.0)
    assert a.metrics == b.metrics and a.metrics["torque_rms"] != run.metrics["torque_rms"]
    c = scenario.run("resonance", spring={"stiffness": "1250 N/m", "preload": "auto"})
    assert c.metrics["torque_rms"] == pytest.approx(run.metrics["torque_rms"], rel=1e-12)


def test_api_errors_are_input_errors():
    scenario = cosim.load(TABLE_3_1)
    with pytest.raises(ScenarioError, match="no variant named 'nope'"):
        scenario.run("nope")
    with pytest.raises(ScenarioError, match=r"drive\.speed"):
        scenario.run("resonance", **{"drive.speed": "3 kg"})
    with pytest.raises(InputError, match="cannot read the scenario file"):
        cosim.load(ROOT / "no-such.yaml")


def test_to_dataframe():
    frame = cosim.load(TABLE_3_1).run("conventional").to_dataframe()
    assert frame.index.name == "time [s]" and "torque" in frame.columns
    assert frame.attrs["units"]["torque"] == "N*m"


def test_sweep():
    points = cosim.sweep(SCENARIOS / "chapter3/table-3.1-scotch-yoke.yaml", {"drive.speed": "20:30:5 rad/s"},
                         variants=["resonance"])
    assert [p.parameters["drive.speed"] for p in points] == [20.0, 25.0, 30.0]
    at_resonance = points[1].metrics["torque_rms"]  # Eq. 3.9: the Scotch-yoke at resonance needs no torque
    assert at_resonance < 1e-12 < points[0].metrics["torque_rms"]


def test_readme_python_example_runs():
    """The scripting example of docs/usage.md (moved there from the README), executed as written."""
    text = (ROOT / "docs" / "usage.md").read_text()
    block = re.search(r"## Scripting from Python.*?```python\n(.*?)```", text, re.S)
    assert block, "docs/usage.md has no Python example"
    namespace: dict = {}
    exec(compile(block.group(1), "docs/usage.md", "exec"), namespace)
    assert namespace["run"].complete


def test_results_round_trip_and_comparison(tmp_path):
    from cosim.api import run_scenario
    from cosim.results.compare import compare
    from cosim.results.files import read_run, summary_dict, write_results
    scenario = cosim.load(TABLE_3_1).scenario
    runs, wall = run_scenario(scenario)
    for folder in ("a", "b"):
        write_results(tmp_path / folder, summary_dict(scenario, runs.values(), wall), list(runs.values()))
    back = read_run(tmp_path / "a")["summary"]
    assert back["published"]["resonance"]["torque_rms"]["value"] == 0.19  # recorded from published:
    assert back["reproduces"] and back["drive"] == "constant-speed"
    for variant, run in runs.items():
        assert back["variants"][variant]["metrics"] == pytest.approx(run.metrics, rel=1e-15)
    differences, compared = compare(tmp_path / "a", tmp_path / "b")
    assert differences == [] and compared > 100
    summary = json.loads((tmp_path / "b" / "summary.json").read_text())
    summary["variants"]["resonance"]["metrics"]["torque_rms"] *= 1 + 1e-8
    (tmp_path / "b" / "summary.json").write_text(json.dumps(summary))
    differences, _ = compare(tmp_path / "a", tmp_path / "b")
    assert len(differences) == 1 and "torque_rms" in differences[0]


def test_timeseries_csv_holds_every_value_to_10_significant_digits(monkeypatch):
    """Each value reads back as Python's own '%.10g' of it would (magnitudes from 1e-13 to 1e32;
    smaller ones, zeros and -0.0 exactly). A column a variant lacks is nan; a block holding an
    infinity (JSON has none) goes through repr."""
    from cosim.results import timeseries
    from cosim.results.metrics import Window
    from cosim.results.run import Run
    rng = np.random.default_rng(7)
    n = 1000
    wide = rng.standard_normal(2 * n) * 10.0 ** rng.integers(-16, 34, 2 * n)
    edge = np.array([0.0, -0.0, 0.1, 25.0, 1e-5, 1e16, 1e22, 5e-324, 1.7976931348623157e308, -1e-300,
                     2.0 ** 53 + 2, 0.5, 9.9999999995, 9999999999.5, 1.00000000005, 123456789012345.0])
    window = Window(0, n - 1, 0.0, 1.0, 0.0, 1.0, True)
    a = Run("a", {"time": np.arange(n) / n, "x": wide[:n], "y": wide[n:]}, {}, window)
    b = Run("b", {"time": np.arange(edge.size) * 1.0, "z": edge}, {}, window)
    c = Run("c", {"time": np.array([0.0, 1.0]), "x": np.array([np.inf, -np.inf]), "z": np.array([np.nan, 3.0])}, {}, window)
    monkeypatch.setattr(timeseries, "CSV_BLOCK_ROWS", 300)  # several blocks a variant
    text = b"".join(timeseries.timeseries_csv_blocks([a, b, c])).decode()
    lines = text.splitlines()
    assert lines[0] == "variant,time,x,y,z" and text.endswith("\n") and len(lines) == 1 + n + edge.size + 2
    rows = [line.split(",") for line in lines[1:]]
    assert [r[0] for r in rows] == ["a"] * n + ["b"] * edge.size + ["c"] * 2 and all(len(r) == 5 for r in rows)
    values = np.array([[float(x) for x in r[1:]] for r in rows])
    exact = np.full_like(values, np.nan)
    exact[:n, :3] = np.column_stack([a.series["time"], a.series["x"], a.series["y"]])
    exact[n:n + edge.size, 0], exact[n:n + edge.size, 3] = b.series["time"], edge
    exact[-2:, 0], exact[-2:, 1], exact[-2:, 3] = [0.0, 1.0], [np.inf, -np.inf], [np.nan, 3.0]
    rounded = np.array([v if not 1e-13 <= abs(v) < 1e32 else float("%.10g" % v)
                        for v in exact.ravel().tolist()]).reshape(exact.shape)
    np.testing.assert_array_equal(values, rounded)  # nan where nan
    assert (np.abs(wide) < 1e-13).any() and (np.abs(wide) >= 1e32).any()  # both ends covered
    assert np.array_equal(np.signbit(values[n:n + 2, 3]), [False, True])  # -0.0 stays -0.0
    assert max(len(x) for r in rows[:n] for x in r[2:]) <= 24  # short: 10 digits, not 17


def test_timeseries_csv_quotes_column_names_with_commas(tmp_path):
    """FMU variable names may hold commas (an FMI 3 array element m[1, 2], FMI 2 T[1,2]) or quotes:
    the header quotes them (RFC 4180), so every row has as many fields as the header."""
    import csv
    from cosim.results import timeseries
    from cosim.results.metrics import Window
    from cosim.results.run import Run
    window = Window(0, 1, 0.0, 1.0, 0.0, 1.0, True)
    names = ["time", "fmu.m[1, 2]", 'fmu.say"hi"', "fmu.T[1,2]"]
    run = Run("base", {n: np.array([0.0, 1.5]) for n in names}, {}, window)
    path = tmp_path / "t.csv"
    path.write_bytes(b"".join(timeseries.timeseries_csv_blocks([run])))
    with path.open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["variant", *names] and all(len(r) == 5 for r in rows)
    assert rows[2] == ["base", "1.5", "1.5", "1.5", "1.5"]


def test_metrics_of_an_analytic_cycle():
    from cosim.results.metrics import _Averages, last_cycle
    t = np.linspace(0.0, 2.0, 2001)
    angle = 2 * np.pi * t  # two revolutions
    w = last_cycle(t, angle)
    assert w.complete and w.start_time == pytest.approx(1.0) and w.end_time == pytest.approx(2.0)
    avg = _Averages(t[w.start:w.stop + 1])
    assert avg.rms(np.sin(angle[w.start:w.stop + 1])) == pytest.approx(1 / math.sqrt(2), rel=1e-6)


COUPLED = """name: plan-check
mechanism:
  type: slider-crank
  crank: {{length: 50 mm, mass: 0.85 kg, inertia: 772.66 kg*mm^2, com: 0 mm}}
  rod: {{length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}}
  slider: {{mass: 1.5 kg}}
fmus:
  cylinder: {{path: {fmu}, parameters: {{V_dead: 62 cm^3, x_top: 218 mm}}}}
connections:
{connections}
drive: {{type: constant-speed, speed: 50 rad/s}}
simulation: {{duration: 0.05 s, output_step: 1 ms}}
"""
GOOD = "  - [mechanism.slider_position, cylinder.x]\n  - [mechanism.slider_velocity, cylinder.v]\n" \
       "  - [cylinder.F_piston, mechanism.slider_force]"


def coupled(tmp_path, connections=GOOD):
    path = tmp_path / "c.yaml"
    path.write_text(COUPLED.format(fmu=ROOT / "fmus/CompressorStage.fmu", connections=connections))
    return path


@pytest.mark.parametrize("connections, message", [
    ("  - [mechanism.slider_position, cylinder.nope]", r"connections\[0\]: 'cylinder.nope': FMU 'cylinder' has no variable 'nope'"),
    ("  - [cylinder.x, mechanism.slider_force]", r"connections\[0\]: 'cylinder.x': causality mismatch"),
    ("  - [mechanism.slider_velocity, cylinder.x]", r"connections\[0\]: unit mismatch, mechanism.slider_velocity"),
    ("  - [cylinder.p_cyl, mechanism.slider_force]", r"connections\[0\]: unit mismatch"),
    ("  - [mechanism.crank_angle, motor.w]", r"no FMU named 'motor'"),
    ("  - [mechanism.slider_position, cylinder.x]\n  - [mechanism.slider_position, cylinder.x]", r"already driven by connections\[0\]"),
])
def test_plan_checks_name_the_connection(tmp_path, connections, message):
    with pytest.raises(ScenarioError, match=message):
        cosim.load(coupled(tmp_path, connections))


def test_one_evaluation_of_the_coupled_system(tmp_path):
    """At t = 0 (TDC) the FMU sees the mechanism's slider state and its piston force is the gauge
    cylinder pressure times the bore area, acting on the slider."""
    from cosim.engine.coupled import CoupledSystem
    system = cosim.load(coupled(tmp_path)).system()
    with CoupledSystem(system) as cs:
        signals, _, dy, recorded = cs.evaluate(0.0, cs.initial_state(), record=True)
    assert signals["mechanism.slider_position"] == pytest.approx(0.218)  # l1 + l2 at TDC
    assert signals["mechanism.slider_velocity"] == pytest.approx(0.0, abs=1e-12)
    area = math.pi / 4 * 0.06 ** 2
    assert recorded["cylinder.F_piston"] == pytest.approx(-(recorded["cylinder.p_cyl"] - 1.013e5) * area, rel=1e-9)
    assert signals["mechanism.slider_force"] == recorded["cylinder.F_piston"]
    assert dy.shape == (cs.size,) and np.all(np.isfinite(dy))
