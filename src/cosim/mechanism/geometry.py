"""Kinematic records shared by every mechanism kind: positions, velocities, accelerations, vectorised.

The mechanisms are scleronomic (one coordinate, no explicit time), so every velocity is the crank
speed times a function of angle and every acceleration is acceleration * dq/da + speed^2 * d2q/da2.
`unit_kinematics` computes positions and the two derivatives with respect to the crank angle once;
`UnitKinematics.at(speed, acceleration)` scales them to any crank motion. Positions [m], angles
[rad], velocities [m/s], accelerations [m/s^2]; plane vectors have shape (n, 2).
"""

from __future__ import annotations

from dataclasses import dataclass
import numpy as np


def pair(x: np.ndarray, y: np.ndarray) -> np.ndarray:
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

    def generalized_inertia(self, p: "MechanismParameters") -> np.ndarray:
        """J(alpha) about the crank axis [kg m^2]; kinetic energy T = J speed^2 / 2 (Eqs. 2.32, 2.35)."""
        g1, g2 = self.crank_com[1], self.rod_com[1]
        return (p.crank.inertia + p.crank.mass * np.einsum("ij,ij->i", g1, g1)
                + p.rod.mass * np.einsum("ij,ij->i", g2, g2)
                + p.rod.inertia * self.rod_angle[1] ** 2
                + p.slider_mass * self.slider[1] ** 2)


def rotating_point(radius: float, c: np.ndarray, s: np.ndarray):
    """A point at `radius` on the crank: position and its angle derivatives."""
    return radius * pair(c, s), radius * pair(-s, c), radius * pair(-c, -s)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """z component of the cross product of plane vectors, row by row."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
