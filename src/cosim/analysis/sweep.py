"""Parameter sweeps: one constant-speed steady-state run per grid point and variant, run in parallel.

A point is a set of overrides of scenario keys (``drive.speed``, ``spring.stiffness``,
``mechanism.slider.mass`` ...) applied to a variant, validated by the scenario schema like any
scenario file, and simulated with :func:`cosim.engine.run.run_system`. Points are independent, so
they run on local worker processes (default) or on an existing Dask cluster
(``scheduler="tcp://host:port"``); the results are the same whichever executor ran them.
"""

from __future__ import annotations

import itertools
import os
import re
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Iterable

import numpy as np

from ..units import written_unit
from ..assemble import build_variant
from ..errors import InputError, RunError, ScenarioError
from ..fmi.description import extract_shared, shared_fmus
from ..progress import progress_bar
from ..scenario.loader import deep_merge, load_scenario, merge_into, removed_message, removed_section
from ..scenario.schema import key_dimension, validated_si

#: Short names accepted for the most swept keys.
ALIASES = {
    "slider.mass": "mechanism.slider.mass", "slider.damping": "mechanism.slider.damping",
    "crank.mass": "mechanism.crank.mass", "crank.length": "mechanism.crank.length",
    "rod.mass": "mechanism.rod.mass", "rod.length": "mechanism.rod.length",
    "speed": "drive.speed", "stiffness": "spring.stiffness",
}


def canonical(path: str) -> str:
    """The full dotted scenario key of a parameter name (aliases resolved)."""
    return ALIASES.get(path, path)


_RANGE = re.compile(r"^\s*([-+0-9.eE]+)\s*:\s*([-+0-9.eE]+)\s*:\s*([-+0-9.eE]+)\s*(.*)$")


def parse_values(text: str, limit: int | None = None) -> list[str]:
    """Grid values of a ``--param`` as quantity strings the schema converts.

    ``"10:120:2 rad/s"`` = 10 to 120 inclusive in steps of 2; ``"10, 25, 40 rad/s"`` = a list.
    A trailing unit applies to every value.
    """
    m = _RANGE.match(text)
    if m:
        start, stop, step, unit = float(m[1]), float(m[2]), float(m[3]), m[4].strip()
        if step <= 0 or stop < start:
            raise ValueError(f"range {text!r}: expected start:stop:step with step > 0 and stop >= start")
        n = int(np.floor((stop - start) / step + 1e-9)) + 1
        limit = MAX_POINTS if limit is None else limit
        if n > limit:
            raise ValueError(f"range {text!r} has {n:.3g} values; at most {limit} {_beyond(limit)}")
        values = start + step * np.arange(n)
        return [f"{v:.12g} {unit}".strip() for v in values]
    parts = [p.strip() for p in text.split(",") if p.strip()]
    if not parts:
        raise ValueError(f"{text!r}: expected start:stop:step[unit] or a comma-separated list")
    for part in parts:
        number = re.match(r"^\s*([-+]?(?:nan|inf|infinity))\b", part, re.IGNORECASE)
        if number:
            raise ValueError(f"{part!r} is not a finite number; every grid value must be one")
    number, unit = re.match(r"^([-+0-9.eE]*)\s*(.*)$", parts[-1]).groups()
    if unit and number:
        parts[-1] = number
    return [f"{p} {unit}".strip() if unit and re.fullmatch(r"[-+0-9.eE]+", p) else p for p in parts]


def path_override(path: str, value: Any) -> dict[str, Any]:
    """The dotted key `path` set to `value` as a nested override ({'drive': {'speed': value}})."""
    keys = path.split(".")
    override: dict[str, Any] = {keys[-1]: value}
    for key in reversed(keys[:-1]):
        override = {key: override}
    return override


