"""SSP interoperability and messages that name the right thing (issue 34, items 12 and 13).

Item 12: OMSimulator's usual way of passing parameters, a value bound to a system's own connector
(ssd:ParameterBinding on the ssd:System) and passed on by a connection whose startElement is empty
(SSP 1.0, 5.3.5: "if omitted, the connector is a connector of the system itself"), gives the numbers of
the same value bound directly to the component, at the top level and one nesting level down.

Item 13: bad input of several kinds is one line naming the user's file and the element or key, exit 2;
never a traceback, never a temporary extraction, never the file's content."""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import _c_fmu_fixture, run_cli
import cosim
from cosim.errors import InputError
from test_ssp import component, connection, connector, decay_system, package, ssd

integrator_fmu = _c_fmu_fixture("integrator_cs", "integrator_cs", "Integrator.fmu")
gain_fmu = _c_fmu_fixture("gain_cs", "gain_cs", "Gain.fmu")

MM = '<ssc:Unit name="mm"><ssc:BaseUnit m="1" factor="0.001"/></ssc:Unit>'


def _binding(parameters: str) -> str:
    """An inline parameter binding (on a system: its own connectors, or Element.variable below it)."""
    return ('<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues><ssv:ParameterSet version="1.0" '
            f'name="p"><ssv:Parameters>{parameters}</ssv:Parameters></ssv:ParameterSet></ssd:ParameterValues>'
            "</ssd:ParameterBinding></ssd:ParameterBindings>")


def _real(name: str, value: float, unit: str | None = None) -> str:
    return (f'<ssv:Parameter name="{name}"><ssv:Real value="{value!r}"'
            f'{f" unit={chr(34)}{unit}{chr(34)}" if unit else ""}/></ssv:Parameter>')


def _from_system(a: str, b: str, extra: str = "") -> str:
    """A connection from the system's own connector `a` (startElement="", OMSimulator's form) to b."""
    element, name = b.split(".")
    return (f'<ssd:Connection startElement="" startConnector="{a}" endElement="{element}" endConnector="{name}"'
            f"{extra}/>")


def _on_system(text: str, connectors: str, parameters: str) -> str:
    """The top-level ssd:System given its own connectors and a binding of values to them."""
    own = f"<ssd:Connectors>{connectors}</ssd:Connectors>" if connectors else ""
    return text.replace('<ssd:System name="loop">', '<ssd:System name="loop">' + own + _binding(parameters), 1)


def _decay_parts(gain: str) -> str:
    """The decay loop's components without parameters (the integrator's x0 and gain's k as connectors)."""
    return (component("integrator", "resources/Integrator.fmu",
                      connector("u", "input") + connector("x", "output") + connector("x0", "parameter"))
            + gain)


GAIN = component("gain", "resources/Gain.fmu", connector("u", "input") + connector("y", "output")
                 + connector("k", "parameter"))
LOOP = connection("integrator.x", "gain.u", 0.001) + connection("gain.y", "integrator.u")


@pytest.fixture
def files(integrator_fmu, gain_fmu) -> dict:
    return {"resources/Integrator.fmu": integrator_fmu, "resources/Gain.fmu": gain_fmu}


@pytest.fixture
def direct(tmp_path, files):
    """The decay loop with k = -2 1/s and x0 = 2 m bound directly to the components."""
    return cosim.run_ssp(package(tmp_path / "direct.ssp", decay_system(k=-2.0, x0=2.0), files))


