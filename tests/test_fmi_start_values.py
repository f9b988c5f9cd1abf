"""The calling sequence up to initialisation and the read-back of what cosim set (issue 34, item 2).

libcosim's crane demo (20-sim FMUs) binds mt0_init = 69; cosim set it before fmi2SetupExperiment, the FMU
reset its parameters there and the run reported complete with the FMU's default 0 where libcosim gives 69.
cosim now follows simulate_fmu's order (FMI 2: instantiate, fmi2SetupExperiment, set the values,
fmi2EnterInitializationMode; FMI 3: instantiate, set, fmi3EnterInitializationMode with the experiment) in
both masters, and after initialisation reads back every parameter and exact start value it set: one that
did not hold ends the run in one line naming the FMU, its file, the variable, the value set and the value held.

The FMU is hand-written (tests/data/reset_cs): fmi2SetupExperiment puts every parameter and the start of
its state x back to its defaults, as 20-sim does; fmi2EnterInitializationMode clamps gain to 10, n to 5 and
cuts tag to 3 characters; its Integer output `calls` logs the calling sequence, one digit per change of
call (1 instantiate, 2 setup experiment, 3 set, 4 enter initialisation mode, 5 exit it, 6 step)."""

from __future__ import annotations

import re
import textwrap

import numpy as np
import pytest

import cosim
from conftest import MECHANISM_YAML, _c_fmu_fixture, run_cli
from cosim.errors import FMUError, SimulationError
from test_ssp import component, connection, connector, gain_fmu, integrator_fmu, libcosim_run, package, ssd

reset_fmu = _c_fmu_fixture("reset_cs", "reset_cs", "Reset.fmu")
reset3_fmu = _c_fmu_fixture("reset3", "reset3", "Reset3.fmu")

#: simulate_fmu's and cosim's FMI 2 sequence: instantiate, setup experiment, set, enter, exit, step
SEQUENCE = 123456

#: values every clamp lets through
HOLDING = {"mt0_init": 69.0, "gain": 2.0, "x": 1.5, "n": 3, "tag": "abc"}


def _parameters(values: dict) -> str:
    """ssv:Parameters of the reset FMU's values (Real, Integer, String by the variable)."""
    kinds = {"n": "Integer", "tag": "String"}
    return "".join(f'<ssv:Parameter name="{k}"><ssv:{kinds.get(k, "Real")} value="{v}"/></ssv:Parameter>'
                   for k, v in values.items())


def reset_ssp(tmp_path, fmu, values: dict, name: str = "crane"):
    """An SSP of the reset FMU alone, `values` bound by an ssv parameter set, 4 steps of 0.25 s."""
    connectors = (connector("limit", "output") + connector("x", "output")
                  + connector("calls", "output", type_="Integer") + connector("n_out", "output", type_="Integer"))
    text = ssd(component("crane", "resources/Reset.fmu", connectors, _parameters(values)), "", stop=1.0, step=0.25,
               name=name)
    return package(tmp_path / f"{name}.ssp", text, {"resources/Reset.fmu": fmu})


def test_the_reset_fmu_is_valid_and_holds_with_simulate_fmus_sequence(reset_fmu):
    """fmpy's simulate_fmu (setup experiment, then the start values) keeps mt0_init = 69: the reference."""
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(reset_fmu)) == []
    r = simulate_fmu(str(reset_fmu), stop_time=1.0, step_size=0.25, output_interval=0.25, start_values=HOLDING,
                     output=["limit", "x", "calls", "n_out"])
    np.testing.assert_array_equal(r["limit"], 69.0)
    np.testing.assert_array_equal(r["x"], 1.5 + 2.0 * r["time"])
    assert list(r["calls"]) == [12345] + [SEQUENCE] * 4


def test_an_ssp_parameter_holds_as_in_simulate_fmu_and_libcosim(tmp_path, reset_fmu):
    """The crane demo's case: cosim run X.ssp binds mt0_init = 69 and the FMU's output is 69 at every
    point, as simulate_fmu's and libcosim's; x = 1.5 + 2 t exactly (gain 2, x's start 1.5 held too)."""
    ssp = reset_ssp(tmp_path, reset_fmu, HOLDING)
    ours = cosim.run_ssp(ssp)
    assert ours.complete, ours.message
    t = ours.series["time"]
    np.testing.assert_array_equal(ours.series["crane.limit"], 69.0)
    np.testing.assert_array_equal(ours.series["crane.x"], 1.5 + 2.0 * t)
    np.testing.assert_array_equal(ours.series["crane.n_out"], 3)
    assert list(ours.series["crane.calls"]) == [12345] + [SEQUENCE] * 4
    from fmpy import simulate_fmu
    reference = simulate_fmu(str(reset_fmu), stop_time=1.0, step_size=0.25, output_interval=0.25,
                             start_values=HOLDING, output=["limit", "x", "calls", "n_out"])
    for name in ("limit", "x", "calls", "n_out"):
        np.testing.assert_array_equal(ours.series[f"crane.{name}"], reference[name])
    theirs = libcosim_run(ssp, 1.0, [("crane", "limit"), ("crane", "calls")], tmp_path)
    times, limit = theirs[("crane", "limit")]
    np.testing.assert_array_equal(times, t)
    np.testing.assert_array_equal(limit, 69.0)
    # libcosim 0.0.6 sets the values before fmi2SetupExperiment and again in initialisation mode (1 3 2 4 3 5):
    # the second set brings the parameters back (not x's start: its x here is 2 t)
    assert list(theirs[("crane", "calls")][1]) == [132435] + [1324356] * 4