def set_path(tree: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    """A copy of `tree` with the dotted key `path` set to `value` (missing mappings are created)."""
    return deep_merge(tree, path_override(path, value))


def get_path(tree: dict[str, Any], path: str) -> Any:
    for key in path.split("."):
        tree = tree[key]
    return tree


@dataclass(frozen=True)
class SweepPoint:
    """One run: a variant of the scenario with parameter overrides (quantity strings or SI numbers).
    With `resonance` = (metric, low, high), the point is the constant speed in [low, high] rad/s at
    which `metric` is least (found by bounded Brent; its metrics, plus `resonance_speed`).
    `not_applicable`: the swept keys that do not apply to the variant, each with the section the variant
    removes (`(("spring.stiffness", "spring"),)`); they are not in `overrides`, the variant runs without them."""

    variant: str
    overrides: tuple[tuple[str, Any], ...]
    resonance: tuple[str, float, float] | None = None
    not_applicable: tuple[tuple[str, str], ...] = ()


@dataclass
class PointResult:
    """One point's outcome: its `variant` and `parameters` (SI values as validated), its metrics (SI), or
    the `error` that stopped it; `point` is the SweepPoint it ran (overrides as given)."""

    point: SweepPoint
    parameters: dict[str, float] = field(default_factory=dict)  # SI values as validated
    metrics: dict[str, float] = field(default_factory=dict)
    error: str | None = None
    #: the point did not run at all (its worker or cluster was lost): the sweep is then incomplete
    lost: bool = False

    @property
    def variant(self) -> str:
        """The name of the variant this point ran (the same as `point.variant`)."""
        return self.point.variant


class SweepSetup:
    """A parsed scenario (validated as a whole) and its variants, from which points are built."""

    def __init__(self, path: str | Path):
        self.path = Path(path)
        self.scenario = load_scenario(self.path)
        self.raw = self.scenario.raw
        self.base = self.scenario.base_raw
        self.variants = self.scenario.variant_overrides()
        self.max_points = MAX_POINTS
        self._written: dict[str, dict[str, Any]] = {}

    def removed(self, variant: str, key: str) -> str | None:
        """The section `variant` removes on the way to the dotted key `key` (scenario.loader.removed_section:
        `spring` for `spring.stiffness` under `spring: null`), or None when the key applies to it."""
        if variant not in self._written:
            self._written[variant] = deep_merge(self.base, self.variants[variant])
        return removed_section(self._written[variant], key)

    def written_unit(self, key: str, variant: str | None = None, given: Iterable[Any] = ()) -> str | None:
        """The unit the user wrote for the dotted scenario key `key`, to print its values in: that of the
        first of `given` (the values a command was handed for it: bounds, a start) with a unit, else that
        of the key's value in the variant's scenario tree (the base tree without `variant`); None when
        neither says one (a bare SI number, or no such key: the caller prints SI)."""
        for value in given:
            if (unit := written_unit(value)) is not None:
                return unit
        tree = deep_merge(self.base, self.variants[variant]) if variant in self.variants else self.base
        try:
            return written_unit(get_path(tree, key))
        except (KeyError, TypeError):
            return None

    def check_applies(self, key: str, variants: Iterable[str], option: str = "--param") -> None:
        """ScenarioError when `key` applies to none of `variants` (each removes its section): it could not act."""
        names = list(variants)
        removed = {v: self.removed(v, key) for v in names}
        if names and all(removed.values()):
            which = ", ".join(f"{v} ({s}: null)" for v, s in removed.items())
            raise ScenarioError([f"{self.path}: {option} {key}: applies to none of the selected variants; each "
                                 f"removes its section: {which}"])

    def variant_raw(self, point: SweepPoint) -> dict[str, Any]:
        """The merged tree of the point's variant with its overrides, as the schema reads it. ScenarioError
        for an override inside a section the variant removes (the callers leave those out: `points`)."""
        tree = deep_merge(self.base, self.variants[point.variant])
        overrides = dict(point.overrides)
        removed = [(k, s) for k in overrides if (s := removed_section(tree, k)) is not None]
        if removed:
            raise ScenarioError([f"{self.path}: variants.{point.variant}: {removed_message(k, s)}" for k, s in removed])
        if "drive.speed" in overrides and tree.get("drive", {}).get("type") != "constant-speed":
            # a sweep point is a constant-speed steady-state run
            tree = {**tree, "drive": {"type": "constant-speed", "speed": overrides["drive.speed"]}}
        for key, value in overrides.items():  # into the tree deep_merge made for this point
            if isinstance(value, float) and key_dimension(key) == "angle":
                value = f"{value!r} rad"  # a computed value is SI; a placement angle must say its unit
            merge_into(tree, path_override(key, value))
        if tree.get("drive", {}).get("type") == "constant-speed" and not tree.get("fmus") and not tree.get("system"):
            # a prescribed mechanism-only point runs whole revolutions (simulation.cycles); a coupled one (FMUs
            # of fmus: or of a system: SSP) keeps its duration and output step, which its FMUs need to settle
            sim = dict(tree.get("simulation") or {})
            sim.pop("duration", None)
            sim.pop("output_step", None)
            tree["simulation"] = sim
        return tree

    def check_paths(self, grid: dict[str, list[Any]]) -> None:
        """ScenarioError for a swept key that cannot name a value of the scenario: one through a value
        (name.x), one naming a whole section (drive), or one in the variants, sweep, tune, published or
        name sections."""
        for key in grid:
            parts = key.split(".")
            node: Any = self.scenario.raw
            for depth, part in enumerate(parts[:-1]):
                node = node.get(part) if isinstance(node, dict) else None
                if node is not None and not isinstance(node, dict):
                    raise ScenarioError([f"{self.path}: --param {key}: {'.'.join(parts[:depth + 1])} is a value "
                                         f"({node!r}), not a section, so it has no key {parts[depth + 1]!r}"])
            if parts[0] in ("variants", "sweep", "tune", "published", "name"):
                raise ScenarioError([f"{self.path}: --param {key}: a sweep varies the scenario's values, not its "
                                     f"{parts[0]} (each point runs every selected variant)"])
            target = node.get(parts[-1]) if isinstance(node, dict) else None
            if isinstance(target, dict):
                raise ScenarioError([f"{self.path}: --param {key}: {key} is a section, not a value; sweep a value "
                                     f"inside it ({key}.{next(iter(target), 'KEY')})"])

    def check_any_valid(self, points: Iterable[SweepPoint]) -> None:
        """Raise ScenarioError when no point is valid (a misspelt key, a wrong unit), one line per distinct
        problem with an example point; points that are invalid among valid ones are reported as failed
        points when the sweep runs."""
        problems: dict[str, tuple[str, str, int]] = {}  # key -> (first message, its point, how many points)
        for point in points:
            _, _, found = build_variant(point.variant, self.variant_raw(point), self.path.parent)
            if not found:
                return
            label = ", ".join(f"{k}={v}" for k, v in point.overrides)
            for m in found:
                key = m.split(":", 1)[0]
                first, where, count = problems.get(key, (m, label, 0))
                problems[key] = (first, where, count + 1)
        lines = [f"{self.path}: {m} (every point of the grid fails; e.g. {label}{f', and {n - 1} more' if n > 1 else ''})"
                 for m, label, n in problems.values()]
        raise ScenarioError(lines[:10] or [f"{self.path}: no points to run"])

    def points(self, grid: dict[str, list[Any]], variants: Iterable[str] | None = None) -> list[SweepPoint]:
        """Every variant at every combination of the grid's values, in grid order. A swept key inside a
        section a variant removes does not apply to it: the variant runs at the combinations of its other
        keys only (once, as written, when none applies), its points naming the key in `not_applicable`.
        ScenarioError for a key that applies to no selected variant."""
        names = list(variants) if variants else list(self.variants)
        unknown = [v for v in names if v not in self.variants]
        if unknown:
            raise ScenarioError([f"{self.path}: variants: no variant named {u!r}; have {list(self.variants)}" for u in unknown])
        keys = [canonical(k) for k in grid]
        values = dict(zip(keys, grid.values()))
        for key in keys:
            self.check_applies(key, names)
        removed = {v: {k: s for k in keys if (s := self.removed(v, k)) is not None} for v in names}
        count = sum(int(np.prod([len(values[k]) for k in keys if k not in removed[v]])) for v in names)
        if count > self.max_points:
            raise ScenarioError([f"{self.path}: the grid has {count} points (variants x values); at most "
                                 f"{self.max_points} {_beyond(self.max_points)}"])
        points = []
        for v in names:
            taken = [k for k in keys if k not in removed[v]]
            for combo in itertools.product(*(values[k] for k in taken)):
                points.append(SweepPoint(v, tuple(zip(taken, combo)), not_applicable=tuple(removed[v].items())))
        return points


def evaluate_point(setup_path: str, raw: dict[str, Any], point: SweepPoint) -> PointResult:
    """Run one point (in a worker). Never raises: a failure is returned as the result's error."""
    from ..engine.run import run_system  # imported in the worker
    from ..results.energy import sink_metrics

    result = PointResult(point)
    try:
        system, spec, problems = build_variant(point.variant, raw, Path(setup_path).parent)
        if system is None:
            result.error = "; ".join(problems)
            return result
        dumped = spec.model_dump()
        validated = {k: validated_si(k, get_path(dumped, k)) for k, _ in point.overrides}
        result.parameters = {k: float(v) for k, v in validated.items()
                             if isinstance(v, (int, float)) and not isinstance(v, bool)}
        if point.resonance is not None:
            result.metrics = _least_at_speed(setup_path, raw, point)
            return result
        run = run_system(system, progress=False)
        if not run.complete:
            raise RuntimeError(run.message)
        result.metrics = run.metrics | (sink_metrics(run.energy) if run.energy else {})  # the books' sinks
    except Exception as exc:  # a failed point is reported and kept out of the table
        result.error = f"{type(exc).__name__}: {exc}"
    return result


#: relative tolerance of a resonance search (bounded Brent on the speed)
RESONANCE_XTOL = 1e-8


def _least_at_speed(setup_path: str, raw: dict[str, Any], point: SweepPoint) -> dict[str, float]:
    """The metrics at the constant speed in the point's range where its metric is least, and that speed."""
    from scipy.optimize import minimize_scalar

    from ..engine.run import run_system
    import dataclasses

    from ..drives import ConstantSpeed
    metric, low, high = point.resonance
    found: dict[float, dict[str, float]] = {}
    tree = {**raw, "drive": {"type": "constant-speed", "speed": float((low + high) / 2)}}
    if not tree.get("fmus"):  # a whole number of revolutions, as every sweep point
        tree["simulation"] = {k: v for k, v in (tree.get("simulation") or {}).items() if k not in ("duration", "output_step")}
    built, _, problems = build_variant(point.variant, tree, Path(setup_path).parent)
    if built is None:
        raise RuntimeError("; ".join(problems))

    def objective(speed: float) -> float:
        if built.coupled:  # FMUs are instantiated per run: the whole variant is built again
            system, _, problems = build_variant(point.variant, {**tree, "drive": {"type": "constant-speed",
                                                                                   "speed": float(speed)}},
                                                Path(setup_path).parent)
            if system is None:
                raise RuntimeError("; ".join(problems))
        else:  # the same machine at another constant speed
            system = dataclasses.replace(built, drive=ConstantSpeed(float(speed)))
        run = run_system(system, progress=False)
        if not run.complete or metric not in run.metrics:
            raise RuntimeError(run.message if not run.complete else f"no metric {metric!r}")
        found[float(speed)] = run.metrics
        return run.metrics[metric]

    res = minimize_scalar(objective, bounds=(low, high), method="bounded",
                          options={"xatol": RESONANCE_XTOL * (high - low), "maxiter": 200})
    speed = float(res.x)
    metrics = dict(found.get(speed) or found[min(found, key=lambda v: abs(v - speed))])
    metrics["resonance_speed"] = speed
    metrics["resonance_on_bound"] = float(min(speed - low, high - speed) <= 1e-6 * (high - low))
    return metrics


def _expected_cost(job: tuple[int, dict[str, Any], SweepPoint]) -> float:
    """A point's relative cost for ordering the work: its crank speed when the sweep varies it, else 1."""
    speed = dict(job[2].overrides).get("drive.speed")
    try:
        return abs(float(str(speed).split()[0])) if speed is not None else 1.0
    except ValueError:
        return 1.0


def _evaluate_batch(setup_path: str, jobs: list[tuple[int, dict[str, Any], SweepPoint]]) -> list[tuple[int, PointResult]]:
    with shared_fmus():  # a worker reads and extracts each FMU once (inherited from the parent when forked)
        return [(index, evaluate_point(setup_path, raw, point)) for index, raw, point in jobs]


#: seconds to reach a Dask scheduler, and without any worker before a sweep is given up
CONNECT_TIMEOUT = 5.0
NO_WORKER_TIMEOUT = 60.0
#: the largest grid run without an explicit force (points times variants)
MAX_POINTS = 100_000
#: the most points even with --force: each holds its scenario tree and then its metrics in memory (about
#: 7 kB), so 10^9 points (1:1000:1e-6) would fill any machine's memory before the first ran
MAX_FORCED_POINTS = 2_000_000


def _beyond(limit: int) -> str:
    """What a grid over `limit` points can do: --force, or nothing (every point is held in memory)."""
    return "run without --force" if limit < MAX_FORCED_POINTS else "run at all (each point is held in memory)"


def _die_with_parent() -> None:
    """Worker initializer: on Linux, the kernel ends this worker when the parent process dies."""
    try:
        import ctypes
        import signal
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)  # PR_SET_PDEATHSIG
    except Exception:
        pass


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """End a process pool now: its queued points are cancelled and its workers terminated (SIGTERM, then
    SIGKILL after 5 s), instead of the pool's exit waiting for every point to finish."""
    processes = list((getattr(pool, "_processes", None) or {}).values())  # the executor has no public handle
    pool.shutdown(wait=False, cancel_futures=True)
    for p in processes:
        p.terminate()
    for p in processes:
        p.join(5.0)
        if p.is_alive():
            p.kill()
            p.join(1.0)


