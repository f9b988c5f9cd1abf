"""Shared pieces of the study reports: runs, figures, the published-vs-simulated table."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ...api import run_scenario as cached_runs
from ...plotting import plt, save
from ...results.run import Run
from ...results.series import per_revolution
from ...scenario import load_scenario

__all__ = ["Check", "checks_table", "last_cycle", "per_revolution", "plt", "run_scenario", "save", "scenarios_dir"]


def scenarios_dir(study: str) -> Path:
    """scenarios/<study> of the working directory, else of the repository this package lives in."""
    here = Path.cwd() / "scenarios" / study
    return here if here.is_dir() else Path(__file__).resolve().parents[3] / "scenarios" / study


@dataclass
class Check:
    quantity: str
    published: float
    simulated: float
    unit: str
    tolerance: float  # relative
    note: str = ""

    @property
    def deviation(self) -> float:
        return (self.simulated - self.published) / self.published

    @property
    def passed(self) -> bool:
        return abs(self.deviation) <= self.tolerance


def run_scenario(folder: Path, name: str, progress: bool) -> dict[str, Run]:
    """Every variant of folder/<name>.yaml (each scenario runs once per process, see cosim.api)."""
    return cached_runs(load_scenario(folder / f"{name}.yaml"), progress=progress)[0]


def last_cycle(r: Run, key: str) -> tuple[np.ndarray, np.ndarray]:
    """Crank angle [deg from the window start] and `key` over the last full revolution."""
    w = r.window
    sl = slice(w.start, w.stop + 1)
    angle = np.degrees(r.series["crank_angle"][sl] - w.start_angle)
    return angle, r.series[key][sl]


def checks_table(checks: list[Check]) -> list[str]:
    """Markdown lines of the published-vs-simulated table."""
    lines = ["## Published vs simulated", "", "| quantity | published | cosim | deviation | tolerance | pass | note |",
             "| --- | --- | --- | --- | --- | --- | --- |"]
    for c in checks:
        lines.append(f"| {c.quantity} | {c.published:g} {c.unit} | {c.simulated:.4g} | {100 * c.deviation:+.1f} % |"
                     f" {100 * c.tolerance:.1f} % | {'yes' if c.passed else 'no'} | {c.note} |")
    return lines + [""]
