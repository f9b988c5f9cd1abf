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
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        publish(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
