"""Gaps found by the end-to-end review of issue 34, one step off its paths, each with the class it must have:

- an inline ssv:ParameterSet whose ssv:Parameter elements sit straight in the set (no ssv:Parameters) was
  skipped without a word (the SSD schema leaves ssd:ParameterValues open): the run was complete with the
  FMU's default, mt0_init 0 where 69 was bound (WRONG); now one line, exit 2, nothing written;
- export-ssp's temporary was named .x.ssp.RANDOM.tmp, so one a killed export left (SIGKILL) stayed for
  ever beside the package; it is now .x.ssp.cosim-PID-....tmp, removed by the next export there (loss of
  tidiness, as run and sweep already do);
- summary.json of a run under the fixed-step master said solver.method LSODA, which it never used.
"""

import os
import zipfile

import pytest

from conftest import MECHANISM_YAML, build_c_fmu, run_cli

SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="t">
<ssd:System name="top"><ssd:Elements><ssd:Component name="R" source="resources/Reset.fmu">
<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
<ssv:ParameterSet version="1.0" name="p">{body}</ssv:ParameterSet>
</ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
</ssd:Component></ssd:Elements></ssd:System>
<ssd:DefaultExperiment startTime="0" stopTime="0.01"/>
</ssd:SystemStructureDescription>
"""
PARAMETER = '<ssv:Parameter name="mt0_init"><ssv:Real value="69"/></ssv:Parameter>'


@pytest.fixture(scope="module")
def reset_fmu(tmp_path_factory):
    return build_c_fmu("reset_cs", "reset_cs", tmp_path_factory.mktemp("reset") / "Reset.fmu")


def _package(path, fmu, body):
    with zipfile.ZipFile(path, "w") as z:
        z.writestr("SystemStructure.ssd", SSD.format(body=body))
        z.write(fmu, "resources/Reset.fmu")
    return path


def test_a_parameter_written_straight_into_an_inline_set_is_refused(tmp_path, reset_fmu):
    ssp, out = _package(tmp_path / "nw.ssp", reset_fmu, PARAMETER), tmp_path / "out"
    r = run_cli("run", str(ssp), "--step", "0.001", "--out", str(out))
    assert r.returncode == 2, r.stderr
    [line] = r.stderr.strip().splitlines()
    assert "nw.ssp" in line and "ssv:Parameter 'mt0_init'" in line and "inside ssv:ParameterSet is not read" in line
    assert not out.exists()


def test_the_same_parameter_inside_ssv_parameters_holds(tmp_path, reset_fmu):
    """The control: the schema's form sets mt0_init before initialisation, and it holds (limit = 69)."""
    ssp, out = _package(tmp_path / "ok.ssp", reset_fmu, f"<ssv:Parameters>{PARAMETER}</ssv:Parameters>"), tmp_path / "o"
    r = run_cli("run", str(ssp), "--step", "0.001", "--out", str(out))
    assert r.returncode == 0, r.stderr
    header, first = (out / "timeseries.csv").read_text().splitlines()[:2]
    assert float(first.split(",")[header.split(",").index("R.limit")]) == 69.0


def test_an_element_inside_ssv_parameters_other_than_a_parameter_is_refused(tmp_path, reset_fmu):
    body = f"<ssv:Parameters><ssv:Units/>{PARAMETER}</ssv:Parameters>"
    r = run_cli("run", str(_package(tmp_path / "u.ssp", reset_fmu, body)), "--step", "0.001",
                "--out", str(tmp_path / "o"))
    assert r.returncode == 2 and "inside ssv:Parameters is not read" in r.stderr, r.stderr


def _scenario(tmp_path, extra=""):
    path = tmp_path / "s.yaml"
    path.write_text("name: s\n" + MECHANISM_YAML + "drive: {type: constant-speed, speed: 22 rad/s}\n" + extra)
    return path


