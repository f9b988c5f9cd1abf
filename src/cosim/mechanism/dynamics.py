"""Newton-Euler inverse and forward dynamics of the slider-crank and Scotch-yoke, vectorised.

Inverse dynamics: for a prescribed crank motion (angle, speed, acceleration) and a force on
the slider, solve the planar Newton-Euler equations of crank, rod (or yoke) and slider for
the input torque and every joint reaction force. This is the same system as the Lagrange
formulation of Eqs. 2.39-2.59 (its multipliers are the joint forces, Eq. 3.14) written body
by body, which gives the joint forces directly and accepts friction in every joint.

Forward dynamics: the input torque is affine in the crank acceleration,
tau = tau0(alpha, omega) + J(alpha) * alpha_dd, with J the configuration-dependent inertia; the
torque-driven mode solves it for alpha_dd (Section 3.9). With joint friction the relation is
only nearly affine and a few secant steps converge.

Units: SI throughout (rad, rad/s, m, N, N m, J, W).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import partial

import numpy as np

from ..errors import SimulationError
from .friction import friction_coefficient
from .kinematics import Kinematics, generalized_inertia, kinematics, unit_kinematics
from .parameters import MechanismParameters
from .registry import kind_of

_FRICTION_TOL = 1e-12
_FRICTION_MAX_ITER = 60


def _norm(v: np.ndarray) -> np.ndarray:
    return np.hypot(v[..., 0], v[..., 1])


class FrictionError(SimulationError):
    """The joint-friction fixed point was not reached (the message names the joint and coefficients)."""


@dataclass(frozen=True)
class Dynamics:
    """Result of an inverse-dynamics evaluation, one entry per crank position."""

    kin: Kinematics
    #: input torque on the crank [N m]
    torque: np.ndarray
    #: joint name -> force vector (n, 2) [N]; conventions in parameters.JOINT_DESCRIPTIONS
    joints: dict[str, np.ndarray]
    #: forces on the slider along x [N]
    spring_force: np.ndarray
    damping_force: np.ndarray
    external_force: np.ndarray
    #: power dissipated by joint friction and slider damping (>= 0) [W]
    power_loss: np.ndarray
    #: kinetic, gravitational and spring potential energy [J]
    kinetic_energy: np.ndarray
    gravity_energy: np.ndarray
    spring_energy: np.ndarray
    #: rate of change of total mechanical energy, from the kinematics [W]
    energy_rate: np.ndarray
    #: shaking moment of Section 3.3: slider-guide normal force times slider-joint distance [N m]
    shaking_moment: np.ndarray
    #: each body's kinetic energy {"crank", "rod" (a Scotch yoke's yoke), "slider"} [J]
    body_kinetic: dict[str, np.ndarray] = field(default_factory=dict)
    #: each friction joint's dissipated power {joint: (n,)} (>= 0) [W]; the slider damping's is c v^2
    joint_losses: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def power(self) -> np.ndarray:
        """Mechanical input power tau * omega (Eq. 3.10) [W]."""
        return self.torque * self.kin.speed

    @property
    def external_power(self) -> np.ndarray:
        """Power of the external slider force on the mechanism [W]."""
        return self.external_force * self.kin.slider_velocity

    @property
    def shaking_force(self) -> np.ndarray:
        """Shaking force: the reaction at the crank-ground joint A (Section 3.3) [N]."""
        return self.joints["A"]


class Mechanism:
    """Rigid-body model of any registered mechanism kind (Fig. 2.8) with spring, friction, gravity;
    the kind supplies the geometry and the Newton-Euler solve of its bodies."""

    def __init__(self, params: MechanismParameters):
        self.params = params
        self.kind = kind_of(params.kind)
        #: in-plane gravity [m/s^2]
        self.gravity_xy = params.gravity_xy

    # ------------------------------------------------------------------ kinematics
    def kinematics(self, angle, speed, acceleration) -> Kinematics:
        return kinematics(self.params, angle, speed, acceleration)

    def generalized_inertia(self, angle) -> np.ndarray:
        return generalized_inertia(self.params, angle)

    # ------------------------------------------------------------------ forces
    def spring_force(self, slider_position: np.ndarray) -> np.ndarray:
        """Spring force on the slider along +x [N]: -k (x - x_mid - offset) + F_p."""
        sp = self.params.spring
        if sp is None:
            return np.zeros_like(slider_position)
        return -sp.stiffness * (slider_position - self.params.mid_stroke - sp.free_offset) + sp.preload

    def rotary_friction(self, joint: str, relative_speed: np.ndarray, force_magnitude: np.ndarray) -> np.ndarray:
        """Friction torque of a pin joint, -mu(w r) r |F|, on the body turning at +relative_speed."""
        jf = self.params.friction.get(joint)
        if jf is None or jf.radius == 0.0:
            return np.zeros_like(relative_speed)
        mu = friction_coefficient(relative_speed * jf.radius, jf)
        return -mu * jf.radius * force_magnitude

    def sliding_friction(self, joint: str, velocity: np.ndarray, normal_magnitude: np.ndarray) -> np.ndarray:
        """Friction force of a sliding joint, -mu(v) |N|, on the body moving at +velocity."""
        jf = self.params.friction.get(joint)
        if jf is None:
            return np.zeros_like(velocity)
        return -friction_coefficient(velocity, jf) * normal_magnitude

    # ------------------------------------------------------------------ inverse dynamics
    def inverse_dynamics(self, angle, speed, acceleration, external_force=0.0, kin: Kinematics | None = None) -> Dynamics:
        """Input torque and joint forces for a prescribed crank motion.

        angle [rad], speed [rad/s], acceleration [rad/s^2]: arrays (or scalars) of equal shape.
        external_force: force on the slider along +x [N], array or scalar.
        kin: the kinematics of that motion, if already computed.
        """
        k = kin if kin is not None else self.kinematics(angle, speed, acceleration)
        p = self.params
        f_ext = np.broadcast_to(np.asarray(external_force, dtype=float), k.angle.shape).astype(float)
        f_spring = self.spring_force(k.slider_position)
        f_damp = -p.slider_damping * k.slider_velocity
        torque, joints, joint_losses = self._solve(k, f_spring + f_damp + f_ext)
        friction_loss = sum(joint_losses.values()) if joint_losses else np.zeros_like(k.angle)

        kinetic = 0.5 * (p.crank.mass * np.einsum("ij,ij->i", k.crank_com_velocity, k.crank_com_velocity)
                         + p.crank.inertia * k.speed ** 2
                         + p.rod.mass * np.einsum("ij,ij->i", k.rod_com_velocity, k.rod_com_velocity)
                         + p.rod.inertia * k.rod_speed ** 2
                         + p.slider_mass * k.slider_velocity ** 2)
        body_kinetic = {
            "crank": 0.5 * (p.crank.mass * np.einsum("ij,ij->i", k.crank_com_velocity, k.crank_com_velocity)
                            + p.crank.inertia * k.speed ** 2),
            "rod": 0.5 * (p.rod.mass * np.einsum("ij,ij->i", k.rod_com_velocity, k.rod_com_velocity)
                          + p.rod.inertia * k.rod_speed ** 2),
            "slider": 0.5 * p.slider_mass * k.slider_velocity ** 2}
        g = self.gravity_xy
        gravity = -(p.crank.mass * k.crank_com @ g + p.rod.mass * k.rod_com @ g
                    + p.slider_mass * k.slider_position * g[0])
        spring_energy = np.zeros_like(k.angle)
        if p.spring is not None:
            dx = k.slider_position - p.mid_stroke
            spring_energy = 0.5 * p.spring.stiffness * (dx - p.spring.free_offset) ** 2 - p.spring.preload * dx
        energy_rate = (p.crank.mass * np.einsum("ij,ij->i", k.crank_com_velocity, k.crank_com_acceleration)
                       + p.crank.inertia * k.speed * k.acceleration
                       + p.rod.mass * np.einsum("ij,ij->i", k.rod_com_velocity, k.rod_com_acceleration)
                       + p.rod.inertia * k.rod_speed * k.rod_acceleration
                       + p.slider_mass * k.slider_velocity * k.slider_acceleration
                       - (p.crank.mass * k.crank_com_velocity @ g + p.rod.mass * k.rod_com_velocity @ g
                          + p.slider_mass * k.slider_velocity * g[0])
                       - f_spring * k.slider_velocity)
        guide = joints[self.kind.guide_joint]
        return Dynamics(
            kin=k, torque=torque, joints=joints, spring_force=f_spring, damping_force=f_damp,
            external_force=f_ext, power_loss=friction_loss + p.slider_damping * k.slider_velocity ** 2,
            kinetic_energy=kinetic, gravity_energy=gravity, spring_energy=spring_energy,
            energy_rate=energy_rate, shaking_moment=k.slider_position * guide[:, 1],
            body_kinetic=body_kinetic, joint_losses=joint_losses,
        )

    def _solve(self, k: Kinematics, slider_force: np.ndarray):
        """Torque, joint forces and each joint's friction loss [W] for kinematics `k` and a force on the slider along x
        (spring, damping, external; gravity is added here). Friction depends on the joint forces: a pin
        joint's on the magnitude of its whole force, a sliding joint's on its normal component only
        (the friction component is not part of the normal force). It is iterated to a fixed point; one
        that is not reached (a contracting map needs mu times the lever ratio below 1) is an error
        naming the joint and its coefficients."""
        p = self.params
        applied = slider_force + p.slider_mass * self.gravity_xy[0]
        solve = partial(self.kind.solve, self)
        magnitudes = {name: np.zeros_like(k.angle) for name in p.joints}
        torque, joints, friction_loss = solve(k, applied, magnitudes)
        if not p.friction:
            return torque, joints, friction_loss
        for _ in range(_FRICTION_MAX_ITER):
            new = self.friction_normal_forces(joints)
            change = {n: float(np.max(np.abs(new[n] - magnitudes[n]), initial=0.0)) for n in new}
            scale = max(float(np.max(v, initial=0.0)) for v in new.values()) or 1.0
            magnitudes = new
            torque, joints, friction_loss = solve(k, applied, magnitudes)
            if max(change.values()) <= _FRICTION_TOL * scale:
                return torque, joints, friction_loss
        worst = max((n for n in change if n in p.friction), key=change.get)
        jf = p.friction[worst]
        coefficients = f"static {jf.static:g}, dynamic {jf.dynamic:g}"
        raise FrictionError(f"joint friction has no fixed point after {_FRICTION_MAX_ITER} iterations: "
                            f"joint {worst} ({coefficients}) still changes by {change[worst]:.3g} N; "
                            "the coefficient is too large for this geometry (the joint would lock)")

    def friction_normal_forces(self, joints: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
        """The force each joint's friction is proportional to [N]: the normal component of a sliding
        joint (the kind's `sliding_normal`), the magnitude of a pin joint's whole force."""
        normal = self.kind.sliding_normal
        return {name: np.abs(f[:, normal[name]]) if name in normal else _norm(f) for name, f in joints.items()}

    def torque(self, k: Kinematics, external_force=0.0) -> np.ndarray:
        """Input torque only [N m] for kinematics `k` (the hot path of torque-driven runs)."""
        f = (self.spring_force(k.slider_position) - self.params.slider_damping * k.slider_velocity
             + np.asarray(external_force, dtype=float))
        return self._solve(k, f)[0]

    # ------------------------------------------------------------------ forward dynamics
    def crank_acceleration(self, angle, speed, torque, external_force=0.0, unit=None) -> np.ndarray:
        """Crank acceleration [rad/s^2] under an input torque [N m] (torque-driven mode).

        Solves tau_id(alpha, omega, alpha_dd) = torque, where tau_id is affine in alpha_dd with
        slope J(alpha) when frictionless; with friction, secant steps from that first guess (at most 20, to
        1e-10 of the torque; a FrictionError when they do not get there).
        `unit` may pass the angle's unit kinematics when the caller has them.
        """
        torque = np.asarray(torque, dtype=float)
        unit = unit if unit is not None else unit_kinematics(self.params, angle)
        tau0 = self.torque(unit.at(speed, 0.0), external_force)
        inertia = unit.generalized_inertia(self.params)
        acc = (torque - tau0) / inertia
        if not self.params.friction:
            return acc
        prev_acc, prev_res = np.zeros_like(acc), tau0 - torque
        for _ in range(20):
            res = self.torque(unit.at(speed, acc), external_force) - torque
            if np.max(np.abs(res)) <= 1e-10 * max(1.0, float(np.max(np.abs(torque)))):
                break
            slope = np.where(np.abs(acc - prev_acc) > 0, (res - prev_res) / np.where(acc != prev_acc, acc - prev_acc, 1.0), inertia)
            slope = np.where(np.abs(slope) < 1e-3 * inertia, inertia, slope)
            prev_acc, prev_res = acc, res
            acc = acc - res / slope
        else:
            raise FrictionError(f"the crank acceleration with joint friction was not found in 20 secant steps: the "
                                f"torque is still off by {float(np.max(np.abs(res))):.3g} N m; the friction is too "
                                "large for this geometry (it would lock the joint)")
        return acc
