"""Sweep and tune outputs: DIR/sweep.csv (and sweep.parquet with pyarrow), DIR/sweep.png, DIR/tune.json."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from ..plotting import VARIANT_COLOURS, plt, save
from ..results.files import atomic_write_text, staged_files
from ..scenario.loader import removed_message
from .sweep import PointResult


def swept_parameters(results: list[PointResult]) -> list[str]:
    """The parameters the successful points set, in grid order (a point every key applies to gives it),
    with those that did not apply to a variant."""
    ok = [r for r in results if r.error is None]
    whole = next((list(r.parameters) for r in ok if not r.point.not_applicable), [])
    found = (k for r in ok for k in (*r.parameters, *(key for key, _ in r.point.not_applicable)))
    return list(dict.fromkeys([*whole, *found]))


#: the column of a sweep's table naming, per row, the swept keys that do not apply to its variant
NOT_APPLICABLE = "not_applicable"


def not_applicable_text(point) -> str:
    """What a row's NOT_APPLICABLE cell says: 'spring.stiffness (the variant removes spring)', '' if none."""
    return "; ".join(f"{key} (the variant removes {section})" for key, section in point.not_applicable)


def not_applicable_notes(points) -> list[str]:
    """One line per variant with swept keys that do not apply to it, for the sweep's printed output."""
    seen = dict.fromkeys((p.variant, key, section) for p in points for key, section in p.not_applicable)
    return [f"{variant}: {removed_message(key, section)}; it runs without it, its rows leave {key} empty "
            f"and say so in {NOT_APPLICABLE}" for variant, key, section in seen]


def sweep_rows(results: list[PointResult]) -> tuple[list[str], list[dict]]:
    """The table's columns and one row per point and variant, in grid order, its `status` "ok" or
    "failed" (a failed point's row: its parameters, as SI values where they read as quantities, no
    metrics, and its `reason`, a column present when any point failed: a table with holes says where
    they are). A swept key that does not apply to a row's variant is None there (an empty CSV cell, a
    Parquet null: never the grid value it did not take), and the NOT_APPLICABLE column, present when any
    row has one, names it. Every row holds every column."""
    ok = [r for r in results if r.error is None]
    metrics = list(dict.fromkeys(k for r in ok for k in r.metrics))
    params = swept_parameters(results) or list(dict.fromkeys(k for r in results for k, _ in r.point.overrides))
    marked = [NOT_APPLICABLE] if any(r.point.not_applicable for r in results) else []
    failed = any(r.error is not None for r in results)
    columns = ["variant", *params, *marked, *metrics, "status", *(["reason"] if failed else [])]
    rows = []
    for r in results:
        if r.error is None:
            row = {"variant": r.point.variant, **r.parameters, **r.metrics, "status": "ok", "reason": ""}
        else:
            skipped = {key for key, _ in r.point.not_applicable}
            row = {"variant": r.point.variant, **{k: _si(v) for k, v in r.point.overrides if k not in skipped},
                   "status": "failed", "reason": " ".join(r.error.split())}
        if marked:
            row[NOT_APPLICABLE] = not_applicable_text(r.point)
        rows.append({c: row.get(c) for c in columns})
    return columns, rows


def _si(value) -> float | None:
    """A grid value (a number, SI, or a quantity string) in SI base units; None when it does not read."""
    from ..units import parse_quantity
    try:
        quantity = parse_quantity(value, "a grid value")
    except Exception:
        return None
    if isinstance(quantity, float):
        return quantity
    try:
        return float(quantity.to_base_units().magnitude)
    except Exception:
        return None


#: the files of a sweep, its table (the record) first
SWEEP_FILES = ("sweep.csv", "sweep.png", "sweep.parquet")


