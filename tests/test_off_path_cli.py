"""Issue 34, one step off the committed paths on the command line: run, sweep, tune, force-spline, report,
reproduce and build-fmus as a demanding user types them, and what signals, full disks and killed runs leave
behind. Each case asserts its class: a wrong number is never reported as complete, nothing is lost or left
half-written, and bad input is one line with exit 2 naming the file or option, the key and what is expected."""

import json

import pytest

from conftest import SCENARIOS, run_cli, two_variant_scenario

GOOD = two_variant_scenario("offpath")
YOKE = str(SCENARIOS / "chapter3/table-3.1-scotch-yoke.yaml")
TABLE_2_3 = str(SCENARIOS / "chapter2/table-2.3-optimal-speed-slider-crank.yaml")


def one_line(proc, code, *fragments):
    err = proc.stderr.strip()
    assert proc.returncode == code, (proc.returncode, err)
    assert "Traceback" not in err and "internal error" not in err, err
    assert len(err.splitlines()) == 1, err
    for fragment in fragments:
        assert fragment in err, err
    return err


# ---------------------------------------------------------------- tune: never a wrong optimum reported as one
def test_tune_over_bounds_far_wider_than_the_optimum_finds_it(tmp_path):
    """Bounds 1 rad/s to 1e9 rad/s: Brent's tolerance, relative to the span, was 1000 rad/s, and cosim
    printed 'optimum 537.345, torque_rms 941.7' (WRONG: the committed bounds give 48.1481, 1.55394). The
    search is repeated inside the bracket it left: the same optimum as the committed bounds to 1e-5, not
    on a bound."""
    wide = run_cli("tune", TABLE_2_3, "--vary", "drive.speed", "--bounds", "1rad/s", "1e9rad/s", "--out",
                   str(tmp_path / "wide"))
    committed = run_cli("tune", TABLE_2_3, "--out", str(tmp_path / "committed"))
    assert wide.returncode == 0 and committed.returncode == 0, (wide.stderr, committed.stderr)
    read = lambda name: json.loads((tmp_path / name / "tune.json").read_text())["variants"]["base"]  # noqa: E731
    assert read("committed")["optimum"] == pytest.approx(48.1481, abs=1e-4)
    assert read("wide")["optimum"] == pytest.approx(read("committed")["optimum"], rel=1e-5)
    assert read("wide")["on_bound"] is None and read("wide")["value"] == pytest.approx(1.55394, rel=1e-5)
    assert "optimum 48.148" in wide.stdout


def test_tune_whose_optimum_is_a_bound_says_so_after_a_repeated_search(tmp_path):
    """Bounds 1 rad/s to 1e6 rad/s with the minimum at the lower end (no spring: the RMS torque grows with the
    speed): the repeated search still ends on the bound and says so."""
    proc = run_cli("tune", YOKE, "--vary", "drive.speed", "--bounds", "1rad/s", "1e6rad/s", "--variant",
                   "conventional", "--out", str(tmp_path))
    assert proc.returncode == 0, proc.stderr
    assert "at the lower bound 1 rad/s (the optimum may lie beyond it)" in proc.stdout
    assert json.loads((tmp_path / "tune.json").read_text())["variants"]["conventional"]["on_bound"] == "lower"


@pytest.mark.parametrize("key, fragment", [
    ("simulation.cycles", "Input should be a valid integer"),  # was exit 1 after a run, no file named
    ("name", "expected a name"),
    ("description", "valid string"),
])
def test_tune_of_a_key_that_is_not_a_real_number(key, fragment):
    proc = run_cli("tune", TABLE_2_3, "--vary", key, "--bounds", "1", "5")
    one_line(proc, 2, TABLE_2_3, f"{key}: a tuning varies a real number between the bounds", fragment)


# ---------------------------------------------------------------- sweep options
def test_a_key_swept_twice_is_refused_not_dropped(tmp_path):
    """--param drive.speed=20,30 --param speed=40,50 ran 40 and 50 only, exit 0 (the first grid dropped
    without a word)."""
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--param", "speed=40,50", "--out", str(tmp_path / "o"))
    one_line(proc, 2, YOKE, "--param drive.speed: given twice")
    assert not (tmp_path / "o").exists()


def test_a_variant_named_twice_runs_once(tmp_path):
    """--variant resonance --variant resonance wrote every row twice."""
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--variant", "resonance", "--variant", "resonance",
                   "--out", str(tmp_path), "-q", "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    rows = (tmp_path / "sweep.csv").read_text().splitlines()[1:]
    assert [r.split(",")[:2] for r in rows] == [["resonance", "20"], ["resonance", "30"]]


