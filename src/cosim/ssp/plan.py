"""An SSP system checked against its FMUs, ready to run: every connector a variable of its FMU with the
right causality and type, every bound parameter converted to its variable's unit and type. Every
problem is one SspError naming the element, found before anything runs."""

from __future__ import annotations

import tempfile
from contextlib import ExitStack
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import FMUError
from ..fmi.description import FMU
from ..fmi.plan import _platforms, compatible, conversion, unit_map
from ..fmi.types import BOOLEAN, FLOAT, INTEGER, STRING, scenario_value
from ..units import article
from .archive import SspError, extract_ssp
from .description import FLOAT_TYPES, INTEGER_TYPES, SspSystem, read_ssd

#: which SSV value types a variable of each cosim kind takes
_TAKES = {FLOAT: FLOAT_TYPES, INTEGER: INTEGER_TYPES + ("Enumeration",), BOOLEAN: ("Boolean",), STRING: ("String",)}


@dataclass(frozen=True)
class PlannedConnection:
    """Destination input = factor * source output + offset (transformation and unit conversion)."""

    source: tuple[str, str]
    destination: tuple[str, str]
    factor: float
    offset: float


@dataclass
class SspPlan:
    """What a master runs: the components' FMU files and parameters (in their variables' units and types),
    the connections, the recorded outputs, the experiment."""

    system: SspSystem
    fmus: dict[str, Path] = field(default_factory=dict)
    parameters: dict[str, dict[str, object]] = field(default_factory=dict)
    connections: list[PlannedConnection] = field(default_factory=list)
    record: dict[str, list[str]] = field(default_factory=dict)
    units: dict[str, str] = field(default_factory=dict)
    fmi_versions: dict[str, str] = field(default_factory=dict)
    #: the components' osp:StepSizeHint [s], where given
    step_hints: dict[str, float] = field(default_factory=dict)
    #: the components to be co-simulated whatever else their FMU offers (implementation="CoSimulation", a hint)
    co_simulated: set[str] = field(default_factory=set)

    def origin(self, component: str) -> str:
        """The component's FMU as the user names it: its source inside the package ("sys.ssp:resources/X.fmu"),
        not cosim's extraction of the package."""
        found = next((c for c in self.system.components if c.name == component), None)
        return f"{self.system.path}:{found.source}" if found is not None else str(self.fmus[component])


def open_ssp(path: Path, stack: ExitStack) -> SspSystem:
    """Read an `.ssp` (extracted into a temporary folder that `stack` removes) or a bare `.ssd`."""
    path = Path(path)
    if not path.is_file():
        raise SspError(f"{path}: {'a folder, not an' if path.is_dir() else 'no such'} SSP file (an .ssp archive or a "
                       "bare .ssd)")
    if path.suffix.lower() == ".ssd":
        return read_ssd(path, path, str(path))
    folder = Path(stack.enter_context(tempfile.TemporaryDirectory(prefix="cosim-ssp-")))
    extract_ssp(path, folder)
    return read_ssd(folder / "SystemStructure.ssd", path, f"{path}: SystemStructure.ssd")


