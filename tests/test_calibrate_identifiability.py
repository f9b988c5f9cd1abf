"""`cosim calibrate` never reports an undetermined fit as identified (issue 34, item 3): as many measured
values as parameters is "exactly determined, no uncertainty" (no standard error: no residual is left
to estimate one), fewer is refused before any run, and a singular Jacobian names the combination the
data cannot determine."""

import json

import numpy as np
import pytest

from conftest import run_cli
from cosim.analysis.calibrate import Parameter, identification, run_calibration
from test_calibrate import METRICS, TRUTH, _scenario, _truth_runs, _write_data


def _one_point(tmp_path, sigma: bool):
    """One resonance-machine point with two measured values (torque_rms, joint_B_peak) for the two
    parameters slider.mass and spring.stiffness: n = p = 2, no degree of freedom."""
    f = _scenario(tmp_path)
    rows = [(p, r) for p, r in _truth_runs(f, TRUTH) if p.variant == "resonance"][2:3]
    _write_data(f, rows, METRICS, noise={"torque_rms": 0.0, "joint_B_peak": 0.0} if sigma else None,
                rng=np.random.default_rng(0))
    if sigma:  # a zero noise writes sigma 0: state 1 % instead
        text = (tmp_path / "data.csv").read_text().splitlines()
        cells = text[1].split(",")
        cells[3], cells[5] = repr(0.01 * float(cells[2])), repr(0.01 * float(cells[4]))
        (tmp_path / "data.csv").write_text("\n".join([text[0], ",".join(cells)]) + "\n")
    return f


@pytest.mark.parametrize("sigma", [False, True], ids=["relative", "stated-sigma"])
def test_as_many_values_as_parameters_is_exactly_determined_without_errors(tmp_path, sigma):
    """The issue's case: it said `converged` with a standard error of 1.5e-11 kg (the covariance scaled by
    a chi^2 of ~0 over a degree of freedom taken as 1)."""
    f = _one_point(tmp_path, sigma)
    out = tmp_path / "out"
    r = run_cli("calibrate", str(f), "--out", str(out), "--workers", "1")
    assert r.returncode == 0, r.stderr
    record = json.loads((out / "calibration.json").read_text())
    assert record["observations"] == 2 and record["degrees_of_freedom"] == 0
    assert record["status"] == "exactly determined, no uncertainty"
    assert record["reduced_chi2"] is None
    for key, p in record["parameters"].items():
        assert p["standard_error"] is None and p["identifiable"] is False, (key, p)
        assert "exactly determined: 2 measured values for 2 parameters" in p["note"]
    assert "exactly determined, no uncertainty" in r.stderr and "warning" in r.stderr
    assert "no uncertainty (exactly determined)" in r.stdout and "+-" not in r.stdout and "±" not in r.stdout
    assert record["unidentified_combinations"] == []
    for key, true in TRUTH.items():  # the values themselves are found: the two equations have one root here
        assert record["parameters"][key]["value"] == pytest.approx(true, rel=1e-3)


def test_fewer_values_than_parameters_is_refused_before_any_run(tmp_path):
    f = _scenario(tmp_path)
    (tmp_path / "data.csv").write_text("variant,drive.speed [rad/s],torque_rms [N*m]\nresonance,25,0.2\n")
    out = tmp_path / "out"
    r = run_cli("calibrate", str(f), "--out", str(out), "-q")
    assert r.returncode == 2, r.stderr
    [line] = r.stderr.strip().splitlines()
    assert str(f) in line and "calibration.data" in line and "data.csv" in line
    assert "1 measured value for 2 parameters" in line and "at least one value per parameter" in line
    assert not (out / "calibration.json").exists()


def test_a_parameter_no_point_takes_is_named_and_the_other_keeps_its_error(tmp_path):
    """Data of the conventional machine only (spring: null): spring.stiffness changes nothing, its
    column of J is zero; the slider mass is still determined, with its standard error."""
    f = _scenario(tmp_path)
    rows = [(p, r) for p, r in _truth_runs(f, TRUTH) if p.variant == "conventional"]
    _write_data(f, rows, METRICS)
    record = run_calibration(f, workers=1)
    k, m = record["parameters"]["spring.stiffness"], record["parameters"]["mechanism.slider.mass"]
    assert not k["identifiable"] and k["standard_error"] is None
    assert "not determined by these data: along 1 spring.stiffness" in k["note"]
    assert m["identifiable"] and m["standard_error"] > 0
    assert m["value"] == pytest.approx(TRUTH["mechanism.slider.mass"], rel=1e-4)
    assert record["unidentified_combinations"] == [{"spring.stiffness": 1.0}]
    assert record["status"] == "converged, not identifiable"


def _params(k):
    return [Parameter(f"p{i}", 0.0, 1.0, 0.5) for i in range(k)]


def test_a_combination_spread_over_many_parameters_is_not_identified():
    """J of rank 11 over 12 parameters whose null direction moves all twelve equally (1/sqrt(12) = 0.29
    each): every one is named, the combination recorded. (The former rule marked a parameter only where
    the direction's component exceeded 0.3, so here none: a singular fit reported as identified.)"""
    rng = np.random.default_rng(1)
    v = np.ones(12) / np.sqrt(12)
    basis = np.linalg.qr(np.column_stack([v, rng.normal(size=(12, 11))]))[0][:, 1:]  # orthogonal to v
    J = rng.normal(size=(30, 11)) @ basis.T
    found = identification(J, dof=30 - 12, params=_params(12))
    assert found.singular.all() and not found.exact
    [combination] = found.combinations(_params(12))
    assert set(combination) == {f"p{i}" for i in range(12)}
    assert all(c == pytest.approx(1 / np.sqrt(12), rel=1e-9) for c in combination.values())
    assert "along 0.289 p0 + 0.289 p1" in found.notes[0]


def test_a_well_conditioned_jacobian_identifies_every_parameter_and_a_zero_one_none():
    rng = np.random.default_rng(2)
    found = identification(rng.normal(size=(10, 3)), dof=7, params=_params(3))
    assert not found.singular.any() and not found.notes and found.combinations(_params(3)) == []
    zero = identification(np.zeros((10, 3)), dof=7, params=_params(3))
    assert zero.singular.all() and "zero or non-finite Jacobian" in zero.notes[2]
    exact = identification(rng.normal(size=(3, 3)), dof=0, params=_params(3))
    assert exact.exact and not exact.singular.any() and "exactly determined" in exact.notes[1]
    fewer = identification(rng.normal(size=(2, 3)), dof=-1, params=_params(3))  # refused in a calibration
    assert fewer.singular.all() and len(fewer.directions) == 1
