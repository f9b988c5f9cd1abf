"""Untrusted FMUs in a child process (`simulation.isolation: process`, `cosim run X.ssp --isolation process`).

The run is forked into a child that streams its samples to this process as it goes. A crash inside an
FMU (a segmentation fault ends the child) or a call that never returns (no progress for
`simulation.fmu_timeout` / `--fmu-timeout`) becomes a failed, incomplete run with the samples received
so far and the FMU named; the child is killed and the folders it extracted the FMUs to are removed.
Ctrl-C in this process kills the child too. Every master runs this way: the error-controlled one
(`integrate`), the fixed-step one of a scenario (`integrate_fixed_step`) and of an SSP system
(`run_fixed_step`).

The fixed-step masters also keep, in memory shared with the child (`Trace`), which FMU is in which
step and phase (inputs, doStep, outputs) and the samples not yet sent, so that a crash or a hang is
named by its FMU, call and time, every communication point before it is kept, and the watchdog times
each FMU call (a slow run that makes progress is never stopped). Cost: one fork per run and a pickle
of every sample (about 50 us per output sample), a few shared-memory writes per fixed step.
"""

from __future__ import annotations

import mmap
import multiprocessing
import shutil
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import CouplingError
from .samples import CoupledRun, Samples, assemble_run, truncate_at_non_finite

#: seconds between checks of the child
POLL = 0.1
#: bytes of memory shared with the child: the trace header and the samples not yet sent
SHARED_BYTES = 1 << 20
#: sample rows a fixed-step child keeps in the shared memory before it sends them (a crash loses none)
SHARED_ROWS = 1000
#: doubles of the header: calls marked, FMU index, step time [s], step [s], phase, rows written, rows sent,
#: row width
_HEADER = 8
#: what a fixed-step FMU is doing in each phase of its step (`Trace.mark`)
PHASES = ("setting its inputs for the step", "in doStep", "reading its outputs after the step")


class Trace:
    """Memory shared by the parent and its child: where the child's fixed-step master is (the FMU, its
    step and the phase of it) and the sample rows it has not sent yet. Written by the child only."""

    def __init__(self, memory: mmap.mmap):
        self.header = np.frombuffer(memory, dtype=float, count=_HEADER)
        self._space = np.frombuffer(memory, dtype=float, offset=_HEADER * 8)
        self.buffer: np.ndarray | None = None  # rows x width, set by `open_rows`

    def mark(self, index: int, t: float, h: float, phase: int) -> None:
        """Child: FMU `index` starts phase `phase` (see PHASES) of its step from t [s] over h [s]."""
        header = self.header
        header[1], header[2], header[3], header[4] = index, t, h, phase
        header[0] += 1

    def open_rows(self, width: int) -> None:
        """Sample rows will be `width` numbers each (the child says so; the parent reads it back)."""
        self.header[7] = width
        rows = min(SHARED_ROWS, self._space.size // width) if width else 0
        self.buffer = self._space[:rows * width].reshape(rows, width) if rows else None

    def pending(self, received: int) -> np.ndarray | None:
        """Parent: the rows the child wrote after the first `received` ones and did not send."""
        width = int(self.header[7])
        if not width:
            return None
        self.open_rows(width)
        written, sent = int(self.header[5]), int(self.header[6])
        if self.buffer is None or written <= received:
            return None
        return self.buffer[received - sent:written - sent].copy()

    def where(self) -> tuple[int, float, float, int] | None:
        """Parent: (FMU index, t, h, phase) of the last marked call; None before any."""
        header = self.header
        if header[0] == 0:
            return None
        return int(header[1]), float(header[2]), float(header[3]), int(header[4])


class Channel:
    """The child's side: messages to the parent, the trace, and sample rows kept until sent in chunks."""

    def __init__(self, connection, trace: Trace):
        self.connection, self.trace = connection, trace

    def send(self, kind: str, payload) -> None:
        self.connection.send((kind, payload))

    def opened(self, extracted: list[str], meta) -> None:
        """The FMUs are open: the folders they were extracted to (removed by the parent after a crash)
        and what the parent needs to assemble the samples (`meta`)."""
        self.send("opened", (extracted, meta))

    def open_rows(self, width: int) -> None:
        self.trace.open_rows(width)

    def row(self, values: np.ndarray) -> None:
        """One sample row, complete: kept in shared memory, sent with the rows before it every SHARED_ROWS."""
        buffer, header = self.trace.buffer, self.trace.header
        if buffer is None:  # too wide for the shared memory: sent at once
            self.send("rows", np.array(values, dtype=float)[None, :])
            return
        i = int(header[5] - header[6])
        buffer[i] = values
        header[5] += 1
        if i + 1 == len(buffer):
            self.send("rows", buffer.copy())
            header[6] = header[5]


@dataclass
class Watched:
    """What a watched child gave: its result (None when it failed), else the failure, the samples
    received (chunks of `Samples.chunk`, or rows of the child's `Channel.row`) and its `meta`."""

    result: object = None
    failure: str | None = None
    chunks: list = field(default_factory=list)
    rows: np.ndarray | None = None
    meta: object = None


def watch(work, labels: list[str], timeout: float, timeout_key: str) -> Watched:
    """Run `work(channel)` in a forked child, watched: its return value is the result; a crash, a
    hang (no progress for `timeout` [s], named `timeout_key` in the message) or a death without a word
    is the failure, with the samples so far. `labels` name the FMUs by the index the trace gives them
    ("component 'x' (x.fmu)"). An exception inside the child is raised here as a CouplingError."""
    context = multiprocessing.get_context("fork")
    memory = mmap.mmap(-1, SHARED_BYTES)  # anonymous and shared with the child
    trace = Trace(memory)
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child, args=(work, Channel(sender, trace)), daemon=True)
    child.start()
    sender.close()
    out = Watched()
    received: list[np.ndarray] = []
    extracted: list[str] = []
    last, calls = time.monotonic(), 0.0
    try:
        while True:
            if receiver.poll(POLL):
                try:
                    kind, payload = receiver.recv()
                except EOFError:
                    kind, payload = "eof", None
                last = time.monotonic()
                if kind == "opened":
                    extracted, out.meta = payload
                elif kind == "chunk":
                    out.chunks.append(payload)
                elif kind == "rows":
                    received.append(payload)
                elif kind == "done":
                    out.result = payload
                    return out
                elif kind == "error":
                    raise CouplingError(payload)
                else:  # the child is gone without a word
                    child.join(1.0)
                    out.failure = _death(child, labels, trace)
                    break
            elif not child.is_alive():
                out.failure = _death(child, labels, trace)
                break
            elif trace.header[0] != calls:  # an FMU call of a fixed-step master began: progress
                calls, last = float(trace.header[0]), time.monotonic()
            elif time.monotonic() - last > timeout:
                out.failure = _hang(labels, trace, timeout, timeout_key)
                break
    except KeyboardInterrupt:
        out.failure = "interrupted"
        raise
    finally:
        if child.is_alive():
            child.kill()
        child.join(5.0)
        receiver.close()
        if out.failure is not None:
            for folder in extracted:
                shutil.rmtree(folder, ignore_errors=True)
            rest = trace.pending(sum(len(r) for r in received))
            if rest is not None:
                received.append(rest)
            out.rows = np.concatenate(received) if received else None
    return out


