"""Multi-slider machines (Section 3.10): checked against one unit, analytic balance results and an
independent Lagrange formulation on the shaft angle with its own kinematics."""

from __future__ import annotations

import math
import textwrap
from pathlib import Path

import numpy as np
import pytest
import yaml

import cosim
from cosim.assemble import build_variant
from cosim.errors import ScenarioError

ROOT = Path(__file__).resolve().parents[2]

SC = {"type": "slider-crank", "crank": {"length": "50 mm", "mass": "1 kg", "inertia": "1 kg*mm^2", "com": "25 mm"},
      "rod": {"length": "150 mm", "mass": "1 kg", "inertia": "1 kg*mm^2", "com": "75 mm"}, "slider": {"mass": "1 kg"}}
SY = {"type": "scotch-yoke", "crank": {"length": "40 mm", "mass": "0.8 kg", "inertia": "2 kg*mm^2", "com": "15 mm"},
      "rod": {"length": "120 mm", "mass": "0.7 kg", "inertia": "3 kg*mm^2", "com": "50 mm"}, "slider": {"mass": "1.3 kg"}}


def machine(mechanism: dict, drive: dict | None = None, **extra) -> cosim.assemble.System:
    tree = {"name": "m", "mechanism": {"type": "multi-slider", **mechanism},
            "drive": drive or {"type": "constant-speed", "speed": "25 rad/s"}, **extra}
    system, _, problems = build_variant("m", tree, ROOT)
    assert system is not None, problems
    return system


def single(unit: dict, drive: dict | None = None, **extra):
    unit = dict(unit)
    spring = unit.pop("spring", None)
    tree = {"name": "s", "mechanism": unit, "drive": drive or {"type": "constant-speed", "speed": "25 rad/s"},
            **({"spring": spring} if spring else {}), **extra}
    system, _, problems = build_variant("s", tree, ROOT)
    assert system is not None, problems
    return system


def run(system):
    from cosim.engine.run import run_system
    return run_system(system, progress=False)


# ---------------------------------------------------------------------------- one unit, N units

@pytest.mark.parametrize("count", [1, 2, 3, 4])
def test_n_identical_units_on_one_throw_are_n_times_one_unit(count):
    unit = {**SC, "spring": {"stiffness": "1250 N/m", "preload": "auto"}}
    units = {f"u{i}": dict(unit) for i in range(count)}
    many = run(machine({"units": units, "gravity": [0, "-9.81 m/s^2", 0]}))
    one = run(single({**unit, "gravity": [0, "-9.81 m/s^2", 0]}))
    for key in ("torque", "power", "kinetic_energy", "potential_energy"):
        np.testing.assert_allclose(many.series[key], count * one.series[key], rtol=1e-12, atol=1e-12 * np.max(
            np.abs(one.series[key])) * count)
    for j in ("A", "B", "C", "D"):
        np.testing.assert_allclose(many.series[f"u0.joint_{j}_x"], one.series[f"joint_{j}_x"], rtol=0, atol=1e-12)
    for name in ("torque_rms", "torque_peak", "work_positive_per_cycle"):
        assert many.metrics[name] == pytest.approx(count * one.metrics[name], rel=1e-12)
    assert many.metrics["main_bearing_peak"] == pytest.approx(count * one.metrics["joint_A_peak"], rel=1e-12)


# ---------------------------------------------------------------------------- balance, analytically

def test_an_opposed_pair_cancels_the_shaking_force_and_leaves_its_rocking_couple():
    """A boxer pair (banks 0/180 deg, throws 0/180 deg): each body of one unit mirrors the other's through
    the crank axis, so the inertia forces cancel in every order; the pair's offset along the crank axis
    leaves a rocking couple of the offset times one unit's shaking force."""
    r = run(machine({"layout": {"type": "opposed", "count": 2, "pitch": "40 mm", "unit": SC}}))
    one = run(single(SC))
    # one unit's inertia force -sum m a (its joint-A force without spring, load or gravity, minus the guide's)
    unit_force = np.hypot(one.series["joint_A_x"], one.series["joint_A_y"] + one.series["joint_D_y"])
    assert r.metrics["shaking_force_peak"] < 1e-12 * float(np.max(unit_force))
    assert r.metrics["shaking_force_h1"] < 1e-12 * float(np.max(unit_force))
    rocking = np.hypot(r.series["rocking_moment_x"], r.series["rocking_moment_y"])
    np.testing.assert_allclose(rocking, 0.040 * unit_force, rtol=1e-9, atol=1e-12)
    # and the primary force of one unit is the textbook m_rec r w^2 (reciprocating share of the rod: r2/l2)
    lone = run(machine({"units": {"c1": SC}}))
    m_rec, m_rot = 1 + 1 * 75 / 150, 1 * 25 / 50 + 1 * (1 - 75 / 150)
    assert lone.metrics["shaking_force_x_h1"] == pytest.approx((m_rec + m_rot) * 0.05 * 25 ** 2, rel=1e-9)
    assert lone.metrics["shaking_force_y_h1"] == pytest.approx(m_rot * 0.05 * 25 ** 2, rel=1e-9)


