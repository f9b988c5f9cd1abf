"""CoolProp air for the FMUs' ideal-gas parameters, and the ideal-gas error over the compressor's range."""

import numpy as np
import pytest

from cosim.gas import air_properties, ideal_gas_density_error


def test_coolprop_air_matches_table_5_1():
    gas = air_properties(293.15, 101300.0)
    assert gas.R == pytest.approx(287.0, rel=1e-3)  # Table 5.1: 287 J/kg/K
    assert gas.gamma == pytest.approx(1.4, rel=2e-3)  # Table 5.1: 1.4
    assert gas.viscosity == pytest.approx(0.0182e-3, rel=0.01)  # Table 5.1: 0.0182 cP
    assert set(gas.fmu_parameters()) == {"R", "gamma"}


def test_ideal_gas_error_over_the_compressor_range():
    """Cylinder and tank stay within 1-11 bar absolute and 250-550 K: the ideal-gas density is within
    1.2 % of CoolProp's real-gas air there (largest at 11 bar and 250 K; 0.4 % at ambient temperature)."""
    R = air_properties().R
    err = ideal_gas_density_error([1e5, 5e5, 11e5], [250.0, 293.15, 400.0, 550.0], R)
    assert np.max(np.abs(err)) < 0.012
    assert np.max(np.abs(err[:, 1])) < 0.005
    assert abs(err[0, 1]) < 5e-4
