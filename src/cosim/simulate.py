"""Run one scenario variant of the mechanism alone: prescribed crank motion or torque-driven.

Prescribed motion (constant speed, speed ramp) is pure inverse dynamics, evaluated at once over
every sample. A torque drive makes the crank angle and speed states of an ODE solved by scipy's
`solve_ivp`; the joint forces are then evaluated on the solution.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.integrate import solve_ivp
from tqdm import tqdm

from .mechanism.dynamics import Dynamics, Mechanism
from .metrics import Window, cycle_metrics, fmu_metrics, last_cycle
from .scenario.loader import VariantConfig


class SimulationError(RuntimeError):
    """The solver failed; the message names the variant and the time reached."""


@dataclass
class VariantResult:
    name: str
    series: dict[str, np.ndarray]
    metrics: dict[str, float]
    window: Window
    info: dict = field(default_factory=dict)
    complete: bool = True
    error: str | None = None


def _external_force(cfg: VariantConfig, mech: Mechanism, angle, position, velocity) -> np.ndarray | float:
    if cfg.load is None:
        return 0.0
    p = mech.params
    return cfg.load(angle, position, velocity, p.mid_stroke, p.crank.length)


def _inverse(cfg: VariantConfig, mech: Mechanism, angle, speed, acceleration) -> Dynamics:
    """Inverse dynamics with the scenario's slider load evaluated on the prescribed motion."""
    kin = mech.kinematics(angle, speed, acceleration)
    f_ext = _external_force(cfg, mech, kin.angle, kin.slider_position, kin.slider_velocity)
    return mech.inverse_dynamics(angle, speed, acceleration, f_ext)


def prescribed_motion(cfg: VariantConfig) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Time [s], crank angle [rad], speed [rad/s], acceleration [rad/s^2] of a prescribed drive."""
    d, sim = cfg.drive, cfg.simulation
    if d.type == "constant-speed":
        if sim.duration is not None:
            n = max(2, int(round(sim.duration / (sim.output_step or 2 * np.pi / (d.speed * sim.samples_per_cycle)))) + 1)
            t = np.linspace(0.0, sim.duration, n)
        else:
            n = sim.cycles * sim.samples_per_cycle + 1
            t = np.linspace(0.0, sim.cycles * 2 * np.pi / d.speed, n)
        return t, d.initial_angle + d.speed * t, np.full_like(t, d.speed), np.zeros_like(t)
    # linear speed ramp at constant angular acceleration
    duration = sim.duration or (d.final_speed - d.initial_speed) / d.acceleration
    step = sim.output_step or min(1e-3, 2 * np.pi / (d.final_speed * 64))
    t = np.linspace(0.0, duration, int(np.ceil(duration / step)) + 1)
    speed = d.initial_speed + d.acceleration * t
    angle = d.initial_angle + d.initial_speed * t + 0.5 * d.acceleration * t * t
    return t, angle, speed, np.full_like(t, d.acceleration)


def drive_torque(cfg: VariantConfig, speed):
    """Torque of a torque drive [N m]: linear torque-speed line, or constant without no_load_speed."""
    d = cfg.drive
    if d.no_load_speed is None:
        return np.full_like(np.asarray(speed, float), d.stall_torque)
    return d.stall_torque * (1.0 - np.asarray(speed, float) / d.no_load_speed)


def torque_driven_motion(cfg: VariantConfig, mech: Mechanism, progress: bool = True):
    """Integrate the crank's equation of motion under the drive torque; returns t, angle, speed, accel."""
    d, sim = cfg.drive, cfg.simulation
    duration = sim.duration
    step = sim.output_step or 1e-3
    t_eval = np.linspace(0.0, duration, int(np.ceil(duration / step)) + 1)
    bar = tqdm(total=duration, desc=f"{cfg.name}: simulating", unit="s", disable=not progress or None,
               leave=False, bar_format="{l_bar}{bar}| {n:.3g}/{total:.3g} s [{elapsed}<{remaining}]")

    def rhs(t, y):
        if not abs(y[1]) <= sim.max_speed:
            raise SimulationError(f"variant {cfg.name!r}: the solver diverged at t = {t:.6g} s: the crank speed "
                                  f"{y[1]:.4g} rad/s exceeds simulation.max_speed ({sim.max_speed:g} rad/s)")
        angle, speed = np.array([y[0]]), np.array([y[1]])
        kin = mech.kinematics(angle, speed, 0.0)
        f_ext = _external_force(cfg, mech, angle, kin.slider_position, kin.slider_velocity)
        acc = mech.crank_acceleration(angle, speed, drive_torque(cfg, speed), f_ext)
        if t > bar.n:
            bar.update(t - bar.n)
        return [y[1], float(acc[0])]

    try:
        sol = solve_ivp(rhs, (0.0, duration), [d.initial_angle, d.initial_speed], method=sim.method,
                        t_eval=t_eval, rtol=sim.rtol, atol=[1e-10, 1e-10])
    finally:
        bar.close()
    if sol.status != 0 or not np.all(np.isfinite(sol.y)):
        reached = float(sol.t[-1]) if len(sol.t) else 0.0
        raise SimulationError(f"variant {cfg.name!r}: the solver stopped at t = {reached:.6g} s: {sol.message}")
    angle, speed = sol.y
    kin = mech.kinematics(angle, speed, 0.0)
    f_ext = _external_force(cfg, mech, angle, kin.slider_position, kin.slider_velocity)
    acc = mech.crank_acceleration(angle, speed, drive_torque(cfg, speed), f_ext)
    return sol.t, angle, speed, acc


