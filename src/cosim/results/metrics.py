"""Steady-state summary metrics over the last full crank cycle (Eqs. 2.60, 3.10-3.13, 3.18).

Integrals use trapezoid weights in time, so they hold for uniform and non-uniform sampling; at
constant speed with samples uniform in angle they equal the dissertation's discrete RMS
(Eq. 2.60) and work sum (Eq. 3.18).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Window:
    """Sample index range [start, stop] (inclusive) of one full crank cycle, and its bounds."""

    start: int
    stop: int
    start_time: float
    end_time: float
    start_angle: float
    end_angle: float
    complete: bool

    def as_dict(self) -> dict:
        return {"start_time": self.start_time, "end_time": self.end_time, "start_angle": self.start_angle,
                "end_angle": self.end_angle, "full_cycle": self.complete,
                "description": "last full crank revolution" if self.complete else
                "no full monotonic crank revolution: no cycle metrics"}


def last_cycle(time: np.ndarray, angle: np.ndarray) -> Window:
    """The last full revolution: between the last two samples that reach successive multiples of 2 pi
    counted from the initial angle, over which the crank turns monotonically (forwards or backwards)
    through at least 2 pi. A crank that rocks back and forth across a multiple of 2 pi has no such
    window: the result is then the whole run with complete=False, and no cycle metrics are computed."""
    direction = 1.0 if angle[-1] >= angle[0] else -1.0
    travel = direction * (angle - angle[0])
    turns = np.floor(travel / (2 * np.pi) + 1e-9)
    boundaries = np.flatnonzero(np.diff(turns) > 0) + 1
    boundaries = np.concatenate([[0], boundaries]) if turns[0] == 0 else boundaries
    steps = np.diff(travel)
    for k in range(len(boundaries) - 1, 0, -1):
        i0, i1 = int(boundaries[k - 1]), int(boundaries[k])
        if turns[i1] == turns[i0] + 1 and np.all(steps[i0:i1] >= 0):
            return Window(i0, i1, float(time[i0]), float(time[i1]), float(angle[i0]), float(angle[i1]), True)
    return Window(0, len(time) - 1, float(time[0]), float(time[-1]), float(angle[0]), float(angle[-1]), False)


def _weights(t: np.ndarray) -> np.ndarray:
    dt = np.diff(t)
    w = np.zeros_like(t)
    w[:-1] += dt / 2
    w[1:] += dt / 2
    return w


class _Averages:
    """Time averages over a window with trapezoid weights."""

    def __init__(self, t: np.ndarray):
        self.w = _weights(t)
        self.period = float(t[-1] - t[0]) if len(t) > 1 else 0.0

    def mean(self, x: np.ndarray) -> float:
        return float(np.sum(self.w * x) / self.period) if self.period > 0 else float(np.mean(x))

    def rms(self, x: np.ndarray) -> float:
        return float(np.sqrt(self.mean(x * x)))


def peak(x: np.ndarray) -> float:
    return float(np.max(np.abs(x)))


def cycle_metrics(series: dict[str, np.ndarray], joints: tuple[str, ...], window: Window) -> dict[str, float]:
    """Metrics of Section 2.4/3.1-3.3 over `window`, all in SI units."""
    sl = slice(window.start, window.stop + 1)
    avg = _Averages(series["time"][sl])
    m = _drive_metrics(series, sl, avg)
    m |= _joint_metrics(series, sl, avg, joints)
    m["shaking_force_peak"] = m["joint_A_peak"]
    m["shaking_force_rms"] = m["joint_A_rms"]
    m |= _rod_force_metrics(series["rod_force"][sl])
    m["shaking_moment_peak"] = peak(series["shaking_moment"][sl])
    m["shaking_moment_rms"] = avg.rms(series["shaking_moment"][sl])
    return m


def _rod_force_metrics(rod: np.ndarray, prefix: str = "") -> dict[str, float]:
    """The axial rod force's swing, least and largest value [N] (+ pushes the slider): the prototype's
    sensor of Tables 4.1-4.3 and 5.3."""
    return {f"{prefix}rod_force_ptp": float(np.ptp(rod)), f"{prefix}rod_force_min": float(np.min(rod)),
            f"{prefix}rod_force_max": float(np.max(rod))}


def _drive_metrics(series: dict[str, np.ndarray], sl: slice, avg: "_Averages") -> dict[str, float]:
    """Input torque, work, power and speed over the window (Eqs. 2.60, 3.10-3.13, 3.18)."""
    w, period, mean, rms = avg.w, avg.period, avg.mean, avg.rms
    torque = series["torque"][sl]
    speed = series["crank_speed"][sl]
    power = torque * speed
    work = float(np.sum(w * power))
    return {
        "torque_peak": peak(torque),
        "torque_rms": rms(torque),
        "torque_min": float(np.min(torque)),
        "torque_max": float(np.max(torque)),
        "work_per_cycle": work,
        "power_mean": work / period if period > 0 else 0.0,
        "power_positive_mean": mean(np.maximum(power, 0.0)),
        "work_positive_per_cycle": float(np.sum(w * np.maximum(power, 0.0))),
        "power_rms": rms(power),
        "power_peak": float(np.max(power)),
        "power_loss_mean": mean(series["power_loss"][sl]),
        "speed_min": float(np.min(speed)),
        "speed_max": float(np.max(speed)),
        "speed_mean": mean(speed),
        "cycle_period": period,
    }


def _joint_metrics(series: dict[str, np.ndarray], sl: slice, avg: "_Averages", joints: tuple[str, ...],
                   prefix: str = "") -> dict[str, float]:
    """Peak and RMS of each joint force's magnitude and components (series `{prefix}joint_J_x/_y`)."""
    m: dict[str, float] = {}
    for j in joints:
        m |= _vector_metrics(series, sl, avg, f"{prefix}joint_{j}")
    return m


