"""Read a scenario YAML file once into typed, SI-unit variant configurations.

Every problem found is collected and reported together, each naming the file and its YAML key
(`ScenarioError.problems`); the CLI prints one line per problem and exits with code 2.
"""

from __future__ import annotations

import copy
import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from pydantic import ValidationError

from ..mechanism.loads import ConstantForce, ForceSpline, LoadFileError, SliderLoad, StrokeProfile
from ..mechanism.parameters import JOINTS, JointFriction, Link, MechanismParameters, Spring, auto_preload
from .schema import DriveSpec, ScenarioSpec, SimulationSpec

#: Joints whose friction is a torque (pin or ball radius), per mechanism.
ROTARY_JOINTS = {"slider-crank": ("A", "B", "C"), "scotch-yoke": ("A",)}
#: Joints with relative motion; the Scotch-yoke's slider and yoke move together at D.
FRICTION_JOINTS = {"slider-crank": ("A", "B", "C", "D"), "scotch-yoke": ("A", "B", "C", "E")}


class ScenarioError(Exception):
    """One or more problems in a scenario file; `problems` holds one line each."""

    def __init__(self, problems: list[str]):
        super().__init__("\n".join(problems))
        self.problems = problems


@dataclass(frozen=True)
class VariantConfig:
    """One runnable variant: the mechanism, its load, drive and simulation settings (SI units)."""

    name: str
    mechanism: MechanismParameters
    drive: Any  # one of the drive specs of schema.DriveSpec
    simulation: SimulationSpec
    load: SliderLoad | None
    spec: ScenarioSpec
    coupling: Any = None  # cosim.coupling.CouplingPlan when the scenario declares FMUs


@dataclass(frozen=True)
class Scenario:
    name: str
    path: Path
    sha256: str
    spec: ScenarioSpec
    variants: list[VariantConfig]


def deep_merge(base: dict[str, Any], overrides: dict[str, Any]) -> dict[str, Any]:
    """Recursively apply `overrides` onto a copy of `base`; a None value replaces the whole key."""
    merged = copy.deepcopy(base)
    for key, value in overrides.items():
        if isinstance(value, dict) and isinstance(merged.get(key), dict):
            merged[key] = deep_merge(merged[key], value)
        else:
            merged[key] = copy.deepcopy(value)
    return merged


def _location(raw: Any, loc: tuple[Any, ...]) -> str:
    """Dotted YAML key of a pydantic error location, without the union tags pydantic inserts."""
    parts: list[str] = []
    node = raw
    for item in loc:
        if isinstance(node, dict) and item not in node and node.get("type") == item:
            continue  # discriminated-union tag
        if isinstance(item, int):
            parts[-1:] = [f"{parts[-1]}[{item}]"] if parts else [f"[{item}]"]
            node = node[item] if isinstance(node, (list, tuple)) and item < len(node) else None
            continue
        if item in ("function-after", "function-before") or str(item).startswith(("function-", "literal[")):
            continue
        parts.append(str(item))
        node = node.get(item) if isinstance(node, dict) else None
    return ".".join(parts) or "(top level)"


def _messages(error: ValidationError, raw: Any, prefix: str) -> list[str]:
    problems = []
    for e in error.errors():
        key = _location(raw, tuple(e["loc"]))
        msg = e["msg"].removeprefix("Value error, ")
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        elif e["type"] == "missing":
            msg = "required key is missing"
        elif e["type"] == "union_tag_invalid":
            msg = f"unknown type {e.get('input', {}).get('type')!r}; expected one of {e['ctx']['expected_tags']}"
        elif e["type"] == "literal_error":
            msg = f"expected {e['ctx']['expected']}, got {e.get('input')!r}"
        if e["type"] != "missing" and key != "(top level)" and "input" in e and e["type"] in ("model_type", "dict_type"):
            msg = f"expected a mapping, got {e['input']!r}"
        problems.append(f"{prefix}{key}: {msg}")
    return problems


