"""A small on-disk cache of values that a slow library computes the same way every time.

Two uses: the affine SI conversion of each unit string a scenario writes (pint's import and registry
cost about 0.3 s at every start; a cached unit needs neither), and CoolProp's air properties and cp(T)
fit (its import costs 2.5 s and 70 MiB for a few constants). Each cache is one JSON file named by its
use and the library's install (`library_version`), under $COSIM_CACHE_DIR, else $XDG_CACHE_HOME/cosim, else ~/.cache/cosim.
A missing, unreadable or foreign file is an empty cache, a folder that cannot be written is no cache:
the value is computed again, never guessed. Files are replaced atomically and hold at most
`MAX_ENTRIES` values, so a cache can neither be half-written nor grow without bound; and at most
`MAX_FILES_PER_USE` files of one use are kept (another install of the library is another file: the
least recently written are removed when a new one is made), so the folder does not grow either.
"""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
from importlib.util import find_spec
from pathlib import Path
from typing import Any

#: the most values one cache file keeps (beyond this, new values are computed but not stored)
MAX_ENTRIES = 5000
#: a cache file larger than this is ignored
MAX_BYTES = 2_000_000
#: the most cache files of one use (one per library install) kept in the folder
MAX_FILES_PER_USE = 4


def cache_dir() -> Path:
    base = os.environ.get("COSIM_CACHE_DIR")
    if base:
        return Path(base)
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache") / "cosim"


def prune(folder: Path, keep: int, matches, spare: Path | None = None) -> None:
    """Remove all but the `keep` most recently modified entries (files or folders) of `folder` whose
    name `matches` (a predicate), never `spare`; best effort (an entry another process removes or holds
    is left to it)."""
    import shutil
    try:
        entries = [e for e in os.scandir(folder) if matches(e.name) and Path(e.path) != spare]
        entries.sort(key=lambda e: e.stat(follow_symlinks=False).st_mtime_ns, reverse=True)
    except OSError:
        return
    for entry in entries[max(keep - (spare is not None), 0):]:
        try:
            if entry.is_dir(follow_symlinks=False):
                shutil.rmtree(entry.path, ignore_errors=True)
            else:
                os.unlink(entry.path)
        except OSError:
            pass


def library_version(module: str) -> str:
    """A tag of the installed library `module`, without importing it (importlib.metadata alone costs
    50 ms): its name and a digest of where its package file is and when and how large it was written,
    so that another install or version is another cache. "none" when it is not installed."""
    try:
        spec = find_spec(module)
        stat = os.stat(spec.origin)
    except (ImportError, AttributeError, TypeError, ValueError, OSError):
        return f"{module}-none"
    tag = f"{spec.origin}|{stat.st_mtime_ns}|{stat.st_size}".encode()
    return f"{module}-{hashlib.sha256(tag).hexdigest()[:12]}"


class DiskCache:
    """JSON values by string key, in `<cache_dir>/<name>-<version>.json`."""

    def __init__(self, name: str, version: str):
        self.name = name
        self.path = cache_dir() / f"{name}-{version}.json"
        self._data: dict[str, Any] | None = None

    def _load(self) -> dict[str, Any]:
        if self._data is None:
            self._data = {}
            try:
                if self.path.stat().st_size <= MAX_BYTES:
                    data = json.loads(self.path.read_text(encoding="utf-8"))
                    if isinstance(data, dict):
                        self._data = data
            except (OSError, ValueError):
                pass
        return self._data

    def get(self, key: str) -> Any:
        """The stored value, or None."""
        return self._load().get(key)

    def put(self, key: str, value: Any) -> None:
        """Store a value (best effort: a cache that cannot be written is left alone)."""
        data = self._load()
        if key in data or len(data) >= MAX_ENTRIES:
            return
        data[key] = value
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            new = not self.path.exists()
            fd, tmp = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.stem}.", suffix=".tmp")
            with os.fdopen(fd, "w", encoding="utf-8") as f:
                json.dump(data, f)
            os.replace(tmp, self.path)
            if new:  # another install's files of this use: the oldest beyond the bound go
                prefix = f"{self.name}-"
                prune(self.path.parent, MAX_FILES_PER_USE,
                      lambda n: n.startswith(prefix) and n.endswith(".json"), spare=self.path)
        except OSError:
            try:
                os.unlink(tmp)
            except (OSError, UnboundLocalError):
                pass
