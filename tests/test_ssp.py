"""SSP systems (issue: SSP in and out, a plain fixed-step master): read, run with the fixed-step master,
compared with closed forms, with libcosim (the Open Simulation Platform's engine, libcosimpy) and with
fmpy's simulate_fmu; bad SSP files get one line naming the element, exit 2, nothing written outside.

The FMUs are hand-written FMI 2 Co-Simulation ones built here (tests/data/integrator_cs: x' = u, exact
over a held step, output in mm; tests/data/gain_cs: y = k u with feed-through)."""

from __future__ import annotations

import shutil
import subprocess
import sys
import textwrap
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import MECHANISM_YAML, _c_fmu_fixture, run_cli
import cosim
from cosim.errors import InputError

integrator_fmu = _c_fmu_fixture("integrator_cs", "integrator_cs", "Integrator.fmu")
gain_fmu = _c_fmu_fixture("gain_cs", "gain_cs", "Gain.fmu")

HEAD = ('<ssd:SystemStructureDescription name="{name}" version="{version}" '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
        'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
        'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
        'xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations">')


def component(name: str, source: str, connectors: str, parameters: str = "", hint: float | None = None) -> str:
    """An FMU component; `hint`: libcosim's osp:StepSizeHint [s]."""
    annotation = ('<ssd:Annotations><ssc:Annotation type="com.opensimulationplatform">'
                  f'<osp:StepSizeHint value="{hint!r}"/></ssc:Annotation></ssd:Annotations>' if hint else "")
    bindings = (f"<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>"
                f'<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>{parameters}</ssv:Parameters>'
                f"</ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>"
                if parameters else "")
    return (f'<ssd:Component name="{name}" source="{source}"><ssd:Connectors>{connectors}</ssd:Connectors>'
            f"{bindings}{annotation}</ssd:Component>")


def connector(name: str, kind: str, unit: str | None = None, type_: str = "Real") -> str:
    return f'<ssd:Connector name="{name}" kind="{kind}"><ssc:{type_}{f" unit={chr(34)}{unit}{chr(34)}" if unit else ""}/></ssd:Connector>'


def connection(a: str, b: str, factor: float | None = None, extra: str = "") -> str:
    """A connection; with `factor`, a linear transformation that stands instead of the unit conversion
    (suppressUnitConversion: the integrator's mm into the gain's m is the transformation's 0.001 alone, as
    in libcosim, which converts no units)."""
    (ea, ca), (eb, cb) = a.split("."), b.split(".")
    body = f'<ssc:LinearTransformation factor="{factor!r}" offset="0"/>' if factor is not None else ""
    if factor is not None and "suppressUnitConversion" not in extra:
        extra += ' suppressUnitConversion="true"'
    return (f'<ssd:Connection startElement="{ea}" startConnector="{ca}" endElement="{eb}" endConnector="{cb}"{extra}>'
            f"{body}</ssd:Connection>")


def ssd(elements: str, connections: str, stop: float = 1.0, step: float | None = 0.01, units: str = "",
        name: str = "decay", version: str = "1.0", start: float = 0.0) -> str:
    experiment = (f'<ssd:DefaultExperiment startTime="{start!r}" stopTime="{stop!r}">'
                  + (f'<ssd:Annotations><ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm>'
                     f'<osp:FixedStepAlgorithm baseStepSize="{step!r}"/></osp:Algorithm></ssc:Annotation></ssd:Annotations>'
                     if step else "") + "</ssd:DefaultExperiment>")
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + HEAD.format(name=name, version=version)
            + f'<ssd:System name="loop"><ssd:Elements>{elements}</ssd:Elements>'
            + (f"<ssd:Connections>{connections}</ssd:Connections>" if connections else "") + "</ssd:System>"
            + (f"<ssd:Units>{units}</ssd:Units>" if units else "") + experiment + "</ssd:SystemStructureDescription>\n")


def package(path: Path, text: str, files: dict[str, Path | bytes]) -> Path:
    """An .ssp archive: SystemStructure.ssd and `files` (archive name -> file or bytes)."""
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("SystemStructure.ssd", text)
        for name, content in files.items():
            if isinstance(content, bytes):
                zf.writestr(name, content)
            else:
                zf.write(content, name)
    return path


def decay_system(k: float = -2.0, x0: float = 2.0, factor: float | None = 0.001) -> str:
    """integrator.x [mm] -> gain.u [m] (the linear transformation 0.001), gain.y -> integrator.u."""
    return ssd(component("integrator", "resources/Integrator.fmu",
                         connector("u", "input") + connector("x", "output"),
                         f'<ssv:Parameter name="x0"><ssv:Real value="{x0!r}"/></ssv:Parameter>')
               + component("gain", "resources/Gain.fmu", connector("u", "input") + connector("y", "output"),
                           f'<ssv:Parameter name="k"><ssv:Real value="{k!r}"/></ssv:Parameter>'),
               connection("integrator.x", "gain.u", factor) + connection("gain.y", "integrator.u"))


@pytest.fixture
def decay(tmp_path, integrator_fmu, gain_fmu) -> Path:
    return package(tmp_path / "decay.ssp", decay_system(),
                   {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})


