"""External forces on the slider: force-vs-crank-angle splines and stroke profiles (Fig. 3.13).

Every load is a callable ``load(angle, slider_position, slider_velocity, mid_stroke, half_stroke)``
returning the force on the slider along +x [N] (positive pushes the slider away from the crank).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal, Protocol

import numpy as np

from ..errors import InputError


class SliderLoad(Protocol):
    def __call__(self, angle: np.ndarray, position: np.ndarray, velocity: np.ndarray,
                 mid_stroke: float, half_stroke: float) -> np.ndarray: ...


#: a force-spline CSV larger than this is refused (a 0.1 deg table is about 60 KB)
MAX_SPLINE_BYTES = 10_000_000


class LoadFileError(InputError):
    """A force-spline CSV file is missing or malformed."""


def read_force_csv(path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a two-column CSV of crank angle [deg] and force [N]; a header row is allowed."""
    import csv

    if not path.is_file():  # a folder, a FIFO (which would block), a device: named as what it is
        raise LoadFileError(f"{path}: {'not a regular file' if path.exists() else 'file not found'}")
    if path.stat().st_size > MAX_SPLINE_BYTES:
        raise LoadFileError(f"{path}: {path.stat().st_size} bytes; a force spline is at most {MAX_SPLINE_BYTES} bytes")
    try:
        text = path.read_text(encoding="utf-8-sig")  # a byte-order mark (spreadsheet exports) is read away
    except UnicodeDecodeError as exc:
        raise LoadFileError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    angles, forces = [], []
    header_seen = False
    for lineno, row in enumerate(csv.reader(text.splitlines()), start=1):
        if not row or row[0].strip().startswith("#"):
            continue
        try:
            angle, force = float(row[0]), float(row[1])
        except (ValueError, IndexError):
            # one header row of names is allowed before the data (angle_deg,force_N); any other row that is
            # not two numbers is an error, never a dropped point
            if angles or header_seen or not _is_header(row):
                # what the row is, never its text (the file may be anything: load.file: /etc/passwd)
                raise LoadFileError(f"{path}:{lineno}: expected two numbers 'angle_deg,force_N'"
                                    f"{'' if angles or header_seen else ' or one header row of column names'}, "
                                    f"got {_shape(row)}; is it a force-spline CSV?") from None
            header_seen = True
            continue
        if not (np.isfinite(angle) and np.isfinite(force)):
            raise LoadFileError(f"{path}:{lineno}: expected finite numbers, got "
                                f"{'an angle' if not np.isfinite(angle) else 'a force'} of {angle if not np.isfinite(angle) else force}")
        angles.append(angle)
        forces.append(force)
    if len(angles) < 4:
        raise LoadFileError(f"{path}: expected at least 4 rows of 'angle_deg,force_N', got {len(angles)}")
    a, f = np.asarray(angles), np.asarray(forces)
    if np.any(np.diff(a) <= 0) or a[-1] - a[0] > 360.0:
        raise LoadFileError(f"{path}: angles must increase strictly and span at most 360 deg")
    return a, f


def _shape(row: list[str]) -> str:
    """What a CSV row that is not two numbers holds, in words (its text is not repeated)."""
    fields = len(row)
    numbers = 0
    for field in row:
        try:
            float(field)
            numbers += 1
        except ValueError:
            pass
    return f"a row of {fields} field{'s' if fields != 1 else ''}, {numbers} of them number{'s' if numbers != 1 else ''}"


def _is_header(row: list[str]) -> bool:
    """Whether a CSV row is a header: two or more names, each starting with a letter (or quoted), none a number."""
    if len(row) < 2:
        return False
    for field in row:
        name = field.strip().strip('"').strip()
        if not name or not (name[0].isalpha() or name[0] == "_"):
            return False
        try:
            float(name)
            return False
        except ValueError:
            pass
    return True


@dataclass
class ForceSpline:
    """Periodic Akima spline of force vs crank angle, as ADAMS' AKISPL(MOD(angle, 360)) (Section 5.1.2).

    angles_deg, forces -- the table [deg], [N]; a point at 360 deg duplicating 0 deg is allowed.
    scale              -- factor applied to the table's forces.
    """

    angles_deg: np.ndarray
    forces: np.ndarray
    scale: float = 1.0

    def __post_init__(self) -> None:
        a, f = np.asarray(self.angles_deg, float), np.asarray(self.forces, float)
        if np.isclose(a[-1] - a[0], 360.0):
            a, f = a[:-1], f[:-1]
        # three periods so the Akima slopes at the wrap point see neighbours on both sides
        wrapped_a = np.concatenate([a - 360.0, a, a + 360.0])
        wrapped_f = np.tile(f, 3)
        from scipy.interpolate import Akima1DInterpolator  # only for runs with a spline (start-up time)
        self._spline = Akima1DInterpolator(wrapped_a, wrapped_f)
        self._origin = a[0]

    @classmethod
    def from_csv(cls, path: Path, scale: float = 1.0) -> "ForceSpline":
        a, f = read_force_csv(path)
        spline = cls(a, f, scale)
        spline.source = Path(path)  # the file it came from (a run must never write over it)
        return spline

    def __call__(self, angle, position=None, velocity=None, mid_stroke=0.0, half_stroke=1.0) -> np.ndarray:
        deg = np.mod(np.degrees(np.asarray(angle, float)) - self._origin, 360.0) + self._origin
        return self.scale * self._spline(deg)


ProfileShape = Literal["constant", "linear", "exponential", "logarithmic"]


@dataclass
class StrokeProfile:
    """Double-acting resistance profiles of Fig. 3.13, opposing the slider's motion on both strokes.

    The force is -sign(v) * amplitude * f(s), with s in [0, 1] the fraction of the current stroke
    travelled (0 at the dead centre it left, 1 at the one it approaches):
      constant f = 1; linear f = s; exponential f = (exp(b s) - 1) / (exp(b) - 1);
      logarithmic f = ln(1 + b s) / ln(1 + b), with b = `sharpness`.
    sign(v) is smoothed over `velocity_scale` [m/s] so that torque-driven runs stay smooth.
    """

    shape: ProfileShape
    amplitude: float
    sharpness: float = 3.0
    velocity_scale: float = 1e-3

    def fraction(self, s: np.ndarray) -> np.ndarray:
        b = self.sharpness
        if self.shape == "constant":
            return np.ones_like(s)
        if self.shape == "linear":
            return s
        if self.shape == "exponential":
            return np.expm1(b * s) / np.expm1(b)
        return np.log1p(b * s) / np.log1p(b)

    def __call__(self, angle, position, velocity, mid_stroke, half_stroke) -> np.ndarray:
        position, velocity = np.asarray(position, float), np.asarray(velocity, float)
        direction = np.tanh(velocity / self.velocity_scale)
        # moving outwards (v > 0) the stroke starts at BDC, moving inwards at TDC
        progress = np.where(velocity >= 0, position - (mid_stroke - half_stroke), (mid_stroke + half_stroke) - position)
        s = np.clip(progress / (2.0 * half_stroke), 0.0, 1.0)
        return -direction * self.amplitude * self.fraction(s)


@dataclass
class ConstantForce:
    """A constant force along +x [N] (for example a weight or a gas spring)."""

    force: float

    def __call__(self, angle, position=None, velocity=None, mid_stroke=0.0, half_stroke=1.0) -> np.ndarray:
        return np.full(np.shape(angle), self.force, dtype=float)
