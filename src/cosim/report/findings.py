"""The findings at the top of index.html, per chapter of the dissertation: its verdict counts and
scoreboard, its key figures, what the spring saves and where the resonance lies (cosim's value beside
the dissertation's, with the verdict), what the studies found, and which values cosim does not
reproduce, with the reason. Every number is a row's (published.Row: the published value and the one
cosim computed from its runs); nothing published is shown as if simulated.
"""

from __future__ import annotations

import html
import re
from dataclasses import dataclass
from pathlib import Path

from ..plotting import colour
from ..results.metrics import metric_unit
from .published import RPM, VERDICTS, Row, display_unit, distinct, shown_in

#: the dissertation's chapters as the findings name them
CHAPTERS = {2: "Chapter 2: the mechanisms, their model and its optimisation",
            3: "Chapter 3: balancing by mechanical resonance, simulated",
            4: "Chapter 4: the two prototypes, measured",
            5: "Chapter 5: applications, a compressor (5.1) and a punch press (5.2)"}
#: the chapter each study's findings belong to
STUDY_CHAPTERS = {"chapter2": 2, "multi_slider": 3, "chapter4": 4, "compressor": 5, "punch_press": 5}
#: per chapter, its key figures: (a file of the report folder, or a scenario whose input torque over the last
#: revolution is drawn, every variant in one panel: "torque:<scenario>"), and the caption
KEY_FIGURES = {
    2: [("torque:table-2.2-slider-crank", "Table 2.2, slider-crank: input torque over a revolution under each gravity")],
    3: [("torque:table-3.1-slider-crank", "Table 3.1, slider-crank: input torque over a revolution, conventional "
         "against resonance"),
        ("design/table-3.1-slider-crank/design-window.png", "Savings map (cosim design, Fig. 4.13): torque RMS with "
         "spring / without, over speed and stiffness")],
    4: [("chapter4/chapter4.png", "Chapter 4: measured against cosim (fitted in blue, predicted in orange)")],
    5: [("compressor/fig-5.4-5.6.png", "Compressor, Figs. 5.4-5.6: torque and power over speed, conventional against "
         "resonance"),
        ("torque:table-5.5-5.6-constant-speed", "Punch press, Tables 5.5-5.6: input torque over a revolution"),
        ("design/compressor-section-5.1/design-window.png", "Compressor savings map (cosim design): torque RMS with "
         "spring / without, over speed and stiffness"),
        ("design/punch-press-section-5.2/design-window.png", "Punch press savings map (cosim design)")],
}
#: the statistics of the input torque a saving is shown for, then the other quantities a spring lowers
SAVING_METRICS = ("torque_peak", "torque_rms", "electrical_power_per_phase_mean", "electrical_power_per_phase_rms",
                  "power_peak", "rod_force_ptp", "work_positive_per_cycle")
#: a study quantity that is a saving itself (a fraction: 1 - with spring / without)
SAVING_ENDINGS = ("_reduction", "_saving")
#: at most this many groups of values not reproduced are listed per chapter (the largest first)
MAX_CAUSES = 8
#: ... and this many resonance speeds
MAX_SPEEDS = 8


def chapter_of(item: str) -> int | None:
    """The chapter of a dissertation item ('Table 3.4' -> 3, 'Figs. 5.4-5.6' -> 5); None without a number."""
    m = re.search(r"\b(\d+)\.\d", item)
    return int(m.group(1)) if m else None


def _role(variant: str) -> str | None:
    for role in ("conventional", "resonance", "spring"):
        if variant == role or variant.startswith(f"{role}-") or variant.endswith(f"-{role}") or f"-{role}-" in variant:
            return role
    return None


def partner(variant: str, variants: set[str]) -> str | None:
    """The conventional setup a resonance (or spring) variant is compared with: the same name with
    'conventional' for its role word (a-resonance -> a-conventional), else 'conventional'."""
    role = _role(variant)
    if role not in ("resonance", "spring"):
        return None
    same = re.sub(rf"(^|-){role}($|-)", r"\1conventional\2", variant, count=1)
    return same if same in variants else "conventional" if "conventional" in variants else None


