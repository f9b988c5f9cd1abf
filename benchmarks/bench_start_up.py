"""Start-up: `cosim run` of Table 3.1 as a process against `python -c pass`, timed in the same run.

Both are run in turn 15 times (after one warm-up run that fills the unit cache); the medians are compared.
Also shows which heavy libraries a run imports: none of pint, scipy.integrate, fmpy, CoolProp for the
mechanism run, no CoolProp for a `gas: coolprop` compressor run once its air constants are cached.
Run: python benchmarks/bench_start_up.py
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TABLE_3_1 = ROOT / "scenarios/chapter3/table-3.1-slider-crank.yaml"
PROBE = ("import sys; from cosim.cli import main; main(sys.argv[1:]); "
         "print('imports:', sorted(m for m in ('pint', 'scipy.integrate', 'fmpy', 'CoolProp', 'dask') if m in sys.modules))")


#: what any run imports before cosim's own code: numpy, PyYAML and one pydantic model built and used
LIBRARIES = "import numpy, yaml\nfrom pydantic import BaseModel\nclass A(BaseModel):\n    x: int\nA(x=1)"


def median_seconds(commands: list[list[str]], rounds: int = 15) -> list[float]:
    """Median wall time of each command, the commands run in turn in every round (so a drift in the
    machine's load affects them alike)."""
    times: list[list[float]] = [[] for _ in commands]
    for _ in range(rounds):
        for i, args in enumerate(commands):
            t0 = time.perf_counter()
            subprocess.run(args, check=True, capture_output=True)
            times[i].append(time.perf_counter() - t0)
    return [statistics.median(t) for t in times]


def imports(*args: str) -> str:
    done = subprocess.run([sys.executable, "-c", PROBE, *args], capture_output=True, text=True, cwd=ROOT, check=True)
    return done.stdout.strip().splitlines()[-1]


def main() -> None:
    with tempfile.TemporaryDirectory() as out:
        run = [sys.executable, "-m", "cosim.cli", "run", str(TABLE_3_1), "--out", out, "-q"]
        subprocess.run(run, check=True, capture_output=True)  # warm-up: fills the unit cache
        libraries = [sys.executable, "-c", LIBRARIES]
        bare, floor, cosim = median_seconds([[sys.executable, "-c", "pass"], libraries, run])
        print(f"python -c pass: {1e3 * bare:.0f} ms;  cosim run Table 3.1: {1e3 * cosim:.0f} ms;  "
              f"ratio {cosim / bare:.0f}x (the issue's target <= 15x)")
        print(f"the libraries' floor (import numpy and PyYAML, build and use one pydantic model): {1e3 * floor:.0f} ms "
              f"= {floor / bare:.0f}x python -c pass; cosim's own share {1e3 * (cosim - floor):.0f} ms")
        print("Table 3.1 run", imports("run", str(TABLE_3_1), "--out", out, "-q"))
        gas = ROOT / "scenarios/compressor/fig-5.3-pressure-build-up.yaml"
        short = Path(out) / "gas.yaml"
        short.write_text(gas.read_text().replace("duration: 4 s", "duration: 0.05 s").replace(
            "path: fmus/", f"path: {ROOT}/fmus/").replace("p_crack_relief: 8.7 bar}", "p_crack_relief: 8.7 bar}\n    gas: coolprop"))
        imports("run", str(short), "--out", str(Path(out) / "g"), "-q")  # fills the gas cache
        print("gas: coolprop run", imports("run", str(short), "--out", str(Path(out) / "g"), "-q"))


if __name__ == "__main__":
    main()
