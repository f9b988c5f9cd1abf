"""`cosim report RESULTS_DIR... --out DIR`: a self-contained HTML (and Markdown) report of runs.

index.html opens with the findings (report.findings): a table at a glance, one row per chapter of the
dissertation, then per chapter its scoreboard, key figures, what the spring saves and the resonance speeds
(cosim's value beside the published one, with the verdict) and what is not reproduced, with the cause.
The detail follows folded (<details>): the verdict table of each dissertation table or figure (each reading
stated once, under it), and per results folder (written by `cosim run`) what the scenario reproduces, the
input torque and every quantity with published rows over the last revolution (one colour per variant,
plotting.colour), the main metrics (pressures in bar, speeds in rad/s and rpm) and its published values.
Provenance: git commit, hashes of scenario files and FMUs, package versions, run dates and wall times.
"""

from __future__ import annotations

import csv
import html
import json
import os
import platform
import re
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path

import numpy as np

from ..errors import ResultsError
from ..plotting import colour, plt, save
from ..results.files import atomic_write_text, open_timeseries, read_run, safe_file_name, staged_files
from .energy_plots import saving_sections
from .pages import git_commit
from .published import (VERDICTS, Row, counts, distinct, fit_record, html_table, markdown_table, published_rows,
                        row_key, shown)
from .row_plots import Quantity, anchor, parts, quantity_figure, quantity_of

#: metrics shown in every run's table, when present
MAIN_METRICS = [("torque_peak", "N m"), ("torque_rms", "N m"), ("work_per_cycle", "J"), ("power_positive_mean", "W"),
                ("joint_A_peak", "N"), ("shaking_moment_rms", "N m"), ("speed_min", "rad/s"), ("speed_max", "rad/s"),
                ("electrical_power_mean", "W"), ("cylinder_pressure_max", "Pa"), ("piston_force_peak", "N")]
PACKAGES = ["cosim", "numpy", "scipy", "fmpy", "casadi", "pymoca", "pint", "pydantic", "CoolProp", "matplotlib", "dask"]


#: relative slack on a window's ends when its samples are read back from timeseries.csv (10 significant digits)
CSV_TIME_SLACK = 1e-9


def last_cycle_series(folder: Path, windows: dict[str, dict], columns: list[str]) -> dict[str, dict[str, np.ndarray]]:
    """The given columns (those the run recorded) over each variant's summary window, from timeseries.csv
    (parsed by numpy: variant names are plain names, every other field a number)."""
    import io
    with open_timeseries(folder) as fh:
        header = fh.readline().rstrip("\r\n").split(",")
        body = fh.read()
    names = list(dict.fromkeys(c for c in ["time", *columns] if c in header))
    if not body.strip() or not windows:
        return {}
    data = np.loadtxt(io.StringIO(body), delimiter=",", usecols=[header.index(c) for c in names], ndmin=2)
    variants = np.array([line.split(",", 1)[0] for line in body.splitlines() if line])
    t = data[:, 0]
    out = {}
    for variant, w in windows.items():
        # timeseries.csv keeps 10 significant digits: a window's end sample reads back up to 5e-10 of it away
        slack = CSV_TIME_SLACK * max(1.0, abs(w["end_time"]))
        rows = (variants == variant) & (t >= w["start_time"] - slack) & (t <= w["end_time"] + slack)
        if rows.any():
            out[variant] = {c: data[rows, i] for i, c in enumerate(names)}
    return out


def provenance(runs: list[dict]) -> dict:
    versions = {}
    for p in PACKAGES:
        try:
            versions[p] = metadata.version(p)
        except metadata.PackageNotFoundError:
            versions[p] = "not installed"
    fmus = {}
    for run in runs:
        for v in run["summary"]["variants"].values():
            for name, f in (v.get("fmus") or {}).items():
                fmus[str(f["path"])] = f.get("sha256", "not recorded")
    return {"git_commit": git_commit(), "report_date": datetime.now(timezone.utc).isoformat(timespec="seconds"),
            "python": platform.python_version(), "packages": versions, "fmus": fmus,
            "scenarios": {str(r["summary"].get("scenario_file", "")): r["summary"].get("scenario_sha256", "") for r in runs},
            "runs": {r["summary"]["scenario"]: {"run_at": r["summary"]["provenance"]["run_at"],
                                                "wall_time_s": r["summary"]["provenance"]["wall_time_s"]} for r in runs}}


