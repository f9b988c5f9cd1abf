"""Coulomb friction coefficient with a smooth stiction transition (as in ADAMS joint friction).

The signed coefficient mu(v) rises from 0 at v = 0 to the static value at the stiction
transition velocity, then falls to the dynamic value at the friction transition velocity,
using the cubic STEP blend. It is odd in v, so friction always opposes the sliding velocity,
and it is C1-continuous, so an ODE solver never sees a jump.
"""

from __future__ import annotations

import numpy as np

from .parameters import JointFriction


def cubic_step(x: np.ndarray, x0: float, h0: float, x1: float, h1: float) -> np.ndarray:
    """ADAMS' STEP function: h0 below x0, h1 above x1, a cubic blend with zero slopes between."""
    x = np.asarray(x, dtype=float)
    s = np.clip((x - x0) / (x1 - x0), 0.0, 1.0)
    return h0 + (h1 - h0) * s * s * (3.0 - 2.0 * s)


def friction_coefficient(sliding_velocity: np.ndarray, joint: JointFriction) -> np.ndarray:
    """Signed friction coefficient mu(v) [-] for a sliding (surface) velocity v [m/s]."""
    v = np.asarray(sliding_velocity, dtype=float)
    speed = np.abs(v)
    vs, vt = joint.stiction_velocity, joint.transition_velocity
    rising = cubic_step(speed, 0.0, 0.0, vs, joint.static)
    falling = cubic_step(speed, vs, joint.static, vt, joint.dynamic)
    magnitude = np.where(speed < vs, rising, falling)
    return np.sign(v) * magnitude
