"""Several slider units on one rigid crankshaft (Section 3.10, Fig. 3.26): in-line, opposed, V, W, radial.

Machine frame: origin on the crank axis, x and y in the plane of motion, z along the crank axis. The
shaft turns by theta from +x. Each unit is a registered mechanism kind with its own bodies (crank throw,
rod or yoke, slider), spring, friction and slider load, in its own frame whose x axis is the unit's
slider axis at `bank` from the machine's x axis. A unit's crank pin sits at `throw` on the shaft, so its
own crank angle is theta + throw - bank, and it lies at `position` along z (rocking couples). Gravity is
one machine vector; each unit's parameters carry it rotated into the unit's frame.

Rotating masses on the shaft: a counterweight (a point mass at a radius and an angle from the shaft's
throw-0 direction) and balance shafts, each a rotating unbalance geared to the crank at `ratio` (2: a
shaft at twice crank speed; -2 turns the other way; two of them, +2 and -2, make a Lanchester pair whose
second-order force lies along one line).

Quantities (all SI, vectorised over samples):
- input torque = sum of the units' torques (each unit's Newton-Euler, its own throw's inertia included)
  + shaft inertia x crank acceleration + every rotating mass's torque (Lagrange on the shaft angle:
  ratio [(I + m r^2) ratio theta_dd + m (p x -g)_z]);
- main-bearing force: the frame's force on the crankshaft, the units' joint-A forces in the machine
  frame plus the counterweight's m (a - g);
- shaking force: the force the moving bodies' inertia puts on the frame, -sum m a_G in the machine
  frame (gravity's static weight excluded; springs and slider loads react on the frame, so they cancel);
- shaking moment about the crank axis: the units' guide moments (Section 3.3), summed;
- rocking couples about the machine's x and y axes: the shaking force of each unit and rotating mass
  at its `position` along z, (-z F_y, z F_x), summed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .dynamics import Dynamics, FrictionError, Mechanism
from .kernel import ScalarKernel, solve_friction
from .kinematics import unit_kinematics
from .parameters import MechanismParameters

MULTI_SLIDER = "multi-slider"


@dataclass(frozen=True)
class SliderUnit:
    """One slider-crank or Scotch-yoke unit on the shaft.

    params   -- the unit's mechanism in its own frame (gravity rotated into it)
    throw    -- angle of the unit's crank pin on the shaft from the shaft's throw-0 direction [rad]
    bank     -- direction of the unit's slider axis from the machine's x axis [rad]
    position -- place along the crank axis (z) [m]
    load     -- the unit's slider load (cosim.mechanism.loads), called with the unit's own crank angle
    """

    name: str
    params: MechanismParameters
    throw: float = 0.0
    bank: float = 0.0
    position: float = 0.0
    load: object | None = None

    @property
    def phase(self) -> float:
        """The unit's crank angle minus the shaft angle, throw - bank [rad]."""
        return self.throw - self.bank

    def to_machine(self, v: np.ndarray) -> np.ndarray:
        """Plane vectors (n, 2) from the unit's frame to the machine's (rotation by bank)."""
        c, s = math.cos(self.bank), math.sin(self.bank)
        out = np.empty_like(v)
        out[:, 0] = c * v[:, 0] - s * v[:, 1]
        out[:, 1] = s * v[:, 0] + c * v[:, 1]
        return out


@dataclass(frozen=True)
class RotatingMass:
    """A point unbalance turning with the shaft at `ratio` times its speed: a counterweight (ratio 1) or a
    balance shaft. Its angle is ratio * theta + angle; inertia is its body's own about its axis [kg m^2]."""

    name: str
    mass: float
    radius: float
    angle: float = 0.0
    ratio: float = 1.0
    inertia: float = 0.0
    position: float = 0.0
    #: whether the frame carries it through the main bearing (the crankshaft's counterweight) or through
    #: its own bearing (a balance shaft)
    on_crankshaft: bool = True

    def motion(self, theta, speed, acceleration):
        """Centre-of-mass position, velocity, acceleration (n, 2) [m, m/s, m/s^2] in the machine frame."""
        psi = self.ratio * theta + self.angle
        w, e = self.ratio * speed, self.ratio * acceleration
        c, s = np.cos(psi), np.sin(psi)
        r = self.radius
        p = r * np.stack([c, s], axis=-1)
        v = (r * w)[:, None] * np.stack([-s, c], axis=-1)
        a = (r * e)[:, None] * np.stack([-s, c], axis=-1) - (r * w * w)[:, None] * np.stack([c, s], axis=-1)
        return p, v, a

    @property
    def reflected_inertia(self) -> float:
        """Its inertia seen at the crank, ratio^2 (I + m r^2) [kg m^2]."""
        return self.ratio ** 2 * (self.inertia + self.mass * self.radius ** 2)


