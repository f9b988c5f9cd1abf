"""Run folders: write DIR/timeseries.csv and DIR/summary.json atomically, and read them back.

Each file is written to a temporary file in DIR and moved into place with os.replace, so a
reader never sees a half-written file; summary.json is written last and says "complete", so
a run that fails leaves no summary that looks finished.
"""

from __future__ import annotations

import glob
import hashlib
import json
import os
import re
import shutil
import platform
import tempfile
from contextlib import contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Iterable

import numpy as np

from ..version import __version__
from ..errors import InputError, ResultsError
from ..mechanism.registry import JOINT_DESCRIPTIONS
from .run import Run
from .timeseries import timeseries_csv_blocks


def atomic_write_text(path: Path, text: str) -> None:
    """Write `text` to `path` so that `path` is either the old file or the complete new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def summary_dict(scenario, results: Iterable[Run], wall_time: float) -> dict:
    """summary.json of a parsed scenario's runs: metrics per variant, what the scenario reproduces
    and publishes (so a report needs nothing but the run folder), and provenance."""
    results = list(results)
    complete = all(r.complete for r in results)
    spec = scenario.spec
    kind = spec.mechanism.type
    return {
        "scenario": scenario.name,
        "status": "complete" if complete else "incomplete",
        "scenario_file": str(scenario.path),
        "scenario_sha256": scenario.sha256,
        "reproduces": spec.reproduces,
        "description": spec.description,
        "drive": spec.drive.type,
        "published": {v: {m: p.model_dump() for m, p in values.items()} for v, values in (spec.published or {}).items()},
        "published_tolerance": spec.published_tolerance,
        "mechanism": kind,
        "units": "SI (N, N*m, J, W, rad/s, m)",
        "joints": JOINT_DESCRIPTIONS[kind],
        "variants": {
            r.name: {"metrics": r.metrics, "window": r.window.as_dict(), **r.info,
                     **({} if r.complete else {"status": "incomplete", "error": r.error,
                                               "reached_time": float(r.series["time"][-1])})}
            for r in results
        },
        "provenance": {
            "cosim_version": __version__, "python": platform.python_version(),
            "numpy": np.__version__, "run_at": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "wall_time_s": round(wall_time, 3),
        },
    }


def safe_file_name(name: str) -> str:
    """A name (read from a scenario or a results file, never trusted) as one safe file-name component."""
    cleaned = re.sub(r"[^A-Za-z0-9_.+-]", "_", str(name))[:100].lstrip(".")
    return cleaned or "unnamed"


def check_out_dir(out_dir: Path, what: str = "--out") -> Path:
    """Refuse an output folder that cannot be written, before any work starts (InputError, exit 2):
    an existing file, a path below a file, or a folder whose nearest existing ancestor is read-only."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"{what} {out_dir}: exists and is not a folder")
    ancestor = out_dir
    while not ancestor.exists():
        if ancestor.parent == ancestor:
            break
        ancestor = ancestor.parent
    if ancestor.exists() and not ancestor.is_dir():
        raise InputError(f"{what} {out_dir}: {ancestor} is a file, so the folder cannot be made")
    target = out_dir if out_dir.exists() else ancestor
    writable_parent = out_dir.parent if out_dir.exists() else ancestor
    if not os.access(target, os.W_OK | os.X_OK) or not os.access(writable_parent, os.W_OK | os.X_OK):
        raise InputError(f"{what} {out_dir}: not writable")
    return out_dir


def _clean_stale(out_dir: Path) -> None:
    """Remove temporaries of earlier runs into `out_dir` that were interrupted (their process is gone)."""
    for stale in out_dir.parent.glob(f".{glob.escape(out_dir.name)}.*.tmp"):
        pid = stale.name.rsplit(".", 2)[-2].split("-")[0]
        if pid.isdigit() and _alive(int(pid)):
            continue
        shutil.rmtree(stale, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


@contextmanager
def exclusive(out_dir: Path):
    """Hold the output folder for this process: a second cosim writing there is refused with a clear
    message (a lock file beside the folder; one left by a process that is gone is taken over)."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    lock = out_dir.parent / f".{out_dir.name}.lock"
    for _ in range(2):
        try:
            fd = os.open(lock, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                pid = int(lock.read_text().strip() or 0)
            except (OSError, ValueError):
                pid = 0
            if pid and _alive(pid):
                raise InputError(f"{out_dir}: another cosim (process {pid}) is writing there; wait for it or "
                                 "choose another --out") from None
            lock.unlink(missing_ok=True)  # left by a process that is gone
            continue
        with os.fdopen(fd, "w") as fh:
            fh.write(str(os.getpid()))
        break
    try:
        yield out_dir
    finally:
        lock.unlink(missing_ok=True)


def write_results(out_dir: Path, summary: dict, results: list[Run]) -> None:
    """Write timeseries.csv and summary.json into `out_dir`, all together or not at all.

    Both files are written into a temporary sibling folder, which then replaces `out_dir`: a reader
    (or a crash, Ctrl-C, a full disk) sees the old results or the new ones, never a mix, and a failed
    rerun leaves the previous results in place. summary.json records the time series' SHA-256, so a
    truncated or edited timeseries.csv is noticed when it is read back."""
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    _clean_stale(out_dir)
    tmp = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.{os.getpid()}-", suffix=".tmp", dir=out_dir.parent))
    try:
        digest = hashlib.sha256()
        with open(tmp / "timeseries.csv", "wb") as fh:
            for block in timeseries_csv_blocks(results):
                digest.update(block)
                fh.write(block)
            fh.flush()
            os.fsync(fh.fileno())
        summary = {**summary, "timeseries_sha256": digest.hexdigest()}
        with open(tmp / "summary.json", "w") as fh:
            fh.write(json.dumps(summary, indent=2, allow_nan=False) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        _swap_in(tmp, out_dir)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise


def _swap_in(tmp: Path, out_dir: Path) -> None:
    """Replace `out_dir` by the folder `tmp`, keeping any other files the old folder had (figures)."""
    if out_dir.is_dir():
        for item in out_dir.iterdir():
            if item.name not in ("timeseries.csv", "summary.json") and not (tmp / item.name).exists():
                os.replace(item, tmp / item.name)
        old = out_dir.with_name(f".{out_dir.name}.{os.getpid()}-old.tmp")
        os.replace(out_dir, old)
        os.replace(tmp, out_dir)
        shutil.rmtree(old, ignore_errors=True)
    else:
        os.replace(tmp, out_dir)


def read_run(folder: Path) -> dict:
    """A run folder written by `write_results`: {"folder", "summary"}; ResultsError if it is not one."""
    folder = Path(folder)
    summary_path = folder / "summary.json"
    if not summary_path.is_file():
        raise ResultsError(f"{folder}: no summary.json (not a cosim run folder, or the run did not finish)")
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ResultsError(f"{summary_path}: not a readable summary ({exc})") from None
    if not isinstance(summary, dict) or not isinstance(summary.get("variants"), dict) or "scenario" not in summary:
        raise ResultsError(f"{summary_path}: not a cosim summary (no scenario or variants)")
    series = folder / "timeseries.csv"
    if not series.is_file():
        raise ResultsError(f"{folder}: no timeseries.csv beside summary.json")
    recorded = summary.get("timeseries_sha256")
    if recorded is not None:
        h = hashlib.sha256()
        with open(series, "rb") as fh:
            for block in iter(lambda: fh.read(1 << 20), b""):
                h.update(block)
        if h.hexdigest() != recorded:
            raise ResultsError(f"{series}: does not match the summary beside it (truncated or changed after the run)")
    return {"folder": folder, "summary": summary}
