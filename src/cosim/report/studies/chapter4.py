"""Chapter 4 study: the prototypes' unknowns identified from one part of the measurements (`cosim
calibrate`), the rest predicted without refitting, each against the measured repeatability.

`cosim study chapter4 --out reports/chapter4` (about 30 s on 2 cores).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

from ...analysis.calibrate import run_calibration
from ...analysis.sweep import SweepPoint, SweepSetup, run_points
from ..calibration import write_calibration
from ..published import Row, counts, markdown_table
from ..pages import write_study_page
from .common import StudyReport, plt, save, scenarios_dir

TITLE = "Chapter 4 prototypes: calibration and prediction"
SCENARIOS = scenarios_dir("chapter4")
KINDS = ("slider-crank", "scotch-yoke")
#: the tolerances of the verdicts, stated before running: the repeatability of one nominal setup
#: measured twice (Tables 4.2 and 4.3, 4116.08 N/m, 14.7 N): about 5 % in speed, 5-20 % in force
TOLERANCE = {"speed": 0.05, "force": 0.20, "power": 0.10}  # power: none stated in the text; 10 % taken
NOMINAL = 4116.08
BRAKE = 14.7
RPM = 2 * math.pi / 60


def _kind_of(column: str) -> str:
    if column.startswith("resonance_speed"):
        return "speed"
    return "power" if column.startswith("electrical_power") else "force"


def _row(kind: str, entry: dict, simulated: float, fitted: str | None, extra_cause: str = "") -> Row:
    quantity = _kind_of(entry["column"])
    o = entry["overrides"]
    where = entry.get("source", "")
    label = (f"{entry['column'].split(' [')[0]} @ {o.get('mechanism.slider.added_mass', 0):g} kg added, "
             f"brake {o.get('load.amplitude', BRAKE):g} N, {o.get('drive.speed', 0) / RPM:.0f} rpm")
    measured = entry["measured"]
    if fitted:
        return Row(f"chapter4-{kind}", entry["variant"], label, measured, simulated, 0.0, TOLERANCE[quantity],
                   "fitted", fitted=fitted, where=where, computed_by="chapter4")
    contradicted = (quantity == "force" and entry["variant"] == "resonance"
                    and measured < 2 * o.get("load.amplitude", BRAKE))
    if contradicted:
        brake = o.get('load.amplitude', BRAKE)
        cause = (f"the stated brake force amplitude of {brake:g} N opposes the slider's motion, so the rod carries at "
                 f"least twice it, {2 * brake:g} N peak-to-peak, where the spring cancels the inertia; {measured:.4g} N "
                 "are measured" + (f", below even {brake:g} N (the brake's own swing, were the stated value its "
                                   "peak-to-peak)" if measured < brake else "")
                 + ": the brake force and the rod forces contradict each other")
        return Row(f"chapter4-{kind}", entry["variant"], label, measured, simulated, 0.0, TOLERANCE[quantity],
                   "not reproducible", cause=cause, where=where, computed_by="chapter4")
    return Row(f"chapter4-{kind}", entry["variant"], label, measured, simulated, 0.0, TOLERANCE[quantity],
               "reproduced", cause=extra_cause, where=where, computed_by="chapter4")


def _numbers(name: str) -> list[list[float]]:
    """The rows of one of the study's own CSV tables (comments and the header skipped), as numbers."""
    lines = [ln for ln in (SCENARIOS / name).read_text().splitlines() if ln and not ln.startswith("#")][1:]
    return [[float(x) for x in line.split(",")] for line in lines]


def _identified(kind: str, record: dict) -> tuple[SweepSetup, tuple[tuple[str, float], ...], float]:
    """The prototype's setup, its identified parameters other than the stiffness, and the identified
    stiffness over the nominal 4116.08 N/m (the ratio the other springs are given)."""
    params = {k: v["value"] for k, v in record["parameters"].items()}
    base = tuple((key, v) for key, v in params.items() if key != "spring.stiffness")
    return SweepSetup(SCENARIOS / f"prototype-{kind}.yaml"), base, params["spring.stiffness"] / NOMINAL