@dataclass(frozen=True)
class MultiSliderParameters:
    """A multi-slider machine: units, the crankshaft's own inertia, rotating masses, gravity (machine frame)."""

    units: tuple[SliderUnit, ...]
    shaft_inertia: float = 0.0
    rotating: tuple[RotatingMass, ...] = ()
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    kind: str = field(default=MULTI_SLIDER, init=False)

    @property
    def unit_names(self) -> tuple[str, ...]:
        return tuple(u.name for u in self.units)

    def unit(self, name: str) -> SliderUnit:
        return next(u for u in self.units if u.name == name)

    @property
    def gravity_xy(self) -> np.ndarray:
        return np.asarray(self.gravity[:2], dtype=float)

    @property
    def friction(self) -> bool:
        return any(u.params.friction for u in self.units)

    def natural_frequency_estimates(self) -> dict[str, float | None]:
        """sqrt(k / (m2 + m3)) of each unit (Eq. 2.3) [rad/s]."""
        return {u.name: u.params.natural_frequency_estimate() for u in self.units}


def rotate_gravity(gravity: tuple[float, float, float], bank: float) -> tuple[float, float, float]:
    """The machine's gravity vector in a unit's frame (its x axis at `bank`) [m/s^2]."""
    c, s = math.cos(bank), math.sin(bank)
    gx, gy, gz = gravity
    return (c * gx + s * gy, -s * gx + c * gy, gz)


@dataclass(frozen=True)
class MultiDynamics:
    """Inverse dynamics of a multi-slider machine, one entry per sample (machine frame unless said)."""

    angle: np.ndarray
    speed: np.ndarray
    acceleration: np.ndarray
    #: each unit's inverse dynamics in its own frame
    units: dict[str, Dynamics]
    #: total input torque on the crankshaft [N m]
    torque: np.ndarray
    #: the frame's force on the crankshaft at the main bearing (n, 2) [N]
    main_bearing: np.ndarray
    #: the bodies' inertia force on the frame, -sum m a_G (n, 2) [N]
    shaking_force: np.ndarray
    #: units' guide moments about the crank axis [N m]
    shaking_moment: np.ndarray
    #: rocking couples about the machine's x and y axes (n, 2) [N m]
    rocking_moment: np.ndarray
    #: the rotating masses' kinetic and gravitational energy [J]
    rotating_kinetic: np.ndarray
    rotating_gravity: np.ndarray
    #: the shaft inertia's and rotating masses' torque [N m]
    rotating_torque: np.ndarray

    @property
    def power(self) -> np.ndarray:
        return self.torque * self.speed

    @property
    def power_loss(self) -> np.ndarray:
        return sum(d.power_loss for d in self.units.values())

    @property
    def kinetic_energy(self) -> np.ndarray:
        return sum(d.kinetic_energy for d in self.units.values()) + self.rotating_kinetic

    @property
    def potential_energy(self) -> np.ndarray:
        return sum(d.gravity_energy + d.spring_energy for d in self.units.values()) + self.rotating_gravity


def _inertia_force(unit: SliderUnit, d: Dynamics) -> np.ndarray:
    """-sum m a_G of a unit's crank, rod (or yoke) and slider, in the unit's frame (n, 2) [N]."""
    p, k = unit.params, d.kin
    f = -(p.crank.mass * k.crank_com_acceleration + p.rod.mass * k.rod_com_acceleration)
    f[:, 0] -= p.slider_mass * k.slider_acceleration
    return f


