"""`cosim calibrate` with measurement files one step off the committed paths (issue 34): each probe
asserts its class. Found and fixed: a measured 0 without its uncertainty made the relative residual
infinite, and scipy's fit died as an internal error after a page of overflow warnings; two columns of
one quantity (`drive.speed [rad/s]` and `speed [rpm]`, a metric in two units) were taken both, the
later override silently winning (or, with too few rows, named as too few values); a measured metric
the scenario cannot compute (`electrical_power_mean` without a `motor`) was exit 1, as a run failure.
Each is one line naming the file, the row or column and what is expected, exit 2, nothing written."""

from pathlib import Path

import pytest

from conftest import run_cli
from test_calibrate import _scenario

HEAD = "variant,drive.speed [rad/s],torque_rms [N*m]"
ROWS = ["conventional,15.0,1.2", "conventional,25.0,3.0", "resonance,15.0,0.9", "resonance,25.0,1.5"]


def _calibrate(tmp_path: Path, lines: list[str]):
    """`cosim calibrate` of the Table 3.1 slider-crank (slider mass and spring stiffness unknown) on the
    measurement file `lines`: (exit code, stderr lines, out folder)."""
    f = _scenario(tmp_path)
    (tmp_path / "data.csv").write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    done = run_cli("calibrate", str(f), "--out", str(out), "-q", "--workers", "1")
    return done.returncode, [x for x in done.stderr.splitlines() if x.strip()], out


@pytest.mark.parametrize("lines, words", [
    # were crashes (an internal error after scipy's overflow warnings)
    ([HEAD, *ROWS, "resonance,30,0"], "row 5, column 'torque_rms [N*m]': a measured 0 without its uncertainty; "
                                      "the residual is relative to the measured value where none is given, so give "
                                      "sigma(torque_rms) for this row"),
    (["variant,drive.speed [rad/s],torque_rms [N*m],sigma(torque_rms) [N*m]", "conventional,15,1.2,0.1",
      "resonance,30,0,", "resonance,35,1.0,0.1"], "row 2, column 'torque_rms [N*m]': a measured 0 without its uncertainty"),
    # were taken both (the later override winning) or named as too few values
    (["variant,drive.speed [rad/s],speed [rpm],torque_rms [N*m]", "conventional,15,100,1.2", "resonance,15,100,0.9",
      "resonance,25,200,1.5"], "columns 'drive.speed [rad/s]' and 'speed [rpm]' both give drive.speed; give each "
                               "quantity in one column"),
    (["variant,drive.speed [rad/s],torque_rms [N*m],torque_rms [kN*m]", "conventional,15,1.2,0.0012"],
     "columns 'torque_rms [N*m]' and 'torque_rms [kN*m]' both give torque_rms"),
    (["variant,drive.speed [rad/s],resonance_speed [rpm],resonance_speed(torque_rms) [rad/s]", "resonance,15,100,10"],
     "columns 'resonance_speed [rpm]' and 'resonance_speed(torque_rms) [rad/s]' both give resonance_speed(torque_rms)"),
    # were one line already, kept so
    ([HEAD, "conventional,15.0", *ROWS[1:]], "row 1: 2 cells, the header has 3"),
    ([HEAD, *ROWS, "resonance,20,nan"], "row 5, column 'torque_rms [N*m]': 'nan': every measurement must be finite"),
    ([HEAD.replace("[N*m]", "[N]"), *ROWS], "row 1, column 'torque_rms [N]': expected a torque"),
    ([x.replace(",", ";") for x in [HEAD, *ROWS]], "column 1 'variant;drive.speed [rad/s];torque_rms [N*m]': "
                                                   "expected NAME or NAME [UNIT]"),
    ([HEAD, 'conventional,"15,0",1.2', *ROWS[1:]], "row 1, column 'drive.speed [rad/s]': '15,0' is not a number"),
    ([HEAD, *ROWS, "resonance,-20,1.0"], "row 5: drive.speed: expected an angular velocity greater than 0"),
    (["variant,drive.speed [rad/s],mechanism.slider.mass [kg],torque_rms [N*m]", "conventional,15,1,1.2"],
     "row 1: column 'mechanism.slider.mass' is a calibrated parameter; a measured point cannot also set it"),
])
def test_a_bad_measurement_file_is_one_line(lines, words, tmp_path):
    code, err, out = _calibrate(tmp_path, lines)
    assert code == 2 and len(err) == 1, err
    assert words in err[0] and str(tmp_path / "data.csv") in err[0] and "internal error" not in err[0], err[0]
    assert not out.exists()