@pytest.mark.parametrize("counterweight, expected", [("rotating", "m_rec"), ("all", 0.0)])
def test_a_90_deg_v_twin_has_a_rotating_primary_force_of_constant_magnitude(counterweight, expected):
    """Two slider-cranks on one crank pin, banks 90 deg apart: their primary forces add to m_rec r w^2 of
    constant magnitude turning with the crank (textbook); a counterweight of the rotating masses leaves
    exactly that, one of the reciprocating mass as well cancels it."""
    m_rec, m_rot, r, w = 1 + 75 / 150, 25 / 50 + (1 - 75 / 150), 0.05, 25.0
    mass = 2 * m_rot if counterweight == "rotating" else 2 * m_rot + m_rec
    run_ = run(machine({"layout": {"type": "V", "angle": "90 deg", "bank": "90 deg", "unit": SC},
                        "crankshaft": {"counterweight": {"mass": f"{mass} kg", "radius": "50 mm"}}}))
    target = m_rec * r * w ** 2 if expected == "m_rec" else 0.0
    assert run_.metrics["shaking_force_h1"] == pytest.approx(target, abs=1e-9 * m_rec * r * w ** 2)
    # constant magnitude: the 1st-order force has no backward-turning part, so its x and y amplitudes match
    assert run_.metrics["shaking_force_x_h1"] == pytest.approx(target, abs=1e-9 * m_rec * r * w ** 2)
    assert run_.metrics["shaking_force_y_h1"] == pytest.approx(target, abs=1e-9 * m_rec * r * w ** 2)


@pytest.mark.parametrize("count", [3, 5])
def test_a_radial_machine_has_a_forward_primary_and_no_second_order_beyond_three(count):
    """N units round one crank pin, banks 360/N deg apart: their primary forces add to
    (N/2 m_rec + N m_rot) r w^2 turning with the crank, and the 2nd-order ones, each c2 cos 2a along its
    axis, cancel unless N = 3 (sum of exp(3i bank) = N only then)."""
    m_rec, m_rot, r, w = 1 + 75 / 150, 25 / 50 + (1 - 75 / 150), 0.05, 25.0
    radial = run(machine({"layout": {"type": "radial", "count": count, "unit": SC}}))
    primary = (count / 2 * m_rec + count * m_rot) * r * w ** 2
    assert radial.metrics["shaking_force_h1"] == pytest.approx(primary, rel=1e-9)
    assert radial.metrics["shaking_force_x_h1"] == pytest.approx(primary, rel=1e-9)  # constant magnitude
    one = run(machine({"units": {"c1": SC}}))
    if count == 3:
        assert radial.metrics["shaking_force_h2"] == pytest.approx(1.5 * one.metrics["shaking_force_h2"], rel=1e-9)
    else:
        assert radial.metrics["shaking_force_h2"] < 1e-9 * one.metrics["shaking_force_h2"]