def test_export_ssp_names_its_temporary_as_cosim_s_own_and_clears_a_killed_one(tmp_path, monkeypatch):
    import cosim.ssp.export as export
    dead = 2 ** 22 + 12345  # above the default pid_max (2^22): no process has it
    stale = tmp_path / f".x.ssp.cosim-{dead}-abcd1234.tmp"
    stale.write_bytes(b"half a package")
    live = tmp_path / f".x.ssp.cosim-{os.getpid()}-efgh5678.tmp"  # a running export's: left alone
    live.write_bytes(b"in progress")
    seen = []
    publish = export.publish
    monkeypatch.setattr(export, "publish", lambda tmp, path: (seen.append(os.path.basename(tmp)), publish(tmp, path)))
    r = run_cli("export-ssp", str(_scenario(tmp_path)), "--out", str(tmp_path / "x.ssp"))
    assert r.returncode == 0, r.stderr
    assert not stale.exists() and live.exists()
    [name] = seen
    assert name.startswith(f".x.ssp.cosim-{os.getpid()}-") and name.endswith(".tmp")
    assert zipfile.ZipFile(tmp_path / "x.ssp").namelist()[0] == "SystemStructure.ssd"


def test_a_fixed_step_run_names_the_integration_it_used(tmp_path, cs_motor_fmu):
    """The CS DC motor driving the crank under the fixed-step master: the mechanism's state is stepped by
    classical Runge-Kutta (summary.json said LSODA, the unused simulation.method)."""
    from cosim.api import load
    f = tmp_path / "s.yaml"
    f.write_text("name: s\n" + MECHANISM_YAML + f"fmus: {{motor: {{path: {cs_motor_fmu}}}}}\n"
                 "connections: [[mechanism.crank_speed, motor.w], [motor.tau, mechanism.crank_torque]]\n"
                 "drive: {type: torque, initial_speed: 0 rad/s}\n"
                 "simulation: {master: fixed-step, duration: 0.01 s, output_step: 0.1 ms}\n")
    run = load(f).run()
    assert run.info["solver"]["method"] == "classical Runge-Kutta (order 4), fixed-step master"


TOP = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
  xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
  xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="t">
<ssd:System name="top"><ssd:Connectors><ssd:Connector name="x0" kind="parameter"><ssc:Real/></ssd:Connector>
</ssd:Connectors><ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters><ssv:Parameter name="x0"><ssv:Real value="7"/>
</ssv:Parameter></ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding>
</ssd:ParameterBindings><ssd:Elements><ssd:Component name="I" source="resources/IntegratorCS.fmu"><ssd:Connectors>
<ssd:Connector name="x0" kind="parameter"><ssc:Real/></ssd:Connector>
<ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector></ssd:Connectors></ssd:Component></ssd:Elements>
{connections}</ssd:System><ssd:DefaultExperiment startTime="0" stopTime="1"/></ssd:SystemStructureDescription>
"""


@pytest.fixture(scope="module")
def integrator_fmu(tmp_path_factory):
    return build_c_fmu("integrator_cs", "integrator_cs", tmp_path_factory.mktemp("int") / "IntegratorCS.fmu")


@pytest.mark.parametrize("connected", [True, False], ids=["passed-on", "orphan"])
def test_a_value_bound_to_a_system_connector_that_reaches_nothing_is_refused(tmp_path, integrator_fmu, connected):
    """OMSimulator's form (item 12) with its connection (x0 = 7 m reaches I.x0: x(0) = 7000 mm) and without
    one: the value acted on nothing and the run was complete with the FMU's default x0 = 1 m (WRONG)."""
    connections = ('<ssd:Connections><ssd:Connection startConnector="x0" endElement="I" endConnector="x0"/>'
                   "</ssd:Connections>") if connected else ""
    ssp, out = tmp_path / "s.ssp", tmp_path / "out"
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", TOP.format(connections=connections))
        z.write(integrator_fmu, "resources/IntegratorCS.fmu")
    r = run_cli("run", str(ssp), "--step", "0.5", "--out", str(out))
    if connected:
        assert r.returncode == 0, r.stderr
        header, first = (out / "timeseries.csv").read_text().splitlines()[:2]
        assert float(first.split(",")[header.split(",").index("I.x")]) == 7000.0
        return
    assert r.returncode == 2, r.stderr
    [line] = r.stderr.strip().splitlines()
    assert "s.ssp" in line and "parameter 'x0'" in line and "the top-level system" in line
    assert "no connection passes on to a component" in line
    assert not out.exists()