def test_a_value_bound_to_the_systems_connector_reaches_the_component(tmp_path, files, direct):
    """k bound to the system's connector k_sys, x0 to x_start in mm (2000 mm, converted to the FMU's 2 m by
    the connection's unit conversion): the numbers of the direct binding, bit for bit."""
    text = ssd(_decay_parts(GAIN), LOOP + _from_system("k_sys", "gain.k") + _from_system("x_start", "integrator.x0"),
               units=MM)
    text = _on_system(text, connector("k_sys", "parameter") + connector("x_start", "parameter", "mm"),
                      _real("k_sys", -2.0) + _real("x_start", 2000.0))
    run = cosim.run_ssp(package(tmp_path / "system.ssp", text, files))
    np.testing.assert_array_equal(run.series["integrator.x"], direct.series["integrator.x"])
    np.testing.assert_array_equal(run.series["gain.y"], direct.series["gain.y"])
    # the same with startElement absent (the other way SSP allows), and a linear transformation on the way
    absent = text.replace('startElement="" startConnector="k_sys"', 'startConnector="k_sys"').replace(
        _from_system("x_start", "integrator.x0"),
        '<ssd:Connection startElement="" startConnector="x_start" endElement="integrator" endConnector="x0">'
        '<ssc:LinearTransformation factor="2.0" offset="0"/></ssd:Connection>').replace(
        _real("x_start", 2000.0), _real("x_start", 1000.0))
    assert absent.count('startElement=""') == 1
    again = cosim.run_ssp(package(tmp_path / "absent.ssp", absent, files))
    np.testing.assert_array_equal(again.series["integrator.x"], direct.series["integrator.x"])


@pytest.mark.parametrize("where", ["top", "nested"])
def test_a_value_passed_into_a_subsystem_reaches_its_component(where, tmp_path, files, direct):
    """The gain inside a subsystem with a parameter connector gain_k connected to gain.k: bound at the top
    ("controller.gain_k", OMSimulator's Subsystem.connector) or in the subsystem itself ("gain_k"), or
    passed from the top-level system's own connector into it: the numbers of the direct binding."""
    inner = ('<ssd:System name="controller"><ssd:Connectors>' + connector("e", "input") + connector("f", "output")
             + connector("gain_k", "parameter") + "</ssd:Connectors>"
             + (_binding(_real("gain_k", -2.0)) if where == "nested" else "") + "<ssd:Elements>" + GAIN
             + "</ssd:Elements><ssd:Connections>"
             + '<ssd:Connection startConnector="e" endElement="gain" endConnector="u"/>'
             + '<ssd:Connection startElement="gain" startConnector="y" endConnector="f"/>'
             + _from_system("gain_k", "gain.k") + "</ssd:Connections></ssd:System>")
    loop = connection("integrator.x", "controller.e", 0.001) + connection("controller.f", "integrator.u")
    text = ssd(_decay_parts(inner), loop + _from_system("x_start", "integrator.x0"))
    top = _real("x_start", 2.0) + (_real("controller.gain_k", -2.0) if where == "top" else "")
    bound = _on_system(text, connector("x_start", "parameter"), top)
    run = cosim.run_ssp(package(tmp_path / "nested.ssp", bound, files))
    np.testing.assert_array_equal(run.series["integrator.x"], direct.series["integrator.x"])
    np.testing.assert_array_equal(run.series["controller.gain.y"], direct.series["gain.y"])
    if where == "top":  # two hops: the top's own connector k_sys -> controller.gain_k -> gain.k
        relayed = _on_system(text.replace("</ssd:Connections></ssd:System><ssd:DefaultExperiment",
                                          _from_system("k_sys", "controller.gain_k")
                                          + "</ssd:Connections></ssd:System><ssd:DefaultExperiment"),
                             connector("x_start", "parameter") + connector("k_sys", "parameter"),
                             _real("x_start", 2.0) + _real("k_sys", -2.0))
        assert relayed.count("k_sys") == 3
        again = cosim.run_ssp(package(tmp_path / "relayed.ssp", relayed, files))
        np.testing.assert_array_equal(again.series["controller.gain.y"], direct.series["gain.y"])


