"""Fixed-step master: the cost of one Co-Simulation step against a raw ctypes loop on the same FMU.

The hand-written integrator FMU of the tests (x' = u, exact over a step, one output), 10,000 steps:
  a. the floor: fmi2DoStep and fmi2GetReal of the output called from a plain Python loop through ctypes
     on an instance set up once (no status checks, no recording);
  b. cosim's fixed-step master (engine.fixed_step.run_fixed_step): statuses checked, the output recorded;
     its per-step cost from 20,000 steps minus 10,000 (set-up and extraction cancel out).
The issue's bound: b at most 3x a. Ratios only, measured in the same run.
Run: python benchmarks/bench_fixed_step.py
"""

from __future__ import annotations

import ctypes
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from conftest import build_c_fmu  # noqa: E402

from cosim.engine.fixed_step import run_fixed_step  # noqa: E402
from cosim.fmi.description import FMU  # noqa: E402
from cosim.fmi.instance import co_simulation  # noqa: E402

STEPS = 10_000


def raw_loop(fmu: FMU, steps: int) -> float:
    """Seconds per step of the bare loop."""
    instance = co_simulation(fmu, "raw")
    instance.initialize(0.0, {"u": 1.0})
    do_step = instance.calls.c_function("fmi2DoStep")
    get_real = instance.calls.c_function("fmi2GetReal")
    component = instance.component
    refs = (ctypes.c_uint32 * 1)(fmu.variable("x").value_reference)
    buf = (ctypes.c_double * 1)()
    h = 1e-3
    started = time.perf_counter()
    for k in range(steps):
        do_step(component, k * h, h, 1)
        get_real(component, refs, 1, buf)
    elapsed = time.perf_counter() - started
    instance.close()
    return elapsed / steps


def master(path: Path, steps: int) -> float:
    started = time.perf_counter()
    run_fixed_step({"integrator": str(path)}, {"integrator": {"u": 1.0}}, [], {"integrator": ["x"]}, 0.0,
                   steps * 1e-3, 1e-3)
    return time.perf_counter() - started


def main() -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = build_c_fmu("integrator_cs", "integrator_cs", Path(folder) / "Integrator.fmu")
        with FMU(path, "integrator") as fmu:
            floor = min(raw_loop(fmu, STEPS) for _ in range(5))
        ours = min((master(path, 2 * STEPS) - master(path, STEPS)) / STEPS for _ in range(5))
    print(f"a. raw ctypes loop        {floor * 1e6:6.2f} us per step")
    print(f"b. cosim fixed-step       {ours * 1e6:6.2f} us per step")
    print(f"cosim's Co-Simulation step: {ours / floor:.2f}x the raw ctypes loop (bound 3x)")


if __name__ == "__main__":
    main()
