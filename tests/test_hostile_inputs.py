"""A catalogue of bad inputs, faults and hostile files, run the way a careful user, a tired user and an
attacker would. Each case must end within its bound with exit 2 (input) or 1 (a run that failed), one
clear line naming the file (or option) and the key, no traceback, no "internal error", nothing written
outside the output folder, and never a wrong result reported as complete. Grow it with every fix."""

import json
import textwrap
import time
import zipfile

import pytest

from conftest import MECHANISM_YAML, ROOT, SCENARIOS, run_cli

GOOD = "name: hostile\n" + MECHANISM_YAML + textwrap.dedent("""\
    spring: {stiffness: 1250 N/m, preload: auto}
    drive: {type: constant-speed, speed: 25 rad/s}
    simulation: {cycles: 2}
    variants:
      conventional: {spring: null}
      resonance: {}
    """)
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
    assert time.monotonic() - started < 15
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
                            .replace("duration: 0.2 s", "duration: 3 s"))
        runs[name] = load(scenario).run()
    assert runs["rpm"].complete
    ratio = runs["rpm"].metrics["speed_mean"] / runs["rad/s"].metrics["speed_mean"]
    assert ratio == pytest.approx(2 * math.pi / 60, rel=2e-3)
