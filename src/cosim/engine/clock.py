"""The Co-Simulation FMUs' communication steps beside the continuous solve, with coupling-defect control."""

from __future__ import annotations

import numpy as np

from ..errors import CouplingError
from .coupled import CoupledSystem, Terminated


def coupling_tolerance(simulation) -> float:
    """The relative tolerance of the Co-Simulation step control (coupling defect, step doubling):
    sqrt(rtol), rtol taken at least 1e-6."""
    return max(simulation.rtol, 1e-6) ** 0.5


class _CoSimulationClock:
    """Advances the CS FMUs macro step by macro step, each step's inputs taken from the coupled signals.

    Between communication points the continuous part sees each CS output extrapolated linearly from
    the last two points. After every step the output the FMU actually reached is compared with that
    prediction: the coupling defect |y - y_predicted| / max |y| estimates the local error of the
    coupling itself (the inputs are held over the step, an explicit scheme, so a stiff feedback such
    as a motor's torque-speed slope against the crank's inertia makes a too-long step overshoot and
    diverge, which the FMU's own outputs and step doubling do not show). The communication step is
    controlled on it: halved when the defect exceeds the tolerance, doubled again (up to the step the
    scenario gives) when it is far below, never below the floor (the step / 2^`MAX_REDUCTIONS`); `halvings`
    counts them over the run (halve, double, halve again: not a depth). In a feedback loop the first step
    is taken at the floor (it cannot be judged before it is used). A defect that stays of order one at the
    floor fails the run, incomplete, with the samples so far; `coupling_verdict` judges the rest."""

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
        self.tolerance = coupling_tolerance(sim)
        self.h_max = min((b.step or default_step) for b in self.blocks) if self.blocks else np.inf
        #: an FMU that cannot change its communication step keeps every CS FMU at that step (the plan
        #: checked that the steps agree and that the duration is a whole number of them)
        self.fixed = any(not b.instance.fmu.variable_step for b in self.blocks)
        self.h_min = self.h_max if self.fixed else self.h_max / 2 ** self.MAX_REDUCTIONS
        self.h = self.h_ceiling = self.h_max
        if not self.fixed and any(b.in_loop for b in self.blocks):
            # the first step is blind: its outputs are predicted constant (one point, no slope) and its defect
            # is known only after the continuous part has used them, so its length is the start-up's error
            # (a motor's stall torque held over a step as long as its mechanical time constant overshoots the
            # speed by half); it starts at the floor and step doubling lengthens it, as an ODE solver's first step
            self.h = self.h_min
        self.t = 0.0
        #: a CS FMU's terminate request (the run ends complete at its time)
        self.stop: Terminated | None = None
        self._scale = {b.name: 1e-300 for b in self.blocks}
        self._unstable = self._growth = 0
        self._last_defect, self._last_taken = 0.0, 0.0
        #: the smallest communication step taken (by the defect control or step doubling), and how often
        #: the defect control halved the step
        self.smallest_step, self.halvings, self.largest_defect = self.h_max, 0, 0.0
        #: where the largest defect ended (s) and the communication step that gave it (s)
        self.largest_defect_time, self.largest_defect_step = 0.0, self.h_max
        #: the largest defect of a step at the floor: above the tolerance, halving cannot bring it down
        self.largest_defect_at_floor = 0.0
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
        summary = {"step": self.h_max, "smallest_step": self.smallest_step, "step_floor": self.h_min,
                   "halvings": self.halvings, "largest_coupling_defect": self.largest_defect,
                   "largest_coupling_defect_time": self.largest_defect_time,
                   "largest_coupling_defect_step": self.largest_defect_step,
                   "largest_coupling_defect_at_floor": self.largest_defect_at_floor, "tolerance": self.tolerance,
                   "feedback": sorted(b.name for b in self.blocks if b.in_loop),
                   "samples_between_communication_points": self.system.samples_between_communication_points}
        if summary["samples_between_communication_points"]:
            summary["note"] = ("the CS outputs at the samples between communication points are not the FMUs' own "
                               "values: continuous ones are interpolated linearly through the last two communication "
                               "points (extrapolated beyond the last), discrete ones are held from the last point")
        return summary

    def _defect(self, t1: float) -> float:
        """The largest relative coupling defect of the step just taken, and the blocks moved on to t1."""
        defect = 0.0
        for b in self.blocks:  # in evaluation order: an FMU's CS sources have their new values already
            actual = self.system.cs_sample_at_point(b)
            coupled = actual[:len(b.output_names)]  # the outputs something else uses (recorded ones couple nothing)
            # only an output that comes back to the FMU's own inputs can make the coupling diverge: a one-way
            # chain passes on exactly what the FMU gave, and a jump there (a bounce) is no defect
            if len(coupled) and b.in_loop:
                self._scale[b.name] = max(self._scale[b.name], float(np.max(np.abs(coupled))))
                if len(b.cs_times) > 1:
                    predicted = b.extrapolated(t1)[:len(b.output_names)]
                    defect = max(defect, float(np.max(np.abs(coupled - predicted))) / self._scale[b.name])
            b.cs_times = [b.cs_times[-1], t1]
            b.cs_values = [b.cs_values[-1], actual]
        return defect

    def _stop(self, stop: Terminated) -> None:
        """A CS FMU asked to terminate at stop.time: no more communication steps; its outputs there (read
        after the terminating step, as FMI 2's step-failed and FMI 3's step mode allow) become its last
        communication point, so that every sample up to the stop is its own."""
        self.stop = stop
        b = stop.block
        if b is not None and stop.time > b.cs_times[-1] + 1e-12 * max(1.0, abs(stop.time)):
            b.cs_times = [b.cs_times[-1], stop.time]
            b.cs_values = [b.cs_values[-1], self.system.cs_sample(b)]

    def advance(self, until: float, state_at) -> None:
        """Step the CS FMUs until their time exceeds `until` (or the end, or an FMU's terminate request,
        `stop`); state_at(t) gives y(t)."""
        while self.blocks and self.stop is None and self.t <= until + 1e-12 and self.t < self.duration - 1e-12:
            self.system.update(self.t, state_at(self.t), True)
            try:
                asked = min(self.h, self.duration - self.t)
                taken, suggested = self.system.cs_macro_step(self.t, asked, self.tolerance)
            except Terminated as stop:
                self._stop(stop)
                return
            self.t += taken
            defect = self._defect(self.t)
            if defect > self.largest_defect:
                self.largest_defect, self.largest_defect_time, self.largest_defect_step = defect, self.t, taken
            if taken <= self.h_min * 1.5 and not self.fixed:
                self.largest_defect_at_floor = max(self.largest_defect_at_floor, defect)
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
            if taken < asked:  # step doubling halved it
                self.smallest_step = min(self.smallest_step, taken)
            self.smallest_step = min(self.smallest_step, h)


