"""An FMU archive and its model description, read once: variables (typed, with units), states.

`FMU` reads modelDescription.xml, extracts the archive into a temporary folder when an instance
is first needed and removes it on close (use it as a context manager). Instances (Model Exchange,
Co-Simulation) are in `cosim.fmi.instance`.
"""

from __future__ import annotations

import hashlib
import math
import os
import shutil
import tempfile
import zipfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

from ..errors import FMUError
from ..safezip import archive_problem, extract


def file_sha256(path: Path) -> str:
    """SHA-256 of a file, read in blocks."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


#: the base units of an FMI unit definition, in order
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@dataclass(frozen=True)
class VariableInfo:
    name: str
    value_reference: int
    causality: str
    variability: str
    unit: str
    description: str
    start: float | None
    type: str = "Real"  # FMI 2: Real, Integer, Boolean, String, Enumeration; FMI 3: Float64, Int32, ...
    #: FMI 3 array dimensions (empty for a scalar; None for an array whose size cosim cannot resolve)
    shape: tuple | None = ()
    #: an Enumeration's items, name -> value
    items: dict | None = None
    #: the FMU's definition of `unit` (UnitDefinitions): (factor, offset, exponents of kg, m, s, A, K,
    #: mol, cd, rad), value in base units = factor * value + offset; None without one
    unit_base: tuple | None = None
    #: the variable's range (its own min/max, else its declared type's), in the FMU's unit; None if open
    min: float | None = None
    max: float | None = None
    #: FMI's initial (exact, approx, calculated; the standard's default where the description gives none)
    initial: str | None = None

    @property
    def is_float64(self) -> bool:
        return self.type in ("Real", "Float64") and not self.shape

    @property
    def kind(self) -> str | None:
        """float, integer, boolean, string (`cosim.fmi.types`), or None for what cosim does not handle
        (Binary, Clock, arrays of unresolved size)."""
        from .types import kind
        return None if self.shape is None else kind(self.type)

    @property
    def size(self) -> int:
        """Number of values: 1 for a scalar, the product of the dimensions for an array."""
        n = 1
        for d in self.shape or ():
            n *= d
        return n

    def element_names(self) -> list[str]:
        """The variable's name, or for an array one name per element, row-major, 1-based: x[1], x[2, 1]."""
        if not self.shape:
            return [self.name]
        import itertools
        return [f"{self.name}[{', '.join(str(i + 1) for i in index)}]"
                for index in itertools.product(*(range(d) for d in self.shape))]


#: FMUs kept open for many runs inside `shared_fmus`, by file (path, size, modification time) and name
_shared: dict[tuple, "FMU"] | None = None


@contextmanager
def shared_fmus():
    """Within this block an FMU file is read and extracted once and kept for every run (a sweep's
    points): `FMU(...)` returns the kept one and closing it does nothing until the block ends. A
    process forked inside the block inherits the kept FMUs. Nested blocks share the outer one."""
    global _shared
    if _shared is not None:
        yield
        return
    _shared = {}
    owner = os.getpid()
    try:
        yield
    finally:
        kept, _shared = _shared, None
        if os.getpid() == owner:  # a forked child leaves the parent's folders alone
            for fmu in kept.values():
                fmu.release()


def extract_shared() -> None:
    """Extract every FMU kept by `shared_fmus` now (before worker processes fork)."""
    for fmu in (_shared or {}).values():
        fmu.unzipped()


#: model descriptions read in this process, by file (path, size, modification time): the plan and the
#: run read the same FMU, and a sweep or `reproduce` reads it once (at most this many are kept)
_DESCRIPTIONS: dict[tuple, object] = {}
MAX_DESCRIPTIONS = 32


def _model_description(path: Path):
    """fmpy's model description of an FMU file, parsed once per file version (it is not modified)."""
    from fmpy import read_model_description  # the FMU stack loads only for scenarios with FMUs
    stat = path.stat()
    key = (str(path.resolve()), stat.st_size, stat.st_mtime_ns)
    if key not in _DESCRIPTIONS:
        if len(_DESCRIPTIONS) >= MAX_DESCRIPTIONS:
            _DESCRIPTIONS.pop(next(iter(_DESCRIPTIONS)))
        _DESCRIPTIONS[key] = read_model_description(str(path))
    return _DESCRIPTIONS[key]


#: the most elements cosim accepts in one array variable (its buffers are preallocated)
MAX_ARRAY_ELEMENTS = 100_000