def _vector_metrics(series: dict[str, np.ndarray], sl: slice, avg: "_Averages", name: str) -> dict[str, float]:
    """Peak and RMS of a plane vector series (`name_x`, `name_y`): magnitude and components."""
    fx, fy = series[f"{name}_x"][sl], series[f"{name}_y"][sl]
    mag = np.hypot(fx, fy)
    return {f"{name}_peak": peak(mag), f"{name}_rms": avg.rms(mag), f"{name}_x_peak": peak(fx),
            f"{name}_x_rms": avg.rms(fx), f"{name}_y_peak": peak(fy), f"{name}_y_rms": avg.rms(fy)}


#: the shaking-force orders whose amplitudes a multi-slider run reports (1st and 2nd order, Section 3.10)
HARMONIC_ORDERS = (1, 2)


def order_amplitudes(angle: np.ndarray, fx: np.ndarray, fy: np.ndarray, order: int) -> tuple[float, float, float]:
    """The order-n part of a plane force over one revolution of the shaft angle (trapezoid in angle):
    the largest magnitude it reaches (the semi-major axis of the ellipse it traces, |c+| + |c-| of its
    forward and backward rotating parts), and the amplitudes of its x and y components [N]."""
    f = fx + 1j * fy
    span = float(angle[-1] - angle[0])
    if span <= 0:
        return 0.0, 0.0, 0.0
    forward = np.trapezoid(f * np.exp(-1j * order * angle), angle) / span
    backward = np.trapezoid(f * np.exp(1j * order * angle), angle) / span
    ax = 2 * abs(np.trapezoid(fx * np.exp(-1j * order * angle), angle) / span)
    ay = 2 * abs(np.trapezoid(fy * np.exp(-1j * order * angle), angle) / span)
    return float(abs(forward) + abs(backward)), float(ax), float(ay)


