"""The names of every metric a run can report, known before it runs (to check --metric up front)."""

from __future__ import annotations

from .compressor import NAMES as COMPRESSOR
from .metrics import FMU_METRICS


def known_metrics(systems) -> set[str]:
    """Every metric name a run of these assembled systems can report (for checking --metric up front)."""
    names = {"torque_peak", "torque_rms", "torque_min", "torque_max", "work_per_cycle", "power_mean",
             "power_positive_mean", "work_positive_per_cycle", "power_rms", "power_peak", "power_loss_mean",
             "speed_min", "speed_max", "speed_mean", "cycle_period", "shaking_force_peak", "shaking_force_rms",
             "shaking_moment_peak", "shaking_moment_rms"}
    for system in systems:
        for j in system.mechanism.joints:
            names |= {f"joint_{j}_{a}{s}" for a in ("", "x_", "y_") for s in ("peak", "rms")}
        if system.plan is not None:
            names |= {f"{d.metric}_{r}" for d in FMU_METRICS for r in d.reductions} | set(COMPRESSOR)
    return names
