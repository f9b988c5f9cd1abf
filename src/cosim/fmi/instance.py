"""FMU instances for the engine: Model Exchange and Co-Simulation, FMI 2 and FMI 3.

The differences between FMI 2 and FMI 3 (function names, argument lists, the order of the
initialisation calls) live in two small strategy classes, `Fmi2Calls` and `Fmi3Calls`, bound once
per instance. Every FMI call goes through `Instance.call`, the one place where fmpy's
FMICallException (or a crash of the binary) becomes an `FMUError` naming the FMU and the call.
The calls of the engine's right-hand side (set time, states and inputs, get outputs and derivatives)
go straight to the FMU's C functions on preallocated ctypes buffers (`RealAccessor`, `check`), so they
cost what the C call costs; every other call goes through fmpy.
"""

from __future__ import annotations

import ctypes
import math
from functools import cached_property
from typing import Any, Callable, Iterable

import numpy as np
from fmpy.fmi1 import FMICallException

from ..errors import FMUError
from .description import FMU


class _Calls:
    """What the FMI 2 and 3 strategies share: the raw fmpy instance and its C functions."""

    def __init__(self, raw):
        self.raw = raw

    def c_function(self, name: str):
        """The C function of the FMU's binary, with the argument types fmpy declared for it."""
        return getattr(self.raw.dll, name)


class Fmi2Calls(_Calls):
    """FMI 2.0 calls on an fmpy FMU2 instance."""

    version = "2"
    get_name, set_name = "fmi2GetReal", "fmi2SetReal"
    continuous = ("fmi2SetTime", "fmi2SetContinuousStates", "fmi2GetContinuousStates", "fmi2GetDerivatives")

    def enter_initialization(self, set_values: Callable[[], None], tolerance, start_time, stop_time) -> None:
        """simulate_fmu's and libcosim's order: fmi2SetupExperiment right after instantiation (an FMU may
        reset its parameters there), then the parameters and start values, then fmi2EnterInitializationMode."""
        self.raw.setupExperiment(tolerance=tolerance, startTime=start_time, stopTime=stop_time)
        set_values()
        self.raw.enterInitializationMode()

    def event_update(self):
        """(update again, terminate, nominals changed, states changed, next time defined, next time)"""
        return self.raw.newDiscreteStates()

    def event_indicators(self, buffer, n: int) -> None:
        self.raw.fmi2GetEventIndicators(self.raw.component, buffer, n)

    #: the C functions that get, set and free an FMU state
    state_functions = ("fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate")


class Fmi3Calls(_Calls):
    """FMI 3.0 calls on an fmpy FMU3 instance."""

    version = "3"
    get_name, set_name = "fmi3GetFloat64", "fmi3SetFloat64"
    continuous = ("fmi3SetTime", "fmi3SetContinuousStates", "fmi3GetContinuousStates",
                  "fmi3GetContinuousStateDerivatives")

    def enter_initialization(self, set_values: Callable[[], None], tolerance, start_time, stop_time) -> None:
        """simulate_fmu's order: the parameters and start values in the instantiated state, then
        fmi3EnterInitializationMode with the experiment (FMI 3 has no fmi3SetupExperiment)."""
        set_values()
        self.raw.enterInitializationMode(tolerance=tolerance, startTime=start_time, stopTime=stop_time)

    def event_update(self):
        """(update again, terminate, nominals changed, states changed, next time defined, next time)"""
        return self.raw.updateDiscreteStates()

    def event_indicators(self, buffer, n: int) -> None:
        self.raw.fmi3GetEventIndicators(self.raw.component, buffer, n)

    #: the C functions that get, set and free an FMU state
    state_functions = ("fmi3GetFMUState", "fmi3SetFMUState", "fmi3FreeFMUState")