def scenario(tmp_path, fmu, parameters: str, start: str = "{x: 1.5}", more: str = "", name: str = "crane",
             connections: str = "[[mechanism.slider_position, crane.u]]"):
    """A scenario of the reset FMU beside the slider-crank (its input u the slider position), 1 s."""
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"name: {name}\n" + MECHANISM_YAML + textwrap.dedent(f"""\
        fmus:
          crane: {{path: {fmu}, parameters: {parameters}, start: {start}}}
        connections: {connections}
        drive: {{type: constant-speed, speed: 10 rad/s}}
        simulation: {{duration: 1 s, output_step: 0.25 s{more}}}
        """))
    return path


@pytest.mark.parametrize("more", ["", ", master: fixed-step", ", isolation: process"])
def test_a_scenario_parameter_holds_in_both_masters(tmp_path, reset_fmu, more):
    """The same FMU in a scenario: the error-controlled master (in this process and in a child), and the
    fixed-step master: mt0_init, gain, n, tag and x's start hold, the call log is simulate_fmu's."""
    run = cosim.load(scenario(tmp_path, reset_fmu, "{mt0_init: 69, gain: 2, n: 3, tag: abc}", more=more)).run()
    assert run.complete, run.message
    s, t = run.series, run.series["time"]
    np.testing.assert_array_equal(s["crane.limit"], 69.0)
    np.testing.assert_allclose(s["crane.x"], 1.5 + 2.0 * t, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(s["crane.n_out"], 3)
    assert s["crane.y"][0] == 2.0 * s["slider_position"][0]  # y = gain u, with u connected at initialisation
    # instantiate, setup, set, enter, exit, then inputs set (3) and steps (6) alternating, 9 digits at most
    assert str(int(s["crane.calls"][-1])).startswith("12345") and "2" not in str(int(s["crane.calls"][-1]))[2:]
    assert run.info["fmu_parameters"]["crane"]["mt0_init"] == 69.0


@pytest.mark.parametrize("values, line", [
    ({"gain": 12.0}, "parameter gain was set to 12 but holds 10"),
    ({"gain": 10.5, "n": 7}, "parameter gain was set to 10.5 but holds 10; parameter n was set to 7 but holds 5"),
    ({"tag": "abcdef"}, "parameter tag was set to 'abcdef' but holds 'abc'"),
])
def test_a_clamped_ssp_parameter_ends_the_run_in_one_line(tmp_path, reset_fmu, values, line):
    """The FMU clamps gain to 10, n to 5 and cuts tag to 3 characters at fmi2EnterInitializationMode: the
    read-back after initialisation ends `cosim run X.ssp` with exit 1 and one line naming the FMU, its
    file, each variable, the value set and the value held; no results are written."""
    ssp = reset_ssp(tmp_path, reset_fmu, {**HOLDING, **values})
    out = tmp_path / "out"
    proc = run_cli("run", str(ssp), "--out", str(out))
    assert proc.returncode == 1, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in proc.stderr
    assert "FMU 'crane'" in lines[0] and "Reset.fmu" in lines[0] and line in lines[0], lines[0]
    assert not (out / "summary.json").exists() and not list(out.rglob("timeseries.csv"))


@pytest.mark.parametrize("more", ["", ", master: fixed-step", ", isolation: process"])
def test_a_clamped_scenario_value_fails_the_run_in_both_masters(tmp_path, reset_fmu, more):
    """gain 12 in a scenario: no run is reported, the one line names the FMU, the variable and both values;
    `cosim run` exits 1 with that line and writes nothing."""
    path = scenario(tmp_path, reset_fmu, "{mt0_init: 69, gain: 12}", more=more)
    line = "FMU 'crane': parameter gain was set to 12 but holds 10 after initialisation: Reset.fmu ignored, clamped or reset"
    with pytest.raises(SimulationError, match=line):
        cosim.load(path).run()
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"))
    assert proc.returncode == 1 and len(proc.stderr.strip().splitlines()) == 1 and line in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


def test_the_guard_catches_the_old_order(tmp_path, reset_fmu, monkeypatch):
    """Had cosim kept its old order (the values set before fmi2SetupExperiment, which resets them), the
    read-back would have ended the run naming mt0_init and x instead of reporting 0 as complete."""
    from cosim.fmi.instance import Fmi2Calls

    def old_order(self, set_values, tolerance, start_time, stop_time):
        set_values()
        self.raw.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
        self.raw.enterInitializationMode()

    monkeypatch.setattr(Fmi2Calls, "enter_initialization", old_order)
    with pytest.raises(FMUError) as caught:
        cosim.run_ssp(reset_ssp(tmp_path, reset_fmu, HOLDING))
    message = str(caught.value)
    assert "parameter mt0_init was set to 69 but holds 0" in message
    assert "start value of x was set to 1.5 but holds 0" in message
    assert "parameter gain was set to 2 but holds 1" in message and "parameter tag was set to 'abc' but holds ''" in message


# ---------------------------------------------------------------------------- FMI 3

BIG = 2 ** 60 + 1  #: beyond a double's 53 bits: an Int64 compared as a float would not see a change of 1


def test_fmi3_values_are_set_before_fmi3_enter_initialization_mode_as_simulate_fmu_does(tmp_path, reset3_fmu):
    """FMI 3 has no setup experiment: cosim sets the values in the instantiated state, then calls
    fmi3EnterInitializationMode with the experiment (the log 1 3 4 5, simulate_fmu's). The read-back holds a
    Float32 set from a double (0.1 as a float), an Int64 beyond 2^53 and a Float64 array."""
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(reset3_fmu)) == []
    values = {"p": 69.0, "f": 0.1, "big": BIG, "w": [0.5, 0.25]}
    reference = simulate_fmu(str(reset3_fmu), stop_time=1.0, step_size=0.25, output_interval=0.25,
                             start_values=values, output=["y", "calls", "big_mod", "f_out"])
    for more in ("", ", master: fixed-step"):
        run = cosim.load(scenario(tmp_path, reset3_fmu, "{p: 69, f: 0.1, big: %d, w: [0.5, 0.25]}" % BIG, "{}",
                                  more, connections="[]")).run()
        assert run.complete, run.message
        s = run.series
        assert s["crane.calls"][0] == reference["calls"][0] == 1345
        assert s["crane.calls"][-1] == reference["calls"][-1] == 13456
        np.testing.assert_array_equal(s["crane.y"], 69.0)
        np.testing.assert_array_equal(s["crane.big_mod"], BIG % 1000003)
        np.testing.assert_array_equal(s["crane.f_out"], np.float32(0.1))
        np.testing.assert_array_equal(reference["f_out"], np.float32(0.1))


