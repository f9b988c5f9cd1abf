"""A key or option that cannot act is an error (issue 34, item 4): one line naming the file and the
key, exit 2, before any work. A scenario's `system:` component named like a unit of its multi-slider
machine; `simulation.order` without the fixed-step master; every other key that acts only under a
condition (docs/scenarios.md, "Keys that act only under a condition"); and `cosim run PACKAGE.ssp
--master ...` on a package cosim export-ssp wrote, which now runs its scenario with the fixed-step
master in that order (it ran the error-controlled one without a word), or says why it cannot."""

import json
import textwrap

import pytest

from conftest import MECHANISM_YAML, ROOT, run_cli, run_cli_process
from cosim.errors import ScenarioError
from cosim.scenario.loader import load_scenario
from test_fixed_step_isolation import SCENARIO as FAULTY, faulty_fmu  # noqa: F401
from test_hostile_inputs import GOOD, MOTOR, check_one_line
from test_ssp import LOOP_SCENARIO, component, connector, gain_fmu, integrator_fmu, package, ssd  # noqa: F401

PRESCRIBED = "name: keys\n" + MECHANISM_YAML + "drive: {type: constant-speed, speed: 25 rad/s}\n"
DESIGN = str(ROOT / "scenarios/design/table-3.1-slider-crank.yaml")

# (case, scenario text, the key the one line names, words of its reason)
CASES = [
    ("order without fixed-step (the issue's)",
     MOTOR.replace("output_step: 1 ms}", "output_step: 1 ms, order: gauss-seidel}"), "simulation.order",
     "fixed-step master only"),
    ("order of a prescribed run", PRESCRIBED + "simulation: {order: jacobi}\n", "simulation.order", "fixed-step"),
    ("a master for a prescribed run", PRESCRIBED + "simulation: {master: fixed-step}\n", "simulation.master",
     "inverse dynamics"),
    ("rtol of a prescribed run", PRESCRIBED + "simulation: {rtol: 1e-9}\n", "simulation.rtol", "no integrator"),
    ("method of a prescribed run", PRESCRIBED + "simulation: {method: Radau}\n", "simulation.method", "no integrator"),
    ("isolation without FMUs", PRESCRIBED + "simulation: {isolation: process}\n", "simulation.isolation",
     "inverse dynamics"),
    ("isolation of a torque drive without FMUs",
     PRESCRIBED.replace("{type: constant-speed, speed: 25 rad/s}", "{type: torque, stall_torque: 0.5 N*m}")
     + "simulation: {duration: 0.1 s, isolation: process}\n", "simulation.isolation", "has no FMUs"),
    ("fmu_timeout without isolation", MOTOR.replace("output_step: 1 ms}", "output_step: 1 ms, fmu_timeout: 5 s}"),
     "simulation.fmu_timeout", "isolation: process"),
    ("max_speed of a prescribed drive", PRESCRIBED + "simulation: {max_speed: 100 rad/s}\n", "simulation.max_speed",
     "torque drive"),
    ("max_speed under the fixed-step master",
     MOTOR.replace("output_step: 1 ms}", "output_step: 1 ms, master: fixed-step, max_speed: 100 rad/s}")
     .replace("DCShuntMotor.fmu}", "DCShuntMotor.fmu, interface: co-simulation}"), "simulation.max_speed",
     "non-finite state only"),
    ("gas without a CoolProp FMU", MOTOR + "gas: {temperature: 300 K}\n", "gas", "coolprop"),
    ("record without FMUs", PRESCRIBED + "record: [motor.tau]\n", "record", "no FMUs"),
    ("sharpness of a linear profile",
     PRESCRIBED + "load: {type: profile, shape: linear, amplitude: 10 N, sharpness: 2}\n", "load.sharpness",
     "a linear one has none"),
    ("cycles of a run with FMUs", MOTOR.replace("output_step: 1 ms}", "output_step: 1 ms, cycles: 3}"),
     "simulation.cycles", "runs simulation.duration"),
    ("output_step of a constant-speed run without duration", PRESCRIBED + "simulation: {output_step: 1 ms}\n",
     "simulation.output_step", "samples_per_cycle"),
    ("no_load_speed without stall_torque", MOTOR.replace("{type: torque, initial_speed: 0 rad/s}",
                                                         "{type: torque, no_load_speed: 30 rad/s}"),
     "drive.no_load_speed", "stall_torque is 0"),
    ("radius of a sliding joint", GOOD + "friction: {static: 0.1, dynamic: 0.08, joints: {D: {radius: 5 mm}}}\n",
     "friction.joints.D.radius", "D of a slider-crank is a sliding joint"),
    ("a variant's own idle key", GOOD.replace("resonance: {}", "resonance: {simulation: {rtol: 1e-9}}"),
     "variants.resonance.simulation.rtol", "no integrator"),
    ("angle of an in-line layout", "name: keys\n" + textwrap.dedent("""\
        mechanism:
          type: multi-slider
          layout:
            type: in-line
            count: 2
            angle: 90 deg
            unit:
              type: slider-crank
              crank:  {length: 50 mm, mass: 1 kg}
              rod:    {length: 150 mm, mass: 1 kg}
              slider: {mass: 1 kg}
        drive: {type: constant-speed, speed: 25 rad/s}
        """), "mechanism.layout.angle", "V or W layout"),
    ("pitch of a radial layout", "name: keys\n" + textwrap.dedent("""\
        mechanism:
          type: multi-slider
          layout:
            type: radial
            count: 3
            pitch: 40 mm
            unit:
              type: slider-crank
              crank:  {length: 50 mm, mass: 1 kg}
              rod:    {length: 150 mm, mass: 1 kg}
              slider: {mass: 1 kg}
        drive: {type: constant-speed, speed: 25 rad/s}
        """), "mechanism.layout.pitch", "one crank pin"),
]


