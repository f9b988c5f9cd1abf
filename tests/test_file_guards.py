"""Lost or damaged files (issue 34, items 6-8): no command writes over a file it reads (by any path, a link
or a hard link), SIGTERM leaves no temporary file and says it terminated the command, and no command
replaces a report or results it did not make without being asked."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from conftest import MECHANISM_YAML, ROOT, run_cli, two_variant_scenario

GOOD = two_variant_scenario("guarded")
SPLINE = "angle_deg,force_N\n0,1\n90,2\n180,1\n270,0\n"


def check_refused(proc, *words):
    """Exit 2, one line, no traceback, naming every one of `words`."""
    err = proc.stderr.strip()
    assert proc.returncode == 2, (proc.returncode, err)
    assert len(err.splitlines()) == 1 and "Traceback" not in err and "internal error" not in err, err
    for w in words:
        assert str(w) in err, (w, err)


def fingerprint(path: Path) -> tuple[bytes, int]:
    return path.read_bytes(), path.stat().st_mtime_ns


# ------------------------------------------------------------------ item 6: every file a command reads

@pytest.fixture
def ssp_pair(tmp_path, cs_motor_fmu):
    """sys.ssp (a CS motor exported by cosim) and s.yaml, whose `system: sys.ssp` drives the crank."""
    motor = textwrap.dedent(f"""\
        fmus:
          motor: {{path: {cs_motor_fmu}}}
        """)
    rest = textwrap.dedent("""\
        connections:
          - [mechanism.crank_speed, motor.w]
          - [motor.tau, mechanism.crank_torque]
        drive: {type: torque, initial_speed: 0 rad/s}
        simulation: {duration: 0.2 s, output_step: 1 ms}
        """)
    m = tmp_path / "m.yaml"
    m.write_text("name: m\n" + MECHANISM_YAML + motor + rest)
    ssp = tmp_path / "sys.ssp"
    assert run_cli("export-ssp", str(m), "--out", str(ssp)).returncode == 0
    s = tmp_path / "s.yaml"
    s.write_text("name: s\n" + MECHANISM_YAML + "system: sys.ssp\n" + rest)
    return s, ssp


def test_export_ssp_never_writes_over_the_system_it_reads(ssp_pair, tmp_path):
    s, ssp = ssp_pair
    before = fingerprint(ssp)
    (tmp_path / "link.ssp").symlink_to(ssp)
    os.link(ssp, tmp_path / "hard.ssp")
    (tmp_path / "x").mkdir()
    for out in (ssp, tmp_path / "x" / ".." / "sys.ssp", tmp_path / "link.ssp", tmp_path / "hard.ssp"):
        proc = run_cli("export-ssp", str(s), "--out", str(out))
        check_refused(proc, "would write over its input", ssp, "system", out)
        assert fingerprint(ssp) == before
    assert not list(tmp_path.glob(".*.tmp"))
    assert run_cli("export-ssp", str(s), "--out", str(tmp_path / "other.ssp")).returncode == 0


def test_export_ssp_never_writes_over_its_own_scenario_or_spline(tmp_path):
    spline = tmp_path / "force.ssp"  # a CSV under a name the export could be given
    spline.write_text(SPLINE)
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + "load: {type: spline, file: force.ssp}\n")
    before = fingerprint(spline)
    check_refused(run_cli("export-ssp", str(path), "--out", str(spline)), spline, "load.file")
    assert fingerprint(spline) == before


def test_calibrate_never_replaces_the_predictions_it_reads(tmp_path):
    """`calibration.predict: out/calibration.json` with `--out out`: refused before any run."""
    import yaml
    src = yaml.safe_load((ROOT / "scenarios" / "chapter3" / "table-3.1-slider-crank.yaml").read_text())
    for key in ("published", "published_tolerance"):
        src.pop(key, None)
    src["simulation"] = {"cycles": 2, "samples_per_cycle": 90}
    (tmp_path / "out").mkdir()
    points = "variant,drive.speed [rad/s],torque_rms [N*m]\nresonance,25,0.2\nresonance,30,0.6\n"
    (tmp_path / "data.csv").write_text(points)
    predict = tmp_path / "out" / "calibration.json"
    predict.write_text(points)
    src["calibration"] = {"parameters": {"spring.stiffness": {"bounds": ["500 N/m", "3000 N/m"]}},
                          "data": "data.csv", "predict": "out/calibration.json"}
    f = tmp_path / "s.yaml"
    f.write_text(yaml.safe_dump(src, sort_keys=False))
    before = fingerprint(predict)
    proc = run_cli("calibrate", str(f), "--out", str(tmp_path / "out"), "-q")
    check_refused(proc, "would write over its input", "calibration.predict", predict)
    assert fingerprint(predict) == before
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["calibration.json"]


@pytest.mark.parametrize("command, written, extra", [
    ("run", "timeseries.csv", ()),
    ("sweep", "sweep.csv", ("--param", "drive.speed=20,25rad/s", "--workers", "1")),
    ("tune", "tune.json", ("--vary", "drive.speed", "--bounds", "10rad/s", "40rad/s")),
    ("force-spline", "resonance.csv", ()),
])
def test_no_command_writes_over_the_spline_it_reads(tmp_path, command, written, extra):
    """The scenario's spline is the file the command would write, named through `x/../x`: refused, the
    spline untouched (bytes and mtime)."""
    out = tmp_path / "out"
    out.mkdir()
    spline = out / written
    spline.write_text(SPLINE)
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + f"load: {{type: spline, file: out/{written}}}\n")
    before = fingerprint(spline)
    proc = run_cli(command, str(path), *extra, "--out", str(out / ".." / "out"))
    check_refused(proc, "would write over its input", spline, "load.file")
    assert fingerprint(spline) == before


def test_design_never_writes_over_the_spline_its_scenario_reads(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    spline = out / "design.json"
    spline.write_text(SPLINE)
    path = tmp_path / "d.yaml"
    path.write_text((ROOT / "scenarios" / "design" / "table-3.1-slider-crank.yaml").read_text()
                    + "load: {type: spline, file: out/design.json}\n")
    before = fingerprint(spline)
    proc = run_cli("design", str(path), "--out", str(out), "--workers", "1", "-q")
    check_refused(proc, "would write over its input", "load.file", spline)
    assert fingerprint(spline) == before


def test_a_study_never_writes_into_the_folder_of_its_scenarios(tmp_path):
    """The study reads scenarios/punch_press of the working directory (a copy here): writing its report
    there would replace files beside the scenarios; refused before any run."""
    import shutil
    folder = tmp_path / "scenarios" / "punch_press"
    shutil.copytree(ROOT / "scenarios" / "punch_press", folder)
    before = {p.name: fingerprint(p) for p in folder.iterdir() if p.is_file()}
    proc = run_cli("study", "punch_press", "--out", "scenarios/punch_press", cwd=tmp_path)
    check_refused(proc, "which holds its input", "scenarios of study punch_press")
    assert {p.name: fingerprint(p) for p in folder.iterdir() if p.is_file()} == before


def test_reproduce_never_writes_over_a_file_its_scenarios_read(tmp_path, monkeypatch):
    """A scenario under --scenarios whose spline is the report's index.html: refused before any run (the
    studies left out here, so that nothing long runs if the guard ever fails)."""
    import cosim.report.studies
    monkeypatch.setattr(cosim.report.studies, "STUDIES", {})
    (tmp_path / "sc").mkdir()
    (tmp_path / "o").mkdir()
    spline = tmp_path / "o" / "index.html"
    spline.write_text(SPLINE)
    (tmp_path / "sc" / "a.yaml").write_text(GOOD + "load: {type: spline, file: ../o/index.html}\n")
    before = fingerprint(spline)
    proc = run_cli("reproduce", "--scenarios", "sc", "--out", "o", "-q", cwd=tmp_path)
    check_refused(proc, "would write over its input", "load.file", "index.html")
    assert fingerprint(spline) == before and sorted(p.name for p in (tmp_path / "o").iterdir()) == ["index.html"]


# ------------------------------------------------------------------ item 8: a report or run it did not make

@pytest.mark.parametrize("command", [["report", "out/run"], ["study", "punch_press"]])
def test_report_and_study_need_out(tmp_path, command):
    """Without --out they wrote into reports/ of the working directory and replaced the full committed report
    (index.html 657 KB -> 2.8 KB, verdicts.json): a copy of it here stays as it was; one line, exit 2."""
    import shutil
    (tmp_path / "scenario.yaml").write_text(GOOD)
    assert run_cli("run", "scenario.yaml", "--out", "out/run", "-q", cwd=tmp_path).returncode == 0
    (tmp_path / "reports").mkdir()
    for name in ("verdicts.json", "coverage.md"):
        shutil.copy(ROOT / "reports" / name, tmp_path / "reports" / name)
    (tmp_path / "reports" / "index.html").write_text("<html>the full report</html>")
    before = {p.name: fingerprint(p) for p in (tmp_path / "reports").iterdir()}
    proc = run_cli(*command, cwd=tmp_path)
    check_refused(proc, "--out")
    assert {p.name: fingerprint(p) for p in (tmp_path / "reports").iterdir()} == before


def test_a_default_out_folder_with_another_scenarios_run_is_not_replaced(tmp_path):
    """`cosim run` without --out writes out/<name>; a run of another file with the same name stays there
    until --out asks for it; a run of the same file is replaced."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    first, second = tmp_path / "a" / "s.yaml", tmp_path / "b" / "s.yaml"
    first.write_text(GOOD)
    second.write_text(GOOD)
    assert run_cli("run", "a/s.yaml", "-q", cwd=tmp_path).returncode == 0
    summary = tmp_path / "out" / "guarded" / "summary.json"
    before = fingerprint(summary)
    check_refused(run_cli("run", "b/s.yaml", "-q", cwd=tmp_path), "a/s.yaml", "--out")
    assert fingerprint(summary) == before
    assert run_cli("run", "./a/../a/s.yaml", "-q", cwd=tmp_path).returncode == 0
    assert run_cli("run", "b/s.yaml", "-q", "--out", "out/guarded", cwd=tmp_path).returncode == 0


