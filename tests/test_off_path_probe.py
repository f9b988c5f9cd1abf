"""Off-path probes of `cosim design`, multi-slider machines and the output-folder lock (issue 34): a new
user's step off the committed paths. Each case asserts its class: one clean line with exit 2 naming the
file and the key, or the right number against an independent hand computation (never a wrong number
reported as complete, never a traceback, a hang or a lost file)."""

import errno
import json
import math
import textwrap

import numpy as np
import pytest

from conftest import MECHANISM_YAML, run_cli

DESIGN = "name: probe\n" + MECHANISM_YAML + textwrap.dedent("""\
    spring: {stiffness: 1250 N/m, preload: auto}
    drive: {type: constant-speed, speed: 25 rad/s}
    simulation: {cycles: 2, samples_per_cycle: 360}
    variants:
      conventional: {spring: null}
      resonance: {}
    design:
      variant: resonance
      tolerances: {samples: 2}
      window: {speed: "20:30:5 rad/s", stiffness: "1000:1500:250 N/m"}
    """)

UNIT = "{type: slider-crank, crank: {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}, " \
       "rod: {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 75 mm}, slider: {mass: 1 kg}"
MULTI = textwrap.dedent(f"""\
    name: probe-multi
    mechanism:
      type: multi-slider
      units:
        c1: {UNIT}}}
        c2: {UNIT}, throw: 180 deg}}
    drive: {{type: constant-speed, speed: 25 rad/s}}
    simulation: {{cycles: 2, samples_per_cycle: 720}}
    """)
LAYOUT = textwrap.dedent(f"""\
    name: probe-layout
    mechanism:
      type: multi-slider
      layout: {{type: V, angle: ANGLE, count: 2, unit: {UNIT}}}}}
    drive: {{type: constant-speed, speed: 25 rad/s}}
    simulation: {{cycles: 2, samples_per_cycle: 720}}
    """)


def one_line(proc, code: int, *fragments: str) -> str:
    err = proc.stderr.strip()
    assert proc.returncode == code, (proc.returncode, err)
    assert "Traceback" not in err and "internal error" not in err, err
    assert len(err.splitlines()) == 1, err
    for fragment in fragments:
        assert fragment in err, err
    return err


