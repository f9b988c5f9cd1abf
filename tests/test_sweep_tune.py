"""Sweeps, the resonance finder and tuning (Section 2.5), local processes and a real Dask cluster."""

import csv
import json
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import SCENARIOS, run_cli, run_cli_process
from cosim.analysis.sweep import SweepSetup, parse_values, run_points
from cosim.analysis.tune import tune

SY = SCENARIOS / "chapter3/table-3.1-scotch-yoke.yaml"
SC = SCENARIOS / "chapter3/table-3.1-slider-crank.yaml"


def test_parse_values():
    assert parse_values("10:20:5rad/s") == ["10 rad/s", "15 rad/s", "20 rad/s"]
    assert parse_values("625, 1250 N/m") == ["625 N/m", "1250 N/m"]
    assert parse_values("1 kg, 2 kg") == ["1 kg", "2 kg"]
    with pytest.raises(ValueError, match="step > 0"):
        parse_values("10:5:1 rad/s")


def read_csv(path: Path) -> list[dict]:
    with path.open() as fh:
        return list(csv.DictReader(fh))


def test_sweep_cli_table_and_failed_points(tmp_path):
    out = tmp_path / "sweep"
    proc = run_cli("sweep", str(SC), "--param", "drive.speed=20:30:5rad/s", "--param",
                   "mechanism.rod.length=40,150mm", "--out", str(out), "--workers", "2", "-q")
    # rod 40 mm is shorter than the crank: those points fail, are reported, and their rows say failed and
    # why; the exit code says not every point ran
    assert proc.returncode == 1, proc.stderr
    assert "must be longer than crank.length" in proc.stderr and "Traceback" not in proc.stderr
    assert "9 of 18 points failed" in proc.stderr
    table = read_csv(out / "sweep.csv")
    failed = [r for r in table if r["status"] == "failed"]
    assert len(table) == 18 and len(failed) == 9
    assert all(float(r["mechanism.rod.length"]) == pytest.approx(0.04) and r["torque_rms"] == ""
               and "must be longer than crank.length" in r["reason"] for r in failed)
    rows = [r for r in table if r["status"] == "ok"]
    assert len(rows) == 3 * 3 and all(r["reason"] == "" for r in rows)  # 3 variants x 3 speeds x the valid rod length
    assert {r["variant"] for r in rows} == {"conventional", "resonance", "resonance-case2"}
    assert all(float(r["mechanism.rod.length"]) == pytest.approx(0.15) for r in rows)
    at25 = [r for r in rows if float(r["drive.speed"]) == 25 and r["variant"] == "conventional"][0]
    assert float(at25["torque_rms"]) == pytest.approx(1.070, abs=1e-3)  # Table 3.1 through the sweep
    assert (out / "sweep.png").stat().st_size > 1000


def test_sweep_with_only_bad_points_is_an_input_error(tmp_path):
    proc = run_cli_process("sweep", str(SC), "--param", "drive.sped=20:30:5rad/s", "--out", str(tmp_path / "o"))
    assert proc.returncode == 2 and "unknown key" in proc.stderr
    assert not (tmp_path / "o").exists()


def test_parallel_results_equal_serial():
    setup = SweepSetup(SC)
    points = setup.points({"drive.speed": parse_values("10:40:3rad/s")})
    serial = run_points(setup, points, workers=1, progress=False)
    parallel = run_points(setup, points, workers=2, progress=False)
    assert [r.metrics for r in serial] == [r.metrics for r in parallel]


def test_resonance_finder_scotch_yoke_recovers_sqrt_k_over_m():
    r = tune(SweepSetup(SY), "resonance", "drive.speed", ("10 rad/s", "40 rad/s"))
    assert r["optimum"] == pytest.approx(np.sqrt(1250 / 2.0), rel=1e-3)
    assert r["estimate"] == pytest.approx(25.0, rel=1e-12)


def test_resonance_finder_slider_crank_shift_comes_from_the_model():
    """Section 2.2 / Fig. 2.10: the slider-crank optimum differs from sqrt(k/m); it is the speed of minimum
    RMS torque of the model itself, checked against a dense constant-speed scan."""
    path = SCENARIOS / "chapter2/table-2.3-optimal-speed-slider-crank.yaml"
    setup = SweepSetup(path)
    r = tune(setup, "base", "drive.speed", ("30 rad/s", "70 rad/s"))
    points = setup.points({"drive.speed": list(np.linspace(44, 52, 81))})
    scan = run_points(setup, points, workers=1, progress=False)
    best = min(scan, key=lambda s: s.metrics["torque_rms"]).parameters["drive.speed"]
    assert r["optimum"] == pytest.approx(best, abs=0.1)
    assert abs(r["optimum"] - r["estimate"]) > 1.0  # shifted from Eq. 2.3's 50 rad/s
    assert r["optimum"] == pytest.approx(47.67, rel=0.015)  # Table 2.3 (MSC ADS optimum 47.67 rad/s)