# ------------------------------------------------------------------ item 7: SIGTERM

DRIVER = textwrap.dedent("""\
    # cosim.cli.entry with one step made to wait (a test hook in this process only): `ready` is written
    # when the command is half-way through writing its output, then it sleeps until terminated.
    import os, sys, time
    from pathlib import Path
    ready, hook, *argv = sys.argv[1:]

    def pause(*_):
        Path(ready).write_text(str(os.getpid()))
        time.sleep(120)

    if hook == "publish":  # export-ssp: the .ssp temporary written, not yet moved onto the target
        import cosim.ssp.export as export
        real = export.publish
        export.publish = lambda tmp, path: (pause(), real(tmp, path))
    elif hook == "fsync":  # run: the time series' temporary written, summary.json not yet
        real_fsync = os.fsync
        here = os.getcwd()
        def fsync(fd):
            if os.readlink(f"/proc/self/fd/{fd}").startswith(here):  # not a cache file elsewhere
                pause()
            real_fsync(fd)
        os.fsync = fsync
    elif hook == "worker":  # sweep: each worker process waits in its batch
        import cosim.analysis.sweep as sweep
        def batch(*args):
            Path(ready + f".{os.getpid()}").write_text("")
            time.sleep(120)
        sweep._evaluate_batch = batch
    elif hook == "isolated":  # a run in a child process (simulation.isolation: process): the child waits
        import cosim.engine.isolation as isolation
        def child(system, connection):
            Path(ready + f".{os.getpid()}").write_text("")
            time.sleep(120)
        isolation._child = child
    if os.environ.get("DRIVER_NOHUP"):  # as `nohup` starts it
        import signal
        signal.signal(signal.SIGHUP, signal.SIG_IGN)
    sys.argv = ["cosim", *argv]
    from cosim.cli import entry
    entry()
    """)


