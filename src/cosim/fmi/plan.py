"""The coupling plan of a scenario: its FMUs and connections, checked against the model descriptions.

Nothing is instantiated here: every FMU's modelDescription.xml is read, every connection's ends,
causalities and units are checked, and parameter values are converted to the FMU's units. All
problems are returned together, each naming its YAML key.
"""

from __future__ import annotations

import math
import re

from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path

from ..errors import FMUError
from ..units import article, parse_quantity, registry
from .description import FMU, file_sha256
from .types import BOOLEAN, FLOAT, INTEGER, STRING, scenario_value

#: the kinds of variables cosim records and connects (as floats)
NUMERIC = (FLOAT, INTEGER, BOOLEAN)

#: mechanism quantities that can feed FMU inputs (functions of the mechanism's states only) [SI unit]
MECHANISM_OUTPUTS = {"time": "s", "crank_angle": "rad", "crank_speed": "rad/s",
                     "slider_position": "m", "slider_velocity": "m/s"}
#: mechanism inputs that FMU outputs can drive [SI unit]
MECHANISM_INPUTS = {"slider_force": "N", "crank_torque": "N*m"}
#: a multi-slider machine's signals of each unit NAME, as mechanism.NAME.<signal> (its own crank angle,
#: its slider's position and velocity along its own axis; the force on that slider) [SI unit]
UNIT_OUTPUTS = {"crank_angle": "rad", "slider_position": "m", "slider_velocity": "m/s"}
UNIT_INPUTS = {"slider_force": "N"}


def mechanism_signals(spec) -> tuple[dict[str, str], dict[str, str]]:
    """The mechanism's output and input signals of a scenario's mechanism [SI unit]: a single mechanism's
    MECHANISM_OUTPUTS / _INPUTS; a multi-slider machine's shaft signals (time, crank angle and speed,
    crank torque) and each unit's `NAME.signal`."""
    units = getattr(spec.mechanism, "units", None)
    if units is None:
        return MECHANISM_OUTPUTS, MECHANISM_INPUTS
    outputs = {k: MECHANISM_OUTPUTS[k] for k in ("time", "crank_angle", "crank_speed")}
    inputs = {"crank_torque": MECHANISM_INPUTS["crank_torque"]}
    for name in units:
        outputs |= {f"{name}.{k}": u for k, u in UNIT_OUTPUTS.items()}
        inputs |= {f"{name}.{k}": u for k, u in UNIT_INPUTS.items()}
    return outputs, inputs


def _missing_mechanism_signal(spec, role: str, var: str, table: dict[str, str]) -> str:
    """Why `mechanism.var` is no `role` signal of the scenario's mechanism (names what there is)."""
    units = getattr(spec.mechanism, "units", None)
    if units is not None:
        unit, dot, signal = var.partition(".")
        own = UNIT_OUTPUTS if role == "source" else UNIT_INPUTS
        if dot and unit not in units:
            return (f"the machine has no unit {unit!r}; its units are {sorted(units)} "
                    f"(mechanism.NAME.{signal or 'signal'})")
        if not dot and var in own:
            return (f"a multi-slider machine's {var} is per unit: mechanism.NAME.{var} with NAME one of "
                    f"{sorted(units)}")
        if dot:
            return f"unit {unit!r} has no {role} signal {signal!r}; expected one of {sorted(own)}"
    return f"the mechanism has no {role} signal {var!r}; expected one of {sorted(table)}"


def pint_unit(fmu_unit: str) -> str:
    """Modelica/FMI unit string ('m3', 'J/(kg.K)', 'N.m', 'Ohm') as a pint expression."""
    if fmu_unit in ("", "1"):
        return "dimensionless"
    u = fmu_unit.replace(".", "*").replace("Ohm", "ohm")
    return re.sub(r"([A-Za-z])(-?\d+)", r"\1**\2", u)


#: pint's base dimensions in the order of FMI's base units (the radian is dimensionless to pint)
_PINT_DIMENSIONS = ("[mass]", "[length]", "[time]", "[current]", "[temperature]", "[substance]", "[luminosity]")


@dataclass(frozen=True)
class UnitMap:
    """A unit as FMI defines one: value in SI base units = factor * value + offset, and the exponents of
    kg, m, s, A, K, mol, cd (`dims`) and of rad."""

    name: str
    factor: float
    offset: float
    dims: tuple[int, ...]
    rad: int

    def same_dimension(self, other: "UnitMap") -> bool:
        return self.dims == other.dims


