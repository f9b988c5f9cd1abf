"""Shapes of third-party SSP systems (libcosim's and libcosimpy's test data, OMSimulator's test systems with
the Modelica Reference FMUs) rebuilt with our own small C test FMUs, run in cosim and in libcosim (libcosimpy):

* libcosim's time: every FMU steps seconds(t_(k+1)) - seconds(t_k) from t_k (`to_double_duration`), not
  one constant step, and a time in seconds becomes integer nanoseconds by truncation (`to_duration`). On the
  crane demo (demo.ssp, 20-sim FMUs, 2 s at 0.1 ms) a constant step put cosim 0.35 off libcosim in
  p_Crane.e[2]; with libcosim's steps every one of its 20001 points is libcosim's, bit for bit.
* a bare .ssd names FMUs and parameter files beside its folder (libcosim's test systems name
  ../../fmi2/CraneController.fmu): cosim runs it as libcosim does; inside an .ssp archive '..' stays refused.
* an FMU whose modelDescription.xml breaks FMI's rules (libcosimpy's dp-ship DPController: variable names
  that are not unique) is refused in one line that says what is wrong.

The FMUs: tests/data/integrator_cs (x' = u, exact over a held step: x += u h, output x in mm) and
tests/data/gain_cs (y = k u)."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import _c_fmu_fixture, run_cli
from test_ssp import MOTOR_SCENARIO, _gain, _integrator, _real, component, connection, connector, decay_system, \
    libcosim_run, package, ssd
import cosim
from cosim.errors import InputError

integrator_fmu = _c_fmu_fixture("integrator_cs", "integrator_cs", "Integrator.fmu")
gain_fmu = _c_fmu_fixture("gain_cs", "gain_cs", "Gain.fmu")


def _ramp(tmp_path: Path, integrator_fmu: Path, step: float, start: float, stop: float) -> Path:
    """One integrator of u = 1 from x0 = 0: its x [mm] is 1000 times the sum of the steps it was given."""
    text = ssd(component("integrator", "resources/Integrator.fmu", connector("u", "input") + connector("x", "output"),
                         _real("x0", 0.0) + _real("u", 1.0)), "", stop=stop, step=step, start=start)
    return package(tmp_path / "ramp.ssp", text, {"resources/Integrator.fmu": integrator_fmu})


def _fold(steps) -> np.ndarray:
    """x after each step as the FMU sums it in C doubles (x += 1.0 * h), in mm."""
    x, out = 0.0, [0.0]
    for h in steps:
        x += 1.0 * h
        out.append(1000.0 * x)
    return np.array(out)


def test_each_step_is_libcosims_difference_of_communication_points(tmp_path, integrator_fmu):
    """0.1 s steps over 3 s: the FMU is given t_(k+1) - t_k in seconds (0.30000000000000004 - 0.2 is not
    0.1), so its sum of steps is libcosim's bit for bit; one constant 0.1 would sum to other last bits."""
    ssp = _ramp(tmp_path, integrator_fmu, 0.1, 0.0, 3.0)
    ours = cosim.run_ssp(ssp)
    t = ours.series["time"]
    assert len(t) == 31 and t[-1] == 3.0
    ns = np.arange(31) * 100_000_000
    libcosim_steps = [ns[k + 1] / 1e9 - ns[k] / 1e9 for k in range(30)]
    expected = _fold(libcosim_steps)
    assert not np.array_equal(expected, _fold([0.1] * 30))  # the two kinds of step are told apart here
    np.testing.assert_array_equal(ours.series["integrator.x"], expected)
    theirs_t, theirs_x = libcosim_run(ssp, 3.0, [("integrator", "x")], tmp_path)[("integrator", "x")]
    np.testing.assert_array_equal(theirs_t, t)
    np.testing.assert_array_equal(theirs_x, ours.series["integrator.x"])