def machine_metrics(series: dict[str, np.ndarray], units: dict[str, tuple[str, ...]], window: Window) -> dict[str, float]:
    """The metrics of a multi-slider run over `window`: the total input torque's (as `cycle_metrics`),
    each unit's joints, rod force and torque share (`NAME.joint_B_peak`, ...), the main bearing, the
    frame's shaking force with its order amplitudes (`shaking_force_h1`, `_x_h1`, `_y_h1`, ...), the
    shaking moment and the rocking couples."""
    sl = slice(window.start, window.stop + 1)
    avg = _Averages(series["time"][sl])
    m = _drive_metrics(series, sl, avg)
    for name, joints in units.items():
        m |= _joint_metrics(series, sl, avg, joints, f"{name}.")
        m |= _rod_force_metrics(series[f"{name}.rod_force"][sl], f"{name}.")
        m[f"{name}.torque_peak"] = peak(series[f"{name}.torque"][sl])
        m[f"{name}.torque_rms"] = avg.rms(series[f"{name}.torque"][sl])
    m |= _vector_metrics(series, sl, avg, "main_bearing")
    m |= _vector_metrics(series, sl, avg, "shaking_force")
    angle = series["crank_angle"][sl]
    for force in ("shaking_force", "main_bearing"):
        fx, fy = series[f"{force}_x"][sl], series[f"{force}_y"][sl]
        for n in HARMONIC_ORDERS:
            m[f"{force}_h{n}"], m[f"{force}_x_h{n}"], m[f"{force}_y_h{n}"] = order_amplitudes(angle, fx, fy, n)
    m["shaking_moment_peak"] = peak(series["shaking_moment"][sl])
    m["shaking_moment_rms"] = avg.rms(series["shaking_moment"][sl])
    rocking = np.hypot(series["rocking_moment_x"][sl], series["rocking_moment_y"][sl])
    m["rocking_moment_peak"] = peak(rocking)
    m["rocking_moment_rms"] = avg.rms(rocking)
    return m


@dataclass(frozen=True)
class FmuMetric:
    """A summary metric of an FMU output, declared by the output's variable name (exact match)."""

    variable: str  # FMU output name, e.g. "P_el" (recorded as "<fmu>.P_el")
    metric: str  # metric name prefix in summary.json
    reductions: tuple[str, ...]  # of "mean", "rms" (time averages), "max", "peak" (max |x|)
    combine: str  # "sum": add the variable over every FMU that has it; "first": the first FMU's
    description: str = ""
    scale: float = 1.0


#: every FMU-output metric cosim computes; the names in summary.json are metric + "_" + reduction
FMU_METRICS: tuple[FmuMetric, ...] = (
    FmuMetric("P_el", "electrical_power", ("mean", "rms"), "sum", "electrical input power of the drives [W]"),
    FmuMetric("P_el", "electrical_power_per_phase", ("mean", "rms"), "sum",
              "one phase's share of a balanced three-phase feed, P_el / 3 (Table 5.9 gives phase L1) [W]", 1 / 3),
    FmuMetric("p_cyl", "cylinder_pressure", ("max",), "first", "cylinder pressure, absolute [Pa]"),
    FmuMetric("F_piston", "piston_force", ("peak",), "first", "gas force on the piston [N]"),
)


def fmu_metrics(series: dict[str, np.ndarray], window: Window) -> dict[str, float]:
    """The declared FMU_METRICS over the window, for the recorded FMU outputs they name."""
    sl = slice(window.start, window.stop + 1)
    avg = _Averages(series["time"][sl])
    reduce = {"mean": avg.mean, "rms": avg.rms, "max": lambda x: float(np.max(x)), "peak": peak}
    out: dict[str, float] = {}
    for d in FMU_METRICS:
        columns = [v for k, v in series.items() if "." in k and k.split(".", 1)[1] == d.variable]
        if not columns:
            continue
        x = d.scale * (np.sum(columns, axis=0) if d.combine == "sum" else columns[0])[sl]
        for r in d.reductions:
            out[f"{d.metric}_{r}"] = reduce[r](x)
    return out



#: the dimension (cosim.units.DIMENSIONS) of every cycle and FMU metric, by name prefix
_METRIC_DIMENSIONS = (("energy_balance_residual", "dimensionless"), ("energy_", "torque"), ("torque_", "torque"), ("work_", "torque"), ("power_", "power"), ("speed_", "angular_velocity"),
                      ("cycle_period", "time"), ("joint_", "force"), ("shaking_force_", "force"),
                      ("shaking_moment_", "torque"), ("rod_force_", "force"), ("electrical_power", "power"),
                      ("cylinder_pressure_max", "pressure"), ("piston_force_peak", "force"),
                      ("main_bearing_", "force"), ("rocking_moment_", "torque"))