def test_a_metric_the_scenario_cannot_compute_is_bad_input(tmp_path):
    """electrical_power_mean needs a `motor` section (or FMUs with P_el): the first batch of runs finds
    it missing, and that is the measurement file's problem (exit 2), not a failed run (exit 1)."""
    code, err, out = _calibrate(tmp_path, ["variant,drive.speed [rad/s],electrical_power_mean [W]",
                                           "conventional,15,1", "resonance,20,2", "resonance,25,3"])
    assert code == 2 and len(err) == 1, err
    assert (f"{tmp_path / 'data.csv'}: row 1, column 'electrical_power_mean [W]': variant 'conventional' computes no "
            "'electrical_power_mean'") in err[0], err[0]
    assert not out.exists()


@pytest.mark.parametrize("parameter, bounds, words", [
    ("spring.stiffness", ["0 N/m", "3000 N/m"], "calibration.parameters.spring.stiffness.bounds: '0 N/m' makes variant "
                                                "'resonance' invalid: spring.stiffness: expected a stiffness greater than 0"),
    ("slider.mass", ["-1 kg", "3 kg"], "calibration.parameters.slider.mass.bounds: '-1 kg' makes variant 'conventional' "
                                       "invalid: mechanism.slider.mass: expected a mass at least 0"),
])
def test_a_bound_the_scenario_cannot_take_is_one_line(parameter, bounds, words, tmp_path):
    """The fit may try any value within the bounds: a bound that makes no valid scenario (a stiffness of 0, a
    mass of -1 kg) was accepted and only failed where the fit went there (these fits converged without)."""
    f = _scenario(tmp_path, calibration={"parameters": {parameter: {"bounds": bounds, "start": "1000 N/m"
                                                                    if parameter.startswith("spring") else "1 kg"}},
                                         "data": "data.csv"})
    (tmp_path / "data.csv").write_text("\n".join([HEAD, *ROWS]) + "\n")
    out = tmp_path / "out"
    done = run_cli("calibrate", str(f), "--out", str(out), "-q", "--workers", "1")
    err = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(err) == 1 and f"{f}: {words}" in err[0], err
    assert not out.exists()


def test_a_predicted_zero_needs_no_uncertainty(tmp_path):
    """A measured 0 is refused only where it is fitted (its relative residual divides by it): a held-out
    point's measured 0 is just compared with its prediction."""
    import json
    f = _scenario(tmp_path, calibration={"parameters": {"spring.stiffness": {"bounds": ["500 N/m", "3000 N/m"]}},
                                         "data": "data.csv", "predict": "held-out.csv", "max_evaluations": 3})
    (tmp_path / "data.csv").write_text("\n".join([HEAD, "resonance,15.0,0.9", "resonance,25.0,1.5"]) + "\n")
    (tmp_path / "held-out.csv").write_text("\n".join([HEAD, "resonance,20.0,0"]) + "\n")
    out = tmp_path / "out"
    done = run_cli("calibrate", str(f), "--out", str(out), "-q", "--workers", "1")
    assert done.returncode in (0, 1), done.stderr  # converged or not within 3 evaluations; never bad input
    [row] = json.loads((out / "calibration.json").read_text())["predictions"]
    assert row["measured"] == 0.0 and row["predicted"] > 0


def test_a_parameter_on_its_bound_gets_no_standard_error(tmp_path):
    """Data made with a slider mass of 2 kg, calibrated within [0.5, 1.5] kg: the fit ends on the upper
    bound, where the linearised covariance (valid at an interior minimum) means nothing. The mass is
    reported on its bound with no standard error and not identifiable, and the status says so (it was
    'converged' with a standard error, as if 1.5 kg were an estimate)."""
    import json

    from test_calibrate import _truth_runs, _write_data
    f = _scenario(tmp_path, calibration={
        "parameters": {"slider.mass": {"bounds": ["0.5 kg", "1.5 kg"]},
                       "spring.stiffness": {"bounds": ["500 N/m", "3000 N/m"], "start": "1000 N/m"}},
        "data": "data.csv"})
    rows = _truth_runs(f, {"mechanism.slider.mass": 2.0, "spring.stiffness": 1400.0})
    _write_data(f, rows, (("torque_rms", "N*m"), ("joint_B_peak", "N")))
    out = tmp_path / "out"
    done = run_cli("calibrate", str(f), "--out", str(out), "-q", "--workers", "1")
    assert done.returncode == 0, done.stderr
    record = json.loads((out / "calibration.json").read_text())
    mass = record["parameters"]["mechanism.slider.mass"]
    assert mass["on_bound"] and mass["value"] == pytest.approx(1.5, rel=1e-6)
    assert mass["standard_error"] is None and not mass["identifiable"]
    assert "on its upper bound" in mass["note"]
    assert record["status"] != "converged"
