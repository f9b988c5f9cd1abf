"""The coupled system at one instant: the mechanism (scalar kernel) and its FMUs, signals by index.

`CoupledSystem` opens the FMUs of a plan, sets them up in initialisation mode from the connected
signals, and evaluates everything the engine's solve needs: `update` (mechanism signals, then each FMU
in dependency order, connection cycles to a fixed point, then the mechanism's inputs and a torque
drive's crank acceleration), `derivative` (the ODE's right-hand side), `record` (the outputs at a
sample), completed-step calls and the Co-Simulation macro step. The hot path calls the FMUs' C
functions straight from preallocated buffers (`cosim.fmi.instance`).
"""

from __future__ import annotations

import math
from contextlib import ExitStack
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from ..errors import CouplingError, FMUError
from ..fmi.description import FMU
from ..fmi.instance import CoSimulationInstance, ModelExchangeInstance, co_simulation, model_exchange
from ..fmi.plan import CouplingPlan, Endpoint, Interface
from ..mechanism.kernel import ScalarKernel
from ..mechanism.multi_slider import MultiKernel
from .faults import force_amplitude

#: the amplitude of a test's injected force on the slider [N] (engine/faults.py), set by each CoupledSystem
_FAULT_FORCE = 0.0

#: the mechanism's signals, first in every signal list (their indices below)
MECHANISM_SIGNALS = ("mechanism.time", "mechanism.crank_angle", "mechanism.crank_speed", "mechanism.slider_position",
                     "mechanism.slider_velocity", "mechanism.slider_force", "mechanism.crank_torque")
TIME, ANGLE, SPEED, POSITION, VELOCITY, FORCE, TORQUE = range(len(MECHANISM_SIGNALS))
#: a multi-slider machine's signals: the shaft's (time, crank angle and speed, crank torque), then per unit
#: NAME its crank angle, slider position, velocity and force (`machine_signals`)
MACHINE_TORQUE, MACHINE_UNITS, UNIT_SIGNALS = 3, 4, 4


def machine_signals(units) -> list[str]:
    """The signal names of a multi-slider machine with units `units`, by index."""
    names = ["mechanism.time", "mechanism.crank_angle", "mechanism.crank_speed", "mechanism.crank_torque"]
    for u in units:
        names += [f"mechanism.{u}.crank_angle", f"mechanism.{u}.slider_position", f"mechanism.{u}.slider_velocity",
                  f"mechanism.{u}.slider_force"]
    return names