@dataclass(frozen=True)
class Saving:
    """What the spring saves of one quantity in one setup: the conventional and the resonance rows."""

    item: str
    conventional: Row
    resonance: Row

    def fraction(self, published: bool) -> float | None:
        c = self.conventional.published if published else self.conventional.simulated
        r = self.resonance.published if published else self.resonance.simulated
        return None if c is None or r is None or c == 0 else 1 - r / c


def savings(rows: list[Row], item_of) -> list[Saving]:
    """Every pair of a resonance row and the conventional one of the same source and metric."""
    by_key = {(r.source, r.where, r.variant, r.metric): r for r in rows}
    variants: dict[str, set[str]] = {}
    for r in rows:
        variants.setdefault(r.source, set()).add(r.variant)
    out = []
    for r in rows:
        if r.metric not in SAVING_METRICS:
            continue
        other = partner(r.variant, variants[r.source])
        base = next((b for (s, _, v, m), b in by_key.items() if s == r.source and v == other and m == r.metric), None)
        if base is not None:
            out.append(Saving(item_of(r), base, r))
    return out


def _badge(verdict: str) -> str:
    return f'<span class="badge {verdict.replace(" ", "-")}" title="{verdict}">{html.escape(verdict)}</span>'


def _value(x: float | None, unit: str) -> str:
    return "-" if x is None else html.escape(shown_in(x, unit, abs(x), "{:.4g}"))


def _percent(x: float | None) -> str:
    return "-" if x is None else f"{-100 * x:+.0f} %"


def _saving_cells(group: list[Saving], published: bool) -> str:
    parts = []
    for s in group:
        unit = s.resonance.unit or metric_unit(s.resonance.metric)
        shown_unit = display_unit(unit)[0]
        c = s.conventional.published if published else s.conventional.simulated
        r = s.resonance.published if published else s.resonance.simulated
        statistic = s.resonance.metric.replace("torque_", "")
        parts.append(f"{html.escape(statistic)} {_value(c, unit)} &rarr; {_value(r, unit)} {html.escape(shown_unit)} "
                     f"(<b>{_percent(s.fraction(published))}</b>)")
    return "<br>".join(parts)


def savings_table(rows: list[Row], item_of, links: dict[str, str]) -> str:
    """What the spring saves, one line per setup: cosim's conventional -> resonance values and the saving
    beside the dissertation's, with the rows' verdicts; and the savings a study computes itself."""
    pairs = savings(rows, item_of)
    groups: dict[tuple, list[Saving]] = {}
    for s in pairs:
        groups.setdefault((s.item, s.resonance.source, s.conventional.variant, s.resonance.variant), []).append(s)
    body = []
    for (item, source, conv, res), group in groups.items():
        torque = [s for s in group if s.resonance.metric.startswith("torque_")] or group[:2]
        verdicts = [v for s in torque for v in (s.conventional.verdict, s.resonance.verdict)]
        setup = f"{html.escape(item)}: {html.escape(source)}, {html.escape(res)} vs {html.escape(conv)}"
        target = links.get(source) or f"#{source}"
        body.append(f'<tr><td><a href="{html.escape(target)}">{setup}</a></td><td>{_saving_cells(torque, False)}</td>'
                    f"<td>{_saving_cells(torque, True)}</td><td>{' '.join(map(_badge, dict.fromkeys(verdicts)))}</td></tr>")
    for r in rows:
        if r.metric.endswith(SAVING_ENDINGS):
            body.append(f"<tr><td>{html.escape(item_of(r))}: {html.escape(r.source)}, {html.escape(r.variant)}</td>"
                        f"<td>{html.escape(r.metric)}: <b>{_frac(r.simulated)}</b></td><td>{_frac(r.published)}</td>"
                        f"<td>{_badge(r.verdict)}</td></tr>")
    if not body:
        return ""
    return ("<table class=\"headline\"><tr><th>what the spring saves (setup)</th><th>cosim: without &rarr; with spring "
            "(saving)</th><th>dissertation</th><th>verdicts</th></tr>" + "".join(body) + "</table>")


def _frac(x: float | None) -> str:
    return "-" if x is None else f"{100 * x:.0f} %"


def _is_speed(r: Row) -> bool:
    unit = r.unit or metric_unit(r.metric)
    return unit == "rad/s" and bool(re.search(r"reson|natural|narrow|optimum", r.metric))