class Instance:
    """Common part of ME and CS instances: life cycle, the call choke point, Float64 get/set."""

    kind = ""

    def __init__(self, fmu: FMU, instance_name: str):
        self.fmu = fmu
        self.name = fmu.name
        md = fmu.description
        interface = md.modelExchange if self.kind == "me" else md.coSimulation
        try:
            self.raw = self._class()(guid=md.guid, unzipDirectory=str(fmu.unzipped()),
                                     modelIdentifier=interface.modelIdentifier, instanceName=instance_name)
            self.raw.instantiate()
        except FMUError:
            raise
        except Exception as exc:  # its files named inside the FMU the user gave, not cosim's extraction of it
            raise FMUError(self.name, f"cannot instantiate: {str(exc).replace(str(fmu.unzipped()), str(fmu.path))}"
                           ) from None
        self.component = self.raw.component
        #: the FMU's time at the run's t = 0: its default experiment's startTime (FMU time = run time + this)
        self.time_offset = fmu.start_time
        self.calls: Fmi2Calls | Fmi3Calls = Fmi3Calls(self.raw) if fmu.fmi_version == "3" else Fmi2Calls(self.raw)
        self.terminated = False

    def _class(self):
        raise NotImplementedError

    def call(self, fn: Callable[..., Any], *args, what: str | None = None) -> Any:
        """Call an FMI function; any failure becomes an FMUError naming this FMU (the one choke point)."""
        try:
            return fn(*args)
        except FMICallException as exc:
            raise FMUError(self.name, f"{what + ': ' if what else ''}{exc}") from None
        except OSError as exc:
            raise FMUError(self.name, f"{what or getattr(fn, '__name__', 'an FMI call')} crashed: {exc}") from None

    def reals(self, names: list[str]) -> "RealAccessor":
        """A reusable accessor for a fixed list of variables (fast repeated get/set)."""
        return RealAccessor(self, [self.fmu.variable(n).value_reference for n in names], list(names))

    def check(self, function, args: tuple, what: str) -> None:
        """Call one of the FMU's C functions directly (the hot path); a status above Warning or a crash
        becomes an FMUError naming the FMU and `what` (the call and its variables)."""
        try:
            status = function(*args)
        except OSError as exc:
            raise FMUError(self.name, f"{what} crashed: {exc}") from None
        if status > 1:  # fmi2/fmi3: 0 OK, 1 Warning, 2 Discard, 3 Error, 4 Fatal
            raise FMUError(self.name, f"{what} failed with status {status}")

    def values(self, names: list[str]) -> "RealAccessor | ValueAccessor":
        """An accessor for variables of any type cosim handles (`RealAccessor` when all are Float64)."""
        infos = [self.fmu.variable(n) for n in names]
        if all(i.is_float64 for i in infos):
            return self.reals(names)
        return ValueAccessor(self, infos)

    def set_values(self, values: dict[str, object]) -> None:
        """Set variables of any type from Python values (float, int, bool, str)."""
        if values:
            self.values(list(values)).set(list(values.values()))

    def get_reals(self, names: list[str]) -> np.ndarray:
        return self.reals(names).get()

    def initialize(self, start_time: float, parameters: dict[str, object], tolerance: float | None = None,
                   stop_time: float | None = None) -> None:
        """Set parameters and start values and run the initialisation mode (`enter_initialization`, then
        `exit_initialization`, which checks that the values held)."""
        self.enter_initialization(start_time, parameters, tolerance, stop_time)
        self.exit_initialization()

    def enter_initialization(self, start_time: float, values: dict[str, object], tolerance: float | None = None,
                             stop_time: float | None = None, connected: Iterable[str] = ()) -> None:
        """The one calling sequence up to initialisation mode, for every master (`Fmi2Calls` and `Fmi3Calls`
        give the order of the FMI version): the experiment (the run's start and stop time [s], shifted to
        the FMU's time) and `values` (parameters, start values and connected inputs, by name, in each
        variable's own unit and type). The values the FMU must keep are remembered for
        `exit_initialization`'s read-back, except those of `connected` (variables the master sets again
        from a connection in initialisation mode: an SSP's connected tunable parameter)."""
        skip = set(connected)
        self._held = _HeldValues(self, {k: v for k, v in values.items() if k not in skip})
        self.call(self.calls.enter_initialization, lambda: self.set_values(values), tolerance,
                  start_time + self.time_offset, None if stop_time is None else stop_time + self.time_offset,
                  what="initialisation failed")

    def exit_initialization(self) -> None:
        """Leave initialisation mode, then read back every parameter and start value the FMU must keep
        (`_HeldValues`): one that did not hold is an FMUError naming the variable, the value set and the
        value held, so no run goes on with a value the FMU replaced (issue 34: a 20-sim FMU resets its
        parameters in fmi2SetupExperiment)."""
        self.call(self.raw.exitInitializationMode, what="initialisation failed")
        held, self._held = self._held, None
        if held is not None:
            held.check()

    def close(self) -> None:
        try:
            if not self.terminated:
                self.raw.terminate()
                self.terminated = True
        except Exception:
            pass
        try:
            self.raw.freeInstance()
        except Exception:
            pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class RealAccessor:
    """get/set of a fixed list of Float64 variables: the FMU's C function called directly (fmpy's wrapper,
    which checks and logs every call in Python, is bypassed) on preallocated ctypes buffers, with the
    status checked here (Discard, Error, Fatal fail naming the variables)."""

    def __init__(self, instance: Instance, refs: list[int], names: list[str] | None = None):
        self.instance = instance
        self.n = len(refs)
        self.names = names or [str(r) for r in refs]
        self._refs = (ctypes.c_uint32 * self.n)(*refs)
        self._buf = (ctypes.c_double * max(self.n, 1))()
        #: the buffer as a numpy array: `read` fills it, `write` sends it
        self.values = np.frombuffer(self._buf, dtype=float, count=self.n)
        calls = instance.calls
        extra = (self.n,) if calls.version == "3" else ()  # FMI 3 passes the number of values too
        self._args = (instance.component, self._refs, self.n, self._buf, *extra)
        self._get, self._set = calls.c_function(calls.get_name), calls.c_function(calls.set_name)
        self._get_what, self._set_what = f"{calls.get_name} of {self.names}", f"{calls.set_name} of {self.names}"

    def raw_setter(self) -> tuple:
        """(ctypes buffer, C setter, its arguments) to send the buffer without checks, for a caller that
        checks the returned status itself; (None, None, None) without variables."""
        return (self._buf, self._set, self._args) if self.n else (None, None, None)

    def read(self) -> np.ndarray:
        """The variables' current values, in `values` (overwritten by the next read)."""
        if self.n:
            self._call(self._get, self._get_what)
        return self.values

    def get(self) -> np.ndarray:
        return self.read().copy()

    def write(self) -> None:
        """Send `values` to the FMU."""
        if self.n:
            self._call(self._set, self._set_what)

    def _call(self, function, what: str) -> None:
        """The hot path: the C function called straight; only a failure (or a crash) is repeated through
        the checked call, which names it."""
        try:
            status = function(*self._args)
        except OSError:
            status = 4
        if status > 1:
            self.instance.check(function, self._args, what)

    def set(self, values) -> None:
        if self.n:
            self.values[:] = values
            self.write()


