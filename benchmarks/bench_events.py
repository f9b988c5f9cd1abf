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

from bench_coupling import DURATION, FMU, RTOL, W

import cosim
from cosim.engine import integrate as engine
from cosim.engine.run import run_system

SCENARIO = f"""name: bench-events
mechanism:
  type: slider-crank
  crank:  {{length: 50 mm, mass: 0.85 kg, inertia: 772.66 kg*mm^2, com: 0 mm}}
  rod:    {{length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}}
  slider: {{mass: 1.5 kg}}
fmus:
  cylinder: {{path: {FMU}, parameters: {{V_dead: 62 cm^3, x_top: 218 mm}}}}
connections:
  - [mechanism.slider_position, cylinder.x]
  - [mechanism.slider_velocity, cylinder.v]
  - [cylinder.F_piston, mechanism.slider_force]
drive: {{type: constant-speed, speed: {W} rad/s}}
simulation: {{duration: {DURATION} s, output_step: 0.5 ms, rtol: {RTOL}, atol: 1e-8}}
"""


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