@pytest.mark.parametrize("case, text, key, why", CASES, ids=[c[0] for c in CASES])
def test_a_key_that_cannot_act_is_one_line_exit_2(tmp_path, case, text, key, why):
    path = tmp_path / "s.yaml"
    path.write_text(text)
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q", cwd=tmp_path)
    check_one_line(proc, 2, f"{path}: {key}: ", path)
    assert why in proc.stderr, proc.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("change, key", [
    ("method: grid, samples: 3}", "design.tolerances.seed"),
    ("rod: {section: {shape: round, diameter: 10 mm}}", "design.bodies.rod.section.width"),
])
def test_a_design_key_that_cannot_act_is_one_line(tmp_path, change, key):
    """A seed for a grid (no randomness); a width for a round section (it has a diameter only)."""
    text = (ROOT / "scenarios/design/table-3.1-slider-crank.yaml").read_text()
    assert change in text
    text = text.replace(change, change.replace("samples: 3}", "samples: 3, seed: 7}") if key.endswith("seed")
                        else "rod: {section: {shape: round, diameter: 10 mm, width: 5 mm}}")
    path = tmp_path / "d.yaml"
    path.write_text(text)
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q", cwd=tmp_path)
    check_one_line(proc, 2, f"{path}: {key}: ", path)


def test_a_key_of_the_scenario_that_acts_in_one_variant_is_fine(tmp_path, gain_fmu):
    """`simulation.rtol` of the scenario acts in the coupled variant (the FMU's tolerance, the solver's)
    and not in the prescribed one: accepted. Without the coupled variant it acts nowhere: refused."""
    text = PRESCRIBED + textwrap.dedent(f"""\
        simulation: {{duration: 0.2 s, output_step: 1 ms, rtol: 1e-9}}
        variants:
          plain: {{}}
          coupled:
            fmus: {{probe: {{path: {gain_fmu}, parameters: {{k: 3}}}}}}
            connections: [[mechanism.slider_position, probe.u]]
        """)
    path = tmp_path / "s.yaml"
    path.write_text(text)
    assert [v.name for v in load_scenario(path).variants] == ["plain", "coupled"]
    path.write_text(text.split("  coupled:")[0])
    with pytest.raises(ScenarioError) as caught:
        load_scenario(path)
    assert caught.value.problems == [f"{path}: simulation.rtol: a prescribed motion without FMUs is evaluated "
                                     "directly (inverse dynamics): no integrator or master runs it; it acts with a "
                                     "torque drive or FMUs"]


