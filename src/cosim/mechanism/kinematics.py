"""Planar kinematics of the slider-crank and Scotch-yoke (Eqs. 2.24-2.34, 2.50-2.53), vectorised.

The mechanisms are scleronomic (one coordinate, no explicit time), so every velocity is the crank
speed times a function of angle and every acceleration is acceleration * dq/da + speed^2 * d2q/da2.
`unit_kinematics` computes positions and the two derivatives with respect to the crank angle once;
`UnitKinematics.at(speed, acceleration)` scales them to any crank motion. Positions [m], angles
[rad], velocities [m/s], accelerations [m/s^2]; plane vectors have shape (n, 2).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .parameters import MechanismParameters


def _pair(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Stack two (n,) arrays into (n, 2) (cheaper than np.stack for the short arrays of an ODE step)."""
    out = np.empty((x.shape[0], 2))
    out[:, 0] = x
    out[:, 1] = y
    return out


@dataclass(frozen=True)
class Kinematics:
    """Positions, velocities and accelerations of every body for a crank motion."""

    angle: np.ndarray
    speed: np.ndarray
    acceleration: np.ndarray
    #: crank pin B
    pin: np.ndarray
    pin_velocity: np.ndarray
    pin_acceleration: np.ndarray
    #: crank centre of mass
    crank_com: np.ndarray
    crank_com_velocity: np.ndarray
    crank_com_acceleration: np.ndarray
    #: connecting rod (or yoke) centre of mass
    rod_com: np.ndarray
    rod_com_velocity: np.ndarray
    rod_com_acceleration: np.ndarray
    #: rod angle phi from +x (0 for the yoke, which only translates), its rate and acceleration
    rod_angle: np.ndarray
    rod_speed: np.ndarray
    rod_acceleration: np.ndarray
    #: slider joint position on the x axis (joint C of the slider-crank, D of the Scotch-yoke)
    slider_position: np.ndarray
    slider_velocity: np.ndarray
    slider_acceleration: np.ndarray


@dataclass(frozen=True)
class UnitKinematics:
    """Positions and their first (d/da) and second (d2/da2) derivatives with respect to crank angle."""

    angle: np.ndarray
    pin: tuple[np.ndarray, np.ndarray, np.ndarray]
    crank_com: tuple[np.ndarray, np.ndarray, np.ndarray]
    rod_com: tuple[np.ndarray, np.ndarray, np.ndarray]
    rod_angle: tuple[np.ndarray, np.ndarray, np.ndarray]
    slider: tuple[np.ndarray, np.ndarray, np.ndarray]

    def at(self, speed, acceleration) -> Kinematics:
        """Kinematics for crank speed [rad/s] and acceleration [rad/s^2] (arrays or scalars)."""
        w = np.broadcast_to(np.asarray(speed, dtype=float), self.angle.shape)
        e = np.broadcast_to(np.asarray(acceleration, dtype=float), self.angle.shape)
        w2, wv, ev = w * w, w[:, None], e[:, None]

        def vec(q):
            return q[0], wv * q[1], ev * q[1] + (w2[:, None]) * q[2]

        def sca(q):
            return q[0], w * q[1], e * q[1] + w2 * q[2]

        return Kinematics(self.angle, w, e, *vec(self.pin), *vec(self.crank_com), *vec(self.rod_com),
                          *sca(self.rod_angle), *sca(self.slider))

    def generalized_inertia(self, p: MechanismParameters) -> np.ndarray:
        """J(alpha) about the crank axis [kg m^2]; kinetic energy T = J speed^2 / 2 (Eqs. 2.32, 2.35)."""
        g1, g2 = self.crank_com[1], self.rod_com[1]
        return (p.crank.inertia + p.crank.mass * np.einsum("ij,ij->i", g1, g1)
                + p.rod.mass * np.einsum("ij,ij->i", g2, g2)
                + p.rod.inertia * self.rod_angle[1] ** 2
                + p.slider_mass * self.slider[1] ** 2)