def test_a_feedback_loop_at_libcosims_steps_is_libcosims_bit_for_bit(tmp_path, integrator_fmu, gain_fmu):
    """The crane demo's shape (two FMUs in a feedback loop, Jacobi) with a step whose differences of
    communication points are not all equal: every point of both outputs is libcosim's, exactly."""
    text = ssd(_integrator("integrator", 2.0) + _gain("gain", -2.0),
               connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u"), stop=2.0, step=0.1)
    ssp = package(tmp_path / "loop.ssp", text, {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    ours = cosim.run_ssp(ssp)
    theirs = libcosim_run(ssp, 2.0, [("integrator", "x"), ("gain", "y")], tmp_path)
    for (name, variable), (t, values) in theirs.items():
        np.testing.assert_array_equal(t, ours.series["time"])
        np.testing.assert_array_equal(values, ours.series[f"{name}.{variable}"], err_msg=f"{name}.{variable}")


def test_step_and_start_are_truncated_to_nanoseconds_as_libcosim_does(tmp_path, integrator_fmu):
    """A start of 4.1 s is 4099999999 ns in libcosim (4.1 * 1e9 is 4099999999.9999995, truncated) and a step
    of 0.00013 s is 129999 ns: cosim's communication points are libcosim's, t_k = t0 + k h in those
    nanoseconds, and so are the values."""
    ssp = _ramp(tmp_path, integrator_fmu, 0.00013, 4.1, 4.1 + 20 * 0.00013)
    ours = cosim.run_ssp(ssp)
    t = ours.series["time"]
    ns = 4_099_999_999 + np.arange(21) * 129_999
    np.testing.assert_array_equal(t, ns / 1e9)
    np.testing.assert_array_equal(ours.series["integrator.x"], _fold([ns[k + 1] / 1e9 - ns[k] / 1e9 for k in range(20)]))
    theirs_t, theirs_x = libcosim_run(ssp, t[-1], [("integrator", "x")], tmp_path)[("integrator", "x")]
    np.testing.assert_array_equal(theirs_t, t)
    np.testing.assert_array_equal(theirs_x, ours.series["integrator.x"])


def test_a_bare_ssd_names_fmus_and_parameters_beside_its_folder(tmp_path, integrator_fmu, gain_fmu):
    """libcosim's test systems (ssp/demo/SystemStructure.ssd: source="../../fmi2/CraneController.fmu"):
    an .ssd of its own whose FMUs and .ssv file lie in folders beside its own runs, with libcosim's numbers;
    the same references inside an .ssp archive are still refused (they would leave the package)."""
    (tmp_path / "fmus").mkdir()
    (tmp_path / "fmus" / "Integrator.fmu").write_bytes(integrator_fmu.read_bytes())
    (tmp_path / "fmus" / "Gain.fmu").write_bytes(gain_fmu.read_bytes())
    (tmp_path / "values").mkdir()
    (tmp_path / "values" / "gain.ssv").write_text(
        '<?xml version="1.0" encoding="UTF-8"?>\n<ssv:ParameterSet version="1.0" name="gain" '
        'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"><ssv:Parameters>'
        f'{_real("k", -3.0)}</ssv:Parameters></ssv:ParameterSet>\n')
    text = decay_system().replace("resources/", "../fmus/").replace(
        f'<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p">'
        f'<ssv:Parameters>{_real("k", -2.0)}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>'
        '</ssd:ParameterBinding></ssd:ParameterBindings>',
        '<ssd:ParameterBindings><ssd:ParameterBinding source="../values/gain.ssv"/></ssd:ParameterBindings>')
    assert "../values/gain.ssv" in text and "../fmus/Gain.fmu" in text
    system = tmp_path / "system"
    system.mkdir()
    (system / "SystemStructure.ssd").write_text(text)
    ours = cosim.run_ssp(system / "SystemStructure.ssd")
    assert ours.complete, ours.message
    x = ours.series["integrator.x"]
    # Jacobi: x_(k+1) = x_k + h k x_(k-1) / 1000 (the gain reads the integrator one step late), x in mm
    assert x[0] == 2000.0 and x[1] == pytest.approx(2000.0 - 0.01 * 3.0 * 2.0 * 1000, rel=1e-12)
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    execution = CosimExecution.from_ssp_file(str(system))
    observer = CosimObserver.create_time_series()
    execution.add_observer(observer)
    index = execution.slave_index_from_instance_name("integrator")
    ref = next(v.reference for v in execution.slave_variables(index) if v.name.decode() == "x")
    from libcosimpy.CosimEnums import CosimVariableType
    observer.start_time_series(index, ref, CosimVariableType.REAL)
    assert execution.simulate_until(int(1e9))
    samples = {}
    for first in (0, 1):
        times, steps, values = observer.time_series_real_samples(index, ref, first, 1000)
        samples.update(zip(steps, values))
    np.testing.assert_array_equal([samples[k] for k in sorted(samples)], x)
    archive = package(tmp_path / "outside.ssp", text, {})
    with pytest.raises(InputError, match="leaves the package's folder; refused"):
        cosim.run_ssp(archive)


def test_an_fmu_that_breaks_fmis_rules_is_refused_in_one_line_saying_why(tmp_path, integrator_fmu, gain_fmu):
    """libcosimpy's dp-ship DPController.fmu declares variable names twice: cosim refuses it (a name names
    one variable in FMI 2), in one line that names the component, its file and the broken rules, exit 2,
    nothing written."""
    broken = tmp_path / "Gain.fmu"
    with zipfile.ZipFile(gain_fmu) as source, zipfile.ZipFile(broken, "w") as target:
        for item in source.infolist():
            data = source.read(item)
            if item.filename == "modelDescription.xml":
                text = data.decode()
                first = text.index("<ScalarVariable")
                variable = text[first:text.index("</ScalarVariable>", first) + len("</ScalarVariable>")]
                twice = variable.replace('valueReference="', 'valueReference="9', 1)
                data = text.replace("</ModelVariables>", f"{twice}{twice.replace(chr(34) + '9', chr(34) + '8', 1)}"
                                    "</ModelVariables>", 1).encode()
            target.writestr(item, data)
    ssp = package(tmp_path / "broken.ssp", decay_system(),
                  {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": broken})
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out))
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert "component 'gain' (resources/Gain.fmu)" in lines[0] and "modelDescription.xml is not valid" in lines[0]
    assert "is not unique" in lines[0], lines[0]
    assert not out.exists()


def test_a_proxied_fmu_is_refused_in_one_line_naming_the_scheme(tmp_path, integrator_fmu, gain_fmu):
    """libcosim's demo/proxy system (source="proxyfmu://localhost?file=../../../fmi2/CraneController.fmu")
    names an FMU that another process serves: cosim loads FMU files only and says so, exit 2, nothing written."""
    text = decay_system().replace('source="resources/Gain.fmu"', 'source="proxyfmu://localhost?file=resources/Gain.fmu"')
    ssp = package(tmp_path / "proxy.ssp", text, {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out))
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert "ssd:Component 'gain'" in lines[0] and "proxyfmu:// names an FMU served by another process" in lines[0], lines[0]
    assert not out.exists()


def test_a_scenarios_fixed_step_master_keeps_its_output_step_to_the_nanosecond(tmp_path, cs_motor_fmu):
    """A scenario's own fixed-step master is no libcosim run: its output step of 0.13 ms is 130000 ns (the
    nearest), so 2.6 ms is 20 whole steps and its samples are t_k = k 0.13 ms (libcosim's truncation would
    make the step 129999 ns and refuse the duration)."""
    path = tmp_path / "s.yaml"
    path.write_text(MOTOR_SCENARIO.format(fmu=cs_motor_fmu, drive="{type: constant-speed, speed: 20 rad/s}",
                                          step="0.13 ms", master="fixed-step", extra="", parameters="",
                                          duration="2.6 ms").replace("  - [motor.tau, mechanism.crank_torque]\n", ""))
    run = cosim.load(path).run()
    assert run.complete, run.message
    np.testing.assert_array_equal(run.series["time"], np.arange(21) * 130_000 / 1e9)
