"""Reading a System Structure Description (SSP 1.0 and 2.0, SystemStructure.ssd) into plain records.

What is read: the system's components (FMUs) with their `source` inside the archive or beside it,
their connectors (kind, type, unit), the connections with their linear transformations and the unit
conversion SSP prescribes where the connectors' units differ (`suppressUnitConversion` turns it
off), parameter bindings from `.ssv` files and inline `ssv:ParameterSet`s with their units, their
`prefix` (prepended to the set's names) and parameter mappings (`ssd:ParameterMapping`: an inline
`ssm:ParameterMapping` or an `.ssm` file, with the mapping entries' transformations), the unit
definitions, the default experiment with libcosim's fixed-step annotation (`osp:FixedStepAlgorithm
baseStepSize`), and cosim's own annotation (the scenario an export keeps). One level of `ssd:System`
nesting is flattened (its components are named `Subsystem.Component`; connections through the
subsystem's connectors are joined, their transformations composed). What cannot be honoured is one
SspError naming the element: deeper nesting, referenced SSDs or SSPs as components, signal
dictionaries, mapping transformations on connections, a source that is not there.

SSP 1.0 files are validated against fmpy's SSP 1.0 schemas first; SSP 2.0 (the same namespaces,
version 2.x) has no schema in fmpy, so it is checked element by element as it is read.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field, replace
from pathlib import Path, PurePosixPath
from urllib.parse import unquote, urlparse

from .archive import SspError, parse_xml

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon",
      "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
      "ssm": "http://ssp-standard.org/SSP1/SystemStructureParameterMapping",
      "ssb": "http://ssp-standard.org/SSP1/SystemStructureSignalDictionary",
      "osp": "http://opensimulationplatform.com/SSP/OSPAnnotations"}
#: the annotation type of cosim's own data in an SSD (the scenario an export keeps)
COSIM_ANNOTATION = "io.github.cosim"
OSP_ANNOTATION = "com.opensimulationplatform"
FMU_TYPE = "application/x-fmu-sharedlibrary"
#: connector and parameter types cosim connects (SSP 1.0 names and SSP 2.0's FMI 3 names)
FLOAT_TYPES = ("Real", "Float64", "Float32")
INTEGER_TYPES = ("Integer", "Int8", "UInt8", "Int16", "UInt16", "Int32", "UInt32", "Int64", "UInt64")
TYPES = FLOAT_TYPES + INTEGER_TYPES + ("Boolean", "String", "Enumeration", "Binary")
#: SI base units of an ssc:BaseUnit, in FMI's order, and the radian
BASE_UNITS = ("kg", "m", "s", "A", "K", "mol", "cd", "rad")


@dataclass(frozen=True)
class SspUnit:
    """An ssc:Unit: value in SI = factor * value + offset, with the base-unit exponents (BASE_UNITS)."""

    name: str
    factor: float = 1.0
    offset: float = 0.0
    exponents: tuple[int, ...] = (0,) * 8

    @property
    def definition(self) -> tuple:
        """As cosim.fmi.plan reads an FMU's unit definition: (factor, offset, kg, m, s, A, K, mol, cd, rad)."""
        return (self.factor, self.offset, *self.exponents)


@dataclass(frozen=True)
class SspConnector:
    name: str
    kind: str  # input, output, parameter, calculatedParameter, inout, structuralParameter, local
    type: str  # one of TYPES, or "" when the connector gives none
    unit: str | None = None


@dataclass(frozen=True)
class SspParameter:
    """A bound parameter value: the component's variable `name`, its SSV type, value and unit."""

    name: str
    type: str
    value: float | int | bool | str
    unit: str | None
    where: str  # the element it comes from, for messages
    #: a parameter mapping's linear transformation (factor, offset), applied after the value is converted
    #: into its target's unit (SSP 1.0 7.1.1 suppressUnitConversion, 4.5.2.1); None: none left to apply
    transform: tuple[float, float] | None = None


@dataclass(frozen=True)
class SspComponent:
    name: str  # "Subsystem.Component" for a component of a nested system
    source: str
    path: Path
    connectors: dict[str, SspConnector]
    parameters: tuple[SspParameter, ...] = ()
    #: libcosim's osp:StepSizeHint [s]: the component's own communication step (a multiple of the base step)
    step_hint: float | None = None
    #: the FMU implementation the SSD asks for: "any", "ModelExchange" or "CoSimulation"
    implementation: str = "any"


@dataclass(frozen=True)
class SspConnection:
    """A connection between two components' connectors, with its transformation: destination value =
    factor * source value + offset (the unit conversion, then the linear transformation: SSP 1.0,
    ssc:LinearTransformation, "the value of source is already converted to the target unit")."""

    start: tuple[str, str]
    end: tuple[str, str]
    factor: float = 1.0
    offset: float = 0.0
    where: str = ""


@dataclass(frozen=True)
class SspSystem:
    name: str
    version: str
    path: Path
    folder: Path
    components: tuple[SspComponent, ...]
    connections: tuple[SspConnection, ...]
    units: dict[str, SspUnit] = field(default_factory=dict)
    start_time: float = 0.0
    stop_time: float | None = None
    #: libcosim's fixed step (osp:FixedStepAlgorithm baseStepSize) [s]
    step: float | None = None
    #: cosim's annotation: the scenario an export keeps (YAML text), or None
    cosim_scenario: str | None = None
    #: what was read in a way the user should know (a connection's value over a direct binding), one line each
    notes: tuple[str, ...] = ()
    #: connections that carry an ssc:LinearTransformation: libcosim makes each a function of its
    #: execution, and its initialisation takes one pass per simulator and function
    transformations: int = 0

    def component(self, name: str) -> SspComponent:
        return next(c for c in self.components if c.name == name)


