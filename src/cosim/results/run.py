"""The result of one run of one variant: named SI series, summary metrics, and how the run ended.

Status follows scipy's `solve_ivp`: 0 the run reached its end (or the model asked to stop), -1 it
failed part-way (the samples up to the failure are kept, and `message` says why).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .metrics import Window
from .series import column_unit


@dataclass
class Run:
    """One variant's run: `series` (SI arrays, `units` gives each unit), `metrics` over `window`."""

    name: str
    series: dict[str, np.ndarray]
    metrics: dict[str, float]
    window: Window
    info: dict[str, Any] = field(default_factory=dict)
    status: int = 0
    message: str = "complete"

    @property
    def complete(self) -> bool:
        return self.status >= 0

    @property
    def error(self) -> str | None:
        return None if self.complete else self.message

    @property
    def energy(self) -> dict[str, Any] | None:
        """The energy books over `window` (cosim.results.energy.energy_books: drive work, kinetic energy
        change per body, potential, dissipation per joint, load and FMU bond work [J], the balance residual
        and its bound), or None when the run has no full revolution."""
        return self.info.get("energy")

    @property
    def units(self) -> dict[str, str]:
        """SI unit of every series ("" where unknown, e.g. an FMU output without a declared unit)."""
        fmu_units = self.info.get("units", {})
        return {k: fmu_units[k] if k in fmu_units else column_unit(k) for k in self.series}

    def to_dataframe(self):
        """The series as a pandas DataFrame indexed by time (needs pandas)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("Run.to_dataframe needs pandas: pip install pandas") from None
        frame = pd.DataFrame({k: v for k, v in self.series.items() if k != "time"},
                             index=pd.Index(self.series["time"], name="time [s]"))
        frame.attrs["units"] = self.units
        return frame
