"""Torque-drive right-hand side: the crank acceleration of a torque-driven mechanism, one evaluation.

The Section 3.9 slider-crank (linear motor, spring, resonance variant) at one state, three ways:
  a. the floor: its equation of motion written out once in plain floats (Lagrange, frictionless);
  b. cosim's right-hand side (CoupledSystem.derivative: scalar kernel, drive, signals);
  c. the vectorised Newton-Euler model on one-element arrays (what the right-hand side used to be).
Run: python benchmarks/bench_torque_drive.py
"""

from __future__ import annotations

import math
import timeit
from pathlib import Path

import numpy as np

import cosim
from cosim.engine.coupled import CoupledSystem
from cosim.mechanism.dynamics import Mechanism

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios/chapter3/section-3.9-linear-motor-slider-crank.yaml"


def best(fn, number: int = 20000) -> float:
    """Microseconds per call, the best of five."""
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e6


def main() -> None:
    system = cosim.load(SCENARIO).system("resonance")
    p, drive = system.mechanism, system.drive
    l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
    m1, m2, m3, i1, i2 = p.crank.mass, p.rod.mass, p.slider_mass, p.crank.inertia, p.rod.inertia
    k, mid, preload = p.spring.stiffness, p.mid_stroke, p.spring.preload
    gx, gy = (float(g) for g in p.gravity_xy)

    def floor(t: float, y: np.ndarray) -> list[float]:
        a, w = y[0], y[1]
        c, s = math.cos(a), math.sin(a)
        sp = -(l1 / l2) * s
        cp = math.sqrt(1.0 - sp * sp)
        f1 = -l1 * c / (l2 * cp)
        f2 = (l2 * f1 * f1 * sp + l1 * s) / (l2 * cp)
        x, x1 = l1 * c + l2 * cp, -l1 * s - l2 * f1 * sp
        x2 = -l1 * c - l2 * (f2 * sp + f1 * f1 * cp)
        g2x, g2y = -l1 * s - r2 * f1 * sp, l1 * c + r2 * f1 * cp
        g2xx = -l1 * c + r2 * (-f2 * sp - f1 * f1 * cp)
        g2yy = -l1 * s + r2 * (f2 * cp - f1 * f1 * sp)
        inertia = i1 + m1 * r1 * r1 + m2 * (g2x * g2x + g2y * g2y) + i2 * f1 * f1 + m3 * x1 * x1
        h = m2 * (g2x * g2xx + g2y * g2yy) + i2 * f1 * f2 + m3 * x1 * x2
        force = -k * (x - mid) + preload
        q = (-m1 * r1 * s + m2 * g2x + m3 * x1) * gx + (m1 * r1 * c + m2 * g2y) * gy + force * x1
        return [w, (drive.torque_at(w) - h * w * w + q) / inertia]

    mech = Mechanism(p)
    y = np.array([0.7, 20.0])
    with CoupledSystem(system) as coupled:
        np.testing.assert_allclose(coupled.derivative(0.0, y), floor(0.0, y), rtol=1e-10)
        times = {"a. floor (plain floats, written out)": best(lambda: floor(0.0, y)),
                 "b. cosim right-hand side": best(lambda: coupled.derivative(0.0, y)),
                 "c. vectorised model on 1-element arrays": best(lambda: mech.crank_acceleration(
                     np.array([y[0]]), np.array([y[1]]), np.array([drive.torque_at(y[1])]), 0.0), 2000)}
    for label, us in times.items():
        print(f"{label:42s} {us:7.2f} us")
    floor_us, cosim_us = times["a. floor (plain floats, written out)"], times["b. cosim right-hand side"]
    print(f"cosim: {cosim_us:.2f} us per right-hand side (target <= 5 us), {cosim_us / floor_us:.2f}x the floor; "
          f"the vectorised model was {times['c. vectorised model on 1-element arrays'] / cosim_us:.0f}x slower")


if __name__ == "__main__":
    main()
