"""SSP parameter mappings (SSP 1.0/2.0 5.2.3 ParameterBinding, 5.2.3.2 ParameterMapping, 7 SSM, 4.5.2
transformations): an ssd:ParameterMapping, inline or an .ssm file, gives a parameter set's values to the
names its ssm:MappingEntry elements map them to, through their transformations; the parameters no entry
references are not applied; a binding's prefix is prepended to the set's names before the mapping.
Shapes as OMSimulator's testsuite uses them (importParameterMapping: a mapping onto the system's own
connectors; LinearTransformation3: an external .ssm with linear transformations onto an input and a
parameter; embrace: an .ssm mapping two of many parameters, template entries with an empty source),
with the suite's small C FMUs; the mapped run equals the direct binding bit for bit."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import run_cli
import cosim
from cosim.errors import InputError
from test_messages_and_interop import _rewritten
from test_ssp import (connection, connector, decay_system, gain_fmu, integrator_fmu, package, ssd,  # noqa: F401
                      tally_fmu)

SSM_NS = 'xmlns:ssm="http://ssp-standard.org/SSP1/SystemStructureParameterMapping"'
SSC_NS = 'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"'
SSV_NS = 'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues"'


def _values(*parameters: tuple[str, str, str]) -> str:
    """ssv:Parameters of (name, type, value[, unit])."""
    out = ""
    for name, type_, value, *unit in parameters:
        u = f' unit="{unit[0]}"' if unit else ""
        out += f'<ssv:Parameter name="{name}"><ssv:{type_} value="{value}"{u}/></ssv:Parameter>'
    return f"<ssv:Parameters>{out}</ssv:Parameters>"


def _entries(*entries: tuple) -> str:
    """ssm:MappingEntry elements of (source, target[, transformation XML[, extra attributes]])."""
    out = ""
    for source, target, *rest in entries:
        body = rest[0] if rest else ""
        extra = rest[1] if len(rest) > 1 else ""
        out += f'<ssm:MappingEntry source="{source}" target="{target}"{extra}>{body}</ssm:MappingEntry>'
    return out


def ssm_file(entries: str, version: str = "1.0") -> bytes:
    return (f'<?xml version="1.0" encoding="UTF-8"?><ssm:ParameterMapping {SSM_NS} {SSC_NS} version="{version}">'
            f"{entries}</ssm:ParameterMapping>").encode()


def ssv_file(parameters: str) -> bytes:
    return (f'<?xml version="1.0" encoding="UTF-8"?><ssv:ParameterSet version="1.0" name="values" {SSV_NS} '
            f"{SSC_NS}>{parameters}</ssv:ParameterSet>").encode()


def binding(parameters: str = "", entries: str | None = None, source: str | None = None,
            mapping_source: str | None = None, prefix: str | None = None) -> str:
    """An ssd:ParameterBindings with one binding: inline `parameters` or the .ssv `source`; an inline
    mapping of `entries` or the .ssm `mapping_source`; the binding's `prefix`."""
    attributes = (f' source="{source}"' if source else "") + (f' prefix="{prefix}"' if prefix is not None else "")
    values = ("" if source else '<ssd:ParameterValues><ssv:ParameterSet version="1.0" name="p">'
              f"{parameters}</ssv:ParameterSet></ssd:ParameterValues>")
    mapping = (f'<ssd:ParameterMapping source="{mapping_source}"/>' if mapping_source else
               f'<ssd:ParameterMapping><ssm:ParameterMapping version="1.0">{entries}</ssm:ParameterMapping>'
               "</ssd:ParameterMapping>" if entries is not None else "")
    return (f"<ssd:ParameterBindings><ssd:ParameterBinding{attributes}>{values}{mapping}</ssd:ParameterBinding>"
            "</ssd:ParameterBindings>")