def test_sweep_values_with_and_without_units(tmp_path):
    """Scotch-yoke without a spring: torque = m r^2 w^2 sin(2 theta) / 2 with m r^2 = 1 kg * (50 mm)^2 * 2
    (slider and yoke rod, 1 kg each, reciprocating) = 0.005 kg m^2: peak 0.0025 w^2 N m. 20 rpm is
    2.0944 rad/s; a bare number is SI."""
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=20rpm,30", "--variant", "conventional",
                   "--metric", "torque_peak", "--out", str(tmp_path), "-q", "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    rows = [r.split(",") for r in (tmp_path / "sweep.csv").read_text().splitlines()]
    col = rows[0].index("torque_peak")
    speeds = [float(r[1]) for r in rows[1:]]
    assert speeds == pytest.approx([20 * 2 * 3.141592653589793 / 60, 30.0], rel=1e-9)
    assert [float(r[col]) for r in rows[1:]] == pytest.approx([0.0025 * w ** 2 for w in speeds], rel=1e-6)


# ---------------------------------------------------------------- report: one section per run
def test_a_report_of_two_runs_of_one_scenario_name_is_refused(tmp_path):
    """Two runs of one scenario name at 25 and 30 rad/s: the report drew both sections' torque figure into one
    file, <name>-torque.png, so the first section showed the second run's torque (WRONG). Refused now, one
    line naming both folders; the same folder twice is named too."""
    runs = []
    for speed in (25, 30):
        path = tmp_path / f"s{speed}.yaml"
        path.write_text(GOOD.replace("speed: 25 rad/s", f"speed: {speed} rad/s"))
        runs.append(tmp_path / f"run{speed}")
        assert run_cli("run", str(path), "--out", str(runs[-1]), "-q").returncode == 0
    proc = run_cli("report", str(runs[0]), str(runs[1]), "--out", str(tmp_path / "r"))
    one_line(proc, 2, str(runs[0]), str(runs[1]), "runs of one scenario name 'offpath'")
    proc = run_cli("report", str(runs[0]), str(runs[0]) + "/", "--out", str(tmp_path / "r"))
    one_line(proc, 2, "the same run folder given twice")
    assert not (tmp_path / "r").exists()


# ---------------------------------------------------------------- all or nothing: interrupts and full disks
def _snapshot(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def test_a_sweep_interrupted_while_it_plots_leaves_the_earlier_sweep_whole(tmp_path, monkeypatch):
    """Ctrl-C while sweep.png is drawn: sweep.csv had already been replaced by the new table, beside the old
    plot (a mix). Now the earlier sweep stays as it was, exit 130, no temporary left."""
    import cosim.analysis.sweep_output as output
    out = tmp_path / "o"
    assert run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--out", str(out), "-q", "--workers", "1").returncode == 0
    before = _snapshot(out)

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(output, "plot_sweep", interrupted)
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=40,50", "--out", str(out), "-q", "--workers", "1")
    one_line(proc, 130, "interrupted")
    assert _snapshot(out) == before


def test_a_report_that_fails_part_way_leaves_the_earlier_report_whole(tmp_path, monkeypatch):
    """A full disk while index.html is written: report.md, the figures and verdicts.json were already the new
    ones beside the old index.html. Now the earlier report stays whole; the one line names the file."""
    import errno
    import cosim.report.html as report
    runs = [tmp_path / "run25", tmp_path / "run30"]
    for speed, run in zip((25, 30), runs):
        path = tmp_path / f"s{speed}.yaml"
        path.write_text(GOOD.replace("speed: 25 rad/s", f"speed: {speed} rad/s"))
        assert run_cli("run", str(path), "--out", str(run), "-q").returncode == 0
    out = tmp_path / "r"
    assert run_cli("report", str(runs[0]), "--out", str(out)).returncode == 0
    before = _snapshot(out)
    real = report.atomic_write_text

    def full(target, text):
        if target.name == "index.html":
            raise OSError(errno.ENOSPC, "No space left on device", str(target))
        real(target, text)
    monkeypatch.setattr(report, "atomic_write_text", full)
    proc = run_cli("report", str(runs[1]), "--out", str(out))
    one_line(proc, 1, "index.html", "No space left on device")
    assert _snapshot(out) == before


def test_temporaries_a_killed_run_left_are_removed_by_the_next_write(tmp_path):
    """kill -9 leaves .sweep.csv.cosim-PID-....tmp or a staging folder behind: the next sweep into the folder
    removes them (their process is gone); a user's file of a similar name and a live process's stay."""
    import os
    import subprocess
    import sys
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()
    out = tmp_path / "o"
    out.mkdir()
    (out / f".sweep.csv.cosim-{dead}-abc.tmp").write_text("half")
    (out / f".stage.cosim-{dead}-x.tmp").mkdir()
    (out / f".stage.cosim-{dead}-x.tmp" / "sweep.csv").write_text("half")
    (out / f".sweep.png.cosim-{os.getpid()}-abc.tmp").write_text("a live writer's")
    (out / ".sweep.csv.mine.tmp").write_text("the user's")
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--out", str(out), "-q", "--workers", "1")
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [f".sweep.png.cosim-{os.getpid()}-abc.tmp", ".sweep.csv.mine.tmp", "sweep.csv", "sweep.png"])