def plan_ssp(system: SspSystem) -> SspPlan:
    """Check the system against its FMUs (Co-Simulation ones: the fixed-step master steps them)."""
    plan = SspPlan(system)
    what = str(system.path)
    descriptions: dict[str, FMU] = {}
    try:
        for c in system.components:
            try:
                fmu = FMU(c.path, c.name)
            except FMUError as exc:  # named by its source in the package, not the temporary extraction
                raise SspError(f"{what}: component {c.name!r} ({c.source}): "
                               f"{str(exc).replace(str(c.path), c.source)}") from None
            descriptions[c.name] = fmu
            if c.implementation == "ModelExchange":
                raise SspError(f"{what}: component {c.name!r} ({c.source}) asks for implementation=\"ModelExchange\"; "
                               "cosim runs an SSP system's FMUs as Co-Simulation ones")
            if not fmu.supports_co_simulation:
                raise SspError(f"{what}: component {c.name!r} ({c.source}) has no Co-Simulation interface; the "
                               "fixed-step master steps Co-Simulation FMUs")
            platforms = _platforms(c.path)
            import fmpy
            if fmpy.platform not in platforms and fmpy.platform_tuple not in platforms:
                raise SspError(f"{what}: component {c.name!r} ({c.source}) has no binary for this platform "
                               f"({fmpy.platform}); it has {sorted(p for p in platforms if p != 'c-code') or 'none'}")
            plan.fmus[c.name] = c.path
            if c.step_hint is not None:
                plan.step_hints[c.name] = c.step_hint
            if c.step_hint is not None or c.implementation == "CoSimulation":
                plan.co_simulated.add(c.name)
            plan.fmi_versions[c.name] = fmu.fmi_version
            for name, connector in c.connectors.items():
                info = fmu.variables.get(name)
                if info is None:
                    raise SspError(f"{what}: component {c.name!r}: connector {name!r} is no variable of its FMU "
                                   f"({c.source})")
                if connector.type and info.kind in _TAKES and connector.type not in _TAKES[info.kind]:
                    raise SspError(f"{what}: component {c.name!r}: connector {name!r} is ssc:{connector.type}, its "
                                   f"FMU's variable is {info.type} (a type mismatch)")
                if connector.unit and info.unit and connector.unit != info.unit and info.kind == FLOAT:
                    definition = _definition(system, connector.unit)
                    if conversion(connector.unit, info.unit, definition, info.unit_base) != (1.0, 0.0) \
                            or not compatible(connector.unit, info.unit, definition, info.unit_base):
                        raise SspError(f"{what}: component {c.name!r}: connector {name!r} is in "
                                       f"{connector.unit!r}, its FMU's variable in {info.unit!r}; give the "
                                       "connector its variable's unit (cosim converts between connectors)")
                if connector.kind in ("input", "output") and info.causality in ("input", "output") \
                        and connector.kind != info.causality:
                    raise SspError(f"{what}: component {c.name!r}: connector {name!r} is an {connector.kind}, its "
                                   f"FMU's variable an {info.causality}")
            values: dict[str, object] = {}
            for p in c.parameters:
                info = fmu.variables.get(p.name)
                if info is None:
                    raise SspError(f"{p.where}: component {c.name!r}'s FMU has no variable {p.name!r}")
                if info.causality in ("independent", "calculatedParameter") or info.variability == "constant":
                    raise SspError(f"{p.where}: {p.name!r} is {article(info.causality)} "
                                   f"{info.causality} of {c.name!r}, which a parameter cannot set")
                if info.causality in ("output", "local") and info.initial == "calculated":
                    raise SspError(f"{p.where}: {p.name!r} is a calculated {info.causality} of {c.name!r} (FMI: "
                                   "initial=\"calculated\"), which the FMU computes and a parameter cannot set")
                if info.type == "Binary":
                    raise SspError(f"{p.where}: a {p.type} value for {c.name}.{p.name}, a {info.type} variable: "
                                   "cosim does not set Binary variables (FMI 3 Binary); leave it at its start")
                if info.kind not in _TAKES or p.type not in _TAKES[info.kind]:
                    raise SspError(f"{p.where}: a {p.type} value for {c.name}.{p.name}, which is a "
                                   f"{info.type} variable (a parameter of the wrong type)")
                value = p.value
                if info.kind in (INTEGER, BOOLEAN, STRING):  # an Enumeration item by name, a range
                    try:
                        value = scenario_value(value, info.type, info.items)
                    except ValueError as exc:
                        raise SspError(f"{p.where}: {c.name}.{p.name}: {exc}") from None
                if info.kind == FLOAT and p.unit and info.unit and p.unit != info.unit:
                    definition = _definition(system, p.unit)
                    if unit_map(p.unit, definition) is None or unit_map(info.unit, info.unit_base) is None:
                        unknown = p.unit if unit_map(p.unit, definition) is None else info.unit
                        raise SspError(f"{p.where}: unit {unknown!r} is neither defined in ssd:Units nor a unit "
                                       f"cosim knows, so {p.unit!r} cannot be converted to {c.name}.{p.name}'s "
                                       f"{info.unit!r}; define it (ssc:Unit with ssc:BaseUnit) or give the value in "
                                       "the variable's unit")
                    if not compatible(p.unit, info.unit, definition, info.unit_base):
                        raise SspError(f"{p.where}: unit {p.unit!r} cannot be converted to {c.name}.{p.name}'s "
                                       f"{info.unit!r}")
                    k, o = conversion(p.unit, info.unit, definition, info.unit_base)
                    value = float(value) * k + o
                if p.transform is not None:  # a parameter mapping's, after the unit conversion (SSP 1.0 7.1.1)
                    value = p.transform[0] * float(value) + p.transform[1]
                values[p.name] = value
            plan.parameters[c.name] = values
            outputs = [n for n, v in fmu.variables.items() if v.causality == "output" and v.kind in (FLOAT, INTEGER, BOOLEAN)
                       and not v.shape]
            plan.record[c.name] = outputs
            for n in outputs:
                plan.units[f"{c.name}.{n}"] = fmu.variables[n].unit or ""
        driven: dict[tuple[str, str], str] = {}
        for conn in system.connections:
            ends = []
            for (component, name), causality in ((conn.start, ("output", "parameter", "calculatedParameter")),
                                                  (conn.end, ("input", "parameter"))):
                info = descriptions[component].variables.get(name)
                if info is None:
                    raise SspError(f"{conn.where}: component {component!r}'s FMU has no variable {name!r} "
                                   "(a connector that does not exist)")
                if info.causality not in causality:
                    raise SspError(f"{conn.where}: {component}.{name} is {article(info.causality)} "
                                   f"{info.causality}, expected one of {list(causality)}")
                if info.kind not in (FLOAT, INTEGER, BOOLEAN, STRING) or info.shape:
                    raise SspError(f"{conn.where}: {component}.{name} is a {info.type} variable, which cosim "
                                   "cannot connect")
                ends.append(info)
            if (ends[0].kind == STRING) != (ends[1].kind == STRING):
                raise SspError(f"{conn.where}: {conn.start[0]}.{conn.start[1]} is {ends[0].type}, "
                               f"{conn.end[0]}.{conn.end[1]} is {ends[1].type}: a type mismatch")
            if ends[0].kind == STRING and (conn.factor, conn.offset) != (1.0, 0.0):
                raise SspError(f"{conn.where}: a linear transformation on a String connection")
            if {ends[0].kind, ends[1].kind} == {INTEGER, BOOLEAN}:
                raise SspError(f"{conn.where}: {conn.start[0]}.{conn.start[1]} is {ends[0].type}, "
                               f"{conn.end[0]}.{conn.end[1]} is {ends[1].type}: a type mismatch (SSP maps them only "
                               "by a mapping transformation, which cosim does not read)")
            if ends[1].kind in (INTEGER, BOOLEAN) and (conn.factor, conn.offset) != (1.0, 0.0):
                raise SspError(f"{conn.where}: a linear transformation (factor {conn.factor:g}, offset "
                               f"{conn.offset:g}) into the {ends[1].type} {conn.end[0]}.{conn.end[1]}; SSP's "
                               "ssc:LinearTransformation is for continuous (Real) values")
            end = ends[1]
            if end.causality == "parameter" and end.variability != "tunable":
                raise SspError(f"{conn.where}: {conn.end[0]}.{conn.end[1]} is a {end.variability} parameter; a "
                               "connection sets its end at every step, which FMI allows for inputs and tunable "
                               "parameters only")
            if conn.end in driven:
                raise SspError(f"{conn.where}: {conn.end[0]}.{conn.end[1]} is already driven by {driven[conn.end].removeprefix(what).lstrip(': ')}")
            driven[conn.end] = conn.where
            plan.connections.append(PlannedConnection(conn.start, conn.end, conn.factor, conn.offset))
    finally:
        for fmu in descriptions.values():
            fmu.close()
    return plan


