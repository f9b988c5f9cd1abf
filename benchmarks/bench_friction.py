"""Joint friction in the torque-driven right-hand side, against the same machine without friction (issue 34,
item 11: friction made a run pass for a hang).

Per kind, one torque-driven right-hand side (CoupledSystem.derivative: scalar kernel, drive, load, FMU) at a
few states, friction against the same scenario without it, timed in the same run:
  - slider-crank, offset slider-crank, Scotch-yoke (Table 2.1 bodies, spring, a 20 N slider load, Table 3.4's
    friction: mu 0.5 / 0.25 on 10 mm pins, sliding joints), a linear torque line;
  - the Scotch-yoke on the DC motor FMU from 25 rad/s (the issue's case, 150 s before);
  - four slider-crank units and four Scotch-yoke units in line (the issue's 30 ms a right-hand side before).
Then whole runs of the two issue cases (wall time, steps, right-hand sides, each friction against frictionless).
The target: friction's right-hand side a small factor (<= 2-3x) over the frictionless one.
Run: python benchmarks/bench_friction.py
"""

from __future__ import annotations

import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

import cosim
from cosim.engine.coupled import CoupledSystem
from cosim.engine.integrate import integrate

ROOT = Path(__file__).resolve().parents[1]
BODIES = """\
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}"""
PIN = "{static: 0.5, dynamic: 0.25, pin_radius: 10 mm}"
YOKE = "{static: 0.5, dynamic: 0.25, pin_radius: 10 mm, joints: {B: {radius: 10 mm}, C: {static: 0, dynamic: 0}}}"
LOAD = "{type: profile, shape: constant, amplitude: 20 N}"


def single(kind: str, friction: str, geometry: str = "") -> str:
    return (f"name: b\nmechanism:\n  type: {kind}\n{BODIES}\n{geometry}spring: {{stiffness: 1250 N/m, preload: auto}}\n"
            f"friction: {friction}\nload: {LOAD}\n"
            "drive: {type: torque, stall_torque: 4 N*m, no_load_speed: 40 rad/s, initial_speed: 25 rad/s}\n"
            "simulation: {duration: 0.6 s, output_step: 1 ms}\n")


def dc_motor(friction: str) -> str:
    return (f"name: b\nmechanism:\n  type: scotch-yoke\n{BODIES}\nspring: {{stiffness: 1817.98 N/m, preload: auto}}\n"
            f"friction: {friction}\nload: {LOAD}\nfmus:\n  motor: {{path: {ROOT / 'fmus/DCShuntMotor.fmu'}}}\n"
            "connections:\n  - [mechanism.crank_speed, motor.w]\n  - [motor.tau, mechanism.crank_torque]\n"
            "drive: {type: torque, initial_speed: 25 rad/s}\n"
            "simulation: {duration: 3 s, output_step: 0.5 ms, rtol: 1e-9}\n")


def four(kind: str, friction: str) -> str:
    unit = "\n".join("    " + line for line in BODIES.splitlines())
    return ("name: b\nmechanism:\n  type: multi-slider\n  layout:\n    type: in-line\n    count: 4\n    pitch: 60 mm\n"
            f"    unit:\n      type: {kind}\n{unit}\n      spring: {{stiffness: 1250 N/m, preload: auto}}\n"
            f"      friction: {friction}\n      load: {LOAD}\n"
            "drive: {type: torque, stall_torque: 4 N*m, no_load_speed: 40 rad/s, initial_speed: 25 rad/s}\n"
            "simulation: {duration: 0.6 s, output_step: 1 ms}\n")


CASES = {
    "slider-crank": lambda f: single("slider-crank", PIN if f else "null"),
    "offset slider-crank": lambda f: single("offset-slider-crank", PIN if f else "null",
                                            "  geometry: {offset: 20 mm}\n"),
    "Scotch-yoke": lambda f: single("scotch-yoke", YOKE if f else "null"),
    "Scotch-yoke on the DC motor FMU": lambda f: dc_motor(YOKE if f else "null"),
    "four slider-crank units": lambda f: four("slider-crank", PIN if f else "null"),
    "four Scotch-yoke units": lambda f: four("scotch-yoke", YOKE if f else "null"),
}


def load(folder: Path, name: str, text: str):
    path = folder / f"{name.replace(' ', '-')}.yaml"
    path.write_text(text)
    return cosim.load(path).system()


def rhs_us(system, states) -> float:
    """Microseconds per right-hand side, the best of five, over the states."""
    with CoupledSystem(system) as coupled:
        y0 = coupled.initial_state()
        ys = []
        for angle, speed in states:
            y = y0.copy()
            y[0], y[1] = angle, speed
            ys.append(y)

        def all_states():
            for y in ys:
                coupled.derivative(0.0, y)

        return min(timeit.repeat(all_states, number=300, repeat=5)) / (300 * len(ys)) * 1e6


def whole_run(system) -> tuple[float, int, int, bool]:
    start = time.perf_counter()
    with CoupledSystem(system) as coupled:
        run = integrate(coupled, progress=False)
    return time.perf_counter() - start, run.steps, run.rhs_calls, run.complete


def main() -> None:
    states = [(a, w) for a in np.linspace(0.1, 6.2, 7) for w in (22.0, 28.0)]
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        print(f"{'right-hand side':34s} {'frictionless':>12s} {'friction':>10s} {'ratio':>6s}")
        for name, text in CASES.items():
            smooth, rough = (load(folder, f"{name}-{f}", text(f)) for f in (False, True))
            a, b = rhs_us(smooth, states), rhs_us(rough, states)
            print(f"{name:34s} {a:9.1f} us {b:7.1f} us {b / a:5.2f}x")
        print(f"\n{'whole run':34s} {'frictionless':>22s} {'friction':>22s} {'time ratio':>10s}")
        for name in ("Scotch-yoke on the DC motor FMU", "four slider-crank units"):
            (ta, sa, ra, ca), (tb, sb, rb, cb) = (whole_run(load(folder, f"{name}-run-{f}", CASES[name](f)))
                                                  for f in (False, True))
            assert ca and cb
            print(f"{name:34s} {ta:6.2f} s {sa:6d} st {ra:6d} rhs {tb:6.2f} s {sb:6d} st {rb:6d} rhs {tb / ta:6.1f}x"
                  f" (steps {sb / sa:.1f}x, per rhs {tb / rb / (ta / ra):.1f}x)")


if __name__ == "__main__":
    main()