def terminate_when(tmp_path: Path, hook: str, ready_glob: str, *argv: str, signum=signal.SIGTERM, nohup=False):
    """Run `cosim ARGV` with `hook`, send `signum` once a file matching `ready_glob` appears; returns the
    finished process, the ready files' names and the seconds from the signal to the exit."""
    driver = tmp_path / "driver.py"
    driver.write_text(DRIVER)
    ready = tmp_path / "ready"
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT / "src"), os.environ.get("PYTHONPATH", "")]),
           **({"DRIVER_NOHUP": "1"} if nohup else {})}
    proc = subprocess.Popen([sys.executable, str(driver), str(ready), hook, *argv], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob(ready_glob)) and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.05)
    found = sorted(tmp_path.glob(ready_glob))
    assert found, proc.communicate(timeout=10)
    time.sleep(0.2)
    if nohup:  # SIGHUP ignored as the parent asked: the command goes on, until SIGTERM
        proc.send_signal(signal.SIGHUP)
        time.sleep(0.5)
        assert proc.poll() is None
    started = time.monotonic()
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=30)
    elapsed = time.monotonic() - started
    return subprocess.CompletedProcess(proc.args, proc.returncode, out, err), [f.name for f in found], elapsed


def check_terminated(done, elapsed, signum=signal.SIGTERM):
    """Exit status 128 + the signal (143 for SIGTERM), one line saying so, within a few seconds."""
    err = done.stderr.strip()
    assert done.returncode == 128 + signum, (done.returncode, err)
    assert err.splitlines() == [f"cosim: error: terminated ({signal.Signals(signum).name}); the results already "
                                "in place are left as they were"], err
    assert elapsed < 10, elapsed