def coupling_verdict(defect: np.ndarray, time: np.ndarray, window,
                     communication: dict) -> tuple[str | None, str | None]:
    """Judge the coupling where the metrics are taken: (why the run is incomplete, a warning), either None.

    `defect[i]` is the largest coupling defect of the CS steps that ended in the sample interval up to
    time[i]; `window` the last full revolution (the metrics' samples); `communication` the clock's summary.
    The run is incomplete when a sample interval of the window carries a defect above the tolerance: its
    coupled signals, and the metrics over them, are not trustworthy. A defect above the tolerance outside
    the window (before it: the start-up's, typically) leaves the run complete, but is said with its time
    and size: the samples there are not trustworthy, and the metrics rest on the loop having forgotten it
    by the window (a damped loop does: the motor's speed error decays with its mechanical time constant)."""
    c = communication
    tolerance = c["tolerance"]
    in_window = defect[window.start:window.stop + 1]
    worst = float(np.max(in_window)) if in_window.size else 0.0
    revolution = f"(t = {window.start_time:.6g}-{window.end_time:.6g} s"
    if worst > tolerance:
        over = window.start + np.flatnonzero(in_window > tolerance)
        at_worst = window.start + int(np.argmax(in_window))
        at_start = window.start == 0  # a run too short for a revolution past its start-up
        done = (f"{c['halvings']} halvings of the communication step over the run, down to "
                f"{c['smallest_step']:.3g} s (the floor is {c['step_floor']:.3g} s)")
        if c["largest_coupling_defect_at_floor"] > tolerance:
            done += (f", where the defect still reached {c['largest_coupling_defect_at_floor']:.3g}: halving "
                     f"cannot bring it below the tolerance")
        remedy = f"the FMU a smaller communication step (fmus.<name>.step, now {c['step']:.3g} s)"
        if at_start:
            remedy = f"a longer simulation.duration, so that the last revolution leaves the start-up, or {remedy}"
        return (f"the co-simulation is not converged over the "
                f"{'last revolution' if window.complete else 'run (no full revolution)'} {revolution}"
                f"{', which begins at the run start' if at_start else ''}): the coupling defect of the "
                f"co-simulation FMUs (their outputs against the extrapolation the continuous part used) exceeds "
                f"the tolerance {tolerance:.3g} {_between(time, over[0], over[-1])} ({len(over)} of the "
                f"{in_window.size} sample intervals that end at its samples), at most {worst:.3g} "
                f"{_between(time, at_worst, at_worst)}, after {done}, so the coupled signals there, and the "
                f"metrics over them, are not trustworthy; give {remedy}"), None
    largest, at = c["largest_coupling_defect"], c["largest_coupling_defect_time"]
    if largest > tolerance:
        return None, (f"the coupling defect reached {largest:.3g} (tolerance {tolerance:.3g}) at t = {at:.6g} s, "
                      f"with a communication step of {c['largest_coupling_defect_step']:.3g} s, "
                      f"{'before' if at <= window.start_time else 'after'} the last revolution {revolution}) "
                      f"that the metrics use, where it is at most {worst:.3g}; the time series near "
                      f"t = {at:.6g} s is not trustworthy")
    return None, None


def _between(time: np.ndarray, first: int, last: int) -> str:
    """The span of sample intervals first..last (interval i ends at sample i) as text."""
    return f"between t = {time[max(first - 1, 0)]:.6g} and {time[last]:.6g} s"
