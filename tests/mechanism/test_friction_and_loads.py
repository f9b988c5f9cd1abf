import numpy as np
import pytest

from cosim.mechanism import JointFriction
from cosim.mechanism.friction import friction_coefficient
from cosim.mechanism.loads import ForceSpline, LoadFileError, StrokeProfile, read_force_csv


def test_friction_coefficient_stiction_transition():
    jf = JointFriction(0.5, 0.25, stiction_velocity=1e-4, transition_velocity=1.5e-4)
    v = np.array([0.0, 0.5e-4, 1e-4, 1.25e-4, 1.5e-4, 1.0, -1e-4, -1.0])
    mu = friction_coefficient(v, jf)
    assert mu[0] == 0.0
    assert 0 < mu[1] < 0.5
    assert mu[2] == pytest.approx(0.5)
    assert 0.25 < mu[3] < 0.5
    assert mu[4] == pytest.approx(0.25) and mu[5] == pytest.approx(0.25)
    assert mu[6] == pytest.approx(-0.5) and mu[7] == pytest.approx(-0.25)


def test_force_spline_is_periodic_and_interpolates(tmp_path):
    a = np.arange(0, 360, 15.0)
    f = 1000 * np.sin(np.radians(a)) ** 2 + 50
    csv = tmp_path / "force.csv"
    csv.write_text("angle_deg,force_N\n" + "".join(f"{x},{y}\n" for x, y in zip(a, f)))
    spline = ForceSpline.from_csv(csv)
    np.testing.assert_allclose(spline(np.radians(a)), f, atol=1e-9)
    np.testing.assert_allclose(spline(np.radians(a + 720)), f, atol=1e-9)  # MOD(angle, 360)
    between = spline(np.radians(7.5 + a))
    np.testing.assert_allclose(between, 1000 * np.sin(np.radians(7.5 + a)) ** 2 + 50, atol=15)


def test_force_csv_errors(tmp_path):
    with pytest.raises(LoadFileError, match="not found"):
        read_force_csv(tmp_path / "missing.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("angle,force\n0,1\n10,x\n")
    with pytest.raises(LoadFileError, match="expected two numbers"):
        read_force_csv(bad)


@pytest.mark.parametrize("shape", ["constant", "linear", "exponential", "logarithmic"])
def test_stroke_profiles_oppose_motion(shape):
    prof = StrokeProfile(shape, 100.0)
    x = np.linspace(0.1, 0.2, 11)
    out = prof(None, x, np.full_like(x, 1.0), 0.15, 0.05)
    back = prof(None, x, np.full_like(x, -1.0), 0.15, 0.05)
    assert np.all(out <= 0) and np.all(back >= 0)
    assert np.max(np.abs(out)) == pytest.approx(100.0)
    if shape != "constant":
        assert abs(out[0]) == pytest.approx(0.0, abs=1e-12) and abs(back[-1]) == pytest.approx(0.0, abs=1e-12)
