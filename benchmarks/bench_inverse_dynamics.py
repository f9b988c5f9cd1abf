"""Wall time of vectorised inverse dynamics over 100,000 crank angles (issue: target well under 0.1 s).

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


def main() -> None:
    angle = np.linspace(0.0, 2 * np.pi * 100, 100_000)
    print(f"{'mechanism':14s} {'friction':8s} {'best of 7 [s]':>14s}")
    for kind in ("slider-crank", "scotch-yoke"):
        for friction in (False, True):
            mech = Mechanism(table_2_1(kind, friction))
            t = best_of(lambda: mech.inverse_dynamics(angle, 25.0, 0.0))
            print(f"{kind:14s} {str(friction):8s} {t:14.4f}")


if __name__ == "__main__":
    main()
