"""The mechanism at one configuration in plain floats: the hot path of every integrated run.

A torque-driven or FMU-coupled run evaluates the mechanism once per right-hand side, at one crank
angle and speed. numpy's per-call cost on one-element arrays dominates there (about 150 us against
a few us of arithmetic), so this kernel evaluates the same equations in Python floats.

The input torque is affine in the crank acceleration, tau = tau0(a, w) + J(a) a_dd (Eqs. 2.32-2.36;
`dynamics`), so a torque drive's crank acceleration is (tau - tau0) / J. Each kind's
`forward_function` computes tau0 and J frictionless with the same operations in the same order as the
vectorised Newton-Euler model, so the kernel gives its result to the last bit (held by a test, which
also checks it against an independent Lagrange form).

Joint friction depends on the joint forces, which depend on the acceleration. With every friction force
held, the torque is still affine in the acceleration with the same J, so one pass of the fixed point is:
the acceleration from the torque with the friction of the last magnitudes, then the joint forces at that
acceleration, whose magnitudes give the next friction (each kind's `friction_function`, in floats).
`solve_friction` iterates this to the tolerance of the vectorised model's fixed point
(`dynamics._FRICTION_TOL` of the largest joint force) in at most `_FRICTION_MAX_PASSES` passes (10-20 for
Table 3.4's coefficients); a fixed point that is not reached, or one where the joint forces are not
determined by the motion (the friction loop at the acceleration held does not contract: self-locking, with
more than one solution), is a `FrictionError` naming the joint. A kind without float forms goes through the
vectorised model (`Mechanism.crank_acceleration`) on one-element arrays (the same equations, about 100x
slower with friction).

Units: SI (rad, rad/s, m, N, N m, kg m^2).
"""

from __future__ import annotations

from operator import sub

import numpy as np

from .dynamics import _FRICTION_TOL, FrictionError, Mechanism
from .parameters import MechanismParameters


#: passes of the friction fixed point before it is a FrictionError: a pass contracting by 0.87 reaches
#: `_FRICTION_TOL` from the frictionless start in 200 (the kinds' typical 0.1-0.5 in 10-40)
_FRICTION_MAX_PASSES = 200


class ScalarKernel:
    """Slider state and crank acceleration of one mechanism at one configuration, in floats."""

    def __init__(self, params: MechanismParameters, name: str = ""):
        self.params = params
        #: the unit's name in a machine (its errors name it), "" for a single mechanism
        self.name = name
        self.kind = params.model
        self._gravity = tuple(float(g) for g in params.gravity_xy)
        self._terms = None if params.friction else self.kind.forward_function(params, self._gravity)
        #: prepare(angle, speed, slider_force) -> (J, tau0, coefficients, magnitudes) with joint friction
        self.friction = self.kind.friction_function(params, self._gravity) if params.friction else None
        #: whether the vectorised model is evaluated instead (a kind without a float form)
        self.vectorised = self._terms is None and self.friction is None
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

    def prepare_friction(self, angle: float, speed: float, external_force: float):
        """The friction fixed point's (J, tau0, coefficients, magnitudes) at one configuration under an external
        force on the slider along +x [N] (`MechanismKind.friction_function`)."""
        self._external[0] = external_force
        return self.friction(angle, speed, self.slider_force)

    def crank_acceleration(self, angle: float, speed: float, torque: float, external_force: float) -> float:
        """Crank acceleration [rad/s^2] under the input torque [N m] and an external force on the slider
        along +x [N] (the spring, damping and gravity of the mechanism are added here)."""
        self._external[0] = external_force
        if self.friction is not None:
            inertia, tau0, coefficients, magnitudes = self.friction(angle, speed, self.slider_force)
            return solve_friction(torque, inertia, tau0, ((self, coefficients, magnitudes),), angle, speed)
        if self.vectorised:
            return float(self._mechanism.crank_acceleration(np.array([angle]), np.array([speed]),
                                                            np.array([torque]), external_force)[0])
        tau0, inertia = self._terms(angle, speed, self.slider_force)
        return (torque - tau0) / inertia