@pytest.mark.parametrize("command", [
    ["sweep", YOKE, "--param", "drive.speed=20,30", "--workers", "1", "-q"],
    ["force-spline", YOKE, "-q"],
    ["tune", TABLE_2_3],
])
def test_a_file_size_limit_is_one_line_naming_the_file(tmp_path, command):
    """RLIMIT_FSIZE (100 bytes): Python ignores SIGXFSZ, the write fails with EFBIG: one line naming the
    file ('File too large' alone named none), exit 1, nothing of the command left in the folder."""
    import resource
    import subprocess
    import sys
    out = tmp_path / "o"
    script = ("import resource, sys; resource.setrlimit(resource.RLIMIT_FSIZE, (100, 100)); "
              "from cosim.cli import main; sys.exit(main(sys.argv[1:]))")
    proc = subprocess.run([sys.executable, "-c", script, *command, "--out", str(out)], capture_output=True,
                          text=True, timeout=300)
    assert resource.getrlimit(resource.RLIMIT_FSIZE)[0] != 100
    err = one_line(proc, 1, "File too large")
    assert str(out) in err and ".stage" not in err and ".tmp" not in err  # the result's name, not a temporary's
    assert [p.name for p in out.iterdir()] == []


AFTER_THE_COMMAND = """
import sys, time, types
from pathlib import Path
import cosim.cli as cli
ready = Path(sys.argv[1])
cli.main = lambda: (print("results in out/"), 0)[1]  # the command has written everything
def freeze():  # the exit's last step, slowed down so that the signal lands in it
    ready.write_text("")
    time.sleep(20)
cli.gc = types.SimpleNamespace(freeze=freeze, disable=lambda: None, enable=lambda: None)
cli.entry()
"""


