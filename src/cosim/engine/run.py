"""Run one assembled system: prescribed motion by vectorised inverse dynamics, anything else (a
torque drive, FMUs) through the one stepped loop of `integrate`; then the series and metrics."""

from __future__ import annotations

import numpy as np

from ..drives import MIN_CYCLE_SAMPLES
from ..errors import CouplingError, FMUError, SimulationError
from ..mechanism.dynamics import Mechanism
from ..results.compressor import compressor_metrics
from ..mechanism.multi_slider import MultiSlider
from ..results.metrics import cycle_metrics, fmu_metrics, last_cycle, machine_metrics, motor_metrics
from ..results.run import Run
from ..results.series import machine_series, series_from
from .books import account, run_books
from .faults import inject_force, inject_machine_force, reset_speed
from .prescribed import inverse_dynamics, prescribed_motion


def run_system(system, progress: bool = True) -> Run:
    """Simulate one variant and compute its summary metrics over the last full crank cycle.

    A prescribed run that cannot be evaluated raises SimulationError; an integrated run that fails
    part-way returns its samples so far with status -1 and the reason in `message`."""
    if system.coupled or system.drive.torque_driven:
        return _integrated(system, progress)
    if system.multi_slider:
        return _prescribed_machine(system)
    mech = Mechanism(system.mechanism)
    t, angle, speed, acc = prescribed_motion(system)
    speed = reset_speed(t, angle, speed)  # a test's injected fault (engine/faults.py) only
    dyn = inverse_dynamics(system, mech, angle, speed, acc)
    dyn = inject_force(dyn, lambda force: inverse_dynamics(system, mech, angle, speed, acc, force))
    if not np.all(np.isfinite(dyn.torque)):
        raise SimulationError(f"variant {system.name!r}: non-finite torque; check the geometry and masses")
    series = series_from(t, dyn, mech.kind)
    if system.motor is not None:
        series["electrical_power"] = system.motor.electrical_power(series["torque"], series["crank_speed"])
    window = last_cycle(t, angle)
    too_few = _too_few_samples(window)
    metrics = cycle_metrics(series, mech.kind.joints, window) if window.complete and not too_few else {}
    if system.motor is not None and metrics:
        metrics |= motor_metrics(series, window)
    info = system.info()
    if too_few:
        info["cycle_metrics"] = too_few
    status, message = _energy(info, run_books(system, t, dyn), window, too_few, None)
    if system.motor is not None and "energy" in info:
        from ..results.energy import motor_books
        split = system.motor.power_split(series["torque"], series["crank_speed"])
        info["energy"]["motor"] = motor_books(t, split, window.start, window.stop)
    return Run(system.name, series, metrics, window, info, status, message)


def _energy(info: dict, books, window, too_few, rtol: float | None, status: int = 0,
            message: str = "complete") -> tuple[int, str]:
    """The energy books into `info["energy"]` over a full window with enough samples; a complete run
    whose books do not balance becomes incomplete, with the reason (cosim.results.energy)."""
    if not window.complete or too_few:
        return status, message
    energy, failure = account(books, window, rtol)
    if not np.isfinite(energy["residual"]) or not np.isfinite(energy["throughput"]):
        failure, energy = "energy books not finite over the last revolution (a non-finite series)", None
    else:
        info["energy"] = energy
    if failure and status == 0:
        return -1, failure
    return status, message


def _prescribed_machine(system) -> Run:
    """A multi-slider machine under a prescribed motion: every unit's inverse dynamics, vectorised."""
    t, angle, speed, acc = prescribed_motion(system)
    speed = reset_speed(t, angle, speed)  # a test's injected fault (engine/faults.py) only
    series, dyn = _machine_series(system, t, angle, speed, acc, {})
    if not np.all(np.isfinite(series["torque"])):
        raise SimulationError(f"variant {system.name!r}: non-finite torque; check the geometry and masses")
    window = last_cycle(t, angle)
    too_few = _too_few_samples(window)
    metrics = _metrics(system, series, window) if window.complete and not too_few else {}
    info = system.info()
    if too_few:
        info["cycle_metrics"] = too_few
    status, message = _energy(info, run_books(system, t, dyn), window, too_few, None)
    return Run(system.name, series, metrics, window, info, status, message)


