"""An offset (desaxé) slider-crank: the slider axis runs at `geometry.offset` [m] from the crank axis
along +y. At zero offset it is the in-line slider-crank. The smallest example of adding a kind:
this file and one line in `registry`."""

from __future__ import annotations

import math

from .slider_crank import SliderCrank


class OffsetSliderCrank(SliderCrank):
    name = "offset-slider-crank"
    geometry_keys = {"offset": "length"}

    def geometry_problems(self, crank_length, rod_length, rod_com, geometry):
        e = abs(geometry.get("offset", 0.0))
        if rod_length - crank_length <= e:
            return [f"rod.length - crank.length ({rod_length - crank_length:g} m) must exceed the offset "
                    f"({e:g} m) for an offset slider-crank to turn fully"]
        return []

    def slider_offset(self, p) -> float:
        return p.geometry.get("offset", 0.0)

    def mid_stroke(self, p) -> float:
        """Halfway between the dead centres sqrt((l2 +- l1)^2 - e^2) [m]."""
        l1, l2, e = p.crank.length, p.rod.length, self.slider_offset(p)
        return 0.5 * (math.sqrt((l2 + l1) ** 2 - e * e) + math.sqrt((l2 - l1) ** 2 - e * e))
