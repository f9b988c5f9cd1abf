"""Files that appear complete or not at all: written to a temporary file beside the target, then moved
onto it in one step (os.replace), with the permissions the user's umask gives any new file."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


def publish(tmp: str | Path, path: Path) -> None:
    """Move the finished temporary file `tmp` onto `path` in one step, with the permissions a file
    created there would have (mkstemp makes it private, 0600; the user's umask decides, as for any
    other file the user writes)."""
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    os.replace(tmp, path)


def atomic_write_text(path: Path, text: str) -> None:
    """Write `text` to `path` so that `path` is either the old file or the complete new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=temporary_prefix(path), suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        publish(tmp, path)
    except OSError as exc:  # a full disk, a file-size limit: the error names the file, not only the cause
        Path(tmp).unlink(missing_ok=True)
        raise OSError(exc.errno, exc.strerror or str(exc), str(path)) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def temporary_prefix(path: Path) -> str:
    """The name start of a temporary file beside `path`: .NAME.cosim-PID-, so that one a killed process left
    is known as cosim's own and removed by the next write there (results.files._clean_stale)."""
    return f".{Path(path).name}.cosim-{os.getpid()}-"
