"""What the FMI event machinery costs on the compressor run (CompressorStage FMU, 1 s at 50 rad/s).

Every accepted solver step now calls fmi3CompletedIntegratorStep (after setting time and states) and
checks the event indicators of FMUs that have them (this one has none). The baseline, timed in the
same run, is the same integration with those calls replaced by no-ops. Prints the ratio (target:
below 1.10).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from bench_coupling import SCENARIO

import cosim
from cosim.engine import integrate as engine
from cosim.engine.run import run_system

def once(system) -> float:
    t0 = time.perf_counter()
    run_system(system, progress=False)
    return time.perf_counter() - t0


def main(repeats: int = 9) -> None:
    """The two variants alternate, and each keeps its fastest run (the least disturbed by other load)."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.yaml"
        path.write_text(SCENARIO)
        system = cosim.load(path).system()
        completed, locate = engine.CoupledSystem.completed_step, engine._EventLocator.locate
        with_events, without = [], []
        for _ in range(repeats):
            with_events.append(once(system))
            engine.CoupledSystem.completed_step = lambda self, t, y: []
            engine._EventLocator.locate = lambda self, t0, t1, dense: None
            try:
                without.append(once(system))
            finally:
                engine.CoupledSystem.completed_step, engine._EventLocator.locate = completed, locate
    a, b = min(with_events), min(without)
    print(f"with the event machinery {a:.3f} s, without {b:.3f} s (fastest of {repeats} each): ratio {a / b:.3f}")


if __name__ == "__main__":
    main()
