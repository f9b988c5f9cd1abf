"""`cosim export-ssp`: one variant of a scenario as an SSP 1.0 package.

The archive holds `SystemStructure.ssd`, each FMU as `resources/NAME.fmu` with its parameters and start
values as `resources/NAME.ssv` (in the FMU's own units, the unit named), the connections between FMUs
(with the unit conversion cosim applies as a linear transformation, `suppressUnitConversion` set, so
that a tool that converts units and one that does not, such as libcosim, read the same numbers), every
FMU's unit definitions, and the default experiment (the run's duration; libcosim's fixed-step
annotation at the output step). The mechanism and its connections have no SSP element: the whole
variant is kept as YAML in a cosim annotation, with the FMU and spline paths pointing into the archive,
so that cosim reads its own file back to the same scenario; another tool runs the FMUs without it.
"""

from __future__ import annotations

import copy
import os
import tempfile
import zipfile
from pathlib import Path
from typing import Any
from xml.sax.saxutils import escape, quoteattr

from ..atomic import publish, temporary_prefix
from .archive import SspError
from .description import COSIM_ANNOTATION, OSP_ANNOTATION

NAMESPACES = ('xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
              'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
              'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
              'xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations" '
              'xmlns:cosim="https://cosim.invalid/SSP/annotation"')
#: SSP 1.0 connector and parameter types of cosim's variable kinds
_SSP_TYPE = {"float": "Real", "integer": "Integer", "boolean": "Boolean", "string": "String"}


def _number(value: float) -> str:
    return repr(float(value))


def _units(fmus) -> str:
    """ssd:Units from the FMUs' unit definitions (the first definition of a name wins)."""
    seen: dict[str, tuple] = {}
    for fmu in fmus:
        for info in fmu.variables.values():
            if info.unit and info.unit_base is not None and info.unit not in seen:
                seen[info.unit] = info.unit_base
    out = []
    for name, (factor, offset, *exponents) in seen.items():
        attributes = " ".join(f'{b}="{e}"' for b, e in zip(("kg", "m", "s", "A", "K", "mol", "cd", "rad"), exponents) if e)
        out.append(f'<ssc:Unit name={quoteattr(name)}><ssc:BaseUnit {attributes} factor="{_number(factor)}" '
                   f'offset="{_number(offset)}"/></ssc:Unit>')
    return f"<ssd:Units>{''.join(out)}</ssd:Units>" if out else ""


def _value(info, value: Any) -> str:
    kind = info.kind
    type_ = _SSP_TYPE.get(kind, "Real")
    if kind == "boolean":
        text = "true" if bool(value) else "false"
    elif kind == "integer":
        text = str(int(value))
    elif kind == "string":
        text = str(value)
    else:
        text = _number(value)
    unit = f" unit={quoteattr(info.unit)}" if kind == "float" and info.unit else ""
    return f"<ssv:{type_} value={quoteattr(text)}{unit}/>"


def _ssv(name: str, fmu, values: dict[str, Any]) -> str:
    parameters = "".join(f"<ssv:Parameter name={quoteattr(k)}>{_value(fmu.variables[k], v)}</ssv:Parameter>"
                         for k, v in values.items() if not isinstance(v, (list, tuple)))
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            f'<ssv:ParameterSet version="1.0" name={quoteattr(name)} '
            'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">'
            f"<ssv:Parameters>{parameters}</ssv:Parameters></ssv:ParameterSet>\n")


def _connector(name: str, info) -> str:
    kind = {"input": "input", "output": "output", "parameter": "parameter"}.get(info.causality, "parameter")
    unit = f" unit={quoteattr(info.unit)}" if info.kind == "float" and info.unit else ""
    return (f"<ssd:Connector name={quoteattr(name)} kind={quoteattr(kind)}>"
            f"<ssc:{_SSP_TYPE.get(info.kind, 'Real')}{unit}/></ssd:Connector>")


def scenario_tree(raw: dict[str, Any], variant: str, fmu_names: list[str], base_dir: Path,
                  files: dict[str, Path]) -> dict[str, Any]:
    """The variant as one scenario tree whose files point into the archive: FMUs to resources/NAME.fmu,
    force splines (the top level's and each unit's) to resources/loads/; `files` collects archive name ->
    file to pack."""
    from ..scenario.loader import deep_merge
    base = {k: v for k, v in raw.items() if k not in ("variants", "sweep", "tune", "design", "calibration",
                                                      "published")}
    overrides = (raw.get("variants") or {}).get(variant) or {}
    tree = copy.deepcopy(deep_merge(base, overrides))
    for name in fmu_names:
        if name in (tree.get("fmus") or {}):  # the others are the `system:` SSP's components
            tree["fmus"][name]["path"] = f"resources/{name}.fmu"
    if tree.get("system"):
        tree["system"] = _packed_system(str(tree["system"]), base_dir, files)
    loads = [tree.get("load")] + [u.get("load") for u in (tree.get("mechanism", {}).get("units") or {}).values()
                                  if isinstance(u, dict)]
    layout = (tree.get("mechanism") or {}).get("layout")
    if isinstance(layout, dict) and isinstance(layout.get("unit"), dict):
        loads.append(layout["unit"].get("load"))
    for i, load in enumerate(loads):
        if isinstance(load, dict) and load.get("type") == "spline" and load.get("file"):
            source = Path(load["file"])
            source = source if source.is_absolute() else base_dir / source
            archived = f"resources/loads/{i}-{source.name}"
            files[archived] = source
            load["file"] = archived
    tree["name"] = str(tree.get("name", "scenario"))
    tree["variants"] = {variant: {}}  # the variant keeps its name
    return tree


