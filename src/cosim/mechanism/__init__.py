"""Rigid-body slider-crank and Scotch-yoke models (chapters 2-3 of the dissertation)."""

from .dynamics import Dynamics, Mechanism
from .kinematics import Kinematics, generalized_inertia, kinematics
from .parameters import (JOINT_DESCRIPTIONS, JOINTS, JointFriction, Link, MechanismParameters, Spring,
                         auto_preload)

__all__ = ["Dynamics", "Mechanism", "Kinematics", "generalized_inertia", "kinematics", "JOINT_DESCRIPTIONS",
           "JOINTS", "JointFriction", "Link", "MechanismParameters", "Spring", "auto_preload"]
