"""Joint friction in the scalar kernel (issue 34, item 11): its float forms hold the vectorised model's
numbers, its fixed point solves the vectorised model's equation, a friction run finishes in a bounded number
of right-hand sides, and a run that cannot go on ends incomplete saying why."""

import textwrap
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

import cosim
from conftest import random_mechanism
from cosim.errors import ScenarioError
from cosim.mechanism import Mechanism
from cosim.mechanism.dynamics import FrictionError
from cosim.mechanism.friction import coefficient_function, friction_coefficient
from cosim.mechanism.kernel import ScalarKernel
from cosim.mechanism.kinematics import kinematics
from cosim.mechanism.multi_slider import MultiKernel, MultiSlider
from cosim.mechanism.parameters import JointFriction

ROOT = Path(__file__).resolve().parents[2]
TABLE_2_1 = """\
  crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
  rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
  slider: {mass: 1 kg}"""
# Table 3.4's joint friction of the Scotch-yoke: A and B on the 10 mm pin radius, B's slot and E sliding
YOKE_FRICTION = "{static: 0.5, dynamic: 0.25, pin_radius: 10 mm, joints: {B: {radius: 10 mm}, C: {static: 0, dynamic: 0}}}"


def rough_mechanisms():
    """Random mechanisms of every kind with a float form, with friction in every joint that takes it."""
    rng = np.random.default_rng(34)
    for kind in ("slider-crank", "scotch-yoke", "offset-slider-crank"):
        for scale in (1.0, 0.2):
            p = random_mechanism(rng, "scotch-yoke" if kind == "scotch-yoke" else "slider-crank", friction=True)
            if kind == "offset-slider-crank":
                p = replace(p, kind=kind, geometry={"offset": -0.006}, rod=replace(p.rod, length=p.rod.length + 0.02))
            if kind == "scotch-yoke":  # the slot's pin turns too; the guide C at most halfway to D (nearer
                # D the guides' forces grow as l2 / (l2 - r2) and mu = 0.3 self-locks them, tested below)
                p = replace(p, friction={**p.friction, "B": replace(p.friction["B"], radius=0.008)},
                            rod=replace(p.rod, com=min(p.rod.com, 0.5 * p.rod.length)))
            yield replace(p, friction={j: replace(f, static=f.static * scale, dynamic=f.dynamic * scale)
                                       for j, f in p.friction.items()})


def configurations(n: int = 40):
    rng = np.random.default_rng(7)
    angles = np.concatenate([rng.uniform(-20, 20, n), np.arange(8) * np.pi / 4])
    size = angles.size
    return angles, rng.uniform(-80, 80, size), rng.uniform(-30, 30, size), rng.uniform(-500, 500, size)


def test_the_float_coefficient_is_the_vectorised_one_to_the_last_bit():
    joint = JointFriction(0.5, 0.25, stiction_velocity=1e-4, transition_velocity=1.5e-4)
    v = np.concatenate([np.linspace(-3e-4, 3e-4, 20001), [0.0, -0.0, 1e-4, -1e-4, 1.5e-4, -1.5e-4, 7.0, -7.0]])
    mu = coefficient_function(joint)
    np.testing.assert_array_equal([mu(float(x)) for x in v], friction_coefficient(v, joint))


