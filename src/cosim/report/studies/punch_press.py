"""Section 5.2 punch press study: run the committed scenarios and write a Markdown report with PNG plots.

`cosim study punch_press --out reports/punch_press` (about a minute on 2 cores).
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path

import numpy as np

from ...plotting import colour
from ..pages import write_study_page
from .common import Checks, StudyReport, energy_section, last_cycle, per_revolution, plt, run_scenario, save, scenarios_dir

TITLE = "Punch press study (Section 5.2)"
SCENARIOS = scenarios_dir("punch_press")
run = partial(run_scenario, SCENARIOS)


def _envelope(r):
    speed, low = per_revolution(r.series, "torque", np.min)
    return speed, low, per_revolution(r.series, "torque", np.max)[1]

def narrowest_speed(r) -> float:
    """The crank speed [rad/s] of the revolution whose input-torque range (max - min) is the smallest in a
    ramp run: where the spring cancels the reciprocating inertia best (Fig. 5.12's 'narrow region')."""
    speed, low, high = _envelope(r)
    return float(speed[int(np.argmin(high - low))])


#: where the punch breaks through, above BDC [m]: Table 5.8 does not say
BLANKING_POSITIONS = (0.0, 0.002, 0.004, 0.006, 0.008, 0.010, 0.015, 0.020, 0.030, 0.040)


def blanking_position(progress: bool) -> tuple[list, list[str]]:
    """How Table 5.8's values depend on where the blanking curve sits in the stroke (not given): both
    setups over BLANKING_POSITIONS; the position at which the conventional peak torque is the published
    one (a one-parameter reading, fitted on it), and the resonance values at that position beside theirs."""
    from ...analysis.sweep import SweepPoint, SweepSetup, run_points
    from ...scenario import load_scenario
    from ..published import Row
    path = SCENARIOS / "table-5.8-punching.yaml"
    setup, scenario = SweepSetup(path), load_scenario(path)
    published = scenario.spec.published
    points = [SweepPoint(v, (("load.before_bdc", b),)) for v in ("conventional", "resonance") for b in BLANKING_POSITIONS]
    results = run_points(setup, points, progress=False)
    n = len(BLANKING_POSITIONS)
    metrics = {v: [r.metrics for r in results[i * n:(i + 1) * n]] for i, v in enumerate(("conventional", "resonance"))}
    peaks = np.array([m["torque_peak"] for m in metrics["conventional"]])
    target = published["conventional"]["torque_peak"].value
    position = float(np.interp(target, peaks, BLANKING_POSITIONS))  # the peak rises with the lever
    fitted = f"load.before_bdc = {position * 1e3:.2f} mm (on the conventional peak torque)"
    at = {v: SweepPoint(v, (("load.before_bdc", position),)) for v in ("conventional", "resonance")}
    found = dict(zip(at, run_points(setup, list(at.values()), progress=False)))
    rows = []
    for variant, values in published.items():
        for metric, p in values.items():
            expect = "fitted" if (variant, metric) == ("conventional", "torque_peak") else "deviates"
            rows.append(Row(scenario.name, f"{variant} @ {position * 1e3:.1f} mm", metric, p.value,
                            found[variant].metrics.get(metric), p.rounding or 0.0, scenario.spec.published_tolerance,
                            expect, fitted=fitted if expect == "fitted" else None,
                            cause="" if expect == "fitted" else
                            "with the punch placed where the conventional peak torque is the published one, the other "
                            "values still differ: the blanking curve's shape of Fig. 5.17 is read off the figure, not "
                            "given, and the text does not say how its work is spread",
                            where="Table 5.8, blanking position read off the conventional peak", computed_by="punch_press",
                            reading=p.reading))
    md = ["Where the punch breaks through is not given; the peak torques depend on it strongly (the crank's lever "
          "grows away from BDC), the net work not at all:", "",
          "| above BDC | conventional peak / RMS / work+ / net | resonance peak / RMS / work+ / net |", "| --- | --- | --- |"]
    for b, mc, mr in zip(BLANKING_POSITIONS, metrics["conventional"], metrics["resonance"]):
        md.append(f"| {b * 1e3:.0f} mm | {mc['torque_peak']:.1f} N m / {mc['torque_rms']:.2f} / {mc['work_positive_per_cycle']:.2f} J / "
                  f"{mc['work_per_cycle']:.2f} J | {mr['torque_peak']:.1f} N m / {mr['torque_rms']:.2f} / "
                  f"{mr['work_positive_per_cycle']:.2f} J / {mr['work_per_cycle']:.2f} J |")
    net = [m["work_per_cycle"] for v in metrics.values() for m in v]
    w_conv, w_res = published["conventional"]["work_positive_per_cycle"].value, published["resonance"]["work_positive_per_cycle"].value
    md += ["", f"The published conventional peak ({target:g} N m) puts the punch {position * 1e3:.2f} mm above BDC; there "
           f"the resonance peak is {found['resonance'].metrics['torque_peak']:.1f} N m (published "
           f"{published['resonance']['torque_peak'].value:g}). The net work per cycle is the punching work at every "
           f"position ({min(net):.2f}-{max(net):.2f} J), so the published {w_conv:g} and {w_res:g} J cannot be it: they "
           "are work the drive delivers without taking any back (Eq. 3.13), which is "
           f"{found['conventional'].metrics['work_positive_per_cycle']:.1f} and "
           f"{found['resonance'].metrics['work_positive_per_cycle']:.1f} J here.", ""]
    return rows, md


def two_parameter_rows(const: dict) -> list:
    """The two-parameter reading of Tables 5.5-5.6 (variant resonance-two-parameter) against the published
    resonance values (those of resonance-published: one place), and its natural frequency against Fig.
    5.12's resonance speed (the ramp scenario's published value)."""
    from ...scenario import load_scenario
    from ..published import Row
    scenario = load_scenario(SCENARIOS / "table-5.5-5.6-constant-speed.yaml")
    ramp = load_scenario(SCENARIOS / "fig-5.12-5.13-ramp.yaml")
    run = const["resonance-two-parameter"]
    spring = run.info["natural_frequency_estimate"]
    fitted = "spring.stiffness = 15216.8 N/m, spring.preload = 297.89 N (least squares on the 14 values)"
    rows = []
    for metric, p in scenario.spec.published["resonance-published"].items():
        rows.append(Row(scenario.name, "resonance-two-parameter", metric, p.value, run.metrics.get(metric),
                        p.rounding or 0.0, scenario.spec.published_tolerance, "fitted", fitted=fitted,
                        where="Tables 5.5-5.6, two-parameter reading", computed_by="punch_press", reading=p.reading))
    speed = ramp.spec.published["resonance"]["narrow_region_speed"]
    rows.append(Row(scenario.name, "resonance-two-parameter", "natural_frequency_estimate", speed.value, spring,
                    speed.rounding or 0.0, scenario.spec.published_tolerance, "not reproducible",
                    cause=("the spring that reproduces all 14 resonance values has its natural frequency at "
                           f"{spring:.2f} rad/s, the text and Fig. 5.12 put the resonance at 17.1 rad/s: the "
                           "published values contradict each other under this model"),
                    where="Fig. 5.12 vs Tables 5.5-5.6", computed_by="punch_press", reading=speed.reading))
    return rows


#: conventional -> resonance variant pairs of Table 5.9 whose saving is compared
SAVINGS = (("conventional", "resonance"), ("conventional-punching", "resonance-punching"))


def saving_rows(servo: dict) -> list:
    """Table 5.9's saving of mean per-phase power by the spring (conventional minus resonance), the
    published difference from the scenario's own published values (one place), the simulated one from
    the runs. Allowance: the two values' printed rounding plus the model tolerance of the difference."""
    from ...scenario import load_scenario
    from ..published import Row
    scenario = load_scenario(SCENARIOS / "table-5.9-servo.yaml")
    published = scenario.spec.published
    metric = "electrical_power_per_phase_mean"
    rows = []
    for conv, res in SAVINGS:
        p_conv, p_res = published[conv][metric], published[res][metric]
        simulated = servo[conv].metrics[metric] - servo[res].metrics[metric]
        rows.append(Row(scenario.name, res, f"{metric}_saving", p_conv.value - p_res.value, simulated,
                        (p_conv.rounding or 0.0) + (p_res.rounding or 0.0), scenario.spec.published_tolerance,
                        "deviates",
                        cause=("the saving the spring makes cancels the prototype's constant losses, not those that grow "
                               "with the current: the motor's copper and the drive's conduction losses fall with the "
                               "smaller torque at resonance, and the servo model's loss parameters are assumptions "
                               "(docs/drive-assumptions.md)"),
                        where="Table 5.9 (conventional minus resonance)", computed_by="punch_press",
                        reading=p_conv.reading))
    return rows


def build(out: Path, progress: bool = True) -> StudyReport:
    pyplot = plt()
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    checks = Checks("punch_press", SCENARIOS)
    md = ["# Punch press study (Section 5.2)", "",
          "Generated by `cosim study punch_press` from `scenarios/punch_press/`. Conventional (no spring) in red,"
          " resonance (springs with the Eq. 2.61 preload) in blue.", ""]

    ramp = run("fig-5.12-5.13-ramp", progress)
    fig, axes = pyplot.subplots(1, 2, figsize=(12, 3.8), sharey=True)
    for ax, variants, title in ((axes[0], ("conventional", "resonance"), "Fig. 5.12: no gravity"),
                                (axes[1], ("gravity-conventional", "gravity-without-preload", "gravity-with-preload"),
                                 "Fig. 5.13: gravity along the slider axis")):
        for v in variants:
            speed, low, high = _envelope(ramp[v])
            ax.fill_between(speed, low, high, color=colour(v), alpha=0.35, label=v)
        ax.set(xlabel="crank speed [rad/s]", title=title)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    axes[0].set_ylabel("input torque range per revolution [N m]")
    narrow = {v: narrowest_speed(ramp[v]) for v in ("resonance", "gravity-with-preload", "gravity-without-preload")}
    range_of = {}
    for v in narrow:
        _, low, high = _envelope(ramp[v])
        range_of[v] = float(np.min(high - low))
    md += ["## Speed ramp (Figs. 5.12-5.13)", "", f"![Figs. 5.12-5.13]({save(fig, out / 'fig-5.12-5.13.png')})", "",
           f"Ramp of 1 rad/s^2. The spring setup's torque range is narrowest in the revolution at "
           f"{narrow['resonance']:.2f} rad/s ({range_of['resonance']:.3g} N m; the text: near 17.1 rad/s, the tuning "
           f"speed sqrt(k / m)); under gravity with the Eq. 2.61 preload at {narrow['gravity-with-preload']:.2f} rad/s "
           f"({range_of['gravity-with-preload']:.3g} N m), without it the narrowest range is "
           f"{range_of['gravity-without-preload']:.3g} N m.", ""]
    checks.add("fig-5.12-5.13-ramp", ramp, {"resonance": {"narrow_region_speed": narrow["resonance"]}})

    const = run("table-5.5-5.6-constant-speed", progress)
    fig, axes = pyplot.subplots(1, 3, figsize=(14, 3.8))
    for v, r in const.items():
        angle, torque = last_cycle(r, "torque")
        axes[0].plot(angle, torque, color=colour(v), label=v)
        for ax, j in ((axes[1], "A"), (axes[2], "C")):
            _, fx = last_cycle(r, f"joint_{j}_x")
            _, fy = last_cycle(r, f"joint_{j}_y")
            ax.plot(angle, np.hypot(fx, fy), color=colour(v), label=v)
    axes[0].set(xlabel="crank angle [deg]", ylabel="input torque [N m]", title="Fig. 5.14: 17.1 rad/s")
    axes[1].set(xlabel="crank angle [deg]", ylabel="|F| [N]", title="Fig. 5.15: joint A (crank-frame)")
    axes[2].set(xlabel="crank angle [deg]", ylabel="|F| [N]", title="Fig. 5.15: joint C (slider-rod)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    md += ["## Constant 17.1 rad/s (Table 5.5, Table 5.6, Figs. 5.14-5.15)", "",
           f"![Figs. 5.14-5.15]({save(fig, out / 'fig-5.14-5.15.png')})", "",
           "| setup | peak torque | RMS torque | joint A RMS | joint B RMS | joint C RMS | joint D RMS |",
           "| --- | --- | --- | --- | --- | --- | --- |"]
    for v, r in const.items():
        m = r.metrics
        md.append(f"| {v} | {m['torque_peak']:.2f} N m | {m['torque_rms']:.2f} N m | "
                  + " | ".join(f"{m[f'joint_{j}_rms']:.1f} N" for j in "ABCD") + " |")
    md.append("")
    checks.add("table-5.5-5.6-constant-speed", const)
    two = two_parameter_rows(const)
    checks.rows += two
    worst = max(abs(r.deviation) for r in two if r.metric != "natural_frequency_estimate")
    nf = next(r for r in two if r.metric == "natural_frequency_estimate")
    md += [f"A two-parameter reading (spring stiffness and preload, least squares on all 14 resonance values of "
           f"Tables 5.5-5.6) reproduces every one within {worst:.1%}, but its natural frequency is "
           f"{nf.simulated:.2f} rad/s against the {nf.published:g} rad/s of the text and Fig. 5.12: under this "
           "model the published resonance values and the published resonance speed contradict each other.", ""]

    fric = run("table-5.7-friction", progress)
    md += ["## Joint friction (Table 5.7)", "", "| case | peak torque conv / res | RMS conv / res | work per cycle conv / res |",
           "| --- | --- | --- | --- |"]
    for case in "abc":
        c, r = fric[f"{case}-conventional"].metrics, fric[f"{case}-resonance"].metrics
        md.append(f"| {case} | {c['torque_peak']:.2f} / {r['torque_peak']:.2f} N m | {c['torque_rms']:.2f} / {r['torque_rms']:.2f} N m"
                  f" | {c['work_per_cycle']:.2f} / {r['work_per_cycle']:.2f} J |")
    md.append("")
    checks.add("table-5.7-friction", fric)

    punch = run("table-5.8-punching", progress)
    fig, ax = pyplot.subplots(figsize=(7, 3.8))
    for v, r in punch.items():
        angle, torque = last_cycle(r, "torque")
        ax.plot(angle, torque, color=colour(v), label=v)
    ax.set(xlabel="crank angle [deg, 180 = ram bottom]", ylabel="input torque [N m]", title="Fig. 5.18: punching at 17.1 rad/s")
    ax.grid(alpha=0.3)
    ax.legend()
    md += ["## Punching (Table 5.8, Figs. 5.17-5.18)", "", f"![Fig. 5.18]({save(fig, out / 'fig-5.18.png')})", ""]
    c, r = punch["conventional"].metrics, punch["resonance"].metrics
    md += ["| setup | peak torque | RMS torque | net work per cycle | positive-only work (Eq. 3.13) |",
           "| --- | --- | --- | --- | --- |"]
    for v, m in (("conventional", c), ("resonance", r)):
        md.append(f"| {v} | {m['torque_peak']:.1f} N m | {m['torque_rms']:.2f} N m | {m['work_per_cycle']:.2f} J |"
                  f" {m['work_positive_per_cycle']:.2f} J |")
    md.append("")
    checks.add("table-5.8-punching", punch)
    position_rows, position_md = blanking_position(progress)
    checks.rows += position_rows
    md += position_md

    servo = run("table-5.9-servo", progress)
    fig, ax = pyplot.subplots(figsize=(7, 3.8))
    for v, rr in servo.items():
        angle, power = last_cycle(rr, "servo.P_el")
        ax.plot(angle, power, color=colour(v.replace("-punching", "")), ls="--" if "punching" in v else "-", label=v)
    ax.set(xlabel="crank angle [deg]", ylabel="mains active power [W]", title="Fig. 5.22 / Table 5.9: servo drive at 1787 rpm")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    md += ["## Servo drive (Table 5.9, Fig. 5.22)", "", f"![Table 5.9]({save(fig, out / 'table-5.9.png')})", "",
           "Table 5.9 is the measured active power of one phase (L1) of the prototype's feed; the model's mains power"
           " P_el is the total, so the comparison uses P_el / 3 (`electrical_power_per_phase_*`, a balanced feed).", "",
           "| setup | mean power, all phases | RMS, all phases | mean per phase | RMS per phase |",
           "| --- | --- | --- | --- | --- |"]
    for v, rr in servo.items():
        m = rr.metrics
        md.append(f"| {v} | {m['electrical_power_mean']:.1f} W | {m['electrical_power_rms']:.1f} W | "
                  f"{m['electrical_power_per_phase_mean']:.1f} W | {m['electrical_power_per_phase_rms']:.1f} W |")
    md.append("")
    checks.add("table-5.9-servo", servo)
    savings = saving_rows(servo)
    checks.rows += savings
    md += ["Like with like: the power meter shows the mean of u i over its window (Eq. 5.10), so the mean is the "
           "comparable figure; the prototype's unmodelled losses (about 200 W) cancel in the saving the spring "
           "makes, conventional minus resonance:", "",
           "| load | measured saving (mean per phase) | cosim | verdict |", "| --- | --- | --- | --- |",
           *[f"| {r.variant} | {r.published:.1f} W | {r.simulated:.2f} W | {r.verdict} |" for r in savings], ""]
    md += energy_section(SCENARIOS, ["table-5.8-punching", "table-5.9-servo"], out, progress)
    md += checks.table()
    md += ["## Assumptions", "",
           "* Gravity along the slider axis towards the crank, crank centre of mass 4.5 mm from the axis, rod inertia"
           " Ixx: together they reproduce the conventional Tables 5.5 and 5.6 within 1 %.",
           "* Spring 13015 N/m = (m2 + m3) 17.1^2, force-free at mid-stroke; belt ratio 10.9 for the servo runs.",
           "* Every servo-drive parameter the dissertation does not give (speed-loop gains, torque limit, torque"
           " constant, winding resistance, inverter efficiency, the 20 W standby loss, bus capacitor, rectifier,"
           " braking chopper, belt ratio) is an assumption; docs/drive-assumptions.md lists each with the datasheet"
           " range it comes from. The prototype's ~200 W of friction and motor losses are not modelled."]
    path = write_study_page(out, md, TITLE, time.perf_counter() - started)
    return checks.report(path)