#: the largest integer every float64 near it holds exactly (2^53)
EXACT_INTEGER = 2 ** 53


class ValueAccessor:
    """get/set of a fixed list of variables of mixed FMI types (Integer, Boolean, String, Enumeration,
    FMI 3 Float32 and Int/UInt of every width, Float64, and FMI 3 arrays of them), through each type's C
    function on its own preallocated buffer. `values` holds them as floats, an array's elements in a row
    (what the engine records and connects); `set` takes Python values in `names` order, a list for an
    array (a String variable is set from a str)."""

    def __init__(self, instance: Instance, infos: list):
        from .types import BOOLEAN, INTEGER, STRING, c_access, integer_range, kind
        self.instance = instance
        self.names = [i.name for i in infos]
        offsets, total = [], 0
        for info in infos:
            if info.kind is None:
                raise FMUError(instance.name, f"variable {info.name!r} is a{'n' if info.type[0] in 'AEIOU' else ''} "
                                              f"{info.type}{' array' if info.shape else ''}, which cosim does not handle")
            offsets.append(total)
            total += info.size
        #: the number of values (an array counts its elements)
        self.n = total
        self._buf = (ctypes.c_double * max(total, 1))()
        self.values = np.frombuffer(self._buf, dtype=float, count=total)
        version = instance.fmu.fmi_version
        by_type: dict[str, list[int]] = {}
        for index, info in enumerate(infos):
            by_type.setdefault(info.type, []).append(index)
        self._groups = []
        self._arrays = [bool(i.shape) for i in infos]
        self._boolean = [kind(i.type) == BOOLEAN for i in infos]  # FMI 2 passes a Boolean as an int
        self._types = [i.type for i in infos]
        #: an integer variable's range (types.integer_range), None for the others
        self._limits = [integer_range(i.type) if kind(i.type) == INTEGER else None for i in infos]
        for type_name, indices in by_type.items():
            get_name, set_name, ctype = c_access(version, type_name)
            count = sum(infos[i].size for i in indices)
            refs = (ctypes.c_uint32 * len(indices))(*[infos[i].value_reference for i in indices])
            buffer = (ctype * max(count, 1))()
            extra = (count,) if version == "3" else ()  # FMI 3 passes the number of values (array elements)
            # per variable: (its position in the group's buffer, in `values`, its size)
            places, position = [], 0
            for i in indices:
                places.append((position, offsets[i], infos[i].size))
                position += infos[i].size
            names = [infos[i].name for i in indices]
            self._groups.append((indices, places, buffer, kind(type_name) == STRING, ctype,
                                 instance.calls.c_function(get_name), instance.calls.c_function(set_name),
                                 (instance.component, refs, len(indices), buffer, *extra), f"{get_name} of {names}",
                                 f"{set_name} of {names}"))

    def read(self) -> np.ndarray:
        """The variables' current values as floats (a String reads as NaN); FMUError for a 64-bit integer
        beyond 2^53, which a float cannot hold exactly (the series and connections would carry another)."""
        self.fetch()
        for indices, places, buffer, is_string, ctype, *_ in self._groups:
            wide = ctype in (ctypes.c_int64, ctypes.c_uint64)
            for index, (position, offset, size) in zip(indices, places):
                for k in range(size):
                    v = buffer[position + k]
                    if wide and not -EXACT_INTEGER <= v <= EXACT_INTEGER:
                        raise FMUError(self.instance.name, f"{self.names[index]!r} is {v}, beyond 2^53: cosim's "
                                                           "series and connections hold numbers as floats, which "
                                                           "cannot hold it exactly")
                    self.values[offset + k] = math.nan if is_string else float(v)
        return self.values

    def get(self) -> np.ndarray:
        return self.read().copy()

    def set(self, values) -> None:
        """Set the variables from Python values in `names` order (a flat list of its elements for an array)."""
        self.fill(values)
        for *_, put, args, _, set_what in self._groups:
            self.instance.check(put, args, set_what)

    def fill(self, values) -> None:
        """Put Python values (in `names` order, a list for an array) into the C buffers, converted to each
        variable's C type, without calling the FMU (`set` then sends them)."""
        values = list(values)
        for indices, places, buffer, is_string, ctype, _, _, _, _, set_what in self._groups:
            for index, (position, _, size) in zip(indices, places):
                elements = values[index] if isinstance(values[index], (list, tuple)) else [values[index]]
                if len(elements) != size:
                    raise FMUError(self.instance.name, f"{set_what}: {self.names[index]!r} takes {size} values, "
                                                       f"got {len(elements)}")
                limits = self._limits[index]
                for k, v in enumerate(elements):
                    if limits is not None and not limits[0] <= v <= limits[1]:  # a C integer would wrap
                        raise FMUError(self.instance.name, f"{set_what}: {self.names[index]!r} would be set to {v}, "
                                                           f"outside an {self._types[index]}'s range {list(limits)}")
                    buffer[position + k] = (v.encode() if is_string else float(v) if ctype in (ctypes.c_double, ctypes.c_float)
                                            else bool(v) if ctype is ctypes.c_bool else int(v))

    def fetch(self) -> None:
        """Get the variables' values from the FMU into the C buffers (`typed` reads them)."""
        for _, _, _, _, _, get, _, args, get_what, _ in self._groups:
            self.instance.check(get, args, get_what)

    def typed(self) -> list:
        """The C buffers' values as Python values of their own type (float, int, bool, str; a list for an
        array) in `names` order: what `fill` converted, or what `fetch` got, bit for bit."""
        out: list = [None] * len(self.names)
        for indices, places, buffer, is_string, ctype, *_ in self._groups:
            for index, (position, _, size) in zip(indices, places):
                elements = []
                for k in range(size):
                    v = buffer[position + k]
                    elements.append((v or b"").decode("utf-8", "replace") if is_string
                                    else bool(v) if ctype is ctypes.c_bool or self._boolean[index] else v)
                out[index] = elements if self._arrays[index] else elements[0]
        return out

    def write(self) -> int:
        """Send `values` (floats) to the FMU; returns 0 (a failure raises, naming the call)."""
        flat = self.values.tolist()
        per_variable = [None] * len(self.names)
        for indices, places, *_ in self._groups:
            for index, (_, offset, size) in zip(indices, places):
                per_variable[index] = flat[offset:offset + size]
        self.set(per_variable)
        return 0

    def raw_setter(self) -> tuple:
        """(the float buffer, a setter returning a status, its arguments), as `RealAccessor.raw_setter`."""
        return (self._buf, self.write, ()) if self.n else (None, None, None)


