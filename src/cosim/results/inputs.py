"""The files a command reads, each with the key that names it, and the one refusal to write over any of them.

Every command lists what it reads (`scenario_inputs` for a scenario file: the file itself, every variant's
`system:` SSP, FMU and force-spline file, the calibration's measured and predicted points, and the FMUs its
assembled systems open; `ssp_inputs` for an SSP system; `folder_inputs` for the files under a folder) and
what it will write, and calls `refuse_overwriting_inputs` before any work starts: a file is the same
whether named by another path, through a symlink or `x/../x`, or as a hard link (same device and inode).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable

from ..errors import InputError

#: a file a command reads, and what names it ("the scenario", "system", "fmus.motor.path", ...)
Input = tuple[Path, str]


def _resolved(file: str, base_dir: Path) -> Path:
    """A path of a scenario key as the command opens it: an absolute one as it is; a relative FMU or SSP
    path as fmi.plan.resolve_path finds it (beside the scenario, its parents, the working directory),
    else beside the scenario."""
    from ..fmi.plan import resolve_path
    return resolve_path(file, base_dir) or (Path(file) if Path(file).is_absolute() else base_dir / file)


def _spec_inputs(spec, base_dir: Path) -> list[Input]:
    """The files one variant's validated spec names, each with its key."""
    found: list[Input] = []
    if spec.system:
        found.append((_resolved(spec.system, base_dir), "system"))
    for name, fmu in (spec.fmus or {}).items():
        found.append((_resolved(fmu.path, base_dir), f"fmus.{name}.path"))
    loads = [("load", spec.load)] if getattr(spec, "load", None) is not None else []
    loads += [(f"mechanism.units.{n}.load", u.load) for n, u in (getattr(spec.mechanism, "units", None) or {}).items()
              if getattr(u, "load", None) is not None]
    for key, load in loads:
        if load.type == "spline":
            path = Path(load.file)
            found.append((path if path.is_absolute() else base_dir / path, f"{key}.file"))
    return found


def scenario_inputs(scenario, systems: Iterable = ()) -> list[Input]:
    """Every file a command on the parsed `scenario` reads: the scenario file (and the SSP package it was
    read from), each variant's `system:`, FMU paths and spline `load.file`s, `calibration.data` and
    `calibration.predict`, and the FMU files the assembled `systems` open (an SSP's components among them)."""
    found: list[Input] = [(Path(scenario.path), "the scenario")]
    if scenario.package is not None:
        found.append((Path(scenario.package), "the scenario's SSP package"))
    base = Path(scenario.path).parent
    specs = [(scenario.spec, base)] + [(v.spec, v.base_dir) for v in scenario.variants]
    for spec, base_dir in specs:
        found += _spec_inputs(spec, Path(base_dir))
    section = scenario.spec.calibration
    if section is not None:
        found += [(base / f, "calibration.data") for f in section.data_files]
        found += [(base / f, "calibration.predict") for f in section.predict_files]
    for system in systems:
        if system.plan is not None:
            found += [(Path(f.path), f"fmus.{f.name}") for f in system.plan.fmus]
    return found[:1] + [(path, f"{scenario.label}: {key}") for path, key in found[1:]]


def ssp_inputs(path: Path, plan) -> list[Input]:
    """The files `cosim run SYSTEM.ssp` reads: the SSP file and its components' FMUs (`plan`: an SspPlan)."""
    return [(Path(path), "the SSP system")] + [(Path(p), f"component {name}") for name, p in plan.fmus.items()]


def folder_inputs(folder: Path, key: str) -> list[Input]:
    """Every file under `folder` (a study's scenarios, CSV tables and splines), each named by `key`."""
    folder = Path(folder)
    return [(p, key) for p in sorted(folder.rglob("*")) if p.is_file()] if folder.is_dir() else []


def _identity(path: Path) -> tuple[int, int] | None:
    try:
        st = os.stat(path)
    except OSError:
        return None
    return st.st_dev, st.st_ino


def refuse_overwriting_inputs(outputs: Iterable[Path], inputs: Iterable[Input | Path],
                              folders: Iterable[Path] = ()) -> None:
    """InputError (exit 2, before any work) when a file the command would write (`outputs`), or any file
    inside a folder it writes freely (`folders`: a study's report folder), is one of its `inputs`: by path
    after resolving links and `..`, or as the same file (device and inode: a hard link)."""
    sources = []
    for item in inputs:
        if item is None:
            continue
        path, key = (item, "") if isinstance(item, (str, Path)) else item
        path = Path(path)
        sources.append((path, key, os.path.realpath(path), _identity(path)))

    def named(key: str) -> str:
        return f" ({key})" if key else ""

    for out in outputs:
        out = Path(out)
        real, identity = os.path.realpath(out), _identity(out)
        for source, key, source_real, source_identity in sources:
            if real == source_real or (identity is not None and identity == source_identity):
                raise InputError(f"{out}: the command would write over its input {source}{named(key)}; "
                                 "choose another --out")
    for folder in folders:
        real = Path(os.path.realpath(folder))
        for source, key, source_real, _ in sources:
            if Path(source_real).is_relative_to(real):
                raise InputError(f"{folder}: the command writes its files here, which holds its input "
                                 f"{source}{named(key)}; choose another --out")
