"""Sweeps on 1 and 2 local worker processes, against what this machine's two cores can give at all.

a. the parallel floor: two independent busy loops in a process pool, against one after the other
   (on a shared virtual machine two cores rarely give 2x: this is the ceiling of any sweep);
b. a 200-point mechanism-only speed sweep (scenarios/chapter3/table-3.4-slider-crank.yaml, case b with
   joint friction, 2 revolutions x 3600 samples a point);
c. 16 compressor speeds, each coupled to the compressor-stage FMU (scenarios/compressor/spline-vs-coupled.yaml,
   variant `coupled`, 0.5 s simulated a point).
Run: python benchmarks/bench_sweep.py
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from cosim.analysis.sweep import SweepSetup, parse_values, run_points

ROOT = Path(__file__).resolve().parents[1]
MECHANISM = ROOT / "scenarios/chapter3/table-3.4-slider-crank.yaml"
COMPRESSOR = ROOT / "scenarios/compressor/spline-vs-coupled.yaml"


def busy(n: int) -> int:
    total = 0
    for i in range(n):
        total += i * i
    return total


def parallel_floor(n: int = 15_000_000, repeats: int = 3) -> float:
    """Speed-up of two independent busy loops on two processes over the same two in one (best of
    `repeats` of each)."""
    ones, twos = [], []
    with ProcessPoolExecutor(2) as pool:
        list(pool.map(busy, [10, 10]))  # workers started
        for _ in range(repeats):
            t0 = time.perf_counter()
            list(pool.map(busy, [n, n]))
            twos.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            busy(n)
            busy(n)
            ones.append(time.perf_counter() - t0)
    return min(ones) / min(twos)


def sweep_speed_up(path: Path, grid: str, variants: list[str], expected: int,
                   repeats: int = 3) -> tuple[float, float, float]:
    """Best of `repeats` times on 1 and on 2 workers, taken in turn (1, 2, 1, 2, ...) so that a drift
    in the machine's load affects both alike; and their ratio."""
    setup = SweepSetup(path)
    points = setup.points({"drive.speed": parse_values(grid)}, variants)
    assert len(points) == expected
    run_points(setup, points[:1], workers=1, progress=False)  # warm-up: imports and caches, as in both timings
    times: dict[int, list[float]] = {1: [], 2: []}
    tables = {}
    for _ in range(repeats):
        for workers in (1, 2):
            t0 = time.perf_counter()
            results = run_points(setup, points, workers=workers, progress=False)
            times[workers].append(time.perf_counter() - t0)
            assert all(r.error is None for r in results), [r.error for r in results if r.error][:1]
            tables[workers] = [r.metrics for r in results]
    assert tables[1] == tables[2]  # the same numbers whichever ran them
    one, two = min(times[1]), min(times[2])
    return one, two, one / two


def main() -> None:
    floor = parallel_floor()
    print(f"a. parallel floor (two busy loops): {floor:.2f}x on 2 processes")
    for label, args in (("b. 200-point mechanism sweep", (MECHANISM, "10:109.5:0.5 rad/s", ["b-conventional"], 200)),
                        ("c. 16 coupled compressor speeds", (COMPRESSOR, "40:115:5 rad/s", ["coupled"], 16))):
        one, two, speed_up = sweep_speed_up(*args)
        print(f"{label}: 1 worker {one:.2f} s, 2 workers {two:.2f} s: {speed_up:.2f}x (target >= 1.8x), "
              f"{speed_up / floor:.2f} of the parallel floor")


if __name__ == "__main__":
    main()