def _spring_rows(kind: str, record: dict, progress: bool) -> tuple[list[Row], list[dict]]:
    """Table 4.2's other springs predicted with each effective stiffness = nominal x the identified ratio."""
    setup, base, ratio = _identified(kind, record)
    rows, table, points, meta = [], [], [], []
    for k_nom, speed_rpm, conv, res in _numbers(f"table-4.2-springs-{kind}.csv"):
        k = ratio * k_nom
        common = base + (("mechanism.slider.added_mass", 0.0), ("load.amplitude", BRAKE))
        w = speed_rpm * RPM
        points += [SweepPoint("resonance", common + (("spring.stiffness", k),), ("rod_force_ptp", 0.5 * w, 1.5 * w)),
                   SweepPoint("conventional", common + (("drive.speed", w),)),
                   SweepPoint("resonance", common + (("spring.stiffness", k), ("drive.speed", w)))]
        meta.append((k_nom, k, w, conv, res))
    results = run_points(setup, points, progress=False)
    for i, (k_nom, k, w, conv, res) in enumerate(meta):
        r_speed, r_conv, r_res = (results[3 * i + j] for j in range(3))
        implied = (w / r_speed.metrics["resonance_speed"]) ** 2 * k  # the stiffness the measured speed needs
        cause = (f"each spring's effective stiffness is taken as its nominal times the ratio identified for the "
                 f"{NOMINAL:g} N/m spring ({ratio:.3f}); the measured speed asks {implied:.0f} N/m, "
                 f"{implied / k_nom:.3f} of this spring's nominal")
        where = f"Table 4.2, k = {k_nom:g} N/m nominal"
        for variant, column, measured, simulated, quantity in (
                ("resonance", "resonance_speed", w, r_speed.metrics["resonance_speed"], "speed"),
                ("conventional", "rod_force_ptp", conv, r_conv.metrics["rod_force_ptp"], "force"),
                ("resonance", "rod_force_ptp", res, r_res.metrics["rod_force_ptp"], "force")):
            entry = {"column": column, "variant": variant, "measured": measured, "source": where,
                     "overrides": {"mechanism.slider.added_mass": 0.0, "load.amplitude": BRAKE, "drive.speed": w}}
            rows.append(_row(kind, entry, simulated, None, cause))
        table.append({"nominal": k_nom, "effective": k, "implied": implied})
    return rows, table


def _stiffer_spring_power(kind: str, record: dict) -> list[Row]:
    """Tables 4.4 / 4.6's 5130.9 N/m columns, predicted with its effective stiffness = nominal x the ratio
    identified for the 4116.08 N/m spring."""
    setup, base, ratio = _identified(kind, record)
    k_eff = 5130.9 * ratio
    measured, points = [], []
    for m, n, avg, pk in _numbers(f"power-5130.9-{kind}.csv"):
        points.append(SweepPoint("resonance", base + (("spring.stiffness", k_eff), ("mechanism.slider.added_mass", m),
                                                      ("load.amplitude", 0.0), ("drive.speed", n * RPM))))
        measured.append((m, n, avg, pk))
    rows = []
    cause = (f"the 5130.9 N/m spring given the effective-to-nominal ratio of the 4116.08 N/m one ({ratio:.3f}: "
             f"{k_eff:.0f} N/m), with the identified losses")
    for (m, n, avg, pk), r in zip(measured, run_points(setup, points, progress=False)):
        for column, value in (("electrical_power_mean", avg), ("electrical_power_peak", pk)):
            entry = {"column": column, "variant": "resonance", "measured": value,
                     "source": f"{'Table 4.4' if kind == 'slider-crank' else 'Table 4.6'}, k = 5130.9 N/m",
                     "overrides": {"mechanism.slider.added_mass": m, "load.amplitude": 0.0, "drive.speed": n * RPM}}
            rows.append(_row(kind, entry, r.metrics[column], None, cause))
    return rows


def _section_6_2(kind: str, record: dict) -> tuple[str, list]:
    """Per added mass: the largest measured and predicted reduction of the average electric power by the
    4116.08 N/m spring without load, (mass, measured, at rpm, predicted, at rpm)."""
    conv = {(x["overrides"]["mechanism.slider.added_mass"], round(x["overrides"]["drive.speed"] / RPM)): x
            for x in record["residuals"] if x["column"].startswith("electrical_power_mean")}
    res = {(x["overrides"]["mechanism.slider.added_mass"], round(x["overrides"]["drive.speed"] / RPM)): x
           for x in record["predictions"] if x["column"].startswith("electrical_power_mean")
           and x["overrides"].get("load.amplitude", BRAKE) == 0.0}
    table = []
    for m in sorted({key[0] for key in res}):
        keys = [key for key in res if key[0] == m and key in conv]
        measured = {key: 1 - res[key]["measured"] / conv[key]["measured"] for key in keys}
        predicted = {key: 1 - res[key]["predicted"] / conv[key]["model"] for key in keys}
        best_m, best_p = max(measured, key=measured.get), max(predicted, key=predicted.get)
        table.append((m, measured[best_m], best_m[1], predicted[best_p], best_p[1]))
    return kind, table