#: the cycle metrics every run has besides the joints' (the keys of `cycle_metrics`)
CYCLE_METRICS = ("torque_peak", "torque_rms", "torque_min", "torque_max", "work_per_cycle", "power_mean",
                 "power_positive_mean", "work_positive_per_cycle", "power_rms", "power_peak", "power_loss_mean",
                 "speed_min", "speed_max", "speed_mean", "cycle_period", "shaking_force_peak", "shaking_force_rms",
                 "shaking_moment_peak", "shaking_moment_rms", "rod_force_ptp", "rod_force_min", "rod_force_max")
JOINT_METRICS = ("peak", "rms", "x_peak", "x_rms", "y_peak", "y_rms")
#: the metrics of a prescribed motion's DC motor (`motor:`, cosim.drives.MotorLosses)
MOTOR_METRICS = ("electrical_power_mean", "electrical_power_rms", "electrical_power_peak")


def motor_metrics(series: dict[str, np.ndarray], window: Window) -> dict[str, float]:
    """Mean, RMS and peak of the `electrical_power` series over `window` [W]."""
    sl = slice(window.start, window.stop + 1)
    avg = _Averages(series["time"][sl])
    p = series["electrical_power"][sl]
    return {"electrical_power_mean": avg.mean(p), "electrical_power_rms": avg.rms(p),
            "electrical_power_peak": float(np.max(p))}


def energy_metric_names(joints: tuple[str, ...], prefix: str = "") -> tuple[str, ...]:
    """The energy books' sinks a sweep reports for a mechanism with `joints` (cosim.results.energy.sink_metrics;
    a multi-slider unit's with its `prefix`), besides the machine-wide drive, load and residual columns."""
    return (tuple(f"{prefix}energy_kinetic_{b}" for b in ("crank", "rod", "slider"))
            + tuple(f"{prefix}energy_potential_{p}" for p in ("spring", "gravity"))
            + tuple(f"{prefix}energy_dissipated_friction_{j}" for j in joints)
            + (f"{prefix}energy_dissipated_damping", f"{prefix}energy_bond_slider_force"))


#: the energy columns every run's sweep row can have, beside its mechanism's or units'
ENERGY_METRICS = ("energy_drive_work", "energy_load_work", "energy_bond_crank_torque", "energy_balance_residual")


def metric_names(joints: tuple[str, ...]) -> tuple[str, ...]:
    """Every metric a run of a mechanism with `joints` can have (cycle, joint, FMU-output and energy metrics)."""
    return (CYCLE_METRICS + tuple(f"joint_{j}_{s}" for j in joints for s in JOINT_METRICS)
            + tuple(dict.fromkeys(f"{d.metric}_{r}" for d in FMU_METRICS for r in d.reductions) | dict.fromkeys(MOTOR_METRICS))
            + ENERGY_METRICS + energy_metric_names(joints))


#: the metrics of a multi-slider run besides the drive's (CYCLE_METRICS[:15]) and the units'
MACHINE_METRICS = (tuple(f"{v}_{s}" for v in ("main_bearing", "shaking_force") for s in JOINT_METRICS)
                   + tuple(f"{force}{a}_h{n}" for force in ("shaking_force", "main_bearing") for n in HARMONIC_ORDERS
                           for a in ("", "_x", "_y"))
                   + ("shaking_moment_peak", "shaking_moment_rms", "rocking_moment_peak", "rocking_moment_rms"))
#: each unit's metrics besides its joints', prefixed with its name
UNIT_METRICS = ("rod_force_ptp", "rod_force_min", "rod_force_max", "torque_peak", "torque_rms")