def series_from(time: np.ndarray, dyn: Dynamics, joints: tuple[str, ...]) -> dict[str, np.ndarray]:
    """Flat named time series of every mechanism quantity (the columns of timeseries.csv)."""
    k = dyn.kin
    s = {
        "time": time, "crank_angle": k.angle, "crank_speed": k.speed, "crank_acceleration": k.acceleration,
        "slider_position": k.slider_position, "slider_velocity": k.slider_velocity,
        "slider_acceleration": k.slider_acceleration, "rod_angle": k.rod_angle, "torque": dyn.torque,
        "power": dyn.power, "spring_force": dyn.spring_force, "damping_force": dyn.damping_force,
        "external_force": dyn.external_force, "power_loss": dyn.power_loss,
        "kinetic_energy": dyn.kinetic_energy, "potential_energy": dyn.gravity_energy + dyn.spring_energy,
        "shaking_moment": dyn.shaking_moment,
    }
    for j in joints:
        s[f"joint_{j}_x"] = dyn.joints[j][:, 0]
        s[f"joint_{j}_y"] = dyn.joints[j][:, 1]
    # axial force of the connecting rod (positive in compression, as the prototype's sensor, Fig. 4.4):
    # the slider-crank rod pushes the slider along B -> C; the yoke is pushed along +x by the crank pin
    if "E" in joints:
        s["rod_force"] = dyn.joints["B"][:, 0]
    else:
        s["rod_force"] = dyn.joints["C"][:, 0] * np.cos(k.rod_angle) + dyn.joints["C"][:, 1] * np.sin(k.rod_angle)
    return s


def run_coupled(cfg: VariantConfig, progress: bool = True) -> VariantResult:
    """Run a variant whose scenario declares FMUs, through the co-simulation master."""
    from .fmu import FMUError
    from .gas import air_properties
    from .master import CoupledSystem, CouplingError, integrate
    gas = None
    if any(f.gas == "coolprop" for f in cfg.coupling.fmus):
        g = cfg.spec.gas
        gas = air_properties(g.temperature, g.pressure).fmu_parameters()
    try:
        with CoupledSystem(cfg, gas) as system:
            run = integrate(system, progress)
    except (CouplingError, FMUError) as exc:
        raise SimulationError(f"variant {cfg.name!r}: {exc}") from None
    mech = Mechanism(cfg.mechanism)
    sig = run.signals
    angle, speed = sig["mechanism.crank_angle"], sig["mechanism.crank_speed"]
    acc = run.accel if cfg.drive.type == "torque" else prescribed_acceleration(cfg, run.time)
    kin = mech.kinematics(angle, speed, acc)
    f_ext = sig["mechanism.slider_force"] + np.broadcast_to(
        _external_force(cfg, mech, kin.angle, kin.slider_position, kin.slider_velocity), angle.shape)
    dyn = mech.inverse_dynamics(angle, speed, acc, f_ext)
    series = series_from(run.time, dyn, cfg.mechanism.joints)
    series["drive_torque"] = sig["mechanism.crank_torque"]
    series.update(run.recorded)
    window = last_cycle(run.time, angle)
    metrics = cycle_metrics(series, cfg.mechanism.joints, window) | fmu_metrics(series, window)
    info = {"natural_frequency_estimate": cfg.mechanism.natural_frequency_estimate(),
            "spring_preload": cfg.mechanism.spring.preload if cfg.mechanism.spring else None,
            "solver": {"method": cfg.simulation.method, "steps": run.steps, "rhs_calls": run.rhs_calls},
            "fmus": {f.name: {"path": str(f.path), "interface": f.interface} for f in cfg.coupling.fmus}}
    if gas:
        info["gas"] = gas
    return VariantResult(cfg.name, series, metrics, window, info, run.complete, run.error)


def prescribed_acceleration(cfg: VariantConfig, t: np.ndarray) -> np.ndarray:
    d = cfg.drive
    return np.full_like(t, d.acceleration if d.type == "ramp" else 0.0)


def run_variant(cfg: VariantConfig, progress: bool = True) -> VariantResult:
    """Simulate one variant and compute its summary metrics over the last full crank cycle."""
    if cfg.coupling is not None:
        return run_coupled(cfg, progress)
    mech = Mechanism(cfg.mechanism)
    if cfg.drive.type == "torque":
        t, angle, speed, acc = torque_driven_motion(cfg, mech, progress)
    else:
        t, angle, speed, acc = prescribed_motion(cfg)
    dyn = _inverse(cfg, mech, angle, speed, acc)
    if not np.all(np.isfinite(dyn.torque)):
        raise SimulationError(f"variant {cfg.name!r}: non-finite torque; check the geometry and masses")
    series = series_from(t, dyn, cfg.mechanism.joints)
    window = last_cycle(t, angle)
    metrics = cycle_metrics(series, cfg.mechanism.joints, window)
    info = {"natural_frequency_estimate": cfg.mechanism.natural_frequency_estimate(),
            "spring_preload": cfg.mechanism.spring.preload if cfg.mechanism.spring else None}
    return VariantResult(cfg.name, series, metrics, window, info)