@dataclass(slots=True)
class _Coupled:
    """An instantiated FMU with its accessors for the connected inputs and the needed outputs (slots: the
    right-hand side reads its fields at every evaluation)."""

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
    #: model exchange: the discrete inputs (set in Event Mode only), their sources as `input_sources`, and
    #: the values last set
    discrete_names: list[str] = field(default_factory=list)
    discrete_sources: list[tuple[int, float, float]] = field(default_factory=list)
    discrete_set: list[float] = field(default_factory=list)
    #: positions of the recorded values that are kept (single elements of an array), None for all
    record_keep: np.ndarray | None = None
    #: co-simulation: the inputs fed by other CS FMUs' outputs (CoupledSystem.cs_sample_at_point)
    cs_fed: list[tuple] = field(default_factory=list)
    #: co-simulation: which of the outputs then recorded values (elements) are discrete (variability
    #: discrete, or an Integer, Boolean or Enumeration): held from the last communication point at or
    #: before the time, never interpolated; None when none is
    hold: np.ndarray | None = None
    #: whether this FMU's outputs can come back to its own inputs (through FMUs or a torque-driven
    #: mechanism): only then is its coupling defect a measure of the coupling's convergence
    in_loop: bool = True
    #: the accessors (`setup_accessors`) of the inputs set in the right-hand side, the discrete inputs, the
    #: outputs something needs and the recorded ones, and the inputs' buffer
    inputs: Any = None
    discrete_inputs: Any = None
    outputs: Any = None
    recorded: Any = None
    sampled: Any = None
    n_outputs: int = 0
    _input_buffer: Any = None

    def setup_accessors(self) -> None:
        self.inputs = self.instance.values(self.input_names)
        self.discrete_inputs = self.instance.values(self.discrete_names)
        self.outputs = self.instance.values(self.output_names)
        self.recorded = self.instance.values(self.record_names)
        #: co-simulation: the outputs, then the recorded values, in one call (CoupledSystem.cs_sample)
        self.sampled = self.instance.values(self.output_names + self.record_names)
        self.n_outputs = len(self.output_names)
        self._input_buffer = self.inputs._buf

    def set_inputs(self, v: list[float]) -> None:
        """Set the connected inputs from the signal values `v`, in the FMU's units."""
        if self.inputs.n:
            buffer = self._input_buffer
            for i, (j, k, o) in enumerate(self.input_sources):
                buffer[i] = v[j] * k + o
            self.inputs.write()

    def extrapolated(self, t: float) -> np.ndarray:
        """The CS outputs, then the recorded values, at t: linear through the last two communication points
        (interpolated between them, extrapolated beyond), discrete ones held from the last point at or
        before t."""
        if len(self.cs_times) == 1:
            return self.cs_values[-1]
        (t0, t1), (y0, y1) = self.cs_times[-2:], self.cs_values[-2:]
        y = y1 + (y1 - y0) * (t - t1) / (t1 - t0)
        if self.hold is not None:
            y = np.where(self.hold, y1 if t >= t1 - 1e-12 * max(1.0, abs(t1)) else y0, y)
        return y

    def at_communication_point(self, t: float) -> bool:
        """Whether t is one of the last two communication points (its outputs there are the FMU's own)."""
        eps = 1e-12 * max(1.0, abs(t))
        times = self.cs_times
        return abs(t - times[-1]) <= eps or (len(times) > 1 and abs(t - times[-2]) <= eps)


@dataclass(frozen=True)
class _DiscreteWiring:
    """The ME FMUs with connected discrete inputs (`fed`), and whether a CS output feeds one (the solve then
    stops at every communication point, where such a source changes) or a continuous signal does (the
    mechanism's, an ME FMU's continuous output: it is sampled and held at the output samples, where the
    solve stops)."""

    fed: list
    from_cs: bool = False
    from_continuous: bool = False