@pytest.mark.parametrize("signame", ["SIGINT", "SIGTERM"])
def test_a_signal_once_the_command_is_over_keeps_its_exit_code(tmp_path, signame):
    """Ctrl-C as cosim exits (its results written): a KeyboardInterrupt traceback from entry() and exit -2
    (crash). Now the exit ends at once with the command's code and output, nothing on stderr."""
    import os
    import signal
    import subprocess
    import sys
    import time
    ready = tmp_path / "ready"
    proc = subprocess.Popen([sys.executable, "-c", AFTER_THE_COMMAND, str(ready)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env={**os.environ})
    deadline = time.monotonic() + 30
    while not ready.exists() and time.monotonic() < deadline:
        time.sleep(0.02)
    started = time.monotonic()
    proc.send_signal(getattr(signal, signame))
    out, err = proc.communicate(timeout=30)
    assert time.monotonic() - started < 5
    assert (proc.returncode, out, err) == (0, "results in out/\n", "")


# ---------------------------------------------------------------- --out and paths
@pytest.mark.parametrize("command", [
    ["run", "SCENARIO", "-q"], ["sweep", YOKE, "--param", "drive.speed=20,30", "-q"], ["force-spline", "SCENARIO", "-q"],
    ["tune", TABLE_2_3], ["report", "RUN"],
])
def test_the_file_system_root_is_no_out_folder(tmp_path, command):
    """--out / (or /tmp/..): as root cosim wrote summary.json, timeseries.csv and a lock file '..cosim-lock'
    into / (exit 0). Refused now, before any work."""
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    if "RUN" in command:
        assert run_cli("run", str(path), "--out", str(tmp_path / "run"), "-q").returncode == 0
    args = [str(path) if c == "SCENARIO" else str(tmp_path / "run") if c == "RUN" else c for c in command]
    for out in ("/", f"{tmp_path}/" + "../" * len(tmp_path.parts)):
        one_line(run_cli(*args, "--out", out), 2, "the file system's root")


@pytest.mark.parametrize("args, fragment", [
    (["run", "SCENARIO", "--out", "", "-q"], "--out: empty"),  # ran into out/<name> as if no --out were given
    (["run", "", "-q"], "scenario: empty"),
    (["sweep", YOKE, "--param", "", "--out", "OUT"], "--param: empty"),
    (["report", " ", "--out", "OUT"], "results: empty"),
    (["force-spline", "SCENARIO", "--variant", "", "--out", "OUT"], "--variant: empty"),
])
def test_an_empty_value_is_refused(tmp_path, args, fragment):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    args = [str(path) if a == "SCENARIO" else str(tmp_path / "o") if a == "OUT" else a for a in args]
    one_line(run_cli(*args, cwd=tmp_path), 2, fragment)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


# ---------------------------------------------------------------- scenario files that are not scenarios
def test_a_file_that_is_no_scenario_is_one_line(tmp_path):
    """A run's summary.json given as the scenario printed 12 lines (name missing, mechanism.single, pydantic's
    'Input should be a valid dictionary', one per key), /etc/passwd-like files one line per entry and their
    text. Now one line, naming what the file is, never echoing its contents."""
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    assert run_cli("run", str(path), "--out", str(tmp_path / "run"), "-q").returncode == 0
    summary = tmp_path / "run" / "summary.json"
    one_line(run_cli("run", str(summary), "-q"), 2, str(summary), "not a cosim scenario",
             f"a run's summary.json (of {path})")
    secret = tmp_path / "shadow"
    secret.write_text("".join(f"user{i}:$6$hash{i}:20228:0:99999:7:::\n" for i in range(25)))
    err = one_line(run_cli("run", str(secret), "-q"), 2, str(secret), "25 top-level keys, none of them")
    assert "$6$" not in err
    (tmp_path / "empty.yaml").write_text("{}\n")
    one_line(run_cli("run", str(tmp_path / "empty.yaml"), "-q"), 2, "not a cosim scenario", ": empty")


# ---------------------------------------------------------------- build-fmus
def test_build_fmus_into_a_folder_another_cosim_writes_is_refused(tmp_path):
    """Two build-fmus into one folder both wrote .NAME.fmu.tmp, one over the other, and moved the mix into
    place (no lock). Now the folder is held as a run's is: the second is one line, exit 2, nothing built."""
    from conftest import ROOT
    from cosim.results.files import exclusive
    fmus = tmp_path / "fmus"
    with exclusive(fmus):
        proc = run_cli("build-fmus", "--modelica", str(ROOT / "Modelica"), "--fmus", str(fmus), "--model",
                       "DCShuntMotor", "-q")
    one_line(proc, 2, str(fmus), "another cosim")
    assert not fmus.exists() or not any(fmus.iterdir())


def test_build_fmus_builds_a_model_named_twice_once(tmp_path):
    from conftest import ROOT
    proc = run_cli("build-fmus", "--modelica", str(ROOT / "Modelica"), "--fmus", str(tmp_path), "--model",
                   "DCShuntMotor", "--model", "DCShuntMotor")
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.count("DCShuntMotor.fmu:") == 1 and "built 1 FMUs" in proc.stdout
    assert (tmp_path / "DCShuntMotor.fmu").read_bytes() == (ROOT / "fmus/DCShuntMotor.fmu").read_bytes()


@pytest.mark.parametrize("args, option", [
    (["run", "SCENARIO", "--out", "A", "--out", "B", "-q"], "--out"),  # ran into B: A was dropped silently
    (["sweep", YOKE, "--param", "drive.speed=20,30", "--workers", "1", "--workers", "2", "--out", "A"], "--workers"),
    (["force-spline", "SCENARIO", "--out", "A", "--step", "1", "--step", "2"], "--step"),
    (["tune", TABLE_2_3, "--bounds", "1rad/s", "2rad/s", "--bounds", "3rad/s", "4rad/s"], "--bounds"),
])
def test_an_option_of_one_value_given_twice_is_refused(tmp_path, args, option):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    args = [str(path) if a == "SCENARIO" else str(tmp_path / a) if a in ("A", "B") else a for a in args]
    one_line(run_cli(*args), 2, f"argument {option}: given twice")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["s.yaml"]


def test_a_forced_worker_count_starts_no_more_processes_than_batches(tmp_path, monkeypatch):
    """--workers 1000 --force for 6 points forked 1000 processes (36 s on 2 cores, class: bound). Now 6."""
    import cosim.analysis.sweep as sweep
    started = []
    real = sweep.ProcessPoolExecutor

    def pool(max_workers, **kwargs):
        started.append(max_workers)
        return real(max_workers=max_workers, **kwargs)
    monkeypatch.setattr(sweep, "ProcessPoolExecutor", pool)
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--workers", "1000", "--force", "--out",
                   str(tmp_path), "-q")
    assert proc.returncode == 0, proc.stderr
    assert started == [6]


