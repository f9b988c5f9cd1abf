"""The one stepped loop of every torque-driven or coupled run: the mechanism, alone or coupled to FMUs.

Without FMUs the state is the crank angle and speed of a torque drive. With FMUs:

Model-Exchange FMUs are integrated together with the mechanism's states in one error-controlled
ODE solve (a scipy `OdeSolver`, stepped here so that a failure keeps the samples so far); their
inputs are set inside the right-hand side, so there is no hold-and-step lag. Co-Simulation FMUs
are stepped at a communication step h: their inputs are the coupled signals at the start of the
step, their outputs are extrapolated linearly from the last two communication points while the
continuous part is integrated over the step, and, where the FMU can get and set its state, the
step size is controlled by step doubling (one step of h against two of h/2).

Data flow per evaluation: mechanism states -> mechanism signals (time, crank angle and speed,
slider position and velocity) -> FMUs in dependency order -> mechanism inputs (slider force,
crank torque) -> crank acceleration (torque drive) and FMU state derivatives.

The right-hand side is lean: signals live in one list by index (`CoupledSystem.signal_names`), the
mechanism is the scalar kernel (`cosim.mechanism.kernel`), the FMU's C functions are bound once on
preallocated buffers, outputs are read only where something needs them inside the solve (a prescribed
drive needs no slider force), and recorded outputs are read only at the output samples, which are
taken from the solver's dense output, vectorised per step, into preallocated arrays (`Samples`).
"""

from __future__ import annotations

import math
from contextlib import ExitStack
from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK45, Radau
from tqdm import tqdm

from ..drives import integrated_sample_count
from ..errors import CouplingError, FMUError, SimulationError
from ..fmi.description import FMU
from ..fmi.instance import CoSimulationInstance, ModelExchangeInstance, co_simulation, model_exchange
from ..fmi.plan import CouplingPlan, Endpoint, Interface
from ..mechanism.kernel import ScalarKernel

SOLVERS = {"LSODA": LSODA, "Radau": Radau, "BDF": BDF, "RK45": RK45, "DOP853": DOP853}

#: the mechanism's signals, first in every signal list (their indices below)
MECHANISM_SIGNALS = ("mechanism.time", "mechanism.crank_angle", "mechanism.crank_speed", "mechanism.slider_position",
                     "mechanism.slider_velocity", "mechanism.slider_force", "mechanism.crank_torque")
TIME, ANGLE, SPEED, POSITION, VELOCITY, FORCE, TORQUE = range(len(MECHANISM_SIGNALS))


@dataclass
class _Coupled:
    """An instantiated FMU with its accessors for the connected inputs and the needed outputs."""

    name: str
    model_exchange: bool  # else co-simulation
    instance: ModelExchangeInstance | CoSimulationInstance
    input_names: list[str]
    #: per input: (index of the source signal, scale, offset): value = source * scale + offset (units)
    input_sources: list[tuple[int, float, float]]
    output_names: list[str]  # outputs other blocks need
    output_index: list[int]  # their signal indices
    record_names: list[str]
    #: whether the outputs are needed inside the solve (an FMU input or a torque drive uses them)
    outputs_in_rhs: bool = True
    state_slice: slice = field(default_factory=lambda: slice(0, 0))
    state_names: list[str] = field(default_factory=list)
    nx: int = 0
    step: float | None = None
    #: ME: the C setters of time, states and inputs with their buffers (CoupledSystem.update), and the
    #: C getter of the state derivatives with its arguments and its buffer as a numpy array
    fast: tuple = ()
    fast_derivatives: tuple = ()
    # co-simulation: outputs at the last two communication points, for linear extrapolation
    cs_times: list[float] = field(default_factory=list)
    cs_values: list[np.ndarray] = field(default_factory=list)

    def setup_accessors(self) -> None:
        self.inputs = self.instance.values(self.input_names)
        self.outputs = self.instance.values(self.output_names)
        self.recorded = self.instance.values(self.record_names)
        self._input_buffer = self.inputs._buf

    def set_inputs(self, v: list[float]) -> None:
        """Set the connected inputs from the signal values `v`, in the FMU's units."""
        if self.inputs.n:
            buffer = self._input_buffer
            for i, (j, k, o) in enumerate(self.input_sources):
                buffer[i] = v[j] * k + o
            self.inputs.write()

    def extrapolated(self, t: float) -> np.ndarray:
        if len(self.cs_times) == 1:
            return self.cs_values[-1]
        (t0, t1), (y0, y1) = self.cs_times[-2:], self.cs_values[-2:]
        return y1 + (y1 - y0) * (t - t1) / (t1 - t0)