def _tag(element) -> str:
    """An element's name as written with its prefix (ssd:Component), for messages."""
    qname = element.tag
    for prefix, uri in NS.items():
        if qname.startswith("{" + uri + "}"):
            return f"{prefix}:{qname[len(uri) + 2:]}"
    return qname


def _where(element, what: str = "") -> str:
    name = element.get("name")
    return f"{_tag(element)}{f' {name!r}' if name else ''} (line {element.sourceline}){what}"


def _float(element, attribute: str, default: float | None, where: str) -> float | None:
    text = element.get(attribute)
    if text is None:
        return default
    try:
        value = float(text)
    except ValueError:
        raise SspError(f"{where}: {attribute}={text!r} is not a number") from None
    if not math.isfinite(value):
        raise SspError(f"{where}: {attribute}={text!r} is not finite")
    return value


def validate(tree, what: str) -> None:
    """SSP 1.0 documents against fmpy's SSP 1.0 schemas (the first violation named); SSP 2.0 has none
    there and is checked as it is read."""
    root = tree.getroot()
    if not str(root.get("version", "")).startswith("1."):
        return
    from lxml import etree
    import fmpy
    schema_file = {"SystemStructureDescription": "SystemStructureDescription.xsd",
                   "ParameterSet": "SystemStructureParameterValues.xsd",
                   "ParameterMapping": "SystemStructureParameterMapping.xsd"}.get(etree.QName(root).localname)
    if schema_file is None:
        return
    schema = etree.XMLSchema(etree.parse(str(Path(fmpy.__file__).parent / "ssp" / "schema" / schema_file)))
    if not schema.validate(tree):
        error = schema.error_log.filter_from_errors()[0] if schema.error_log.filter_from_errors() else schema.error_log[0]
        raise SspError(f"{what}: not valid against the SSP 1.0 schema (line {error.line}): {error.message}")


def _units(root, what: str) -> dict[str, SspUnit]:
    units = {}
    for u in root.findall("ssd:Units/ssc:Unit", NS):
        base = u.find("ssc:BaseUnit", NS)
        where = f"{what}: {_where(u)}"
        if u.get("name") in units:
            raise SspError(f"{where}: a second ssc:Unit named {u.get('name')!r}; define each unit once")
        if base is None:
            units[u.get("name")] = SspUnit(u.get("name"))
            continue
        exponents = []
        for b in BASE_UNITS:
            text = base.get(b, "0")
            try:
                exponents.append(int(text))
            except ValueError:
                raise SspError(f"{where}: ssc:BaseUnit {b}={text!r} is not an integer exponent") from None
        factor = _float(base, "factor", 1.0, where)
        if factor == 0:
            raise SspError(f"{where}: ssc:BaseUnit factor=\"0\"; a unit's factor (value in SI = factor * value + "
                           "offset) must not be zero")
        units[u.get("name")] = SspUnit(u.get("name"), factor, _float(base, "offset", 0.0, where), tuple(exponents))
    return units


def _connector_type(connector) -> tuple[str, str | None]:
    for child in connector:
        local = child.tag.rsplit("}", 1)[-1]
        if local in TYPES:
            return local, child.get("unit")
    return "", None


def _connectors(element) -> dict[str, SspConnector]:
    out = {}
    for c in element.findall("ssd:Connectors/ssd:Connector", NS):
        kind = c.get("kind", "")
        type_, unit = _connector_type(c)
        if c.get("name") in out:
            raise SspError(f"{_where(c)}: a second connector named {c.get('name')!r} in {_where(element)}")
        out[c.get("name")] = SspConnector(c.get("name"), kind, type_, unit)
    return out


def _parameter_set_shape(node, where: str) -> None:
    """An ssv:ParameterSet holds ssv:Parameters (of ssv:Parameter elements), ssv:Units and ssd/ssc
    annotations only (SSP 1.0 SystemStructureParameterValues.xsd). An inline set sits in the SSD schema's
    open ssd:ParameterValues, which the schema does not check, so an ssv:Parameter written straight into
    the set (without ssv:Parameters) would be skipped without a word and the run would use the FMU's
    default: refused in one line naming the element."""
    ssv = "{" + NS["ssv"] + "}"
    allowed = {ssv + "Parameters", ssv + "Units", "{" + NS["ssc"] + "}Annotations"}
    for child in node:
        if not isinstance(child.tag, str):  # a comment or processing instruction
            continue
        inner = child.tag == ssv + "Parameters"
        if child.tag not in allowed:
            raise SspError(f"{where}: {_where(child)} inside ssv:ParameterSet is not read; a set holds "
                           "ssv:Parameters with its ssv:Parameter elements (and ssv:Units, ssc:Annotations)")
        for grandchild in child if inner else ():
            if isinstance(grandchild.tag, str) and grandchild.tag != ssv + "Parameter":
                raise SspError(f"{where}: {_where(grandchild)} inside ssv:Parameters is not read; "
                               "it holds ssv:Parameter elements")


