"""The names of every metric a run can report, known before it runs (to check --metric up front)."""

from __future__ import annotations

from .compressor import NAMES as COMPRESSOR
from .metrics import machine_metric_names, metric_names


def known_metrics(systems) -> set[str]:
    """Every metric name a run of these assembled systems can report (for checking --metric up front)."""
    names: set[str] = set()
    for system in systems:
        if system.multi_slider:
            names |= set(machine_metric_names({u.name: u.params.joints for u in system.mechanism.units}))
        else:
            names |= set(metric_names(system.mechanism.joints))
        if system.plan is not None:
            names |= set(COMPRESSOR)
            if system.multi_slider:  # each compressor-stage FMU's own figures
                names |= {f"{f.name}.{n}" for f in system.plan.fmus for n in COMPRESSOR}
    return names
