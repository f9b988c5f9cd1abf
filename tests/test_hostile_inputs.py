"""A catalogue of bad inputs, faults and hostile files, run the way a careful user, a tired user and an
attacker would. Each case must end within its bound with exit 2 (input) or 1 (a run that failed), one
clear line naming the file (or option) and the key, no traceback, no "internal error", nothing written
outside the output folder, and never a wrong result reported as complete. Grow it with every fix."""

import json
import textwrap
import time
import zipfile

import pytest

from conftest import MECHANISM_YAML, ROOT, SCENARIOS, run_cli, two_variant_scenario

GOOD = two_variant_scenario("hostile")
MOTOR = "name: hostile-motor\n" + MECHANISM_YAML + textwrap.dedent(f"""\
    fmus:
      motor: {{path: {ROOT / "fmus/DCShuntMotor.fmu"}}}
    connections:
      - [mechanism.crank_speed, motor.w]
      - [motor.tau, mechanism.crank_torque]
    drive: {{type: torque, initial_speed: 0 rad/s}}
    simulation: {{duration: 0.2 s, output_step: 1 ms}}
    """)

# (case, scenario text, expected exit code, fragment the one error line must contain)
SCENARIO_CASES = [
    ("duplicate key", GOOD + "drive: {type: constant-speed, speed: 30 rad/s}\n", 2, "duplicate key 'drive'"),
    ("a list as a key", GOOD + "published:\n  ? [a, b]\n  : {torque_peak: 1.50}\n", 2, "a list as a key"),
    ("a mapping as a key", GOOD + "? {a: 1}\n: 1\n", 2, "a dict as a key"),
    ("power tower", GOOD.replace("speed: 25 rad/s", "speed: 9**9**9 rad/s"), 2, "drive.speed"),
    ("nan", GOOD.replace("speed: 25 rad/s", "speed: .nan"), 2, "drive.speed"),
    ("inf", GOOD.replace("slider: {mass: 1 kg}", "slider: {mass: .inf}"), 2, "mechanism.slider.mass"),
    ("1e308", GOOD.replace("stiffness: 1250 N/m", "stiffness: 1e308"), 2, "spring.stiffness"),
    ("bare temperature", GOOD + "gas: {temperature: 20}\n", 2, "gas.temperature"),
    ("name traversal", GOOD.replace("name: hostile", "name: ../../escaped"), 2, "name"),
    ("absolute name", GOOD.replace("name: hostile", "name: /tmp/escaped"), 2, "name"),
    ("variant comma", GOOD.replace("  resonance: {}", '  "res,onance": {}'), 2, "variants"),
    ("variant newline", GOOD.replace("  resonance: {}", '  "res\\nonance": {}'), 2, "variants"),
    ("samples per cycle", GOOD.replace("cycles: 2", "cycles: 2, samples_per_cycle: 1000000000"), 2,
     "simulation.samples_per_cycle"),
    ("output step", GOOD.replace("simulation: {cycles: 2}", "simulation: {duration: 1000 s, output_step: 1e-12 s}"),
     2, "max_samples"),
    ("FMU name with slash", MOTOR.replace("  motor: {", "  mo/tor: {").replace("motor.w", "mo/tor.w"), 2, "fmus"),
    ("unknown record", MOTOR + "record: [motor.nope]\n", 2, "record[0]"),
    ("start of a non-state", MOTOR.replace("DCShuntMotor.fmu}", "DCShuntMotor.fmu, start: {tau: 1}}"), 2,
     "fmus.motor.start.tau"),
    ("unit mismatch", MOTOR.replace("[mechanism.crank_speed, motor.w]", "[mechanism.slider_position, motor.w]"),
     2, "unit mismatch"),
    ("step of an ME FMU", MOTOR.replace("DCShuntMotor.fmu}", "DCShuntMotor.fmu, step: 0.1 ms}"), 2, "fmus.motor.step"),
    ("offset too large", GOOD.replace("type: slider-crank", "type: offset-slider-crank\n  geometry: {offset: 1 m}"),
     2, "offset"),
]