def _parameter_set(node, prefix: str, where: str) -> list[SspParameter]:
    """The parameters of an ssv:ParameterSet, `prefix` prepended to their names (SSP 1.0 5.2.3 prefix: "the
    specified prefix is prepended to all names in the parameter source prior to processing the normal name
    resolution or name mapping rules")."""
    out = []
    seen: set[str] = set()
    _parameter_set_shape(node, where)
    for p in node.findall("ssv:Parameters/ssv:Parameter", NS):
        name = p.get("name", "")
        if name in seen:
            raise SspError(f"{where}: parameter {name!r} (line {p.sourceline}) is given twice in one ssv:ParameterSet; "
                           "give each parameter once")
        seen.add(name)
        value_node = next((child for child in p if child.tag.rsplit("}", 1)[-1] in TYPES), None)
        if value_node is None:
            raise SspError(f"{where}: parameter {name!r} (line {p.sourceline}) has no value element "
                           f"(ssv:Real, ssv:Integer, ...)")
        type_ = value_node.tag.rsplit("}", 1)[-1]
        text = value_node.get("value")
        if text is None:
            raise SspError(f"{where}: parameter {name!r} (line {p.sourceline}) has no value")
        try:
            if type_ in FLOAT_TYPES:
                value: float | int | bool | str = float(text)
                if math.isnan(value):  # an infinity is a value (a limit left open); NaN never is
                    raise ValueError(text)
            elif type_ in INTEGER_TYPES or type_ == "Enumeration" and text.lstrip("-").isdigit():
                value = int(text)
            elif type_ == "Boolean":
                if text not in ("true", "false", "1", "0"):
                    raise ValueError(text)
                value = text in ("true", "1")
            else:
                value = text
        except ValueError:
            raise SspError(f"{where}: parameter {name!r} (line {p.sourceline}): {text!r} is not a {type_}") from None
        name = prefix + name
        out.append(SspParameter(name, type_, value, value_node.get("unit"), f"{where}, parameter {name!r}"))
    return out


def _bindings(element, ssd_folder: Path, what: str, bare: bool = False,
              notes: list[str] | None = None) -> list[SspParameter]:
    """An element's parameter bindings: from `.ssv` files (`source`) and inline ssd:ParameterValues, through
    the binding's parameter mapping where it has one (`_mapped`); `bare`: the SSD is a file of its own, not
    in a package (see `_inside`); `notes` gets a line for the parameters a mapping leaves unapplied."""
    out = []
    for b in element.findall("ssd:ParameterBindings/ssd:ParameterBinding", NS):
        where = f"{what}: {_where(b)}"
        if b.get("sourceBase", "SSD") != "SSD":
            raise SspError(f"{where}: sourceBase={b.get('sourceBase')!r} (a file inside the component's FMU) is not "
                           "read; cosim resolves a binding's source against the SSD (sourceBase=\"SSD\")")
        kind = b.get("type", "application/x-ssp-parameter-set")
        if kind != "application/x-ssp-parameter-set":
            raise SspError(f"{where}: parameter binding type {kind!r} is not supported (application/x-ssp-parameter-set)")
        prefix = b.get("prefix", "")
        source = b.get("source")
        if source is not None:
            path = _inside(ssd_folder, source, where, bare)
            tree = parse_xml(path, f"{what}: {source}")
            validate(tree, f"{what}: {source}")
            node = tree.getroot()
            if node.tag.rsplit("}", 1)[-1] != "ParameterSet":
                raise SspError(f"{what}: {source}: expected an ssv:ParameterSet")
            parameters = _parameter_set(node, prefix, f"{what}: {source}")
        else:
            node = b.find("ssd:ParameterValues/ssv:ParameterSet", NS)
            if node is None:
                raise SspError(f"{where}: neither a source nor inline ssd:ParameterValues")
            parameters = _parameter_set(node, prefix, where)
        mapping = b.find("ssd:ParameterMapping", NS)
        if mapping is not None:
            parameters = _mapped(parameters, *_mapping(mapping, ssd_folder, what, where, bare), prefix,
                                 where, notes if notes is not None else [])
        out += parameters
    return out


MAPPING_TYPE = "application/x-ssp-parameter-mapping"


def _mapping(node, ssd_folder: Path, what: str, where: str, bare: bool):
    """A binding's ssd:ParameterMapping `node` read (SSP 1.0 5.2.3.2): its ssm:ParameterMapping, from its
    `source` (an .ssm file, resolved against the SSD) or inline, and the file or element it is in, for
    messages. SSP 1.0 mappings are validated against fmpy's SSM 1.0 schema."""
    from lxml import etree
    here = f"{where}: {_where(node)}"
    kind = node.get("type", MAPPING_TYPE)
    if kind != MAPPING_TYPE:
        raise SspError(f"{here}: parameter mapping type {kind!r} is not supported ({MAPPING_TYPE})")
    if node.get("sourceBase", "SSD") != "SSD":
        raise SspError(f"{here}: sourceBase={node.get('sourceBase')!r} (a file inside the component's FMU) is not "
                       "read; cosim resolves a mapping's source against the SSD (sourceBase=\"SSD\")")
    inline = [c for c in node if isinstance(c.tag, str)]
    source = node.get("source")
    if source is not None:
        if inline:
            raise SspError(f"{here}: has a source and inline content; SSP 1.0 5.2.3.2: the element MUST be empty "
                           "when source is given")
        label = f"{what}: {source}"
        tree = parse_xml(_inside(ssd_folder, source, here, bare), label)
        root = tree.getroot()
    else:
        root = node.find("ssm:ParameterMapping", NS)
        if root is None or len(inline) != 1:
            raise SspError(f"{here}: neither a source (an .ssm file) nor one inline ssm:ParameterMapping")
        label = here
        tree = etree.ElementTree(copy.deepcopy(root))  # a document of its own, for the schema
    if root.tag != f"{{{NS['ssm']}}}ParameterMapping":
        raise SspError(f"{label}: expected an ssm:ParameterMapping (root element {_tag(root)})")
    if not root.get("version", "").startswith(("1.", "2.")):
        raise SspError(f"{label}: ssm:ParameterMapping version {root.get('version')!r}; cosim reads 1.0 and 2.0")
    validate(tree, label)
    return root, label