def decay_bound(integrator: str = "", gain: str = "", system: str = "", system_connectors: str = "",
                extra_connections: str = "", version: str = "1.0") -> str:
    """The decay loop of tests/test_ssp.py with the given bindings on the integrator, the gain and the
    system (no values of its own: every parameter comes from these bindings)."""
    text = ssd(f'<ssd:Component name="integrator" source="resources/Integrator.fmu"><ssd:Connectors>'
               f'{connector("u", "input")}{connector("x", "output")}</ssd:Connectors>{integrator}</ssd:Component>'
               f'<ssd:Component name="gain" source="resources/Gain.fmu"><ssd:Connectors>'
               f'{connector("u", "input")}{connector("y", "output")}{connector("k", "parameter")}</ssd:Connectors>'
               f'{gain}</ssd:Component>',
               connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u") + extra_connections,
               version=version)
    connectors = f"<ssd:Connectors>{system_connectors}</ssd:Connectors>" if system_connectors else ""
    return (text.replace('xmlns:osp=', f'{SSM_NS} xmlns:osp=')
            .replace('<ssd:System name="loop">', f'<ssd:System name="loop">{connectors}{system}'))


@pytest.fixture
def fmus(integrator_fmu, gain_fmu) -> dict:
    return {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}


@pytest.fixture
def direct(tmp_path, fmus):
    """The decay loop with x0 = 2 and k = -2 bound directly (tests/test_ssp.py's decay_system)."""
    return cosim.run_ssp(package(tmp_path / "direct.ssp", decay_system(k=-2.0, x0=2.0), fmus))


def _same(run, direct) -> None:
    for name in ("integrator.x", "gain.y"):
        np.testing.assert_array_equal(run.series[name], direct.series[name])
    assert len(run.series["time"]) == 101


# ---------------------------------------------------------------------------- the same numbers

def test_a_mapped_parameter_gives_the_direct_bindings_numbers(tmp_path, fmus, direct):
    """Inline mappings on each component (start -> x0, gain_k -> k) and, at the system level, an .ssv and
    an external .ssm mapping one name to two components' variables: bit for bit the direct binding."""
    inline = decay_bound(integrator=binding(_values(("start", "Real", "2.0")), _entries(("start", "x0"))),
                         gain=binding(_values(("gain_k", "Real", "-2.0")), _entries(("gain_k", "k"))))
    _same(cosim.run_ssp(package(tmp_path / "inline.ssp", inline, fmus)), direct)
    # one parameter mapped to two names (SSP 1.0 7.1: implementations CAN map the same parameter to
    # multiple names): 2.0 to integrator.x0 and, with a linear transformation, -2.0 to gain.k
    external = decay_bound(system=binding(source="resources/values.ssv", mapping_source="resources/map.ssm"))
    files = dict(fmus, **{
        "resources/values.ssv": ssv_file(_values(("two", "Real", "2.0"))),
        "resources/map.ssm": ssm_file(_entries(("two", "integrator.x0"),
                                               ("two", "gain.k", '<ssc:LinearTransformation factor="-1"/>')))})
    _same(cosim.run_ssp(package(tmp_path / "external.ssp", external, files)), direct)


def test_a_mapping_onto_the_systems_own_connector_reaches_the_component(tmp_path, fmus, direct):
    """OMSimulator's importParameterMapping shape: the mapping's target is a connector of the system,
    which a connection passes on to gain.k; an SSP 2.0 .ssm (version 2.0, OMSimulator's LinearTransformation3)."""
    text = decay_bound(system=binding(source="resources/values.ssv", mapping_source="resources/map.ssm"),
                       system_connectors=connector("k_in", "parameter"),
                       extra_connections='<ssd:Connection startConnector="k_in" endElement="gain" endConnector="k"/>',
                       integrator=binding(_values(("x0", "Real", "2.0"))))
    files = dict(fmus, **{"resources/values.ssv": ssv_file(_values(("cosim_k", "Real", "-4.0"))),
                          "resources/map.ssm": ssm_file(_entries(
                              ("cosim_k", "k_in", '<ssc:LinearTransformation factor="0.5"/>')), version="2.0")})
    _same(cosim.run_ssp(package(tmp_path / "connector.ssp", text, files)), direct)


