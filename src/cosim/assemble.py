"""Assembly: a parsed variant spec becomes a runnable `System` (mechanism, drive, load, FMU plan).

This is the only place where a spec turns into runtime objects. Every problem is collected, with
its YAML key, and reported at once (`ScenarioError`) before any simulation starts: load files are
read, and every FMU's model description is read and its connections checked (nothing is
instantiated yet; that is the engine's job).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from .drives import Drive, MotorLosses, drive_from_spec, integrated_sample_count
from .errors import ScenarioError
from .mechanism.loads import ConstantForce, ForceSpline, LoadFileError, SliderLoad, StrokeProfile
from .mechanism.multi_slider import MultiSliderParameters, RotatingMass, SliderUnit, rotate_gravity
from .mechanism.parameters import JointFriction, Link, MechanismParameters, Spring, auto_preload
from .mechanism.registry import JOINTS, kind_of
from .scenario.loader import (Scenario, VariantSpec, deep_merge, leaf_keys, parse_variant, removed_message,
                              removed_section)
from .scenario.schema import MultiSliderSpec, ScenarioSpec, SimulationSpec

if TYPE_CHECKING:  # the FMU stack is imported only by a scenario with FMUs
    from .fmi.plan import CouplingPlan


@dataclass(frozen=True)
class System:
    """One runnable variant, all in SI units: what the engine simulates."""

    name: str
    #: a single mechanism, or a multi-slider machine (Section 3.10)
    mechanism: MechanismParameters | MultiSliderParameters
    drive: Drive
    simulation: SimulationSpec
    load: SliderLoad | None = None
    #: FMUs and connections, when the scenario declares FMUs
    plan: CouplingPlan | None = None
    #: CoolProp gas parameters per FMU with `gas: coolprop[-constant]` (R, gamma; cp_a1-3, T_ref), resolved at assembly
    gas_parameters: dict[str, dict[str, float]] = field(default_factory=dict)
    #: the DC motor's losses for the electrical power of a prescribed motion (`motor:`), or None
    motor: MotorLosses | None = None

    @property
    def coupled(self) -> bool:
        return self.plan is not None

    @property
    def multi_slider(self) -> bool:
        return isinstance(self.mechanism, MultiSliderParameters)

    def info(self) -> dict[str, Any]:
        """What summary.json records about the system besides its metrics."""
        m = self.mechanism
        kept = {"series_kept": list(self.simulation.keep)} if self.simulation.keep else {}
        if self.multi_slider:
            out: dict[str, Any] = {"slider_units": {
                u.name: {"kind": u.params.kind, "throw": u.throw, "bank": u.bank, "position": u.position,
                         "natural_frequency_estimate": u.params.natural_frequency_estimate(),
                         "spring_preload": u.params.spring.preload if u.params.spring else None} for u in m.units}}
        else:
            out = {"natural_frequency_estimate": m.natural_frequency_estimate(),
                   "spring_preload": m.spring.preload if m.spring else None}
        if self.plan is not None:
            out["fmus"] = {f.name: {"path": str(f.path), "interface": f.interface, "sha256": f.sha256}
                           for f in self.plan.fmus}
        if self.gas_parameters:
            out["gas"] = dict(self.gas_parameters)
        return {**out, **kept}


def mechanism_parameters(spec: ScenarioSpec) -> MechanismParameters:
    """The mechanism section (with spring and friction) as model parameters; defaults resolved. A
    multi-slider machine's is `machine_parameters`."""
    return _single(spec.mechanism, spec.spring, spec.friction, tuple(spec.mechanism.gravity))