def _mapped(parameters: list[SspParameter], root, label: str, prefix: str, where: str,
            notes: list[str]) -> list[SspParameter]:
    """The parameters of a binding as its mapping `root` (an ssm:ParameterMapping in `label`) applies them
    (SSP 1.0 7.1, 5.2.3): each ssm:MappingEntry gives the value of the parameter named `source` (after the
    binding's `prefix`) to the name `target`, through its transformation; parameters no entry references
    are not applied (one line in `notes`). A target mapped twice, a source not in the set and a
    transformation on a value of another type are errors. An entry with an empty source (OMSimulator's
    template form) maps nothing."""
    by_name = {p.name: p for p in parameters}
    out: list[SspParameter] = []
    targets: dict[str, int] = {}
    used: set[str] = set()
    empty = 0
    for e in root:
        if not isinstance(e.tag, str) or e.tag == f"{{{NS['ssm']}}}Annotations":
            continue
        if e.tag != f"{{{NS['ssm']}}}MappingEntry":
            raise SspError(f"{label}: {_tag(e)} (line {e.sourceline}): unknown element in ssm:ParameterMapping")
        source, target = e.get("source"), e.get("target")
        here = f"{label}: ssm:MappingEntry (line {e.sourceline}) {source!r} -> {target!r}"
        if source is None or not target:
            raise SspError(f"{label}: ssm:MappingEntry (line {e.sourceline}): needs a source and a target")
        if source == "":
            empty += 1
            continue
        p = by_name.get(source)
        if p is None:
            hint = (f"; the binding's prefix {prefix!r} is prepended to the set's names before mapping (SSP 1.0 "
                    f"5.2.3): its parameter is {prefix + source!r}" if prefix and prefix + source in by_name else "")
            raise SspError(f"{here}: the binding's parameter set has no parameter {source!r}{hint}")
        if target in targets:
            raise SspError(f"{here}: {target!r} is mapped to already (line {targets[target]}); SSP 1.0 7.1: "
                           "implementations MUST NOT map multiple parameters to the same name")
        targets[target] = e.sourceline
        used.add(source)
        suppress = e.get("suppressUnitConversion", "false") in ("true", "1")
        # suppressed: the value is taken in its target's unit, so a unit of its own no longer applies
        unit = None if suppress else p.unit
        value, transform = p.value, None
        transformations = [c for c in e if isinstance(c.tag, str) and c.tag != f"{{{NS['ssm']}}}Annotations"]
        if len(transformations) > 1:
            raise SspError(f"{here}: {len(transformations)} transformations; SSP 1.0 7.1.1: exactly one, if any")
        if transformations:
            value, transform = _transformed(p, unit, transformations[0], here)
        out.append(SspParameter(target, p.type, value, unit, here, transform))
    unapplied = [p.name for p in parameters if p.name not in used]
    if unapplied:
        shown = ", ".join(repr(n) for n in unapplied[:5]) + (f" and {len(unapplied) - 5} more" if len(unapplied) > 5 else "")
        notes.append(f"{where}: {len(unapplied)} parameter{'s' if len(unapplied) > 1 else ''} of the set that "
                     f"{label.rsplit(': ', 1)[-1]} does not map {'are' if len(unapplied) > 1 else 'is'} not applied "
                     f"(SSP 1.0 7.1): {shown}")
    if empty:
        notes.append(f"{label}: {empty} ssm:MappingEntry with an empty source map{'s' if empty == 1 else ''} nothing "
                     "(a template's entry); their targets keep their values")
    return out


