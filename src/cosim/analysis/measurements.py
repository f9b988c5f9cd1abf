"""Measured operating points for `cosim calibrate`: a CSV file, one row per point (docs/calibration.md).

Columns, each header `NAME [UNIT]` (the unit in brackets; none for `variant` and dimensionless keys):
- `variant`: the scenario variant the row is a point of (optional with one variant);
- a scenario key (`drive.speed [rpm]`, `load.force [N]`, aliases such as `speed` allowed): set for the row;
- a metric (`rod_force_ptp [N]`, `electrical_power_mean [W]`): measured, fitted or predicted;
- `resonance_speed [rpm]`: the speed at which `torque_rms` is least; `resonance_speed(METRIC) [rpm]`
  the speed at which METRIC is least;
- `sigma(NAME) [UNIT]`: the standard uncertainty of the measured column NAME;
- `source` (or `note`): free text, where the value comes from (kept in the record, never fitted).
An empty cell (or `-`) of a measured column means "not measured at this point". Everything is read,
checked and converted to SI here, before any simulation: a problem names the file, the row and the column.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import InputError
from ..results.metrics import metric_dimension
from ..scenario.schema import key_dimension
from ..units import example_unit, to_si
from .sweep import canonical

_HEADER = re.compile(r"^\s*(?P<name>[^\[\]]+?)\s*(?:\[(?P<unit>[^\[\]]*)\])?\s*$")
_SIGMA = re.compile(r"^sigma\((?P<of>.+)\)$")
_RESONANCE = re.compile(r"^resonance_speed(?:\((?P<metric>[^()]+)\))?$")
#: the most rows a measurement file may have (each is at least one simulation per fit evaluation)
MAX_ROWS = 10_000
MISSING = ("", "-")


@dataclass(frozen=True)
class Observation:
    """A measured quantity of one point: a metric, or the speed of least `metric` (resonance)."""

    column: str
    quantity: str             # the metric name, or "resonance_speed"
    value: float              # SI
    sigma: float | None       # SI, None: not given
    resonance_of: str | None = None  # the metric a resonance speed minimises


@dataclass(frozen=True)
class MeasuredPoint:
    row: int                  # 1-based data row (the header is row 0)
    variant: str
    overrides: tuple[tuple[str, float], ...]  # SI values of scenario keys
    observations: tuple[Observation, ...] = field(default_factory=tuple)
    source: str = ""
    file: str = ""            # the measurement file's name


@dataclass
class _Column:
    index: int
    header: str
    kind: str                 # variant, key, metric, resonance, sigma
    name: str                 # key path, metric name, or the column a sigma belongs to
    unit: str
    dimension: str
    resonance_of: str | None = None


def _classify(where: str, index: int, header: str, joints: tuple[str, ...]) -> _Column:
    m = _HEADER.match(header)
    if not m:
        raise InputError(f"{where}: column {index + 1} {header!r}: expected NAME or NAME [UNIT]")
    name, unit = m["name"].strip(), (m["unit"] or "").strip()
    if name == "variant":
        return _Column(index, header, "variant", name, unit, "")
    if name in ("source", "note"):
        return _Column(index, header, "text", name, unit, "")
    sigma = _SIGMA.match(name)
    if sigma:
        return _Column(index, header, "sigma", sigma["of"].strip(), unit, "")
    resonance = _RESONANCE.match(name)
    if resonance:
        metric = (resonance["metric"] or "torque_rms").strip()
        if metric_dimension(metric, joints) is None:
            raise InputError(f"{where}: column {header!r}: {metric!r} is not a metric of a run")
        return _Column(index, header, "resonance", name, unit, "angular_velocity", metric)
    dimension = metric_dimension(name, joints)
    if dimension is not None:
        return _Column(index, header, "metric", name, unit, dimension)
    path = canonical(name)
    dimension = key_dimension(path)
    if dimension is not None:
        return _Column(index, header, "key", path, unit, dimension)
    raise InputError(f"{where}: column {header!r} is neither a scenario key with a quantity (e.g. drive.speed [rpm]) "
                     f"nor a metric of a run (e.g. torque_rms [N*m]) nor resonance_speed / sigma(NAME) / variant")


def _value(where: str, row: int, column: _Column, text: str) -> float:
    quantity = f"{text} {column.unit}".strip()
    try:
        number = float(text)
    except ValueError:
        raise InputError(f"{where}: row {row}, column {column.header!r}: {text!r} is not a number") from None
    if not math.isfinite(number):
        raise InputError(f"{where}: row {row}, column {column.header!r}: {text!r}: every measurement must be finite")
    try:
        return float(to_si(quantity, column.dimension))
    except InputError as exc:
        raise InputError(f"{where}: row {row}, column {column.header!r}: {exc}") from None


def read_points(path: Path, variants: list[str], joints: tuple[str, ...]) -> list[MeasuredPoint]:
    """Every measured point of the CSV at `path` (SI), checked against the scenario's `variants` and
    the mechanism's `joints`; InputError naming the file, the row and the column for any problem."""
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except FileNotFoundError:
        raise InputError(f"{where}: no such measurement file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{where}: cannot read it as UTF-8 text ({exc})") from None
    lines = [r for r in csv.reader(text.splitlines()) if r and not (len(r) == 1 and not r[0].strip())
             and not r[0].lstrip().startswith("#")]
    if not lines:
        raise InputError(f"{where}: empty: expected a header row and at least one measured point")
    columns = [_classify(where, i, h, joints) for i, h in enumerate(lines[0])]
    names = [c.header for c in columns]
    if len(set(names)) != len(names):
        raise InputError(f"{where}: a column appears twice in the header {names}")
    given: dict[tuple[str, str], _Column] = {}
    for c in columns:  # one column per key or measured quantity: `speed [rpm]` is drive.speed too
        if c.kind in ("key", "metric", "resonance", "sigma"):
            name = f"resonance_speed({c.resonance_of})" if c.kind == "resonance" else c.name
            other = given.setdefault((c.kind, name), c)
            if other is not c:
                raise InputError(f"{where}: columns {other.header!r} and {c.header!r} both give "
                                 f"{f'sigma({name})' if c.kind == 'sigma' else name}; give each quantity in one column")
    measured = {c.name: c for c in columns if c.kind in ("metric", "resonance")}
    for c in columns:
        if c.kind == "sigma":
            target = measured.get(c.name)
            if target is None:
                raise InputError(f"{where}: column {c.header!r}: no measured column {c.name!r} in this file")
            c.dimension = target.dimension
        elif c.kind in ("key", "metric", "resonance") and c.dimension != "dimensionless" and not c.unit:
            raise InputError(f"{where}: column {c.header!r}: give its unit in brackets, e.g. {c.name} [{example_unit(c.dimension)}]")
    if not measured:
        raise InputError(f"{where}: no measured column (a metric or resonance_speed)")
    rows = lines[1:]
    if not rows:
        raise InputError(f"{where}: empty: a header but no measured point")
    if len(rows) > MAX_ROWS:
        raise InputError(f"{where}: {len(rows)} rows; at most {MAX_ROWS}")
    variant_column = next((c for c in columns if c.kind == "variant"), None)
    if variant_column is None and len(variants) != 1:
        raise InputError(f"{where}: the scenario has variants {variants}: give a variant column")
    points = []
    for number, cells in enumerate(rows, start=1):
        if len(cells) != len(columns):
            raise InputError(f"{where}: row {number}: {len(cells)} cells, the header has {len(columns)}")
        cells = [c.strip() for c in cells]
        variant = cells[variant_column.index] if variant_column else variants[0]
        if variant not in variants:
            raise InputError(f"{where}: row {number}: no variant named {variant!r}; have {variants}")
        overrides, observations, sigmas = [], [], {}
        for c in columns:
            cell = cells[c.index]
            if c.kind == "key":
                if cell in MISSING:
                    raise InputError(f"{where}: row {number}, column {c.header!r}: empty; every point sets its keys")
                overrides.append((c.name, _value(where, number, c, cell)))
            elif c.kind == "sigma" and cell not in MISSING:
                s = _value(where, number, c, cell)
                if not s > 0:
                    raise InputError(f"{where}: row {number}, column {c.header!r}: an uncertainty must be positive")
                sigmas[c.name] = s
        for c in columns:
            cell = cells[c.index]
            if c.kind in ("metric", "resonance") and cell not in MISSING:
                value = _value(where, number, c, cell)
                if c.kind == "resonance" and not value > 0:
                    raise InputError(f"{where}: row {number}, column {c.header!r}: a resonance speed must be positive")
                observations.append(Observation(c.header, "resonance_speed" if c.kind == "resonance" else c.name,
                                                value, sigmas.get(c.name), c.resonance_of))
            elif c.kind in ("metric", "resonance") and c.name in sigmas:
                raise InputError(f"{where}: row {number}: an uncertainty of {c.name!r} without its measurement")
        if not observations:
            raise InputError(f"{where}: row {number}: nothing measured")
        text = " ".join(cells[c.index] for c in columns if c.kind == "text")
        points.append(MeasuredPoint(number, variant, tuple(overrides), tuple(observations), text, path.name))
    return points
