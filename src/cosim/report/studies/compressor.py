"""Section 5.1 compressor study: run the committed scenarios and write a Markdown report with PNG plots.

`cosim study compressor --out reports/compressor` (a few minutes on 2 cores). Every figure names
the dissertation figure it reproduces; the table at the end sets each published value beside the
simulated one with the deviation, the tolerance and the reason for any deviation over 5 %.
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path

import numpy as np

from ...api import load
from ...plotting import VARIANT_COLOURS
from ...analysis.sweep import SweepSetup, parse_values, run_points
from ...analysis.tune import tune
from ..pages import write_study_page
from .common import (Checks, StudyReport, energy_section, last_cycle, load_scenario_published, per_revolution, plt, run_scenario, save,
                     scenarios_dir)

BAR, P_AMB = 1e5, 1.013e5
#: an operating point away from the one the 5 bar spline was exported at
OFF_SPEED = {"drive.speed": "63.5 rad/s", "mechanism.slider.mass": "3 kg"}
TITLE = "Compressor study (Section 5.1)"
SCENARIOS = scenarios_dir("compressor")
run = partial(run_scenario, SCENARIOS)


#: the compressor figures of summary.json shown per run (SI, over the last full revolution)
FIGURES = [("delivered_mass_per_cycle", "g", 1e3), ("mass_flow_mean", "g/s", 1e3), ("free_air_delivery", "L/min", 6e4),
           ("volumetric_efficiency", "%", 100), ("indicated_work_per_cycle", "J", 1), ("isentropic_efficiency", "%", 100),
           ("isothermal_efficiency", "%", 100), ("specific_energy", "kJ/kg", 1e-3),
           ("discharge_temperature_max", "K", 1), ("cylinder_gauge_pressure_max", "bar", 1e-5)]


def _figures_table(run) -> list[str]:
    rows = [f"| {name} | {run.metrics[name] * scale:.4g} {unit} |" for name, unit, scale in FIGURES if name in run.metrics]
    return ["What a compressor designer reads off this run (last full revolution, `summary.json` in SI):", "",
            "| figure | value |", "| --- | --- |", *rows, ""]


def _gas_properties_section(build_up, exports) -> list[str]:
    """Table 5.1's perfect gas (the reproduction: Fig. 5.3 and the force-spline points) beside CoolProp's
    cp(T) at the same operating points."""
    coolprop = {"fmus.cylinder.gas": "coolprop"}
    splines = load(SCENARIOS / "force-splines.yaml")
    rows = [("Fig. 5.3, relief 8.7 bar", build_up.metrics,
             load(SCENARIOS / "fig-5.3-pressure-build-up.yaml").run(**coolprop).metrics)]
    for variant in ("relief-2.5bar", "relief-5bar", "relief-7.5bar"):
        rows.append((f"force-spline point, {variant.removeprefix('relief-')}", exports[variant].metrics,
                     splines.run(variant, **coolprop).metrics))
    md = ["## Gas properties: Table 5.1's perfect gas against CoolProp's cp(T)", "",
          "The cylinder reaches 450-600 K, where air's cp is 1.5-4.5 % above its value at 293 K. The"
          " reproduction uses Table 5.1's perfect gas (R = 287 J/kg/K, gamma = 1.4, constant cp), as Amesim's"
          " did: Fig. 5.3, the force splines and everything driven by them. `gas: coolprop` gives the FMU"
          " CoolProp's cp(T) (a cubic fitted over 250-700 K, within 0.02 % of CoolProp's shape). The"
          " difference, from runs of both:", "",
          "| operating point | delivered per revolution, constant cp / cp(T) | indicated work | max gauge pressure |"
          " discharge temperature |", "| --- | --- | --- | --- | --- |"]
    for label, a, b in rows:
        md.append(f"| {label} | {a['delivered_mass_per_cycle'] * 1e3:.4g} / {b['delivered_mass_per_cycle'] * 1e3:.4g} g"
                  f" ({100 * (b['delivered_mass_per_cycle'] / a['delivered_mass_per_cycle'] - 1):+.1f} %) |"
                  f" {a['indicated_work_per_cycle']:.4g} / {b['indicated_work_per_cycle']:.4g} J |"
                  f" {a['cylinder_gauge_pressure_max'] / BAR:.4g} / {b['cylinder_gauge_pressure_max'] / BAR:.4g} bar |"
                  f" {a['discharge_temperature_max']:.0f} / {b['discharge_temperature_max']:.0f} K |")
    return md + ["", "The ideal-gas law itself is within 0.5 % of CoolProp's density over 1-11.2 bar and 290-650 K"
                 " (`tests/test_gas.py`); valve flows use gamma at 293 K.", ""]


#: how long the 10 bar tank is given to fill from ambient, and the output step of that run
CREEP_DURATION, CREEP_STEP = "12 s", "2 ms"


def tank_creep_to_10_bar(gas: str) -> dict[str, float]:
    """The Fig. 5.3 stage (84.69 rad/s, 62 cm^3 dead volume) filling its tank from ambient with the relief valve
    at 10 bar: the highest tank gauge pressure [Pa] and when it first reaches 10 bar [s] (nan: never)."""
    r = load(SCENARIOS / "fig-5.3-pressure-build-up.yaml").run(
        **{"fmus.cylinder.parameters.p_crack_relief": "10 bar", "simulation.duration": CREEP_DURATION,
           "simulation.output_step": CREEP_STEP, "fmus.cylinder.gas": gas})
    gauge = r.series["cylinder.p_tank"] - P_AMB
    reached = gauge >= 10 * BAR
    return {"max_gauge": float(gauge.max()), "duration": float(r.series["time"][-1]),
            "reached_at": float(r.series["time"][np.argmax(reached)]) if reached.any() else float("nan")}


def _gas_spring_paragraph(exports) -> list[str]:
    """Why the 10 bar spline is a gas spring, from runs: the tank from ambient, and the pre-charged export."""
    creep = tank_creep_to_10_bar("fmu")
    if np.isnan(creep["reached_at"]):
        filled = (f"creeps to {creep['max_gauge'] / BAR:.2f} bar gauge after {creep['duration']:.0f} s and the relief"
                  " valve never opens")
    else:
        filled = f"just reaches 10.0 bar after {creep['reached_at']:.1f} s"
    ten = exports["relief-10bar"].metrics
    return ["", "**The 10 bar curve is a gas spring, not a compressor.** With the 62 cm^3 dead volume the stage"
            f" barely reaches the 10 bar setting: from ambient at 84.69 rad/s the tank {filled}. The spline export"
            " therefore pre-charges the tank to 11 bar absolute, and in that state the stage delivers"
            f" {ten['delivered_mass_per_cycle'] * 1e3:.2g} g per revolution ({100 * ten['volumetric_efficiency']:.2g} %"
            " volumetric efficiency, table above): the piston compresses and re-expands nearly the same gas. The"
            " 10 bar panel of Fig. 5.7 shows the torque of that gas spring, which is why its springless resonance"
            " lies highest.", ""]


#: largest relative difference between the smooth and the switching valves' figures, fixed before running:
#: inside the 200 Pa hysteresis band the switching valve is closed where the smooth one is open by at most
#: 200 Pa / 1 bar (its opening band) = 0.2 % of full opening, for a fraction of the cycle
VALVE_FORM_TOLERANCE = 1e-3
VALVE_FIGURES = ("delivered_mass_per_cycle", "cylinder_gauge_pressure_max", "indicated_work_per_cycle",
                 "discharge_temperature_max", "torque_rms", "work_per_cycle")


#: the valve-forms scenario's (smooth, switching) pairs of variants
VALVE_PAIRS = {"relief 8.7 bar (closed in the first second)": ("smooth", "switching"),
               "relief 2 bar (it opens)": ("smooth-relief-2bar", "switching-relief-2bar")}


def valve_forms(progress: bool = False) -> dict[str, dict]:
    """The smooth and switching valves' runs compared, per pair of variants: per figure (smooth,
    switching, relative difference), the largest difference, and the state events of the switching
    form (in the second, and in the last revolution)."""
    runs = run("valve-forms", progress)
    results = {}
    for label, (smooth_name, switching_name) in VALVE_PAIRS.items():
        smooth, switching = runs[smooth_name], runs[switching_name]
        figures = {k: (smooth.metrics[k], switching.metrics[k], switching.metrics[k] / smooth.metrics[k] - 1)
                   for k in VALVE_FIGURES}
        events = switching.info["events"]["cylinder"]
        window = switching.window
        results[label] = {"figures": figures, "largest": max(abs(d) for _, _, d in figures.values()),
                          "events": events["count"],
                          "events_last_revolution": len([t for t in events["times"]
                                                         if window.start_time <= t < window.end_time])}
    return results


def _valve_forms_section(progress: bool) -> list[str]:
    results = valve_forms(progress)
    md = ["## Valve forms: smooth against switching (`scenarios/compressor/valve-forms.yaml`)", "",
          "The Modelica package has each valve twice: smooth (its static characteristic evaluated continuously,"
          " no events) and switching (an open/closed state with a 200 Pa hysteresis band, switched at FMI state"
          " events the exporter emits from the models' `when` clauses). The first second of the Fig. 5.3 build-up"
          " with both, and the same with the relief valve at 2 bar; the tolerance,"
          f" {VALVE_FORM_TOLERANCE:g} relative, was fixed before running (the band is 0.2 % of the check valves'"
          " 1 bar opening range):", "",
          "| figure (last revolution) | " + " | ".join(f"{label}: smooth | switching | difference" for label in results)
          + " |", "| --- |" + " --- | --- | --- |" * len(results)]
    for name in VALVE_FIGURES:
        cells = [f"{r['figures'][name][0]:.6g} | {r['figures'][name][1]:.6g} | {r['figures'][name][2]:+.2e}"
                 for r in results.values()]
        md.append(f"| {name} | " + " | ".join(cells) + " |")
    md.append("")
    for label, r in results.items():
        verdict = "within" if r["largest"] <= VALVE_FORM_TOLERANCE else "NOT within"
        md.append(f"* {label}: largest difference {r['largest']:.2e}, {verdict} the tolerance; {r['events']} events"
                  f" in the second, {r['events_last_revolution']} in the last revolution.")
    md += ["", "Per revolution each check valve opens and closes once, and each of those indicators crosses back up"
           " (FMI counts crossings in both directions; these switch nothing, though the casadi-generated FMU reports"
           " its states as changed at every event, so the solver restarts there). At 2 bar the relief valve opens"
           " once the tank reaches it and then stays open.", ""]
    return md


def ramp_resonance(ramp: dict) -> dict[str, float]:
    """Table 5.3's quantities of the spring setup from the ramp: the crank speed of the revolution with the
    narrowest rod force (peak to peak) and how much less that is than the springless setup's at that speed."""
    speed, ptp = per_revolution(ramp["resonance"].series, "rod_force", np.ptp)
    conv_speed, conv_ptp = per_revolution(ramp["conventional"].series, "rod_force", np.ptp)
    i = int(np.argmin(ptp))
    return {"resonance_speed_rod_force": float(speed[i]),
            "rod_force_ptp_reduction": float(1.0 - ptp[i] / np.interp(speed[i], conv_speed, conv_ptp))}