def test_a_lanchester_pair_of_balance_shafts_cancels_the_second_order_force_of_an_in_line_twin():
    """Two in-line slider-cranks on one throw shake at 2nd order along their axis; two shafts at +-2x crank
    speed whose unbalance is sized to that force cancel it (and add nothing at 1st order)."""
    base = {"units": {"a": SC, "b": {**SC, "position": "50 mm"}}}
    bare = run(machine(base))
    h2 = bare.metrics["shaking_force_h2"]
    assert bare.metrics["shaking_force_y_h2"] < 1e-9 * h2
    each = h2 / 2 / (0.02 * (2 * 25.0) ** 2)  # each shaft's mass at 20 mm, turning at 50 rad/s
    shafts = {"a": {"mass": f"{each!r} kg", "radius": "20 mm", "ratio": 2, "angle": "180 deg"},
              "b": {"mass": f"{each!r} kg", "radius": "20 mm", "ratio": -2, "angle": "180 deg"}}
    balanced = run(machine({**base, "balance_shafts": shafts}))
    assert balanced.metrics["shaking_force_h2"] < 1e-9 * h2
    assert balanced.metrics["shaking_force_h1"] == pytest.approx(bare.metrics["shaking_force_h1"], rel=1e-12)


# ---------------------------------------------------------------------------- an independent formulation

def _body_positions(kind: str, p, a: float):
    """Independent closed-form positions in a unit's frame: crank COM, rod/yoke COM and angle, slider x."""
    l1, l2, r1, r2 = p.crank.length, p.rod.length, p.crank.com, p.rod.com
    crank = np.array([r1 * math.cos(a), r1 * math.sin(a)])
    pin = np.array([l1 * math.cos(a), l1 * math.sin(a)])
    if kind == "slider-crank":
        x = l1 * math.cos(a) + math.sqrt(l2 ** 2 - (l1 * math.sin(a)) ** 2)
        rod = pin + r2 / l2 * (np.array([x, 0.0]) - pin)
        phi = math.atan2(-pin[1], x - pin[0])
    else:
        x = l1 * math.cos(a) + l2
        rod, phi = np.array([l1 * math.cos(a) + r2, 0.0]), 0.0
    return crank, rod, phi, x


def _lagrange_torque(system, theta: float, w: float, e: float, h: float = 1e-4) -> tuple[float, np.ndarray]:
    """Input torque by Lagrange on the shaft angle, tau = J e + J' w^2 / 2 + dV/dtheta - Q, with J, V and
    the slider loads from the closed-form positions above (finite differences of order 4 in theta), and
    the shaking force -d2/dt2 sum m r_G in the machine frame. Nothing of cosim's kinematics is used."""
    mp = system.mechanism
    g = np.asarray(mp.gravity[:2])

    def rotate(v, b):
        c, s = math.cos(b), math.sin(b)
        return np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])

    def points(t: float):
        """Every mass point (machine frame) and body angle at shaft angle t, with the slider positions."""
        out, angles, sliders = [], [], []
        for u in mp.units:
            p = u.params
            crank, rod, phi, x = _body_positions(p.kind, p, t + u.throw - u.bank)
            out += [(p.crank.mass, rotate(crank, u.bank)), (p.rod.mass, rotate(rod, u.bank)),
                    (p.slider_mass, rotate(np.array([x, 0.0]), u.bank))]
            angles += [(p.crank.inertia, t + u.throw - u.bank), (p.rod.inertia, phi)]
            sliders.append(x)
        for r in mp.rotating:
            psi = r.ratio * t + r.angle
            out.append((r.mass, r.radius * np.array([math.cos(psi), math.sin(psi)])))
            angles.append((r.inertia, r.ratio * t))
        angles.append((mp.shaft_inertia, t))
        return out, angles, sliders

    def potential(t: float) -> float:
        pts, _, sliders = points(t)
        v = -sum(m * float(pos @ g) for m, pos in pts)
        for u, x in zip(mp.units, sliders):
            s = u.params.spring
            if s is not None:
                dx = x - u.params.mid_stroke
                v += 0.5 * s.stiffness * (dx - s.free_offset) ** 2 - s.preload * dx
        return v

    def d(f, t, order=1):
        """Central differences of order 4 in h."""
        if order == 1:
            return (-f(t + 2 * h) + 8 * f(t + h) - 8 * f(t - h) + f(t - 2 * h)) / (12 * h)
        return (-f(t + 2 * h) + 16 * f(t + h) - 30 * f(t) + 16 * f(t - h) - f(t - 2 * h)) / (12 * h * h)

    def inertia(t: float) -> float:
        j = 0.0
        for k in range(len(points(t)[0])):
            vel = d(lambda s: points(s)[0][k][1], t)
            j += points(t)[0][k][0] * float(vel @ vel)
        for k in range(len(points(t)[1])):
            j += points(t)[1][k][0] * d(lambda s: points(s)[1][k][1], t) ** 2
        return j

    j, dj = inertia(theta), d(inertia, theta)
    q = 0.0
    for i, u in enumerate(mp.units):
        if u.load is not None:
            x = points(theta)[2][i]
            dx = d(lambda s: points(s)[2][i], theta)
            q += float(np.ravel(u.load(np.array([theta + u.phase]), np.array([x]), np.array([w * dx]),
                                       u.params.mid_stroke, u.params.crank.length))[0]) * dx
    tau = j * e + 0.5 * dj * w * w + d(potential, theta) - q
    shaking = np.zeros(2)
    for k, (m, _) in enumerate(points(theta)[0]):
        vel = d(lambda s: points(s)[0][k][1], theta)
        acc = d(lambda s: points(s)[0][k][1], theta, 2)
        shaking -= m * (acc * w * w + vel * e)
    return tau, shaking