class CoupledSystem:
    """Mechanism plus FMUs (possibly none); use as a context manager (FMUs are released on exit)."""

    def __init__(self, system):
        self.system = system
        self.name = system.name
        self.simulation = system.simulation
        self.drive = system.drive
        self.plan: CouplingPlan = system.plan or CouplingPlan()
        self.kernel = ScalarKernel(system.mechanism)
        self.torque_driven = system.drive.torque_driven
        self.gas_parameters = system.gas_parameters or {}
        self._stack = ExitStack()
        self.blocks: list[_Coupled] = []
        #: folders the FMU archives were extracted to (removed on exit; by a watchdog after a crash)
        self.extracted: list[str] = []
        #: unit of every recorded FMU variable, "FMU.variable" -> unit string of its description
        self.units: dict[str, str] = {}
        #: every Float64 parameter's value after initialisation, per FMU (SI as the FMU declares them)
        self.parameters: dict[str, dict[str, float]] = {}
        #: the coupled signals by index: the mechanism's, then every FMU output another block needs
        self.signal_names: list[str] = list(MECHANISM_SIGNALS)
        #: the recorded FMU outputs, "FMU.variable", in the order of `record`
        self.record_keys: list[str] = []
        self.rhs_calls = 0
        self.size = 2 if self.torque_driven else 0
        self.placeholder_state = False
        self._loop_signals: list[int] | None = None
        self._no_load = system.load is None

    # ------------------------------------------------------------------ set-up
    def __enter__(self) -> "CoupledSystem":
        try:
            self._open()
        except BaseException:
            self._stack.close()
            raise
        return self

    def __exit__(self, *exc) -> None:
        self._stack.close()

    def _open(self) -> None:
        plan, sim = self.plan, self.simulation
        needed = {str(c.source) for c in plan.connections}
        fmu_inputs = {str(c.source) for c in plan.connections if c.destination.owner != "mechanism"}
        index = {name: i for i, name in enumerate(self.signal_names)}
        offset = self.size
        # the signals at t = 0, so that every FMU starts from its connected inputs (set in initialisation
        # mode, as simulate_fmu does): the mechanism's first, each FMU's outputs as it is initialised
        self.v = [0.0] * len(self.signal_names)
        if self.torque_driven:
            angle, speed = self.drive.initial_angle, self.drive.initial_speed
        else:
            angle, speed, _ = self.drive.motion_at(0.0)
        self.v[TIME], self.v[ANGLE], self.v[SPEED] = 0.0, angle, speed
        self.v[POSITION], self.v[VELOCITY] = self.kernel.slider_state(angle, speed)
        for fp in plan.fmus:  # every FMU output something uses, indexed before any FMU opens (cycles)
            for name in (f"{fp.name}.{v}" for v in fp.outputs):
                if name in needed:
                    index[name] = len(self.signal_names)
                    self.signal_names.append(name)
                    self.v.append(0.0)
        for fp in plan.fmus:
            fmu = self._stack.enter_context(FMU(fp.path, fp.name))
            me = fp.interface is Interface.MODEL_EXCHANGE
            instance = model_exchange(fmu) if me else co_simulation(fmu)
            folder = str(fmu.unzipped())
            if not fmu.kept:  # a kept FMU's folder (a sweep's) outlives this run
                self.extracted.append(folder)
            self._stack.callback(instance.close)
            parameters = dict(fp.parameters)
            gas = {k: v for k, v in self.gas_parameters.get(fp.name, {}).items() if k in fmu.variables}
            parameters = {**gas, **parameters}
            inputs = [c for c in plan.inputs_of(fp.name)]
            # start values are set before initialisation: every one for a CS FMU (its states are its own),
            # the inputs for an ME FMU (whose states are set through fmi2/fmi3SetContinuousStates below)
            starts = {k: v for k, v in fp.start.items() if not me or fmu.variables[k].causality == "input"}
            connected = {c.destination.variable: self.v[index[str(c.source)]] * c.scale + c.offset
                         for c in inputs if str(c.source) in index}
            instance.initialize(0.0, {**parameters, **starts, **connected}, tolerance=sim.rtol, stop_time=sim.duration)
            if me and instance.terminate_requested:
                raise FMUError(fp.name, "asked to terminate during its initialisation")
            outputs = [v for v in fp.outputs if f"{fp.name}.{v}" in needed]
            block = _Coupled(fp.name, me, instance, [c.destination.variable for c in inputs],
                             [(index[str(c.source)], c.scale, c.offset) for c in inputs],
                             outputs, [index[f"{fp.name}.{v}"] for v in outputs], plan.record.get(fp.name, []),
                             outputs_in_rhs=self.torque_driven or any(f"{fp.name}.{v}" in fmu_inputs for v in outputs),
                             step=fp.step or fmu.default_step)
            block.setup_accessors()
            for j, x in zip(block.output_index, block.outputs.read().tolist()):  # for the FMUs downstream
                self.v[j] = x
            for n in block.record_names:  # an array records one column per element
                for element in fmu.variables[n].element_names():
                    self.record_keys.append(f"{fp.name}.{element}")
                    self.units[f"{fp.name}.{element}"] = fmu.variables[n].unit
            real_parameters = [n for n, v in fmu.variables.items() if v.causality == "parameter" and v.is_float64]
            self.parameters[fp.name] = dict(zip(real_parameters, map(float, instance.get_reals(real_parameters))))
            if me:
                block.nx = n = instance.nx
                block.state_slice = slice(offset, offset + n)
                block.state_names = fmu.state_names
                offset += n
                set_time, component, states, set_states, state_args = instance.fast_setters()
                block.fast = (set_time, component, states, block.state_slice, set_states, state_args,
                              *block.inputs.raw_setter())
                block.fast_derivatives = instance.fast_derivatives()
                state_starts = {k: v for k, v in fp.start.items() if fmu.variables[k].causality != "input"}
                if state_starts:  # the plan has checked that each names a continuous state
                    x = instance.states()
                    for name, value in state_starts.items():
                        x[block.state_names.index(name)] = value
                    instance.set_states(x)
            self.blocks.append(block)
        # ME FMUs without continuous states beside a prescribed drive: one state that stays 0 keeps them in
        # the stepped solve, whose steps (bounded by the output step) carry their event machinery
        self.placeholder_state = offset == 0 and any(b.model_exchange for b in self.blocks)
        self.size = offset or int(self.placeholder_state)
        self.mech_inputs = {
            target: [(index[str(c.source)], c.scale, c.offset) for c in plan.connections
                     if c.destination == Endpoint("mechanism", target)]
            for target in ("slider_force", "crank_torque")}
        self._force_inputs, self._torque_inputs = self.mech_inputs["slider_force"], self.mech_inputs["crank_torque"]
        #: the FMU outputs of a connection cycle (plan.cyclic), iterated to a fixed point in `update`
        self._loop_signals = ([j for b in self.blocks for j in b.output_index] if plan.cyclic else None)
        self._me_states = [b for b in self.blocks if b.model_exchange and b.nx]
        start, self._recording = 0, []
        for b in self.blocks:
            if b.record_names:
                self._recording.append((b, slice(start, start + b.recorded.n)))
                start += b.recorded.n

    def initial_state(self) -> np.ndarray:
        y = np.zeros(self.size)
        if self.torque_driven:
            y[0], y[1] = self.drive.initial_angle, self.drive.initial_speed
        for b in self._me_states:
            y[b.state_slice] = b.instance.states()
        return y

    # ------------------------------------------------------------------ evaluation
    def update(self, t: float, y: np.ndarray, mechanism_inputs: bool) -> float | None:
        """Bring every signal in `v` and every ME FMU to (t, y): mechanism signals, then each FMU in
        dependency order (time, states, inputs set; outputs read where needed), then, with
        `mechanism_inputs` (always for a torque drive), the slider force and crank torque. Returns the
        crank acceleration [rad/s^2] (a prescribed drive's, or the torque drive's when computed)."""
        v = self.v
        if self.torque_driven:
            angle, speed, acceleration = float(y[0]), float(y[1]), None
            mechanism_inputs = True
        else:
            angle, speed, acceleration = self.drive.motion_at(t)
        position, velocity = self.kernel.slider_state(angle, speed)
        v[TIME], v[ANGLE], v[SPEED], v[POSITION], v[VELOCITY] = t, angle, speed, position, velocity
        if self._loop_signals is None:
            self._evaluate_blocks(t, y, v, mechanism_inputs)
        else:
            self._settle_loops(t, y, v, mechanism_inputs)
        if mechanism_inputs:
            force = 0.0
            for j, k, o in self._force_inputs:
                force += v[j] * k + o
            torque = 0.0
            for j, k, o in self._torque_inputs:
                torque += v[j] * k + o
            v[FORCE], v[TORQUE] = force, torque
            if self.torque_driven:
                load = 0.0 if self._no_load else self._scenario_load(angle, position, velocity)
                acceleration = self.kernel.crank_acceleration(angle, speed, torque + self.drive.torque_at(speed),
                                                              force + load)
        return acceleration

    def _evaluate_blocks(self, t: float, y: np.ndarray, v: list[float], mechanism_inputs: bool) -> None:
        """One pass over the FMUs in evaluation order: time, states and inputs set, outputs read into `v`."""
        for b in self.blocks:
            if b.model_exchange:
                # the FMU's C functions straight from preallocated buffers; the statuses are or-ed
                # (0 OK, 1 Warning pass) and a failure is repeated through the checked calls, which name it
                set_time, component, states, state_slice, set_states, state_args, buffer, set_inputs, input_args = b.fast
                status = set_time(component, t)
                if states is not None:
                    states[:] = y[state_slice]
                    status |= set_states(*state_args)
                if input_args is not None:
                    for i, (j, k, o) in enumerate(b.input_sources):
                        buffer[i] = v[j] * k + o
                    status |= set_inputs(*input_args)
                if status > 1:
                    b.instance.set_time(t)
                    b.instance.set_states(y[state_slice])
                    b.set_inputs(v)
                if b.output_index and (mechanism_inputs or b.outputs_in_rhs):
                    values = b.outputs.read().tolist()
                else:
                    continue
            elif b.output_index:
                values = b.extrapolated(t)[: len(b.output_index)].tolist()
            else:
                continue
            for j, x in zip(b.output_index, values):
                if not math.isfinite(x):
                    raise FMUError(b.name, f"output {self.signal_names[j].split('.', 1)[1]!r} is not finite "
                                           f"at t = {t:.6g} s")
                v[j] = x

    #: fixed-point passes allowed for the FMUs of a cycle of connections at one evaluation
    MAX_LOOP_PASSES = 200
    #: relative change of every looped signal at which the fixed point is taken as reached
    LOOP_TOLERANCE = 1e-13

    def _settle_loops(self, t: float, y: np.ndarray, v: list[float], mechanism_inputs: bool) -> None:
        """Passes over the FMUs until the signals of their connection cycles stop changing: a cycle without
        feed-through settles exactly within as many passes as it has FMUs; an algebraic loop (feed-through
        all round) is solved by fixed-point iteration, which converges when the loop contracts, and fails
        naming its chain when it does not."""
        loop = self._loop_signals
        previous = [v[j] for j in loop]
        for _ in range(self.MAX_LOOP_PASSES):
            self._evaluate_blocks(t, y, v, mechanism_inputs)
            current = [v[j] for j in loop]
            change = max((abs(a - b) / max(abs(a), abs(b)) for a, b in zip(current, previous) if a != b), default=0.0)
            if change <= self.LOOP_TOLERANCE:
                return
            previous = current
        chains = "; ".join(" -> ".join(c) for c in self.plan.algebraic_loops) or "the connection cycle"
        raise CouplingError(f"the algebraic loop {chains} did not converge at t = {t:.6g} s: after "
                            f"{self.MAX_LOOP_PASSES} fixed-point passes its signals still change by "
                            f"{change:.3g} (relative); the loop does not contract (its loop gain is at least 1)")

    def derivative(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt at (t, y): the ODE's right-hand side."""
        self.rhs_calls += 1
        acceleration = self.update(t, y, False)
        dy = np.zeros(self.size) if self.placeholder_state else np.empty(self.size)
        if self.torque_driven:
            dy[0], dy[1] = y[1], acceleration
        for b in self._me_states:
            get_derivatives, args, derivatives = b.fast_derivatives
            if get_derivatives(*args) > 1:
                b.instance.derivatives()  # repeated through the checked call, which names the failure
            dy[b.state_slice] = derivatives
        return dy

    def record(self, t: float, y: np.ndarray, out: np.ndarray) -> float | None:
        """At an output sample: every signal in `v`, and the recorded FMU outputs written into `out` (in
        `record_keys` order; the run checks them finite, `truncate_at_non_finite`). Returns the crank
        acceleration."""
        acceleration = self.update(t, y, True)
        for b, where in self._recording:
            out[where] = b.recorded.read() if b.model_exchange else b.extrapolated(t)[len(b.output_names):]
        return acceleration

    def evaluate(self, t: float, y: np.ndarray, record: bool = False):
        """All coupled signals at (t, y) by name: (signals, crank acceleration, state derivative, recorded)
        (for inspection; the engine uses `update`, `derivative` and `record`)."""
        recorded = np.empty(len(self.record_keys))
        acceleration = self.record(t, y, recorded)
        signals = dict(zip(self.signal_names, self.v))
        dy = self.derivative(t, y)
        return signals, acceleration, dy, dict(zip(self.record_keys, map(float, recorded))) if record else {}

    def _scenario_load(self, angle: float, position: float, velocity: float) -> float:
        if self.system.load is None:
            return 0.0
        p = self.system.mechanism
        return float(np.asarray(self.system.load(np.array([angle]), np.array([position]), np.array([velocity]),
                                              p.mid_stroke, p.crank.length)).ravel()[0])

    def completed_step(self, t: float, y: np.ndarray) -> list["_Coupled"]:
        """After an accepted solver step, tell every ME FMU (fmi2/fmi3CompletedIntegratorStep) at the step's
        end; returns the FMUs that ask for a step event; a request to terminate ends the run complete."""
        asking = []
        for b in self.blocks:
            if not b.model_exchange or not b.instance.needs_completed_step:
                continue  # the FMU declares it does not need the call (FMI 2/3 model description)
            inst = b.instance
            inst.set_time(t)
            if b.nx:
                inst.set_states(y[b.state_slice])
            enter_event, terminate = inst.completed_step()
            if terminate:
                raise Terminated(f"FMU {b.name!r} asked to terminate at t = {t:.6g} s", t)
            if enter_event:
                asking.append(b)
        return asking

    def time_event_blocks(self, t: float) -> list["_Coupled"]:
        """The ME FMUs whose time event is due at t."""
        return [b for b in self.blocks if b.model_exchange and b.instance.next_event_time is not None
                and b.instance.next_event_time <= t + 1e-12 * max(1.0, abs(t))]

    # ------------------------------------------------------------------ co-simulation FMUs
    def cs_blocks(self) -> list[_Coupled]:
        return [b for b in self.blocks if not b.model_exchange]

    def cs_sample(self, b: _Coupled) -> np.ndarray:
        return np.concatenate([b.outputs.get(), b.recorded.get()])

    def cs_macro_step(self, t: float, h: float, tol: float) -> tuple[float, float]:
        """Step every CS FMU from t, inputs held at the signal values `v` of t. When all of them can get
        and set their state, h is halved until one step of h and two of h/2 agree to `tol` (relative);
        returns the step taken and the step suggested next."""
        blocks = self.cs_blocks()
        for b in blocks:
            b.set_inputs(self.v)
        if not all(b.instance.can_get_and_set_state and b.instance.fmu.variable_step for b in blocks):
            for b in blocks:
                _terminated(b, b.instance.do_step(t, h))
            return h, h
        while True:
            saved = [b.instance.get_state() for b in blocks]
            full = []
            for b in blocks:
                _terminated(b, b.instance.do_step(t, h))
                full.append(self.cs_sample(b))
            error = 0.0
            for b, state, y_full in zip(blocks, saved, full):
                b.instance.set_state(state)
                _terminated(b, b.instance.do_step(t, h / 2))
                _terminated(b, b.instance.do_step(t + h / 2, h / 2))
                y_half = self.cs_sample(b)
                if len(y_half):
                    error = max(error, float(np.max(np.abs(y_full - y_half) / np.maximum(np.abs(y_half), 1.0))))
            if error <= tol or h <= 1e-9:
                for b, state in zip(blocks, saved):
                    b.instance.free_state(state)
                return h, (2.0 * h if error < tol / 16 else h)
            for b, state in zip(blocks, saved):
                b.instance.set_state(state)
                b.instance.free_state(state)
            h /= 2


def _terminated(b: _Coupled, at: float | None) -> None:
    """A CS FMU that asked to terminate (`do_step` returned its last successful time) ends the run there."""
    if at is not None:
        raise Terminated(f"FMU {b.name!r} asked to terminate at t = {at:.6g} s", at)


class _EventLocator:
    """State, time and step events of the ME FMUs (FMI 2 and 3 Model Exchange).

    State events: after every accepted step the event indicators are evaluated at the step's end; an
    indicator that crosses zero (FMI 2's definition: from z > 0 to z <= 0, or from z <= 0 to z > 0) is
    located by bisection on the solver's dense output, with the inputs the mechanism gives at each
    trial time, to the solver's time resolution; the event is handled at the first instant after the
    crossing. Time events: the solver is bounded by the earliest `nextEventTime`. Step events: from
    CompletedIntegratorStep. At an event the FMU enters Event Mode, updates its discrete states until
    it needs no more, and the solve restarts from its (possibly changed) states. Event times and
    counts are recorded per FMU."""

    MAX_BISECTIONS = 200
    MAX_EVENTS = 1_000_000

    def __init__(self, system: CoupledSystem):
        self.system = system
        self.blocks = [b for b in system.blocks if b.model_exchange and b.instance.nz]
        self.log: dict[str, list[float]] = {b.name: [] for b in system.blocks if b.model_exchange}
        #: the events after which the FMU's continuous states changed (a bounce, a reset)
        self.jumps: dict[str, list[float]] = {b.name: [] for b in system.blocks if b.model_exchange}
        self.count = 0
        self._pending: list[np.ndarray] | None = None  # indicators at the end of the step just taken
        self._z = self._indicators(0.0, system.initial_state()) if self.blocks else None

    def next_time_event(self) -> float:
        times = [b.instance.next_event_time for b in self.system.blocks
                 if b.model_exchange and b.instance.next_event_time is not None]
        return min(times) if times else np.inf

    def _indicators(self, t: float, y: np.ndarray) -> list[np.ndarray]:
        self.system.update(t, y, False)  # sets time, states and inputs of every ME FMU
        return [b.instance.indicators() for b in self.blocks]

    @staticmethod
    def _crossed(before: np.ndarray, after: np.ndarray) -> np.ndarray:
        return ((before > 0) & (after <= 0)) | ((before <= 0) & (after > 0))

    def locate(self, t_old: float, t_new: float, dense) -> tuple[float, list[_Coupled]] | None:
        """The first state event in (t_old, t_new] and the FMUs it concerns, or None."""
        if not self.blocks:
            return None
        before = self._z
        after = self._indicators(t_new, dense(t_new))
        if not any(self._crossed(a, b).any() for a, b in zip(before, after)):
            self._pending = after
            return None
        lo, hi = t_old, t_new
        resolution = 1e-12 * max(1.0, abs(t_new)) + 1e-15
        for _ in range(self.MAX_BISECTIONS):
            if hi - lo <= resolution:
                break
            mid = 0.5 * (lo + hi)
            z_mid = self._indicators(mid, dense(mid))
            if any(self._crossed(a, m).any() for a, m in zip(before, z_mid)):
                hi = mid
            else:
                lo, before = mid, z_mid
        z_hi = self._indicators(hi, dense(hi))
        blocks = [b for b, a, z in zip(self.blocks, before, z_hi) if self._crossed(a, z).any()]
        return hi, blocks

    def accept(self, t: float, y: np.ndarray) -> None:
        """The step to t had no state event: its indicators become the reference of the next step."""
        if self.blocks:
            self._z = self._pending if self._pending is not None else self._indicators(t, y)
            self._pending = None

    def handle(self, t: float, y: np.ndarray, blocks: list[_Coupled]) -> np.ndarray:
        """Handle an event of `blocks` at time t with the continuous state y; returns the state to restart from."""
        self.system.update(t, y, False)
        for b in blocks:
            changed = b.instance.handle_event(t)
            self.log[b.name].append(t)
            if changed:
                self.jumps[b.name].append(t)
            if b.instance.terminate_requested:
                raise Terminated(f"FMU {b.name!r} asked to terminate at t = {t:.6g} s", t)
            if changed and b.instance.nx:
                y[b.state_slice] = b.instance.states()
        self.count += 1
        if self.count > self.MAX_EVENTS:
            raise CouplingError(f"more than {self.MAX_EVENTS} events by t = {t:.6g} s (chattering)")
        if self.blocks:
            self._z = self._indicators(t, y)
            self._pending = None
        return y

    def summary(self) -> dict[str, dict]:
        return {name: {"count": len(times), "times": times[:1000], "state_changes": self.jumps[name][:1000]}
                for name, times in self.log.items() if times}


class Terminated(Exception):
    """An FMU asked to end the simulation (terminateSimulation) at `time`."""

    def __init__(self, message: str, time: float):
        super().__init__(message)
        self.time = time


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


class _CoSimulationClock:
    """Advances the CS FMUs macro step by macro step, each step's inputs taken from the coupled signals.

    Between communication points the continuous part sees each CS output extrapolated linearly from
    the last two points. After every step the output the FMU actually reached is compared with that
    prediction: the coupling defect |y - y_predicted| / max |y| estimates the local error of the
    coupling itself (the inputs are held over the step, an explicit scheme, so a stiff feedback such
    as a motor's torque-speed slope against the crank's inertia makes a too-long step overshoot and
    diverge, which the FMU's own outputs and step doubling do not show). The communication step is
    controlled on it: halved when the defect exceeds the tolerance, doubled again (up to the step the
    scenario gives) when it is far below. A defect that stays of order one at the smallest allowed
    step (`MAX_REDUCTIONS` halvings) fails the run, incomplete, with the samples so far."""

    MAX_REDUCTIONS = 10
    UNSTABLE_STEPS = 20

    def __init__(self, system: CoupledSystem, y0: np.ndarray, default_step: float, t_out: np.ndarray | None = None):
        self.system = system
        self.blocks = system.cs_blocks()
        sim = system.simulation
        #: the largest coupling defect between consecutive output samples (bounded by the output grid)
        self.t_out = t_out if t_out is not None else np.array([0.0, sim.duration])
        self.defects = np.zeros(len(self.t_out))
        self.duration = sim.duration
        self.tolerance = max(sim.rtol, 1e-6) ** 0.5
        self.h_max = min((b.step or default_step) for b in self.blocks) if self.blocks else np.inf
        #: an FMU that cannot change its communication step keeps every CS FMU at that step (the plan
        #: checked that the steps agree and that the duration is a whole number of them)
        self.fixed = any(not b.instance.fmu.variable_step for b in self.blocks)
        self.h_min = self.h_max if self.fixed else self.h_max / 2 ** self.MAX_REDUCTIONS
        self.h = self.h_ceiling = self.h_max
        self.t = 0.0
        self._scale = {b.name: 1e-300 for b in self.blocks}
        self._unstable = self._growth = 0
        self._last_defect, self._last_taken = 0.0, 0.0
        #: the smallest communication step the defect control took, and how often it halved the step
        self.smallest_step, self.halvings, self.largest_defect = self.h_max, 0, 0.0
        for b in self.blocks:
            b.cs_times, b.cs_values = [0.0], [system.cs_sample(b)]
        if self.blocks:  # the connected inputs are set before the first outputs are read (feed-through)
            system.update(0.0, y0, True)
            for b in self.blocks:
                b.set_inputs(system.v)
                b.cs_values = [system.cs_sample(b)]

    def summary(self) -> dict[str, float]:
        """How the communication step was controlled (empty without CS FMUs)."""
        if not self.blocks:
            return {}
        return {"step": self.h_max, "smallest_step": self.smallest_step, "halvings": self.halvings,
                "largest_coupling_defect": self.largest_defect, "tolerance": self.tolerance}

    def _defect(self, t1: float) -> float:
        """The largest relative coupling defect of the step just taken, and the blocks moved on to t1."""
        defect = 0.0
        for b in self.blocks:
            actual = self.system.cs_sample(b)
            coupled = actual[:len(b.output_names)]  # the outputs something else uses (recorded ones couple nothing)
            if len(coupled):
                self._scale[b.name] = max(self._scale[b.name], float(np.max(np.abs(coupled))))
                if len(b.cs_times) > 1:
                    predicted = b.extrapolated(t1)[:len(b.output_names)]
                    defect = max(defect, float(np.max(np.abs(coupled - predicted))) / self._scale[b.name])
            b.cs_times = [b.cs_times[-1], t1]
            b.cs_values = [b.cs_values[-1], actual]
        return defect

    def advance(self, until: float, state_at) -> None:
        """Step the CS FMUs until their time exceeds `until` (or the end); state_at(t) gives y(t)."""
        while self.blocks and self.t <= until + 1e-12 and self.t < self.duration - 1e-12:
            self.system.update(self.t, state_at(self.t), True)
            taken, suggested = self.system.cs_macro_step(self.t, min(self.h, self.duration - self.t), self.tolerance)
            self.t += taken
            defect = self._defect(self.t)
            self.largest_defect = max(self.largest_defect, defect)
            i = min(int(np.searchsorted(self.t_out, self.t)), len(self.defects) - 1)
            self.defects[i] = max(self.defects[i], defect)
            h = self.h if self.fixed else min(suggested, self.h)
            # a defect that grows step after step at the same step size is the coupling diverging: a step
            # this long is never taken again (a stiff loop would diverge again); a single large defect (a
            # fast transient) only halves the next step
            self._growth = self._growth + 1 if defect > 1.5 * self._last_defect and taken == self._last_taken else 0
            self._last_defect, self._last_taken = defect, taken
            if self._growth >= 3 and defect > self.tolerance:
                self.h_ceiling = min(self.h_ceiling, h / 2)
                self._growth = 0
            if defect > self.tolerance and h > self.h_min * 1.5:
                h /= 2
                self.halvings += 1
            elif defect < self.tolerance / 10 and not self.fixed:
                h = min(2 * h, self.h_ceiling)
            h = self.h_max if self.fixed else min(h, self.h_ceiling)
            self._unstable = self._unstable + 1 if defect > 0.5 and h <= self.h_min * 1.5 else 0
            if self._unstable >= self.UNSTABLE_STEPS:
                raise CouplingError(f"the co-simulation is unstable at t = {self.t:.6g} s: the CS outputs jump by "
                                    f"{100 * defect:.0f} % of their range at every communication step even at "
                                    f"h = {h:.3g} s; give the FMU a smaller step (fmus.<name>.step)")
            self.h = h
            self.smallest_step = min(self.smallest_step, h)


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

    @classmethod
    def from_chunks(cls, chunks: list[tuple[np.ndarray, ...]]) -> "Samples":
        samples = cls.__new__(cls)
        samples.time, samples.state, samples.accel, samples.signals, samples.recorded = (
            np.concatenate(parts) for parts in zip(*chunks))
        samples.count, samples.non_finite = len(samples.time), None
        return samples


def integrate(system: CoupledSystem, progress: bool = True, on_rows=None) -> CoupledRun:
    """Run the coupled system over the scenario's duration, sampling at the output step.

    The continuous part (mechanism and ME FMUs) is one error-controlled solve; CS FMUs are stepped
    whenever the continuous solution reaches their communication time, with inputs from it, so the
    continuous part sees their outputs interpolated between, or extrapolated beyond, the last two
    communication points (its steps are limited to the communication step). `on_rows`, if given,
    receives the samples as they are taken, in chunks (`Samples.chunk`)."""
    sim = system.simulation
    duration = sim.duration
    step = sim.output_step or 1e-3
    t_out = np.linspace(0.0, duration, integrated_sample_count(sim))
    samples = Samples(len(t_out), system.size, len(system.signal_names), len(system.record_keys))
    sent = [0]

    def sample(t: float, y: np.ndarray) -> None:
        samples.add(t, y, system)
        if on_rows is not None and samples.count - sent[0] >= STREAM_ROWS:  # the samples so far, to a watchdog
            on_rows(samples.chunk(sent[0], samples.count))
            sent[0] = samples.count

    bar = tqdm(total=duration, desc=f"{system.name}: {'co-simulation' if system.blocks else 'simulating'}", unit="s", leave=False,
               disable=not progress or None, bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s [{elapsed}<{remaining}]")
    y0 = system.initial_state()
    next_out, steps, error, clock, terminated, dense, events = 0, 0, None, None, None, None, None
    try:
        clock = _CoSimulationClock(system, y0, step, t_out)
        if system.size == 0:
            # no continuous states: the CS FMUs step, algebraic ME FMUs are evaluated at the samples
            for t in t_out:
                clock.advance(float(t), lambda _t: y0)
                sample(float(t), y0)
                next_out += 1
                bar.update(float(t) - bar.n)
        else:
            clock.advance(0.0, lambda _t: y0)
            max_step = min(sim.max_step or np.inf, clock.h_max, step if system.placeholder_state else np.inf)
            events = _EventLocator(system)
            # the dense output is built only when a step has samples, event indicators or CS FMUs to serve
            always_dense = bool(events.blocks or clock.blocks)
            times = t_out.tolist()  # plain floats: the sample search below runs once per step
            stepping_fmus = bool(clock.blocks)
            completing = any(b.model_exchange and b.instance.needs_completed_step for b in system.blocks)

            def start(t: float, y: np.ndarray):
                """A fresh solver from (t, y), bounded by the next time event of any ME FMU."""
                return SOLVERS[sim.method](system.derivative, t, y, min(duration, events.next_time_event()),
                                           rtol=sim.rtol, atol=sim.atol, max_step=max_step)

            solver = start(0.0, y0)
            sample(0.0, y0)
            next_out = 1
            while True:
                if solver.status != "running":
                    if solver.t >= duration - 1e-12 * max(1.0, duration):
                        break
                    # a time event: the solver stopped at it
                    y_new = events.handle(solver.t, np.array(solver.y), system.time_event_blocks(solver.t))
                    solver = start(solver.t, y_new)
                    continue
                t_old = solver.t
                message = solver.step()
                steps += 1
                t_new, y_now = solver.t, solver.y
                if solver.status == "failed":
                    raise CouplingError(f"the ODE solver failed at t = {t_new:.6g} s: {message}")
                total = float(y_now.sum())  # not finite when any state is not (or the sum overflows)
                if total - total != 0.0 and not np.isfinite(y_now).all():
                    raise CouplingError(_diverged(system, y_now, t_new))
                if system.torque_driven and abs(y_now[1]) > sim.max_speed:
                    raise CouplingError(f"the solver diverged at t = {t_new:.6g} s: the crank speed "
                                        f"{y_now[1]:.4g} rad/s exceeds simulation.max_speed ({sim.max_speed:g} rad/s)")
                if solver.step_size is not None and solver.step_size < 1e-13 * max(1.0, abs(t_new)):
                    raise CouplingError(f"the solver stalled at t = {t_new:.6g} s: step size {solver.step_size:.3g} s")
                due = next_out < len(times) and times[next_out] <= t_new + 1e-12
                if always_dense or due:
                    dense = solver.dense_output()
                crossing = events.locate(t_old, t_new, dense) if events.blocks else None
                t_end = t_new if crossing is None else crossing[0]
                stop = next_out
                while stop < len(times) and times[stop] <= t_end + 1e-12 and (crossing is None or times[stop] < t_end):
                    stop += 1
                if stop > next_out:  # this step's samples, from one vectorised call of the dense output
                    states = np.atleast_2d(dense(t_out[next_out:stop]).T)
                    for t, y in zip(t_out[next_out:stop].tolist(), states):
                        sample(t, y)
                    next_out = stop
                if stepping_fmus:
                    clock.advance(t_end, dense)
                if progress:
                    bar.update(t_end - bar.n)
                if crossing is not None:  # a state event: handle it and restart from the FMUs' new states
                    te, blocks = crossing
                    y_new = events.handle(te, np.array(dense(te)), blocks)
                    solver = start(te, y_new)
                    continue
                step_event = system.completed_step(t_new, y_now) if completing else None
                if step_event:
                    y_new = events.handle(t_new, np.array(y_now), step_event)
                    solver = start(t_new, y_new)
                events.accept(solver.t, solver.y)
    except Terminated as stop:  # the FMU asked to stop: the run ends here, complete
        terminated = str(stop)
        while dense is not None and next_out < len(t_out) and t_out[next_out] <= stop.time + 1e-12:
            sample(float(t_out[next_out]), dense(t_out[next_out]))
            next_out += 1
        # samples taken past the stop (a CS FMU stops inside its macro step) are not the FMU's
        samples.count = int(np.searchsorted(samples.time[:samples.count], stop.time + 1e-12, side="right"))
        sent[0] = min(sent[0], samples.count)
    except (FMUError, CouplingError, SimulationError) as exc:  # samples so far are kept
        error = str(exc)
    finally:
        bar.close()
    if truncate_at_non_finite(system.record_keys, samples):
        error, terminated = samples.non_finite, None
        sent[0] = min(sent[0], samples.count)
    if on_rows is not None and samples.count > sent[0]:
        on_rows(samples.chunk(sent[0], samples.count))
    if not samples.count:
        raise CouplingError(error or "nothing was simulated")
    return assemble_run(system, samples, error, steps, system.rhs_calls, clock, terminated, events)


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


def truncate_at_non_finite(record_keys: list[str], samples: Samples) -> bool:
    """End the samples before the first one with a NaN or infinite recorded output (the run is then
    incomplete there; `samples.non_finite` names the FMU, the output and the time); True if it did."""
    recorded = samples.recorded[:samples.count]
    bad = ~np.isfinite(recorded)
    if not bad.any():
        return False
    row = int(np.argmax(bad.any(axis=1)))
    fmu, name = record_keys[int(np.argmax(bad[row]))].split(".", 1)
    samples.non_finite = f"FMU {fmu!r}: recorded output {name!r} is not finite at t = {samples.time[row]:.6g} s"
    samples.count = row
    return True


def _defect_at_samples(clock: _CoSimulationClock | None, time: np.ndarray) -> np.ndarray | None:
    """The coupling defect of the CS steps that ended in each sample interval, on the samples' times."""
    if clock is None or not clock.blocks:
        return None
    index = np.clip(np.searchsorted(clock.t_out, time), 0, len(clock.defects) - 1)
    return clock.defects[index]


def _diverged(system: CoupledSystem, y: np.ndarray, t: float) -> str:
    bad = np.flatnonzero(~np.isfinite(y))
    i = int(bad[0])
    if system.torque_driven and i < 2:
        return f"the solver diverged at t = {t:.6g} s: the crank {'angle' if i == 0 else 'speed'} is not finite"
    for b in system.blocks:
        if b.model_exchange and b.state_slice.start <= i < b.state_slice.stop:
            name = b.state_names[i - b.state_slice.start]
            return f"the solver diverged at t = {t:.6g} s: state {name!r} of FMU {b.name!r} is not finite"
    return f"the solver diverged at t = {t:.6g} s"
