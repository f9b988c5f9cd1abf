"""Co-simulation master: Section 3.9 with the DC-motor FMU, ME vs CS, the monolithic reference, faults."""

import json
import textwrap

import numpy as np
import pytest

import cosim
from conftest import MECHANISM_YAML, ROOT, SCENARIOS, patched_fmu, read_timeseries, run_cli

BASE = textwrap.dedent("""\
    name: coupled-check
    mechanism:
      type: slider-crank
      crank:  {{length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}}
      rod:    {{length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}}
      slider: {{mass: 1 kg}}
    spring: {{stiffness: 1817.98 N/m, preload: auto}}
    fmus:
      motor: {{path: {fmu}{extra}}}
    connections:
    {connections}
    drive: {{type: torque, initial_speed: 0 rad/s}}
    simulation: {{duration: {duration}, output_step: 0.5 ms, rtol: 1e-9}}
    """)
CONNECT = "  - [mechanism.crank_speed, motor.w]\n  - [motor.tau, mechanism.crank_torque]"


def scenario(tmp_path, fmu=None, extra="", connections=CONNECT, duration="0.6 s", name="s.yaml"):
    path = tmp_path / name
    path.write_text(BASE.format(fmu=fmu or ROOT / "fmus/DCShuntMotor.fmu", extra=extra, connections=connections,
                                duration=duration))
    return path


def run(tmp_path, path, out="out"):
    proc = run_cli("run", str(path), "--out", str(tmp_path / out), "-q")
    summary = json.loads((tmp_path / out / "summary.json").read_text()) if (tmp_path / out / "summary.json").exists() else None
    return proc, summary


@pytest.mark.parametrize("mech, variant", [(m, v) for m in ("slider-crank", "scotch-yoke")
                                           for v in ("conventional", "resonance")])
def test_section_3_9_with_the_dc_motor_fmu(run_scenario, mech, variant):
    """The same as the independent monolithic model (the motor's torque line in Python, no FMU) to
    1e-3 rad/s and 0.5 % in RMS torque (Fig. 3.24's values: the scenario's published section)."""
    from test_published import check_verdicts
    if variant == "conventional":  # the published values of Fig. 3.24/3.25, once per scenario
        check_verdicts({"slider-crank": "chapter3/section-3.9-dc-motor-slider-crank.yaml",
                        "scotch-yoke": "chapter3/section-3.9-dc-motor-scotch-yoke.yaml"}[mech])
    coupled = run_scenario(f"chapter3/section-3.9-dc-motor-{mech}.yaml")["variants"][variant]
    mono = run_scenario(f"chapter3/section-3.9-linear-motor-{mech}.yaml")["variants"][variant]["metrics"]
    m = coupled["metrics"]
    assert m["speed_min"] == pytest.approx(mono["speed_min"], abs=1e-3)
    assert m["speed_max"] == pytest.approx(mono["speed_max"], abs=1e-3)
    assert m["torque_rms"] == pytest.approx(mono["torque_rms"], rel=5e-3, abs=1e-3)
    assert m["electrical_power_mean"] > 0 and coupled["fmus"]["motor"]["interface"] == "model-exchange"


def test_section_3_9_scotch_yoke_resonance_torque_is_a_motor_loss_not_a_contradiction(run_scenario):
    """Fig. 3.25's 0.09 N m for the lossless Scotch-yoke at resonance (which needs none, Eq. 3.9) and its 1.61 N m
    conventional RMS are both what a constant motor loss torque of 0.09 N m gives on cosim's runs (a zero-mean
    torque plus a constant c has RMS sqrt(rms^2 + c^2)), and the speed it costs stays inside Fig. 3.24's
    allowance: the published values do not contradict each other."""
    from cosim.scenario import load_scenario
    published = load_scenario(SCENARIOS / "chapter3/section-3.9-dc-motor-scotch-yoke.yaml").variants[0].spec.published
    loss = published["resonance"]["torque_rms"].value
    for variant in ("conventional", "resonance"):
        m = run_scenario("chapter3/section-3.9-dc-motor-scotch-yoke.yaml")["variants"][variant]["metrics"]
        assert abs(m["work_per_cycle"]) < 1e-3 * m["torque_rms"] * 2 * np.pi + 1e-9  # lossless: a zero-mean torque
        p = published[variant]["torque_rms"]
        assert np.hypot(m["torque_rms"], loss) == pytest.approx(p.value, abs=p.rounding)
    # the loss slows the motor by loss / (its torque line's slope), well inside Fig. 3.24's speed allowance
    line = load_scenario(SCENARIOS / "chapter3/section-3.9-linear-motor-scotch-yoke.yaml").variants[0].spec.drive
    speed = published["resonance"]["speed_min"]
    assert loss * line.no_load_speed / line.stall_torque < 0.5 * (speed.rounding + speed.tolerance * speed.value)