class _HeldValues:
    """The parameters and start values an FMU must keep through initialisation, read back after it.

    FMI 2.0 (section 2.2.7) and 3.0 give a parameter (causality parameter, variability fixed or tunable) the
    value the environment set until the environment sets another; a start value with initial = exact is the
    variable's value at the end of initialisation. Checked: every parameter cosim set, and every start value
    of a continuous variable with initial = exact that is not an input. Not checked: inputs (the master sets
    them, a connected one changes), initial = approx (an iteration guess the FMU may change) and discrete
    variables (the initial event iteration of exitInitializationMode may change them, as it may in
    Model Exchange). The comparison is exact: the values go through the FMI calls as the variables' own C
    types (double, int, bool, char *), so a value that held comes back bit for bit (a Float32's is the value
    as converted to float on the way in)."""

    def __init__(self, instance: Instance, values: dict[str, object]):
        self.instance = instance
        variables = instance.fmu.variables
        names = [n for n in values if n in variables and self.must_hold(variables[n])]  # set_values names the rest
        self.names = names
        self.accessor = ValueAccessor(instance, [variables[n] for n in names]) if names else None
        self.expected: list = []
        if self.accessor is not None:
            self.accessor.fill([values[n] for n in names])
            self.expected = self.accessor.typed()

    @staticmethod
    def must_hold(info) -> bool:
        """Whether the FMU must keep the value set for this variable through initialisation."""
        if info.causality == "parameter":
            return info.variability in ("fixed", "tunable")
        return (info.causality in ("local", "output") and info.variability == "continuous"
                and info.initial == "exact")

    def check(self) -> None:
        """Read the values back; an FMUError in one line naming the FMU's file and every value that did not hold."""
        if self.accessor is None:
            return
        self.accessor.fetch()
        held = self.accessor.typed()
        wrong = [(n, want, got) for n, want, got in zip(self.names, self.expected, held) if not _same(want, got)]
        if wrong:
            variables = self.instance.fmu.variables
            what = "; ".join(f"{'parameter' if variables[n].causality == 'parameter' else 'start value of'} {n} "
                             f"was set to {_shown(want)} but holds {_shown(got)}" for n, want, got in wrong)
            raise FMUError(self.instance.name, f"{what} after initialisation: {self.instance.fmu.path.name} "
                                               "ignored, clamped or reset the value cosim set, so the run would "
                                               "not be the one asked for")


