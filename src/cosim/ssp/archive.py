"""Opening an SSP package (a zip) or a bare SystemStructure.ssd, safely.

An `.ssp` is extracted into a folder of the caller's (a temporary work folder): every entry is checked
first (cosim.safezip), and one that would land outside it (an absolute path, a `..` part, a drive
letter: zip-slip), a link, a name that runs through another entry, or an archive beyond safezip's bounds
is refused before anything is written. XML is parsed without a DTD, entities or network (an entity
bomb or an external entity is refused, never expanded).
"""

from __future__ import annotations

import zipfile
from pathlib import Path

from ..errors import InputError
from ..safezip import extract

#: an XML file of an SSP (SSD, SSV) larger than this is refused before it is read
MAX_XML_BYTES = 20_000_000


class SspError(InputError):
    """An SSP file cannot be read or honoured; the message names the file and the element (exit 2)."""


def extract_ssp(path: Path, folder: Path) -> Path:
    """Extract the SSP archive `path` into `folder` (checked entry by entry first, cosim.safezip);
    returns the folder."""
    try:
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as exc:
        raise SspError(f"{path}: not an SSP archive (zip): {exc}") from None
    with archive:
        problem = extract(archive, folder)
    if problem:
        raise SspError(f"{path}: {problem}; refused, nothing extracted")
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