def _error(x: float | None) -> str:
    return "-" if x is None else f"{x:.3g}"


def build(out: Path, progress: bool = True) -> StudyReport:
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    md = ["# Chapter 4 prototypes: calibration and prediction", "",
          "Generated by `cosim study chapter4` from `scenarios/chapter4/` (measured tables as CSV, docs/calibration.md).",
          "The unknowns (base slider mass, effective spring stiffness, crank radius, the motor's drag torque) are "
          "identified with `cosim calibrate` on one part of the measurements: the mass dependence of resonance "
          "(Table 4.1's resonance speeds at 1-3 kg added mass, with the two repeats of that spring without added "
          "mass in Tables 4.2 and 4.3) and the electric power without spring and without load (Tables 4.4 and 4.6, "
          "for the losses). Everything else is predicted without refitting. Tolerances, stated before running: "
          f"the repeatability of one nominal setup measured twice, {TOLERANCE['speed']:.0%} in speed and "
          f"{TOLERANCE['force']:.0%} in force; {TOLERANCE['power']:.0%} in power (the text states none).", ""]
    rows: list[Row] = []
    summary, savings = [], []
    pyplot = plt()
    fig, axes = pyplot.subplots(1, 2, figsize=(11, 4.2))
    for ax, kind in zip(axes, KINDS):
        record = run_calibration(SCENARIOS / f"prototype-{kind}.yaml", progress=False)
        write_calibration(out / f"calibration-{kind}", record)
        p = record["parameters"]
        fitted_on = ", ".join(dict.fromkeys(str(e.get("source", "")) for e in record["residuals"] if e.get("source")))
        fitted = (", ".join(f"{k} = {v['value']:.4g}" for k, v in p.items())
                  + f" (chapter 4 calibration: least squares on the {len(record['residuals'])} measured values of"
                  f" {fitted_on}, this one among them)")
        for entry in record["residuals"]:
            rows.append(_row(kind, entry, entry["model"], fitted))
        radius = p["mechanism.crank.length"]["value"]
        radius = p["mechanism.crank.length"]["value"]
        causes = {
            "force": (f"the conventional rod force: inertia of the fitted masses at the {radius * 1e3:.3g} mm crank radius "
                      f"(identified from the no-load power) plus the stated brake, taken as a constant force opposing "
                      f"the slider's motion (Fig. 4.5's profile is not given)"),
            "speed": "the resonance speed under another brake force: the model's resonance barely moves with it",
            "power": ("the electric power predicted with the losses identified on the no-spring, no-load power: a "
                      "constant drag torque and copper losses, a supply that cannot take power back; the motor's "
                      "efficiency map and the brake's real profile are not known"),
        }
        for entry in record["predictions"]:
            rows.append(_row(kind, dict(entry), entry["predicted"], None, causes[_kind_of(entry["column"])]))
        rows += _stiffer_spring_power(kind, record)
        savings.append(_section_6_2(kind, record))
        spring_rows, springs = _spring_rows(kind, record, progress)
        rows += spring_rows
        k = p["spring.stiffness"]["value"]
        summary.append((kind, p, springs))
        md += [f"## {kind}", "",
               "| parameter | value (SI) | standard error | identifiable | on a bound |", "| --- | --- | --- | --- | --- |"]
        md += [f"| {name} | {v['value']:.5g} | {_error(v['standard_error'])} | "
               f"{'yes' if v['identifiable'] else 'no'} | {'yes' if v['on_bound'] else 'no'} |" for name, v in p.items()]
        se = p["spring.stiffness"]["standard_error"]
        md += ["", f"Effective stiffness of the {NOMINAL:g} N/m spring: **{k:.0f} N/m, {k / NOMINAL:.0%} of nominal**"
               + (f" (+- {se:.0f} N/m)" if se else " (not identifiable)") + ". Reduced chi^2 "
               f"{record['reduced_chi2']:.3g} on {record['degrees_of_freedom']} degrees of freedom; {record['status']}.",
               f"The crank radius, {radius * 1e3:.3g} mm, and the losses come from the no-spring, no-load electric "
               "power (no brake there).", ""]
        md += ["| spring (nominal) | effective here | effective the measured speed asks |", "| --- | --- | --- |"]
        md += [f"| {s['nominal']:g} | {s['effective']:.0f} | {s['implied']:.0f} |" for s in springs]
        md.append("")
        mine = [r for r in rows if r.source == f"chapter4-{kind}"]
        for quantity, marker in (("speed", "o"), ("force", "s")):
            sel = [r for r in mine if (_kind_of(r.metric) == quantity)]
            scale = 1 / RPM if quantity == "speed" else 1.0
            ax.scatter([r.published * scale for r in sel if r.verdict == "fitted"],
                       [r.simulated * scale for r in sel if r.verdict == "fitted"], marker=marker, color="tab:blue",
                       label=f"{quantity}, fitted")
            ax.scatter([r.published * scale for r in sel if r.verdict != "fitted"],
                       [r.simulated * scale for r in sel if r.verdict != "fitted"], marker=marker, color="tab:orange",
                       label=f"{quantity}, predicted")
        lim = [0, max(max(r.published, r.simulated) / (RPM if _kind_of(r.metric) == "speed" else 1) for r in mine) * 1.05]
        ax.plot(lim, lim, color="black", lw=0.8)
        ax.set(xlabel="measured (speeds in rpm, forces in N)", ylabel="cosim", title=kind)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    figure = save(fig, out / "chapter4.png")
    tally = ", ".join(f"{n} {v}" for v, n in counts(rows).items())
    md += [f"![measured vs cosim]({figure})", "", "## Measured vs cosim", "",
           f"{len(rows)} measured values: {tally}.", "", *markdown_table(rows), "",
           "## Section 6.2: 40-55 % power savings", "",
           "The largest reduction of the average electric power by the 4116.08 N/m spring over Tables 4.4 and 4.6's "
           "speeds (no load), measured and predicted:", "",
           "| prototype | added mass | measured | predicted | within 40-55 % (predicted) |", "| --- | --- | --- | --- | --- |",
           *[f"| {kind} | {m:g} kg | {meas:.0%} at {n_meas:.0f} rpm | {pred:.0%} at {n_pred:.0f} rpm | "
             f"{'yes' if 0.40 <= pred <= 0.55 else 'no'} |" for kind, table in savings for m, meas, n_meas, pred, n_pred in table],
           ""]
    path = write_study_page(out, md, TITLE, time.perf_counter() - started)
    return StudyReport(path, rows, _findings(summary, savings, rows))


