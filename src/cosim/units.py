"""Unit conversion at the edges: scenario strings such as ``"50 mm"`` or ``"1787 rpm"`` to SI floats.

Inside cosim every quantity is a plain float in SI units (m, kg, s, N, rad, Pa, K).
This module is the only place that knows about pint. pint is imported on first use, and the affine
SI conversion of every unit string it has converted is kept on disk (`cosim.cache`), so a scenario
whose units were seen before is read without importing pint at all.
"""

from __future__ import annotations

import math
import re
import sys
from functools import lru_cache

from .cache import DiskCache, library_version
from .errors import InputError

#: Dimension name -> (pint dimensionality string, SI unit, example shown in error messages).
DIMENSIONS: dict[str, tuple[str, str, str]] = {
    "length": ("[length]", "m", "50 mm"),
    "mass": ("[mass]", "kg", "1 kg"),
    "inertia": ("[mass] * [length] ** 2", "kg*m**2", "1 kg*mm^2"),
    "time": ("[time]", "s", "2 s"),
    "angle": ("", "rad", "90 deg"),
    "angular_velocity": ("1 / [time]", "rad/s", "25 rad/s"),
    "angular_acceleration": ("1 / [time] ** 2", "rad/s**2", "1 rad/s^2"),
    "acceleration": ("[length] / [time] ** 2", "m/s**2", "-9.81 m/s^2"),
    "velocity": ("[length] / [time]", "m/s", "0.1 mm/s"),
    "force": ("[mass] * [length] / [time] ** 2", "N", "20 N"),
    "torque": ("[mass] * [length] ** 2 / [time] ** 2", "N*m", "2 N*m"),
    "stiffness": ("[mass] / [time] ** 2", "N/m", "1250 N/m"),
    "damping": ("[mass] / [time]", "N*s/m", "5 N*s/m"),
    "pressure": ("[mass] / [length] / [time] ** 2", "Pa", "8.7 bar"),
    "temperature": ("[temperature]", "K", "293.15 K"),
    "volume": ("[length] ** 3", "m**3", "62 cm^3"),
    "power": ("[mass] * [length] ** 2 / [time] ** 3", "W", "300 W"),
    # copper losses per squared torque, R / K^2 of a DC motor [W / (N m)^2]
    "copper_loss": ("[time] / [mass] / [length] ** 2", "W/(N*m)**2", "0.5 W/(N*m)^2"),
    "dimensionless": ("", "", "0.25"),
}


def example_unit(dimension: str) -> str:
    """The unit of a dimension's example in error messages (DIMENSIONS: "1250 N/m" -> "N/m"), "SI" if none."""
    return DIMENSIONS[dimension][2].split(" ", 1)[-1] if dimension in DIMENSIONS else "SI"


def _pint():
    """pint, imported on first use. Its optional support of dask arrays would import dask (0.13 s),
    which cosim never hands it: dask is kept out while pint is imported (a None entry in sys.modules
    makes that import fail inside pint's guard), then let in again for cosim's own use."""
    if "pint" not in sys.modules and "dask" not in sys.modules:
        sys.modules["dask"] = None  # type: ignore[assignment]
        try:
            import pint
        finally:
            if sys.modules.get("dask", 0) is None:
                del sys.modules["dask"]
    import pint
    return pint


@lru_cache(maxsize=1)
def registry():
    """The shared pint registry (created once; pint registries are expensive)."""
    return _pint().UnitRegistry(autoconvert_offset_to_baseunit=True)


@lru_cache(maxsize=1)
def _conversions() -> DiskCache:
    return DiskCache("units", library_version("pint"))


def article(noun: str) -> str:
    """'an' before a vowel sound ('an angular velocity', 'an energy'), else 'a'."""
    return "an" if noun[:1].lower() in "aeiou" else "a"


class UnitError(InputError):
    """A value does not have the expected physical dimension or cannot be parsed."""


