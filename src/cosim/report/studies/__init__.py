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
    """The `build` function of a registered study; InputError (before any work) when its scenarios are
    neither in the working directory's scenarios/ nor in the checkout's (an installed package has none)."""
    from pathlib import Path

    from ...errors import InputError
    module = import_module(STUDIES[name])
    folder = getattr(module, "SCENARIOS", None)
    if folder is not None and not Path(folder).is_dir():
        raise InputError(f"cosim study {name}: its scenarios are in neither {Path.cwd() / 'scenarios' / name} nor "
                         f"{folder}; run it in the cosim checkout (the repository's scenarios/ folder)")
    return module.build