def test_an_independent_lagrange_formulation_of_a_two_unit_machine():
    """A slider-crank and a Scotch-yoke on throws 40 and 200 deg, banks 30 and 250 deg, with gravity, springs
    with preload, a slider load, a counterweight, a balance shaft and shaft inertia, under an accelerating
    shaft: the torque and the shaking force against Lagrange on the shaft angle."""
    system = machine({
        "gravity": ["2 m/s^2", "-9.81 m/s^2", 0],
        "crankshaft": {"inertia": "5 kg*mm^2", "counterweight": {"mass": "0.4 kg", "radius": "30 mm", "angle": "160 deg"}},
        "balance_shafts": {"front": {"mass": "0.3 kg", "radius": "15 mm", "ratio": 2, "angle": "20 deg",
                                     "inertia": "4 kg*mm^2"}},
        "units": {
            "sc": {**SC, "throw": "40 deg", "bank": "30 deg", "position": "10 mm",
                   "spring": {"stiffness": "900 N/m", "preload": "auto", "free_offset": "3 mm"},
                   "load": {"type": "profile", "shape": "linear", "amplitude": "20 N"}},
            "sy": {**SY, "throw": "200 deg", "bank": "250 deg", "position": "70 mm",
                   "spring": {"stiffness": "1500 N/m", "preload": "12 N"}}}},
        drive={"type": "ramp", "acceleration": "7 rad/s^2", "initial_speed": "3 rad/s", "final_speed": "30 rad/s"})
    from cosim.mechanism.multi_slider import MultiSlider
    model = MultiSlider(system.mechanism)
    for theta, w, e in ((0.3, 11.0, 7.0), (2.1, 23.0, -4.0), (4.4, 5.0, 30.0), (5.9, 29.0, 0.0)):
        dyn = model.inverse_dynamics(np.array([theta]), w, e)
        tau, shaking = _lagrange_torque(system, theta, w, e)
        scale = max(1.0, abs(tau))
        assert float(dyn.torque[0]) == pytest.approx(tau, abs=1e-7 * scale)
        np.testing.assert_allclose(dyn.shaking_force[0], shaking, atol=1e-6 * max(1.0, float(np.max(np.abs(shaking)))))


def test_the_energy_balance_closes_per_unit_and_in_total():
    """Input power = d/dt (kinetic + potential) + losses - external power, per unit (its torque share) and
    for the machine, on a ramp with friction, damping and a slider load."""
    unit = {**SC, "spring": {"stiffness": "1250 N/m", "preload": "auto"},
            "friction": {"static": 0.08, "dynamic": 0.05, "pin_radius": "5 mm"},
            "load": {"type": "profile", "shape": "linear", "amplitude": "15 N"}}
    unit["slider"] = {"mass": "1 kg", "damping": "2 N*s/m"}
    r = run(machine({"gravity": [0, "-9.81 m/s^2", 0], "crankshaft": {"inertia": "3 kg*mm^2",
                     "counterweight": {"mass": "0.3 kg", "radius": "20 mm"}},
                     "layout": {"type": "V", "angle": "60 deg", "unit": unit}},
                    drive={"type": "ramp", "acceleration": "5 rad/s^2", "initial_speed": "5 rad/s", "final_speed": "20 rad/s"},
                    simulation={"output_step": "0.2 ms"}))
    s, t = r.series, r.series["time"]
    inner = slice(10, -10)

    def closes(power, energy, loss, external):
        rate = np.gradient(energy, t)
        residual = (power - rate - loss + external)[inner]
        assert float(np.max(np.abs(residual))) < 1e-4 * float(np.max(np.abs(power[inner])))

    external_total = 0.0
    for u in ("c1", "c2"):
        external = s[f"{u}.external_force"] * s[f"{u}.slider_velocity"]
        external_total = external_total + external
        closes(s[f"{u}.torque"] * s["crank_speed"], s[f"{u}.kinetic_energy"] + s[f"{u}.potential_energy"],
               s[f"{u}.power_loss"], external)
    closes(s["power"], s["kinetic_energy"] + s["potential_energy"], s["power_loss"], external_total)