def _transformed(p: SspParameter, unit: str | None, t, here: str):
    """A mapped value through the entry's transformation `t` (SSP 1.0 4.5.2): (value, the linear
    transformation left to apply after the conversion into the target's unit, or None). A linear one
    applies to a Real (Float64, Float32) value: at once when the value has no unit (or the conversion
    is suppressed), else after that conversion (cosim.ssp.plan); a mapping table to a Boolean, Integer
    or Enumeration value of its type, values it does not list kept unchanged."""
    local = t.tag.rsplit("}", 1)[-1] if t.tag.startswith(f"{{{NS['ssc']}}}") else ""
    if local == "LinearTransformation":
        if p.type not in FLOAT_TYPES:
            raise SspError(f"{here}: ssc:LinearTransformation on the {p.type} value of {p.name!r}; SSP 1.0 4.5.2.1: "
                           "linear transformations are only valid for Real (Float64, Float32) values")
        factor, offset = _float(t, "factor", 1.0, here), _float(t, "offset", 0.0, here)
        if unit is None:
            return factor * float(p.value) + offset, None
        return p.value, (factor, offset)
    valid = {"BooleanMappingTransformation": ("Boolean",),
             "IntegerMappingTransformation": INTEGER_TYPES + ("Enumeration",),
             "EnumerationMappingTransformation": ("Enumeration",)}
    if local not in valid:
        raise SspError(f"{here}: {_tag(t)} (line {t.sourceline}): expected ssc:LinearTransformation, "
                       "BooleanMappingTransformation, IntegerMappingTransformation or EnumerationMappingTransformation")
    by_name = local == "EnumerationMappingTransformation"
    if p.type not in valid[local] or p.type == "Enumeration" and isinstance(p.value, str) != by_name:
        form = " given by its number" if by_name else " given by its item name" if p.type == "Enumeration" else ""
        raise SspError(f"{here}: ssc:{local} on the {p.type} value{form} of {p.name!r} (SSP 1.0 4.5.2)")
    table: dict = {}
    for entry in t.findall("ssc:MapEntry", NS):
        pair = []
        for attribute in ("source", "target"):
            text = entry.get(attribute)
            try:
                if local == "BooleanMappingTransformation":
                    if text not in ("true", "false", "1", "0"):
                        raise ValueError(text)
                    pair.append(text in ("true", "1"))
                elif local == "IntegerMappingTransformation":
                    pair.append(int(text))
                elif text is None:
                    raise ValueError(text)
                else:
                    pair.append(text)
            except (TypeError, ValueError):
                kind = {"Boolean": "a Boolean", "Integer": "an Integer"}.get(local[:7].rstrip("M"), "an item name")
                raise SspError(f"{here}: ssc:MapEntry (line {entry.sourceline}) {attribute}={text!r} is not {kind}") from None
        if pair[0] in table:
            raise SspError(f"{here}: ssc:MapEntry (line {entry.sourceline}): a second entry for {pair[0]!r}; SSP 1.0 "
                           "4.5.2: mapping entries MUST be unambiguous")
        table[pair[0]] = pair[1]
    if not table:
        raise SspError(f"{here}: ssc:{local} without an ssc:MapEntry")
    return table.get(p.value, p.value), None


def _inside(folder: Path, uri: str, where: str, bare: bool = False) -> Path:
    """A relative URI (RFC 3986, no scheme but file:, no '..') below `folder`; SspError otherwise. A bare
    .ssd's (`bare`) may lead out of its folder with '..' (libcosim's test systems name ../../fmi2/X.fmu):
    its files are the user's own, not an archive's members."""
    parsed = urlparse(uri)
    if parsed.scheme not in ("", "file") or parsed.netloc:
        remote = (f" ({parsed.scheme}:// names an FMU served by another process, libcosim's proxy; cosim loads FMU "
                  "files only)" if parsed.scheme not in ("", "file") else "")
        raise SspError(f"{where}: source {uri!r}: only relative references to files are read{remote}")
    relative = PurePosixPath(unquote(parsed.path))
    if relative.is_absolute() or ".." in relative.parts and not bare:
        raise SspError(f"{where}: source {uri!r} leaves the package's folder; refused")
    return folder.joinpath(*relative.parts)


def _annotation(element, kind: str):
    for a in element.findall("ssd:Annotations/ssc:Annotation", NS):
        if a.get("type") == kind:
            return a
    return None


def _step(root, what: str) -> float | None:
    experiment = root.find("ssd:DefaultExperiment", NS)
    if experiment is None:
        return None
    annotation = _annotation(experiment, OSP_ANNOTATION)
    if annotation is None:
        return None
    algorithms = annotation.findall("osp:Algorithm/*", NS)
    for a in algorithms:
        if a.tag.rsplit("}", 1)[-1] != "FixedStepAlgorithm":
            raise SspError(f"{what}: {_where(a)}: only osp:FixedStepAlgorithm is understood")
        step = _float(a, "baseStepSize", None, f"{what}: {_where(a)}")
        if step is None or step <= 0:
            raise SspError(f"{what}: {_where(a)}: baseStepSize must be a positive number of seconds")
        return step
    return None


@dataclass
class _Flat:
    """The system flattened: components, and directed edges between endpoints (element path, connector)."""

    components: list[SspComponent] = field(default_factory=list)
    edges: list[tuple[tuple[str, str], tuple[str, str], float, float, bool, str]] = field(default_factory=list)
    #: connectors of the systems by path ("" the root, "Sub" a subsystem)
    system_connectors: dict[str, dict[str, SspConnector]] = field(default_factory=dict)
    #: values bound to systems' own connectors, by (system path, connector): passed on by connections
    system_values: dict[tuple[str, str], SspParameter] = field(default_factory=dict)
    #: what was read in a way the user should know (parameters a mapping leaves unapplied), one line each
    notes: list[str] = field(default_factory=list)
    #: connections with an ssc:LinearTransformation (SspSystem.transformations)
    transformations: int = 0


