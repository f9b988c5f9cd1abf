"""SSP files one step off the committed paths (issue 34), as a user of another tool writes them: each
case asserts its class: the right numbers (against a closed form or libcosim), or one line naming the
file and the element with exit 2 and nothing written. The wrong numbers and crashes these probes found
are pinned here: a root component named like a nested one (`Sub.gain`) silently replaced it; a unit
that neither ssd:Units nor cosim knows was taken as the other end's (a value 1000 times off); the unit
conversion was applied after the linear transformation (SSP: before it); a linear transformation into
an Integer or Boolean input truncated; an algebraic loop started from other values than libcosim's
(its initialisation takes a pass per transformed connection too); a stop or step of 1e300 s was an
internal error."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from conftest import _c_fmu_fixture, bouncing_ball3_fmu, decay3_fmu, run_cli  # noqa: F401
from test_ssp import component, connection, connector, libcosim_run, package, ssd, tally_fmu  # noqa: F401
import cosim
from cosim.errors import InputError

integrator_fmu = _c_fmu_fixture("integrator_cs", "integrator_cs", "Integrator.fmu")
gain_fmu = _c_fmu_fixture("gain_cs", "gain_cs", "Gain.fmu")
feedthrough_fmu = _c_fmu_fixture("feedthrough_cs", "feedthrough_cs", "FeedThrough.fmu")

SSV = ('<?xml version="1.0" encoding="UTF-8"?><ssv:ParameterSet version="1.0" name="p" '
       'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"><ssv:Parameters>{}'
       '</ssv:Parameters></ssv:ParameterSet>')


def _real(name: str, value: float, unit: str | None = None) -> str:
    return (f'<ssv:Parameter name="{name}"><ssv:Real value="{value!r}"'
            + (f' unit="{unit}"' if unit else "") + "/></ssv:Parameter>")


def _integrator(name: str, x0: float | None = 2.0) -> str:
    return component(name, "resources/Integrator.fmu", connector("u", "input") + connector("x", "output"),
                     _real("x0", x0) if x0 is not None else "")


def _gain(name: str, k: float, extra: str = "") -> str:
    return component(name, "resources/Gain.fmu", connector("u", "input") + connector("y", "output"), _real("k", k) + extra)


def _relay(name: str, u: str | None = None, y: str | None = None) -> str:
    """The feed-through FMU (y = u, no units of its own), its connectors in the units given."""
    return component(name, "resources/FeedThrough.fmu", connector("u", "input", u) + connector("y", "output", y))


def _decay(k: float = -2.0, x0: float = 2.0) -> str:
    return ssd(_integrator("integrator", x0) + _gain("gain", k),
               connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u"), stop=0.2)


def _jacobi_decay(k: float, x0: float, n: int, h: float = 0.01) -> np.ndarray:
    """The decay loop under Jacobi: x(n+1) = x(n) + h k x(n-1) [m], the gain's output one step old."""
    x = [x0, x0 + h * k * x0]
    while len(x) < n:
        x.append(x[-1] + h * k * x[-2])
    return np.array(x[:n])


@pytest.fixture
def files(integrator_fmu, gain_fmu, feedthrough_fmu) -> dict[str, Path]:
    return {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu,
            "resources/FeedThrough.fmu": feedthrough_fmu}


def _one_line(ssp: Path, tmp_path: Path, words: str, *args: str) -> None:
    """`cosim run` of a bad SSP: exit 2, one line with `words` naming the file, nothing written."""
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out), *args)
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert words in lines[0] and str(ssp) in lines[0] and "internal error" not in lines[0], lines[0]
    assert not out.exists()


# ---------------------------------------------------------------------------- were wrong numbers

def _subsystem(name: str, k: float) -> str:
    """A subsystem relaying its input and output through a gain named `gain`."""
    return (f'<ssd:System name="{name}"><ssd:Connectors>' + connector("u", "input") + connector("y", "output")
            + "</ssd:Connectors><ssd:Elements>" + _gain("gain", k) + "</ssd:Elements><ssd:Connections>"
            '<ssd:Connection startConnector="u" endElement="gain" endConnector="u"/>'
            '<ssd:Connection startElement="gain" startConnector="y" endConnector="y"/></ssd:Connections></ssd:System>')


