"""The scalar kernel of integrated runs: the vectorised Newton-Euler model's numbers, and within 1e-12 of an
independent Lagrange form."""

from dataclasses import replace

import numpy as np
import pytest

from conftest import random_mechanism
from cosim.mechanism import Mechanism
from cosim.mechanism.kernel import ScalarKernel
from cosim.mechanism.kinematics import unit_kinematics


def lagrange_acceleration(p, angle: float, speed: float, torque: float, external_force: float) -> float:
    """The frictionless crank acceleration from Lagrange's equation J a_dd + h w^2 = tau + Q, an independent
    form: h = m1 g1'.g1'' + m2 g2'.g2'' + I2 phi' phi'' + m3 x' x'', Q the generalised force of gravity
    and of the slider force (spring, damping, external)."""
    u = unit_kinematics(p, np.array([angle]))
    (g1x, g1y), (g1xx, g1yy) = u.crank_com[1][0], u.crank_com[2][0]
    (g2x, g2y), (g2xx, g2yy) = u.rod_com[1][0], u.rod_com[2][0]
    f1, f2 = u.rod_angle[1][0], u.rod_angle[2][0]
    x, x1, x2 = u.slider[0][0], u.slider[1][0], u.slider[2][0]
    m1, m2, m3 = p.crank.mass, p.rod.mass, p.slider_mass
    gx, gy = p.gravity_xy
    inertia = p.crank.inertia + m1 * (g1x ** 2 + g1y ** 2) + m2 * (g2x ** 2 + g2y ** 2) + p.rod.inertia * f1 ** 2 + m3 * x1 ** 2
    h = m1 * (g1x * g1xx + g1y * g1yy) + m2 * (g2x * g2xx + g2y * g2yy) + p.rod.inertia * f1 * f2 + m3 * x1 * x2
    spring = (-p.spring.stiffness * (x - p.mid_stroke - p.spring.free_offset) + p.spring.preload) if p.spring else 0.0
    force = spring - p.slider_damping * x1 * speed + external_force
    q = (m1 * g1x + m2 * g2x + m3 * x1) * gx + (m1 * g1y + m2 * g2y) * gy + force * x1
    return (torque - h * speed * speed + q) / inertia


def mechanisms():
    rng = np.random.default_rng(15)
    for kind in ("slider-crank", "scotch-yoke"):
        for _ in range(4):
            yield random_mechanism(rng, kind)
        rough = random_mechanism(rng, kind, friction=True)  # through the vectorised model: same answer
        yield replace(rough, friction={j: replace(f, static=0.05, dynamic=0.03) for j, f in rough.friction.items()})
    for e in (0.0, 0.004, -0.01):
        p = random_mechanism(rng, "slider-crank")
        yield replace(p, kind="offset-slider-crank", geometry={"offset": e}, rod=replace(p.rod, length=p.rod.length + 0.02))
    yield replace(random_mechanism(rng, "slider-crank"), spring=None, gravity=(0.0, 0.0, 0.0), slider_damping=0.0)


@pytest.mark.parametrize("p", list(mechanisms()), ids=lambda p: f"{p.kind}{'-friction' if p.friction else ''}")
def test_scalar_kernel_equals_the_vectorised_model(p):
    rng = np.random.default_rng(3)
    kernel, mech = ScalarKernel(p), Mechanism(p)
    angles = np.concatenate([rng.uniform(-20, 20, 40), np.arange(8) * np.pi / 4])
    speeds = rng.uniform(-80, 80, angles.size)
    torques = rng.uniform(-30, 30, angles.size)
    forces = rng.uniform(-500, 500, angles.size)
    scalar = np.array([kernel.crank_acceleration(float(a), float(w), float(t), float(f))
                       for a, w, t, f in zip(angles, speeds, torques, forces)])
    if p.friction:
        # with friction the kernel solves the vectorised model per point (a secant iteration to 1e-10 of
        # the torque, whose stopping point depends on the batch): its acceleration gives the torque back
        torque = mech.inverse_dynamics(angles, speeds, scalar, forces).torque
        assert np.max(np.abs(torque - torques) / np.maximum(np.abs(torques), 1.0)) <= 1e-9
    else:
        # the same operations as the vectorised model: the same numbers (integrated runs keep their metrics)
        np.testing.assert_array_equal(scalar, mech.crank_acceleration(angles, speeds, torques, forces))
        lagrange = np.array([lagrange_acceleration(p, float(a), float(w), float(t), float(f))
                             for a, w, t, f in zip(angles, speeds, torques, forces)])
        assert np.max(np.abs(lagrange - scalar) / np.maximum(np.abs(scalar), 1.0)) <= 1e-12
    state = np.array([kernel.slider_state(float(a), float(w)) for a, w in zip(angles, speeds)])
    u = unit_kinematics(p, angles)
    np.testing.assert_allclose(state[:, 0], u.slider[0], rtol=1e-13, atol=1e-15)
    np.testing.assert_allclose(state[:, 1], u.slider[1] * speeds, rtol=1e-12, atol=1e-12)


def test_a_kind_without_a_float_form_goes_through_the_vectorised_model(monkeypatch):
    from cosim.mechanism.kind import MechanismKind
    p = random_mechanism(np.random.default_rng(2), "slider-crank")
    monkeypatch.setattr(type(p.model), "forward_function", MechanismKind.forward_function)
    kernel, mech = ScalarKernel(p), Mechanism(p)
    assert kernel.vectorised
    a = np.linspace(0, 6, 13)
    got = [kernel.crank_acceleration(float(x), 30.0, 2.0, 10.0) for x in a]
    np.testing.assert_allclose(got, mech.crank_acceleration(a, 30.0, 2.0, 10.0), rtol=1e-14)