def _shape(variable, by_reference: dict) -> tuple | None:
    """An FMI 3 array's dimensions: each a fixed start or the start of the structural parameter it names
    (cosim does not change structural parameters); None when one cannot be resolved or the array has
    more than MAX_ARRAY_ELEMENTS elements (then the variable is refused, named, where a scenario uses it)."""
    shape = []
    for d in getattr(variable, "dimensions", None) or ():
        size = d.start
        if size is None and d.valueReference is not None and d.valueReference in by_reference:
            size = by_reference[d.valueReference].start
        try:
            shape.append(int(size))
        except (TypeError, ValueError):
            return None
        if shape[-1] < 0:
            return None
    total = 1
    for d in shape:
        total *= d
    return tuple(shape) if total <= MAX_ARRAY_ELEMENTS else None


def _bound(variable, declared, side: str) -> float | None:
    """A variable's min or max (its own, else its declared type's) as a number; None when it has none."""
    for source in (variable, declared):
        text = getattr(source, side, None) if source is not None else None
        if text is not None:
            try:
                return int(text) if str(text).lstrip("+-").isdigit() else float(text)
            except (TypeError, ValueError):
                return None
    return None


def _archive_problem(path: Path) -> str | None:
    """The FMU archive's first unsafe entry (cosim.safezip: zip-slip, a link, a name that runs through
    another entry, a bomb), None when it is safe or not a zip (fmpy then says what it is)."""
    try:
        with zipfile.ZipFile(path) as archive:
            return archive_problem(archive)
    except (zipfile.BadZipFile, OSError):
        return None


def _declared_version(path: Path) -> str | None:
    """The fmiVersion attribute modelDescription.xml declares (read from its first 64 KiB, no XML parser),
    None when there is none to read (fmpy then says what is wrong)."""
    import re
    try:
        with zipfile.ZipFile(path) as archive, archive.open("modelDescription.xml") as fh:
            head = fh.read(65536).decode("utf-8", "replace")
    except (KeyError, zipfile.BadZipFile, OSError, RuntimeError):
        return None
    match = re.search(r"<fmiModelDescription\b[^>]*?\bfmiVersion\s*=\s*[\"']([^\"']{1,20})[\"']", head)
    return match.group(1) if match else None


def _reason(exc: Exception) -> str:
    """Why fmpy could not read a model description, whole and on one line: fmpy's ValidationError lists
    its problems one a line (they are joined with '; '), another error is its text with its lines joined."""
    problems = getattr(exc, "problems", None)
    if problems:
        text = "modelDescription.xml is not valid: " + "; ".join(" ".join(str(p).split()).rstrip(".") for p in problems)
    else:
        text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 2000 else text[:2000] + " ..."