def test_co_simulation_fmu_agrees_with_model_exchange(tmp_path, cs_motor_fmu):
    me, me_summary = run(tmp_path, scenario(tmp_path), "me")
    cs, cs_summary = run(tmp_path, scenario(tmp_path, cs_motor_fmu, ", step: 0.1 ms", name="cs.yaml"), "cs")
    assert me.returncode == 0, me.stderr
    assert cs.returncode == 0, cs.stderr
    a, b = me_summary["variants"]["base"]["metrics"], cs_summary["variants"]["base"]["metrics"]
    assert cs_summary["variants"]["base"]["fmus"]["motor"]["interface"] == "co-simulation"
    assert b["speed_min"] == pytest.approx(a["speed_min"], abs=2e-3)
    assert b["speed_max"] == pytest.approx(a["speed_max"], abs=2e-3)
    assert b["torque_rms"] == pytest.approx(a["torque_rms"], rel=0.01)
    s_me, s_cs = read_timeseries(tmp_path / "me")["base"], read_timeseries(tmp_path / "cs")["base"]
    late = s_me["time"] > 0.3
    np.testing.assert_allclose(s_cs["crank_speed"][late], s_me["crank_speed"][late], atol=5e-3)
    np.testing.assert_allclose(s_cs["motor.tau"][late], s_me["motor.tau"][late], atol=0.05)


def test_a_co_simulation_fmu_that_cannot_change_its_step_keeps_it(tmp_path, cs_motor_fmu):
    """canHandleVariableCommunicationStepSize false: every communication step is the FMU's (no halving,
    no step doubling), and a duration that is not a whole number of steps is refused at load."""
    import cosim
    from cosim.errors import ScenarioError
    fixed = patched_fmu(cs_motor_fmu, tmp_path / "FixedStep.fmu", b'canHandleVariableCommunicationStepSize="true"',
                        b'canHandleVariableCommunicationStepSize="false"')
    run = cosim.load(scenario(tmp_path, fixed, ", step: 0.1 ms", name="fixed.yaml")).run()
    assert run.complete, run.message
    assert run.info["communication"]["smallest_step"] == run.info["communication"]["step"] == pytest.approx(1e-4)
    assert run.info["communication"]["halvings"] == 0
    with pytest.raises(ScenarioError, match=r"fmus.motor.step: the FMU cannot change its communication step.*"
                                            r"must be a whole number of its steps \(0.00035 s\)"):
        cosim.load(scenario(tmp_path, fixed, ", step: 0.35 ms", name="odd.yaml"))


def test_fmu_parameters_take_units(tmp_path):
    """E_s = 24 V halves the no-load speed (Eq. 3.21/3.22); the converted value reaches the FMU."""
    # 1.2 s: the last revolution after the start, whose 0.5 ms transient the output step cannot resolve
    # (the energy books of a first revolution from rest do not balance at that output step)
    proc, summary = run(tmp_path, scenario(tmp_path, extra=", parameters: {E_s: 24 V}", duration="1.2 s"))
    assert proc.returncode == 0, proc.stderr
    m = summary["variants"]["base"]["metrics"]
    k_phi = 100 * 8 * 0.025 / (2 * np.pi * 2)
    assert m["speed_mean"] == pytest.approx(24 / k_phi, rel=2e-3)