def scenario(tmp_path, text: str, name: str = "s.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


# ---------------------------------------------------------------- cosim design: bad inputs, exit 2
DESIGN_CASES = [
    # (case, edit of the design scenario, key named in the one line)
    ("grid of 60 levels is 216000 runs", ("tolerances: {samples: 2}", "tolerances: {samples: 60}"),
     "design.tolerances.samples"),
    ("negative lhs seed", ("tolerances: {samples: 2}", "tolerances: {samples: 5, method: lhs, seed: -3}"),
     "design.tolerances.seed"),
    ("speed span of 100 %", ("tolerances: {samples: 2}", "tolerances: {samples: 3, speed: 100 %}"),
     "design.tolerances.speed"),
    ("mass span of 150 %", ("tolerances: {samples: 2}", "tolerances: {samples: 3, mass: 150 %}"),
     "design.tolerances.mass"),
    ("electrical objective without a motor", ("  variant: resonance\n", "  variant: resonance\n  minimise: electrical_power_mean\n"),
     "design.minimise"),
    ("missing spline file", ("drive: {type: constant", "load: {type: spline, file: nope.csv}\ndrive: {type: constant"),
     "load.file"),
    ("no reciprocating mass", ("slider: {mass: 1 kg}", "slider: {mass: 0 kg}"), "reciprocating mass"),
    ("published design quantity without its body's section",
     ("  resonance: {}\n", "  resonance: {}\npublished:\n  resonance:\n"
                         "    crank_strain_energy_peak: {value: 0.001, computed_by: design}\n"),
     "published.resonance.crank_strain_energy_peak"),
]


@pytest.mark.parametrize("case, edit, key", DESIGN_CASES, ids=[c[0] for c in DESIGN_CASES])
def test_design_bad_input_is_one_line_exit_2_before_any_run(tmp_path, case, edit, key):
    text = DESIGN
    if case == "no reciprocating mass":
        text = text.replace("rod:    {length: 150 mm, mass: 1 kg", "rod:    {length: 150 mm, mass: 0 kg")
    assert edit[0] in text
    path = scenario(tmp_path, text.replace(edit[0], edit[1]))
    proc = run_cli("design", str(path), "--out", str(tmp_path / "out"), "-q")
    one_line(proc, 2, str(path), key)
    assert not (tmp_path / "out" / "design.json").exists()


def test_design_verdict_judges_an_objective_outside_the_compared_metrics(tmp_path):
    """minimise: rod_force_ptp (the prototype's sensor) was judged against a missing row: 'not worth it ...
    raises it by 0.0%' while the spring lowers it. The verdict's reduction is now 1 - resonance / conventional
    of the objective itself, from the two runs the record holds."""
    path = scenario(tmp_path, DESIGN.replace("  variant: resonance\n", "  variant: resonance\n  minimise: rod_force_ptp\n"))
    proc = run_cli("design", str(path), "--out", str(tmp_path / "out"), "-q")
    assert proc.returncode == 0, proc.stderr
    record = json.loads((tmp_path / "out" / "design.json").read_text())
    row = record["steps"]["verify"]["rod_force_ptp"]
    assert row["resonance"] == pytest.approx(record["steps"]["stiffness"]["objective_value"], rel=1e-12)
    assert row["reduction"] == pytest.approx(1 - row["resonance"] / row["conventional"], rel=1e-12)
    assert record["verdict"]["worth_it"] and row["reduction"] > 0.5
    assert "lowers rod_force_ptp" in record["verdict"]["summary"]


def test_design_of_a_scotch_yoke_is_eq_2_3_exactly(tmp_path):
    """The yoke translates, so the machine is a pure harmonic oscillator: the torque-RMS optimum is exactly
    Eq. 2.3, k = (m2 + m3 + springs' moving mass) w^2, and the spring cancels the inertia torque."""
    path = scenario(tmp_path, DESIGN.replace("type: slider-crank", "type: scotch-yoke"))
    proc = run_cli("design", str(path), "--out", str(tmp_path / "out"), "-q")
    assert proc.returncode == 0, proc.stderr
    s = json.loads((tmp_path / "out" / "design.json").read_text())["steps"]
    m = 2.0 + s["stiffness"]["moving_mass_of_springs"]
    assert s["stiffness"]["optimum"] == pytest.approx(m * 25.0 ** 2, rel=1e-5)
    assert s["verify"]["torque_rms"]["reduction"] > 0.999


def test_design_optimum_of_a_short_crank_is_the_hand_computed_rate(tmp_path):
    """With r << l the slider-crank's J(theta) = r^2 [(m2 + m3) sin^2 + (m2 (1 - c/l)^2 + I2 / l^2) cos^2]
    (the rod's centre of mass also moves sideways), so the inertia torque r^2 w^2 sin cos [...] is cancelled by
    k = w^2 (m2 + m3 - m2 (1 - c/l)^2 - I2 / l^2) = 1093.72 N/m for Table 2.1's bodies at 25 rad/s, not Eq. 2.3's
    1250 N/m: the design's search finds the exact one."""
    text = DESIGN.replace("crank:  {length: 50 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 25 mm}",
                          "crank:  {length: 0.01 mm, mass: 1 kg, inertia: 1 kg*mm^2, com: 0 mm}")
    path = scenario(tmp_path, text.replace("tolerances: {samples: 2}",
                                           "stiffness_bounds: [600 N/m, 1600 N/m]\n  tolerances: {samples: 2}"))
    proc = run_cli("design", str(path), "--out", str(tmp_path / "out"), "-q")
    assert proc.returncode == 0, proc.stderr
    s = json.loads((tmp_path / "out" / "design.json").read_text())["steps"]
    m2, m3, c, l, I2 = 1.0 + 0.0, 1.0 + s["stiffness"]["moving_mass_of_springs"], 0.075, 0.15, 1e-6
    expected = 25.0 ** 2 * (m2 + m3 - m2 * (1 - c / l) ** 2 - I2 / l ** 2)
    assert s["stiffness"]["optimum"] == pytest.approx(expected, rel=1e-3)


# ---------------------------------------------------------------- multi-slider machines
def test_a_bare_v_angle_is_refused_not_read_as_radians(tmp_path):
    """`angle: 90` of a V layout was taken as 90 rad (banks at -+58.3 deg after folding): a wrong machine run
    as complete. A layout's angle now says its unit, as every placement angle."""
    path = scenario(tmp_path, LAYOUT.replace("ANGLE", "90"))
    one_line(run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q"), 2, str(path), "mechanism.layout.angle",
             "with its unit")
    path = scenario(tmp_path, LAYOUT.replace("ANGLE", "720 deg"))
    one_line(run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q"), 2, "mechanism.layout.angle", "360 deg")


def test_a_90_degree_v_twin_has_a_rotating_primary_force_of_m_r_w2(tmp_path):
    """A 90 deg V twin on one pin (sliders of 1 kg only: massless rods, crank mass on the axis) has a first-order
    shaking force of constant magnitude m r w^2 = 1 x 0.05 x 25^2 = 31.25 N in both axes; a counterweight of
    m r at 180 deg cancels it."""
    unit = UNIT.replace("com: 25 mm}", "com: 0 mm}").replace("rod: {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2",
                                                             "rod: {length: 150 mm, mass: 0 kg, inertia: 0 kg*mm^2")
    text = LAYOUT.replace(UNIT, unit).replace("ANGLE", "90 deg")
    from cosim import load
    m = load(str(scenario(tmp_path, text))).run().metrics
    assert m["shaking_force_x_h1"] == pytest.approx(31.25, rel=1e-9)
    assert m["shaking_force_y_h1"] == pytest.approx(31.25, rel=1e-9)
    balanced = text.replace("  layout:", "  crankshaft: {counterweight: {mass: 1 kg, radius: 50 mm, angle: 180 deg}}\n  layout:")
    assert load(str(scenario(tmp_path, balanced, "b.yaml"))).run().metrics["shaking_force_h1"] < 1e-9


def test_a_variant_removes_a_unit_with_null(tmp_path):
    """`null` removes a key (docs/scenarios.md, variants): `{mechanism: {units: {c2: null}}}` was refused with
    'expected a mapping, got None'; it now leaves a one-unit machine, which equals the single mechanism."""
    text = MULTI + "variants:\n  both: {}\n  one: {mechanism: {units: {c2: null}}}\n"
    from cosim import load
    machine = load(str(scenario(tmp_path, text)))
    one = machine.run("one")
    single = load(str(scenario(tmp_path, "name: single\n" + MECHANISM_YAML +
                               "drive: {type: constant-speed, speed: 25 rad/s}\n"
                               "simulation: {cycles: 2, samples_per_cycle: 720}\n", "single.yaml"))).run()
    assert one.metrics["torque_rms"] == pytest.approx(single.metrics["torque_rms"], rel=1e-12)
    assert "c2.torque" not in one.series
    # the in-line pair (throws 0/180 deg) cancels the first order; removing c2 brings it back
    assert machine.run("both").metrics["shaking_force_h1"] < 1e-9 < one.metrics["shaking_force_h1"]
    path = scenario(tmp_path, MULTI + "variants:\n  none: {mechanism: {units: null}}\n", "none.yaml")
    one_line(run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q"), 2, "variants.none.mechanism.units",
             "at least one unit")


def test_two_in_line_units_keep_only_the_exact_second_order(tmp_path):
    """Throws 0/180 deg, sliders of 1 kg only: the first order cancels and the second-order amplitude equals the
    Fourier coefficient of -m3 (x''(theta) + x''(theta + pi)) from the exact slider position (independent of
    cosim's kinematics)."""
    unit = UNIT.replace("com: 25 mm}", "com: 0 mm}").replace("rod: {length: 150 mm, mass: 1 kg, inertia: 1 kg*mm^2",
                                                             "rod: {length: 150 mm, mass: 0 kg, inertia: 0 kg*mm^2")
    from cosim import load
    m = load(str(scenario(tmp_path, MULTI.replace(UNIT, unit)))).run().metrics
    r, l, w = 0.05, 0.15, 25.0
    th = np.linspace(0, 2 * np.pi, 4001)[:-1]
    x = lambda q: r * np.cos(q) + np.sqrt(l * l - (r * np.sin(q)) ** 2)  # noqa: E731
    h = 1e-4
    acc = lambda q: (x(q + h) - 2 * x(q) + x(q - h)) / h ** 2 * w * w  # noqa: E731
    force = -(acc(th) + acc(th + np.pi))
    assert m["shaking_force_h1"] < 1e-9
    assert m["shaking_force_h2"] == pytest.approx(2 * abs(np.mean(force * np.exp(-2j * th))), rel=1e-6)


# ---------------------------------------------------------------- the output folder's lock
def test_a_file_system_without_locks_is_refused_in_one_line(tmp_path, monkeypatch):
    """flock failing with ENOLCK (an NFS mount without a lock daemon) ended with 'No locks available; ...',
    exit 1, naming no folder. It is refused before any run: exit 2, the folder named, what to do said."""
    import fcntl

    def no_locks(fd, op):
        raise OSError(errno.ENOLCK, "No locks available")

    monkeypatch.setattr(fcntl, "flock", no_locks)
    path = scenario(tmp_path, DESIGN)
    out = tmp_path / "out"
    one_line(run_cli("run", str(path), "--out", str(out), "-q"), 2, str(out), "cannot lock", "local disk")
    assert not (out / "summary.json").exists()


@pytest.mark.parametrize("planted", ["symlink", "directory"])
def test_a_planted_lock_path_is_refused_never_followed(tmp_path, planted):
    victim = tmp_path / "victim"
    victim.write_text("keep")
    lock = tmp_path / ".out.cosim-lock"
    if planted == "symlink":
        lock.symlink_to(victim)
    else:
        lock.mkdir()
    path = scenario(tmp_path, DESIGN)
    one_line(run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q"), 2, str(lock))
    assert victim.read_text() == "keep"


def test_a_writable_folder_in_a_read_only_parent_is_locked_inside(tmp_path, monkeypatch):
    """`--out .` in a home folder whose parent is read-only was refused as 'not writable' (the lock lives
    beside the folder). The lock is then kept inside the folder (.cosim-lock), and still excludes a second
    writer."""
    import os

    import cosim.results.files as files
    out = tmp_path / "ro" / "out"
    out.mkdir(parents=True)
    real_open = os.open

    def read_only_parent(path, flags, mode=0o777, **kw):
        if str(path) == str(tmp_path / "ro" / ".out.cosim-lock"):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real_open(path, flags, mode, **kw)

    monkeypatch.setattr(files.os, "open", read_only_parent)
    with files.exclusive(out):
        assert (out / ".cosim-lock").read_text() == str(os.getpid())
        with pytest.raises(files.InputError, match="another cosim"):  # a second open file: flock excludes it
            with files.exclusive(out):
                pass
    path = scenario(tmp_path, DESIGN)
    proc = run_cli("run", str(path), "--out", str(out), "-q")
    assert proc.returncode == 0, proc.stderr
    assert sorted(p.name for p in out.iterdir()) == [".cosim-lock", "summary.json", "timeseries.csv"]


def test_a_sweep_and_a_tune_of_a_layout_angle_name_their_values(tmp_path):
    """`cosim sweep --param mechanism.layout.angle=60:120:30 deg` wrote sweep.csv with the angle column
    empty (the layout's own keys stay as written in the spec) and then died in the plot ('internal error:
    IndexError'); `cosim tune --vary mechanism.layout.angle` could not read its bounds. Each row now holds
    its angle in SI, and the tune finds the 90 deg V twin, whose primary force is the smallest rotating
    vector (independent of the angle's sign of cos)."""
    import csv
    path = scenario(tmp_path, LAYOUT.replace("ANGLE", "90 deg"))
    out = tmp_path / "sweep"
    proc = run_cli("sweep", str(path), "--param", "mechanism.layout.angle=60:120:30 deg", "--out", str(out), "-q")
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [float(r["mechanism.layout.angle"]) for r in rows] == pytest.approx([math.pi / 3, math.pi / 2, 2 * math.pi / 3])
    h1 = [float(r["shaking_force_h1"]) for r in rows]
    assert h1[1] < h1[0] == pytest.approx(h1[2], rel=1e-9)
    proc = run_cli("tune", str(path), "--vary", "mechanism.layout.angle", "--bounds", "30 deg", "150 deg",
                   "--minimise", "shaking_force_h1")
    assert proc.returncode == 0, proc.stderr
    assert "mechanism.layout.angle optimum 90 deg" in proc.stdout  # in the unit the user wrote (--bounds in deg)


def test_design_of_a_vertical_machine_has_the_eq_2_61_preload(tmp_path):
    """Gravity along the slider axis: the 'auto' preload is Eq. 2.61, F_p = -(m2 + m3 + springs' moving mass) g_x,
    and every tuning point runs with it (a sweep point's 'auto' must stay 'auto', not be read as a force)."""
    text = DESIGN.replace("  slider: {mass: 1 kg}\n", "  slider: {mass: 1 kg}\n  gravity: [-9.81, 0, 0]\n")
    path = scenario(tmp_path, text)
    proc = run_cli("design", str(path), "--out", str(tmp_path / "out"), "-q")
    assert proc.returncode == 0, proc.stderr
    s = json.loads((tmp_path / "out" / "design.json").read_text())["steps"]
    assert s["preload"]["preload"] == pytest.approx((2.0 + s["stiffness"]["moving_mass_of_springs"]) * 9.81, rel=1e-12)
    assert s["tolerances"]["failed_points"] == 0 and s["window"]["failed_points"] == 0


def test_a_sweep_of_a_layout_count_names_its_rows(tmp_path):
    """`--param mechanism.layout.count=1:3:1` died in the plot with an internal error (the column was empty).
    In-line units with adjacent throws 180 deg apart: an odd count keeps one unit's first order (78.125 N for
    Table 2.1's bodies at 25 rad/s: (m3 + m2) r w^2 + m1 c1 w^2), an even count cancels it."""
    import csv
    text = LAYOUT.replace("type: V, angle: ANGLE", "type: in-line")
    out = tmp_path / "sweep"
    proc = run_cli("sweep", str(scenario(tmp_path, text)), "--param", "mechanism.layout.count=1:3:1", "--out", str(out), "-q")
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [float(r["mechanism.layout.count"]) for r in rows] == [1.0, 2.0, 3.0]
    h1 = [float(r["shaking_force_h1"]) for r in rows]
    first = (1.0 + 1.0) * 0.05 * 25 ** 2 + 1.0 * 0.025 * 25 ** 2
    assert h1[0] == pytest.approx(first, rel=1e-9) and h1[2] == pytest.approx(first, rel=1e-9) and h1[1] < 1e-9


def test_a_sweep_over_layout_kinds_is_refused_in_one_line(tmp_path):
    """`--param mechanism.layout.type=in-line,opposed` ran every point and then died in the plot with an
    internal error (no number to plot against): refused before any run, exit 2, the option named."""
    path = scenario(tmp_path, LAYOUT.replace("type: V, angle: ANGLE", "type: in-line"))
    proc = run_cli("sweep", str(path), "--param", "mechanism.layout.type=in-line,opposed", "--out", str(tmp_path / "o"), "-q")
    one_line(proc, 2, str(path), "mechanism.layout.type", "expected numbers")
    assert not (tmp_path / "o" / "sweep.csv").exists()


def test_a_tune_into_a_folder_another_cosim_writes_is_refused(tmp_path):
    """`cosim tune --out DIR` wrote tune.json into a folder another cosim held (it took no lock); it now
    holds the folder's lock as run, sweep and design do, and is refused in one line while another holds it."""
    from cosim.results.files import exclusive
    path = scenario(tmp_path, DESIGN)
    out = tmp_path / "out"
    with exclusive(out):
        proc = run_cli("tune", str(path), "--vary", "spring.stiffness", "--bounds", "1000N/m", "1500N/m",
                       "--variant", "resonance", "--out", str(out))
    one_line(proc, 2, str(out), "another cosim")
    assert not (out / "tune.json").exists()


def test_another_users_lock_file_is_never_bypassed_by_a_second_lock(tmp_path, monkeypatch):
    """A lock file beside the folder that exists but cannot be opened (another user's, mode 0600) is refused in
    one line naming it; the lock inside the folder is only for a parent where no lock file can be made, so two
    users never hold two different locks on one folder."""
    import os

    import cosim.results.files as files
    out = tmp_path / "out"
    out.mkdir()
    lock = tmp_path / ".out.cosim-lock"
    lock.write_text("4242")
    real_open = os.open

    def not_ours(path, flags, mode=0o777, **kw):
        if str(path) == str(lock):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real_open(path, flags, mode, **kw)

    monkeypatch.setattr(files.os, "open", not_ours)
    proc = run_cli("run", str(scenario(tmp_path, DESIGN)), "--out", str(out), "-q")
    one_line(proc, 2, str(lock), "Permission denied")
    assert list(out.iterdir()) == []
