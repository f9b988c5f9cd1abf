"""Explicit model -> FMI 3.0 Model Exchange FMU, with casadi's DaeBuilder, gcc and fmpy's FMI headers.

casadi 3.8 writes the C code, the FMI wrapper and modelDescription.xml (`export_fmu`) and compiles
them (`compile_fmu`). cosim then completes modelDescription.xml so that fmpy's validation passes
(flat naming, unit definitions, state start values, descriptions, no timestamp) and zips the FMU
itself with fixed timestamps, so the same sources give the same archive entries.
"""

from __future__ import annotations

import hashlib
import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
import zipfile
from contextlib import contextmanager
from pathlib import Path

import casadi as ca

from ..errors import RunError

from .flatten import ExplicitModel

#: archive entry that records the hash of the Modelica sources the FMU was built from
SOURCE_HASH_ENTRY = "extra/org.cosim/modelica-sha256.txt"


@contextmanager
def _captured_output(log: Path):
    """Send this process's stdout/stderr (the compiler's warnings) to `log` for the duration."""
    import sys
    sys.stdout.flush(), sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with open(log, "w") as fh:
        os.dup2(fh.fileno(), 1), os.dup2(fh.fileno(), 2)
        try:
            yield
        finally:
            sys.stdout.flush(), sys.stderr.flush()
            os.dup2(saved[0], 1), os.dup2(saved[1], 2)
            os.close(saved[0]), os.close(saved[1])


class FMUBuildError(RunError):
    """Compiling the generated C code failed; the message carries the compiler output."""


@contextmanager
def _working_directory(path: Path):
    old = Path.cwd()
    os.chdir(path)
    try:
        yield
    finally:
        os.chdir(old)


def fmi_headers() -> Path:
    """The FMI 3 C headers that fmpy ships."""
    import fmpy
    return Path(fmpy.__file__).parent / "c-code"


def _dae(model: ExplicitModel) -> ca.DaeBuilder:
    dae = ca.DaeBuilder(model.name)
    old, new = [], []
    t = dae.add("time", "independent")
    old.append(model.time), new.append(t)
    for p in model.parameters:
        new.append(dae.add(p.name, "parameter", "tunable", _attrs(p, start=p.start)))
        old.append(p.symbol)
    for u in model.inputs:
        new.append(dae.add(u.name, "input", _attrs(u, start=u.start)))
        old.append(u.symbol)
    output_names = {o.name for o in model.outputs}
    state_vars = []
    for x in model.states:
        # an output that is also a state keeps the Modelica name; the state becomes local
        name = f"{x.name}__state" if x.name in output_names else x.name
        var = dae.add(name, _attrs(x, start=x.start))
        state_vars.append(var)
        old.append(x.symbol), new.append(var)
    ode = ca.substitute(model.ode, old, new) if model.ode else []
    outputs = ca.substitute(model.output_expressions, old, new) if model.outputs else []
    for var, rhs in zip(state_vars, ode):
        dae.eq(dae.der(var), rhs)
    for o, rhs in zip(model.outputs, outputs):
        y = dae.add(o.name, "output", _attrs(o))
        dae.eq(y, rhs)
    # `when` clauses: an event indicator each, and the states their transition reinitialises
    state_names = {x.name: var.name() for x, var in zip(model.states, state_vars)}
    for event in model.events:
        indicator = ca.substitute([event.indicator], old, new)[0]
        values = ca.substitute([v for _, v in event.reinit], old, new)
        dae.when(indicator > 0 if event.rising else indicator < 0,
                 [dae.reinit(state_names[state], value) for (state, _), value in zip(event.reinit, values)])
    return dae


def _attrs(v, **extra) -> dict:
    # a NaN start (pymoca's "no value") would be written into the C code as `nan`
    attrs = {k: (0.0 if k == "start" and val != val else val) for k, val in extra.items() if val is not None}
    if v.unit:
        attrs["unit"] = v.unit
    if v.description:
        attrs["description"] = v.description
    return attrs


def _complete_model_description(path: Path, model: ExplicitModel, source_hash: str) -> None:
    """Make casadi's modelDescription.xml pass fmpy's validation and carry the model's metadata."""
    tree = ET.parse(path)
    root = tree.getroot()
    root.set("variableNamingConvention", "flat")
    root.attrib.pop("generationDateAndTime", None)
    root.set("instantiationToken", "{" + source_hash[:32] + "}")
    if model.description:
        root.set("description", model.description)
    variables = root.find("ModelVariables")
    starts = {(f"{x.name}__state" if x.name in {o.name for o in model.outputs} else x.name): x.start
              for x in model.states}
    units = set()
    for var in variables:
        name = var.get("name")
        if name in starts:
            var.set("initial", "exact")
            var.set("start", repr(float(starts[name])))
        if var.get("unit"):
            units.add(var.get("unit"))
    if units:
        defs = ET.Element("UnitDefinitions")
        for unit in sorted(units):
            ET.SubElement(defs, "Unit", name=unit)
        root.insert(list(root).index(variables), defs)
    # states with exact start values are not initial unknowns
    vr_by_name = {v.get("name"): v.get("valueReference") for v in variables}
    exact = {vr_by_name[n] for n in starts}
    structure = root.find("ModelStructure")
    for element in list(structure):
        if element.tag == "InitialUnknown" and element.get("valueReference") in exact:
            structure.remove(element)
    ET.indent(tree, space="    ")
    tree.write(path, encoding="UTF-8", xml_declaration=True)