def _packed_system(file: str, base_dir: Path, files: dict[str, Path]) -> str:
    """The scenario's `system:` SSP packed whole into the archive (resources/system/NAME.ssp, with any
    component FMU it takes from beside itself next to it), so that the scenario read back brings in the
    same system; returns its archive name. A bare .ssd (its FMUs and parameter files loose in a folder)
    is refused."""
    from ..fmi.plan import resolve_path
    from .plan import extracted_ssp
    path = resolve_path(file, base_dir)
    if path is None:
        raise SspError(f"system: SSP file not found: {file}")
    if path.suffix.lower() != ".ssp":
        raise SspError(f"system: {file} is a bare SSD; export-ssp packs a scenario's system whole, so give it "
                       "as an .ssp package")
    name = f"resources/system/{path.name}"
    files[name] = path
    system = extracted_ssp(path)
    for c in system.components:
        if not c.path.resolve().is_relative_to(system.folder.resolve()):  # taken from beside the archive
            files[f"resources/system/{c.source}"] = c.path
    return name


def export_ssp(raw: dict[str, Any], variant: str, spec, plan, base_dir: Path, out: Path,
               extra_parameters: dict[str, dict[str, float]] | None = None) -> Path:
    """Write the variant (`spec`, its coupling `plan` with the FMUs' converted parameters, and
    `extra_parameters` per FMU: the gas properties cosim computes) as an SSP package at `out`,
    atomically (a temporary file beside it, renamed); returns `out`."""
    import yaml

    from ..fmi.description import FMU
    fmus = {f.name: FMU(f.path, f.name) for f in (plan.fmus if plan is not None else [])}
    try:
        files: dict[str, Path | str] = {}
        elements, connections = [], []
        for f in (plan.fmus if plan is not None else []):
            fmu = fmus[f.name]
            files[f"resources/{f.name}.fmu"] = f.path
            used = [n for n, v in fmu.variables.items() if v.causality in ("input", "output") and v.kind and not v.shape]
            values = {**(extra_parameters or {}).get(f.name, {}), **f.parameters,
                      **{k: v for k, v in f.start.items() if k in fmu.variables}}
            connectors = "".join(_connector(n, fmu.variables[n]) for n in dict.fromkeys(used))
            binding = ""
            if values:
                files[f"resources/{f.name}.ssv"] = _ssv(f.name, fmu, values)
                binding = (f'<ssd:ParameterBindings><ssd:ParameterBinding source="resources/{f.name}.ssv"/>'
                           "</ssd:ParameterBindings>")
            elements.append(f"<ssd:Component name={quoteattr(f.name)} source={quoteattr(f'resources/{f.name}.fmu')}>"
                            f"<ssd:Connectors>{connectors}</ssd:Connectors>{binding}</ssd:Component>")
        for c in (plan.connections if plan is not None else []):
            if "mechanism" in (c.source.owner, c.destination.owner):
                continue  # kept in the cosim annotation only
            transformation = (f'<ssc:LinearTransformation factor="{_number(c.scale)}" offset="{_number(c.offset)}"/>'
                              if (c.scale, c.offset) != (1.0, 0.0) else "")
            connections.append(
                f"<ssd:Connection startElement={quoteattr(c.source.owner)} startConnector={quoteattr(c.source.variable)} "
                f"endElement={quoteattr(c.destination.owner)} endConnector={quoteattr(c.destination.variable)} "
                f'suppressUnitConversion="true">{transformation}</ssd:Connection>')
        from ..drives import drive_from_spec, integrated_output_step
        sim = spec.simulation
        step = integrated_output_step(sim, drive_from_spec(spec.drive))
        stop = f' stopTime="{_number(sim.duration)}"' if sim.duration else ""
        tree = scenario_tree(raw, variant, list(fmus), base_dir, files)
        scenario_text = yaml.safe_dump(tree, sort_keys=False, allow_unicode=True)
        ssd = ('<?xml version="1.0" encoding="UTF-8"?>\n'
               f'<ssd:SystemStructureDescription name={quoteattr(spec.name)} version="1.0" {NAMESPACES}>'
               f"<ssd:System name={quoteattr(variant)}>"
               + (f"<ssd:Elements>{''.join(elements)}</ssd:Elements>" if elements else "")
               + (f"<ssd:Connections>{''.join(connections)}</ssd:Connections>" if connections else "")
               + "</ssd:System>" + _units(fmus.values())
               + f'<ssd:DefaultExperiment startTime="0"{stop}><ssd:Annotations>'
               f'<ssc:Annotation type="{OSP_ANNOTATION}"><osp:Algorithm>'
               f'<osp:FixedStepAlgorithm baseStepSize="{_number(step)}"/></osp:Algorithm></ssc:Annotation>'
               "</ssd:Annotations></ssd:DefaultExperiment>"
               f'<ssd:Annotations><ssc:Annotation type="{COSIM_ANNOTATION}">'
               f"<cosim:Scenario variant={quoteattr(variant)}>{escape(scenario_text)}</cosim:Scenario>"
               "</ssc:Annotation></ssd:Annotations></ssd:SystemStructureDescription>\n")
    finally:
        for fmu in fmus.values():
            fmu.close()
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=temporary_prefix(out), suffix=".tmp", dir=out.parent)
    os.close(fd)
    try:
        with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zf:
            zf.writestr("SystemStructure.ssd", ssd)
            for name, content in files.items():
                if isinstance(content, str):
                    zf.writestr(name, content)
                elif not Path(content).is_file():
                    raise SspError(f"{content}: file not found (for {name})")
                else:
                    zf.write(content, name)
        publish(tmp, out)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return out