#: a Dask worker whose last heartbeat is older than this [s] is taken as gone (killed, its host down)
HEARTBEAT_TIMEOUT = 30.0
#: the longest wait [s] for the result of a finished batch (its worker may die before it is fetched)
GATHER_TIMEOUT = 10.0


@contextmanager
def _quiet_dask_logs():
    """Dask's own log lines about a lost worker (and asyncio's about the fetch it abandons) stay out of the
    output while cosim collects: cosim says what was lost itself, in one line."""
    import logging
    loggers = [logging.getLogger(name) for name in ("distributed", "distributed.client", "asyncio")]
    levels = [lg.level for lg in loggers]
    for lg in loggers:
        lg.setLevel(logging.CRITICAL)
    try:
        yield
    finally:
        for lg, level in zip(loggers, levels):
            lg.setLevel(level)


def _live_workers(client) -> int:
    """The workers of the cluster that have been heard from within HEARTBEAT_TIMEOUT."""
    now = time.time()
    workers = client.scheduler_info().get("workers", {})
    return sum(1 for w in workers.values() if now - float(w.get("last_seen", now)) <= HEARTBEAT_TIMEOUT)


def _collect_dask(client, submitted: dict, collect, lose) -> None:
    """Collect the batches `submitted` ({future: batch}) as they finish. When the cluster has had no live
    worker for NO_WORKER_TIMEOUT seconds (killed, or silent for HEARTBEAT_TIMEOUT: so at most
    NO_WORKER_TIMEOUT + HEARTBEAT_TIMEOUT after the last one died), the batches still out are given up:
    `lose(batch, why)` marks their points failed, and what was finished is kept. A batch whose task
    failed (a worker lost too often) is lost the same way."""
    from dask.distributed import wait
    pending, known, alone_since = set(submitted), None, None
    while pending:
        try:
            done, pending = wait(list(pending), timeout=2.0, return_when="FIRST_COMPLETED")
        except TimeoutError:
            done = set()
        for fut in done:
            try:  # bounded: a result held by a worker that just died is rescheduled, and would be waited for
                result = fut.result(timeout=GATHER_TIMEOUT)
            except TimeoutError:
                pending.add(fut)
                continue
            except Exception as exc:  # KilledWorker and the like: the batch did not run
                lose(submitted[fut], f"lost on the Dask cluster ({type(exc).__name__}: {str(exc)[:200]})")
                continue
            collect(result)
        workers = _live_workers(client)
        if known is not None and workers < known:
            print(f"cosim: warning: the Dask cluster lost {known - workers} worker(s); {workers} left", file=sys.stderr)
        known = workers
        if workers == 0 and pending:
            alone_since = alone_since or time.monotonic()
            if time.monotonic() - alone_since > NO_WORKER_TIMEOUT:
                why = f"not run: the Dask cluster had no live worker for {NO_WORKER_TIMEOUT:g} s"
                lost = 0
                for fut in pending:
                    fut.cancel()
                    lost += lose(submitted[fut], why)
                print(f"cosim: warning: {lost} point(s) {why}; the finished ones are kept", file=sys.stderr)
                return
        else:
            alone_since = None