def test_force_spline_interrupted_between_its_files_leaves_the_earlier_ones(tmp_path, monkeypatch):
    """Ctrl-C after the first of three splines was written: it was new, the other two old (a mix). Now the
    three appear together or not at all."""
    import cosim.analysis.splines as splines
    out = tmp_path / "o"
    assert run_cli("force-spline", YOKE, "--out", str(out), "-q").returncode == 0
    before = _snapshot(out)
    real, calls = splines.write_force_spline, []

    def second_interrupted(*args):
        calls.append(args[0])
        if len(calls) == 2:
            raise KeyboardInterrupt
        real(*args)
    monkeypatch.setattr(splines, "write_force_spline", second_interrupted)
    proc = run_cli("force-spline", YOKE, "--out", str(out), "--step", "2", "-q")
    one_line(proc, 130, "interrupted")
    assert _snapshot(out) == before and len(calls) == 2


def test_force_spline_never_replaces_a_users_csv_of_a_variants_name(tmp_path):
    """--out the scenario's own folder, which holds the user's measured resonance.csv: force-spline replaced it
    with its spline (loss). Refused now before any run; a spline force-spline wrote is replaced as before."""
    out = tmp_path / "data"
    out.mkdir()
    mine = out / "resonance.csv"
    mine.write_text("angle_deg,force_N\n0,1\n90,2\n")
    proc = run_cli("force-spline", YOKE, "--out", str(out), "--variant", "resonance", "-q")
    one_line(proc, 2, str(mine), "not a spline cosim force-spline wrote")
    assert mine.read_text() == "angle_deg,force_N\n0,1\n90,2\n"
    mine.unlink()
    for step in ("1", "2"):
        assert run_cli("force-spline", YOKE, "--out", str(out), "--variant", "resonance", "--step", step,
                       "-q").returncode == 0
    assert "\n358,0\n" in mine.read_text()


@pytest.mark.parametrize("name", ["bad\nname.yaml", "bad\x1b[31mred.yaml"])
def test_a_control_character_in_a_path_stays_in_its_one_line(tmp_path, name):
    """A newline in the scenario's or --out's path split the error into two lines; a terminal escape was
    printed as it is (it recolours or retitles the user's terminal). Both are shown escaped, one line."""
    path = tmp_path / name
    path.write_text(GOOD.replace("speed: 25 rad/s", "speed: -5 rad/s"))
    err = one_line(run_cli("run", str(path), "-q"), 2, "drive.speed", repr(name)[1:-1])
    assert "\x1b" not in err
    (tmp_path / "afile").write_text("x")
    (tmp_path / "s.yaml").write_text(GOOD)
    one_line(run_cli("run", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "afile" / name), "-q"), 2,
             "is a file, so the folder cannot be made")


def test_a_forced_grid_is_still_bounded(tmp_path):
    """--force allowed 10^9 values: drive.speed=1:1000:1e-6 built a list of 999 million strings (and a scenario
    tree per point, about 7 kB each) before any check (class: hang, memory). At most 2,000,000 now."""
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=1:1000:1e-6", "--force", "--out", str(tmp_path / "o"))
    one_line(proc, 2, "9.99e+08 values; at most 2000000")
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=1:1000:1e-3", "--param", "spring.stiffness=1:100:1",
                   "--force", "--out", str(tmp_path / "o"))
    one_line(proc, 2, "the grid has 200799201 points", "at most 2000000")


