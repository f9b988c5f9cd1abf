"""The registry of mechanism kinds: `mechanism.type` in a scenario names one of these.

Adding a kind is one new module with a `MechanismKind` subclass and one line here.
"""

from __future__ import annotations

from .kind import MechanismKind
from .offset_slider_crank import OffsetSliderCrank
from .scotch_yoke import ScotchYoke
from .slider_crank import SliderCrank

KINDS: dict[str, MechanismKind] = {k.name: k for k in (
    SliderCrank(),
    ScotchYoke(),
    OffsetSliderCrank(),
)}


def kind_of(name: str) -> MechanismKind:
    """The kind registered under `name` (KeyError if there is none)."""
    return KINDS[name]


#: joint names per kind, in reporting order (Table 3.2)
JOINTS: dict[str, tuple[str, ...]] = {n: k.joints for n, k in KINDS.items()}
#: what each joint connects, and the sign convention of its reported force vector
JOINT_DESCRIPTIONS: dict[str, dict[str, str]] = {n: dict(k.joint_descriptions) for n, k in KINDS.items()}
