"""200-point mechanism-only speed sweep: wall time on 1 and 2 local worker processes.

Run: python benchmarks/bench_sweep.py   (uses scenarios/chapter3/table-3.4-slider-crank.yaml, case b
with joint friction, so each point does real work: 2 revolutions x 3600 samples)
"""

from __future__ import annotations

import time
from pathlib import Path

from cosim.analysis.sweep import SweepSetup, parse_values, run_points

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios/chapter3/table-3.4-slider-crank.yaml"


def main() -> None:
    setup = SweepSetup(SCENARIO)
    points = setup.points({"drive.speed": parse_values("10:109.5:0.5 rad/s")}, ["b-conventional"])
    assert len(points) == 200
    times = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        results = run_points(setup, points, workers=workers, progress=False)
        times[workers] = time.perf_counter() - t0
        assert all(r.error is None for r in results)
        print(f"{workers} worker(s): {times[workers]:.2f} s for {len(points)} points")
    print(f"speed-up on 2 workers: {times[1] / times[2]:.2f}x")


if __name__ == "__main__":
    main()