@pytest.mark.parametrize("values, line", [
    ("{f: 2}", "parameter f was set to 2 but holds 1"),
    ("{big: %d}" % (2 ** 62 + 1), "parameter big was set to 4611686018427387905 but holds 4611686018427387904"),
    ("{w: [0.5, 3]}", "parameter w was set to [0.5, 3] but holds [0.5, 1]"),
])
def test_a_clamped_fmi3_value_ends_the_run(tmp_path, reset3_fmu, values, line):
    """The FMI 3 FMU clamps f, big and w's elements at fmi3EnterInitializationMode: the read-back names
    each, with the value set and the value held (an Int64 exactly, an array element by element)."""
    loaded = cosim.load(scenario(tmp_path, reset3_fmu, values, "{}", connections="[]"))
    with pytest.raises(SimulationError, match=re.escape(f"FMU 'crane': {line} after initialisation: Reset3.fmu")):
        loaded.run()


def test_a_connected_tunable_parameter_is_not_read_back_against_its_binding(tmp_path, integrator_fmu, gain_fmu):
    """An SSP may connect an output into a tunable parameter that an ssv also binds: the master sets the
    connected value in initialisation mode, so the read-back leaves it out (it is not the value the FMU must
    keep). The integrator's x (x0 = 2 m, held: its rate u is 0; 2000 mm, times the transformation's 0.001)
    drives the gain's k, bound to -2: the run completes and y = k u = 2 at every point (u bound to 1)."""
    text = ssd(component("integrator", "resources/Integrator.fmu", connector("u", "input") + connector("x", "output"),
                         '<ssv:Parameter name="x0"><ssv:Real value="2.0"/></ssv:Parameter>')
               + component("gain", "resources/Gain.fmu",
                           connector("k", "parameter") + connector("u", "input") + connector("y", "output"),
                           '<ssv:Parameter name="k"><ssv:Real value="-2.0"/></ssv:Parameter>'
                           '<ssv:Parameter name="u"><ssv:Real value="1.0"/></ssv:Parameter>'),
               connection("integrator.x", "gain.k", 0.001), stop=0.5, step=0.25)
    ssp = package(tmp_path / "tuned.ssp", text, {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    run = cosim.run_ssp(ssp)
    assert run.complete, run.message
    np.testing.assert_array_equal(run.series["gain.y"], 2.0)