def solve_friction(torque: float, inertia: float, tau0: float, units, angle: float, speed: float) -> float:
    """The crank acceleration [rad/s^2] under `torque` [N m] with joint friction: the fixed point of
    `Mechanism._solve` with the acceleration solved in every pass. `inertia` [kg m^2] and `tau0` [N m] are
    the frictionless J and zero-acceleration torque of everything on the crank; `units` holds per mechanism
    with friction (kernel, coefficients, magnitudes) of its kind's `friction_function` (several for a
    machine). A pass: every unit's joint-force magnitudes at the acceleration under the friction of the
    last ones, then the acceleration from the torque balance with the new friction, linearised in the
    acceleration by the slope the kinds give (a Newton step in it; J alone where they give none). It stops
    when no magnitude changes by more than `_FRICTION_TOL` of the largest (the vectorised model's test), at
    most `_FRICTION_MAX_PASSES` passes; a `FrictionError` when that is not reached."""
    acc = (torque - tau0) / inertia
    if len(units) == 1:  # one mechanism: the same passes without the loop over units
        unit = units[0]
        _, coefficients, magnitudes = unit
        m = (0.0,) * len(coefficients)
        for _ in range(_FRICTION_MAX_PASSES):
            m, friction, share, change, largest = magnitudes(acc, m)
            total, slope = tau0 + friction, inertia + share
            acc = ((torque - total + share * acc) / slope if slope > 0.5 * inertia
                   else (torque - total) / inertia)
            if change <= _FRICTION_TOL * (largest or 1.0):
                _check_determined(unit, m, acc, angle, speed)
                return acc
        raise _no_fixed_point(units, [m], acc, angle, speed)
    current = [(0.0,) * len(c) for _, c, _ in units]
    for _ in range(_FRICTION_MAX_PASSES):
        total, slope, converged = tau0, inertia, True
        for i, (_, _, magnitudes) in enumerate(units):
            current[i], friction, share, change, largest = magnitudes(acc, current[i])
            if change > _FRICTION_TOL * (largest or 1.0):
                converged = False
            total += friction
            slope += share
        # torque = total + inertia a + (slope - inertia) (a - acc), near acc; a plain pass where the slope
        # through friction would not leave the torque rising with the acceleration
        acc = ((torque - total + (slope - inertia) * acc) / slope if slope > 0.5 * inertia
               else (torque - total) / inertia)
        if converged:
            for unit, m in zip(units, current):
                _check_determined(unit, m, acc, angle, speed)
            return acc
    raise _no_fixed_point(units, current, acc, angle, speed)


def _check_determined(unit, m: tuple[float, ...], acc: float, angle: float, speed: float) -> None:
    """Whether the joint forces at the solution are determined by the motion: at the acceleration held, a pass
    from magnitudes 1e-6 larger must not change them by more (the friction loop at a given motion contracts).
    Where it does not, the equations with friction have more than one solution at this acceleration (the
    joint self-locks, as a drawer pulled off-centre does): a FrictionError, not one of them picked."""
    kernel, _, magnitudes = unit
    probe = tuple(x * (1.0 + 1e-6) for x in m)
    new = magnitudes(acc, probe)[0]
    grown = max(map(abs, map(sub, new, m)))
    if grown > 1.0001e-6 * max(m):
        _, name = _worst_joint(kernel, m, new)
        jf = kernel.params.friction[name]
        where = f"unit {kernel.name}: " if kernel.name else ""
        raise FrictionError(f"{where}friction lock at crank angle {angle:.6g} rad, speed {speed:.6g} rad/s: the "
                            f"joint forces are not determined by the motion (the friction of joint {name}, static "
                            f"{jf.static:g}, dynamic {jf.dynamic:g}, feeds back on its force by a factor "
                            f"{grown / (1e-6 * max(m)):.3g} > 1: the joint self-locks)")


def _worst_joint(kernel: ScalarKernel, before, after) -> tuple[float, str]:
    """(change [N], name) of the joint with friction whose force magnitude changes most from `before` to
    `after` (in the kind's `friction_magnitudes` order)."""
    friction = kernel.params.friction
    return max((abs(b - a), n) for a, b, n in zip(before, after, kernel.kind.friction_magnitudes)
               if n in friction and (friction[n].static or friction[n].dynamic))


def _no_fixed_point(units, current, acc: float, angle: float, speed: float) -> FrictionError:
    """The error of a friction fixed point not reached: one more pass tells which joint with friction
    still changes its force most (the unit named in a machine)."""
    (change, name), kernel = max(((_worst_joint(kernel, m, magnitudes(acc, m)[0]), kernel)
                                  for (kernel, _, magnitudes), m in zip(units, current)), key=lambda w: w[0])
    jf = kernel.params.friction[name]
    where = f"unit {kernel.name}: " if kernel.name else ""
    return FrictionError(f"{where}the joint friction's fixed point was not reached in {_FRICTION_MAX_PASSES} passes "
                         f"at crank angle {angle:.6g} rad, speed {speed:.6g} rad/s: the force of joint {name} "
                         f"(static {jf.static:g}, dynamic {jf.dynamic:g}) still changes by {change:.3g} N a pass; "
                         "the coefficient is too large for this geometry (friction locking the joint, or near it)")
