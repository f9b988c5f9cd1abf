"""The plain fixed-step master of Co-Simulation FMUs (`simulation.master: fixed-step`, `cosim run X.ssp`).

No step control and no extrapolation: every FMU steps from t to t + h with its inputs held, and outputs
are passed on after each step; samples are the communication points. Two orders:

* Jacobi (libcosim's fixed-step algorithm): every FMU steps with the inputs transferred after the
  previous step; then every output is read and transferred. Times are libcosim's: integer nanoseconds,
  t_k = t0 + k h, so that the same system gives libcosim's numbers.
* Gauss-Seidel, in connection order: the FMUs step one after another, the order in which the connection
  list first names them (then the rest in element order); each reads its inputs from the outputs as
  they are at that moment, so an FMU later in the order sees this step's outputs of the earlier ones.

Multirate (libcosim's `osp:StepSizeHint`): an FMU of decimation factor n steps n h at every n-th
communication point, t_k with k a multiple of n; its series shows the values of its last communication
point, t_(k+n) once that is reached (a zero-order hold). Under Jacobi a connection is transferred at the
points that are multiples of the least common multiple of its two ends' factors (libcosim's
`fixed_step_algorithm::transfer_variables`); under Gauss-Seidel an FMU takes its sources' latest outputs
when it steps. A last step that runs past the stop is taken (as libcosim takes it) but never shown.

Initialisation as libcosim does it: start values and parameters set in the instantiated state, then
setup and initialisation mode, then as many passes of (set transferred inputs, read outputs, transfer)
as there are FMUs, so that initial values propagate through chains; then initialisation mode is left,
outputs read and transferred once more. When to use it and when the error-controlled master is the
better answer: docs/fmi.md.

A terminate request ends a run complete at the earliest request of a step (the point at the step's end
kept when the request is there), a failed step ends it incomplete with the points before it; with
process isolation (engine.isolation) each step is marked in memory shared with the watching parent.
"""

from __future__ import annotations

import ctypes
import math
from contextlib import ExitStack
from dataclasses import dataclass, field

import numpy as np

from ..errors import CouplingError, FMUError
from ..fmi.description import FMU
from ..fmi.instance import co_simulation
from ..fmi.types import STRING

#: the master's orders
JACOBI, GAUSS_SEIDEL = "jacobi", "gauss-seidel"
#: a run has at most this many communication steps (a memory and time bound)
MAX_STEPS = 50_000_000
#: a run keeps at most this many sampled values (steps x recorded outputs: 1.6 GB of floats)
MAX_VALUES = 200_000_000
#: the latest time [s] libcosim's clock holds (int64 nanoseconds, about 292 years)
MAX_TIME = (2 ** 63 - 1) / 1e9


class StepControlNeeded(Exception):
    """The error-controlled master's run in the fixed-step loop (engine.run._uncontrolled) met a step its
    step doubling would halve, or a terminate request inside one: the run is made again by that master."""


@dataclass(frozen=True)
class FixedStepConnection:
    """Destination input = factor * source output + offset (scale, offset of units and transformations)."""

    source: tuple[str, str]
    destination: tuple[str, str]
    factor: float = 1.0
    offset: float = 0.0


def step_count(start: float, stop: float, step: float, rounded: bool = False) -> int:
    """Communication steps from start to stop in libcosim's time (integer nanoseconds), as libcosim's
    `execution::simulate_until` takes them: steps until the time left is under 1 % of a step
    (`timed_out`), so a stop a little past a communication point (under a hundredth of a step) ends
    there, and one further on takes a last whole step past it. `rounded`: see `nanoseconds`."""
    h = nanoseconds(step, rounded)
    if h <= 0:
        raise ValueError(f"the communication step {step!r} s is below a nanosecond")
    span = nanoseconds(stop, rounded) - nanoseconds(start, rounded)
    if span <= 0:
        return 0
    n, left = divmod(span, h)
    return n if 100 * left < h and n > 0 else n + 1


def bounded_step_count(start: float, stop: float, step: float) -> int:
    """`step_count`, refused (ValueError) beyond MAX_STEPS."""
    n_steps = step_count(start, stop, step)
    if n_steps > MAX_STEPS:
        raise ValueError(f"{n_steps} communication steps of {step:g} s exceed {MAX_STEPS}; lengthen the step "
                         "(--step) or shorten the run (--stop)")
    return n_steps


