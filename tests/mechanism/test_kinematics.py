"""Kinematics against finite differences of an independent position-level model (Eqs. 2.24-2.34)."""

import numpy as np
import pytest

from cosim.mechanism import generalized_inertia, kinematics
from conftest import random_mechanism, table_2_1


def positions(p, a):
    """Independent closed-form positions: pin B, rod COM, rod angle, slider joint x."""
    l1, l2, r2 = p.crank.length, p.rod.length, p.rod.com
    pin = np.stack([l1 * np.cos(a), l1 * np.sin(a)], -1)
    if p.kind == "slider-crank":
        x = l1 * np.cos(a) + np.sqrt(l2 ** 2 - (l1 * np.sin(a)) ** 2)  # Eq. 2.27 from the crank axis
        c = np.stack([x, np.zeros_like(a)], -1)
        g2 = pin + r2 * (c - pin) / l2
        phi = np.arctan2(-l1 * np.sin(a), x - l1 * np.cos(a))
    else:
        x = l1 * np.cos(a) + l2
        g2 = np.stack([l1 * np.cos(a) + r2, np.zeros_like(a)], -1)
        phi = np.zeros_like(a)
    return pin, g2, phi, x


@pytest.mark.parametrize("kind", ["slider-crank", "scotch-yoke"])
def test_velocities_and_accelerations_match_finite_differences(kind):
    rng = np.random.default_rng(1)
    p = random_mechanism(rng, kind)
    t = np.linspace(0.0, 1.0, 41)
    w0, eps = 7.0, 3.0
    angle = lambda t: 0.3 + w0 * t + 0.5 * eps * t ** 2  # noqa: E731
    k = kinematics(p, angle(t), w0 + eps * t, eps)
    h = 1e-5
    for index, name in ((1, "rod_com"), (3, "slider_position")):
        plus, mid, minus = (positions(p, angle(t + d))[index] for d in (h, 0.0, -h))
        vel = (plus - minus) / (2 * h)
        acc = (plus - 2 * mid + minus) / h ** 2
        if name == "rod_com":
            np.testing.assert_allclose(k.rod_com_velocity, vel, atol=1e-7)
            np.testing.assert_allclose(k.rod_com_acceleration, acc, atol=2e-3)
        else:
            np.testing.assert_allclose(k.slider_position, mid, atol=1e-14)
            np.testing.assert_allclose(k.slider_velocity, vel, atol=1e-7)
            np.testing.assert_allclose(k.slider_acceleration, acc, atol=2e-3)
    phi_p, phi_m = positions(p, angle(t + h))[2], positions(p, angle(t - h))[2]
    np.testing.assert_allclose(k.rod_speed, (phi_p - phi_m) / (2 * h), atol=1e-7)


def test_slider_crank_stroke_and_dead_centres():
    p = table_2_1("slider-crank")
    k = kinematics(p, np.array([0.0, np.pi]), 25.0, 0.0)
    np.testing.assert_allclose(k.slider_position, [0.2, 0.1], atol=1e-15)  # TDC l1 + l2, BDC l2 - l1
    # Eq. 2.28 at the dead centres: zero velocity; acceleration l1 w^2 (1 +- l1/l2)
    np.testing.assert_allclose(k.slider_velocity, 0.0, atol=1e-12)
    np.testing.assert_allclose(k.slider_acceleration, [-0.05 * 625 * (1 + 1 / 3), 0.05 * 625 * (1 - 1 / 3)], rtol=1e-12)


@pytest.mark.parametrize("kind", ["slider-crank", "scotch-yoke"])
def test_generalized_inertia_matches_kinetic_energy(kind):
    p = random_mechanism(np.random.default_rng(2), kind)
    a = np.linspace(0, 2 * np.pi, 50)
    w = 13.0
    from cosim.mechanism import Mechanism
    ke = Mechanism(p).inverse_dynamics(a, w, 0.0).kinetic_energy
    np.testing.assert_allclose(ke, 0.5 * generalized_inertia(p, a) * w ** 2, rtol=1e-12)


@pytest.mark.parametrize("kind", ["slider-crank", "scotch-yoke"])
def test_scalar_slider_state_equals_vectorised_kinematics(kind):
    from cosim.mechanism.kinematics import slider_state
    p = random_mechanism(np.random.default_rng(8), kind)
    for a in np.linspace(-7, 7, 29):
        k = kinematics(p, a, 13.0, 0.0)
        x, v = slider_state(p, float(a), 13.0)
        assert x == pytest.approx(k.slider_position[0], rel=1e-14, abs=1e-15)
        assert v == pytest.approx(k.slider_velocity[0], rel=1e-12, abs=1e-14)