def libcosim_run(ssp: Path, stop: float, variables: list[tuple[str, str]], workdir: Path) -> dict:
    """The SSP in libcosim (its fixed-step algorithm, time series observer): {(component, variable): (t, v)}
    for Real and Integer variables; a Boolean one (libcosimpy keeps no Boolean series) gives its last value
    at the stop as ([stop], [value])."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    folder = workdir / f"libcosim-{ssp.stem}"
    zipfile.ZipFile(ssp).extractall(folder)
    execution = CosimExecution.from_ssp_file(str(folder))
    observer = CosimObserver.create_time_series()
    last = CosimObserver.create_last_value()
    execution.add_observer(observer)
    execution.add_observer(last)
    refs = {}
    for component_name, variable in variables:
        index = execution.slave_index_from_instance_name(component_name)
        v = next(v for v in execution.slave_variables(index) if v.name.decode() == variable)
        kind = CosimVariableType(v.type)
        if kind in (CosimVariableType.REAL, CosimVariableType.INTEGER):
            observer.start_time_series(index, v.reference, kind)
        refs[(component_name, variable)] = (index, v.reference, kind)
    execution.simulate_until(int(round(stop * 1e9)))
    out = {}
    for key, (index, ref, kind) in refs.items():
        if kind == CosimVariableType.BOOLEAN:
            out[key] = (np.array([execution.status().current_time / 1e9]), np.array(last.last_boolean_values(index, [ref])))
            continue
        read = observer.time_series_real_samples if kind == CosimVariableType.REAL else observer.time_series_integer_samples
        # a read from step s gives the samples of steps s .. last - 1 (libcosimpy 0.0.6): the last one comes
        # from a second read from step 1
        samples = {}
        for first in (0, 1):
            times, steps, values = read(index, ref, first, 1_000_000)
            samples.update(zip(steps, zip(times, values)))
        ordered = [samples[k] for k in sorted(samples)]
        out[key] = (np.array([t for t, _ in ordered]) / 1e9, np.array([v for _, v in ordered]))
    return out


# ---------------------------------------------------------------------------- closed forms

def test_the_ssp_test_fmus_are_valid(integrator_fmu, gain_fmu):
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(integrator_fmu)) == [] and validate_fmu(str(gain_fmu)) == []


def test_jacobi_and_gauss_seidel_follow_their_recurrences(decay):
    """Jacobi passes outputs on after the step: x(n+1) = x(n) + h k x(n-1) (the gain's output is one step
    old); Gauss-Seidel in connection order (integrator, then gain) sees the integrator's new output:
    the gain lags one step less, x(n+1) = x(n) + h y(n) with y(n) = k x(n)."""
    h, k = 0.01, -2.0
    jacobi = cosim.run_ssp(decay)
    x = jacobi.series["integrator.x"] / 1000
    expected = [2.0, 2.0 + h * k * 2.0]
    for _ in range(len(x) - 2):
        expected.append(expected[-1] + h * k * expected[-2])
    np.testing.assert_allclose(x, expected, rtol=1e-14)
    assert jacobi.series["time"][-1] == 1.0 and len(x) == 101
    seidel = cosim.run_ssp(decay, master="gauss-seidel")
    y = [2.0]
    for _ in range(len(x) - 1):
        y.append(y[-1] * (1 + h * k) if len(y) > 1 else y[-1] + h * k * 2.0)
    np.testing.assert_allclose(seidel.series["integrator.x"] / 1000, y, rtol=1e-14)


def test_units_are_converted_where_the_connectors_differ(tmp_path, integrator_fmu, gain_fmu):
    """Without the linear transformation, the connectors' units (mm, m) make the same 0.001 (SSP's
    default: convert); with suppressUnitConversion the raw millimetres go through."""
    units = ('<ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>'
             '<ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>')
    files = {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}

    def system(extra: str = "") -> str:
        return ssd(component("integrator", "resources/Integrator.fmu", connector("u", "input") + connector("x", "output", "mm"))
                   + component("gain", "resources/Gain.fmu", connector("u", "input", "m") + connector("y", "output")),
                   connection("integrator.x", "gain.u", extra=extra) + connection("gain.y", "integrator.u"), units=units)

    converted = cosim.run_ssp(package(tmp_path / "units.ssp", system(), files))
    transformed = cosim.run_ssp(package(tmp_path / "linear.ssp", decay_system(k=-1.0, x0=1.0), files))
    np.testing.assert_allclose(converted.series["integrator.x"], transformed.series["integrator.x"], rtol=1e-15)
    raw = cosim.run_ssp(package(tmp_path / "raw.ssp", system(' suppressUnitConversion="true"'), files))
    assert raw.series["gain.y"][1] == pytest.approx(-1000.0)  # k = -1 on 1000 mm taken as metres


def test_a_connector_without_a_unit_has_its_fmu_variables(tmp_path, integrator_fmu, gain_fmu):
    """SSP: a connector without a unit has the unit of its FMU variable. The integrator's x is in mm and
    the gain's u in m, so with no units on the connectors and no transformation the mm are converted to
    m, the decay loop's 0.001 again (it went through unconverted: 1000 times the value)."""
    files = {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}
    plain = decay_system(k=-1.0, x0=1.0, factor=None)
    assert "Transformation" not in plain and "unit=" not in plain
    converted = cosim.run_ssp(package(tmp_path / "plain.ssp", plain, files))
    transformed = cosim.run_ssp(package(tmp_path / "linear.ssp", decay_system(k=-1.0, x0=1.0), files))
    np.testing.assert_allclose(converted.series["integrator.x"], transformed.series["integrator.x"], rtol=1e-15)
    assert converted.series["gain.y"][0] == pytest.approx(-1.0)  # -1/s times 1 m, not 1000 m


def test_parameters_from_an_ssv_file_with_their_units(tmp_path, integrator_fmu, gain_fmu):
    text = decay_system().replace(
        '<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p">'
        '<ssv:Parameters><ssv:Parameter name="x0"><ssv:Real value="2.0"/></ssv:Parameter></ssv:Parameters>'
        '</ssv:ParameterSet></ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>',
        '<ssd:ParameterBindings><ssd:ParameterBinding source="resources/start.ssv"/></ssd:ParameterBindings>')
    ssv = ('<?xml version="1.0" encoding="UTF-8"?><ssv:ParameterSet version="1.0" name="start" '
           'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
           'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"><ssv:Parameters>'
           '<ssv:Parameter name="x0"><ssv:Real value="2500" unit="mm"/></ssv:Parameter></ssv:Parameters>'
           '<ssv:Units><ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit></ssv:Units>'
           '</ssv:ParameterSet>').encode()
    r = cosim.run_ssp(package(tmp_path / "ssv.ssp", text, {"resources/Integrator.fmu": integrator_fmu,
                                                            "resources/Gain.fmu": gain_fmu, "resources/start.ssv": ssv}))
    assert r.series["integrator.x"][0] == pytest.approx(2500.0)  # 2.5 m in the FMU, read back in mm


def test_an_ssp_2_0_file_gives_the_ssp_1_0_numbers(tmp_path, integrator_fmu, gain_fmu):
    """SSP 2.0 (the same namespaces, version 2.0, FMI 3's type names: ssc:Float64 connectors, ssv:Float64
    and ssv:Int32 values, a 2.0 parameter set): the decay loop gives the numbers of its SSP 1.0 form."""
    files = {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}
    one = decay_system()
    two = (one.replace('name="decay" version="1.0"', 'name="decay" version="2.0"')
           .replace('<ssv:ParameterSet version="1.0"', '<ssv:ParameterSet version="2.0"')
           .replace("<ssc:Real", "<ssc:Float64").replace("<ssv:Real", "<ssv:Float64"))
    assert two.count('version="1.0"') == 1 and "Real" not in two  # the XML declaration's
    first = cosim.run_ssp(package(tmp_path / "one.ssp", one, files))
    second = cosim.run_ssp(package(tmp_path / "two.ssp", two, files))
    assert second.info["system"]["ssp_version"] == "2.0"
    for name in ("integrator.x", "gain.y"):
        np.testing.assert_array_equal(second.series[name], first.series[name])
    wrong = two.replace('<ssv:Float64 value="-2.0"/>', '<ssv:Int32 value="-2"/>')
    with pytest.raises(InputError, match="a Int32 value for gain.k, which is a Real variable"):
        cosim.run_ssp(package(tmp_path / "wrong.ssp", wrong, files))


def test_an_fmi_3_component_gives_simulate_fmus_numbers(tmp_path, bouncing_ball3_fmu):
    """SSP 2.0 with an FMI 3 Co-Simulation FMU (the hand-written bouncing ball, its ssv:Float64 height
    set): the fixed-step master gives fmpy's simulate_fmu Co-Simulation numbers through the bounces."""
    import fmpy
    text = ssd(component("ball", "resources/Ball3.fmu", connector("h", "output", type_="Float64"),
                         '<ssv:Parameter name="h0"><ssv:Float64 value="2.0"/></ssv:Parameter>'), "", stop=2.0,
               version="2.0").replace('<ssv:ParameterSet version="1.0"', '<ssv:ParameterSet version="2.0"')
    ours = cosim.run_ssp(package(tmp_path / "ball.ssp", text, {"resources/Ball3.fmu": bouncing_ball3_fmu}))
    theirs = fmpy.simulate_fmu(str(bouncing_ball3_fmu), fmi_type="CoSimulation", stop_time=2.0, step_size=0.01,
                               output_interval=0.01, start_values={"h0": 2.0}, output=["h", "v"])
    np.testing.assert_allclose(ours.series["time"], theirs["time"], rtol=0, atol=1e-14)
    for name in ("h", "v"):
        np.testing.assert_allclose(ours.series[f"ball.{name}"], theirs[name], rtol=1e-12, atol=1e-12)
    assert ours.series["ball.bounces"][-1] >= 1  # through at least one bounce