BAD = [
    ("unknown variable", {"connections": "  - [mechanism.crank_speed, motor.w]\n  - [motor.torque, mechanism.crank_torque]"},
     "connections[1]: 'motor.torque': FMU 'motor' has no variable 'torque'"),
    ("unit mismatch", {"connections": "  - [mechanism.slider_position, motor.w]\n  - [motor.tau, mechanism.crank_torque]"},
     "connections[0]: unit mismatch, mechanism.slider_position is in 'm' but motor.w expects 'rad/s'"),
    ("causality mismatch", {"connections": "  - [mechanism.crank_speed, motor.tau]\n  - [motor.tau, mechanism.crank_torque]"},
     "causality mismatch, 'tau' is an output of FMU 'motor'"),
    ("unknown mechanism signal", {"connections": "  - [mechanism.speed, motor.w]\n  - [motor.tau, mechanism.crank_torque]"},
     "the mechanism has no source signal 'speed'"),
    ("parameter unit", {"extra": ", parameters: {R_a: 0.2 m}"}, "fmus.motor.parameters.R_a: unit mismatch"),
    ("unknown parameter", {"extra": ", parameters: {R_b: 0.2}"}, "fmus.motor.parameters.R_b: "),
    ("missing FMU", {"fmu": "nowhere/None.fmu"}, "fmus.motor.path: FMU file not found"),
]


@pytest.mark.parametrize("label, change, message", BAD, ids=[b[0] for b in BAD])
def test_bad_couplings_are_input_errors(tmp_path, label, change, message):
    proc, _ = run(tmp_path, scenario(tmp_path, **change))
    assert proc.returncode == 2, proc.stderr
    assert message in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()


def test_fmu_that_fails_to_load(tmp_path):
    broken = tmp_path / "Broken.fmu"
    broken.write_bytes(b"not a zip file")
    proc, _ = run(tmp_path, scenario(tmp_path, fmu=broken))
    assert proc.returncode == 2 and "fmus.motor.path: FMU 'motor': cannot read" in proc.stderr


def test_fmu_that_fails_to_initialise_is_named(tmp_path, cs_motor_fmu):
    proc, summary = run(tmp_path, scenario(tmp_path, cs_motor_fmu, ", parameters: {R_a: 0}"))
    assert proc.returncode == 1
    assert "FMU 'motor': initialisation failed" in proc.stderr and "Traceback" not in proc.stderr
    assert summary is None


def test_diverging_run_keeps_the_partial_time_series_marked_incomplete(tmp_path):
    """A negative armature resistance makes the drive unstable: the solver diverges, the error names the
    state, the samples up to the failure are written, and summary.json says incomplete."""
    proc, summary = run(tmp_path, scenario(tmp_path, extra=", parameters: {R_a: -0.2}", duration="2 s"))
    assert proc.returncode == 1
    assert "stopped at t =" in proc.stderr and "Traceback" not in proc.stderr
    assert summary["status"] == "incomplete"
    variant = summary["variants"]["base"]
    assert variant["status"] == "incomplete" and variant["error"]
    series = read_timeseries(tmp_path / "out")["base"]
    assert 0 < series["time"][-1] < 2.0
    assert series["time"][-1] == pytest.approx(variant["reached_time"])


def test_compressor_stage_coupled_at_constant_speed_with_coolprop_air(tmp_path):
    """The compressor-stage FMU on the slider-crank (prescribed speed): CoolProp sets R and gamma, the
    piston force enters the inverse dynamics, and the cycle's work equals the gas work -integral F dx."""
    text = textwrap.dedent(f"""\
        name: compressor-smoke
        mechanism:
          type: slider-crank
          crank:  {{length: 50 mm, mass: 0.85 kg, inertia: 772.66 kg*mm^2, com: 0 mm}}
          rod:    {{length: 168 mm, mass: 0.15 kg, inertia: 451.95 kg*mm^2, com: 84 mm}}
          slider: {{mass: 1.5 kg}}
        fmus:
          cylinder: {{path: {ROOT / 'fmus/CompressorStage.fmu'}, parameters: {{V_dead: 62 cm^3, x_top: 218 mm}}, gas: coolprop}}
        connections:
          - [mechanism.slider_position, cylinder.x]
          - [mechanism.slider_velocity, cylinder.v]
          - [cylinder.F_piston, mechanism.slider_force]
        drive: {{type: constant-speed, speed: 50 rad/s}}
        simulation: {{duration: 0.5 s, output_step: 0.1 ms, rtol: 1e-8}}
        """)
    path = tmp_path / "c.yaml"
    path.write_text(text)
    proc, summary = run(tmp_path, path)
    assert proc.returncode == 0, proc.stderr
    v = summary["variants"]["base"]
    gas = v["gas"]["cylinder"]
    assert gas["R"] == pytest.approx(287.05, rel=1e-3) and gas["gamma"] == pytest.approx(1.402, rel=1e-3)
    assert gas["cp_a2"] > 0 and gas["T_ref"] == pytest.approx(293.15)  # cp(T) from CoolProp: it rises with T
    m = v["metrics"]
    assert m["cylinder_pressure_max"] > 1.5e5 and m["piston_force_peak"] > 100  # the tank is still filling
    s = read_timeseries(tmp_path / "out")["base"]
    np.testing.assert_allclose(s["external_force"], s["cylinder.F_piston"], rtol=1e-12)
    last = (s["time"] >= v["window"]["start_time"] - 1e-12) & (s["time"] <= v["window"]["end_time"] + 1e-12)
    gas_work = -np.trapezoid(s["external_force"][last] * s["slider_velocity"][last], s["time"][last])
    assert m["work_per_cycle"] == pytest.approx(gas_work, rel=1e-3)