def _findings(summary: list, savings: list, rows: list[Row]) -> list[str]:
    """The study's findings in three sentences, from the calibrations and predictions above."""
    stiffness = "; ".join(f"{kind} {p['spring.stiffness']['value']:.0f} N/m ({p['spring.stiffness']['value'] / NOMINAL:.0%})"
                          for kind, p, _ in summary)
    predicted = [r for r in rows if r.verdict != "fitted"]
    tally = "; ".join(f"{quantity}: " + ", ".join(f"{n} {v}" for v, n in counts(mine).items() if n)
                      for quantity in ("speed", "force", "power")
                      if (mine := [r for r in predicted if _kind_of(r.metric) == quantity]))
    def span(values: list[float]) -> str:
        low, high = f"{min(values):.0%}", f"{max(values):.0%}"
        return low if low == high else f"{low}-{high}"
    spans = "; ".join(f"{kind}: measured {span([t[1] for t in table])}, predicted {span([t[3] for t in table])}"
                      for kind, table in savings if table)
    return [f"Calibrated on the resonance speeds and the no-spring power, the {NOMINAL:g} N/m spring acts as "
            f"{stiffness} of nominal.",
            f"Predicted without refitting, {len(predicted)} measured values ({tally}); each "
            "deviation's cause is in the verdict table.",
            f"Section 6.2's 40-55 % power saving by the spring (no load, largest over the speeds): {spans}."]
