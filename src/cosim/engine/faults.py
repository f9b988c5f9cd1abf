"""Faults injected into the engine, for the tests of the energy balance only (never in a real run).

`COSIM_TEST_FAULT` names one; unset (always, outside tests) the engine is untouched:

- `unrecorded_force`: a force on the slider is applied to the equations but not recorded;
- `unapplied_force`: a force on the slider is recorded but not applied to the equations;
- `state_reset`: the crank speed is reset by 1 % halfway through the last revolution, without an impulse.

The force is `COSIM_TEST_FAULT_FORCE` [N] (10 N unless set) times sin(crank angle), so it does work
over a cycle, on a single mechanism's slider or a multi-slider machine's first unit's (times the sine
of that unit's own crank angle); prescribed and torque-driven runs, under either master, take the faults.
"""

from __future__ import annotations

import os
from dataclasses import replace

import numpy as np

FAULTS = ("unrecorded_force", "unapplied_force", "state_reset")


def fault() -> str | None:
    """The injected fault's name, or None (the variable unset or empty)."""
    name = os.environ.get("COSIM_TEST_FAULT") or None
    if name is not None and name not in FAULTS:
        raise ValueError(f"COSIM_TEST_FAULT={name!r}: expected one of {', '.join(FAULTS)}")
    return name


def force_amplitude(name: str) -> float:
    """The fault force's amplitude [N] when fault `name` is injected, else 0."""
    return float(os.environ.get("COSIM_TEST_FAULT_FORCE", "10")) if fault() == name else 0.0


def reset_speed(time: np.ndarray, angle: np.ndarray, speed: np.ndarray) -> np.ndarray:
    """The speed with `state_reset` injected: +1 % from halfway through the last revolution."""
    if fault() != "state_reset":
        return speed
    from ..results.metrics import last_cycle
    w = last_cycle(time, angle)
    out = np.array(speed, dtype=float)
    out[(w.start + w.stop) // 2:] *= 1.01
    return out


def inject_force(dyn, evaluate):
    """`dyn` (cosim.mechanism.Dynamics) with a force fault injected; `evaluate(extra_force)` is the same
    inverse dynamics with an extra force on the slider [N] (None where the stepped loop applied it already)."""
    name = fault()
    if name not in ("unrecorded_force", "unapplied_force"):
        return dyn
    force = force_amplitude(name) * np.sin(dyn.kin.angle)
    if name == "unrecorded_force":
        if evaluate is None:  # the stepped loop applied it, and its recorded slider force never had it
            return dyn
        applied = evaluate(force)
        return replace(applied, external_force=applied.external_force - force)
        return replace(applied, external_force=applied.external_force - force)
    return replace(dyn, external_force=dyn.external_force + force)


def inject_machine_force(dyn, evaluate, unit: str, stepped: bool = False):
    """A multi-slider machine's inverse dynamics `dyn` (MultiDynamics) with a force fault on unit `unit`'s
    slider; `evaluate(forces)` is the same inverse dynamics with extra forces per unit [N]; `stepped`: the
    stepped loop applied the force already (the evaluation is then not needed)."""
    name = fault()
    if name not in ("unrecorded_force", "unapplied_force"):
        return dyn
    own = dyn.units[unit]
    force = force_amplitude(name) * np.sin(own.kin.angle)
    if name == "unrecorded_force":
        if stepped:  # the stepped loop applied it, and its recorded slider forces never had it
            return dyn
        applied = evaluate({unit: force})
        units = dict(applied.units)
        units[unit] = replace(units[unit], external_force=units[unit].external_force - force)
        return replace(applied, units=units)
    units = dict(dyn.units)
    units[unit] = replace(own, external_force=own.external_force + force)
    return replace(dyn, units=units)