class FMU:
    """An FMU archive: its model description and extracted binaries. Close it to clean up."""

    def __new__(cls, path: str | Path, name: str | None = None):
        if _shared is None:
            return super().__new__(cls)
        p = Path(path)
        try:
            stat = p.stat()
            key = (str(p.resolve()), stat.st_size, stat.st_mtime_ns, name or p.stem)
        except OSError:
            return super().__new__(cls)  # not a file: __init__ says so
        if key not in _shared:
            fmu = super().__new__(cls)
            fmu.__init__(path, name)
            fmu._kept = True
            _shared[key] = fmu
        return _shared[key]

    def __init__(self, path: str | Path, name: str | None = None):
        if getattr(self, "_kept", False):
            return  # a kept FMU (shared_fmus), already read
        self.path = Path(path)
        self.name = name or self.path.stem
        if not self.path.is_file():
            raise FMUError(self.name, f"file not found: {self.path}")
        problem = _archive_problem(self.path)
        if problem:
            raise FMUError(self.name, f"{self.path}: {problem}; refused, nothing extracted")
        version = _declared_version(self.path)  # before fmpy's validation, which an FMI 1.0 FMU may fail
        if version is not None and not version.startswith(("2.", "3.")):
            raise FMUError(self.name, f"{self.path} is an FMI {version} FMU: FMI {version} is not supported "
                           "(FMI 2.0 and 3.0 are)")
        try:
            self.description = _model_description(self.path)
        except Exception as exc:
            raise FMUError(self.name, f"cannot read {self.path}: {_reason(exc)}") from None
        md = self.description
        self.fmi_version = md.fmiVersion.split(".")[0]
        definitions = {}
        for u in getattr(md, "unitDefinitions", None) or []:
            b = u.baseUnit
            if b is not None:
                if not (math.isfinite(float(b.factor)) and float(b.factor) != 0 and math.isfinite(float(b.offset))):
                    raise FMUError(self.name, f"cannot read {self.path}: unit {u.name!r}: BaseUnit factor="
                                              f"{b.factor!r} offset={b.offset!r}; the factor must be finite and not "
                                              "zero, the offset finite")
                definitions[u.name] = (float(b.factor), float(b.offset), *(int(getattr(b, e) or 0) for e in BASE_UNITS))
        self.variables: dict[str, VariableInfo] = {}
        by_reference = {v.valueReference: v for v in md.modelVariables}
        for v in md.modelVariables:
            start = None
            try:
                start = float(v.start) if v.start is not None else None
            except (TypeError, ValueError):
                pass
            declared = getattr(v, "declaredType", None)
            unit = v.unit or (getattr(declared, "unit", None) if declared is not None else None) or ""
            items = {i.name: int(i.value) for i in getattr(declared, "items", None) or []} or None
            self.variables[v.name] = VariableInfo(v.name, v.valueReference, v.causality or "local",
                                                  v.variability or "continuous", unit,
                                                  v.description or "", start, v.type or "Real",
                                                  _shape(v, by_reference), items, definitions.get(unit),
                                                  *(_bound(v, declared, side) for side in ("min", "max")),
                                                  getattr(v, "initial", None))
        #: direct feed-through from the model structure: output -> the inputs it depends on directly, or
        #: None when the FMU does not say (then every input, conservatively)
        inputs = {n for n, v in self.variables.items() if v.causality == "input"}
        self.feedthrough: dict[str, set[str] | None] = {}
        for unknown in md.outputs:
            deps = unknown.dependencies
            self.feedthrough[unknown.variable.name] = None if deps is None else {d.name for d in deps if d.name in inputs}
        # the continuous states, counted by their dimensions (an FMI 3 array state x[3] is three states),
        # named per element (x[1], x[2], x[3])
        self.state_names = []
        for d in md.derivatives:
            state = d.variable.derivative if d.variable.derivative is not None else d.variable
            info = self.variables.get(state.name)
            if info is None or info.shape is None:
                raise FMUError(self.name, f"state {state.name!r} has dimensions cosim cannot resolve")
            self.state_names += info.element_names()
        self.state_count = len(self.state_names)
        #: state-event indicators of the Model Exchange interface
        self.event_indicators = int(md.numberOfEventIndicators or 0)
        experiment = md.defaultExperiment
        #: where the FMU's default experiment starts [s]: the FMU's time is the run's time plus this
        self.start_time = float(experiment.startTime) if experiment is not None and experiment.startTime else 0.0
        #: the FMU's own communication step (defaultExperiment stepSize), if it gives one [s]
        cs = md.coSimulation
        fixed_internal = getattr(cs, "fixedInternalStepSize", None) if cs is not None else None
        #: the FMU's own communication step: defaultExperiment stepSize, else FMI 3's fixedInternalStepSize [s]
        self.default_step = (float(experiment.stepSize) if experiment is not None and experiment.stepSize
                             else float(fixed_internal) if fixed_internal else None)
        #: whether the Co-Simulation interface accepts a communication step that changes (FMI's
        #: canHandleVariableCommunicationStepSize, false unless declared)
        self.variable_step = bool(getattr(cs, "canHandleVariableCommunicationStepSize", False)) if cs is not None else False
        self._dir: Path | None = None

    # ----------------------------------------------------------------- variables
    def names(self, causality: str) -> list[str]:
        return [n for n, v in self.variables.items() if v.causality == causality]

    def variable(self, name: str) -> VariableInfo:
        try:
            return self.variables[name]
        except KeyError:
            raise FMUError(self.name, f"has no variable {name!r}") from None

    @property
    def kept(self) -> bool:
        """Whether this FMU is kept open by `shared_fmus` (its folder outlives the run)."""
        return getattr(self, "_kept", False)

    @property
    def supports_model_exchange(self) -> bool:
        return self.description.modelExchange is not None

    @property
    def supports_co_simulation(self) -> bool:
        return self.description.coSimulation is not None

    # ----------------------------------------------------------------- life cycle
    def _unzipped(self) -> Path:
        if self._dir is None:
            # the name only as a hint in the folder's name: an SSP name may hold '/' or '..'
            tag = "".join(ch if ch.isalnum() or ch in "_-" else "_" for ch in self.name)[:40]
            self._dir = Path(tempfile.mkdtemp(prefix=f"cosim-{tag}-"))
            try:
                with zipfile.ZipFile(self.path) as archive:
                    problem = extract(archive, self._dir)
            except Exception as exc:
                raise FMUError(self.name, f"cannot extract {self.path}: {exc}") from None
            if problem:
                raise FMUError(self.name, f"{self.path}: {problem}; refused")
        return self._dir

    def close(self) -> None:
        if not self.kept:
            self.release()

    def release(self) -> None:
        """Remove the extracted archive (also for a kept FMU)."""
        if self._dir is not None:
            shutil.rmtree(self._dir, ignore_errors=True)
            self._dir = None

    def __enter__(self) -> "FMU":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def unzipped(self) -> Path:
        """The extracted archive (extracted on first use)."""
        return self._unzipped()
