"""The committed FMUs, exercised with fmpy alone (no cosim master): physics and metadata."""

import shutil
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model
from fmpy.validation import validate_fmu

from cosim.fmu_build import MODELS, build_all, stale_fmus

ROOT = Path(__file__).resolve().parents[2]
FMUS = ROOT / "fmus"


@pytest.mark.parametrize("name", MODELS)
def test_fmu_validates(name):
    assert validate_fmu(str(FMUS / f"{name}.fmu")) == []


def test_fmus_are_up_to_date_with_modelica(tmp_path):
    assert stale_fmus(ROOT / "Modelica", FMUS) == [], "run `cosim build-fmus` and commit fmus/"
    rebuilt = build_all(ROOT / "Modelica", tmp_path, models=("ClosedChamber", "CompressorStage"))
    for report in rebuilt:
        with zipfile.ZipFile(report.path) as new, zipfile.ZipFile(FMUS / report.path.name) as old:
            for entry in new.namelist():
                if not entry.startswith("binaries/"):
                    assert new.read(entry) == old.read(entry), f"{report.path.name}: {entry} differs"


class Evaluator:
    """Outputs of a Model-Exchange FMU for given inputs at a given time (algebraic parts)."""

    def __init__(self, name: str, tmp: Path, parameters: dict | None = None):
        self.md = read_model_description(str(FMUS / f"{name}.fmu"))
        unzipped = tmp / name
        shutil.unpack_archive(str(FMUS / f"{name}.fmu"), str(unzipped), "zip")
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.fmu = FMU3Model(guid=self.md.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=self.md.modelExchange.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.fmu.enterInitializationMode()
        for k, v in (parameters or {}).items():
            self.fmu.setFloat64([self.vr[k]], [v])
        self.fmu.exitInitializationMode()
        self.fmu.enterContinuousTimeMode()

    def __call__(self, outputs: list[str], time: float = 0.0, **inputs) -> list[float]:
        self.fmu.setTime(time)
        if inputs:
            self.fmu.setFloat64([self.vr[k] for k in inputs], list(inputs.values()))
        return self.fmu.getFloat64([self.vr[k] for k in outputs])

    def integrate(self, inputs, t_end: float, outputs: list[str], rtol: float = 1e-11, n: int = 201):
        """Integrate the FMU's states with scipy, inputs set inside the right-hand side (no hold lag)."""
        import ctypes
        from scipy.integrate import solve_ivp
        nx = len(self.md.derivatives)
        buf = (ctypes.c_double * nx)()
        self.fmu.getContinuousStates(buf, nx)
        x0 = np.array(buf)

        def rhs(t, x):
            self.fmu.setTime(t)
            self.fmu.setContinuousStates((ctypes.c_double * nx)(*x), nx)
            u = inputs(t)
            self.fmu.setFloat64([self.vr[k] for k in u], list(u.values()))
            self.fmu.getContinuousStateDerivatives(buf, nx)
            return np.array(buf)

        t_eval = np.linspace(0, t_end, n)
        sol = solve_ivp(rhs, (0, t_end), x0, t_eval=t_eval, rtol=rtol, atol=1e-12 * np.maximum(1, np.abs(x0)))
        assert sol.success, sol.message
        result = {k: [] for k in outputs}
        for t, x in zip(sol.t, sol.y.T):
            rhs(t, x)
            for k, val in zip(outputs, self.fmu.getFloat64([self.vr[k] for k in outputs])):
                result[k].append(val)
        return {k: np.array(v) for k, v in result.items()}

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()


def test_closed_adiabatic_compression_and_energy(tmp_path):
    """p V^1.4 = const to 1e-6; the piston work equals the rise of internal energy p V / (gamma - 1).

    Integrated with scipy through fmpy's low-level API (inputs set in the right-hand side): fmpy's
    simulate_fmu holds inputs over each output interval, which breaks the x/v consistency."""
    x0, amplitude, omega = 0.168, 0.045, 40.0
    area = np.pi / 4 * 0.06 ** 2
    v0 = 62e-6 + area * (0.218 - x0)
    ev = Evaluator("ClosedChamber", tmp_path)
    try:
        res = ev.integrate(lambda t: {"x": x0 + amplitude * np.sin(omega * t), "v": amplitude * omega * np.cos(omega * t)},
                           0.2, ["p", "V", "T", "W_piston"])
    finally:
        ev.close()
    p, vol = res["p"], res["V"]
    assert np.min(vol) < 0.4 * vol[0]  # compressed well beyond a factor 2.5
    np.testing.assert_allclose(p * vol ** 1.4, 101300 * v0 ** 1.4, rtol=1e-6)
    internal = p * vol / 0.4
    np.testing.assert_allclose(res["W_piston"], internal - internal[0], rtol=1e-6, atol=1e-9 * internal[0])


def test_check_valve_opening_saturates_and_flow_chokes(tmp_path):
    ev = Evaluator("ValveBench", tmp_path)
    try:
        p_out = 2e5
        dps = np.array([-0.5e5, 0.0, 0.1e5, 0.2e5, 0.6e5, 1.0e5, 1.5e5, 5e5])
        openings = [ev(["opening"], p_in=p_out + dp, p_out=p_out)[0] for dp in dps]
        # cracking 0.2 bar, full opening at 1 bar (Eq. 5.5)
        np.testing.assert_allclose(openings, np.clip((dps - 0.2e5) / 0.8e5, 0, 1), atol=1e-12)
        # choked: with the valve fully open, lowering p_out below the critical ratio changes nothing
        choked = [ev(["mdot_check"], p_in=8e5, p_out=po)[0] for po in (0.5e5, 1e5, 2e5)]
        assert choked[0] > 0 and np.ptp(choked) < 1e-12 * choked[0]
        unchoked = [ev(["mdot_check"], p_in=8e5, p_out=po)[0] for po in (5e5, 6e5)]
        assert unchoked[0] > unchoked[1]
    finally:
        ev.close()


def test_relief_valve_flow_is_g_times_excess_pressure(tmp_path):
    ev = Evaluator("ValveBench", tmp_path)
    try:
        for dp in (5e5, 8.7e5, 9e5, 10e5, 12e5):
            mdot = ev(["mdot_relief"], p_in=1.013e5 + dp, p_out=1.013e5)[0]
            assert mdot == pytest.approx(1e-7 * max(dp - 8.7e5, 0.0), abs=1e-15)
    finally:
        ev.close()


def test_dc_shunt_motor_reaches_analytic_no_load_speed():
    """Table 3.5: K phi = z p phi / (2 pi a) = 1.5915 V s, no-load speed E_s / (K phi) = 30.159 rad/s."""
    res = simulate_fmu(str(FMUS / "DCShuntMotorNoLoad.fmu"), stop_time=0.1, output_interval=1e-3,
                       relative_tolerance=1e-10, output=["w", "tau"])
    k_phi = 100 * 8 * 0.025 / (2 * np.pi * 2)
    assert res["w"][-1] == pytest.approx(48.0 / k_phi, rel=1e-6)
    assert abs(res["tau"][-1]) < 1e-4


def test_induction_motor_runs_below_synchronous_speed_and_slip_grows_with_load(tmp_path):
    ev = Evaluator("InductionMotorVFD", tmp_path)
    try:
        t = 10.0  # after the 5 s ramp to 50 Hz
        w_sync = ev(["w_sync"], time=t, w=0.0)[0]
        assert w_sync == pytest.approx(2 * np.pi * 50 / 2)
        assert ev(["tau"], time=t, w=w_sync)[0] == pytest.approx(0.0, abs=1e-9)
        assert ev(["tau"], time=t, w=0.99 * w_sync)[0] > 0

        def speed_at(load):
            lo, hi = 0.9 * w_sync, w_sync
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if ev(["tau"], time=t, w=mid)[0] > load else (lo, mid)
            return 0.5 * (lo + hi)

        slips = [(w_sync - speed_at(load)) / w_sync for load in (2.0, 5.0, 10.0)]
        assert 0 < slips[0] < slips[1] < slips[2] < 0.1
        # during the ramp the frequency follows 10 Hz/s
        assert ev(["f"], time=2.0, w=0.0)[0] == pytest.approx(20.0)
    finally:
        ev.close()


def test_servo_tracks_a_speed_step_within_its_limits():
    res = simulate_fmu(str(FMUS / "ServoDriveBench.fmu"), stop_time=1.0, output_interval=1e-3,
                       relative_tolerance=1e-8, output=["w", "tau", "w_ref", "P_el"])
    assert np.max(np.abs(res["tau"])) <= 20.0 + 1e-9  # torque limit
    assert np.any(np.isclose(np.abs(res["tau"]), 20.0))  # the step saturates the drive at first
    assert res["w"][-1] == pytest.approx(100.0, rel=5e-3)
    late = res["time"] > 0.8
    assert np.mean(res["tau"][late]) == pytest.approx(2.0, rel=0.05)  # holds the load torque
