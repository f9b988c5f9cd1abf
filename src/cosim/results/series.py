"""The named time series of a run (the columns of timeseries.csv) and their SI units."""

from __future__ import annotations

import numpy as np

#: SI unit of every mechanism column (documented in docs/scenarios.md); joint columns are in N.
COLUMN_UNITS = {
    "time": "s", "crank_angle": "rad", "crank_speed": "rad/s", "crank_acceleration": "rad/s^2",
    "slider_position": "m", "slider_velocity": "m/s", "slider_acceleration": "m/s^2", "rod_angle": "rad",
    "torque": "N*m", "power": "W", "spring_force": "N", "damping_force": "N", "external_force": "N",
    "power_loss": "W", "kinetic_energy": "J", "potential_energy": "J", "shaking_moment": "N*m",
    "rod_force": "N", "drive_torque": "N*m", "electrical_power": "W",
}


def series_from(time: np.ndarray, dyn, kind) -> dict[str, np.ndarray]:
    """Flat named time series of every mechanism quantity, from inverse dynamics `dyn`
    (cosim.mechanism.Dynamics) of a mechanism of `kind` (cosim.mechanism.kind.MechanismKind)."""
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
    for j in kind.joints:
        s[f"joint_{j}_x"] = dyn.joints[j][:, 0]
        s[f"joint_{j}_y"] = dyn.joints[j][:, 1]
    s["rod_force"] = kind.rod_force(dyn.joints, k.rod_angle)
    return s


#: SI unit of the machine-level columns of a multi-slider run (each unit's columns are `NAME.` + a
#: COLUMN_UNITS column: the unit's own crank angle, slider motion, torque share, joint forces, ...)
MACHINE_COLUMN_UNITS = {
    "shaking_force_x": "N", "shaking_force_y": "N", "main_bearing_x": "N", "main_bearing_y": "N",
    "rocking_moment_x": "N*m", "rocking_moment_y": "N*m",
}


def column_unit(column: str) -> str:
    """The SI unit of a mechanism or machine column ("" when it is not one: an FMU output)."""
    if column in COLUMN_UNITS or column in MACHINE_COLUMN_UNITS:
        return COLUMN_UNITS.get(column) or MACHINE_COLUMN_UNITS[column]
    base = column.split(".", 1)[1] if "." in column else column
    if base.startswith("joint_"):
        return "N"
    return COLUMN_UNITS.get(base, "") if "." in column else ""


def machine_series(time: np.ndarray, dyn, params) -> dict[str, np.ndarray]:
    """Flat named time series of a multi-slider run, from its inverse dynamics `dyn`
    (cosim.mechanism.multi_slider.MultiDynamics) and parameters: the shaft's motion, total torque,
    power and energies, main bearing, shaking force and moments (machine frame), then each unit's own
    series in its own frame, prefixed `NAME.` (its crank angle is its own, theta + throw - bank)."""
    s = {
        "time": time, "crank_angle": dyn.angle, "crank_speed": dyn.speed, "crank_acceleration": dyn.acceleration,
        "torque": dyn.torque, "power": dyn.power, "power_loss": dyn.power_loss,
        "kinetic_energy": dyn.kinetic_energy, "potential_energy": dyn.potential_energy,
        "shaking_force_x": dyn.shaking_force[:, 0], "shaking_force_y": dyn.shaking_force[:, 1],
        "main_bearing_x": dyn.main_bearing[:, 0], "main_bearing_y": dyn.main_bearing[:, 1],
        "shaking_moment": dyn.shaking_moment,
        "rocking_moment_x": dyn.rocking_moment[:, 0], "rocking_moment_y": dyn.rocking_moment[:, 1],
    }
    for u in params.units:
        own = series_from(time, dyn.units[u.name], u.params.model)
        for key, values in own.items():
            if key not in ("time", "crank_speed", "crank_acceleration"):
                s[f"{u.name}.{key}"] = values
    return s


def per_revolution(series: dict[str, np.ndarray], key: str, reduce=np.ptp, drop_ends: bool = True):
    """Mean crank speed [rad/s] and `reduce(series[key])` of every crank revolution (counted from
    angle 0); the first and last, partial, revolutions are dropped. For ramp maps (Figs. 5.9, 5.12)."""
    turn = np.floor(series["crank_angle"] / (2 * np.pi)).astype(int)
    cycles = np.unique(turn)
    if drop_ends:
        cycles = cycles[1:-1]
    speed = np.array([series["crank_speed"][turn == i].mean() for i in cycles])
    return speed, np.array([reduce(series[key][turn == i]) for i in cycles])


def series_names(mechanism, record_keys: list[str]) -> set[str]:
    """Every series a run of `mechanism` (MechanismParameters or MultiSliderParameters) with the recorded
    FMU outputs `record_keys` has (for checking `simulation.keep` before it runs)."""
    single = set(COLUMN_UNITS) - {"drive_torque", "electrical_power"}
    names = {"drive_torque", "electrical_power"} | set(record_keys)
    if hasattr(mechanism, "units"):
        names |= {"time", "crank_angle", "crank_speed", "crank_acceleration", "torque", "power", "power_loss",
                  "kinetic_energy", "potential_energy", "shaking_moment"} | set(MACHINE_COLUMN_UNITS)
        for u in mechanism.units:
            own = (single - {"time", "crank_speed", "crank_acceleration"}) | {
                f"joint_{j}_{a}" for j in u.params.joints for a in "xy"}
            names |= {f"{u.name}.{c}" for c in own}
        return names
    return names | single | {f"joint_{j}_{a}" for j in mechanism.joints for a in "xy"}
