"""The plot a verdict row links to: a run's quantity over the last revolution, every variant's curve,
with the published values of its rows drawn on it beside the simulated ones.

A run metric is named `<quantity>_<statistic>` (results.metrics): `torque_peak`, `joint_A_x_rms`,
`rod_force_ptp`. The quantity is a time-series column (`torque`, `rod_force`, `joint_A_x`), the
magnitude of an `_x`/`_y` pair (`joint_A`), the crank speed (`speed_*`) or the sum of the FMUs'
`.P_el` columns (`electrical_power_*`). A published value is drawn at the level it states on that
curve: a maximum, minimum, mean or RMS at its value, a peak (largest |x|) on the side of the curve's
own extreme, a peak-to-peak swing from the curve's minimum; each statistic has its line style. A
curve that is zero up to round-off (below `published.noise_floor` of its scale) is drawn as 0, never
as a wiggle.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..plotting import colour, plt, save
from ..results.files import safe_file_name
from ..results.metrics import metric_unit, split_metric
from .published import Row, noise_floor, shown

#: resolution of these figures: a reproduce writes about 70 of them, its whole output is held under 100 MB
FIGURE_DPI = 90
#: how a published statistic's level is drawn (the legend names each line too)
LINE_STYLES = {"peak": "--", "max": "--", "min": "-.", "ptp": (0, (6, 2, 1, 2, 1, 2)), "rms": ":", "mean": (0, (1, 3))}


@dataclass(frozen=True)
class Quantity:
    """A plotted quantity: its name, the time-series columns it is made of and how (one column, the
    magnitude of an x/y pair, or their sum)."""
    name: str
    columns: tuple[str, ...]
    combine: str  # "one", "magnitude" or "sum"

    def values(self, series: dict[str, np.ndarray]) -> np.ndarray:
        parts = [np.asarray(series[c], dtype=float) for c in self.columns]
        if self.combine == "magnitude":
            return np.hypot(parts[0], parts[1])
        return np.sum(parts, axis=0) if self.combine == "sum" else parts[0]


def quantity_of(metric: str, header: list[str]) -> Quantity | None:
    """The quantity a run metric is a statistic of, from the columns the run recorded (None: not recorded)."""
    split = split_metric(metric)
    if split is None:
        return None
    base = split[0]
    if base in header:
        return Quantity(base, (base,), "one")
    if f"{base}_x" in header and f"{base}_y" in header:
        return Quantity(base, (f"{base}_x", f"{base}_y"), "magnitude")
    if base == "speed" and "crank_speed" in header:
        return Quantity(base, ("crank_speed",), "one")
    power = tuple(c for c in header if c.endswith(".P_el"))
    if base == "electrical_power" and power:
        return Quantity(base, power, "sum")
    return None


def published_level(statistic: str, published: float, curve: np.ndarray) -> float:
    """Where a published statistic sits on the axis of its curve."""
    if statistic == "peak" and len(curve) and curve[np.argmax(np.abs(curve))] < 0:
        return -published
    if statistic == "ptp":
        return float(np.min(curve)) + published if len(curve) else published
    return published


#: the most variants one figure has a panel for; a quantity with rows of more variants gets several figures
MAX_PANELS = 12


def figure_name(scenario: str, quantity: str, part: int = 0) -> str:
    """A scenario's figure of one quantity: its file stem, and (prefixed 'plot-') its HTML id; `part` counts
    the figures of a quantity with rows of more than MAX_PANELS variants."""
    return f"{safe_file_name(scenario)}-{safe_file_name(quantity)}" + (f"-{part + 1}" if part else "")


def anchor(scenario: str, quantity: str, part: int = 0) -> str:
    """The HTML id of a scenario's figure of one quantity (its `part`-th, see MAX_PANELS)."""
    return f"plot-{figure_name(scenario, quantity, part)}"


