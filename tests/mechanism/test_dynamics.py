"""Inverse and forward dynamics: energy balance, an independent Lagrange model, Scotch-yoke resonance."""

import numpy as np
import pytest

from cosim.mechanism import JointFriction, Mechanism, generalized_inertia
from conftest import random_mechanism, table_2_1

KINDS = ["slider-crank", "scotch-yoke"]


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("with_friction", [False, True])
def test_energy_balance(kind, with_friction):
    """tau * omega = dE/dt + losses - external power, to 1e-6 of the largest power term."""
    rng = np.random.default_rng(3)
    p = random_mechanism(rng, kind, friction=with_friction)
    a = np.linspace(0, 4 * np.pi, 2000)
    speed, acc = 20.0 + 3.0 * np.sin(a), 40.0 * np.cos(a)
    f_ext = 50.0 * np.sin(3 * a) + 10.0
    d = Mechanism(p).inverse_dynamics(a, speed, acc, f_ext)
    residual = d.power - (d.energy_rate + d.power_loss - d.external_power)
    scale = np.max(np.abs(d.power))
    assert np.max(np.abs(residual)) <= 1e-6 * scale
    if with_friction:
        assert np.all(d.power_loss >= -1e-12) and np.max(d.power_loss) > 0


@pytest.mark.parametrize("kind", KINDS)
def test_energy_rate_is_the_derivative_of_the_energy(kind):
    p = random_mechanism(np.random.default_rng(4), kind)
    m = Mechanism(p)
    t = np.linspace(0.1, 1.0, 30)
    h = 1e-5

    def energy(t):
        d = m.inverse_dynamics(0.2 + 5 * t + 2 * t ** 2, 5 + 4 * t, 4.0)
        return d.kinetic_energy + d.gravity_energy + d.spring_energy

    rate = m.inverse_dynamics(0.2 + 5 * t + 2 * t ** 2, 5 + 4 * t, 4.0).energy_rate
    np.testing.assert_allclose(rate, (energy(t + h) - energy(t - h)) / (2 * h), rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("kind", KINDS)
def test_torque_matches_lagrange_equation(kind):
    """Eq. 2.39 for one coordinate: tau = J(a) a_dd + J'(a) w^2 / 2 + dV/da - Q_ext, by finite differences."""
    rng = np.random.default_rng(5)
    p = random_mechanism(rng, kind)
    p = type(p)(**{**p.__dict__, "slider_damping": 0.0})
    m = Mechanism(p)
    a = np.linspace(0, 2 * np.pi, 37)
    w, e, f_ext = 17.0, -6.0, 30.0
    h = 1e-6

    def potential(a):
        d = m.inverse_dynamics(a, 0.0, 0.0)
        return d.gravity_energy + d.spring_energy

    j = generalized_inertia(p, a)
    dj = (generalized_inertia(p, a + h) - generalized_inertia(p, a - h)) / (2 * h)
    dv = (potential(a + h) - potential(a - h)) / (2 * h)
    dx = (m.kinematics(a + h, 0, 0).slider_position - m.kinematics(a - h, 0, 0).slider_position) / (2 * h)
    lagrange = j * e + 0.5 * dj * w ** 2 + dv - f_ext * dx
    torque = m.inverse_dynamics(a, w, e, f_ext).torque
    np.testing.assert_allclose(torque, lagrange, atol=1e-6 * np.max(np.abs(torque)))


def test_scotch_yoke_at_resonance_needs_zero_torque():
    """Eq. 3.9: with k = (m2 + m3) w^2 the Scotch-yoke torque vanishes (to round-off) at every angle."""
    p = table_2_1("scotch-yoke", stiffness=1250.0)
    p = type(p)(**{**p.__dict__, "crank": type(p.crank)(0.05, 1.0, 1e-6, 0.0)})  # balanced crank
    d = Mechanism(p).inverse_dynamics(np.linspace(0, 2 * np.pi, 3601), 25.0, 0.0)
    assert np.max(np.abs(d.torque)) < 1e-12
    # with the Table 2.1 crank (com 25 mm) the torque is zero too: the crank is balanced about its axis
    d = Mechanism(table_2_1("scotch-yoke", 1250.0)).inverse_dynamics(np.linspace(0, 2 * np.pi, 3601), 25.0, 0.0)
    assert np.max(np.abs(d.torque)) < 1e-12


def test_scotch_yoke_conventional_torque_is_eq_3_5():
    a = np.linspace(0, 2 * np.pi, 721)
    d = Mechanism(table_2_1("scotch-yoke")).inverse_dynamics(a, 25.0, 0.0)
    # Eq. 3.5 with the angle measured from TDC: tau = (m2 + m3) l1^2 w^2 sin a cos a
    np.testing.assert_allclose(d.torque, 2.0 * 0.05 ** 2 * 625 * np.sin(a) * np.cos(a), atol=1e-12)


def test_auto_preload_cancels_in_axis_gravity_at_mid_stroke():
    """Eq. 2.61: with the preload the static slider force balance holds at mid-stroke."""
    from cosim.mechanism import auto_preload
    g = (-9.81, 0.0, 0.0)
    fp = auto_preload(g, 1.0, 1.0)
    assert fp == pytest.approx(2 * 9.81)
    p = table_2_1("scotch-yoke", 1250.0, gravity=g, preload=fp)
    d = Mechanism(p).inverse_dynamics(np.array([np.pi / 2]), 0.0, 0.0)  # at rest at mid-stroke
    # only the crank weight needs holding: gravity along -x pulls its centre (0, r1) with moment +m1 g r1
    assert d.torque[0] == pytest.approx(-1.0 * 9.81 * 0.025, rel=1e-12)
    assert d.joints["B"][0, 0] == pytest.approx(0.0, abs=1e-12)  # spring carries the reciprocating weight


@pytest.mark.parametrize("kind", KINDS)
@pytest.mark.parametrize("friction", [False, True])
def test_forward_dynamics_inverts_inverse_dynamics(kind, friction):
    rng = np.random.default_rng(6)
    p = random_mechanism(rng, kind, friction=friction)
    m = Mechanism(p)
    a = np.linspace(0, 2 * np.pi, 25)
    w = 9.0 + np.cos(a)
    tau = 2.0 + np.sin(2 * a)
    acc = m.crank_acceleration(a, w, tau, 5.0)
    np.testing.assert_allclose(m.inverse_dynamics(a, w, acc, 5.0).torque, tau, atol=1e-8)


def test_friction_work_equals_loss_integral():
    """Table 3.4 case b structure: the work per cycle at constant speed is the friction energy lost."""
    fr = {j: JointFriction(0.5, 0.25, 0.01 if j != "D" else 0.0) for j in "ABCD"}
    m = Mechanism(table_2_1("slider-crank", friction=fr))
    a = np.linspace(0, 2 * np.pi, 7200, endpoint=False)
    d = m.inverse_dynamics(a, 25.0, 0.0)
    work = np.mean(d.torque) * 2 * np.pi  # Eq. 3.18
    loss = np.mean(d.power_loss) * 2 * np.pi / 25.0
    assert work == pytest.approx(loss, rel=1e-9)
    assert work > 0
