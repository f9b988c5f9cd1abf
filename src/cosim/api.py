"""The Python API, for engineers who script cosim from a notebook (in the style of fmpy's simulate_fmu).

    import cosim
    scenario = cosim.load("scenarios/chapter3/table-3.1-slider-crank.yaml")
    run = scenario.run("resonance", **{"drive.speed": "30 rad/s"})
    run.metrics["torque_rms"], run.series["torque"], run.units["torque"]
    table = cosim.sweep("scenarios/chapter3/table-3.1-scotch-yoke.yaml", {"drive.speed": "10:50:5 rad/s"})

Every call parses and assembles first, so bad input raises `cosim.errors.ScenarioError` (an
`InputError`) listing every problem before anything runs. Runs of a committed scenario as written
are cached by file path and content hash (`run_all`), so the studies, the reproduce loop and the
tests run each scenario once per process.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .assemble import System, assemble, assemble_scenario, with_overrides
from .engine.run import run_system
from .errors import ScenarioError
from .results.run import Run
from .scenario.loader import Scenario, load_scenario

_RUNS: dict[tuple[str, str], tuple[dict[str, Run], float]] = {}


def _dotted(overrides: dict[str, Any]) -> dict[str, Any]:
    """Overrides as a nested tree: keys may be dotted ("drive.speed") or use "__" ("drive__speed")."""
    tree: dict[str, Any] = {}
    for key, value in overrides.items():
        parts = key.replace("__", ".").split(".")
        node = tree
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    return tree


@dataclass
class LoadedScenario:
    """A parsed and assembled scenario file; `run` simulates one variant, `run_all` every one."""

    scenario: Scenario
    systems: list[System]

    @property
    def name(self) -> str:
        return self.scenario.name

    @property
    def path(self) -> Path:
        return self.scenario.path

    @property
    def variants(self) -> list[str]:
        return [s.name for s in self.systems]

    def system(self, variant: str | None = None, **overrides: Any) -> System:
        """The assembled system of `variant` (default: the only or first one), with overrides."""
        name = self._variant(variant)
        if not overrides:
            return next(s for s in self.systems if s.name == name)
        spec = with_overrides(self.scenario, name, _dotted(overrides))
        system, problems = assemble(name, spec.spec, spec.base_dir)
        if system is None:
            raise ScenarioError([f"{self.path}: variants.{name} with overrides: {m}" for m in problems])
        return system

    def run(self, variant: str | None = None, progress: bool = False, **overrides: Any) -> Run:
        """Simulate one variant; keyword overrides set scenario keys (``**{"drive.speed": "30 rad/s"}``,
        ``spring={"stiffness": 1000}`` or ``drive__speed=30``); a key inside a section the variant removes
        (``spring.stiffness`` under ``spring: null``) is refused (ScenarioError). Returns the `Run` (status 0
        complete, -1 failed part-way with its samples)."""
        if not overrides:
            return self.run_all(progress)[self._variant(variant)]
        return run_system(self.system(variant, **overrides), progress)

    def run_all(self, progress: bool = False) -> dict[str, Run]:
        """Every variant as written, cached by the file's path and content hash."""
        return run_scenario(self.scenario, self.systems, progress)[0]

    def _variant(self, variant: str | None) -> str:
        names = self.variants
        if variant is None:
            return names[0]
        if variant not in names:
            raise ScenarioError([f"{self.path}: variants: no variant named {variant!r}; have {names}"])
        return variant


#: the folders cosim's own SSP packages were extracted into for `load` (removed when the process ends)
_SSP_FOLDERS: list = []


def load(path: str | Path) -> LoadedScenario:
    """Parse and assemble a scenario file (ScenarioError listing every problem if it is not valid). An
    SSP package cosim exported (`cosim export-ssp`) loads as the scenario it keeps; another tool's SSP
    runs with `run_ssp`."""
    package = None
    if Path(path).suffix.lower() in (".ssp", ".ssd"):
        package, path = Path(path), _ssp_scenario(Path(path))
    scenario = load_scenario(path, package)
    return LoadedScenario(scenario, assemble_scenario(scenario))


def _ssp_scenario(path: Path) -> Path:
    from contextlib import ExitStack

    from .errors import InputError
    from .ssp import embedded_scenario, open_ssp
    stack = ExitStack()
    system = open_ssp(path, stack)
    scenario = embedded_scenario(system)
    if scenario is None:
        stack.close()
        raise InputError(f"{path}: no cosim scenario in it (it was not written by cosim export-ssp); run the "
                         "system with cosim.run_ssp")
    _SSP_FOLDERS.append(stack)
    return scenario


def run_scenario(scenario: Scenario, systems: list[System] | None = None,
                 progress: bool = False) -> tuple[dict[str, Run], float]:
    """Every variant of a parsed scenario, and the wall time they took [s]; cached per process by
    the file's resolved path and content hash (a changed file runs again)."""
    key = (str(Path(scenario.path).resolve()), scenario.sha256)
    if key not in _RUNS:
        systems = systems if systems is not None else assemble_scenario(scenario)
        started = time.perf_counter()
        runs = {s.name: run_system(s, progress) for s in systems}
        _RUNS[key] = (runs, time.perf_counter() - started)
    return _RUNS[key]


def sweep(path: str | Path, grid: dict[str, Any], variants: list[str] | None = None, workers: int | None = 1,
          scheduler: str | None = None, progress: bool = False):
    """Steady-state runs over a grid of scenario keys: {"drive.speed": "10:50:1 rad/s" or a list};
    returns a list of `cosim.analysis.sweep.PointResult` (its `variant`, parameters in SI, metrics, error),
    one per point and variant, in grid order."""
    from .analysis.sweep import SweepSetup, canonical, parse_values, run_points
    setup = SweepSetup(path)
    values = {canonical(k): parse_values(v) if isinstance(v, str) else list(v) for k, v in grid.items()}
    points = setup.points(values, variants)
    setup.check_any_valid(points)
    return run_points(setup, points, workers=workers, scheduler=scheduler, progress=progress)


def run_ssp(path: str | Path, stop: float | None = None, step: float | None = None, master: str = "jacobi",
            isolation: str = "none", fmu_timeout: float = 60.0) -> Run:
    """Run an SSP system (`.ssp` archive or bare `.ssd`) on its own with the fixed-step master: every
    component's outputs as "Component.variable" series. `stop` and `step` [s] override the SSD's default
    experiment and libcosim's fixed-step annotation; `master` is "jacobi" (libcosim's order) or
    "gauss-seidel" (in connection order); `isolation` "process" runs the FMUs in a watched child process
    (a crash, or a call not returning within `fmu_timeout` [s], ends the run incomplete). Bad SSP input
    raises `cosim.ssp.SspError` (an InputError)."""
    from contextlib import ExitStack

    from .engine.fixed_step import GAUSS_SEIDEL, JACOBI, run_ssp as run_plan
    from .errors import InputError
    from .ssp import open_ssp, plan_ssp
    if master not in (JACOBI, GAUSS_SEIDEL):
        raise InputError(f"master {master!r}: expected {JACOBI!r} or {GAUSS_SEIDEL!r}")
    with ExitStack() as stack:
        plan = plan_ssp(open_ssp(Path(path), stack))
        try:
            return run_plan(plan, stop, step, master, isolation, fmu_timeout)
        except ValueError as exc:
            raise InputError(str(exc)) from None

