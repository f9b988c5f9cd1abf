"""The design report of `cosim design`: design.json (the record, SI), design.html (the spring's data
sheet, every check with its number and limit, the savings, the steps) and its plots."""

from __future__ import annotations

import html
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from ..plotting import VARIANT_COLOURS, plt, save
from ..results.files import staged_files

FILES = ("design.json", "design.html", "design-torque.png", "design-window.png", "design-spring-force.png")


def plain(value: Any) -> Any:
    """The record in JSON types (numpy scalars and arrays to floats and lists, NaN to None)."""
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, np.ndarray):
        return [plain(v) for v in value.tolist()]
    if isinstance(value, (np.bool_, bool)):
        return bool(value)
    if isinstance(value, (np.integer, int)):
        return int(value)
    if isinstance(value, (np.floating, float)):
        return None if not math.isfinite(float(value)) else float(value)
    return value


def design_rows(record: dict) -> list:
    """The published-vs-design rows: the scenario's published values with `computed_by: design` against
    the quantities the design computed (cosim.analysis.design.computed_quantities)."""
    from ..scenario.loader import load_scenario
    from .published import scenario_rows
    scenario = load_scenario(record["file"])
    return scenario_rows(scenario, {}, "design", record.get("computed") or {})


def write_design(out: Path, record: dict) -> tuple[Path, list]:
    """Write the plots, design.html and design.json, all together: into a staging folder first, then
    moved into `out` (design.json last; a file of an earlier design that this one does not write is
    removed). Returns the HTML's path and the published-vs-design rows (recorded in design.json)."""
    from .published import row_record
    rows = design_rows(record)
    record = plain(record)
    record["published_rows"] = [row_record(r) for r in rows]
    series = record.pop("series", None)
    with staged_files(out, FILES) as stage:
        plots = []
        if series:
            plots.append(_torque_plot(stage / "design-torque.png", series))
            plots.append(_spring_plot(stage / "design-spring-force.png", series))
        window = record.get("steps", {}).get("window")
        if window:
            plots.append(_window_plot(stage / "design-window.png", window))
        (stage / "design.html").write_text(_html(record, plots, rows), encoding="utf-8")
        (stage / "design.json").write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    return out / "design.html", rows


# ------------------------------------------------------------------ plots
def _torque_plot(path: Path, s: dict) -> str:
    fig, ax = plt().subplots(figsize=(7, 3.6))
    angle = np.degrees(s["crank_angle"])
    ax.plot(angle, s["torque_conventional"], color=VARIANT_COLOURS["conventional"], label="without spring")
    ax.plot(angle, s["torque_resonance"], color=VARIANT_COLOURS["resonance"], label="designed spring")
    ax.set_xlabel("crank angle [deg]")
    ax.set_ylabel("input torque [N m]")
    ax.grid(alpha=0.3)
    ax.legend()
    return save(fig, path)


def _spring_plot(path: Path, s: dict) -> str:
    fig, ax = plt().subplots(figsize=(7, 3.2))
    ax.plot(np.degrees(s["crank_angle"]), s["spring_force"], color=VARIANT_COLOURS["resonance"])
    ax.axhline(0.0, color="black", lw=0.8)
    ax.set_xlabel("crank angle [deg]")
    ax.set_ylabel("spring force on the slider, +x [N]")
    ax.grid(alpha=0.3)
    return save(fig, path)


def _window_plot(path: Path, w: dict) -> str:
    ratio = np.array([[np.nan if v is None else v for v in row] for row in w["torque_rms"]["ratio"]], dtype=float)
    speeds, stiffness = np.array(w["speed"]), np.array(w["stiffness"]) / 1e3
    fig, ax = plt().subplots(figsize=(7, 4.2))
    if len(speeds) > 1 and len(stiffness) > 1:
        mesh = ax.pcolormesh(speeds, stiffness, ratio, shading="nearest", cmap="RdBu_r", vmin=0.0, vmax=2.0)
        fig.colorbar(mesh, ax=ax, label="torque RMS: with spring / without")
        if np.nanmin(ratio) < 1.0 < np.nanmax(ratio):
            ax.contour(speeds, stiffness, ratio, levels=[1.0], colors="black", linewidths=1.2)
    else:
        ax.plot(speeds if len(speeds) > 1 else stiffness, ratio.ravel(), "o-")
    ax.plot([w["target_speed"]], [w["designed_stiffness"] / 1e3], "k*", ms=12, label="design")
    ax.set_xlabel("crank speed [rad/s]")
    ax.set_ylabel("spring stiffness [kN/m]")
    ax.set_title("operating window (black line: break-even with the machine without spring)", fontsize=9)
    ax.legend(loc="upper left")
    return save(fig, path)