def check_workers(workers: int | None, force: bool = False) -> int:
    """The number of local worker processes: at least 1, at most the available cores unless forced."""
    cores = available_cores()
    if workers is None:
        return default_workers()
    if workers < 1:
        raise InputError(f"--workers {workers}: expected at least 1")
    if workers > cores and not force:
        raise InputError(f"--workers {workers}: more than the {cores} available cores; give --force to use them anyway")
    return workers


def available_cores() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1))


def default_workers() -> int:
    """The cores this process may use, or fewer when the environment variable COSIM_WORKERS says so
    (a test runner that already runs one process per core sets it to 1)."""
    cores = available_cores()
    wanted = os.environ.get("COSIM_WORKERS", "")
    return min(cores, int(wanted)) if wanted.isdigit() and int(wanted) >= 1 else cores


def run_points(setup: SweepSetup, points: list[SweepPoint], workers: int | None = None,
               scheduler: str | None = None, progress: bool = True,
               on_result: Callable[[PointResult], None] | None = None) -> list[PointResult]:
    """Evaluate `points` in parallel; results come back in the order of `points`.

    workers   -- local worker processes (default: the cores available); 1 runs in this process.
    scheduler -- address of an existing Dask scheduler ("tcp://host:port") to run on instead.
    Points are sent in batches (a few per worker) so that short runs are not dominated by overhead.
    """
    with shared_fmus():
        return _run_points(setup, points, workers, scheduler, progress, on_result)


