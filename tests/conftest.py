"""Shared fixtures: the Table 2.1 rigid-body mechanisms and helpers to run the CLI."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cosim.mechanism import JointFriction, Link, MechanismParameters, Spring

# pytest-xdist already runs one test process per core: cosim's own pools default to one worker here
# (a test that wants more asks for them)
import os  # noqa: E402

os.environ.setdefault("COSIM_WORKERS", "1")
# the suite's cache (pint's and CoolProp's numbers, the SSP extractions of its many test systems) in the
# temporary folder, shared by its runs, never in the user's own ~/.cache/cosim
import tempfile  # noqa: E402

os.environ.setdefault("COSIM_CACHE_DIR", str(Path(tempfile.gettempdir()) / f"cosim-test-cache-{os.getuid()}"))

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


def table_2_1(kind: str, stiffness: float | None = None, gravity=(0.0, 0.0, 0.0), friction=None,
              damping: float = 0.0, preload: float = 0.0) -> MechanismParameters:
    """Table 2.1 rigid body: l1 50 mm, l2 150 mm, 1 kg and 1 kg*mm^2 each, centres of mass mid-link."""
    return MechanismParameters(kind, Link(0.05, 1.0, 1e-6, 0.025), Link(0.15, 1.0, 1e-6, 0.075), 1.0, gravity,
                               Spring(stiffness, preload) if stiffness else None, damping, friction or {})


#: the Table 2.1 slider-crank as a scenario's mechanism section: the running mechanism of the FMU tests
MECHANISM_YAML = """\
mechanism:
  type: slider-crank
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}
"""

#: the rest of a two-variant Table 3.1 scenario after MECHANISM_YAML: the 1250 N/m spring, 25 rad/s, and its
#: conventional (spring removed) and resonance variants
TWO_VARIANTS_YAML = """\
spring: {stiffness: 1250 N/m, preload: auto}
drive: {type: constant-speed, speed: 25 rad/s}
simulation: {cycles: 2}
variants:
  conventional: {spring: null}
  resonance: {}