class MultiSlider:
    """The rigid-body model of a multi-slider machine: each unit's own model, summed on one shaft."""

    def __init__(self, params: MultiSliderParameters):
        self.params = params
        self.mechanisms = {u.name: Mechanism(u.params) for u in params.units}

    def unit_angle(self, unit: SliderUnit, theta):
        """The unit's own crank angle at shaft angle theta [rad]."""
        return theta + unit.phase

    def _slider_load(self, unit: SliderUnit, kin) -> np.ndarray | float:
        """A unit's scenario slider load [N along its +x] on its motion `kin` (0 without a load)."""
        if unit.load is None:
            return 0.0
        return unit.load(kin.angle, kin.slider_position, kin.slider_velocity, unit.params.mid_stroke,
                         unit.params.crank.length)

    def inverse_dynamics(self, angle, speed, acceleration,
                         external_forces: dict[str, np.ndarray | float] | None = None) -> MultiDynamics:
        """Input torque, bearing and shaking forces for a prescribed shaft motion. `external_forces`: per
        unit, the force on its slider along its own +x besides its spring, damping and load [N]."""
        p = self.params
        theta = np.atleast_1d(np.asarray(angle, dtype=float))
        w = np.broadcast_to(np.asarray(speed, dtype=float), theta.shape).astype(float)
        e = np.broadcast_to(np.asarray(acceleration, dtype=float), theta.shape).astype(float)
        external_forces = external_forces or {}
        units: dict[str, Dynamics] = {}
        torque = p.shaft_inertia * e
        bearing = np.zeros((theta.size, 2))
        shaking = np.zeros((theta.size, 2))
        moment = np.zeros(theta.size)
        rocking = np.zeros((theta.size, 2))
        for u in p.units:
            mech, own = self.mechanisms[u.name], self.unit_angle(u, theta)
            kin = mech.kinematics(own, w, e)  # once: for its load and its dynamics
            force = np.asarray(external_forces.get(u.name, 0.0), dtype=float) + self._slider_load(u, kin)
            d = mech.inverse_dynamics(own, w, e, force, kin=kin)
            units[u.name] = d
            torque = torque + d.torque
            bearing += u.to_machine(d.joints["A"])
            f = u.to_machine(_inertia_force(u, d))
            shaking += f
            moment += d.shaking_moment
            rocking += u.position * np.stack([-f[:, 1], f[:, 0]], axis=-1)
        g = p.gravity_xy
        kinetic = np.zeros(theta.size)
        gravity = np.zeros(theta.size)
        rotating_torque = p.shaft_inertia * e
        kinetic += 0.5 * p.shaft_inertia * w * w
        for r in p.rotating:
            pos, vel, acc = r.motion(theta, w, e)
            # Lagrange on the shaft angle: ratio [(I + m r^2) ratio e + m (p x -g)_z]
            tau = r.reflected_inertia * e + r.ratio * r.mass * (pos[:, 0] * -g[1] - pos[:, 1] * -g[0])
            torque = torque + tau
            rotating_torque = rotating_torque + tau
            f = -r.mass * acc
            shaking += f
            rocking += r.position * np.stack([-f[:, 1], f[:, 0]], axis=-1)
            if r.on_crankshaft:
                bearing += r.mass * (acc - g)
            kinetic += 0.5 * r.reflected_inertia * w * w
            gravity += -r.mass * (pos @ g)
        return MultiDynamics(theta, w, e, units, torque, bearing, shaking, moment, rocking, kinetic, gravity,
                             rotating_torque)

    def generalized_inertia(self, angle) -> np.ndarray:
        """J(theta) of the whole machine about the crank axis [kg m^2]: T = J speed^2 / 2."""
        theta = np.atleast_1d(np.asarray(angle, dtype=float))
        j = np.full(theta.shape, self.params.shaft_inertia + sum(r.reflected_inertia for r in self.params.rotating))
        for u in self.params.units:
            j = j + unit_kinematics(u.params, self.unit_angle(u, theta)).generalized_inertia(u.params)
        return j