def test_unstable_co_simulation_is_never_reported_complete(tmp_path, cs_motor_fmu):
    """The CS DC motor held over a 0.5 ms communication step against the crank's inertia is an explicit
    scheme beyond its stability limit (its torque-speed slope is stiff): the coupled speed oscillates. The
    coupling defect (CS output against the extrapolation the continuous part used) drives the step control,
    and whatever it does, a run whose last revolution still carries a defect above the tolerance is
    incomplete (exit 1) with the reason, never 'complete' with wrong numbers. At 0.1 ms it converges."""
    bad, summary = run(tmp_path, scenario(tmp_path, cs_motor_fmu, ", step: 0.5 ms", name="bad.yaml"), "bad")
    assert bad.returncode == 1 and "not converged" in bad.stderr and "fmus.<name>.step" in bad.stderr
    assert summary["status"] == "incomplete"
    good, summary = run(tmp_path, scenario(tmp_path, cs_motor_fmu, ", step: 0.1 ms", name="good.yaml"), "good")
    assert good.returncode == 0, good.stderr
    assert summary["variants"]["base"]["communication"]["largest_coupling_defect"] > 0


def test_bouncing_ball_state_events_in_a_run_coupled_to_the_mechanism(tmp_path, bouncing_ball_fmu):
    """A Model Exchange FMU with a state event (FMI 2.0, hand-written C, tests/data/bouncing_ball_me),
    run beside a turning crank: its event indicator h is watched after every step, each zero crossing is
    located on the solver's dense output, the FMU goes through Event Mode, and the solve restarts from
    its new states. Bounce times against t1 = sqrt(2 h0 / g), t(k+1) = t(k) + 2 e^k t1 (1e-4 s asked;
    the location is to the solver's time resolution); the ball never falls through the floor. The same
    FMU through fmpy's simulate_fmu bounces at the same times."""
    import math

    from fmpy import simulate_fmu

    import cosim
    path = tmp_path / "bb.yaml"
    path.write_text(BASE.format(fmu=bouncing_ball_fmu, extra=", parameters: {h0: 2 m}", connections="  []",
                                duration="3 s").replace("drive: {type: torque, initial_speed: 0 rad/s}",
                                                        "drive: {type: constant-speed, speed: 25 rad/s}"))
    run = cosim.load(path).run()
    assert run.complete and run.metrics["speed_mean"] == pytest.approx(25.0)
    events = run.info["events"]["motor"]
    t1 = math.sqrt(2 * 2.0 / 9.81)
    analytic = [t1]
    for k in range(1, 4):
        analytic.append(analytic[-1] + 2 * 0.7 ** k * t1)
    np.testing.assert_allclose(events["state_changes"][:4], analytic, atol=1e-4)
    assert run.series["motor.h"].min() > -1e-6 and run.series["motor.bounces"][-1] >= 4
    reference = simulate_fmu(str(bouncing_ball_fmu), stop_time=3.0, fmi_type="ModelExchange", start_values={"h0": 2.0},
                             output=["bounces"])
    first = [reference["time"][np.argmax(reference["bounces"] >= k)] for k in range(1, 5)]
    np.testing.assert_allclose(first, analytic, atol=2e-3)  # fmpy reports them on its output grid


