"""Rigid-body mechanism models (chapters 2-3 of the dissertation): one class per kind, registered
in `registry`, behind the common kinematics and Newton-Euler dynamics."""

from .dynamics import Dynamics, Mechanism
from .kinematics import Kinematics, generalized_inertia, kinematics
from .parameters import JointFriction, Link, MechanismParameters, Spring, auto_preload
from .registry import JOINT_DESCRIPTIONS, JOINTS, KINDS, kind_of

__all__ = ["Dynamics", "Mechanism", "Kinematics", "generalized_inertia", "kinematics", "JOINT_DESCRIPTIONS",
           "JOINTS", "KINDS", "kind_of", "JointFriction", "Link", "MechanismParameters", "Spring", "auto_preload"]