def parse_quantity(value: object, expected: str, numeric_strings: bool = True):
    """A scenario value as a plain float (a number, taken as SI) or a pint quantity (a string with a unit).

    `expected` describes the wanted value for the error messages ("a length such as '50 mm'").
    With `numeric_strings`, a number written as a string ("40") is a plain float too.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, str)):
        raise UnitError(f"expected {expected}, got {value!r}")
    if isinstance(value, (int, float)):
        return _finite(float(value), value, expected)
    if numeric_strings:
        try:
            number = float(value)
        except ValueError:
            number = None
        if number is not None:
            return _finite(number, value, expected)
    match = QUANTITY.match(value) if len(value) <= 100 else None
    if match is None or not _bounded_unit(match["unit"]):
        raise UnitError(f"expected {expected}: a number and a unit, not an expression, got {value!r}")
    try:
        quantity = registry().Quantity(float(match["number"]), match["unit"].strip().replace("^", "**"))
    except Exception as exc:  # pint raises several unrelated exception types
        raise UnitError(f"expected {expected}, could not read {value!r} ({exc.__class__.__name__})") from None
    _finite(float(quantity.magnitude), value, expected)
    return quantity


#: a quantity is a number and a unit made of names, multiplication, division and small integer
#: powers ("1 kg*mm^2", "5 N*s/m", "1787 rpm", "20 degC"); nothing pint would evaluate as arithmetic
QUANTITY = re.compile(r"^\s*(?P<number>[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d{1,3})?)\s*"
                      r"(?P<unit>[A-Za-z%(\u00b0\u00b5\u03a9][A-Za-z0-9_*/^() .\-\u00b0\u00b5\u03a9]*)\s*$")


def _bounded_unit(unit: str) -> bool:
    """Exponents of at most two digits, never a power of a power (pint would evaluate 9**9**9)."""
    powers = re.findall(r"(?:\*\*|\^)\s*\(?\s*(-?\d+)", unit)
    return all(len(p.lstrip("-")) <= 2 for p in powers) and not re.search(r"(?:\*\*|\^)\s*-?\d+\s*(?:\*\*|\^)", unit)


#: the largest SI magnitude accepted; anything beyond is a typo, not a machine
MAX_MAGNITUDE = 1e15


def _finite(x: float, value: object, expected: str) -> float:
    if not math.isfinite(x) or abs(x) > MAX_MAGNITUDE:
        raise UnitError(f"expected {expected}, got {value!r} (not a finite value below {MAX_MAGNITUDE:g})")
    return x


def to_si(value: object, dimension: str) -> float:
    """Convert ``value`` to a float in the SI unit of ``dimension``.

    ``value`` may be a number (taken as already in SI units) or a string with a unit
    (``"50 mm"``, ``"1 kg*mm^2"``, ``"1787 rpm"``). Raises :class:`UnitError` with a
    message that names the expected dimension and gives an example.
    """
    dim_string, si_unit, example = DIMENSIONS[dimension]
    noun = "dimensionless number" if dimension == "dimensionless" else dimension.replace("_", " ")
    expected = f"{article(noun)} {noun} such as '{example}'"
    if isinstance(value, str) and len(value) <= 100:
        # a unit converted before: its affine map to SI, exactly as pint computed it (see _cached_si)
        match = QUANTITY.match(value)
        known = _conversions().get(f"{dimension}|{match['unit'].strip()}") if match else None
        if isinstance(known, list) and len(known) == 2 and all(type(x) is float for x in known):
            return _finite(float(match["number"]) * known[0] + known[1], value, expected)
    quantity = parse_quantity(value, expected)
    if isinstance(quantity, float):
        if dimension == "temperature":
            raise UnitError(f"expected {expected} with its unit ('293.15 K' or '20 degC'), got the bare number "
                            f"{value!r}: a bare temperature is ambiguous")
        return float(quantity)
    si = _pint_si(quantity, value, dimension, expected, noun)
    _cache_conversion(value, dimension, si)
    return si


def _pint_si(quantity, value: object, dimension: str, expected: str, noun: str) -> float:
    ureg = registry()
    dim_string, si_unit, _ = DIMENSIONS[dimension]
    wanted = ureg.get_dimensionality(dim_string) if dim_string else ureg.dimensionless.dimensionality
    if quantity.dimensionality != wanted:
        raise UnitError(f"expected {expected}, got {value!r} ({quantity.units:~} is not {article(noun)} {noun})")
    if dimension == "angular_velocity" and "hertz" in str(quantity.units):
        # pint treats the radian as dimensionless, so 1 Hz would silently become 1 rad/s.
        return float(quantity.to("Hz").magnitude) * 2.0 * math.pi
    si = float(quantity.to(si_unit).magnitude) if si_unit else float(quantity.to("dimensionless").magnitude)
    return _finite(si, value, expected)


def _cache_conversion(value: str, dimension: str, si: float) -> None:
    """Keep a multiplicative unit's factor to SI (pint converts by `value * factor`, so the factor is its
    conversion of 1), when it gives this value's conversion to the last bit: a cached conversion is
    pint's own number. Units with an offset (degC) and the Hz -> rad/s case always go through pint."""
    match = QUANTITY.match(value)
    unit = match["unit"].strip()
    at = lambda x: _pint_si(registry().Quantity(x, unit.replace("^", "**")), value, dimension, "", "")  # noqa: E731
    try:
        offset = at(0.0)
        scale = at(1.0) - offset
    except InputError:
        return
    if offset == 0.0 and float(match["number"]) * scale + offset == si:
        _conversions().put(f"{dimension}|{unit}", [scale, offset])


