"""Shared fixtures: the Table 2.1 rigid-body mechanisms and helpers to run the CLI."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cosim.mechanism import JointFriction, Link, MechanismParameters, Spring

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = ROOT / "scenarios"


def table_2_1(kind: str, stiffness: float | None = None, gravity=(0.0, 0.0, 0.0), friction=None,
              damping: float = 0.0, preload: float = 0.0) -> MechanismParameters:
    """Table 2.1 rigid body: l1 50 mm, l2 150 mm, 1 kg and 1 kg*mm^2 each, centres of mass mid-link."""
    return MechanismParameters(kind, Link(0.05, 1.0, 1e-6, 0.025), Link(0.15, 1.0, 1e-6, 0.075), 1.0, gravity,
                               Spring(stiffness, preload) if stiffness else None, damping, friction or {})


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


def run_cli(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "cosim.cli", *args], capture_output=True, text=True,
                          cwd=cwd or ROOT)


@pytest.fixture(scope="session")
def scenario_output(tmp_path_factory):
    """Run a committed scenario through `cosim run` once per session; returns the output folder."""
    cache: dict[str, Path] = {}

    def _run(relative: str) -> Path:
        if relative not in cache:
            out = tmp_path_factory.mktemp("run")
            proc = run_cli("run", str(SCENARIOS / relative), "--out", str(out), "-q")
            assert proc.returncode == 0, proc.stderr
            cache[relative] = out
        return cache[relative]

    return _run


@pytest.fixture(scope="session")
def run_scenario(scenario_output):
    """The summary.json of a committed scenario run through `cosim run`."""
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


def build_cs_fmu(destination: Path) -> Path:
    """Compile the hand-written FMI 2.0 Co-Simulation DC motor (tests/data/dc_motor_cs) into an FMU."""
    import shutil
    import zipfile

    import fmpy
    src = ROOT / "tests" / "data" / "dc_motor_cs"
    build = destination.parent / "dc_motor_cs_build"
    build.mkdir(parents=True, exist_ok=True)
    library = build / "dc_motor_cs.so"
    headers = Path(fmpy.__file__).parent / "c-code"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O2", f"-I{headers}", str(src / "dc_motor_cs.c"), "-o", str(library),
                    "-lm"], check=True, capture_output=True)
    with zipfile.ZipFile(destination, "w") as zf:
        zf.write(src / "modelDescription.xml", "modelDescription.xml")
        zf.write(library, "binaries/linux64/dc_motor_cs.so")
    shutil.rmtree(build, ignore_errors=True)
    return destination


@pytest.fixture(scope="session")
def cs_motor_fmu(tmp_path_factory) -> Path:
    return build_cs_fmu(tmp_path_factory.mktemp("cs") / "DCShuntMotorCS.fmu")
