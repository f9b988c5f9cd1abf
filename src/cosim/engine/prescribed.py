"""Prescribed crank motion (constant speed, speed ramp): vectorised inverse dynamics over every sample."""

from __future__ import annotations

import numpy as np

from ..mechanism.dynamics import Dynamics, Mechanism


def external_force(system, mech: Mechanism, angle, position, velocity) -> np.ndarray | float:
    """The scenario's slider load [N along +x] on the given motion (0 without a load)."""
    if system.load is None:
        return 0.0
    p = mech.params
    return system.load(angle, position, velocity, p.mid_stroke, p.crank.length)


def inverse_dynamics(system, mech: Mechanism, angle, speed, acceleration, extra_force=0.0) -> Dynamics:
    """Inverse dynamics with the scenario's slider load (plus `extra_force`, e.g. an FMU's) on the motion."""
    kin = mech.kinematics(angle, speed, acceleration)
    f_ext = external_force(system, mech, kin.angle, kin.slider_position, kin.slider_velocity)
    if not np.isscalar(extra_force) or extra_force != 0.0:
        f_ext = extra_force + np.broadcast_to(f_ext, np.shape(angle))
    return mech.inverse_dynamics(angle, speed, acceleration, f_ext, kin=kin)  # the kinematics once, not twice


def prescribed_motion(system) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Time [s], crank angle [rad], speed [rad/s], acceleration [rad/s^2] of a prescribed drive."""
    t = system.drive.time_grid(system.simulation)
    return (t, *system.drive.motion(t))