def unit_map(unit: str, definition: tuple | None = None) -> UnitMap | None:
    """The map of a unit: from the FMU's own unit definition when it has one (FMI's factor, offset and
    base units), else from pint for the unit's name; None for no unit or a name pint does not know."""
    if not unit or unit == "1":
        return None
    if definition is not None:
        factor, offset, *exponents = definition
        return UnitMap(unit, factor, offset, tuple(exponents[:7]), exponents[7])
    ureg = registry()
    try:
        zero = ureg.Quantity(0.0, pint_unit(unit)).to_base_units()
        one = ureg.Quantity(1.0, pint_unit(unit)).to_base_units()
    except Exception:  # pint raises several unrelated exception types
        return None
    dims = tuple(int(one.dimensionality.get(d, 0)) for d in _PINT_DIMENSIONS)
    rad = len(re.findall(r"rad(?!ian)|radian", unit)) and 1
    return UnitMap(unit, float(one.magnitude - zero.magnitude), float(zero.magnitude), dims, rad)


def convert(value, fmu_unit: str, definition: tuple | None = None) -> float:
    """A scenario value in the FMU's unit: a plain number is SI (converted from the SI base unit), a
    quantity string is converted from its unit (FMI's factor and offset when the FMU defines the unit);
    ValueError naming both when the dimensions differ."""
    q = parse_quantity(value, "a number or a quantity")  # "1e3" (YAML reads it as a string) is a plain number, SI
    target = unit_map(fmu_unit, definition)
    if isinstance(q, float):  # SI
        return q if target is None else (q - target.offset) / target.factor
    si = q.to_base_units()
    if target is None:
        if fmu_unit and fmu_unit != "1":
            raise ValueError(f"the FMU's unit {fmu_unit!r} is not known; give a plain number (SI) or a value in "
                             "a unit cosim knows")
        if not si.dimensionless:
            raise ValueError(f"the FMU variable has no unit; give a plain number, not {value!r}")
        return float(si.magnitude)
    dims = tuple(int(si.dimensionality.get(d, 0)) for d in _PINT_DIMENSIONS)
    if dims != target.dims:
        raise ValueError(f"unit mismatch: {value!r} ({q.units}) cannot be converted to the FMU's unit {fmu_unit!r}")
    magnitude = float(si.magnitude)
    if "hertz" in str(q.units) and target.rad == 1:  # pint treats the radian as dimensionless: 1 Hz = 2 pi rad/s
        magnitude *= 2 * math.pi
    return (magnitude - target.offset) / target.factor


def conversion(source_unit: str, destination_unit: str, source_definition: tuple | None = None,
               destination_definition: tuple | None = None) -> tuple[float, float]:
    """(scale, offset) taking a value in `source_unit` to `destination_unit` through SI (FMI's factor and
    offset of each; an affine map for units such as degC); (1, 0) when either has no unit. A frequency in
    Hz and an angular speed in rad/s are 2 pi apart."""
    src, dst = unit_map(source_unit, source_definition), unit_map(destination_unit, destination_definition)
    if src is None or dst is None:
        return 1.0, 0.0
    scale = src.factor / dst.factor
    offset = (src.offset - dst.offset) / dst.factor
    cycles = ("Hz" in source_unit, "Hz" in destination_unit)
    if cycles[0] and dst.rad == 1 and src.rad == 0:
        scale *= 2 * math.pi
    elif cycles[1] and src.rad == 1 and dst.rad == 0:
        scale /= 2 * math.pi
    return scale, offset


def compatible(unit_a: str, unit_b: str, definition_a: tuple | None = None, definition_b: tuple | None = None) -> bool:
    """Whether two units have the same dimension (a missing or unknown unit is compatible with anything)."""
    a, b = unit_map(unit_a, definition_a), unit_map(unit_b, definition_b)
    return a is None or b is None or a.same_dimension(b)


class Interface(str, Enum):
    """The FMI interface an FMU is coupled through."""

    MODEL_EXCHANGE = "model-exchange"
    CO_SIMULATION = "co-simulation"