def test_a_higher_levels_binding_overrides_the_subsystems(tmp_path, files):
    """SSP applies a system's bindings over those below it: the top's controller.gain_k = -2 over the
    subsystem's own gain_k = 5."""
    from contextlib import ExitStack

    from cosim.ssp import open_ssp
    inner = ('<ssd:System name="controller"><ssd:Connectors>' + connector("gain_k", "parameter")
             + "</ssd:Connectors>" + _binding(_real("gain_k", 5.0)) + "<ssd:Elements>" + GAIN
             + "</ssd:Elements><ssd:Connections>" + _from_system("gain_k", "gain.k") + "</ssd:Connections></ssd:System>")
    text = ssd(_decay_parts(inner), "")
    with ExitStack() as stack:
        read = open_ssp(package(tmp_path / "over.ssp", _on_system(text, "", _real("controller.gain_k", -2.0)), files),
                        stack)
        assert [(p.name, p.value) for p in read.component("controller.gain").parameters] == [("k", -2.0)]
        assert read.notes == ()
        # passed from the top's own connector into the subsystem's (bound there to 5): the outer value holds,
        # and a note says over which
        relayed = _on_system(text.replace("</ssd:Elements></ssd:System><ssd:DefaultExperiment",
                                          "</ssd:Elements><ssd:Connections>" + _from_system("k_sys", "controller.gain_k")
                                          + "</ssd:Connections></ssd:System><ssd:DefaultExperiment"),
                             connector("k_sys", "parameter"), _real("k_sys", -2.0))
        assert relayed.count("k_sys") == 3
        read = open_ssp(package(tmp_path / "relayed.ssp", relayed, files), stack)
        assert [(p.name, p.value) for p in read.component("controller.gain").parameters] == [("k", -2.0)]
        assert len(read.notes) == 1 and "over 5.0 1/s" in read.notes[0] and "outer system's value holds" in read.notes[0]


def test_a_connections_value_wins_over_a_direct_binding_with_a_warning(tmp_path, files, direct):
    """A value through the system's connector and another bound directly to the same variable (an
    OMSimulator export writes both: its testsuite's import_export_parameters binds addP.k1 = 10 and
    connects k_cref = 30 to it): the connection sets its end, as OMSimulator initialises it, and one
    warning line says which value was set over which."""
    text = ssd(_decay_parts(component("gain", "resources/Gain.fmu", connector("u", "input") + connector("y", "output")
                                      + connector("k", "parameter"), _real("k", -1.0))),
               LOOP + _from_system("k_sys", "gain.k") + _from_system("x_start", "integrator.x0"))
    text = _on_system(text, connector("k_sys", "parameter") + connector("x_start", "parameter"),
                      _real("k_sys", -2.0) + _real("x_start", 2.0))
    ssp = package(tmp_path / "twice.ssp", text, files)
    run = cosim.run_ssp(ssp)
    np.testing.assert_array_equal(run.series["gain.y"], direct.series["gain.y"])
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"), "-q")
    assert done.returncode == 0, done.stderr
    line = _one_line(done, "cosim: warning:", str(ssp), "sets gain.k to -2.0 1/s, over -1.0 bound to it directly",
                     "a connection sets its end")
    assert line.count(str(ssp)) == 1
    import json
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["system"]["notes"] == [line.removeprefix("cosim: warning: ")] and run.info["system"]["notes"]


# ---------------------------------------------------------------------------- item 13: messages

def _rewritten(fmu: Path, destination: Path, edit) -> Path:
    """A copy of the FMU whose modelDescription.xml is edit(text)."""
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(destination, "w") as dst:
        for entry in src.infolist():
            data = src.read(entry)
            if entry.filename == "modelDescription.xml":
                data = edit(data.decode()).encode()
            dst.writestr(entry, data)
    return destination


def _one_line(done, *words) -> str:
    lines = [x for x in done.stderr.splitlines() if x.strip()]
    assert len(lines) == 1 and "Traceback" not in done.stderr, done.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


@pytest.fixture(scope="session")
def tally_fmu(tmp_path_factory):
    from conftest import build_c_fmu
    return build_c_fmu("tally_cs", "tally_cs", tmp_path_factory.mktemp("tally") / "Tally.fmu")