"""


def two_variant_scenario(name: str) -> str:
    """The text of a small two-variant scenario named `name` (the bad-input and file tests' GOOD)."""
    return f"name: {name}\n" + MECHANISM_YAML + TWO_VARIANTS_YAML


def bounce_times(n: int, h0: float = 2.0, e: float = 0.7, g: float = 9.81) -> list[float]:
    """The first n bounce times of a ball dropped from h0: t1 = sqrt(2 h0 / g), t(k+1) = t(k) + 2 e^k t1."""
    import math
    t1 = math.sqrt(2 * h0 / g)
    times = [t1]
    for k in range(1, n):
        times.append(times[-1] + 2 * e ** k * t1)
    return times


def patched_fmu(fmu: Path, destination: Path, old: bytes, new: bytes) -> Path:
    """A copy of an FMU whose modelDescription.xml has `old` replaced by `new` (to test what a description says)."""
    import zipfile
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(destination, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "modelDescription.xml":
                assert old in data, f"{old!r} is not in {fmu.name}'s description"
                data = data.replace(old, new)
            dst.writestr(item, data)
    return destination


def random_mechanism(rng: np.random.Generator, kind: str, friction: bool = False) -> MechanismParameters:
    l1 = rng.uniform(0.02, 0.1)
    l2 = l1 * rng.uniform(2.0, 5.0)
    fr = {}
    if friction:
        joints = ("A", "B", "C", "D") if kind == "slider-crank" else ("A", "B", "C", "E")
        fr = {j: JointFriction(0.3, 0.2, 0.01 if j in ("A", "B", "C") and kind == "slider-crank" or j == "A" else 0.0)
              for j in joints}
    return MechanismParameters(
        kind, Link(l1, rng.uniform(0.1, 3), rng.uniform(1e-6, 1e-3), rng.uniform(0, l1)),
        Link(l2, rng.uniform(0.1, 3), rng.uniform(1e-6, 1e-2), rng.uniform(0, 0.9 * l2)), rng.uniform(0.1, 5),
        tuple(rng.uniform(-10, 10, 3)), Spring(rng.uniform(100, 5000), rng.uniform(-20, 20), rng.uniform(-0.01, 0.01)),
        rng.uniform(0, 5), fr)


def run_cli_process(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """`cosim ARGS` as a real subprocess (the CLI smoke tests)."""
    return subprocess.run([sys.executable, "-m", "cosim.cli", *args], capture_output=True, text=True,
                          cwd=cwd or ROOT)


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """`cosim ARGS` in this process (same exit code, stdout and stderr as the console script)."""
    import contextlib
    import io
    import os

    from cosim.cli import main
    out, err = io.StringIO(), io.StringIO()
    previous = os.getcwd()
    os.chdir(cwd or ROOT)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main(list(args))
            except SystemExit as exc:
                code = exc.code if isinstance(exc.code, int) else 1
    finally:
        os.chdir(previous)
    return subprocess.CompletedProcess(["cosim", *args], code, out.getvalue(), err.getvalue())


def run_committed(relative: str):
    """Every variant of a committed scenario, run in this process once per session (cosim.api caches
    runs by path and content hash, so the studies reuse them too): (scenario, {variant: Run})."""
    from cosim.api import run_scenario
    from cosim.scenario import load_scenario
    scenario = load_scenario(SCENARIOS / relative)
    return scenario, run_scenario(scenario)[0]


@pytest.fixture(scope="session")
def scenario_output(tmp_path_factory):
    """A committed scenario's run folder (summary.json, timeseries.csv), written once per session."""
    from cosim.results.files import summary_dict, write_results
    cache: dict[str, Path] = {}

    def _run(relative: str) -> Path:
        if relative not in cache:
            out = tmp_path_factory.mktemp("run")
            scenario, runs = run_committed(relative)
            assert all(r.complete for r in runs.values()), [r.message for r in runs.values()]
            write_results(out, summary_dict(scenario, runs.values(), 0.0), list(runs.values()))
            cache[relative] = out
        return cache[relative]

    return _run


@pytest.fixture(scope="session")
def run_scenario(scenario_output):
    """The summary.json of a committed scenario run."""
    return lambda relative: json.loads((scenario_output(relative) / "summary.json").read_text())


def read_timeseries(out: Path) -> dict[str, dict[str, np.ndarray]]:
    """timeseries.csv as {variant: {column: array}}."""
    import csv
    with (out / "timeseries.csv").open() as fh:
        reader = csv.reader(fh)
        header = next(reader)
        rows: dict[str, list] = {}
        for row in reader:
            rows.setdefault(row[0], []).append([float(x) for x in row[1:]])
    return {v: dict(zip(header[1:], np.asarray(r).T)) for v, r in rows.items()}


def build_c_fmu(folder: str, identifier: str, destination: Path) -> Path:
    """Compile a hand-written C FMU of tests/data/<folder> (FMI 2 or 3 headers of fmpy's package) into an FMU."""
    import shutil
    import zipfile

    import fmpy
    src = ROOT / "tests" / "data" / folder
    build = destination.parent / f"{identifier}_build"
    build.mkdir(parents=True, exist_ok=True)
    library = build / f"{identifier}.so"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", f"-I{headers}", f"-I{src.parent}", str(src / f"{identifier}.c"), "-o", str(library),
                    "-lm"], check=True, capture_output=True)
    platform = "x86_64-linux" if 'fmiVersion="3.0"' in (src / "modelDescription.xml").read_text() else "linux64"
    with zipfile.ZipFile(destination, "w") as zf:
        zf.write(src / "modelDescription.xml", "modelDescription.xml")
        zf.write(library, f"binaries/{platform}/{identifier}.so")
    shutil.rmtree(build, ignore_errors=True)
    return destination


def build_cs_fmu(destination: Path) -> Path:
    """The hand-written FMI 2.0 Co-Simulation DC motor (tests/data/dc_motor_cs) as an FMU."""
    return build_c_fmu("dc_motor_cs", "dc_motor_cs", destination)


@pytest.fixture(scope="session")
def cs_motor_fmu(tmp_path_factory) -> Path:
    return build_cs_fmu(tmp_path_factory.mktemp("cs") / "DCShuntMotorCS.fmu")


def _c_fmu_fixture(folder: str, identifier: str, file_name: str):
    """A session fixture that builds the hand-written C FMU of tests/data/<folder> once."""
    @pytest.fixture(scope="session")
    def fixture(tmp_path_factory) -> Path:
        return build_c_fmu(folder, identifier, tmp_path_factory.mktemp(identifier) / file_name)
    return fixture


#: the hand-written test FMUs (tests/data/<folder>: C source and modelDescription.xml), built at test time
bouncing_ball_fmu = _c_fmu_fixture("bouncing_ball_me", "bouncing_ball", "BouncingBall.fmu")
bouncing_ball3_fmu = _c_fmu_fixture("bouncing_ball3", "bouncing_ball3", "BouncingBall3.fmu")
gain_fmu = _c_fmu_fixture("gain_me", "gain", "Gain.fmu")
relay_fmu = _c_fmu_fixture("relay_me", "relay", "Relay.fmu")
counter_fmu = _c_fmu_fixture("counter_me", "counter", "Counter.fmu")
switch_fmu = _c_fmu_fixture("switch_me", "switch", "Switch.fmu")
counter_cs_fmu = _c_fmu_fixture("counter_cs", "counter_cs", "CounterCS.fmu")
feedthrough_cs_fmu = _c_fmu_fixture("feedthrough_cs", "feedthrough_cs", "FeedThroughCS.fmu")
discrete_in_fmu = _c_fmu_fixture("discrete_in_me", "discrete_in", "DiscreteIn.fmu")
decay3_fmu = _c_fmu_fixture("decay3", "decay3", "Decay3.fmu")