def speeds_table(rows: list[Row], item_of) -> str:
    """Where the resonance lies: every resonance speed a row publishes, cosim's beside the dissertation's
    (rad/s and rpm), at most MAX_SPEEDS (then how many more the tables below hold)."""
    speeds = [r for r in distinct(rows) if _is_speed(r)]
    if not speeds:
        return ""
    body = [f"<tr><td>{html.escape(item_of(r))}: {html.escape(r.source)}, {html.escape(r.variant)}</td>"
            f"<td>{html.escape(r.metric)}</td><td><b>{speed(r.simulated)}</b></td>"
            f"<td>{speed(r.published)}</td><td>{_badge(r.verdict)}</td></tr>" for r in speeds[:MAX_SPEEDS]]
    more = (f"<p class=\"reading\">{len(speeds) - MAX_SPEEDS} more resonance speeds in the tables below.</p>"
            if len(speeds) > MAX_SPEEDS else "")
    return ("<table class=\"headline\"><tr><th>resonance speed (setup)</th><th>quantity</th><th>cosim</th>"
            "<th>dissertation</th><th>verdict</th></tr>" + "".join(body) + "</table>" + more)


def _short(text: str, limit: int = 220) -> str:
    return text if len(text) <= limit else text[:limit].rsplit(" ", 1)[0] + " ..."


def not_reproduced(rows: list[Row], item_of, anchor_of) -> str:
    """The values cosim does not reproduce, grouped by table and reason, the largest groups first (at most
    MAX_CAUSES; the rest counted): 'Table 3.4: 4 deviate: <cause>'."""
    groups: dict[tuple[str, str, str], list[Row]] = {}
    for r in distinct(rows):
        if r.verdict in ("deviates", "not reproducible"):
            groups.setdefault((item_of(r), r.verdict, r.explanation), []).append(r)
    if not groups:
        return "<p>cosim reproduces (or fits) every published value of this chapter.</p>"
    ordered = sorted(groups.items(), key=lambda kv: -len(kv[1]))
    items = [f'<li><a href="#{html.escape(anchor_of(group[0]))}">{html.escape(item)}</a>: {len(group)} '
             f"{_badge(verdict)}: {html.escape(_short(cause))}</li>"
             for (item, verdict, cause), group in ordered[:MAX_CAUSES]]
    rest = ordered[MAX_CAUSES:]
    if rest:
        items.append(f"<li>{sum(len(g) for _, g in rest)} more values in {len(rest)} more groups: the tables below.</li>")
    return "<ul class=\"causes\">" + "".join(items) + "</ul>"


def key_figures(chapter: int, out: Path, torque_figure) -> str:
    """The chapter's key figures that exist in the report folder (KEY_FIGURES), side by side."""
    figures = []
    for target, caption in KEY_FIGURES.get(chapter, []):
        src = torque_figure(target.removeprefix("torque:")) if target.startswith("torque:") else target
        if src and (out / src).is_file():
            figures.append(f'<figure><a href="{html.escape(src)}"><img src="{html.escape(src)}" alt="{html.escape(caption)}">'
                           f"</a><figcaption>{html.escape(caption)}</figcaption></figure>")
    return f'<div class="figures">{"".join(figures)}</div>' if figures else ""


def torque_overview(name: str, series: dict[str, dict], out: Path) -> str:
    """<name>-key-torque.png: every variant's input torque over the last revolution in one panel, each in
    its colour (plotting.colour); returns the file name."""
    import numpy as np

    from ..plotting import plt, save
    from ..results.files import safe_file_name
    pyplot = plt()
    fig, ax = pyplot.subplots(figsize=(6.4, 3.3))
    for i, (variant, s) in enumerate(series.items()):
        angle = np.degrees(s["crank_angle"] - s["crank_angle"][0])
        ax.plot(angle, s["torque"], color=colour(variant, i), lw=1.2, label=variant)
    ax.set(xlabel="crank angle over the last revolution [deg]", ylabel="input torque [N m]", title=name)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return save(fig, out / f"{safe_file_name(name)}-key-torque.png")