def _machine_series(system, t, angle, speed, acc, forces: dict[str, np.ndarray], stepped: bool = False):
    """The series of a multi-slider run and its inverse dynamics (MultiDynamics); `forces`: per unit,
    the FMUs' force on its slider [N]; `stepped`: a run of the stepped loop (a test's fault is in it)."""
    machine = MultiSlider(system.mechanism)
    dyn = machine.inverse_dynamics(angle, speed, acc, forces)

    def with_extra(extra: dict[str, np.ndarray]):
        return machine.inverse_dynamics(angle, speed, acc, {u: forces.get(u, 0.0) + extra.get(u, 0.0)
                                                            for u in system.mechanism.unit_names})
    dyn = inject_machine_force(dyn, with_extra, system.mechanism.unit_names[0], stepped)  # a test's only
    return machine_series(t, dyn, system.mechanism), dyn


def _metrics(system, series: dict[str, np.ndarray], window) -> dict[str, float]:
    """The cycle metrics of a single mechanism or of a multi-slider machine."""
    if system.multi_slider:
        return machine_metrics(series, {u.name: u.params.joints for u in system.mechanism.units}, window)
    return cycle_metrics(series, system.mechanism.joints, window)


def _compressor_figures(system, series, window, parameters, crank_work: float) -> dict[str, float]:
    """The compressor figures (cosim.results.compressor): a single mechanism's of its first
    compressor-stage FMU; a multi-slider machine's of every one, prefixed with the FMU's name, and the
    machine's delivered mass, mass flow and free-air delivery summed over them, with its specific energy."""
    if not system.multi_slider:
        for fmu in system.plan.fmus:
            figures = compressor_metrics(series, window, fmu.name, parameters.get(fmu.name, {}), crank_work)
            if figures:
                return figures
        return {}
    out: dict[str, float] = {}
    totals = dict.fromkeys(("delivered_mass_per_cycle", "mass_flow_mean", "free_air_delivery"), 0.0)
    stages = 0
    for fmu in system.plan.fmus:
        figures = compressor_metrics(series, window, fmu.name, parameters.get(fmu.name, {}), crank_work)
        if figures:
            stages += 1
            figures.pop("specific_energy", None)  # the crank's work is the whole machine's
            out |= {f"{fmu.name}.{k}": v for k, v in figures.items()}
            for k in totals:
                totals[k] += figures[k]
    if stages:
        out |= totals
        if totals["delivered_mass_per_cycle"] > 0:
            out["specific_energy"] = crank_work / totals["delivered_mass_per_cycle"]
    return out


def _too_few_samples(window) -> str | None:
    """Why the last revolution cannot give cycle metrics: fewer than MIN_CYCLE_SAMPLES output samples
    (their window runs between the samples nearest its ends, so it is not one revolution); None if fine."""
    count = window.stop - window.start  # sample intervals
    if not window.complete or count >= MIN_CYCLE_SAMPLES:
        return None
    return (f"omitted: the last crank revolution has only {count + 1} output samples (t = {window.start_time:.6g}-"
            f"{window.end_time:.6g} s), and cycle metrics need at least {MIN_CYCLE_SAMPLES}; give "
            f"simulation.output_step at most {(window.end_time - window.start_time) / MIN_CYCLE_SAMPLES:.3g} s")


def _uncontrolled(coupled) -> bool:
    """Whether the error-controlled master would control nothing but step doubling: no continuous
    states (a prescribed drive) and no Model Exchange FMU, every CS FMU outside any feedback loop (no
    coupling defect to control) and stepping at the output step (every sample a communication point).
    Its run is then the fixed-step loop's, step for step, with the same step-doubling check where every
    FMU can get and set its state; a step that check would halve sends the run back to the master."""
    from ..drives import integrated_output_step
    if coupled.size or not coupled.blocks or coupled.discrete.fed:
        return False
    h = integrated_output_step(coupled.simulation, coupled.drive)
    for b in coupled.blocks:
        if b.model_exchange or b.in_loop or b.cs_fed or b.step is None or abs(b.step - h) > 1e-12 * h:
            return False  # (a CS input fed by another CS FMU's output takes its new value at the point there)
    return True