# ------------------------------------------------------------------ page
def _f(x: Any, scale: float = 1.0, digits: int = 4) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return f"{x * scale:.{digits}g}"
    return html.escape(str(x))


def _table(rows: list[list[str]], head: list[str]) -> str:
    h = "".join(f"<th>{html.escape(c)}</th>" for c in head)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><tr>{h}</tr>{body}</table>"


def _sheet(side: str, entry: dict) -> str:
    d = entry["design"]
    rows = [["material", _f(d["material"])], ["wire diameter d", f"{_f(d['d'], 1e3)} mm"],
            ["mean coil diameter D", f"{_f(d['D'], 1e3)} mm"], ["outer / inner diameter",
                                                                f"{_f(d['outer_diameter'], 1e3)} / {_f(d['inner_diameter'], 1e3)} mm"],
            ["active coils n", _f(d["n"])], ["total coils n_t", _f(d["total_coils"])], ["ends", _f(d["ends"])],
            ["free length L0", f"{_f(d['free_length'], 1e3)} mm"],
            ["length at mid-stroke (as installed, slider at rest)", f"{_f(d['length_mid_stroke'], 1e3)} mm"],
            ["length at the least force L1", f"{_f(d['length_installed'], 1e3)} mm"],
            ["loaded length L2 = Ln (largest force)", f"{_f(d['length_loaded'], 1e3)} mm"],
            ["solid length Lc", f"{_f(d['solid_length'], 1e3)} mm"],
            ["rate R", f"{_f(d['rate'], 1e-3)} N/mm +- {_f(entry['rate_tolerance'] * 100, 1, 3)} % "
                       f"(EN 15800 grade {entry['tolerance_grade']})"],
            ["forces F1 / F2", f"{_f(d['force_installed'])} / {_f(d['force_loaded'])} N"],
            ["spring index w", _f(d["index"])], ["stress factor k", _f(d["stress_factor"])],
            ["mass (a third moves with the slider)", f"{_f(d['mass'] * 1e3)} g"],
            ["first natural frequency", f"{_f(d['surge_frequency'])} Hz"], ["springs on this side", _f(entry["count"])]]
    checks = [[html.escape(c["name"]), f"{_f(c['value'])} {html.escape(c['unit'])}", f"{_f(c['limit'])} {html.escape(c['unit'])}",
               "<b class=ok>pass</b>" if c["passed"] else "<b class=bad>fail</b>", html.escape(c["rule"])] for c in d["checks"]]
    near = [[f"d {_f(n['d'], 1e3)} mm, D {_f(n['D'], 1e3)} mm, n {_f(n['n'])}", f"{_f(n['mass'] * 1e3)} g",
             "<br>".join(html.escape(x) for x in n["failures"])] for n in entry["nearest_failing"]]
    return (f"<h3>Spring {html.escape(side)}: data sheet</h3>" + _table(rows, ["", ""]) +
            "<h4>Checks (EN 13906-1)</h4>" + _table(checks, ["check", "value", "limit", "", "rule"]) +
            "<h4>Lighter springs that fail</h4>" + (_table(near, ["spring", "mass", "why"]) if near else "<p>none lighter</p>"))