def test_every_committed_scenario_has_only_keys_that_act():
    for path in sorted((ROOT / "scenarios").rglob("*.yaml")):
        load_scenario(path)  # raises ScenarioError naming an idle key


# ---------------------------------------------------------------- system: SSP components and the machine's units


def test_a_system_component_named_like_a_unit_of_the_machine_is_refused(tmp_path, integrator_fmu):
    """An in-line layout makes units c1, c2; an SSP component c1 would share their prefix (c1.slider_force,
    c1.x): one namespace, one line naming the scenario, the key, the SSP and the clash."""
    package(tmp_path / "clash.ssp", ssd(component("c1", "resources/Integrator.fmu",
                                                  connector("u", "input") + connector("x", "output")), ""),
            {"resources/Integrator.fmu": integrator_fmu})
    path = tmp_path / "machine.yaml"
    path.write_text("name: machine\n" + textwrap.dedent("""\
        mechanism:
          type: multi-slider
          layout:
            type: in-line
            count: 2
            unit:
              type: slider-crank
              crank:  {length: 50 mm, mass: 1 kg}
              rod:    {length: 150 mm, mass: 1 kg}
              slider: {mass: 1 kg}
        system: clash.ssp
        drive: {type: constant-speed, speed: 25 rad/s}
        simulation: {duration: 0.1 s, output_step: 1 ms}
        """))
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q", cwd=tmp_path)
    check_one_line(proc, 2, f"{path}: system: component 'c1' of clash.ssp clashes with mechanism.units.c1", path)
    assert not (tmp_path / "out").exists()
    # renamed, the same machine and SSP run
    package(tmp_path / "clash.ssp", ssd(component("integ", "resources/Integrator.fmu",
                                                  connector("u", "input") + connector("x", "output")), ""),
            {"resources/Integrator.fmu": integrator_fmu})
    proc = run_cli("run", str(path), "--out", str(tmp_path / "out"), "-q", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr


# ---------------------------------------------------------------- cosim run PACKAGE.ssp options


@pytest.fixture
def loops(tmp_path, integrator_fmu, gain_fmu):
    """The loop scenario with the fixed-step master (Jacobi), and its package exported with the
    error-controlled master (the scenario's default)."""
    fixed = tmp_path / "loop.yaml"
    fixed.write_text(LOOP_SCENARIO.format(integrator=integrator_fmu, gain=gain_fmu))
    controlled = tmp_path / "loop-ec.yaml"
    controlled.write_text(fixed.read_text().replace(", master: fixed-step", ""))
    ssp = tmp_path / "loop-ec.ssp"
    assert run_cli("export-ssp", str(controlled), "--out", str(ssp)).returncode == 0
    return fixed, ssp


def _series(folder):
    """timeseries.csv's lines (header and rows; the values as written)."""
    return (folder / "timeseries.csv").read_text().splitlines()


@pytest.mark.parametrize("order", ["jacobi", "gauss-seidel"])
def test_master_on_an_exported_package_runs_its_scenario_with_the_fixed_step_master(loops, tmp_path, order):
    fixed, ssp = loops
    out = tmp_path / f"pkg-{order}"
    proc = run_cli("run", str(ssp), "--master", order, "--out", str(out), "-q")
    assert proc.returncode == 0, proc.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["variants"]["first"]["communication"] == {"master": "fixed-step", "order": order, "step": 0.01}
    yaml_run = fixed.with_name(f"loop-{order}.yaml")
    yaml_run.write_text(fixed.read_text().replace("master: fixed-step", f"master: fixed-step, order: {order}"))
    ref = tmp_path / f"yaml-{order}"
    assert run_cli("run", str(yaml_run), "--out", str(ref), "-q").returncode == 0
    got, want = _series(out), [line for line in _series(ref) if not line.startswith("other,")]
    assert len(got) == 102 and got == want  # the same master, order and FMUs: the same numbers
    # without --master the package runs its own error-controlled master, as before (which halves the step
    # and finds this loop's coupling not converged at 10 ms: the masters differ)
    plain = tmp_path / "plain"
    run_cli("run", str(ssp), "--out", str(plain), "-q")
    communication = json.loads((plain / "summary.json").read_text())["variants"]["first"]["communication"]
    assert "master" not in communication and communication["halvings"] > 0


def test_master_on_a_package_that_cannot_run_fixed_step_says_why(tmp_path):
    """The Section 3.9 motor is a Model Exchange FMU: the fixed-step master cannot step it."""
    ssp = tmp_path / "motor.ssp"
    assert run_cli("export-ssp", str(ROOT / "scenarios/chapter3/section-3.9-dc-motor-slider-crank.yaml"),
                   "--out", str(ssp)).returncode == 0
    proc = run_cli("run", str(ssp), "--master", "gauss-seidel", "--out", str(tmp_path / "out"), "-q")
    check_one_line(proc, 2, f"{ssp}: --master gauss-seidel: the package's scenario cannot run so (fmus.motor: "
                            "simulation.master: fixed-step steps Co-Simulation FMUs", ssp)
    assert "its own master: error-controlled" in proc.stderr
    assert "cosim-scenario.yaml" not in proc.stderr and not (tmp_path / "out").exists()


def test_isolation_on_an_exported_package_runs_its_scenario_in_a_child_process(tmp_path, faulty_fmu):
    """A package of a fixed-step scenario whose FMU writes through a null pointer at t = 0.3 s, exported
    without isolation: `--isolation process` makes the crash a failed run (exit 1, one line naming the
    FMU), not the end of cosim (run as a real process, so that an option that did not act shows as a
    signal, not a lost test run)."""
    path = tmp_path / "faulty.yaml"
    path.write_text(FAULTY.format(fmu=faulty_fmu, mode=1, isolation=""))
    ssp = tmp_path / "faulty.ssp"
    assert run_cli("export-ssp", str(path), "--out", str(ssp)).returncode == 0
    done = run_cli_process("run", str(ssp), "--isolation", "process", "--fmu-timeout", "5", "--out",
                           str(tmp_path / "out"), "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 1 and len(lines) == 1, (done.returncode, done.stderr)
    assert "FMU 'faultyscn' (faultyscn.fmu) crashed with signal 11 (SIGSEGV) in doStep from t = 0.3 s" in lines[0]
    assert str(ssp) in lines[0]


@pytest.mark.parametrize("option", [["--stop", "0.5"], ["--step", "0.001"]])
def test_stop_and_step_on_an_exported_package_name_the_package(loops, tmp_path, option):
    _, ssp = loops
    proc = run_cli("run", str(ssp), *option, "--out", str(tmp_path / "out"), "-q")
    check_one_line(proc, 2, f"{ssp}: --stop and --step set an SSP system's experiment", ssp)
    assert "cosim-scenario.yaml" not in proc.stderr and not (tmp_path / "out").exists()


@pytest.mark.parametrize("option", [["--master", "jacobi"], ["--stop", "1"], ["--step", "0.01"]])
def test_ssp_options_on_a_scenario_file_are_refused(loops, tmp_path, option):
    fixed, _ = loops
    proc = run_cli("run", str(fixed), *option, "--out", str(tmp_path / "out"), "-q")
    check_one_line(proc, 2, f"{fixed}: ", fixed)
    assert f"{option[0]} " in proc.stderr and "are for an SSP system" in proc.stderr or \
        f"{option[0]} is for an SSP system" in proc.stderr, proc.stderr