def _quantity_figures(run: dict, rows: list[Row], out: Path) -> tuple[list[tuple[str, str]], dict[str, str]]:
    """The run's input torque and every quantity its published rows are statistics of, each over the last
    revolution with those rows' published values drawn on it: [(html id, image file)], and each row's link
    (row_key -> '#id'; a row that is not a statistic of a recorded series links to the torque figure)."""
    summary = run["summary"]
    name = summary["scenario"]
    with open_timeseries(run["folder"]) as fh:
        header = next(csv.reader(fh))
    torque = Quantity("torque", ("torque",), "one")
    quantities: dict[str, Quantity] = {"torque": torque}
    on: dict[str, list[Row]] = {"torque": []}
    for r in rows:
        q = None if r.computed_by else quantity_of(r.metric, header)
        if q is not None:
            quantities.setdefault(q.name, q)
            on.setdefault(q.name, []).append(r)
    columns = list(dict.fromkeys(c for q in quantities.values() for c in q.columns))
    windows = {v: d["window"] for v, d in summary["variants"].items()}
    series = last_cycle_series(run["folder"], windows, ["crank_angle", *columns])
    figures, links = [], {row_key(r): f"#{anchor(name, 'torque')}" for r in rows if not r.computed_by}
    for q in quantities.values():
        for part, drawn in enumerate(parts(on[q.name])):
            figures.append((anchor(name, q.name, part), quantity_figure(name, q, series, drawn, out, part)))
            links |= {row_key(r): f"#{anchor(name, q.name, part)}" for r in drawn}
    return figures, links


def _time_figure(run: dict, out: Path) -> str | None:
    """Torque-driven and ramp runs: crank speed, and FMU electrical power, over time; ramp torque vs speed."""
    summary = run["summary"]
    columns = ["crank_speed", "torque"]
    with open_timeseries(run["folder"]) as fh:
        header = next(csv.reader(fh))
    power = [c for c in header if c.endswith(".P_el")]
    windows = {v: {"start_time": 0.0, "end_time": np.inf} for v in summary["variants"]}
    series = last_cycle_series(run["folder"], windows, columns + power)
    first = next(iter(series.values()))
    if np.ptp(first["crank_speed"]) < 1e-9 * max(1.0, abs(first["crank_speed"][0])):
        return None  # constant speed: nothing over time worth showing
    pyplot = plt()
    ramp = run["summary"].get("drive") == "ramp"
    fig, axes = pyplot.subplots(1, 2, figsize=(11, 3.4))
    for i, (variant, s) in enumerate(series.items()):
        c = colour(variant, i)
        if ramp:
            axes[0].plot(s["crank_speed"], s["torque"], color=c, lw=0.4, label=variant)
        else:
            axes[0].plot(s["time"], s["crank_speed"], color=c, label=variant)
        if power:
            axes[1].plot(s["time"], np.sum([s[p] for p in power], axis=0), color=c, lw=0.6, label=variant)
        else:
            axes[1].plot(s["time"], s["torque"], color=c, lw=0.4, label=variant)
    if ramp:
        axes[0].set(xlabel="crank speed [rad/s]", ylabel="input torque [N m]", title="torque vs speed over the ramp")
    else:
        axes[0].set(xlabel="time [s]", ylabel="crank speed [rad/s]", title="crank speed")
    axes[1].set(xlabel="time [s]", ylabel="electrical power [W]" if power else "input torque [N m]",
                title="electrical input power" if power else "input torque")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    return save(fig, out / f"{safe_file_name(summary['scenario'])}-time.png")


