"""The calibration report of `cosim calibrate`: calibration.json (the record, SI), calibration.html
(the identified values with their errors, the correlation, measured vs fitted vs predicted) and a plot."""

from __future__ import annotations

import html
import json
from pathlib import Path

import numpy as np

from ..plotting import plt, save
from ..results.files import staged_files
from .design import plain

FILES = ("calibration.json", "calibration.html", "calibration.png")


def write_calibration(out: Path, record: dict) -> Path:
    """Write the plot, calibration.html and calibration.json together (staged, calibration.json last)."""
    record = plain(record)
    with staged_files(out, FILES) as stage:
        plot = _plot(stage / "calibration.png", record)
        (stage / "calibration.html").write_text(_html(record, plot), encoding="utf-8")
        (stage / "calibration.json").write_text(json.dumps(record, indent=2) + "\n", encoding="utf-8")
    return out / "calibration.html"


def _plot(path: Path, r: dict) -> str | None:
    columns = list(dict.fromkeys([x["column"] for x in r["residuals"]] + [x["column"] for x in r["predictions"]]))
    if not columns:
        return None
    fig, axes = plt().subplots(1, len(columns), figsize=(4.2 * len(columns), 3.8), squeeze=False)
    for ax, column in zip(axes[0], columns):
        fitted = [x for x in r["residuals"] if x["column"] == column]
        predicted = [x for x in r["predictions"] if x["column"] == column]
        if fitted:
            ax.errorbar([x["measured"] for x in fitted], [x["model"] for x in fitted],
                        xerr=[x["sigma"] if x["sigma_stated"] else 0.0 for x in fitted], fmt="o", color="tab:blue",
                        label="fitted")
        if predicted:
            ax.errorbar([x["measured"] for x in predicted], [x["predicted"] for x in predicted],
                        xerr=[x["sigma"] or 0.0 for x in predicted], yerr=[x["standard_error"] or 0.0 for x in predicted],
                        fmt="s", color="tab:orange", label="predicted")
        values = [x["measured"] for x in fitted + predicted] + [x.get("model", x.get("predicted")) for x in fitted + predicted]
        lo, hi = float(np.min(values)), float(np.max(values))
        ax.plot([lo, hi], [lo, hi], color="black", lw=0.8)
        ax.set_xlabel(f"measured {column} (SI)")
        ax.set_ylabel("cosim (SI)")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    return save(fig, path)


def _f(x) -> str:
    return "-" if x is None else (f"{x:.6g}" if isinstance(x, float) else html.escape(str(x)))


def _html(r: dict, plot: str | None) -> str:
    rows = "".join(f"<tr><td>{html.escape(k)}</td><td>{_f(v['value'])}</td><td>{_f(v['standard_error'])}</td>"
                   f"<td>{'yes' if v['on_bound'] else 'no'}</td><td>{'yes' if v['identifiable'] else '<b>no</b>'}</td>"
                   f"<td>{html.escape(v.get('note', ''))}</td></tr>" for k, v in r["parameters"].items())
    names = r["correlation"]["parameters"]
    corr = "".join("<tr><th>" + html.escape(n) + "</th>" + "".join(f"<td>{_f(c)}</td>" for c in row) + "</tr>"
                   for n, row in zip(names, r["correlation"]["matrix"]))
    res = "".join(f"<tr><td>{x['row']}</td><td>{html.escape(x['variant'])}</td><td>{html.escape(x['column'])}</td>"
                  f"<td>{_f(x['measured'])}</td><td>{_f(x['model'])}</td><td>{_f(x['residual'])}</td></tr>"
                  for x in r["residuals"])
    pred = "".join(f"<tr><td>{x['row']}</td><td>{html.escape(x['variant'])}</td><td>{html.escape(x['column'])}</td>"
                   f"<td>{_f(x['measured'])}</td><td>{_f(x['predicted'])}</td><td>{_f(x['standard_error'])}</td></tr>"
                   for x in r["predictions"])
    parts = [f"<h1>Calibration: {html.escape(r['scenario'])}</h1>",
             f"<p><b>{html.escape(r['status'])}</b>: {html.escape(r['message'])}; {r['evaluations']} evaluations, "
             f"{r['runs']} runs, chi^2 {_f(r['chi2'])} on {r['degrees_of_freedom']} degrees of freedom; weights: "
             f"{html.escape(r['weights'])}</p>",
             "<h2>Identified parameters (SI)</h2><table><tr><th>parameter</th><th>value</th><th>standard error</th>"
             f"<th>on a bound</th><th>identifiable</th><th></th></tr>{rows}</table>",
             "<h2>Correlation</h2><table><tr><th></th>" + "".join(f"<th>{html.escape(n)}</th>" for n in names) + f"</tr>{corr}</table>",
             "<h2>Fitted points</h2><table><tr><th>row</th><th>variant</th><th>column</th><th>measured</th><th>cosim</th>"
             f"<th>weighted residual</th></tr>{res}</table>"]
    if pred:
        parts.append("<h2>Predicted, never fitted</h2><table><tr><th>row</th><th>variant</th><th>column</th><th>measured</th>"
                     f"<th>predicted</th><th>standard error</th></tr>{pred}</table>")
    if plot:
        parts.append(f'<p><img src="{html.escape(plot)}" alt="measured vs cosim"></p>')
    from .pages import STYLE
    style = STYLE + "td,th{text-align:left}"  # the report's style: tables and figures within the page width
    return (f"<!doctype html><html><head><meta charset=utf-8><title>calibration {html.escape(r['scenario'])}</title>"
            f"<style>{style}</style></head><body>{''.join(parts)}</body></html>\n")