def temporaries(folder: Path) -> list[Path]:
    return [p for p in folder.rglob("*") if p.name.endswith(".tmp") or ".stage-" in p.name]


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_sigterm_during_export_ssp_leaves_no_temporary(tmp_path, signum):
    """Before, SIGTERM killed it with `.x.ssp.*.tmp` left beside the target (Ctrl-C cleaned up)."""
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    target = tmp_path / "x.ssp"
    target.write_bytes(b"the previous package")
    before = fingerprint(target)
    done, _, elapsed = terminate_when(tmp_path, "publish", "ready", "export-ssp", str(path), "--out", str(target),
                                      signum=signum)
    check_terminated(done, elapsed, signum)
    assert not temporaries(tmp_path) and fingerprint(target) == before


def test_sigterm_during_a_run_leaves_the_previous_results(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    out = tmp_path / "out"
    assert run_cli("run", str(path), "--out", str(out), "-q").returncode == 0
    before = {p.name: fingerprint(p) for p in out.iterdir()}
    done, _, elapsed = terminate_when(tmp_path, "fsync", "ready", "run", str(path), "--out", str(out), "-q")
    check_terminated(done, elapsed)
    assert not temporaries(tmp_path) and {p.name: fingerprint(p) for p in out.iterdir()} == before


def test_sigterm_during_a_sweep_stops_its_workers(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    done, ready, elapsed = terminate_when(tmp_path, "worker", "ready.*", "sweep", str(path), "--param",
                                          "drive.speed=10:40:1rad/s", "--workers", "2", "--force", "-q",
                                          "--out", str(tmp_path / "out"))
    check_terminated(done, elapsed)
    workers = [int(name.split(".")[1]) for name in ready]
    time.sleep(0.5)
    for pid in workers:  # gone, not left computing (or a zombie of this test's child)
        assert not Path(f"/proc/{pid}").exists() or "State:\tZ" in Path(f"/proc/{pid}/status").read_text(), pid
    assert not temporaries(tmp_path) and not (tmp_path / "out" / "sweep.csv").exists()


def test_sigterm_during_an_isolated_run_stops_its_child(tmp_path):
    motor = "name: isolated\n" + MECHANISM_YAML + textwrap.dedent(f"""\
        fmus:
          motor: {{path: {ROOT / "fmus/DCShuntMotor.fmu"}}}
        connections:
          - [mechanism.crank_speed, motor.w]
          - [motor.tau, mechanism.crank_torque]
        drive: {{type: torque, initial_speed: 0 rad/s}}
        simulation: {{duration: 0.2 s, output_step: 1 ms, isolation: process}}
        """)
    path = tmp_path / "s.yaml"
    path.write_text(motor)
    done, ready, elapsed = terminate_when(tmp_path, "isolated", "ready.*", "run", str(path), "--out",
                                          str(tmp_path / "out"), "-q")
    check_terminated(done, elapsed)
    [child] = [int(name.split(".")[1]) for name in ready]
    assert not Path(f"/proc/{child}").exists() or "State:\tZ" in Path(f"/proc/{child}/status").read_text()
    assert not temporaries(tmp_path) and not (tmp_path / "out" / "summary.json").exists()


def test_under_nohup_sighup_stays_ignored(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    done, _, elapsed = terminate_when(tmp_path, "publish", "ready", "export-ssp", str(path), "--out",
                                      str(tmp_path / "x.ssp"), nohup=True)
    check_terminated(done, elapsed)
    assert not temporaries(tmp_path) and not (tmp_path / "x.ssp").exists()