def _rotating_point(radius: float, c: np.ndarray, s: np.ndarray):
    """A point at `radius` on the crank: position and its angle derivatives."""
    return radius * _pair(c, s), radius * _pair(-s, c), radius * _pair(-c, -s)


def unit_kinematics(p: MechanismParameters, angle) -> UnitKinematics:
    """Positions and angle derivatives of the mechanism kind named in `p`."""
    a = np.atleast_1d(np.asarray(angle, dtype=float))
    c, s = np.cos(a), np.sin(a)
    l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
    pin = _rotating_point(l1, c, s)
    g1 = _rotating_point(r1, c, s)
    if p.kind == "slider-crank":
        # Eq. 2.50: l1 sin a + l2 sin phi = 0 (phi = -beta of Eq. 2.25), slider at l1 cos a + l2 cos phi
        sin_phi = -(l1 / l2) * s
        cos_phi = np.sqrt(1.0 - sin_phi * sin_phi)
        phi = np.arctan2(sin_phi, cos_phi)
        phi_1 = -l1 * c / (l2 * cos_phi)  # Eq. 2.26 per unit speed
        phi_2 = (l2 * phi_1 * phi_1 * sin_phi + l1 * s) / (l2 * cos_phi)
        x = l1 * c + l2 * cos_phi  # Eq. 2.27 measured from the crank axis
        x_1 = -l1 * s - l2 * phi_1 * sin_phi  # Eq. 2.28 per unit speed
        x_2 = -l1 * c - l2 * (phi_2 * sin_phi + phi_1 * phi_1 * cos_phi)
        u, n = _pair(cos_phi, sin_phi), _pair(-sin_phi, cos_phi)  # along and across the rod B -> C
        g2 = (pin[0] + r2 * u, pin[1] + r2 * phi_1[:, None] * n,
              pin[2] + r2 * (phi_2[:, None] * n - (phi_1 * phi_1)[:, None] * u))  # Eqs. 2.29-2.31
        return UnitKinematics(a, pin, g1, g2, (phi, phi_1, phi_2), (x, x_1, x_2))
    # Scotch-yoke: the slot centre line follows x_s = l1 cos a (Eq. 2.51); the slider joint D sits at
    # x_s + l2, the yoke's centre of mass and in-line guide C at x_s + r2. (Eq. 2.33 writes
    # x3 = l1 sin a, measuring the angle from the y axis; cosim uses TDC at 0 rad for both.)
    zeros = np.zeros_like(a)
    xs = (pin[0][:, 0], pin[1][:, 0], pin[2][:, 0])
    g2 = (_pair(xs[0] + r2, zeros), _pair(xs[1], zeros), _pair(xs[2], zeros))
    return UnitKinematics(a, pin, g1, g2, (zeros, zeros, zeros), (xs[0] + l2, xs[1], xs[2]))


def slider_state(p: MechanismParameters, angle: float, speed: float) -> tuple[float, float]:
    """Slider position [m] and velocity [m/s] at one crank angle and speed, in plain floats.

    The same Eqs. 2.27-2.28 as `unit_kinematics`, for the co-simulation master's right-hand side,
    where numpy's per-call overhead on one-element arrays would dominate.
    """
    l1, l2 = p.crank.length, p.rod.length
    c, s = math.cos(angle), math.sin(angle)
    if p.kind == "scotch-yoke":
        return l1 * c + l2, -l1 * s * speed
    root = math.sqrt(l2 * l2 - (l1 * s) ** 2)
    return l1 * c + root, (-l1 * s - l1 * l1 * s * c / root) * speed


def kinematics(p: MechanismParameters, angle, speed, acceleration) -> Kinematics:
    """Kinematics of the mechanism kind named in `p` for a crank motion."""
    return unit_kinematics(p, angle).at(speed, acceleration)


def generalized_inertia(p: MechanismParameters, angle) -> np.ndarray:
    """Configuration-dependent inertia J(alpha) about the crank axis [kg m^2]."""
    return unit_kinematics(p, angle).generalized_inertia(p)
