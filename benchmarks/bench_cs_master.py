"""The error-controlled master on a single Co-Simulation FMU against fmpy.simulate_fmu, same machine, same run.

The hand-written FMI 2 CS DC motor of the tests (tests/data/dc_motor_cs) is driven at a prescribed
20 rad/s for 1 s with a 0.1 ms communication step (10,000 steps), output at every step:
  a. fmpy.simulate_fmu of the FMU alone, the speed as an input table (the floor);
  b. `cosim.load(...)` and its run on the error-controlled master, the FMU as it is: it can get and set
     its state, so every step is checked by step doubling (one step of h against two of h/2, the
     halves kept; no step needs halving here, so the run takes the fixed-step loop, engine.run._uncontrolled);
  c. the same with an FMU that cannot get and set its state (nothing to control at all).
The issue's bound: b and c at most 1.0x a. Ratios only, each the fastest of five interleaved runs.
  d. a and b again with a costly doStep (L_a = 10 mH: the armature current integrated by 1000 RK4
     sub-steps a step, about 30 us): step doubling takes three doSteps a step where simulate_fmu takes
     one, so the master's own cost no longer hides it; shown, not bounded.
Run: python benchmarks/bench_cs_master.py
"""

from __future__ import annotations

import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from conftest import MECHANISM_YAML, build_cs_fmu, patched_fmu  # noqa: E402

import cosim  # noqa: E402
from cosim.engine.run import run_system  # noqa: E402

SPEED, DURATION, STEP = 20.0, 1.0, 1e-4
#: the Table 2.1 slider-crank of conftest, braces doubled for str.format
MECHANISM = MECHANISM_YAML.replace("{", "{{").replace("}", "}}")
SCENARIO = "name: bench-cs\n" + MECHANISM + textwrap.dedent("""\
    fmus:
      motor: {{path: {fmu}, step: 0.1 ms}}
    connections:
      - [mechanism.crank_speed, motor.w]
    drive: {{type: constant-speed, speed: 20 rad/s}}
    simulation: {{duration: 1 s, output_step: 0.1 ms}}
    """)


#: d's motor: an armature inductance, integrated in 0.1 us RK4 sub-steps (1000 a communication step)
COSTLY = {"L_a": 0.01, "h_internal": 1e-7}


def fmpy_alone(fmu: Path, parameters: dict | None = None) -> float:
    from fmpy import simulate_fmu
    table = np.array([(0.0, SPEED), (DURATION, SPEED)], dtype=[("time", float), ("w", float)])
    t0 = time.perf_counter()
    simulate_fmu(str(fmu), stop_time=DURATION, output_interval=STEP, step_size=STEP, input=table,
                 start_values=parameters or {}, output=["tau", "I_a", "P_el"])
    return time.perf_counter() - t0


def cosim_run(scenario: Path) -> float:
    """`cosim.load(...)` and the run of its one variant, as a notebook calls them (the FMU's extraction
    is cached by then, as simulate_fmu's validation and extraction are timed with it)."""
    t0 = time.perf_counter()
    result = run_system(cosim.load(scenario).system(), progress=False)
    elapsed = time.perf_counter() - t0
    assert result.complete and len(result.series["time"]) == round(DURATION / STEP) + 1
    return elapsed


def main(rounds: int = 5) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        fmu = build_cs_fmu(tmp / "motor.fmu")
        fixed = patched_fmu(fmu, tmp / "motor_no_state.fmu", b'canGetAndSetFMUstate="true"',
                            b'canGetAndSetFMUstate="false"')
        systems = []
        for name, path in (("doubling", fmu), ("routed", fixed)):
            scenario = tmp / f"{name}.yaml"
            scenario.write_text(SCENARIO.format(fmu=path))
            systems.append(scenario)
        costly = tmp / "costly.yaml"
        costly.write_text(SCENARIO.format(fmu=fmu).replace(
            "step: 0.1 ms}", "step: 0.1 ms, parameters: {L_a: 0.01, h_internal: 1e-7}}", 1))
        times: list[list[float]] = [[], [], []]
        fmpy_alone(fmu)  # warm-up: imports, extraction
        for s in systems:
            cosim_run(s)
        for _ in range(rounds):
            times[0].append(fmpy_alone(fmu))
            times[1].append(cosim_run(systems[0]))
            times[2].append(cosim_run(systems[1]))
        a, b, c = (min(t) for t in times)
        print(f"a. fmpy simulate_fmu                  {a:6.3f} s")
        print(f"b. cosim, step doubling on every step {b:6.3f} s  {b / a:.2f}x simulate_fmu (bound 1.0x)")
        print(f"c. cosim, nothing to control          {c:6.3f} s  {c / a:.2f}x simulate_fmu (bound 1.0x)")
        fmpy_alone(fmu, COSTLY)
        cosim_run(costly)
        a2 = min(fmpy_alone(fmu, COSTLY) for _ in range(3))
        b2 = min(cosim_run(costly) for _ in range(3))
        print(f"d. a costly doStep: simulate_fmu {a2:.3f} s, cosim with step doubling {b2:.3f} s: {b2 / a2:.2f}x "
              "(three doSteps a step against one)")


if __name__ == "__main__":
    main()