def _run_points(setup, points, workers, scheduler, progress, on_result) -> list[PointResult]:
    # set-up before the workers fork: the engine imported, the scenario's FMUs read and extracted once
    # (forked workers inherit both; a Dask worker reads its own per batch)
    from ..engine import run  # noqa: F401
    jobs = [(i, setup.variant_raw(p), p) for i, p in enumerate(points)]
    if jobs:
        build_variant(points[0].variant, jobs[0][1], setup.path.parent)
        extract_shared()
    workers = workers or default_workers()
    n_batches = 1 if workers == 1 and scheduler is None else max(1, min(len(jobs), 16 * workers))
    # the likely longest points first, so that the last to finish are short ones and no worker idles
    # at the end: over a fixed duration a faster crank turns more revolutions (results keep the grid order)
    by_cost = sorted(jobs, key=_expected_cost, reverse=True)
    batches = [b for b in (by_cost[i::n_batches] for i in range(n_batches)) if b]
    results: list[PointResult | None] = [None] * len(jobs)
    bar = progress_bar(show=progress, total=len(jobs), desc=f"sweep {setup.path.stem}", unit="point")

    def collect(batch_results: list[tuple[int, PointResult]]) -> None:
        for index, r in batch_results:
            r.point = points[index]
            results[index] = r
            if on_result:
                on_result(r)
        bar.update(len(batch_results))

    def lose(batch, why: str) -> int:
        """Mark the points of a batch that did not run as failed (once); returns how many."""
        lost = [(index, PointResult(point, error=why, lost=True)) for index, _, point in batch
                if results[index] is None]
        collect(lost)
        return len(lost)

    try:
        if scheduler is not None:
            try:
                from dask.distributed import Client
            except ImportError:
                raise InputError("--scheduler needs the dask extra: pip install 'cosim[dask]'") from None
            try:
                _refused_at_once(scheduler)
                client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT}s")
            except (OSError, TimeoutError) as exc:
                raise RunError(f"--scheduler {scheduler}: cannot connect ({exc})") from None
            with client, _quiet_dask_logs():
                submitted = {client.submit(_evaluate_batch, str(setup.path), b, pure=False): b for b in batches}
                _collect_dask(client, submitted, collect, lose)
        elif workers == 1:
            for b in batches:
                collect(_evaluate_batch(str(setup.path), b))
        else:
            # no more processes than batches (a forked pool starts all of them: --workers 1000 --force took 36 s
            # to start 1000 processes for 6 points)
            with ProcessPoolExecutor(max_workers=min(workers, len(batches)), initializer=_die_with_parent) as pool:
                try:
                    for fut in as_completed([pool.submit(_evaluate_batch, str(setup.path), b) for b in batches]):
                        collect(fut.result())
                except BaseException:  # Ctrl-C, SIGTERM (cosim.cli), a failure: no waiting for the other points
                    _stop_pool(pool)
                    raise
    finally:
        bar.close()
    return [r for r in results if r is not None]


