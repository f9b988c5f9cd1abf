import numpy as np
import pytest

from cosim.mechanism import JointFriction, Link, Mechanism, MechanismParameters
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


@pytest.mark.parametrize("mu", [0.25, 0.5, 0.9])
def test_sliding_friction_comes_from_the_normal_force_alone(mu):
    """An analytic guide: massless crank and rod (a two-force member, F_Cy = F_Cx tan phi), a slider of
    mass m under gravity across the guide and a force along it. The guide's normal force solves
    N = -m g_y - (m a - F - mu s |N|) tan phi ... in closed form, and the friction is -mu s |N| exactly,
    not mu / sqrt(1 - mu^2) |N| (the magnitude of the whole guide force)."""
    m, g_y, force = 2.0, -9.81, 15.0
    p = MechanismParameters("slider-crank", Link(0.05, 0.0, 0.0, 0.0), Link(0.15, 0.0, 0.0, 0.075), m,
                            (0.0, g_y, 0.0), None, 0.0,
                            {"D": JointFriction(mu, mu, 0.0, stiction_velocity=1e-6, transition_velocity=2e-6)})
    angle = np.linspace(0.2, 2 * np.pi - 0.2, 50)
    angle = angle[np.abs(np.sin(angle)) > 0.05]  # away from the dead centres, where the slider stops
    d = Mechanism(p).inverse_dynamics(angle, 10.0, 0.0, force)
    k = d.kin
    s, tan_phi = np.sign(k.slider_velocity), np.tan(k.rod_angle)
    base = -m * g_y - (m * k.slider_acceleration - force) * tan_phi  # N without friction
    normal = base / (1 + mu * s * tan_phi * np.sign(base))  # f = -mu s |N| enters F_Cx = m a - F - f
    np.testing.assert_allclose(d.joints["D"][:, 1], normal, rtol=1e-9)
    np.testing.assert_allclose(d.joints["D"][:, 0], -mu * s * np.abs(normal), rtol=1e-9)


def test_friction_without_a_fixed_point_is_an_error_naming_the_joint():
    from cosim.mechanism.dynamics import FrictionError
    p = MechanismParameters("slider-crank", Link(0.05, 0.0, 0.0, 0.0), Link(0.06, 0.0, 0.0, 0.03), 2.0,
                            (0.0, -9.81, 0.0), None, 0.0, {"D": JointFriction(3.0, 3.0, 0.0)})
    with pytest.raises(FrictionError, match=r"joint D \(static 3, dynamic 3\)"):
        Mechanism(p).inverse_dynamics(np.linspace(0.5, 2.5, 20), 10.0, 0.0, 50.0)