def test_omsimulators_linear_transformation3_gives_its_published_numbers(tmp_path, gain_fmu):
    """OMSimulator's testsuite LinearTransformation3: a system's .ssv (mapped_Gain_u = mapped_Gain_k = 2)
    and an SSP 2.0 .ssm mapping them with linear transformations to the gain's input u (2 x + 10) and its
    k (4 x + 5); OMSimulator's expected output is k = 13, u = 14, y = 182, and so is cosim's."""
    text = ssd(f'<ssd:Component name="Gain1" source="resources/Gain.fmu"><ssd:Connectors>{connector("u", "input")}'
               f'{connector("y", "output")}{connector("k", "parameter")}</ssd:Connectors></ssd:Component>', "",
               stop=0.1, step=0.05, version="2.0").replace(
        '<ssd:System name="loop">', '<ssd:System name="loop">' + binding(
            source="resources/mappedParameter1.ssv", mapping_source="resources/mappedEntry1.ssm"))
    files = {"resources/Gain.fmu": gain_fmu,
             "resources/mappedParameter1.ssv": ssv_file(_values(("mapped_Gain_u", "Real", "2.0"),
                                                                ("mapped_Gain_k", "Real", "2.0"))),
             "resources/mappedEntry1.ssm": ssm_file(_entries(
                 ("mapped_Gain_u", "Gain1.u", '<ssc:LinearTransformation factor="2" offset="10"/>'),
                 ("mapped_Gain_k", "Gain1.k", '<ssc:LinearTransformation factor="4" offset="5"/>')), version="2.0")}
    run = cosim.run_ssp(package(tmp_path / "LinearTransformation3.ssp", text, files))
    np.testing.assert_array_equal(run.series["Gain1.y"], [182.0, 182.0, 182.0])


def test_the_linear_transformation_follows_the_unit_conversion(tmp_path, fmus):
    """SSP 1.0 7.1.1 (suppressUnitConversion) and 4.5.2.1: the value is converted into the target's unit
    first, then transformed: 2500 mm is 2.5 m, times 2 plus 0.5 is 5.5 m (the integrator's x0 is in m,
    its x in mm: 5500 at the start); with suppressUnitConversion the 2500 is taken as metres, 5000.5 m."""
    def run(extra: str) -> float:
        text = decay_bound(integrator=binding(_values(("start", "Real", "2500", "mm")), _entries(
            ("start", "x0", '<ssc:LinearTransformation factor="2" offset="0.5"/>', extra))),
            gain=binding(_values(("k", "Real", "-2.0"))))
        return cosim.run_ssp(package(tmp_path / f"units{len(extra)}.ssp", text, fmus)).series["integrator.x"][0]
    assert run("") == 5500.0
    assert run(' suppressUnitConversion="true"') == 5000500.0


def test_a_mapped_transformation_at_the_system_level_follows_the_conversion_too(tmp_path, fmus):
    """The same 2500 mm, factor 2, offset 0.5 from a system's binding: to integrator.x0 (m), 5.5 m; to a
    system connector in m passed on to x0, converted there first, 5.5 m again; to a system connector
    without a unit (it has the value's mm), transformed in mm, 5000.5 mm, then converted to x0's m."""
    transformation = '<ssc:LinearTransformation factor="2" offset="0.5"/>'
    units = ('<ssd:Units><ssc:Unit name="m"><ssc:BaseUnit m="1"/></ssc:Unit>'
             '<ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit></ssd:Units>')

    def run(target: str, unit: str | None = None) -> float:
        connectors = connector("x_in", "parameter", unit) if target == "x_in" else ""
        passed = ('<ssd:Connection startConnector="x_in" endElement="integrator" endConnector="x0"/>'
                  if target == "x_in" else "")
        text = decay_bound(system=binding(_values(("start", "Real", "2500", "mm")),
                                          _entries(("start", target, transformation))),
                           gain=binding(_values(("k", "Real", "-2.0"))), system_connectors=connectors,
                           extra_connections=passed).replace("<ssd:DefaultExperiment", units + "<ssd:DefaultExperiment")
        text = text.replace(connector("x", "output"), connector("x", "output") + connector("x0", "parameter"))
        ssp = package(tmp_path / f"{target}{unit}.ssp", text, fmus)
        return cosim.run_ssp(ssp).series["integrator.x"][0]
    assert run("integrator.x0") == 5500.0
    assert run("x_in", "m") == 5500.0
    assert run("x_in") == pytest.approx(5000.5, rel=1e-15)


