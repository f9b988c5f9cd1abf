"""Gas properties of air from CoolProp, for the pneumatic FMUs' ideal-gas parameters.

The FMUs model air as an ideal gas with constant R and gamma (Table 5.1: 287 J/kg/K, 1.4). cosim
takes these from CoolProp's real-gas air at the scenario's ambient state, and
`ideal_gas_density_error` quantifies what the ideal-gas law misses over the compressor's range.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
        """The pneumatic FMUs' gas parameters."""
        return {"R": self.R, "gamma": self.gamma}


def air_properties(temperature: float = 293.15, pressure: float = 101300.0, fluid: str = "Air") -> GasProperties:
    """CoolProp properties of (real-gas) air at one state."""
    from CoolProp.CoolProp import PropsSI
    molar_mass = PropsSI("M", "T", temperature, "P", pressure, fluid)
    cp = PropsSI("Cpmass", "T", temperature, "P", pressure, fluid)
    cv = PropsSI("Cvmass", "T", temperature, "P", pressure, fluid)
    mu = PropsSI("V", "T", temperature, "P", pressure, fluid)
    return GasProperties(UNIVERSAL_GAS_CONSTANT / molar_mass, cp / cv, mu, temperature, pressure)


def ideal_gas_density_error(pressures, temperatures, R: float, fluid: str = "Air") -> np.ndarray:
    """Relative error of the ideal-gas density p / (R T) against CoolProp, on the grid [p x T]."""
    from CoolProp.CoolProp import PropsSI
    p, t = np.meshgrid(np.asarray(pressures, float), np.asarray(temperatures, float), indexing="ij")
    real = np.vectorize(lambda pp, tt: PropsSI("D", "T", tt, "P", pp, fluid))(p, t)
    return p / (R * t) / real - 1.0