def test_one_level_of_nested_system_is_flattened(tmp_path, integrator_fmu, gain_fmu):
    """The gain inside a subsystem whose connectors relay its input and output: the same numbers."""
    inner = ('<ssd:System name="controller"><ssd:Connectors>' + connector("e", "input") + connector("f", "output")
             + "</ssd:Connectors><ssd:Elements>"
             + component("gain", "resources/Gain.fmu", connector("u", "input") + connector("y", "output"),
                         '<ssv:Parameter name="k"><ssv:Real value="-2.0"/></ssv:Parameter>')
             + '</ssd:Elements><ssd:Connections>'
             + '<ssd:Connection startConnector="e" endElement="gain" endConnector="u"/>'
             + '<ssd:Connection startElement="gain" startConnector="y" endConnector="f"/>'
             + "</ssd:Connections></ssd:System>")
    text = ssd(component("integrator", "resources/Integrator.fmu", connector("u", "input") + connector("x", "output"),
                         '<ssv:Parameter name="x0"><ssv:Real value="2.0"/></ssv:Parameter>') + inner,
               connection("integrator.x", "controller.e", 0.001) + connection("controller.f", "integrator.u"))
    files = {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}
    nested = cosim.run_ssp(package(tmp_path / "nested.ssp", text, files))
    flat = cosim.run_ssp(package(tmp_path / "flat.ssp", decay_system(), files))
    np.testing.assert_array_equal(nested.series["integrator.x"], flat.series["integrator.x"])
    assert "controller.gain.y" in nested.series
    # without the transformation the subsystem's unitless connector passes the integrator's mm on, and they
    # are converted to the gain's m where they arrive: the same numbers again
    relayed = text.replace('<ssd:Connection startElement="integrator" startConnector="x" endElement="controller" '
                           'endConnector="e" suppressUnitConversion="true"><ssc:LinearTransformation factor="0.001" '
                           'offset="0"/></ssd:Connection>',
                           '<ssd:Connection startElement="integrator" startConnector="x" endElement="controller" '
                           'endConnector="e"/>')
    assert relayed != text
    converted = cosim.run_ssp(package(tmp_path / "relayed.ssp", relayed, files))
    np.testing.assert_allclose(converted.series["integrator.x"], flat.series["integrator.x"], rtol=1e-15)


# ---------------------------------------------------------------------------- peer engines

def _real(name: str, value: float) -> str:
    return f'<ssv:Parameter name="{name}"><ssv:Real value="{value!r}"/></ssv:Parameter>'


def _integrator(name: str, x0: float, hint: float | None = None) -> str:
    return component(name, "resources/Integrator.fmu", connector("u", "input") + connector("x", "output"), _real("x0", x0),
                     hint)


def _gain(name: str, k: float, hint: float | None = None) -> str:
    return component(name, "resources/Gain.fmu", connector("u", "input") + connector("y", "output"), _real("k", k), hint)


#: systems of other shapes than the decay loop (libcosim 0.0.6 applies linear transformations but not SSP's unit
#: conversion, so the mm -> m scaling is a transformation here, as in decay_system)
SHAPES = {
    "decay": decay_system(),
    # one output into two inputs, a transformation with an offset into a second integrator that feeds nothing
    "fan-out with an offset": ssd(
        _integrator("i", 1.0) + _gain("g1", -1.0) + _gain("g2", 0.5) + _integrator("j", 0.0),
        connection("i.x", "g1.u", 0.001) + connection("i.x", "g2.u", 0.001) + connection("g1.y", "i.u")
        + '<ssd:Connection startElement="g2" startConnector="y" endElement="j" endConnector="u">'
          '<ssc:LinearTransformation factor="2.0" offset="0.25"/></ssd:Connection>', stop=0.7, step=0.02),
    # four components in a ring (an oscillator through two integrators), a finer step
    "four in a ring": ssd(
        _integrator("a", 1.0) + _gain("k1", -2.0) + _integrator("b", 0.5) + _gain("k2", 1.5),
        connection("a.x", "k1.u", 0.001) + connection("k1.y", "b.u") + connection("b.x", "k2.u", 0.001)
        + connection("k2.y", "a.u"), stop=2.0, step=0.005),
    # the ring multirate (libcosim's osp:StepSizeHint): a steps 2 base steps at a time, b 3 (connections between
    # them pass at multiples of 6), k2 2 from a hint of 0.012 s that is no multiple of the 0.005 s base step; the
    # stop (0.997 s) is on no component's grid, so the last steps of a, b and k2 run past it
    "multirate ring": ssd(
        _integrator("a", 1.0, 0.01) + _gain("k1", -2.0) + _integrator("b", 0.5, 0.015) + _gain("k2", 1.5, 0.012),
        connection("a.x", "k1.u", 0.001) + connection("k1.y", "b.u") + connection("b.x", "k2.u", 0.001)
        + connection("k2.y", "a.u"), stop=0.997, step=0.005),
}