#: Table 5.3's rows: label, scenario, springless and spring variants, and the setup whose resonance the
#: row's speed is (Section 5.1.3: 126.4 rad/s is the springless setup's at 1 bar, the others the spring's)
TABLE_5_3_ROWS = (("w/o valves", "table-5.3-no-valves", "conventional", "spring", "spring"),
                  ("0 bar", "table-5.3-valves", "0bar-conventional", "0bar-spring", "spring"),
                  ("1 bar, 126.4 rad/s", "table-5.3-valves", "1bar-126.4-conventional", "1bar-126.4-spring", "conventional"),
                  ("1 bar, 141.8 rad/s", "table-5.3-valves", "1bar-141.8-conventional", "1bar-141.8-spring", "spring"))
#: where the resonance finder looks for the least rod-force swing (crank speed)
TABLE_5_3_BOUNDS = ("10 rad/s", "60 rad/s")


def belt_ratio() -> float:
    """The belt's speed ratio (motor / crank) the prototype's scenarios assume: the VFD ramp's motor FMU's."""
    return float(load(SCENARIOS / "section-5.1.3-vfd-ramp.yaml").scenario.spec.fmus["motor"].parameters["ratio"])


def table_5_3_quantities(ratio: float, progress: bool = False
                         ) -> tuple[dict[str, dict], dict[str, dict[str, dict[str, float]]]]:
    """Table 5.3 from the constant-speed scenarios: their runs ({scenario: {variant: Run}}) and the quantities
    the study computes ({scenario: {variant: {quantity: value}}}): each row's resonance as the motor's
    speed (the belt ratio times the crank speed of the least rod-force swing, found by `tune`), the
    decrease of the swing with the springs at the row's speed, and Section 5.1.3's comparison of the two
    setups each at its own resonance (1 - F_pp(spring, 141.8) / F_pp(springless, 126.4)); `ratio` is
    the belt's (`belt_ratio`)."""
    runs = {name: run(name, progress) for name in dict.fromkeys(row[1] for row in TABLE_5_3_ROWS)}
    extra: dict[str, dict[str, dict[str, float]]] = {name: {} for name in runs}
    for _, name, springless, spring, resonating in TABLE_5_3_ROWS:
        setup = SweepSetup(SCENARIOS / f"{name}.yaml")
        variant = spring if resonating == "spring" else springless
        found = tune(setup, variant, "drive.speed", TABLE_5_3_BOUNDS, objective="rod_force_ptp", xatol=4e-3)
        extra[name].setdefault(variant, {})["resonance_motor_speed"] = ratio * found["optimum"]
        ptp = {v: runs[name][v].metrics["rod_force_ptp"] for v in (springless, spring)}
        extra[name].setdefault(spring, {})["rod_force_ptp_reduction"] = 1.0 - ptp[spring] / ptp[springless]
    valves = runs["table-5.3-valves"]
    extra["table-5.3-valves"]["1bar-141.8-spring"]["rod_force_ptp_vs_springless_at_its_resonance"] = (
        1.0 - valves["1bar-141.8-spring"].metrics["rod_force_ptp"] / valves["1bar-126.4-conventional"].metrics["rod_force_ptp"])
    return runs, extra