def test_time_events_step_the_counter_and_its_terminate_request_ends_the_run(tmp_path, counter_fmu):
    """A Model Exchange FMU without states whose Integer count steps at every whole second (nextEventTime)
    and which asks to terminate at the third: the solver is bounded by each time event, the FMU goes
    through Event Mode there, and the run ends at t = 3 s, complete, saying why; the Integer output is
    recorded as numbers; the validator finds nothing, and fmpy's simulate_fmu steps and stops the same."""
    from fmpy import simulate_fmu
    from fmpy.validation import validate_fmu

    import cosim
    assert validate_fmu(str(counter_fmu)) == []
    path = tmp_path / "counter.yaml"
    path.write_text(BASE.format(fmu=counter_fmu, extra="", connections="  []", duration="10 s")
                    .replace("drive: {type: torque, initial_speed: 0 rad/s}",
                             "drive: {type: torque, stall_torque: 0.5 N*m, no_load_speed: 30 rad/s}"))
    run = cosim.load(path).run()
    assert run.complete and "asked to terminate at t = 3 s" in run.message
    assert run.info["events"]["motor"]["times"] == pytest.approx([1.0, 2.0, 3.0], abs=1e-9)
    t, count = run.series["time"], run.series["motor.count"]
    assert t[-1] == pytest.approx(3.0)
    for k in (1, 2):
        assert np.all(count[(t > k + 1e-3) & (t < k + 1 - 1e-3)] == k)
    reference = simulate_fmu(str(counter_fmu), stop_time=10.0, output=["count"])
    assert reference["time"][-1] == pytest.approx(3.0)  # fmpy stops there too (its last row is before the event)
    steps = [reference["time"][np.argmax(reference["count"] >= k)] for k in (1, 2)]
    np.testing.assert_allclose(steps, [1.0, 2.0], atol=1e-9)
    np.testing.assert_array_equal(np.interp([0.5, 1.5, 2.5], t, count), [0, 1, 2])


@pytest.mark.parametrize("fault, message", [(1, "died of SIGSEGV"), (2, "no progress for 2 s")])
def test_a_crashing_or_hanging_fmu_in_process_isolation(tmp_path, bouncing_ball_fmu, fault, message):
    """With simulation.isolation: process a segmentation fault inside an FMU call, or a call that never
    returns (simulation.fmu_timeout), is a failed, incomplete run: one clear line naming the FMU, exit 1,
    the samples up to the fault kept, and the folder the FMU was extracted to removed. Without isolation
    the same FMU runs normally when it does not misbehave (fault 0), with the same results."""
    import glob
    # a name of its own, so that other tests running in parallel do not extract folders of the same name
    before = set(glob.glob(f"/tmp/cosim-faulty{fault}-*"))
    extra = f", parameters: {{fault: {fault}, fault_time: 0.3 s}}"
    text = BASE.format(fmu=bouncing_ball_fmu, extra=extra, connections="  []", duration="1 s").replace(
        "drive: {type: torque, initial_speed: 0 rad/s}", "drive: {type: constant-speed, speed: 25 rad/s}").replace(
        "rtol: 1e-9}", "rtol: 1e-9, isolation: process, fmu_timeout: 2 s}").replace("  motor: {", f"  faulty{fault}: {{")
    path = tmp_path / "faulty.yaml"
    path.write_text(text)
    proc, summary = run(tmp_path, path)
    assert proc.returncode == 1 and message in proc.stderr and f"faulty{fault}" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert summary["status"] == "incomplete" and 0.0 < summary["variants"]["base"]["reached_time"] < 0.31
    assert set(glob.glob(f"/tmp/cosim-faulty{fault}-*")) <= before
    good = tmp_path / "good.yaml"
    good.write_text(text.replace(f"fault: {fault}", "fault: 0"))
    proc, isolated = run(tmp_path, good, "good")
    assert proc.returncode == 0, proc.stderr
    direct = tmp_path / "direct.yaml"
    direct.write_text(good.read_text().replace(", isolation: process, fmu_timeout: 2 s", ""))
    proc, plain = run(tmp_path, direct, "direct")
    assert plain["variants"]["base"]["metrics"] == isolated["variants"]["base"]["metrics"]