def _read_system(system, prefix: str, depth: int, flat: _Flat, folder: Path, archive: Path, beside: Path,
                 what: str) -> None:
    flat.system_connectors[prefix] = _connectors(system)
    if system.find("ssd:SignalDictionaries", NS) is not None:
        raise SspError(f"{what}: {_where(system.find('ssd:SignalDictionaries', NS))} in {_where(system)}: signal "
                       "dictionaries are not supported; connect the connectors directly")
    bare = archive.suffix.lower() == ".ssd"  # a file of its own, not a package's
    system_parameters = _bindings(system, folder, what, bare, flat.notes)
    elements = system.find("ssd:Elements", NS)
    names: set[str] = set()
    for e in (list(elements) if elements is not None else []):
        if not isinstance(e.tag, str):
            continue
        local = e.tag.rsplit("}", 1)[-1]
        where = f"{what}: {_where(e)}"
        name = e.get("name", "")
        if not name or name in names:
            raise SspError(f"{where}: element names must be given and unique within their system")
        names.add(name)
        full = f"{prefix}.{name}" if prefix else name
        if local == "SignalDictionaryReference":
            raise SspError(f"{where}: signal dictionaries are not supported; connect the connectors directly")
        if local == "System":
            if depth >= 1:
                raise SspError(f"{where}: a system nested more than one level deep; cosim flattens one level of "
                               "ssd:System only")
            _read_system(e, full, depth + 1, flat, folder, archive, beside, what)
            continue
        if local != "Component":
            raise SspError(f"{where}: unknown element")
        kind = e.get("type", FMU_TYPE)
        if kind != FMU_TYPE:
            raise SspError(f"{where}: a component of type {kind!r} (a referenced SSD or SSP is a nested system); "
                           "cosim runs FMU components and one level of ssd:System")
        source = e.get("source")
        if not source:
            raise SspError(f"{where}: no source (the FMU)")
        path = _inside(folder, source, where, bare)
        if not path.is_file() and archive.suffix.lower() == ".ssp":
            path = _inside(beside, source, where)  # an FMU beside the archive
        if not path.is_file():
            raise SspError(f"{where}: source {source!r} is not in the package nor beside it (a missing FMU)")
        parameters = tuple(_bindings(e, folder, what, bare, flat.notes))
        hint = None
        osp = _annotation(e, OSP_ANNOTATION)
        if osp is not None and osp.find("osp:StepSizeHint", NS) is not None:
            node = osp.find("osp:StepSizeHint", NS)
            hint = _float(node, "value", None, f"{where}: {_where(node)}")
            if hint is None or not hint > 0:
                raise SspError(f"{where}: {_where(node)}: value must be a positive number of seconds (the "
                               "component's communication step)")
        implementation = e.get("implementation", "any")
        if implementation not in ("any", "ModelExchange", "CoSimulation"):
            raise SspError(f"{where}: implementation {implementation!r}; expected any, ModelExchange or CoSimulation")
        if any(c.name == full for c in flat.components):
            raise SspError(f"{where}: cosim names the components of a nested system 'System.Component', and "
                           f"{full!r} is then two components; rename one")
        flat.components.append(SspComponent(full, source, path, _connectors(e), parameters, hint, implementation))
    # a system's own bindings name one of its connectors ("connector", OMSimulator's usual form, passed on
    # by the connections from it), a subsystem's connector ("Sub.connector") or "Component.variable"
    for p in system_parameters:
        element, dot, variable = p.name.rpartition(".")
        target = f"{prefix}.{element}" if prefix and element else element
        system_path = (f"{prefix}.{element}" if prefix else element) if element else prefix
        if system_path in flat.system_connectors and variable in flat.system_connectors[system_path]:
            # a higher level's binding overrides a lower one's (it is applied after the subsystem was read)
            flat.system_values[(system_path, variable)] = p
            continue
        owner = next((c for c in flat.components if c.name == target), None)
        if not dot or owner is None:
            raise SspError(f"{p.where}: names no component of {_where(system)} nor a connector of it or of a "
                           "subsystem (expected Component.variable, connector or Subsystem.connector)")
        i = flat.components.index(owner)
        flat.components[i] = SspComponent(owner.name, owner.source, owner.path, owner.connectors,
                                          owner.parameters + (replace(p, name=variable),),
                                          owner.step_hint, owner.implementation)
    for c in system.findall("ssd:Connections/ssd:Connection", NS):
        where = f"{what}: {_where(c)}"
        for child in c:
            local = child.tag.rsplit("}", 1)[-1] if isinstance(child.tag, str) else ""
            if local.endswith("MappingTransformation"):
                raise SspError(f"{where}: ssc:{local} is not supported (linear transformations are)")
        linear = c.find("ssc:LinearTransformation", NS)
        factor = _float(linear, "factor", 1.0, where) if linear is not None else 1.0
        offset = _float(linear, "offset", 0.0, where) if linear is not None else 0.0
        suppress = c.get("suppressUnitConversion", "false") in ("true", "1")
        ends = []
        for role in ("start", "end"):
            element, connector = c.get(f"{role}Element"), c.get(f"{role}Connector")
            if not connector:
                raise SspError(f"{where}: no {role}Connector")
            if element and element not in names:
                raise SspError(f"{where}: {role}Element {element!r}: no element of that name in {_where(system)} "
                               f"(expected one of {sorted(names)})")
            # an empty or absent element: a connector of the system itself (SSP 1.0, 5.3.5 ssd:Connection)
            path = prefix if not element else (f"{prefix}.{element}" if prefix else element)
            ends.append((path, connector))
        flat.edges.append((ends[0], ends[1], factor, offset, suppress, where))
        flat.transformations += linear is not None