class MultiKernel:
    """The machine at one configuration in floats, for the stepped loop (torque drives, FMU coupling):
    each unit's slider state and the crank acceleration under a torque, the units' scalar kernels summed."""

    def __init__(self, params: MultiSliderParameters):
        self.params = params
        self.kernels = [ScalarKernel(u.params, u.name) for u in params.units]
        self.phases = [u.phase for u in params.units]
        self.names = list(params.unit_names)
        g = params.gravity_xy
        self._rotating = [(r.ratio, r.angle, r.ratio * r.mass * r.radius, float(g[0]), float(g[1]))
                          for r in params.rotating]
        self._inertia = params.shaft_inertia + sum(r.reflected_inertia for r in params.rotating)
        #: whether a unit of a kind without float forms makes the machine go through the vectorised model
        self.vectorised = any(k.vectorised for k in self.kernels)
        #: whether a unit has joint friction (the friction fixed point, `kernel.solve_friction`)
        self.friction = any(k.friction is not None for k in self.kernels)
        #: per unit, its slider load at (own crank angle, speed) in floats [N], or None
        self.loads = [None if u.load is None else self._float_load(u, k) for u, k in zip(params.units, self.kernels)]
        self._model = MultiSlider(params) if self.vectorised else None

    @staticmethod
    def _float_load(unit: SliderUnit, kernel: ScalarKernel):
        p, load, state = unit.params, unit.load, kernel.slider_state

        def force(angle: float, speed: float) -> float:
            x, v = state(angle, speed)
            return float(np.asarray(load(np.array([angle]), np.array([x]), np.array([v]), p.mid_stroke,
                                         p.crank.length)).ravel()[0])

        return force

    def slider_states(self, angle: float, speed: float) -> list[tuple[float, float]]:
        """Each unit's slider position [m] and velocity [m/s] along its own axis."""
        return [k.slider_state(angle + ph, speed) for k, ph in zip(self.kernels, self.phases)]

    def unit_angles(self, angle: float) -> list[float]:
        return [angle + ph for ph in self.phases]

    def crank_acceleration(self, angle: float, speed: float, torque: float, forces: list[float]) -> float:
        """Crank acceleration [rad/s^2] under the input torque [N m], with `forces` the external force on
        each unit's slider along its +x [N] (springs, damping and gravity are added by the units)."""
        if self.vectorised:
            return self._secant(angle, speed, torque, forces)
        tau0, inertia, rough = 0.0, self._inertia, []
        for k, ph, f, load in zip(self.kernels, self.phases, forces, self.loads):
            if load is not None:
                f += load(angle + ph, speed)
            if k.friction is None:
                t0, j = k.terms(angle + ph, speed, f)
            else:
                j, t0, coefficients, magnitudes = k.prepare_friction(angle + ph, speed, f)
                rough.append((k, coefficients, magnitudes))
            tau0 += t0
            inertia += j
        for ratio, offset, mr, gx, gy in self._rotating:
            psi = ratio * angle + offset
            tau0 += mr * (math.cos(psi) * -gy - math.sin(psi) * -gx)
        if rough:
            return solve_friction(torque, inertia, tau0, rough, angle, speed)
        return (torque - tau0) / inertia

    def _secant(self, angle: float, speed: float, torque: float, forces: list[float]) -> float:
        """With a unit of a kind without float forms: the total torque's residual solved for the acceleration by secant steps
        from the frictionless slope J (at most 20, to 1e-10 of the torque); each unit's torque from its
        vectorised model on one-element arrays, its angle's kinematics computed once."""
        units, mechanisms = self.params.units, self._model.mechanisms
        own = [unit_kinematics(u.params, np.array([angle + ph])) for u, ph in zip(units, self.phases)]
        applied = []
        for u, k, f, load in zip(units, self.kernels, forces, self.loads):
            applied.append(f + (load(angle + u.phase, speed) if load is not None else 0.0))
        tau_rotating = 0.0
        for ratio, offset, mr, gx, gy in self._rotating:
            psi = ratio * angle + offset
            tau_rotating += mr * (math.cos(psi) * -gy - math.sin(psi) * -gx)

        def residual(acc: float) -> float:
            total = tau_rotating + self._inertia * acc - torque
            for u, uk, f in zip(units, own, applied):
                total += float(mechanisms[u.name].torque(uk.at(speed, acc), f)[0])
            return total

        inertia = self._inertia + sum(float(uk.generalized_inertia(u.params)[0]) for u, uk in zip(units, own))
        prev_acc, prev_res = 0.0, residual(0.0)
        acc = -prev_res / inertia
        for _ in range(20):
            res = residual(acc)
            if abs(res) <= 1e-10 * max(1.0, abs(torque)):
                break
            slope = (res - prev_res) / (acc - prev_acc) if acc != prev_acc else inertia
            if abs(slope) < 1e-3 * inertia:
                slope = inertia
            prev_acc, prev_res = acc, res
            acc = acc - res / slope
        else:
            raise FrictionError(f"the crank acceleration of the machine with joint friction was not found in 20 "
                                f"secant steps at crank angle {angle:.6g} rad: the torque is still off by {res:.3g} N m")
        return acc
