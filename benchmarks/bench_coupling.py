"""Cost of the co-simulation master against the FMU's own cost.

The CompressorStage FMU (4 states) is driven by the Table 5.2 slider-crank at a constant 50 rad/s
for 1 s, three ways, with the same tolerance (rtol 1e-6):
  a. fmpy.simulate_fmu of the FMU alone, piston position/velocity as an input table (CVode);
  b. raw fmpy calls in a scipy LSODA loop, inputs computed inline (no cosim);
  c. cosim's master (mechanism + FMU, inputs set inside the right-hand side).
Run: python benchmarks/bench_coupling.py
"""

from __future__ import annotations

import ctypes
import shutil
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model
from scipy.integrate import solve_ivp

ROOT = Path(__file__).resolve().parents[1]
FMU = ROOT / "fmus" / "CompressorStage.fmu"
L1, L2, W, DURATION, RTOL = 0.05, 0.168, 50.0, 1.0, 1e-6
PARAMS = {"V_dead": 62e-6, "x_top": L1 + L2}
#: the same run as a cosim scenario (also timed by bench_events.py)
SCENARIO = textwrap.dedent(f"""\
    name: bench-coupling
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
    """)


def piston(t):
    a = W * t
    root = np.sqrt(L2 ** 2 - (L1 * np.sin(a)) ** 2)
    return L1 * np.cos(a) + root, -L1 * W * np.sin(a) - L1 ** 2 * W * np.sin(a) * np.cos(a) / root


def fmpy_alone() -> tuple[float, str]:
    t = np.linspace(0, DURATION, 2001)
    x, v = piston(t)
    table = np.array(list(zip(t, x, v)), dtype=[("time", float), ("x", float), ("v", float)])
    t0 = time.perf_counter()
    simulate_fmu(str(FMU), stop_time=DURATION, output_interval=5e-4, input=table, relative_tolerance=RTOL,
                 start_values=PARAMS, output=["p_cyl"])
    return time.perf_counter() - t0, "CVode, inputs held per output interval"


def raw_fmpy() -> tuple[float, str]:
    md = read_model_description(str(FMU))
    d = tempfile.mkdtemp()
    shutil.unpack_archive(str(FMU), d, "zip")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    t0 = time.perf_counter()
    fmu = FMU3Model(guid=md.guid, unzipDirectory=d, modelIdentifier="CompressorStage", instanceName="raw")
    fmu.instantiate()
    fmu.enterInitializationMode()
    fmu.setFloat64([vr[k] for k in PARAMS], list(PARAMS.values()))
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    nx = 4
    xs, dx = (ctypes.c_double * nx)(), (ctypes.c_double * nx)()
    fmu.getContinuousStates(xs, nx)
    refs = (ctypes.c_uint32 * 2)(vr["x"], vr["v"])
    buf = (ctypes.c_double * 2)()
    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        fmu.fmi3SetTime(fmu.component, t)
        xs[:] = y
        fmu.fmi3SetContinuousStates(fmu.component, xs, nx)
        buf[:] = piston(t)
        fmu.fmi3SetFloat64(fmu.component, refs, 2, buf, 2)
        fmu.fmi3GetContinuousStateDerivatives(fmu.component, dx, nx)
        return np.array(dx)

    solve_ivp(rhs, (0, DURATION), np.array(xs), method="LSODA", rtol=RTOL, atol=1e-8,
              t_eval=np.linspace(0, DURATION, 2001))
    elapsed = time.perf_counter() - t0
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(d, ignore_errors=True)
    return elapsed, f"LSODA, {calls[0]} right-hand-side calls"


def cosim_master() -> tuple[float, str]:
    import cosim
    from cosim.engine.run import run_system
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.yaml"
        path.write_text(SCENARIO)
        system = cosim.load(path).system()
        t0 = time.perf_counter()
        result = run_system(system, progress=False)
        elapsed = time.perf_counter() - t0
    solver = result.info["solver"]
    return elapsed, f"LSODA, {solver['rhs_calls']} right-hand-side calls, {solver['steps']} steps"


def main() -> None:
    rows = [("a. fmpy simulate_fmu alone", *fmpy_alone()), ("b. raw fmpy + scipy", *raw_fmpy()),
            ("c. cosim master", *cosim_master())]
    for label, seconds, note in rows:
        print(f"{label:28s} {seconds:7.3f} s   {note}")
    print(f"cosim / raw fmpy: {rows[2][1] / rows[1][1]:.2f}x;  cosim / simulate_fmu: {rows[2][1] / rows[0][1]:.2f}x")


if __name__ == "__main__":
    main()