def named_by_package(exc: FMUError, system: SspSystem) -> FMUError:
    """An FMU's failure in a run of the system, named by the package and the component's source in it:
    the temporary extractions (the package's, the FMU's own) are left out of the message."""
    import re
    text = str(exc)  # "FMU 'name': ...", as a corrupt FMU is named when the system is planned
    text = re.sub(re.escape(tempfile.gettempdir().rstrip("/")) + r"/cosim-[^/\s]*?-[A-Za-z0-9_]{8}/", "", text)
    text = text.replace(str(system.folder) + "/", "")
    component = next((c for c in system.components if c.name == exc.fmu), None)
    named = FMUError(exc.fmu, text.removeprefix(f"FMU {exc.fmu!r}: "))
    named.args = (f"{system.path}: component {exc.fmu!r}" + (f" ({component.source})" if component else "")
                  + f": {text}",)
    return named


def _definition(system: SspSystem, unit: str) -> tuple | None:
    """The SSD's definition of `unit` (ssd:Units), None when it gives none (the unit is then known by name)."""
    u = system.units.get(unit)
    return u.definition if u is not None else None


def embedded_scenario(system: SspSystem) -> Path | None:
    """The scenario cosim keeps in its own SSP export (the cosim annotation), written beside the extracted
    SSD so that its paths (resources/...) resolve inside the package; None for another tool's SSP."""
    if not system.cosim_scenario:
        return None
    path = system.folder / "cosim-scenario.yaml"
    path.write_text(system.cosim_scenario, encoding="utf-8")
    return path


#: the most SSP extractions kept in the cache folder (the least recently used beyond it are removed)
MAX_EXTRACTIONS = 32


def extracted_ssp(path: Path) -> SspSystem:
    """An SSP read for a scenario's `system:` key: extracted once into cosim's cache folder, by the
    archive's SHA-256 (`ssp/<digest>/`, moved into place whole), so that its FMUs stay where the runs,
    and a sweep's worker processes, find them; a bare .ssd is read where it is."""
    import hashlib
    import os
    import shutil

    from ..cache import cache_dir, prune
    path = Path(path)
    if not path.is_file():
        raise SspError(f"{path}: {'a folder, not an' if path.is_dir() else 'no such'} SSP file (an .ssp archive or a "
                       "bare .ssd)")
    if path.suffix.lower() == ".ssd":
        return read_ssd(path, path, str(path))
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    folder = cache_dir() / "ssp" / digest
    if (folder / "SystemStructure.ssd").is_file():
        try:
            os.utime(folder)  # used now: the least recently used extractions are the ones removed
        except OSError:
            pass
    else:
        folder.parent.mkdir(parents=True, exist_ok=True)
        staging = Path(tempfile.mkdtemp(prefix=f".{digest[:12]}-", dir=folder.parent))
        try:
            extract_ssp(path, staging)
            try:
                os.replace(staging, folder)
            except OSError:  # another process put it there first
                shutil.rmtree(staging, ignore_errors=True)
        except BaseException:
            shutil.rmtree(staging, ignore_errors=True)
            raise
        prune(folder.parent, MAX_EXTRACTIONS, lambda n: len(n) == 64 and all(c in "0123456789abcdef" for c in n),
              spare=folder)
    return read_ssd(folder / "SystemStructure.ssd", path, f"{path}: SystemStructure.ssd")