def test_parameters_the_mapping_does_not_reference_are_not_applied(tmp_path, fmus, direct):
    """SSP 1.0 7.1 and 5.2.3: "Non-mapped parameter values are not applied": the set's x0 = 5 names the
    integrator's variable but is not mapped, so only the mapped start = 2 reaches x0 (bit for bit the
    direct binding); a cosim: warning: line names what was left out."""
    text = decay_bound(integrator=binding(_values(("x0", "Real", "5.0"), ("start", "Real", "2.0"), ("k", "Real", "9")),
                                          _entries(("start", "x0"))),
                       gain=binding(_values(("k", "Real", "-2.0"))))
    ssp = package(tmp_path / "unmapped.ssp", text, fmus)
    _same(cosim.run_ssp(ssp), direct)
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"), "-q")
    assert done.returncode == 0, done.stderr
    warnings = [x for x in done.stderr.splitlines() if x.startswith("cosim: warning:")]
    assert len(warnings) == 1 and "2 parameters" in warnings[0] and "'x0', 'k'" in warnings[0], done.stderr
    assert "not applied (SSP 1.0 7.1)" in warnings[0]


def test_template_entries_with_an_empty_source_map_nothing(tmp_path, fmus, direct):
    """OMSimulator's embrace .ssm: entries with source="" (its exported template) beside real ones: they
    map nothing, the targets keep their values, one warning line counts them."""
    text = decay_bound(integrator=binding(_values(("x0", "Real", "2.0"))),
                       gain=binding(_values(("gk", "Real", "-2.0")), _entries(("", "u"), ("", "k"), ("gk", "k"))))
    ssp = package(tmp_path / "template.ssp", text, fmus)
    _same(cosim.run_ssp(ssp), direct)
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"), "-q")
    assert done.returncode == 0 and "2 ssm:MappingEntry with an empty source map nothing" in done.stderr, done.stderr


def test_a_prefix_is_prepended_to_the_sets_names(tmp_path, fmus, direct):
    """SSP 1.0 5.2.3 prefix: "prepended to all names in the parameter source prior to processing the normal
    name resolution or name mapping rules": a component's bare names (x0, k) bound at the system with the
    prefixes "integrator." and "gain."; with a mapping, the entry's source is the prefixed name."""
    plain = decay_bound(system=binding(_values(("x0", "Real", "2.0")), prefix="integrator.").replace(
        "</ssd:ParameterBindings>", "") + binding(_values(("k", "Real", "-2.0")), prefix="gain.").replace(
        "<ssd:ParameterBindings>", ""))
    _same(cosim.run_ssp(package(tmp_path / "prefix.ssp", plain, fmus)), direct)
    mapped = decay_bound(integrator=binding(_values(("x0", "Real", "2.0"))),
                         system=binding(_values(("gk", "Real", "-2.0")), _entries(("gain.gk", "gain.k")), prefix="gain."))
    _same(cosim.run_ssp(package(tmp_path / "mapped.ssp", mapped, fmus)), direct)


