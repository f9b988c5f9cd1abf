"""Opening an SSP package (a zip) or a bare SystemStructure.ssd, safely.

An `.ssp` is extracted into a folder of the caller's (a temporary work folder): every entry is checked
first, and one that would land outside it (an absolute path, a `..` part, a drive letter: zip-slip),
a link, or an archive beyond the bounds below is refused before anything is written. XML is parsed
without a DTD, entities or network (an entity bomb or an external entity is refused, never expanded).
"""

from __future__ import annotations

import stat
import zipfile
from pathlib import Path, PurePosixPath

from ..errors import InputError

#: bounds of an SSP archive: entries, bytes of one entry and of all, and the expansion of one entry
MAX_ENTRIES = 10_000
MAX_ENTRY_BYTES = 2 * 2 ** 30
MAX_TOTAL_BYTES = 4 * 2 ** 30
MAX_RATIO = 200
#: an XML file of an SSP (SSD, SSV) larger than this is refused before it is read
MAX_XML_BYTES = 20_000_000


class SspError(InputError):
    """An SSP file cannot be read or honoured; the message names the file and the element (exit 2)."""


def _entry_problem(info: zipfile.ZipInfo) -> str | None:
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


def extract_ssp(path: Path, folder: Path) -> Path:
    """Extract the SSP archive `path` into `folder` (checked entry by entry first); returns the folder."""
    try:
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as exc:
        raise SspError(f"{path}: not an SSP archive (zip): {exc}") from None
    with archive:
        entries = archive.infolist()
        if len(entries) > MAX_ENTRIES:
            raise SspError(f"{path}: {len(entries)} archive entries (at most {MAX_ENTRIES})")
        total = sum(e.file_size for e in entries)
        if total > MAX_TOTAL_BYTES:
            raise SspError(f"{path}: the archive expands to {total} bytes (at most {MAX_TOTAL_BYTES})")
        for e in entries:
            problem = _entry_problem(e)
            if problem:
                raise SspError(f"{path}: archive entry {e.filename!r} {problem}; refused, nothing extracted")
        root = folder.resolve()
        for e in entries:
            target = (root / e.filename.replace("\\", "/")).resolve()
            if root not in target.parents and target != root:
                raise SspError(f"{path}: archive entry {e.filename!r} would be written outside the archive's "
                               "folder (zip-slip); refused")
        archive.extractall(root)
    if not (folder / "SystemStructure.ssd").is_file():
        raise SspError(f"{path}: no SystemStructure.ssd at the top of the archive (SSP 1.0, 7.1)")
    return folder


def parse_xml(path: Path, what: str):
    """An XML file of an SSP as an lxml tree: no DTD, no entities, no network; SspError naming `what`
    (the file as the user knows it) when it is too large, not well formed or declares a DTD."""
    from lxml import etree
    if not path.is_file():
        raise SspError(f"{what}: file not found")
    if path.stat().st_size > MAX_XML_BYTES:
        raise SspError(f"{what}: {path.stat().st_size} bytes; an SSP's XML file is at most {MAX_XML_BYTES} bytes")
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False, dtd_validation=False,
                             huge_tree=False, remove_comments=True)
    try:  # from the bytes: an encoding error is then a syntax error too (lxml's parse of a file raises OSError)
        tree = etree.fromstring(path.read_bytes(), parser).getroottree()
    except etree.XMLSyntaxError as exc:
        raise SspError(f"{what}: not well-formed XML: {exc.msg}") from None
    if tree.docinfo.internalDTD is not None or tree.docinfo.doctype:
        raise SspError(f"{what}: declares a DTD (<!DOCTYPE ...>); an SSP file has none, and its entities are "
                       "never expanded (an entity bomb or an external entity)")
    return tree