def parts(rows: list[Row]) -> list[list[Row]]:
    """The rows of one quantity split by variant into figures of at most MAX_PANELS panels ([[]]: no rows)."""
    variants = list(dict.fromkeys(r.variant for r in rows))
    chunks = [set(variants[i:i + MAX_PANELS]) for i in range(0, len(variants), MAX_PANELS)]
    return [[r for r in rows if r.variant in chunk] for chunk in chunks] or [[]]


def _curve_label(variant: str, curve: np.ndarray, floor: float, unit: str) -> tuple[np.ndarray, str]:
    """A variant's curve as drawn: the 0 it is when it is round-off below the noise floor."""
    if np.max(np.abs(curve), initial=0.0) <= floor:
        return np.zeros_like(curve), f"{variant}: 0 (below the {floor:.0e} {unit} noise floor)"
    return curve, variant


def quantity_figure(scenario: str, quantity: Quantity, series: dict[str, dict[str, np.ndarray]],
                    rows: list[Row], out, part: int = 0) -> str:
    """Write <scenario>-<quantity>[-part].png and return its file name: every variant's curve over the last
    revolution in one panel, or, where rows are published on the quantity, one panel per variant with
    them (at most MAX_PANELS: `parts`): its curve and each row's published value as a line (LINE_STYLES),
    the simulated one in the legend."""
    unit = metric_unit(f"{quantity.name}_peak")
    curves = {v: quantity.values(s) for v, s in series.items() if all(c in s for c in quantity.columns)}
    scale = max([float(np.max(np.abs(c), initial=0.0)) for c in curves.values()]
                + [abs(r.published) for r in rows], default=0.0)
    colours = {v: colour(v, i) for i, v in enumerate(curves)}
    panels = list(dict.fromkeys(r.variant for r in rows))[:MAX_PANELS] or [None]
    ncols = min(3, len(panels))
    nrows = -(-len(panels) // ncols)
    pyplot = plt()
    fig, axes = pyplot.subplots(nrows, ncols, figsize=(7 if ncols == 1 else 4.6 * ncols, 3.4 * nrows),
                                sharey=True, squeeze=False)
    for ax, panel in zip(axes.flat, panels):
        for variant, curve in curves.items():
            if panel in (None, variant):
                angle = np.degrees(series[variant]["crank_angle"] - series[variant]["crank_angle"][0])
                drawn, label = _curve_label(variant, curve, noise_floor(scale), unit)
                ax.plot(angle, drawn, color=colours[variant], lw=1.0, label=label)
        for r in (r for r in rows if r.variant == panel):
            statistic = split_metric(r.metric)[1]
            level = published_level(statistic, r.published, curves.get(r.variant, np.zeros(0)))
            simulated = "-" if r.simulated is None else shown(r.simulated, max(abs(r.published), scale), "{:.4g}")
            ax.axhline(level, color=colours.get(r.variant, "black"), lw=0.9, ls=LINE_STYLES[statistic],
                       label=f"{r.metric}: published {r.published:.4g}, cosim {simulated}"
                             + (" (from the curve's minimum)" if statistic == "ptp" else ""))
        ax.set(xlabel="crank angle over the last revolution [deg]", title=panel or f"{scenario}: {quantity.name}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=6)
    for ax in axes[:, 0]:
        ax.set_ylabel(f"{quantity.name} [{unit or '-'}]")
    for ax in list(axes.flat)[len(panels):]:
        ax.set_visible(False)
    if rows:
        fig.suptitle(f"{scenario}: {quantity.name}; published values as lines (peak/max dashed, min dash-dot, RMS dotted)", fontsize=10)
    # fixed margins (a tight layout measures every panel's text first: a third of the figure's time)
    height = 3.4 * nrows
    fig.subplots_adjust(left=0.9 / fig.get_figwidth(), right=0.98, bottom=0.55 / height,
                        top=1 - (0.6 if rows else 0.35) / height, wspace=0.08, hspace=0.45)
    return save(fig, out / f"{figure_name(scenario, quantity.name, part)}.png", dpi=FIGURE_DPI, tight=False)
