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

from bisect import bisect_left, bisect_right

import numpy as np
from scipy.integrate import BDF, DOP853, LSODA, RK45, Radau

from ..drives import integrated_output_step, integrated_sample_count
from ..errors import CouplingError, FMUError, SimulationError
from ..mechanism.dynamics import FrictionError
from ..progress import progress_bar
from .clock import _CoSimulationClock
from .coupled import CoupledSystem, Terminated
from .events import _EventLocator
from .samples import STREAM_ROWS, CoupledRun, Samples, assemble_run, truncate_at_non_finite

__all__ = ["CoupledSystem", "CoupledRun", "Samples", "SOLVERS", "integrate", "assemble_run", "truncate_at_non_finite"]

SOLVERS = {"LSODA": LSODA, "Radau": Radau, "BDF": BDF, "RK45": RK45, "DOP853": DOP853}


def integrate(system: CoupledSystem, progress: bool = True, on_rows=None) -> CoupledRun:
    """Run the coupled system over the scenario's duration, sampling at the output step.

    The continuous part (mechanism and ME FMUs) is one error-controlled solve; CS FMUs are stepped
    whenever the continuous solution reaches their communication time, with inputs from it, so the
    continuous part sees their outputs interpolated between, or extrapolated beyond, the last two
    communication points (its steps are limited to the communication step). `on_rows`, if given,
    receives the samples as they are taken, in chunks (`Samples.chunk`)."""
    sim = system.simulation
    duration = sim.duration
    step = integrated_output_step(sim, system.drive)
    t_out = np.linspace(0.0, duration, integrated_sample_count(sim, system.drive))
    samples = Samples(len(t_out), system.size, len(system.signal_names), len(system.record_keys))
    sent = [0]

    def sample(t: float, y: np.ndarray) -> None:
        samples.add(t, y, system)
        if on_rows is not None and samples.count - sent[0] >= STREAM_ROWS:  # the samples so far, to a watchdog
            on_rows(samples.chunk(sent[0], samples.count))
            sent[0] = samples.count

    bar = progress_bar(show=progress, total=duration, unit="s", leave=False,
                       desc=f"{system.name}: {'co-simulation' if system.blocks else 'simulating'}",
                       bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s [{elapsed}<{remaining}]")
    def take_samples(dense, first: int, until: float, strictly: bool = False) -> int:
        """The samples from index `first` with times up to `until` (below it when `strictly`), from one
        vectorised call of the dense output; returns the index of the next sample."""
        stop = (bisect_left if strictly else bisect_right)(times, until, first)
        if stop > first:
            states = np.atleast_2d(dense(t_out[first:stop]).T)
            for t, y in zip(t_out[first:stop].tolist(), states):
                sample(t, y)
        return stop

    times = t_out.tolist()  # plain floats: the sample search runs once per step

    def next_sample_after(t: float) -> float:
        """The first output sample time after t (inf past the last)."""
        i = bisect_right(times, t + 1e-12 * max(1.0, abs(t)))
        return times[i] if i < len(times) else np.inf
    y0 = system.initial_state()
    next_out, steps, error, clock, terminated, dense, events = 0, 0, None, None, None, None, None
    reached = 0.0  # the end of the last step taken [s]
    try:
        clock = _CoSimulationClock(system, y0, step, t_out)
        if system.size == 0:
            # no continuous states: the CS FMUs step, algebraic ME FMUs are evaluated at the samples
            for t in t_out.tolist():
                clock.advance(t, lambda _t: y0)
                if clock.stop is not None and t > clock.stop.time + 1e-12 * max(1.0, t):
                    raise clock.stop
                sample(t, y0)
                next_out += 1
                bar.update(t - bar.n)
            if clock.stop is not None:
                raise clock.stop
        else:
            clock.advance(0.0, lambda _t: y0)
            max_step = min(sim.max_step or np.inf, clock.h_max, step if system.placeholder_state else np.inf)
            events = _EventLocator(system)
            # the dense output is built only when a step has samples, event indicators or CS FMUs to serve
            always_dense = bool(events.blocks or clock.blocks)
            stepping_fmus = bool(clock.blocks)
            completing = any(b.model_exchange and b.instance.needs_completed_step for b in system.blocks)

            def events_at_end(t: float, y: np.ndarray) -> bool:
                """Whether a time event or a discrete input's change falls on the run's end time t."""
                if system.time_event_blocks(t):
                    return True
                if not system.has_discrete_inputs:
                    return False
                system.update(t, y, False)
                return bool(system.discrete_input_changes())

            def start(t: float, y: np.ndarray):
                """A fresh solver from (t, y), bounded by the next time event of any ME FMU and a CS FMU's
                terminate request."""
                bound = min(duration, events.next_time_event(), clock.stop.time if clock.stop else np.inf,
                            # a CS output feeding a discrete input changes at the next communication point
                            clock.t if system.discrete.from_cs and clock.t > t + 1e-12 * max(1.0, t) else np.inf,
                            # a continuous signal feeding a discrete input is sampled at the output samples
                            next_sample_after(t) if system.discrete.from_continuous else np.inf)
                return SOLVERS[sim.method](system.derivative, t, y, bound, rtol=sim.rtol, atol=sim.atol,
                                           max_step=max_step)

            solver = start(0.0, y0)
            sample(0.0, y0)
            next_out = 1
            while True:
                if solver.status != "running":
                    if solver.t >= duration - 1e-12 * max(1.0, duration):
                        due = system.time_event_blocks(solver.t)
                        if events_at_end(solver.t, solver.y):  # the last sample holds the values after them
                            y_new = events.handle(solver.t, np.array(solver.y), due)
                            next_out = take_samples(lambda ts: np.repeat(y_new[:, None], np.size(ts), axis=1),
                                                    next_out, np.inf)
                        break
                    if clock.stop is not None and solver.t >= clock.stop.time - 1e-12 * max(1.0, solver.t):
                        raise clock.stop
                    # a time event, or a communication point where a discrete input may change: the solver
                    # stopped at it
                    y_new = events.handle(solver.t, np.array(solver.y), system.time_event_blocks(solver.t))
                    solver = start(solver.t, y_new)
                    continue
                t_old = solver.t
                message = solver.step()
                steps += 1
                t_new, y_now = solver.t, solver.y
                reached = t_new
                if solver.status == "failed":
                    raise CouplingError(f"the ODE solver failed at t = {t_new:.6g} s: {message}")
                total = float(y_now.sum())  # not finite when any state is not (or the sum overflows)
                if total - total != 0.0 and not np.isfinite(y_now).all():
                    raise CouplingError(_diverged(system, y_now, t_new))
                if system.torque_driven and abs(y_now[1]) > sim.max_speed:
                    raise CouplingError(f"the solver diverged at t = {t_new:.6g} s: the crank speed "
                                        f"{y_now[1]:.4g} rad/s exceeds simulation.max_speed ({sim.max_speed:g} rad/s)")
                if (solver.status == "running" and solver.step_size is not None
                        and solver.step_size < 1e-13 * max(1.0, abs(t_new))):
                    raise CouplingError(f"the solver stalled at t = {t_new:.6g} s: step size {solver.step_size:.3g} s"
                                        f"{_friction_hint(system)}")
                if steps >= sim.max_steps and t_new < duration - 1e-12 * max(1.0, duration):
                    raise CouplingError(f"the solver took simulation.max_steps ({sim.max_steps}) steps by t = "
                                        f"{t_new:.6g} s of {duration:g} s, the last of {t_new - t_old:.3g} s"
                                        f"{_friction_hint(system)}; raise simulation.max_steps to go on")
                due = next_out < len(times) and times[next_out] <= t_new + 1e-12
                if always_dense or due:
                    dense = solver.dense_output()
                crossing = events.locate(t_old, t_new, dense) if events.blocks else None
                t_end = t_new if crossing is None else crossing[0]
                eps = 1e-12 * max(1.0, abs(t_end))
                # a sample at the step's end holds the values after an event there (the right limit, as
                # simulate_fmu records them): it is taken after the event, from the restarted solve
                at_bound = solver.status != "running" and (t_new < duration - 1e-12 * max(1.0, duration)
                                                           or events_at_end(t_new, y_now))
                step_event = None
                if completing and crossing is None:
                    # the samples before the step's end first: CompletedIntegratorStep comes after them
                    next_out = take_samples(dense, next_out, t_end - eps, strictly=True)
                    step_event = system.completed_step(t_new, y_now)
                # this step's samples, from one vectorised call of the dense output
                if crossing is None and not step_event and not at_bound:
                    next_out = take_samples(dense, next_out, t_end + eps)
                else:
                    next_out = take_samples(dense, next_out, t_end - eps, strictly=True)
                if stepping_fmus:
                    clock.advance(t_end, dense)
                if progress:
                    bar.update(t_end - bar.n)
                if crossing is not None:  # a state event: handle it and restart from the FMUs' new states
                    te, blocks = crossing
                    y_new = events.handle(te, np.array(dense(te)), blocks)
                    solver = start(te, y_new)
                    continue
                if step_event:
                    y_new = events.handle(t_new, np.array(y_now), step_event)
                    solver = start(t_new, y_new)
                elif clock.stop is not None and solver.status == "running":  # bound the solve by the stop
                    solver = start(t_new, np.array(y_now))
                events.accept(solver.t, solver.y)
    except Terminated as stop:  # the FMU asked to stop: the run ends here, complete, with every sample up to it
        terminated = str(stop)
        if dense is not None:
            next_out = take_samples(dense, next_out, stop.time + 1e-12 * max(1.0, stop.time))
        # samples taken past the stop (a CS FMU stops inside its macro step) are not the FMU's
        samples.count = int(np.searchsorted(samples.time[:samples.count], stop.time + 1e-12, side="right"))
        sent[0] = min(sent[0], samples.count)
    except FrictionError as exc:  # raised in an evaluation of the step after the last one taken
        error = f"the mechanism could not be evaluated after t = {reached:.6g} s: {exc}"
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


def _friction_hint(system: CoupledSystem) -> str:
    """What may make the steps collapse when the mechanism has joint friction ("" without)."""
    mechanism = getattr(system.system, "mechanism", None)
    if mechanism is None:
        return ""
    units = getattr(mechanism, "units", None)
    frictions = ({f"{u.name}.{j}": f for u in units for j, f in u.params.friction.items()} if units is not None
                 else mechanism.friction)
    joints = [j for j, f in frictions.items() if f.static or f.dynamic]
    if not joints:
        return ""
    return (f"; with friction in joints {', '.join(joints)} a friction lock, or stick-slip at a reversal of "
            "sliding, needs ever smaller steps")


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