@pytest.mark.parametrize("shape", SHAPES)
def test_the_same_ssp_gives_libcosims_numbers(shape, tmp_path, integrator_fmu, gain_fmu):
    ssp = package(tmp_path / "system.ssp", SHAPES[shape],
                  {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    ours = cosim.run_ssp(ssp)
    recorded = [tuple(c.split(".")) for c in ours.series if c != "time"]
    assert len(recorded) >= 2
    theirs = libcosim_run(ssp, float(ours.series["time"][-1]), recorded, tmp_path)
    steps = ours.info["master"]["component_steps"]
    for (component_name, variable), (t, values) in theirs.items():
        # libcosim samples a component at its own communication points: every n-th base step
        n = steps[component_name]["steps"] if component_name in steps else 1
        assert len(t) >= (len(ours.series["time"]) - 1) // n
        mine = ours.series[f"{component_name}.{variable}"]
        index = np.searchsorted(ours.series["time"], t - 1e-12)
        np.testing.assert_allclose(ours.series["time"][index], t, rtol=0, atol=1e-15)
        np.testing.assert_allclose(mine[index], values, rtol=1e-12, atol=1e-12 * np.max(np.abs(values)))
        # between its communication points a component's series holds the last one's values (zero-order hold)
        held = mine[:len(mine) - 1].reshape(-1, n) if (len(mine) - 1) % n == 0 else mine[:(len(mine) - 1) // n * n].reshape(-1, n)
        assert (held == held[:, :1]).all()


@pytest.mark.parametrize("order", ["jacobi", "gauss-seidel"])
def test_every_component_at_twice_the_base_step_is_the_run_at_that_step(order, tmp_path, integrator_fmu, gain_fmu):
    """Both components hinted at 0.02 s on a 0.01 s base step step and pass values as the run at a 0.02 s
    step does: the same numbers at its points, held in between."""
    files = {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}
    text = ssd(_integrator("integrator", 2.0, 0.02) + _gain("gain", -2.0, 0.02),
               connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u"), stop=0.5)
    hinted = cosim.run_ssp(package(tmp_path / "hinted.ssp", text, files), master=order)
    coarse = cosim.run_ssp(package(tmp_path / "coarse.ssp", decay_system(), files), step=0.02, stop=0.5, master=order)
    assert hinted.info["master"]["component_steps"]["gain"] == {"hint": 0.02, "steps": 2, "step": 0.02}
    for name in ("integrator.x", "gain.y"):
        np.testing.assert_array_equal(hinted.series[name][::2], coarse.series[name])
        np.testing.assert_array_equal(hinted.series[name][1::2], coarse.series[name][:-1])


@pytest.mark.parametrize("stop, last", [(1.25004, 1.25), (1.2504, 1.26)])
def test_start_and_stop_are_libcosims(stop, last, tmp_path, integrator_fmu, gain_fmu):
    """A default experiment from 0.25 s: both tools step from there, and stop as libcosim's execution does,
    when the time left is under 1 % of a step: 4e-5 s past a communication point ends there, 4e-4 s past
    it takes one more whole step."""
    text = ssd(_integrator("integrator", 2.0) + _gain("gain", -2.0),
               connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u"), start=0.25, stop=stop)
    ssp = package(tmp_path / "late.ssp", text, {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    ours = cosim.run_ssp(ssp)
    assert ours.series["time"][0] == 0.25 and ours.series["time"][-1] == pytest.approx(last, abs=1e-12)
    theirs = libcosim_run(ssp, stop, [("integrator", "x")], tmp_path)
    t, values = theirs[("integrator", "x")]
    np.testing.assert_allclose(t, ours.series["time"][-len(t):], rtol=0, atol=1e-12)
    assert t[-1] == pytest.approx(last, abs=1e-12)
    np.testing.assert_allclose(values, ours.series["integrator.x"][-len(t):], rtol=1e-12)


def test_integer_and_boolean_connections_and_parameters_give_libcosims_numbers(tmp_path, tally_fmu):
    """A whole-second counter's Integer count, Boolean odd and Real clock into the tally's n, gate and r
    (tests/data/tally_cs), the tally's Integer offset and Boolean invert set by an .ssv: cosim and libcosim
    agree on every Real and Integer sample and on the Boolean at the stop, and the tally follows its
    closed form (Jacobi: each step adds the count and clock of the step before)."""
    counter = (connector("count", "output", type_="Integer") + connector("odd", "output", type_="Boolean")
               + connector("clock", "output"))
    tally = (connector("n", "input", type_="Integer") + connector("gate", "input", type_="Boolean")
             + connector("r", "input") + connector("area", "output") + connector("total", "output", type_="Integer")
             + connector("open", "output", type_="Boolean"))
    text = ssd(component("counter", "resources/Counter.fmu", counter)
               + component("tally", "resources/Tally.fmu", tally,
                           '<ssv:Parameter name="offset"><ssv:Integer value="3"/></ssv:Parameter>'
                           '<ssv:Parameter name="invert"><ssv:Boolean value="true"/></ssv:Parameter>'),
               connection("counter.count", "tally.n") + connection("counter.odd", "tally.gate")
               + connection("counter.clock", "tally.r"), stop=4.5, step=0.25)
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(tally_fmu[0])) == []
    ssp = package(tmp_path / "typed.ssp", text, {"resources/Counter.fmu": tally_fmu[1], "resources/Tally.fmu": tally_fmu[0]})
    ours = cosim.run_ssp(ssp)
    t = ours.series["time"]
    h = 0.25
    count = np.floor(t + 1e-9)  # the counter at each point; the tally steps from t with the values at t
    np.testing.assert_array_equal(ours.series["tally.total"], 3 + np.concatenate([[0], np.cumsum(count[:-1])]))
    open_ = (count % 2 == 0)  # inverted: open while the count is even
    np.testing.assert_allclose(ours.series["tally.area"], np.concatenate([[0], np.cumsum(np.where(open_, t, 0)[:-1] * h)]),
                               rtol=1e-14)
    theirs = libcosim_run(ssp, 4.5, [("tally", "area"), ("tally", "total"), ("tally", "open"), ("counter", "count")],
                          tmp_path)
    for (component_name, variable), (times, values) in theirs.items():
        index = np.searchsorted(t, times - 1e-12)
        np.testing.assert_allclose(t[index], times, rtol=0, atol=1e-12)
        np.testing.assert_allclose(ours.series[f"{component_name}.{variable}"][index], values, rtol=1e-12, atol=1e-12)
    assert len(theirs[("tally", "total")][0]) == len(t)


def _texts(name: str, label: str | None = None) -> str:
    """A tally with String connectors only, its label set by a parameter when given."""
    return component(name, "resources/Tally.fmu", connector("label", "input", type_="String")
                     + connector("echo", "output", type_="String"),
                     f'<ssv:Parameter name="label"><ssv:String value="{label}"/></ssv:Parameter>' if label else "")


def test_string_connections_give_libcosims_texts(tmp_path, tally_fmu):
    """A String parameter ('hello', an ssv:String) passed along a chain of String connections a -> b -> c
    (each tally echoes its label): cosim's texts at the stop, in summary.json's `strings`, are libcosim's."""
    text = ssd(_texts("a", "hello") + _texts("b") + _texts("c"),
               connection("a.echo", "b.label") + connection("b.echo", "c.label"), stop=0.5, step=0.1)
    ssp = package(tmp_path / "texts.ssp", text, {"resources/Tally.fmu": tally_fmu[0]})
    ours = cosim.run_ssp(ssp)
    assert ours.complete and ours.info["strings"] == {"a.echo": "hello", "b.echo": "hello"}
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    folder = tmp_path / "libcosim-texts"
    zipfile.ZipFile(ssp).extractall(folder)
    execution = CosimExecution.from_ssp_file(str(folder))
    last = CosimObserver.create_last_value()
    execution.add_observer(last)
    execution.simulate_until(int(0.5e9))
    for name in ("a", "b"):
        index = execution.slave_index_from_instance_name(name)
        ref = next(v.reference for v in execution.slave_variables(index) if v.name.decode() == "echo")
        assert last.last_string_values(index, [ref])[0].decode() == ours.info["strings"][f"{name}.echo"]
    wrong = text.replace(connection("b.echo", "c.label"), connection("b.echo", "c.label", 2.0))
    with pytest.raises(InputError, match="a linear transformation on a String connection"):
        cosim.run_ssp(package(tmp_path / "wrong.ssp", wrong, {"resources/Tally.fmu": tally_fmu[0]}))
    # a scenario's engine connects numbers: the same system in a scenario is refused, named
    scenario = tmp_path / "texts.yaml"
    scenario.write_text("name: texts\n" + MECHANISM_YAML + "system: texts.ssp\n"
                        "drive: {type: constant-speed, speed: 25 rad/s}\nsimulation: {duration: 0.5 s}\n")
    from cosim.errors import ScenarioError
    with pytest.raises(ScenarioError) as info:
        cosim.load(scenario)
    assert "the String connection a.echo -> b.label runs in `cosim run` of the SSP alone" in str(info.value)


@pytest.fixture(scope="session")
def tally_fmu(tmp_path_factory):
    """The tally (tests/data/tally_cs) and the whole-second counter (tests/data/counter_cs)."""
    from conftest import build_c_fmu
    folder = tmp_path_factory.mktemp("typed")
    return (build_c_fmu("tally_cs", "tally_cs", folder / "Tally.fmu"),
            build_c_fmu("counter_cs", "counter_cs", folder / "Counter.fmu"))


def test_a_single_fmu_gives_simulate_fmus_co_simulation_numbers(tmp_path, integrator_fmu):
    import fmpy
    text = ssd(component("integrator", "resources/Integrator.fmu", connector("u", "input") + connector("x", "output"),
                         '<ssv:Parameter name="x0"><ssv:Real value="0.5"/></ssv:Parameter>'
                         '<ssv:Parameter name="u"><ssv:Real value="3.0"/></ssv:Parameter>'), "", stop=2.0, step=0.05)
    ours = cosim.run_ssp(package(tmp_path / "one.ssp", text, {"resources/Integrator.fmu": integrator_fmu}))
    theirs = fmpy.simulate_fmu(str(integrator_fmu), fmi_type="CoSimulation", stop_time=2.0, step_size=0.05,
                               output_interval=0.05, start_values={"x0": 0.5, "u": 3.0}, output=["x"])
    np.testing.assert_allclose(ours.series["time"], theirs["time"], rtol=0, atol=1e-14)
    np.testing.assert_allclose(ours.series["integrator.x"], theirs["x"], rtol=1e-12)
    np.testing.assert_allclose(ours.series["integrator.x"], 1000 * (0.5 + 3.0 * ours.series["time"]), rtol=1e-12)


def test_a_non_finite_output_ends_the_run_incomplete(tmp_path, integrator_fmu, gain_fmu):
    """An infinite gain (a value SSP allows) makes the loop's signals infinite, then NaN: the run is
    reported incomplete at the first one, the samples before it kept, exit 1 with one line."""
    text = decay_system(k=-2.0).replace('<ssv:Real value="-2.0"/>', '<ssv:Real value="-INF"/>')
    ssp = package(tmp_path / "inf.ssp", text, {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    run = cosim.run_ssp(ssp)
    assert not run.complete and "FMU 'gain': output 'y' is not finite at t = 0 s" in run.message, run.message
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out), "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 1 and len(lines) == 1 and "is not finite" in lines[0], done.stderr
    import json
    summary = json.loads((out / "summary.json").read_text())
    assert summary["status"] == "incomplete" and "not finite" in summary["error"]


@pytest.mark.parametrize("args, words", [
    (["--step", "0"], "the step 0 s is not a positive time of at least 1 ns"),
    (["--step", "1e-12"], "the step 1e-12 s is not a positive time"),
    (["--step", "nan"], "argument --step: expected a finite time in seconds, got 'nan'"),
    (["--stop", "inf"], "argument --stop: expected a finite time in seconds, got 'inf'"),
    (["--stop", "soon"], "argument --stop: expected a time in seconds, got 'soon'"),
])
def test_bad_stop_and_step_are_one_line(args, words, decay, tmp_path):
    """A zero, sub-nanosecond or non-finite step and a non-finite stop were internal errors (a division by
    zero, an overflow) or a line naming nothing."""
    out = tmp_path / "out"
    done = run_cli("run", str(decay), "--out", str(out), *args)
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1 and words in lines[0], done.stderr
    assert not out.exists()


def test_cosim_run_writes_the_series_and_units(decay, tmp_path):
    out = tmp_path / "out"
    done = run_cli("run", str(decay), "--out", str(out), "--master", "gauss-seidel", "--stop", "0.5")
    assert done.returncode == 0, done.stderr
    import json
    summary = json.loads((out / "summary.json").read_text())
    assert summary["master"]["order"] == "gauss-seidel" and summary["master"]["steps"] == 50
    assert summary["units"]["integrator.x"] == "mm"
    header = (out / "timeseries.csv").read_text().splitlines()[0]
    assert header == "variant,time,integrator.x,gain.y"
    # every value exactly (the shortest decimal of each float), to be compared with another tool's to 1e-12
    assert summary["timeseries_digits"] == "exact"
    written = np.loadtxt(out / "timeseries.csv", delimiter=",", skiprows=1, usecols=(1, 2, 3))
    run = cosim.run_ssp(decay, stop=0.5, master="gauss-seidel")
    np.testing.assert_array_equal(written, np.column_stack([run.series[k] for k in ("time", "integrator.x", "gain.y")]))


# ---------------------------------------------------------------------------- bad SSP files

def _bad(tmp_path, integrator_fmu, gain_fmu, case: str) -> Path:
    files = {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}
    text = decay_system()
    if case == "missing FMU":
        files.pop("resources/Gain.fmu")
    elif case == "no such connector":
        text = text.replace('endElement="gain" endConnector="u"', 'endElement="gain" endConnector="w"')
    elif case == "unit mismatch":
        text = decay_system(factor=None).replace(
            '<ssd:Connector name="x" kind="output"><ssc:Real/>', '<ssd:Connector name="x" kind="output"><ssc:Real unit="mm"/>'
        ).replace('<ssd:Connector name="u" kind="input"><ssc:Real/></ssd:Connector><ssd:Connector name="y"',
                  '<ssd:Connector name="u" kind="input"><ssc:Real unit="s"/></ssd:Connector><ssd:Connector name="y"')
        text = text.replace("</ssd:System>", "</ssd:System><ssd:Units><ssc:Unit name=\"mm\"><ssc:BaseUnit m=\"1\" "
                            "factor=\"0.001\"/></ssc:Unit><ssc:Unit name=\"s\"><ssc:BaseUnit s=\"1\"/></ssc:Unit></ssd:Units>")
    elif case == "corrupt FMU":
        files["resources/Gain.fmu"] = b"not a zip"
    elif case == "zip-slip":
        files["../../escaped.txt"] = b"outside"
    elif case == "entity bomb":
        bomb = ('<?xml version="1.0"?>\n<!DOCTYPE lolz [<!ENTITY lol "lol"><!ENTITY lol2 "&lol;&lol;&lol;&lol;">'
                '<!ENTITY lol3 "&lol2;&lol2;&lol2;&lol2;">]>\n')
        text = bomb + text.split("\n", 1)[1].replace('name="decay"', 'name="&lol3;"')
    elif case == "wrong parameter type":
        text = text.replace('<ssv:Real value="-2.0"/>', '<ssv:Boolean value="true"/>')
    elif case == "signal dictionary":
        text = text.replace("</ssd:Connections>", '</ssd:Connections><ssd:SignalDictionaries>'
                                                  '<ssd:SignalDictionary name="d" source="d.ssb"/></ssd:SignalDictionaries>')
    elif case == "two levels of nesting":
        deep = '<ssd:System name="a"><ssd:Elements><ssd:System name="b"/></ssd:Elements></ssd:System>'
        text = text.replace("</ssd:Elements>", deep + "</ssd:Elements>")
    elif case == "not valid":
        text = text.replace('kind="input"', 'kind="sideways"', 1)
    elif case in EDITS:
        text = EDITS[case](text)
    return package(tmp_path / "bad.ssp", text, files)


#: more bad systems, each an edit of the decay system's SSD
EDITS = {
    "unknown parameter": lambda t: t.replace('name="k"', 'name="nope"'),
    "output into output": lambda t: t.replace('endElement="gain" endConnector="u"', 'endElement="gain" endConnector="y"'),
    "input fed twice": lambda t: t.replace("</ssd:Connections>", connection("integrator.x", "gain.u", 0.001)
                                           + "</ssd:Connections>"),
    "stop before start": lambda t: t.replace('stopTime="1.0"', 'stopTime="-1.0"'),
    "absolute source": lambda t: t.replace('source="resources/Gain.fmu"', 'source="file:///tmp/Gain.fmu"'),
    "not a number": lambda t: t.replace('<ssv:Real value="-2.0"/>', '<ssv:Real value="abc"/>'),
    "negative step": lambda t: t.replace('baseStepSize="0.01"', 'baseStepSize="-0.01"'),
    "not UTF-8": lambda t: t.replace('name="loop"', 'name="l\xe9"').encode("latin-1"),
    "connector type mismatch": lambda t: t.replace('<ssd:Connector name="x" kind="output"><ssc:Real/>',
                                                   '<ssd:Connector name="x" kind="output"><ssc:Integer/>'),
    "connector kind mismatch": lambda t: t.replace('<ssd:Connector name="x" kind="output">',
                                                   '<ssd:Connector name="x" kind="input">'),
    "NaN parameter": lambda t: t.replace('<ssv:Real value="-2.0"/>', '<ssv:Real value="NaN"/>'),
    "connector in another unit than its variable": lambda t: t.replace(
        '<ssd:Connector name="x" kind="output"><ssc:Real/>', '<ssd:Connector name="x" kind="output"><ssc:Real unit="m"/>'),
    "too many steps": lambda t: t.replace('stopTime="1.0"', 'stopTime="1e12"'),
    "into a fixed parameter": lambda t: t.replace(
        '<ssd:Connector name="x" kind="output">', '<ssd:Connector name="x0" kind="parameter"><ssc:Real/></ssd:Connector>'
        '<ssd:Connector name="x" kind="output">', 1).replace("</ssd:Connections>", connection("integrator.x", "integrator.x0",
                                                                                             0.001) + "</ssd:Connections>"),
    "unit mismatch of the FMUs' units": lambda t: t.replace(  # connectors without units: the FMUs' mm into m/s
        connection("gain.y", "integrator.u"), connection("integrator.x", "integrator.u")),
    "model exchange asked for": lambda t: t.replace('<ssd:Component name="gain"', '<ssd:Component name="gain" '
                                                    'implementation="ModelExchange"'),
    "zero step-size hint": lambda t: t.replace("</ssd:Component>", '<ssd:Annotations><ssc:Annotation type="com.'
                                               'opensimulationplatform"><osp:StepSizeHint value="0"/></ssc:Annotation>'
                                               "</ssd:Annotations></ssd:Component>", 1),
}


@pytest.mark.parametrize("case, words", [
    ("missing FMU", "'gain'"),
    ("no such connector", "no connector 'w'"),
    ("unit mismatch", "unit mismatch"),
    ("zip-slip", "zip-slip"),
    ("entity bomb", "DTD"),
    ("wrong parameter type", "wrong type"),
    ("signal dictionary", "signal dictionar"),
    ("two levels of nesting", "more than one level"),
    ("not valid", "schema"),
    ("unknown parameter", "no variable 'nope'"),
    ("output into output", "gain.y is an output"),
    ("input fed twice", "already driven"),
    ("stop before start", "not after the start time"),
    ("absolute source", "leaves the package"),
    ("not a number", "'abc' is not a Real"),
    ("negative step", "baseStepSize must be a positive"),
    ("not UTF-8", "not well-formed XML: Invalid bytes in character encoding"),
    ("connector type mismatch", "connector 'x' is ssc:Integer, its FMU's variable is Real (a type mismatch)"),
    ("connector kind mismatch", "connector 'x' is an input, its FMU's variable an output"),
    ("NaN parameter", "'NaN' is not a Real"),
    ("unit mismatch of the FMUs' units", "unit mismatch, integrator.x is in 'mm' and integrator.u in 'm/s'"),
    ("connector in another unit than its variable", "connector 'x' is in 'm', its FMU's variable in 'mm'"),
    ("too many steps", "100000000000000 communication steps of 0.01 s exceed 50000000"),
    ("corrupt FMU", "component 'gain' (resources/Gain.fmu): FMU 'gain': cannot read resources/Gain.fmu"),
    ("into a fixed parameter", "integrator.x0 is a fixed parameter; a connection sets its end at every step"),
    ("model exchange asked for", "component 'gain' (resources/Gain.fmu) asks for implementation=\"ModelExchange\""),
    ("zero step-size hint", "osp:StepSizeHint (line 2): value must be a positive number"),
])
def test_a_bad_ssp_gets_one_line_naming_the_element(tmp_path, integrator_fmu, gain_fmu, case, words):
    ssp = _bad(tmp_path, integrator_fmu, gain_fmu, case)
    with pytest.raises(InputError) as info:
        cosim.run_ssp(ssp)
    assert words in str(info.value), str(info.value)
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out))
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1 and words in lines[0], done.stderr
    assert lines[0].count(str(ssp)) == 1  # the file named once, then the element
    assert not out.exists() and not (tmp_path.parent / "escaped.txt").exists()
    assert not any(p.name == "escaped.txt" for p in tmp_path.parent.parent.rglob("escaped.txt"))


# ---------------------------------------------------------------------------- simulation.master: fixed-step

#: the Table 2.1 slider-crank of conftest, braces doubled for str.format
MECHANISM = MECHANISM_YAML.replace("{", "{{").replace("}", "}}")

MOTOR_SCENARIO = "name: fixed\n" + MECHANISM + textwrap.dedent("""\
    spring: {{stiffness: 1817.98 N/m, preload: auto}}
    fmus:
      motor: {{path: {fmu}{parameters}}}
    connections:
      - [mechanism.crank_speed, motor.w]
      - [motor.tau, mechanism.crank_torque]
    drive: {drive}
    simulation: {{duration: {duration}, output_step: {step}, master: {master}{extra}}}
    """)


def test_fixed_step_scenario_equals_simulate_fmu_on_a_prescribed_motion(tmp_path, cs_motor_fmu):
    """A constant crank speed into the CS motor: its torque is the motor's response to a constant input,
    simulate_fmu's CS run with that start value, step for step."""
    import fmpy
    path = tmp_path / "s.yaml"
    path.write_text(MOTOR_SCENARIO.format(fmu=cs_motor_fmu, drive="{type: constant-speed, speed: 20 rad/s}",
                                          step="1 ms", master="fixed-step", extra="", parameters=", parameters: {L_a: 2 mH}",
                                          duration="0.4 s")
                    .replace("  - [motor.tau, mechanism.crank_torque]\n", ""))
    run = cosim.load(path).run()
    assert run.complete, run.message
    reference = fmpy.simulate_fmu(str(cs_motor_fmu), fmi_type="CoSimulation", stop_time=0.4, step_size=1e-3,
                                  output_interval=1e-3, start_values={"w": 20.0, "L_a": 2e-3}, output=["tau"])
    np.testing.assert_allclose(run.series["motor.tau"], reference["tau"], rtol=1e-12, atol=1e-12)
    assert run.info["communication"]["master"] == "fixed-step"


def test_fixed_step_torque_drive_converges_to_the_error_controlled_master(tmp_path, cs_motor_fmu):
    """The motor (R_a 20 Ohm: a loop an explicit coupling keeps stable) drives the crank: with the inputs
    held over each step the fixed-step run converges on the error-controlled master as the step shrinks:
    at 0.1 ms within 1 % of its torque RMS, and at least 30 % closer than at 0.2 ms."""
    def run_with(master, step, order="jacobi"):
        path = tmp_path / f"{master}-{step.replace(' ', '')}-{order}.yaml"
        path.write_text(MOTOR_SCENARIO.format(fmu=cs_motor_fmu, drive="{type: torque, initial_speed: 29 rad/s}",
                                              step=step, master=master,
                                              extra=f", order: {order}" if master == "fixed-step" else "",
                                              parameters=", parameters: {R_a: 20 ohm}", duration="0.7 s"))
        r = cosim.load(path).run()
        assert r.complete, r.message
        return r.metrics
    reference = run_with("error-controlled", "0.1 ms")
    coarse, fine = run_with("fixed-step", "0.2 ms"), run_with("fixed-step", "0.1 ms")
    seidel = run_with("fixed-step", "0.1 ms", "gauss-seidel")
    d_coarse = abs(coarse["torque_rms"] - reference["torque_rms"])
    d_fine = abs(fine["torque_rms"] - reference["torque_rms"])
    assert d_fine < 0.01 * reference["torque_rms"]
    assert d_fine < 0.7 * d_coarse
    assert seidel["torque_rms"] == pytest.approx(fine["torque_rms"], rel=0.01)


@pytest.mark.parametrize("parameters, words", [
    (", step: 2 ms", "fmus.motor.step: 0.002 s; the fixed-step master of a scenario steps every FMU at"),
])
def test_fixed_step_refuses_what_it_cannot_run(tmp_path, cs_motor_fmu, parameters, words):
    from cosim.errors import ScenarioError
    path = tmp_path / "bad.yaml"
    path.write_text(MOTOR_SCENARIO.format(fmu=cs_motor_fmu, drive="{type: torque}", step="1 ms", master="fixed-step",
                                          extra="", parameters=parameters, duration="0.4 s"))
    with pytest.raises(ScenarioError, match=words):
        cosim.load(path)


def test_fixed_step_refuses_a_model_exchange_fmu(tmp_path):
    from cosim.errors import ScenarioError
    path = tmp_path / "me.yaml"
    text = MOTOR_SCENARIO.format(fmu=Path(__file__).resolve().parents[1] / "fmus/DCShuntMotor.fmu", drive="{type: torque}",
                                 step="1 ms", master="fixed-step", extra="", parameters=", interface: model-exchange",
                                 duration="0.4 s")
    path.write_text(text)
    with pytest.raises(ScenarioError, match="fmus.motor: simulation.master: fixed-step steps Co-Simulation FMUs"):
        cosim.load(path)


# ---------------------------------------------------------------------------- export and round trip

LOOP_SCENARIO = "name: loop\n" + MECHANISM + textwrap.dedent("""\
    spring: {{stiffness: 1250 N/m, preload: auto}}
    fmus:
      integrator: {{path: {integrator}, parameters: {{x0: 2 m}}}}
      gain: {{path: {gain}, parameters: {{k: -2}}}}
      probe: {{path: {gain}, parameters: {{k: 3}}}}
    connections:
      - [integrator.x, gain.u]
      - [gain.y, integrator.u]
      - [mechanism.slider_position, probe.u]
    drive: {{type: constant-speed, speed: 25 rad/s}}
    simulation: {{duration: 1 s, output_step: 10 ms, master: fixed-step}}
    variants:
      first: {{}}
      other: {{fmus: {{gain: {{parameters: {{k: -1}}}}}}}}
    """)


@pytest.fixture
def loop_scenario(tmp_path, integrator_fmu, gain_fmu) -> Path:
    path = tmp_path / "loop.yaml"
    path.write_text(LOOP_SCENARIO.format(integrator=integrator_fmu, gain=gain_fmu))
    return path


def test_an_export_reads_back_to_the_same_scenario_and_results(loop_scenario, tmp_path):
    out = tmp_path / "loop.ssp"
    done = run_cli("export-ssp", str(loop_scenario), "--variant", "other", "--out", str(out))
    assert done.returncode == 0, done.stderr
    import os
    umask = os.umask(0)
    os.umask(umask)
    assert out.stat().st_mode & 0o777 == 0o666 & ~umask  # as any file the user writes (not mkstemp's 0600)
    original = cosim.load(loop_scenario).run("other")
    back = cosim.load(out)
    assert back.variants == ["other"] and back.name == "loop"
    again = back.run("other")
    assert again.metrics == original.metrics
    for key, values in original.series.items():
        np.testing.assert_array_equal(again.series[key], values, err_msg=key)
    # and `cosim run` of the package runs the scenario it keeps
    done = run_cli("run", str(out), "--out", str(tmp_path / "run"), "-q")
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "run" / "summary.json").is_file()


def test_an_export_without_the_mechanism_runs_in_libcosim(loop_scenario, tmp_path):
    """The FMU parts of the exported package in libcosim: the loop's numbers are cosim's fixed-step run of
    the scenario (the loop does not depend on the mechanism, whose connection to the probe only the
    cosim annotation keeps)."""
    out = tmp_path / "loop.ssp"
    assert run_cli("export-ssp", str(loop_scenario), "--out", str(out)).returncode == 0
    ours = cosim.load(loop_scenario).run("first")
    theirs = libcosim_run(out, 1.0, [("integrator", "x"), ("gain", "y")], tmp_path)
    for (component_name, variable), (t, values) in theirs.items():
        index = np.searchsorted(ours.series["time"], t - 1e-12)
        np.testing.assert_allclose(ours.series[f"{component_name}.{variable}"][index], values, rtol=1e-12,
                                   atol=1e-12 * np.max(np.abs(values)))
    # cosim's SSP master on the package (its FMU parts) agrees too
    system = cosim.run_ssp(out)
    np.testing.assert_allclose(system.series["integrator.x"], ours.series["integrator.x"], rtol=1e-12)


def test_export_says_which_fmus_libcosim_cannot_run(loop_scenario, tmp_path):
    """The loop's FMI 2 CS FMUs export without a word; the Section 3.9 motor (the project's FMI 3 Model
    Exchange FMU) is named in one note on stderr, and the package is written all the same."""
    done = run_cli("export-ssp", str(loop_scenario), "--out", str(tmp_path / "loop.ssp"))
    assert done.returncode == 0 and done.stderr == "", done.stderr
    from conftest import ROOT
    out = tmp_path / "motor.ssp"
    done = run_cli("export-ssp", str(ROOT / "scenarios/chapter3/section-3.9-dc-motor-slider-crank.yaml"), "--out", str(out))
    assert done.returncode == 0 and out.is_file(), done.stderr
    assert done.stderr.strip().splitlines() == [
        "cosim: note: libcosim runs FMI 2 Co-Simulation FMUs only; 'motor' (FMI 3, Model Exchange) needs another SSP "
        "tool there (cosim reads the package back either way)"], done.stderr


def test_export_refuses_what_it_cannot_write(loop_scenario, tmp_path):
    done = run_cli("export-ssp", str(loop_scenario), "--variant", "nope", "--out", str(tmp_path / "x.ssp"))
    assert done.returncode == 2 and "no variant named 'nope'" in done.stderr
    done = run_cli("export-ssp", str(loop_scenario), "--out", str(tmp_path / "x.zip"))
    assert done.returncode == 2 and ".ssp file" in done.stderr
    assert not list(tmp_path.glob("x.*"))


# ---------------------------------------------------------------------------- system: FILE.ssp in a scenario

def with_system(tmp_path: Path, ssp: Path, probe_fmu: Path, duration: str) -> Path:
    """A scenario whose `system:` is `ssp` (beside it) and whose own FMU, a gain of 3, reads the SSP's
    integrator; the fixed-step master."""
    scenario = tmp_path / "with-system.yaml"
    scenario.write_text(textwrap.dedent(f"""\
        name: with-system
        mechanism:
          type: slider-crank
          crank:  {{length: 50 mm, mass: 1 kg}}
          rod:    {{length: 150 mm, mass: 1 kg}}
          slider: {{mass: 1 kg}}
        system: {ssp.name}
        fmus:
          probe: {{path: {probe_fmu}, parameters: {{k: 3}}}}
        connections:
          - [integrator.x, probe.u]
        drive: {{type: constant-speed, speed: 25 rad/s}}
        simulation: {{duration: {duration}, output_step: 10 ms, master: fixed-step}}
        """))
    return scenario


def test_a_scenario_brings_in_an_ssp_system(tmp_path, decay, gain_fmu):
    """`system: decay.ssp` adds its FMUs, connections (with their linear transformation) and parameter
    sets beside the scenario's own FMU, which reads the SSP's integrator; with the fixed-step master the
    SSP's loop gives the numbers of the SSP run alone."""
    scenario = with_system(tmp_path, decay, gain_fmu, "1 s")
    run = cosim.load(scenario).run()
    assert run.complete, run.message
    alone = cosim.run_ssp(decay)
    np.testing.assert_array_equal(run.series["integrator.x"], alone.series["integrator.x"])
    # the probe reads the integrator's millimetres as metres (units converted), one step late (Jacobi)
    np.testing.assert_allclose(run.series["probe.y"][1:], 3 * run.series["integrator.x"][:-1] / 1000, rtol=1e-14)


def test_a_bad_system_key_is_one_line(tmp_path, decay, gain_fmu):
    from cosim.errors import ScenarioError
    scenario = tmp_path / "bad.yaml"
    base = textwrap.dedent(f"""\
        name: bad
        mechanism:
          type: slider-crank
          crank:  {{length: 50 mm, mass: 1 kg}}
          rod:    {{length: 150 mm, mass: 1 kg}}
          slider: {{mass: 1 kg}}
        drive: {{type: constant-speed, speed: 25 rad/s}}
        simulation: {{duration: 1 s, output_step: 10 ms}}
        """)
    for extra, words in ((f"system: missing.ssp\n", "system: SSP file not found"),
                         (f"system: {decay.name}\nfmus:\n  gain: {{path: {gain_fmu}}}\n", "clashes with fmus.gain")):
        scenario.write_text(base + extra)
        with pytest.raises(ScenarioError) as info:
            cosim.load(scenario)
        assert len(info.value.problems) == 1 and words in str(info.value), str(info.value)


def test_a_scenario_takes_an_ssp_components_step_size_hint(tmp_path, integrator_fmu, gain_fmu):
    """A component's osp:StepSizeHint is its communication step in a scenario, as a scenario FMU's `step`:
    the error-controlled master's communication step is the least of them (0.02 s, above the 10 ms output
    step); the scenario's fixed-step master, which steps every FMU at the output step, refuses it in one
    line naming the hint."""
    text = ssd(_integrator("integrator", 2.0, 0.02) + _gain("gain", -0.01, 0.04),
               connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u"))
    package(tmp_path / "hinted.ssp", text, {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu})
    scenario = tmp_path / "hinted.yaml"
    body = textwrap.dedent("""\
        name: hinted
        mechanism:
          type: slider-crank
          crank:  {length: 50 mm, mass: 1 kg}
          rod:    {length: 150 mm, mass: 1 kg}
          slider: {mass: 1 kg}
        system: hinted.ssp
        drive: {type: constant-speed, speed: 25 rad/s}
        simulation: {duration: 0.2 s, output_step: 10 ms, master: MASTER}
        """)
    scenario.write_text(body.replace("MASTER", "error-controlled"))
    run = cosim.load(scenario).run()
    assert run.complete, run.message
    assert run.info["communication"]["step"] == pytest.approx(0.02)
    scenario.write_text(body.replace("MASTER", "fixed-step"))
    from cosim.errors import ScenarioError
    with pytest.raises(ScenarioError) as info:
        cosim.load(scenario)
    assert len(info.value.problems) == 2, info.value.problems
    assert ("system: component 'integrator': its osp:StepSizeHint is 0.02 s; the fixed-step master of a scenario "
            "steps every FMU at simulation.output_step (0.01 s)") in str(info.value), str(info.value)


@pytest.mark.parametrize("implementation, co_simulated", [("any", False), ("CoSimulation", True)])
def test_a_scenario_honours_a_components_implementation(implementation, co_simulated, tmp_path, bouncing_ball_fmu):
    """The bouncing ball has both interfaces: SSP's default ("any") leaves the choice to cosim, which
    integrates a Model Exchange FMU in its solve; implementation="CoSimulation" must be co-simulated."""
    text = ssd(component("ball", "resources/Ball.fmu", connector("h", "output")).replace(
        '<ssd:Component name="ball"', f'<ssd:Component name="ball" implementation="{implementation}"'), "", stop=0.5)
    package(tmp_path / "ball.ssp", text, {"resources/Ball.fmu": bouncing_ball_fmu})
    scenario = tmp_path / "ball.yaml"
    scenario.write_text("name: ball\n" + MECHANISM_YAML + textwrap.dedent("""\
        system: ball.ssp
        drive: {type: constant-speed, speed: 25 rad/s}
        simulation: {duration: 0.5 s, output_step: 10 ms}
        """))
    run = cosim.load(scenario).run()
    assert run.complete, run.message
    assert bool(run.info.get("communication")) is co_simulated, run.info.get("communication")


def test_a_scenario_with_a_system_exports_and_reads_back(tmp_path, decay, gain_fmu):
    """A scenario whose `system:` is an SSP exports with that SSP packed whole (it crashed with an
    internal KeyError); read back it gives identical numbers, and `cosim run` of the package names the
    package, not its temporary extraction, in summary.json and in its messages. A bare .ssd system is
    refused in one line."""
    scenario = with_system(tmp_path, decay, gain_fmu, "0.3 s")
    out = tmp_path / "exported.ssp"
    done = run_cli("export-ssp", str(scenario), "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert "resources/system/decay.ssp" in zipfile.ZipFile(out).namelist()
    original, back = cosim.load(scenario).run(), cosim.load(out).run()
    assert set(back.series) == set(original.series)
    for key, values in original.series.items():
        np.testing.assert_array_equal(back.series[key], values, err_msg=key)
    done = run_cli("run", str(out), "--out", str(tmp_path / "run"), "-q")
    assert done.returncode == 0, done.stderr
    assert str(out) + " (its cosim scenario): variant 'base': cycle metrics omitted" in done.stderr, done.stderr
    import json
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["scenario_file"] == str(out)
    bare = tmp_path / "bare"
    bare.mkdir()
    zipfile.ZipFile(decay).extractall(bare)
    scenario.write_text(scenario.read_text().replace(f"system: {decay.name}", "system: bare/SystemStructure.ssd"))
    done = run_cli("export-ssp", str(scenario), "--out", str(tmp_path / "bare.ssp"))
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1 and "is a bare SSD" in lines[0], done.stderr
    assert not (tmp_path / "bare.ssp").exists()


def test_a_sweep_of_a_scenario_whose_fmus_come_from_its_system(tmp_path, decay):
    """A sweep point keeps the duration of a scenario whose only FMUs are its `system:` SSP's (it was
    dropped as for a mechanism-only point, and every point failed): each point equals the run of the
    scenario with that speed."""
    scenario = tmp_path / "only-system.yaml"
    scenario.write_text(textwrap.dedent(f"""\
        name: only-system
        mechanism:
          type: slider-crank
          crank:  {{length: 50 mm, mass: 1 kg}}
          rod:    {{length: 150 mm, mass: 1 kg}}
          slider: {{mass: 1 kg}}
        system: {decay.name}
        drive: {{type: constant-speed, speed: 25 rad/s}}
        simulation: {{duration: 0.5 s, output_step: 2 ms, master: fixed-step}}
        """))
    points = cosim.sweep(scenario, {"drive.speed": "20,25 rad/s"})
    assert len(points) == 2 and all(p.error is None for p in points), [p.error for p in points]
    direct = cosim.load(scenario).run()
    at_25 = next(p for p in points if p.parameters["drive.speed"] == pytest.approx(25.0))
    from cosim.results.energy import sink_metrics
    expected = direct.metrics | sink_metrics(direct.energy)  # the run's metrics and its energy books' sinks
    assert at_25.metrics and at_25.metrics == pytest.approx({k: expected[k] for k in at_25.metrics}, rel=1e-12)
