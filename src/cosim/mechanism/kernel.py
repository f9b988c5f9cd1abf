"""The mechanism at one configuration in plain floats: the hot path of every integrated run.

A torque-driven or FMU-coupled run evaluates the mechanism once per right-hand side, at one crank
angle and speed. numpy's per-call cost on one-element arrays dominates there (about 150 us against
a few us of arithmetic), so this kernel evaluates the same equations in Python floats.

The input torque is affine in the crank acceleration, tau = tau0(a, w) + J(a) a_dd (Eqs. 2.32-2.36;
`dynamics`), so a torque drive's crank acceleration is (tau - tau0) / J. Each kind's
`forward_function` computes tau0 and J frictionless with the same operations in the same order as the
vectorised Newton-Euler model, so the kernel gives its result to the last bit (held by a test, which
also checks it against an independent Lagrange form). Joint friction depends on the
joint forces, iterated to a fixed point: a mechanism with friction, or of a kind without a float form,
goes through the vectorised model (`Mechanism.crank_acceleration`) on one-element arrays.

Units: SI (rad, rad/s, m, N, N m, kg m^2).
"""

from __future__ import annotations

import numpy as np

from .dynamics import Mechanism
from .parameters import MechanismParameters


class ScalarKernel:
    """Slider state and crank acceleration of one mechanism at one configuration, in floats."""

    def __init__(self, params: MechanismParameters):
        self.params = params
        self.kind = params.model
        self._gravity = tuple(float(g) for g in params.gravity_xy)
        self._terms = None if params.friction else self.kind.forward_function(params, self._gravity)
        #: whether the vectorised model is evaluated instead (joint friction, or a kind without a float form)
        self.vectorised = self._terms is None
        self._mechanism = Mechanism(params) if self.vectorised else None
        spring = params.spring
        self._spring = spring is not None
        self._k, self._preload, self._free_offset = ((spring.stiffness, spring.preload, spring.free_offset)
                                                     if spring is not None else (0.0, 0.0, 0.0))
        self._mid = params.mid_stroke
        self._c = params.slider_damping
        self._external = [0.0]  # the external force of the evaluation under way [N]
        k, mid, offset, preload, c, external = (self._k, self._mid, self._free_offset, self._preload, self._c,
                                                self._external)
        if self._spring:
            def slider_force(x: float, v: float) -> float:
                """Spring, damping and external force on the slider along +x [N], in `Mechanism.torque`'s order."""
                return -k * (x - mid - offset) + preload - c * v + external[0]
        else:
            def slider_force(x: float, v: float) -> float:
                return 0.0 - c * v + external[0]
        self.slider_force = slider_force
        #: slider_state(angle, speed) -> slider position [m] and velocity [m/s] (the kind's float form)
        self.slider_state = self.kind.slider_function(params)

    def terms(self, angle: float, speed: float, external_force: float) -> tuple[float, float]:
        """The frictionless input torque at zero crank acceleration [N m] and J(a) [kg m^2] at one
        configuration, under an external force on the slider along +x [N] (a kind with a float form)."""
        self._external[0] = external_force
        return self._terms(angle, speed, self.slider_force)

    def crank_acceleration(self, angle: float, speed: float, torque: float, external_force: float) -> float:
        """Crank acceleration [rad/s^2] under the input torque [N m] and an external force on the slider
        along +x [N] (the spring, damping and gravity of the mechanism are added here)."""
        if self.vectorised:
            return float(self._mechanism.crank_acceleration(np.array([angle]), np.array([speed]),
                                                            np.array([torque]), external_force)[0])
        self._external[0] = external_force
        tau0, inertia = self._terms(angle, speed, self.slider_force)
        return (torque - tau0) / inertia