def _single(m, spring_spec, friction_spec, gravity: tuple[float, float, float]) -> MechanismParameters:
    """One mechanism's parameters from its bodies' spec (a mechanism section or a unit), spring and friction."""
    kind = kind_of(m.type)
    crank = Link(m.crank.length, m.crank.mass, m.crank.inertia,
                 m.crank.length / 2 if m.crank.com is None else m.crank.com)
    rod = Link(m.rod.length, m.rod.mass, m.rod.inertia, m.rod.length / 2 if m.rod.com is None else m.rod.com)
    spring = None
    if spring_spec is not None:
        preload = spring_spec.preload
        if preload == "auto":
            preload = auto_preload(gravity, rod.mass, m.slider.mass + m.slider.added_mass)
        spring = Spring(spring_spec.stiffness, float(preload or 0.0), spring_spec.free_offset)
    friction: dict[str, JointFriction] = {}
    if friction_spec is not None:
        f = friction_spec
        for joint in kind.friction_joints:
            override = f.joints.get(joint)
            radius = f.pin_radius if joint in kind.rotary_joints else 0.0
            if override is not None and override.radius is not None:
                radius = override.radius
            vt = f.transition_velocity if f.transition_velocity is not None else 1.5 * f.stiction_velocity
            friction[joint] = JointFriction(
                static=override.static if override and override.static is not None else f.static,
                dynamic=override.dynamic if override and override.dynamic is not None else f.dynamic,
                radius=radius, stiction_velocity=f.stiction_velocity, transition_velocity=vt)
    return MechanismParameters(m.type, crank, rod, m.slider.mass + m.slider.added_mass, gravity, spring,
                               m.slider.damping, friction, dict(m.geometry))


def machine_parameters(spec: ScenarioSpec, base_dir: Path) -> MultiSliderParameters:
    """A multi-slider machine's parameters: each unit in its own frame (gravity rotated into it), its
    slider load read (LoadFileError for a bad spline file, naming the unit)."""
    m = spec.mechanism
    gravity = tuple(m.gravity)
    units = []
    for name, u in m.units.items():
        params = _single(u, u.spring, u.friction, rotate_gravity(gravity, u.bank))
        try:
            load = _load(u.load, base_dir, params)
        except LoadFileError as exc:
            raise LoadFileError(f"mechanism.units.{name}.load.file: {exc}") from None
        units.append(SliderUnit(name, params, u.throw, u.bank, u.position, load))
    rotating = []
    cw = m.crankshaft.counterweight
    if cw is not None:
        rotating.append(RotatingMass("counterweight", cw.mass, cw.radius, cw.angle, 1.0, 0.0, cw.position, True))
    for name, b in m.balance_shafts.items():
        rotating.append(RotatingMass(name, b.mass, b.radius, b.angle, b.ratio, b.inertia, b.position, False))
    return MultiSliderParameters(tuple(units), m.crankshaft.inertia, tuple(rotating), gravity)


def _load(ld, base_dir: Path, params: MechanismParameters) -> SliderLoad | None:
    """The external slider force of a `load:` section (the scenario's or a unit's) on the mechanism
    `params` (LoadFileError for a bad spline file)."""
    if ld is None:
        return None
    if ld.type == "blanking":
        from .mechanism.punching import blanking_force_spline
        return blanking_force_spline(params, ld.peak_force, ld.work, ld.before_bdc)
    if ld.type == "spline":
        path = Path(ld.file)
        return ForceSpline.from_csv(path if path.is_absolute() else base_dir / path, ld.scale)
    if ld.type == "profile":
        return StrokeProfile(ld.shape, ld.amplitude, ld.sharpness)
    return ConstantForce(ld.force)


def _joint_name_problems(spec: ScenarioSpec) -> list[str]:
    if isinstance(spec.mechanism, MultiSliderSpec):
        sections = [(f"mechanism.units.{n}.friction", u.type, u.friction) for n, u in spec.mechanism.units.items()]
    else:
        sections = [("friction", spec.mechanism.type, spec.friction)]
    problems = []
    for key, kind, friction in sections:
        if friction is None:
            continue
        allowed = JOINTS[kind]
        problems += [f"{key}.joints.{j}: no such joint in a {kind}; expected one of {list(allowed)}"
                     for j in friction.joints if j not in allowed]
    return problems