def table_5_3(checks: Checks, progress: bool, ratio: float) -> list[str]:
    """Table 5.3's section of the report: its rows beside the model's, the readings of its speeds, and the
    rows into the verdict table; `ratio` is the belt's (`belt_ratio`)."""
    runs, extra = table_5_3_quantities(ratio, progress)
    for name, variants in runs.items():
        checks.add(name, variants, extra[name])
    md = ["## Table 5.3 at constant speed (`scenarios/compressor/table-5.3-*.yaml`)", "",
          f"Each row at its own speed, read as the motor's: the crank turns at omega_r / {ratio:g}. The model's"
          " resonance is the crank speed of the least rod-force swing (peak to peak), times the belt ratio.", "",
          "| row | setup | omega_r: table / model [rad/s] | F_min [N] | F_max [N] | F_pp [N] | decrease of F_pp |",
          "| --- | --- | --- | --- | --- | --- | --- |"]
    published = {name: load_scenario_published(SCENARIOS / f"{name}.yaml") for name in runs}
    for label, name, springless, spring, resonating in TABLE_5_3_ROWS:
        for setup, variant in (("w/o spring", springless), ("w/ spring", spring)):
            m, pub = runs[name][variant].metrics, published[name].get(variant, {})
            q = extra[name].get(variant, {})
            speed = (f"{pub['resonance_motor_speed']:g} / {q['resonance_motor_speed']:.1f}"
                     if "resonance_motor_speed" in q else "")
            cells = [f"{pub[k]:g} / {m[k]:.1f}" for k in ("rod_force_min", "rod_force_max", "rod_force_ptp")]
            decrease = (f"{100 * pub['rod_force_ptp_reduction']:.2f} % / {100 * q['rod_force_ptp_reduction']:.1f} %"
                        if "rod_force_ptp_reduction" in q else "")
            md.append(f"| {label} | {setup} | {speed} | " + " | ".join(cells) + f" | {decrease} |")
    first = runs["table-5.3-no-valves"]
    crank_reading = load(SCENARIOS / "table-5.3-no-valves.yaml").run(
        "conventional", **{"drive.speed": f"{published['table-5.3-no-valves']['spring']['resonance_motor_speed']} rad/s"})
    own = extra["table-5.3-valves"]["1bar-141.8-spring"]["rod_force_ptp_vs_springless_at_its_resonance"]
    md += ["", "(table / model in each cell.) Which speed the table gives is not said. Read as the crank's, the"
           f" springless row without valves would swing {crank_reading.metrics['rod_force_ptp']:.0f} N at"
           f" {published['table-5.3-no-valves']['spring']['resonance_motor_speed']:g} rad/s against the measured"
           f" {published['table-5.3-no-valves']['conventional']['rod_force_ptp']:g} N; read as the motor's"
           f" through the belt ({ratio:g}) it swings {first['conventional'].metrics['rod_force_ptp']:.1f} N: the"
           " table's own forces support the motor reading, which the verdicts use. Section 5.1.3's"
           f" comparison of the two setups each at its own resonance at 1 bar: {100 * own:.1f} % in the model"
           " (published 1.53 %).", ""]
    return md


