"""Events of the Model-Exchange FMUs: state events located on the solver's dense output, time events,
step events, each handled through Event Mode (FMI 2 and 3)."""

from __future__ import annotations

import numpy as np

from ..errors import CouplingError
from .coupled import CoupledSystem, Terminated, _Coupled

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
    #: this many events within ZENO_SPAN (relative to the time) is chattering (a Zeno phase, or an
    #: indicator that flips at every restart): the run fails there instead of crawling on
    ZENO_EVENTS = 1000
    ZENO_SPAN = 1e-9

    def __init__(self, system: CoupledSystem):
        self.system = system
        self.blocks = [b for b in system.blocks if b.model_exchange and b.instance.nz]
        #: whether an FMU with indicators has inputs (then they are watched within each step)
        self._watched = any(b.input_names for b in self.blocks)
        self.log: dict[str, list[float]] = {b.name: [] for b in system.blocks if b.model_exchange}
        #: the events after which the FMU's continuous states changed (a bounce, a reset)
        self.jumps: dict[str, list[float]] = {b.name: [] for b in system.blocks if b.model_exchange}
        self.count = 0
        self._recent: list[float] = []  # the times of the last ZENO_EVENTS events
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

    #: the crank angle [rad] after which the indicators of an FMU with inputs are read again within a
    #: solver step (5 degrees): an input the mechanism drives can cross a threshold and come back within
    #: one step while the FMU's own states stand still, and the solver's error control sees nothing of it
    WATCH_ANGLE = 2 * np.pi / 72

    def _watch_times(self, t_old: float, t_new: float, dense) -> list[float]:
        """Where the indicators are read in (t_old, t_new]: the step's end, and, when an ME FMU with
        indicators has inputs, enough points that the crank turns at most WATCH_ANGLE between two (at the
        larger crank speed of the step's ends; a coupled CS output changes at most once per
        communication step, and the steps are bounded by it)."""
        if not self._watched:
            return [t_new]
        speed = max(abs(self.system.crank_speed(t_old, dense(t_old))), abs(self.system.crank_speed(t_new, dense(t_new))))
        n = min(int(np.ceil((t_new - t_old) * speed / self.WATCH_ANGLE)), self.MAX_WATCH_POINTS) if speed > 0 else 1
        return [t_old + (t_new - t_old) * k / n for k in range(1, n)] + [t_new] if n > 1 else [t_new]

    #: the most points one step's indicators are read at (a bound on the watch)
    MAX_WATCH_POINTS = 100_000

    def locate(self, t_old: float, t_new: float, dense) -> tuple[float, list[_Coupled]] | None:
        """The first state event in (t_old, t_new] and the FMUs it concerns, or None."""
        if not self.blocks:
            return None
        before, lo = self._z, t_old
        for t in self._watch_times(t_old, t_new, dense):
            after = self._indicators(t, dense(t))
            if any(self._crossed(a, b).any() for a, b in zip(before, after)):
                break
            before, lo = after, t
        else:
            self._pending = after
            return None
        hi = t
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

    #: rounds of events at one instant passed on through discrete inputs (an FMU's event changes a discrete
    #: output that is another's discrete input, whose event ...)
    MAX_INPUT_ROUNDS = 100

    def handle(self, t: float, y: np.ndarray, blocks: list[_Coupled]) -> np.ndarray:
        """Handle an event of `blocks` at time t with the continuous state y, and of every ME FMU whose
        discrete inputs change there (an input change is an event: they are set in Event Mode), passed on
        until no discrete input changes; returns the state to restart from."""
        system = self.system
        system.update(t, y, False)
        pending, handled = list(blocks), False
        for _ in range(self.MAX_INPUT_ROUNDS):
            pending += [b for b in system.discrete_input_changes() if b not in pending]
            if not pending:
                break
            handled = True
            for b in pending:
                set_inputs = (lambda b=b: system.set_discrete_inputs(b)) if b.discrete_sources else None
                changed = b.instance.handle_event(t, set_inputs)
                self.log[b.name].append(t)
                if changed:
                    self.jumps[b.name].append(t)
                if b.instance.terminate_requested:
                    raise Terminated(f"FMU {b.name!r} asked to terminate at t = {t:.6g} s", t)
                if changed and b.instance.nx:
                    y[b.state_slice] = b.instance.states()
            system.update(t, y, False)  # the outputs after the events, for the discrete inputs downstream
            pending = []
        else:
            raise CouplingError(f"discrete inputs still change after {self.MAX_INPUT_ROUNDS} rounds of events at "
                                f"t = {t:.6g} s (a loop of discrete signals that does not settle)")
        if not handled:
            return y
        self.count += 1
        if self.count > self.MAX_EVENTS:
            raise CouplingError(f"more than {self.MAX_EVENTS} events by t = {t:.6g} s (chattering)")
        self._recent.append(t)
        if len(self._recent) > self.ZENO_EVENTS:
            first = self._recent.pop(0)
            if t - first <= self.ZENO_SPAN * max(1.0, abs(t)):
                names = ", ".join(b.name for b in blocks)
                raise CouplingError(f"FMU {names}: {self.ZENO_EVENTS} events within {t - first:.3g} s at t = {t:.6g} s "
                                    "(chattering: a Zeno phase, or an event indicator that flips at every restart)")
        if self.blocks:
            self._z = self._reference_after_event(t, y)
            self._pending = None
        return y

    #: how far past an event the indicators' signs are read for the restart (relative to max(1, |t|))
    SIDE_SPAN = 1e-9

    def _reference_after_event(self, t: float, y: np.ndarray) -> list[np.ndarray]:
        """The indicators' signs the restart from an event at t compares with: those at t + delta on the
        tangent y + delta dy/dt, delta = SIDE_SPAN max(1, |t|). An indicator the event left at or next to
        zero (a ball's height, not reinitialised) would otherwise keep whatever sign the last bit of the
        located instant gave it, and a step leaving zero would count as a second crossing on one CPU and
        not on another. Delta is 1000 times the location's resolution (1e-12 relative), so a side read so
        does not hang on round-off; two crossings of one indicator closer than delta are one."""
        delta = self.SIDE_SPAN * max(1.0, abs(t))
        slope = np.array(self.system.derivative(t, y), dtype=float)
        return self._indicators(t + delta, y + delta * slope)

    def summary(self) -> dict[str, dict]:
        return {name: {"count": len(times), "times": times[:1000], "state_changes": self.jumps[name][:1000]}
                for name, times in self.log.items() if times}