def _ssp_system(file: str, base_dir: Path):
    """The checked SSP system of a scenario's `system:` key (cosim.ssp.SspPlan), or its problem."""
    from .fmi.plan import resolve_path
    from .ssp import SspError, plan_ssp
    from .ssp.plan import extracted_ssp
    path = resolve_path(file, base_dir)
    if path is None:
        return None, [f"system: SSP file not found: {file}"]
    try:
        return plan_ssp(extracted_ssp(path)), []
    except SspError as exc:
        return None, [f"system: {exc}"]


def _fixed_step_problems(spec: ScenarioSpec, plan, step_hints: dict[str, float]) -> list[str]:
    """What the fixed-step master cannot run: Model Exchange FMUs (it steps Co-Simulation ones), FMU
    steps other than its one step (simulation.output_step): a scenario FMU's
    `step`, an SSP component's osp:StepSizeHint (`step_hints`)."""
    from .drives import integrated_output_step
    problems = []
    h = integrated_output_step(spec.simulation, drive_from_spec(spec.drive))
    for f in (plan.fmus if plan is not None else []):
        if f.interface.value != "co-simulation":
            problems.append(f"fmus.{f.name}: simulation.master: fixed-step steps Co-Simulation FMUs; this one runs "
                            "as Model Exchange (give interface: co-simulation, or master: error-controlled)")
        imported = f.name not in spec.fmus  # a system: component, whose step is its hint
        step = step_hints.get(f.name) if imported else spec.fmus[f.name].step
        if step is not None and abs(step - h) > 1e-12 * h:
            given = (f"system: component {f.name!r}: its osp:StepSizeHint is {step:g} s" if imported
                     else f"fmus.{f.name}.step: {step:g} s")
            problems.append(f"{given}; the fixed-step master of a scenario steps every FMU at "
                            f"simulation.output_step ({h:g} s)")
    duration = spec.simulation.duration
    if duration and h > 0:  # in the master's integer nanoseconds, as engine.fixed_step counts its steps
        d_ns, h_ns = round(duration * 1e9), round(h * 1e9)
        if h_ns < 1 or abs(round(d_ns / h_ns) * h_ns - d_ns) > 1 or d_ns < h_ns:
            problems.append(f"simulation.duration ({duration:g} s) is not a whole number of fixed steps "
                            f"(simulation.output_step {h:g} s)")
    return problems


def _gas_parameters(spec: ScenarioSpec, plan: CouplingPlan | None) -> dict[str, dict[str, float]]:
    """CoolProp gas parameters per FMU that asks for them (gas: coolprop or coolprop-constant)."""
    wanted = {f.name: f.gas for f in (plan.fmus if plan is not None else []) if f.gas.startswith("coolprop")}
    if not wanted:
        return {}
    from .gas import air_properties, cp_coefficients
    constant = air_properties(spec.gas.temperature, spec.gas.pressure).fmu_parameters()
    varying = (cp_coefficients(spec.gas.temperature, spec.gas.pressure)
               if any(g == "coolprop" for g in wanted.values()) else {})
    return {name: {**constant, **(varying if gas == "coolprop" else {})} for name, gas in wanted.items()}


