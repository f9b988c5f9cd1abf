"""A run's output samples: preallocated arrays, chunks streamed to a watching parent, the CoupledRun."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # type hints only (both use this module's Samples)
    from .clock import _CoSimulationClock
    from .coupled import CoupledSystem

@dataclass
class CoupledRun:
    time: np.ndarray
    state: np.ndarray  # (n, size)
    accel: np.ndarray
    recorded: dict[str, np.ndarray]
    signals: dict[str, np.ndarray]
    complete: bool
    error: str | None
    steps: int
    rhs_calls: int
    units: dict[str, str] = field(default_factory=dict)
    parameters: dict[str, dict[str, float]] = field(default_factory=dict)
    communication: dict[str, float] = field(default_factory=dict)
    #: why an FMU ended the run early at its own request (the run is complete up to there)
    terminated: str | None = None
    #: the largest CS coupling defect up to each sample (0 without CS FMUs)
    coupling_defect: np.ndarray | None = None
    #: events handled per ME FMU: {"count", "times"}
    events: dict[str, dict] = field(default_factory=dict)


class Samples:
    """The output samples of a run in preallocated arrays (at most the run's output grid)."""

    def __init__(self, capacity: int, size: int, signals: int, recorded: int):
        self.time = np.empty(capacity)
        self.state = np.empty((capacity, size))
        self.accel = np.empty(capacity)
        self.signals = np.empty((capacity, signals))
        self.recorded = np.empty((capacity, recorded))
        self.count = 0
        #: why the samples end early: a non-finite recorded output (`truncate_at_non_finite`)
        self.non_finite: str | None = None

    def add(self, t: float, y: np.ndarray, system: "CoupledSystem") -> None:
        """The sample at (t, y): the system's signals, and its recorded outputs read into their row."""
        i = self.count
        acceleration = system.record(t, y, self.recorded[i])
        self.time[i] = t
        self.state[i] = y
        self.accel[i] = np.nan if acceleration is None else acceleration
        self.signals[i] = system.v
        self.count = i + 1

    def chunk(self, start: int, stop: int) -> tuple[np.ndarray, ...]:
        """Copies of the samples start..stop-1 (what a watching parent process is sent)."""
        return tuple(a[start:stop].copy() for a in (self.time, self.state, self.accel, self.signals, self.recorded))

    @staticmethod
    def width(size: int, signals: int, recorded: int) -> int:
        """Numbers in one flat sample row (`row`): time, state, acceleration, signals, recorded."""
        return 2 + size + signals + recorded

    def row(self, i: int) -> np.ndarray:
        """Sample i as one flat row (what a watched child keeps in shared memory: engine.isolation)."""
        return np.concatenate(((self.time[i],), self.state[i], (self.accel[i],), self.signals[i], self.recorded[i]))

    @staticmethod
    def split_rows(rows: np.ndarray, size: int, signals: int, recorded: int) -> tuple[np.ndarray, ...]:
        """Flat rows (`row`) back into a chunk (`chunk`) of time, state, acceleration, signals, recorded."""
        return (rows[:, 0], rows[:, 1:1 + size], rows[:, 1 + size], rows[:, 2 + size:2 + size + signals],
                rows[:, 2 + size + signals:2 + size + signals + recorded])

    @classmethod
    def from_chunks(cls, chunks: list[tuple[np.ndarray, ...]]) -> "Samples":
        samples = cls.__new__(cls)
        samples.time, samples.state, samples.accel, samples.signals, samples.recorded = (
            np.concatenate(parts) for parts in zip(*chunks))
        samples.count, samples.non_finite = len(samples.time), None
        return samples


#: samples sent at a time to a watching parent process (isolation: process)
STREAM_ROWS = 20


def assemble_run(system, samples: Samples, error: str | None, steps: int, rhs_calls: int, clock=None,
                 terminated: str | None = None, events=None) -> CoupledRun:
    """The CoupledRun of a run's samples; `system` gives the names (signal_names, record_keys), units and
    parameters."""
    n = samples.count
    time = samples.time[:n]
    recorded = {k: samples.recorded[:n, i].copy() for i, k in enumerate(system.record_keys)}
    signals = {k: samples.signals[:n, i].copy() for i, k in enumerate(system.signal_names)}
    return CoupledRun(time, samples.state[:n], samples.accel[:n], recorded, signals, error is None, error, steps,
                      rhs_calls, system.units, system.parameters, clock.summary() if clock is not None else {},
                      terminated, _defect_at_samples(clock, time), events.summary() if events is not None else {})


def first_non_finite(values: np.ndarray) -> tuple[int, int] | None:
    """(row, column) of the first row of `values` (samples by recorded outputs) holding a NaN or an
    infinity, its first such column; None when every value is finite."""
    bad = ~np.isfinite(values)
    if not bad.any():
        return None
    row = int(np.argmax(bad.any(axis=1)))
    return row, int(np.argmax(bad[row]))


def truncate_at_non_finite(record_keys: list[str], samples: Samples) -> bool:
    """End the samples before the first one with a NaN or infinite recorded output (the run is then
    incomplete there; `samples.non_finite` names the FMU, the output and the time); True if it did."""
    bad = first_non_finite(samples.recorded[:samples.count])
    if bad is None:
        return False
    row, column = bad
    fmu, name = record_keys[column].split(".", 1)
    samples.non_finite = f"FMU {fmu!r}: recorded output {name!r} is not finite at t = {samples.time[row]:.6g} s"
    samples.count = row
    return True


def _defect_at_samples(clock: _CoSimulationClock | None, time: np.ndarray) -> np.ndarray | None:
    """The coupling defect of the CS steps that ended in each sample interval, on the samples' times."""
    if clock is None or not clock.blocks:
        return None
    index = np.clip(np.searchsorted(clock.t_out, time), 0, len(clock.defects) - 1)
    return clock.defects[index]