def _zip(files: dict[str, str], destination: Path) -> None:
    """Deterministic zip: sorted entries, fixed timestamps."""
    tmp = destination.with_name(f".{destination.name}.tmp")
    with zipfile.ZipFile(tmp, "w", compression=zipfile.ZIP_DEFLATED) as zf:
        for local, archive in sorted(files.items(), key=lambda kv: kv[1]):
            info = zipfile.ZipInfo(archive.removeprefix("./"), date_time=(2020, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zf.writestr(info, Path(local).read_bytes())
    tmp.replace(destination)


#: casadi 3.8's fmi3EnterEventMode runs the transition of the most negative armed event indicator only (and
#: only if it is strictly negative) and then disarms every indicator, so of two events at one instant (a
#: valve opening as another closes) the second is lost, and one located exactly at zero is lost too; the
#: exporter replaces that block so that every armed indicator at or below zero fires
_CASADI_EVENT_MODE = """  // Quick return if no zero crossing
  if (m->zeroind < 0) return fmi3OK;
  // Call event transition function
  if (evaluate_transition(m)) return fmi3Error;
  // Mark as not evaluated
  m->up_to_date = 0;
  // Possible jump in continuous states
  m->continuous_states_changed = 1;
  // Reset zero crossing index
  m->zeroind = -1;
  for (i = 0; i < N_ZERO; ++i) m->triggerable[i] = 0;"""
_EVERY_EVENT_MODE = """  {
    // cosim: every armed indicator that is at or below zero (FMI's crossing z > 0 -> z <= 0) fires, each
    // through its own transition, in order; only those are disarmed (casadi fires the most negative one
    // only, needs it strictly negative, and disarms all)
    int fired[N_ZERO], any = 0;
    fmi3Float64 z[N_ZERO];
    if (fmi3GetFloat64(instance, zero_vr, N_ZERO, z, N_ZERO) != fmi3OK) return fmi3Error;
    for (i = 0; i < N_ZERO; ++i) {
      fired[i] = m->triggerable[i] && z[i] <= 0;
      any |= fired[i];
    }
    if (m->zeroind >= 0 && !fired[m->zeroind]) fired[m->zeroind] = any = 1;
    if (!any) return fmi3OK;
    for (i = 0; i < N_ZERO; ++i) {
      if (!fired[i]) continue;
      m->zeroind = (int)i;
      if (evaluate_transition(m)) return fmi3Error;
      m->triggerable[i] = 0;
    }
  }
  // Mark as not evaluated
  m->up_to_date = 0;
  // Possible jump in continuous states
  m->continuous_states_changed = 1;
  // Reset zero crossing index
  m->zeroind = -1;"""


def _fire_every_event(wrapper: Path) -> None:
    """Patch casadi's FMI wrapper (see _CASADI_EVENT_MODE); a wrapper without events is left alone."""
    text = wrapper.read_text()
    if "#if N_ZERO > 0" not in text or "evaluate_transition" not in text:
        return
    if _CASADI_EVENT_MODE not in text:
        raise FMUBuildError(f"{wrapper.name}: casadi {ca.__version__}'s fmi3EnterEventMode is not the one the "
                            "exporter knows; events of this FMU would be handled by casadi's code unchecked")
    wrapper.write_text(text.replace(_CASADI_EVENT_MODE, _EVERY_EVENT_MODE))


def build_fmu(model: ExplicitModel, destination: Path, source_hash: str) -> Path:
    """Write `destination` (an .fmu) for `model`; returns its path."""
    destination = Path(destination).resolve()
    destination.parent.mkdir(parents=True, exist_ok=True)
    dae = _dae(model)
    work = Path(tempfile.mkdtemp(prefix=f"cosim-fmu-{model.name}-"))
    try:
        with _working_directory(work):
            files = dae.export_fmu({"no_warning": True, "with_serialization": False})
            _complete_model_description(work / "modelDescription.xml", model, source_hash)
            if model.events:
                _fire_every_event(work / f"{model.name}_wrap.c")
            log = work / "compile.log"
            try:
                with _captured_output(log):
                    files = dae.compile_fmu(files, {"include_dirs": [str(fmi_headers())]})
            except RuntimeError as exc:
                errors = [line for line in log.read_text().splitlines() if "error" in line][:5]
                raise FMUBuildError(f"{model.name}: compiling the FMU failed: {exc}\n" + "\n".join(errors)) from None
            (work / "modelica-sha256.txt").write_text(source_hash + "\n")
            files["modelica-sha256.txt"] = SOURCE_HASH_ENTRY
            files = {str(work / k): v for k, v in files.items()}
        _zip(files, destination)
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return destination


def sources_hash(folder: Path) -> str:
    """SHA-256 over the Modelica package (file names and contents), the FMUs' provenance."""
    h = hashlib.sha256()
    for f in sorted(Path(folder).rglob("*")):
        if f.is_file() and f.suffix in (".mo", ".order"):
            h.update(f.relative_to(folder).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()
