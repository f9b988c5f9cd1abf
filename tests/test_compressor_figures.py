"""The compressor figures of summary.json (delivered mass, indicated work, efficiencies, ...) against
the energy balances they must close, and against their definitions computed independently."""

import math

import numpy as np
import pytest

import cosim
from conftest import ROOT

STAGE = """name: stage
mechanism:
  type: slider-crank
  crank: {{length: 50 mm, mass: 3.44 kg, inertia: 3327.27 kg*mm^2, com: 0 mm}}
  rod: {{length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}}
  slider: {{mass: 1.5 kg}}
fmus:
  cylinder:
    path: {fmu}
    parameters: {{V_dead: 62 cm^3, x_top: 218 mm, p_crack_relief: {relief}}}
    start: {{tank.p: {tank}}}
connections:
  - [mechanism.slider_position, cylinder.x]
  - [mechanism.slider_velocity, cylinder.v]
  - [cylinder.F_piston, mechanism.slider_force]
drive: {{type: constant-speed, speed: {speed} rad/s}}
simulation: {{duration: {duration} s, output_step: 0.05 ms, rtol: 1e-9, atol: 1e-10}}
"""


@pytest.fixture(scope="module")
def stage(tmp_path_factory):
    path = tmp_path_factory.mktemp("stage") / "stage.yaml"
    path.write_text(STAGE.format(fmu=ROOT / "fmus/CompressorStage.fmu", relief="5 bar", tank="6.013 bar",
                                 speed=60, duration=0.5))
    return cosim.load(path).run()


def test_crank_work_equals_indicated_work_without_mechanism_losses(stage):
    """Frictionless mechanism at constant speed over one revolution: every joule at the crank goes into
    the gas, so the crank work is the p-V loop area (the spring-free, loss-free mechanism stores none)."""
    m = stage.metrics
    assert m["power_loss_mean"] == 0.0
    assert m["work_per_cycle"] == pytest.approx(m["indicated_work_per_cycle"], rel=1e-4)


def test_indicated_work_equals_internal_energy_rise_plus_enthalpy_out(stage):
    """First law for the cylinder (adiabatic walls): -closed p dV = U(end) - U(start) + H_out - H_in,
    with U = cv m T = p V / (gamma - 1), H = cp mdot T (suction at ambient temperature)."""
    s, w, info = stage.series, stage.window, stage.info["fmu_parameters"]["cylinder"]
    sl = slice(w.start, w.stop + 1)
    t = s["time"][sl]
    gamma, r, t_amb = info["gamma"], info["R"], info["T_amb"]
    cp = gamma * r / (gamma - 1)
    p, volume, temperature = s["cylinder.p_cyl"][sl], s["cylinder.V_cyl"][sl], s["cylinder.T_cyl"][sl]
    internal = p * volume / (gamma - 1)
    enthalpy = np.trapezoid(cp * (s["cylinder.mdot_discharge"][sl] * temperature - s["cylinder.mdot_suction"][sl] * t_amb), t)
    assert stage.metrics["indicated_work_per_cycle"] == pytest.approx(internal[-1] - internal[0] + enthalpy, rel=1e-4)


def test_figures_follow_their_definitions(stage):
    m, s, w = stage.metrics, stage.series, stage.window
    sl = slice(w.start, w.stop + 1)
    par = stage.info["fmu_parameters"]["cylinder"]
    delivered = np.trapezoid(s["cylinder.mdot_discharge"][sl], s["time"][sl])
    assert m["delivered_mass_per_cycle"] == pytest.approx(delivered, rel=1e-12)
    period = w.end_time - w.start_time  # the window is the last full revolution, sample to sample
    assert period == pytest.approx(2 * math.pi / 60, abs=1e-4)
    assert m["mass_flow_mean"] == pytest.approx(delivered / period, rel=1e-9)
    rho = par["p_amb"] / (par["R"] * par["T_amb"])
    swept = math.pi / 4 * 0.06 ** 2 * 0.1  # bore 60 mm, stroke 2 x 50 mm
    assert m["volumetric_efficiency"] == pytest.approx(delivered / (rho * swept), rel=1e-3)
    assert m["free_air_delivery"] == pytest.approx(delivered / period / rho, rel=1e-9)
    assert m["specific_energy"] == pytest.approx(m["work_per_cycle"] / delivered, rel=1e-12)
    assert 0 < m["isothermal_efficiency"] < m["isentropic_efficiency"] < 1.0
    assert m["discharge_temperature_max"] > par["T_amb"] * (6e5 / 1.013e5) ** (0.4 / 1.4) * 0.95


def test_energy_closes_with_temperature_dependent_cp(tmp_path):
    """With gas: coolprop the FMU's cp(T) follows CoolProp's air (a cubic fitted over 250-700 K): the
    first law closes with u(T) = h(T) - R T, h(T) = cp_ref T + a1 dT^2/2 + a2 dT^3/3 + a3 dT^4/4, and the
    discharge is cooler than with a constant cp (more heat capacity at 500-600 K)."""
    runs = {}
    for gas in ("coolprop", "coolprop-constant"):
        path = tmp_path / f"{gas}.yaml"
        path.write_text(STAGE.format(fmu=ROOT / "fmus/CompressorStage.fmu", relief="5 bar", tank="6.013 bar",
                                     speed=60, duration=0.5).replace("    start:", f"    gas: {gas}\n    start:"))
        runs[gas] = cosim.load(path).run()
    run = runs["coolprop"]
    s, w, par = run.series, run.window, run.info["fmu_parameters"]["cylinder"]
    sl = slice(w.start, w.stop + 1)
    t, p, volume, temperature = s["time"][sl], s["cylinder.p_cyl"][sl], s["cylinder.V_cyl"][sl], s["cylinder.T_cyl"][sl]
    cp_ref = par["gamma"] * par["R"] / (par["gamma"] - 1)

    def h(T):
        d = T - par["T_ref"]
        return cp_ref * T + par["cp_a1"] * d ** 2 / 2 + par["cp_a2"] * d ** 3 / 3 + par["cp_a3"] * d ** 4 / 4

    mass = p * volume / (par["R"] * temperature)
    internal = mass * (h(temperature) - par["R"] * temperature)
    enthalpy = np.trapezoid(s["cylinder.mdot_discharge"][sl] * h(temperature)
                            - s["cylinder.mdot_suction"][sl] * h(par["T_amb"]), t)
    assert run.metrics["indicated_work_per_cycle"] == pytest.approx(internal[-1] - internal[0] + enthalpy, rel=1e-4)
    hot, cool = runs["coolprop-constant"].metrics, run.metrics
    assert cool["discharge_temperature_max"] < hot["discharge_temperature_max"]