def bound_values(n_steps: int, n_columns: int, step: float) -> None:
    """ValueError when a run of `n_steps` steps [of `step` s] recording `n_columns` outputs would keep more
    than MAX_VALUES samples."""
    if (n_steps + 1) * n_columns > MAX_VALUES:
        raise ValueError(f"{n_steps} communication steps of {step:g} s, {n_columns} outputs recorded at each: "
                         f"{(n_steps + 1) * n_columns} values exceed {MAX_VALUES}; lengthen the step (--step) "
                         "or shorten the run (--stop)")


def decimation_factor(hint: float, step: float) -> int:
    """The whole number of base steps `step` a component of step-size hint `hint` [s] takes at a time:
    libcosim's `calculate_decimation_factor`, the quotient of the two in integer nanoseconds, at least 1
    (a hint that is not a multiple of the base step gives the multiple below it)."""
    return max(1, nanoseconds(hint) // nanoseconds(step))


def nanoseconds(t: float, rounded: bool = False) -> int:
    """A time [s] as libcosim holds it: cosim::to_duration, a std::chrono::duration_cast of t * 1e9 to
    integer nanoseconds, which truncates toward zero (4.1 s is 4099999999 ns, 0.00013 s 129999 ns);
    `rounded`: to the nearest nanosecond instead (a scenario's own fixed-step master: its output step
    of 0.13 ms is 130000 ns, so that a duration of 1.3 s is a whole number of steps)."""
    return int(round(t * 1e9)) if rounded else int(t * 1e9)


def seconds(ns: int) -> float:
    """libcosim's time back to seconds (cosim::to_double_time_point)."""
    return ns / 1e9


class _Block:
    """One CS FMU: its instance, the C functions of a step, its connected inputs and read outputs."""

    __slots__ = ("name", "instance", "inputs", "outputs", "in_values", "out_values", "do_step", "step_args",
                 "fmi3", "sources", "pending", "factor", "span_ns", "shown", "texts", "text_sources")

    def __init__(self, name: str, instance, inputs: list[str], outputs: list[str], factor: int = 1,
                 text_outputs: list[str] = ()):
        self.name = name
        #: decimation factor: the FMU steps `factor` communication steps at a time
        self.factor = factor
        self.span_ns = 0  # its step [ns], factor base steps (set by the run)
        self.instance = instance
        self.inputs = instance.values(inputs)
        self.outputs = instance.values(outputs)
        self.in_values = self.inputs.values
        self.out_values = self.outputs.values
        #: the outputs its samples show (those of its last communication point; read ones when factor is 1)
        self.shown = self.out_values
        self.fmi3 = instance.calls.version == "3"
        self.do_step = None if self.fmi3 else instance.calls.c_function("fmi2DoStep")
        self.step_args = instance.component
        #: per input: (source block, source output index, factor, offset, transfer period in steps)
        self.sources: list[tuple["_Block", int, float, float, int]] = []
        self.pending = False  # whether transferred inputs wait to be set
        #: String outputs read after each step (name -> text), and String inputs: (name, source block,
        #: its output, transfer period); passed beside the numbers, by the FMU's own get/set calls
        self.texts: dict[str, str] = dict.fromkeys(text_outputs, "")
        self.text_sources: list[tuple[str, "_Block", str, int]] = []

    def step(self, t: float, h: float) -> float | None:
        """One step from t over h [s]: None when made, the time the FMU asked to terminate at (FMI 2:
        Discard with fmi2Terminated, FMI 3: terminateSimulation); any other failure an FMUError."""
        if self.fmi3:
            return self.instance.do_step(t, h)
        status = self.do_step(self.step_args, ctypes.c_double(t), ctypes.c_double(h), 1)
        return None if status < 2 else self.instance.fmi2_step_status(status, t, h)

    def advance(self, t: float, span: float) -> float | None:
        """One step from t over `span` [s]: the transferred inputs set, the step, the outputs read;
        returns `step`'s terminate time (None: none asked)."""
        if self.pending:
            self.inputs.write()
        stopped = self.step(t, span)
        self.read()
        return stopped

    def read(self) -> None:
        """The FMU's outputs as they are now: the numbers, and the texts when it has String outputs."""
        self.outputs.read()
        if self.texts:
            self.read_texts()

    def transfer_in(self, point: int = 0) -> None:
        """This block's inputs from its sources' last read outputs (transformations applied): those whose
        transfer period divides the communication point's number `point` (all at 0); String inputs are
        set in the FMU at once."""
        values = self.in_values
        for i, (source, j, k, o, period) in enumerate(self.sources):
            if point % period == 0:
                values[i] = source.out_values[j] * k + o
        self.pending = bool(self.sources)
        if self.text_sources:
            texts = {name: source.texts[output] for name, source, output, period in self.text_sources
                     if point % period == 0}
            if texts:
                refs = [self.instance.fmu.variables[n].value_reference for n in texts]
                self.instance.call(self.instance.raw.setString, refs, list(texts.values()),
                                   what=f"set String inputs {list(texts)}")

    def read_texts(self) -> None:
        """The FMU's String outputs as they are now."""
        names = list(self.texts)
        refs = [self.instance.fmu.variables[n].value_reference for n in names]
        values = self.instance.call(self.instance.raw.getString, refs, what=f"get String outputs {names}")
        for n, v in zip(names, values):
            self.texts[n] = v.decode("utf-8") if isinstance(v, bytes) else (v or "")


class _TracedBlock(_Block):
    """A block whose steps are marked in a watching parent's shared memory (engine.isolation.Trace):
    which FMU (`index`), from which time, in which phase."""

    __slots__ = ("trace", "index")

    def advance(self, t: float, span: float) -> float | None:
        mark, header = self.trace.mark, self.trace.header
        mark(self.index, t, span, 0)
        if self.pending:
            self.inputs.write()
        header[4] = 1
        stopped = self.step(t, span)
        header[4] = 2
        self.read()
        return stopped


@dataclass
class FixedStepResult:
    """A run of `run_fixed_step`: the communication points' times [s] and series ("FMU.variable");
    `error` says why it ended before the stop (the points up to the failure kept), `terminated` which
    FMU asked to end it where (complete up to there)."""

    time: np.ndarray
    series: dict[str, np.ndarray]
    error: str | None = None
    terminated: str | None = None
    #: the connected String outputs ("FMU.variable") as they are at the end
    texts: dict[str, str] = field(default_factory=dict)


def run_fixed_step(fmus: dict[str, FMU | str], parameters: dict[str, dict[str, object]],
                   connections: list[FixedStepConnection], record: dict[str, list[str]], start: float, stop: float,
                   step: float, order: str = JACOBI, time_offset: bool = False,
                   factors: dict[str, int] | None = None, channel=None,
                   passes: int | None = None) -> FixedStepResult:
    """Run CS FMUs (name -> FMU or FMU file) with the fixed-step master; returns the times [s] and series
    "FMU.variable" over the communication points (a FixedStepResult). A step that fails ends the run
    there with the points before it; an FMU's terminate request ends it complete at the earliest
    request, with the point at it when that is the step's end. `parameters` are set in the instantiated
    state (in each variable's own unit and type); `record` names the outputs kept per FMU;
    `time_offset`: whether an FMU's default-experiment start shifts its time (a scenario's FMUs; an
    SSP's run on the SSD's own time); `factors`: decimation factors (FMU -> whole number of steps,
    default 1; see the module's text); `channel`, when given (engine.isolation), is a watching
    parent's: every step is marked in its trace and every communication point sent; `passes`: the
    initialisation's passes (default one per FMU; libcosim takes one more per transformed connection,
    see `run_ssp`)."""
    factors = factors or {}
    n_steps = bounded_step_count(start, stop, step)
    with ExitStack() as stack:
        blocks: dict[str, _Block] = {}
        order_names = _order(list(fmus), connections) if order == GAUSS_SEIDEL else list(fmus)
        for name in order_names:
            fmu = fmus[name]
            if not isinstance(fmu, FMU):
                fmu = stack.enter_context(FMU(fmu, name))
            instance = co_simulation(fmu, name)
            stack.callback(instance.close)
            if not time_offset:
                instance.time_offset = 0.0
            strings = {n for n, v in fmu.variables.items() if v.kind == STRING}
            inputs = [c.destination[1] for c in connections if c.destination[0] == name and c.destination[1] not in strings]
            sources = [c.source[1] for c in connections if c.source[0] == name]
            outputs = list(dict.fromkeys(record.get(name, []) + [n for n in sources if n not in strings]))
            text_outputs = list(dict.fromkeys(n for n in sources if n in strings))
            block = (_TracedBlock if channel is not None else _Block)(name, instance, inputs, outputs,
                                                                       factors.get(name, 1), text_outputs)
            if channel is not None:
                block.trace, block.index = channel.trace, list(fmus).index(name)
            blocks[name] = block
        for block in blocks.values():
            block.sources = []
            for c in connections:
                if c.destination[0] == block.name:
                    source = blocks[c.source[0]]
                    period = math.lcm(source.factor, block.factor)
                    if c.source[1] in source.texts:
                        block.text_sources.append((c.destination[1], source, c.source[1], period))
                    else:
                        block.sources.append((source, source.outputs.names.index(c.source[1]), c.factor, c.offset,
                                              period))
        ordered = [blocks[n] for n in order_names]
        _initialize(ordered, parameters, start, stop, passes)
        kept = {name: [b.outputs.names.index(v) for v in record.get(name, [])] for name, b in blocks.items()}
        columns = [(b, f"{b.name}.{b.outputs.names[i]}", i) for b in ordered for i in kept[b.name]]
        bound_values(n_steps, len(columns), step)
        data = np.empty((n_steps + 1, len(columns)))
        t0 = nanoseconds(start)
        h_ns = nanoseconds(step)
        _sample(data, 0, columns)
        # a step of n base steps from t_k is seconds(t_(k+n)) - seconds(t_k), as libcosim passes it (not seconds(n h):
        # the last bit differs, and an FMU whose integrator takes the step size drifts apart from libcosim's)
        for b in ordered:
            b.span_ns = b.factor * h_ns
            if b.factor > 1:  # its samples: the outputs of its last communication point
                b.shown = b.out_values.copy()
        decimated = [b for b in ordered if b.factor > 1]
        if channel is not None:
            channel.opened([], [label for _, label, _ in columns])
            channel.open_rows(1 + len(columns))
            channel.row(np.concatenate(((seconds(t0),), data[0])))
        rows, error, terminated = n_steps + 1, None, None
        gauss_seidel = order == GAUSS_SEIDEL
        k = 0
        try:
            for k in range(n_steps):
                t_ns = t0 + k * h_ns
                t = seconds(t_ns)
                stops = None  # (time, FMU) of the earliest terminate request in this step
                for b in ordered:
                    if k % b.factor == 0:
                        if gauss_seidel:
                            b.transfer_in()
                        # libcosim's step: to_double_duration(n h, t_k) = seconds(t_(k+n)) - seconds(t_k)
                        at = b.advance(t, seconds(t_ns + b.span_ns) - t)
                        if at is not None and (stops is None or at < stops[0]):
                            stops = (at, b.name)
                if not gauss_seidel:
                    for b in ordered:
                        b.transfer_in(k + 1)
                _show(decimated, k + 1)
                _sample(data, k + 1, columns)
                if stops is not None:  # complete up to the request; the point at its end if it is reached
                    t1 = seconds(t0 + (k + 1) * h_ns)
                    rows = k + 2 if stops[0] >= t1 - 1e-12 * max(1.0, abs(t1)) else k + 1
                    terminated = f"FMU {stops[1]!r} asked to terminate at t = {stops[0]:.6g} s"
                    break
                if channel is not None:
                    channel.row(np.concatenate(((seconds(t0 + (k + 1) * h_ns),), data[k + 1])))
        except (FMUError, CouplingError) as exc:  # the points before the failed step are kept
            rows, error = k + 1, str(exc)
        time = np.array([seconds(t0 + k * h_ns) for k in range(rows)])
        series = {label: data[:rows, j].copy() for j, (_, label, _) in enumerate(columns)}
        texts = {f"{b.name}.{n}": v for b in ordered for n, v in b.texts.items()}
        return FixedStepResult(time, series, error, terminated, texts)


def run_fixed_step_isolated(fmus: dict, labels: dict[str, str], timeout: float, timeout_key: str,
                            **arguments) -> FixedStepResult:
    """`run_fixed_step(fmus, **arguments)` in a forked child, watched (engine.isolation); `labels` name
    each FMU in a message ("component 'x' (x.fmu)"), `timeout` [s] bounds each FMU call (`timeout_key`
    names it). The FMUs are extracted here, so that their folders are removed whatever becomes of the
    child. Returns its FixedStepResult; after a crash or a hang, the communication points before it,
    with the failure as the error."""
    from .isolation import watch
    bounded_step_count(arguments["start"], arguments["stop"], arguments["step"])  # refused here, not in the child
    with ExitStack() as stack:
        opened = {}
        for name, fmu in fmus.items():
            if not isinstance(fmu, FMU):
                fmu = stack.enter_context(FMU(fmu, name))
            fmu.unzipped()
            opened[name] = fmu

        def work(channel):
            return run_fixed_step(opened, channel=channel, **arguments)

        out = watch(work, [labels.get(name, f"FMU {name!r}") for name in opened], timeout, timeout_key)
    if out.result is not None:
        return out.result
    if out.meta is None or out.rows is None or not len(out.rows):
        raise CouplingError(out.failure)
    columns = out.meta
    return FixedStepResult(out.rows[:, 0].copy(), {c: out.rows[:, j + 1].copy() for j, c in enumerate(columns)},
                           out.failure)


def _show(decimated: list[_Block], point: int) -> None:
    """The outputs of the decimated blocks whose step ends at communication point `point` become their samples."""
    for b in decimated:
        if point % b.factor == 0:
            b.shown[:] = b.out_values


def _sample(data: np.ndarray, row: int, columns) -> None:
    for j, (block, _, i) in enumerate(columns):
        data[row, j] = block.shown[i]


def _order(names: list[str], connections: list[FixedStepConnection]) -> list[str]:
    """Gauss-Seidel's order: the FMUs as the connection list first names them, then the rest."""
    seen: list[str] = []
    for c in connections:
        for n in (c.source[0], c.destination[0]):
            if n not in seen:
                seen.append(n)
    return seen + [n for n in names if n not in seen]


def _initialize(blocks: list[_Block], parameters: dict[str, dict[str, object]], start: float, stop: float,
                passes: int | None = None) -> None:
    """libcosim's initialisation: each FMU's experiment, parameters and start values and initialisation
    mode in the one calling sequence of every master (`Instance.enter_initialization`: FMI 2 setup
    experiment, values, enter; FMI 3 values, enter), one pass per FMU of (set transferred inputs, read
    outputs, transfer), leave initialisation mode (the values set read back), read and transfer. `passes`
    (default one per FMU) matters where outputs feed through to inputs in a loop (an algebraic loop):
    each pass carries the values one more hop around it."""
    for b in blocks:
        b.instance.enter_initialization(start, parameters.get(b.name, {}),
                                        connected=[*b.inputs.names, *(name for name, *_ in b.text_sources)])
    for _ in range(len(blocks) if passes is None else passes):
        for b in blocks:
            if b.pending:
                b.inputs.write()
            b.read()
        for b in blocks:
            b.transfer_in()
    for b in blocks:
        if b.pending:
            b.inputs.write()
            b.pending = False
        b.instance.exit_initialization()
        b.read()
    for b in blocks:
        b.transfer_in()


def run_ssp(plan, stop: float | None = None, step: float | None = None, order: str = JACOBI,
            isolation: str = "none", fmu_timeout: float = 60.0):
    """An SSP system on its own (cosim.ssp.SspPlan) with the fixed-step master: a `cosim.results.Run`
    named after the system, every FMU's outputs as "Component.variable" series. Its default experiment
    gives start and stop, libcosim's fixed-step annotation the step; `stop` and `step` override them.
    `isolation` "process" runs the FMUs in a watched child (engine.isolation): a crash, or an FMU call
    that does not return within `fmu_timeout` [s], ends the run incomplete with the points before it.
    A failed step ends it so too; an FMU's terminate request ends it complete at the request."""
    import time as clock

    from ..results.metrics import Window
    from ..results.run import Run
    from ..ssp.plan import named_by_package
    from .samples import first_non_finite
    system = plan.system
    stop = system.stop_time if stop is None else stop
    step = system.step if step is None else step
    if stop is None:
        raise ValueError(f"{system.path}: the SSD's DefaultExperiment gives no stopTime; give --stop")
    if step is None:
        raise ValueError(f"{system.path}: no step: the SSD has no osp:FixedStepAlgorithm baseStepSize; give --step")
    if not stop > system.start_time:
        raise ValueError(f"{system.path}: the stop time {stop:g} s is not after the start time {system.start_time:g} s")
    for what, t in (("start time", system.start_time), ("stop time", stop), ("step", step)):
        if math.isfinite(t) and not math.isfinite(t * 1e9):  # no integer nanosecond (libcosim's clock)
            raise ValueError(f"{system.path}: the {what} {t:g} s lies beyond the fixed-step master's clock "
                             "(integer nanoseconds, as libcosim's)")
    if not math.isfinite(stop):
        raise ValueError(f"{system.path}: the stop time {stop:g} s is not finite")
    if not (math.isfinite(step) and nanoseconds(step) >= 1):
        raise ValueError(f"{system.path}: the step {step:g} s is not a positive time of at least 1 ns (libcosim's "
                         "time resolution)")
    too_many = step_count(system.start_time, stop, step) > MAX_STEPS  # named by run_fixed_step
    for what, t in (("start time", system.start_time), ("stop time", stop), ("step", step)):
        if not too_many and not abs(t) <= MAX_TIME:
            raise ValueError(f"{system.path}: the {what} {t:g} s lies beyond libcosim's clock (integer nanoseconds, "
                             f"at most {MAX_TIME:.4g} s)")
    try:  # before any FMU is opened (in a child too)
        if not too_many:
            bound_values(step_count(system.start_time, stop, step), sum(len(v) for v in plan.record.values()), step)
    except ValueError as exc:
        raise ValueError(f"{system.path}: {exc}") from None
    connections = [FixedStepConnection(c.source, c.destination, c.factor, c.offset) for c in plan.connections]
    factors = {name: decimation_factor(hint, step) for name, hint in plan.step_hints.items()}
    if isolation not in ("none", "process"):
        raise ValueError(f"isolation {isolation!r}: expected 'none' or 'process'")
    if not (math.isfinite(fmu_timeout) and fmu_timeout > 0):
        raise ValueError(f"the FMU timeout {fmu_timeout:g} s is not a positive time")
    started = clock.perf_counter()
    # libcosim's initialisation: one pass per simulator and per function (a transformed connection)
    arguments = dict(parameters=plan.parameters, connections=connections, record=plan.record,
                     start=system.start_time, stop=stop, step=step, order=order, factors=factors,
                     passes=len(plan.fmus) + system.transformations)
    try:
        if isolation == "process":
            from pathlib import Path

            labels = {c.name: f"component {c.name!r} ({Path(c.source).name})" for c in system.components}
            result = run_fixed_step_isolated(dict(plan.fmus), labels, fmu_timeout, "--fmu-timeout", **arguments)
        else:
            result = run_fixed_step(dict(plan.fmus), **arguments)
    except ValueError as exc:  # a bound of the run (its step count): the file named
        raise ValueError(f"{system.path}: {exc}") from None
    except FMUError as exc:  # named by the package and the component, not the temporary extraction
        raise named_by_package(exc, system) from None
    except CouplingError as exc:  # an isolated child's FMU error before any point ("FMU 'x': ..."), named so too
        component = next((c.name for c in system.components if str(exc).startswith(f"FMU {c.name!r}: ")), None)
        if component is None:
            raise
        raise named_by_package(FMUError(component, str(exc).removeprefix(f"FMU {component!r}: ")), system) from None
    time, series, texts = result.time, result.series, result.texts
    status, message = (0, "complete") if result.error is None else (-1, result.error)
    if result.terminated:
        message = f"complete: {result.terminated}"
    names = list(series)
    bad = first_non_finite(np.column_stack([series[n] for n in names])) if names else None
    if bad is not None:  # the run is incomplete there: the samples before it are kept
        row, column = bad
        component, variable = names[column].rsplit(".", 1)
        status, message = -1, f"FMU {component!r}: output {variable!r} is not finite at t = {time[row]:.6g} s"
        time, series = time[:row], {k: v[:row] for k, v in series.items()}
    window = Window(0, max(len(time) - 1, 0), float(time[0]) if len(time) else system.start_time,
                    float(time[-1]) if len(time) else system.start_time, 0.0, 0.0, False)
    info = {"units": {k: v for k, v in plan.units.items() if k in series},
            "master": {"kind": "fixed-step", "order": order, "step": step, "start": system.start_time, "stop": stop,
                       "isolation": isolation,
                       "steps": len(time) - 1, "wall_time_s": round(clock.perf_counter() - started, 6),
                       # the components that step more than one base step at a time (osp:StepSizeHint)
                       "component_steps": {name: {"hint": plan.step_hints[name], "steps": n, "step": n * step}
                                           for name, n in factors.items()}},
            **({"strings": texts} if texts else {}),  # the connected String outputs at the stop
            **({"terminated": result.terminated} if result.terminated and status == 0 else {}),
            "system": {"name": system.name, "ssp_version": system.version,
                       **({"notes": list(system.notes)} if system.notes else {}),  # the warnings, kept
                       "components": {c.name: {"source": c.source, "fmi": plan.fmi_versions[c.name]}
                                      for c in system.components}}}
    return Run(system.name or "system", {"time": time, **series}, {}, window, info, status, message)



def integrate_fixed_step(system, progress: bool = True, error_controlled: bool = False, channel=None):
    """A scenario's mechanism and CS FMUs with the fixed-step master (`simulation.master: fixed-step`):
    the communication step is the output step; at each point the mechanism's signals are the prescribed
    motion's (a torque drive's state is integrated over the step by classical Runge-Kutta with the slider
    force and crank torque held, as a CS FMU of the mechanism with a fixed internal step would), every FMU
    steps with its inputs from the signals at the point (Jacobi) or from the latest outputs in
    connection order (Gauss-Seidel), and the outputs are passed on after the step. Returns the
    engine's CoupledRun (cosim.engine.samples), so series and metrics are those of any coupled run.
    `channel`, when given (engine.isolation), is a watching parent's: every FMU step is marked in its
    trace (the FMU by its place in the plan) and every sample sent."""
    from ..drives import integrated_output_step
    from .clock import coupling_tolerance
    from .coupled import Terminated, can_step_double
    from .samples import Samples, assemble_run, truncate_at_non_finite
    sim = system.simulation
    h_wanted = integrated_output_step(sim, system.drive)
    n = step_count(0.0, sim.duration, h_wanted, rounded=True)
    h_ns = nanoseconds(h_wanted, rounded=True)
    if abs(n * h_ns - nanoseconds(sim.duration, rounded=True)) > 1:
        raise CouplingError(f"simulation.duration ({sim.duration:g} s) is not a whole number of fixed steps "
                            f"(simulation.output_step {h_wanted:g} s)")
    h = seconds(h_ns)
    blocks = system.cs_blocks()
    order = blocks if sim.order == JACOBI else _ordered_blocks(blocks, system.plan.connections)
    samples = Samples(n + 1, system.size, len(system.signal_names), len(system.record_keys))
    #: the error-controlled master's step doubling, where every FMU can (engine.run._uncontrolled)
    doubled = error_controlled and all(can_step_double(b) for b in blocks)
    tolerance = coupling_tolerance(sim)
    y = system.initial_state()
    for b in blocks:
        b.cs_times, b.cs_values = [0.0], [system.cs_sample(b)]
    system.update(0.0, y, True)
    for b in blocks:  # the first outputs with the connected inputs set (feed-through), as the error-controlled clock
        b.set_inputs(system.v)
        b.cs_values = [system.cs_sample(b)]
    samples.add(0.0, y, system)
    trace = channel.trace if channel is not None else None
    place = {f.name: i for i, f in enumerate(system.plan.fmus)}
    if channel is not None:
        channel.open_rows(Samples.width(system.size, len(system.signal_names), len(system.record_keys)))
        channel.row(samples.row(0))
    error, terminated, steps = None, None, 0
    try:
        for k in range(n):
            t, t1 = seconds(k * h_ns), seconds((k + 1) * h_ns)
            held = list(system.v)  # the signals at (t, y): the sample just taken brought them there
            stops = []  # (time, block) of FMUs that asked to terminate in this step
            if doubled:  # the error-controlled master's step doubling, its step never halved
                for b in order:
                    b.set_inputs(held)
                for b in order:
                    saved = b.instance.get_state()
                    try:
                        difference, values = system.cs_doubled_step(b, t, h, saved)
                    except Terminated:  # the error-controlled master's own handling of the request
                        raise StepControlNeeded(f"FMU {b.name!r} asked to terminate near t = {t:.6g} s") from None
                    finally:
                        b.instance.free_state(saved)
                    if difference > tolerance and h > 1e-9:
                        raise StepControlNeeded(f"FMU {b.name!r}'s step from t = {t:.6g} s needs halving")
                    b.cs_times, b.cs_values = [t1], [values]
            elif sim.order == JACOBI or error_controlled:
                for b in order:
                    if trace is not None:
                        trace.mark(place[b.name], t, h, 0)
                    b.set_inputs(held)
                for b in order:
                    if trace is not None:
                        trace.mark(place[b.name], t, h, 1)
                    stopped = b.instance.do_step(t, t1 - t)  # libcosim's step (see run_fixed_step)
                    if stopped is not None:
                        stops.append((stopped, b))
                for b in order:
                    if trace is not None:
                        trace.mark(place[b.name], t, h, 2)
                    b.cs_times, b.cs_values = [t1], [system.cs_sample(b)]
            else:
                for b in order:  # each with the outputs as they are now (earlier FMUs already at t1)
                    system.update(t, y, True)
                    if trace is not None:
                        trace.mark(place[b.name], t, h, 0)
                    b.set_inputs(system.v)
                    if trace is not None:
                        trace.header[4] = 1
                    stopped = b.instance.do_step(t, t1 - t)  # libcosim's step (see run_fixed_step)
                    if stopped is not None:
                        stops.append((stopped, b))
                    if trace is not None:
                        trace.header[4] = 2
                    b.cs_times, b.cs_values = [t1], [system.cs_sample(b)]
            if system.torque_driven:
                y = _mechanism_step(system, held, t, t1, y)
            steps += 1
            if stops:  # the run ends complete at the earliest request; a sample at it when it is this step's end
                at, block = min(stops, key=lambda s: s[0])
                if at >= t1 - 1e-12 * max(1.0, abs(t1)):
                    samples.add(t1, y, system)
                raise Terminated(f"FMU {block.name!r} asked to terminate at t = {at:.6g} s", at, block)
            samples.add(t1, y, system)
            if channel is not None:
                channel.row(samples.row(samples.count - 1))
    except Terminated as stop:
        terminated = str(stop)
    except (FMUError, CouplingError) as exc:
        error = str(exc)
    if truncate_at_non_finite(system.record_keys, samples):
        error, terminated = samples.non_finite, None
    run = assemble_run(system, samples, error, steps, system.rhs_calls, None, terminated)
    if error_controlled:  # the error-controlled master's run where it had nothing to control (engine.run)
        run.communication = {"step": h, "smallest_step": h, "halvings": 0, "largest_coupling_defect": 0.0,
                             "tolerance": tolerance, "feedback": [],
                             "samples_between_communication_points": 0,
                             "note": ("no step control needed: no feedback loop, every step passed its step-doubling "
                                      "check at the output step, samples at the communication points" if doubled else
                                      "no step control applied: no feedback loop, no state get/set, samples at the "
                                      "communication points (run as the fixed-step master)")}
    else:
        run.communication = {"master": "fixed-step", "order": sim.order, "step": h}
    return run


def _ordered_blocks(blocks, connections) -> list:
    """Gauss-Seidel's order of a scenario's CS FMUs: as the connection list first names them."""
    names = _order([b.name for b in blocks], [FixedStepConnection((c.source.owner, ""), (c.destination.owner, ""))
                                              for c in connections])
    by_name = {b.name: b for b in blocks}
    return [by_name[n] for n in names if n in by_name]


def _mechanism_step(system, held: list[float], t: float, t1: float, y, substeps: int = 2):
    """A torque-driven mechanism from t to t1 with its inputs (slider forces, crank torque) held at their
    values of t: classical Runge-Kutta (order 4) in `substeps` equal steps, as a CS FMU of the mechanism
    with a fixed internal step would (no step control, like the master)."""
    import numpy as np
    acceleration = system.held_acceleration(held)
    a, w = float(y[0]), float(y[1])
    dt = (t1 - t) / substeps
    for _ in range(substeps):
        k1a, k1w = w, acceleration(a, w)
        k2a, k2w = w + 0.5 * dt * k1w, acceleration(a + 0.5 * dt * k1a, w + 0.5 * dt * k1w)
        k3a, k3w = w + 0.5 * dt * k2w, acceleration(a + 0.5 * dt * k2a, w + 0.5 * dt * k2w)
        k4a, k4w = w + dt * k3w, acceleration(a + dt * k3a, w + dt * k3w)
        a += dt / 6 * (k1a + 2 * k2a + 2 * k3a + k4a)
        w += dt / 6 * (k1w + 2 * k2w + 2 * k3w + k4w)
    if not (np.isfinite(a) and np.isfinite(w)):
        raise CouplingError(f"the mechanism diverged in the step from t = {t:.6g} s")
    out = np.array(y, dtype=float)
    out[0], out[1] = a, w
    return out