def test_a_component_named_like_a_nested_one_is_refused(tmp_path, files):
    """A root component named 'Sub.gain' beside a subsystem Sub holding a 'gain': flattened, both are
    'Sub.gain', and the root one silently stood in for the nested one (the loop ran on k = 5, not -2)."""
    text = ssd(_integrator("integrator") + _subsystem("Sub", -2.0) + _gain("Sub.gain", 5.0),
               connection("integrator.x", "Sub.u", 0.001)
               + '<ssd:Connection startElement="Sub" startConnector="y" endElement="integrator" endConnector="u"/>')
    ssp = package(tmp_path / "clash.ssp", text, files)
    _one_line(ssp, tmp_path, "ssd:Component 'Sub.gain' (line 2): cosim names the components of a nested system "
                             "'System.Component', and 'Sub.gain' is then two components; rename one")


def test_components_of_the_same_name_in_two_subsystems_are_independent(tmp_path, files):
    """A.gain and B.gain (k = -2 and -3): the integrator's loop through A follows the Jacobi decay of
    k = -2, and j integrates B's output, -3 times the integrator's x one step old."""
    text = ssd(_integrator("integrator") + _subsystem("A", -2.0) + _subsystem("B", -3.0) + _integrator("j", 0.0),
               connection("integrator.x", "A.u", 0.001)
               + '<ssd:Connection startElement="A" startConnector="y" endElement="integrator" endConnector="u"/>'
               + connection("integrator.x", "B.u", 0.001)
               + '<ssd:Connection startElement="B" startConnector="y" endElement="j" endConnector="u"/>')
    run = cosim.run_ssp(package(tmp_path / "twins.ssp", text, files))
    x = _jacobi_decay(-2.0, 2.0, len(run.series["time"]))
    np.testing.assert_allclose(run.series["integrator.x"] / 1000, x, rtol=1e-14)
    np.testing.assert_allclose(run.series["A.gain.y"][1:], -2.0 * x[:-1], rtol=1e-14)
    np.testing.assert_allclose(run.series["B.gain.y"][1:], -3.0 * x[:-1], rtol=1e-14)


def test_a_root_connection_into_a_nested_component_is_refused(tmp_path, files):
    """A connection names an element of its own system: 'Sub.gain' at the root is no element there (it was
    taken as the nested component, past the subsystem's connectors)."""
    text = ssd(_integrator("integrator") + _subsystem("Sub", -2.0),
               connection("integrator.x", "Sub.u", 0.001)
               + '<ssd:Connection startElement="Sub.gain" startConnector="y" endElement="integrator" endConnector="u"/>')
    _one_line(package(tmp_path / "reach.ssp", text, files), tmp_path,
              "startElement 'Sub.gain': no element of that name in ssd:System 'loop' (line 2) "
              "(expected one of ['Sub', 'integrator'])")