def test_a_value_that_does_not_hold_is_named_alike_in_an_isolated_ssp_run(tmp_path, reset_fmu):
    """Reset.fmu clamps gain to 10: one line, exit 1, nothing written, with and without --isolation process;
    the isolated run's line lacked 'x.ssp: component 'R' (resources/Reset.fmu)'."""
    body = '<ssv:Parameters><ssv:Parameter name="gain"><ssv:Real value="20"/></ssv:Parameter></ssv:Parameters>'
    ssp = _package(tmp_path / "x.ssp", reset_fmu, body)
    lines = []
    for options in ((), ("--isolation", "process")):
        out = tmp_path / f"out{len(options)}"
        r = run_cli("run", str(ssp), "--step", "0.001", "--out", str(out), *options)
        assert r.returncode == 1, r.stderr
        [line] = r.stderr.strip().splitlines()
        assert not out.exists()
        lines.append(line)
    assert lines[0] == lines[1]
    assert "x.ssp: component 'R' (resources/Reset.fmu)" in lines[1] and "gain was set to 20 but holds 10" in lines[1]


@pytest.mark.parametrize("signame, code", [("SIGTERM", 143)])  # SIGINT and SIGHUP take the same watch (7 s each)
def test_a_signal_ends_a_run_whose_fmu_hangs_without_isolation(tmp_path, signame, code):
    """Faulty.fmu's doStep never returns from t = 0.3 s (mode 2) and the run is not isolated: the Python
    handler of SIGTERM or Ctrl-C never ran (the main thread stays inside the FMU) and cosim ran until SIGKILL
    (measured: `timeout 10 cosim run` still running 10 min later). Now one line and 128 + the signal after
    the grace, nothing written."""
    import signal
    import subprocess
    import sys
    import time

    from cosim.cli import UNWIND_GRACE_S
    fmu = build_c_fmu("faulty_cs", "faulty_cs", tmp_path / "Faulty.fmu")
    body = ('<ssv:Parameters><ssv:Parameter name="mode"><ssv:Real value="2"/></ssv:Parameter>'
            '<ssv:Parameter name="fault_time"><ssv:Real value="0.3"/></ssv:Parameter></ssv:Parameters>')
    ssp = tmp_path / "hang.ssp"
    with zipfile.ZipFile(ssp, "w") as z:
        z.writestr("SystemStructure.ssd", SSD.format(body=body).replace("Reset.fmu", "Faulty.fmu")
                   .replace('name="R"', 'name="F"').replace('stopTime="0.01"', 'stopTime="1"'))
        z.write(fmu, "resources/Faulty.fmu")
    out = tmp_path / "out"
    env = dict(os.environ, PYTHONPATH=str(__import__("cosim").__path__[0].rsplit("/", 1)[0]))
    p = subprocess.Popen([sys.executable, "-m", "cosim.cli", "run", str(ssp), "--step", "0.1", "--out", str(out)],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    try:
        time.sleep(2.0)  # inside the hung doStep by now (start-up ~0.3 s)
        assert p.poll() is None
        p.send_signal(getattr(signal, signame))
        _, err = p.communicate(timeout=UNWIND_GRACE_S + 10)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    assert p.returncode == code, err
    [line] = err.strip().splitlines()
    assert line.startswith(f"cosim: error: terminated ({signame}): the command did not stop within")
    assert not out.exists()
