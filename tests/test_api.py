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
    c = scenario.run("conventional", spring={"stiffness": "1250 N/m", "preload": "auto"})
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
    """The README's scripting example, executed as written."""
    text = (ROOT / "README.md").read_text()
    block = re.search(r"## Scripting from Python.*?```python\n(.*?)```", text, re.S)
    assert block, "README has no Python example"
    namespace: dict = {}
    exec(compile(block.group(1), "README.md", "exec"), namespace)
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