@pytest.mark.parametrize("p", list(rough_mechanisms()), ids=lambda p: f"{p.kind}-{p.friction['A'].static:g}")
def test_a_pass_is_the_vectorised_solve_in_floats(p):
    """One pass of the float form (joint-force magnitudes at an acceleration under given friction magnitudes)
    against the kind's vectorised `solve` with the same magnitudes: the same forces up to round-off (the float
    form sums the zero-acceleration and per-acceleration parts), and tau0 + coefficients . m + J a is the
    vectorised torque. The yoke's slot friction comes from the F_Bx of the same evaluation in both."""
    kernel, mech = ScalarKernel(p), Mechanism(p)
    names = p.model.friction_magnitudes
    rng = np.random.default_rng(5)
    for angle, speed, torque, force in zip(*configurations(12)):
        acc = float(rng.uniform(-2000, 2000))
        m = tuple(float(x) for x in rng.uniform(0, 300, len(names)))
        inertia, tau0, coefficients, magnitudes = kernel.prepare_friction(float(angle), float(speed), float(force))
        new, friction, _, change, largest = magnitudes(acc, m)
        assert friction == pytest.approx(sum(c * x for c, x in zip(coefficients, new)), rel=1e-14, abs=1e-14)
        assert change == max(abs(a - b) for a, b in zip(new, m)) and largest == max(new)
        k = kinematics(p, np.array([angle]), np.array([speed]), np.array([acc]))
        f = (mech.spring_force(k.slider_position) - p.slider_damping * k.slider_velocity + force)
        given = dict(zip(names, (np.array([x]) for x in m)))  # the yoke's second "B" (the slot) is not read by solve
        given["B"] = np.array([m[names.index("B")]])
        torque_v, joints, _ = p.model.solve(mech, k, f + p.slider_mass * p.gravity_xy[0], given)
        normal = mech.friction_normal_forces(joints)
        expected = [float(normal[n][0]) for n in names]
        if p.kind == "scotch-yoke":
            expected[-1] = abs(float(joints["B"][0, 0]))
        scale = max(expected)
        np.testing.assert_allclose(new, expected, rtol=0, atol=1e-12 * scale)
        held = list(m)
        if p.kind == "scotch-yoke":
            held[-1] = new[-1]  # the slot friction of this pass's F_Bx
        torque_f = tau0 + sum(c * x for c, x in zip(coefficients, held)) + inertia * acc
        lever = p.crank.length + p.rod.length
        assert abs(torque_f - float(torque_v[0])) <= 1e-12 * (abs(float(torque_v[0])) + scale * lever)


@pytest.mark.parametrize("p", list(rough_mechanisms()), ids=lambda p: f"{p.kind}-{p.friction['A'].static:g}")
def test_the_kernel_solves_the_vectorised_model_with_friction(p):
    """The kernel's crank acceleration gives the torque back through the vectorised inverse dynamics to within
    what the fixed points' tolerance (1e-12 of the largest joint force, times a lever) leaves, and never goes
    through numpy."""
    kernel, mech = ScalarKernel(p), Mechanism(p)
    assert kernel.friction is not None and not kernel.vectorised
    angles, speeds, torques, forces = configurations()
    acc = np.array([kernel.crank_acceleration(float(a), float(w), float(t), float(f))
                    for a, w, t, f in zip(angles, speeds, torques, forces)])
    lever, checked = p.crank.length + p.rod.length, 0
    for a, w, t, f, mine in zip(angles, speeds, torques, forces, acc):
        try:  # the inverse dynamics' fixed point at a prescribed acceleration, which can diverge where the
            dyn = mech.inverse_dynamics(np.array([a]), np.array([w]), np.array([mine]), f)  # kernel's converges
        except FrictionError:
            continue
        checked += 1
        largest = max(float(np.hypot(*v[0])) for v in dyn.joints.values())
        assert abs(float(dyn.torque[0]) - t) <= 1e-11 * (abs(t) + largest * lever)
    assert checked >= 0.9 * angles.size
    # the vectorised model's own forward solve (secant steps to 1e-10 of the torque around a fixed point at each
    # acceleration) one configuration at a time: the same acceleration, to the difference of the two tolerances
    # in torque over the slope. Where its fixed point at a fixed trial acceleration diverges (it can where the
    # kernel's, at a fixed torque, converges) it raises; the kernel's answer was checked above.
    solved = 0
    for a, w, t, f, mine, j in zip(angles[:16], speeds, torques, forces, acc, mech.generalized_inertia(angles)):
        try:
            theirs = float(mech.crank_acceleration(np.array([a]), np.array([w]), np.array([t]), f)[0])
        except FrictionError:
            continue
        solved += 1
        step = 1e-6 * max(1.0, abs(mine))
        slope = float(np.diff(mech.inverse_dynamics(np.full(2, a), np.full(2, w), np.array([mine - step, mine + step]),
                                                    f).torque)[0]) / (2 * step)
        assert slope > 0.1 * j
        assert abs(theirs - mine) <= 1.1e-10 * max(1.0, abs(t)) / slope
    assert solved >= 8


