"""Wall time of vectorised inverse dynamics over 100,000 crank angles (issue: target well under 0.1 s),
against a floor timed in the same run: the frictionless slider-crank's input torque written out in
numpy (Lagrange's equation on the closed-form kinematics, no joint forces), which cosim's Newton-Euler
model also returns with every joint force, energy and the shaking moment.

Run: python benchmarks/bench_inverse_dynamics.py
"""

from __future__ import annotations

import time

import numpy as np

from cosim.mechanism import JointFriction, Link, Mechanism, MechanismParameters, Spring


def table_2_1(kind: str, friction: bool) -> MechanismParameters:
    joints = {"slider-crank": "ABCD", "scotch-yoke": "ABCE"}[kind]
    fr = {j: JointFriction(0.5, 0.25, 0.01 if j in "ABC" else 0.0) for j in joints} if friction else {}
    return MechanismParameters(kind, Link(0.05, 1, 1e-6, 0.025), Link(0.15, 1, 1e-6, 0.075), 1.0,
                               (0.0, -9.81, 0.0), Spring(1250.0), 0.0, fr)


def best_of(fn, repeat: int = 7) -> float:
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def floor_torque(p: MechanismParameters, a: np.ndarray, w: float) -> np.ndarray:
    """Input torque of the frictionless slider-crank at constant speed w, from J(a) and dJ/da alone."""
    l1, l2, r2 = p.crank.length, p.rod.length, p.rod.com
    c, s = np.cos(a), np.sin(a)
    sp = -(l1 / l2) * s
    cp = np.sqrt(1 - sp * sp)
    f1 = -l1 * c / (l2 * cp)
    f2 = (l2 * f1 * f1 * sp + l1 * s) / (l2 * cp)
    x = l1 * c + l2 * cp
    x1 = -l1 * s - l2 * f1 * sp
    x2 = -l1 * c - l2 * (f2 * sp + f1 * f1 * cp)
    g2x, g2y = -l1 * s - r2 * f1 * sp, l1 * c + r2 * f1 * cp
    g2xx, g2yy = -l1 * c - r2 * (f2 * sp + f1 * f1 * cp), -l1 * s + r2 * (f2 * cp - f1 * f1 * sp)
    h = p.rod.mass * (g2x * g2xx + g2y * g2yy) + p.rod.inertia * f1 * f2 + p.slider_mass * x1 * x2
    gy = p.gravity[1]
    q = (p.crank.mass * p.crank.com * c + p.rod.mass * g2y) * gy + (-p.spring.stiffness * (x - p.mid_stroke)) * x1
    return h * w * w - q


def main() -> None:
    angle = np.linspace(0.0, 2 * np.pi * 100, 100_000)
    p = table_2_1("slider-crank", False)
    np.testing.assert_allclose(Mechanism(p).inverse_dynamics(angle, 25.0, 0.0).torque, floor_torque(p, angle, 25.0),
                               rtol=1e-9, atol=1e-9)
    floor = best_of(lambda: floor_torque(p, angle, 25.0))
    print(f"floor (the frictionless slider-crank's torque alone, numpy): {floor:.4f} s")
    print(f"{'mechanism':14s} {'friction':8s} {'best of 7 [s]':>14s}")
    for kind in ("slider-crank", "scotch-yoke"):
        for friction in (False, True):
            mech = Mechanism(table_2_1(kind, friction))
            t = best_of(lambda: mech.inverse_dynamics(angle, 25.0, 0.0))
            print(f"{kind:14s} {str(friction):8s} {t:14.4f}   {t / floor:5.1f}x the floor")


if __name__ == "__main__":
    main()