def _same(a, b) -> bool:
    """Equal values (NaN equal to NaN; an array element by element)."""
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(map(_same, a, b))
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


def _shown(value) -> str:
    """A value as the one line shows it: a float's shortest exact form, a string quoted."""
    if isinstance(value, list):
        return "[" + ", ".join(map(_shown, value)) + "]"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return repr(value) if not value.is_integer() or abs(value) >= 1e16 else str(int(value))
    return repr(value) if isinstance(value, str) else str(value)


class ModelExchangeInstance(Instance):
    """States and derivatives of an ME FMU, evaluated inside the engine's ODE right-hand side."""

    kind = "me"

    def _class(self):
        from fmpy.fmi2 import FMU2Model
        from fmpy.fmi3 import FMU3Model
        return FMU3Model if self.fmu.fmi_version == "3" else FMU2Model

    #: bound of the event iteration at one time instant (FMI's superdense time steps)
    MAX_EVENT_ITERATIONS = 100

    def initialize(self, start_time, parameters, tolerance=None, stop_time=None) -> None:
        """Initialisation mode, then the initial event iteration in Event Mode (FMI 2 fmi2NewDiscreteStates,
        FMI 3 fmi3UpdateDiscreteStates, until no further update is needed), then Continuous-Time Mode."""
        super().initialize(start_time, parameters, tolerance, stop_time)
        self.nz = self.fmu.event_indicators
        # FMI 2: unless completedIntegratorStepNotNeeded; FMI 3: if needsCompletedIntegratorStep (fmpy gives both so)
        self.needs_completed_step = bool(getattr(self.fmu.description.modelExchange, "needsCompletedIntegratorStep", True))
        self._z = (ctypes.c_double * max(self.nz, 1))()
        self.terminate_requested = False
        self.next_event_time: float | None = None
        self.event_iteration("the initial event iteration")
        self.call(self.raw.enterContinuousTimeMode, what="cannot enter continuous-time mode")
        self.nx = n = self.fmu.state_count
        self._x = (ctypes.c_double * max(n, 1))()
        self._dx = (ctypes.c_double * max(n, 1))()
        self._xv = np.frombuffer(self._x, dtype=float, count=n)
        self._dxv = np.frombuffer(self._dx, dtype=float, count=n)
        self._names = self.calls.continuous
        set_time, set_x, get_x, get_dx = map(self.calls.c_function, self._names)
        self._set_time = set_time
        self._set_x, self._get_x, self._get_dx = (set_x, (self.component, self._x, n)), (get_x, (self.component, self._x, n)), (get_dx, (self.component, self._dx, n))

    def fast_setters(self) -> tuple:
        """(fmi2/fmi3SetTime, the component, the states buffer as a numpy array or None without states,
        SetContinuousStates, its arguments) for a caller that checks the returned statuses itself."""
        return (self._set_time, self.component, self._xv if self.nx else None, *self._set_x)

    def fast_derivatives(self) -> tuple:
        """(GetDerivatives / GetContinuousStateDerivatives, its arguments, its buffer as a numpy array)."""
        return (*self._get_dx, self._dxv)

    def states(self) -> np.ndarray:
        if self.nx:
            self.check(*self._get_x, self._names[2])
        return self._xv.copy()

    def set_time(self, t: float) -> None:
        """The run's time t [s] (the FMU's is t + time_offset)."""
        self.check(self._set_time, (self.component, t + self.time_offset), f"{self._names[0]}(t = {t:.6g} s)")

    def set_states(self, x) -> None:
        if self.nx:
            self._xv[:] = x
            self.check(*self._set_x, self._names[1])

    def event_iteration(self, what: str = "the event iteration") -> bool:
        """In Event Mode: update the discrete states until the FMU needs no further update (bounded);
        records a terminate request and the next time event; returns whether the continuous states
        changed (the integrator must then restart from the FMU's new states)."""
        changed = False
        for _ in range(self.MAX_EVENT_ITERATIONS):
            needed, terminate, nominals, values, next_defined, next_time = self.call(self.calls.event_update,
                                                                                     what=f"{what} failed")
            changed = changed or bool(values) or bool(nominals)
            if terminate:
                self.terminate_requested = True
                break
            if not needed:
                break
        else:
            raise FMUError(self.name, f"{what} did not settle in {self.MAX_EVENT_ITERATIONS} updates")
        self.next_event_time = float(next_time) - self.time_offset if next_defined else None  # the run's time
        return changed

    def handle_event(self, t: float, in_event_mode: Callable[[], None] | None = None) -> bool:
        """The event at time t: Event Mode (where `in_event_mode`, if given, sets the discrete inputs), the
        event iteration, back to Continuous-Time Mode; returns whether the continuous states changed."""
        self.set_time(t)
        self.call(self.raw.enterEventMode, what=f"cannot enter event mode at t = {t:.6g} s")
        if in_event_mode is not None:
            in_event_mode()
        changed = self.event_iteration(f"the event iteration at t = {t:.6g} s")
        self.call(self.raw.enterContinuousTimeMode, what="cannot enter continuous-time mode")
        return changed

    def indicators(self) -> np.ndarray:
        """The event indicators at the current time, states and inputs."""
        if self.nz:
            self.call(self.calls.event_indicators, self._z, self.nz, what="get event indicators")
        return np.frombuffer(self._z, dtype=float, count=self.nz).copy()

    def completed_step(self) -> tuple[bool, bool]:
        """fmi2/fmi3CompletedIntegratorStep after an accepted step: (enter event mode, terminate)."""
        return tuple(bool(x) for x in self.call(self.raw.completedIntegratorStep, what="completed integrator step"))

    def derivatives(self) -> np.ndarray:
        """The state derivatives, in a buffer overwritten by the next call (copy to keep them)."""
        if self.nx:
            self.check(*self._get_dx, self._names[3])
        return self._dxv