def _shown(value: float, scale: float) -> str:
    """A metric for a table: 4 digits, or 0 (with the floor) when it is round-off."""
    return shown(value, scale, "{:.4g}")


#: a table or figure named in a row's source text ("Fig. 5.6b, text", "Tables 5.5-5.6, two-parameter reading")
_NAMED = re.compile(r"\b(Tables?|Figs?\.|Sections?)\s*(\d+(?:\.\d+)+)[a-z]?(?:\s*-\s*(\d+(?:\.\d+)+))?")
#: ... or in a scenario's name (table-3.1-slider-crank, fig-5.12-5.13-ramp, design-table-3.3-..., chapter4-...)
_NAMED_BY_FILE = re.compile(r"^(?:design-)?(table|fig|section)-(\d+(?:\.\d+)+)(?:-(\d+\.\d+)(?=-|$))?")
_KINDS = {"table": "Table", "tables": "Table", "fig": "Fig.", "fig.": "Fig.", "figs.": "Fig.", "section": "Section",
          "sections": "Section"}


def _dissertation_item(r: Row) -> str:
    """The dissertation's table or figure a row's value is published in: the first table or figure its source
    text names (a section only when it names neither), else the one its scenario is named after, else the
    scenario (or study) itself."""
    found = [m for m in _NAMED.finditer(r.where)]
    match = next((m for m in found if not m.group(1).startswith("Section")), found[0] if found else None)
    if match is None:
        match = _NAMED_BY_FILE.match(r.source)
    if match is None:
        return r.source
    kind, first, last = _KINDS[match.group(1).lower()], match.group(2), match.group(3)
    if not last:
        return f"{kind} {first}"
    return f"{'Tables' if kind == 'Table' else 'Figs.' if kind == 'Fig.' else 'Sections'} {first}-{last}"


def _item_order(item: str) -> tuple:
    """Dissertation order: by chapter and number, then by name; what names no number last."""
    numbers = [int(n) for n in re.findall(r"\d+", item)[:3]]
    return (0, tuple(numbers + [-1] * (3 - len(numbers))), item) if numbers else (1, (), item)


def _group_of(r: Row) -> str:
    """The scoreboard's row of a value: the dissertation's table or figure, with the scenarios (or studies)
    that give its values."""
    return _dissertation_item(r)


def _grouped(rows: list[Row]) -> dict[str, list[Row]]:
    """Rows by the table or figure they are published in (`_dissertation_item`), in the dissertation's order;
    each group named with the scenarios its rows come from."""
    items: dict[str, list[Row]] = {}
    for r in rows:
        items.setdefault(_group_of(r), []).append(r)
    groups = {}
    for item in sorted(items, key=_item_order):
        sources = ", ".join(dict.fromkeys(r.source for r in items[item]))
        groups[item if sources == item else f"{item} ({sources})"] = items[item]
    return groups


def _anchor(group: str) -> str:
    return "verdicts-" + safe_file_name(group)


def _scoreboard_md(groups: dict[str, list[Row]]) -> list[str]:
    head = ["table or figure", *VERDICTS, "values"]
    lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
    for group, rows in groups.items():
        c = counts(rows)
        lines.append("| " + " | ".join([f"[{group}](#{_anchor(group)})", *(str(c[v]) for v in VERDICTS),
                                        str(len(rows))]) + " |")
    return lines


def _scoreboard_html(groups: dict[str, list[Row]]) -> str:
    """One row per table or figure: its counts per verdict as coloured badges, linked to its rows, and the
    answer in short (yes, partly, no)."""
    head = "".join(f"<th>{html.escape(h)}</th>" for h in ("table or figure", *VERDICTS, "values", "reproduced?"))
    body = []
    for group, rows in groups.items():
        c = counts(rows)
        badges = "".join(f'<td><span class="badge {v.replace(" ", "-") if c[v] else "none"}">{c[v]}</span></td>'
                         for v in VERDICTS)
        body.append(f'<tr><td><a href="#{_anchor(group)}">{html.escape(group)}</a></td>{badges}'
                    f"<td>{len(rows)}</td><td>{html.escape(_scoreboard_in_short(rows))}</td></tr>")
    return f'<table class="scoreboard"><tr>{head}</tr>{"".join(body)}</table>'