@pytest.mark.parametrize("mech, published", [("slider-crank", 2.768), ("scotch-yoke", 2.978)])
def test_table_2_4_optimal_slider_mass(tmp_path, mech, published):
    """Table 2.4 within 3 %: the Scotch-yoke optimum is exactly k / w^2 - m2 = 2.945 kg here (ADAMS: 2.978)."""
    out = tmp_path / "t"
    proc = run_cli("tune", str(SCENARIOS / f"chapter2/table-2.4-optimal-mass-{mech}.yaml"), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    r = json.loads((out / "tune.json").read_text())["variants"]["base"]
    assert set(r) >= {"parameter", "optimum", "objective", "value", "estimate"}
    assert r["parameter"] == "mechanism.slider.mass" and r["objective"] == "torque_rms"
    assert r["optimum"] == pytest.approx(published, rel=0.03)
    if mech == "scotch-yoke":
        assert r["optimum"] == pytest.approx(r["estimate"], rel=1e-4)


def test_sweep_matches_the_ramp_map(scenario_output):
    """Fig. 2.11: the constant-speed sweep and the slow ramp give the same torque-vs-speed map away from
    the narrow resonance (the ramp adds only J * 1 rad/s^2)."""
    from conftest import read_timeseries
    s = read_timeseries(scenario_output("chapter3/fig-2.11-ramp-slider-crank.yaml"))["conventional"]
    setup = SweepSetup(SCENARIOS / "chapter3/fig-2.11-ramp-slider-crank.yaml")
    speeds = [15.0, 30.0, 45.0]
    sweep = run_points(setup, setup.points({"drive.speed": speeds}, ["conventional"]), workers=1, progress=False)
    for speed, r in zip(speeds, sweep):
        near = np.abs(s["crank_speed"] - speed) < np.pi / speed  # one revolution centred on `speed`
        assert np.max(np.abs(s["torque"][near])) == pytest.approx(r.metrics["torque_peak"], rel=0.03)


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _wait_until_listening(port: int, timeout: float = 30.0) -> None:
    """Until something accepts TCP connections on 127.0.0.1:port (the scheduler is up), at most `timeout` s."""
    import socket
    deadline = time.monotonic() + timeout
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
            return
        except OSError:
            if time.monotonic() > deadline:
                raise
            time.sleep(0.05)


def test_sweep_on_a_real_dask_cluster_equals_embedded(tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    bin_dir = Path(sys.executable).parent
    scheduler = subprocess.Popen([str(bin_dir / "dask"), "scheduler", "--host", "127.0.0.1", "--port", str(port),
                                  "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    workers = []
    try:
        _wait_until_listening(port)
        workers = [subprocess.Popen([str(bin_dir / "dask"), "worker", address, "--nworkers", "1", "--nthreads", "1",
                                     "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                   for _ in range(2)]
        from dask.distributed import Client
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=60)
        args = ["sweep", str(SY), "--param", "drive.speed=20:30:2.5rad/s", "-q"]
        remote = run_cli(*args, "--scheduler", address, "--out", str(tmp_path / "remote"))
        local = run_cli(*args, "--out", str(tmp_path / "local"))
        assert remote.returncode == 0, remote.stderr
        assert local.returncode == 0, local.stderr
        assert (tmp_path / "remote/sweep.csv").read_text() == (tmp_path / "local/sweep.csv").read_text()
    finally:  # the workers first, while the scheduler they say goodbye to is still there, then the scheduler
        for group in (workers, [scheduler]):
            for p in group:
                p.terminate()
            for p in group:
                try:
                    p.wait(timeout=20)
                except subprocess.TimeoutExpired:
                    p.kill()


def test_a_coupled_sweep_keeps_its_duration_and_opens_each_fmu_once(tmp_path, monkeypatch):
    """An FMU-coupled constant-speed scenario sweeps like any other: its points keep simulation.duration
    (the FMU's tank must fill), the FMU file is read and extracted once for all points, and the table is
    the same on one and on two workers; each point equals the scenario run at that speed."""
    import cosim
    scenario = tmp_path / "coupled.yaml"
    scenario.write_text((SCENARIOS / "compressor/spline-vs-coupled.yaml").read_text()
                        .replace("fmus/CompressorStage.fmu", str(SCENARIOS.parent / "fmus/CompressorStage.fmu"))
                        .replace("splines/relief-5bar.csv", str(SCENARIOS / "compressor/splines/relief-5bar.csv"))
                        .replace("duration: 0.5 s, output_step: 0.05 ms", "duration: 0.3 s, output_step: 0.1 ms"))
    import cosim.fmi.description as description
    extracted = []
    unpack = description.extract  # cosim.safezip's checked extraction of an FMU
    monkeypatch.setattr(description, "extract", lambda *a, **k: (extracted.append(a[0]), unpack(*a, **k))[1])
    setup = SweepSetup(scenario)
    points = setup.points({"drive.speed": parse_values("60, 70, 80 rad/s")}, ["coupled"])
    serial = run_points(setup, points, workers=1, progress=False)
    assert len(extracted) == 1 and all(r.error is None for r in serial)
    parallel = run_points(setup, points, workers=2, progress=False)
    assert [r.metrics for r in serial] == [r.metrics for r in parallel]
    at70 = cosim.load(scenario).run("coupled", **{"drive.speed": "70 rad/s"})
    assert at70.series["time"][-1] == pytest.approx(0.3)
    from cosim.results.energy import sink_metrics
    assert serial[1].metrics == at70.metrics | sink_metrics(at70.energy)  # the run's metrics and its books' sinks
    assert serial[0].metrics["torque_rms"] != serial[2].metrics["torque_rms"]


def test_the_sweep_plot_groups_by_swept_parameters_only():
    """A metric is never taken for a swept parameter (rod_force_ptp once made every point its own line)."""
    from cosim.analysis.sweep import SweepPoint, SweepSetup, run_points
    from cosim.analysis.sweep_output import sweep_rows, swept_parameters
    setup = SweepSetup(SCENARIOS / "chapter3" / "table-3.1-slider-crank.yaml")
    points = [SweepPoint(v, (("drive.speed", w),)) for v in ("conventional", "resonance") for w in (20.0, 25.0)]
    results = run_points(setup, points, workers=1, progress=False)
    assert swept_parameters(results) == ["drive.speed"]
    columns, rows = sweep_rows(results)
    assert columns[:2] == ["variant", "drive.speed"] and "rod_force_ptp" in columns