def test_boolean_integer_and_enumeration_mapping_transformations(tmp_path, tally_fmu):
    """SSP 1.0 4.5.2.2-4.5.2.4: the tally's Integer offset through an IntegerMappingTransformation (3 -> 5,
    an unlisted value kept) and its Boolean invert through a BooleanMappingTransformation (false -> true):
    the numbers of offset = 5, invert = true bound directly; an Enumeration by item name (low -> high)."""
    tally = (connector("n", "input", type_="Integer") + connector("gate", "input", type_="Boolean")
             + connector("r", "input") + connector("area", "output") + connector("total", "output", type_="Integer"))
    counter = (connector("count", "output", type_="Integer") + connector("odd", "output", type_="Boolean")
               + connector("clock", "output"))

    def system(bindings: str) -> str:
        return ssd(f'<ssd:Component name="counter" source="resources/Counter.fmu"><ssd:Connectors>{counter}'
                   f'</ssd:Connectors></ssd:Component><ssd:Component name="tally" source="resources/Tally.fmu">'
                   f"<ssd:Connectors>{tally}</ssd:Connectors>{bindings}</ssd:Component>",
                   connection("counter.count", "tally.n") + connection("counter.odd", "tally.gate")
                   + connection("counter.clock", "tally.r"), stop=3.0, step=0.25).replace(
            'xmlns:osp=', f'{SSM_NS} xmlns:osp=')
    files = {"resources/Counter.fmu": tally_fmu[1], "resources/Tally.fmu": tally_fmu[0]}
    direct = cosim.run_ssp(package(tmp_path / "direct.ssp", system(binding(_values(
        ("offset", "Integer", "5"), ("invert", "Boolean", "true")))), files))
    mapped = cosim.run_ssp(package(tmp_path / "mapped.ssp", system(binding(
        _values(("o", "Integer", "3"), ("i", "Boolean", "false"), ("same", "Integer", "4")),
        _entries(("o", "offset", '<ssc:IntegerMappingTransformation><ssc:MapEntry source="3" target="5"/>'
                                 '<ssc:MapEntry source="4" target="6"/></ssc:IntegerMappingTransformation>'),
                 ("i", "invert", '<ssc:BooleanMappingTransformation><ssc:MapEntry source="false" target="true"/>'
                                 "</ssc:BooleanMappingTransformation>")))), files))
    for name in ("tally.total", "tally.area"):
        np.testing.assert_array_equal(mapped.series[name], direct.series[name])
    assert direct.series["tally.total"][0] == 5
    # an Enumeration by item name (the tally's offset declared an Enumeration low = 3, high = 7)
    enum = _rewritten(tally_fmu[0], tmp_path / "Enum.fmu", lambda t: t.replace(
        "<DefaultExperiment", '<TypeDefinitions><SimpleType name="Mode"><Enumeration><Item name="low" value="3"/>'
        '<Item name="high" value="7"/></Enumeration></SimpleType></TypeDefinitions><DefaultExperiment').replace(
        'description="total\'s start"><Integer start="0"/>', 'description="total\'s start"><Enumeration '
        'declaredType="Mode" start="3"/>'))
    text = ssd(f'<ssd:Component name="tally" source="resources/Tally.fmu"><ssd:Connectors>'
               f'{connector("total", "output", type_="Integer")}</ssd:Connectors>'
               + binding(_values(("mode", "Enumeration", "low")), _entries(
                   ("mode", "offset", '<ssc:EnumerationMappingTransformation><ssc:MapEntry source="low" target="high"/>'
                                      "</ssc:EnumerationMappingTransformation>"))) + "</ssd:Component>",
               "", stop=0.5, step=0.25).replace('xmlns:osp=', f'{SSM_NS} xmlns:osp=')
    run = cosim.run_ssp(package(tmp_path / "enum.ssp", text, {"resources/Tally.fmu": enum}))
    np.testing.assert_array_equal(run.series["tally.total"], [7, 7, 7])


# ---------------------------------------------------------------------------- bad input: one line, exit 2

def _bad(case: str) -> tuple[str, dict]:
    """A decay loop with one problem in a mapping: (SSD text, extra archive files)."""
    x0 = binding(_values(("x0", "Real", "2.0")))
    k = _values(("gk", "Real", "-2.0"))
    cases = {
        "no such target": (dict(gain=binding(k, _entries(("gk", "kk")))), {}),
        "no such system target": (dict(integrator=x0, system=binding(k, _entries(("gk", "nothing.k")))), {}),
        "no such source": (dict(integrator=x0, gain=binding(k, _entries(("gain_k", "k")))), {}),
        "source without its prefix": (dict(integrator=x0, system=binding(k, _entries(("gk", "gain.k")), prefix="gain.")), {}),
        "linear on an integer": (dict(integrator=x0, gain=binding(_values(("gk", "Integer", "-2")), _entries(
            ("gk", "k", '<ssc:LinearTransformation factor="2"/>')))), {}),
        "boolean map on a real": (dict(integrator=x0, gain=binding(k, _entries(
            ("gk", "k", '<ssc:BooleanMappingTransformation><ssc:MapEntry source="true" target="false"/>'
                        "</ssc:BooleanMappingTransformation>")))), {}),
        "two to one target": (dict(integrator=x0, gain=binding(_values(("a", "Real", "1"), ("b", "Real", "2")),
                                                              _entries(("a", "k"), ("b", "k")))), {}),
        "ssm not well formed": (dict(integrator=x0, gain=binding(k, mapping_source="resources/map.ssm")),
                                {"resources/map.ssm": b"<ssm:ParameterMapping"}),
        "ssm missing": (dict(integrator=x0, gain=binding(k, mapping_source="resources/none.ssm")), {}),
        "ssm not valid": (dict(integrator=x0, gain=binding(k, mapping_source="resources/map.ssm")),
                          {"resources/map.ssm": ssm_file('<ssm:MappingEntry source="gk"/>')}),
        "ssm of another root": (dict(integrator=x0, gain=binding(k, mapping_source="resources/map.ssm")),
                                {"resources/map.ssm": ssv_file(k)}),
        "source and inline": (dict(integrator=x0, gain=binding(k, _entries(("gk", "k"))).replace(
            "<ssd:ParameterMapping>", '<ssd:ParameterMapping source="resources/map.ssm">')), {}),
        "mapping from the FMU": (dict(integrator=x0, gain=binding(k, mapping_source="map.ssm").replace(
            'source="map.ssm"', 'source="map.ssm" sourceBase="component"')), {}),
    }
    kwargs, files = cases[case]
    return decay_bound(**kwargs), files


