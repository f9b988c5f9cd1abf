"""`cosim build-fmus`: rebuild every FMU in fmus/ from the Modelica package in Modelica/.

Route (all from PyPI): pymoca 0.12 parses and flattens the Modelica package; `flatten` sorts the
implicit DAE into an explicit ODE; casadi 3.8's DaeBuilder writes and compiles (gcc, fmpy's FMI 3
headers) an FMI 3.0 Model Exchange FMU. Each FMU records the hash of the sources it was built
from (Modelica files and this exporter), so `cosim build-fmus --check` can tell a stale fmus/.
"""

from __future__ import annotations

import zipfile
from dataclasses import dataclass
from pathlib import Path

from .export import SOURCE_HASH_ENTRY, build_fmu, sources_hash
from .flatten import ModelicaExportError, flatten, read_package

#: models exported to fmus/<Name>.fmu (the rest of Modelica/Cosim are their building blocks)
MODELS = ("CompressorStage", "CompressorStageSwitching", "DCShuntMotor", "InductionMotorVFD", "ServoDrive",
          "ClosedChamber", "ValveBench", "DCShuntMotorNoLoad", "ServoDriveBench")

PACKAGE = "Cosim"


@dataclass(frozen=True)
class BuildReport:
    model: str
    path: Path
    states: int
    inputs: int
    outputs: int
    parameters: int


def combined_hash(modelica_dir: Path) -> str:
    """Hash of the Modelica package and of the exporter code that turns it into FMUs."""
    import hashlib
    h = hashlib.sha256(sources_hash(modelica_dir / PACKAGE).encode())
    for f in sorted(Path(__file__).parent.glob("*.py")):
        h.update(f.name.encode() + b"\0" + f.read_bytes())
    return h.hexdigest()


def build_all(modelica_dir: Path, fmus_dir: Path, models: tuple[str, ...] = MODELS, progress=None) -> list[BuildReport]:
    """Rebuild the FMUs of `models` from `modelica_dir`/Cosim into `fmus_dir`."""
    tree = read_package(modelica_dir / PACKAGE)
    digest = combined_hash(modelica_dir)
    reports = []
    for name in models:
        model = flatten(tree, f"{PACKAGE}.{name}")
        path = build_fmu(model, fmus_dir / f"{name}.fmu", digest)
        reports.append(BuildReport(name, path, len(model.states), len(model.inputs), len(model.outputs),
                                   len(model.parameters)))
        if progress:
            progress(reports[-1])
    return reports


def stale_fmus(modelica_dir: Path, fmus_dir: Path, models: tuple[str, ...] = MODELS) -> list[str]:
    """Names of FMUs that are missing or were built from other sources than the current ones."""
    digest = combined_hash(modelica_dir)
    stale = []
    for name in models:
        path = fmus_dir / f"{name}.fmu"
        try:
            with zipfile.ZipFile(path) as zf:
                recorded = zf.read(SOURCE_HASH_ENTRY).decode().strip()
        except (OSError, KeyError, zipfile.BadZipFile):
            stale.append(name)
            continue
        if recorded != digest:
            stale.append(name)
    return stale


def differing_fmus(modelica_dir: Path, fmus_dir: Path, models: tuple[str, ...] = MODELS) -> list[str]:
    """Names of FMUs in `fmus_dir` that a rebuild would change: missing, built from other sources, or
    with other contents (every entry but the platform binaries, which gcc versions may vary)."""
    import tempfile
    stale = stale_fmus(modelica_dir, fmus_dir, models)
    with tempfile.TemporaryDirectory() as tmp:
        for report in build_all(modelica_dir, Path(tmp), models):
            if report.model in stale:
                continue
            with zipfile.ZipFile(report.path) as new, zipfile.ZipFile(fmus_dir / report.path.name) as old:
                if any(e not in old.namelist() or new.read(e) != old.read(e)
                       for e in new.namelist() if not e.startswith("binaries/")):
                    stale.append(report.model)
    return sorted(set(stale))


__all__ = ["MODELS", "BuildReport", "ModelicaExportError", "build_all", "stale_fmus", "differing_fmus",
           "combined_hash"]