def check_one_line(proc, code, fragment, path=None):
    err = proc.stderr.strip()
    assert proc.returncode == code, (proc.returncode, err)
    assert "Traceback" not in err and "internal error" not in err, err
    assert fragment in err, err
    assert len(err.splitlines()) == 1, err
    if path is not None:
        assert str(path) in err, err


@pytest.mark.parametrize("case, text, code, fragment", SCENARIO_CASES, ids=[c[0] for c in SCENARIO_CASES])
def test_bad_scenario(tmp_path, case, text, code, fragment):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q", cwd=tmp_path)
    check_one_line(proc, code, fragment, path)
    assert not (tmp_path / "out").exists()
    assert not any(tmp_path.parent.glob("escaped*")) and not (ROOT.parent / "escaped").exists()


def test_non_utf8_scenario(tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(GOOD.replace("name: hostile", "name: caf\xe9").encode("latin-1"))
    check_one_line(run_cli("run", str(path), "-q", cwd=tmp_path), 2, "not UTF-8", path)


def test_device_and_huge_files_are_not_read(tmp_path):
    check_one_line(run_cli("run", "/dev/zero", "-q", cwd=tmp_path), 2, "not a regular file", "/dev/zero")
    big = tmp_path / "big.yaml"
    big.write_text(GOOD + "#" * 2_000_000 + "\n")
    check_one_line(run_cli("run", str(big), "-q", cwd=tmp_path), 2, "bytes", big)


@pytest.mark.parametrize("content, fragment", [("angle_deg,force_N\n0,1\n90,nan\n180,1\n270,1\n", "finite"),
                                               (b"angle_deg,force_N\n0,1\xff\n", "not UTF-8")])
def test_bad_spline_file(tmp_path, content, fragment):
    spline = tmp_path / "f.csv"
    spline.write_bytes(content if isinstance(content, bytes) else content.encode())
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + "load: {type: spline, file: f.csv}\n")
    check_one_line(run_cli("run", str(path), "-q", cwd=tmp_path), 2, "load.file")


def test_fmu_without_a_binary_for_this_platform(tmp_path):
    fmu = tmp_path / "nobinary.fmu"
    with zipfile.ZipFile(ROOT / "fmus/DCShuntMotor.fmu") as src, zipfile.ZipFile(fmu, "w") as dst:
        for item in src.infolist():
            if not item.filename.startswith("binaries/"):
                dst.writestr(item, src.read(item))
    path = tmp_path / "s.yaml"
    path.write_text(MOTOR.replace(str(ROOT / "fmus/DCShuntMotor.fmu"), str(fmu)))
    check_one_line(run_cli("run", str(path), "-q", cwd=tmp_path), 2, "no binary for this platform")


SWEEP = str(SCENARIOS / "chapter3/table-3.1-scotch-yoke.yaml")


@pytest.mark.parametrize("args, fragment", [
    (["--workers", "0"], "--workers"), (["--workers", "-1"], "--workers"), (["--workers", "1000"], "--force"),
    (["--metric", "torque_rmss"], "--metric torque_rmss"),
    (["--param", "drive.speed=1:100000000:1rad/s"], "values; at most 100000"),
    (["--param", "drive.speed=1:400:1rad/s", "--param", "spring.stiffness=1:400:1N/m"], "points"),
])
def test_bad_sweep_options(tmp_path, args, fragment):
    proc = run_cli("sweep", SWEEP, "--param", "drive.speed=20:30:5rad/s", *args, "--out", str(tmp_path / "o"), "-q")
    check_one_line(proc, 2, fragment)
    assert not (tmp_path / "o").exists()


def test_unreachable_dask_scheduler_fails_fast(tmp_path):
    started = time.monotonic()
    proc = run_cli("sweep", SWEEP, "--param", "drive.speed=20:30:5rad/s", "--scheduler", "tcp://127.0.0.1:1",
                   "--out", str(tmp_path / "o"), "-q")
    assert time.monotonic() - started < 4  # a refused port fails at once, not after the Client's 5 s of retries
    check_one_line(proc, 1, "cannot connect")


