"""Gas properties of air from CoolProp, for the pneumatic FMUs' ideal-gas parameters.

The FMUs model air as an ideal gas with R and a cp(T) that is constant (Table 5.1: 287 J/kg/K, 1.4)
or a cubic in temperature. cosim takes R and gamma from CoolProp's real-gas air at the scenario's
ambient state and, for `gas: coolprop`, fits cp(T) to CoolProp's (`cp_coefficients`);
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
        """The pneumatic FMUs' constant-property gas parameters."""
        return {"R": self.R, "gamma": self.gamma}


#: temperature range of the cp(T) fit [K]: ambient suction to beyond the ~600 K the gas reaches
FIT_RANGE = (250.0, 700.0)


def cp_coefficients(temperature_ref: float = 293.15, pressure: float = 101300.0,
                    fluid: str = "Air") -> dict[str, float]:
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
    return {"cp_a1": float(cp_ref * b[0]), "cp_a2": float(cp_ref * b[1]), "cp_a3": float(cp_ref * b[2]),
            "T_ref": float(temperature_ref)}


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
