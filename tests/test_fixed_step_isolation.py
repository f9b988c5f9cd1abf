"""Silent crashes, hangs and terminate requests under the fixed-step master (issue 34, items 9 and 10).

An SSP component or a `master: fixed-step` scenario FMU whose doStep segfaults or never returns ended
cosim (signal 11, nothing written) or ran until killed; with process isolation (`cosim run X.ssp
--isolation process`, `simulation.isolation: process`) the run ends incomplete, exit 1, one line naming
the FMU, its call and the time, every communication point before the fault written. A terminate request
inside an SSP run (FMI 2: Discard with fmi2Terminated; FMI 3: terminateSimulation) exited 1 and wrote
nothing; now the run is complete up to the request, as the scenario master's.

FMUs: tests/data/faulty_cs (FMI 2 CS: y is the FMU's time; `mode` 1 a null write, 2 an endless loop, 3
fmi2Error in fmi2DoStep from `fault_time`), tests/data/counter_cs (whole seconds, terminates at `stop_at`, Stair's
behaviour), tests/data/bouncing_ball3 (FMI 3, terminates at the first bounce with max_bounces 1), with
the integrator and gain of test_ssp in a loop beside them."""

from __future__ import annotations

import glob
import json

import numpy as np
import pytest

from conftest import MECHANISM_YAML, _c_fmu_fixture, bounce_times, read_timeseries, run_cli
from test_ssp import component, connector, decay_system, gain_fmu, integrator_fmu, libcosim_run, package, ssd  # noqa: F401
import cosim

faulty_fmu = _c_fmu_fixture("faulty_cs", "faulty_cs", "Faulty.fmu")

#: the communication step of the SSP runs [s] and the time of the fault [s]
STEP, FAULT_TIME = 0.01, 0.3


def faulty_ssp(tmp_path, mode: int, integrator_fmu, gain_fmu, faulty_fmu, name: str = "faulty"):
    """The decay loop of test_ssp (integrator <-> gain) and a component `name` of the faulty FMU."""
    parameters = (f'<ssv:Parameter name="mode"><ssv:Real value="{mode}"/></ssv:Parameter>'
                  f'<ssv:Parameter name="fault_time"><ssv:Real value="{FAULT_TIME}"/></ssv:Parameter>')
    text = decay_system().replace("</ssd:Elements>", component(name, "resources/Faulty.fmu", connector("y", "output"),
                                                                parameters) + "</ssd:Elements>")
    return package(tmp_path / f"mode{mode}.ssp", text, {"resources/Integrator.fmu": integrator_fmu,
                                                        "resources/Gain.fmu": gain_fmu, "resources/Faulty.fmu": faulty_fmu})


def written(out) -> tuple[dict, np.ndarray, list[str]]:
    """summary.json, the time series and its header of a `cosim run X.ssp` folder."""
    summary = json.loads((out / "summary.json").read_text())
    header = (out / "timeseries.csv").read_text().splitlines()[0].split(",")
    return summary, np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1, usecols=range(1, len(header)),
                               ndmin=2), header[1:]


def test_the_faulty_fmu_is_valid(faulty_fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(faulty_fmu)) == []


@pytest.mark.parametrize("mode, what", [(1, "crashed with signal 11 (SIGSEGV) in doStep"),
                                        (2, "hung in doStep")])