def test_a_machine_with_friction_units_solves_its_vectorised_model(tmp_path):
    system = cosim.load(multi(tmp_path, "scotch-yoke", YOKE_FRICTION)).system()
    p = system.mechanism
    kernel, model = MultiKernel(p), MultiSlider(p)
    assert kernel.friction and not kernel.vectorised
    rng = np.random.default_rng(11)
    for _ in range(20):
        angle, speed, torque = rng.uniform(0, 7), rng.uniform(-40, 40), rng.uniform(-5, 5)
        forces = [float(x) for x in rng.uniform(-50, 50, len(p.units))]
        acc = kernel.crank_acceleration(angle, speed, torque, forces)
        dyn = model.inverse_dynamics(np.array([angle]), speed, acc, dict(zip(p.unit_names, forces)))
        largest = max(float(np.max(np.hypot(*f.T))) for d in dyn.units.values() for f in d.joints.values())
        assert abs(float(dyn.torque[0]) - torque) <= 1e-11 * (abs(torque) + largest * 0.2)


def test_friction_that_locks_the_guide_is_an_error_naming_the_joint(tmp_path):
    """mu = 5 at the slider guide D: the fixed point is not reached; the kernel says so naming D, and a run ends
    incomplete (status -1) with the time it reached and its samples."""
    path = tmp_path / "lock.yaml"
    path.write_text("name: lock\nmechanism:\n  type: slider-crank\n" + TABLE_2_1 + "\n" + textwrap.dedent("""\
        friction: {static: 5, dynamic: 5, joints: {A: {static: 0, dynamic: 0}, B: {static: 0, dynamic: 0},
                   C: {static: 0, dynamic: 0}}}
        drive: {type: torque, stall_torque: 2 N*m, initial_speed: 25 rad/s}
        simulation: {duration: 0.5 s}
        """))
    loaded = cosim.load(path)
    with pytest.raises(FrictionError, match="joint D .*static 5.*lock"):
        ScalarKernel(loaded.system().mechanism).crank_acceleration(0.255556, 28.4143, 2.0, 0.0)
    run = loaded.run()
    assert run.status == -1
    assert "after t = " in run.message and "joint D" in run.message and "lock" in run.message
    assert 0 < run.series["time"][-1] < 0.5


def test_a_yoke_whose_guides_self_lock_is_an_error_not_one_of_its_solutions():
    """A Scotch-yoke whose guide C sits at 0.78 of the way to D: its guide forces are amplified about 4.5x, and
    mu = 0.3 makes the friction loop at a given motion grow by 1.27 a pass: the joint forces are not determined
    by the motion (the vectorised inverse dynamics finds a second solution, with the torque -24.7 N m where the
    kernel's fixed point has 22.6 N m). The kernel says friction lock rather than return either."""
    rng = np.random.default_rng(34)  # the first yoke `rough_mechanisms` draws, with its guide where it fell
    random_mechanism(rng, "slider-crank", friction=True), random_mechanism(rng, "slider-crank", friction=True)
    p = random_mechanism(rng, "scotch-yoke", friction=True)
    p = replace(p, friction={**p.friction, "B": replace(p.friction["B"], radius=0.008)})
    assert 0.7 < p.rod.com / p.rod.length < 0.9
    angle, speed, torque, force = -10.991712400376326, 55.544039418539086, 22.573128486556257, 396.54052371600085
    with pytest.raises(FrictionError, match="friction lock at crank angle .*joint C.*self-locks"):
        ScalarKernel(p).crank_acceleration(angle, speed, torque, force)


YOKE_DC = """\
name: yoke-dc-friction
mechanism:
  type: scotch-yoke
{table}
spring: {{stiffness: 1817.98 N/m, preload: auto}}
friction: {friction}
load: {{type: profile, shape: constant, amplitude: 20 N}}
fmus:
  motor: {{path: {fmu}}}
connections:
  - [mechanism.crank_speed, motor.w]
  - [motor.tau, mechanism.crank_torque]
drive: {{type: torque, initial_speed: 25 rad/s}}
simulation: {{duration: {duration}, output_step: 0.5 ms, rtol: 1e-9{extra}}}
"""

