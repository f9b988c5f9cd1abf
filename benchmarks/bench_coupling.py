"""Cost of the co-simulation master against the FMU's own cost.

The CompressorStage FMU (4 states) is driven by the Table 5.2 slider-crank at a constant 50 rad/s
for 1 s, three ways, with the same tolerance (rtol 1e-6):
  a. fmpy.simulate_fmu of the FMU alone, piston position/velocity as an input table (CVode);
  b. the floor: scipy LSODA on the FMU's C functions through raw ctypes, inputs inline (no cosim);
  c. cosim's master (mechanism + FMU, inputs set inside the right-hand side).
Run: python benchmarks/bench_coupling.py
"""

from __future__ import annotations

import ctypes
import shutil
import tempfile
import textwrap
import time
import timeit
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


def floor() -> tuple[float, str, int]:
    """The floor: scipy's LSODA on the FMU's C functions called through raw ctypes on preallocated
    buffers (fmpy only instantiates), the piston motion inline in plain floats, the same tolerances and
    output grid, nothing recorded."""
    import math
    md = read_model_description(str(FMU))
    d = tempfile.mkdtemp()
    shutil.unpack_archive(str(FMU), d, "zip")
    vr = {v.name: v.valueReference for v in md.modelVariables}
    t0 = time.perf_counter()
    fmu = FMU3Model(guid=md.guid, unzipDirectory=d, modelIdentifier="CompressorStage", instanceName="floor")
    fmu.instantiate()
    fmu.enterInitializationMode()
    fmu.setFloat64([vr[k] for k in PARAMS], list(PARAMS.values()))
    fmu.exitInitializationMode()
    fmu.enterContinuousTimeMode()
    nx = len(md.derivatives)
    xs, dx = (ctypes.c_double * nx)(), (ctypes.c_double * nx)()
    xv, dxv = np.frombuffer(xs), np.frombuffer(dx)
    fmu.getContinuousStates(xs, nx)
    refs = (ctypes.c_uint32 * 2)(vr["x"], vr["v"])
    buf = (ctypes.c_double * 2)()
    c, dll = fmu.component, fmu.dll
    set_time, set_x, set_u, get_dx = (dll.fmi3SetTime, dll.fmi3SetContinuousStates, dll.fmi3SetFloat64,
                                      dll.fmi3GetContinuousStateDerivatives)
    calls = [0]

    def rhs(t, y):
        calls[0] += 1
        set_time(c, t)
        xv[:] = y
        set_x(c, xs, nx)
        a = W * t
        s = math.sin(a)
        root = math.sqrt(L2 * L2 - (L1 * s) ** 2)
        buf[0], buf[1] = L1 * math.cos(a) + root, -L1 * W * s - L1 * L1 * W * s * math.cos(a) / root
        set_u(c, refs, 2, buf, 2)
        get_dx(c, dx, nx)
        return dxv.copy()

    solution = solve_ivp(rhs, (0, DURATION), xv.copy(), method="LSODA", rtol=RTOL, atol=1e-8,
                         t_eval=np.linspace(0, DURATION, 2001))
    elapsed = time.perf_counter() - t0
    n_calls = calls[0]
    # the floor plus what a run must record: every output of the FMU at every sample
    outputs = [v.valueReference for v in md.modelVariables if v.causality == "output"]
    out_refs, out_buf = (ctypes.c_uint32 * len(outputs))(*outputs), (ctypes.c_double * len(outputs))()
    get_y = dll.fmi3GetFloat64
    recorded = np.empty((len(solution.t), len(outputs)))
    for i, (t, y) in enumerate(zip(solution.t.tolist(), solution.y.T)):
        rhs(t, y)
        get_y(c, out_refs, len(outputs), out_buf, len(outputs))
        recorded[i] = out_buf
    floor.recording = time.perf_counter() - t0
    y = xv.copy()
    floor.rhs_us = min(timeit.repeat(lambda: rhs(0.01, y), number=5000, repeat=5)) / 5000 * 1e6
    fmu.terminate()
    fmu.freeInstance()
    shutil.rmtree(d, ignore_errors=True)
    return elapsed, f"LSODA, {n_calls} right-hand-side calls", n_calls


def cosim_master() -> tuple[float, str]:
    import cosim
    from cosim.engine.coupled import CoupledSystem
    from cosim.engine.run import run_system
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bench.yaml"
        path.write_text(SCENARIO)
        system = cosim.load(path).system()
        t0 = time.perf_counter()
        result = run_system(system, progress=False)
        elapsed = time.perf_counter() - t0
        with CoupledSystem(system) as coupled:
            y = coupled.initial_state()
            cosim_master.rhs_us = min(timeit.repeat(lambda: coupled.derivative(0.01, y), number=5000, repeat=5)) / 5000 * 1e6
    solver = result.info["solver"]
    return elapsed, f"LSODA, {solver['rhs_calls']} right-hand-side calls, {solver['steps']} steps", solver["rhs_calls"]


def main() -> None:
    cosim_master()  # warm-up: imports, FMU extraction
    alone = fmpy_alone()
    # interleaved, the best of three of each (this machine's timings vary by 30 %)
    runs = [(floor(), floor.rhs_us, cosim_master(), cosim_master.rhs_us, floor.recording) for _ in range(3)]
    base = min((r[0] for r in runs), key=lambda r: r[0])
    recording = min(r[4] for r in runs)
    master = min((r[2] for r in runs), key=lambda r: r[0])
    floor.rhs_us, cosim_master.rhs_us = min(r[1] for r in runs), min(r[3] for r in runs)
    print(f"{'a. fmpy simulate_fmu alone':34s} {alone[0]:7.3f} s   {alone[1]}")
    print(f"{'b. floor: LSODA + raw ctypes':34s} {base[0]:7.3f} s   {base[1]}  ({1e6 * base[0] / base[2]:.1f} us per call)")
    print(f"{'c. cosim (mechanism + FMU, recorded)':34s} {master[0]:7.3f} s   {master[1]}  ({1e6 * master[0] / master[2]:.1f} us per call)")
    print(f"one right-hand side (the FMU's C calls and the mechanism): floor {floor.rhs_us:.1f} us, cosim "
          f"{cosim_master.rhs_us:.1f} us: cosim / floor {cosim_master.rhs_us / floor.rhs_us:.2f}x (target <= 1.5x)")
    print(f"whole run: cosim / floor {master[0] / base[0]:.2f}x; cosim / (floor reading every output at every "
          f"sample, {recording:.3f} s) {master[0] / recording:.2f}x (cosim also computes the series and metrics); "
          f"cosim / simulate_fmu {master[0] / alone[0]:.2f}x")


if __name__ == "__main__":
    main()