def write_sweep(out_dir: Path, results: list[PointResult], plot_metrics: list[str]) -> list[Path]:
    """Write the table (sweep_rows: every metric per point and variant, failed points marked) and the plot
    of the points that ran; returns the files. They appear together (staged_files): an interrupted or
    failed write leaves an earlier sweep in the folder whole, and none of its files beside the new ones."""
    out_dir = Path(out_dir)
    columns, rows = sweep_rows(results)
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n", extrasaction="ignore")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (f"{v:.10g}" if isinstance(v, float) else v) for k, v in row.items()})
    written = ["sweep.csv"]
    with staged_files(out_dir, SWEEP_FILES) as stage:
        atomic_write_text(stage / "sweep.csv", buf.getvalue())
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            pass
        else:
            pq.write_table(pa.Table.from_pylist([{c: row.get(c) for c in columns} for row in rows]),
                           stage / "sweep.parquet")
            written.append("sweep.parquet")
        ran = [row for row in rows if row["status"] == "ok"]
        if ran:
            plot_sweep(stage / "sweep.png", swept_parameters(results), ran, plot_metrics)
            written.append("sweep.png")
    return [out_dir / name for name in written]


def plot_sweep(path: Path, params: list[str], rows: list[dict], metrics: list[str]) -> Path:
    """Metric vs the first swept parameter, one line per variant (and per value of a second parameter).
    A variant a swept key does not apply to (None in its rows) is drawn dashed and its label says so: level
    across the x range when the key is the first parameter (its run does not depend on it)."""
    pyplot = plt()
    x_key, group_key = params[0], (params[1] if len(params) > 1 else None)
    metrics = [m for m in metrics if m in rows[0]] or ["torque_rms"]
    fig, axes = pyplot.subplots(len(metrics), 1, figsize=(7, 2.8 * len(metrics)), sharex=True, squeeze=False)
    groups: dict[tuple, list[dict]] = {}
    for row in rows:
        groups.setdefault((row["variant"], row.get(group_key) if group_key else None), []).append(row)
    xs = [r[x_key] for r in rows if r[x_key] is not None]
    span = (min(xs), max(xs)) if xs else (0.0, 1.0)
    for ax, metric in zip(axes[:, 0], metrics):
        for (variant, g), grp in groups.items():
            grp = sorted((r for r in grp if r.get(metric) is not None),
                         key=lambda r: r[x_key] if r[x_key] is not None else 0.0)
            if not grp:
                continue
            inert = [key for key, value in ((x_key, grp[0][x_key]), (group_key, g)) if key and value is None]
            label = variant if group_key is None or g is None else f"{variant}, {group_key} = {g:.4g}"
            label += f" ({' and '.join(inert)} does not apply)" if inert else ""
            x, y = ((list(span), [grp[0][metric]] * 2) if grp[0][x_key] is None
                    else ([r[x_key] for r in grp], [r[metric] for r in grp]))
            ax.plot(x, y, marker="" if grp[0][x_key] is None else ".", label=label,
                    color=VARIANT_COLOURS.get(variant) if group_key is None else None,
                    linestyle="--" if inert else "-")
        ax.set_ylabel(f"{metric} [{unit_of(metric)}]")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel(f"{x_key} [{PARAMETER_UNITS.get(x_key.rsplit('.', 1)[-1], 'SI')}]")
    save(fig, path, dpi=120)
    return path


PARAMETER_UNITS = {"speed": "rad/s", "stiffness": "N/m", "mass": "kg", "length": "m", "damping": "N*s/m",
                   "inertia": "kg*m^2", "com": "m", "preload": "N", "acceleration": "rad/s^2"}


def unit_of(metric: str) -> str:
    if metric.startswith(("torque", "shaking_moment")):
        return "N*m"
    if metric.startswith(("joint", "shaking_force")):
        return "N"
    if metric.startswith("power"):
        return "W"
    if metric.startswith("work"):
        return "J"
    if metric.startswith("speed"):
        return "rad/s"
    return "SI"


def write_tune(out_dir: Path, scenario: str, results: dict[str, dict]) -> Path:
    path = Path(out_dir) / "tune.json"
    atomic_write_text(path, json.dumps({"scenario": scenario, "variants": results}, indent=2) + "\n")
    return path