class CoupledSystem:
    """Mechanism plus FMUs (possibly none); use as a context manager (FMUs are released on exit).

    Its attributes stay at most 30: CPython shares one key table among an object's attribute dicts only up
    to 30 keys, and the right-hand side's attribute reads are measurably slower beyond (2-3 %)."""

    def __init__(self, system):
        self.system = system
        self.name = system.name
        self.simulation = system.simulation
        self.drive = system.drive
        self.plan: CouplingPlan = system.plan or CouplingPlan()
        units = system.mechanism.unit_names if getattr(system, "multi_slider", False) else None
        self.kernel = ScalarKernel(system.mechanism) if units is None else MultiKernel(system.mechanism)
        #: a multi-slider machine's (None for a single mechanism): per unit, its slider force's signal index
        #: and its connected sources (set when the FMUs open)
        self._unit_forces: list | None = None if units is None else []
        self.torque_driven = system.drive.torque_driven
        global _FAULT_FORCE  # a test's injected force on the slider [N amplitude] (engine/faults.py; 0 in every real run)
        _FAULT_FORCE = force_amplitude("unrecorded_force")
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
        self.signal_names: list[str] = list(MECHANISM_SIGNALS) if units is None else machine_signals(units)
        #: the recorded FMU outputs, "FMU.variable", in the order of `record`
        self.record_keys: list[str] = []
        self.rhs_calls = 0
        #: output samples at which some CS FMU's outputs are interpolated (not at its communication point)
        self.samples_between_communication_points = 0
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
        discrete_me_signals: set[int] = set()  # the discrete outputs of ME FMUs (they change at events only)
        if self.torque_driven:
            angle, speed = self.drive.initial_angle, self.drive.initial_speed
        else:
            angle, speed, _ = self.drive.motion_at(0.0)
        self.v[TIME], self.v[ANGLE], self.v[SPEED] = 0.0, angle, speed
        if self._unit_forces is None:
            self.v[POSITION], self.v[VELOCITY] = self.kernel.slider_state(angle, speed)
        else:
            self._machine_motion(angle, speed, self.v)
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
            continuous_states = {k for k in fp.start if me and fmu.variables[k].causality != "input"
                                 and fmu.variables[k].variability == "continuous"}
            starts = {k: v for k, v in fp.start.items() if k not in continuous_states}
            connected = {c.destination.variable: self.v[index[str(c.source)]] * c.scale + c.offset
                         for c in inputs if str(c.source) in index}
            instance.initialize(0.0, {**parameters, **starts, **connected}, tolerance=sim.rtol, stop_time=sim.duration)
            if me and instance.terminate_requested:
                raise FMUError(fp.name, "asked to terminate during its initialisation")
            outputs = [v for v in fp.outputs if f"{fp.name}.{v}" in needed]
            # an ME FMU's discrete inputs (variability discrete, Integer, Boolean, Enumeration) may be set in
            # initialisation and Event Mode only: they are kept apart from the inputs set in the right-hand side
            discrete = [c for c in inputs if me and _discrete(fmu.variables[c.destination.variable])]
            inputs = [c for c in inputs if c not in discrete]
            block = _Coupled(fp.name, me, instance, [c.destination.variable for c in inputs],
                             [(index[str(c.source)], c.scale, c.offset) for c in inputs],
                             outputs, [index[f"{fp.name}.{v}"] for v in outputs], plan.record.get(fp.name, []),
                             outputs_in_rhs=self.torque_driven or any(f"{fp.name}.{v}" in fmu_inputs for v in outputs),
                             step=fp.step)
            if me:  # the discrete outputs of an ME FMU change at its events only
                discrete_me_signals |= {index[f"{fp.name}.{n}"] for n in outputs if _discrete(fmu.variables[n])}
            block.discrete_names = [c.destination.variable for c in discrete]
            block.discrete_sources = [(index[str(c.source)], c.scale, c.offset) for c in discrete]
            block.discrete_set = [connected[n] for n in block.discrete_names]
            block.setup_accessors()
            if not me:
                hold = [_discrete(fmu.variables[n]) for n in outputs]
                hold += [_discrete(fmu.variables[n]) for n in block.record_names for _ in range(fmu.variables[n].size)]
                block.hold = np.array(hold, dtype=bool) if any(hold) else None
            for j, x in zip(block.output_index, block.outputs.read().tolist()):  # for the FMUs downstream
                self.v[j] = x
            keep, position = [], 0  # an array records one column per element (or the elements record: names)
            for n in block.record_names:
                elements = fmu.variables[n].element_names()
                for k in plan.recorded_elements(fp.name, n, elements):
                    self.record_keys.append(f"{fp.name}.{elements[k]}")
                    self.units[f"{fp.name}.{elements[k]}"] = fmu.variables[n].unit
                    keep.append(position + k)
                position += len(elements)
            block.record_keep = None if len(keep) == position else np.array(keep, dtype=int)
            real_parameters = [n for n, v in fmu.variables.items() if v.causality == "parameter" and v.is_float64]
            self.parameters[fp.name] = dict(zip(real_parameters, map(float, instance.get_reals(real_parameters))))
            if me:
                block.nx = n = instance.nx
                block.state_slice = slice(offset, offset + n)
                block.state_names = fmu.state_names
                offset += n
                set_time, component, states, set_states, state_args = instance.fast_setters()
                if instance.time_offset:  # the FMU's time is the run's plus its startTime (rare: a wrapper)
                    set_time = partial(_shifted_set_time, set_time, instance.time_offset)
                block.fast = (set_time, component, states, block.state_slice, set_states, state_args,
                              *block.inputs.raw_setter())
                block.fast_derivatives = instance.fast_derivatives()
                if continuous_states:  # the plan has checked that each names a continuous state (its elements)
                    x = instance.states()
                    for name in continuous_states:
                        values = fp.start[name]
                        for element, value in zip(fmu.variables[name].element_names(),
                                                  values if isinstance(values, list) else [values]):
                            x[block.state_names.index(element)] = value
                    instance.set_states(x)
            self.blocks.append(block)
        # ME FMUs without continuous states beside a prescribed drive: one state that stays 0 keeps them in
        # the stepped solve, whose steps (bounded by the output step) carry their event machinery
        self.placeholder_state = offset == 0 and any(b.model_exchange for b in self.blocks)
        self.size = offset or int(self.placeholder_state)
        self._force_inputs, self._torque_inputs = (
            [(index[str(c.source)], c.scale, c.offset) for c in plan.connections
             if c.destination == Endpoint("mechanism", target)] for target in ("slider_force", "crank_torque"))
        #: a multi-slider machine's: per unit, its slider force's signal index and its connected sources
        if self._unit_forces is not None:
            self._unit_forces = [(index[f"mechanism.{u}.slider_force"],
                                  [(index[str(c.source)], c.scale, c.offset) for c in plan.connections
                                   if c.destination == Endpoint("mechanism", f"{u}.slider_force")])
                                 for u in self.kernel.names]
        #: the FMU outputs of a connection cycle (plan.cyclic), iterated to a fixed point in `update`
        self._loop_signals = ([j for b in self.blocks for j in b.output_index] if plan.cyclic else None)
        self._me_states = [b for b in self.blocks if b.model_exchange and b.nx]
        #: the one ME FMU whose states are the whole state vector (a prescribed drive), if so: its
        #: derivatives buffer is the right-hand side, copied
        self._sole_states = (self._me_states[0] if not self.torque_driven and len(self._me_states) == 1
                             and self._me_states[0].state_slice == slice(0, self.size) else None)
        self._cs_blocks = self.cs_blocks()
        fed = [b for b in self.blocks if b.discrete_sources]
        cs_signals = {j for b in self._cs_blocks for j in b.output_index}
        sources = {j for b in fed for j, _, _ in b.discrete_sources}
        self.discrete = _DiscreteWiring(fed, bool(sources & cs_signals),
                                        any(j not in cs_signals and j not in discrete_me_signals for j in sources))
        self._mark_loops()
        # a CS input fed by another CS FMU's output: (input position, source block, output position, scale,
        # offset), so that at a communication point it is set from the source's new value (feed-through)
        source_of = {j: (b, k) for b in self._cs_blocks for k, j in enumerate(b.output_index)}
        for b in self._cs_blocks:
            b.cs_fed = [(i, *source_of[j], k, o) for i, (j, k, o) in enumerate(b.input_sources) if j in source_of]
        start, self._recording = 0, []
        for b in self.blocks:
            if b.record_names:
                n = b.recorded.n if b.record_keep is None else len(b.record_keep)
                self._recording.append((b, slice(start, start + n), b.record_keep))
                start += n

    def _mark_loops(self) -> None:
        """Mark each FMU whose outputs can reach its own inputs (`_Coupled.in_loop`): along the connections,
        through FMUs, and through the mechanism from its inputs (slider force, crank torque) to its motion
        signals only when the drive is torque-driven (a prescribed motion ignores the loads)."""
        # time, crank angle and speed, slider positions and velocities: everything but the mechanism's inputs
        motion = {n for n in self.signal_names if n.startswith("mechanism.")
                  and not n.endswith((".slider_force", ".crank_torque"))}
        edges: dict[str, set[str]] = {}
        for c in self.plan.connections:
            source = ("mechanism.motion" if str(c.source) in motion else "mechanism.loads") \
                if c.source.owner == "mechanism" else c.source.owner
            target = "mechanism.loads" if c.destination.owner == "mechanism" else c.destination.owner
            edges.setdefault(source, set()).add(target)
        if self.torque_driven:
            edges.setdefault("mechanism.loads", set()).add("mechanism.motion")
        for b in self.blocks:
            seen, stack = set(), list(edges.get(b.name, ()))
            while stack:  # depth-first over at most every node once
                node = stack.pop()
                if node not in seen:
                    seen.add(node)
                    stack.extend(edges.get(node, ()))
            b.in_loop = b.name in seen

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
        if self._unit_forces is not None:
            v[TIME], v[ANGLE], v[SPEED] = t, angle, speed
            self._machine_motion(angle, speed, v)
        else:
            position, velocity = self.kernel.slider_state(angle, speed)
            v[TIME], v[ANGLE], v[SPEED], v[POSITION], v[VELOCITY] = t, angle, speed, position, velocity
        if self._loop_signals is None:
            self._evaluate_blocks(t, y, v, mechanism_inputs)
        else:
            self._settle_loops(t, y, v, mechanism_inputs)
        if mechanism_inputs and self._unit_forces is not None:
            return self._machine_inputs(angle, speed, acceleration, v)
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
                if _FAULT_FORCE:  # a test's injected fault (engine/faults.py), never in a real run
                    load += _FAULT_FORCE * math.sin(angle)
                acceleration = self.kernel.crank_acceleration(angle, speed, torque + self.drive.torque_at(speed),
                                                              force + load)
        return acceleration

    def _machine_motion(self, angle: float, speed: float, v: list[float]) -> None:
        """A multi-slider machine's unit signals into `v`: each unit's crank angle, slider position and velocity."""
        i = MACHINE_UNITS
        for (position, velocity), own in zip(self.kernel.slider_states(angle, speed), self.kernel.unit_angles(angle)):
            v[i], v[i + 1], v[i + 2] = own, position, velocity
            i += UNIT_SIGNALS

    def _machine_inputs(self, angle: float, speed: float, acceleration, v: list[float]):
        """A multi-slider machine's inputs from `v` (each unit's slider force, the crank torque) and a torque
        drive's crank acceleration [rad/s^2] (the prescribed one otherwise)."""
        forces = []
        for j, sources in self._unit_forces:
            force = 0.0
            for k, scale, offset in sources:
                force += v[k] * scale + offset
            v[j] = force
            forces.append(force)
        torque = 0.0
        for j, k, o in self._torque_inputs:
            torque += v[j] * k + o
        v[MACHINE_TORQUE] = torque
        if _FAULT_FORCE:  # a test's injected fault on the first unit (engine/faults.py), never in a real run
            forces[0] += _FAULT_FORCE * math.sin(angle + self.kernel.phases[0])
        if self.torque_driven:
            return self.kernel.crank_acceleration(angle, speed, torque + self.drive.torque_at(speed), forces)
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

    @property
    def has_discrete_inputs(self) -> bool:
        """Whether an ME FMU has connected discrete inputs (set in Event Mode only)."""
        return bool(self.discrete.fed)

    def discrete_input_changes(self) -> list[_Coupled]:
        """The ME FMUs whose discrete inputs' sources (in `v`, as the last `update` left them) differ from
        the values last set: each such change is an event of that FMU."""
        return [b for b in self.discrete.fed if self._discrete_values(b) != b.discrete_set]

    def set_discrete_inputs(self, b: _Coupled) -> None:
        """In Event Mode: set an ME FMU's discrete inputs from their sources in `v`."""
        values = self._discrete_values(b)
        b.discrete_inputs.set(values)
        b.discrete_set = values

    def _discrete_values(self, b: _Coupled) -> list[float]:
        """The values an ME FMU's discrete inputs get from their sources in `v` (units converted)."""
        v = self.v
        return [v[j] * k + o for j, k, o in b.discrete_sources]

    def crank_speed(self, t: float, y: np.ndarray) -> float:
        """The crank speed [rad/s] at (t, y): the torque drive's state, or the prescribed motion's."""
        return float(y[1]) if self.torque_driven else self.drive.motion_at(t)[1]

    def derivative(self, t: float, y: np.ndarray) -> np.ndarray:
        """dy/dt at (t, y): the ODE's right-hand side."""
        self.rhs_calls += 1
        acceleration = self.update(t, y, False)
        if self._sole_states is not None:
            get_derivatives, args, derivatives = self._sole_states.fast_derivatives
            if get_derivatives(*args) > 1:
                self._sole_states.instance.derivatives()  # repeated through the checked call, which names it
            return derivatives.copy()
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
        acceleration. Counts the samples that lie between communication points of a CS FMU."""
        acceleration = self.update(t, y, True)
        for b in self._cs_blocks:
            if not b.at_communication_point(t):
                self.samples_between_communication_points += 1
                break
        for b, where, keep in self._recording:
            if b.model_exchange:
                values = b.recorded.read()
            elif len(b.cs_times) == 1:  # just stepped to t: its own values
                values = b.cs_values[0][b.n_outputs:]
            else:
                values = b.extrapolated(t)[b.n_outputs:]
            out[where] = values if keep is None else values[keep]
        return acceleration

    def evaluate(self, t: float, y: np.ndarray, record: bool = False):
        """All coupled signals at (t, y) by name: (signals, crank acceleration, state derivative, recorded)
        (for inspection; the engine uses `update`, `derivative` and `record`)."""
        recorded = np.empty(len(self.record_keys))
        acceleration = self.record(t, y, recorded)
        signals = dict(zip(self.signal_names, self.v))
        dy = self.derivative(t, y)
        return signals, acceleration, dy, dict(zip(self.record_keys, map(float, recorded))) if record else {}

    def held_acceleration(self, held: list[float]):
        """A torque drive's crank acceleration as a function (angle, speed) -> [rad/s^2] with the mechanism's
        inputs (slider force or each unit's, crank torque) held at their values in the signals `held` (the
        fixed-step master's step of the mechanism)."""
        kernel, drive = self.kernel, self.drive
        if self._unit_forces is not None:
            torque, forces = held[MACHINE_TORQUE], [held[j] for j, _ in self._unit_forces]

            def acceleration(angle: float, speed: float) -> float:
                if _FAULT_FORCE:  # a test's injected fault (engine/faults.py), never in a real run
                    return kernel.crank_acceleration(angle, speed, torque + drive.torque_at(speed), [
                        forces[0] + _FAULT_FORCE * math.sin(angle + kernel.phases[0]), *forces[1:]])
                return kernel.crank_acceleration(angle, speed, torque + drive.torque_at(speed), forces)
            return acceleration
        torque, force = held[TORQUE], held[FORCE]

        def acceleration(angle: float, speed: float) -> float:
            load = 0.0
            if not self._no_load:
                position, velocity = kernel.slider_state(angle, speed)
                load = self._scenario_load(angle, position, velocity)
            if _FAULT_FORCE:  # a test's injected fault (engine/faults.py), never in a real run
                load += _FAULT_FORCE * math.sin(angle)
            return kernel.crank_acceleration(angle, speed, torque + drive.torque_at(speed), force + load)
        return acceleration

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
        """A CS FMU's outputs something uses, then its recorded values, read now (a new array)."""
        return b.sampled.get()

    def cs_sample_at_point(self, b: _Coupled) -> np.ndarray:
        """A CS FMU's outputs at the communication point it has just stepped to. Its inputs fed by other CS
        FMUs (stepped there before it, in evaluation order) are first set to their new values, so that an
        output with direct feed-through is that of the inputs at the point (a CS feed-through of a CS
        output is exact there, not one step late); inputs from the mechanism and ME FMUs keep the values
        held over the step (the continuous part has not reached the point yet)."""
        if b.cs_fed:
            buffer = b._input_buffer
            for i, source, k, scale, offset in b.cs_fed:
                buffer[i] = source.cs_values[-1][k] * scale + offset
            b.inputs.write()
        return self.cs_sample(b)

    def cs_macro_step(self, t: float, h: float, tol: float) -> tuple[float, float]:
        """Step every CS FMU from t, inputs held at the signal values `v` of t. When all of them can get
        and set their state, h is halved until one step of h and two of h/2 agree to `tol` (relative);
        returns the step taken and the step suggested next."""
        blocks = self.cs_blocks()
        for b in blocks:
            b.set_inputs(self.v)
        if not all(can_step_double(b) for b in blocks):
            for b in blocks:
                _terminated(b, b.instance.do_step(t, h))
            return h, h
        while True:
            saved, error = [], 0.0
            for b in blocks:  # independent within the step: each one's inputs were set above
                saved.append(b.instance.get_state())
                error = max(error, self.cs_doubled_step(b, t, h, saved[-1])[0])
            if error <= tol or h <= 1e-9:
                for b, state in zip(blocks, saved):
                    b.instance.free_state(state)
                return h, (2.0 * h if error < tol / 16 else h)
            for b, state in zip(blocks, saved):
                b.instance.set_state(state)
                b.instance.free_state(state)
            h /= 2

    def cs_doubled_step(self, b: _Coupled, t: float, h: float, saved) -> tuple[float, np.ndarray]:
        """Step doubling of one CS FMU from t (its inputs set, its state at t in `saved`): one step of h,
        then, from `saved` again, two of h/2, where it is left. Returns the relative difference of the
        two results, max |y_h - y_h/2| / max(|y_h/2|, 1) over its outputs and recorded values, and the
        values after the two half steps (`cs_sample`)."""
        instance = b.instance
        if (stopped := instance.do_step(t, h)) is not None:
            _terminated(b, stopped)
        y_full = b.sampled.read().tolist()
        instance.set_state(saved)
        if (stopped := instance.do_step(t, h / 2)) is not None or (
                stopped := instance.do_step(t + h / 2, h / 2)) is not None:
            _terminated(b, stopped)
        y_half = b.sampled.get()
        difference = 0.0
        for full, half in zip(y_full, y_half.tolist()):  # a few values: plain floats beat numpy here
            if full != half:
                scale = half if half > 1.0 else -half if half < -1.0 else 1.0
                difference = max(difference, abs(full - half) / scale)
        return difference, y_half


def can_step_double(b: _Coupled) -> bool:
    """Whether a CS FMU's communication steps can be checked by step doubling (state get/set, a
    variable communication step)."""
    return bool(b.instance.can_get_and_set_state and b.instance.fmu.variable_step)


def _shifted_set_time(set_time, shift: float, component, t: float) -> int:
    """fmi2/fmi3SetTime at the FMU's own time, the run's t plus its default experiment's startTime."""
    return set_time(component, t + shift)


def _discrete(info) -> bool:
    """Whether a variable changes only at events or communication points: variability discrete (or
    slower), or an Integer, Boolean or Enumeration."""
    return info.variability != "continuous" or info.kind != "float"


def _terminated(b: _Coupled, at: float | None) -> None:
    """A CS FMU that asked to terminate (`do_step` returned its last successful time) ends the run there."""
    if at is not None:
        raise Terminated(f"FMU {b.name!r} asked to terminate at t = {at:.6g} s", at, b)


class Terminated(Exception):
    """An FMU asked to end the simulation (terminateSimulation) at `time`; `block` is the CS FMU that did
    (its outputs there are its last ones), None for Model Exchange."""

    def __init__(self, message: str, time: float, block: _Coupled | None = None):
        super().__init__(message)
        self.time = time
        self.block = block
