"""Run folders: write DIR/timeseries.csv and DIR/summary.json atomically, and read them back.

Each file is written to a temporary file in DIR and moved into place with os.replace, so a
reader never sees a half-written file; summary.json is written last and records the time series'
SHA-256, so a mix is noticed. Nothing in DIR that cosim did not write is moved, replaced or
deleted, and a symlink DIR is followed, never replaced. One cosim at a time writes into a folder
(`exclusive`, a kernel lock held from before the run until the files are in place).
"""

from __future__ import annotations

import errno
import errno
import hashlib
import json
import os
import re
import platform
import tempfile
from contextlib import ExitStack, contextmanager
from datetime import datetime, timezone
from pathlib import Path
from typing import Iterable

import numpy as np

from ..atomic import atomic_write_text, publish  # noqa: F401 (re-exported: the writers of results)
from ..version import __version__
from ..errors import InputError, ResultsError
from ..mechanism.registry import JOINT_DESCRIPTIONS
from .inputs import refuse_overwriting_inputs  # noqa: F401 (the one guard; re-exported)
from .run import Run
from .timeseries import CSV_DIGITS, timeseries_csv_blocks


@contextmanager
def staged_files(out: Path, names: tuple[str, ...], others: bool = False):
    """A staging folder inside `out` to write a set of result files into; when the block ends without
    an error, each of `names` written there replaces its namesake in `out` (names[0], the record,
    last), and one not written is removed from `out`, so no file of an earlier result stays beside the
    new ones; with `others`, every other file written there (a report's figures) is moved in too, before
    the names. On an error or an interrupt `out` is left as it was. The staging folder is removed either
    way (one a killed process left is removed by the next write, `_clean_stale`)."""
    import shutil
    out.mkdir(parents=True, exist_ok=True)
    _clean_stale(out)
    stage = Path(tempfile.mkdtemp(prefix=f".stage.cosim-{os.getpid()}-", suffix=".tmp", dir=out))
    try:
        try:
            yield stage
        except OSError as exc:  # a full disk names the result file, not the staging folder
            if exc.filename is None or Path(exc.filename).parent != stage:
                raise
            raise OSError(exc.errno, exc.strerror, str(out / Path(exc.filename).name)) from None
        for extra in sorted(stage.iterdir()) if others else []:
            if extra.name not in names and extra.is_file() and not extra.is_symlink():
                extra.replace(out / extra.name)
        for name in names[1:] + names[:1]:
            if (stage / name).exists():
                (stage / name).replace(out / name)
            elif (out / name).exists():
                (out / name).unlink()
    finally:
        shutil.rmtree(stage, ignore_errors=True)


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
        "scenario_file": str(scenario.package or scenario.path),
        "scenario_sha256": scenario.sha256,
        "reproduces": spec.reproduces,
        "description": spec.description,
        "drive": spec.drive.type,
        "published": {v: {m: p.model_dump() for m, p in values.items()} for v, values in (spec.published or {}).items()},
        "published_tolerance": spec.published_tolerance,
        "mechanism": kind,
        "units": "SI (N, N*m, J, W, rad/s, m)",
        "joints": (JOINT_DESCRIPTIONS[kind] if kind in JOINT_DESCRIPTIONS else
                   {name: JOINT_DESCRIPTIONS[u.type] for name, u in spec.mechanism.units.items()}),
        "variants": {
            r.name: {"metrics": r.metrics, "window": r.window.as_dict(), **_packaged(scenario, r.info),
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


def _packaged(scenario, info: dict) -> dict:
    """A run's info with the FMU paths of a scenario read from an SSP package (cosim export-ssp) named inside
    that package (`PACKAGE.ssp:resources/NAME.fmu`), not inside its temporary extraction, gone after the run."""
    if scenario.package is None or "fmus" not in info:
        return info
    folder = Path(scenario.path).parent.resolve()
    fmus = {}
    for name, entry in info["fmus"].items():
        path = Path(entry["path"]).resolve()
        inside = path.is_relative_to(folder)
        fmus[name] = {**entry, "path": f"{scenario.package}:{path.relative_to(folder).as_posix()}" if inside
                      else entry["path"]}
    return {**info, "fmus": fmus}


def safe_file_name(name: str) -> str:
    """A name (read from a scenario or a results file, never trusted) as one safe file-name component:
    letters and digits of any script (NFC), '_', '.', '+', '-'; anything else becomes '_'."""
    import unicodedata
    cleaned = re.sub(r"[^\w.+-]", "_", unicodedata.normalize("NFC", str(name)))[:100].lstrip(".")
    return cleaned or "unnamed"


def check_out_dir(out_dir: Path, what: str = "--out") -> Path:
    """Refuse an output folder that cannot be written, before any work starts (InputError, exit 2):
    an existing file, a path below a file, or a folder whose nearest existing ancestor is read-only."""
    out_dir = Path(out_dir)
    try:  # a loop of links or too long a name: one line, before any work
        os.stat(out_dir)
    except OSError as exc:
        if exc.errno in (errno.ELOOP, errno.ENAMETOOLONG):
            raise InputError(f"{what} {out_dir}: {exc.strerror}") from None
    if out_dir.exists() and not out_dir.is_dir():
        raise InputError(f"{what} {out_dir}: exists and is not a folder")
    if os.path.realpath(out_dir) == os.path.realpath(os.sep):
        raise InputError(f"{what} {out_dir}: the file system's root; give a folder of the results' own")
    ancestor = out_dir
    while not ancestor.exists():
        if ancestor.parent == ancestor:
            break
        ancestor = ancestor.parent
    if ancestor.exists() and not ancestor.is_dir():
        raise InputError(f"{what} {out_dir}: {ancestor} is a file, so the folder cannot be made")
    target = out_dir if out_dir.exists() else ancestor  # (a read-only parent of an existing folder is fine:
    if not os.access(target, os.W_OK | os.X_OK):      # `exclusive` then keeps its lock inside the folder)
        raise InputError(f"{what} {out_dir}: not writable")
    try:  # access() says yes to root everywhere, and /proc or a read-only mount still refuse: try it
        fd, probe = tempfile.mkstemp(prefix=".cosim-probe-", dir=target)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"{what} {out_dir}: cannot be written ({exc.strerror or exc})") from None
    return out_dir


def _clean_stale(folder: Path) -> None:
    """Remove cosim's own temporaries in `folder` (files, and staging folders of `staged_files`) left by
    killed runs: named .NAME.cosim-PID-....tmp, whose process PID is gone."""
    import shutil
    for stale in folder.glob(".*.cosim-*.tmp"):
        pid = stale.name.rsplit(".cosim-", 1)[1].split("-")[0]
        if pid.isdigit() and _alive(int(pid)):
            continue
        if stale.is_symlink():
            continue
        if stale.is_file():
            stale.unlink(missing_ok=True)
        elif stale.is_dir() and stale.name.startswith(".stage.cosim-"):
            shutil.rmtree(stale, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def results_folder(out_dir: Path) -> Path:
    """The folder results go into: `out_dir`, or the folder a symlink `out_dir` points to (the link itself is
    left as it is: cosim writes inside the folder, never replaces it)."""
    return Path(os.path.realpath(out_dir))


#: errors of a lock file that cannot be made beside the folder (its parent is read-only): made inside instead
_NOT_HERE = (errno.EACCES, errno.EPERM, errno.EROFS)


def _open_lock(folder: Path, out_dir: Path) -> int:
    """The lock file's descriptor: `.NAME.cosim-lock` beside the folder, or `.cosim-lock` inside it when the
    parent cannot be written (the folder itself can: check_out_dir). A lock path that is a symlink is never
    followed. InputError (exit 2) naming the lock file when neither can be made."""
    flags = os.O_CREAT | os.O_RDWR | getattr(os, "O_NOFOLLOW", 0)
    lock = folder.parent / f".{folder.name}.cosim-lock"
    try:
        folder.parent.mkdir(parents=True, exist_ok=True)
        return os.open(lock, flags, 0o644)
    except OSError as exc:
        if exc.errno not in _NOT_HERE or not folder.is_dir() or os.path.lexists(lock):
            raise _lock_error(out_dir, lock, exc) from None  # (another user's lock file: never a second lock)
    lock = folder / ".cosim-lock"
    try:
        return os.open(lock, flags, 0o644)
    except OSError as exc:
        raise _lock_error(out_dir, lock, exc) from None


def _lock_error(out_dir: Path, lock: Path, exc: OSError) -> InputError:
    why = ("is a symbolic link, which cosim does not follow; remove it" if exc.errno == errno.ELOOP else
           f"cannot be made or opened ({exc.strerror or exc})")
    return InputError(f"{out_dir}: the lock file {lock} {why}; or choose another --out")


@contextmanager
def exclusive(out_dir: Path):
    """Hold the output folder for this process, from before the run until its files are in place: a second
    cosim writing there (another scenario, another process) is refused with one line naming the holder.
    The lock is the kernel's (fcntl.flock on a lock file beside the folder, or inside it when the parent is
    read-only): it is released when the process ends, however it ends, so no stale lock is ever taken over
    by guesswork. A file system that cannot lock (some network mounts) is refused (InputError, exit 2)
    rather than written without the lock."""
    import fcntl
    folder = results_folder(out_dir)
    fd = _open_lock(folder, out_dir)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 32, 0).decode(errors="replace").strip() or "unknown"
            raise InputError(f"{out_dir}: another cosim (process {holder}) is writing there; wait for it or "
                             "choose another --out") from None
        except OSError as exc:
            raise InputError(f"{out_dir}: its file system cannot lock a file ({exc.strerror or exc}); cosim locks an "
                             "output folder so that two commands never write it at once: choose an --out on a "
                             "local disk") from None
        os.ftruncate(fd, 0)
        os.pwrite(fd, str(os.getpid()).encode(), 0)
        yield out_dir
    finally:
        os.close(fd)  # releases the lock


#: the files a run folder holds; nothing else in the folder is touched
RUN_FILES = ("timeseries.csv", "summary.json")


def timeseries_path(folder: Path) -> Path:
    """A run folder's time series: timeseries.csv, or timeseries.csv.gz (a compressed `cosim reproduce`);
    the first that exists, else the plain name."""
    folder = Path(folder)
    for name in ("timeseries.csv", "timeseries.csv.gz"):
        if (folder / name).is_file():
            return folder / name
    return folder / "timeseries.csv"


def open_timeseries(folder: Path, binary: bool = False):
    """The run folder's time series as a text (or, with `binary`, bytes) file, whether compressed or not."""
    import gzip
    path = timeseries_path(folder)
    if binary:
        return gzip.open(path, "rb") if path.suffix == ".gz" else open(path, "rb")
    return gzip.open(path, "rt", newline="") if path.suffix == ".gz" else open(path, newline="")


def write_results(out_dir: Path, summary: dict, results: list[Run], compress: bool = False,
                  digits: int | None = CSV_DIGITS) -> None:
    """Write timeseries.csv and summary.json into `out_dir` (a symlink is followed, never replaced);
    the series' values to `digits` significant digits (None: exactly; summary.json says which).

    Both files are written in full to temporaries inside the folder and fsynced, then moved into place
    with os.replace, timeseries.csv first and summary.json last: a failed or interrupted run leaves the
    previous results as they were, and nothing else in the folder (the user's notes, figures) is moved,
    replaced or deleted. summary.json records the time series' SHA-256, so the one instant between the
    two renames (a crash there) is noticed: `read_run` refuses a time series its summary does not match."""
    folder = results_folder(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    _clean_stale(folder)
    tag = f"cosim-{os.getpid()}-{os.urandom(4).hex()}.tmp"
    series_name = "timeseries.csv.gz" if compress else "timeseries.csv"
    series_tmp, summary_tmp = folder / f".{series_name}.{tag}", folder / f".summary.json.{tag}"
    try:
        digest = hashlib.sha256()  # of the CSV text, whether it is stored compressed or not
        with open(series_tmp, "xb") as fh, ExitStack() as stack:
            sink = fh
            if compress:  # gzip level 1, no name or time in the header: fast, and the same bytes every run
                import gzip
                sink = stack.enter_context(gzip.GzipFile(filename="", mode="wb", fileobj=fh, compresslevel=1,
                                                         mtime=0))
            for block in timeseries_csv_blocks(results, digits):
                digest.update(block)
                sink.write(block)
            stack.close()  # the gzip trailer, before the file is synced
            fh.flush()
            os.fsync(fh.fileno())
        summary = {**summary, "timeseries_digits": digits if digits is not None else "exact",
                   "timeseries_sha256": digest.hexdigest()}
        with open(summary_tmp, "x") as fh:
            fh.write(json.dumps(summary, indent=2, allow_nan=False) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(series_tmp, folder / series_name)
        os.replace(summary_tmp, folder / "summary.json")
        stale = folder / ("timeseries.csv" if compress else "timeseries.csv.gz")
        if stale.is_file() and not stale.is_symlink():  # cosim's own earlier form of the same file
            stale.unlink()
        _fsync_folder(folder)
    except BaseException:
        series_tmp.unlink(missing_ok=True)
        summary_tmp.unlink(missing_ok=True)
        raise


def _fsync_folder(folder: Path) -> None:
    """Make the renames in `folder` durable (a no-op where folders cannot be opened)."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def _summary_problem(summary: dict) -> str | None:
    """The first key of a summary.json whose value is not of the kind `summary_dict` writes, or None."""
    import math
    if not isinstance(summary["scenario"], str):
        return f"scenario: expected a name, got {summary['scenario']!r}"
    for name, variant in summary["variants"].items():
        if not isinstance(variant, dict) or not isinstance(variant.get("metrics", {}), dict) or not isinstance(
                variant.get("window", {}), dict):
            return f"variants.{name}: expected a mapping with metrics and window mappings"
        for metric, value in variant.get("metrics", {}).items():
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                return f"variants.{name}.metrics.{metric}: expected a finite number, got {value!r}"
    return None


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
    problem = _summary_problem(summary)
    if problem:  # a hand-edited summary: one line naming the key, not an internal error in the report
        raise ResultsError(f"{summary_path}: {problem}")
    series = timeseries_path(folder)
    if not series.is_file():
        raise ResultsError(f"{folder}: no timeseries.csv beside summary.json")
    recorded = summary.get("timeseries_sha256")
    if recorded is not None:
        h = hashlib.sha256()
        try:
            with open_timeseries(folder, binary=True) as fh:
                for block in iter(lambda: fh.read(1 << 20), b""):
                    h.update(block)
        except (OSError, EOFError) as exc:
            raise ResultsError(f"{series}: not readable ({exc})") from None
        if h.hexdigest() != recorded:
            raise ResultsError(f"{series}: does not match the summary beside it (truncated or changed after the run)")
    return {"folder": folder, "summary": summary}