#: Fig. 5.4's readings: what "M = 1.5 kg" is (the slider's mass m3 it gives), the rod's centre of mass
#: (Table 5.2 gives none) and what "resonance" is; the first of each is the one the text supports
M_READINGS = (("M is the slider: crosshead, push rod and piston (Section 5.1.1)", "1.5 kg"),
              ("M is the reciprocating mass m2 + m3 of Eq. 2.61", "1.35 kg"),
              ("M is the crosshead alone ('varied' in Table 5.2), + 0.25 + 0.25 kg", "2.0 kg"))
ROD_COM_READINGS = (("mid-length", "84 mm"), ("a third from the crank pin", "56 mm"))
RESONANCE_READINGS = (("least RMS torque (Section 2.5, Table 2.3)", "torque_rms"), ("least peak torque", "torque_peak"))


def fig_5_4_readings(setup) -> list[str]:
    """Fig. 5.4's resonant speed and Fig. 5.6's peak powers under every defensible reading of the text,
    with the one the text supports first: the verdict (the scenario's published rows) follows that one."""
    lines = ["### Fig. 5.4 read every defensible way", "",
             "The caption gives M = 1.5 kg and two 6.25 kN/m springs; Table 5.2 lists the crosshead as 'varied' and "
             "the piston and push rod at 0.25 kg each, and gives no centre of mass for the rod. The resonant speed "
             "and the peak powers at the published speed under each reading:", "",
             "| M | rod centre of mass | resonance | resonant speed [rad/s] | vs published |", "| --- | --- | --- | --- | --- |"]
    from ...scenario import load_scenario
    scenario = load_scenario(setup.path)
    published = scenario.spec.published["resonance"]["resonant_speed"]
    allowance = (published.rounding or 0.005) + scenario.spec.published_tolerance * published.value
    within = []
    for m_label, m3 in M_READINGS:
        for com_label, com in ROD_COM_READINGS:
            for r_label, objective in RESONANCE_READINGS:
                found = tune(setup, "resonance", "drive.speed", ("40 rad/s", "120 rad/s"), objective,
                             fixed=(("mechanism.slider.mass", m3), ("mechanism.rod.com", com)))
                lines.append(f"| {m_label} ({m3}) | {com_label} ({com}) | {r_label} | {found['optimum']:.2f} | "
                             f"{100 * (found['optimum'] / published.value - 1):+.1f} % |")
                if abs(found["optimum"] - published.value) <= allowance:
                    within.append(f"M {m3}, rod centre {com}, {objective}")
    peaks = {v: scenario.spec.published[v]["power_peak"].value for v in ("resonance", "conventional")}
    lines += ["", f"| M | peak power with springs [W] (about {peaks['resonance']:g}) | without [W] (about "
              f"{peaks['conventional']:g}) |", "| --- | --- | --- |"]
    cycle = load(setup.path)
    for m_label, m3 in M_READINGS:
        powers = {v: cycle.run(v, **{"mechanism.slider.mass": m3}).metrics["power_peak"] for v in peaks}
        lines.append(f"| {m_label} ({m3}) | " + " | ".join(f"{powers[v]:.0f} ({100 * (powers[v] / peaks[v] - 1):+.0f} %)"
                                                          for v in peaks) + " |")
    lines += ["", "The text supports the first reading of each: Section 5.1.1 models crosshead, push rod and piston "
              "together as the slider, whose mass the caption's M gives; the dissertation's resonance is the least RMS "
              "torque (Section 2.5 minimises it); and a rod without a stated centre of mass is taken at mid-length. The "
              "scenario's published rows are judged on that reading (first row of the table). Within the published "
              f"row's allowance ({allowance:.2f} rad/s) land: {'; '.join(within) if within else 'none'}; none of them is "
              "the supported reading, so none is taken (that would be a fit of an unstated parameter).", ""]
    return lines


