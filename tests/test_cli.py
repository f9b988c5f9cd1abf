"""`cosim run`: outputs, atomic writes, and one-line errors with exit code 2 for bad scenario files."""

import json

import numpy as np
import pytest

from conftest import SCENARIOS, read_timeseries, run_cli, run_cli_process, two_variant_scenario

GOOD = two_variant_scenario("cli-check")


def write(tmp_path, text, name="scenario.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_run_writes_summary_and_timeseries(tmp_path):
    out = tmp_path / "out"
    proc = run_cli_process("run", str(write(tmp_path, GOOD)), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "cli-check" and summary["status"] == "complete"
    assert set(summary["variants"]) == {"conventional", "resonance"}
    metrics = summary["variants"]["resonance"]["metrics"]
    for key in ["torque_peak", "torque_rms", "work_per_cycle", "power_mean", "power_positive_mean",
                "shaking_moment_rms"] + [f"joint_{j}_{s}" for j in "ABCD" for s in
                                         ("peak", "rms", "x_peak", "x_rms", "y_peak", "y_rms")]:
        assert np.isfinite(metrics[key]), key
    window = summary["variants"]["resonance"]["window"]
    assert window["full_cycle"] and window["end_angle"] - window["start_angle"] == pytest.approx(2 * np.pi)
    series = read_timeseries(out)
    assert set(series) == {"conventional", "resonance"}
    s = series["resonance"]
    # the summary is computed from the same data the CSV holds
    last = s["crank_angle"] >= 2 * np.pi - 1e-9
    assert np.max(np.abs(s["torque"][last])) == pytest.approx(metrics["torque_peak"], rel=1e-8)
    assert not list(out.glob(".*tmp"))


def test_base_variant_when_no_variants(tmp_path):
    text = GOOD.split("variants:")[0]
    out = tmp_path / "out"
    assert run_cli("run", str(write(tmp_path, text)), "--out", str(out), "-q").returncode == 0
    assert list(json.loads((out / "summary.json").read_text())["variants"]) == ["base"]


BAD = [
    ("unknown key", GOOD.replace("slider: {mass: 1 kg}", "slider: {mass: 1 kg, colour: red}"),
     "mechanism.slider.colour: unknown key"),
    ("wrong unit", GOOD.replace("length: 50 mm", "length: 50 kg"), "mechanism.crank.length: expected a length"),
    ("negative mass", GOOD.replace("slider: {mass: 1 kg}", "slider: {mass: -1 kg}"), "mechanism.slider.mass: expected a mass at least 0"),
    ("rod shorter than crank", GOOD.replace("length: 150 mm", "length: 40 mm"), "must be longer than crank.length"),
    ("missing key", GOOD.replace("drive: {type: constant-speed, speed: 25 rad/s}\n", ""), "drive: required key is missing"),
    ("missing speed", GOOD.replace(", speed: 25 rad/s", ""), "drive.speed: required key is missing"),
    ("unknown drive", GOOD.replace("constant-speed", "warp"), "drive: unknown type 'warp'"),
    ("missing spline file", GOOD.replace("drive:", "load: {type: spline, file: nowhere.csv}\ndrive:"),
     "load.file:"),
    ("bad variant", GOOD.replace("resonance: {}", "resonance: {spring: {stiffness: -5 N/m}}"),
     "variants.resonance.spring.stiffness: expected a stiffness greater than 0"),
    ("not yaml", "name: [unclosed", "not valid YAML"),
]


@pytest.mark.parametrize("label, text, message", BAD, ids=[b[0] for b in BAD])
def test_bad_scenarios_give_one_line_errors(tmp_path, label, text, message):
    path = write(tmp_path, text)
    out = tmp_path / "out"
    proc = run_cli("run", str(path), "--out", str(out))
    assert proc.returncode == 2
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    assert lines[0].startswith(f"cosim: error: {path}:")
    assert message in lines[0]
    assert not out.exists()


def test_missing_scenario_file(tmp_path):
    proc = run_cli_process("run", str(tmp_path / "none.yaml"))
    assert proc.returncode == 2 and "cannot read the scenario file" in proc.stderr and "Traceback" not in proc.stderr


def test_every_problem_is_reported(tmp_path):
    text = GOOD.replace("length: 50 mm", "length: 50 kg").replace("slider: {mass: 1 kg}", "slider: {mass: 1 kg, x: 1}")
    proc = run_cli_process("run", str(write(tmp_path, text)))
    assert proc.returncode == 2
    assert len(proc.stderr.strip().splitlines()) == 2


def test_a_failed_rewrite_keeps_the_previous_results(tmp_path):
    """Results appear all together or not at all: a rewrite that fails half-way (here: the series cannot be
    formatted) leaves the previous summary.json and timeseries.csv as they were, and no temporary behind."""
    from cosim.results.files import write_results
    out = tmp_path / "out"
    out.mkdir()
    (out / "summary.json").write_text('{"status": "complete"}')
    (out / "timeseries.csv").write_text("variant,time\nbase,0\n")

    class Boom(Exception):
        pass

    class BadResult:
        name = "x"

        @property
        def series(self):
            raise Boom

    with pytest.raises(Boom):
        write_results(out, {}, [BadResult()])
    assert (out / "summary.json").read_text() == '{"status": "complete"}'
    assert (out / "timeseries.csv").read_text() == "variant,time\nbase,0\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out"]


def test_committed_scenarios_all_validate():
    from cosim.scenario import load_scenario
    files = sorted(SCENARIOS.rglob("*.yaml"))
    assert files
    for f in files:
        assert load_scenario(f).variants
