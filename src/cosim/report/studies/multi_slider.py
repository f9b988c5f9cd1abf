"""Section 3.10 study: multi-slider machines. Fig. 3.26 (four slider-cranks or Scotch-yokes in line or
horizontally opposed, adjacent throws 180 deg apart, ramp, with and without 1250 N/m springs) and a
two-cylinder compressor (opposed and 90 deg V, one CompressorStage FMU per cylinder) beside one cylinder.

`cosim study multi_slider --out reports/multi_slider` (about 10 s).
"""

from __future__ import annotations

import time
from functools import partial
from pathlib import Path

import numpy as np

from ...plotting import colour
from ..pages import write_study_page
from .common import Checks, StudyReport, energy_section, per_revolution, plt, run_scenario, save, scenarios_dir

TITLE = "Multi-slider machines (Section 3.10, Fig. 3.26)"
SCENARIOS = scenarios_dir("multi_slider")
run = partial(run_scenario, SCENARIOS)
FIG_3_26 = tuple(f"fig-3.26-{layout}-{kind}" for kind in ("slider-crank", "scotch-yoke")
                 for layout in ("in-line", "opposed"))


def torque_range(r) -> tuple[np.ndarray, np.ndarray]:
    """Per crank revolution of a ramp run: mean speed [rad/s] and input-torque range max - min [N m]."""
    speed, low = per_revolution(r.series, "torque", np.min)
    return speed, per_revolution(r.series, "torque", np.max)[1] - low


def resonance(runs: dict) -> dict[str, float]:
    """Fig. 3.26's reading: the revolution where the spring setup's torque range is narrowest (its
    resonance), that range, the springless setup's range there, and the reduction [%]."""
    speed, spring = torque_range(runs["resonance"])
    i = int(np.argmin(spring))
    bare = float(np.interp(speed[i], *torque_range(runs["conventional"])))
    return {"resonance_speed": float(speed[i]), "torque_range_resonance": float(spring[i]),
            "torque_range_conventional": bare, "torque_range_reduction": 100 * (1 - float(spring[i]) / bare)}


def fig_3_26(pyplot, out: Path, checks: Checks, progress: bool) -> list[str]:
    fig, axes = pyplot.subplots(2, 2, figsize=(12, 7), sharex=True)
    md = ["## Fig. 3.26: four sliders in line and opposed", "",
          "Four Table 2.1 units on one shaft, ramp 0-50 rad/s at 1 rad/s^2, no friction, load or gravity; springs "
          "of 1250 N/m on every slider (blue) or none (red). The resonance is read as the text does: the revolution "
          "where the spring setup's input-torque range is narrowest.", "",
          "| scenario | resonance [rad/s] | torque range with springs [N m] | without [N m] | reduction |",
          "| --- | --- | --- | --- | --- |"]
    for ax, name in zip(axes.flat, FIG_3_26):
        runs = run(name, progress)
        found = resonance(runs)
        checks.add(name, runs, {"resonance": found})
        md.append(f"| {name} | {found['resonance_speed']:.2f} | {found['torque_range_resonance']:.3g} | "
                  f"{found['torque_range_conventional']:.3g} | {found['torque_range_reduction']:.1f} % |")
        for variant, r in runs.items():
            speed, low = per_revolution(r.series, "torque", np.min)
            high = per_revolution(r.series, "torque", np.max)[1]
            ax.fill_between(speed, low, high, color=colour(variant), alpha=0.45, label=variant)
        ax.axvline(found["resonance_speed"], color="k", lw=0.8, ls="--")
        ax.set_title(name.removeprefix("fig-3.26-"))
        ax.set_ylabel("input torque [N m]")
        ax.legend(loc="upper left")
    for ax in axes[-1]:
        ax.set_xlabel("crank speed [rad/s]")
    md += ["", f"![Fig. 3.26]({save(fig, out / 'fig-3.26-torque-envelopes.png')})", ""]
    pyplot.close(fig)
    return md


COMPRESSOR_COLUMNS = (("torque_rms", "N m", 1), ("torque_peak", "N m", 1), ("power_mean", "W", 1),
                      ("free_air_delivery", "l/min", 60e3), ("shaking_force_h1", "N", 1),
                      ("shaking_force_h2", "N", 1), ("main_bearing_peak", "N", 1), ("rocking_moment_peak", "N m", 1))


def compressor(progress: bool) -> tuple[list[str], dict]:
    one = run("compressor-one-cylinder", progress)
    two = run("compressor-two-cylinder", progress)
    reference = one["conventional"].metrics["free_air_delivery"]
    md = ["## A two-cylinder compressor", "",
          "Two Table 5.2 cylinders on one crankshaft at 84.69 rad/s, each coupled to its own CompressorStage FMU "
          "(relief valve at 5 bar), horizontally opposed and as a 90 deg V, beside one cylinder; with and without "
          "12.5 kN/m on each crosshead.", "",
          "| run | " + " | ".join(f"{k} [{u}]" for k, u, _ in COMPRESSOR_COLUMNS) + " | delivery / one cylinder's |",
          "| --- " * (len(COMPRESSOR_COLUMNS) + 2) + "|"]
    for label, runs in (("one cylinder", one), ("two cylinders", two)):
        for variant, r in runs.items():
            cells = [f"{r.metrics[k] * scale:.4g}" if k in r.metrics else "-" for k, _, scale in COMPRESSOR_COLUMNS]
            md.append(f"| {label}, {variant} | " + " | ".join(cells)
                      + f" | {r.metrics['free_air_delivery'] / reference:.4f} |")
    conv, spring = two["v90-conventional"].metrics, two["v90-resonance"].metrics
    opposed = two["opposed-conventional"].metrics
    md += ["", f"Each cylinder delivers what one cylinder alone does: the pair's free-air delivery is "
           f"{two['opposed-conventional'].metrics['free_air_delivery'] / reference:.4f} (opposed) and "
           f"{conv['free_air_delivery'] / reference:.4f} (V) times one cylinder's. The opposed pair moves its "
           f"pistons in opposite directions, so its shaking force vanishes (peak {opposed['shaking_force_peak']:.3g} N) "
           f"and leaves a rocking couple of {opposed['rocking_moment_peak']:.4g} N m from the 80 mm between the "
           f"cylinders; the V keeps a primary force of {conv['shaking_force_h1']:.4g} N turning with the crank. "
           f"Under the gas load the 12.5 kN/m springs, tuned to the moving mass alone, do not lower the torque at "
           f"this speed: RMS {conv['torque_rms']:.4g} -> {spring['torque_rms']:.4g} N m (V), "
           f"{opposed['torque_rms']:.4g} -> {two['opposed-resonance'].metrics['torque_rms']:.4g} N m (opposed); the "
           "compression acts as a second spring (Section 5.1.3), so the resonant speed moves.", ""]
    return md, {"one": one, "two": two}


def build(out: Path, progress: bool = True) -> StudyReport:
    pyplot = plt()
    out.mkdir(parents=True, exist_ok=True)
    started = time.perf_counter()
    checks = Checks("multi_slider", SCENARIOS)
    md = ["# Multi-slider machines (Section 3.10)", "",
          "Generated by `cosim study multi_slider` from `scenarios/multi_slider/`.", ""]
    md += fig_3_26(pyplot, out, checks, progress)
    lines, _ = compressor(progress)
    md += lines
    md += energy_section(SCENARIOS, ["compressor-two-cylinder"], out, progress)
    md += checks.table()
    path = write_study_page(out, md, TITLE, time.perf_counter() - started)
    return checks.report(path)
