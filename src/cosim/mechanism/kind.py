"""The interface every mechanism kind implements (one class per kind, registered in `registry`).

A kind knows its geometry and its equations of motion: the closed-form positions and angle
derivatives of every body (`unit_kinematics`), the planar Newton-Euler solve of its bodies for the
input torque and joint forces (`solve`), and the few facts the rest of cosim needs (joint names,
which joints have friction, the slider guide, the rod's axial force). Everything else, the drive,
spring, loads, energies, forward dynamics, is the same for every kind and lives in `dynamics`.
"""

from __future__ import annotations

from functools import partial
from typing import ClassVar

import numpy as np

from .geometry import Kinematics, UnitKinematics

# Type hints name cosim.mechanism.parameters.MechanismParameters and cosim.mechanism.dynamics.Mechanism
# as strings: both modules import the registry of kinds, so importing them here would make a cycle.


class MechanismKind:
    """One mechanism kind. Subclasses set the class attributes and implement the three methods."""

    #: name used in scenario files (`mechanism.type`)
    name: ClassVar[str] = ""
    #: joint names in reporting order, with what each connects and the sign of its force (Table 3.2)
    joint_descriptions: ClassVar[dict[str, str]] = {}
    #: joints with relative motion, which take friction (`friction:`)
    friction_joints: ClassVar[tuple[str, ...]] = ()
    #: joints whose friction is a torque on a pin radius (the others slide)
    rotary_joints: ClassVar[tuple[str, ...]] = ()
    #: sliding joints -> index (0 x, 1 y) of the normal component of their force vector
    sliding_normal: ClassVar[dict[str, int]] = {}
    #: the slider's guide to the frame (its normal force gives the shaking moment, Section 3.3)
    guide_joint: ClassVar[str] = ""
    #: extra geometry keys (`mechanism.geometry`) -> their dimension (cosim.units.DIMENSIONS), default 0
    geometry_keys: ClassVar[dict[str, str]] = {}

    @property
    def joints(self) -> tuple[str, ...]:
        return tuple(self.joint_descriptions)

    def mid_stroke(self, p: "MechanismParameters") -> float:
        """Slider position at mid-stroke, from the crank axis [m]: l2 when TDC is l2 + l1, BDC l2 - l1."""
        return p.rod.length

    def geometry_problems(self, crank_length: float, rod_length: float, rod_com: float,
                          geometry: dict[str, float]) -> list[str]:
        """What makes this geometry unable to turn fully (empty when it can); lengths in m."""
        return []

    def unit_kinematics(self, p: "MechanismParameters", angle: np.ndarray) -> UnitKinematics:
        """Positions and their first and second derivatives with respect to the crank angle."""
        raise NotImplementedError

    def slider_state(self, p: "MechanismParameters", angle: float, speed: float) -> tuple[float, float]:
        """Slider position [m] and velocity [m/s] at one angle and speed in plain floats (hot path).
        The default goes through `unit_kinematics`; kinds override it with their closed form."""
        u = self.unit_kinematics(p, np.array([angle]))
        return float(u.slider[0][0]), float(u.slider[1][0]) * speed

    def slider_function(self, p: "MechanismParameters"):
        """`slider_state` bound to the parameters: (angle, speed) -> (position [m], velocity [m/s]), the
        engine's hot path; kinds may return a closure over their constants."""
        return partial(self.slider_state, p)

    def forward_function(self, p: "MechanismParameters", gravity: tuple[float, float]):
        """The frictionless forward-dynamics terms at one configuration in plain floats, for the scalar
        kernel (the hot path of integrated runs): a function (angle, speed, slider_force) -> (tau0, J),
        the input torque [N m] at zero crank acceleration and the generalised inertia J(a) [kg m^2], so
        that the crank acceleration under a torque tau is (tau - tau0) / J; `slider_force(x, v)` gives the
        force on the slider along x [N] at its position and velocity. None (the default) makes the kernel
        evaluate the vectorised model on one-element arrays; kinds return the same operations in floats."""
        return None

    #: the joints of `friction_function`'s magnitudes, in their order (a joint may appear twice)
    friction_magnitudes: ClassVar[tuple[str, ...]] = ()

    def friction_function(self, p: "MechanismParameters", gravity: tuple[float, float]):
        """`solve` with joint friction at one configuration in plain floats, for the scalar kernel (the hot
        path of integrated runs): a function prepare(angle, speed, slider_force) -> (J, tau0, coefficients,
        magnitudes). The friction of each joint is its coefficient at the joint's sliding speed (known from
        angle and speed) times a joint-force magnitude, so with the magnitudes m held the torque is affine in
        the crank acceleration a_dd: tau0 + coefficients . m + J a_dd, J the generalised inertia [kg m^2] and
        tau0 the frictionless torque at zero acceleration [N m]. A pass, magnitudes(a_dd, m) -> (new m,
        coefficients . new m [N m], slope, largest |new m - m|, largest of new m), gives the joint-force
        magnitudes [N] friction is proportional to (in `friction_magnitudes` order) at a_dd under the friction
        of m, the friction torque they make, the extra slope of the torque in a_dd [kg m^2] through friction
        the kind resolves in the pass (0 to leave it to the fixed point), and the change and scale of the
        convergence test. `kernel.solve_friction` iterates it to `Mechanism._solve`'s fixed point. None (the default) makes the kernel evaluate the vectorised model
        on one-element arrays."""
        return None

    def solve(self, mech: "Mechanism", k: Kinematics, applied: np.ndarray, magnitudes: dict[str, np.ndarray]):
        """Input torque, joint forces {name: (n, 2)} and each joint's friction loss {name: (n,)} [W] for kinematics `k` and the
        force `applied` on the slider along x (gravity on the slider included); friction is taken from
        the joint-force `magnitudes` of the previous fixed-point iterate."""
        raise NotImplementedError

    def rod_force(self, joints: dict[str, np.ndarray], rod_angle: np.ndarray) -> np.ndarray:
        """Axial force of the connecting rod [N], positive in compression (the prototype's sensor, Fig. 4.4)."""
        raise NotImplementedError