def _refused_at_once(address: str) -> None:
    """OSError when a plain-TCP scheduler address refuses the connection (nothing listens there): Dask's
    Client would retry it for its whole connect timeout. Any other outcome is left to the Client."""
    import socket
    match = re.fullmatch(r"(?:tcp://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9.-]+):(\d{1,5})", address)
    if match is None:
        return
    host, port = match.group(1).strip("[]"), int(match.group(2))
    try:
        conn = socket.create_connection((host, port), timeout=CONNECT_TIMEOUT)
    except ConnectionRefusedError:
        raise
    except OSError:
        return  # unreachable or slow: the Client's own timeout decides
    with conn:  # a Dask scheduler sends its handshake at once; a silent peer kept the Client waiting for ever
        try:
            conn.recv(1, socket.MSG_PEEK)
        except socket.timeout:
            raise TimeoutError(f"it accepts connections but sent nothing in {CONNECT_TIMEOUT:g} s, as a Dask "
                               "scheduler does at once (another service on that port?)") from None
        except OSError:
            return


def check_scheduler(address: str) -> None:
    """InputError (exit 2, before any work) unless `address` reads as a Dask scheduler address,
    PROTOCOL://HOST:PORT or HOST:PORT."""
    match = re.fullmatch(r"(?:(tcp|tls|ws|wss|ucx|inproc)://)?(\[[0-9a-fA-F:]+\]|[A-Za-z0-9.-]+):(\d{1,5})", address)
    if match is None or not 0 < int(match[3]) < 65536:
        raise InputError(f"--scheduler {address!r}: expected a Dask scheduler address such as tcp://HOST:PORT "
                         "(e.g. tcp://127.0.0.1:8786)")
