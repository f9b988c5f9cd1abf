"""Coulomb friction coefficient with a smooth stiction transition (as in ADAMS joint friction).

The signed coefficient mu(v) rises from 0 at v = 0 to the static value at the stiction
transition velocity, then falls to the dynamic value at the friction transition velocity,
using the cubic STEP blend. It is odd in v, so friction always opposes the sliding velocity,
and it is C1-continuous, so an ODE solver never sees a jump.
"""

from __future__ import annotations

import numpy as np

# Type hints name cosim.mechanism.parameters.JointFriction: parameters imports the registry of kinds, whose
# kinds import this module, so importing it here would make a cycle.


def cubic_step(x: np.ndarray, x0: float, h0: float, x1: float, h1: float) -> np.ndarray:
    """ADAMS' STEP function: h0 below x0, h1 above x1, a cubic blend with zero slopes between."""
    x = np.asarray(x, dtype=float)
    s = np.clip((x - x0) / (x1 - x0), 0.0, 1.0)
    return h0 + (h1 - h0) * s * s * (3.0 - 2.0 * s)


def friction_coefficient(sliding_velocity: np.ndarray, joint: "JointFriction") -> np.ndarray:
    """Signed friction coefficient mu(v) [-] for a sliding (surface) velocity v [m/s]."""
    v = np.asarray(sliding_velocity, dtype=float)
    speed = np.abs(v)
    vs, vt = joint.stiction_velocity, joint.transition_velocity
    rising = cubic_step(speed, 0.0, 0.0, vs, joint.static)
    falling = cubic_step(speed, vs, joint.static, vt, joint.dynamic)
    magnitude = np.where(speed < vs, rising, falling)
    return np.sign(v) * magnitude


def coefficient_function(joint: "JointFriction", arm: float = 1.0, gain: float = 1.0):
    """`friction_coefficient` of one joint in plain floats, for the scalar kernel's hot path: a function
    v -> gain mu(arm v) [-] with the same operations as the vectorised form (the same numbers to the last bit,
    a test holds it); arm turns a relative speed into the sliding speed [m/s], gain scales the result."""
    vs, vt, static, dynamic = joint.stiction_velocity, joint.transition_velocity, joint.static, joint.dynamic
    rise, fall, drop = vs - 0.0, vt - vs, dynamic - static

    def mu(v: float) -> float:
        v = v * arm
        speed = abs(v)
        if speed < vs:
            s = (speed - 0.0) / rise
            s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
            magnitude = gain * (0.0 + (static - 0.0) * s * s * (3.0 - 2.0 * s))
        else:
            s = (speed - vs) / fall
            s = 0.0 if s < 0.0 else (1.0 if s > 1.0 else s)
            magnitude = gain * (static + drop * s * s * (3.0 - 2.0 * s))
        return magnitude if v > 0.0 else (-magnitude if v < 0.0 else 0.0 * magnitude)

    return mu


def rotary_factor(joint: "JointFriction | None"):
    """A pin joint's friction torque per newton of joint force in floats, -mu(w r) r [m], as a function of
    the relative speed w [rad/s] (`Mechanism.rotary_friction`); None without friction or radius."""
    if joint is None or joint.radius == 0.0:
        return None
    return coefficient_function(joint, joint.radius, -joint.radius)


def sliding_factor(joint: "JointFriction | None"):
    """A sliding joint's friction force per newton of normal force in floats, -mu(v) [-], as a function
    of the sliding velocity v [m/s] (`Mechanism.sliding_friction`); None without friction."""
    if joint is None:
        return None
    return coefficient_function(joint, 1.0, -1.0)