def read_ssd(ssd: Path, archive: Path, what: str) -> SspSystem:
    """The system of the SSD file `ssd` (extracted from `archive`, or the archive itself when it is a
    bare .ssd), flattened one level, with its connections resolved component to component."""
    tree = parse_xml(ssd, what)
    validate(tree, what)
    root = tree.getroot()
    if root.tag != f"{{{NS['ssd']}}}SystemStructureDescription":
        raise SspError(f"{what}: not an SSD (root element {_tag(root)}, expected ssd:SystemStructureDescription)")
    version = root.get("version", "")
    if not version.startswith(("1.", "2.")):
        raise SspError(f"{what}: SSD version {version!r}; cosim reads SSP 1.0 and 2.0")
    system = root.find("ssd:System", NS)
    if system is None:
        raise SspError(f"{what}: no ssd:System")
    flat = _Flat()
    _read_system(system, "", 0, flat, ssd.parent, archive, archive.parent, what)
    units = _units(root, what)
    connections, passed = _resolve(flat, units, _fmu_units(flat.components), what)
    notes: list[str] = list(flat.notes)
    components = [_with_passed(c, passed.get(c.name, []), notes) for c in flat.components]
    experiment = root.find("ssd:DefaultExperiment", NS)
    start = _float(experiment, "startTime", 0.0, what) if experiment is not None else 0.0
    stop = _float(experiment, "stopTime", None, what) if experiment is not None else None
    cosim = _annotation(root, COSIM_ANNOTATION)
    scenario = None
    if cosim is not None:
        node = next((child for child in cosim if isinstance(child.tag, str)), None)
        scenario = node.text if node is not None else None
    return SspSystem(root.get("name", ""), version, archive, ssd.parent, tuple(components), tuple(connections),
                     units, start, stop, _step(root, what), scenario, tuple(notes),
                     flat.transformations)


def _with_passed(component: SspComponent, passed: list[SspParameter], notes: list[str]) -> SspComponent:
    """The component with the values its connectors receive from systems' connectors. A connection sets
    its end: a variable also bound directly to another value takes the connection's, as OMSimulator
    initialises it (its exports write both), and `notes` gets a line saying so."""
    if not passed:
        return component
    # the last value passed to a variable wins: the outermost system's (its connections are read last)
    last = {p.name: p for p in passed}
    for p in passed:
        if last[p.name] is not p and not _same(p, last[p.name]):
            notes.append(f"{last[p.name].where} sets {component.name}.{p.name} to {_text(last[p.name])}, over "
                         f"{_text(p)} passed by {p.where.rsplit(': ', 1)[-1]}; the outer system's value holds")
    for p in last.values():
        for other in component.parameters:
            if other.name == p.name and not _same(p, other):
                notes.append(f"{p.where} sets {component.name}.{p.name} to {_text(p)}, over {_text(other)} bound "
                             f"to it directly ({other.where.rsplit(': ', 1)[-1]}); a connection sets its end")
    kept = tuple(q for q in component.parameters if q.name not in last)
    return SspComponent(component.name, component.source, component.path, component.connectors,
                        kept + tuple(last.values()), component.step_hint, component.implementation)


def _same(a: SspParameter, b: SspParameter) -> bool:
    """The same value (one without a unit is in its variable's, the unit a passed value arrives in)."""
    return a.value == b.value and (not a.unit or not b.unit or a.unit == b.unit)


def _text(p: SspParameter) -> str:
    return f"{p.value!r}{' ' + p.unit if p.unit else ''}"


def _fmu_units(components) -> dict[str, dict[str, tuple[str, tuple | None]]]:
    """Each component's FMU variable units (unit, the FMU's definition of it): a connector without a
    unit has its variable's (SSP 1.0/2.0, ssc:Real `unit`: "for FMU components, the unit of the
    underlying variable would be used"). An FMU that cannot be read has none here (its problem is
    named when the system is planned)."""
    from ..errors import FMUError
    from ..fmi.description import FMU
    out = {}
    for c in components:
        try:
            with FMU(c.path, c.name) as fmu:
                out[c.name] = {n: (v.unit, v.unit_base) for n, v in fmu.variables.items() if v.unit}
        except FMUError:
            out[c.name] = {}
    return out