MULTI = """\
name: four-units
mechanism:
  type: multi-slider
  layout:
    type: in-line
    count: 4
    pitch: 60 mm
    unit:
      type: {kind}
      crank:  {{length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}}
      rod:    {{length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}}
      slider: {{mass: 1 kg}}
      spring: {{stiffness: 1250 N/m, preload: auto}}
      friction: {friction}
      load: {{type: profile, shape: constant, amplitude: 20 N}}
drive: {{type: torque, stall_torque: 4 N*m, no_load_speed: 40 rad/s, initial_speed: 25 rad/s}}
simulation: {{duration: {duration}, output_step: 1 ms}}
"""

def yoke_dc(folder: Path, duration: str, extra: str = "", friction: str = YOKE_FRICTION) -> Path:
    path = folder / f"yoke-{len(list(folder.glob('*.yaml')))}.yaml"  # one file per text: runs are cached by path
    path.write_text(YOKE_DC.format(table=TABLE_2_1, friction=friction, fmu=ROOT / "fmus/DCShuntMotor.fmu",
                                   duration=duration, extra=extra))
    return path


def multi(folder: Path, kind: str, friction: str, duration: str = "0.05 s") -> Path:
    path = folder / f"{kind}.yaml"
    path.write_text(MULTI.format(kind=kind, friction=friction, duration=duration))
    return path


def test_the_yoke_with_pin_friction_on_the_dc_motor_finishes_in_bounded_work(tmp_path):
    """The issue's case (Table 3.4's friction, a slider load, the DC motor FMU from 25 rad/s) over 0.1 s: it
    completes in the float kernel, its right-hand sides per step as without friction (about 2), and its steps
    bounded (stick-slip at the slot's and the slider's reversals costs steps: about 4.5x the frictionless)."""
    run = cosim.load(yoke_dc(tmp_path, "0.1 s")).run()
    smooth = cosim.load(yoke_dc(tmp_path, "0.1 s", friction="null")).run()
    assert run.status == 0 and smooth.status == 0
    solver, frictionless = run.info["solver"], smooth.info["solver"]
    assert solver["rhs_calls"] <= 2.5 * solver["steps"]
    assert solver["steps"] <= 8 * frictionless["steps"]
    assert solver["rhs_calls"] < 3000
    # the friction costs work: the drive's torque is larger than the frictionless one's
    assert np.mean(run.series["torque"]) > np.mean(smooth.series["torque"]) + 0.1


def test_four_units_with_friction_finish_in_bounded_work(tmp_path):
    for kind, friction in (("slider-crank", "{static: 0.5, dynamic: 0.25, pin_radius: 10 mm}"),
                           ("scotch-yoke", YOKE_FRICTION)):
        run = cosim.load(multi(tmp_path, kind, friction)).run()
        assert run.status == 0, run.message
        assert run.info["solver"]["rhs_calls"] < 400


def test_a_run_over_its_step_budget_ends_incomplete_saying_why(tmp_path):
    run = cosim.load(yoke_dc(tmp_path, "0.3 s", extra=", max_steps: 300")).run()
    assert run.status == -1
    assert "simulation.max_steps (300)" in run.message and "t = " in run.message
    assert "friction in joints A, B, E" in run.message  # C's coefficients are 0
    assert run.info["solver"]["steps"] == 300
    assert 0.005 < run.series["time"][-1] < 0.3  # the samples so far are kept


def test_the_step_budget_is_checked_at_load(tmp_path):
    with pytest.raises(ScenarioError, match="max_steps"):
        cosim.load(yoke_dc(tmp_path, "0.1 s", extra=", max_steps: 0"))


def test_a_locking_unit_of_a_machine_is_named(tmp_path):
    lock = "{static: 5, dynamic: 5, joints: {A: {static: 0, dynamic: 0}, B: {static: 0, dynamic: 0}, C: {static: 0, dynamic: 0}}}"
    run = cosim.load(multi(tmp_path, "slider-crank", lock, duration="0.2 s")).run()
    assert run.status == -1
    assert "after t = " in run.message and "unit c" in run.message and "lock" in run.message
    assert "joint D" in run.message and "static 5" in run.message
