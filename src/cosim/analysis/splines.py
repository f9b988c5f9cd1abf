"""The Amesim-to-ADAMS hand-off as a feature: steady piston force vs crank angle to a CSV force spline.

`cosim force-spline SCENARIO --out DIR` runs a (usually FMU-coupled) scenario and writes, per
variant, the slider force over its last full crank revolution against the crank angle modulo
360 deg, resampled every `step` degrees: DIR/<variant>.csv with columns angle_deg, force_N. A
scenario then drives the mechanism from it with `load: {type: spline, file: ...}`, the periodic
Akima spline of AKISPL(MOD(angle, 360)) (Section 5.1.2).
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from ..results.files import atomic_write_text
from ..results.run import Run


def cycle_force(result: Run, step_deg: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Crank angle [deg, 0 = TDC] and slider force [N along +x] over the last full revolution."""
    w, s = result.window, result.series
    if not w.complete:
        raise ValueError(f"variant {result.name!r}: the run covers less than one full crank revolution")
    sl = slice(w.start, w.stop + 1)
    angle = np.degrees(s["crank_angle"][sl] - w.start_angle) + np.degrees(np.mod(w.start_angle, 2 * np.pi))
    force = s["external_force"][sl]
    grid = np.arange(0.0, 360.0, step_deg)
    wrapped = np.mod(angle, 360.0)
    order = np.argsort(wrapped)
    return grid, np.interp(grid, wrapped[order], force[order], period=360.0)


#: below this volumetric efficiency a compressor stage "delivers nothing": it is a gas spring
MIN_VOLUMETRIC_EFFICIENCY = 0.01


def no_delivery(result: Run) -> str | None:
    """Why the run's compressor stage delivers (almost) no air, or None when it delivers (or is no
    compressor): the spline of such an operating point describes a gas spring."""
    eta = result.metrics.get("volumetric_efficiency")
    if eta is None or eta >= MIN_VOLUMETRIC_EFFICIENCY:
        return None
    mass = result.metrics.get("delivered_mass_per_cycle", 0.0)
    return (f"the compressor stage delivers {mass * 1e3:.2g} g per revolution, a volumetric efficiency of "
            f"{100 * eta:.2g} % (below {100 * MIN_VOLUMETRIC_EFFICIENCY:g} %)")


#: the words every spline `write_force_spline` writes carries in its comment lines
SIGNATURE = "written by cosim force-spline"


def written_by_force_spline(path: Path) -> bool:
    """Whether the file at `path` is a spline cosim force-spline wrote (its comment lines say so), so that
    a user's own file of a variant's name (measured data, resonance.csv) is never replaced."""
    try:
        with open(path, "rb") as fh:
            head = fh.read(2000)
    except OSError:
        return False
    return all(line.startswith(b"#") for line in head.split(b"\n")[:2]) and SIGNATURE.encode() in head


def write_force_spline(path: Path, angles: np.ndarray, forces: np.ndarray, comment: str) -> None:
    out = io.StringIO()
    for line in comment.splitlines():
        out.write(f"# {line}\n")
    out.write("angle_deg,force_N\n")
    for a, f in zip(angles, forces):
        out.write(f"{a:.6g},{f:.10g}\n")
    atomic_write_text(Path(path), out.getvalue())
