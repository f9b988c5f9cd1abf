"""Pydantic schema of a scenario file (documented key by key in docs/scenarios.md).

Quantities are read with units ("50 mm", "1787 rpm") and stored as SI floats; a bare number is
taken as SI. Every model forbids unknown keys, so a misspelt key is an error, not a silent default.
"""

from __future__ import annotations

import functools
import re
import typing
from dataclasses import dataclass
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Discriminator, Field, Tag, field_validator, model_validator

from ..mechanism.registry import KINDS
from ..units import article, to_si


@dataclass(frozen=True)
class Dimension:
    """Marks a schema field as a quantity of this dimension (cosim.units.DIMENSIONS)."""

    name: str


def _quantity(dimension: str, minimum: float | None = None, strict: bool = False):
    """An SI float read from a number or a string with units, optionally bounded below."""

    def convert(value: Any) -> float:
        si = to_si(value, dimension)
        if minimum is not None and (si <= minimum if strict else si < minimum):
            bound = "greater than" if strict else "at least"
            noun = dimension.replace('_', ' ')
            raise ValueError(f"expected {article(noun)} {noun} {bound} {minimum:g} (SI), got {value!r}")
        return si

    return Annotated[float, BeforeValidator(convert), Dimension(dimension)]


Length = _quantity("length")
PositiveLength = _quantity("length", 0.0, strict=True)
NonNegativeLength = _quantity("length", 0.0)
Mass = _quantity("mass", 0.0)
Inertia = _quantity("inertia", 0.0)
Acceleration = _quantity("acceleration")
Force = _quantity("force")
Stiffness = _quantity("stiffness", 0.0, strict=True)
Damping = _quantity("damping", 0.0)
Velocity = _quantity("velocity", 0.0, strict=True)
AngularVelocity = _quantity("angular_velocity")
PositiveAngularVelocity = _quantity("angular_velocity", 0.0, strict=True)
AngularAcceleration = _quantity("angular_acceleration")
Angle = _quantity("angle")
Torque = _quantity("torque")
PositiveTime = _quantity("time", 0.0, strict=True)
Coefficient = _quantity("dimensionless", 0.0)


#: names that become file names and CSV fields (scenario, variant and FMU names): no path separators,
#: no leading dot, no comma, quote or newline
#: a scenario or variant name: letters and digits of any script (a name such as 'Düsenströmung' is fine),
#: '_', '.', '+', '-', starting with a letter or digit, at most 100 characters; in NFC form it names the
#: default output folder as it is (no path separator, no control or formatting character can be in it)
SAFE_NAME = re.compile(r"[^\W_][\w.+-]{0,99}")


def _safe_name(value: str) -> str:
    import unicodedata
    if isinstance(value, str):
        value = unicodedata.normalize("NFC", value)
    if not isinstance(value, str) or not SAFE_NAME.fullmatch(value):
        raise ValueError(f"expected a name of letters, digits and '_', '-', '.', '+' starting with a letter or "
                         f"digit (it names files), got {value!r}")
    return value


SafeName = Annotated[str, BeforeValidator(_safe_name)]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class LinkSpec(Strict):
    length: PositiveLength
    mass: Mass
    inertia: Inertia = 0.0
    com: NonNegativeLength | None = Field(None, description="centre of mass from the link's first joint; default mid-length")


class SliderSpec(Strict):
    mass: Mass
    added_mass: Mass = Field(0.0, description="mass added to the slider (the prototype's adjustable mass, Section 4.2)")
    damping: Damping = Field(0.0, description="viscous damping on the slider (Table 3.4)")


class _BodiesSpec(Strict):
    """A single mechanism's bodies (shared by `mechanism:` and each unit of a multi-slider machine)."""

    type: str = Field(description="a registered mechanism kind (cosim.mechanism.registry.KINDS)")
    crank: LinkSpec
    rod: LinkSpec
    slider: SliderSpec
    geometry: dict[str, Any] = Field(default_factory=dict, description="kind-specific geometry, e.g. offset")

    @field_validator("type")
    @classmethod
    def _kind(cls, value: str) -> str:
        if value not in KINDS:
            raise ValueError(f"expected {' or '.join(repr(k) for k in KINDS)}, got {value!r}")
        return value

    @field_validator("geometry", mode="before")
    @classmethod
    def _geometry_keys(cls, value: Any, info) -> dict[str, float]:
        kind = KINDS.get(info.data.get("type", ""))
        if not isinstance(value, dict):
            raise ValueError(f"expected a mapping of geometry keys, got {value!r}")
        allowed = kind.geometry_keys if kind else {}
        unknown = [k for k in value if k not in allowed]
        if unknown:
            raise ValueError(f"unknown key {unknown[0]!r} for a {info.data.get('type')}; expected one of {sorted(allowed)}")
        return {k: to_si(v, allowed[k]) for k, v in value.items()}

    @model_validator(mode="after")
    def _geometry(self):
        rod_com = self.rod.length / 2 if self.rod.com is None else self.rod.com
        problems = KINDS[self.type].geometry_problems(self.crank.length, self.rod.length, rod_com, self.geometry)
        if problems:
            raise ValueError("; ".join(problems))
        return self


class MechanismSpec(_BodiesSpec):
    gravity: tuple[Acceleration, Acceleration, Acceleration] = (0.0, 0.0, 0.0)


class SpringSpec(Strict):
    stiffness: Stiffness
    preload: Literal["auto"] | Force | None = Field(0.0, description="'auto' = Eq. 2.61; a force pushes the slider along +x")
    free_offset: Length = Field(0.0, description="force-free position relative to mid-stroke (Fig. 2.13)")


