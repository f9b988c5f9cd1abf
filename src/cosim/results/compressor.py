"""Compressor figures over the last full revolution, from a compressor-stage FMU's recorded outputs.

For an FMU that records the cylinder pressure `p_cyl` [Pa], volume `V_cyl` [m^3] and temperature
`T_cyl` [K], the discharge mass flow `mdot_discharge` [kg/s] and the tank (discharge) pressure
`p_tank` [Pa], with its parameters `p_amb`, `T_amb` (suction state), `R` and `gamma` (ideal gas):

* delivered_mass_per_cycle = integral of mdot_discharge over the revolution [kg]
* mass_flow_mean = delivered mass / period [kg/s]
* free_air_delivery = mass_flow_mean / rho_suction, rho_suction = p_amb / (R T_amb) [m^3/s]
* volumetric_efficiency = delivered mass / (rho_suction * swept volume), swept = max V - min V [-]
* indicated_work_per_cycle = -closed integral of p dV (the p-V loop area, work done on the gas) [J]
* isentropic_efficiency = m cp T_amb ((p2/p1)^((gamma-1)/gamma) - 1) / indicated work, p1 = p_amb,
  p2 = the mean tank pressure [-]
* isothermal_efficiency = m R T_amb ln(p2/p1) / indicated work [-]
* specific_energy = crank work per cycle / delivered mass [J/kg]
* discharge_temperature_max = max T_cyl while the discharge valve passes air [K]
* cylinder_gauge_pressure_max = max p_cyl - p_amb [Pa]

Integrals are trapezoidal over the samples (p dV in volume), so they converge with the output step.
"""

from __future__ import annotations

import numpy as np

from .metrics import Window, _Averages

#: the figures' names in summary.json
NAMES = ("delivered_mass_per_cycle", "mass_flow_mean", "free_air_delivery", "volumetric_efficiency",
         "indicated_work_per_cycle", "isentropic_efficiency", "isothermal_efficiency", "specific_energy",
         "discharge_temperature_max", "cylinder_gauge_pressure_max")
#: the FMU outputs and parameters the figures need
OUTPUTS = ("p_cyl", "V_cyl", "T_cyl", "mdot_discharge", "p_tank")
PARAMETERS = ("p_amb", "T_amb", "R", "gamma")


def indicated_work(p: np.ndarray, volume: np.ndarray) -> float:
    """-closed integral of p dV over the samples (trapezoid in volume) [J]; positive for a compressor."""
    return float(-np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(volume)))


def compressor_metrics(series: dict[str, np.ndarray], window: Window, fmu: str, parameters: dict[str, float],
                       crank_work: float) -> dict[str, float]:
    """The figures above for FMU `fmu` (its recorded series are "<fmu>.<output>"); {} when it lacks them."""
    if any(f"{fmu}.{o}" not in series for o in OUTPUTS) or any(k not in parameters for k in PARAMETERS):
        return {}
    sl = slice(window.start, window.stop + 1)
    t = series["time"][sl]
    p, volume, temperature = (series[f"{fmu}.{o}"][sl] for o in ("p_cyl", "V_cyl", "T_cyl"))
    mdot, p_tank = series[f"{fmu}.mdot_discharge"][sl], series[f"{fmu}.p_tank"][sl]
    p_amb, t_amb, r, gamma = (parameters[k] for k in PARAMETERS)
    avg = _Averages(t)
    period = avg.period
    delivered = float(np.sum(avg.w * mdot))
    rho_suction = p_amb / (r * t_amb)
    swept = float(np.max(volume) - np.min(volume))
    work = indicated_work(p, volume)
    p2 = avg.mean(p_tank)
    cp = gamma * r / (gamma - 1.0)
    out = {
        "delivered_mass_per_cycle": delivered,
        "mass_flow_mean": delivered / period if period > 0 else 0.0,
        "free_air_delivery": delivered / period / rho_suction if period > 0 else 0.0,
        "volumetric_efficiency": delivered / (rho_suction * swept) if swept > 0 else 0.0,
        "indicated_work_per_cycle": work,
        "cylinder_gauge_pressure_max": float(np.max(p) - p_amb),
    }
    if work > 0 and delivered > 0 and p2 > p_amb:
        out["isentropic_efficiency"] = delivered * cp * t_amb * ((p2 / p_amb) ** ((gamma - 1) / gamma) - 1) / work
        out["isothermal_efficiency"] = delivered * r * t_amb * np.log(p2 / p_amb) / work
    if delivered > 0:
        out["specific_energy"] = crank_work / delivered
    discharging = mdot > 1e-3 * max(float(np.max(np.abs(mdot))), 1e-300)  # the valve passes air
    if np.any(discharging):
        out["discharge_temperature_max"] = float(np.max(temperature[discharging]))
    return out