def written_unit(value: object) -> str | None:
    """The unit written in a quantity string ("50 mm" -> "mm", "0.25kg" -> "kg", "1787 rpm" -> "rpm"),
    None for a number, a bare numeric string or anything else."""
    if not isinstance(value, str) or len(value) > 100:
        return None
    match = QUANTITY.match(value)
    return match["unit"].strip() if match else None


def si_symbol(dimension: str | None) -> str:
    """The SI unit of a dimension as printed ("N*m", "kg*m^2"; "" for a dimensionless or unknown one)."""
    return DIMENSIONS[dimension][1].replace("**", "^") if dimension in DIMENSIONS else ""


def from_si(si: float, unit: str, dimension: str) -> tuple[float, float]:
    """`si` (in the SI unit of `dimension`) in `unit`, and the factor a difference in SI is divided by to
    be in `unit` (1000 for m -> mm; for degC the scale of 1 K). The inverse of `to_si`, through it, so
    the same conversions (and the Hz -> rad/s rule) apply. UnitError when `unit` is not of `dimension`."""
    offset = to_si(f"0 {unit}", dimension)
    scale = to_si(f"1 {unit}", dimension) - offset
    return (si - offset) / scale, scale


def format_quantity(si: float, dimension: str | None, unit: str | None = None, error: float | None = None,
                    plus_minus: str = "±") -> str:
    """An SI value for people, in the unit the user wrote (`unit`) where there is one, else with the
    dimension's SI symbol: "17.29 ± 0.73 mm" with a standard `error` (SI; the value rounded to the
    error's second significant digit), "0.25 kg" without (6 significant digits). A unit that does not
    convert falls back to SI."""
    shown, scale = si, 1.0
    if unit and dimension in DIMENSIONS:
        try:
            shown, scale = from_si(si, unit, dimension)
        except InputError:
            unit = None
    symbol = (unit if unit and dimension in DIMENSIONS else si_symbol(dimension))
    tail = f" {symbol}" if symbol else ""
    if error is None or not math.isfinite(error) or error <= 0:
        return f"{shown:.6g}{tail}"
    spread = error / scale
    decimals = max(0, 1 - math.floor(math.log10(spread)))
    return f"{shown:.{decimals}f} {plus_minus} {spread:.{decimals}f}{tail}" if decimals <= 12 else \
        f"{shown:.6g} {plus_minus} {spread:.2g}{tail}"