def _html(r: dict, plots: list[str], published: list) -> str:
    from .published import counts, html_table
    s = r.get("steps", {})
    parts = [f"<h1>Design: {html.escape(r['scenario'])} [{html.escape(r['variant'])}]</h1>",
             f"<p class={'ok' if r.get('status') == 'designed' else 'bad'}><b>{html.escape(r.get('status', ''))}</b>: "
             f"{html.escape(r.get('message', ''))}</p>"]
    if "verify" in s:
        rows = [[html.escape(k), _f(v["conventional"]), _f(v["resonance"]),
                 "-" if v["reduction"] is None else f"{v['reduction'] * 100:.1f} %"] for k, v in s["verify"].items()]
        parts.append("<h2>Savings at the target speed</h2>" + _table(rows, ["metric (SI)", "without spring", "with the designed spring", "reduction"]))
    if "spring" in s:
        for side, entry in s["spring"]["sides"].items():
            if entry["design"] is not None:
                parts.append(_sheet(side, entry))
            else:
                near = [[f"d {_f(n['d'], 1e3)} mm, D {_f(n['D'], 1e3)} mm, n {_f(n['n'])}",
                         "<br>".join(html.escape(x) for x in n["failures"])] for n in entry["nearest_failing"]]
                parts.append(f"<h3>Spring {html.escape(side)}: none passes</h3>" + _table(near, ["lightest candidates", "why"]))
    steps = [("1. External load", s.get("load")), ("2. Target speed", s.get("speed")), ("3. Reciprocating mass", s.get("mass")),
             ("4. Stiffness", {k: v for k, v in (s.get("stiffness") or {}).items() if k != "iterations"}),
             ("5. Preload and travel", s.get("preload")), ("5. Spring forces and arrangement", s.get("forces"))]
    for title, data in steps:
        if data:
            parts.append(f"<h2>{html.escape(title)}</h2>" + _table([[html.escape(k), _f(v) if not isinstance(v, list) else
                                                                      html.escape(", ".join(_f(x) for x in v))]
                                                                     for k, v in data.items()], ["", "SI"]))
    if "bodies" in s:
        rows = []
        for body, e in s["bodies"].items():
            for q in ("axial_stress_peak", "bending_stress_peak", "combined_stress_peak", "strain_energy_peak", "strain_energy_mean"):
                scale = 1e-6 if q.endswith("stress_peak") else 1.0  # stresses in MPa
                rows.append([html.escape(body), html.escape(q), _f(e["conventional"][q], scale), _f(e["resonance"][q], scale)])
        parts.append("<h2>6. Body stresses (Euler-Bernoulli beams, not ADAMS' modal flexible bodies)</h2>" +
                     _table(rows, ["body", "quantity (stresses MPa, energies J)", "without spring", "with spring"]))
    if "tolerances" in s:
        t = s["tolerances"]
        rows = [[html.escape(m), _f(b["min"]), _f(b["max"])] for m, b in t["band"].items()]
        spans = ", ".join(f"{k} +-{v * 100:.3g} %" for k, v in t["relative_spans"].items())
        parts.append(f"<h2>6. Tolerances ({html.escape(t['method'])}, {t['samples']} points: {html.escape(spans)})</h2>" +
                     _table(rows, ["metric", "lowest", "highest"]))
    if "window" in s:
        w = s["window"]["torque_rms"]
        best = w.get("best") or {}
        parts.append(f"<h2>6. Operating window</h2><p>the spring lowers the torque RMS at "
                     f"{_f((w.get('beats_conventional_fraction') or 0) * 100, 1, 3)} % of the map's points; the best ratio "
                     f"{_f(best.get('ratio'))} at {_f(best.get('speed'))} rad/s with {_f(best.get('stiffness'))} N/m</p>")
    if published:
        tally = ", ".join(f"{n} {v}" for v, n in counts(published).items())
        parts.append(f"<h2>Published vs this design</h2><p>{len(published)} published values: {html.escape(tally)}</p>"
                     + html_table(published))
    parts += [f'<p><img src="{html.escape(p)}" alt="{html.escape(p)}"></p>' for p in plots]
    from .pages import STYLE
    style = STYLE + "td,th{text-align:left}.ok{color:#070}.bad{color:#b00}"  # the report's style, within the page width
    return (f"<!doctype html><html><head><meta charset=utf-8><title>design {html.escape(r['scenario'])}</title>"
            f"<style>{style}</style></head><body>{''.join(parts)}</body></html>\n")
