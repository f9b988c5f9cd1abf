"""The exporter's `when` clauses: Modelica `when ... reinit` becomes FMI 3 event indicators and
transitions (casadi's DaeBuilder, with cosim's patch that fires every armed indicator at an event)."""

import textwrap
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

import cosim
from conftest import MECHANISM_YAML, bounce_times
from cosim.fmu_build.export import build_fmu
from cosim.fmu_build.flatten import ModelicaExportError, flatten, read_package, translate_events

BALL = textwrap.dedent("""\
    within T;
    model Ball "bouncing ball"
      parameter Real e(unit="1") = 0.7 "restitution";
      parameter Real g(unit="m/s2") = 9.81 "gravity";
      Real h(unit="m", start = 2, fixed = true) "height";
      Real v(unit="m/s", start = 0, fixed = true) "velocity";
      output Real height(unit="m") "height";
    equation
      der(h) = v;
      der(v) = -g;
      height = h;
      when h < 0 then
        reinit(v, -e*pre(v));
      end when;
    end Ball;
    """)
#: an if-expression's relation is an event indicator unless it is inside noEvent
STEP = textwrap.dedent("""\
    within T;
    model Step "an output that steps when a clock passes 1.25"
      Real x(unit="1", start = 0, fixed = true) "clock";
      output Real y(unit="1") "0, then 2";
      output Real quiet(unit="1") "the same without an event";
    equation
      der(x) = 1;
      y = if x > 1.25 then 2 else 0;
      quiet = if noEvent(x > 1.25) then 2 else 0;
      annotation(Documentation(info="<html>if x > 3 then nothing: documentation is not Modelica</html>"));
    end Step;
    """)
#: two switches that must both flip at t = 1: a second event at the same instant must not be lost
TWINS = textwrap.dedent("""\
    within T;
    model Twins "two switches crossing together"
      Real x(unit="1", start = 0, fixed = true) "clock";
      Real a(unit="1", start = 0, fixed = true) "first switch";
      Real b(unit="1", start = 1, fixed = true) "second switch";
      output Real sum(unit="1") "a + 2 b";
    equation
      der(x) = 1;
      der(a) = 0;
      der(b) = 0;
      sum = a + 2*b;
      when x > 1 then
        reinit(a, 1);
      end when;
      when 1 - x < 0 then
        reinit(b, 0);
      end when;
    end Twins;
    """)


@pytest.fixture(scope="module")
def package(tmp_path_factory):
    folder = tmp_path_factory.mktemp("modelica") / "T"
    folder.mkdir()
    (folder / "package.mo").write_text("package T\nend T;\n")
    (folder / "Ball.mo").write_text(BALL)
    (folder / "Twins.mo").write_text(TWINS)
    (folder / "Step.mo").write_text(STEP)
    tree = read_package(folder)
    out = folder.parent / "fmus"
    return {name: build_fmu(flatten(tree, f"T.{name}"), out / f"{name}.fmu", "0" * 64)
            for name in ("Ball", "Twins", "Step")}


def test_a_when_clause_becomes_an_event_indicator_and_a_transition(tmp_path, package):
    fmu = package["Ball"]
    assert validate_fmu(str(fmu)) == []
    path = tmp_path / "ball.yaml"
    path.write_text("name: exported-ball\n" + MECHANISM_YAML + textwrap.dedent(f"""\
        fmus:
          ball: {{path: {fmu}}}
        drive: {{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}}
        simulation: {{duration: 2.5 s, output_step: 0.5 ms, rtol: 1e-9, atol: 1e-10}}
        """))
    run = cosim.load(path).run()
    assert run.complete, run.message
    np.testing.assert_allclose(run.info["events"]["ball"]["state_changes"][:3], bounce_times(3), atol=1e-4)
    reference = simulate_fmu(str(fmu), stop_time=2.5, output=["height", "v"], output_interval=1e-3)
    bounces = reference["time"][1:][np.diff(reference["v"]) > 1.0]
    np.testing.assert_allclose(bounces[:3], bounce_times(3), atol=2e-3)


def test_events_at_the_same_instant_all_fire(tmp_path, package):
    """casadi 3.8 alone fires only the most negative indicator and disarms the others: b would stay 1."""
    result = simulate_fmu(str(package["Twins"]), stop_time=2.0, output=["sum"], output_interval=0.1)
    assert result["sum"][0] == 2.0 and result["sum"][-1] == 1.0  # a: 0 -> 1, b: 1 -> 0, both at t = 1


def test_an_if_relation_is_an_event_indicator_unless_in_no_event(tmp_path, package):
    """One indicator (x - 1.25, from y's if; none from quiet's noEvent, none from the documentation string):
    the run stops at the switch, t = 1.25 s exactly, where the solver would otherwise step across it."""
    from fmpy import read_model_description
    fmu = package["Step"]
    assert validate_fmu(str(fmu)) == []
    assert len(read_model_description(str(fmu)).eventIndicators) == 1
    path = tmp_path / "step.yaml"
    path.write_text("name: step\n" + MECHANISM_YAML + textwrap.dedent(f"""\
        fmus:
          s: {{path: {fmu}}}
        drive: {{type: constant-speed, speed: 10 rad/s}}
        simulation: {{duration: 2 s, output_step: 10 ms}}
        """))
    run = cosim.load(path).run()
    assert run.complete
    assert run.info["events"]["s"]["times"][0] == pytest.approx(1.25, abs=1e-9)
    np.testing.assert_array_equal(run.series["s.y"], run.series["s.quiet"])


@pytest.mark.parametrize("text, message", [
    ("equation\n  when x > 1 and y < 2 then\n    reinit(x, 0);\n  end when;\n", "one relation"),
    ("equation\n  when x > 1 then\n    y = 2;\n  end when;\n", "reinit"),
])
def test_unsupported_when_clauses_are_refused(text, message):
    with pytest.raises(ModelicaExportError, match=message):
        translate_events("model M\n  Real x;\n" + text + "end M;\n")


def test_models_without_when_are_left_alone():
    text = Path(__file__).resolve().parents[2].joinpath("Modelica/Cosim/CheckValve.mo").read_text()
    assert translate_events(text) == text


@pytest.mark.parametrize("speed", [10, 30, 60])
@pytest.mark.parametrize("tolerances", ["rtol: 1e-6, atol: 1e-8", "rtol: 1e-9, atol: 1e-10"])
def test_the_ball_never_fires_twice_at_a_bounce(tmp_path, package, speed, tolerances):
    """After a bounce the ball's height (not reinitialised) sits at or just below zero: whether the next step
    counts a second crossing must not hang on the last bit (it did on AMD EPYC, and the ball fell through
    the floor). Three bounces at the analytic times, the ball above the floor, with each drive speed and
    tolerance."""
    path = tmp_path / "ball.yaml"
    path.write_text("name: exported-ball\n" + MECHANISM_YAML + textwrap.dedent(f"""\
        fmus:
          ball: {{path: {package["Ball"]}}}
        drive: {{type: torque, stall_torque: 0.5 N*m, no_load_speed: {speed} rad/s}}
        simulation: {{duration: 2.5 s, output_step: 0.5 ms, {tolerances}}}
        """))
    run = cosim.load(path).run()
    assert run.complete, run.message
    np.testing.assert_allclose(run.info["events"]["ball"]["state_changes"], bounce_times(3), atol=1e-6)
    assert run.series["ball.height"].min() > -1e-6
