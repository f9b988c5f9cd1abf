"""Untrusted FMUs in a child process (`simulation.isolation: process`).

The coupled run is forked into a child that streams its samples to this process as it goes. A crash
inside an FMU (a segmentation fault ends the child) or a call that never returns (no progress for
`simulation.fmu_timeout`) becomes a failed, incomplete run with the samples received so far and the
FMUs named; the child is killed and the folders it extracted the FMUs to are removed. Ctrl-C in this
process kills the child too. Cost: one fork per run and a pickle of every sample (measured in the
notes of the test), nothing per FMU call.
"""

from __future__ import annotations

import multiprocessing
import shutil
import signal
import time

from ..errors import CouplingError
from .coupled import CoupledSystem
from .integrate import integrate
from .samples import CoupledRun, Samples, assemble_run, truncate_at_non_finite

#: seconds between checks of the child
POLL = 0.1


def _child(system, connection) -> None:
    import faulthandler
    faulthandler.disable()  # a crash of the FMU is reported by the parent, in one line
    try:
        with CoupledSystem(system) as coupled:
            connection.send(("opened", (coupled.extracted, coupled.units, coupled.parameters, coupled.signal_names,
                                        coupled.record_keys)))
            run = integrate(coupled, False, on_rows=lambda rows: connection.send(("rows", rows)))
        connection.send(("done", run))
    except Exception as exc:  # every failure is reported to the parent as text
        connection.send(("error", f"{type(exc).__name__}: {exc}" if not str(exc).startswith("FMU") else str(exc)))
    finally:
        connection.close()


def integrate_isolated(system, timeout: float) -> CoupledRun:
    """Run the coupled system in a forked child, watched; see the module docstring."""
    context = multiprocessing.get_context("fork")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child, args=(system, sender), daemon=True)
    child.start()
    sender.close()
    names = [f.name for f in system.plan.fmus]
    chunks: list = []
    extracted: list[str] = []
    meta: tuple = ({}, {}, [], [])
    failure: str | None = None
    last = time.monotonic()
    try:
        while True:
            if receiver.poll(POLL):
                try:
                    kind, payload = receiver.recv()
                except EOFError:
                    kind, payload = "eof", None
                last = time.monotonic()
                if kind == "opened":
                    extracted, *meta = payload
                elif kind == "rows":
                    chunks.append(payload)
                elif kind == "done":
                    return payload
                elif kind == "error":
                    raise CouplingError(payload)
                else:  # the child is gone without a word
                    child.join(1.0)
                    failure = _death(child, names)
                    break
            elif not child.is_alive():
                failure = _death(child, names)
                break
            elif time.monotonic() - last > timeout:
                failure = (f"no progress for {timeout:g} s (simulation.fmu_timeout): an FMU call of {names} did not "
                           "return; the child process was stopped")
                break
    except KeyboardInterrupt:
        failure = "interrupted"
        raise
    finally:
        if child.is_alive():
            child.kill()
        child.join(5.0)
        receiver.close()
        if failure is not None:
            for folder in extracted:
                shutil.rmtree(folder, ignore_errors=True)
    if not chunks:
        raise CouplingError(failure)
    samples = Samples.from_chunks(chunks)
    if truncate_at_non_finite(meta[3], samples):
        failure = samples.non_finite
    if not samples.count:
        raise CouplingError(failure)
    reached = float(samples.time[samples.count - 1])
    return assemble_run(_Meta(*meta), samples, f"{failure} (after t = {reached:.6g} s)", 0, 0)


def _death(child, names: list[str]) -> str:
    code = child.exitcode
    if code is not None and code < 0:
        try:
            what = signal.Signals(-code).name
        except ValueError:
            what = f"signal {-code}"
        return f"the FMU process died of {what} inside an FMU call of {names}"
    return f"the FMU process ended unexpectedly (exit code {code}) running {names}"


class _Meta:
    """What `assemble_run` needs of a CoupledSystem that lives in the (dead) child."""

    def __init__(self, units: dict, parameters: dict, signal_names: list[str], record_keys: list[str]):
        self.units, self.parameters = units, parameters
        self.signal_names, self.record_keys = signal_names, record_keys
