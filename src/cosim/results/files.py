"""Run folders: write DIR/timeseries.csv and DIR/summary.json atomically, and read them back.

Each file is written to a temporary file in DIR and moved into place with os.replace, so a
reader never sees a half-written file; summary.json is written last and says "complete", so
a run that fails leaves no summary that looks finished.
"""

from __future__ import annotations

import io
import json
import os
import platform
import tempfile
from datetime import datetime, timezone
from pathlib import Path
from typing import Iterable

import numpy as np

from ..version import __version__
from ..errors import ResultsError
from ..mechanism.registry import JOINT_DESCRIPTIONS
from .run import Run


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


def timeseries_csv(results: Iterable[Run]) -> str:
    """All variants in one long-format CSV: a `variant` column, then SI-unit columns."""
    results = list(results)
    columns = list(results[0].series)
    for r in results[1:]:
        columns += [c for c in r.series if c not in columns]
    out = io.StringIO()
    out.write("variant," + ",".join(columns) + "\n")
    for r in results:
        n = len(r.series["time"])
        data = np.column_stack([r.series.get(c, np.full(n, np.nan)) for c in columns])
        body = io.StringIO()
        np.savetxt(body, data, fmt="%.10g", delimiter=",")
        out.write("".join(f"{r.name},{line}\n" for line in body.getvalue().splitlines()))
    return out.getvalue()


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


def write_results(out_dir: Path, summary: dict, results: list[Run]) -> None:
    """Write timeseries.csv then summary.json (the completion marker) into `out_dir`."""
    out_dir = Path(out_dir)
    # an old summary must not vouch for the new time series while it is being replaced
    (out_dir / "summary.json").unlink(missing_ok=True)
    atomic_write_text(out_dir / "timeseries.csv", timeseries_csv(results))
    atomic_write_text(out_dir / "summary.json", json.dumps(summary, indent=2, allow_nan=False) + "\n")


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
    if not (folder / "timeseries.csv").is_file():
        raise ResultsError(f"{folder}: no timeseries.csv beside summary.json")
    return {"folder": folder, "summary": summary}
