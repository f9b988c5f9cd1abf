"""Gas properties of air from CoolProp, for the pneumatic FMUs' ideal-gas parameters.

The FMUs model air as an ideal gas with R and a cp(T) that is constant (Table 5.1: 287 J/kg/K, 1.4)
or a cubic in temperature. cosim takes R and gamma from CoolProp's real-gas air at the scenario's
ambient state and, for `gas: coolprop`, fits cp(T) to CoolProp's (`cp_coefficients`);
`ideal_gas_density_error` quantifies what the ideal-gas law misses over the compressor's range.

CoolProp is imported only when a state has not been computed before: the properties and fits are kept
on disk per CoolProp install (`cosim.cache`), so a run does not pay its 2.5 s import for a few constants.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .cache import DiskCache, library_version

UNIVERSAL_GAS_CONSTANT = 8.314462618  # J/(mol K)


@dataclass(frozen=True)
class GasProperties:
    """R [J/(kg K)], gamma = cp/cv [-], dynamic viscosity [Pa s], at temperature [K] and pressure [Pa]."""

    R: float
    gamma: float
    viscosity: float
    temperature: float
    pressure: float

    def fmu_parameters(self) -> dict[str, float]:
        """The pneumatic FMUs' constant-property gas parameters."""
        return {"R": self.R, "gamma": self.gamma}


#: temperature range of the cp(T) fit [K]: ambient suction to beyond the ~600 K the gas reaches
FIT_RANGE = (250.0, 700.0)


@lru_cache(maxsize=1)
def _store() -> DiskCache:
    return DiskCache("gas", library_version("CoolProp"))


def _cached(what: str, compute, *key) -> list[float]:
    """CoolProp's numbers for `key`, from the disk cache or computed (then stored)."""
    name = f"{what}|" + "|".join(map(repr, key))
    known = _store().get(name)
    if isinstance(known, list) and known and all(type(x) is float for x in known):
        return known
    values = [float(x) for x in compute(*key)]
    _store().put(name, values)
    return values


def cp_coefficients(temperature_ref: float = 293.15, pressure: float = 101300.0,
                    fluid: str = "Air") -> dict[str, float]:
    """The FMUs' cp(T) parameters cp_a1..cp_a3 and T_ref for air at `pressure` [Pa] (`_fit_cp`)."""
    a1, a2, a3 = _cached("cp", _fit_cp, float(temperature_ref), float(pressure), fluid)
    return {"cp_a1": a1, "cp_a2": a2, "cp_a3": a3, "T_ref": float(temperature_ref)}


def _fit_cp(temperature_ref: float, pressure: float, fluid: str) -> list[float]:
    """The FMUs' cp(T) = cp_ref (1 + b1 dT + b2 dT^2 + b3 dT^3), dT = T - T_ref, as the parameters
    cp_a1..cp_a3 (= cp_ref b_k) and T_ref: the shape of CoolProp's cp(T) of air at `pressure`, fitted
    by least squares over FIT_RANGE; cp_ref = gamma R / (gamma - 1) is the FMU's own cp at T_ref."""
    from CoolProp.CoolProp import PropsSI
    ref = air_properties(temperature_ref, pressure, fluid)
    cp_ref = ref.gamma * ref.R / (ref.gamma - 1.0)
    t = np.linspace(*FIT_RANGE, 46)
    cp = np.array([PropsSI("Cpmass", "T", float(x), "P", pressure, fluid) for x in t])
    ratio = cp / PropsSI("Cpmass", "T", temperature_ref, "P", pressure, fluid) - 1.0
    dt = t - temperature_ref
    b, *_ = np.linalg.lstsq(np.column_stack([dt, dt ** 2, dt ** 3]), ratio, rcond=None)
    return [cp_ref * b[0], cp_ref * b[1], cp_ref * b[2]]


def air_properties(temperature: float = 293.15, pressure: float = 101300.0, fluid: str = "Air") -> GasProperties:
    """CoolProp properties of (real-gas) air at one state."""
    molar_mass, cp, cv, mu = _cached("state", _state, float(temperature), float(pressure), fluid)
    return GasProperties(UNIVERSAL_GAS_CONSTANT / molar_mass, cp / cv, mu, temperature, pressure)


def _state(temperature: float, pressure: float, fluid: str) -> list[float]:
    from CoolProp.CoolProp import PropsSI
    return [PropsSI(q, "T", temperature, "P", pressure, fluid) for q in ("M", "Cpmass", "Cvmass", "V")]


def ideal_gas_density_error(pressures, temperatures, R: float, fluid: str = "Air") -> np.ndarray:
    """Relative error of the ideal-gas density p / (R T) against CoolProp, on the grid [p x T]."""
    from CoolProp.CoolProp import PropsSI
    p, t = np.meshgrid(np.asarray(pressures, float), np.asarray(temperatures, float), indexing="ij")
    real = np.vectorize(lambda pp, tt: PropsSI("D", "T", tt, "P", pp, fluid))(p, t)
    return p / (R * t) / real - 1.0