@dataclass
class FMUPlan:
    name: str
    path: Path
    interface: Interface
    parameters: dict[str, float]
    start: dict[str, float]
    #: a CS FMU's communication step [s] (`communication_step`); None for Model Exchange
    step: float | None
    gas: str
    outputs: list[str]
    inputs: list[str]
    fmi_version: str
    sha256: str = ""
    #: how the user names the FMU's file where `path` is cosim's own extraction: "SYSTEM.ssp:resources/X.fmu"
    #: for a component of the scenario's system: SSP ("" for the scenario's own fmus:, whose path is the user's)
    origin: str = ""


def communication_step(given: float | None, fmu_default: float | None, output_step: float | None) -> float:
    """A CS FMU's communication step [s]: the scenario's `fmus.<name>.step` when it gives one (it may then
    exceed the output step: the samples between communication points are then said to be interpolated);
    else the FMU's own (defaultExperiment stepSize, else FMI 3 fixedInternalStepSize), but never more
    than the output step (default 1 ms), so that every sample is a communication point."""
    output = output_step or 1e-3
    if given:
        return float(given)
    return min(float(fmu_default), output) if fmu_default else output


@dataclass(frozen=True)
class Endpoint:
    owner: str  # "mechanism" or an FMU name
    variable: str

    def __str__(self) -> str:
        return f"{self.owner}.{self.variable}"


@dataclass(frozen=True)
class Connection:
    """source -> destination; the destination gets source * scale + offset (their units converted)."""

    source: Endpoint
    destination: Endpoint
    scale: float = 1.0
    offset: float = 0.0


@dataclass
class CouplingPlan:
    fmus: list[FMUPlan] = field(default_factory=list)  # in evaluation order (upstream first)
    connections: list[Connection] = field(default_factory=list)
    record: dict[str, list[str]] = field(default_factory=dict)
    #: whether connections form a cycle between FMU outputs and inputs (evaluated to a fixed point)
    cyclic: bool = False
    #: the cycles through direct feed-through (algebraic loops), each as its chain of signals
    algebraic_loops: list[list[str]] = field(default_factory=list)

    #: per FMU and recorded array variable, the elements to record (None: all of them)
    record_elements: dict[str, dict[str, set[str] | None]] = field(default_factory=dict)

    def recorded_elements(self, fmu: str, variable: str, elements: list[str]) -> list[int]:
        """The positions of the elements of a recorded variable that are kept (all, unless `record:` named
        single elements of an array)."""
        chosen = self.record_elements.get(fmu, {}).get(variable)
        return [k for k, e in enumerate(elements) if chosen is None or e in chosen]

    def inputs_of(self, owner: str) -> list[Connection]:
        return [c for c in self.connections if c.destination.owner == owner]

    def by_name(self, name: str) -> FMUPlan:
        return next(f for f in self.fmus if f.name == name)


def _typed_value(value, info):
    """A scenario's parameter or start value in the FMU's terms: a float in its unit, an integer, a bool
    or a string; for an FMI 3 array a (possibly nested) list of its elements, row-major, each converted."""
    def convert_one(x):
        number = convert(x, info.unit, info.unit_base) if info.kind == FLOAT else scenario_value(x, info.type, info.items)
        _check_range(number, info)
        return number

    if not info.shape:
        if isinstance(value, (list, tuple)):
            raise ValueError(f"a scalar {info.type} variable takes one value, not a list")
        return convert_one(value)
    flat = _flatten(value)
    if flat is None or len(flat) != info.size:
        raise ValueError(f"an array of shape {list(info.shape)} takes a list of {info.size} values (row-major), "
                         f"got {value!r}")
    return [convert_one(x) for x in flat]


def _element_name(text: str) -> str:
    """An array element's name in cosim's form: y[2], m[1, 2] (spaces after commas, as recorded)."""
    base, _, rest = text.partition("[")
    return f"{base}[{', '.join(i.strip() for i in rest.rstrip(']').split(','))}]"


def _check_range(number, info) -> None:
    """ValueError when a value (in the FMU's unit) lies outside the variable's min/max."""
    if isinstance(number, bool) or not isinstance(number, (int, float)):
        return
    low, high = info.min, info.max
    if (low is not None and number < low) or (high is not None and number > high):
        unit = f" {info.unit}" if info.unit else ""
        show = lambda x: f"{x:.10g}" if isinstance(x, float) else str(x)
        raise ValueError(f"{show(number)}{unit} is outside the variable's range [{'-inf' if low is None else show(low)}, "
                         f"{'inf' if high is None else show(high)}]{unit}")