def _saving_line(s: Saving, label) -> str:
    unit = s.resonance.unit or metric_unit(s.resonance.metric)
    shown_unit = display_unit(unit)[0]
    what = s.resonance.metric.replace("_", " ")
    return (f"{html.escape(label(s.resonance))}, {html.escape(what)} saved by the spring: cosim "
            f"{_value(s.conventional.simulated, unit)} &rarr; {_value(s.resonance.simulated, unit)} {html.escape(shown_unit)} "
            f"(<b>{_percent(s.fraction(False))}</b>), dissertation {_value(s.conventional.published, unit)} &rarr; "
            f"{_value(s.resonance.published, unit)} ({_percent(s.fraction(True))}) "
            + " ".join(map(_badge, dict.fromkeys((s.conventional.verdict, s.resonance.verdict)))))


def speed(x: float | None) -> str:
    """A speed as the findings give it: rad/s and rpm."""
    return "-" if x is None else f"{x:.4g} rad/s ({x / RPM:.4g} rpm)"


def _speed_line(r: Row, label) -> str:
    what = "resonance" if r.metric in ("resonance_speed", "resonant_speed") else r.metric.replace("_", " ")
    return (f"{html.escape(label(r))}: {html.escape(what)} at <b>{speed(r.simulated)}</b>, dissertation {speed(r.published)} "
            f"{_badge(r.verdict)}")


def glance_row(chapter: int | None, title: str, rows: list[Row], groups: dict[str, list[Row]], item_of, label,
               said: list[str], thumbnail: str, in_short, anchor) -> str:
    """The chapter's line of the at-a-glance table: its counts, each table's answer in short, its headline
    numbers (the first saving and resonance speeds of its tables: cosim's beside the dissertation's) and
    its studies' findings, the largest reasons for what is not reproduced, and its key figure."""
    from .published import counts as count
    c = count(distinct(rows))
    tally = " ".join(f'<span class="badge {v.replace(" ", "-")}" title="{v}">{c[v]}</span>' for v in VERDICTS if c[v])
    tables = "; ".join(f'<a href="#{html.escape(anchor(g))}">{html.escape(g.split(" (")[0])}</a>: '
                       f"{html.escape(in_short(rs))}" for g, rs in groups.items())
    first_saving: dict[str, Saving] = {}
    for s in savings(rows, item_of):
        if s.resonance.metric.startswith("torque_"):
            first_saving.setdefault(s.item, s)
    numbers = [_saving_line(s, label) for s in list(first_saving.values())[:2]]
    speeds: dict[str, Row] = {}
    for r in distinct(rows):
        if _is_speed(r):
            speeds.setdefault(item_of(r), r)
    numbers += [_speed_line(r, label) for r in list(speeds.values())[:2]]
    numbers += [html.escape(s) for s in said]
    causes: dict[tuple[str, str, str], int] = {}
    for r in distinct(rows):
        if r.verdict in ("deviates", "not reproducible"):
            key = (item_of(r), r.verdict, r.explanation)
            causes[key] = causes.get(key, 0) + 1
    worst = sorted(causes.items(), key=lambda kv: -kv[1])[:3]
    why = "<br>".join(f"{html.escape(item)}: {n} {_badge(verdict)} {html.escape(_short(cause, 90))}"
                      for (item, verdict, cause), n in worst) or "every value reproduced or fitted"
    figure = (f'<a href="#chapter-{chapter or "other"}"><img class="thumb" src="{html.escape(thumbnail)}" alt="key figure"></a>'
              if thumbnail else "")
    return (f'<tr><td><a href="#chapter-{chapter or "other"}"><b>{html.escape(title)}</b></a><br>{tally}</td>'
            f"<td>{tables}</td><td>{'<br>'.join(numbers) or '-'}</td><td>{why}</td><td>{figure}</td></tr>")


def first_figure(chapter: int | None, out: Path, torque_figure) -> str:
    """The first of a chapter's key figures that exists ('' when none)."""
    for target, _ in KEY_FIGURES.get(chapter or 0, []):
        src = torque_figure(target.removeprefix("torque:")) if target.startswith("torque:") else target
        if src and (out / src).is_file():
            return src
    return ""


GLANCE_HEAD = ("<table class=\"glance\"><colgroup><col style=\"width:11%\"><col style=\"width:19%\">"
               "<col style=\"width:35%\"><col style=\"width:22%\"><col style=\"width:13%\"></colgroup>"
               "<tr><th>chapter, values</th><th>reproduced? (by table)</th>"
               "<th>headline numbers: cosim beside the dissertation</th><th>not reproduced, and why (largest groups)</th>"
               "<th>key figure</th></tr>")
