"""The energy books of every run (issue 38): drive work, kinetic energy per body, spring and gravity
potential, dissipation per joint, load and FMU bond work over the last revolution, their balance,
and a fault in the engine tripping it. Independent calculations from the recorded series and the
scenario's parameters, never from the books' own code."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import cosim
from cosim.results.energy import Books, energy_books, sink_metrics

ROOT = Path(__file__).resolve().parents[1]
CH3 = ROOT / "scenarios" / "chapter3"


def _window(run):
    w = run.window
    return slice(w.start, w.stop + 1)


def _trapz(run, values) -> float:
    sl = _window(run)
    return float(np.trapezoid(values[sl], run.series["time"][sl]))


def test_table_3_1_resonance_books():
    """At resonance without losses: no drive work per cycle, no dissipation, nothing unaccounted for;
    the spring's energy swing equals the kinetic energy's swing (the spring gives back what the
    reciprocating masses store: the drive's torque is the mismatch only)."""
    run = cosim.load(CH3 / "table-3.1-slider-crank.yaml").run("resonance")
    e = run.energy
    assert run.complete and e is not None
    assert abs(e["drive_work"]) <= 1e-9 * e["throughput"]
    assert e["dissipated"] == {} and e["load_work"] == 0.0 and e["bonds"] == {}
    assert e["balance_residual"] <= 1e-9
    # over one revolution at constant speed every store comes back
    for change in (*e["kinetic_energy_change"].values(), *e["potential_energy_change"].values()):
        assert abs(change) <= 1e-9 * e["throughput"]
    # the spring's swing: k s^2 / 2 with s the half stroke (crank 50 mm, k = (m2 + m3) w^2 = 1250 N/m)
    assert e["swing"]["spring"] == pytest.approx(0.5 * 1250 * 0.05 ** 2, rel=1e-6)
    # the drive's work per cycle from the torque series independently (trapezoid): zero as well
    assert abs(_trapz(run, run.series["torque"] * run.series["crank_speed"])) <= 1e-9 * e["throughput"]


@pytest.mark.parametrize("variant,reciprocating", [("resonance", ("rod", "slider")), ("resonance-case2", ("slider",))])
def test_scotch_yoke_spring_swing_is_the_reciprocating_kinetic_swing(variant, reciprocating):
    """The Scotch yoke's slider moves harmonically: at resonance the spring's energy swing is exactly the
    kinetic energy swing of the masses it is tuned to (k = m w^2; case 2 the slider's alone), 1/2 m (r w)^2."""
    run = cosim.load(CH3 / "table-3.1-scotch-yoke.yaml").run(variant)
    e = run.energy
    assert e["swing"]["spring"] == pytest.approx(sum(e["swing"][b] for b in reciprocating), rel=1e-9)
    assert e["swing"]["slider"] == pytest.approx(0.5 * 1.0 * (0.05 * 25.0) ** 2, rel=1e-9)
    assert abs(e["drive_work"]) <= 1e-9 * e["throughput"] and e["balance_residual"] <= 1e-9


@pytest.mark.parametrize("variant", ["b-conventional", "b-resonance", "d-conventional", "d-resonance"])
def test_table_3_4_friction_dissipation_is_the_drive_work(variant):
    """With joint friction (and damping in d) at constant speed, what the drive puts in over a
    revolution is what friction and damping take out; each joint's share from the joint forces."""
    run = cosim.load(CH3 / "table-3.4-slider-crank.yaml").run(variant)
    e = run.energy
    assert run.complete
    assert sum(e["dissipated"].values()) == pytest.approx(e["drive_work"], rel=1e-9)
    assert e["drive_work"] == pytest.approx(run.metrics["work_per_cycle"], rel=1e-6)
    # joint A (crank-ground pin, radius 10 mm, dynamic 0.25 while turning): mu r |F_A| |w| [W]
    s = run.series
    pin_a = 0.25 * 0.010 * np.hypot(s["joint_A_x"], s["joint_A_y"]) * np.abs(s["crank_speed"])
    assert e["dissipated"]["friction_A"] == pytest.approx(_trapz(run, pin_a), rel=1e-6)
    assert set(e["dissipated"]) >= {"friction_A", "friction_B", "friction_C", "friction_D"}
    if variant.startswith("d"):
        damping = 5.0 * s["slider_velocity"] ** 2
        assert e["dissipated"]["damping"] == pytest.approx(_trapz(run, damping), rel=1e-6)
    assert e["balance_residual"] <= e["balance_bound"]


def test_dc_motor_books():
    """The DC motor FMU on the crank (a torque-driven co-simulation): its bond carries the shaft work
    (torque times speed, from the recorded series), and the books balance to the solver's tolerance."""
    run = cosim.load(CH3 / "section-3.9-dc-motor-slider-crank.yaml").run("resonance")
    e = run.energy
    assert run.complete
    bond = e["bonds"]["crank_torque"]
    shaft = _trapz(run, run.series["drive_torque"] * run.series["crank_speed"])
    assert -bond["work"] == pytest.approx(shaft, rel=1e-4, abs=1e-6 * e["throughput"])
    assert bond["work_in"] >= 0 and bond["work_out"] >= 0
    assert bond["work"] == pytest.approx(bond["work_in"] - bond["work_out"], abs=1e-9 * e["throughput"])
    assert e["balance_residual"] <= 1e-6


def test_prescribed_motor_electrical_in_is_shaft_plus_copper_plus_drag():
    """chapter 4's prototype: a DC motor with drag and a supply that cannot take power back:
    electrical in = shaft out + drag + copper + the power the supply refuses."""
    path = ROOT / "scenarios" / "chapter4" / "prototype-slider-crank.yaml"
    run = cosim.load(path).run("resonance", **{"motor.copper_loss": "0.3 W/(N*m)^2"})
    m = run.energy["motor"]
    s = run.series
    tau_m = s["torque"] + 0.05 * np.sign(s["crank_speed"])
    copper = _trapz(run, 0.3 * tau_m ** 2)
    drag = _trapz(run, 0.05 * np.abs(s["crank_speed"]))
    # the books' Simpson against the trapezoid here: the brake's friction kinks the torque, O(h^2) apart
    assert m["copper_loss"] == pytest.approx(copper, rel=1e-3)
    assert m["drag_loss"] == pytest.approx(drag, rel=1e-6)
    assert m["shaft_work"] == pytest.approx(run.energy["drive_work"], rel=1e-12)
    assert m["electrical_work"] == pytest.approx(_trapz(run, s["electrical_power"]), rel=1e-3)
    assert abs(m["residual"]) <= 1e-9 * m["electrical_work"]


def test_multi_slider_books_are_the_sum_over_units():
    """A two-unit machine: each unit's bodies, spring and joints in its books; the machine's drive work
    is the total torque's, and the books balance."""
    path = ROOT / "scenarios" / "multi_slider" / "compressor-two-cylinder.yaml"
    run = cosim.load(path).run("opposed-resonance")
    e = run.energy
    assert run.complete
    units = {k.split(".", 1)[0] for k in e["kinetic_energy_change"] if "." in k}
    assert len(units) == 2
    assert e["drive_work"] == pytest.approx(run.metrics["work_per_cycle"], rel=1e-5)
    # the cylinders' FMU bonds, one per unit: each unit's from its own series
    assert {f"{u}.slider_force" for u in units} <= set(e["bonds"])
    gas = sum(_trapz(run, -run.series[f"{u}.external_force"] * run.series[f"{u}.slider_velocity"]) for u in units)
    assert e["load_work"] + sum(b["work"] for b in e["bonds"].values()) == pytest.approx(gas, rel=1e-4)
    assert e["balance_residual"] <= 1e-6


def test_ramp_books_balance_with_a_changing_kinetic_energy():
    """A speed ramp: the kinetic energy grows over the window and the drive pays for it."""
    run = cosim.load(CH3 / "fig-2.11-ramp-slider-crank.yaml").run("conventional")
    e = run.energy
    kinetic = sum(e["kinetic_energy_change"].values())
    assert kinetic > 0
    stored = kinetic + sum(e["potential_energy_change"].values())
    assert abs(e["drive_work"] - stored) <= 1e-6 * e["throughput"]
    assert e["balance_residual"] <= e["balance_bound"] and e["balance_residual"] <= 1e-6


@pytest.mark.parametrize("fault", ["unrecorded_force", "unapplied_force", "state_reset"])
@pytest.mark.parametrize("path,variant,master", [(CH3 / "table-3.4-slider-crank.yaml", "d-resonance", "error-controlled"),
                                                 (CH3 / "section-3.9-linear-motor-slider-crank.yaml", "resonance",
                                                  "error-controlled"),
                                                 (CH3 / "section-3.9-linear-motor-slider-crank.yaml", "resonance",
                                                  "fixed-step")])
def test_an_injected_fault_trips_the_balance(monkeypatch, fault, path, variant, master):
    """A force applied to the equations but not recorded, recorded but not applied, or a state reset
    without an impulse, in a prescribed run, a torque-driven run and one under the fixed-step master:
    the run is marked incomplete with the one-line reason."""
    scenario = cosim.load(path)
    clean = scenario.run(variant, **{"simulation.master": master})
    assert clean.complete and clean.energy["balance_residual"] <= clean.energy["balance_bound"]
    monkeypatch.setenv("COSIM_TEST_FAULT", fault)
    run = scenario.run(variant, **{"simulation.master": master})  # overrides: never the run cache
    assert not run.complete
    assert run.message.startswith("energy balance residual ")
    assert "\n" not in run.message
    assert run.energy["balance_residual"] > run.energy["balance_bound"]


def test_no_fault_without_the_variable(monkeypatch):
    monkeypatch.delenv("COSIM_TEST_FAULT", raising=False)
    run = cosim.load(CH3 / "section-3.9-linear-motor-slider-crank.yaml").run("resonance", **{"drive.initial_angle": "0 rad"})
    assert run.complete and run.energy["balance_residual"] <= run.energy["balance_bound"]


def test_books_of_a_made_up_case():
    """energy_books on series with a known answer: P = 2 W in for 1 s, 0.5 J stored, 1.5 J dissipated."""
    t = np.linspace(0.0, 1.0, 101)
    books = Books(t, np.full_like(t, 2.0), {"slider": 0.5 * t}, {}, {"friction_A": np.full_like(t, 1.5)},
                  np.zeros_like(t))
    e = energy_books(books, 0, 100, None)
    assert e["drive_work"] == pytest.approx(2.0) and e["dissipated"]["friction_A"] == pytest.approx(1.5)
    assert abs(e["residual"]) < 1e-14 and e["throughput"] == pytest.approx(4.0)
    broken = Books(t, np.full_like(t, 2.0), {"slider": 0.6 * t}, {}, {"friction_A": np.full_like(t, 1.5)},
                   np.zeros_like(t))
    assert energy_books(broken, 0, 100, None)["balance_residual"] == pytest.approx(0.1 / 4.1)


def test_summary_json_and_sweep_carry_the_books(tmp_path):
    from cosim.results.files import summary_dict
    from cosim.scenario import load_scenario
    path = CH3 / "table-3.4-slider-crank.yaml"
    scenario = cosim.load(path)
    summary = summary_dict(load_scenario(path), scenario.run_all().values(), 0.0)
    energy = json.loads(json.dumps(summary, allow_nan=False))["variants"]["d-resonance"]["energy"]
    assert set(energy) >= {"drive_work", "kinetic_energy_change", "potential_energy_change", "dissipated",
                           "load_work", "bonds", "balance_residual", "balance_bound", "throughput"}
    points = cosim.sweep(path, {"drive.speed": [20.0, 25.0]}, variants=["d-resonance"])
    assert all(p.error is None for p in points)
    for p in points:
        assert p.metrics["energy_dissipated_friction_A"] > 0
        assert p.metrics["energy_drive_work"] == pytest.approx(
            sum(v for k, v in p.metrics.items() if k.startswith("energy_dissipated_")), rel=1e-9)
    run = scenario.run("d-resonance")
    assert sink_metrics(run.energy)["energy_drive_work"] == run.energy["drive_work"]


def test_a_declared_fmu_bond_and_the_dc_motor_fmus_electrical_books(tmp_path):
    """`bonds:` between FMU outputs: the DC motor's back EMF times its armature current is the power it
    converts (E_b I_a = tau w, Eq. 3.19-3.22): the bond's work is the shaft work the crank bond carries,
    and the electrical input P_el is that plus the copper loss R_a I_a^2 (no friction in this motor)."""
    text = (CH3 / "section-3.9-dc-motor-slider-crank.yaml").read_text()
    text = text.replace("fmus/DCShuntMotor.fmu", str(ROOT / "fmus/DCShuntMotor.fmu"))
    text += "\nbonds:\n  emf: {effort: motor.E_b, flow: motor.I_a}\n"
    path = tmp_path / "bonded.yaml"
    path.write_text(text)
    run = cosim.load(path).run("resonance")
    e = run.energy
    assert run.complete
    emf = e["fmu_bonds"]["emf"]
    shaft = -e["bonds"]["crank_torque"]["work"]  # the crank bond is into the FMU: the shaft work is its negative
    assert emf["work"] == pytest.approx(shaft, rel=1e-6, abs=1e-7 * e["throughput"])
    s = run.series
    copper = _trapz(run, 0.2 * s["motor.I_a"] ** 2)  # R_a = 0.2 Ohm
    electrical = _trapz(run, s["motor.P_el"])
    assert electrical == pytest.approx(_trapz(run, s["motor.E_b"] * s["motor.I_a"]) + copper, rel=1e-9)
    assert emf["work_in"] - emf["work_out"] == pytest.approx(emf["work"], abs=1e-9 * e["throughput"])
    assert emf["power_peak_in"] >= emf["power_mean"]


def test_a_bond_on_no_fmu_output_is_refused_before_the_run(tmp_path):
    text = (CH3 / "section-3.9-dc-motor-slider-crank.yaml").read_text()
    text = text.replace("fmus/DCShuntMotor.fmu", str(ROOT / "fmus/DCShuntMotor.fmu"))
    text += "\nbonds:\n  emf: {effort: motor.E_b, flow: motor.nothing}\n"
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    from cosim.errors import ScenarioError
    with pytest.raises(ScenarioError) as info:
        cosim.load(path)
    assert "bonds.emf.flow: 'motor.nothing' is no recorded FMU output" in str(info.value)


@pytest.mark.parametrize("path,variant", [(CH3 / "table-3.4-slider-crank.yaml", "d-resonance"),
                                          (ROOT / "scenarios/multi_slider/compressor-two-cylinder.yaml", "v90-resonance")])
def test_every_sink_column_is_a_known_metric_with_a_dimension(path, variant):
    """A sweep's energy columns are metrics like any other: known before the run, with a unit (J; the
    residual dimensionless), so --metric, calibrate and the printed units take them."""
    from cosim.results.metrics import machine_metric_names, metric_dimension, metric_names, metric_unit
    scenario = cosim.load(path)
    system, run = scenario.system(variant), scenario.run(variant)
    joints = ({u.name: u.params.joints for u in system.mechanism.units} if system.multi_slider
              else system.mechanism.joints)
    names = set(machine_metric_names(joints) if system.multi_slider else metric_names(joints))
    columns = sink_metrics(run.energy)
    assert set(columns) <= names, set(columns) - names
    assert all(metric_dimension(c, joints) for c in columns)
    assert {metric_unit(c) for c in columns if c != "energy_balance_residual"} == {"J"}
    assert metric_unit("energy_balance_residual") == ""


def test_an_event_sample_pair_at_one_time_is_integrated_piecewise():
    """An event's two samples at one instant (before and after) carry no work; Simpson runs on each side."""
    from cosim.results.energy import integral
    t = np.concatenate([np.linspace(0.0, 0.5, 51), np.linspace(0.5, 1.0, 51)])
    p = np.where(np.arange(len(t)) < 51, 1.0, 3.0)
    assert integral(t, p) == pytest.approx(0.5 * 1.0 + 0.5 * 3.0, rel=1e-12)


def test_cosim_run_writes_the_books_and_a_tripped_balance_exits_1(tmp_path, monkeypatch):
    """`cosim run`: summary.json carries each variant's books; with a fault injected the run ends
    incomplete (exit 1) with the balance's one line, the partial results kept as for any failed check."""
    from conftest import run_cli
    text = (CH3 / "section-3.9-linear-motor-slider-crank.yaml").read_text()
    path = tmp_path / "motor.yaml"
    path.write_text(text)
    proc = run_cli("run", str(path), "--out", str(tmp_path / "ok"), "-q")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((tmp_path / "ok" / "summary.json").read_text())
    for variant in summary["variants"].values():
        assert variant["energy"]["balance_residual"] <= variant["energy"]["balance_bound"]
    monkeypatch.setenv("COSIM_TEST_FAULT", "unrecorded_force")
    proc = run_cli("run", str(path), "--out", str(tmp_path / "faulty"), "-q")
    assert proc.returncode == 1
    assert "energy balance residual" in proc.stderr and "Traceback" not in proc.stderr
    summary = json.loads((tmp_path / "faulty" / "summary.json").read_text())
    assert summary["status"] == "incomplete"
    assert all(v["error"].startswith("energy balance residual") for v in summary["variants"].values())


@pytest.mark.parametrize("fault", ["unrecorded_force", "unapplied_force", "state_reset"])
@pytest.mark.parametrize("path,variant,torque_drive", [
    (ROOT / "scenarios/multi_slider/fig-3.26-opposed-slider-crank.yaml", "resonance", False),
    (ROOT / "scenarios/multi_slider/fig-3.26-opposed-slider-crank.yaml", "resonance", True),
    (ROOT / "scenarios/multi_slider/compressor-two-cylinder.yaml", "opposed-resonance", False),
    (CH3 / "section-3.9-dc-motor-slider-crank.yaml", "resonance", True),  # torque line 0: the FMU drives
    (ROOT / "scenarios/compressor/spline-vs-coupled.yaml", "coupled", False)])
def test_a_fault_trips_a_machine_and_a_co_simulation(monkeypatch, tmp_path, fault, path, variant, torque_drive):
    """The same faults in a multi-slider machine (its first unit's slider; prescribed, torque-driven and
    coupled to its cylinders' FMUs) and in co-simulations (an FMU on the crank; on the slider)."""
    overrides = {}
    if torque_drive and "multi_slider" in str(path):  # the ramp's machine on a torque line near its no-load speed
        text = path.read_text().replace(
            "drive: {type: ramp, acceleration: 1 rad/s^2, initial_speed: 0 rad/s, final_speed: 50 rad/s}",
            "drive: {type: torque, stall_torque: 50 N*m, no_load_speed: 30 rad/s, initial_speed: 29 rad/s}")
        assert "type: torque" in text and "duration: 2 s" in text.replace(
            "simulation: {output_step: 1 ms,", "simulation: {duration: 2 s, output_step: 1 ms,")
        path = tmp_path / "torque-machine.yaml"
        path.write_text(text.replace("simulation: {output_step: 1 ms,", "simulation: {duration: 2 s, output_step: 1 ms,"))
    scenario = cosim.load(path)
    assert scenario.system(variant).drive.torque_driven == torque_drive
    clean = scenario.run(variant, **overrides, **{"simulation.rtol": 1e-8})
    assert clean.complete, clean.message
    monkeypatch.setenv("COSIM_TEST_FAULT", fault)
    run = scenario.run(variant, **overrides, **{"simulation.rtol": 1e-8})
    assert not run.complete and run.message.startswith("energy balance residual"), run.message


@pytest.mark.parametrize("n", [3, 4, 5, 8, 101, 256])
def test_the_books_simpson_is_scipys(n):
    """results.energy.simpson (written out to keep scipy.integrate off a mechanism run's start-up) gives
    scipy.integrate.simpson's value on irregular samples, odd and even counts, to round-off."""
    from scipy.integrate import simpson as scipy_simpson

    from cosim.results.energy import simpson
    rng = np.random.default_rng(n)
    t = np.cumsum(rng.uniform(0.1, 1.0, n))
    y = np.sin(t) + rng.normal(0.0, 0.1, n)
    assert simpson(t, y) == pytest.approx(float(scipy_simpson(y, x=t)), rel=1e-13, abs=1e-14)
