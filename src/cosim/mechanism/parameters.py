"""Typed, SI-unit parameter records of a slider-crank or Scotch-yoke mechanism (Fig. 2.8).

Frame (the mechanism frame of the dissertation's Fig. 2.8): origin at the crank axis (joint A),
x along the slider axis from the crank centre towards the slider, y in the plane of motion,
z along the crank axis. The crank angle is measured from +x, so at 0 rad the slider is at
its outer dead centre (TDC, Eq. 2.24 gives x3 = 0 there).
"""

from __future__ import annotations

from dataclasses import dataclass, field
import numpy as np

from .registry import JOINTS, kind_of

#: a registered mechanism kind's name (`registry.KINDS`)
MechanismKind = str


@dataclass(frozen=True)
class Link:
    """A rigid link: crank (A to B) or connecting rod / yoke (B to C).

    length  -- joint-to-joint length [m] (for a Scotch-yoke rod: slot centre line to slider joint D)
    mass    -- [kg]
    inertia -- moment of inertia about the link's own centre of mass, about z [kg m^2]
    com     -- distance of the centre of mass from the link's first joint (A for the crank,
               the crank pin B for the rod) along the link [m]. For a Scotch-yoke the yoke's
               in-line guide (joint C) sits at the centre of mass.
    """

    length: float
    mass: float
    inertia: float
    com: float


@dataclass(frozen=True)
class Spring:
    """Linear spring between slider and frame (Section 2.3).

    stiffness   -- [N/m]
    preload     -- constant force on the slider along +x [N] (Eq. 2.61 when resolved from 'auto')
    free_offset -- position of the force-free point (without preload) relative to mid-stroke [m];
                   0 puts it at mid-stroke as Section 2.3 recommends.
    """

    stiffness: float
    preload: float = 0.0
    free_offset: float = 0.0


@dataclass(frozen=True)
class JointFriction:
    """Coulomb friction of one joint with a smooth stiction transition.

    static, dynamic      -- coefficients of static and dynamic friction [-]
    radius               -- friction arm of a rotary joint (pin or ball radius) [m]; the friction
                            torque is mu * radius * |F|. Ignored for sliding joints.
    stiction_velocity    -- sliding speed below which friction ramps from 0 to `static` [m/s]
    transition_velocity  -- sliding speed above which friction is `dynamic` [m/s]
    """

    static: float
    dynamic: float
    radius: float = 0.0
    stiction_velocity: float = 1e-4
    transition_velocity: float = 1.5e-4


@dataclass(frozen=True)
class MechanismParameters:
    """Everything the rigid-body model needs, in SI units."""

    kind: MechanismKind
    crank: Link
    rod: Link
    slider_mass: float
    gravity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    spring: Spring | None = None
    slider_damping: float = 0.0
    friction: dict[str, JointFriction] = field(default_factory=dict)
    #: kind-specific geometry (the kind's `geometry_keys`), SI
    geometry: dict[str, float] = field(default_factory=dict)

    @property
    def model(self):
        """The registered kind (cosim.mechanism.kind.MechanismKind) these parameters describe."""
        return kind_of(self.kind)

    @property
    def joints(self) -> tuple[str, ...]:
        return JOINTS[self.kind]

    @property
    def reciprocating_mass(self) -> float:
        """m_t = m2 + m3 of Eqs. 2.61 and 3.7 [kg]."""
        return self.rod.mass + self.slider_mass

    @property
    def mid_stroke(self) -> float:
        """Slider position at mid-stroke measured from the crank axis [m] (l2 for the in-line kinds,
        which reach l2 + l1 at TDC and l2 - l1 at BDC)."""
        return kind_of(self.kind).mid_stroke(self)

    @property
    def gravity_xy(self) -> np.ndarray:
        """In-plane gravity vector [m/s^2]; the z component has no planar effect."""
        return np.asarray(self.gravity[:2], dtype=float)

    def natural_frequency_estimate(self) -> float | None:
        """sqrt(k / (m2 + m3)) of Eqs. 2.3 / 3.7 [rad/s], or None without a spring."""
        if self.spring is None or self.reciprocating_mass <= 0:
            return None
        return float(np.sqrt(self.spring.stiffness / self.reciprocating_mass))


def auto_preload(params_gravity: tuple[float, float, float], rod_mass: float, slider_mass: float) -> float:
    """Spring preload of Eq. 2.61, F_p = m_t g cos(theta), along +x [N].

    The preload cancels the in-axis gravity component on the reciprocating mass m2 + m3, so
    the slider rests at mid-stroke (Section 2.4). With gravity towards the crank (g_x < 0)
    the preload pushes the slider outwards (positive).
    """
    return -(rod_mass + slider_mass) * float(params_gravity[0])