# ---------------------------------------------------------------------------- driven and coupled runs

def test_a_torque_driven_machine_integrates_the_same_equation_as_its_inverse_dynamics():
    """Torque drive: the integrated crank acceleration reproduces the drive's torque through the
    vectorised inverse dynamics (with friction: the secant path of the kernel)."""
    unit = {**SC, "spring": {"stiffness": "1250 N/m", "preload": "auto"}}
    for extra, duration in (({}, "1 s"), ({"friction": {"static": 0.05, "dynamic": 0.04, "pin_radius": "4 mm"}},
                                          "0.04 s")):  # friction: a fixed point per unit and secant step, slow
        system = machine({"layout": {"type": "in-line", "count": 2, "unit": {**unit, **extra}},
                          "crankshaft": {"counterweight": {"mass": "0.5 kg", "radius": "30 mm"}}},
                         drive={"type": "torque", "stall_torque": "2 N*m", "no_load_speed": "30 rad/s",
                                "initial_speed": "10 rad/s"},
                         simulation={"duration": duration, "output_step": "1 ms"})
        r = run(system)
        assert r.status == 0
        drive = np.array([system.drive.torque_at(w) for w in r.series["crank_speed"]])
        np.testing.assert_allclose(r.series["torque"], drive, atol=1e-6 * float(np.max(np.abs(drive))))


def test_a_unit_signal_connects_its_own_fmu(tmp_path):
    """Per-unit connections: each unit's slider force from its own FMU (a constant-force C FMU built here
    would do; the committed CompressorStage is the normal case and is run by the study scenario)."""
    path = ROOT / "scenarios/multi_slider/compressor-two-cylinder.yaml"
    if not path.exists():
        pytest.skip("the two-cylinder compressor scenario is not committed yet")
    loaded = cosim.load(path)
    system = loaded.systems[0]
    assert system.plan is not None
    assert {c.destination.variable for c in system.plan.connections if c.destination.owner == "mechanism"} >= {
        f"{u}.slider_force" for u in system.mechanism.unit_names}


# ---------------------------------------------------------------------------- bad input

BASE = textwrap.dedent("""\
    name: bad
    drive: {type: constant-speed, speed: 25 rad/s}
    """)
UNIT = ("{type: slider-crank, crank: {length: 50 mm, mass: 1 kg}, rod: {length: 150 mm, mass: 1 kg}, "
        "slider: {mass: 1 kg}")


@pytest.mark.parametrize("mechanism, key, words", [
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}}}\n    c1: {UNIT}}}\n", "c1", "duplicate key"),
    (f"mechanism:\n  type: multi-slider\n  layout: {{type: in-line, count: 2, unit: {UNIT}}}}}\n  units:\n    c2: {UNIT}}}\n",
     "mechanism.units.c2", "clash of names"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}}}\n    C1: {UNIT}}}\n", "mechanism.units", "clash of names"),
    (f"mechanism:\n  type: multi-slider\n  layout: {{type: in-line, count: 2, throws: [0 deg, 90 deg, 180 deg], unit: {UNIT}}}}}\n",
     "mechanism.layout.throws", "one throw per unit"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, bank: 400 deg}}\n", "mechanism.units.c1.bank", "360 deg"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, throw: -370 deg}}\n", "mechanism.units.c1.throw", "360 deg"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, throw: 2}}\n", "mechanism.units.c1.throw", "with its unit"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, bank: 400}}\n", "mechanism.units.c1.bank", "with its unit"),
    (f"mechanism:\n  type: multi-slider\n  layout: {{type: V, overrides: {{c5: {{spring: null}}}}, unit: {UNIT}}}}}\n",
     "mechanism.layout.overrides.c5", "makes no unit"),
    ("mechanism:\n  type: multi-slider\n  units: {}\n", "mechanism.units", "at least one unit"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}}}\nspring: {{stiffness: 1 N/m}}\n", "spring", "per unit"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, springs: 3}}\n", "mechanism.units.c1.springs", "unknown key"),
    (f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, friction: {{static: 0.1, dynamic: 0.1, joints: {{E: {{}}}}}}}}\n",
     "mechanism.units.c1.friction.joints.E", "no such joint"),
])
def test_bad_machines_get_one_line_naming_the_key(tmp_path, mechanism, key, words):
    path = tmp_path / "bad.yaml"
    path.write_text(BASE + mechanism)
    with pytest.raises(ScenarioError) as info:
        cosim.load(path)
    text = str(info.value)
    assert len(info.value.problems) == 1, text
    assert key in text and words in text, text