@pytest.mark.parametrize("where", ["connection", "parameter"])
def test_a_unit_no_one_knows_is_refused(where, tmp_path, files):
    """A unit neither defined in ssd:Units nor known to cosim was taken as the other end's: 3000 'furlongs_x'
    into the integrator's x0 in m gave x0 = 3000 m; a connector in it fed metres on unchanged."""
    if where == "parameter":
        text = ssd(_integrator("integrator", None).replace(
            "</ssd:Component>", '<ssd:ParameterBindings><ssd:ParameterBinding source="resources/p.ssv"/>'
                                "</ssd:ParameterBindings></ssd:Component>") + _gain("gain", -2.0),
            connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u"))
        files = {**files, "resources/p.ssv": SSV.format(_real("x0", 3000.0, "furlongs_x")).encode()}
        words = ("resources/p.ssv, parameter 'x0': unit 'furlongs_x' is neither defined in ssd:Units nor a unit cosim "
                 "knows, so 'furlongs_x' cannot be converted to integrator.x0's 'm'")
    else:
        text = ssd(_relay("a", y="furlongs_x") + _relay("b", u="m"), connection("a.y", "b.u"))
        words = ("a.y is in 'furlongs_x' and b.u in 'm', and 'furlongs_x' is neither defined in ssd:Units nor a unit "
                 "cosim knows, so no conversion can be made")
    ssp = package(tmp_path / "unknown.ssp", text, files)
    _one_line(ssp, tmp_path, words)
    # defined, it converts (1 furlongs_x = 0.001 m here)
    units = '<ssc:Unit name="furlongs_x"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>'
    fixed = ssd(*[text.split("<ssd:Elements>")[1].split("</ssd:Elements>")[0]],
                text.split("<ssd:Connections>")[1].split("</ssd:Connections>")[0], stop=0.2, units=units)
    assert cosim.run_ssp(package(tmp_path / "defined.ssp", fixed, files)).complete


def test_the_unit_conversion_comes_before_the_linear_transformation(tmp_path, files, tally_fmu):  # noqa: F811
    """SSP 1.0 (ssc:LinearTransformation): "conversions based on different units are performed ... prior
    to the application of the linear transformation, i.e. the value of source is already converted to the
    target unit". The counter's clock [s] through a (y in degC) into b (u in K) with factor 2 and offset 1:
    b's input is 2 (T + 273.15) + 1 K, one step after a's output (Jacobi); cosim took
    2 T + 1 + 273.15."""
    counter = component("counter", "resources/Counter.fmu", connector("clock", "output"))
    units = ('<ssc:Unit name="degC"><ssc:BaseUnit K="1" offset="273.15"/></ssc:Unit>'
             '<ssc:Unit name="K"><ssc:BaseUnit K="1"/></ssc:Unit>')
    text = ssd(counter + _relay("a", y="degC") + _relay("b", u="K"),
               connection("counter.clock", "a.u", extra=' suppressUnitConversion="true"')
               + '<ssd:Connection startElement="a" startConnector="y" endElement="b" endConnector="u">'
                 '<ssc:LinearTransformation factor="2.0" offset="1.0"/></ssd:Connection>',
               stop=2.0, step=0.25, units=units)
    run = cosim.run_ssp(package(tmp_path / "order.ssp", text, {**files, "resources/Counter.fmu": tally_fmu[1]}))
    a, b = run.series["a.y"], run.series["b.y"]
    assert a[-1] == pytest.approx(1.75)  # the clock one step old
    np.testing.assert_allclose(b[1:], 2.0 * (a[:-1] + 273.15) + 1.0, rtol=1e-15)


@pytest.mark.parametrize("start, end, factor, words", [
    ("counter.odd", "tally.gate", 2.0, "a linear transformation (factor 2, offset 0) into the Boolean tally.gate"),
    ("counter.count", "tally.n", 0.5, "a linear transformation (factor 0.5, offset 0) into the Integer tally.n"),
    ("counter.count", "tally.gate", None, "counter.count is Integer, tally.gate is Boolean: a type mismatch"),
    ("counter.odd", "tally.n", None, "counter.odd is Boolean, tally.n is Integer: a type mismatch"),
])
def test_integer_and_boolean_ends_take_no_arithmetic(start, end, factor, words, tmp_path, tally_fmu):  # noqa: F811
    """A linear transformation is for continuous values (SSP 1.0); into an Integer input 0.5 x count was
    truncated (1 -> 0) and a Boolean got 2 x odd; an Integer into a Boolean (or back) needs a mapping
    transformation, which cosim does not read: each is one line now."""
    counter = component("counter", "resources/Counter.fmu", connector("count", "output", type_="Integer")
                        + connector("odd", "output", type_="Boolean"))
    tally = component("tally", "resources/Tally.fmu", connector("n", "input", type_="Integer")
                      + connector("gate", "input", type_="Boolean"))
    text = ssd(counter + tally, connection(start, end, factor), stop=3.0, step=0.5)
    ssp = package(tmp_path / "typed.ssp", text, {"resources/Counter.fmu": tally_fmu[1], "resources/Tally.fmu": tally_fmu[0]})
    _one_line(ssp, tmp_path, words)


def test_integer_and_boolean_outputs_into_real_inputs_are_their_values(tmp_path, files, tally_fmu):  # noqa: F811
    """The counter's whole seconds (Integer) and their parity (Boolean) into feed-through Real inputs:
    the Real outputs are the values one step old (Jacobi), true as 1."""
    counter = component("counter", "resources/Counter.fmu", connector("count", "output", type_="Integer")
                        + connector("odd", "output", type_="Boolean"))
    text = ssd(counter + _relay("a") + _relay("b"), connection("counter.count", "a.u") + connection("counter.odd", "b.u"),
               stop=3.0, step=0.5)
    run = cosim.run_ssp(package(tmp_path / "widen.ssp", text, {**files, "resources/Counter.fmu": tally_fmu[1]}))
    count = np.floor(run.series["time"] + 1e-9)
    np.testing.assert_array_equal(run.series["a.y"][1:], count[:-1])
    np.testing.assert_array_equal(run.series["b.y"][1:], count[:-1] % 2)


@pytest.mark.parametrize("transformed", [False, True])
def test_an_algebraic_loop_gives_libcosims_numbers(transformed, tmp_path, files):
    """Two feed-through gains in a loop (k 0.5 and 2.5, g1's input starting at 1): under the fixed-step
    master each sees the other's output one step old, and the values at the start are those the
    initialisation's passes carried round the loop. libcosim makes a transformed connection a function
    of its execution and takes one pass per simulator and function: with a LinearTransformation on one
    connection cosim started a pass behind it (g1.y 0.625 and g2.y 0 for libcosim's 0 and 1.5625)."""
    g1 = _gain("g1", 0.5, '<ssv:Parameter name="u"><ssv:Real value="1.0"/></ssv:Parameter>')
    plain = ' suppressUnitConversion="true"'
    text = ssd(g1 + _gain("g2", 2.5), (connection("g1.y", "g2.u", 1.0) if transformed else
                                       connection("g1.y", "g2.u", extra=plain)) + connection("g2.y", "g1.u", extra=plain),
               stop=0.1)
    ssp = package(tmp_path / "loop.ssp", text, files)
    ours = cosim.run_ssp(ssp)
    # passes 1, 2, 3 put 1 x 0.5 on g2.u, 1.25 on g1.u, then 0.625 on g2.u: two passes leave g1.y = 0.625,
    # three g2.y = 2.5 x 0.625
    start = (0.0, 1.5625) if transformed else (0.625, 0.0)
    assert (ours.series["g1.y"][0], ours.series["g2.y"][0]) == start
    theirs = libcosim_run(ssp, 0.1, [("g1", "y"), ("g2", "y")], tmp_path)
    for (name, variable), (t, values) in theirs.items():
        np.testing.assert_array_equal(ours.series["time"], t)
        np.testing.assert_array_equal(ours.series[f"{name}.{variable}"], values)
    isolated = cosim.run_ssp(ssp, isolation="process")  # the child takes the same passes
    for key, values in ours.series.items():
        np.testing.assert_array_equal(isolated.series[key], values)


# ---------------------------------------------------------------------------- were crashes

@pytest.mark.parametrize("edit, args, words", [
    (('stopTime="0.2"', 'stopTime="1e300"'), (), "the stop time 1e+300 s lies beyond the fixed-step master's clock"),
    (('baseStepSize="0.01"', 'baseStepSize="1e300"'), (), "the step 1e+300 s lies beyond the fixed-step master's clock"),
    (None, ("--stop", "1e300"), "the stop time 1e+300 s lies beyond the fixed-step master's clock"),
    (('stopTime="0.2"', 'stopTime="1e10"'), ("--step", "1000"), "the stop time 1e+10 s lies beyond libcosim's clock"),
])
def test_times_beyond_the_clock_are_one_line(edit, args, words, tmp_path, files):
    """Times past integer nanoseconds were an internal error (OverflowError); past libcosim's int64
    nanoseconds (9.2e9 s) they would wrap in libcosim."""
    text = _decay()
    if edit:
        text = text.replace(*edit)
    _one_line(package(tmp_path / "far.ssp", text, files), tmp_path, words, *args)


# ---------------------------------------------------------------------------- bad input, one line

def test_a_parameter_given_twice_in_one_set_is_refused(tmp_path, files):
    """Two values of x0 in one ssv:ParameterSet: the second silently won."""
    text = _decay().replace(_real("x0", 2.0), _real("x0", 2.0) + _real("x0", 5.0))
    _one_line(package(tmp_path / "twice.ssp", text, files), tmp_path,
              "parameter 'x0' (line 2) is given twice in one ssv:ParameterSet")


# ---------------------------------------------------------------------------- correct, kept so

@pytest.mark.parametrize("source, stored", [
    ("resources/p.ssv", "resources/p.ssv"),
    ("resources/my%20p.ssv", "resources/my p.ssv"),
    ("resources/my p.ssv", "resources/my p.ssv"),
    ("file:resources/p.ssv", "resources/p.ssv"),
    ("./resources/p.ssv", "resources/p.ssv"),
])
def test_a_parameter_file_by_any_relative_uri(source, stored, tmp_path, files):
    """An .ssv by a relative URI (escaped, unescaped, file:, ./): x0 = 3 m and the decay follows from it."""
    text = _decay().replace(_real("x0", 2.0), "").replace(
        '<ssd:Component name="gain"', '<ssd:Component name="gain"', 1)
    text = text.replace('<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>'
                        '<ssv:ParameterSet version="1.0" name="p"><ssv:Parameters></ssv:Parameters></ssv:ParameterSet>'
                        '</ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>',
                        f'<ssd:ParameterBindings><ssd:ParameterBinding source="{source}"/></ssd:ParameterBindings>', 1)
    assert source in text
    run = cosim.run_ssp(package(tmp_path / "uri.ssp", text, {**files, stored: SSV.format(_real("x0", 3.0)).encode()}))
    np.testing.assert_allclose(run.series["integrator.x"] / 1000, _jacobi_decay(-2.0, 3.0, 21), rtol=1e-14)


def test_two_instances_of_one_fmu_are_independent(tmp_path, files):
    """Two integrators and two gains from the same two FMU files, in two loops of their own: each follows
    its own Jacobi decay, as in libcosim."""
    text = ssd(_integrator("i1", 1.0) + _integrator("i2", 5.0) + _gain("g1", -1.0) + _gain("g2", -3.0),
               connection("i1.x", "g1.u", 0.001) + connection("g1.y", "i1.u")
               + connection("i2.x", "g2.u", 0.001) + connection("g2.y", "i2.u"), stop=0.5)
    ssp = package(tmp_path / "pair.ssp", text, files)
    run = cosim.run_ssp(ssp)
    np.testing.assert_allclose(run.series["i1.x"] / 1000, _jacobi_decay(-1.0, 1.0, 51), rtol=1e-14)
    np.testing.assert_allclose(run.series["i2.x"] / 1000, _jacobi_decay(-3.0, 5.0, 51), rtol=1e-14)
    theirs = libcosim_run(ssp, 0.5, [("i1", "x"), ("i2", "x")], tmp_path)
    for (name, variable), (t, values) in theirs.items():
        np.testing.assert_allclose(run.series[f"{name}.{variable}"], values, rtol=1e-12)


def test_degrees_celsius_into_kelvin_by_name(tmp_path, files):
    """degC and K known by name (no ssd:Units): 0 degC arrives as 273.15 K."""
    text = ssd(_relay("a", y="degC") + _relay("b", u="K"), connection("a.y", "b.u"), stop=0.1)
    run = cosim.run_ssp(package(tmp_path / "celsius.ssp", text, files))
    assert run.series["b.y"][-1] == 273.15


def test_without_a_default_experiment_stop_and_step_come_from_the_command_line(tmp_path, files):
    import re
    text = re.sub(r"<ssd:DefaultExperiment.*</ssd:DefaultExperiment>", "", _decay())
    ssp = package(tmp_path / "bare.ssp", text, files)
    _one_line(ssp, tmp_path, "the SSD's DefaultExperiment gives no stopTime; give --stop")
    _one_line(ssp, tmp_path, "no step: the SSD has no osp:FixedStepAlgorithm baseStepSize; give --step", "--stop", "0.1")
    run = cosim.run_ssp(ssp, stop=0.1, step=0.01)
    np.testing.assert_allclose(run.series["integrator.x"] / 1000, _jacobi_decay(-2.0, 2.0, 11), rtol=1e-14)


def test_bad_input_raises_input_error_from_the_api(tmp_path, files):
    """The API raises the same InputError the CLI prints."""
    with pytest.raises(InputError, match="given twice in one ssv:ParameterSet"):
        cosim.run_ssp(package(tmp_path / "api.ssp", _decay().replace(_real("x0", 2.0), _real("x0", 2.0) * 2), files))


@pytest.mark.parametrize("isolation", [(), ("--isolation", "process")])
def test_a_run_too_large_to_keep_is_one_line(isolation, tmp_path, files):
    """45 million steps (under the step bound) of six recorded outputs: 2.7e8 samples, 2.2 GB of floats,
    refused before the first step rather than left to exhaust the memory (in an isolated run too, before
    the child)."""
    text = ssd("".join(_integrator(f"i{n}", 1.0) + _gain(f"g{n}", -1.0) for n in range(3)),
               "".join(connection(f"i{n}.x", f"g{n}.u", 0.001) + connection(f"g{n}.y", f"i{n}.u") for n in range(3)),
               stop=0.45, step=1e-8)
    _one_line(package(tmp_path / "big.ssp", text, files), tmp_path,
              "45000000 communication steps of 1e-08 s, 6 outputs recorded at each: 270000006 values exceed 200000000",
              *isolation)


def test_export_refuses_to_write_over_the_scenarios_system(tmp_path, files):
    """`cosim export-ssp S --out decay.ssp`, decay.ssp being the scenario's `system:`: the export replaced the
    input it packs (file loss)."""
    import hashlib

    from conftest import MECHANISM_YAML
    ssp = package(tmp_path / "decay.ssp", _decay(), files)
    before = hashlib.sha256(ssp.read_bytes()).hexdigest()
    scenario = tmp_path / "s.yaml"
    scenario.write_text("name: s\n" + MECHANISM_YAML + "system: decay.ssp\ndrive: {type: constant-speed, speed: 25 rad/s}\n"
                        "simulation: {duration: 0.2 s, output_step: 10 ms, master: fixed-step}\n")
    done = run_cli("export-ssp", str(scenario), "--out", str(ssp))
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1 and f"would write over its input {ssp}" in lines[0], done.stderr
    assert hashlib.sha256(ssp.read_bytes()).hexdigest() == before
    assert run_cli("export-ssp", str(scenario), "--out", str(tmp_path / "other.ssp")).returncode == 0


def test_a_parameter_on_a_calculated_output_is_refused(tmp_path, files):
    """The integrator's x is computed by the FMU (initial="calculated"): a binding of it was an FMU error at
    fmi2SetReal, exit 1; it is the file's problem, named before anything runs."""
    text = _decay().replace(_real("x0", 2.0), _real("x", 5.0) + _real("x0", 2.0))
    _one_line(package(tmp_path / "calc.ssp", text, files), tmp_path,
              "parameter 'x': 'x' is a calculated output of 'integrator' (FMI: initial=\"calculated\"), which the FMU "
              "computes and a parameter cannot set")


@pytest.mark.parametrize("name", ["a/b", "../../escaped", "integ rator"])
def test_any_component_name_runs_and_writes_nowhere_else(name, tmp_path, files, monkeypatch):
    """SSP names are any text: 'a/b' could not be instantiated (its name went into the FMU's temporary
    folder's name) and '../../escaped' put that folder two levels above the temporary folder."""
    import tempfile
    temp = tmp_path / "temp" / "a" / "b"
    temp.mkdir(parents=True)
    monkeypatch.setattr(tempfile, "tempdir", str(temp))
    text = _decay().replace('name="integrator"', f'name="{name}"').replace('Element="integrator"', f'Element="{name}"')
    run = cosim.run_ssp(package(tmp_path / "named.ssp", text, files))
    np.testing.assert_allclose(run.series[f"{name}.x"] / 1000, _jacobi_decay(-2.0, 2.0, 21), rtol=1e-14)
    assert sorted(p.name for p in (tmp_path / "temp").iterdir()) == ["a"]
    assert sorted(p.name for p in (tmp_path / "temp" / "a").iterdir()) == ["b"]


def test_an_exported_package_runs_to_the_scenarios_rows_and_names_itself(tmp_path, integrator_fmu, gain_fmu):
    """`cosim run loop.yaml` and `cosim run loop.ssp` (its export): the exported variant's rows of
    timeseries.csv are the same text, and summary.json names each FMU inside the package, not inside its
    temporary extraction (a folder gone after the run)."""
    import json

    from test_ssp import LOOP_SCENARIO
    scenario = tmp_path / "loop.yaml"
    scenario.write_text(LOOP_SCENARIO.format(integrator=integrator_fmu, gain=gain_fmu))
    ssp = tmp_path / "loop.ssp"
    assert run_cli("export-ssp", str(scenario), "--variant", "other", "--out", str(ssp)).returncode == 0
    assert run_cli("run", str(scenario), "--out", str(tmp_path / "a"), "-q").returncode == 0
    assert run_cli("run", str(ssp), "--out", str(tmp_path / "b"), "-q").returncode == 0
    rows = [[x for x in (tmp_path / d / "timeseries.csv").read_text().splitlines() if x.startswith(("variant,", "other,"))]
            for d in ("a", "b")]
    assert rows[0] == rows[1] and len(rows[0]) == 102
    fmus = json.loads((tmp_path / "b" / "summary.json").read_text())["variants"]["other"]["fmus"]
    assert {k: v["path"] for k, v in fmus.items()} == {k: f"{ssp}:resources/{k}.fmu" for k in ("integrator", "gain", "probe")}


@pytest.mark.parametrize("duration, step", [("0.4005 s", "1 ms"), ("0.4 s", "3 ms"), ("0.4 s", "1 s")])
def test_a_fixed_step_scenario_off_the_step_grid_is_bad_input(duration, step, tmp_path, cs_motor_fmu):
    """simulation.master: fixed-step with a duration that is no whole number of output steps was found by
    the run (exit 1, as a failed run); it is the scenario's problem, named before anything runs."""
    from test_ssp import MOTOR_SCENARIO
    scenario = tmp_path / "grid.yaml"
    scenario.write_text(MOTOR_SCENARIO.format(fmu=cs_motor_fmu, drive="{type: constant-speed, speed: 20 rad/s}",
                                              step=step, master="fixed-step", extra="", parameters="", duration=duration)
                        .replace("  - [motor.tau, mechanism.crank_torque]\n", ""))
    out = tmp_path / "out"
    done = run_cli("run", str(scenario), "--out", str(out), "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert f"{scenario}: simulation.duration ({duration.split()[0]} s) is not a whole number of fixed steps" in lines[0]
    assert not out.exists()


def test_a_folder_named_like_a_package_is_named_so(tmp_path):
    (tmp_path / "dir.ssp").mkdir()
    _one_line(tmp_path / "dir.ssp", tmp_path, "dir.ssp: a folder, not an SSP file (an .ssp archive or a bare .ssd)")


@pytest.mark.parametrize("name, value", [("big", 2 ** 53 + 1), ("ubig", 2 ** 64 - 1), ("big", -(2 ** 53) - 1)])
def test_a_64_bit_integer_beyond_2_53_is_never_carried_as_another(name, value, decay3_fmu):
    """Values are read as floats for the series and the connections: the Reference FMUs' Feedthrough passed
    an Int64 of 2^53 + 1 on as 2^53 and a UInt64 of 2^64 - 1 as 0 (2^64 wrapped), reported complete. Such a
    value is an FMU error now, naming the variable; 2^53 itself is exact and read as it is."""
    from cosim.errors import FMUError
    from cosim.fmi.description import FMU
    from cosim.fmi.instance import model_exchange
    with FMU(decay3_fmu, "d") as fmu:
        instance = model_exchange(fmu, "d")
        try:
            instance.enter_initialization(0.0, {name: value})
            with pytest.raises(FMUError, match=rf"'{name}' is {value}, beyond 2\^53: cosim's series and connections "
                                               "hold numbers as floats, which cannot hold it exactly"):
                instance.values([name]).read()
            instance.values([name]).set([2 ** 53])
            assert instance.values([name]).read()[0] == 2 ** 53
        finally:
            instance.close()


@pytest.mark.parametrize("codes, words", [([300, 0], "would be set to 300, outside an UInt8's range [0, 255]"),
                                          ([-1, 0], "would be set to -1, outside an UInt8's range [0, 255]"),
                                          ([float("nan"), 0], "would be set to nan, outside an UInt8's range")])
def test_an_integer_out_of_its_types_range_is_never_wrapped(codes, words, bouncing_ball3_fmu):
    """A C integer of a narrower type wrapped what it was given: an Int32 output of 300 into the Reference
    FMUs' Feedthrough Int8 input arrived as 44, -1 into a UInt8 as 255, reported complete (a NaN was an
    internal error). Setting such a value is an FMU error naming the variable and the range."""
    from cosim.errors import FMUError
    from cosim.fmi.description import FMU
    from cosim.fmi.instance import co_simulation
    with FMU(bouncing_ball3_fmu, "ball") as fmu:
        instance = co_simulation(fmu, "ball")
        try:
            with pytest.raises(FMUError, match=words.replace("[", r"\[").replace("]", r"\]")):
                instance.values(["codes"]).set([codes])
            instance.values(["codes"]).set([[255, 0]])
        finally:
            instance.close()


def test_an_integer_parameter_out_of_its_types_range_is_one_line(tmp_path, bouncing_ball3_fmu):
    text = ssd(component("ball", "resources/Ball3.fmu", connector("h", "output", type_="Float64"),
                         '<ssv:Parameter name="max_bounces"><ssv:Int32 value="2147483648"/></ssv:Parameter>'),
               "", stop=0.1, version="2.0").replace('<ssv:ParameterSet version="1.0"', '<ssv:ParameterSet version="2.0"')
    _one_line(package(tmp_path / "range.ssp", text, {"resources/Ball3.fmu": bouncing_ball3_fmu}), tmp_path,
              "parameter 'max_bounces': ball.max_bounces: 2147483648 is out of the range of an Int32 variable "
              "[-2147483648, 2147483647]")


@pytest.mark.parametrize("units, words", [
    ('<ssc:Unit name="z"><ssc:BaseUnit m="1" factor="0"/></ssc:Unit>',
     "ssc:Unit 'z' (line 2): ssc:BaseUnit factor=\"0\"; a unit's factor (value in SI = factor * value + offset) must "
     "not be zero"),
    ('<ssc:Unit name="z"><ssc:BaseUnit m="1" factor="2"/></ssc:Unit><ssc:Unit name="z"><ssc:BaseUnit m="1" factor="3"/>'
     "</ssc:Unit>", "ssc:Unit 'z' (line 2): a second ssc:Unit named 'z'; define each unit once"),
])
def test_a_unit_definition_that_cannot_convert_is_one_line(units, words, tmp_path, files):
    """A zero factor was a division by zero (internal error) into a connector, and made a parameter 0; a
    unit defined twice silently took the second definition."""
    text = ssd(_integrator("i", 1.0) + _relay("b", u="z"), connection("i.x", "b.u"), stop=0.05, units=units)
    ssp = package(tmp_path / "units.ssp", text, files)
    _one_line(ssp, tmp_path, f"{ssp}: SystemStructure.ssd: {words}")


def test_an_fmu_unit_with_a_zero_factor_is_one_line(tmp_path, files):
    """The gain's unit m defined with factor 0: the conversion of the integrator's mm into it divided by zero."""
    from conftest import patched_fmu
    bad = patched_fmu(files["resources/Gain.fmu"], tmp_path / "Gain0.fmu", b'<BaseUnit m="1"/>', b'<BaseUnit m="1" factor="0"/>')
    text = ssd(_integrator("integrator") + _gain("gain", -2.0),
               connection("integrator.x", "gain.u") + connection("gain.y", "integrator.u"))
    _one_line(package(tmp_path / "zero.ssp", text, {**files, "resources/Gain.fmu": bad}), tmp_path,
              "component 'gain' (resources/Gain.fmu): FMU 'gain': cannot read resources/Gain.fmu: unit 'm': BaseUnit "
              "factor=0.0 offset=0.0; the factor must be finite and not zero, the offset finite")


@pytest.mark.parametrize("master", ["fixed-step", "error-controlled"])
def test_a_start_value_of_a_connected_input_is_a_key_that_cannot_act(master, tmp_path, files):
    """A feed-through loop (y = u, then y = 2.5 u back) with `start: {u: 1.0}` on the first input: either
    master sets the input from the connection before the first outputs are read, so the run was all zeros
    and the start did nothing, while its export started libcosim from it (2.5, 6.25, 15.6, ...)."""
    from conftest import MECHANISM_YAML
    scenario = tmp_path / "loop.yaml"
    scenario.write_text("name: loop\n" + MECHANISM_YAML + f"""fmus:
  g1: {{path: {files['resources/FeedThrough.fmu']}, start: {{u: 1.0}}}}
  g2: {{path: {files['resources/Gain.fmu']}, parameters: {{k: 2.5}}}}
connections:
  - [g1.y, g2.u]
  - [g2.y, g1.u]
drive: {{type: constant-speed, speed: 25 rad/s}}
simulation: {{duration: 0.05 s, output_step: 10 ms, master: {master}}}
""")
    out = tmp_path / "out"
    done = run_cli("run", str(scenario), "--out", str(out), "-q")
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1, done.stderr
    assert (f"{scenario}: fmus.g1.start.u: g1.u is set by connections[1] before the first outputs are read, so a "
            "start value cannot act") in lines[0]
    assert not out.exists()
