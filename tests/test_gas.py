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


def test_ideal_gas_error_over_the_range_the_gas_reaches(run_scenario):
    """The compressor's gas reaches about 600 K (cylinder at discharge, and the tank it fills) between 1 and
    11 bar absolute: over 1-11.2 bar and 290-650 K the ideal-gas density is within 0.5 % of CoolProp's
    real-gas air (1.0 % if the range is stretched to 250 K). The constant cp of the FMUs is the larger
    error there: CoolProp's gamma falls from 1.402 at 293 K to about 1.38 at 600 K."""
    m = run_scenario("compressor/fig-5.3-pressure-build-up.yaml")["variants"]["base"]["metrics"]
    assert 500.0 < m["discharge_temperature_max"] < 650.0
    R = air_properties().R
    err = ideal_gas_density_error(np.linspace(1e5, 11.2e5, 12), np.linspace(290.0, 650.0, 10), R)
    assert np.max(np.abs(err)) < 0.005
    assert abs(ideal_gas_density_error([1e5], [293.15], R)[0, 0]) < 5e-4
    hot = air_properties(600.0, 1e6)
    assert 1.37 < hot.gamma < 1.39