@pytest.mark.parametrize("source, destination, words", [
    ("mechanism.c3.slider_position", "motor.w", "no unit 'c3'"),
    ("motor.tau", "mechanism.c3.slider_force", "no unit 'c3'"),
    ("motor.tau", "mechanism.slider_force", "per unit"),
    ("mechanism.c1.slider_speed", "motor.w", "no source signal 'slider_speed'"),
])
def test_a_connection_to_a_unit_that_does_not_exist_is_named(tmp_path, source, destination, words):
    path = tmp_path / "bad.yaml"
    path.write_text(BASE.replace("drive: {type: constant-speed, speed: 25 rad/s}", "drive: {type: torque}")
                    + f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}}}\n    c2: {UNIT}}}\n"
                    + f"fmus:\n  motor: {{path: {ROOT / 'fmus/DCShuntMotor.fmu'}}}\n"
                    + f"connections:\n  - [{source}, {destination}]\nsimulation: {{duration: 0.1 s}}\n")
    with pytest.raises(ScenarioError) as info:
        cosim.load(path)
    text = str(info.value)
    assert "connections[0]" in text and words in text, text


def test_the_cli_says_it_in_one_line_with_exit_2(tmp_path):
    import subprocess
    import sys
    path = tmp_path / "bad.yaml"
    path.write_text(BASE + f"mechanism:\n  type: multi-slider\n  units:\n    c1: {UNIT}, bank: 361 deg}}\n")
    done = subprocess.run([str(Path(sys.executable).with_name("cosim")), "run", str(path), "--out", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 2, done.stderr
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert len(lines) == 1 and "mechanism.units.c1.bank" in lines[0], done.stderr
    assert not (tmp_path / "out").exists()


# ---------------------------------------------------------------------------- cosim tune

V_TWIN = textwrap.dedent("""\
    name: v-twin
    mechanism:
      type: multi-slider
      crankshaft: {counterweight: {mass: 0.5 kg, radius: 50 mm}}
      layout:
        type: V
        angle: 90 deg
        unit:
          type: slider-crank
          crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}
          rod:    {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}
          slider: {mass: 1 kg}
          spring: {stiffness: 800 N/m}
    drive: {type: constant-speed, speed: 25 rad/s}
    simulation: {samples_per_cycle: 720}
    """)


@pytest.mark.parametrize("vary, bounds, minimise, expected", [
    # the counterweight that cancels the V-twin's primary: the rotating masses of both units and one
    # unit's reciprocating mass (the textbook result above)
    ("mechanism.crankshaft.counterweight.mass", ["0.5 kg", "5 kg"], "shaking_force_h1", 2 * 1.0 + 1.5),
    # its angle: opposite the crank pin
    ("mechanism.crankshaft.counterweight.angle", ["90 deg", "270 deg"], "shaking_force_h1", math.pi),
])
def test_cosim_tune_chooses_a_counterweight(tmp_path, vary, bounds, minimise, expected):
    import subprocess
    import sys
    import json
    path = tmp_path / "v.yaml"
    path.write_text(V_TWIN)
    cli = str(Path(sys.executable).with_name("cosim"))
    done = subprocess.run([cli, "tune", str(path), "--vary", vary, "--bounds", *bounds, "--minimise", minimise,
                           "--out", str(tmp_path / "out")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    result = json.loads(next((tmp_path / "out").rglob("tune.json")).read_text())
    found = next(iter(result["variants"].values())) if "variants" in result else result
    assert found["optimum"] == pytest.approx(expected, rel=1e-4), found


def test_tune_chooses_one_units_spring_and_a_layouts_springs(tmp_path):
    """At 25 rad/s four in-line Scotch-yokes' RMS torque is least at k = (m2 + m3) w^2 = 1250 N/m per unit;
    tuning one unit's spring with the others fixed at 1250 N/m finds the same."""
    from cosim.analysis.sweep import SweepSetup
    from cosim.analysis.tune import tune
    committed = yaml.safe_load((ROOT / "scenarios/multi_slider/fig-3.26-in-line-scotch-yoke.yaml").read_text())
    tree = {"name": "sy", "mechanism": committed["mechanism"], "simulation": {"samples_per_cycle": 720},
            "drive": {"type": "constant-speed", "speed": "25 rad/s"}}
    path = tmp_path / "sy.yaml"
    path.write_text(yaml.safe_dump(tree))
    setup = SweepSetup(path)
    every = tune(setup, "base", "mechanism.layout.unit.spring.stiffness", ("500 N/m", "2500 N/m"))
    assert every["optimum"] == pytest.approx(1250.0, rel=1e-4)
    one = tune(setup, "base", "mechanism.layout.overrides.c2.spring.stiffness", ("500 N/m", "2500 N/m"))
    assert one["optimum"] == pytest.approx(1250.0, rel=1e-4)


def test_keep_trims_the_time_series_not_the_metrics(tmp_path):
    """simulation.keep: timeseries.csv holds those series (and time) only; the metrics are the full run's."""
    from cosim.results.files import summary_dict, write_results
    from cosim.scenario import load_scenario
    text = V_TWIN.replace("simulation: {samples_per_cycle: 720}",
                          "simulation: {samples_per_cycle: 720, keep: [torque, c2.joint_B_x, shaking_force_x]}")
    path = tmp_path / "keep.yaml"
    path.write_text(text)
    loaded = cosim.load(path)
    runs = list(loaded.run_all().values())
    assert "c1.joint_A_peak" in runs[0].metrics and "c1.joint_A_x" in runs[0].series
    write_results(tmp_path / "out", summary_dict(load_scenario(path), runs, 0.0), runs)
    header = (tmp_path / "out" / "timeseries.csv").read_text().splitlines()[0]
    assert header == "variant,time,torque,shaking_force_x,c2.joint_B_x"
    path.write_text(V_TWIN.replace("simulation: {samples_per_cycle: 720}", "simulation: {keep: [c3.torque]}"))
    with pytest.raises(ScenarioError, match=r"simulation.keep\[0\]: 'c3.torque' is no series of this run"):
        cosim.load(path)


def test_the_main_bearing_carries_the_springs_the_frame_does_not_feel():
    """With a spring, one unit's main-bearing force carries the spring's reaction (through the slider, rod
    and crank) while the frame's shaking force is the bodies' inertia alone; an opposed pair cancels both."""
    unit = {**SC, "spring": {"stiffness": "1250 N/m"}}
    r = run(machine({"layout": {"type": "opposed", "count": 2, "unit": unit}}))
    assert r.metrics["shaking_force_h1"] < 1e-9 and r.metrics["main_bearing_h1"] < 1e-9
    single = run(machine({"units": {"c1": unit}}))
    # one unit: the bearing takes the inertia and the spring's force, the frame's shaking force the inertia alone
    assert single.metrics["main_bearing_h1"] != pytest.approx(single.metrics["shaking_force_h1"], rel=1e-3)
    assert single.metrics["main_bearing_x_h1"] > 0


def test_commands_for_one_slider_refuse_a_machine_in_one_line(tmp_path):
    import subprocess
    import sys
    path = tmp_path / "v.yaml"
    path.write_text(V_TWIN)
    cli = str(Path(sys.executable).with_name("cosim"))
    done = subprocess.run([cli, "force-spline", str(path), "--out", str(tmp_path / "fs")], capture_output=True,
                          text=True, timeout=60)
    assert done.returncode == 2 and "multi-slider" in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "fs").exists()