def _resolve(flat: _Flat, units: dict[str, SspUnit], fmu_units: dict[str, dict[str, tuple[str, tuple | None]]],
             what: str) -> tuple[list[SspConnection], dict[str, list[SspParameter]]]:
    """Component-to-component connections: each edge from a component's connector followed through the
    systems' own connectors (one level: at most three hops) to components' connectors, the linear
    transformations and unit conversions of each hop composed into one. A connector's unit is its own,
    else (a component's) its FMU variable's, else (a system's) that of the value flowing into it (none
    when that hop suppresses the unit conversion).

    A value bound to a system's own connector (OMSimulator's usual form of a parameter) is followed the
    same way: each component connector it reaches gets it, transformed and converted, as a bound value
    (a parameter's, or an input's start value): the second result, by component."""
    from ..fmi.plan import compatible, conversion, unit_map
    components = {c.name: c for c in flat.components}

    def connector(end: tuple[str, str], where: str) -> SspConnector:
        path, name = end
        table = components[path].connectors if path in components else flat.system_connectors.get(path)
        if table is None:
            raise SspError(f"{where}: no element {path.rsplit('.', 1)[-1]!r} in the system")
        if name not in table:
            owner = f"component {path!r}" if path in components else f"system {path or 'root'!r}"
            raise SspError(f"{where}: {owner} has no connector {name!r} (a connector that does not exist)")
        return table[name]

    def unit_of(end: tuple[str, str], c: SspConnector) -> tuple[str, tuple | None] | None:
        if c.unit:
            u = units.get(c.unit)
            return c.unit, (u.definition if u is not None else None)
        if end[0] in components:
            return fmu_units.get(end[0], {}).get(end[1], ("", None))
        return None  # a system's connector without a unit: see the traversal

    outgoing: dict[tuple[str, str], list] = {}
    for start, end, factor, offset, suppress, where in flat.edges:
        a, b = connector(start, where), connector(end, where)
        if a.type and b.type and (a.type in FLOAT_TYPES) != (b.type in FLOAT_TYPES) and not (
                a.type in INTEGER_TYPES + ("Boolean",) and b.type in FLOAT_TYPES):
            raise SspError(f"{where}: {start[0]}.{start[1]} is {a.type}, {end[0]}.{end[1]} is {b.type}: a type mismatch")
        outgoing.setdefault(start, []).append((end, b, factor, offset, suppress, where))
    out = []
    passed: dict[str, list[SspParameter]] = {}
    reached: set[tuple[str, str]] = set()
    for start in dict.fromkeys(e[0] for e in flat.edges):
        bound = flat.system_values.get(start)
        if start[0] not in components and bound is None:
            continue
        if bound is not None:  # the bound value's unit, else its connector's
            own = flat.system_connectors[start[0]][start[1]]
            if bound.transform is not None:  # a mapping's, after the conversion into the connector's unit
                bound = _transform_at(bound, own, units)
            name = bound.unit or own.unit
            first = (name, units[name].definition if name in units else None) if name else ("", None)
        else:
            first = unit_of(start, components[start[0]].connectors[start[1]])
        # (connector reached, the unit of the value there, the composed factor and offset, hops)
        stack = [(start, first, 1.0, 0.0, 0)]
        while stack:
            node, (ua, da), k, o, hops = stack.pop(0)
            for end, b, factor, offset, suppress, where in outgoing.get(node, []):
                # a system's connector without a unit holds the start's unit, or none after a hop that
                # suppresses the conversion (its value is then in no known unit)
                ub, db = unit_of(end, b) or (("", None) if suppress else (ua, da))
                scale, shift = 1.0, 0.0
                if not suppress and ua and ub and ua != ub:
                    unknown = [u for u, d in ((ua, da), (ub, db)) if u != "1" and unit_map(u, d) is None]
                    if unknown:
                        raise SspError(f"{where}: {node[0]}.{node[1]} is in {ua!r} and {end[0]}.{end[1]} in {ub!r}, "
                                       f"and {unknown[0]!r} is neither defined in ssd:Units nor a unit cosim knows, "
                                       "so no conversion can be made; define it (ssc:Unit with ssc:BaseUnit) or set "
                                       "suppressUnitConversion")
                    if not compatible(ua, ub, da, db):
                        raise SspError(f"{where}: unit mismatch, {node[0]}.{node[1]} is in {ua!r} and "
                                       f"{end[0]}.{end[1]} in {ub!r}, which no conversion joins "
                                       "(suppressUnitConversion is not set)")
                    scale, shift = conversion(ua, ub, da, db)
                # the unit conversion, then the linear transformation in the end connector's unit (SSP 1.0
                # 4.5.2.1: "the value of source is already converted to the target unit in the formula")
                k_hop, o_hop = factor * scale, factor * shift + offset
                k_all, o_all = k_hop * k, k_hop * o + o_hop
                if end[0] in components and bound is not None:
                    reached.add(start)
                    passed.setdefault(end[0], []).append(_passed(bound, end, (ub, db), k_all, o_all,
                                                                  where.removeprefix(f"{what}: ")))
                elif end[0] in components:
                    out.append(SspConnection(start, end, k_all, o_all, where))
                elif hops < 3:
                    stack.append((end, (ub, db), k_all, o_all, hops + 1))
    for (path, name), p in flat.system_values.items():  # a key that cannot act: the run would keep the default
        if (path, name) not in reached:
            owner = f"system {path!r}" if path else "the top-level system"
            raise SspError(f"{p.where}: binds the connector {name!r} of {owner}, which no "
                           "connection passes on to a component, so the value would act on nothing; connect the "
                           "connector or remove the binding")
    return out, passed


def _transform_at(bound: SspParameter, own: SspConnector, units: dict[str, SspUnit]) -> SspParameter:
    """A value a parameter mapping gives to a system's connector `own`, with the mapping's linear
    transformation applied: after the value is converted into the connector's unit where it has one (SSP
    1.0 7.1.1: "the specified transformation will be done after any unit conversions"), in the value's
    own unit where it has none."""
    from ..fmi.plan import compatible, conversion
    value, unit = float(bound.value), bound.unit
    if own.unit and unit and own.unit != unit:
        da, db = (units[u].definition if u in units else None for u in (unit, own.unit))
        if not compatible(unit, own.unit, da, db):
            raise SspError(f"{bound.where}: unit {unit!r} cannot be converted to the connector's {own.unit!r}")
        k, o = conversion(unit, own.unit, da, db)
        value, unit = value * k + o, own.unit
    factor, offset = bound.transform
    return replace(bound, value=factor * value + offset, unit=unit, transform=None)


def _passed(bound: SspParameter, end: tuple[str, str], unit: tuple[str, tuple | None], factor: float,
            offset: float, where: str) -> SspParameter:
    """The value `bound` to a system's connector as it arrives at the component connector `end` (in the
    unit there): factor * value + offset for a number; a Boolean, String or Enumeration only unchanged."""
    value = bound.value
    if (factor, offset) != (1.0, 0.0):
        if bound.type not in FLOAT_TYPES + INTEGER_TYPES:
            raise SspError(f"{bound.where}: {where} would transform or convert its {bound.type} value, which "
                           "only numbers take")
        value = factor * float(value) + offset
    return SspParameter(end[1], bound.type if bound.type not in INTEGER_TYPES or value == bound.value else "Real",
                        value, unit[0] or None, f"{bound.where}, passed on by {where}")
