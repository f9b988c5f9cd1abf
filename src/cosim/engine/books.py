"""A run's energy books from its inverse dynamics (cosim.results.energy computes and checks them):
the drive's power, and each mechanism's (or each unit's) stores, sinks and FMU bonds."""

from __future__ import annotations

import numpy as np

from ..mechanism.loads import StrokeProfile
from ..results.energy import Bond, Books, balance_failure, energy_books, merge, unit_books


def run_books(system, time: np.ndarray, dyn, fmu_force=0.0, fmu_torque=None, events=None) -> Books:
    """The books' terms of a run: `dyn` a single mechanism's Dynamics or a machine's MultiDynamics;
    `fmu_force` the FMUs' force on the slider [N] (a machine's: {unit: force}); `fmu_torque` the FMUs'
    torque on the crank [N m] or None; `events` the run's FMU events ({fmu: {"times": [s]}}). The drive's power into the mechanism [W]: a torque drive's
    torque line times the speed; a prescribed motion's inverse-dynamics torque less the FMUs' share."""
    speed = dyn.kin.speed if hasattr(dyn, "kin") else dyn.speed
    if system.drive.torque_driven:
        drive = np.asarray(system.drive.torque(speed), dtype=float) * speed
    else:
        drive = (dyn.torque - (0.0 if fmu_torque is None else fmu_torque)) * speed
    bonds = []
    if fmu_torque is not None and np.any(fmu_torque != 0.0):
        bonds.append(Bond("crank_torque", -fmu_torque * speed, "FMU torque on the crank times the crank speed"))
    times = [x for e in (events or {}).values() for x in e.get("times", ())]
    if not system.multi_slider:
        return merge(time, drive, [unit_books(time, dyn, system.mechanism, fmu_force,
                                              reversing_load=isinstance(system.load, StrokeProfile))], bonds, times)
    forces = fmu_force if isinstance(fmu_force, dict) else {}
    parts = [unit_books(time, dyn.units[u.name], u.params, forces.get(u.name, 0.0), f"{u.name}.",
                        reversing_load=isinstance(getattr(u, "load", None), StrokeProfile)) for u in system.mechanism.units]
    rotating = Books(time, np.zeros_like(time), {"shaft_and_rotating": dyn.rotating_kinetic},
                     {"rotating_gravity": dyn.rotating_gravity}, {}, np.zeros_like(time))
    return merge(time, drive, parts + [rotating], bonds, times)


def account(books: Books, window, rtol: float | None) -> tuple[dict, str | None]:
    """The books over the window (cosim.results.energy.energy_books) and the reason they fail, if so."""
    energy = energy_books(books, window.start, window.stop, rtol)
    return energy, balance_failure(energy)