@pytest.mark.parametrize("edit, fragment", [
    (lambda s: s.update(scenario=12345), "scenario: expected a name, got 12345"),
    (lambda s: s["variants"]["resonance"]["metrics"].update(torque_rms="abc"),
     "variants.resonance.metrics.torque_rms: expected a finite number, got 'abc'"),
    (lambda s: s["variants"].update(resonance=[1, 2]), "variants.resonance: expected a mapping"),
])
def test_a_hand_edited_summary_is_one_line_not_an_internal_error(tmp_path, edit, fragment):
    """cosim report of a summary.json edited by hand (a number for the name, text for a metric): 'internal
    error: AttributeError' / 'TypeError: bad operand type for abs()', exit 1. Now exit 2 naming the key."""
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    run = tmp_path / "run"
    assert run_cli("run", str(path), "--out", str(run), "-q").returncode == 0
    summary = json.loads((run / "summary.json").read_text())
    edit(summary)
    (run / "summary.json").write_text(json.dumps(summary))
    one_line(run_cli("report", str(run), "--out", str(tmp_path / "r")), 2, str(run / "summary.json"), fragment)
    assert not (tmp_path / "r").exists()


def test_workers_with_a_scheduler_cannot_act(tmp_path):
    """--workers 8 --scheduler ADDRESS ran on the cluster and ignored --workers without a word."""
    proc = run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--workers", "8", "--scheduler",
                   "tcp://127.0.0.1:1", "--out", str(tmp_path / "o"), "-q")
    one_line(proc, 2, "--workers 8: acts on local worker processes only")


@pytest.mark.parametrize("make, fragment", [
    (lambda d: ((d / "a").symlink_to(d / "b"), (d / "b").symlink_to(d / "a"), d / "a")[-1],
     "Too many levels of symbolic links"),  # ran, then 'cannot write results (File exists)', exit 1
    (lambda d: d / ("n" * 300), "File name too long"),  # exit 1 from the OSError of Path.exists
    (lambda d: d / "/".join(["d" * 200] * 25), "File name too long"),
])
def test_an_out_that_no_file_system_takes_is_refused_before_the_run(tmp_path, make, fragment):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    one_line(run_cli("run", str(path), "--out", str(make(tmp_path)), "-q"), 2, fragment)


def test_output_into_a_closed_pipe_does_not_claim_the_old_results_stand(tmp_path):
    """`cosim run ... | head -0`: the results were written whole, then printing failed and cosim said 'Broken
    pipe; the results already in place are left as they were' (false: they were replaced). One line that
    names standard output, exit 1, and the new results in place."""
    import subprocess
    import sys
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    proc = subprocess.Popen([sys.executable, "-m", "cosim.cli", "run", str(path), "--out", str(tmp_path / "o")],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    proc.stdout.close()  # the reader is gone before cosim prints
    err = proc.stderr.read()
    assert proc.wait(timeout=120) == 1
    assert err.strip() == "cosim: error: standard output: Broken pipe; no half-written result is left", err
    assert json.loads((tmp_path / "o" / "summary.json").read_text())["status"] == "complete"


def test_a_scheduler_address_that_accepts_but_never_answers_fails_fast(tmp_path):
    """--scheduler at a port where another service accepts and stays silent: Dask's Client waited past 100 s
    (class: hang). A Dask scheduler sends its handshake at once; a peer silent for 5 s is one line, exit 1."""
    import socket
    import threading
    import time
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    accepted, done = [], threading.Event()
    server.settimeout(0.1)

    def accept():  # and say nothing
        while not done.is_set():
            try:
                accepted.append(server.accept()[0])
            except OSError:  # a timeout: look at `done` again
                pass
    listener = threading.Thread(target=accept, daemon=True)
    listener.start()
    started = time.monotonic()
    try:
        proc = run_cli("sweep", YOKE, "--param", "drive.speed=20,30", "--scheduler",
                       f"tcp://127.0.0.1:{server.getsockname()[1]}", "--out", str(tmp_path / "o"), "-q")
    finally:
        done.set()
        listener.join(timeout=5)
        server.close()
        for conn in accepted:
            conn.close()
    assert time.monotonic() - started < 15
    one_line(proc, 1, "cannot connect", "sent nothing in 5 s")
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("make", [lambda p: p.mkdir(), lambda p: __import__("os").mkfifo(p)])
def test_a_spline_that_is_a_folder_or_a_fifo_is_named_as_such(tmp_path, make):
    """load.file a folder or a FIFO that exists was 'file not found'; it is 'not a regular file' (and a FIFO is
    never opened, which would block)."""
    make(tmp_path / "f.csv")
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + "load: {type: spline, file: f.csv}\n")
    one_line(run_cli("run", str(path), "-q", cwd=tmp_path), 2, "load.file", "f.csv: not a regular file")
