"""The registry of application studies: `cosim study NAME` and `cosim reproduce` take their choices
from `STUDIES`. A study is one module with `TITLE` and `build(out: Path, progress: bool) ->
StudyReport` (the Markdown report it wrote and the verdicts of the quantities it computes); adding
one is that module and one line here."""

from __future__ import annotations

from importlib import import_module
from typing import Callable

#: study name -> module (imported on first use, so the CLI starts fast)
STUDIES: dict[str, str] = {
    "compressor": "cosim.report.studies.compressor",
    "punch_press": "cosim.report.studies.punch_press",
    "chapter2": "cosim.report.studies.chapter2",
    "chapter4": "cosim.report.studies.chapter4",
    "multi_slider": "cosim.report.studies.multi_slider",
}


def study_builder(name: str) -> Callable[..., object]:
    """The `build` function of a registered study."""
    return import_module(STUDIES[name]).build