def assemble(name: str, spec: ScenarioSpec, base_dir: Path) -> tuple[System | None, list[str]]:
    """The system of one validated variant spec, or None and its problems (unprefixed YAML keys)."""
    problems = _joint_name_problems(spec)
    multi = isinstance(spec.mechanism, MultiSliderSpec)
    try:
        mechanism = machine_parameters(spec, base_dir) if multi else mechanism_parameters(spec)
        load = None if multi else _load(spec.load, base_dir, mechanism)
    except LoadFileError as exc:
        return None, problems + [str(exc) if multi else f"load.file: {exc}"]
    plan, system = None, None
    if spec.fmus or spec.connections or spec.system:
        from .fmi.plan import build_plan
        if spec.system:
            system, found = _ssp_system(spec.system, base_dir)
            problems += found
        if not problems:
            plan, found = build_plan(spec, base_dir, system)
            problems += found
    if spec.simulation.master == "fixed-step":
        problems += _fixed_step_problems(spec, plan, system.step_hints if system is not None else {})
    drive = drive_from_spec(spec.drive)
    # an FMU-coupled run samples on the integrator's grid whatever its drive
    samples = (integrated_sample_count(spec.simulation, drive) if plan is not None
               else drive.sample_count(spec.simulation))
    if samples > spec.simulation.max_samples:
        problems.append(f"simulation: {samples:.3g} output samples (about {samples * 45 * 8 / 2 ** 30:.3g} GiB of "
                        f"series) exceed simulation.max_samples ({spec.simulation.max_samples}); lengthen output_step, "
                        "shorten the run, or raise max_samples explicitly")
    if problems:
        return None, problems
    if spec.simulation.keep:
        from .results.series import series_names
        record = [f"{f}.{v}" for f, names in (plan.record.items() if plan is not None else []) for v in names]
        known = series_names(mechanism, record)
        problems += [f"simulation.keep[{i}]: {name!r} is no series of this run" for i, name in
                     enumerate(spec.simulation.keep) if name not in known]
        if problems:
            return None, problems
    motor = None if spec.motor is None else MotorLosses(spec.motor.loss_torque, spec.motor.copper_loss,
                                                        spec.motor.regenerates)
    return System(name, mechanism, drive, spec.simulation, load, plan,
                  _gas_parameters(spec, plan), motor), []


def build_variant(name: str, merged: dict[str, Any], base_dir: Path) -> tuple[System | None, ScenarioSpec | None,
                                                                                 list[str]]:
    """Parse and assemble one merged variant tree (sweep points, tuning): system, spec and problems."""
    spec, problems = parse_variant(merged)
    if spec is None:
        return None, None, problems
    system, problems = assemble(name, spec, base_dir)
    return system, spec, problems


def assemble_scenario(scenario: Scenario) -> list[System]:
    """Every variant of a parsed scenario as a system; ScenarioError listing every problem at once.
    A problem of the base file is reported once, under its own key."""
    where = f"{scenario.label}: "
    base_raw = {k: v for k, v in scenario.raw.items() if k != "variants"}
    _, _, base_problems = build_variant("base", base_raw, scenario.path.parent)
    problems = [where + m for m in base_problems]
    systems = []
    for variant in scenario.variants:
        prefix = f"variants.{variant.name}." if scenario.raw.get("variants") else ""
        system, found = assemble(variant.name, variant.spec, variant.base_dir)
        problems += [where + prefix + m for m in found if m not in base_problems]
        if system is not None:
            systems.append(system)
    if problems:
        raise ScenarioError(list(dict.fromkeys(problems)))
    return systems


def with_overrides(scenario: Scenario, variant: str, overrides: dict[str, Any]) -> VariantSpec:
    """A variant of `scenario` with scenario keys overridden (nested mappings merged). A key inside a
    section the variant removes (`spring.stiffness` under `spring: null`) is refused: it does not apply."""
    written = deep_merge({k: v for k, v in scenario.raw.items() if k != "variants"},
                         scenario.variant_overrides()[variant])
    removed = [(key, section) for key, value in leaf_keys(overrides)
               if (section := removed_section(written, key, into=isinstance(value, dict))) is not None]
    if removed:
        raise ScenarioError([f"{scenario.label}: variants.{variant}: {removed_message(key, section)}; "
                             f"run a variant that has it" for key, section in removed])
    tree = deep_merge(written, overrides)
    spec, problems = parse_variant(tree)
    if spec is None:
        raise ScenarioError([f"{scenario.label}: variants.{variant} with overrides: {m}" for m in problems])
    return VariantSpec(variant, spec, scenario.path.parent)
