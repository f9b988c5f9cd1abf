"""Planar kinematics of the slider-crank and Scotch-yoke (Eqs. 2.24-2.34, 2.50-2.53), vectorised.

All functions take arrays of crank angle alpha [rad], speed [rad/s] and acceleration [rad/s^2]
and return positions [m], velocities [m/s] and accelerations [m/s^2] as arrays of shape (n,)
or (n, 2) for plane vectors.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .parameters import MechanismParameters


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


def _rotating_point(radius: float, c: np.ndarray, s: np.ndarray, w: np.ndarray, e: np.ndarray):
    """Position, velocity, acceleration of a point at `radius` on the crank."""
    pos = radius * np.stack([c, s], axis=-1)
    vel = radius * np.stack([-w * s, w * c], axis=-1)
    acc = radius * np.stack([-e * s - w * w * c, e * c - w * w * s], axis=-1)
    return pos, vel, acc


def _broadcast(angle, speed, acceleration):
    angle = np.atleast_1d(np.asarray(angle, dtype=float))
    speed = np.broadcast_to(np.asarray(speed, dtype=float), angle.shape)
    acceleration = np.broadcast_to(np.asarray(acceleration, dtype=float), angle.shape)
    return angle, speed, acceleration


def slider_crank(p: MechanismParameters, angle, speed, acceleration) -> Kinematics:
    """Slider-crank with the slider on the +x axis (Eq. 2.50): x_C = l1 cos(a) + l2 cos(phi)."""
    a, w, e = _broadcast(angle, speed, acceleration)
    l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
    c, s = np.cos(a), np.sin(a)
    pin, pin_v, pin_a = _rotating_point(l1, c, s, w, e)
    g1, g1_v, g1_a = _rotating_point(r1, c, s, w, e)

    sin_phi = -(l1 / l2) * s  # Eq. 2.25 with beta = -phi
    cos_phi = np.sqrt(1.0 - sin_phi * sin_phi)
    phi = np.arctan2(sin_phi, cos_phi)
    phi_d = -l1 * w * c / (l2 * cos_phi)  # Eq. 2.26
    phi_dd = (l2 * phi_d * phi_d * sin_phi - l1 * (e * c - w * w * s)) / (l2 * cos_phi)

    x = l1 * c + l2 * cos_phi  # Eq. 2.27 measured from the crank axis
    x_d = -l1 * w * s - l2 * phi_d * sin_phi  # Eq. 2.28
    x_dd = -l1 * (e * s + w * w * c) - l2 * (phi_dd * sin_phi + phi_d * phi_d * cos_phi)

    u = np.stack([cos_phi, sin_phi], axis=-1)  # unit vector B -> C
    n = np.stack([-sin_phi, cos_phi], axis=-1)
    g2 = pin + r2 * u  # Eq. 2.29-2.30
    g2_v = pin_v + r2 * phi_d[:, None] * n  # Eq. 2.31
    g2_a = pin_a + r2 * (phi_dd[:, None] * n - (phi_d * phi_d)[:, None] * u)
    return Kinematics(a, w, e, pin, pin_v, pin_a, g1, g1_v, g1_a, g2, g2_v, g2_a,
                      phi, phi_d, phi_dd, x, x_d, x_dd)


def scotch_yoke(p: MechanismParameters, angle, speed, acceleration) -> Kinematics:
    """Scotch-yoke: the yoke's slot centre line follows x_s = l1 cos(a) (Eq. 2.51).

    The slider joint D sits at x_s + l2, the yoke's centre of mass and in-line guide C at
    x_s + r2. (Eq. 2.33 writes x3 = l1 sin(a), i.e. measures the angle from the y axis; cosim
    uses one angle origin, TDC at 0 rad, for both mechanisms.)
    """
    a, w, e = _broadcast(angle, speed, acceleration)
    l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
    c, s = np.cos(a), np.sin(a)
    pin, pin_v, pin_a = _rotating_point(l1, c, s, w, e)
    g1, g1_v, g1_a = _rotating_point(r1, c, s, w, e)
    xs, xs_d, xs_dd = pin[:, 0], pin_v[:, 0], pin_a[:, 0]
    zeros = np.zeros_like(a)
    g2 = np.stack([xs + r2, zeros], axis=-1)
    g2_v = np.stack([xs_d, zeros], axis=-1)
    g2_a = np.stack([xs_dd, zeros], axis=-1)
    return Kinematics(a, w, e, pin, pin_v, pin_a, g1, g1_v, g1_a, g2, g2_v, g2_a,
                      zeros, zeros, zeros, xs + l2, xs_d, xs_dd)


def kinematics(p: MechanismParameters, angle, speed, acceleration) -> Kinematics:
    """Kinematics of the mechanism kind named in `p`."""
    if p.kind == "slider-crank":
        return slider_crank(p, angle, speed, acceleration)
    return scotch_yoke(p, angle, speed, acceleration)


def generalized_inertia(p: MechanismParameters, angle) -> np.ndarray:
    """Configuration-dependent inertia J(alpha) about the crank axis [kg m^2].

    J = I1 + m1 r1^2 + m2 |dG2/da|^2 + I2 (dphi/da)^2 + m3 (dx/da)^2, from the velocities at
    unit crank speed; the kinetic energy is T = J(alpha) * speed^2 / 2 (Eqs. 2.32, 2.35).
    """
    k = kinematics(p, angle, 1.0, 0.0)
    return (p.crank.inertia + p.crank.mass * p.crank.com ** 2
            + p.rod.mass * np.einsum("ij,ij->i", k.rod_com_velocity, k.rod_com_velocity)
            + p.rod.inertia * k.rod_speed ** 2
            + p.slider_mass * k.slider_velocity ** 2)