def _details(summary: str, body: str, ident: str = "") -> str:
    """A folded section: its summary line shown, its body on a click (or when a link lands in it)."""
    ident = f' id="{html.escape(ident)}"' if ident else ""
    return f"<details{ident}><summary>{summary}</summary>\n{body}\n</details>"


#: opens the folded sections a link lands in (an in-page link, or the page opened at an anchor)
UNFOLD = ("<script>function unfold(){var t=location.hash&&document.getElementById(decodeURIComponent("
          "location.hash.slice(1)));for(var e=t;e;e=e.parentElement){if(e.tagName==='DETAILS')e.open=true;}"
          "if(t)t.scrollIntoView();}window.addEventListener('hashchange',unfold);window.addEventListener('load',unfold);"
          "</script>")
#: the findings' own style: figures side by side, headline tables compact
FINDINGS_STYLE = (".figures{display:flex;gap:8px;flex-wrap:wrap}.figures figure{margin:0;flex:1 1 380px;max-width:49%}"
                  ".figures img{width:100%;max-height:300px;object-fit:contain}figcaption{font-size:12px;color:#444}"
                  "section.chapter{border-top:2px solid #888;margin-top:10px}ul.causes{font-size:13px;margin:4px 0}"
                  ".headline td{font-size:13px}table.glance{width:100%;table-layout:fixed}table.glance td{font-size:12px}img.thumb{width:100%}")


def _scoreboard_in_short(rows: list[Row]) -> str:
    c = counts(rows)
    if c["reproduced"] + c["fitted"] == len(rows):
        return "yes" if not c["fitted"] else "yes, with fitted values"
    return "no" if not c["reproduced"] else f"partly: {c['reproduced']} of {len(rows)} reproduced"


def build_report(folders: list[Path], out: Path, extra_reports: dict[str, Path] | None = None,
                 extra_rows: list[Row] | None = None, findings: dict[str, list[str]] | None = None) -> Path:
    """Write out/index.html and out/report.md for the runs in `folders`; returns the HTML path. index.html
    opens with the findings per chapter (report.findings: the scoreboard, key figures, savings, resonance
    speeds, the studies' `findings`, what is not reproduced and why); the verdict tables and the runs follow
    folded. The verdict of every published value (of the runs, and `extra_rows` of the studies) is counted."""
    runs = [read_run(Path(f)) for f in folders]
    first: dict[str, Path] = {}
    for run in runs:  # a report's sections, anchors and figures are named by the scenario: one run of each
        name, folder = run["summary"]["scenario"], Path(run["folder"])
        if safe_file_name(name) in first:
            if os.path.samefile(first[safe_file_name(name)], folder):
                raise ResultsError(f"{folder}: the same run folder given twice; give it once")
            raise ResultsError(f"{first[safe_file_name(name)]} and {folder}: runs of one scenario name {name!r}, "
                               "whose sections and figures would be one; report them into separate --out folders")
        first[safe_file_name(name)] = folder
    out.mkdir(parents=True, exist_ok=True)
    previous = _previous_verdicts(out)
    with staged_files(out, REPORT_FILES, others=True) as stage:  # the whole report appears, or none of it
        _write_report(runs, out, stage, previous, extra_reports, extra_rows, findings)
    return out / "index.html"