def test_the_coupled_system_keeps_to_thirty_attributes(tmp_path):
    """CPython shares an object's attribute key table only up to 30 keys; beyond, every attribute read of
    the right-hand side is slower (measured: 2-3 % of the compressor's right-hand side)."""
    from cosim.engine.coupled import CoupledSystem
    path = tmp_path / "m.yaml"
    path.write_text("name: m\n" + MECHANISM_YAML + textwrap.dedent(f"""\
        fmus:
          motor: {{path: {ROOT / "fmus/DCShuntMotor.fmu"}}}
        connections:
          - [mechanism.crank_speed, motor.w]
          - [motor.tau, mechanism.crank_torque]
        drive: {{type: torque}}
        simulation: {{duration: 0.1 s}}
        """))
    with CoupledSystem(cosim.load(path).system()) as coupled:
        assert len(vars(coupled)) <= 30, sorted(vars(coupled))


#: the Table 2.1 slider-crank of conftest, braces doubled for str.format
MECHANISM = MECHANISM_YAML.replace("{", "{{").replace("}", "}}")
ROUTED = "name: routed\n" + MECHANISM + textwrap.dedent("""\
    fmus:
      motor: {{path: {fmu}, step: 0.5 ms, parameters: {{L_a: 2 mH}}}}
    connections:
      - [mechanism.crank_speed, motor.w]
    drive: {{type: ramp, acceleration: 100 rad/s^2, initial_speed: 5 rad/s, final_speed: 35 rad/s}}
    simulation: {{duration: 0.3 s, output_step: 0.5 ms}}
    """)


def _on_the_master(monkeypatch, setup):
    """The run as the error-controlled master's general loop makes it (the fixed-step route turned off)."""
    import cosim.engine.run as engine_run
    with monkeypatch.context() as m:
        m.setattr(engine_run, "_uncontrolled", lambda coupled: False)
        return setup.run()


def test_step_doubling_on_the_fixed_step_route_is_the_master_step_for_step(tmp_path, cs_motor_fmu, monkeypatch):
    """A prescribed drive feeding a CS FMU that can get and set its state (nothing to control but its
    step doubling) runs in the fixed-step loop with the same doubling check: the same FMU outputs as the
    general master's loop (to 1e-12: the two clocks' times can differ by round-off), and the same
    step-control summary."""
    import cosim
    path = tmp_path / "routed.yaml"
    path.write_text(ROUTED.format(fmu=cs_motor_fmu))
    setup = cosim.load(path)
    routed, general = setup.run(), _on_the_master(monkeypatch, setup)
    assert routed.complete and general.complete
    assert "passed its step-doubling check" in routed.info["communication"]["note"]
    for key in ("motor.tau", "motor.I_a", "motor.P_el"):
        # the same FMU calls with the same inputs; only the two loops' clocks (integer nanoseconds against an
        # accumulated sum) can differ, by round-off, in the ramp's speed: compared far below the solver's tolerance
        np.testing.assert_allclose(routed.series[key], general.series[key], rtol=1e-12, atol=1e-12)
    for key in ("step", "smallest_step", "halvings", "tolerance"):
        assert routed.info["communication"][key] == general.info["communication"][key]
    assert np.ptp(routed.series["motor.I_a"]) > 1.0  # the inductance's current follows the ramp: a real check


def test_a_step_its_doubling_would_halve_sends_the_run_back_to_the_master(tmp_path, cs_motor_fmu, monkeypatch):
    """Where the doubling check fails once (made to, at t = 0.1 s), the fixed-step route gives the run to the
    general master, which halves that step: the result is the master's own, with its halving."""
    import cosim
    from cosim.engine.coupled import CoupledSystem
    real = CoupledSystem.cs_doubled_step

    def failing_once(self, b, t, h, saved):
        difference, values = real(self, b, t, h, saved)
        return (1.0 if abs(t - 0.1) < 1e-9 and h > 4e-4 else difference), values

    monkeypatch.setattr(CoupledSystem, "cs_doubled_step", failing_once)
    path = tmp_path / "routed.yaml"
    path.write_text(ROUTED.format(fmu=cs_motor_fmu))
    setup = cosim.load(path)
    routed, general = setup.run(), _on_the_master(monkeypatch, setup)
    assert routed.complete and general.complete
    step = routed.info["communication"]["step"]
    assert routed.info["communication"]["smallest_step"] == general.info["communication"]["smallest_step"] < step
    assert "doubling check" not in routed.info["communication"].get("note", "")
    np.testing.assert_allclose(routed.series["motor.I_a"], general.series["motor.I_a"], rtol=1e-12, atol=1e-12)
