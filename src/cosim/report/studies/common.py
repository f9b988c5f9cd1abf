"""Shared pieces of the study reports: runs, figures, the published-vs-simulated table."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ...api import run_scenario as cached_runs
from ...plotting import plt, save
from ...results.run import Run
from ...results.series import per_revolution
from ...scenario import load_scenario
from ..published import Row, counts, markdown_table, scenario_rows

__all__ = ["Checks", "StudyReport", "last_cycle", "per_revolution", "plt", "run_scenario", "save", "scenarios_dir"]


def scenarios_dir(study: str) -> Path:
    """scenarios/<study> of the working directory, else of the checkout this package lives in
    (src/cosim/report/studies/ -> the checkout's root); `study_builder` refuses a study whose folder is
    in neither, naming both."""
    here = Path.cwd() / "scenarios" / study
    return here if here.is_dir() else Path(__file__).resolve().parents[4] / "scenarios" / study


@dataclass
class StudyReport:
    """What a study wrote (its Markdown report, and the HTML page beside it) and the verdicts of the quantities it computes beyond
    the run metrics (`cosim reproduce` puts them in its verdict table beside the runs' rows)."""

    path: Path
    rows: list[Row] = field(default_factory=list)
    #: what the study found, in a few sentences computed from its runs (the report's findings show them)
    findings: list[str] = field(default_factory=list)

    @property
    def page(self) -> Path:
        """The study's HTML page (index.html beside its README.md, report.pages.write_study_page)."""
        html = self.path.with_name("index.html")
        return html if html.is_file() else self.path


class Checks:
    """The published-vs-simulated rows of a study, from the scenarios' `published:` sections."""

    def __init__(self, study: str, folder: Path):
        self.study, self.folder = study, folder
        self.rows: list[Row] = []

    def add(self, name: str, runs: dict[str, Run], extra: dict[str, dict[str, float]] | None = None) -> None:
        """The rows of folder/<name>.yaml: its run metrics, and the quantities in `extra` the study computed."""
        scenario = load_scenario(self.folder / f"{name}.yaml")
        self.rows += scenario_rows(scenario, runs) + scenario_rows(scenario, runs, self.study, extra)

    def report(self, path: Path) -> StudyReport:
        return StudyReport(path, [r for r in self.rows if r.computed_by])

    def table(self) -> list[str]:
        """Markdown lines of the verdict table."""
        tally = ", ".join(f"{n} {v}" for v, n in counts(self.rows).items())
        return ["## Published vs simulated", "", f"{len(self.rows)} published values: {tally}. Allowance: the"
                " published rounding plus the model tolerance fixed in advance (docs/scenarios.md, published).",
                "", *markdown_table(self.rows), ""]


def load_scenario_published(path: Path) -> dict[str, dict[str, float]]:
    """A scenario's published values in SI ({variant: {metric: value}})."""
    scenario = load_scenario(path)
    return {v: {m: p.value for m, p in values.items()} for v, values in (scenario.spec.published or {}).items()}


def run_scenario(folder: Path, name: str, progress: bool) -> dict[str, Run]:
    """Every variant of folder/<name>.yaml (each scenario runs once per process, see cosim.api)."""
    return cached_runs(load_scenario(folder / f"{name}.yaml"), progress=progress)[0]


def energy_section(folder: Path, names: list[str], out: Path, progress: bool) -> list[str]:
    """Markdown of the section 'Where the drive's energy goes': per scenario folder/<name>.yaml with a
    conventional and a resonance variant, the saving in drive work explained sink by sink and each variant's
    energy-flow diagram and power through each flow (report.energy_plots; figures into `out`)."""
    from ..energy_plots import saving_sections
    md = []
    for name in names:
        runs = run_scenario(folder, name, progress)
        md += saving_sections(name, {v: r.energy for v, r in runs.items()}, out)[0]
    return ["## Where the drive's energy goes", "",
            "From each run's energy books over its last revolution (docs/energy.md): per sink, the conventional "
            "setup's energy against the resonance setup's, and the saving; the sinks' and stores' savings and the "
            "balance residuals' add up to the saving in drive work. Each figure: the energy-flow diagrams (the "
            "drive's work in, each sink out, one scale) over the power through each flow.", "", *md] if md else []


def last_cycle(r: Run, key: str) -> tuple[np.ndarray, np.ndarray]:
    """Crank angle [deg from the window start] and `key` over the last full revolution."""
    w = r.window
    sl = slice(w.start, w.stop + 1)
    angle = np.degrees(r.series["crank_angle"][sl] - w.start_angle)
    return angle, r.series[key][sl]