class CoSimulationInstance(Instance):
    """A CS FMU stepped at communication points; FMU state get/set when the FMU can."""

    kind = "cs"

    def _class(self):
        from fmpy.fmi2 import FMU2Slave
        from fmpy.fmi3 import FMU3Slave
        return FMU3Slave if self.fmu.fmi_version == "3" else FMU2Slave

    @property
    def can_get_and_set_state(self) -> bool:
        cs = self.fmu.description.coSimulation
        return bool(getattr(cs, "canGetAndSetFMUState", False) or getattr(cs, "canGetAndSetFMUstate", False))

    def do_step(self, t: float, h: float) -> float | None:
        """One communication step from t to t + h. Returns None when the FMU completed it, or the time
        the FMU asked to terminate at (FMI 2: fmi2DoStep's Discard with fmi2Terminated set, at
        fmi2LastSuccessfulTime; FMI 3: terminateSimulation, at lastSuccessfulTime). A Discard for any
        other reason, an early return (never allowed: the instance is made with earlyReturnAllowed
        false) and every error fail, naming the FMU and the step."""
        offset = self.time_offset  # t is the run's time; the FMU's is t + offset
        if self.calls.version == "3":
            what = f"step from t = {t:.6g} s (h = {h:.3g} s)"
            _, terminate, early, last = self.call(self.raw.doStep, t + offset, h, what=f"{what} failed")
            if terminate:
                return float(last) - offset
            if early:
                raise FMUError(self.name, f"{what} returned early at t = {float(last) - offset:.6g} s although early "
                                          "return was not allowed")
            return None
        status = self._fmi2_do_step(self.component, t + offset, h, 1)
        return None if status == 0 else self.fmi2_step_status(status, t, h)

    def fmi2_step_status(self, status: int, t: float, h: float) -> float | None:
        """What fmi2DoStep's `status` from t over h [s] means (see `do_step`): None for OK or Warning,
        the time asked to terminate at for a Discard with fmi2Terminated set; else an FMUError."""
        offset = self.time_offset
        what = f"step from t = {t:.6g} s (h = {h:.3g} s)"
        if status == 2:  # fmi2Discard: terminated, or the step could not be made
            if self.call(self.raw.getBooleanStatus, 3, what="fmi2GetBooleanStatus(fmi2Terminated)"):
                return float(self.call(self.raw.getRealStatus, 2,
                                       what="fmi2GetRealStatus(fmi2LastSuccessfulTime)")) - offset
            raise FMUError(self.name, f"{what} was discarded (fmi2Discard) without terminating")
        if status > 2:
            raise FMUError(self.name, f"{what} failed with status {status}")
        return None

    def get_state(self):
        """A copy of the FMU's state (fmi2GetFMUstate / fmi3GetFMUState, a new one each call). The C
        functions are called directly: step doubling takes and frees one at every communication step."""
        get = self._state_c[0]
        state = ctypes.c_void_p()
        if get(self.component, ctypes.byref(state)) > 1:
            raise FMUError(self.name, f"{get.__name__} failed")
        return state

    def set_state(self, state) -> None:
        set_ = self._state_c[1]
        if set_(self.component, state) > 1:
            raise FMUError(self.name, f"{set_.__name__} failed")

    def free_state(self, state) -> None:
        free = self._state_c[2]
        if free(self.component, ctypes.byref(state)) > 1:
            raise FMUError(self.name, f"{free.__name__} failed")

    @cached_property
    def _state_c(self) -> tuple:
        """The FMU's get, set and free state C functions (with fmpy's argument types)."""
        return tuple(self.calls.c_function(n) for n in self.calls.state_functions)

    @cached_property
    def _fmi2_do_step(self):
        return self.calls.c_function("fmi2DoStep")


def model_exchange(fmu: FMU, instance_name: str | None = None) -> ModelExchangeInstance:
    if not fmu.supports_model_exchange:
        raise FMUError(fmu.name, "does not support Model Exchange")
    return ModelExchangeInstance(fmu, instance_name or fmu.name)


def co_simulation(fmu: FMU, instance_name: str | None = None) -> CoSimulationInstance:
    if not fmu.supports_co_simulation:
        raise FMUError(fmu.name, "does not support Co-Simulation")
    return CoSimulationInstance(fmu, instance_name or fmu.name)