def machine_metric_names(units: dict[str, tuple[str, ...]]) -> tuple[str, ...]:
    """Every metric a multi-slider run with `units` (name -> joints) can have, FMU outputs' included."""
    per_unit = tuple(f"{u}.{m}" for u, joints in units.items()
                     for m in tuple(f"joint_{j}_{s}" for j in joints for s in JOINT_METRICS) + UNIT_METRICS)
    return (CYCLE_METRICS[:15] + MACHINE_METRICS + per_unit
            + tuple(dict.fromkeys(f"{d.metric}_{r}" for d in FMU_METRICS for r in d.reductions))
            + ENERGY_METRICS + ("energy_kinetic_shaft_and_rotating", "energy_potential_rotating_gravity")
            + tuple(n for u, joints in units.items() for n in energy_metric_names(joints, f"{u}.")))


def metric_dimension(name: str, joints: tuple[str, ...] | dict[str, tuple[str, ...]]) -> str | None:
    """The dimension of the metric `name` of a mechanism with `joints` (a multi-slider machine: its units'
    joints by unit name), or None when no run has it."""
    names = machine_metric_names(joints) if isinstance(joints, dict) else metric_names(joints)
    if name not in names:
        return None
    base = name.split(".", 1)[1] if isinstance(joints, dict) and "." in name else name
    return next(d for prefix, d in _METRIC_DIMENSIONS if base.startswith(prefix))


#: SI units of the quantities the studies compute beside the run metrics, by name (or its ending)
_STUDY_UNITS = (("resonance_speed", "rad/s"), ("resonant_speed", "rad/s"), ("_speed", "rad/s"),
                ("natural_frequency_estimate", "rad/s"), ("delivered_mass_per_cycle", "kg"), ("mass_flow_mean", "kg/s"),
                ("free_air_delivery", "m**3/s"), ("indicated_work_per_cycle", "J"), ("specific_energy", "J/kg"),
                ("discharge_temperature_max", "K"), ("cylinder_gauge_pressure_max", "Pa"), ("_efficiency", ""),
                ("strain_energy", "J"), ("torque_range", "N*m"), ("_reduction", "%"), ("_saving", "W"),
                ("electrical_power", "W"), ("_work", "J"))


def metric_unit(name: str) -> str:
    """The SI unit of a metric or study quantity by its name ("" when dimensionless or unknown); a
    multi-slider unit's or an FMU's prefix (`c1.`, `cyl1.`) is looked through."""
    from ..units import DIMENSIONS
    base = name.rsplit(".", 1)[-1]
    for prefix, dimension in _METRIC_DIMENSIONS:
        if base.startswith(prefix):
            return "J" if base.startswith(("work_", "energy_")) and dimension == "torque" else DIMENSIONS[dimension][1]
    for ending, unit in _STUDY_UNITS:
        if base == ending or base.endswith(ending) or base.startswith(ending):
            return unit
    return ""


#: the statistics a metric name can end in (`<quantity>_<statistic>`), and what each takes of its quantity
STATISTICS = {"peak": "largest magnitude of", "rms": "time RMS of", "min": "least", "max": "largest", "ptp": "largest minus least",
              "mean": "time mean of"}
#: what the metrics that are not a statistic of one series are
_DEFINITIONS = {"work_per_cycle": "input work over the last full revolution (the torque integrated over the angle)",
                "work_positive_per_cycle": "positive input work over the last full revolution (Eq. 3.13's)",
                "power_positive_mean": "mean of the positive part of the input power over the last full revolution",
                "cycle_period": "duration of the last full revolution"}


def split_metric(metric: str) -> tuple[str, str] | None:
    """(quantity, statistic) of a run metric named `<quantity>_<statistic>`, or None when it is not a statistic of
    one series (`work_per_cycle`, a study's quantity, a metric at an operating point)."""
    base, _, statistic = metric.rpartition("_")
    return (base, statistic) if base and statistic in STATISTICS and " " not in metric else None


def metric_definition(metric: str) -> str:
    """What a run metric is, in words ("" for a name that says no more than itself)."""
    split = split_metric(metric)
    if split is not None:
        quantity, statistic = split
        return f"{STATISTICS[statistic]} {quantity} over the last full revolution"
    return _DEFINITIONS.get(metric.rsplit(".", 1)[-1], "")
