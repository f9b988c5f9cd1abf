"""Keys that act only under a condition: given where they cannot act, each is an error (a key that
cannot act is an error; docs/scenarios.md, "Keys that act only under a condition").

A key is judged in each variant it is in. Set by a variant's own overrides, it must act in that
variant (`variants.NAME.KEY`); set in the scenario's own keys, it must act in at least one variant
(a base key that one variant uses and another replaces, such as `simulation.cycles` for a prescribed
variant beside a coupled one with `duration`, is fine). Parsing only: nothing is opened here.
"""

from __future__ import annotations

from typing import Any

from ..mechanism.registry import KINDS
from .schema import MultiSliderSpec, ScenarioSpec


def _prescribed(spec: ScenarioSpec) -> bool:
    """A prescribed motion without FMUs: evaluated directly by inverse dynamics, no integrator or master."""
    return not (spec.fmus or spec.system) and spec.drive.type != "torque"


def idle_keys(spec: ScenarioSpec) -> dict[str, str]:
    """The keys given in `spec` that cannot act in it: dotted key -> why (what it needs)."""
    sim, given = spec.simulation, spec.simulation.model_fields_set
    coupled = bool(spec.fmus or spec.system)
    out: dict[str, str] = {}
    if "order" in given and sim.master != "fixed-step":
        out["simulation.order"] = ("orders the FMUs of the fixed-step master only; give simulation.master: "
                                   "fixed-step, or remove the order")
    if _prescribed(spec):
        why = ("a prescribed motion without FMUs is evaluated directly (inverse dynamics): no integrator or "
               "master runs it; it acts with a torque drive or FMUs")
        for key in ("master", "method", "rtol", "atol", "max_step", "isolation"):
            if key in given:
                out[f"simulation.{key}"] = why
    elif sim.master == "fixed-step":
        for key in ("method", "atol", "max_step"):
            if key in given:
                out[f"simulation.{key}"] = ("sets the error-controlled integrator; the fixed-step master steps the "
                                            "mechanism by classical Runge-Kutta at simulation.output_step")
    if coupled:
        for key in ("cycles", "samples_per_cycle"):
            if key in given:
                out[f"simulation.{key}"] = ("sets a prescribed run's revolutions and samples; a run with FMUs "
                                            "runs simulation.duration at simulation.output_step")
    elif spec.drive.type == "constant-speed" and sim.duration is None and "output_step" in given:
        out["simulation.output_step"] = ("a constant-speed run without simulation.duration samples "
                                         "simulation.cycles x samples_per_cycle; give the samples_per_cycle")
    if (spec.drive.type == "torque" and "no_load_speed" in spec.drive.model_fields_set
            and spec.drive.stall_torque == 0.0 and sim.output_step is not None):
        # (without output_step it acts: the default output step resolves its speed, drives.integrated_output_step)
        out["drive.no_load_speed"] = ("the speed where the line stall_torque * (1 - speed / no_load_speed) "
                                      "reaches zero; stall_torque is 0, so the line is 0 at every speed (and "
                                      "simulation.output_step is given)")
    if "isolation" in given and "simulation.isolation" not in out and not coupled:
        out["simulation.isolation"] = "runs the FMUs in a child process; this run has no FMUs"
    if "fmu_timeout" in given and (sim.isolation != "process" or not coupled):
        out["simulation.fmu_timeout"] = "bounds a run in a child process only; give simulation.isolation: process"
    if "max_speed" in given and spec.drive.type != "torque":
        out["simulation.max_speed"] = ("bounds the crank speed a torque drive integrates; this drive prescribes "
                                       f"it ({spec.drive.type})")
    elif "max_speed" in given and sim.master == "fixed-step":
        out["simulation.max_speed"] = ("bounds the crank speed of the error-controlled integrator; the fixed-step "
                                       "master stops at a non-finite state only")
    if "gas" in spec.model_fields_set and not any(f.gas.startswith("coolprop") for f in spec.fmus.values()):
        out["gas"] = ("the ambient state of CoolProp air for FMUs with gas: coolprop or coolprop-constant; "
                      "no FMU here asks for it")
    if spec.record is not None and not coupled:
        out["record"] = "names FMU variables to record; this run has no FMUs"
    loads = ({f"mechanism.units.{n}.load": u.load for n, u in spec.mechanism.units.items()}
             if isinstance(spec.mechanism, MultiSliderSpec) else {"load": spec.load})
    for key, load in loads.items():
        if (load is not None and load.type == "profile" and "sharpness" in load.model_fields_set
                and load.shape in ("constant", "linear")):
            out[f"{key}.sharpness"] = (f"shapes the exponential and logarithmic profiles; a {load.shape} one "
                                       "has none")
    frictions = ({f"mechanism.units.{n}.friction": (u.type, u.friction) for n, u in spec.mechanism.units.items()}
                 if isinstance(spec.mechanism, MultiSliderSpec) else {"friction": (spec.mechanism.type, spec.friction)})
    for key, (kind, friction) in frictions.items():
        sliding = KINDS[kind].sliding_normal if kind in KINDS else {}
        for joint, override in (friction.joints.items() if friction is not None else []):
            if override.radius is not None and joint in sliding:
                out[f"{key}.joints.{joint}.radius"] = (f"the arm of a pin joint's friction torque; {joint} of a {kind} "
                                                       "is a sliding joint (its friction is mu times its normal force)")
    return out


def _given(tree: Any, key: str) -> bool:
    """Does the raw mapping `tree` give the dotted `key` itself?"""
    node = tree
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return False
        node = node[part]
    return True


def idle_key_problems(overrides: dict[str, dict[str, Any]], specs: dict[str, ScenarioSpec]) -> list[str]:
    """The problems of a scenario's idle keys (unprefixed by the file): a variant's own key that cannot
    act in it as `variants.NAME.KEY`, a key of the scenario's own that acts in no variant as `KEY`.
    `overrides`: each variant's raw overrides ({} for the scenario without variants); `specs`: its spec."""
    problems: list[str] = []
    base: dict[str, tuple[str, int]] = {}
    for name, spec in specs.items():
        for key, why in idle_keys(spec).items():
            if _given(overrides.get(name) or {}, key):
                problems.append(f"variants.{name}.{key}: {why}")
            else:
                seen = base.get(key, (why, 0))
                base[key] = (seen[0], seen[1] + 1)
    for key, (why, count) in base.items():
        inherited = sum(1 for name in specs if not _given(overrides.get(name) or {}, key))
        if count == inherited:  # idle in every variant that takes it from the scenario's keys
            problems.append(f"{key}: {why}")
    return problems