def test_force_spline_step(tmp_path):
    proc = run_cli("force-spline", SWEEP, "--out", str(tmp_path / "o"), "--step", "-1")
    check_one_line(proc, 2, "--step")


@pytest.mark.parametrize("make, fragment", [
    (lambda d: (d / "out").write_text("a file"), "exists and is not a folder"),
    (lambda d: (d / "file").write_text("a file"), "is a file"),
])
def test_bad_out_is_found_before_any_work(tmp_path, make, fragment):
    make(tmp_path)
    out = tmp_path / "out" if fragment.startswith("exists") else tmp_path / "file" / "out"
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    check_one_line(run_cli("run", str(path), "--out", str(out), "-q"), 2, fragment)


def test_report_refuses_a_truncated_time_series_and_never_writes_outside(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    run_dir = tmp_path / "run"
    assert run_cli("run", str(path), "--out", str(run_dir), "-q").returncode == 0
    summary = json.loads((run_dir / "summary.json").read_text())
    # a hostile name read back from a results file never becomes a path
    summary.pop("timeseries_sha256")
    summary["scenario"] = "../../escaped-report"
    (run_dir / "summary.json").write_text(json.dumps(summary))
    assert run_cli("report", str(run_dir), "--out", str(tmp_path / "r")).returncode == 0
    assert not any(p.name.startswith("escaped") for p in tmp_path.parent.iterdir())
    assert all(p.resolve().is_relative_to((tmp_path / "r").resolve()) for p in (tmp_path / "r").rglob("*"))
    # a truncated time series is refused
    assert run_cli("run", str(path), "--out", str(run_dir), "-q").returncode == 0
    text = (run_dir / "timeseries.csv").read_text()
    (run_dir / "timeseries.csv").write_text(text[: len(text) // 2])
    check_one_line(run_cli("report", str(run_dir), "--out", str(tmp_path / "r2")), 2, "truncated")


def test_a_rocking_crank_has_no_full_revolution(tmp_path):
    """A crank rocking about BDC never turns through a full revolution: the summary says so and the
    cycle metrics are absent, not computed on a rocking interval."""
    path = tmp_path / "s.yaml"
    path.write_text(GOOD.replace("spring: {stiffness: 1250 N/m, preload: auto}", "")
                    .replace("drive: {type: constant-speed, speed: 25 rad/s}",
                             "drive: {type: torque, initial_speed: 1 rad/s, initial_angle: 180 deg}")
                    .replace("simulation: {cycles: 2}", "simulation: {duration: 1 s, output_step: 1 ms}")
                    .replace("    variants:\n      conventional: {spring: null}\n      resonance: {}\n", "")
                    .replace("variants:\n  conventional: {spring: null}\n  resonance: {}\n", "")
                    + "spring: {stiffness: 5000 N/m, free_offset: -50 mm}\n")
    proc = run_cli("run", str(path), "--out", str(tmp_path / "o"))
    assert proc.returncode == 0, proc.stderr
    variant = json.loads((tmp_path / "o" / "summary.json").read_text())["variants"]["base"]
    assert variant["window"]["full_cycle"] is False and variant["metrics"] == {}
    assert "no full monotonic crank revolution" in proc.stdout


def test_failing_torque_driven_run_keeps_its_samples(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(MOTOR.replace("duration: 0.2 s", "duration: 0.2 s, max_speed: 5 rad/s"))
    proc = run_cli("run", str(path), "--out", str(tmp_path / "o"), "-q")
    assert proc.returncode == 1 and "max_speed" in proc.stderr
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["status"] == "incomplete" and (tmp_path / "o" / "timeseries.csv").stat().st_size > 100


def test_connections_convert_units_of_the_same_dimension(tmp_path):
    """An FMU input declared in rpm is fed the crank speed converted from rad/s (scale 60 / 2 pi), not the
    rad/s number: the DC motor, whose equations read its input as given, then settles 2 pi / 60 times
    lower than with a rad/s input (the conversion reaches the FMU; it is not passed through silently)."""
    import math
    import re

    from cosim.api import load
    fmu = tmp_path / "rpm.fmu"
    with zipfile.ZipFile(ROOT / "fmus/DCShuntMotor.fmu") as src, zipfile.ZipFile(fmu, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                text = text.replace('<Unit name="rad/s" />', '<Unit name="rad/s" />\n        <Unit name="rpm" />')
                text = re.sub(r'(<Float64 [^>]*name="w"[^>]*?unit=")rad/s"', r'\1rpm"', text)
                assert 'unit="rpm"' in text
                data = text.encode()
            dst.writestr(item, data)
    runs = {}
    for name, path in (("rad/s", ROOT / "fmus/DCShuntMotor.fmu"), ("rpm", fmu)):
        scenario = tmp_path / f"{name.replace('/', '')}.yaml"
        scenario.write_text(MOTOR.replace(str(ROOT / "fmus/DCShuntMotor.fmu"), str(path))
                            .replace("duration: 0.2 s", "duration: 6 s"))  # the rpm run's last revolution past its start
        runs[name] = load(scenario).run()
    assert runs["rpm"].complete
    ratio = runs["rpm"].metrics["speed_mean"] / runs["rad/s"].metrics["speed_mean"]
    assert ratio == pytest.approx(2 * math.pi / 60, rel=2e-3)


# ---------------------------------------------------------------- data loss: never touch what is not ours
def test_a_symlinked_out_keeps_the_users_files_and_stays_a_link(tmp_path):
    """--out a symlink to a folder of the user's own files: the results go into that folder beside them;
    the link stays a link, and the user's files stay, unchanged, through a rerun (class: no loss)."""
    mine = tmp_path / "drawings"
    mine.mkdir()
    (mine / "notes.txt").write_text("my notes")
    (mine / "part.dxf").write_bytes(b"\x00\x01drawing")
    link = tmp_path / "link"
    link.symlink_to(mine, target_is_directory=True)
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    for _ in range(2):
        assert run_cli("run", str(path), "--out", str(link), "-q").returncode == 0
        assert link.is_symlink() and link.resolve() == mine.resolve()
        assert (mine / "notes.txt").read_text() == "my notes" and (mine / "part.dxf").read_bytes() == b"\x00\x01drawing"
        assert sorted(p.name for p in mine.iterdir()) == ["notes.txt", "part.dxf", "summary.json", "timeseries.csv"]
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".") and "lock" not in p.name]


def test_a_users_files_in_a_plain_out_folder_are_never_moved(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    inode = (out / "notes.txt").stat().st_ino
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    assert run_cli("run", str(path), "--out", str(out), "-q").returncode == 0
    assert (out / "notes.txt").stat().st_ino == inode and (out / "notes.txt").read_text() == "mine"


def test_a_run_never_writes_over_its_own_scenario(tmp_path):
    folder = tmp_path / "job"
    folder.mkdir()
    scenario = folder / "summary.json"
    scenario.write_text(GOOD)
    proc = run_cli("run", str(scenario), "--out", str(folder), "-q")
    check_one_line(proc, 2, "would write over its input")
    assert str(scenario) in proc.stderr and scenario.read_text() == GOOD


def test_a_run_never_writes_over_its_force_spline(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    spline = out / "timeseries.csv"
    spline.write_text("angle_deg,force_N\n0,1\n90,2\n180,1\n270,0\n")
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + f"load: {{type: spline, file: {spline}}}\n")
    proc = run_cli("run", str(path), "--out", str(out), "-q")
    check_one_line(proc, 2, "would write over its input")
    assert "angle_deg" in spline.read_text()


def test_force_spline_never_writes_over_the_spline_its_scenario_reads(tmp_path):
    spline = tmp_path / "resonance.csv"
    spline.write_text("angle_deg,force_N\n0,1\n90,2\n180,1\n270,0\n")
    before = spline.read_text()
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + "load: {type: spline, file: resonance.csv}\n")
    proc = run_cli("force-spline", str(path), "--out", str(tmp_path), "-q")
    check_one_line(proc, 2, "would write over its input")
    assert spline.read_text() == before


def test_two_scenarios_into_one_out_at_once_leave_one_whole_run(tmp_path):
    """Two different scenarios started together into one --out, twice: one writes its results whole, the
    other is refused with one line (the lock is held from before the run until the files are in place);
    the folder never mixes the two nor keeps temporaries (class: no loss)."""
    import subprocess
    import sys
    from cosim.results.files import read_run
    slow = GOOD.replace("simulation: {cycles: 2}", "simulation: {cycles: 2, samples_per_cycle: 150000}")
    a, b = tmp_path / "a.yaml", tmp_path / "b.yaml"
    a.write_text(slow.replace("name: hostile", "name: first"))
    b.write_text(slow.replace("name: hostile", "name: second").replace("speed: 25 rad/s", "speed: 30 rad/s"))
    out = tmp_path / "out"
    for _ in range(2):
        procs = [subprocess.Popen([sys.executable, "-m", "cosim.cli", "run", str(p), "--out", str(out), "-q"],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True) for p in (a, b)]
        results = [(p.wait(timeout=120), p.stderr.read()) for p in procs]
        codes = sorted(code for code, _ in results)
        assert codes == [0, 2], results
        refused = next(err for code, err in results if code == 2)
        assert "another cosim" in refused and len(refused.strip().splitlines()) == 1
        winner = "first" if results[0][0] == 0 else "second"
        assert read_run(out)["summary"]["scenario"] == winner  # the SHA-256 of its time series matches too
        assert sorted(p.name for p in out.iterdir()) == ["summary.json", "timeseries.csv"]


# ---------------------------------------------------------------- wrong numbers: never
def test_a_coarse_output_step_gives_no_cycle_metrics_rather_than_wrong_ones(tmp_path):
    """A torque-driven run of 2 s sampled every 0.25 s has 9 samples, its 'last revolution' a sample or two:
    the cycle metrics are left out and said so (summary.json and one warning line), never reported."""
    path = tmp_path / "s.yaml"
    path.write_text("name: coarse\n" + MECHANISM_YAML +
                    "drive: {type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}\n"
                    "simulation: {duration: 2 s, output_step: 0.25 s}\n")
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q")
    assert proc.returncode == 0 and "cycle metrics omitted" in proc.stderr and len(proc.stderr.splitlines()) == 1
    variant = json.loads((tmp_path / "out/summary.json").read_text())["variants"]["base"]
    assert "torque_rms" not in variant["metrics"] and "at least 64" in variant["cycle_metrics"]


def test_a_force_spline_with_a_byte_order_mark_keeps_its_first_point(tmp_path):
    rows = "".join(f"{a},{100 if a == 0 else 1}\n" for a in range(0, 360, 30))  # the first point stands out
    (tmp_path / "plain.csv").write_text(rows)
    (tmp_path / "bom.csv").write_bytes(b"\xef\xbb\xbf" + rows.encode())
    peaks = []
    for name in ("plain", "bom"):
        path = tmp_path / f"{name}.yaml"
        path.write_text(GOOD + f"load: {{type: spline, file: {name}.csv}}\n")
        assert run_cli("run", str(path), "--out", str(tmp_path / name), "-q").returncode == 0
        summary = json.loads((tmp_path / name / "summary.json").read_text())
        peaks.append(summary["variants"]["resonance"]["metrics"]["joint_B_peak"])
    assert peaks[0] == peaks[1]


@pytest.mark.parametrize("first", ["0x,5", "0,", "angle"])
def test_a_malformed_first_spline_row_is_an_error_not_a_dropped_point(tmp_path, first):
    (tmp_path / "f.csv").write_text(first + "\n" + "".join(f"{a},1\n" for a in range(30, 360, 30)))
    path = tmp_path / "s.yaml"
    path.write_text(GOOD + "load: {type: spline, file: f.csv}\n")
    check_one_line(run_cli("run", str(path), "-q", cwd=tmp_path), 2, "f.csv:1: expected two numbers")


# ---------------------------------------------------------------- one clean line, exit 2
@pytest.mark.parametrize("drive", ["{type: constant-speed, speed: 25 rad/s}",
                                   "{type: ramp, acceleration: 10 rad/s^2, final_speed: 30 rad/s}",
                                   "{type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}"])
def test_an_output_step_of_a_picosecond_is_refused(tmp_path, drive):
    path = tmp_path / "s.yaml"
    path.write_text("name: tiny\n" + MECHANISM_YAML + f"drive: {drive}\nsimulation: {{duration: 10 s, output_step: 1e-12 s}}\n")
    check_one_line(run_cli("run", str(path), "--out", str(tmp_path / "o"), "-q"), 2, "max_samples", path)


@pytest.mark.parametrize("command", [["run", "SCENARIO", "--out", "/proc/cosim-out"],
                                     ["reproduce", "--out", "/proc/cosim-out"],
                                     ["build-fmus", "--fmus", "/proc/cosim-out"]])
def test_an_out_folder_under_proc_is_refused(tmp_path, command):
    path = tmp_path / "s.yaml"
    path.write_text(GOOD)
    proc = run_cli(*[str(path) if c == "SCENARIO" else c for c in command], "-q" if command[0] != "build-fmus" else "--quiet")
    check_one_line(proc, 2, "cannot be written")


@pytest.mark.parametrize("param, fragment", [
    ("drive.sped=1,2", "drive.sped: unknown key"),
    ("name.x=1,2", "--param name.x: name is a value"),
    ("drive.speed=20,nan,30", "'nan' is not a finite number"),
    ("drive.speed=inf", "'inf' is not a finite number"),
    ("drive=1,2", "--param drive: drive is a section, not a value"),
    ("variants.x=1,2", "--param variants.x: a sweep varies the scenario's values, not its variants"),
    ("drive.speed=10,20 furlongs", "drive.speed: expected an angular velocity"),
])
def test_bad_sweep_grids(tmp_path, param, fragment):
    proc = run_cli("sweep", SWEEP, "--param", param, "--out", str(tmp_path / "o"), "-q")
    check_one_line(proc, 2, fragment)
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("address", ["not-a-url", "tcp://", "tcp://host:99999", "http//x:1"])
def test_a_scheduler_that_is_not_an_address(tmp_path, address):
    proc = run_cli("sweep", SWEEP, "--param", "drive.speed=20,30", "--scheduler", address, "--out", str(tmp_path / "o"), "-q")
    check_one_line(proc, 2, "--scheduler")


def test_tune_out_an_existing_file(tmp_path):
    (tmp_path / "afile").write_text("x")
    proc = run_cli("tune", str(SCENARIOS / "chapter2/table-2.3-optimal-speed-slider-crank.yaml"), "--out",
                   str(tmp_path / "afile"))
    check_one_line(proc, 2, "exists and is not a folder")
    assert (tmp_path / "afile").read_text() == "x"


def test_an_anchor_bomb_in_the_sweep_section(tmp_path):
    levels = ['a: &a ["1", "1", "1", "1", "1", "1", "1", "1", "1"]']
    for prev, name in zip("abcdef", "bcdefg"):
        levels.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    path = tmp_path / "bomb.yaml"
    path.write_text(GOOD + "sweep:\n  parameters:\n" + "".join(f"    {line}\n" for line in levels))
    started = time.monotonic()
    check_one_line(run_cli("sweep", str(path), "--out", str(tmp_path / "o"), "-q"), 2, "expands to more than", path)
    assert time.monotonic() - started < 10


def test_a_non_ascii_name_names_its_default_folder(tmp_path):
    """Decided: a scenario's name may hold letters of any script; without --out it runs into out/<name>."""
    path = tmp_path / "s.yaml"
    path.write_text(GOOD.replace("name: hostile", "name: Düsenströmung"))
    proc = run_cli("run", str(path), "-q", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "out" / "Düsenströmung" / "summary.json").is_file()


def test_a_full_disk_while_writing_is_one_line(tmp_path, monkeypatch):
    """ENOSPC while a sweep writes its table: one line naming the file, exit 1, the folder as it was."""
    import errno
    import cosim.analysis.sweep_output as output

    def full(path, text):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))
    monkeypatch.setattr(output, "atomic_write_text", full)
    proc = run_cli("sweep", SWEEP, "--param", "drive.speed=20,30", "--out", str(tmp_path / "o"), "-q", "--workers", "1")
    check_one_line(proc, 1, "No space left on device")
    assert "sweep.csv" in proc.stderr


def _free_port() -> int:
    import socket
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_sweep_whose_last_dask_worker_dies_keeps_what_finished(tmp_path, monkeypatch):
    """The only Dask worker is killed once the first batch is back: the sweep does not wait for ever. With
    no live worker for NO_WORKER_TIMEOUT (3 s here, 60 s by default) the points still out fail, named with
    their count in one line, the finished ones are written to sweep.csv, and the exit code is 1 (class: no
    hang)."""
    pytest.importorskip("distributed")
    import csv
    import os
    import signal
    import subprocess
    import sys
    import threading
    import cosim.analysis.sweep as sweep
    monkeypatch.setattr(sweep, "NO_WORKER_TIMEOUT", 3.0)
    monkeypatch.setattr(sweep, "GATHER_TIMEOUT", 2.0)
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    bin_dir = os.path.dirname(sys.executable)
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__DAEMON": "False"}
    scheduler = subprocess.Popen([os.path.join(bin_dir, "dask"), "scheduler", "--port", str(port), "--no-dashboard"],
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path, env=env)
    worker = subprocess.Popen([os.path.join(bin_dir, "dask"), "worker", address, "--no-nanny", "--nthreads", "1",
                               "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=tmp_path,
                              env=env)
    try:
        from dask.distributed import Client
        with Client(address, timeout="20s") as watcher:
            watcher.wait_for_workers(1, timeout=30)

            def kill_after_the_first_batch():
                deadline = time.monotonic() + 60
                while time.monotonic() < deadline:
                    done = watcher.run_on_scheduler(
                        lambda dask_scheduler: sum(ts.state == "memory" for ts in dask_scheduler.tasks.values()))
                    if done:  # a batch is back: cosim fetches it at once (a second is plenty), then the kill
                        time.sleep(1.0)
                        worker.send_signal(signal.SIGKILL)
                        return
                    time.sleep(0.05)
            killer = threading.Thread(target=kill_after_the_first_batch, daemon=True)
            killer.start()
            started = time.monotonic()
            proc = run_cli("sweep", SWEEP, "--param", "drive.speed=10:50:0.02rad/s", "--scheduler", address,
                           "--out", str(tmp_path / "o"), "-q")
            killer.join(timeout=5)
        assert time.monotonic() - started < 60
        assert proc.returncode == 1, proc.stderr
        lines = [line for line in proc.stderr.splitlines() if "error" in line]
        assert len(lines) == 1 and "point(s) failed" in lines[0] and "no live worker for 3 s" in lines[0], proc.stderr
        with open(tmp_path / "o" / "sweep.csv") as fh:
            rows = [r for r in csv.DictReader(fh) if r["status"] == "ok"]
        assert 0 < len(rows) < 4001  # the finished points, not all 4001 (the lost ones' rows say failed)
    finally:
        for p in (worker, scheduler):
            p.kill()
            p.wait(timeout=10)


def test_an_atomic_write_leaves_the_users_permissions(tmp_path):
    """A file written whole-or-not-at-all (reports, calibration.json, an exported .ssp) gets the mode the
    user's umask gives a new file, not the temporary file's private 0600; an old file is replaced."""
    import os
    from cosim.atomic import atomic_write_text
    target = tmp_path / "report.md"
    target.write_text("old")
    old = os.umask(0o027)
    try:
        atomic_write_text(target, "new")
    finally:
        os.umask(old)
    assert target.read_text() == "new" and target.stat().st_mode & 0o777 == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["report.md"]  # no temporary file left