@pytest.mark.parametrize("version", ["1.0", "2.0"])
def test_an_enumeration_given_by_item_name_is_its_items_value(version, tmp_path, tally_fmu):
    """The tally's Integer offset declared an Enumeration (items low = 3, high = 7) and bound by item name
    (ssv:Enumeration value="high", SSP's form): the total starts at 7, and an unknown item is one line."""
    enum = _rewritten(tally_fmu, tmp_path / "Enum.fmu", lambda t: t.replace(
        "<DefaultExperiment", '<TypeDefinitions><SimpleType name="Mode"><Enumeration><Item name="low" value="3"/>'
        '<Item name="high" value="7"/></Enumeration></SimpleType></TypeDefinitions><DefaultExperiment').replace(
        'description="total\'s start"><Integer start="0"/>', 'description="total\'s start"><Enumeration '
        'declaredType="Mode" start="3"/>'))
    from fmpy.validation import validate_fmu
    assert validate_fmu(str(enum)) == []
    text = ssd(component("tally", "resources/Tally.fmu", connector("total", "output", type_="Integer"),
                         '<ssv:Parameter name="offset"><ssv:Enumeration value="high"/></ssv:Parameter>'),
               "", stop=0.5, step=0.25, version=version)
    run = cosim.run_ssp(package(tmp_path / "enum.ssp", text, {"resources/Tally.fmu": enum}))
    np.testing.assert_array_equal(run.series["tally.total"], [7, 7, 7])
    bad = package(tmp_path / "bad.ssp", text.replace('value="high"', 'value="medium"'), {"resources/Tally.fmu": enum})
    done = run_cli("run", str(bad), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    _one_line(done, str(bad), "parameter 'offset'", "tally.offset", "'high'", "'low'", "'medium'")


def test_a_binary_value_is_refused_as_binary_not_as_the_wrong_type(tmp_path, bouncing_ball3_fmu):
    """An FMI 3 Binary parameter bound to an ssv:Binary value: cosim does not set Binary variables, and
    the line says so (it said 'a parameter of the wrong type')."""
    binary = _rewritten(bouncing_ball3_fmu, tmp_path / "Binary.fmu", lambda t: t.replace(
        "</ModelVariables>", '<Binary name="blob" valueReference="99" causality="parameter" variability="fixed">'
        '<Start value="00"/></Binary></ModelVariables>'))
    text = ssd(component("ball", "resources/Ball.fmu", connector("h", "output"),
                         '<ssv:Parameter name="blob"><ssv:Binary value="0a0b"/></ssv:Parameter>'),
               "", stop=0.1, step=0.01)
    ssp = package(tmp_path / "binary.ssp", text, {"resources/Ball.fmu": binary})
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    line = _one_line(done, str(ssp), "parameter 'blob'", "ball.blob", "does not set Binary variables")
    assert "wrong type" not in line


def _copy(fmu: Path, destination: Path, keep) -> Path:
    """A copy of the FMU archive: keep(name, data) gives each entry's new bytes, None to leave it out;
    `extra` entries (name -> bytes or ZipInfo, bytes) after them."""
    with zipfile.ZipFile(fmu) as src, zipfile.ZipFile(destination, "w") as dst:
        for entry in src.infolist():
            data = keep(entry.filename, src.read(entry))
            if data is not None:
                dst.writestr(entry, data)
    return destination


FMI1 = """<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="1.0" modelName="Old" modelIdentifier="gain_cs" guid="{7c6f3a52-1b8e-4c1e-9a55-0c0ffee00099}"
  numberOfContinuousStates="0" numberOfEventIndicators="0">
  <ModelVariables><ScalarVariable name="y" valueReference="2" causality="output"><Real/></ScalarVariable></ModelVariables>
  <Implementation><CoSimulation_StandAlone><Capabilities canHandleVariableCommunicationStepSize="true"/>
  </CoSimulation_StandAlone></Implementation>
</fmiModelDescription>
"""


def _scenario(tmp_path: Path, fmu: Path) -> Path:
    """A scenario coupling `fmu` (as `g`) to the conftest slider-crank."""
    from conftest import MECHANISM_YAML
    path = tmp_path / "s.yaml"
    path.write_text("name: s\n" + MECHANISM_YAML + f"fmus:\n  g: {{path: {fmu}}}\n"
                    "drive: {type: constant-speed, speed: 25 rad/s}\nsimulation: {duration: 0.1 s}\n")
    return path


@pytest.mark.parametrize("case, words", [
    ("FMI 1.0", ["FMI 1.0 is not supported (FMI 2.0 and 3.0 are)"]),
    ("FMI 1.0 that fmpy's schema refuses", ["FMI 1.0 is not supported (FMI 2.0 and 3.0 are)"]),
    ("not valid", ['The unit "furlong" of variable "k" (line 13) is not defined; The unit "parsec" of variable "u"']),
])
def test_an_fmu_cosim_cannot_read_is_named_with_the_whole_reason(case, words, tmp_path, gain_fmu, integrator_fmu):
    """An FMI 1.0 FMU is refused as such (it failed later, at `undefined symbol: fmi2CancelStep`); an FMU
    that fails fmpy's validation gives every problem on the one line (the line held fmpy's heading only):
    in a scenario and as an SSP component, exit 2."""
    if case.startswith("FMI 1.0"):
        text = FMI1 if case == "FMI 1.0" else FMI1.replace("<ModelVariables>", "<Bogus/><ModelVariables>")
        bad = _copy(gain_fmu, tmp_path / "Bad.fmu", lambda n, d: text.encode() if n == "modelDescription.xml" else d)
    else:
        bad = _rewritten(gain_fmu, tmp_path / "Bad.fmu", lambda t: t.replace('unit="1/s"/>', 'unit="furlong"/>').replace(
            'start="0" unit="m"', 'start="0" unit="parsec"'))
    scenario = _scenario(tmp_path, bad)
    done = run_cli("run", str(scenario), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    _one_line(done, str(scenario), "fmus.g.path", *words)
    ssp = package(tmp_path / "bad.ssp", decay_system(), {"resources/Integrator.fmu": integrator_fmu,
                                                          "resources/Gain.fmu": bad})
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    line = _one_line(done, str(ssp), "component 'gain' (resources/Gain.fmu)", *words)
    assert "cosim-ssp-" not in line


@pytest.mark.parametrize("case, code, words", [
    ("no binary", 2, "has no binary for this platform"),
    ("broken binary", 1, "cannot instantiate: Failed to load shared library resources/Gain.fmu/binaries/"),
])
def test_an_ssp_components_binary_is_named_by_the_package(case, code, words, tmp_path, gain_fmu, integrator_fmu):
    """An FMU of the package without a binary for this platform is refused before the run (exit 2); one
    whose binary cannot be loaded fails the run (exit 1): both named by the .ssp and the component, never
    by the temporary extractions (cosim-ssp-..., cosim-gain-...)."""
    if case == "no binary":
        bad = _copy(gain_fmu, tmp_path / "Bad.fmu", lambda n, d: None if n.startswith("binaries/") else d)
    else:
        bad = _copy(gain_fmu, tmp_path / "Bad.fmu", lambda n, d: b"\x7fELF, not a library" if n.endswith(".so") else d)
    ssp = package(tmp_path / "bad.ssp", decay_system(), {"resources/Integrator.fmu": integrator_fmu,
                                                          "resources/Gain.fmu": bad})
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"))
    assert done.returncode == code
    line = _one_line(done, f"{ssp}: component 'gain' (resources/Gain.fmu)", words)
    import tempfile
    rest = line.replace(str(ssp), "")
    assert "cosim-ssp-" not in rest and "cosim-gain-" not in rest and tempfile.gettempdir() not in rest, line


@pytest.mark.parametrize("case", ["a symbolic link", "a file written through as a folder", "zip-slip"])
def test_an_unsafe_fmu_archive_is_refused_naming_the_entry(case, tmp_path, gain_fmu, integrator_fmu):
    """An FMU whose entries would write through a symlinked name (a link entry 'binaries' then
    'binaries/linux64/...'), through a file named like a folder, or outside its folder: exit 2 naming the
    FMU and the entry before anything is extracted (it was exit 1 with an errno text), in a scenario and
    in an SSP package; nothing is written outside."""
    bad = tmp_path / "Bad.fmu"
    with zipfile.ZipFile(gain_fmu) as src, zipfile.ZipFile(bad, "w") as dst:
        if case == "a symbolic link":
            link = zipfile.ZipInfo("binaries")
            link.external_attr = (0o120777 << 16)
            dst.writestr(link, str(tmp_path / "elsewhere"))
        elif case == "a file written through as a folder":
            dst.writestr("binaries", b"a file")
        else:
            dst.writestr("../../escaped.txt", b"outside")
        for entry in src.infolist():
            dst.writestr(entry, src.read(entry))
    entry = "'../../escaped.txt'" if case == "zip-slip" else "'binaries'"
    scenario = _scenario(tmp_path, bad)
    done = run_cli("run", str(scenario), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    _one_line(done, str(scenario), "fmus.g.path", f"{bad}: archive entry {entry}", "refused")
    ssp = package(tmp_path / "bad.ssp", decay_system(), {"resources/Integrator.fmu": integrator_fmu,
                                                          "resources/Gain.fmu": bad})
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    _one_line(done, str(ssp), "component 'gain' (resources/Gain.fmu)", f"archive entry {entry}")
    assert not (tmp_path / "elsewhere").exists() and not (tmp_path.parent / "escaped.txt").exists()


def test_a_file_that_is_not_a_spline_is_named_with_its_line_never_its_content(tmp_path):
    """`load.file: /etc/passwd`-like: one line naming the file and the line (and what the row holds in
    words), never the text of the row."""
    from conftest import MECHANISM_YAML
    secret = "root:x:0:0:root:/root:/bin/bash"
    (tmp_path / "passwd").write_text(secret + "\ndaemon:x:1:1:daemon:/usr/sbin:/usr/sbin/nologin\n")
    (tmp_path / "nan.csv").write_text("0,1\n90,nan\n180,1\n270,1\n")
    for name, line in (("passwd", 1), ("nan.csv", 2)):
        path = tmp_path / f"{name}.yaml"
        path.write_text("name: s\n" + MECHANISM_YAML + f"load: {{type: spline, file: {name}}}\n"
                        "drive: {type: constant-speed, speed: 25 rad/s}\nsimulation: {duration: 0.1 s}\n")
        done = run_cli("run", str(path), "--out", str(tmp_path / "out"))
        assert done.returncode == 2
        text = _one_line(done, "load.file", f"{tmp_path / name}:{line}: expected")
        rest = text.replace(str(tmp_path), "")
        assert "root" not in rest and "daemon" not in rest and "bin" not in rest and "nan," not in rest, text
        assert done.stdout == ""


def test_a_sweep_with_a_failed_point_says_so_in_its_exit_and_its_rows(tmp_path):
    """A failed point was a `cosim: error:` line under exit 0: now exit 1 (not every point ran), a note
    saying so, and the point's row in sweep.csv with status failed and the reason."""
    import csv

    from conftest import ROOT
    out = tmp_path / "sweep"
    done = run_cli("sweep", str(ROOT / "scenarios/chapter3/table-3.1-scotch-yoke.yaml"), "--param",
                   "mechanism.crank.length=-1,25mm", "--param", "drive.speed=25rad/s", "--variant", "resonance",
                   "--out", str(out), "--workers", "1", "-q")
    assert done.returncode == 1, done.stderr
    assert "1 of 2 points failed" in done.stderr and "Traceback" not in done.stderr
    with open(out / "sweep.csv") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["status"] for r in rows] == ["failed", "ok"]
    assert rows[0]["reason"] and rows[0]["torque_rms"] == "" and float(rows[1]["torque_rms"]) > 0
    assert float(rows[0]["mechanism.crank.length"]) == -0.001 and float(rows[1]["mechanism.crank.length"]) == 0.025


def test_a_study_finds_its_scenarios_outside_the_checkout_root(tmp_path, monkeypatch):
    """Run from another folder, a study reads the checkout's scenarios/<study> (it looked in src/scenarios);
    where they are nowhere, one line names both places, exit 2, before any work."""
    from conftest import ROOT
    from cosim.report.studies import study_builder
    from cosim.report.studies.common import scenarios_dir
    monkeypatch.chdir(tmp_path)
    assert scenarios_dir("chapter4") == ROOT / "scenarios" / "chapter4"
    import cosim.report.studies.chapter4 as chapter4
    monkeypatch.setattr(chapter4, "SCENARIOS", tmp_path / "nowhere" / "chapter4")
    with pytest.raises(InputError, match="scenarios are in neither"):
        study_builder("chapter4")
    done = run_cli("study", "chapter4", "--out", str(tmp_path / "report"), cwd=tmp_path)
    assert done.returncode == 2
    _one_line(done, "cosim study chapter4", str(tmp_path / "nowhere" / "chapter4"), str(tmp_path / "scenarios"))
    assert not (tmp_path / "report").exists()


def test_an_ssp_option_on_a_cosim_package_names_the_package_not_its_kept_scenario(tmp_path, integrator_fmu, gain_fmu):
    """`cosim run X.ssp --stop 0.5` of a package export-ssp wrote: one line naming X.ssp and the option
    (it named the temporary cosim-scenario.yaml extracted from it)."""
    from test_ssp import LOOP_SCENARIO
    scenario = tmp_path / "loop.yaml"
    scenario.write_text(LOOP_SCENARIO.format(integrator=integrator_fmu, gain=gain_fmu))
    ssp = tmp_path / "loop.ssp"
    assert run_cli("export-ssp", str(scenario), "--out", str(ssp)).returncode == 0
    for option in ("--stop", "--step"):
        done = run_cli("run", str(ssp), option, "0.5", "--out", str(tmp_path / "out"))
        assert done.returncode == 2
        line = _one_line(done, f"{ssp}: --stop and --step set an SSP system's experiment", "is a cosim scenario")
        assert "cosim-scenario.yaml" not in line and "cosim-ssp-" not in line
        assert not (tmp_path / "out").exists()


def test_an_ssp_whose_entry_runs_through_another_is_refused_naming_it(tmp_path, integrator_fmu, gain_fmu):
    """The package's own entries get the same check as an FMU's (cosim.safezip): a file 'resources' and
    then 'resources/Gain.fmu' through it is one line naming both entries, exit 2, nothing extracted."""
    ssp = tmp_path / "through.ssp"
    with zipfile.ZipFile(ssp, "w") as zf:
        zf.writestr("SystemStructure.ssd", decay_system())
        zf.writestr("resources", b"a file")
        zf.write(integrator_fmu, "resources/Integrator.fmu")
        zf.write(gain_fmu, "resources/Gain.fmu")
    done = run_cli("run", str(ssp), "--out", str(tmp_path / "out"))
    assert done.returncode == 2
    _one_line(done, str(ssp), "archive entry 'resources' is a file", "'resources/Integrator.fmu' is written through it",
              "nothing extracted")


@pytest.mark.parametrize("where", ["fmus", "system"])
def test_a_broken_binary_in_a_scenario_is_named_by_the_users_file(where, tmp_path, gain_fmu, integrator_fmu):
    """A scenario's FMU (fmus.g.path) or its system: SSP's component whose binary cannot be loaded: exit 1,
    one line naming the user's FMU file or the .ssp and its component, never the temporary extraction."""
    import tempfile
    import textwrap
    bad = _copy(gain_fmu, tmp_path / "Bad.fmu", lambda n, d: b"\x7fELF, not a library" if n.endswith(".so") else d)
    body = textwrap.dedent("""\
        name: broken
        mechanism:
          type: slider-crank
          crank:  {length: 50 mm, mass: 1 kg}
          rod:    {length: 150 mm, mass: 1 kg}
          slider: {mass: 1 kg}
        drive: {type: constant-speed, speed: 25 rad/s}
        simulation: {duration: 0.3 s, output_step: 1 ms, master: fixed-step}
        """)
    if where == "fmus":
        body += f"fmus:\n  g: {{path: {bad}}}\n"
        named = [str(bad)]
    else:
        ssp = package(tmp_path / "sys.ssp", decay_system(), {"resources/Integrator.fmu": integrator_fmu,
                                                              "resources/Gain.fmu": bad})
        body += f"system: {ssp.name}\n"
        named = [str(ssp), "gain"]
    scenario = tmp_path / "s.yaml"
    scenario.write_text(body)
    done = run_cli("run", str(scenario), "--out", str(tmp_path / "out"))
    assert done.returncode == 1, done.stderr
    line = _one_line(done, *named)
    rest = line.removeprefix("cosim: error: ").replace(str(scenario), "")
    for n in named:
        rest = rest.replace(n, "")
    assert "cosim-" not in rest and tempfile.gettempdir() not in rest and ".cache" not in rest, line