def _flatten(value, depth: int = 0) -> list | None:
    if not isinstance(value, (list, tuple)) or depth > 8:
        return None
    flat = []
    for x in value:
        if isinstance(x, (list, tuple)):
            inner = _flatten(x, depth + 1)
            if inner is None:
                return None
            flat += inner
        else:
            flat.append(x)
    return flat


def _fixed_step_problems(fixed_steps: dict[str, float], duration: float | None) -> list[str]:
    """A CS FMU without canHandleVariableCommunicationStepSize is stepped at one constant step: every such
    FMU must have the same one, and the duration must be a whole number of it."""
    problems = []
    if len(set(fixed_steps.values())) > 1:
        problems.append(f"fmus: {sorted(fixed_steps)} cannot change their communication step "
                        f"(canHandleVariableCommunicationStepSize false) and have different ones "
                        f"{[fixed_steps[n] for n in sorted(fixed_steps)]} s; give them one fmus.<name>.step")
    for name, step in fixed_steps.items():
        count = duration / step if duration else 0.0
        if duration and abs(count - round(count)) > 1e-9 * max(1.0, count):
            problems.append(f"fmus.{name}.step: the FMU cannot change its communication step "
                            f"(canHandleVariableCommunicationStepSize false), so simulation.duration "
                            f"({duration:g} s) must be a whole number of its steps ({step:g} s)")
    return problems


def _self_wired(plan: CouplingPlan, name: str) -> bool:
    return any(c.source.owner == name for c in plan.inputs_of(name))


def _algebraic_loops(plan: CouplingPlan, loaded: dict) -> list[list[str]]:
    """The cycles of the signal graph: a connection goes from its source to its destination, an FMU input
    to each output that depends on it directly (the model structure's dependencies; all of them when the
    FMU does not say). The mechanism's inputs act on its accelerations only, so it breaks every loop."""
    edges: dict[str, set[str]] = {}
    for c in plan.connections:
        edges.setdefault(str(c.source), set()).add(str(c.destination))
    for f in plan.fmus:
        fmu = loaded.get(f.name)
        if fmu is None:
            continue
        for output, deps in fmu.feedthrough.items():
            for u in (f.inputs if deps is None else deps):
                edges.setdefault(f"{f.name}.{u}", set()).add(f"{f.name}.{output}")
    loops, state, stack = [], {}, []

    def visit(node: str) -> None:  # depth-first search; each back edge closes one cycle
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                loops.append(stack[stack.index(nxt):] + [nxt])
            elif nxt not in state:
                visit(nxt)
        stack.pop()
        state[node] = 2

    for node in sorted(edges):
        if node not in state:
            visit(node)
    return loops


def resolve_path(path: str, scenario_dir: Path) -> Path | None:
    """A relative FMU path is looked up beside the scenario file, then in its parent folders, then
    in the working directory (so committed scenarios can name fmus/X.fmu from the repository root)."""
    p = Path(path)
    if p.is_absolute():
        return p if p.is_file() else None
    for base in [scenario_dir, *scenario_dir.resolve().parents, Path.cwd()]:
        if (base / p).is_file():
            return base / p
    return None


def _platforms(path: Path) -> list[str]:
    import fmpy
    try:
        return list(fmpy.supported_platforms(str(path)))
    except Exception:
        return []


def _split(endpoint: str) -> tuple[str, str] | None:
    owner, sep, var = endpoint.partition(".")
    return (owner, var) if sep and owner and var else None