class JointFrictionSpec(Strict):
    radius: NonNegativeLength | None = None
    static: Coefficient | None = None
    dynamic: Coefficient | None = None


class FrictionSpec(Strict):
    static: Coefficient
    dynamic: Coefficient
    pin_radius: NonNegativeLength = Field(0.0, description="friction arm of the revolute joints unless overridden")
    stiction_velocity: Velocity = 1e-4
    transition_velocity: Velocity | None = None
    joints: dict[Literal["A", "B", "C", "D", "E"], JointFrictionSpec] = Field(default_factory=dict)


class SplineLoadSpec(Strict):
    type: Literal["spline"]
    file: str
    scale: float = 1.0


class ProfileLoadSpec(Strict):
    type: Literal["profile"]
    shape: Literal["constant", "linear", "exponential", "logarithmic"]
    amplitude: _quantity("force", 0.0)
    sharpness: float = Field(3.0, gt=0)


class ConstantLoadSpec(Strict):
    type: Literal["constant"]
    force: Force


class BlankingLoadSpec(Strict):
    """Punching near BDC (Fig. 5.17): a blanking curve of the given peak force and work per stroke."""

    type: Literal["blanking"]
    peak_force: _quantity("force", 0.0, strict=True)
    work: _quantity("torque", 0.0, strict=True)  # J = N*m
    before_bdc: NonNegativeLength = Field(0.0, description="the punch breaks through this far before BDC (not given in the text)")


LoadSpec = Annotated[Union[SplineLoadSpec, ProfileLoadSpec, ConstantLoadSpec, BlankingLoadSpec],
                     Field(discriminator="type")]


# ---------------------------------------------------------------- multi-slider machines (Section 3.10)

#: a unit's name: it prefixes the unit's signals (mechanism.NAME.slider_force), series and metrics
UNIT_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_-]{0,31}")
#: an angle of a throw or bank may go once round either way (|angle| <= 360 deg)
_FULL_TURN = 2 * 3.141592653589793 * (1 + 1e-12)


def _turn(value: Any) -> float:
    bare = isinstance(value, (int, float)) and not isinstance(value, bool)
    if isinstance(value, str):
        try:
            float(value)
            bare = True
        except ValueError:
            pass
    if bare and float(value) != 0.0:  # 180 or 3.14: degrees or radians? A placement angle says which
        raise ValueError(f"expected an angle with its unit (e.g. '180 deg' or '3.1416 rad'), got {value!r}")
    si = to_si(value, "angle")
    if abs(si) > _FULL_TURN:
        raise ValueError(f"expected an angle within -360 deg to 360 deg, got {value!r}")
    return si


TurnAngle = Annotated[float, BeforeValidator(_turn), Dimension("angle")]


class UnitSpec(_BodiesSpec):
    """One slider unit of a multi-slider machine: a single mechanism's bodies and every key a single
    mechanism has (spring, friction, slider load), placed on the shaft."""

    throw: TurnAngle = Field(0.0, description="the unit's crank pin on the shaft, counterclockwise from the machine's x axis at shaft angle 0")
    bank: TurnAngle = Field(0.0, description="the direction of the unit's slider axis, counterclockwise from the machine's x axis")
    position: Length = Field(0.0, description="the unit's place along the crank axis (rocking couples)")
    spring: SpringSpec | None = None
    friction: FrictionSpec | None = None
    load: LoadSpec | None = None


class CounterweightSpec(Strict):
    """A point mass on the crankshaft, at `angle` from the shaft's throw-0 direction."""

    mass: Mass
    radius: NonNegativeLength
    angle: TurnAngle = Field(3.141592653589793, description="from the shaft's throw-0 direction; default 180 deg")
    position: Length = Field(0.0, description="along the crank axis")


class CrankshaftSpec(Strict):
    inertia: Inertia = Field(0.0, description="the shaft's own inertia, besides the units' crank throws")
    counterweight: CounterweightSpec | None = None


class BalanceShaftSpec(Strict):
    """A rotating unbalance geared to the crank: its angle is ratio x shaft angle + angle."""

    mass: Mass
    radius: NonNegativeLength
    angle: TurnAngle = 0.0
    ratio: float = Field(2.0, description="speed ratio to the crank; 2 turns at twice crank speed, -2 the other way")
    inertia: Inertia = 0.0
    position: Length = 0.0

    @field_validator("ratio")
    @classmethod
    def _ratio(cls, value: float) -> float:
        if value == 0 or abs(value) > 16:
            raise ValueError(f"expected a speed ratio with 0 < |ratio| <= 16, got {value!r}")
        return value


#: per layout: default count and included angle (V: between the two banks; W: between adjacent banks)
LAYOUT_DEFAULTS = {"in-line": (4, None), "opposed": (2, None), "V": (2, "90 deg"), "W": (3, "60 deg"),
                   "radial": (5, None)}


class LayoutSpec(Strict):
    """A named arrangement that expands into units NAME1..NAMEn (see docs/scenarios.md)."""

    type: Literal["in-line", "opposed", "V", "W", "radial"]
    count: int | None = Field(None, ge=1, le=64)
    angle: TurnAngle | None = Field(None, description="V: between the banks (90 deg); W: between adjacent banks (60 deg); "
                                                  "with its unit, as every placement angle")
    bank: TurnAngle = Field(0.0, description="in-line: the slider axes; opposed: the first side; V, W: the bisector; radial: the first unit")
    throws: list[TurnAngle] | None = Field(None, description="one per unit (default: see docs/scenarios.md)")
    pitch: Length = Field(0.0, description="distance along the crank axis between adjacent throws")
    prefix: str = "c"
    unit: dict[str, Any] = Field(description="the keys every unit shares (a unit's keys except throw, bank, position)")
    overrides: dict[str, dict[str, Any]] = Field(default_factory=dict, description="per generated unit, keys that differ")


