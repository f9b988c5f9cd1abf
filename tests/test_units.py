import math

import pytest

from cosim.units import UnitError, to_si


@pytest.mark.parametrize("text, dimension, expected", [
    ("50 mm", "length", 0.05),
    ("1 kg*mm^2", "inertia", 1e-6),
    ("8.7 bar", "pressure", 8.7e5),
    ("25 rad/s", "angular_velocity", 25.0),
    ("1787 rpm", "angular_velocity", 1787 * 2 * math.pi / 60),
    ("2 Hz", "angular_velocity", 4 * math.pi),
    ("62 cm^3", "volume", 62e-6),
    ("5 N*s/m", "damping", 5.0),
    ("-9.81 m/s^2", "acceleration", -9.81),
    (1250, "stiffness", 1250.0),
])
def test_to_si_converts(text, dimension, expected):
    assert to_si(text, dimension) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("text, dimension", [("50 kg", "length"), ("fast", "angular_velocity"), ("1 m", "mass"),
                                             (True, "mass"), ([1], "length")])
def test_to_si_rejects_wrong_dimension(text, dimension):
    with pytest.raises(UnitError, match="expected a"):
        to_si(text, dimension)
