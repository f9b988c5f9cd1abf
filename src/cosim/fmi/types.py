"""FMI variable types: which cosim can set, record and connect, their C types, and scenario values.

FMI 2 has Real, Integer, Boolean, String and Enumeration; FMI 3 has Float32/64, Int8-64, UInt8-64,
Boolean, String, Enumeration (and Binary and Clock, which cosim does not handle). Every numeric type
is recorded as a float and can feed a Real/Float input; an Integer, Enumeration or Boolean input is
fed only by a source of its own kind, and a String is set from the scenario only.
"""

from __future__ import annotations

import ctypes
import math

FLOAT, INTEGER, BOOLEAN, STRING = "float", "integer", "boolean", "string"

#: FMI type name -> kind
KIND = {"Real": FLOAT, "Float64": FLOAT, "Float32": FLOAT,
        "Integer": INTEGER, "Enumeration": INTEGER, **{f"{s}Int{b}": INTEGER for s in ("", "U") for b in (8, 16, 32, 64)},
        "Boolean": BOOLEAN, "String": STRING}

#: FMI 3 integer ranges
_BITS = {f"{s}Int{b}": (s, b) for s in ("", "U") for b in (8, 16, 32, 64)}


def kind(type_name: str) -> str | None:
    """float, integer, boolean, string, or None for a type cosim does not handle (Binary, Clock)."""
    return KIND.get(type_name)


def c_access(fmi_version: str, type_name: str) -> tuple[str, str, type]:
    """(getter, setter, C element type) of the FMI functions for a variable type."""
    if fmi_version == "2":
        name = {"Real": "Real", "Integer": "Integer", "Enumeration": "Integer", "Boolean": "Boolean",
                "String": "String"}[type_name]
        ctype = {"Real": ctypes.c_double, "Integer": ctypes.c_int, "Boolean": ctypes.c_int,
                 "String": ctypes.c_char_p}[name]
        return f"fmi2Get{name}", f"fmi2Set{name}", ctype
    name = "Int64" if type_name == "Enumeration" else type_name
    ctype = {"Float64": ctypes.c_double, "Float32": ctypes.c_float, "Boolean": ctypes.c_bool, "String": ctypes.c_char_p,
             **{f"{s}Int{b}": getattr(ctypes, f"c_{s.lower()}int{b}") for s in ("", "U") for b in (8, 16, 32, 64)}}[name]
    return f"fmi3Get{name}", f"fmi3Set{name}", ctype


def integer_range(type_name: str) -> tuple[int, int]:
    """The values an integer variable of `type_name` holds: FMI 3's Int8 .. UInt64 by their width, FMI 2's
    Integer and Enumeration as a C int (32 bits)."""
    signed, bits = _BITS.get(type_name, ("", 32))
    return (0, 2 ** bits - 1) if signed == "U" else (-2 ** (bits - 1), 2 ** (bits - 1) - 1)


def scenario_value(value, type_name: str, items: dict[str, int] | None = None):
    """A scenario's parameter or start value for a non-float variable, as the Python value to set;
    ValueError saying what is expected."""
    k = kind(type_name)
    if k == BOOLEAN:
        if not isinstance(value, bool):
            raise ValueError(f"expected true or false for a Boolean variable, got {value!r}")
        return value
    if k == STRING:
        if not isinstance(value, str) or len(value) > 10_000:
            raise ValueError(f"expected a string (at most 10,000 characters) for a String variable, got {value!r}")
        return value
    if k == INTEGER:
        if type_name == "Enumeration" and isinstance(value, str) and items and value in items:
            return items[value]  # an enumeration item by name
        number = _integer(value)
        if number is None:
            expect = f"an integer or one of {sorted(items)}" if items else "an integer"
            raise ValueError(f"expected {expect} for an {type_name} variable, got {value!r}")
        low, high = integer_range(type_name)
        if not low <= number <= high:
            raise ValueError(f"{number} is out of the range of an {type_name} variable [{low}, {high}]")
        return number
    raise ValueError(f"cosim cannot set a {type_name} variable")


def _integer(value) -> int | None:
    """An integer from a scenario value: an int as it is (Int64/UInt64 over 2^53 too), a whole float, or a
    numeric string such as "1e3" or "9007199254740993" (YAML reads 1e3 as a string); None otherwise."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        text = value.strip().replace("_", "")
        if text.lstrip("+-").isdigit():
            return int(text)
        try:
            value = float(text)
        except ValueError:
            return None
    if isinstance(value, float) and math.isfinite(value) and value == int(value):
        return int(value)
    return None