def _child(work, channel: Channel) -> None:
    import faulthandler
    faulthandler.disable()  # a crash of the FMU is reported by the parent, in one line
    try:
        channel.send("done", work(channel))
    except Exception as exc:  # every failure is reported to the parent as text
        channel.send("error", f"{type(exc).__name__}: {exc}" if not str(exc).startswith("FMU") else str(exc))
    finally:
        channel.connection.close()


def _death(child, labels: list[str], trace: Trace) -> str:
    code = child.exitcode
    where = trace.where()
    if code is not None and code < 0:
        try:
            what = f"signal {-code} ({signal.Signals(-code).name})"
        except ValueError:
            what = f"signal {-code}"
        if where is not None:
            label, call = _at(labels, where)
            return f"{label} crashed with {what} {call}"
        name = what.split("(")[-1].rstrip(")")
        return f"the FMU process died of {name} inside an FMU call of {labels}"
    if where is not None:
        label, call = _at(labels, where)
        return f"{label} ended the FMU process (exit code {code}) {call}"
    return f"the FMU process ended unexpectedly (exit code {code}) running {labels}"


def _hang(labels: list[str], trace: Trace, timeout: float, key: str) -> str:
    where = trace.where()
    if where is not None:
        label, call = _at(labels, where)
        return f"{label} hung {call}: no return within {timeout:g} s ({key}); its process was stopped"
    return (f"no progress for {timeout:g} s ({key}): an FMU call of {labels} did not return; the child process "
            "was stopped")


def _at(labels: list[str], where: tuple[int, float, float, int]) -> tuple[str, str]:
    """The FMU of a trace's last mark, and what it was doing: "in doStep from t = 0.3 s (h = 0.01 s)"."""
    index, t, h, phase = where
    return labels[index], f"{PHASES[phase]} from t = {t:.6g} s (h = {h:.3g} s)"


# ---------------------------------------------------------------------------- the masters, watched

def integrate_isolated(system, timeout: float, runner=None) -> CoupledRun:
    """A scenario's coupled run in a forked child, watched (see the module docstring): `runner(coupled,
    channel)` makes it (default: the error-controlled master, `integrate`, its samples sent in chunks;
    engine.run passes the fixed-step master's, which marks its steps and sends its rows itself)."""
    from .coupled import CoupledSystem
    labels = [f"FMU {f.name!r} ({Path(f.path).name})" for f in system.plan.fmus]
    if runner is None:
        from .integrate import integrate

        def runner(coupled, channel: Channel):
            return integrate(coupled, False, on_rows=lambda rows: channel.send("chunk", rows))

    def work(channel: Channel):
        with CoupledSystem(system) as coupled:
            channel.opened(coupled.extracted, (coupled.units, coupled.parameters, coupled.signal_names,
                                               coupled.record_keys, coupled.size))
            return runner(coupled, channel)

    out = watch(work, labels, timeout, "simulation.fmu_timeout")
    if out.result is not None:
        return out.result
    if out.meta is None:
        raise CouplingError(out.failure)
    units, parameters, signal_names, record_keys, size = out.meta
    chunks = list(out.chunks)
    if out.rows is not None and len(out.rows):
        chunks.append(Samples.split_rows(out.rows, size, len(signal_names), len(record_keys)))
    if not chunks:
        raise CouplingError(out.failure)
    samples = Samples.from_chunks(chunks)
    failure = out.failure
    if truncate_at_non_finite(record_keys, samples):
        failure = samples.non_finite
    if not samples.count:
        raise CouplingError(failure)
    reached = float(samples.time[samples.count - 1])
    return assemble_run(_Meta(units, parameters, signal_names, record_keys), samples,
                        f"{failure} (after t = {reached:.6g} s)", 0, 0)


class _Meta:
    """What `assemble_run` needs of a CoupledSystem that lives in the (dead) child."""

    def __init__(self, units: dict, parameters: dict, signal_names: list[str], record_keys: list[str]):
        self.units, self.parameters = units, parameters
        self.signal_names, self.record_keys = signal_names, record_keys