def build(out: Path, progress: bool = True) -> StudyReport:
    """Run the study and write out/README.md with its figures; returns it and the study's verdicts."""
    pyplot = plt()
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    checks = Checks("compressor", SCENARIOS)
    md = ["# Compressor study (Section 5.1)", "",
          "Generated by `cosim study compressor` from the scenarios in `scenarios/compressor/`. Conventional"
          " setup (no spring) in red, resonance setup (springs) in blue throughout.", ""]

    # Fig. 5.3: pressure build-up and the piston force cycle
    build_up = run("fig-5.3-pressure-build-up", progress)["base"]
    s = build_up.series
    fig, (a, b, pv) = pyplot.subplots(1, 3, figsize=(15, 3.8))
    a.plot(s["time"], (s["cylinder.p_cyl"] - P_AMB) / BAR, lw=0.6, label="cylinder")
    a.plot(s["time"], (s["cylinder.p_tank"] - P_AMB) / BAR, lw=1.5, label="tank")
    a.set(xlabel="time [s]", ylabel="pressure [bar gauge]", title="Fig. 5.3a: pressure build-up")
    a.legend()
    angle, force = last_cycle(build_up, "cylinder.F_piston")
    b.plot(angle, -force)
    b.set(xlabel="crank angle [deg, 0 = TDC]", ylabel="gas force on the piston towards the crank [N]",
          title="Fig. 5.3b: piston force over the last revolution")
    _, volume = last_cycle(build_up, "cylinder.V_cyl")
    _, pressure = last_cycle(build_up, "cylinder.p_cyl")
    pv.plot(volume * 1e6, pressure / BAR)
    pv.set(xlabel="cylinder volume [cm^3]", ylabel="cylinder pressure [bar abs]", title="p-V diagram, last revolution")
    for ax in (a, b, pv):
        ax.grid(alpha=0.3)
    md += ["## Pressure build-up and piston force (Fig. 5.3)", "", f"![Fig. 5.3]({save(fig, out / 'fig-5.3.png')})", "",
           "Relief valve at 8.7 bar, 84.69 rad/s, dead volume 62 cm^3 (the 0.62 L of Table 5.1 cannot exceed"
           " 1.71 bar absolute; see the notes below). Suction opens after re-expansion, compression follows"
           " from BDC (180 deg), discharge until TDC.", ""]
    filled = s["cylinder.p_tank"] - P_AMB >= 8.6 * BAR
    fill = float(s["time"][np.argmax(filled)]) if np.any(filled) else float("nan")
    checks.add("fig-5.3-pressure-build-up", {"base": build_up}, {"base": {"tank_fill_time": fill}})
    md += _figures_table(build_up)

    # Figs. 5.4-5.6: unloaded map and cycle at resonance
    setup = SweepSetup(SCENARIOS / "fig-5.4-5.6-torque-speed.yaml")
    points = setup.points({"drive.speed": parse_values("10:150:1 rad/s")})
    results = run_points(setup, points, progress=progress)
    fig, axes = pyplot.subplots(1, 3, figsize=(14, 3.8))
    for variant in ("conventional", "resonance"):
        rows = [r for r in results if r.point.variant == variant and r.error is None]
        w = [r.parameters["drive.speed"] for r in rows]
        c = VARIANT_COLOURS[variant]
        axes[0].fill_between(w, [r.metrics["torque_min"] for r in rows], [r.metrics["torque_max"] for r in rows],
                             color=c, alpha=0.3, label=f"{variant}: torque range")
        axes[0].plot(w, [r.metrics["torque_rms"] for r in rows], color=c, label=f"{variant}: RMS")
        axes[1].plot(w, [r.metrics["power_peak"] for r in rows], color=c, label=f"{variant}: peak")
        axes[1].plot(w, [r.metrics["power_positive_mean"] for r in rows], color=c, ls="--", label=f"{variant}: mean positive")
    axes[0].set(xlabel="crank speed [rad/s]", ylabel="input torque [N m]", title="Fig. 5.4: torque vs speed")
    axes[1].set(xlabel="crank speed [rad/s]", ylabel="input power [W]", title="Fig. 5.6: positive power demand")
    res = tune(setup, "resonance", "drive.speed", ("40 rad/s", "120 rad/s"))
    cycle = run("fig-5.4-5.6-torque-speed", progress)
    for variant, r in cycle.items():
        angle, torque = last_cycle(r, "torque")
        axes[2].plot(angle, torque, color=VARIANT_COLOURS[variant], label=f"{variant}: torque")
        axes[2].plot(angle, torque * 84.69 / 100, color=VARIANT_COLOURS[variant], ls=":", label=f"{variant}: power / 100 W")
    axes[2].set(xlabel="crank angle [deg]", ylabel="torque [N m], power [100 W]", title="Fig. 5.5: one cycle at 84.69 rad/s")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    md += ["## Unloaded torque and power vs speed (Figs. 5.4-5.6)", "", f"![Figs. 5.4-5.6]({save(fig, out / 'fig-5.4-5.6.png')})", "",
           f"M = 1.5 kg, two 6.25 kN/m springs in parallel (12.5 kN/m), no dissipation. The resonance finder gives"
           f" {res['optimum']:.2f} rad/s; Eq. 2.3 with m2 + m3 = 1.65 kg gives {res['estimate']:.2f} rad/s (the"
           " slider-crank's resonance lies below it, Section 2.2).", ""]
    checks.add("fig-5.4-5.6-torque-speed", cycle, {"resonance": {"resonant_speed": res["optimum"]}})
    md += fig_5_4_readings(setup)

    # Fig. 5.7: loaded maps from the force splines
    setup7 = SweepSetup(SCENARIOS / "fig-5.7-loaded.yaml")
    results7 = run_points(setup7, setup7.points({"drive.speed": parse_values("10:200:2 rad/s")}), progress=progress)
    fig, axes = pyplot.subplots(1, 4, figsize=(15, 3.6), sharey=True)
    table = ["| relief setting | resonant speed without springs | with springs | RMS torque there, without / with |",
             "| --- | --- | --- | --- |"]
    for ax, pressure in zip(axes, ("2.5", "5", "7.5", "10")):
        tuned = {}
        for kind in ("conventional", "resonance"):
            variant = f"{pressure}bar-{kind}"
            rows = [r for r in results7 if r.point.variant == variant and r.error is None]
            ax.plot([r.parameters["drive.speed"] for r in rows], [r.metrics["torque_rms"] for r in rows],
                    color=VARIANT_COLOURS[kind], label=kind)
            tuned[kind] = tune(setup7, variant, "drive.speed", ("20 rad/s", "200 rad/s"))
            ax.axvline(tuned[kind]["optimum"], color=VARIANT_COLOURS[kind], ls=":", lw=0.8)
        ax.set(title=f"Fig. 5.7: {pressure} bar", xlabel="crank speed [rad/s]")
        ax.grid(alpha=0.3)
        table.append(f"| {pressure} bar | {tuned['conventional']['optimum']:.1f} rad/s | {tuned['resonance']['optimum']:.1f} rad/s"
                     f" | {tuned['conventional']['value']:.2f} / {tuned['resonance']['value']:.2f} N m |")
    axes[0].set_ylabel("RMS input torque [N m]")
    axes[0].legend(fontsize=7)
    md += ["## Loaded torque maps (Fig. 5.7)", "", f"![Fig. 5.7]({save(fig, out / 'fig-5.7.png')})", "",
           "M = 3 kg, piston force from the splines exported from the compressor-stage FMU (`cosim force-spline`)."
           " The air compression acts as a spring: the springless setup has its own resonance, and at its own"
           " resonant speed each setup needs about the same RMS torque, as Section 5.1.2 states.", "", *table, ""]
    exports = run("force-splines", progress)
    md += ["What the stage does at the operating points the splines were exported from (84.69 rad/s, tank"
           " pre-charged to the relief setting; `cosim force-spline` refuses an operating point below 1 %"
           " volumetric efficiency unless given `--allow-no-delivery`):", "",
           "| relief setting | delivered per revolution | volumetric efficiency | indicated work | discharge temperature |",
           "| --- | --- | --- | --- | --- |"]
    for variant, r in exports.items():
        m = r.metrics
        md.append(f"| {variant.removeprefix('relief-')} | {m['delivered_mass_per_cycle'] * 1e3:.3g} g |"
                  f" {100 * m['volumetric_efficiency']:.2g} % | {m['indicated_work_per_cycle']:.3g} J |"
                  + (f" {m['discharge_temperature_max']:.0f} K |" if "discharge_temperature_max" in m
                     else " - (nothing discharged) |"))
    md += _gas_spring_paragraph(exports)

    # the hand-off: spline vs coupled
    hand_off = run("spline-vs-coupled", progress)
    scenario = load(SCENARIOS / "spline-vs-coupled.yaml")
    off = {v: scenario.run(v, **OFF_SPEED).metrics for v in ("coupled", "spline")}
    md += ["## The Amesim-to-ADAMS hand-off (Section 5.1.2)", "",
           "A force spline is the piston force of one operating point. At the export speed the spline-driven"
           " mechanism equals the coupled one; off that speed (63.5 rad/s, M = 3 kg, the 5 bar spline) the air's"
           " state differs (valve timing, re-expansion) and the hand-off is no longer exact:", "",
           "| metric | coupled, 84.69 rad/s | spline | difference | coupled, 63.5 rad/s, 3 kg | spline | difference |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for metric in ("torque_peak", "torque_rms", "work_per_cycle", "joint_B_peak"):
        c, sp = hand_off["coupled"].metrics[metric], hand_off["spline"].metrics[metric]
        co, so = off["coupled"][metric], off["spline"][metric]
        md.append(f"| {metric} | {c:.4g} | {sp:.4g} | {100 * (sp - c) / c:+.3f} % | {co:.4g} | {so:.4g} |"
                  f" {100 * (so - co) / co:+.2f} % |")
    md.append("")

    # Section 5.1.3: VFD ramp, and Table 5.3 at constant speed
    ramp = run("section-5.1.3-vfd-ramp", progress)
    on_ramp, ratio = ramp_resonance(ramp), belt_ratio()
    fig, ax = pyplot.subplots(figsize=(7, 3.8))
    for variant, r in ramp.items():
        speed, peak_to_peak = per_revolution(r.series, "rod_force", np.ptp)
        ax.plot(speed, peak_to_peak,
                color=VARIANT_COLOURS[variant], label=variant)
    ax.set(xlabel="crank speed [rad/s]", ylabel="rod force, peak to peak per revolution [N]",
           title="Fig. 5.9 / Table 5.3: induction-motor ramp, relief 1 bar")
    ax.grid(alpha=0.3)
    ax.legend()
    md += ["## Induction motor on a VFD ramp (Section 5.1.3)", "", f"![Section 5.1.3]({save(fig, out / 'section-5.1.3.png')})", "",
           f"M = 3.9 kg, k_eq = 2.5 kN/m, belt ratio {ratio:g} (not given), VFD 5-40 Hz at 2 Hz/s. The spring"
           f" setup's rod force swings least at {on_ramp['resonance_speed_rod_force']:.1f} rad/s of the crank"
           f" ({100 * on_ramp['rod_force_ptp_reduction']:.1f} % less than the springless setup's there); sqrt(k_eq / M)"
           f" = {np.sqrt(2500 / 3.9):.1f} rad/s. Table 5.3's rows are compared at constant speed below. The induction"
           " motor's R_s, R_r, L_sigma, pole pairs, voltage and the belt ratio are assumptions"
           " (docs/drive-assumptions.md gives each with its datasheet range).", ""]
    md += table_5_3(checks, progress, ratio)

    md += _gas_properties_section(build_up, exports)
    md += _valve_forms_section(progress)
    md += energy_section(SCENARIOS, ["section-5.1.3-vfd-ramp"], out, progress)  # Figs. 5.4-5.6: lossless, 0 saved
    md += checks.table()
    md += ["## Interpretations and deviations", "",
           "* Dead volume: Table 5.1's 0.62 L exceeds the swept volume (0.283 L); the cylinder could then reach only"
           " 1.013 (0.903 / 0.62)^1.4 = 1.71 bar absolute. Any dead volume below about 70 cm^3 lets the"
           " compression reach the 9.85 bar absolute of Fig. 5.3; 62 cm^3 (0.062 L, a decimal slip) is used.",
           "* Pressures of Fig. 5.3 and the relief settings are gauge (Amesim's reference pressure is 1.013 barA,"
           " Table 5.1 component 16): 8.84 bar x the 60 mm bore = 2500 N is the published peak force.",
           "* Fig. 5.4's 84.69 rad/s follows from two springs of 6.25 kN/m in parallel with M = 1.5 kg as the whole"
           " slider: sqrt(12500 / 1.65) = 87.0 rad/s, shifted by the rod's rotation to the model's resonance.",
           "* Fig. 5.6's 300 W and 1400 W are the peak instantaneous positive power, not its cycle mean.",
           "* The tank fill time differs because the Amesim prime mover's speed is not given."]
    path = write_study_page(out, md, TITLE, time.perf_counter() - started)
    return checks.report(path)