def build_plan(spec, scenario_dir: Path, system=None) -> tuple[CouplingPlan | None, list[str]]:
    """Check a scenario's fmus/connections/record keys; returns the plan (or None) and the problems.
    `system`: the checked SSP system of the scenario's `system:` key (cosim.ssp.SspPlan), whose FMUs,
    parameters (already in their variables' units and types) and connections (with their SSP
    transformations) join the scenario's."""
    from ..scenario.schema import FMUSpec
    problems: list[str] = []
    plan = CouplingPlan()
    loaded: dict[str, FMU] = {}
    fixed_steps: dict[str, float] = {}  # CS FMUs that cannot change their communication step
    interface = "co-simulation" if spec.simulation.master == "fixed-step" else "auto"
    # a component with implementation="CoSimulation" is co-simulated, one with an osp:StepSizeHint too, at that step
    imported = {} if system is None else {
        name: FMUSpec(path=str(path), interface="co-simulation" if name in system.co_simulated else interface,
                      step=system.step_hints.get(name))
        for name, path in system.fmus.items()}
    units = getattr(spec.mechanism, "units", None) or {}
    for name in imported:
        if name in units:  # both prefix series and metrics (NAME.slider_force): one namespace
            problems.append(f"system: component {name!r} of {spec.system} clashes with mechanism.units.{name} of the "
                            f"multi-slider machine (a unit and an FMU both named {name!r} prefix the same series "
                            "and metrics); rename the component or the unit")
        elif name in spec.fmus or "." in name or name == "mechanism":
            problems.append(f"system: component {name!r} " + (f"clashes with fmus.{name}" if name in spec.fmus else
                            "cannot be an FMU name here (a nested system's component, or 'mechanism')"))
    if problems:
        return None, problems
    for name, fs in list(spec.fmus.items()) + list(imported.items()):
        key = f"fmus.{name}" if name not in imported else f"system: component {name!r}"
        if "." in name or name == "mechanism":
            problems.append(f"{key}: an FMU name may not contain '.' or be 'mechanism'")
            continue
        path = resolve_path(fs.path, scenario_dir)
        if path is None:
            problems.append(f"{key}.path: FMU file not found: {fs.path}")
            continue
        try:
            fmu = FMU(path, name)
        except FMUError as exc:
            problems.append(f"{key}.path: {exc}")
            continue
        loaded[name] = fmu
        if not fmu.supports_model_exchange and not fmu.supports_co_simulation:
            only = ("only FMI 3 Scheduled Execution, which cosim does not run"
                    if getattr(fmu.description, "scheduledExecution", None) is not None else "no interface cosim runs")
            problems.append(f"{key}.path: {fs.path} has {only}; cosim needs Model Exchange or Co-Simulation")
            continue
        if fs.interface == "auto":
            interface = Interface.MODEL_EXCHANGE if fmu.supports_model_exchange else Interface.CO_SIMULATION
        else:
            interface = Interface(fs.interface)
        if interface is Interface.MODEL_EXCHANGE and not fmu.supports_model_exchange:
            problems.append(f"{key}.interface: {fs.path} has no Model Exchange interface")
        if interface is Interface.CO_SIMULATION and not fmu.supports_co_simulation:
            problems.append(f"{key}.interface: {fs.path} has no Co-Simulation interface")
        platforms = _platforms(path)
        import fmpy  # the FMU stack loads only for scenarios with FMUs (start-up time)
        if fmpy.platform not in platforms and fmpy.platform_tuple not in platforms:
            problems.append(f"{key}.path: {fs.path} has no binary for this platform ({fmpy.platform}); it has "
                            f"{sorted(p for p in platforms if p != 'c-code') or 'none'}")
        params, starts = {}, {}
        for group, values, wanted, target in (("parameters", fs.parameters, ("parameter",), params),
                                              ("start", fs.start, ("local", "input", "output"), starts)):
            for var, value in values.items():
                info = fmu.variables.get(var)
                if info is None:
                    problems.append(f"{key}.{group}.{var}: {fs.path} has no variable {var!r}")
                    continue
                if info.causality not in wanted:
                    problems.append(f"{key}.{group}.{var}: is {article(info.causality)} "
                                    f"{info.causality} of the FMU, expected {' or '.join(wanted)}")
                    continue
                if info.kind is None:
                    problems.append(f"{key}.{group}.{var}: is {article(info.type)} {info.type}"
                                    f"{' array' if info.shape else ''} variable, which cosim cannot set")
                    continue
                if (group == "start" and info.causality != "input" and interface is Interface.MODEL_EXCHANGE
                        and info.variability == "continuous"
                        and not set(info.element_names()) <= set(fmu.state_names)):
                    problems.append(f"{key}.start.{var}: not a state of the FMU; a Model Exchange start value is "
                                    f"given for an input, a continuous state ({fmu.state_names}) or a discrete "
                                    "variable")
                    continue
                try:
                    target[var] = _typed_value(value, info)
                except ValueError as exc:
                    problems.append(f"{key}.{group}.{var}: {exc}")
        if fs.gas.startswith("coolprop"):
            needed = ("R", "gamma") + (("cp_a1", "cp_a2", "cp_a3", "T_ref") if fs.gas == "coolprop" else ())
            missing = [v for v in needed if fmu.variables.get(v) is None]
            if missing:
                problems.append(f"{key}.gas: {fs.gas} needs parameters {list(needed)}; {fs.path} lacks {missing}"
                                + ("; gas: coolprop-constant sets R and gamma only" if fs.gas == "coolprop" else ""))
        # every numeric output (Float, Integer, Enumeration, Boolean) is recorded and connectable as a float
        outputs = [n for n in fmu.names("output") if fmu.variables[n].kind in NUMERIC]
        if fs.step is not None and interface is Interface.MODEL_EXCHANGE:
            problems.append(f"{key}.step: the FMU runs as Model Exchange, in the solve, with no communication "
                            "step; remove step or give interface: co-simulation")
        step = (communication_step(fs.step, fmu.default_step, spec.simulation.output_step)
                if interface is Interface.CO_SIMULATION else None)
        if name in imported:
            params.update(system.parameters.get(name, {}))
        plan.fmus.append(FMUPlan(name, path, interface, params, starts, step, fs.gas,
                                 outputs, fmu.names("input"), fmu.fmi_version, file_sha256(path),
                                 system.origin(name) if name in imported else ""))
        if interface is Interface.CO_SIMULATION and not fmu.variable_step:
            fixed_steps[name] = step
        fmu.close()
    problems += _fixed_step_problems(fixed_steps, spec.simulation.duration)

    destinations: dict[str, int] = {}
    mechanism_outputs, mechanism_inputs = mechanism_signals(spec)
    for index, (src, dst) in enumerate(spec.connections):
        key = f"connections[{index}]"
        ends = []
        for role, text, table, causality in (("source", src, mechanism_outputs, "output"),
                                             ("destination", dst, mechanism_inputs, "input")):
            parts = _split(text)
            if parts is None:
                problems.append(f"{key}: {role} {text!r}: expected OWNER.VARIABLE (mechanism or an FMU name)")
                ends.append(None)
                continue
            owner, var = parts
            if owner == "mechanism":
                if var not in table:
                    problems.append(f"{key}: {text!r}: {_missing_mechanism_signal(spec, role, var, table)}")
                    ends.append(None)
                    continue
                ends.append((Endpoint(owner, var), table[var]))
                continue
            if owner not in spec.fmus and owner not in imported:
                problems.append(f"{key}: {text!r}: no FMU named {owner!r} in fmus"
                                + (" nor in the system's components" if imported else ""))
                ends.append(None)
                continue
            if owner not in loaded:
                ends.append(None)  # the FMU's own problem is reported already
                continue
            info = loaded[owner].variables.get(var)
            if info is None:
                problems.append(f"{key}: {text!r}: FMU {owner!r} has no variable {var!r}")
                ends.append(None)
                continue
            if info.causality != causality:
                problems.append(f"{key}: {text!r}: causality mismatch, {var!r} is {article(info.causality)} "
                                f"{info.causality} of FMU {owner!r}, a {role} must be an {causality}")
                ends.append(None)
                continue
            if info.kind not in NUMERIC or info.shape:
                problems.append(f"{key}: {text!r}: is {article(info.type)} {info.type}"
                                f"{' array' if info.shape else ''} variable, which cosim cannot connect"
                                f"{' (connections are scalar; record: takes arrays)' if info.shape else ''}")
                ends.append(None)
                continue
            ends.append((Endpoint(owner, var), info.unit, info))
        if None in ends:
            continue
        (s_end, s_unit, *s_info), (d_end, d_unit, *d_info) = ends
        s_base = s_info[0].unit_base if s_info else None
        d_base = d_info[0].unit_base if d_info else None
        s_kind = s_info[0].kind if s_info else FLOAT  # the mechanism's signals are floats
        d_kind = d_info[0].kind if d_info else FLOAT
        if d_kind != FLOAT and s_kind != d_kind:
            s_type = s_info[0].type if s_info else "Float64 (the mechanism's)"
            problems.append(f"{key}: type mismatch, {s_end} is {article(s_type)} {s_type} but "
                            f"{d_end} is {article(d_info[0].type)} {d_info[0].type} input; an "
                            f"{d_kind} input takes an {d_kind} output only")
            continue
        if not compatible(s_unit, d_unit, s_base, d_base):
            problems.append(f"{key}: unit mismatch, {s_end} is in {s_unit!r} but {d_end} expects {d_unit!r}")
            continue
        if str(d_end) in destinations and d_end.owner != "mechanism":
            problems.append(f"{key}: {d_end} is already driven by connections[{destinations[str(d_end)]}]")
            continue
        destinations[str(d_end)] = index
        plan.connections.append(Connection(s_end, d_end, *conversion(s_unit, d_unit, s_base, d_base)))
        if d_end.owner in spec.fmus and d_end.variable in spec.fmus[d_end.owner].start:  # a key that cannot act
            problems.append(f"fmus.{d_end.owner}.start.{d_end.variable}: {d_end} is set by {key} before the first "
                            "outputs are read, so a start value cannot act; remove it (or the connection)")

    for c in (system.connections if system is not None else []):  # the SSP's own, with their transformations
        source, destination = Endpoint(*c.source), Endpoint(*c.destination)
        info = loaded[source.owner].variables.get(source.variable) if source.owner in loaded else None
        if info is not None and info.kind == STRING:
            problems.append(f"system: the String connection {source} -> {destination} runs in `cosim run` of the SSP "
                            "alone (the fixed-step master); a scenario connects numbers")
            continue
        if str(destination) in destinations:
            problems.append(f"system: {destination} is driven by the SSP and by connections[{destinations[str(destination)]}]")
            continue
        destinations[str(destination)] = -1
        plan.connections.append(Connection(source, destination, c.factor, c.offset))
    if spec.drive.type != "torque" and any(c.destination.variable == "crank_torque" for c in plan.connections):
        problems.append("connections: mechanism.crank_torque is driven, but drive.type is "
                        f"{spec.drive.type!r}; use drive: {{type: torque}}")
    # FMU evaluation order: an FMU whose inputs come from another FMU's outputs comes after it; FMUs in a
    # cycle of connections (an output wired back, to its own FMU or through others) are evaluated
    # together, repeatedly, until their signals settle (CoupledSystem.update)
    order, pending = [], {f.name for f in plan.fmus}
    while pending:
        ready = [n for n in pending if all(c.source.owner not in pending or c.source.owner == n and not _self_wired(plan, n)
                                           for c in plan.inputs_of(n))]
        if not ready:
            plan.cyclic = True
            order += sorted(pending)
            break
        order += sorted(ready)
        pending -= set(ready)
    plan.fmus = [plan.by_name(n) for n in order]
    plan.algebraic_loops = _algebraic_loops(plan, loaded)

    record = spec.record
    for f in plan.fmus:
        plan.record[f.name] = list(f.outputs)
    if record is not None:
        plan.record = {f.name: [] for f in plan.fmus}
        for i, item in enumerate(record):
            parts = _split(item)
            if parts is None or parts[0] not in plan.record:
                problems.append(f"record[{i}]: {item!r}: expected FMU.VARIABLE of a declared FMU")
                continue
            fmu_name, var = parts
            variables = loaded[fmu_name].variables if fmu_name in loaded else {}
            info, element = variables.get(var), None
            if info is None:  # one element of an FMI 3 array, y[2] or m[1, 2]
                base = var.split("[", 1)[0]
                array = variables.get(base)
                if array is not None and array.shape and _element_name(var) in array.element_names():
                    info, element, var = array, _element_name(var), base
            if info is None:
                problems.append(f"record[{i}]: {item!r}: FMU {fmu_name!r} has no variable {var!r}")
                continue
            if info.kind not in NUMERIC:
                problems.append(f"record[{i}]: {item!r}: is {article(info.type)} {info.type}"
                                f"{' array' if info.shape else ''} variable; cosim records numbers (Float, Integer, "
                                "Enumeration, Boolean) as floats")
                continue
            if var not in plan.record[fmu_name]:
                plan.record[fmu_name].append(var)
            chosen = plan.record_elements.setdefault(fmu_name, {})
            if element is None:
                chosen[var] = None  # every element
            elif chosen.get(var, set()) is not None:
                chosen.setdefault(var, set()).add(element)
    if problems:
        return None, problems
    return plan, []