def layout_units(layout: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """The units a layout makes, in order: name -> raw unit mapping (throw, bank, position in degrees
    and metres as strings, merged over the shared `unit` keys and the unit's `overrides`). Raises
    ValueError naming the layout key that is wrong."""
    import copy
    spec = LayoutSpec.model_validate(layout)
    count0, angle0 = LAYOUT_DEFAULTS[spec.type]
    n = spec.count if spec.count is not None else count0
    if not UNIT_NAME.fullmatch(f"{spec.prefix}{n}"):
        raise ValueError(f"prefix: expected letters, digits, '_' or '-' starting with a letter, got {spec.prefix!r}")
    deg = 180 / 3.141592653589793
    if spec.angle is not None and not angle0:
        raise ValueError(f"angle: the angle between the banks of a V or W layout; the {spec.type} layout has none")
    if spec.type == "radial" and "pitch" in spec.model_fields_set:
        raise ValueError("pitch: a radial layout's units share one crank pin, at one place along the crank axis")
    included = (spec.angle if spec.angle is not None else to_si(angle0, "angle")) if angle0 else 0.0
    b0 = spec.bank
    if spec.type == "opposed" and n % 2:
        raise ValueError(f"count: an opposed layout pairs its units; expected an even count, got {n}")
    if spec.type == "V" and n % 2:
        raise ValueError(f"count: a V layout has two banks; expected an even count, got {n}")
    if spec.type == "W" and n % 3:
        raise ValueError(f"count: a W layout has three banks; expected a multiple of 3, got {n}")
    # banks, throws (default), and rows along the crank axis
    if spec.type == "in-line":
        banks = [b0] * n
        throws = [(i % 2) * 180 / deg for i in range(n)]  # adjacent throws 180 deg apart (Fig. 3.26)
        rows = list(range(n))
    elif spec.type == "opposed":  # pairs on one axis, facing each other, throws 180 deg apart: in phase
        banks = [b0 + (i % 2) * 180 / deg for i in range(n)]
        throws = [(i % 2) * 180 / deg for i in range(n)]  # adjacent throws 180 deg apart (Fig. 3.26)
        rows = list(range(n))
    elif spec.type == "V":  # two banks on the bisector +- angle/2, each pair on one crank pin
        banks = [b0 + (-0.5 if i % 2 == 0 else 0.5) * included for i in range(n)]
        throws = [(i // 2) % 2 * 180 / deg for i in range(n)]
        rows = [i // 2 for i in range(n)]
    elif spec.type == "W":
        banks = [b0 + ((i % 3) - 1) * included for i in range(n)]
        throws = [(i // 3) % 2 * 180 / deg for i in range(n)]
        rows = [i // 3 for i in range(n)]
    else:  # radial: banks evenly round, one crank pin
        banks = [b0 + i * 2 * 3.141592653589793 / n for i in range(n)]
        throws = [0.0] * n
        rows = [0] * n
    if spec.throws is not None:
        if len(spec.throws) != n:
            raise ValueError(f"throws: {len(spec.throws)} throws for {n} units; expected one throw per unit")
        throws = list(spec.throws)
    names = [f"{spec.prefix}{i + 1}" for i in range(n)]
    stray = [k for k in spec.overrides if k not in names]
    if stray:
        raise ValueError(f"overrides.{stray[0]}: the layout makes no unit {stray[0]!r}; it makes {names}")
    for key in ("throw", "bank", "position"):
        if key in spec.unit:
            raise ValueError(f"unit.{key}: the layout places its units; give a unit's {key} under overrides.NAME")
    units: dict[str, dict[str, Any]] = {}
    for i, name in enumerate(names):
        raw = copy.deepcopy(spec.unit)
        raw.update({"throw": f"{throws[i] * deg!r} deg", "bank": f"{_wrap(banks[i]) * deg!r} deg",
                    "position": f"{rows[i] * spec.pitch!r} m"})
        units[name] = _merged(raw, spec.overrides.get(name, {}))
    return units


def _merged(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """`base` with `changes` merged in, mapping by mapping (a None or a non-mapping replaces)."""
    out = dict(base)
    for key, value in changes.items():
        out[key] = _merged(out[key], value) if isinstance(value, dict) and isinstance(out.get(key), dict) else value
    return out


def _wrap(angle: float) -> float:
    """An angle folded into (-360 deg, 360 deg) [rad], the bank range a unit accepts."""
    import math
    return math.fmod(angle, 2 * math.pi)


class MultiSliderSpec(Strict):
    """`mechanism: {type: multi-slider}`: slider units on one rigid crankshaft (Section 3.10)."""

    type: Literal["multi-slider"]
    crankshaft: CrankshaftSpec = CrankshaftSpec()
    gravity: tuple[Acceleration, Acceleration, Acceleration] = Field((0.0, 0.0, 0.0), description="machine frame")
    layout: dict[str, Any] | None = Field(None, description="a named arrangement that expands into units")
    units: dict[str, UnitSpec] = Field(default_factory=dict)
    balance_shafts: dict[str, BalanceShaftSpec] = Field(default_factory=dict, max_length=8,
                                                         description="named rotating unbalances geared to the crank")

    @model_validator(mode="before")
    @classmethod
    def _expand_layout(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            return data
        for key in ("units", "balance_shafts"):  # `null` removes a key: a variant's `c2: null` removes unit c2
            if key in data and data[key] is None:
                data = {k: v for k, v in data.items() if k != key}
            elif isinstance(data.get(key), dict) and any(v is None for v in data[key].values()):
                data = {**data, key: {k: v for k, v in data[key].items() if v is not None}}
        if data.get("layout") is None:
            return data
        layout = data["layout"]
        if not isinstance(layout, dict):
            raise ValueError(f"@layout: expected a mapping, got {layout!r}")
        from pydantic import ValidationError
        try:
            made = layout_units(layout)
        except ValidationError as exc:  # the layout's own keys
            e = exc.errors()[0]
            where = ".".join(str(p) for p in e["loc"] if not str(p).startswith(("function-", "literal[")))
            msg = e["msg"].removeprefix("Value error, ")
            msg = "unknown key" if e["type"] == "extra_forbidden" else (
                "required key is missing" if e["type"] == "missing" else msg)
            raise ValueError(f"@layout.{where}: {msg}") from None
        except ValueError as exc:
            raise ValueError(f"@layout.{exc}") from None
        explicit = data.get("units") or {}
        if not isinstance(explicit, dict):
            return data
        clash = [k for k in explicit if k in made]
        if clash:
            raise ValueError(f"@units.{clash[0]}: the layout already makes a unit {clash[0]!r} (a clash of names); "
                             f"change its keys under layout.overrides.{clash[0]}, or rename it")
        return {**data, "units": {**made, **explicit}}

    @field_validator("balance_shafts")
    @classmethod
    def _shaft_names(cls, shafts: dict[str, BalanceShaftSpec]) -> dict[str, BalanceShaftSpec]:
        for name in shafts:
            if not UNIT_NAME.fullmatch(name):
                raise ValueError(f"balance shaft name {name!r}: expected letters, digits, '_' or '-' starting with a letter")
        return shafts

    @field_validator("units")
    @classmethod
    def _names(cls, units: dict[str, UnitSpec]) -> dict[str, UnitSpec]:
        for name in units:
            if not UNIT_NAME.fullmatch(name):
                raise ValueError(f"unit name {name!r}: expected letters, digits, '_' or '-' starting with a letter "
                                 "(at most 32; it prefixes the unit's signals and metrics)")
        folded: dict[str, str] = {}
        for name in units:
            if name.lower() in folded:
                raise ValueError(f"units {folded[name.lower()]!r} and {name!r} differ only in case (a clash of names)")
            folded[name.lower()] = name
        return units

    @model_validator(mode="after")
    def _some_units(self) -> "MultiSliderSpec":
        if not self.units:
            raise ValueError("@units: a multi-slider machine needs at least one unit (or a layout)")
        return self


def _mechanism_tag(value: Any) -> str:
    kind = value.get("type") if isinstance(value, dict) else getattr(value, "type", None)
    return "multi-slider" if kind == "multi-slider" else "single"


AnyMechanismSpec = Annotated[Union[Annotated[MechanismSpec, Tag("single")],
                                   Annotated[MultiSliderSpec, Tag("multi-slider")]],
                             Discriminator(_mechanism_tag)]


class ConstantSpeedDrive(Strict):
    type: Literal["constant-speed"]
    speed: PositiveAngularVelocity
    initial_angle: Angle = 0.0


class RampDrive(Strict):
    type: Literal["ramp"]
    acceleration: _quantity("angular_acceleration", 0.0, strict=True)
    initial_speed: _quantity("angular_velocity", 0.0) = 0.0
    final_speed: PositiveAngularVelocity
    initial_angle: Angle = 0.0

    @model_validator(mode="after")
    def _speeds(self) -> "RampDrive":
        if self.final_speed <= self.initial_speed:
            raise ValueError("final_speed must be greater than initial_speed")
        return self


class TorqueDrive(Strict):
    """Crank speed is a state, driven by the torque connected to mechanism.crank_torque (an FMU) plus
    stall_torque * (1 - speed / no_load_speed), or plus a constant stall_torque without no_load_speed."""

    type: Literal["torque"]
    stall_torque: Torque = 0.0
    no_load_speed: PositiveAngularVelocity | None = None
    initial_speed: AngularVelocity = 0.0
    initial_angle: Angle = 0.0


DriveSpec = Annotated[Union[ConstantSpeedDrive, RampDrive, TorqueDrive], Field(discriminator="type")]


class FMUSpec(Strict):
    """An FMU coupled to the mechanism. Parameters and start values take units, checked against the FMU's."""

    path: str
    parameters: dict[str, Any] = Field(default_factory=dict)
    start: dict[str, Any] = Field(default_factory=dict, description="initial values of states or inputs")
    interface: Literal["auto", "model-exchange", "co-simulation"] = "auto"
    step: PositiveTime | None = Field(None, description="communication step of a co-simulation FMU")
    gas: Literal["coolprop", "coolprop-constant", "fmu"] = Field(
        "fmu", description="coolprop: R, gamma and cp(T) from CoolProp air; coolprop-constant: R and gamma only "
                           "(constant cp); fmu: the FMU's own values")


class MotorSpec(Strict):
    """A DC motor's electrical input while it holds the prescribed motion (cosim.drives.MotorLosses)."""

    loss_torque: _quantity("torque", 0.0) = Field(0.0, description="constant drag the motor also supplies")
    copper_loss: _quantity("copper_loss", 0.0) = Field(0.0, description="R / K^2: copper losses per squared torque")
    regenerates: bool = Field(False, description="the supply takes power back (default: it cannot, Eq. 3.13)")


class BondSpec(Strict):
    """A power bond between two FMUs: a pair of their outputs, effort and flow, whose product times `sign` is the
    power passed along the bond (docs/energy.md); recorded in the energy books, outside the mechanism's balance."""

    effort: str = Field(description="an FMU output FMU.VARIABLE: the effort (force, torque, voltage, pressure)")
    flow: str = Field(description="an FMU output FMU.VARIABLE: the flow (velocity, speed, current, volume flow)")
    sign: Literal[1, -1] = Field(1, description="+1: effort times flow is the power in the bond's positive direction")


class GasSpec(Strict):
    """Ambient state at which CoolProp air properties are evaluated for FMUs with gas: coolprop."""

    temperature: _quantity("temperature", 0.0, strict=True) = 293.15
    pressure: _quantity("pressure", 0.0, strict=True) = 101300.0


class SimulationSpec(Strict):
    cycles: int = Field(2, ge=1, le=10_000, description="crank revolutions of a constant-speed run")
    samples_per_cycle: int = Field(1440, ge=64, le=1_000_000)  # cycle metrics need 64 (drives.MIN_CYCLE_SAMPLES)
    duration: PositiveTime | None = None
    output_step: PositiveTime | None = None
    rtol: float = Field(1e-8, gt=0, lt=1)
    atol: float = Field(1e-10, gt=0)
    max_step: PositiveTime | None = None
    max_speed: PositiveAngularVelocity = Field(1e4, description="a crank speed beyond this is treated as divergence")
    method: Literal["LSODA", "Radau", "BDF", "RK45", "DOP853"] = "LSODA"
    max_samples: int = Field(10_000_000, ge=2, description="refuse a run with more output samples (memory bound)")
    max_steps: int = Field(1_000_000, ge=1, description="end an integrated run incomplete after this many solver "
                                                        "steps (a step size collapsing, e.g. friction lock)")
    isolation: Literal["none", "process"] = Field(
        "none", description="process: run the FMUs in a child process, so a crash or hang fails the run, not cosim")
    fmu_timeout: PositiveTime = Field(60.0, description="with isolation: process, a run without progress this long is a hang")
    master: Literal["error-controlled", "fixed-step"] = Field(
        "error-controlled", description="fixed-step: every CS FMU steps output_step with its inputs held, no step "
                                        "control and no extrapolation (libcosim's and simulate_fmu's semantics)")
    order: Literal["jacobi", "gauss-seidel"] = Field("jacobi", description="fixed-step: the FMUs' order")
    keep: list[str] | None = Field(None, min_length=1, description="the series timeseries.csv keeps (time always); "
                                   "default every one. Metrics are computed from every series first")


class SweepSection(Strict):
    """Default grid of `cosim sweep`: parameter key -> "start:stop:step unit" or a list of values."""

    parameters: dict[str, str | list[str | float]]
    metrics: list[str] = Field(default_factory=lambda: ["torque_rms", "torque_peak", "power_positive_mean"])
    variants: list[str] | None = None


class TuneSection(Strict):
    """Default problem of `cosim tune`: minimise `minimise` over `vary` within `bounds`."""

    vary: str
    bounds: tuple[str | float, str | float]
    minimise: str = "torque_rms"
    variants: list[str] | None = None


Fraction = _quantity("dimensionless", 0.0)


def _spring_material(value: Any) -> str:
    from ..spring_materials import material_keys
    keys = material_keys()
    if value not in keys:
        raise ValueError(f"expected a material of the table ({', '.join(keys)}), got {value!r}")
    return value


class DesignSpringSpec(Strict):
    """The helical compression spring(s) `cosim design` sizes (EN 13906-1)."""

    material: Annotated[str, BeforeValidator(_spring_material)] = "EN10270-2-VDSiCr"
    count: int = Field(1, ge=1, le=20, description="springs in parallel on each side")
    ends: Literal["closed-ground", "closed"] = "closed-ground"
    seating: Literal["fixed-fixed", "fixed-hinged", "hinged-hinged", "fixed-free"] = "fixed-fixed"
    shot_peened: bool = True
    solid_safe: bool = Field(True, description="require tau at solid length <= 0.5 Rm")
    reserve: Fraction = Field(0.1, description="least force each spring keeps, as a fraction of its force change")
    index: tuple[float, float] = Field((4.0, 20.0), description="allowed spring index D/d")
    surge_margin: Fraction = 0.1
    harmonics: int = Field(13, ge=1, le=100)
    max_outer_diameter: PositiveLength | None = None
    min_inner_diameter: PositiveLength | None = None
    max_free_length: PositiveLength | None = None

    @model_validator(mode="after")
    def _index(self) -> "DesignSpringSpec":
        if not 1.0 < self.index[0] < self.index[1]:
            raise ValueError(f"index: expected [low, high] with 1 < low < high, got {list(self.index)}")
        return self


class DesignTolerancesSpec(Strict):
    """Production tolerances whose effect `cosim design` maps (relative, e.g. '2 %')."""

    grade: Literal[1, 2, 3] = Field(2, description="EN 15800 quality grade of the spring rate")
    mass: Fraction = Field(0.02, description="of the slider mass")
    speed: Fraction = Field(0.01, description="of the drive speed")
    method: Literal["grid", "lhs"] = "grid"
    samples: int = Field(3, ge=2, le=200, description="levels per axis (grid) or points (lhs)")
    seed: int = Field(1, description="of the Latin hypercube (method: lhs only)")

    @model_validator(mode="after")
    def _seed(self) -> "DesignTolerancesSpec":
        if "seed" in self.model_fields_set and self.method != "lhs":
            raise ValueError("@seed: seeds the Latin hypercube (method: lhs); a grid has no randomness")
        return self


class DesignWindowSpec(Strict):
    """The operating-window map: grid values as in `cosim sweep` ("10:40:2 rad/s" or a list)."""

    speed: str | list[str | float] | None = None
    stiffness: str | list[str | float] | None = None


class BeamSectionSpec(Strict):
    """A body's cross-section for the Euler-Bernoulli stresses (bending in the plane of motion)."""

    shape: Literal["rectangle", "round", "I"]
    width: PositiveLength | None = Field(None, description="rectangle: out of plane; I: flange width")
    height: PositiveLength | None = Field(None, description="rectangle, I: in the plane of bending")
    diameter: PositiveLength | None = None
    flange_thickness: PositiveLength | None = None
    web_thickness: PositiveLength | None = None

    @model_validator(mode="after")
    def _dimensions(self) -> "BeamSectionSpec":
        need = {"rectangle": ("width", "height"), "round": ("diameter",),
                "I": ("width", "height", "flange_thickness", "web_thickness")}[self.shape]
        missing = [k for k in need if getattr(self, k) is None]
        if missing:
            raise ValueError(f"a {self.shape} section needs {', '.join(missing)}")
        unused = [k for k in ("width", "height", "diameter", "flange_thickness", "web_thickness")
                  if k not in need and getattr(self, k) is not None]
        if unused:  # a dimension the shape has not: it cannot act
            raise ValueError(f"@{unused[0]}: a {self.shape} section has no {unused[0]} (it takes {', '.join(need)})")
        if self.shape == "I" and (2 * self.flange_thickness >= self.height or self.web_thickness >= self.width):
            raise ValueError("an I section needs 2 flange_thickness < height and web_thickness < width")
        return self


class BodySpec(Strict):
    section: BeamSectionSpec
    modulus: _quantity("pressure", 0.0, strict=True) = Field(210e9, description="Young's modulus E")


#: the most levels per axis of a full-grid tolerance band (three axes: at most 1000 runs)
MAX_GRID_LEVELS = 10


class DesignSection(Strict):
    """`cosim design`: from the machine and its load to a spring that can be ordered (Fig. 4.13)."""

    variant: str | None = Field(None, description="the variant designed (default: the first with a spring)")
    speed: PositiveAngularVelocity | None = Field(None, description="target speed (default: the variant's drive)")
    stiffness_bounds: tuple[Stiffness, Stiffness] | None = None
    preload: Literal["auto"] | Force = "auto"
    minimise: str = "torque_rms"
    spring: DesignSpringSpec = DesignSpringSpec()
    tolerances: DesignTolerancesSpec = DesignTolerancesSpec()
    window: DesignWindowSpec = DesignWindowSpec()
    bodies: dict[Literal["crank", "rod"], BodySpec] = Field(default_factory=dict)

    @field_validator("tolerances")
    @classmethod
    def _bounded_band(cls, t: DesignTolerancesSpec) -> DesignTolerancesSpec:
        """The band's corners stay a machine that runs, its grid a bounded number of runs, its seed numpy's."""
        for key in ("mass", "speed"):
            if not getattr(t, key) < 1.0:
                raise ValueError(f"@{key}: expected a relative span below 100 % (the band's low corner is the "
                                 f"nominal x (1 - span)), got {getattr(t, key):.4g}")
        if t.method == "grid" and t.samples > MAX_GRID_LEVELS:
            raise ValueError(f"@samples: a grid runs samples^3 points (3 axes); expected at most {MAX_GRID_LEVELS} "
                             f"levels ({MAX_GRID_LEVELS ** 3} runs), got {t.samples} ({t.samples ** 3} runs); "
                             f"for more points use method: lhs")
        if t.seed < 0:
            raise ValueError(f"@seed: expected an integer >= 0 (numpy's seed), got {t.seed}")
        return t

    @field_validator("stiffness_bounds")
    @classmethod
    def _bounds(cls, value):
        if value is not None and not value[0] < value[1]:
            raise ValueError(f"expected [lower, upper] with lower < upper, got {list(value)} N/m")
        return value


class CalibrationParameterSpec(Strict):
    """One unknown of `cosim calibrate`: its bounds, with units (a bare number only for a
    dimensionless key), and an optional start (default: mid-way)."""

    bounds: tuple[str | float, str | float]
    start: str | float | None = None


class CalibrationSection(Strict):
    """`cosim calibrate`: identify scenario keys from measured operating points (docs/calibration.md)."""

    parameters: dict[str, CalibrationParameterSpec] = Field(min_length=1, max_length=20)
    data: str | list[str] = Field(description="CSV file(s) of the measured operating points that are fitted, beside the scenario")
    predict: str | list[str] | None = Field(None, description="CSV file(s) of operating points predicted with the fitted values, never fitted")

    @property
    def data_files(self) -> list[str]:
        return [self.data] if isinstance(self.data, str) else list(self.data)

    @property
    def predict_files(self) -> list[str]:
        return [] if self.predict is None else [self.predict] if isinstance(self.predict, str) else list(self.predict)
    max_evaluations: int = Field(60, ge=1, le=10_000, description="residual evaluations of the least-squares fit")
    resonance_search: float = Field(0.5, gt=0, lt=1, description="a resonance speed is searched within +-this of the measured one")


def _published_number(value: Any) -> float:
    """A published number: a plain number (the metric's SI unit) or a quantity string ("8.84 bar"),
    converted to SI base units."""
    if isinstance(value, str):
        from ..units import registry
        try:
            return float(registry().Quantity(value.strip().replace("^", "**")).to_base_units().magnitude)
        except Exception:
            raise ValueError(f"expected a number or a quantity such as '8.84 bar', got {value!r}") from None
    return value


PublishedNumber = Annotated[float, BeforeValidator(_published_number)]


def printed_half_unit(value: Any) -> str | float | None:
    """Half a unit of the last printed digit of a published value (as written: 1.07 -> 0.005,
    "8.84 bar" -> "0.005 bar", 2500 -> 50, 13 -> 0.5), in the value's own unit."""
    import re
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        return None
    text = value if isinstance(value, str) else (str(value) if isinstance(value, int) else repr(value))
    m = re.match(r"^\s*[-+]?(\d*)(?:\.(\d*))?(?:[eE]([-+]?\d+))?\s*(.*)$", text)
    if not m or not (m[1] or m[2]):
        return None
    integer, decimals, exponent, unit = m[1] or "", m[2], int(m[3] or 0), m[4]
    if decimals:
        half = 0.5 * 10.0 ** (-len(decimals) + exponent)
    else:
        zeros = len(integer) - len(integer.rstrip("0")) if integer.strip("0") else 0
        half = 0.5 * 10.0 ** (zeros + exponent)
    return f"{half:g} {unit}" if unit else half
VERDICTS = ("reproduced", "deviates", "fitted", "not reproducible")


class PublishedValue(Strict):
    """A value the dissertation publishes for a metric of a variant, and the verdict it is expected to get.

    The comparison allows the published rounding (`rounding`, absolute; default half a unit of the
    value's last printed digit, or the reading error of a plot) plus the model tolerance
    (`tolerance`, relative, at most 2 %, default the scenario's `published_tolerance`), both fixed
    in advance. `expect` states the verdict the evidence supports, with its `cause` (deviates, not
    reproducible) or the `fitted` parameter; `cosim report` computes the verdict from the numbers and
    the tests check the two agree."""

    value: PublishedNumber
    rounding: PublishedNumber | None = Field(None, ge=0)
    tolerance: float | None = Field(None, ge=0, le=0.02)
    expect: Literal["reproduced", "deviates", "fitted", "not reproducible"] = "reproduced"
    cause: str = ""
    fitted: str | None = Field(None, description="the parameter chosen to match this value")
    source: str = Field("", description="where it is published, e.g. 'Table 3.1' or 'Fig. 5.6 (read off the plot)'")
    computed_by: str = Field("", description="a study that computes this quantity (not a run metric), e.g. compressor")
    unit: str = Field("", description="the SI unit of the value, where its name does not say it (a study's quantity)")
    same_as: str = Field("", description="SCENARIO/VARIANT/METRIC: the same computation published again in another "
                                         "table (shown and checked here, counted once)")
    reading: str = Field("", description="how the published number is read where the text leaves a choice (whose "
                                         "speed, which average, which axis); default the scenario's published_reading")

    @model_validator(mode="before")
    @classmethod
    def _bare_number(cls, data: Any) -> Any:
        if isinstance(data, (int, float, str)) and not isinstance(data, bool):
            data = {"value": data}
        if isinstance(data, dict) and data.get("rounding") is None and "value" in data:
            data = {**data, "rounding": printed_half_unit(data["value"])}
        return data

    @model_validator(mode="after")
    def _explained(self) -> "PublishedValue":
        if self.expect in ("deviates", "not reproducible") and not self.cause:
            raise ValueError(f"expect: {self.expect} needs a cause")
        if self.expect == "fitted" and not self.fitted:
            raise ValueError("expect: fitted needs the fitted parameter (fitted: ...)")
        return self


class ScenarioSpec(Strict):
    name: SafeName
    description: str = ""
    reproduces: str = Field("", description="figure or table of the dissertation this scenario reproduces")
    mechanism: AnyMechanismSpec
    spring: SpringSpec | None = None
    friction: FrictionSpec | None = None
    load: LoadSpec | None = None
    drive: DriveSpec
    simulation: SimulationSpec = SimulationSpec()
    variants: dict[str, dict[str, Any] | None] | None = None
    fmus: dict[SafeName, FMUSpec] = Field(default_factory=dict)
    connections: list[tuple[str, str]] = Field(default_factory=list)
    gas: GasSpec = GasSpec()
    motor: MotorSpec | None = None
    bonds: dict[SafeName, BondSpec] | None = Field(None, description="power bonds between FMUs (docs/energy.md)")
    record: list[str] | None = Field(None, description="FMU variables to record (default: every FMU output)")
    system: str | None = Field(None, description="an SSP file (.ssp or .ssd) whose FMUs, connections and parameter "
                                                 "sets join the scenario's own")
    sweep: SweepSection | None = None
    tune: TuneSection | None = None
    design: DesignSection | None = None
    calibration: CalibrationSection | None = None
    published: dict[str, dict[str, PublishedValue]] | None = Field(
        None, description="published values per variant and metric, for the report: a number or {value, tolerance, absolute, note}")
    published_tolerance: float = Field(0.015, ge=0, le=0.02,
                                       description="model tolerance of the published values (relative, at most 2 %)")
    published_reading: str = Field("", description="the reading of every published value of this scenario that does "
                                                   "not state its own (`reading`)")

    @model_validator(mode="before")
    @classmethod
    def _readings(cls, data: Any) -> Any:
        """Every published value without its own reading takes the scenario's `published_reading`."""
        if not (isinstance(data, dict) and isinstance(data.get("published_reading"), str) and data["published_reading"]
                and isinstance(data.get("published"), dict)):
            return data
        published = {}
        for variant, values in data["published"].items():
            if isinstance(values, dict):
                values = {m: {"value": e} if isinstance(e, (int, float, str)) and not isinstance(e, bool) else e
                          for m, e in values.items()}
                values = {m: {**e, "reading": e.get("reading") or data["published_reading"]} if isinstance(e, dict) else e
                          for m, e in values.items()}
            published[variant] = values
        return {**data, "published": published}

    @model_validator(mode="after")
    def _multi_slider(self) -> "ScenarioSpec":
        if not isinstance(self.mechanism, MultiSliderSpec):
            return self
        for key in ("spring", "friction", "load", "motor"):
            if getattr(self, key) is not None:
                raise ValueError(f"{key}: a multi-slider machine takes its {key} per unit "
                                 f"(mechanism.units.NAME.{key}, or mechanism.layout.unit.{key})"
                                 if key != "motor" else "motor: not available for a multi-slider machine")
        for key in ("design", "calibration"):
            if getattr(self, key) is not None:
                raise ValueError(f"{key}: not available for a multi-slider machine (design and calibrate one unit "
                                 "as a single mechanism)")
        clash = sorted(set(self.mechanism.units) & set(self.fmus))
        if clash:
            raise ValueError(f"fmus.{clash[0]}: an FMU and a unit are both named {clash[0]!r} (a clash of names: "
                             "both prefix series and metrics)")
        return self

    @model_validator(mode="after")
    def _duration(self) -> "ScenarioSpec":
        if (self.drive.type == "torque" or self.fmus or self.system) and self.simulation.duration is None:
            raise ValueError("simulation.duration is required with a torque drive or FMUs")
        if self.motor is not None and (self.fmus or self.drive.type == "torque"):
            raise ValueError("motor: the electrical power of a prescribed motion; a torque drive or FMUs give "
                             "theirs from the drive's own model")
        return self


def _dimensions_of(annotation: Any, keys: list[str]) -> set[str]:
    """The dimensions the dotted `keys` can have below a type annotation (unions searched member by member)."""
    found: set[str] = set()
    origin = typing.get_origin(annotation)
    args = typing.get_args(annotation)
    if origin is Annotated:
        marks = [a for a in args[1:] if isinstance(a, Dimension)]
        if marks and not keys:
            return {marks[0].name}
        return _dimensions_of(args[0], keys)
    if origin in (Union, getattr(__import__("types"), "UnionType", Union)):
        for a in args:
            found |= _dimensions_of(a, keys)
        return found
    if origin is dict and keys:
        return _dimensions_of(args[1], keys[1:])
    if annotation is float and not keys:
        return {"dimensionless"}  # a plain number (a scale, a ratio)
    if isinstance(annotation, type) and issubclass(annotation, BaseModel) and keys:
        field = annotation.model_fields.get(keys[0])
        if field is not None:
            marks = [m for m in field.metadata if isinstance(m, Dimension)]
            if marks and len(keys) == 1:
                return {marks[0].name}
            if annotation is MechanismSpec and keys[0] == "geometry" and len(keys) == 2:
                return {d for kind in KINDS.values() for k, d in kind.geometry_keys.items() if k == keys[1]}
            return _dimensions_of(field.annotation, keys[1:])
    return found


def unit_key(path: str, units: list[str] | None = None) -> str:
    """A key below a multi-slider layout as the key of the unit it sets: `mechanism.layout.unit.K` ->
    `mechanism.units.FIRST.K` (every unit has it; `units` names them, default a placeholder) and
    `mechanism.layout.overrides.NAME.K` -> `mechanism.units.NAME.K`; any other key as it is."""
    parts = path.split(".")
    if parts[:2] != ["mechanism", "layout"] or len(parts) < 4 or parts[2] not in ("unit", "overrides"):
        return path
    if parts[2] == "unit":
        return ".".join(["mechanism", "units", (units or ["c1"])[0], *parts[3:]])
    return ".".join(["mechanism", "units", *parts[3:]])


def validated_si(path: str, value: Any) -> Any:
    """A value read back from a validated spec's dump at `path`, in SI: a multi-slider layout's own keys
    (`mechanism.layout.angle`, `.bank`, `.pitch`, `.count`) stay in the spec as written ('90 deg', '2'), so
    a quantity or number string is converted here; anything else is returned as it is."""
    if not (isinstance(value, str) and path.startswith("mechanism.layout.")):
        return value  # ('auto' of spring.preload stays 'auto')
    dimension = key_dimension(path)
    if dimension is not None:
        return to_si(value, dimension)
    try:  # a count given as the string a sweep's grid holds ("2")
        return float(value)
    except ValueError:
        return value


@functools.lru_cache(maxsize=1024)
def key_dimension(path: str) -> str | None:
    """The dimension of the scenario key `path` (e.g. 'drive.speed' -> 'angular_velocity'), None when the
    key is not a quantity of the schema (a name, a count, a mapping or no key at all)."""
    path = unit_key(path)
    if path.startswith("mechanism.layout."):
        found = _dimensions_of(LayoutSpec, path.split(".")[2:])
        return next(iter(found)) if len(found) == 1 else None
    found = _dimensions_of(ScenarioSpec, path.split("."))
    return next(iter(found)) if len(found) == 1 else (sorted(found)[0] if found else None)
