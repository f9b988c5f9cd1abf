"""Multi-slider right-hand side: the crank acceleration of a torque-driven machine of 4 units against 1.

The Section 3.9 slider-crank (linear motor, spring) at one state:
  a. the floor: that single mechanism's right-hand side (CoupledSystem.derivative, scalar kernel);
  b. the same mechanism as a one-unit multi-slider machine;
  c. four such units in line (throws 0/180/0/180 deg), with a counterweight and a balance shaft.
The issue's bound: c at most 4.5x a. Ratios only, measured in the same run.
Run: python benchmarks/bench_multi_slider.py
"""

from __future__ import annotations

import timeit
from pathlib import Path

import numpy as np

import cosim
from cosim.assemble import build_variant
from cosim.engine.coupled import CoupledSystem

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios/chapter3/section-3.9-linear-motor-slider-crank.yaml"


def best(fn, number: int = 20000) -> float:
    """Microseconds per call, the best of five."""
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e6


def machine(count: int) -> dict:
    """The scenario's mechanism as `count` in-line units on one shaft (as a scenario tree)."""
    single = cosim.load(SCENARIO)
    raw = {k: v for k, v in single.scenario.raw.items() if k not in ("variants", "published", "reproduces")}
    raw = {**raw, **(single.scenario.raw.get("variants", {}).get("resonance") or {})}
    unit = {**{k: v for k, v in raw["mechanism"].items() if k not in ("gravity",)}, "spring": raw["spring"]}
    mechanism = {"type": "multi-slider", "gravity": raw["mechanism"].get("gravity", [0, 0, 0]),
                 "layout": {"type": "in-line", "count": count, "pitch": "60 mm", "unit": unit}}
    if count > 1:
        mechanism["crankshaft"] = {"inertia": "2 kg*mm^2", "counterweight": {"mass": "0.5 kg", "radius": "30 mm"}}
        mechanism["balance_shafts"] = {"second-order": {"mass": "0.2 kg", "radius": "20 mm"}}
    return {**{k: v for k, v in raw.items() if k not in ("spring", "mechanism")}, "name": f"bench-{count}",
            "mechanism": mechanism}


def main() -> None:
    y = np.array([0.7, 20.0])
    single = cosim.load(SCENARIO).system("resonance")
    one, four = (build_variant(f"bench-{n}", machine(n), SCENARIO.parent)[0] for n in (1, 4))
    times = {}
    for label, system in (("a. single mechanism (floor)", single), ("b. one-unit machine", one),
                          ("c. four-unit machine", four)):
        with CoupledSystem(system) as coupled:
            times[label] = best(lambda: coupled.derivative(0.0, y))
    for label, us in times.items():
        print(f"{label:32s} {us:7.2f} us")
    floor = times["a. single mechanism (floor)"]
    print(f"four units: {times['c. four-unit machine'] / floor:.2f}x one unit's right-hand side (bound 4.5x); "
          f"one-unit machine {times['b. one-unit machine'] / floor:.2f}x")


if __name__ == "__main__":
    main()
