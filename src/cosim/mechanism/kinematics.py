"""Planar kinematics of any registered mechanism kind (Eqs. 2.24-2.34, 2.50-2.53), vectorised.

The mechanisms are scleronomic (one coordinate, no explicit time), so every velocity is the crank
speed times a function of angle and every acceleration is acceleration * dq/da + speed^2 * d2q/da2.
`unit_kinematics` computes positions and the two derivatives with respect to the crank angle once;
`UnitKinematics.at(speed, acceleration)` scales them to any crank motion. Positions [m], angles
[rad], velocities [m/s], accelerations [m/s^2]; plane vectors have shape (n, 2).
"""

from __future__ import annotations

import numpy as np

from .geometry import Kinematics, UnitKinematics
from .parameters import MechanismParameters
from .registry import kind_of

__all__ = ["Kinematics", "UnitKinematics", "unit_kinematics", "slider_state", "kinematics", "generalized_inertia"]


def unit_kinematics(p: MechanismParameters, angle) -> UnitKinematics:
    """Positions and angle derivatives of the mechanism kind named in `p`."""
    return kind_of(p.kind).unit_kinematics(p, angle)


def slider_state(p: MechanismParameters, angle: float, speed: float) -> tuple[float, float]:
    """Slider position [m] and velocity [m/s] at one crank angle and speed, in plain floats.

    The same Eqs. 2.27-2.28 as `unit_kinematics`, for the co-simulation master's right-hand side,
    where numpy's per-call overhead on one-element arrays would dominate.
    """
    return kind_of(p.kind).slider_state(p, angle, speed)


def kinematics(p: MechanismParameters, angle, speed, acceleration) -> Kinematics:
    """Kinematics of the mechanism kind named in `p` for a crank motion."""
    return unit_kinematics(p, angle).at(speed, acceleration)


def generalized_inertia(p: MechanismParameters, angle) -> np.ndarray:
    """Configuration-dependent inertia J(alpha) about the crank axis [kg m^2]."""
    return unit_kinematics(p, angle).generalized_inertia(p)