@pytest.mark.parametrize("case, words", [
    ("no such target", "ssm:MappingEntry (line 2) 'gk' -> 'kk': component 'gain''s FMU has no variable 'kk'"),
    ("no such system target", "ssm:MappingEntry (line 2) 'gk' -> 'nothing.k': names no component"),
    ("no such source", "ssm:MappingEntry (line 2) 'gain_k' -> 'k': the binding's parameter set has no parameter 'gain_k'"),
    ("source without its prefix", "its parameter is 'gain.gk'"),
    ("linear on an integer", "ssc:LinearTransformation on the Integer value of 'gk'"),
    ("boolean map on a real", "ssc:BooleanMappingTransformation on the Real value of 'gk'"),
    ("two to one target", "'k' is mapped to already (line 2); SSP 1.0 7.1"),
    ("ssm not well formed", "resources/map.ssm: not well-formed XML"),
    ("ssm missing", "resources/none.ssm: file not found"),
    ("ssm not valid", "resources/map.ssm: not valid against the SSP 1.0 schema"),
    ("ssm of another root", "resources/map.ssm: expected an ssm:ParameterMapping (root element ssv:ParameterSet)"),
    ("source and inline", "has a source and inline content"),
    ("mapping from the FMU", "sourceBase='component'"),
])
def test_a_bad_mapping_gets_one_line_naming_the_file_and_the_element(tmp_path, fmus, case, words):
    text, files = _bad(case)
    ssp = package(tmp_path / "bad.ssp", text, dict(fmus, **files))
    with pytest.raises(InputError) as info:
        cosim.run_ssp(ssp)
    assert words in str(info.value), str(info.value)
    out = tmp_path / "out"
    done = run_cli("run", str(ssp), "--out", str(out))
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert done.returncode == 2 and len(lines) == 1 and words in lines[0], done.stderr
    assert lines[0].count(str(ssp)) == 1 and not out.exists()


# ---------------------------------------------------------------------------- connections, the same order

def test_a_connections_transformation_follows_the_unit_conversion(tmp_path, fmus):
    """SSP 1.0/2.0 4.5.2.1 (the order 7.1.1 gives mappings): a connection's linear transformation applies
    to the value already converted to the end connector's unit, as OMSimulator's SystemWC does: the
    integrator's 1000 mm into the gain's u in m with offset 0.5 is 1.5 m (it was (1000 + 0.5) mm, 1.0005 m),
    so gain.y at the start is k u = -2 * 1.5; with suppressUnitConversion, 1000 + 0.5 taken as metres."""
    def first_y(extra: str) -> float:
        text = decay_bound(integrator=binding(_values(("x0", "Real", "1.0"))), gain=binding(_values(("k", "Real", "-2.0"))))
        text = text.replace('<ssd:Connection startElement="integrator" startConnector="x" endElement="gain" endConnector="u" '
                            'suppressUnitConversion="true"><ssc:LinearTransformation factor="0.001" offset="0"/>',
                            '<ssd:Connection startElement="integrator" startConnector="x" endElement="gain" endConnector="u"'
                            f'{extra}><ssc:LinearTransformation factor="1" offset="0.5"/>')
        assert 'offset="0.5"' in text
        return cosim.run_ssp(package(tmp_path / f"c{len(extra)}.ssp", text, fmus)).series["gain.y"][0]
    assert first_y("") == -3.0
    assert first_y(' suppressUnitConversion="true"') == -2001.0