def _integrated(system, progress: bool) -> Run:
    from .integrate import CoupledSystem, integrate
    try:
        if system.coupled and system.simulation.isolation == "process":  # either master, watched
            from .isolation import integrate_isolated
            runner = None  # the error-controlled master's
            if system.simulation.master == "fixed-step":
                from .fixed_step import integrate_fixed_step

                def runner(coupled, channel):
                    return integrate_fixed_step(coupled, False, channel=channel)
            run = integrate_isolated(system, system.simulation.fmu_timeout, runner)
        elif system.simulation.master == "fixed-step":
            from .fixed_step import integrate_fixed_step
            with CoupledSystem(system) as coupled:
                run = integrate_fixed_step(coupled, progress)
        else:
            run = None
            with CoupledSystem(system) as coupled:
                if _uncontrolled(coupled):  # nothing for the control to act on: the same run, without its cost
                    from .fixed_step import StepControlNeeded, integrate_fixed_step
                    try:
                        run = integrate_fixed_step(coupled, progress, error_controlled=True)
                    except StepControlNeeded:
                        pass  # made again from the start by the master, with new instances
                else:
                    run = integrate(coupled, progress)
            if run is None:
                with CoupledSystem(system) as coupled:
                    run = integrate(coupled, progress)
    except (CouplingError, FMUError) as exc:
        text = str(exc)
        for f in system.plan.fmus if system.plan is not None else ():
            if f.origin:  # a system: SSP's component, named inside the package the user gave
                text = text.replace(str(f.path), f.origin)
        raise SimulationError(f"variant {system.name!r}: {text}") from None
    sig = run.signals
    angle, speed = sig["mechanism.crank_angle"], reset_speed(run.time, sig["mechanism.crank_angle"],
                                                             sig["mechanism.crank_speed"])
    acc = run.accel if system.drive.torque_driven else system.drive.motion(run.time)[2]
    torque = sig["mechanism.crank_torque"] if system.coupled else None
    if system.multi_slider:
        forces = {u: sig[f"mechanism.{u}.slider_force"] for u in system.mechanism.unit_names}
        series, dyn = _machine_series(system, run.time, angle, speed, acc, forces, system.drive.torque_driven)
    else:
        mech = Mechanism(system.mechanism)
        forces = sig["mechanism.slider_force"]
        dyn = inject_force(inverse_dynamics(system, mech, angle, speed, acc, forces),  # a test's fault only:
                           None if system.drive.torque_driven else  # the stepped loop applied it
                           lambda force: inverse_dynamics(system, mech, angle, speed, acc, forces + force))
        series = series_from(run.time, dyn, mech.kind)
    if system.coupled:
        series["drive_torque"] = sig["mechanism.crank_torque"]
        series.update(run.recorded)
    window = last_cycle(run.time, angle)
    too_few = _too_few_samples(window)
    metrics = _metrics(system, series, window) if window.complete and not too_few else {}
    if system.coupled and window.complete and not too_few:
        metrics |= fmu_metrics(series, window)
        metrics |= _compressor_figures(system, series, window, run.parameters, metrics["work_per_cycle"])
    status, message = (0, "complete") if run.complete else (-1, run.error)
    if run.complete and run.terminated:
        message = f"complete: {run.terminated}"
    warning = None
    if run.coupling_defect is not None and status == 0:
        from .clock import coupling_verdict
        why, warning = coupling_verdict(run.coupling_defect, run.time, window, run.communication)
        if why:
            status, message = -1, why
    info = system.info()
    if too_few:
        info["cycle_metrics"] = too_few
    # the solver's share of the energy bound: rtol for a stepped mechanism or solver-integrated FMU states; the
    # fixed-step master's prescribed motion is exact at its samples (docs/energy.md)
    rtol = system.simulation.rtol if system.drive.torque_driven or system.simulation.master != "fixed-step" else None
    status, message = _energy(info, run_books(system, run.time, dyn, forces, torque, run.events), window, too_few, rtol,
                              status, message)
    if system.bonds and "energy" in info:
        from ..results.energy import fmu_bonds
        info["energy"]["fmu_bonds"] = fmu_bonds(run.time, series, system.bonds, window.start, window.stop)
    info["solver"] = {"method": _solver_method(system), "steps": run.steps, "rhs_calls": run.rhs_calls}
    if system.plan is not None:
        info["units"] = run.units
        info["fmu_parameters"] = run.parameters
        if run.communication:
            info["communication"] = run.communication | ({"warning": warning} if warning else {})
        if run.terminated:
            info["terminated"] = run.terminated
        if run.events:
            info["events"] = run.events
        if system.plan.algebraic_loops:
            info["algebraic_loops"] = [" -> ".join(chain) for chain in system.plan.algebraic_loops]
    return Run(system.name, series, metrics, window, info, status, message)


def _solver_method(system) -> str:
    """What integrated the mechanism, for summary.json: simulation.method under the error-controlled
    master; the fixed-step master integrates a torque drive by classical Runge-Kutta over each
    communication step (engine.fixed_step._mechanism_step) and a prescribed motion not at all (it said
    the unused simulation.method, LSODA)."""
    if system.simulation.master != "fixed-step":
        return system.simulation.method
    if system.drive.torque_driven:
        return "classical Runge-Kutta (order 4), fixed-step master"
    return "none (prescribed motion), fixed-step master"