def test_an_ssp_component_that_crashes_or_hangs_under_process_isolation(mode, what, tmp_path, integrator_fmu,
                                                                        gain_fmu, faulty_fmu):
    """`cosim run X.ssp --isolation process`: exit 1, one line naming the component, its file, the call
    and the time of the step; every communication point before the fault (t = 0 .. 0.3 s: the step from
    0.3 s is the one that fails) written, equal to the same system's run without the fault, bit for bit;
    the summary incomplete; the folders the FMUs were extracted to removed."""
    before = set(glob.glob("/tmp/cosim-faulty-*"))
    out = tmp_path / "out"
    done = run_cli("run", str(faulty_ssp(tmp_path, mode, integrator_fmu, gain_fmu, faulty_fmu)), "--out", str(out),
                   "--isolation", "process", "--fmu-timeout", "2", "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 1 and len(lines) == 1, done.stderr
    assert f"component 'faulty' (Faulty.fmu) {what} from t = 0.3 s (h = 0.01 s)" in lines[0], lines[0]
    if mode == 2:
        assert "no return within 2 s (--fmu-timeout)" in lines[0]
    summary, data, header = written(out)
    assert summary["status"] == "incomplete" and summary["error"] in lines[0]
    assert summary["master"]["isolation"] == "process"
    np.testing.assert_array_equal(data[:, 0], np.arange(31) * STEP)  # libcosim's t_k = k h, to the last point
    good = tmp_path / "good"
    assert run_cli("run", str(faulty_ssp(tmp_path, 0, integrator_fmu, gain_fmu, faulty_fmu)), "--out", str(good),
                   "-q").returncode == 0
    _, reference, reference_header = written(good)
    assert header == reference_header and len(reference) == 101
    np.testing.assert_array_equal(data, reference[:31])
    np.testing.assert_allclose(data[:, header.index("faulty.y")], data[:, 0], rtol=0, atol=1e-15)  # y(t_k) = t_k
    assert set(glob.glob("/tmp/cosim-faulty-*")) <= before


@pytest.mark.parametrize("isolation", ["none", "process"])
def test_a_failed_ssp_step_keeps_the_points_before_it(isolation, tmp_path, integrator_fmu, gain_fmu, faulty_fmu):
    """A doStep that returns fmi2Error (from t = 0.3 s) ended an SSP run with nothing written: now the
    run is incomplete with the points t = 0 .. 0.3 s, exit 1, one line naming the FMU and the step."""
    out = tmp_path / "out"
    done = run_cli("run", str(faulty_ssp(tmp_path, 3, integrator_fmu, gain_fmu, faulty_fmu)), "--out", str(out),
                   "--isolation", isolation, "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 1 and len(lines) == 1, done.stderr
    assert "stopped at t = 0.3 s: FMU 'faulty': step from t = 0.3 s (h = 0.01 s) failed with status 3" in lines[0]
    summary, data, _ = written(out)
    assert summary["status"] == "incomplete"
    np.testing.assert_array_equal(data[:, 0], np.arange(31) * STEP)


def test_process_isolation_gives_the_ssp_runs_own_numbers(tmp_path, integrator_fmu, gain_fmu, faulty_fmu):
    """A well-behaved system gives the same series in a child process as in cosim's own, bit for bit."""
    ssp = faulty_ssp(tmp_path, 0, integrator_fmu, gain_fmu, faulty_fmu)
    direct = cosim.run_ssp(ssp, master="gauss-seidel")
    isolated = cosim.run_ssp(ssp, master="gauss-seidel", isolation="process", fmu_timeout=5.0)
    assert direct.complete and isolated.complete and isolated.info["master"]["isolation"] == "process"
    assert list(direct.series) == list(isolated.series) and len(direct.series["time"]) == 101
    for k in direct.series:
        np.testing.assert_array_equal(isolated.series[k], direct.series[k])


SCENARIO = "name: faulty-scenario\n" + MECHANISM_YAML.replace("{", "{{").replace("}", "}}") + """\
fmus:
  faultyscn: {{path: {fmu}, parameters: {{mode: {mode}, fault_time: 0.3 s}}}}
connections: []
drive: {{type: constant-speed, speed: 25 rad/s}}
simulation: {{duration: 1 s, output_step: 10 ms, master: fixed-step{isolation}}}
"""


@pytest.mark.parametrize("mode, what", [(1, "crashed with signal 11 (SIGSEGV) in doStep"),
                                        (2, "hung in doStep")])
def test_a_fixed_step_scenario_fmu_that_crashes_or_hangs_under_process_isolation(mode, what, tmp_path, faulty_fmu):
    """`simulation.isolation: process` acts under `master: fixed-step` (it was refused at load): exit 1, one
    line naming the FMU, the call and the time; the samples t = 0 .. 0.3 s written and equal to the
    fault-free run's; the summary incomplete."""
    isolation = ", isolation: process, fmu_timeout: 2 s"
    path = tmp_path / "faulty.yaml"
    path.write_text(SCENARIO.format(fmu=faulty_fmu, mode=mode, isolation=isolation))
    before = set(glob.glob("/tmp/cosim-faultyscn-*"))
    done = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 1 and len(lines) == 1, done.stderr
    assert f"FMU 'faultyscn' (Faulty.fmu) {what} from t = 0.3 s (h = 0.01 s)" in lines[0], lines[0]
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["status"] == "incomplete" and summary["variants"]["base"]["reached_time"] == pytest.approx(0.3)
    assert set(glob.glob("/tmp/cosim-faultyscn-*")) <= before
    series = read_timeseries(tmp_path / "out")["base"]
    good = tmp_path / "good.yaml"
    good.write_text(SCENARIO.format(fmu=faulty_fmu, mode=0, isolation=""))
    run = cosim.load(good).run()
    assert run.complete and len(run.series["time"]) == 101
    np.testing.assert_allclose(series["time"], np.arange(31) * STEP, rtol=0, atol=1e-12)
    np.testing.assert_allclose(series["faultyscn.y"], run.series["faultyscn.y"][:31], rtol=1e-9)  # the CSV's digits
    np.testing.assert_allclose(series["faultyscn.y"], series["time"], rtol=0, atol=1e-9)


def test_a_fixed_step_scenario_runs_the_same_under_process_isolation(tmp_path, faulty_fmu):
    path = tmp_path / "good.yaml"
    path.write_text(SCENARIO.format(fmu=faulty_fmu, mode=0, isolation=", isolation: process"))
    isolated = cosim.load(path).run()
    path.write_text(SCENARIO.format(fmu=faulty_fmu, mode=0, isolation=""))
    direct = cosim.load(path).run()
    assert isolated.complete and direct.complete
    for k in ("time", "faultyscn.y", "faultyscn.steps", "torque"):
        np.testing.assert_array_equal(isolated.series[k], direct.series[k])


# ---------------------------------------------------------------------------- terminate requests

counter_fmu = _c_fmu_fixture("counter_cs", "counter_cs", "CounterCS.fmu")


def stair_ssp(tmp_path, counter_fmu):
    """A whole-second counter asking to terminate once it counts 3 (fmi2Discard, fmi2Terminated, last
    successful time 3 s), in a 5 s run of 0.1 s steps: the Reference FMU Stair's behaviour."""
    text = ssd(component("stair", "resources/Counter.fmu", connector("level", "output")
                         + connector("count", "output", type_="Integer"),
                         '<ssv:Parameter name="stop_at"><ssv:Integer value="3"/></ssv:Parameter>'), "", stop=5.0, step=0.1)
    return package(tmp_path / "stair.ssp", text, {"resources/Counter.fmu": counter_fmu})


def test_an_fmi2_terminate_request_ends_an_ssp_run_complete(tmp_path, counter_fmu):
    """The step to 3 s is made, then the FMU asks to terminate: the run is complete with every point up to
    and including 3 s (count = floor(t)), exit 0, results written, the request in the summary; the same
    in a child process. libcosim gives the same points and drops the one at the request."""
    ssp = stair_ssp(tmp_path, counter_fmu)
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out))
    assert done.returncode == 0 and done.stderr == "", done.stderr
    assert "ended early: FMU 'stair' asked to terminate at t = 3 s" in done.stdout
    summary, data, header = written(out)
    assert summary["status"] == "complete" and summary["terminated"] == "FMU 'stair' asked to terminate at t = 3 s"
    t = np.round(np.arange(31) * 0.1, 12)
    np.testing.assert_array_equal(data[:, 0], t)
    np.testing.assert_array_equal(data[:, header.index("stair.count")], np.floor(t + 1e-9))
    isolated = cosim.run_ssp(ssp, isolation="process")
    assert isolated.complete and isolated.message == "complete: FMU 'stair' asked to terminate at t = 3 s"
    np.testing.assert_array_equal(isolated.series["time"], data[:, 0])
    theirs = libcosim_run(ssp, 5.0, [("stair", "level")], tmp_path)[("stair", "level")]
    np.testing.assert_allclose(theirs[0], t[:-1], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(theirs[1], data[:-1, header.index("stair.level")])


def test_an_fmi3_terminate_request_ends_an_ssp_run_complete(tmp_path, bouncing_ball3_fmu):
    """The FMI 3 ball asks to terminate at its first bounce, t1 = sqrt(2 h0 / g) = 0.63855 s, inside the
    step from 0.63 s: the run is complete with the points before it, equal to simulate_fmu's (whose last
    row, at 0.64 s, holds the ball at the request: a value of t1, not of 0.64 s, so not kept here)."""
    import fmpy
    parameters = ('<ssv:Parameter name="h0"><ssv:Float64 value="2.0"/></ssv:Parameter>'
                  '<ssv:Parameter name="max_bounces"><ssv:Int32 value="1"/></ssv:Parameter>')
    text = ssd(component("ball", "resources/Ball3.fmu", connector("h", "output", type_="Float64"), parameters), "",
               stop=2.0, version="2.0").replace('<ssv:ParameterSet version="1.0"', '<ssv:ParameterSet version="2.0"')
    ssp = package(tmp_path / "ball.ssp", text, {"resources/Ball3.fmu": bouncing_ball3_fmu})
    run = cosim.run_ssp(ssp)
    t1 = bounce_times(1)[0]
    assert run.complete and run.message == f"complete: FMU 'ball' asked to terminate at t = {t1:.6g} s", run.message
    assert run.series["time"][-1] <= t1 < run.series["time"][-1] + STEP
    theirs = fmpy.simulate_fmu(str(bouncing_ball3_fmu), fmi_type="CoSimulation", stop_time=2.0, step_size=STEP,
                               output_interval=STEP, start_values={"h0": 2.0, "max_bounces": 1}, output=["h"])
    np.testing.assert_allclose(run.series["time"], theirs["time"][:-1], rtol=0, atol=1e-14)
    np.testing.assert_allclose(run.series["ball.h"], theirs["h"][:-1], rtol=1e-12, atol=1e-12)


# ---------------------------------------------------------------------------- options

def test_the_isolation_options_are_checked(tmp_path, integrator_fmu, gain_fmu, faulty_fmu):
    """--isolation and --fmu-timeout act on an SSP system only (a scenario has its simulation keys), the
    timeout with --isolation process only; a timeout that is not positive is one line, exit 2, nothing
    written."""
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO.format(fmu=faulty_fmu, mode=0, isolation=""))
    out = tmp_path / "out"
    for target, args, words in [
            (path, ["--isolation", "process"], "--isolation and --fmu-timeout are for an SSP system; a scenario sets "
                                               "simulation.isolation and simulation.fmu_timeout"),
            (faulty_ssp(tmp_path, 0, integrator_fmu, gain_fmu, faulty_fmu), ["--isolation", "process", "--fmu-timeout",
                                                                             "0"], "the FMU timeout 0 s is not a positive time"),
            (path, ["--isolation", "thread"], "argument --isolation: invalid choice: 'thread'"),
            (faulty_ssp(tmp_path, 0, integrator_fmu, gain_fmu, faulty_fmu), ["--fmu-timeout", "5"],
             "--fmu-timeout acts with --isolation process only")]:
        done = run_cli("run", str(target), "--out", str(out), *args)
        lines = [x for x in done.stderr.splitlines() if x.strip()]
        assert done.returncode == 2 and len(lines) == 1 and words in lines[0], done.stderr
        assert not out.exists()
