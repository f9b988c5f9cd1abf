"""A zip archive (an SSP package, an FMU) checked entry by entry before anything is extracted.

Refused: an entry that would land outside the folder (an absolute path, a `..` part, a drive letter:
zip-slip), a symbolic link (an entry whose Unix mode says so), a name that is a file and also a folder
of another entry (a file named like a folder the archive writes through), more than MAX_ENTRIES
entries, an entry beyond MAX_ENTRY_BYTES, an archive beyond MAX_TOTAL_BYTES, and an entry that expands
more than MAX_RATIO-fold (a zip bomb). The callers turn a problem into their own error naming the
archive as the user knows it and the entry.
"""

from __future__ import annotations

import stat
import zipfile
from pathlib import Path, PurePosixPath

#: bounds of an archive: entries, bytes of one entry and of all, and the expansion of one entry
MAX_ENTRIES = 10_000
MAX_ENTRY_BYTES = 2 * 2 ** 30
MAX_TOTAL_BYTES = 4 * 2 ** 30
MAX_RATIO = 200


def entry_problem(info: zipfile.ZipInfo) -> str | None:
    """What is wrong with one entry on its own (see the module), or None."""
    name = info.filename
    path = PurePosixPath(name.replace("\\", "/"))
    if name.startswith(("/", "\\")) or (len(name) > 1 and name[1] == ":") or ".." in path.parts:
        return "would be written outside the archive's folder (zip-slip)"
    mode = info.external_attr >> 16
    if stat.S_ISLNK(mode):
        return "is a symbolic link"
    if info.file_size > MAX_ENTRY_BYTES:
        return f"holds {info.file_size} bytes (at most {MAX_ENTRY_BYTES})"
    if info.compress_size and info.file_size > 100 * 2 ** 20 and info.file_size / info.compress_size > MAX_RATIO:
        return f"expands {info.file_size / info.compress_size:.0f}-fold (a zip bomb)"
    return None


def archive_problem(archive: zipfile.ZipFile) -> str | None:
    """The first problem of the whole archive, as "entry 'NAME' ..." or a sentence; None when it can be
    extracted: every entry checked, and no file entry that another entry writes through as a folder."""
    entries = archive.infolist()
    if len(entries) > MAX_ENTRIES:
        return f"{len(entries)} archive entries (at most {MAX_ENTRIES})"
    total = sum(e.file_size for e in entries)
    if total > MAX_TOTAL_BYTES:
        return f"the archive expands to {total} bytes (at most {MAX_TOTAL_BYTES})"
    files: dict[str, str] = {}
    folders: dict[str, str] = {}
    for e in entries:
        problem = entry_problem(e)
        if problem:
            return f"archive entry {e.filename!r} {problem}"
        parts = PurePosixPath(e.filename.replace("\\", "/")).parts
        for i in range(1, len(parts)):
            folders.setdefault("/".join(parts[:i]), e.filename)
        if not e.is_dir() and parts:
            files.setdefault("/".join(parts), e.filename)
    for name, entry in files.items():
        if name in folders:
            return (f"archive entry {entry!r} is a file, and entry {folders[name]!r} is written through it as a "
                    "folder (a name that runs through another entry)")
    return None


def extract(archive: zipfile.ZipFile, folder: Path) -> str | None:
    """Extract the checked archive into the empty `folder`; the problem (archive_problem, or an entry that
    would resolve outside the folder) instead, with nothing extracted."""
    problem = archive_problem(archive)
    if problem:
        return problem
    root = folder.resolve()
    for e in archive.infolist():
        target = (root / e.filename.replace("\\", "/")).resolve()
        if root not in target.parents and target != root:
            return f"archive entry {e.filename!r} would be written outside the archive's folder (zip-slip)"
    archive.extractall(root)
    return None