def _mechanism(spec: ScenarioSpec) -> MechanismParameters:
    m = spec.mechanism
    crank = Link(m.crank.length, m.crank.mass, m.crank.inertia,
                 m.crank.length / 2 if m.crank.com is None else m.crank.com)
    rod = Link(m.rod.length, m.rod.mass, m.rod.inertia, m.rod.length / 2 if m.rod.com is None else m.rod.com)
    spring = None
    if spec.spring is not None:
        preload = spec.spring.preload
        if preload == "auto":
            preload = auto_preload(m.gravity, rod.mass, m.slider.mass)
        spring = Spring(spec.spring.stiffness, float(preload or 0.0), spec.spring.free_offset)
    friction: dict[str, JointFriction] = {}
    if spec.friction is not None:
        f = spec.friction
        for joint in FRICTION_JOINTS[m.type]:
            override = f.joints.get(joint)
            radius = f.pin_radius if joint in ROTARY_JOINTS[m.type] else 0.0
            if override is not None and override.radius is not None:
                radius = override.radius
            vt = f.transition_velocity if f.transition_velocity is not None else 1.5 * f.stiction_velocity
            friction[joint] = JointFriction(
                static=override.static if override and override.static is not None else f.static,
                dynamic=override.dynamic if override and override.dynamic is not None else f.dynamic,
                radius=radius, stiction_velocity=f.stiction_velocity, transition_velocity=vt)
    return MechanismParameters(m.type, crank, rod, m.slider.mass, tuple(m.gravity), spring,
                               m.slider.damping, friction)


def _load(spec: ScenarioSpec, base_dir: Path) -> SliderLoad | None:
    ld = spec.load
    if ld is None:
        return None
    if ld.type == "blanking":
        from ..mechanism.punching import blanking_force_spline
        return blanking_force_spline(_mechanism(spec), ld.peak_force, ld.work)
    if ld.type == "spline":
        path = Path(ld.file)
        return ForceSpline.from_csv(path if path.is_absolute() else base_dir / path, ld.scale)
    if ld.type == "profile":
        return StrokeProfile(ld.shape, ld.amplitude, ld.sharpness)
    return ConstantForce(ld.force)


def _check_joint_names(spec: ScenarioSpec) -> list[str]:
    if spec.friction is None:
        return []
    allowed = JOINTS[spec.mechanism.type]
    return [f"friction.joints.{j}: no such joint in a {spec.mechanism.type}; expected one of {list(allowed)}"
            for j in spec.friction.joints if j not in allowed]


def _build_variant(name: str, merged: dict[str, Any], base_dir: Path) -> tuple[VariantConfig | None, list[str]]:
    """Validate one merged variant; returns its configuration (or None) and its problems (unprefixed keys)."""
    try:
        spec = ScenarioSpec.model_validate(merged)
    except ValidationError as exc:
        return None, _messages(exc, merged, "")
    problems = _check_joint_names(spec)
    try:
        load = _load(spec, base_dir)
    except LoadFileError as exc:
        return None, problems + [f"load.file: {exc}"]
    coupling = None
    if spec.fmus or spec.connections:
        from ..coupling import build_plan
        coupling, found = build_plan(spec, base_dir)
        problems += found
    if problems:
        return None, problems
    return VariantConfig(name, _mechanism(spec), spec.drive, spec.simulation, load, spec, coupling), []


def load_scenario(path: str | Path) -> Scenario:
    """Parse and validate a scenario file into its variants; raises ScenarioError listing all problems."""
    path = Path(path)
    where = f"{path}: "
    try:
        text = path.read_text()
    except OSError as exc:
        raise ScenarioError([f"{path}: cannot read the scenario file ({exc.strerror or exc})"]) from None
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        line = f" line {mark.line + 1}" if mark else ""
        raise ScenarioError([f"{path}:{line}: not valid YAML ({getattr(exc, 'problem', exc)})"]) from None
    if not isinstance(raw, dict):
        raise ScenarioError([f"{where}(top level): expected a mapping of scenario keys"])

    try:
        base = ScenarioSpec.model_validate(raw)
    except ValidationError as exc:
        raise ScenarioError([where + m for m in _messages(exc, raw, "")]) from None
    base_raw = {k: v for k, v in raw.items() if k != "variants"}
    _, base_problems = _build_variant("base", base_raw, path.parent)
    problems = [where + m for m in base_problems]

    variants: list[VariantConfig] = []
    for name, overrides in (raw.get("variants") or {"base": {}}).items():
        prefix = f"variants.{name}." if raw.get("variants") else ""
        if overrides is not None and not isinstance(overrides, dict):
            problems.append(f"{where}variants.{name}: expected a mapping of overrides, got {overrides!r}")
            continue
        config, found = _build_variant(str(name), deep_merge(base_raw, overrides or {}), path.parent)
        # a problem the base file already has is reported once, under its own key
        problems += [where + prefix + m for m in found if m not in base_problems]
        if config is not None:
            variants.append(config)
    if problems:
        raise ScenarioError(list(dict.fromkeys(problems)))
    return Scenario(base.name, path, hashlib.sha256(text.encode()).hexdigest(), base, variants)


__all__ = ["ScenarioError", "Scenario", "VariantConfig", "load_scenario", "deep_merge", "DriveSpec"]