def _write_report(runs: list[dict], out: Path, stage: Path, previous: dict[str, str],
                  extra_reports: dict[str, Path] | None, extra_rows: list[Row] | None,
                  findings: dict[str, list[str]] | None) -> None:
    """The files of `build_report` for the report folder `out`, written into its staging folder `stage` (the
    findings' key torque figures, which it looks for in `out`, straight into `out`)."""
    from . import findings as fd
    from .published import display_unit, shown_in
    links = {run["summary"]["scenario"]: f"#{run['summary']['scenario']}" for run in runs}
    links |= {r.source: str(extra_reports[r.computed_by]) for r in (extra_rows or [])
              if extra_reports and r.computed_by in extra_reports}
    prov = provenance(runs)
    md = ["# cosim report", "", f"Git commit `{prov['git_commit']}`, generated {prov['report_date']}.", ""]
    head_md = len(md)
    if extra_reports:
        md += ["Study reports: " + ", ".join(f"[{k}]({v})" for k, v in extra_reports.items()), ""]
    all_rows: list[Row] = list(extra_rows or [])
    run_sections, key_series = [], {}
    for run in runs:
        summary = run["summary"]
        name = summary["scenario"]
        rows = published_rows(run)
        figures, row_links = _quantity_figures(run, rows, stage)
        links |= row_links
        reproduces = summary.get("reproduces", "")
        md += [f"## {name}", "", f"Reproduces: {reproduces}", "", *(f"![{name}]({image})" for _, image in figures), ""]
        body = [f"<p>Reproduces: {html.escape(reproduces)}</p>"]
        body += [f'<img id="{html.escape(key)}" src="{html.escape(image)}" alt="{html.escape(name)}: {html.escape(key)}">'
                 for key, image in figures]
        over_time = _time_figure(run, stage)
        if over_time:
            md += [f"![{name} over time]({over_time})", ""]
            body.append(f'<img src="{html.escape(over_time)}" alt="{html.escape(name)} over time">')
        if summary.get("status") != "complete":
            md.append("**Incomplete run.**")
            body.append("<p><strong>Incomplete run.</strong></p>")
        metrics = [(m, u) for m, u in MAIN_METRICS if any(m in v["metrics"] for v in summary["variants"].values())]
        head = ["variant"] + [f"{m} [{u}]" for m, u in metrics]
        md += ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
        body.append("<table><tr><th>variant</th>" + "".join(f"<th>{html.escape(m)} [{html.escape(display_unit(u)[0])}]</th>"
                                                           for m, u in metrics) + "</tr>")
        scales = {m: max((abs(v["metrics"].get(m, 0.0)) for v in summary["variants"].values()), default=0.0)
                  for m, _ in metrics}
        for variant, v in summary["variants"].items():
            cells = [variant] + [_shown(v["metrics"][m], scales[m]) if m in v["metrics"] else "" for m, _ in metrics]
            md.append("| " + " | ".join(cells) + " |")
            shown_cells = [variant] + [shown_in(v["metrics"][m], u, scales[m], "{:.4g}") if m in v["metrics"] else ""
                                       for m, u in metrics]
            body.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in shown_cells) + "</tr>")
        body.append("</table>")
        md.append("")
        energy_md, energy_html = saving_sections(name, {v: d.get("energy") for v, d in summary["variants"].items()},
                                                 stage)
        if energy_html:
            md += energy_md
            body.append(_details("<b>Energy</b>: the saving in drive work explained, sink by sink; energy-flow "
                                 "diagrams and the power through each flow", energy_html))
        all_rows += rows
        if rows:
            md += markdown_table(rows, previous) + [""]
            body.append(html_table(rows, previous, row_links))
        tally = badges_of(rows)
        run_sections.append(_details(f"<b>{html.escape(name)}</b>: {html.escape(_short(reproduces))} {tally}",
                                     "\n".join(body), name))
        if any(target == f"torque:{name}" for figures_ in fd.KEY_FIGURES.values() for target, _ in figures_):
            windows = {v: d["window"] for v, d in summary["variants"].items()}
            key_series[name] = fd.torque_overview(name, last_cycle_series(run["folder"], windows,
                                                                          ["crank_angle", "torque"]), out)
    unique = distinct(all_rows)
    tally = ", ".join(f"{n} {v}" for v, n in counts(unique).items())
    again = len(all_rows) - len(unique)
    total = f"{len(unique)} published values: {tally}." + (
        f" {again} more rows show one of them again in another table (the same computation, counted once)."
        if again else "")
    groups = _grouped(all_rows)
    verdicts_md = ["## Verdicts of every published value", "", total, "", *_scoreboard_md(groups), ""]
    changed = [r for r in all_rows if previous.get(row_key(r), r.verdict) != r.verdict]
    note = ""
    if previous:
        note = (f"{len(changed)} of them changed verdict since the last report ({VERDICTS_FILE} of {out}), marked "
                "'changed: was ...'" if changed else f"No verdict changed since the last report ({VERDICTS_FILE} of {out}).")
        verdicts_md[4:4] = [note, ""]
    group_of = {row_key(r): group for group, rows in groups.items() for r in rows}
    detail_tables = []
    for group, rows in groups.items():
        verdicts_md += [f"### {group}", "", *markdown_table(rows, previous), ""]
        detail_tables.append(_details(f"<b>{html.escape(group)}</b> {badges_of(rows)}",
                                      html_table(rows, previous, links), _anchor(group)))
    md[head_md:head_md] = verdicts_md
    md += ["## Provenance", "", "```json", json.dumps(prov, indent=2), "```", ""]
    # the findings, per chapter
    item_of = _dissertation_item
    study_of = {run["summary"]["scenario"]: Path(run["folder"]).parent.name for run in runs
                if Path(run["folder"]).parent.name in fd.STUDY_CHAPTERS}  # cosim reproduce's runs/<study>/<scenario>

    def label(r: Row) -> str:
        """A row's setup in a few words: its table, its study (a chapter 5 machine) and its mechanism."""
        study = (r.computed_by or study_of.get(r.source, "")).replace("_", " ")
        kind = next((k for k in ("slider-crank", "scotch-yoke") if k in r.source), "")
        return " ".join(w for w in (item_of(r), "" if study.startswith("chapter") else study, kind) if w)
    anchor_of = lambda r: _anchor(group_of[row_key(r)])  # noqa: E731
    chapters: dict[int | None, list[str]] = {}
    for group in groups:
        chapters.setdefault(fd.chapter_of(group), []).append(group)
    sections, glance = [], []
    for chapter in sorted(chapters, key=lambda c: (c is None, c or 0)):
        rows = [r for g in chapters[chapter] for r in groups[g]]
        title = fd.CHAPTERS.get(chapter, f"Chapter {chapter}" if chapter else "Other published values")
        said = [line for study, lines in (findings or {}).items() if fd.STUDY_CHAPTERS.get(study) == chapter
                for line in lines]
        parts = [f'<section class="chapter" id="chapter-{chapter or "other"}"><h2>{html.escape(title)}</h2>',
                 f"<p>{len(distinct(rows))} published values: {badges_of(distinct(rows))}</p>",
                 _scoreboard_html({g: groups[g] for g in chapters[chapter]}),
                 fd.key_figures(chapter or 0, out, key_series.get),
                 fd.savings_table(rows, item_of, links), fd.speeds_table(rows, item_of)]
        if said:
            parts.append("<p><b>The studies found:</b></p><ul>" + "".join(f"<li>{html.escape(s)}</li>" for s in said)
                         + "</ul>")
        parts += ["<p><b>Not reproduced, and why:</b></p>", fd.not_reproduced(rows, item_of, anchor_of), "</section>"]
        sections.append("\n".join(p for p in parts if p))
        glance.append(fd.glance_row(chapter, title, rows, {g: groups[g] for g in chapters[chapter]}, item_of, label, said,
                                    fd.first_figure(chapter, out, key_series.get), _scoreboard_in_short, _anchor))
    pages = [(k, v) for k, v in (extra_reports or {}).items()]
    pages += [(f"calibration {p.parent.name.removeprefix('calibration-')}", p.relative_to(out))
              for p in sorted(out.glob("*/calibration-*/calibration.html"))]
    nav = ("<p>Study pages, design sheets and calibrations: " + ", ".join(
        f'<a href="{html.escape(str(v))}">{html.escape(k)}</a>' for k, v in pages) + "</p>") if pages else ""
    body = ["<h1>cosim: the dissertation reproduced</h1>",
            f"<p>{html.escape(total)} <b>Reproduced</b>: within the published rounding plus a model tolerance fixed in "
            "advance; <b>fitted</b>: a parameter was chosen on it; <b>deviates</b>: outside, with the cause; <b>not "
            "reproducible</b>: the text's data contradict each other. Pressures in bar, speeds in rad/s and rpm.</p>",
            fd.GLANCE_HEAD + "".join(glance) + "</table>",
            nav, *([f"<p>{html.escape(note)}</p>"] if note else []),
            "<h2>Findings by chapter</h2>", *sections,
            "<h2>Verdicts of every published value</h2>",
            f"<p>By table or figure of the dissertation (click to unfold); each table states its readings once, "
            f"under it.</p>", *detail_tables,
            "<h2>The runs</h2><p>Each scenario's figures, main metrics and published values (click to unfold).</p>",
            *run_sections,
            _details("<b>Provenance</b>: git commit, packages, scenario and FMU hashes, run dates and wall times",
                     f"<pre>{html.escape(json.dumps(prov, indent=2))}</pre>", "provenance")]
    from .pages import STYLE
    page = (f"<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>cosim report</title>"
            f"<style>{STYLE}{FINDINGS_STYLE}</style></head><body>\n" + "\n".join(b for b in body if b)
            + f"\n{UNFOLD}\n</body></html>\n")
    atomic_write_text(stage / "report.md", "\n".join(md) + "\n")
    atomic_write_text(stage / COVERAGE_FILE, "\n".join(
        ["# Coverage of the dissertation's published values", "",
         "Written by `cosim report` / `cosim reproduce` beside index.html: per table or figure, its published values "
         "and their verdicts (docs/scenarios.md, published). A value another table publishes too (`same_as`) is shown "
         "in both and counted once in the total.", "", total, "",
         *[line.replace("](#", "](index.html#") for line in _scoreboard_md(groups)]]) + "\n")
    atomic_write_text(stage / VERDICTS_FILE, json.dumps({"rows": {row_key(r): r.verdict for r in all_rows},
                                                      "fits": fit_record(all_rows)}, indent=0, sort_keys=True) + "\n")
    atomic_write_text(stage / "index.html", page)


def badges_of(rows: list[Row]) -> str:
    """The verdict counts of rows as coloured badges (none: '')."""
    c = counts(rows)
    return " ".join(f'<span class="badge {v.replace(" ", "-")}" title="{v}">{c[v]}</span>' for v in VERDICTS if c[v])


def _short(text: str, limit: int = 160) -> str:
    return text if len(text) <= limit else text[:limit].rsplit(" ", 1)[0] + " ..."


#: every row's verdict of the last report in its folder, which the next one marks changes against
VERDICTS_FILE = "verdicts.json"
#: the per-table coverage of the published values (committed as reports/coverage.md)
COVERAGE_FILE = "coverage.md"
#: the files a report replaces in its folder (besides the figures it draws)
REPORT_FILES = ("index.html", "report.md", COVERAGE_FILE, VERDICTS_FILE)


def _previous_verdicts(out: Path) -> dict[str, str]:
    """The verdicts of the report last written into `out` (row_key -> verdict); {} when there is none or
    it cannot be read."""
    try:
        rows = json.loads((out / VERDICTS_FILE).read_text()).get("rows", {})
    except (OSError, ValueError, AttributeError):
        return {}
    return {str(k): str(v) for k, v in rows.items()} if isinstance(rows, dict) else {}
